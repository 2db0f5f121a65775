/* Fuzz target: --set (bench_set_split, bench_set_apply: the key walked down
 * the YAML document beside the schema, the value written into it, the
 * document emitted again; bench_set_load over the result).  The input is up
 * to 8 lines of KEY=VALUE, applied in order to tests/set/short.yaml.
 * Oracles: no crash, hang or sanitizer report; a refused set has a message
 * and leaves the documents as they were; a set that was taken leaves a
 * document that still parses (no value can break the YAML: the loader's
 * error is never a syntax error) and a text set to the title reads back as
 * given. */
#include "fuzz_file.h"

#include "hug/bench_set.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static bench_set_t *g_base;

static void check_title(const char *value, const scn_scenario_t *s) {
  const char *v = value;
  size_t n = strlen(v);
  while (*v == ' ' || *v == '\t')
    v++, n--;
  while (n > 0 && (v[n - 1] == ' ' || v[n - 1] == '\t'))
    n--;
  if (strlen(s->title) != n || memcmp(s->title, v, n) != 0) abort();
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  char err[1024], key[SCN_SET_KEY_MAX], value[SCN_SET_VALUE_MAX],
      line[SCN_SET_KEY_MAX + SCN_SET_VALUE_MAX];
  static scn_scenario_t sc;
  if (g_base == NULL &&
      bench_set_open(HUG_SOURCE_DIR "/tests/set/short.yaml", &g_base, err, sizeof err) != SCN_OK)
    abort();
  bench_set_t *s = NULL;
  if (bench_set_copy(g_base, &s, err, sizeof err) != SCN_OK) return 0;
  size_t at = 0;
  int title_set = 0;
  char title[SCN_SET_VALUE_MAX] = "";
  for (int k = 0; k < 8 && at < size; k++) {
    size_t e = at;
    while (e < size && data[e] != '\n')
      e++;
    size_t n = e - at < sizeof line - 1 ? e - at : sizeof line - 1;
    memcpy(line, data + at, n);
    line[n] = '\0';
    at = e + 1;
    if (bench_set_split(line, key, sizeof key, value, sizeof value, err, sizeof err) != 0) continue;
    err[0] = '\0';
    int rc = bench_set_apply(s, key, value, err, sizeof err);
    if (rc != SCN_OK) {
      if (err[0] == '\0') abort();
      continue;
    }
    if (strcmp(key, "title") == 0) {
      title_set = 1;
      snprintf(title, sizeof title, "%s", value);
    }
  }
  err[0] = '\0';
  int rc = bench_set_load(s, &sc, err, sizeof err);
  if (rc == SCN_EPARSE) abort(); /* a set broke the document */
  if (rc != SCN_OK && err[0] == '\0') abort();
  if (rc == SCN_OK && title_set) check_title(title, &sc);
  bench_set_close(s);
  return 0;
}
