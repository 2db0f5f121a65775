/* Fuzz target: the campaign loader (bench_campaign_load: the campaign schema, its
 * id, seed and samples, the scenarios it names, every parameter against
 * every scenario, the count and expansion of the runs, the loads of the
 * grid values and of each scenario's first and last run).  Oracles: no
 * crash or sanitizer report; an error has a message and leaves the
 * campaign empty; a campaign that loads has an identifier for an id, at
 * most CAMP_MAX_RUNS runs, scenarios x grid points x samples of them,
 * unique run ids in expansion order, every value without a control
 * character, and a reproduce command for every run. */
#include "fuzz_file.h"

#include "hug/bench_campaign.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static int by_id(const void *a, const void *b) {
  return strcmp((*(const bench_campaign_run_t *const *)a)->id,
                (*(const bench_campaign_run_t *const *)b)->id);
}

static int clean(const char *s) {
  for (; *s; s++)
    if ((unsigned char)*s < 0x20 || *s == 0x7f) return 0;
  return 1;
}

static void check(const char *path) {
  char err[2048];
  static bench_campaign_t c;
  static char cmd[CAMP_CMD_MAX];
  err[0] = '\0';
  int rc = bench_campaign_load(path, &c, err, sizeof err);
  if (rc != CAMP_OK) {
    if (err[0] == '\0' || c.n_runs != 0 || c.runs != NULL || c.scenarios != NULL) abort();
    return;
  }
  const char *id = c.id;
  if (id[0] == '\0' || id[0] == '.' || id[0] == '-' ||
      strspn(id, "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_.-") != strlen(id))
    abort();
  unsigned long long points = 1;
  for (unsigned p = 0; p < c.n_params; p++)
    if (c.params[p].kind == CAMP_GRID) points *= c.params[p].n_values;
  if (c.n_runs == 0 || c.n_runs > CAMP_MAX_RUNS || c.samples == 0 ||
      c.n_runs != (unsigned long long)c.n_scenarios * points * c.samples)
    abort();
  const bench_campaign_run_t **ord = malloc(c.n_runs * sizeof *ord);
  if (ord == NULL) abort();
  for (unsigned i = 0; i < c.n_runs; i++) {
    const bench_campaign_run_t *r = &c.runs[i];
    ord[i] = r;
    if (r->index != i || r->scenario >= c.n_scenarios || r->seed < 0 || r->n_sets != c.n_params)
      abort();
    for (unsigned p = 0; p < c.n_params; p++)
      if (r->value[p] == NULL || r->value[p][0] == '\0' || !clean(r->value[p])) abort();
    if (bench_campaign_run_command(&c, i, cmd, sizeof cmd) != CAMP_OK || !clean(cmd)) abort();
  }
  qsort(ord, c.n_runs, sizeof *ord, by_id);
  for (unsigned i = 1; i < c.n_runs; i++)
    if (strcmp(ord[i - 1]->id, ord[i]->id) == 0) abort();
  free(ord);
  bench_campaign_free(&c);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  return fuzz_with_file(data, size, check);
}
