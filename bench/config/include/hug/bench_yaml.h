/*
 * hug/bench_yaml.h - the YAML machinery the bench's file loaders share
 * (src/vehicle.c, src/scenario.c, src/psu_desc.c): reading the file,
 * pass 1 over libyaml's events (the line and column of every key and value
 * by its path), libcyaml's load and error log, positions, messages
 * "FILE:LINE:COL: field 'X': what is wrong", schema walking and "did you
 * mean" suggestions.  A loader describes its file kind once (bench_yaml_cfg_t:
 * the names and codes of its messages, the details in which the three
 * differ) and keeps its own schema, conversion and wording.
 *
 * Contract:
 *  - the caller owns the bench_yaml_doc_t (usually on its stack) and must not
 *    move it between bench_yaml_init() and bench_yaml_done(); bench_yaml_load() allocates
 *    the file's bytes and the marks of pass 1 and lets libcyaml allocate
 *    the data; bench_yaml_done() frees all of it.  For start-up, not for the
 *    real-time path.
 *  - no global state: two documents can be used from two threads at once;
 *    one document belongs to one thread at a time.
 *  - functions that can fail return 0 or the loader's own negative code
 *    from its bench_yaml_cfg_t (code.inval, .io, .parse, .schema, .nomem),
 *    having written the message to the caller's err buffer (when not NULL
 *    and errlen > 0: one line, no newline, truncated to errlen - 1).
 */
#ifndef HUG_BENCH_YAML_H
#define HUG_BENCH_YAML_H

#include <stdarg.h>
#include <stddef.h>

#include <cyaml/cyaml.h>

#ifdef __cplusplus
extern "C" {
#endif

#if defined(__GNUC__)
#define BYAML_PRINTF(f, a) __attribute__((format(printf, f, a)))
#else
#define BYAML_PRINTF(f, a)
#endif

#define BYAML_PATH_MAX 320    /* room of a recorded path: 8 levels of 39-byte keys */
#define BYAML_TEXT_MAX 64     /* a scalar's text kept by pass 1 (truncated) */
#define BYAML_DEPTH_MAX 32    /* the deepest nesting any file kind accepts */
#define BYAML_FRAMES_MAX 16   /* libcyaml backtrace frames kept */
#define BYAML_LOG_PATH 128    /* a path made of libcyaml's backtrace */
#define BYAML_NAME_MAX 64     /* bench_yaml_suggest() compares names shorter than this */
#define BYAML_KEYS_MAX 20000  /* default bench_yaml_cfg_t.keys_max */
#define BYAML_ITEMS_MAX 20000 /* default bench_yaml_cfg_t.items_max */

/* The details in which the file kinds differ (bench_yaml_cfg_t.flags). */
enum {
  /* the vehicle file's wording: a syntax error names the last key read and
   * explains a tab or bytes that are not text; an alias names its anchor;
   * a key that is not a plain name or is too long says more */
  BYAML_EXPLAIN = 1u << 0,
  /* a document that is a single value passes pass 1 (the schema refuses it) */
  BYAML_ROOT_SCALAR_OK = 1u << 1,
  /* a path with no recorded parent is placed at the document's top node, and
   * so is a field missing from the top level (else line 1, column 1) */
  BYAML_ROOT_POS = 1u << 2,
  /* libcyaml's backtrace path names list entries: "checks[2].signal" */
  BYAML_INDEX_PATHS = 1u << 3,
  /* pass 1 only finds positions and never fails: keys are named level by
   * level ("a.b", cut to key_max bytes each), inside mappings only (not in
   * lists), the later of a key given twice counts, a syntax error (kept for
   * bench_yaml_syntax()) or nesting beyond depth_max ends the recording, and
   * aliases, documents and odd keys are passed over */
  BYAML_POSITIONS_ONLY = 1u << 4,
  /* a file that grows while it is read is refused as too large (every kind
   * opens without blocking and reads regular files only: hug/bench_input.h) */
  BYAML_READ_REGULAR = 1u << 5,
  /* a read error is strerror() alone (else "cannot read: ...") */
  BYAML_READ_BARE_ERRNO = 1u << 6,
};

/* The loader's own return codes (negative). */
typedef struct {
  int inval, io, parse, schema, nomem;
} bench_yaml_codes_t;

/* One file kind: constant, static in its loader.  Zero picks the default. */
typedef struct {
  const char *api;         /* the loader's function: "api: NULL path" */
  const char *kind;        /* "vehicle": "a vehicle file holds one YAML document" */
  const char *not_mapping; /* pass 1 finds no mapping at the top (NULL: not checked) */
  const char *no_data;     /* libcyaml loads nothing (an empty document) */
  const char *too_large;   /* the file is over file_max bytes */
  const char *read_oom;    /* no memory for the file's bytes (NULL: "out of memory") */
  bench_yaml_codes_t code;
  unsigned flags;   /* BYAML_* above */
  size_t file_max;  /* the largest file accepted, bytes */
  size_t path_max;  /* a key path is shorter than this (<= BYAML_PATH_MAX; 0: 128) */
  size_t depth_max; /* the deepest nesting (<= BYAML_DEPTH_MAX; 0: that) */
  size_t key_max;   /* BYAML_POSITIONS_ONLY: bytes of a key that name it (0: all) */
  size_t msg_max;   /* bench_yaml_fail_at() cuts a message to msg_max - 1 (<= 512; 0: 512) */
  size_t keys_max;  /* the most keys in a file, all mappings (0: BYAML_KEYS_MAX) */
  size_t items_max; /* the most list entries in a file, all lists (0: BYAML_ITEMS_MAX) */
} bench_yaml_cfg_t;

/* Position of one key and its value, 1-based.  For list entries and for
 * the document's top node (path "") the key position is that of the value;
 * vl = 0 until the value is seen. */
typedef struct {
  char path[BYAML_PATH_MAX];
  char text[BYAML_TEXT_MAX]; /* a scalar value's text (truncated), else "" */
  unsigned kl, kc, vl, vc;
  int is_scalar;
} bench_yaml_mark_t;

/* One line of libcyaml's backtrace, innermost first. */
typedef struct {
  char kind; /* 'f' mapping field, 'm' mapping (before its first field), 's' list entry */
  char name[64];
  unsigned index;     /* 's': the entry, as libcyaml counts (from 1) */
  unsigned line, col; /* 0 when not given */
} bench_yaml_frame_t;

/* libcyaml's error log: its first message and the backtrace. */
typedef struct {
  int state;      /* 0 nothing yet, 1 message seen, 2 in the backtrace */
  char line[512]; /* the message as logged ("Load: ..."), without its line end */
  size_t n;
  bench_yaml_frame_t fr[BYAML_FRAMES_MAX];
} bench_yaml_log_t;

/* A libyaml syntax error (BYAML_POSITIONS_ONLY keeps it for bench_yaml_syntax()). */
typedef struct {
  int found;
  const char *problem; /* libyaml's (static) text, or NULL */
  unsigned line, col;
} bench_yaml_syntax_t;

/* One file being loaded.  Read-only for the loader but for err. */
typedef struct {
  const bench_yaml_cfg_t *cfg;
  const char *file; /* the path, for messages ("(null)" for NULL) */
  char *err;
  size_t errlen;
  unsigned char *buf; /* the file's bytes, NUL-terminated */
  size_t len;
  bench_yaml_mark_t *marks; /* pass 1, in document order; marks[0] is the top node */
  size_t n, cap;
  size_t *index, slots; /* the marks by path (a hash table of slots entries) */
  bench_yaml_syntax_t syntax;
  bench_yaml_log_t log;
  cyaml_config_t cy;
  /* bench_yaml_load()'s schema: pass 1 refuses a scalar that it types as a
   * number and that is not one to its last byte ("20abc", "1.5" for an
   * integer): "field 'F': not a number: 'TEXT'" (or "not an integer") */
  const cyaml_schema_value_t *schema;
  /* bench_yaml_use_text(): the document's bytes, read instead of the file */
  const char *text;
  size_t text_len;
} bench_yaml_doc_t;

/* Sets up d for path and clears err.  code.inval ("api: NULL path") when
 * path is NULL or missing is not: the name of the loader's argument that is
 * NULL ("out"); only bench_yaml_done() may follow then. */
int bench_yaml_init(bench_yaml_doc_t *d, const bench_yaml_cfg_t *cfg, const char *path,
                    const char *missing, char *err, size_t errlen);
/* After bench_yaml_init(): bench_yaml_load() takes the len bytes at text (which
 * must outlive the load) instead of reading the file; the path still names
 * it in messages and is what relative paths in it are resolved against.
 * The size cap (file_max) applies as to a file.  No allocation. */
void bench_yaml_use_text(bench_yaml_doc_t *d, const char *text, size_t len);
/* Frees the bytes, the marks and (when not NULL) data loaded with schema. */
void bench_yaml_done(bench_yaml_doc_t *d, const cyaml_schema_value_t *schema, void *data);

/* Pass 1: records every key and value (a hash table finds a path: the
 * pass takes time in proportion to the file); reports YAML syntax errors
 * (code.parse), a second document, aliases, keys that are not names, too
 * long or given twice, nesting beyond depth_max, more than keys_max keys or
 * items_max list entries ("more than N keys: not a KIND file", "more than
 * N list entries: ...", at the one too many) and a file that is no
 * mapping (code.schema), code.nomem.  See BYAML_POSITIONS_ONLY. */
int bench_yaml_prepass(bench_yaml_doc_t *d);
/* The translation of a libcyaml failure into the loader's message. */
typedef int (*bench_yaml_failure_fn)(bench_yaml_doc_t *d, cyaml_err_t e);
/* Reads the whole file into d->buf (code.io: it cannot be opened or read,
 * is not a regular file (a FIFO, a device, ...: never waited for) or is over
 * file_max; code.nomem), runs pass 1, then libcyaml against
 * schema into *data (NULL until then); a libcyaml failure returns
 * failure(d, e), an empty document cfg->no_data. */
int bench_yaml_load(bench_yaml_doc_t *d, const cyaml_schema_value_t *schema, void **data,
                    bench_yaml_failure_fn failure);

/* Messages.  err = "FILE:LINE:COL: field 'F': MSG" on one line: without
 * ":LINE:COL" when line is 0, without the field when it is NULL or "";
 * newlines and tabs become spaces.  All return code. */
int bench_yaml_fail(const bench_yaml_doc_t *d, int code, unsigned line, unsigned col,
                    const char *field, const char *fmt, ...) BYAML_PRINTF(6, 7);
enum { BYAML_KEY = 0, BYAML_VALUE = 1 };
/* At the key or the value (where) of path, naming path as the field; the
 * message is formatted first, cut to cfg->msg_max - 1. */
int bench_yaml_fail_at(const bench_yaml_doc_t *d, int code, const char *path, int where,
                       const char *fmt, ...) BYAML_PRINTF(5, 6);

/* Positions.  The mark at path, or NULL. */
const bench_yaml_mark_t *bench_yaml_find(const bench_yaml_doc_t *d, const char *path);
/* The key at path; else that of the nearest recorded parent ("a.b[2]" ->
 * "a.b" -> "a"); else the top node (BYAML_ROOT_POS) or 1:1. */
void bench_yaml_key_pos(const bench_yaml_doc_t *d, const char *path, unsigned *line, unsigned *col);
/* The value at path when recorded, else bench_yaml_key_pos(). */
void bench_yaml_value_pos(const bench_yaml_doc_t *d, const char *path, unsigned *line,
                          unsigned *col);

/* libcyaml's message without "Load: " ("" when it gave none). */
const char *bench_yaml_log_what(const bench_yaml_doc_t *d);
/* A libcyaml failure, sorted.  bench_yaml_cyaml_error() returns code.nomem
 * (message written) for CYAML_ERR_OOM, else 0 with *out filled in; the
 * message is the loader's.  what: the loader's copy of libcyaml's message
 * (cut to its own length), or NULL for bench_yaml_log_what(). */
typedef enum {
  BYAML_CY_OTHER,       /* see what */
  BYAML_CY_UNKNOWN_KEY, /* "Unexpected key: KEY" */
  BYAML_CY_MISSING,     /* "Missing required mapping field: KEY" */
} bench_yaml_cykind_t;
typedef struct {
  bench_yaml_cykind_t kind;
  const char *what;          /* libcyaml's message (the what given, or the log's) */
  const char *key;           /* UNKNOWN_KEY, MISSING: the key it names */
  char path[BYAML_LOG_PATH]; /* the backtrace's fields, outermost first */
  char encl[BYAML_LOG_PATH]; /* MISSING: the mapping that lacks key */
  char full[192];            /* UNKNOWN_KEY: path.key; MISSING: encl.key */
  unsigned line, col;        /* UNKNOWN_KEY: the key; MISSING: encl's key (or the top) */
} bench_yaml_cyerr_t;
int bench_yaml_cyaml_error(const bench_yaml_doc_t *d, cyaml_err_t e, const char *what,
                           bench_yaml_cyerr_t *out);
/* The one wording of libcyaml's two schema failures, for every loader
 * (top: the loader's schema, for the keys a mapping allows):
 *  UNKNOWN_KEY: "unknown key 'K' in 'PATH'; allowed keys: a, b, c" ("in the
 *    top level" at the top), field PATH.K, at the key;
 *  MISSING: "required field is missing from 'ENCL'" ("from the top
 *    level"), field ENCL.K, at ENCL's key (or the top).
 * Returns bench_yaml_fail()'s code for those two kinds, 0 for BYAML_CY_OTHER
 * (the loader words it: nothing written). */
int bench_yaml_schema_fail(const bench_yaml_doc_t *d, int code, const cyaml_schema_value_t *top,
                           const bench_yaml_cyerr_t *ce);
/* The dotted path of backtrace frames [skip, n), outermost first
 * (BYAML_INDEX_PATHS: with "[i]" for list entries, counted from 0). */
void bench_yaml_log_path(const bench_yaml_doc_t *d, size_t skip, char *out, size_t n);
/* The syntax error pass 1 met (BYAML_POSITIONS_ONLY), or NULL. */
const bench_yaml_syntax_t *bench_yaml_syntax(const bench_yaml_doc_t *d);

/* Schemas.  The schema of the value at a key path ("" = the top; "[i]"
 * steps into a list's entry), or NULL. */
const cyaml_schema_value_t *bench_yaml_schema_at(const cyaml_schema_value_t *top, const char *path);
/* The keys of a mapping schema (nothing for another one or NULL), or the
 * names of an enum schema, into buf: "a, b, c", or with last = " or ":
 * "a, b or c". */
void bench_yaml_list_keys(const cyaml_schema_value_t *v, const char *last, char *buf, size_t n);
void bench_yaml_list_enum(const cyaml_schema_value_t *v, const char *last, char *buf, size_t n);

/* Text.  Bounded copy, always NUL-terminated (n > 0). */
void bench_yaml_copy(char *dst, size_t n, const char *src);
/* out = parent.key (key alone when parent is ""), each cut to
 * BYAML_LOG_PATH bytes, the whole to n - 1. */
void bench_yaml_join(char *out, size_t n, const char *parent, const char *key);
/* s + strlen(prefix) when s starts with prefix, else NULL. */
const char *bench_yaml_after(const char *s, const char *prefix);
/* The offset of the first byte of s (n bytes) that does not begin a
 * well-formed UTF-8 sequence (RFC 3629: no overlong form, no surrogate,
 * nothing above U+10FFFF, no NUL inside), or -1 when all of s is UTF-8.
 * What every text from outside a file (a --set value, a grid value) is
 * checked with before it goes into a YAML document. */
long bench_yaml_utf8_bad(const char *s, size_t n);
/* The length (1 to 4) of the well-formed UTF-8 sequence s begins with (n
 * bytes available), or 0 when s[0] begins none (or is NUL). */
size_t bench_yaml_utf8_len(const char *s, size_t n);
/* 1 when s (n bytes, all of them) is a number written in decimal, of the
 * kind: a count (digits only), an integer (a sign, digits) or a real (a
 * sign, digits with a point, an exponent: "-1.5e3", ".5", "7."); no hex,
 * no "inf" or "nan", no blank.  What every loader takes as a number. */
typedef enum { BYAML_NUM_COUNT = 0, BYAML_NUM_INTEGER, BYAML_NUM_REAL } bench_yaml_num_t;
int bench_yaml_decimal(const char *s, size_t n, bench_yaml_num_t kind);
/* buf = " (did you mean 'x'?)" for the nearest of count names within two
 * edits of got, else "".  names[i] is at (const char *)names + i * stride,
 * so that a field of a table of structs serves. */
void bench_yaml_suggest(char *buf, size_t n, const char *got, const char *const *names,
                        size_t count, size_t stride);

#ifdef __cplusplus
}
#endif
#endif
