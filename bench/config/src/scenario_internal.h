/* Inside the scenario loader (scenario.c: the file, its conversion and
 * the timeline; scenario_schema.c: its libcyaml schema; scenario_checks.c:
 * the checks and the conditions and events they name).  Private to
 * bench/config. */
#ifndef HUG_BENCH_CONFIG_SCENARIO_INTERNAL_H
#define HUG_BENCH_CONFIG_SCENARIO_INTERNAL_H

#include <cyaml/cyaml.h>

#include "hug/bench_scenario.h"
#include "hug/bench_unit.h"
#include "hug/bench_yaml.h"

#define PATH_MAX_ 128 /* longest key path accepted */

/* The raw form of a scenario file, as libcyaml loads it (bench_scenario_schema()). */
typedef struct {
  double value;
  char *unit;
} raw_q_t;

typedef struct {
  raw_q_t depth, north, east;
} raw_cur_t;

typedef struct {
  raw_q_t *density, *seabed;
  raw_cur_t *current;
  unsigned current_count;
  char *water;
} raw_env_t;

typedef struct {
  raw_q_t *depth, *ballast, *shifter;
  char *start;
} raw_init_t;

typedef struct {
  int kind, mission;
  char *args, *interface;
} raw_ctrl_t;

typedef struct {
  char *description;
  raw_q_t *voltage, *current_limit, *board_min_voltage, *read_period;
} raw_psu_t;

typedef struct {
  raw_psu_t *power_supply;
} raw_instr_t;

typedef struct {
  raw_q_t *at;
  char *when, *fault, *command;
  int action;
} raw_ev_t;

typedef struct {
  char *id, *description, *signal, *from_event, *to_event, *unit;
  int kind;
  double *band;
  unsigned band_count;
  char **window;
  unsigned window_count;
  raw_q_t *within, *limit;
  char **requirements;
  unsigned requirements_count;
} raw_check_t;

typedef struct {
  char *max_overruns;
  raw_q_t *max_latency;
} raw_rt_t;

typedef struct {
  char *format, *id, *title, *vehicle;
  char **requirements;
  unsigned requirements_count;
  char **tags;
  unsigned tags_count;
  int expect, clock;
  long long seed;
  raw_env_t environment;
  raw_init_t initial;
  raw_q_t *duration;
  raw_rt_t *realtime;
  raw_ctrl_t controller;
  raw_instr_t *instruments;
  raw_ev_t *timeline;
  unsigned timeline_count;
  raw_check_t *checks;
  unsigned checks_count;
} raw_t;

typedef struct {
  bench_yaml_doc_t y;        /* the file, its marks and message */
  const scn_psu_t *psu;      /* the scenario's power supply, once read */
  double psu_vmax, psu_imax; /* its rating (0: none given) */
  const char
      *vehicle_text; /* bench_scenario_load_text(): the vehicle document (NULL: read the file) */
  size_t vehicle_len;
} loader_t;

/* A message at the value of field (a path). */
#define fail_at(ld, code, field, ...)                                                              \
  bench_yaml_fail_at(&(ld)->y, code, field, BYAML_VALUE, __VA_ARGS__)

#define TRY(x)                                                                                     \
  do {                                                                                             \
    int rc_ = (x);                                                                                 \
    if (rc_ != SCN_OK) return rc_;                                                                 \
  } while (0)

/* The name of check kind k, as the file spells it. */
const char *bench_scenario_check_kind(int k);
/* A quantity of dimension dim at path -> SI (the units of hug/bench_unit.h). */
int bench_scenario_quantity(loader_t *ld, const char *path, const raw_q_t *q, bench_unit_dim_t dim,
                            double *si);
/* "SIGNAL OP VALUE" at field: its signal one the scenario's controller kind
 * (ck) can produce. */
int bench_scenario_cond(loader_t *ld, const char *field, const char *text, scn_ctrl_kind_t ck,
                        scn_cond_t *c);
/* checks[i] of r into s->checks[i], checked against the rest of s. */
int bench_scenario_check(loader_t *ld, const raw_t *r, unsigned i, scn_scenario_t *s);

#endif
