/*
 * words.c - a campaign's small words: shell words for the commands that
 * reproduce its runs, the runs' seeds, and the names of dispersion kinds
 * and of errors.  See hug/bench_campaign.h.
 */
#include "hug/bench_campaign.h"

#include <string.h>

/* ======================================================================
 * Shell words, seeds
 * ====================================================================== */
int bench_campaign_shell_word(char *buf, size_t n, const char *word) {
  size_t k = strlen(buf), need = (k > 0) + 2;
  int safe = word[0] != '\0';
  for (const char *c = word; *c; c++) {
    if (!strchr("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-./=:,+@%^", *c))
      safe = 0;
    need += *c == '\'' ? 4 : 1;
  }
  if (safe) need -= 2;
  if (k + need >= n) return -1; /* never half a word */
  if (k > 0) buf[k++] = ' ';
  if (!safe) buf[k++] = '\'';
  for (const char *c = word; *c; c++) {
    if (*c == '\'' && !safe) {
      memcpy(buf + k, "'\\''", 4);
      k += 4;
    } else {
      buf[k++] = *c;
    }
  }
  if (!safe) buf[k++] = '\'';
  buf[k] = '\0';
  return 0;
}

long long bench_campaign_run_seed(uint64_t seed, unsigned i) {
  uint64_t z = seed + ((uint64_t)i + 1u) * 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return (long long)(z >> 33);
}

const char *bench_campaign_kind_name(bench_campaign_kind_t k) {
  switch (k) {
  case CAMP_GRID:
    return "grid";
  case CAMP_UNIFORM:
    return "uniform";
  case CAMP_NORMAL:
    return "normal";
  case CAMP_TRUNCNORMAL:
    return "truncnormal";
  default:
    return "?";
  }
}

const char *bench_campaign_strerror(int code) {
  switch (code) {
  case CAMP_OK:
    return "success";
  case CAMP_EINVAL:
    return "invalid argument";
  case CAMP_EIO:
    return "cannot read the campaign or a scenario";
  case CAMP_EPARSE:
    return "campaign file is not valid YAML";
  case CAMP_ESCHEMA:
    return "campaign file does not follow the format";
  case CAMP_ERANGE:
    return "a value outside its key's range in the campaign";
  case CAMP_EEMPTY:
    return "the campaign has no run";
  case CAMP_ENOMEM:
    return "out of memory loading the campaign";
  default:
    return "unknown campaign error";
  }
}
