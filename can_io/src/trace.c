/*
 * trace.c - candump log format writer and reader (hug/canio_trace.h).
 *
 * The writer follows can-utils' lib.c sprint_canframe() and candump's
 * "(%010lu.%06lu) %*s %s" line; the reader accepts that and what canplayer's
 * parse_canframe() accepts, but reports what it does not understand instead
 * of guessing.
 */
#include "hug/canio_trace.h"

#include <errno.h>
#include <unistd.h>
#include <sys/stat.h>
#include <fcntl.h>
#include <stdarg.h>
#include <string.h>

#define CAN_ERR_FLAG_ 0x20000000u
#define CAN_ERR_MASK_ 0x1FFFFFFFu
#define CAN_EFF_MASK_ 0x1FFFFFFFu
#define CAN_SFF_MASK_ 0x7FFu

_Static_assert(((CANIO_FLAG_EXT | CANIO_FLAG_RTR | CANIO_FLAG_ERR | CANIO_FLAG_FD | CANIO_FLAG_TX) &
                (CANIO_TRACE_FLAG_BRS | CANIO_TRACE_FLAG_ESI)) == 0,
               "CAN FD flag bits collide with CANIO_FLAG_*");

static const char hexd[] = "0123456789ABCDEF";

/* ------------------------------------------------------------------ writer */

static int name_ok(const char *ifname) {
  if (!ifname) return 0;
  size_t n = 0;
  for (const char *p = ifname; *p; p++, n++) {
    unsigned char c = (unsigned char)*p;
    if (c <= ' ' || c == 0x7F || n >= CANIO_TRACE_IFNAME_MAX) return 0;
  }
  return n > 0;
}

/* Writes v in decimal, zero-padded to at least `width` digits; returns the end. */
static char *put_dec(char *p, uint64_t v, int width) {
  char tmp[24];
  int n = 0;
  do {
    tmp[n++] = (char)('0' + (int)(v % 10u));
    v /= 10u;
  } while (v);
  while (n < width)
    tmp[n++] = '0';
  while (n)
    *p++ = tmp[--n];
  return p;
}

static char *put_hex(char *p, uint32_t v, int digits) {
  for (int i = digits - 1; i >= 0; i--)
    *p++ = hexd[(v >> (4 * i)) & 0xFu];
  return p;
}

int canio_trace_format(char *buf, size_t size, const canio_frame_t *f, const char *ifname,
                       unsigned opts) {
  if (buf && size) buf[0] = '\0';
  if (!buf || !f) return CANIO_TRACE_EINVAL;
  if (!name_ok(ifname)) return CANIO_TRACE_EINVAL;
  if (f->len > 8) return CANIO_TRACE_EFRAME;
  int is_err = (f->flags & CANIO_FLAG_ERR) != 0;
  int is_fd = (f->flags & CANIO_FLAG_FD) != 0;
  int is_rtr = (f->flags & CANIO_FLAG_RTR) != 0 && !is_err;
  if (is_err && (f->id & ~CAN_ERR_MASK_)) return CANIO_TRACE_EFRAME;
  if (is_err && is_fd) return CANIO_TRACE_EFRAME;
  if (is_fd && is_rtr) return CANIO_TRACE_EFRAME;
  if (!is_err && (f->flags & CANIO_FLAG_EXT) && f->id > CAN_EFF_MASK_) return CANIO_TRACE_EFRAME;
  if (!is_err && !(f->flags & CANIO_FLAG_EXT) && f->id > CAN_SFF_MASK_) return CANIO_TRACE_EFRAME;

  char tmp[CANIO_TRACE_FMT_MAX + 32];
  char *p = tmp;
  *p++ = '(';
  p = put_dec(p, f->t_ns / 1000000000u, 10);
  *p++ = '.';
  p = put_dec(p, (f->t_ns % 1000000000u) / 1000u, 6);
  *p++ = ')';
  *p++ = ' ';
  size_t nl = strlen(ifname);
  memcpy(p, ifname, nl);
  p += nl;
  *p++ = ' ';
  if (is_err)
    p = put_hex(p, f->id | CAN_ERR_FLAG_, 8);
  else if (f->flags & CANIO_FLAG_EXT)
    p = put_hex(p, f->id, 8);
  else
    p = put_hex(p, f->id, 3);
  *p++ = '#';
  if (is_rtr) {
    *p++ = 'R';
    if (f->len) *p++ = (char)('0' + f->len);
  } else {
    if (is_fd) {
      unsigned fl = ((f->flags & CANIO_TRACE_FLAG_BRS) ? 1u : 0u) |
                    ((f->flags & CANIO_TRACE_FLAG_ESI) ? 2u : 0u);
      *p++ = '#';
      *p++ = hexd[fl];
    }
    for (unsigned i = 0; i < f->len; i++)
      p = put_hex(p, f->data[i], 2);
  }
  if (opts & CANIO_TRACE_DIRECTION) {
    *p++ = ' ';
    *p++ = (f->flags & CANIO_FLAG_TX) ? 'T' : 'R';
  }
  size_t n = (size_t)(p - tmp);
  if (n + 1 > size) return CANIO_TRACE_ENOSPC;
  memcpy(buf, tmp, n);
  buf[n] = '\0';
  return (int)n;
}

int canio_trace_write(FILE *fp, const canio_frame_t *f, const char *ifname, unsigned opts) {
  if (!fp) return CANIO_TRACE_EINVAL;
  char line[CANIO_TRACE_FMT_MAX + 1];
  int n = canio_trace_format(line, sizeof line - 1, f, ifname, opts);
  if (n < 0) return n;
  line[n] = '\n';
  if (fwrite(line, 1, (size_t)n + 1, fp) != (size_t)n + 1) return CANIO_TRACE_EIO;
  return CANIO_TRACE_OK;
}

/* ------------------------------------------------------------------ reader */

#if defined(__GNUC__)
__attribute__((format(printf, 5, 6)))
#endif
static int
perr(char *err, size_t errlen, const char *line, const char *at, const char *fmt, ...) {
  if (err && errlen) {
    int n = snprintf(err, errlen, "column %d: ", (int)(at - line) + 1);
    if (n >= 0 && (size_t)n < errlen) {
      va_list ap;
      va_start(ap, fmt);
      vsnprintf(err + n, errlen - (size_t)n, fmt, ap);
      va_end(ap);
    }
  }
  return CANIO_TRACE_EPARSE;
}

static int hexval(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

static int is_sp(char c) {
  return c == ' ' || c == '\t';
}

/* Printable form of a character for messages. */
static const char *show(char c, char out[8]) {
  unsigned char u = (unsigned char)c;
  if (u >= 0x21 && u < 0x7F)
    snprintf(out, 8, "'%c'", c);
  else
    snprintf(out, 8, "0x%02X", u);
  return out;
}

static int fd_len_ok(unsigned n) {
  return n <= 8 || n == 12 || n == 16 || n == 20 || n == 24 || n == 32 || n == 48 || n == 64;
}

/* (SECONDS.MICROSECONDS) from *pp, which it moves past the ')'. */
static int parse_time(const char *line, const char **pp, const char *end, uint64_t *sec_out,
                      uint64_t *usec_out, char *err, size_t errlen) {
  const char *p = *pp;
  uint64_t sec = 0;
  const char *d0 = p;
  while (p < end && *p >= '0' && *p <= '9') {
    if (p - d0 >= 11 || sec > (UINT64_MAX / 1000000000u - 9u) / 10u)
      return perr(err, errlen, line, d0, "bad timestamp: seconds out of range");
    sec = sec * 10u + (uint64_t)(*p - '0');
    p++;
  }
  if (p == d0) return perr(err, errlen, line, p, "bad timestamp: expected seconds after '('");
  if (p == end || *p != '.')
    return perr(err, errlen, line, p, "bad timestamp: expected '.' after the seconds");
  p++;
  const char *u0 = p;
  uint64_t usec = 0;
  while (p < end && *p >= '0' && *p <= '9' && p - u0 < 7) {
    usec = usec * 10u + (uint64_t)(*p - '0');
    p++;
  }
  if (p - u0 != 6)
    return perr(err, errlen, line, u0, "bad timestamp: expected 6 digits of microseconds");
  if (p == end || *p != ')')
    return perr(err, errlen, line, p, "bad timestamp: expected ')' after the microseconds");
  *pp = p + 1;
  *sec_out = sec;
  *usec_out = usec;
  return 0;
}

/* The identifier t0..hash (3 or 8 hex digits) into fr's id and flags. */
static int parse_id(const char *line, const char *t0, const char *hash, canio_frame_t *fr,
                    char *err, size_t errlen) {
  char sc[8];
  size_t idlen = (size_t)(hash - t0);
  if (idlen != 3 && idlen != 8)
    return perr(err, errlen, line, t0, "identifier must have 3 or 8 hex digits, not %zu", idlen);
  uint32_t idv = 0;
  for (const char *q = t0; q < hash; q++) {
    int v = hexval(*q);
    if (v < 0)
      return perr(err, errlen, line, q, "bad hex digit %s in the identifier", show(*q, sc));
    idv = (idv << 4) | (uint32_t)v;
  }
  if (idlen == 3) {
    if (idv > CAN_SFF_MASK_)
      return perr(err, errlen, line, t0, "standard identifier %03X is above 7FF", (unsigned)idv);
    fr->id = idv;
  } else if (idv & CAN_ERR_FLAG_) {
    if (idv & ~(CAN_ERR_FLAG_ | CAN_ERR_MASK_))
      return perr(err, errlen, line, t0, "error frame identifier %08X has EFF/RTR bits set",
                  (unsigned)idv);
    fr->id = idv & CAN_ERR_MASK_;
    fr->flags = CANIO_FLAG_ERR;
  } else {
    if (idv > CAN_EFF_MASK_)
      return perr(err, errlen, line, t0, "extended identifier %08X is above 1FFFFFFF",
                  (unsigned)idv);
    fr->id = idv;
    fr->flags = CANIO_FLAG_EXT;
  }
  return 0;
}

/* A remote frame's rest q..t1 after its 'R': R, R<len>, R8_<dlc>. */
static int parse_remote(const char *line, const char *q, const char *t1, canio_frame_t *fr,
                        char *err, size_t errlen) {
  char sc[8];
  if (fr->flags & CANIO_FLAG_ERR)
    return perr(err, errlen, line, q, "an error frame cannot be a remote frame");
  fr->flags |= CANIO_FLAG_RTR;
  q++;
  if (q < t1) {
    if (*q < '0' || *q > '8')
      return perr(err, errlen, line, q, "remote frame length must be a digit 0..8, not %s",
                  show(*q, sc));
    fr->len = (uint8_t)(*q - '0');
    q++;
  }
  if (q < t1 && *q == '_' && fr->len == 8 && q + 2 == t1 && hexval(q[1]) >= 9) q = t1;
  if (q < t1)
    return perr(err, errlen, line, q, "unexpected %s after the remote frame", show(*q, sc));
  return 0;
}

/* A data frame's rest q..t1 after its '#': the CAN FD flags after a second
 * '#', then the data bytes. */
static int parse_data(const char *line, const char *q, const char *t1, canio_frame_t *fr, char *err,
                      size_t errlen) {
  char sc[8];
  unsigned maxlen = 8;
  if (q < t1 && *q == '#') { /* CAN FD */
    if (fr->flags & CANIO_FLAG_ERR)
      return perr(err, errlen, line, q, "an error frame cannot be a CAN FD frame");
    fr->flags |= CANIO_FLAG_FD;
    q++;
    if (q == t1) return perr(err, errlen, line, q, "missing CAN FD flags digit after '##'");
    int fl = hexval(*q);
    if (fl < 0)
      return perr(err, errlen, line, q, "bad hex digit %s in the CAN FD flags", show(*q, sc));
    if (fl > 7) return perr(err, errlen, line, q, "unknown CAN FD flags %X", (unsigned)fl);
    if (fl & 1) fr->flags |= CANIO_TRACE_FLAG_BRS;
    if (fl & 2) fr->flags |= CANIO_TRACE_FLAG_ESI;
    q++;
    maxlen = 64;
  }
  unsigned n = 0;
  const char *data0 = q;
  while (q < t1) {
    if (*q == '.' && n > 0 && q + 1 < t1) { /* optional separator between bytes */
      q++;
      continue;
    }
    if (*q == '_' && !(fr->flags & CANIO_FLAG_FD) && n == 8 && q + 2 == t1 && hexval(q[1]) >= 9) {
      q = t1; /* raw DLC 9..F of an 8-byte classic frame: accepted, dropped */
      break;
    }
    int hi = hexval(*q);
    if (hi < 0) return perr(err, errlen, line, q, "bad hex digit %s in the data", show(*q, sc));
    if (q + 1 == t1 || q[1] == '.' || q[1] == '_')
      return perr(err, errlen, line, data0, "odd number of hex digits in the data");
    int lo = hexval(q[1]);
    if (lo < 0)
      return perr(err, errlen, line, q + 1, "bad hex digit %s in the data", show(q[1], sc));
    if (n >= maxlen)
      return perr(err, errlen, line, q, "data longer than %u bytes%s", maxlen,
                  maxlen == 8 ? " (classic CAN)" : "");
    if (n < 8) fr->data[n] = (uint8_t)((hi << 4) | lo);
    n++;
    q += 2;
  }
  if ((fr->flags & CANIO_FLAG_FD) && !fd_len_ok(n))
    return perr(err, errlen, line, data0,
                "%u bytes is not a CAN FD length (0..8,12,16,20,24,32,48,64)", n);
  fr->len = (uint8_t)n;
  return 0;
}

int canio_trace_parse_line(const char *line, canio_frame_t *f, char *ifname, size_t ifn, char *err,
                           size_t errlen) {
  if (err && errlen) err[0] = '\0';
  if (!line || !f) return CANIO_TRACE_EINVAL;
  const char *end = line + strlen(line);
  if (end > line && end[-1] == '\n') end--;
  if (end > line && end[-1] == '\r') end--;
  const char *p = line;
  while (p < end && is_sp(*p))
    p++;
  if (p == end) return 0; /* blank */
  if ((size_t)(end - line) > CANIO_TRACE_LINE_MAX)
    return perr(err, errlen, line, line + CANIO_TRACE_LINE_MAX,
                "line too long (%zu characters, at most %d)", (size_t)(end - line),
                CANIO_TRACE_LINE_MAX);
  if (line[0] == '#') return 0;
  if ((size_t)(end - line) >= 10 && memcmp(line, "DROPCOUNT:", 10) == 0) return 0;
  for (const char *q = line; q < end; q++)
    if (*q == '\r' || *q == '\n' || *q == '\0')
      return perr(err, errlen, line, q, "stray line-end character");
  p = line;
  if (*p != '(')
    return perr(err, errlen, line, p, "expected '(' and a timestamp at the start of the line");
  p++;

  uint64_t sec = 0, usec = 0;
  int rc = parse_time(line, &p, end, &sec, &usec, err, errlen);
  if (rc < 0) return rc;

  /* interface */
  if (p == end) return perr(err, errlen, line, p, "missing interface name");
  if (!is_sp(*p)) return perr(err, errlen, line, p, "expected a space after the timestamp");
  while (p < end && is_sp(*p))
    p++;
  if (p == end) return perr(err, errlen, line, p, "missing interface name");
  const char *n0 = p;
  while (p < end && !is_sp(*p))
    p++;
  size_t namelen = (size_t)(p - n0);
  if (namelen > CANIO_TRACE_IFNAME_MAX)
    return perr(err, errlen, line, n0, "interface name longer than %d characters",
                CANIO_TRACE_IFNAME_MAX);

  /* frame */
  while (p < end && is_sp(*p))
    p++;
  if (p == end) return perr(err, errlen, line, p, "missing frame after the interface name");
  const char *t0 = p;
  while (p < end && !is_sp(*p))
    p++;
  const char *t1 = p;

  /* optional direction, then the end */
  int dir_tx = 0;
  while (p < end && is_sp(*p))
    p++;
  if (p < end) {
    if ((*p == 'T' || *p == 'R') && (p + 1 == end || is_sp(p[1]))) {
      dir_tx = *p == 'T';
      p++;
      while (p < end && is_sp(*p))
        p++;
    }
    if (p < end) return perr(err, errlen, line, p, "unexpected text after the frame");
  }

  /* identifier */
  const char *hash = t0;
  while (hash < t1 && *hash != '#')
    hash++;
  if (hash == t1) return perr(err, errlen, line, t0, "missing '#' in the frame");
  canio_frame_t fr;
  memset(&fr, 0, sizeof fr);
  rc = parse_id(line, t0, hash, &fr, err, errlen);
  if (rc < 0) return rc;

  const char *q = hash + 1;
  if (q < t1 && (*q == 'R' || *q == 'r'))
    rc = parse_remote(line, q, t1, &fr, err, errlen);
  else
    rc = parse_data(line, q, t1, &fr, err, errlen);
  if (rc < 0) return rc;

  if (ifname) {
    if (ifn < namelen + 1) {
      if (err && errlen) snprintf(err, errlen, "interface name buffer too small");
      return CANIO_TRACE_EINVAL;
    }
    memcpy(ifname, n0, namelen);
    ifname[namelen] = '\0';
  }
  if (dir_tx) fr.flags |= CANIO_FLAG_TX;
  fr.t_ns = sec * 1000000000u + usec * 1000u;
  *f = fr;
  return 1;
}

int canio_trace_read_stream(FILE *fp, const char *name, canio_trace_frame_cb cb, void *user,
                            unsigned long *n_frames, char *err, size_t errlen) {
  if (n_frames) *n_frames = 0;
  if (err && errlen) err[0] = '\0';
  if (!fp || !cb) return CANIO_TRACE_EINVAL;
  if (!name) name = "<stream>";
  char buf[CANIO_TRACE_LINE_MAX + 3]; /* content, "\r\n", NUL */
  char perrbuf[160];
  unsigned long lineno = 0, count = 0;
  for (;;) {
    if (!fgets(buf, sizeof buf, fp)) break;
    lineno++;
    size_t len = strlen(buf);
    if (len == 0 || buf[len - 1] != '\n') {
      if (len == sizeof buf - 1) {
        if (err && errlen)
          snprintf(err, errlen, "%s:%lu: line too long (more than %d characters)", name, lineno,
                   CANIO_TRACE_LINE_MAX);
        if (n_frames) *n_frames = count;
        return CANIO_TRACE_EPARSE;
      }
      if (!feof(fp) && !ferror(fp)) { /* fgets stopped early: a NUL byte in the line */
        if (err && errlen) snprintf(err, errlen, "%s:%lu: NUL byte in the line", name, lineno);
        if (n_frames) *n_frames = count;
        return CANIO_TRACE_EPARSE;
      }
    }
    canio_frame_t f;
    char ifname[CANIO_TRACE_IFNAME_MAX + 1];
    int rc = canio_trace_parse_line(buf, &f, ifname, sizeof ifname, perrbuf, sizeof perrbuf);
    if (rc < 0) {
      if (err && errlen) snprintf(err, errlen, "%s:%lu: %s", name, lineno, perrbuf);
      if (n_frames) *n_frames = count;
      return rc == CANIO_TRACE_EINVAL ? CANIO_TRACE_EPARSE : rc;
    }
    if (rc == 0) continue;
    count++;
    if (cb(user, &f, ifname, lineno) != 0) {
      if (err && errlen) snprintf(err, errlen, "%s:%lu: stopped by the caller", name, lineno);
      if (n_frames) *n_frames = count;
      return CANIO_TRACE_ESTOP;
    }
  }
  if (n_frames) *n_frames = count;
  if (ferror(fp)) {
    if (err && errlen) snprintf(err, errlen, "%s:%lu: read error", name, lineno + 1);
    return CANIO_TRACE_EIO;
  }
  return CANIO_TRACE_OK;
}

int canio_trace_read_file(const char *path, canio_trace_frame_cb cb, void *user,
                          unsigned long *n_frames, char *err, size_t errlen) {
  if (n_frames) *n_frames = 0;
  if (err && errlen) err[0] = '\0';
  if (!path || !cb) return CANIO_TRACE_EINVAL;
  /* an input as every reader of the project takes it: opened without
   * blocking (a FIFO with no writer returns at once), a regular file of at
   * most CANIO_TRACE_FILE_MAX bytes */
  int fd = open(path, O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY), e = 0;
  struct stat st;
  const char *bad = NULL;
  FILE *fp = NULL;
  if (fd < 0)
    e = errno;
  else if (fstat(fd, &st) != 0)
    e = errno;
  else if (!S_ISREG(st.st_mode))
    bad = S_ISFIFO(st.st_mode) ? "not a regular file (a FIFO)" : "not a regular file";
  else if ((unsigned long long)st.st_size > CANIO_TRACE_FILE_MAX)
    bad = "larger than " CANIO_TRACE_FILE_MAX_TEXT;
  else if (fcntl(fd, F_SETFL, 0) != 0 || (fp = fdopen(fd, "r")) == NULL)
    e = errno;
  if (!fp) {
    char eb[96];
    if (fd >= 0) close(fd);
    if (err && errlen)
      snprintf(err, errlen, "%s: %s", path, bad ? bad : strerror_r(e, eb, sizeof eb));
    return CANIO_TRACE_EIO;
  }
  int rc = canio_trace_read_stream(fp, path, cb, user, n_frames, err, errlen);
  fclose(fp);
  return rc;
}

typedef struct {
  canio_frame_t *frames;
  size_t cap, n;
  unsigned long full_line;
} array_ctx_t;

static int array_cb(void *user, const canio_frame_t *f, const char *ifname, unsigned long line) {
  (void)ifname;
  array_ctx_t *a = user;
  if (a->n >= a->cap) {
    a->full_line = line;
    return 1;
  }
  a->frames[a->n++] = *f;
  return 0;
}

int canio_trace_read_array(const char *path, canio_frame_t *frames, size_t cap, size_t *n,
                           char *err, size_t errlen) {
  if (n) *n = 0;
  if (!n || (!frames && cap)) return CANIO_TRACE_EINVAL;
  array_ctx_t a = {frames, cap, 0, 0};
  int rc = canio_trace_read_file(path, array_cb, &a, NULL, err, errlen);
  *n = a.n;
  if (rc == CANIO_TRACE_ESTOP && a.full_line) {
    if (err && errlen)
      snprintf(err, errlen, "%s:%lu: more than %zu frames", path, a.full_line, cap);
    return CANIO_TRACE_EFULL;
  }
  return rc;
}

const char *canio_trace_strerror(int rc) {
  switch (rc) {
  case CANIO_TRACE_OK:
    return "success";
  case CANIO_TRACE_EINVAL:
    return "invalid argument";
  case CANIO_TRACE_EPARSE:
    return "malformed trace line";
  case CANIO_TRACE_EIO:
    return "trace file I/O error";
  case CANIO_TRACE_ENOSPC:
    return "buffer too small for the trace line";
  case CANIO_TRACE_EFULL:
    return "more frames than the array holds";
  case CANIO_TRACE_ESTOP:
    return "stopped by the callback";
  case CANIO_TRACE_EFRAME:
    return "frame cannot be written in candump format";
  default:
    return rc > 0 ? "success" : "unknown trace error";
  }
}
