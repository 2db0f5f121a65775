/*
 * hug/bench_set.h - scenario and vehicle parameters set from outside their
 * files (`hugbench test --set KEY=VALUE`, a campaign's dispersions).
 *
 * A set is an edit of the file's YAML document, not of the loaded struct:
 * bench_set_open() reads the scenario file and the vehicle file it names,
 * bench_set_apply() changes one value in one of the two documents, and
 * bench_set_load() runs the scenario loader (bench_scenario_load_text(), with the edited
 * vehicle) over the result.  So a set value is checked by the loaders
 * exactly as a value written in the file (ranges, units, cross checks) and
 * the loaded scenario and vehicle are those of a file with that value in
 * it.  Keys (fixtures/scenarios/SETTING.md):
 *
 *   environment.density            a field: the dotted path of the YAML keys
 *   environment.current[0].north   a list entry by its index (from 0) ...
 *   checks[max-depth].band[1]      ... or by its id (checks), name or fault
 *   timeline[leak].at              (timeline entries: by their fault)
 *   timeline[2].params.bias_deg_s
 *   vehicle.hull_hydrodynamics.cd_axial   the vehicle file's fields
 *   vehicle.masses.fixed.position[2]      one entry of a vector quantity
 *
 * Values: a number ("1000"), a number with a unit ("0.3 kn", "120m"), a
 * multiplier of the value in the file ("*1.2"), text for text fields, a
 * list "[0, 210]" for a whole list.  A quantity set without a unit keeps
 * the file's unit; one the file lacks (an optional field) needs a unit.
 *
 * Loading only: nothing here is for the real-time path.  All functions
 * allocate (the documents' text) and block on the two file reads of
 * bench_set_open(); a bench_set_t belongs to one thread at a time.  Errors
 * are negative SCN_E* codes (hug/bench_scenario.h) with a one-line message
 * in err (may be NULL); on error the documents are unchanged.
 */
#ifndef HUG_BENCH_SET_H
#define HUG_BENCH_SET_H

#include <stddef.h>

#include "hug/bench_scenario.h"

#ifdef __cplusplus
extern "C" {
#endif

#define SCN_SET_KEY_MAX 160 /* a key, incl. NUL */
#define SCN_SET_VALUE_MAX SCN_TEXT_MAX

typedef struct scn_set bench_set_t;

/* What a key holds. */
typedef enum {
  SCN_KEY_QUANTITY = 0, /* {value, unit}: a number in a unit */
  SCN_KEY_NUMBER,       /* a plain number (check bands, timeline params) */
  SCN_KEY_INTEGER,      /* an integer (seed) */
  SCN_KEY_TEXT,         /* text (controller.args, a condition, a signal) */
  SCN_KEY_ENUM,         /* one of a list of names (clock, controller.kind) */
  SCN_KEY_LIST          /* a list, set whole as "[a, b]" (band, window, tags) */
} scn_key_kind_t;

typedef struct {
  scn_key_kind_t kind;
  int in_vehicle;                /* 1: a field of the vehicle file */
  int present;                   /* 1: the document has it (else it would be added) */
  char value[SCN_SET_VALUE_MAX]; /* its text in the document ("" when absent or not a scalar) */
  char unit[16];                 /* QUANTITY: the unit in the document ("" when absent) */
  const char *si_unit;  /* QUANTITY: the unit of lo, hi and bench_set_apply_num() ("m", "m/s") */
  int has_range;        /* 1: lo .. hi below are the loader's range for one value */
  double lo, hi;        /* SI for a quantity; the field's own unit for a number */
  int lo_open, hi_open; /* 1: that bound itself is outside */
  char canon[SCN_SET_KEY_MAX]; /* the field's one spelling: list entries by index, a
                                  quantity's ".value" left out, "vehicle." kept
                                  ("checks[0].band[1]", "environment.density") */
} scn_key_info_t;

/* Reads the scenario file at path and the vehicle file it names, and
 * checks that they load (bench_scenario_load()).  *out is a new set (bench_set_close()
 * frees it), or NULL on error. */
int bench_set_open(const char *path, bench_set_t **out, char *err, size_t errlen);
void bench_set_close(bench_set_t *s);
/* A new set with s's documents as they are now (no file is read): for
 * trying values one after another from the same start.  *out is NULL on
 * error (SCN_ENOMEM). */
int bench_set_copy(const bench_set_t *s, bench_set_t **out, char *err, size_t errlen);

/* Sets key to value (the text forms above) in its document.  Checks the
 * key against the file formats (an unknown one: SCN_ESCHEMA with "did you
 * mean"; a list entry that is not there: SCN_ERANGE) and the value's form
 * (not a number where one belongs, a multiplier of a value the file does
 * not have, a quantity added without a unit: SCN_ESCHEMA); ranges and
 * units are the loader's, checked by bench_set_load().  The value is taken
 * without blanks around it; a key or value that is not UTF-8 is
 * SCN_ESCHEMA, naming the byte.  The message names neither the key nor
 * the value (the caller's: "--set KEY=VALUE: ..."). */
int bench_set_apply(bench_set_t *s, const char *key, const char *value, char *err, size_t errlen);

/* bench_set_apply() of a number: in SI for a quantity (written with its SI
 * unit, si_unit of bench_set_key()), as it is for a number or an integer.
 * Written with 17 significant digits: the loader reads the same double. */
int bench_set_apply_num(bench_set_t *s, const char *key, double value, char *err, size_t errlen);

/* What key is and the loader's range of its value (for dispersions).
 * SCN_OK, or the errors of bench_set_apply() for a bad key.  No change. */
int bench_set_key(const bench_set_t *s, const char *key, scn_key_info_t *info, char *err,
                  size_t errlen);

/* 1 when the keys of canonical spellings a and b (scn_key_info_t.canon)
 * set the same value: equal, or one is a field or entry inside the other
 * ("checks[0].band" and "checks[0].band[1]", "environment.density" and
 * "environment.density.unit").  Two such sets of one run are refused by
 * their callers (only the last would be applied).  No allocation. */
int bench_set_same_field(const char *a, const char *b);

/* Loads the edited scenario with the edited vehicle into *out: bench_scenario_load()'s
 * checks and errors (its message: "FILE:LINE:COL: field 'F': ..."; the
 * line and column are those of the edited document). */
int bench_set_load(const bench_set_t *s, scn_scenario_t *out, char *err, size_t errlen);

/* The vehicle document as edited, its length in *len; NULL when no
 * vehicle field was set (the file is used as it is).  Valid until the next
 * call on s.  The text the run must use (written as the run's vehicle.yaml). */
const char *bench_set_vehicle_text(const bench_set_t *s, size_t *len);

/* Splits "KEY=VALUE" (at the first '='; spaces around either kept) into
 * key and value.  0, or -1 when there is no '=' or the key is empty or too
 * long (the reason in err). */
int bench_set_split(const char *arg, char *key, size_t keylen, char *value, size_t valuelen,
                    char *err, size_t errlen);

#ifdef __cplusplus
}
#endif

#endif
