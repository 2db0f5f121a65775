/*
 * hug/bench_scenario.h - scenario files (fixtures/scenarios/README.md).
 *
 * bench_scenario_load() reads one scenario file (YAML, schema-checked with libcyaml),
 * converts its quantities to SI and checks that every part of it can be
 * run and every check can be evaluated.  It does not run anything: the
 * runner that executes a scenario_t comes later.
 *
 * Errors are negative SCN_E* codes; the message in err is one line,
 * "FILE:LINE:COL: field 'checks[2].signal': unknown signal 'depht_m' (did you
 * mean 'depth_m'?)".  On error *out is left unchanged.
 */
#ifndef HUG_BENCH_SCENARIO_H
#define HUG_BENCH_SCENARIO_H

#include <stddef.h>

#include "hug/scn_model.h"

#ifdef __cplusplus
extern "C" {
#endif

enum {
  SCN_OK = 0,
  SCN_EINVAL = -1,   /* NULL argument */
  SCN_EIO = -2,      /* the scenario or its vehicle file cannot be read */
  SCN_EPARSE = -3,   /* not valid YAML */
  SCN_ESCHEMA = -4,  /* unknown key, missing field, wrong type, bad name */
  SCN_ERANGE = -5,   /* a value out of its range, a limit exceeded, band lo > hi */
  SCN_EUNIT = -6,    /* a unit not accepted for the field */
  SCN_ESIGNAL = -7,  /* a signal, event or fault that does not exist */
  SCN_ECHECK = -8,   /* a check that can never be evaluated or lacks a part */
  SCN_ENOMEM = -9,   /* out of memory */
  SCN_EVEHICLE = -10 /* the vehicle file exists but does not load */
};

/* The name of an action in the file ("fault_on", ..., "brownout"); "?"
 * when out of range.  Static strings. */
const char *bench_scenario_action_name(int action);

/* Loads path into *out.  Returns SCN_OK or an SCN_E* code with a one-line
 * message in err (may be NULL).  Allocates while loading, frees before it
 * returns; blocks on file reads (the scenario and its vehicle file, which
 * it loads to check the initial state against).  *out unchanged on error. */
int bench_scenario_load(const char *path, scn_scenario_t *out, char *err, size_t errlen);

/* As bench_scenario_load(), from the len bytes at text instead of the file: path
 * still names the file in messages and is what the relative paths in it
 * (the vehicle, ...) are resolved against.  vehicle_text (may be NULL: the
 * vehicle file the scenario names is read) is the vehicle document the
 * initial state is checked against, as if it were that file.  The same
 * errors, checks and allocation as bench_scenario_load(); text NULL reads path. */
int bench_scenario_load_text(const char *path, const char *text, size_t len,
                             const char *vehicle_text, size_t vehicle_len, scn_scenario_t *out,
                             char *err, size_t errlen);

/* A mission action's command ("--heading DEG --depth M --angle DEG",
 * "--surface", "--resume") into the MISSION_CMD signal values v[], which has
 * CANIO_MAX_SIGNALS entries.  0, or -1 with the reason (without the field's
 * name) in err.  No allocation, no global state. */
int bench_scenario_mission_parse(const char *text, double *v, char *err, size_t errlen);

/* 1 when s is an identifier: letters, digits, '-', '_' and '.', not
 * empty and not starting with '.' or '-' (so never ".", "..", a hidden
 * file or an option: an id names a folder of the run's record and appears
 * on command lines).  The rule of every id, tag and name in a scenario,
 * and of a campaign's id.  No allocation. */
int bench_scenario_is_ident(const char *s);
#define SCN_IDENT_RULE "letters, digits, '-', '_', '.'; not starting with '.' or '-'"

/* Static text for an SCN_E* code. */
const char *bench_scenario_strerror(int code);

/* The telemetry signals and the fault names; static tables. */
const scn_signal_t *bench_scenario_signals(size_t *count);
const char *const *bench_scenario_faults(size_t *count);
/* Index of a signal by name, or -1. */
int bench_scenario_signal_find(const char *name);

#ifdef __cplusplus
}
#endif

#endif
