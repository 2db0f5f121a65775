/*
 * hug/scn_model.h - a scenario as the real-time core evaluates it: the
 * timeline's events, the checks, their verdicts and the run's set-up, in
 * SI units (except condition and band values, which are in the telemetry
 * column's unit).  Plain data, filled by the scenario loader
 * (hug/bench_scenario.h, bench/config) and read by the check evaluator
 * (hug/bench_eval.h) and the run; nothing here allocates or reads a file.
 */
#ifndef HUG_SCN_MODEL_H
#define HUG_SCN_MODEL_H

#include <stddef.h>

#include "hug/plant.h"

#ifdef __cplusplus
extern "C" {
#endif

#define SCN_MAX_EVENTS 64
#define SCN_MAX_CHECKS 64
#define SCN_MAX_CURRENT 16
#define SCN_MAX_REQS 16
#define SCN_MAX_CHECK_REQS 8 /* requirement ids of one check */
#define SCN_MAX_TAGS 16
#define SCN_MAX_PARAMS 8
#define SCN_ID_MAX 64    /* identifiers, incl. NUL */
#define SCN_TEXT_MAX 160 /* titles, descriptions, commands */
#define SCN_PATH_MAX 512 /* the resolved vehicle path */
#define SCN_MAX_DURATION (7.0 * 86400.0)

typedef enum { SCN_EXPECT_PASS = 0, SCN_EXPECT_FAIL } scn_expect_t;
typedef enum { SCN_CLOCK_LOCKSTEP = 0, SCN_CLOCK_REALTIME } scn_clock_t;
typedef enum { SCN_CTRL_REFERENCE = 0, SCN_CTRL_EXTERNAL, SCN_CTRL_NONE } scn_ctrl_kind_t;
typedef enum { SCN_MISSION_GLIDE = 0, SCN_MISSION_THRUSTER, SCN_MISSION_HYBRID } scn_mission_t;
typedef enum {
  SCN_ACT_FAULT_ON = 0,
  SCN_ACT_FAULT_OFF,
  SCN_ACT_MISSION,
  SCN_ACT_SET,
  /* the bench power supply (instruments.power_supply) */
  SCN_ACT_POWER_ON,
  SCN_ACT_POWER_OFF,         /* params: duration (> 0: on again after it: a power cycle) */
  SCN_ACT_SET_VOLTAGE,       /* params: volts */
  SCN_ACT_SET_CURRENT_LIMIT, /* params: amps */
  SCN_ACT_BROWNOUT,          /* params: volts, duration: the setpoint drops, then returns */
  SCN_N_ACTIONS
} scn_action_t;

typedef enum {
  SCN_CHECK_ALWAYS = 0,
  SCN_CHECK_EVENTUALLY,
  SCN_CHECK_AT_END,
  SCN_CHECK_MAX,
  SCN_CHECK_MIN,
  SCN_CHECK_TIME_BETWEEN
} scn_check_kind_t;
typedef enum { SCN_OP_GT = 0, SCN_OP_GE, SCN_OP_LT, SCN_OP_LE } scn_op_t;

/* Where a signal comes from (what can produce it). */
typedef enum {
  SCN_SRC_TRUTH = 0,  /* the plant */
  SCN_SRC_SENSOR,     /* sensors as sent */
  SCN_SRC_COMMAND,    /* commands as received: needs a controller */
  SCN_SRC_CONTROLLER, /* the controller's reported state: needs a controller */
  SCN_SRC_BENCH,      /* bench flags (leak, watchdog) */
  SCN_SRC_INSTRUMENT  /* the bench power supply: needs instruments.power_supply */
} scn_source_t;

/* One telemetry column (a row of hug/rpt_signals.def: the header of telemetry.csv). */
typedef struct {
  const char *name;
  const char *unit; /* "" for flags and enumerations */
  scn_source_t source;
} scn_signal_t;

/* "SIGNAL OP VALUE", values in the column's unit. */
typedef struct {
  int signal; /* index into bench_scenario_signals() */
  scn_op_t op;
  double value;
} scn_cond_t;

/* A point in time for time_between: a bench event by name, or the first
 * moment a condition holds. */
typedef struct {
  int is_cond;
  char event[SCN_ID_MAX]; /* when !is_cond: e.g. "leak", "surfaced" */
  scn_cond_t cond;        /* when is_cond */
} scn_ref_t;

typedef struct {
  char key[SCN_ID_MAX];
  double value;
} scn_param_t;

typedef struct {
  int has_at; /* 1: at `at`; 0: when `when` first holds */
  double at;  /* s */
  scn_cond_t when;
  scn_action_t action;
  int fault;                  /* index into bench_scenario_faults(), or -1 */
  char command[SCN_TEXT_MAX]; /* mission: extra hugctl-style arguments */
  unsigned n_params;
  scn_param_t params[SCN_MAX_PARAMS];
} scn_event_t;

typedef struct {
  char id[SCN_ID_MAX];
  char description[SCN_TEXT_MAX];
  scn_check_kind_t kind;
  int signal;              /* index into bench_scenario_signals(); -1 for time_between */
  double lo, hi;           /* band, in the column's unit (not time_between) */
  double within;           /* eventually: deadline from the window start, s */
  double t0, t1;           /* window, s (default: 0 .. duration) */
  scn_ref_t from, to;      /* time_between */
  double limit;            /* time_between: the longest accepted time, s */
  unsigned n_requirements; /* `requirements`: the ids this check covers, each one of the
                              scenario's requirements */
  char requirements[SCN_MAX_CHECK_REQS][SCN_ID_MAX];
} scn_check_t;

/* A check's result, filled by the runner. */
typedef struct {
  int evaluated; /* 0: the check never had the data it needs (no sample in
                    its window, from_event never happened) */
  int pass;
  int decided;                     /* the verdict is final (it cannot change any more) */
  double expected_lo, expected_hi; /* the band, or [0, limit] */
  double actual;                   /* value (or time) that decided */
  double when;                     /* s since the start; < 0 if never */
  /* max, min, always: the first sample out of the band (a max check's
   * `when` is its peak, which may come long after the band was left) */
  int has_first_out;
  double first_out_t, first_out_value;
} scn_verdict_t;

typedef struct {
  double depth, north, east; /* m, m/s, m/s */
} scn_current_t;

/* instruments.power_supply: the programmable supply that powers the board
 * under test (fixtures/instruments/README.md). */
typedef struct {
  int present;
  char description[SCN_PATH_MAX]; /* its description file, resolved against the scenario's folder */
  double voltage;                 /* V: the setpoint at the start (the output is switched on) */
  double current_limit;           /* A */
  double board_min;   /* V: below it the board under test is unpowered (0: only off is) */
  double read_period; /* s of simulated time between readings of voltage and current */
} scn_psu_t;

typedef struct {
  char id[SCN_ID_MAX];
  char title[SCN_TEXT_MAX];
  unsigned n_requirements;
  char requirements[SCN_MAX_REQS][SCN_ID_MAX];
  unsigned n_tags; /* `tags`: labels a suite selects by (--filter tag:NAME) */
  char tags[SCN_MAX_TAGS][SCN_ID_MAX];
  scn_expect_t expect;
  char vehicle[SCN_PATH_MAX]; /* resolved against the scenario's folder */
  double density;             /* kg/m^3 */
  int has_seabed;
  double seabed; /* m */
  unsigned n_current;
  scn_current_t current[SCN_MAX_CURRENT]; /* increasing depth */
  /* environment.water: a water profile (fixtures/ocean/README.md), resolved
   * against the scenario's folder, and its points; density is then the
   * profile's at the surface.  n_water 0: water of `density`. */
  char water[SCN_PATH_MAX];
  unsigned n_water;
  plant_water_point_t water_points[PLANT_MAX_WATER_POINTS];
  int start_over_ground;  /* initial.start: over_ground (1) or with_water (0, default) */
  double initial_depth;   /* m */
  double initial_ballast; /* m^3 */
  int has_shifter;
  double initial_shifter; /* m */
  scn_clock_t clock;
  double duration; /* s */
  int has_seed;
  long long seed;
  /* clock realtime: the optional `realtime` block (how far the loop may fall
   * behind; hug/bench_rt.h, bench_rt_judge) */
  int has_rt_overruns; /* realtime.max_overruns given */
  double rt_overruns;  /* a count, or (rt_overruns_percent) a percentage */
  int rt_overruns_percent;
  double rt_max_latency; /* s; 0: not given (the control period) */
  scn_ctrl_kind_t controller;
  scn_mission_t mission;      /* reference */
  char args[SCN_TEXT_MAX];    /* reference: extra hugctl arguments */
  char interface[SCN_ID_MAX]; /* external: CAN interface */
  scn_psu_t psu;
  unsigned n_events;
  scn_event_t events[SCN_MAX_EVENTS]; /* in file order */
  unsigned n_checks;
  scn_check_t checks[SCN_MAX_CHECKS];
} scn_scenario_t;

#ifdef __cplusplus
}
#endif

#endif
