/* The libcyaml schemas of the scenario and vehicle files, for set.c, which
 * walks them to check a key path before it edits a document.  Private to
 * bench/config. */
#ifndef HUG_BENCH_CONFIG_SCHEMAS_H
#define HUG_BENCH_CONFIG_SCHEMAS_H

#include <stddef.h>

#include <cyaml/cyaml.h>

const cyaml_schema_value_t *bench_vehicle_schema(void);
const cyaml_schema_value_t *bench_scenario_schema(void);

/* The range of a timeline parameter: of `set` (fault NULL) or of a fault's
 * (by name).  1 when known (lo/hi, open bounds, the unit shown after a
 * number: " m/s"), 0 when the parameter has no range in the table. */
int bench_scenario_param_range(const char *fault, const char *key, double *lo, double *hi,
                               int *lo_open, int *hi_open, const char **unit);

#endif
