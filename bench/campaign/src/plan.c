/*
 * plan.c - a campaign's folder besides its runs: campaign.plan and the
 * hashes of its inputs, todo, shards, campaign.sbatch
 * (hug/bench_camp_plan.h).
 */
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "hug/bench_camp_plan.h"
#include "hug/bench_version.h"
#include "hug/rpt_files.h"
#include "hug/bench_input.h"
#include "hug/bench_scenario.h"

const char *bench_campaign_version(void) {
  static char v[96];
  if (!v[0])
    snprintf(v, sizeof v, "hugbench %s (%s)", bench_version_number(), bench_version_revision());
  return v;
}

static void say(char *err, size_t errlen, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
static void say(char *err, size_t errlen, const char *fmt, ...) {
  va_list ap;
  if (err == NULL || errlen == 0) return;
  va_start(ap, fmt);
  vsnprintf(err, errlen, fmt, ap);
  va_end(ap);
}

int bench_campaign_path(char *buf, size_t n, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  int k = vsnprintf(buf, n, fmt, ap);
  va_end(ap);
  if (k < 0 || (size_t)k >= n) {
    if (n > 0) buf[0] = '\0';
    errno = ENAMETOOLONG;
    return -1;
  }
  return 0;
}

int bench_campaign_write_file(const char *dir, const char *name, const void *data, size_t len) {
  char path[PATH_MAX];
  rpt_out_t o;
  if (bench_campaign_path(path, sizeof path, "%s/%s", dir, name) != 0) return -1;
  if (rpt_out_open(&o, path, NULL, 0) != 0) return -1;
  if (fwrite(data, 1, len, o.f) != len) {
    int e = errno;
    rpt_out_abort(&o);
    errno = e;
    return -1;
  }
  return rpt_out_commit(&o, NULL, 0) == 0 ? 0 : -1;
}

/* ======================================================================
 * Hashes of the inputs
 * ====================================================================== */
/* FNV-1a (64 bit) of the file at path, read as an input is: 0, or -1 with
 * why (the path not included) in why. */
static int hash_file(const char *path, uint64_t *h, char *why, size_t wlen) {
  int fd = bench_input_open(path, CAMP_PLAN_INPUT_MAX, NULL, why, wlen);
  unsigned char buf[65536];
  ssize_t n;
  *h = 0xcbf29ce484222325ull;
  if (fd < 0) return -1;
  while ((n = read(fd, buf, sizeof buf)) != 0) {
    if (n < 0) {
      if (errno == EINTR) continue;
      snprintf(why, wlen, "cannot read: %s", strerror(errno));
      close(fd);
      return -1;
    }
    for (ssize_t i = 0; i < n; i++)
      *h = (*h ^ buf[i]) * 0x100000001b3ull;
  }
  close(fd);
  return 0;
}

typedef struct {
  char kind[16];
  char path[PATH_MAX];
  char hash[32]; /* "fnv1a64:%016llx" */
} input_t;

typedef struct {
  input_t *v;
  unsigned n, cap;
} inputs_t;

static int input_add(inputs_t *l, const char *kind, const char *path) {
  for (unsigned i = 0; i < l->n; i++)
    if (!strcmp(l->v[i].kind, kind) && !strcmp(l->v[i].path, path)) return 0;
  if (l->n == l->cap) {
    unsigned cap = l->cap ? 2 * l->cap : 64;
    input_t *v = realloc(l->v, cap * sizeof *v);
    if (v == NULL) return -1;
    l->v = v, l->cap = cap;
  }
  input_t *e = &l->v[l->n];
  memset(e, 0, sizeof *e);
  if (bench_campaign_path(e->kind, sizeof e->kind, "%s", kind) != 0 ||
      bench_campaign_path(e->path, sizeof e->path, "%s", path) != 0)
    return -1;
  l->n++;
  return 0;
}

static int by_name(const void *a, const void *b) {
  return strcmp(*(char *const *)a, *(char *const *)b);
}

/* Every regular file of the folder dir (sorted by name) as inputs of kind. */
static int add_folder(inputs_t *l, const char *kind, const char *dir) {
  DIR *d = opendir(dir);
  if (d == NULL) return errno == ENOENT ? 0 : -1;
  char **names = NULL, p[PATH_MAX];
  size_t n = 0, cap = 0;
  int rc = 0;
  struct dirent *e;
  struct stat st;
  while (rc == 0 && (e = readdir(d)) != NULL) {
    if (e->d_name[0] == '.') continue; /* ., .., the lock */
    if (bench_campaign_path(p, sizeof p, "%s/%s", dir, e->d_name) != 0)
      rc = -1;
    else if (lstat(p, &st) != 0 || !S_ISREG(st.st_mode))
      continue;
    if (rc == 0 && n == cap) {
      char **v = realloc(names, (cap = cap ? 2 * cap : 16) * sizeof *v);
      if (v == NULL)
        rc = -1;
      else
        names = v;
    }
    if (rc == 0 && (names[n] = strdup(e->d_name)) != NULL)
      n++;
    else
      rc = -1;
  }
  closedir(d);
  if (n) qsort(names, n, sizeof *names, by_name);
  for (size_t i = 0; i < n; i++) {
    if (rc == 0 && (bench_campaign_path(p, sizeof p, "%s/%s", dir, names[i]) != 0 ||
                    input_add(l, kind, p) != 0))
      rc = -1;
    free(names[i]);
  }
  free(names);
  return rc;
}

/* A file a grid value names, as the scenario loader resolves it: against
 * the scenario's folder unless absolute. */
static int add_relative(inputs_t *l, const char *kind, const char *scenario, const char *value) {
  char p[PATH_MAX];
  const char *slash = strrchr(scenario, '/');
  if (value[0] == '/' || slash == NULL) return input_add(l, kind, value);
  if (bench_campaign_path(p, sizeof p, "%.*s/%s", (int)(slash - scenario), scenario, value) != 0)
    return -1;
  return input_add(l, kind, p);
}

/* The inputs of campaign c (unhashed), in a fixed order. */
static int inputs_of(const bench_campaign_t *c, inputs_t *l, char *err, size_t errlen) {
  char why[1024], p[PATH_MAX];
  scn_scenario_t *s = malloc(sizeof *s);
  if (s == NULL || input_add(l, "campaign", c->file) != 0) {
    free(s);
    say(err, errlen, "out of memory");
    return CAMP_PLAN_EIO;
  }
  for (unsigned i = 0; i < c->n_scenarios; i++) {
    const bench_campaign_scenario_t *sc = &c->scenarios[i];
    if (bench_scenario_load(sc->path, s, why, sizeof why) != SCN_OK) {
      say(err, errlen, "%s", why);
      free(s);
      return CAMP_PLAN_EINPUT;
    }
    int rc = input_add(l, "scenario", sc->path) | input_add(l, "vehicle", s->vehicle);
    if (s->water[0]) rc |= input_add(l, "water", s->water);
    if (s->psu.present) rc |= input_add(l, "psu", s->psu.description);
    for (unsigned k = 0; k < c->n_params; k++) {
      const bench_campaign_param_t *cp = &c->params[k];
      const char *kind = !strcmp(cp->key, "environment.water")                      ? "water"
                         : !strcmp(cp->key, "instruments.power_supply.description") ? "psu"
                                                                                    : NULL;
      for (unsigned v = 0; kind && cp->kind == CAMP_GRID && v < cp->n_values; v++)
        rc |= add_relative(l, kind, sc->path, cp->values[v]);
    }
    if (c->baseline[0]) {
      if (bench_campaign_path(p, sizeof p, "%s/%s", c->baseline, sc->id) != 0)
        rc = -1;
      else
        rc |= add_folder(l, "baseline", p);
    }
    if (rc != 0) {
      say(err, errlen, "%s: the inputs of the scenario cannot be listed: %s", sc->path,
          strerror(errno));
      free(s);
      return CAMP_PLAN_EIO;
    }
  }
  free(s);
  return CAMP_PLAN_OK;
}

static int hash_inputs(inputs_t *l, char *err, size_t errlen) {
  char why[256];
  for (unsigned i = 0; i < l->n; i++) {
    uint64_t h;
    if (hash_file(l->v[i].path, &h, why, sizeof why) != 0) {
      say(err, errlen, "%s %s: %s", l->v[i].kind, l->v[i].path, why);
      return CAMP_PLAN_EINPUT;
    }
    snprintf(l->v[i].hash, sizeof l->v[i].hash, "fnv1a64:%016llx", (unsigned long long)h);
  }
  return CAMP_PLAN_OK;
}

/* ======================================================================
 * campaign.plan: one field a line, "NAME VALUE"; values encoded so that
 * no byte can break a line (\\ and \xHH for a control character)
 * ====================================================================== */
static void put_value(FILE *f, const char *s) {
  for (const unsigned char *p = (const unsigned char *)s; *p; p++) {
    if (*p == '\\')
      fputs("\\\\", f);
    else if (*p < 0x20 || *p == 0x7f)
      fprintf(f, "\\x%02x", *p);
    else
      fputc(*p, f);
  }
}

static int hexval(int ch) {
  if (ch >= '0' && ch <= '9') return ch - '0';
  if (ch >= 'a' && ch <= 'f') return ch - 'a' + 10;
  if (ch >= 'A' && ch <= 'F') return ch - 'A' + 10;
  return -1;
}

/* The value s (encoded) into out (n bytes): 0, or -1 (malformed, too long). */
static int get_value(const char *s, char *out, size_t n) {
  size_t k = 0;
  for (; *s; s++) {
    int ch = (unsigned char)*s;
    if (ch == '\\') {
      if (s[1] == '\\')
        ch = '\\', s++;
      else if (s[1] == 'x' && hexval(s[2]) >= 0 && hexval(s[3]) >= 0)
        ch = hexval(s[2]) * 16 + hexval(s[3]), s += 3;
      else
        return -1;
    }
    if (ch == 0 || k + 1 >= n) return -1;
    out[k++] = (char)ch;
  }
  out[k] = '\0';
  return 0;
}

int bench_campaign_plan_write(const char *dir, const bench_campaign_t *c, const char *runner,
                              char *err, size_t errlen) {
  char cwd[PATH_MAX], *text = NULL;
  size_t len = 0;
  inputs_t l = {NULL, 0, 0};
  if (getcwd(cwd, sizeof cwd) == NULL) {
    say(err, errlen, "the working directory: %s", strerror(errno));
    return CAMP_PLAN_EIO;
  }
  int rc = inputs_of(c, &l, err, errlen);
  if (rc == CAMP_PLAN_OK) rc = hash_inputs(&l, err, errlen);
  FILE *f = rc == CAMP_PLAN_OK ? open_memstream(&text, &len) : NULL;
  if (rc == CAMP_PLAN_OK && f == NULL) rc = CAMP_PLAN_EIO;
  if (f) {
    fputs("file ", f), put_value(f, c->file);
    fprintf(f, "\nhash %s\ncwd ", l.v[0].hash), put_value(f, cwd);
    fputs("\nrunner ", f), put_value(f, runner);
    if (c->baseline[0]) fputs("\nbaseline ", f), put_value(f, c->baseline);
    fputs("\nversion ", f), put_value(f, bench_campaign_version());
    for (unsigned i = 0; i < l.n; i++) {
      fprintf(f, "\ninput %s %s ", l.v[i].kind, l.v[i].hash);
      put_value(f, l.v[i].path);
    }
    fputc('\n', f);
    if (fclose(f) != 0) rc = CAMP_PLAN_EIO;
  }
  if (rc == CAMP_PLAN_OK && bench_campaign_write_file(dir, "campaign.plan", text, len) != 0) {
    say(err, errlen, "%s/campaign.plan: cannot write: %s", dir, strerror(errno));
    rc = CAMP_PLAN_EIO;
  }
  free(text);
  free(l.v);
  return rc;
}

/* Reads a whole file of dir (at most CAMP_PLAN_FILE_MAX bytes) as a string. */
static char *slurp(const char *dir, const char *name, char *err, size_t errlen) {
  char p[PATH_MAX], why[256];
  if (bench_campaign_path(p, sizeof p, "%s/%s", dir, name) != 0) {
    say(err, errlen, "%s/%s: the path is too long", dir, name);
    return NULL;
  }
  FILE *f = bench_input_fopen(p, CAMP_PLAN_FILE_MAX, NULL, why, sizeof why);
  if (f == NULL) {
    say(err, errlen, "%s: %s", p, why);
    return NULL;
  }
  char *text = NULL;
  size_t len = 0;
  FILE *m = open_memstream(&text, &len);
  char buf[65536];
  size_t n;
  while (m && (n = fread(buf, 1, sizeof buf, f)) > 0)
    fwrite(buf, 1, n, m);
  int bad = ferror(f);
  fclose(f);
  if (m == NULL || fclose(m) != 0 || bad || memchr(text, '\0', len) != NULL) {
    say(err, errlen, "%s: cannot read%s", p, bad ? "" : " (not text)");
    free(text);
    return NULL;
  }
  return text;
}

typedef struct {
  char file[PATH_MAX], hash[64], cwd[PATH_MAX], runner[PATH_MAX], baseline[PATH_MAX], version[256];
  inputs_t in;
} plan_t;

static int parse_plan(const char *dir, char *text, plan_t *pl, char *err, size_t errlen) {
  unsigned line = 0;
  for (char *s = text, *nl; *s; s = nl + 1) {
    nl = strchr(s, '\n');
    if (nl == NULL)
      nl = s + strlen(s) - 1; /* the last line without its newline */
    else
      *nl = '\0';
    line++;
    char *sp = strchr(s, ' ');
    int ok = sp != NULL;
    if (!ok) {
    } else if (!strncmp(s, "file ", 5))
      ok = get_value(sp + 1, pl->file, sizeof pl->file) == 0;
    else if (!strncmp(s, "hash ", 5))
      ok = get_value(sp + 1, pl->hash, sizeof pl->hash) == 0;
    else if (!strncmp(s, "cwd ", 4))
      ok = get_value(sp + 1, pl->cwd, sizeof pl->cwd) == 0;
    else if (!strncmp(s, "runner ", 7))
      ok = get_value(sp + 1, pl->runner, sizeof pl->runner) == 0;
    else if (!strncmp(s, "baseline ", 9))
      ok = get_value(sp + 1, pl->baseline, sizeof pl->baseline) == 0;
    else if (!strncmp(s, "version ", 8))
      ok = get_value(sp + 1, pl->version, sizeof pl->version) == 0;
    else if (!strncmp(s, "input ", 6)) {
      /* "input KIND HASH PATH", one blank between (a path may start with one) */
      char *kind = sp + 1, *hash = strchr(kind, ' '), *path = hash ? strchr(hash + 1, ' ') : NULL;
      char p[PATH_MAX];
      ok = path != NULL && hash - kind < 16 && path - hash - 1 < 32;
      if (ok) *hash++ = '\0', *path++ = '\0';
      ok = ok && get_value(path, p, sizeof p) == 0 && input_add(&pl->in, kind, p) == 0;
      if (ok) snprintf(pl->in.v[pl->in.n - 1].hash, sizeof pl->in.v[0].hash, "%s", hash);
    } else
      ok = 0;
    if (!ok) {
      say(err, errlen, "%s/campaign.plan:%u: not a line of a plan", dir, line);
      return CAMP_PLAN_EINPUT;
    }
  }
  if (!pl->file[0] || !pl->cwd[0]) {
    say(err, errlen, "%s/campaign.plan: no campaign file or working directory in it", dir);
    return CAMP_PLAN_EINPUT;
  }
  return CAMP_PLAN_OK;
}

/* Every recorded input whose hash is not the file's now, named in err. */
static int check_hashes(const char *dir, const plan_t *pl, char *err, size_t errlen) {
  size_t k = 0;
  unsigned changed = 0;
  char why[256];
  for (unsigned i = 0; i < pl->in.n; i++) {
    const input_t *e = &pl->in.v[i];
    uint64_t h;
    char now[40];
    if (hash_file(e->path, &h, why, sizeof why) == 0)
      snprintf(now, sizeof now, "fnv1a64:%016llx", (unsigned long long)h);
    else
      snprintf(now, sizeof now, "unreadable");
    if (!strcmp(now, e->hash)) continue;
    if (err == NULL || errlen == 0) return CAMP_PLAN_ECHANGED;
    if (changed++ == 0)
      k += (size_t)snprintf(err + k, errlen - k, "%s changed since %s was planned:", "inputs", dir);
    if (k < errlen)
      k += (size_t)snprintf(err + k, errlen - k, "%s %s %s (%s, now %s)", changed > 1 ? ";" : "",
                            e->kind, e->path, e->hash, now);
  }
  return changed ? CAMP_PLAN_ECHANGED : CAMP_PLAN_OK;
}

/* The inputs c has now against those recorded (a scenario added to a
 * folder, a file the campaign no longer uses). */
static int check_set(const char *dir, const bench_campaign_t *c, const plan_t *pl, char *err,
                     size_t errlen) {
  inputs_t now = {NULL, 0, 0};
  int rc = inputs_of(c, &now, err, errlen);
  for (unsigned i = 0; rc == CAMP_PLAN_OK && i < now.n; i++) {
    unsigned j = 0;
    while (j < pl->in.n &&
           (strcmp(now.v[i].kind, pl->in.v[j].kind) || strcmp(now.v[i].path, pl->in.v[j].path)))
      j++;
    if (j == pl->in.n) {
      say(err, errlen, "inputs changed since %s was planned: %s %s is new", dir, now.v[i].kind,
          now.v[i].path);
      rc = CAMP_PLAN_ECHANGED;
    }
  }
  if (rc == CAMP_PLAN_OK && now.n != pl->in.n) {
    say(err, errlen, "inputs changed since %s was planned: %u inputs then, %u now", dir, pl->in.n,
        now.n);
    rc = CAMP_PLAN_ECHANGED;
  }
  free(now.v);
  return rc;
}

int bench_campaign_plan_open(const char *dir, bench_campaign_t *c, char *runner, size_t rlen,
                             char *err, size_t errlen) {
  static const char tail[] = " (not a campaign's folder: see campaign run)";
  char why[2048];
  memset(c, 0, sizeof *c);
  char *text = slurp(dir, "campaign.plan", why, sizeof why);
  if (text == NULL) {
    say(err, errlen, "%s%s", why, tail);
    return CAMP_PLAN_EINPUT;
  }
  plan_t *pl = calloc(1, sizeof *pl);
  int rc = pl ? parse_plan(dir, text, pl, err, errlen) : CAMP_PLAN_EIO;
  free(text);
  if (rc == CAMP_PLAN_OK && chdir(pl->cwd) != 0) {
    say(err, errlen, "%s/campaign.plan: working directory %s: %s", dir, pl->cwd, strerror(errno));
    rc = CAMP_PLAN_EINPUT;
  }
  if (rc == CAMP_PLAN_OK && strcmp(pl->version, bench_campaign_version()) != 0) {
    say(err, errlen, "%s was planned by %s, this is %s: run the campaign again (another --out)",
        dir, pl->version[0] ? pl->version : "an older hugbench", bench_campaign_version());
    rc = CAMP_PLAN_ECHANGED;
  }
  if (rc == CAMP_PLAN_OK) rc = check_hashes(dir, pl, err, errlen);
  if (rc == CAMP_PLAN_OK && bench_campaign_load(pl->file, c, why, sizeof why) != CAMP_OK) {
    say(err, errlen, "%s", why);
    rc = CAMP_PLAN_EINPUT;
  }
  if (rc == CAMP_PLAN_OK &&
      bench_campaign_path(c->baseline, sizeof c->baseline, "%s", pl->baseline) != 0) {
    say(err, errlen, "%s/campaign.plan: the baseline's path is too long", dir);
    rc = CAMP_PLAN_EINPUT;
  }
  if (rc == CAMP_PLAN_OK) rc = check_set(dir, c, pl, err, errlen);
  if (rc == CAMP_PLAN_OK && bench_campaign_path(runner, rlen, "%s", pl->runner) != 0) {
    say(err, errlen, "%s/campaign.plan: the runner's path is too long", dir);
    rc = CAMP_PLAN_EINPUT;
  }
  if (rc != CAMP_PLAN_OK) bench_campaign_free(c);
  if (pl) free(pl->in.v);
  free(pl);
  return rc;
}

/* ======================================================================
 * todo, shards
 * ====================================================================== */
int bench_campaign_todo_write(const char *dir, const unsigned *todo, unsigned n, char *err,
                              size_t errlen) {
  char *text = NULL;
  size_t len = 0;
  FILE *f = open_memstream(&text, &len);
  int rc = f ? 0 : -1;
  for (unsigned i = 0; f && i < n; i++)
    fprintf(f, "%u\n", todo[i]);
  if (f && fclose(f) != 0) rc = -1;
  if (rc == 0) rc = bench_campaign_write_file(dir, "todo", text ? text : "", len);
  if (rc != 0) say(err, errlen, "%s/todo: cannot write: %s", dir, strerror(errno));
  free(text);
  return rc ? CAMP_PLAN_EIO : CAMP_PLAN_OK;
}

int bench_campaign_todo_read(const char *dir, const bench_campaign_t *c, unsigned **todo,
                             unsigned *n, char *err, size_t errlen) {
  char *text = slurp(dir, "todo", err, errlen);
  unsigned *t = malloc((c->n_runs ? c->n_runs : 1) * sizeof *t), line = 0;
  *todo = NULL, *n = 0;
  if (text == NULL || t == NULL) {
    free(text), free(t);
    return CAMP_PLAN_EINPUT;
  }
  for (char *s = text; *s; line++) {
    char *end;
    errno = 0;
    unsigned long v = strtoul(s, &end, 10);
    if (end == s || *s < '0' || *s > '9' || errno || *end != '\n' || v >= c->n_runs ||
        *n == c->n_runs) {
      say(err, errlen, "%s/todo:%u: not the index of a run of %u", dir, line + 1, c->n_runs);
      free(text), free(t);
      return CAMP_PLAN_EINPUT;
    }
    t[(*n)++] = (unsigned)v;
    s = end + 1;
  }
  free(text);
  *todo = t;
  return CAMP_PLAN_OK;
}

/* Decimal digits only, 1 .. max: 0 and *v, or -1. */
static int count_of(const char *s, const char *end, unsigned long max, unsigned *v) {
  unsigned long x = 0;
  if (s == end) return -1;
  for (const char *p = s; p < end; p++) {
    if (*p < '0' || *p > '9') return -1;
    x = x * 10 + (unsigned long)(*p - '0');
    if (x > max) return -1;
  }
  if (x < 1) return -1;
  *v = (unsigned)x;
  return 0;
}

int bench_campaign_shard_parse(const char *s, unsigned *k, unsigned *n) {
  const char *slash = strchr(s, '/');
  unsigned a, b;
  if (slash == NULL || count_of(s, slash, CAMP_MAX_RUNS, &a) != 0 ||
      count_of(slash + 1, slash + 1 + strlen(slash + 1), CAMP_MAX_RUNS, &b) != 0 || a > b)
    return -1;
  *k = a, *n = b;
  return 0;
}

void bench_campaign_shard_range(unsigned k, unsigned n, unsigned count, unsigned *lo,
                                unsigned *hi) {
  *lo = (unsigned)((unsigned long long)(k - 1) * count / n);
  *hi = (unsigned)((unsigned long long)k * count / n);
}

/* ======================================================================
 * Slurm
 * ====================================================================== */
static int all_of(const char *s, const char *set) {
  return s[0] && s[strspn(s, set)] == '\0';
}

#define DIGITS "0123456789"
#define NAME_CHARS "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz" DIGITS "_.-"

/* Slurm's time formats: [DAYS-]N[:N[:N]] (with days: hours first), or
 * UNLIMITED / INFINITE; at most 9 digits a number. */
static int slurm_time(const char *s) {
  if (!strcmp(s, "UNLIMITED") || !strcmp(s, "INFINITE") || !strcmp(s, "unlimited") ||
      !strcmp(s, "infinite"))
    return 1;
  const char *p = s, *dash = strchr(s, '-');
  if (dash) {
    size_t d = strspn(s, DIGITS);
    if (d == 0 || d > 9 || s + d != dash) return 0;
    p = dash + 1;
  }
  for (int parts = 0;; p++) {
    size_t d = strspn(p, DIGITS);
    if (d == 0 || d > 9 || ++parts > 3) return 0;
    p += d;
    if (*p == '\0') return 1;
    if (*p != ':') return 0;
  }
}

int bench_campaign_slurm_check(const bench_campaign_slurm_opts_t *o, char *err, size_t errlen) {
  const char *p = o->partition;
  if (p && (!all_of(p, NAME_CHARS ",") || p[0] == ',' || p[strlen(p) - 1] == ',' ||
            strstr(p, ",,") || strlen(p) > 256)) {
    say(err, errlen,
        "--partition: '%s' is not a Slurm partition name (letters, digits, _ . -; "
        "a list with commas)",
        p);
    return CAMP_PLAN_EUSAGE;
  }
  if (o->time && !slurm_time(o->time)) {
    say(err, errlen,
        "--time: '%s' is not a Slurm time (MINUTES, MINUTES:SECONDS, H:M:S, "
        "DAYS-H, DAYS-H:M, DAYS-H:M:S, UNLIMITED)",
        o->time);
    return CAMP_PLAN_EUSAGE;
  }
  unsigned cpus;
  if (o->cpus && count_of(o->cpus, o->cpus + strlen(o->cpus), 4096, &cpus) != 0) {
    say(err, errlen, "--cpus-per-task: '%s' is not a count in 1..4096", o->cpus);
    return CAMP_PLAN_EUSAGE;
  }
  return CAMP_PLAN_OK;
}

/* s, then suffix as it is, as a value of an #SBATCH line: in double
 * quotes, " and \ escaped (as sbatch reads them), a % of s doubled when pct
 * (an output file name pattern).  -1 for a control character or a
 * backslash in s (a file name pattern drops backslashes): no #SBATCH line
 * carries those. */
int bench_campaign_sbatch_path_ok(const char *path) {
  for (const unsigned char *p = (const unsigned char *)path; *p; p++)
    if (*p < 0x20 || *p == 0x7f || *p == '\\') return 0;
  return 1;
}

static int sbatch_value(FILE *f, const char *s, int pct, const char *suffix) {
  if (!bench_campaign_sbatch_path_ok(s)) return -1;
  fputc('"', f);
  for (const char *p = s; *p; p++) {
    if (*p == '"') fputc('\\', f);
    if (*p == '%' && pct) fputc('%', f);
    fputc(*p, f);
  }
  fprintf(f, "%s\"\n", suffix);
  return 0;
}

int bench_campaign_sbatch_write(const char *dir, const char *cwd, const bench_campaign_t *c,
                                const char *self, unsigned n, unsigned k,
                                const bench_campaign_slurm_opts_t *o, char *err, size_t errlen) {
  int rc = bench_campaign_slurm_check(o, err, errlen);
  if (rc != CAMP_PLAN_OK) return rc;
  /* a shell word is at most 4 bytes an input byte and 3 more: never cut */
  const size_t cn = 8 * PATH_MAX + 64;
  char name[CAMP_ID_MAX + 8], *text = NULL, *cmd = malloc(cn);
  size_t len = 0, j = 0;
  for (const char *p = c->id; *p && j + 1 < sizeof name; p++)
    name[j++] = strchr(NAME_CHARS, *p) ? *p : '_';
  name[j] = '\0';
  FILE *f = cmd ? open_memstream(&text, &len) : NULL;
  if (f == NULL) {
    free(cmd);
    say(err, errlen, "out of memory");
    return CAMP_PLAN_EIO;
  }
  cmd[0] = '\0';
  bench_campaign_shell_word(cmd, cn, self);
  bench_campaign_shell_word(cmd, cn, "campaign");
  bench_campaign_shell_word(cmd, cn, "shard");
  bench_campaign_shell_word(cmd, cn, dir);
  fprintf(f, "#!/bin/sh\n# hugbench campaign %s: %u run(s) in %u array task(s)\n", name, n, k);
  fprintf(f, "#SBATCH --job-name=\"hug-%s\"\n#SBATCH --array=0-%u\n#SBATCH --output=", name, k - 1);
  const char *badp = sbatch_value(f, dir, 1, "/slurm/%A_%a.out") != 0 ? dir : NULL;
  fputs("#SBATCH --chdir=", f);
  if (!badp && sbatch_value(f, cwd, 0, "") != 0) badp = cwd;
  if (o->partition) fprintf(f, "#SBATCH --partition=\"%s\"\n", o->partition);
  if (o->time) fprintf(f, "#SBATCH --time=\"%s\"\n", o->time);
  if (o->cpus) fprintf(f, "#SBATCH --cpus-per-task=\"%s\"\n", o->cpus);
  fprintf(f, "exec %s \"$((SLURM_ARRAY_TASK_ID + 1))/%u\" --quiet\n", cmd, k);
  free(cmd);
  if (fclose(f) != 0) rc = CAMP_PLAN_EIO, say(err, errlen, "out of memory");
  if (rc == CAMP_PLAN_OK && badp) {
    say(err, errlen, "%s %s: " CAMP_SBATCH_PATH_MSG, badp == dir ? "DIR" : "the working directory",
        badp);
    rc = CAMP_PLAN_EPATH;
  }
  if (rc == CAMP_PLAN_OK && bench_campaign_write_file(dir, "campaign.sbatch", text, len) != 0) {
    say(err, errlen, "%s/campaign.sbatch: cannot write: %s", dir, strerror(errno));
    rc = CAMP_PLAN_EIO;
  }
  free(text);
  return rc;
}
