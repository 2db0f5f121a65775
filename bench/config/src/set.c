/*
 * set.c - scenario and vehicle parameters set from outside their files
 * (hug/bench_set.h, fixtures/scenarios/SETTING.md).
 *
 * A set edits the YAML document: the text is parsed into libyaml's node
 * tree, the key is walked down the tree beside the file's libcyaml schema
 * (schemas.h: an unknown key is found there, with a suggestion), one
 * scalar is replaced (or a field added), and the tree is written back as
 * text.  The loaders then read that text as they read a file.
 */
#include "hug/bench_set.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#include <yaml.h>

#include "hug/bench_input.h"
#include "hug/bench_unit.h"
#include "hug/bench_vehicle.h"
#include "hug/bench_yaml.h"
#include "schemas.h"

#define MAX_FILE (1u << 20)

struct scn_set {
  char path[SCN_PATH_MAX];
  char *scn, *veh; /* the documents' text */
  size_t scn_len, veh_len;
  char vpath[SCN_PATH_MAX]; /* the vehicle file, resolved */
  int veh_edited;
};

static int failf(char *err, size_t n, int code, const char *fmt, ...) BYAML_PRINTF(4, 5);
static int failf(char *err, size_t n, int code, const char *fmt, ...) {
  if (err != NULL && n > 0) {
    va_list ap;
    va_start(ap, fmt);
    (void)vsnprintf(err, n, fmt, ap);
    va_end(ap);
  }
  return code;
}

static int read_all(const char *path, char **out, size_t *len, char *err, size_t errlen) {
  char why[256];
  struct stat st;
  int fd = bench_input_open(path, MAX_FILE, &st, why, sizeof why);
  if (fd < 0) return failf(err, errlen, SCN_EIO, "%s", why);
  char *buf = malloc((size_t)st.st_size + 1u);
  size_t n = 0;
  if (buf == NULL) {
    close(fd);
    return failf(err, errlen, SCN_ENOMEM, "%s: out of memory", path);
  }
  while (n < (size_t)st.st_size) {
    ssize_t k = read(fd, buf + n, (size_t)st.st_size - n);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) break;
    n += (size_t)k;
  }
  close(fd);
  buf[n] = '\0';
  *out = buf;
  *len = n;
  return SCN_OK;
}

int bench_set_open(const char *path, bench_set_t **out, char *err, size_t errlen) {
  if (path == NULL || out == NULL) return failf(err, errlen, SCN_EINVAL, "bench_set_open: NULL");
  *out = NULL;
  scn_scenario_t *tmp = malloc(sizeof *tmp);
  bench_set_t *s = calloc(1, sizeof *s);
  int rc = tmp != NULL && s != NULL ? SCN_OK : failf(err, errlen, SCN_ENOMEM, "out of memory");
  if (rc == SCN_OK && strlen(path) >= sizeof s->path)
    rc = failf(err, errlen, SCN_EIO, "%.80s...: the path is longer than %zu bytes", path,
               sizeof s->path - 1);
  if (rc == SCN_OK) rc = bench_scenario_load(path, tmp, err, errlen);
  if (rc == SCN_OK && strlen(tmp->vehicle) >= sizeof s->vpath)
    rc = failf(err, errlen, SCN_EIO, "%s: the vehicle's path is longer than %zu bytes", path,
               sizeof s->vpath - 1);
  if (rc == SCN_OK) {
    bench_yaml_copy(s->path, sizeof s->path, path);
    bench_yaml_copy(s->vpath, sizeof s->vpath, tmp->vehicle);
    rc = read_all(path, &s->scn, &s->scn_len, err, errlen);
  }
  if (rc == SCN_OK) rc = read_all(s->vpath, &s->veh, &s->veh_len, err, errlen);
  free(tmp);
  if (rc != SCN_OK) {
    bench_set_close(s);
    return rc;
  }
  *out = s;
  return SCN_OK;
}

static char *dup_text(const char *t, size_t n) {
  char *c = malloc(n + 1);
  if (c != NULL) {
    memcpy(c, t, n);
    c[n] = '\0';
  }
  return c;
}

int bench_set_copy(const bench_set_t *s, bench_set_t **out, char *err, size_t errlen) {
  if (s == NULL || out == NULL) return failf(err, errlen, SCN_EINVAL, "bench_set_copy: NULL");
  bench_set_t *c = malloc(sizeof *c);
  *out = NULL;
  if (c != NULL) {
    *c = *s;
    c->scn = dup_text(s->scn, s->scn_len);
    c->veh = dup_text(s->veh, s->veh_len);
  }
  if (c == NULL || c->scn == NULL || c->veh == NULL) {
    bench_set_close(c);
    return failf(err, errlen, SCN_ENOMEM, "out of memory");
  }
  *out = c;
  return SCN_OK;
}

void bench_set_close(bench_set_t *s) {
  if (s == NULL) return;
  free(s->scn);
  free(s->veh);
  free(s);
}

/* ======================================================================
 * Documents: text <-> libyaml's node tree
 * ====================================================================== */
static int parse_doc(const char *text, size_t len, yaml_document_t *d) {
  yaml_parser_t p;
  if (!yaml_parser_initialize(&p)) return -1;
  yaml_parser_set_input_string(&p, (const unsigned char *)text, len);
  int ok = yaml_parser_load(&p, d);
  yaml_parser_delete(&p);
  if (!ok) return -1;
  if (yaml_document_get_root_node(d) == NULL) {
    yaml_document_delete(d);
    return -1;
  }
  return 0;
}

typedef struct {
  char *buf;
  size_t len, cap;
} obuf_t;

static int write_out(void *ctx, unsigned char *b, size_t n) {
  obuf_t *o = ctx;
  if (o->len + n + 1 > o->cap) {
    size_t cap = (o->len + n + 1) * 2;
    char *nb = realloc(o->buf, cap);
    if (nb == NULL) return 0;
    o->buf = nb;
    o->cap = cap;
  }
  memcpy(o->buf + o->len, b, n);
  o->len += n;
  o->buf[o->len] = '\0';
  return 1;
}

/* Writes d as text into *text (freed first) and deletes d. */
static int emit_doc(yaml_document_t *d, char **text, size_t *len) {
  yaml_emitter_t e;
  obuf_t o = {0};
  int ok = yaml_emitter_initialize(&e);
  if (!ok) {
    yaml_document_delete(d);
    return -1;
  }
  yaml_emitter_set_output(&e, write_out, &o);
  yaml_emitter_set_width(&e, -1);
  yaml_emitter_set_unicode(&e, 1);
  ok = yaml_emitter_open(&e) && yaml_emitter_dump(&e, d) && yaml_emitter_close(&e) &&
       yaml_emitter_flush(&e);
  yaml_emitter_delete(&e);
  if (!ok) {
    yaml_document_delete(d); /* (yaml_emitter_dump deletes it on success) */
    free(o.buf);
    return -1;
  }
  free(*text);
  *text = o.buf;
  *len = o.len;
  return 0;
}

static yaml_node_t *node(yaml_document_t *d, int id) {
  return yaml_document_get_node(d, id);
}

static const char *scalar(yaml_document_t *d, int id) {
  yaml_node_t *n = node(d, id);
  return n != NULL && n->type == YAML_SCALAR_NODE ? (const char *)n->data.scalar.value : NULL;
}

/* The value of key in mapping m, or 0. */
static int map_get(yaml_document_t *d, int m, const char *key) {
  yaml_node_t *n = node(d, m);
  if (n == NULL || n->type != YAML_MAPPING_NODE) return 0;
  for (yaml_node_pair_t *p = n->data.mapping.pairs.start; p < n->data.mapping.pairs.top; p++) {
    const char *k = scalar(d, p->key);
    if (k != NULL && strcmp(k, key) == 0) return p->value;
  }
  return 0;
}

static int new_scalar(yaml_document_t *d, const char *v, yaml_scalar_style_t style) {
  return yaml_document_add_scalar(d, NULL, (yaml_char_t *)(uintptr_t)v, (int)strlen(v), style);
}

/* Replaces the text of scalar node id. */
static int set_scalar(yaml_document_t *d, int id, const char *v, yaml_scalar_style_t style) {
  yaml_node_t *n = node(d, id);
  size_t l = strlen(v);
  yaml_char_t *c = malloc(l + 1);
  if (n == NULL || n->type != YAML_SCALAR_NODE || c == NULL) {
    free(c);
    return -1;
  }
  memcpy(c, v, l + 1);
  free(n->data.scalar.value);
  n->data.scalar.value = c;
  n->data.scalar.length = l;
  n->data.scalar.style = style;
  return 0;
}

/* ======================================================================
 * Keys
 * ====================================================================== */
typedef struct {
  char name[64];
  int n_sel;
  char sel[2][64]; /* [SEL] after the name */
} seg_t;

/* Splits the next segment of *k; advances *k past it and its dot. */
static int next_seg(const char **k, seg_t *s, char *err, size_t errlen) {
  const char *p = *k;
  size_t n = 0;
  memset(s, 0, sizeof *s);
  while (*p && *p != '.' && *p != '[') {
    if (n + 1 >= sizeof s->name) return failf(err, errlen, SCN_ESCHEMA, "key segment too long");
    s->name[n++] = *p++;
  }
  if (n == 0) return failf(err, errlen, SCN_ESCHEMA, "empty key segment (a key is a.b[ID].c)");
  while (*p == '[') {
    const char *e = strchr(p, ']');
    size_t l = e != NULL ? (size_t)(e - p - 1) : 0;
    if (e == NULL || l == 0 || l >= sizeof s->sel[0] || s->n_sel == 2)
      return failf(err, errlen, SCN_ESCHEMA, "bad list selector after '%s': [INDEX] or [ID]",
                   s->name);
    memcpy(s->sel[s->n_sel], p + 1, l);
    s->sel[s->n_sel++][l] = '\0';
    p = e + 1;
  }
  if (*p == '.') {
    p++;
    if (!*p) return failf(err, errlen, SCN_ESCHEMA, "the key ends with '.'");
  } else if (*p) {
    return failf(err, errlen, SCN_ESCHEMA, "unexpected '%c' in the key", *p);
  }
  *k = p;
  return SCN_OK;
}

static const cyaml_schema_field_t *field_of(const cyaml_schema_value_t *v, const char *key) {
  if (v == NULL || v->type != CYAML_MAPPING) return NULL;
  for (const cyaml_schema_field_t *f = v->mapping.fields; f->key != NULL; f++)
    if (strcmp(f->key, key) == 0) return f;
  return NULL;
}

static int unknown_key(const cyaml_schema_value_t *v, const char *where, const char *key, char *err,
                       size_t errlen) {
  const char *names[64];
  size_t n = 0;
  char hint[96] = "";
  for (const cyaml_schema_field_t *f = v->mapping.fields; f->key != NULL && n < 64; f++)
    names[n++] = f->key;
  bench_yaml_suggest(hint, sizeof hint, key, names, n, sizeof names[0]);
  if (hint[0] == '\0') {
    char keys[512];
    bench_yaml_list_keys(v, " or ", keys, sizeof keys);
    snprintf(hint, sizeof hint, " (%.80s)", keys);
  }
  return failf(err, errlen, SCN_ESCHEMA, "unknown key '%s'%s%s%s%s", key, where[0] ? " in '" : "",
               where, where[0] ? "'" : "", hint);
}

static int is_quantity(const cyaml_schema_value_t *v) {
  return v != NULL && v->type == CYAML_MAPPING && field_of(v, "value") != NULL &&
         field_of(v, "unit") != NULL;
}

/* The entry of sequence node q that sel names: an index, or the entry
 * whose id, name or fault is sel.  0 when none (the reason in err). */
static int pick_entry(yaml_document_t *d, int q, const char *list, const char *sel, char *err,
                      size_t errlen) {
  yaml_node_t *n = node(d, q);
  if (n == NULL || n->type != YAML_SEQUENCE_NODE) {
    failf(err, errlen, SCN_ESCHEMA, "'%s' is not a list", list);
    return 0;
  }
  int count = (int)(n->data.sequence.items.top - n->data.sequence.items.start);
  char *end;
  long i = strtol(sel, &end, 10);
  if (*end == '\0') {
    if (i < 0 || i >= count) {
      failf(err, errlen, SCN_ERANGE, "'%s' has no entry %ld (it has %d, from 0)", list, i, count);
      return 0;
    }
    return n->data.sequence.items.start[i];
  }
  static const char *const k_names[] = {"id", "name", "fault"};
  const char *seen[SCN_MAX_EVENTS + SCN_MAX_CHECKS];
  size_t ns = 0;
  int found = 0, twice = 0;
  for (int k = 0; k < count; k++) {
    int e = n->data.sequence.items.start[k];
    for (size_t f = 0; f < 3; f++) {
      const char *v = scalar(d, map_get(d, e, k_names[f]));
      if (v == NULL) continue;
      if (ns < sizeof seen / sizeof seen[0]) seen[ns++] = v;
      if (strcmp(v, sel) == 0) {
        twice |= found != 0;
        if (!found) found = e;
      }
      break;
    }
  }
  if (twice) {
    failf(err, errlen, SCN_ESCHEMA, "more than one entry of '%s' is '%s': name it by its index",
          list, sel);
    return 0;
  }
  if (!found) {
    char hint[96];
    bench_yaml_suggest(hint, sizeof hint, sel, seen, ns, sizeof seen[0]);
    failf(err, errlen, SCN_ESCHEMA, "'%s' has no entry '%s'%s", list, sel, hint);
  }
  return found;
}

/* Where a key leads. */
typedef struct {
  yaml_document_t *d;
  int in_vehicle;
  int parent;                      /* the mapping that holds (or would hold) it */
  char last[64];                   /* its key in parent */
  int id;                          /* its node, 0 when absent */
  const cyaml_schema_value_t *sch; /* its schema; NULL under an ignored mapping (params) */
  int in_params;                   /* under timeline[i].params */
  int vec;                         /* a quantity's vector entry, or -1 */
  char canon[SCN_SET_KEY_MAX];     /* the path with list entries by index: "checks[2].band[1]" */
  char event_fault[SCN_ID_MAX];    /* in_params: the event's fault ("" for set) */
} target_t;

static int step_list(target_t *t, int *cur, const cyaml_schema_value_t **sch, const char *sel,
                     char *err, size_t errlen) {
  int e = pick_entry(t->d, *cur, t->canon, sel, err, errlen);
  if (e == 0) return sel[strspn(sel, "0123456789-")] == '\0' ? SCN_ERANGE : SCN_ESCHEMA;
  yaml_node_t *q = node(t->d, *cur);
  long idx = 0;
  while (q->data.sequence.items.start[idx] != e)
    idx++;
  size_t l = strlen(t->canon);
  snprintf(t->canon + l, sizeof t->canon - l, "[%ld]", idx);
  *cur = e;
  *sch = *sch != NULL ? (*sch)->sequence.entry : NULL;
  return SCN_OK;
}

/* Walks key down d beside schema top.  The last field may be absent (id 0). */
static int walk(yaml_document_t *d, const cyaml_schema_value_t *top, const char *key, target_t *t,
                char *err, size_t errlen) {
  const char *k = key;
  int cur = 1; /* the root node */
  const cyaml_schema_value_t *sch = top;
  t->d = d;
  t->vec = -1;
  t->canon[0] = '\0';
  while (*k) {
    seg_t s;
    int rc = next_seg(&k, &s, err, errlen);
    if (rc != SCN_OK) return rc;
    if (cur == 0)
      return failf(err, errlen, SCN_ESCHEMA, "'%s' is not in the file: set it whole", t->canon);
    const cyaml_schema_value_t *fs = NULL;
    if (!t->in_params) {
      if (sch == NULL || sch->type != CYAML_MAPPING)
        return failf(err, errlen, SCN_ESCHEMA, "'%s' has no fields ('%s' is not one)", t->canon,
                     s.name);
      const cyaml_schema_field_t *f = field_of(sch, s.name);
      if (f == NULL) return unknown_key(sch, t->canon, s.name, err, errlen);
      fs = &f->value;
      if (fs->type == CYAML_IGNORE) t->in_params = 1, fs = NULL;
    }
    /* a quantity's value is the quantity: one spelling for both */
    int quantity_value = sch != NULL && is_quantity(sch) && strcmp(s.name, "value") == 0;
    if (quantity_value) {
    } else if (t->canon[0]) {
      bench_yaml_join(t->canon, sizeof t->canon, t->canon, s.name);
    } else {
      bench_yaml_copy(t->canon, sizeof t->canon, s.name);
    }
    t->parent = cur;
    bench_yaml_copy(t->last, sizeof t->last, s.name);
    int next = map_get(d, cur, s.name);
    if (t->in_params && fs == NULL && strcmp(s.name, "params") == 0) {
      const char *f = scalar(d, map_get(d, cur, "fault"));
      bench_yaml_copy(t->event_fault, sizeof t->event_fault, f != NULL ? f : "");
      if (!*k) return failf(err, errlen, SCN_ESCHEMA, "name a parameter: params.NAME");
      if (next == 0) { /* no params yet: a mapping to add it to */
        next = yaml_document_add_mapping(d, NULL, YAML_FLOW_MAPPING_STYLE);
        int kid = new_scalar(d, "params", YAML_PLAIN_SCALAR_STYLE);
        yaml_document_append_mapping_pair(d, cur, kid, next);
      }
    }
    cur = next;
    sch = fs;
    for (int i = 0; i < s.n_sel; i++) {
      if (sch != NULL && is_quantity(sch) && i == 0) { /* a vector quantity's entry */
        const cyaml_schema_field_t *vf = field_of(sch, "value");
        if (vf == NULL) /* is_quantity() found it: a schema without it is not one */
          return failf(err, errlen, SCN_ESCHEMA, "'%s' has no value", t->canon);
        char *end;
        long v = strtol(s.sel[i], &end, 10);
        long nmax = vf->value.type == CYAML_SEQUENCE_FIXED ? (long)vf->value.sequence.max : 0;
        if (*end || v < 0 || v >= nmax)
          return failf(err, errlen, nmax ? SCN_ERANGE : SCN_ESCHEMA,
                       nmax ? "'%s' has entries 0 .. %ld" : "'%s' is a single value%.0ld", t->canon,
                       nmax - 1);
        t->vec = (int)v;
        size_t l = strlen(t->canon);
        snprintf(t->canon + l, sizeof t->canon - l, "[%ld]", v);
        if (*k) return failf(err, errlen, SCN_ESCHEMA, "nothing below '%s'", t->canon);
        break;
      }
      if (sch != NULL && sch->type != CYAML_SEQUENCE && sch->type != CYAML_SEQUENCE_FIXED)
        return failf(err, errlen, SCN_ESCHEMA, "'%s' is not a list", t->canon);
      if (cur == 0) return failf(err, errlen, SCN_ESCHEMA, "'%s' is not in the file", t->canon);
      int rc2 = step_list(t, &cur, &sch, s.sel[i], err, errlen);
      if (rc2 != SCN_OK) return rc2;
      t->parent = 0; /* a list entry is replaced, never added */
    }
  }
  t->id = cur;
  t->sch = sch;
  return SCN_OK;
}

static scn_key_kind_t kind_of(const target_t *t) {
  const cyaml_schema_value_t *v = t->sch;
  if (t->in_params || v == NULL) return SCN_KEY_NUMBER;
  if (is_quantity(v)) return SCN_KEY_QUANTITY;
  switch (v->type) {
  case CYAML_INT:
    return SCN_KEY_INTEGER;
  case CYAML_FLOAT:
    return SCN_KEY_NUMBER;
  case CYAML_ENUM:
    return SCN_KEY_ENUM;
  case CYAML_SEQUENCE:
  case CYAML_SEQUENCE_FIXED:
    return SCN_KEY_LIST;
  default:
    return SCN_KEY_TEXT;
  }
}

/* The shortest of %.15g .. %.17g that reads back as x. */
static void fmt_num(char *buf, size_t n, double x) {
  for (int p = 15; p <= 17; p++) {
    snprintf(buf, n, "%.*g", p, x);
    if (strtod(buf, NULL) == x) return;
  }
}

/* A number: the whole text, finite. */
static int parse_num(const char *v, double *x, const char **rest) {
  char *end;
  while (*v == ' ')
    v++;
  errno = 0;
  *x = strtod(v, &end);
  if (end == v || errno == ERANGE || !isfinite(*x) ||
      !bench_yaml_decimal(v, (size_t)(end - v), BYAML_NUM_REAL))
    return -1;
  while (*end == ' ')
    end++;
  if (rest != NULL) *rest = end;
  return rest == NULL && *end ? -1 : 0;
}

/* value as the new text of a number whose present text is old (NULL:
 * absent): a number, or "*F" times old. */
static int number_text(const char *value, const char *old, int integer, char *out, size_t n,
                       char *err, size_t errlen) {
  double x, f;
  if (value[0] == '*') {
    if (integer)
      return failf(err, errlen, SCN_ESCHEMA, "a multiplier applies to numbers, this is an integer");
    if (parse_num(value + 1, &f, NULL) != 0)
      return failf(err, errlen, SCN_ESCHEMA, "'%s' is not a multiplier (*NUMBER)", value);
    if (old == NULL || parse_num(old, &x, NULL) != 0)
      return failf(err, errlen, SCN_ESCHEMA, "no number in the file to multiply");
    fmt_num(out, n, x * f);
    return SCN_OK;
  }
  if (integer) {
    char *end;
    errno = 0;
    long long v = strtoll(value, &end, 10);
    if (end == value || *end || errno == ERANGE)
      return failf(err, errlen, SCN_ESCHEMA, "'%s' is not an integer", value);
    snprintf(out, n, "%lld", v);
    return SCN_OK;
  }
  if (parse_num(value, &x, NULL) != 0)
    return failf(err, errlen, SCN_ESCHEMA, "'%s' is not a number", value);
  if (strlen(value) >= n) return failf(err, errlen, SCN_ESCHEMA, "'%s': too many digits", value);
  bench_yaml_copy(out, n, value);
  return SCN_OK;
}

/* The new node of an absent field: a quantity needs its unit. */
static int add_field(target_t *t, scn_key_kind_t kind, const char *value, char *err,
                     size_t errlen) {
  yaml_document_t *d = t->d;
  char num[64];
  int vid;
  if (t->parent == 0) return failf(err, errlen, SCN_ESCHEMA, "'%s' is not in the file", t->canon);
  if (kind == SCN_KEY_QUANTITY) {
    double x;
    const char *unit;
    if (value[0] == '*')
      return failf(err, errlen, SCN_ESCHEMA, "no number in the file to multiply");
    if (t->vec >= 0) return failf(err, errlen, SCN_ESCHEMA, "'%s' is not in the file", t->canon);
    if (parse_num(value, &x, &unit) != 0)
      return failf(err, errlen, SCN_ESCHEMA, "'%s' is not a number", value);
    if (!*unit)
      return failf(err, errlen, SCN_ESCHEMA,
                   "not in the file: give the value with its unit (e.g. '%s m')", value);
    int w = snprintf(num, sizeof num, "%.*s", (int)(unit - value), value);
    if (w < 0 || (size_t)w >= sizeof num)
      return failf(err, errlen, SCN_ESCHEMA, "'%s': too many digits", value);
    num[strcspn(num, " ")] = '\0';
    vid = yaml_document_add_mapping(d, NULL, YAML_FLOW_MAPPING_STYLE);
    int a = new_scalar(d, "value", YAML_PLAIN_SCALAR_STYLE),
        b = new_scalar(d, num, YAML_PLAIN_SCALAR_STYLE);
    yaml_document_append_mapping_pair(d, vid, a, b);
    a = new_scalar(d, "unit", YAML_PLAIN_SCALAR_STYLE);
    b = new_scalar(d, unit, YAML_DOUBLE_QUOTED_SCALAR_STYLE);
    yaml_document_append_mapping_pair(d, vid, a, b);
    if (t->in_vehicle) {
      a = new_scalar(d, "source", YAML_PLAIN_SCALAR_STYLE);
      b = new_scalar(d, "set on the command line", YAML_DOUBLE_QUOTED_SCALAR_STYLE);
      yaml_document_append_mapping_pair(d, vid, a, b);
    }
  } else if (kind == SCN_KEY_LIST) {
    return failf(err, errlen, SCN_ESCHEMA, "'%s' is not in the file", t->canon);
  } else if (kind == SCN_KEY_NUMBER || kind == SCN_KEY_INTEGER) {
    int rc = number_text(value, NULL, kind == SCN_KEY_INTEGER, num, sizeof num, err, errlen);
    if (rc != SCN_OK) return rc;
    vid = new_scalar(d, num, YAML_PLAIN_SCALAR_STYLE);
  } else {
    vid = new_scalar(
        d, value, kind == SCN_KEY_ENUM ? YAML_PLAIN_SCALAR_STYLE : YAML_DOUBLE_QUOTED_SCALAR_STYLE);
  }
  int kid = new_scalar(d, t->last, YAML_PLAIN_SCALAR_STYLE);
  return yaml_document_append_mapping_pair(d, t->parent, kid, vid)
             ? SCN_OK
             : failf(err, errlen, SCN_ENOMEM, "out of memory");
}

/* "[a, b, ...]" as the items of sequence node q (same count). */
static int set_list(target_t *t, const char *value, char *err, size_t errlen) {
  yaml_node_t *q = node(t->d, t->id);
  size_t l = strlen(value);
  if (q == NULL || q->type != YAML_SEQUENCE_NODE || l < 2 || value[0] != '[' || value[l - 1] != ']')
    return failf(err, errlen, SCN_ESCHEMA, "'%s' is not a list [A, B, ...]", value);
  char buf[SCN_SET_VALUE_MAX];
  snprintf(buf, sizeof buf, "%.*s", (int)(l - 2), value + 1);
  int items[SCN_MAX_CHECKS], n = 0;
  for (char *tok = strtok(buf, ","); tok != NULL && n < SCN_MAX_CHECKS; tok = strtok(NULL, ",")) {
    while (*tok == ' ')
      tok++;
    size_t e = strlen(tok);
    while (e > 0 && tok[e - 1] == ' ')
      tok[--e] = '\0';
    items[n++] = new_scalar(t->d, tok, YAML_PLAIN_SCALAR_STYLE);
  }
  q = node(t->d, t->id); /* (adding nodes may move them) */
  q->data.sequence.items.top = q->data.sequence.items.start;
  for (int i = 0; i < n; i++)
    if (!yaml_document_append_sequence_item(t->d, t->id, items[i]))
      return failf(err, errlen, SCN_ENOMEM, "out of memory");
  return SCN_OK;
}

/* Sets the target's value. */
static int set_value(target_t *t, const char *value, char *err, size_t errlen) {
  scn_key_kind_t kind = kind_of(t);
  char num[64];
  int rc;
  if (t->id == 0) return add_field(t, kind, value, err, errlen);
  yaml_node_t *n = node(t->d, t->id);
  if (kind == SCN_KEY_LIST) return set_list(t, value, err, errlen);
  if (kind == SCN_KEY_QUANTITY) {
    int vid = map_get(t->d, t->id, "value");
    yaml_node_t *vn = node(t->d, vid);
    const char *unit = "";
    double x;
    if (vn != NULL && t->vec >= 0) {
      if (vn->type != YAML_SEQUENCE_NODE ||
          vn->data.sequence.items.top - vn->data.sequence.items.start <= t->vec)
        return failf(err, errlen, SCN_ESCHEMA, "'%s': the file's value is not a vector", t->canon);
      vid = vn->data.sequence.items.start[t->vec];
    } else if (vn != NULL && vn->type != YAML_SCALAR_NODE) {
      return failf(err, errlen, SCN_ESCHEMA, "'%s' is a vector: set one entry, %s[0]", t->canon,
                   t->canon);
    }
    if (value[0] != '*' && parse_num(value, &x, &unit) != 0)
      return failf(err, errlen, SCN_ESCHEMA,
                   "'%s' is not a number (NUMBER, NUMBER UNIT or *FACTOR)", value);
    char nb[SCN_SET_VALUE_MAX];
    bench_yaml_copy(nb, sizeof nb, value); /* (value is shorter: bench_set_apply() checked) */
    if (value[0] != '*') {
      nb[unit - value] = '\0';
      nb[strcspn(nb, " ")] = '\0';
    }
    if ((rc = number_text(nb, scalar(t->d, vid), 0, num, sizeof num, err, errlen)) != SCN_OK)
      return rc;
    if (set_scalar(t->d, vid, num, YAML_PLAIN_SCALAR_STYLE) != 0)
      return failf(err, errlen, SCN_ENOMEM, "out of memory");
    if (*unit) {
      int uid = map_get(t->d, t->id, "unit");
      if (uid == 0 || set_scalar(t->d, uid, unit, YAML_DOUBLE_QUOTED_SCALAR_STYLE) != 0)
        return failf(err, errlen, SCN_ESCHEMA, "'%s' has no unit to replace", t->canon);
    }
    return SCN_OK;
  }
  if (n->type != YAML_SCALAR_NODE)
    return failf(err, errlen, SCN_ESCHEMA, "'%s' is not a single value: set a field below it",
                 t->canon);
  if (kind == SCN_KEY_NUMBER || kind == SCN_KEY_INTEGER) {
    rc = number_text(value, scalar(t->d, t->id), kind == SCN_KEY_INTEGER, num, sizeof num, err,
                     errlen);
    if (rc != SCN_OK) return rc;
    return set_scalar(t->d, t->id, num, YAML_PLAIN_SCALAR_STYLE) == 0
               ? SCN_OK
               : failf(err, errlen, SCN_ENOMEM, "out of memory");
  }
  return set_scalar(t->d, t->id, value,
                    kind == SCN_KEY_ENUM ? YAML_PLAIN_SCALAR_STYLE
                                         : YAML_DOUBLE_QUOTED_SCALAR_STYLE) == 0
             ? SCN_OK
             : failf(err, errlen, SCN_ENOMEM, "out of memory");
}

/* The document and schema a key belongs to, and the key inside it. */
static const char *doc_of(const bench_set_t *s, const char *key, int *in_vehicle, const char **text,
                          size_t *len, const cyaml_schema_value_t **top) {
  const char *k = bench_yaml_after(key, "vehicle.");
  *in_vehicle = k != NULL;
  *text = k != NULL ? s->veh : s->scn;
  *len = k != NULL ? s->veh_len : s->scn_len;
  *top = k != NULL ? bench_vehicle_schema() : bench_scenario_schema();
  return k != NULL ? k : key;
}

/* Parses key's document into *d and walks key down it into *t.  On a
 * parse error *d is not set up; else the caller deletes it. */
static int find_target(const bench_set_t *s, const char *key, yaml_document_t *d, target_t *t,
                       char *err, size_t errlen) {
  int in_vehicle;
  const char *text;
  size_t len;
  const cyaml_schema_value_t *top;
  const char *k = doc_of(s, key, &in_vehicle, &text, &len, &top);
  memset(t, 0, sizeof *t);
  t->in_vehicle = in_vehicle;
  if (parse_doc(text, len, d) != 0)
    return failf(err, errlen, SCN_EPARSE, "the %s file does not parse",
                 in_vehicle ? "vehicle" : "scenario");
  int rc = walk(d, top, k, t, err, errlen);
  return rc == SCN_EPARSE ? SCN_ESCHEMA : rc;
}

int bench_set_apply(bench_set_t *s, const char *key, const char *value, char *err, size_t errlen) {
  if (s == NULL || key == NULL || value == NULL)
    return failf(err, errlen, SCN_EINVAL, "bench_set_apply: NULL");
  if (err != NULL && errlen > 0) err[0] = '\0';
  if (strcmp(key, "vehicle") == 0)
    return failf(err, errlen, SCN_ESCHEMA,
                 "the vehicle file is not set on the command line (its fields are: vehicle.FIELD)");
  long bad = bench_yaml_utf8_bad(key, strlen(key));
  if (bad >= 0)
    return failf(err, errlen, SCN_ESCHEMA, "the key is not UTF-8 (byte %ld, 0x%02x)", bad + 1,
                 (unsigned)(unsigned char)key[bad]);
  if ((bad = bench_yaml_utf8_bad(value, strlen(value))) >= 0)
    return failf(err, errlen, SCN_ESCHEMA, "the value is not UTF-8 (byte %ld, 0x%02x)", bad + 1,
                 (unsigned)(unsigned char)value[bad]);
  char trimmed[SCN_SET_VALUE_MAX];
  size_t vl = strlen(value);
  while (*value == ' ' || *value == '\t')
    value++, vl--;
  while (vl > 0 && (value[vl - 1] == ' ' || value[vl - 1] == '\t'))
    vl--;
  if (vl >= sizeof trimmed) return failf(err, errlen, SCN_ESCHEMA, "the value is too long");
  memcpy(trimmed, value, vl);
  trimmed[vl] = '\0';
  value = trimmed;
  if (value[0] == '\0') return failf(err, errlen, SCN_ESCHEMA, "no value (only blanks)");
  yaml_document_t d;
  target_t t;
  int rc = find_target(s, key, &d, &t, err, errlen);
  if (rc == SCN_EPARSE) return rc;
  int in_vehicle = t.in_vehicle;
  if (rc == SCN_OK) rc = set_value(&t, value, err, errlen);
  if (rc != SCN_OK) {
    yaml_document_delete(&d);
    return rc;
  }
  char **dst = in_vehicle ? &s->veh : &s->scn;
  size_t *dlen = in_vehicle ? &s->veh_len : &s->scn_len;
  if (emit_doc(&d, dst, dlen) != 0)
    return failf(err, errlen, SCN_ENOMEM, "cannot write the document");
  if (in_vehicle) s->veh_edited = 1;
  return SCN_OK;
}

/* The scenario keys with a range of their own ([*]: any entry), SI. */
static const struct {
  const char *pattern, *si;
  double lo, hi;
  int lo_open, hi_open;
  int rel; /* 1: hi is the scenario's duration; 2: the vehicle's ballast, 3: shifter range */
} k_ranges[] = {
    {"environment.density", "kg/m^3", 900, 1100, 0, 0, 0},
    {"environment.seabed", "m", 0, 11000, 1, 0, 0},
    {"environment.current[*].depth", "m", 0, 11000, 0, 0, 0},
    {"environment.current[*].north", "m/s", -5, 5, 0, 0, 0},
    {"environment.current[*].east", "m/s", -5, 5, 0, 0, 0},
    {"initial.depth", "m", 0, 11000, 0, 0, 0},
    {"initial.ballast", "m^3", 0, 0, 0, 0, 2},
    {"initial.shifter", "m", 0, 0, 0, 0, 3},
    {"duration", "s", 0, SCN_MAX_DURATION, 1, 0, 0},
    {"timeline[*].at", "s", 0, 0, 0, 0, 1},
    {"checks[*].within", "s", 0, 0, 1, 0, 1},
    {"checks[*].limit", "s", 0, 0, 1, 0, 1},
    {"realtime.max_latency", "s", 0, 0, 0, 0, 0},
    {"instruments.power_supply.voltage", "V", 0, 0, 0, 0, 0},
    {"instruments.power_supply.current_limit", "A", 0, 0, 0, 0, 0},
    {"instruments.power_supply.board_min_voltage", "V", 0, 0, 0, 0, 0},
    {"instruments.power_supply.read_period", "s", 0.01, 10, 0, 0, 0},
};

/* path with every [N] as [*]. */
static void pattern_of(const char *path, char *out, size_t n) {
  size_t o = 0;
  for (const char *p = path; *p && o + 4 < n; p++) {
    if (*p == '[') {
      memcpy(out + o, "[*]", 3);
      o += 3;
      p = strchr(p, ']');
      if (p == NULL) break;
    } else {
      out[o++] = *p;
    }
  }
  out[o] = '\0';
}

static void key_range(const bench_set_t *s, const target_t *t, scn_key_info_t *info) {
  char pat[SCN_SET_KEY_MAX];
  if (t->in_vehicle) {
    bench_vehicle_field_t f;
    char field[SCN_SET_KEY_MAX];
    bench_yaml_copy(field, sizeof field, t->canon);
    field[strcspn(field, "[")] = '\0';
    if (bench_vehicle_field(field, &f) == BENCH_VEHICLE_OK) {
      info->si_unit = bench_unit_si((bench_unit_dim_t)f.dim);
      info->has_range = 1;
      info->lo = f.lo, info->hi = f.hi, info->lo_open = f.lo_open, info->hi_open = f.hi_open;
    }
    return;
  }
  if (t->in_params) {
    const char *unit;
    const char *name = strrchr(t->canon, '.') + 1;
    info->has_range =
        bench_scenario_param_range(t->event_fault[0] ? t->event_fault : NULL, name, &info->lo,
                                   &info->hi, &info->lo_open, &info->hi_open, &unit);
    return;
  }
  pattern_of(t->canon, pat, sizeof pat);
  for (size_t i = 0; i < sizeof k_ranges / sizeof k_ranges[0]; i++) {
    if (strcmp(k_ranges[i].pattern, pat) != 0) continue;
    info->si_unit = k_ranges[i].si;
    info->lo = k_ranges[i].lo, info->hi = k_ranges[i].hi;
    info->lo_open = k_ranges[i].lo_open, info->hi_open = k_ranges[i].hi_open;
    info->has_range = k_ranges[i].hi > k_ranges[i].lo || k_ranges[i].rel != 0;
    if (k_ranges[i].rel == 1) {
      scn_scenario_t *sc = malloc(sizeof *sc);
      info->has_range = sc != NULL && bench_set_load(s, sc, NULL, 0) == SCN_OK;
      if (info->has_range) info->hi = sc->duration;
      free(sc);
    } else if (k_ranges[i].rel > 1) {
      plant_params_t p;
      info->has_range = bench_vehicle_load_text(s->vpath, s->veh, s->veh_len, &p, NULL, NULL, NULL,
                                                0) == BENCH_VEHICLE_OK;
      info->lo = k_ranges[i].rel == 2 ? p.ballast_min : p.shifter_min;
      info->hi = k_ranges[i].rel == 2 ? p.ballast_max : p.shifter_max;
    }
    return;
  }
}

int bench_set_key(const bench_set_t *s, const char *key, scn_key_info_t *info, char *err,
                  size_t errlen) {
  if (s == NULL || key == NULL || info == NULL)
    return failf(err, errlen, SCN_EINVAL, "bench_set_key: NULL");
  yaml_document_t d;
  target_t t;
  int rc = find_target(s, key, &d, &t, err, errlen);
  if (rc == SCN_EPARSE) return rc;
  int in_vehicle = t.in_vehicle;
  if (rc == SCN_OK) {
    memset(info, 0, sizeof *info);
    info->kind = kind_of(&t);
    info->in_vehicle = in_vehicle;
    info->present = t.id != 0;
    int vid = info->kind == SCN_KEY_QUANTITY ? map_get(&d, t.id, "value") : t.id;
    yaml_node_t *vn = node(&d, vid);
    if (vn != NULL && vn->type == YAML_SEQUENCE_NODE && t.vec >= 0)
      vid = vn->data.sequence.items.start[t.vec];
    const char *v = vid ? scalar(&d, vid) : NULL;
    const char *u = info->kind == SCN_KEY_QUANTITY ? scalar(&d, map_get(&d, t.id, "unit")) : NULL;
    bench_yaml_copy(info->value, sizeof info->value, v != NULL ? v : "");
    bench_yaml_copy(info->unit, sizeof info->unit, u != NULL ? u : "");
    int w =
        snprintf(info->canon, sizeof info->canon, "%s%s", in_vehicle ? "vehicle." : "", t.canon);
    if (w < 0 || (size_t)w >= sizeof info->canon)
      rc = failf(err, errlen, SCN_ESCHEMA, "the key is too long");
    else
      key_range(s, &t, info);
  }
  yaml_document_delete(&d);
  return rc;
}

int bench_set_apply_num(bench_set_t *s, const char *key, double value, char *err, size_t errlen) {
  scn_key_info_t info;
  char v[96];
  int rc = bench_set_key(s, key, &info, err, errlen);
  if (rc != SCN_OK) return rc;
  if (!isfinite(value)) return failf(err, errlen, SCN_ERANGE, "not a finite number");
  fmt_num(v, sizeof v, value);
  if (info.kind == SCN_KEY_INTEGER) snprintf(v, sizeof v, "%.0f", value);
  if (info.kind == SCN_KEY_QUANTITY) {
    if (info.si_unit == NULL) return failf(err, errlen, SCN_ESCHEMA, "no SI unit known for it");
    size_t l = strlen(v);
    snprintf(v + l, sizeof v - l, " %s", info.si_unit);
  } else if (info.kind != SCN_KEY_NUMBER && info.kind != SCN_KEY_INTEGER) {
    return failf(err, errlen, SCN_ESCHEMA, "not a number field");
  }
  return bench_set_apply(s, key, v, err, errlen);
}

int bench_set_same_field(const char *a, const char *b) {
  size_t la = strlen(a), lb = strlen(b);
  if (la > lb) {
    const char *t = a;
    a = b, b = t;
    la = lb;
  }
  return strncmp(a, b, la) == 0 && (b[la] == '\0' || b[la] == '.' || b[la] == '[');
}

int bench_set_load(const bench_set_t *s, scn_scenario_t *out, char *err, size_t errlen) {
  if (s == NULL) return failf(err, errlen, SCN_EINVAL, "bench_set_load: NULL");
  return bench_scenario_load_text(s->path, s->scn, s->scn_len, s->veh_edited ? s->veh : NULL,
                                  s->veh_edited ? s->veh_len : 0, out, err, errlen);
}

const char *bench_set_vehicle_text(const bench_set_t *s, size_t *len) {
  if (s == NULL || !s->veh_edited) return NULL;
  if (len != NULL) *len = s->veh_len;
  return s->veh;
}

int bench_set_split(const char *arg, char *key, size_t keylen, char *value, size_t valuelen,
                    char *err, size_t errlen) {
  const char *eq = arg != NULL ? strchr(arg, '=') : NULL;
  if (eq == NULL) return failf(err, errlen, -1, "not KEY=VALUE");
  size_t kl = (size_t)(eq - arg);
  if (kl == 0) return failf(err, errlen, -1, "no key before '='");
  if (kl >= keylen) return failf(err, errlen, -1, "key too long");
  if (strlen(eq + 1) >= valuelen) return failf(err, errlen, -1, "value too long");
  memcpy(key, arg, kl);
  key[kl] = '\0';
  bench_yaml_copy(value, valuelen, eq + 1);
  if (!value[0]) return failf(err, errlen, -1, "no value after '='");
  return 0;
}
