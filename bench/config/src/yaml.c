/*
 * yaml.c - the YAML machinery of the file loaders (vehicle.c, scenario.c,
 * psu_desc.c): reading the file, pass 1 over libyaml's events, libcyaml's
 * load and error log, positions and messages.  See hug/bench_yaml.h.
 */
#include "hug/bench_yaml.h"

#include "hug/bench_input.h"

#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <stdint.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <unistd.h>
#include <yaml.h>

#define NO_MARK ((size_t)-2) /* a key or value pass 1 does not record */
#define OOM ((size_t)-1)     /* add_mark(): out of memory */

/* The limits of a file kind, defaults applied. */
static size_t path_max(const bench_yaml_cfg_t *c) {
  if (c->path_max == 0) return 128;
  return c->path_max < BYAML_PATH_MAX ? c->path_max : BYAML_PATH_MAX;
}
static size_t keys_max(const bench_yaml_cfg_t *c) {
  return c->keys_max > 0 ? c->keys_max : BYAML_KEYS_MAX;
}
static size_t items_max(const bench_yaml_cfg_t *c) {
  return c->items_max > 0 ? c->items_max : BYAML_ITEMS_MAX;
}
static size_t depth_max(const bench_yaml_cfg_t *c) {
  return c->depth_max > 0 && c->depth_max < BYAML_DEPTH_MAX ? c->depth_max : BYAML_DEPTH_MAX;
}
static const char *read_oom(const bench_yaml_cfg_t *c) {
  return c->read_oom != NULL ? c->read_oom : "out of memory";
}

/* ======================================================================
 * Text
 * ====================================================================== */
void bench_yaml_copy(char *dst, size_t n, const char *src) {
  size_t k = strlen(src);
  if (n == 0) return;
  if (k >= n) k = n - 1;
  memmove(dst, src, k);
  dst[k] = '\0';
}

void bench_yaml_join(char *out, size_t n, const char *parent, const char *key) {
  char tmp[2 * BYAML_LOG_PATH + 2];
  size_t k, lp = strlen(parent), lk = strlen(key);
  if (lp > BYAML_LOG_PATH) lp = BYAML_LOG_PATH;
  if (lk > BYAML_LOG_PATH) lk = BYAML_LOG_PATH;
  memcpy(tmp, parent, lp);
  k = lp;
  if (lp > 0) tmp[k++] = '.';
  memcpy(tmp + k, key, lk);
  tmp[k + lk] = '\0';
  bench_yaml_copy(out, n, tmp);
}

const char *bench_yaml_after(const char *s, const char *prefix) {
  size_t k = strlen(prefix);
  return strncmp(s, prefix, k) == 0 ? s + k : NULL;
}

size_t bench_yaml_utf8_len(const char *s, size_t n) {
  const unsigned char *p = (const unsigned char *)s;
  unsigned c, len, min;
  uint32_t cp;
  if (n == 0 || p[0] == 0) return 0;
  c = p[0];
  if (c < 0x80) return 1;
  if (c >= 0xc2 && c <= 0xdf)
    len = 2, min = 0x80, cp = c & 0x1f;
  else if (c >= 0xe0 && c <= 0xef)
    len = 3, min = 0x800, cp = c & 0x0f;
  else if (c >= 0xf0 && c <= 0xf4)
    len = 4, min = 0x10000, cp = c & 0x07;
  else
    return 0;
  if (n < len) return 0;
  for (unsigned k = 1; k < len; k++) {
    if ((p[k] & 0xc0) != 0x80) return 0;
    cp = (cp << 6) | (p[k] & 0x3fu);
  }
  if (cp < min || cp > 0x10ffff || (cp >= 0xd800 && cp <= 0xdfff)) return 0;
  return len;
}

long bench_yaml_utf8_bad(const char *s, size_t n) {
  for (size_t i = 0; i < n;) {
    size_t k = bench_yaml_utf8_len(s + i, n - i);
    if (k == 0) return (long)i;
    i += k;
  }
  return -1;
}

static size_t edit_distance(const char *a, const char *b) {
  size_t la = strlen(a), lb = strlen(b), row[BYAML_NAME_MAX + 1];
  if (la > BYAML_NAME_MAX || lb > BYAML_NAME_MAX) return 99;
  for (size_t j = 0; j <= lb; j++)
    row[j] = j;
  for (size_t i = 1; i <= la; i++) {
    size_t diag = row[0];
    row[0] = i;
    for (size_t j = 1; j <= lb; j++) {
      size_t up = row[j];
      size_t best = diag + (a[i - 1] != b[j - 1]);
      if (row[j] + 1 < best) best = row[j] + 1;
      if (row[j - 1] + 1 < best) best = row[j - 1] + 1;
      row[j] = best;
      diag = up;
    }
  }
  return row[lb];
}

void bench_yaml_suggest(char *buf, size_t n, const char *got, const char *const *names,
                        size_t count, size_t stride) {
  size_t best = 3;
  const char *pick = NULL;
  buf[0] = '\0';
  for (size_t i = 0; i < count; i++) {
    const char *nm = *(const char *const *)(const void *)((const char *)names + i * stride);
    size_t d = edit_distance(got, nm);
    if (d < best) {
      best = d;
      pick = nm;
    }
  }
  if (pick != NULL) snprintf(buf, n, " (did you mean '%s'?)", pick);
}

/* ======================================================================
 * Messages
 * ====================================================================== */
int bench_yaml_fail(const bench_yaml_doc_t *d, int code, unsigned line, unsigned col,
                    const char *field, const char *fmt, ...) {
  va_list ap;
  int k;
  size_t n;
  if (d->err == NULL || d->errlen == 0) return code;
  if (line > 0)
    k = snprintf(d->err, d->errlen, "%s:%u:%u: ", d->file, line, col);
  else
    k = snprintf(d->err, d->errlen, "%s: ", d->file);
  n = k < 0 ? 0 : (size_t)k;
  if (n < d->errlen && field != NULL && field[0] != '\0') {
    k = snprintf(d->err + n, d->errlen - n, "field '%s': ", field);
    n += k < 0 ? 0 : (size_t)k;
  }
  if (n < d->errlen) {
    va_start(ap, fmt);
    (void)vsnprintf(d->err + n, d->errlen - n, fmt, ap);
    va_end(ap);
  }
  for (char *p = d->err; *p != '\0'; p++)
    if (*p == '\n' || *p == '\r' || *p == '\t') *p = ' ';
  return code;
}

int bench_yaml_fail_at(const bench_yaml_doc_t *d, int code, const char *path, int where,
                       const char *fmt, ...) {
  char msg[512];
  size_t m = d->cfg->msg_max > 0 && d->cfg->msg_max < sizeof msg ? d->cfg->msg_max : sizeof msg;
  unsigned line, col;
  va_list ap;
  va_start(ap, fmt);
  (void)vsnprintf(msg, m, fmt, ap);
  va_end(ap);
  if (where == BYAML_KEY)
    bench_yaml_key_pos(d, path, &line, &col);
  else
    bench_yaml_value_pos(d, path, &line, &col);
  return bench_yaml_fail(d, code, line, col, path, "%s", msg);
}

/* ======================================================================
 * Document
 * ====================================================================== */
/* libcyaml's log: the first message, then the backtrace's frames. */
static void parse_frame(const char *line, bench_yaml_frame_t *f) {
  memset(f, 0, sizeof *f);
  if (sscanf(line, "  in mapping field '%63[^']' (line: %u, column: %u)", f->name, &f->line,
             &f->col) >= 1 ||
      sscanf(line, "  in mapping field: %63s", f->name) == 1) {
    f->kind = 'f';
  } else if (sscanf(line, "  in sequence entry '%u' (line: %u, column: %u)", &f->index, &f->line,
                    &f->col) >= 1 ||
             sscanf(line, "  in sequence entry: %u", &f->index) == 1) {
    f->kind = 's';
  } else {
    (void)sscanf(line, "  in mapping (line: %u, column: %u)", &f->line, &f->col);
    f->kind = 'm';
  }
}

static void cy_log(cyaml_log_t level, void *ctx, const char *fmt, va_list args) {
  bench_yaml_log_t *lg = ctx;
  char line[sizeof lg->line];
  size_t k;
  if (level < CYAML_LOG_ERROR) return;
#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wformat-nonliteral"
#endif
  (void)vsnprintf(line, sizeof line, fmt, args); /* libcyaml's format, by design of its log */
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif
  k = strlen(line);
  while (k > 0 && (line[k - 1] == '\n' || line[k - 1] == '\r'))
    line[--k] = '\0';
  if (strncmp(line, "Load: Backtrace:", 16) == 0) {
    lg->state = 2;
  } else if (strncmp(line, "  in ", 5) == 0) {
    if (lg->state == 2 && lg->n < BYAML_FRAMES_MAX) parse_frame(line, &lg->fr[lg->n++]);
  } else if (lg->state == 0) {
    bench_yaml_copy(lg->line, sizeof lg->line, line);
    lg->state = 1;
  }
}

int bench_yaml_init(bench_yaml_doc_t *d, const bench_yaml_cfg_t *cfg, const char *path,
                    const char *missing, char *err, size_t errlen) {
  memset(d, 0, sizeof *d);
  d->cfg = cfg;
  d->file = path != NULL ? path : "(null)";
  d->err = err;
  d->errlen = errlen;
  d->cy.log_fn = cy_log;
  d->cy.log_ctx = &d->log;
  d->cy.mem_fn = cyaml_mem;
  d->cy.log_level = CYAML_LOG_ERROR;
  d->cy.flags = CYAML_CFG_NO_ALIAS;
  if (err != NULL && errlen > 0) err[0] = '\0';
  if (path == NULL || missing != NULL)
    return bench_yaml_fail(d, cfg->code.inval, 0, 0, NULL, "%s: NULL %s", cfg->api,
                           path == NULL ? "path" : missing);
  return 0;
}

void bench_yaml_use_text(bench_yaml_doc_t *d, const char *text, size_t len) {
  d->text = text;
  d->text_len = len;
}

/* bench_yaml_use_text()'s bytes as if read from the file. */
static int read_text(bench_yaml_doc_t *d) {
  const bench_yaml_cfg_t *c = d->cfg;
  unsigned char *buf;
  if (d->text_len > c->file_max)
    return bench_yaml_fail(d, c->code.io, 0, 0, NULL, "%s", c->too_large);
  if ((buf = malloc(d->text_len + 1u)) == NULL)
    return bench_yaml_fail(d, c->code.nomem, 0, 0, NULL, "%s", read_oom(c));
  memcpy(buf, d->text, d->text_len);
  buf[d->text_len] = '\0';
  d->buf = buf;
  d->len = d->text_len;
  return 0;
}

void bench_yaml_done(bench_yaml_doc_t *d, const cyaml_schema_value_t *schema, void *data) {
  if (data != NULL) (void)cyaml_free(&d->cy, schema, data, 0);
  free(d->marks);
  free(d->index);
  free(d->buf);
  d->marks = NULL;
  d->index = NULL;
  d->slots = 0;
  d->buf = NULL;
  d->n = d->cap = 0;
}

/* ======================================================================
 * Reading the file
 * ====================================================================== */
/* A read error: "cannot read: why", or why alone (BYAML_READ_BARE_ERRNO). */
static int read_error(const bench_yaml_doc_t *d, int e) {
  if (d->cfg->flags & BYAML_READ_BARE_ERRNO)
    return bench_yaml_fail(d, d->cfg->code.io, 0, 0, NULL, "%s", strerror(e));
  return bench_yaml_fail(d, d->cfg->code.io, 0, 0, NULL, "cannot read: %s", strerror(e));
}

/* The file, opened without blocking (bench_input_open(): a FIFO or device
 * is refused at once), must be regular and at most file_max bytes; it is
 * read to its end, and a file that grew past file_max meanwhile is refused
 * too.  BYAML_READ_REGULAR: in one read(). */
static int read_file(bench_yaml_doc_t *d) {
  const bench_yaml_cfg_t *c = d->cfg;
  char why[128];
  struct stat st;
  unsigned char *buf = NULL;
  size_t n = 0, cap;
  int rc = 0, fd = bench_input_open(d->file, (long long)c->file_max, &st, why, sizeof why);
  if (fd < 0) {
    if (errno == EFBIG) return bench_yaml_fail(d, c->code.io, 0, 0, NULL, "%s", c->too_large);
    return bench_yaml_fail(d, c->code.io, 0, 0, NULL, "%s", why);
  }
  cap = (size_t)st.st_size + 1u; /* one more byte: the end is seen, or growth */
  for (;;) {
    ssize_t got;
    if (n == cap) {
      unsigned char *nb;
      if (cap > c->file_max || (c->flags & BYAML_READ_REGULAR)) {
        rc = bench_yaml_fail(d, c->code.io, 0, 0, NULL, "%s", c->too_large);
        break;
      }
      cap = 2 * cap;
      nb = realloc(buf, cap + 1);
      if (nb == NULL) {
        rc = bench_yaml_fail(d, c->code.nomem, 0, 0, NULL, "%s", read_oom(c));
        break;
      }
      buf = nb;
    }
    if (buf == NULL && (buf = malloc(cap + 1)) == NULL) {
      rc = bench_yaml_fail(d, c->code.nomem, 0, 0, NULL, "%s", read_oom(c));
      break;
    }
    got = read(fd, buf + n, cap - n);
    if (got < 0 && errno == EINTR) continue;
    if (got < 0) {
      rc = read_error(d, errno);
      break;
    }
    if (got == 0) break;
    n += (size_t)got;
  }
  close(fd);
  if (rc == 0 && n > c->file_max)
    rc = bench_yaml_fail(d, c->code.io, 0, 0, NULL, "%s", c->too_large);
  if (rc != 0) {
    free(buf);
    return rc;
  }
  buf[n] = '\0';
  d->buf = buf;
  d->len = n;
  return 0;
}

/* ======================================================================
 * Pass 1: libyaml events -> positions of every key and value
 * ====================================================================== */
typedef struct {
  int is_map, want_key;
  int record;     /* its keys are recorded (BYAML_POSITIONS_ONLY: inside mappings only) */
  size_t entry;   /* mark of the key whose value comes next (mappings) */
  unsigned index; /* next entry (lists) */
  char path[BYAML_PATH_MAX];  /* of this node */
  char kpath[BYAML_PATH_MAX]; /* of its current (or last) key */
} frame_t;

typedef struct {
  bench_yaml_doc_t *d;
  const bench_yaml_cfg_t *c;
  int quiet;     /* BYAML_POSITIONS_ONLY */
  int recording; /* quiet: 0 once nesting or memory ended the recording */
  int docs;
  size_t keys, items; /* counted against keys_max, items_max */
  size_t depth;
  char last[BYAML_PATH_MAX]; /* the last key read (BYAML_EXPLAIN) */
  frame_t st[BYAML_DEPTH_MAX];
} pass_t;

static unsigned mark_line(yaml_mark_t m) {
  return m.line < 0xFFFFFFFEu ? (unsigned)m.line + 1u : 0xFFFFFFFFu;
}
static unsigned mark_col(yaml_mark_t m) {
  return m.column < 0xFFFFFFFEu ? (unsigned)m.column + 1u : 0xFFFFFFFFu;
}

/* The index of marks by path: open addressing, linear probing, slots hold
 * a mark's index + 1 (0: empty), at most half full.  Marks are only ever
 * appended and their paths never change, so that the first of equal paths
 * is met first on its probe. */
static size_t path_hash(const char *p) {
  size_t h = (size_t)1469598103934665603ull; /* FNV-1a */
  for (; *p != '\0'; p++)
    h = (h ^ (unsigned char)*p) * (size_t)1099511628211ull;
  return h;
}

static void index_put(bench_yaml_doc_t *d, size_t i) {
  size_t mask = d->slots - 1, k = path_hash(d->marks[i].path) & mask;
  while (d->index[k] != 0)
    k = (k + 1) & mask;
  d->index[k] = i + 1;
}

/* Room in the index for one more mark; 0, or -1 out of memory. */
static int index_room(bench_yaml_doc_t *d) {
  size_t slots;
  size_t *ni;
  if (2 * (d->n + 1) <= d->slots) return 0;
  slots = d->slots > 0 ? 2 * d->slots : 1024;
  ni = calloc(slots, sizeof *ni);
  if (ni == NULL) return -1;
  free(d->index);
  d->index = ni;
  d->slots = slots;
  for (size_t i = 0; i < d->n; i++)
    index_put(d, i);
  return 0;
}

/* Appends a mark; returns its index, or OOM. */
static size_t add_mark(bench_yaml_doc_t *d, const char *path, unsigned line, unsigned col,
                       int has_val) {
  bench_yaml_mark_t *m;
  size_t room = path_max(d->cfg);
  if (index_room(d) != 0) return OOM;
  if (d->n == d->cap) {
    size_t cap = d->cap > 0 ? 2 * d->cap : 256;
    bench_yaml_mark_t *nm = realloc(d->marks, cap * sizeof *nm);
    if (nm == NULL) return OOM;
    d->marks = nm;
    d->cap = cap;
  }
  m = &d->marks[d->n];
  memset(m, 0, sizeof *m);
  bench_yaml_copy(m->path, room, path);
  m->kl = line;
  m->kc = col;
  m->vl = has_val ? line : 0;
  m->vc = has_val ? col : 0;
  index_put(d, d->n);
  return d->n++;
}

static void after_value(pass_t *ps) {
  frame_t *top;
  if (ps->depth == 0) return;
  top = &ps->st[ps->depth - 1];
  if (top->is_map)
    top->want_key = 1;
  else
    top->index++;
}

/* The path of key in frame f: "parent.key" ("key" at the top); quiet:
 * one '.' a level below the top, the key cut to key_max bytes. */
static void key_path(const pass_t *ps, const frame_t *f, const char *key, char *out, size_t n) {
  if (ps->quiet)
    snprintf(out, n, "%s%s%.*s", f->path, f > ps->st ? "." : "",
             ps->c->key_max > 0 ? (int)ps->c->key_max : INT_MAX, key);
  else if (f->path[0] != '\0')
    snprintf(out, n, "%s.%s", f->path, key);
  else
    snprintf(out, n, "%s", key);
}

/* Opens a mapping or list at path (the mark idx holds its value). */
static int push(pass_t *ps, const yaml_event_t *ev, const char *path, size_t idx, unsigned line,
                unsigned col) {
  const frame_t *top = ps->depth > 0 ? &ps->st[ps->depth - 1] : NULL;
  frame_t *f;
  if (ps->depth == depth_max(ps->c)) {
    if (ps->quiet) {
      ps->recording = 0;
      return 0;
    }
    return bench_yaml_fail(ps->d, ps->c->code.schema, line, col,
                           idx < ps->d->n ? ps->d->marks[idx].path : path, "nested too deeply");
  }
  f = &ps->st[ps->depth];
  f->is_map = ev->type == YAML_MAPPING_START_EVENT;
  f->want_key = 1;
  f->record = !ps->quiet || top == NULL || (top->record && top->is_map);
  f->entry = NO_MARK;
  f->index = 0;
  bench_yaml_copy(f->path, sizeof f->path, path);
  key_path(ps, f, "", f->kpath, sizeof f->kpath);
  ps->depth++;
  return 0;
}

/* The index of the mark at path, or NO_MARK. */
static size_t find_index(const bench_yaml_doc_t *d, const char *path) {
  size_t mask, k;
  if (d->slots == 0) return NO_MARK;
  mask = d->slots - 1;
  for (k = path_hash(path) & mask; d->index[k] != 0; k = (k + 1) & mask)
    if (strcmp(d->marks[d->index[k] - 1].path, path) == 0) return d->index[k] - 1;
  return NO_MARK;
}

/* quiet: a key given again is placed at its later position. */
static size_t again(bench_yaml_doc_t *d, size_t i, unsigned line, unsigned col) {
  bench_yaml_mark_t *m = &d->marks[i];
  m->kl = line;
  m->kc = col;
  m->vl = m->vc = 0;
  m->is_scalar = 0;
  m->text[0] = '\0';
  return i;
}

/* A scalar key (the others are refused, or opened as in libyaml's order). */
static int on_key(pass_t *ps, const yaml_event_t *ev, frame_t *top, unsigned line, unsigned col) {
  const bench_yaml_cfg_t *c = ps->c;
  int explain = (c->flags & BYAML_EXPLAIN) != 0;
  char path[BYAML_PATH_MAX + 16];
  const char *key;
  size_t idx = NO_MARK, dup;
  if (ev->type != YAML_SCALAR_EVENT) {
    if (ps->quiet) return push(ps, ev, top->kpath, NO_MARK, line, col);
    return bench_yaml_fail(ps->d, c->code.schema, line, col, top->path, "%s",
                           explain ? "a key must be a plain name, not a list or mapping"
                                   : "a key must be a plain name");
  }
  key = (const char *)ev->data.scalar.value;
  if (!ps->quiet && ++ps->keys > keys_max(c))
    return bench_yaml_fail(ps->d, c->code.schema, line, col, NULL,
                           "more than %zu keys: not a %s file", keys_max(c), c->kind);
  key_path(ps, top, key, path, sizeof path);
  if (!ps->quiet && strlen(path) >= path_max(c)) {
    if (explain)
      return bench_yaml_fail(ps->d, c->code.schema, line, col, top->path, "key '%s' is too long",
                             key);
    return bench_yaml_fail(ps->d, c->code.schema, line, col, top->path, "key too long");
  }
  if (top->record && !(ps->quiet && path[0] == '\0')) {
    dup = find_index(ps->d, path);
    if (dup != NO_MARK && !ps->quiet)
      return bench_yaml_fail(ps->d, c->code.schema, line, col, path,
                             "key given twice (first at line %u)", ps->d->marks[dup].kl);
    idx = dup != NO_MARK ? again(ps->d, dup, line, col) : add_mark(ps->d, path, line, col, 0);
  }
  if (idx == OOM) {
    if (!ps->quiet) return bench_yaml_fail(ps->d, c->code.nomem, 0, 0, NULL, "out of memory");
    ps->recording = 0;
    return 0;
  }
  top->entry = idx;
  top->want_key = 0;
  bench_yaml_copy(top->kpath, sizeof top->kpath, path);
  bench_yaml_copy(ps->last, sizeof ps->last, path);
  return 0;
}

int bench_yaml_decimal(const char *s, size_t n, bench_yaml_num_t kind) {
  size_t i = 0, digits = 0;
  if (i < n && (s[i] == '-' || s[i] == '+')) {
    if (kind == BYAML_NUM_COUNT) return 0;
    i++;
  }
  while (i < n && s[i] >= '0' && s[i] <= '9')
    i++, digits++;
  if (kind != BYAML_NUM_REAL) return digits > 0 && i == n;
  if (i < n && s[i] == '.') {
    i++;
    while (i < n && s[i] >= '0' && s[i] <= '9')
      i++, digits++;
  }
  if (digits == 0) return 0;
  if (i < n && (s[i] == 'e' || s[i] == 'E')) {
    size_t e = 0;
    i++;
    if (i < n && (s[i] == '-' || s[i] == '+')) i++;
    while (i < n && s[i] >= '0' && s[i] <= '9')
      i++, e++;
    if (e == 0) return 0;
  }
  return i == n;
}

/* A scalar whose schema is a number and that starts as one must be one to
 * its last byte, in decimal: libcyaml takes "20abc" as 20, "1.5" as the
 * integer 1, "0x10" as 16 and "-1" as 2^64 - 1 for a count.  Text that is
 * no number at all is left to libcyaml (the loader's wording). */
static int check_number(pass_t *ps, const bench_yaml_mark_t *m, const char *text, unsigned line,
                        unsigned col) {
  const cyaml_schema_value_t *v =
      ps->d->schema ? bench_yaml_schema_at(ps->d->schema, m->path) : NULL;
  char *end = NULL;
  const char *what;
  bench_yaml_num_t kind;
  if (v == NULL) return 0;
  if (v->type == CYAML_FLOAT) {
    (void)strtod(text, &end);
    what = "not a number";
    kind = BYAML_NUM_REAL;
  } else if (v->type == CYAML_INT || v->type == CYAML_UINT) {
    if (v->type == CYAML_INT)
      (void)strtoll(text, &end, 0);
    else
      (void)strtoull(text, &end, 0);
    what = v->type == CYAML_INT ? "not an integer" : "not a count (decimal digits, no sign)";
    kind = v->type == CYAML_INT ? BYAML_NUM_INTEGER : BYAML_NUM_COUNT;
  } else {
    return 0;
  }
  const char *mag = text + (text[0] == '-' || text[0] == '+');
  if (kind == BYAML_NUM_REAL &&
      (strncasecmp(mag, "inf", 3) == 0 || strncasecmp(mag, "nan", 3) == 0))
    return 0; /* a number, not a finite one: the loaders' range checks say so */
  if (end == text || bench_yaml_decimal(text, strlen(text), kind)) return 0;
  return bench_yaml_fail(ps->d, ps->c->code.schema, line, col, m->path, "%s: '%.*s'", what,
                         BYAML_TEXT_MAX, text);
}

/* A value: the top node, a mapping's value, a list entry. */
static int on_value(pass_t *ps, const yaml_event_t *ev, unsigned line, unsigned col) {
  bench_yaml_doc_t *d = ps->d;
  frame_t *top = ps->depth > 0 ? &ps->st[ps->depth - 1] : NULL;
  char path[BYAML_PATH_MAX + 16];
  size_t idx;
  if (top == NULL) {
    idx = ps->quiet ? NO_MARK : add_mark(d, "", line, col, 1);
  } else if (top->is_map) {
    idx = top->entry;
    if (idx < d->n) {
      d->marks[idx].vl = line;
      d->marks[idx].vc = col;
    }
  } else if (ps->quiet) {
    idx = NO_MARK;
  } else {
    if (++ps->items > items_max(ps->c))
      return bench_yaml_fail(d, ps->c->code.schema, line, col, top->path,
                             "more than %zu list entries: not a %s file", items_max(ps->c),
                             ps->c->kind);
    snprintf(path, sizeof path, "%s[%u]", top->path, top->index);
    idx = add_mark(d, path, line, col, 1);
  }
  if (idx == OOM) {
    if (!ps->quiet) return bench_yaml_fail(d, ps->c->code.nomem, 0, 0, NULL, "out of memory");
    ps->recording = 0;
    return 0;
  }
  if (ev->type == YAML_SCALAR_EVENT || ev->type == YAML_ALIAS_EVENT) {
    if (ev->type == YAML_SCALAR_EVENT && idx < d->n) {
      int rc;
      d->marks[idx].is_scalar = 1;
      bench_yaml_copy(d->marks[idx].text, BYAML_TEXT_MAX, (const char *)ev->data.scalar.value);
      if (!ps->quiet &&
          (rc = check_number(ps, &d->marks[idx], (const char *)ev->data.scalar.value, line, col)))
        return rc;
    }
    after_value(ps);
    return 0;
  }
  return push(ps, ev,
              top != NULL && top->is_map ? top->kpath
              : idx < d->n               ? d->marks[idx].path
                                         : "",
              idx, line, col);
}

static int alias_error(const pass_t *ps, const yaml_event_t *ev, unsigned line, unsigned col) {
  const bench_yaml_cfg_t *c = ps->c;
  if (c->flags & BYAML_EXPLAIN)
    return bench_yaml_fail(ps->d, c->code.schema, line, col, ps->last,
                           "aliases (*%s) are not supported in %s files; write the value out",
                           (const char *)ev->data.alias.anchor, c->kind);
  return bench_yaml_fail(ps->d, c->code.schema, line, col, NULL,
                         "aliases are not supported in %s files; write the value out", c->kind);
}

static int on_event(pass_t *ps, const yaml_event_t *ev) {
  frame_t *top = ps->depth > 0 ? &ps->st[ps->depth - 1] : NULL;
  int at_key = top != NULL && top->is_map && top->want_key;
  unsigned line = mark_line(ev->start_mark), col = mark_col(ev->start_mark);
  switch (ev->type) {
  case YAML_DOCUMENT_START_EVENT:
    if (!ps->quiet && ++ps->docs > 1)
      return bench_yaml_fail(ps->d, ps->c->code.schema, line, col, NULL,
                             "a %s file holds one YAML document; a second one starts here",
                             ps->c->kind);
    return 0;
  case YAML_ALIAS_EVENT:
    if (!ps->quiet) return alias_error(ps, ev, line, col);
    return at_key ? 0 : on_value(ps, ev, line, col); /* an alias key is passed over */
  case YAML_SCALAR_EVENT:
  case YAML_MAPPING_START_EVENT:
  case YAML_SEQUENCE_START_EVENT:
    return at_key ? on_key(ps, ev, top, line, col) : on_value(ps, ev, line, col);
  case YAML_MAPPING_END_EVENT:
  case YAML_SEQUENCE_END_EVENT:
    if (ps->depth > 0) ps->depth--;
    after_value(ps);
    return 0;
  default:
    return 0;
  }
}

/* Line and column of a byte offset (for libyaml reader errors). */
static void offset_pos(const bench_yaml_doc_t *d, size_t off, unsigned *line, unsigned *col) {
  unsigned l = 1, c = 1;
  for (size_t i = 0; i < off && i < d->len; i++) {
    if (d->buf[i] == '\n') {
      l++;
      c = 1;
    } else {
      c++;
    }
  }
  *line = l;
  *col = c;
}

static int syntax_error(pass_t *ps, const yaml_parser_t *pr) {
  bench_yaml_doc_t *d = ps->d;
  const bench_yaml_cfg_t *c = ps->c;
  int explain = (c->flags & BYAML_EXPLAIN) != 0;
  unsigned line = mark_line(pr->problem_mark), col = mark_col(pr->problem_mark);
  char near[BYAML_PATH_MAX + 32] = "";
  if (ps->quiet) { /* for bench_yaml_syntax() */
    d->syntax.found = 1;
    d->syntax.problem = pr->problem;
    d->syntax.line = line;
    d->syntax.col = col;
    return 0;
  }
  if (explain && ps->last[0] != '\0') snprintf(near, sizeof near, " (after field '%s')", ps->last);
  if (pr->error == YAML_MEMORY_ERROR)
    return bench_yaml_fail(d, c->code.nomem, 0, 0, NULL, "out of memory while parsing");
  if (pr->error == YAML_READER_ERROR) { /* libyaml gives the byte, not its mark */
    offset_pos(d, pr->problem_offset, &line, &col);
    if (explain)
      return bench_yaml_fail(d, c->code.parse, line, col, NULL, "not a text file%s: %s", near,
                             pr->problem != NULL ? pr->problem : "unreadable bytes");
  }
  if (explain && pr->problem_mark.index < d->len && d->buf[pr->problem_mark.index] == '\t')
    return bench_yaml_fail(d, c->code.parse, line, col, NULL,
                           "YAML syntax error%s: a tab; YAML indents with spaces only", near);
  if (pr->context != NULL)
    return bench_yaml_fail(d, c->code.parse, line, col, NULL,
                           "YAML syntax error%s: %s (%s that starts at line %u, column %u)", near,
                           pr->problem != NULL ? pr->problem : "?", pr->context,
                           mark_line(pr->context_mark), mark_col(pr->context_mark));
  return bench_yaml_fail(d, c->code.parse, line, col, NULL, "YAML syntax error%s: %s", near,
                         pr->problem != NULL ? pr->problem : "?");
}

/* After pass 1: the document is a mapping (cfg->not_mapping). */
static int check_top(const bench_yaml_doc_t *d) {
  const bench_yaml_cfg_t *c = d->cfg;
  if (c->not_mapping == NULL || (c->flags & BYAML_POSITIONS_ONLY)) return 0;
  if (d->n == 0 || d->marks[0].path[0] != '\0' ||
      (!(c->flags & BYAML_ROOT_SCALAR_OK) && d->marks[0].is_scalar))
    return bench_yaml_fail(d, c->code.schema, 1, 1, NULL, "%s", c->not_mapping);
  return 0;
}

int bench_yaml_prepass(bench_yaml_doc_t *d) {
  const bench_yaml_cfg_t *c = d->cfg;
  int quiet = (c->flags & BYAML_POSITIONS_ONLY) != 0;
  yaml_parser_t pr;
  yaml_event_t ev;
  pass_t *ps = calloc(1, sizeof *ps);
  int rc = 0, done = 0;
  if (ps == NULL || !yaml_parser_initialize(&pr)) {
    free(ps);
    if (quiet) return 0; /* no positions: messages say 1:1 */
    return bench_yaml_fail(d, c->code.nomem, 0, 0, NULL, "%s",
                           c->flags & BYAML_EXPLAIN ? "out of memory (YAML parser)"
                                                    : "out of memory");
  }
  ps->d = d;
  ps->c = c;
  ps->quiet = quiet;
  ps->recording = 1;
  yaml_parser_set_input_string(&pr, d->buf, d->len);
  while (!done && rc == 0) {
    if (!yaml_parser_parse(&pr, &ev)) {
      rc = syntax_error(ps, &pr);
      break;
    }
    done = ev.type == YAML_STREAM_END_EVENT;
    if (ps->recording) rc = on_event(ps, &ev);
    yaml_event_delete(&ev);
  }
  yaml_parser_delete(&pr);
  free(ps);
  return rc != 0 ? rc : check_top(d);
}

const bench_yaml_syntax_t *bench_yaml_syntax(const bench_yaml_doc_t *d) {
  return d->syntax.found ? &d->syntax : NULL;
}

int bench_yaml_load(bench_yaml_doc_t *d, const cyaml_schema_value_t *schema, void **data,
                    bench_yaml_failure_fn failure) {
  cyaml_data_t *out = NULL;
  cyaml_err_t e;
  int rc;
  *data = NULL;
  d->schema = schema;
  rc = d->text != NULL ? read_text(d) : read_file(d);
  if (rc == 0) rc = bench_yaml_prepass(d);
  if (rc != 0) return rc;
  e = cyaml_load_data(d->buf, d->len, &d->cy, schema, &out, NULL);
  *data = out;
  if (e != CYAML_OK) return failure(d, e);
  if (out == NULL)
    return bench_yaml_fail(d, d->cfg->code.schema, 1, 1, NULL, "%s", d->cfg->no_data);
  return 0;
}

/* ======================================================================
 * Positions
 * ====================================================================== */
const bench_yaml_mark_t *bench_yaml_find(const bench_yaml_doc_t *d, const char *path) {
  size_t i = find_index(d, path);
  return i != NO_MARK ? &d->marks[i] : NULL;
}

void bench_yaml_key_pos(const bench_yaml_doc_t *d, const char *path, unsigned *line,
                        unsigned *col) {
  char p[BYAML_PATH_MAX];
  unsigned flags = d->cfg->flags;
  bench_yaml_copy(p, path_max(d->cfg), path);
  for (;;) {
    const bench_yaml_mark_t *m = bench_yaml_find(d, p);
    char *cut = strrchr(p, '.');
    char *br = flags & BYAML_POSITIONS_ONLY ? NULL : strrchr(p, '[');
    if (m != NULL) {
      *line = m->kl;
      *col = m->kc;
      return;
    }
    if (br != NULL && (cut == NULL || br > cut)) cut = br;
    if (cut != NULL)
      *cut = '\0';
    else if ((flags & BYAML_ROOT_POS) && p[0] != '\0')
      p[0] = '\0';
    else
      break;
  }
  *line = 1;
  *col = 1;
}

void bench_yaml_value_pos(const bench_yaml_doc_t *d, const char *path, unsigned *line,
                          unsigned *col) {
  const bench_yaml_mark_t *m = bench_yaml_find(d, path);
  if (m != NULL && m->vl > 0) {
    *line = m->vl;
    *col = m->vc;
    return;
  }
  bench_yaml_key_pos(d, path, line, col);
}

/* ======================================================================
 * libcyaml's failures
 * ====================================================================== */
const char *bench_yaml_log_what(const bench_yaml_doc_t *d) {
  const char *w = bench_yaml_after(d->log.line, "Load: ");
  return w != NULL ? w : d->log.line;
}

void bench_yaml_log_path(const bench_yaml_doc_t *d, size_t skip, char *out, size_t n) {
  const bench_yaml_log_t *lg = &d->log;
  int lists = (d->cfg->flags & BYAML_INDEX_PATHS) != 0;
  size_t used = 0;
  out[0] = '\0';
  for (size_t i = lg->n; i-- > skip;) {
    const bench_yaml_frame_t *f = &lg->fr[i];
    int k = 0;
    if (f->kind == 'f')
      k = snprintf(out + used, n - used, "%s%s", used > 0 ? "." : "", f->name);
    else if (f->kind == 's' && lists) /* libcyaml counts entries from 1 */
      k = snprintf(out + used, n - used, "[%u]", f->index > 0 ? f->index - 1 : 0);
    used += k < 0 ? 0 : (size_t)k;
    if (used >= n) {
      out[n - 1] = '\0';
      return;
    }
  }
}

int bench_yaml_cyaml_error(const bench_yaml_doc_t *d, cyaml_err_t e, const char *what,
                           bench_yaml_cyerr_t *out) {
  memset(out, 0, sizeof *out);
  if (e == CYAML_ERR_OOM)
    return bench_yaml_fail(d, d->cfg->code.nomem, 0, 0, NULL, "out of memory");
  out->what = what != NULL ? what : bench_yaml_log_what(d);
  out->line = out->col = 1;
  bench_yaml_log_path(d, 0, out->path, sizeof out->path);
  if ((out->key = bench_yaml_after(out->what, "Unexpected key: ")) != NULL) {
    out->kind = BYAML_CY_UNKNOWN_KEY;
    snprintf(out->full, sizeof out->full, "%s%s%s", out->path, out->path[0] != '\0' ? "." : "",
             out->key);
    bench_yaml_key_pos(d, out->full, &out->line, &out->col);
  } else if ((out->key = bench_yaml_after(out->what, "Missing required mapping field: ")) != NULL) {
    /* the innermost frame is the mapping that lacks the field, named by
     * the last field seen in it (or unnamed when it has none) */
    out->kind = BYAML_CY_MISSING;
    bench_yaml_log_path(d, 1, out->encl, sizeof out->encl);
    snprintf(out->full, sizeof out->full, "%s%s%s", out->encl, out->encl[0] != '\0' ? "." : "",
             out->key);
    if (out->encl[0] != '\0')
      bench_yaml_key_pos(d, out->encl, &out->line, &out->col);
    else if (d->cfg->flags & BYAML_ROOT_POS)
      bench_yaml_value_pos(d, "", &out->line, &out->col);
  }
  return 0;
}

/* ======================================================================
 * Schemas
 * ====================================================================== */
const cyaml_schema_value_t *bench_yaml_schema_at(const cyaml_schema_value_t *top,
                                                 const char *path) {
  const cyaml_schema_value_t *v = top;
  const char *p = path;
  while (*p != '\0') {
    size_t k = strcspn(p, ".[");
    if (k > 0) {
      const cyaml_schema_field_t *f;
      if (v->type != CYAML_MAPPING) return NULL;
      for (f = v->mapping.fields; f->key != NULL; f++)
        if (strlen(f->key) == k && strncmp(f->key, p, k) == 0) break;
      if (f->key == NULL) return NULL;
      v = &f->value;
      p += k;
    }
    while (*p == '[') {
      if (v->type != CYAML_SEQUENCE && v->type != CYAML_SEQUENCE_FIXED) return NULL;
      v = v->sequence.entry;
      p += strcspn(p, "]");
      if (*p == ']') p++;
    }
    if (*p == '.') p++;
  }
  return v;
}

/* "a, b, c" or "a, b<last>c" of count names. */
static void list_names(const char *(*name)(const cyaml_schema_value_t *, size_t),
                       const cyaml_schema_value_t *v, size_t count, const char *last, char *buf,
                       size_t n) {
  size_t used = 0;
  buf[0] = '\0';
  for (size_t i = 0; i < count && used < n; i++) {
    int k = snprintf(buf + used, n - used, "%s%s",
                     i == 0                           ? ""
                     : i + 1 == count && last != NULL ? last
                                                      : ", ",
                     name(v, i));
    used += k < 0 ? 0 : (size_t)k;
  }
}

static const char *key_name(const cyaml_schema_value_t *v, size_t i) {
  return v->mapping.fields[i].key;
}

static const char *enum_name(const cyaml_schema_value_t *v, size_t i) {
  return v->enumeration.strings[i].str;
}

int bench_yaml_schema_fail(const bench_yaml_doc_t *d, int code, const cyaml_schema_value_t *top,
                           const bench_yaml_cyerr_t *ce) {
  char list[512];
  if (ce->kind == BYAML_CY_UNKNOWN_KEY) {
    bench_yaml_list_keys(bench_yaml_schema_at(top, ce->path), NULL, list, sizeof list);
    return bench_yaml_fail(d, code, ce->line, ce->col, ce->full,
                           "unknown key '%s' in %s%s%s; allowed keys: %s", ce->key,
                           ce->path[0] != '\0' ? "'" : "the top level", ce->path,
                           ce->path[0] != '\0' ? "'" : "", list);
  }
  if (ce->kind == BYAML_CY_MISSING)
    return bench_yaml_fail(
        d, code, ce->line, ce->col, ce->full, "required field is missing from %s%s%s",
        ce->encl[0] != '\0' ? "'" : "the top level", ce->encl, ce->encl[0] != '\0' ? "'" : "");
  return 0;
}

void bench_yaml_list_keys(const cyaml_schema_value_t *v, const char *last, char *buf, size_t n) {
  size_t count = 0;
  buf[0] = '\0';
  if (v == NULL || v->type != CYAML_MAPPING) return;
  while (v->mapping.fields[count].key != NULL)
    count++;
  list_names(key_name, v, count, last, buf, n);
}

void bench_yaml_list_enum(const cyaml_schema_value_t *v, const char *last, char *buf, size_t n) {
  list_names(enum_name, v, v->enumeration.count, last, buf, n);
}
