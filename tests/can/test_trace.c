/* candump -L trace writer and reader (hug/canio_trace.h). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmocka.h>

#include "hug/canio_trace.h"

/* ---------------------------------------------------------------- helpers */

static canio_frame_t mk(uint32_t id, unsigned flags, uint64_t t_ns, const char *hex) {
  canio_frame_t f;
  memset(&f, 0, sizeof f);
  f.id = id;
  f.flags = (uint8_t)flags;
  f.t_ns = t_ns;
  size_t n = hex ? strlen(hex) / 2 : 0;
  for (size_t i = 0; i < n && i < 8; i++) {
    unsigned v = 0;
    sscanf(hex + 2 * i, "%2x", &v);
    f.data[i] = (uint8_t)v;
  }
  f.len = (uint8_t)n;
  return f;
}

static void assert_frame_eq(const canio_frame_t *a, const canio_frame_t *b) {
  assert_int_equal(a->id, b->id);
  assert_int_equal(a->len, b->len);
  assert_int_equal(a->flags, b->flags);
  assert_memory_equal(a->data, b->data, 8);
  assert_true(a->t_ns == b->t_ns);
}

/* A temporary file holding `text`; the path goes into path[64]. */
static void tmpfile_with(char *path, const char *text) {
  const char *dir = getenv("TMPDIR");
  snprintf(path, 64, "%s/hugtraceXXXXXX", dir && strlen(dir) < 40 ? dir : "/tmp");
  int fd = mkstemp(path);
  assert_true(fd >= 0);
  FILE *fp = fdopen(fd, "w");
  assert_non_null(fp);
  fputs(text, fp);
  assert_int_equal(fclose(fp), 0);
}

/* ------------------------------------------------------------------ writer */

static void test_format_exact(void **state) {
  (void)state;
  static const struct {
    canio_frame_t f;
    unsigned opts;
    const char *ifname, *want;
  } cases[] = {
      {{0x123, 4, 0, {0xDE, 0xAD, 0xBE, 0xEF}, 1436509052249713000u},
       0,
       "vcan0",
       "(1436509052.249713) vcan0 123#DEADBEEF"},
      {{0x7FF, 0, 0, {0}, 1000002999u}, 0, "can0", "(0000000001.000002) can0 7FF#"},
      {{0x001, 1, 0, {0x0A}, 0}, 0, "can0", "(0000000000.000000) can0 001#0A"},
      {{0x12345678, 8, CANIO_FLAG_EXT, {0, 0x11, 0x22, 0x33, 0x44, 0x55, 0x66, 0x77}, 0},
       0,
       "vcan0",
       "(0000000000.000000) vcan0 12345678#0011223344556677"},
      {{0x1, 0, CANIO_FLAG_EXT, {0}, 0}, 0, "vcan0", "(0000000000.000000) vcan0 00000001#"},
      {{0x123, 0, CANIO_FLAG_RTR, {0}, 0}, 0, "vcan0", "(0000000000.000000) vcan0 123#R"},
      {{0x123, 4, CANIO_FLAG_RTR, {0}, 0}, 0, "vcan0", "(0000000000.000000) vcan0 123#R4"},
      {{0x1FFFFFFF, 8, CANIO_FLAG_RTR | CANIO_FLAG_EXT, {0}, 0},
       0,
       "vcan0",
       "(0000000000.000000) vcan0 1FFFFFFF#R8"},
      /* CAN_ERR_CRTL, data[1] = CAN_ERR_CRTL_RX_PASSIVE */
      {{0x004, 8, CANIO_FLAG_ERR, {0, 0x10, 0, 0, 0, 0, 0, 0}, 0},
       0,
       "vcan0",
       "(0000000000.000000) vcan0 20000004#0010000000000000"},
      {{0x040, 8, CANIO_FLAG_ERR, {0}, 0},
       0,
       "vcan0",
       "(0000000000.000000) vcan0 20000040#0000000000000000"},
      {{0x123, 4, CANIO_FLAG_FD | CANIO_TRACE_FLAG_BRS, {0xDE, 0xAD, 0xBE, 0xEF}, 0},
       0,
       "vcan0",
       "(0000000000.000000) vcan0 123##1DEADBEEF"},
      {{0x123, 0, CANIO_FLAG_FD, {0}, 0}, 0, "vcan0", "(0000000000.000000) vcan0 123##0"},
      {{0x00ABCDEF,
        1,
        CANIO_FLAG_FD | CANIO_FLAG_EXT | CANIO_TRACE_FLAG_BRS | CANIO_TRACE_FLAG_ESI,
        {0x42},
        0},
       0,
       "vcan0",
       "(0000000000.000000) vcan0 00ABCDEF##342"},
      {{0x123, 1, CANIO_FLAG_TX, {0x01}, 2000000u},
       CANIO_TRACE_DIRECTION,
       "vcan0",
       "(0000000000.002000) vcan0 123#01 T"},
      {{0x123, 1, 0, {0x01}, 2000000u},
       CANIO_TRACE_DIRECTION,
       "vcan0",
       "(0000000000.002000) vcan0 123#01 R"},
      {{0x123, 1, CANIO_FLAG_TX, {0x01}, 2000000u}, 0, "vcan0", "(0000000000.002000) vcan0 123#01"},
      {{0x7E8, 8, 0, {1, 2, 3, 4, 5, 6, 7, 8}, 18446744073709551615u},
       0,
       "abcdefghijklmno",
       "(18446744073.709551) abcdefghijklmno 7E8#0102030405060708"},
  };
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
    char buf[CANIO_TRACE_FMT_MAX];
    int n = canio_trace_format(buf, sizeof buf, &cases[i].f, cases[i].ifname, cases[i].opts);
    if (n < 0 || strcmp(buf, cases[i].want) != 0)
      fail_msg("case %zu: got %d \"%s\", want \"%s\"", i, n, buf, cases[i].want);
    assert_int_equal(n, (int)strlen(cases[i].want));
  }
}

static void test_format_errors(void **state) {
  (void)state;
  canio_frame_t f = mk(0x123, 0, 1436509052249713000u, "DEADBEEF");
  const char *want = "(1436509052.249713) vcan0 123#DEADBEEF";
  char buf[64];
  size_t need = strlen(want) + 1;
  assert_int_equal(canio_trace_format(buf, need, &f, "vcan0", 0), (int)need - 1);
  assert_string_equal(buf, want);
  assert_int_equal(canio_trace_format(buf, need - 1, &f, "vcan0", 0), CANIO_TRACE_ENOSPC);
  assert_string_equal(buf, "");
  assert_int_equal(canio_trace_format(buf, 0, &f, "vcan0", 0), CANIO_TRACE_ENOSPC);

  assert_int_equal(canio_trace_format(NULL, 64, &f, "vcan0", 0), CANIO_TRACE_EINVAL);
  assert_int_equal(canio_trace_format(buf, sizeof buf, NULL, "vcan0", 0), CANIO_TRACE_EINVAL);
  assert_int_equal(canio_trace_format(buf, sizeof buf, &f, NULL, 0), CANIO_TRACE_EINVAL);
  assert_int_equal(canio_trace_format(buf, sizeof buf, &f, "", 0), CANIO_TRACE_EINVAL);
  assert_int_equal(canio_trace_format(buf, sizeof buf, &f, "can 0", 0), CANIO_TRACE_EINVAL);
  assert_int_equal(canio_trace_format(buf, sizeof buf, &f, "abcdefghijklmnop", 0),
                   CANIO_TRACE_EINVAL);

  canio_frame_t g = f;
  g.len = 9;
  assert_int_equal(canio_trace_format(buf, sizeof buf, &g, "vcan0", 0), CANIO_TRACE_EFRAME);
  g = f;
  g.id = 0x800;
  assert_int_equal(canio_trace_format(buf, sizeof buf, &g, "vcan0", 0), CANIO_TRACE_EFRAME);
  g.flags = CANIO_FLAG_EXT;
  g.id = 0x20000000;
  assert_int_equal(canio_trace_format(buf, sizeof buf, &g, "vcan0", 0), CANIO_TRACE_EFRAME);
  g = f;
  g.flags = CANIO_FLAG_FD;
  g.len = 12; /* canio_frame_t holds 8 bytes: cannot write the other 4 */
  assert_int_equal(canio_trace_format(buf, sizeof buf, &g, "vcan0", 0), CANIO_TRACE_EFRAME);
  g.len = 4;
  g.flags = CANIO_FLAG_FD | CANIO_FLAG_RTR;
  assert_int_equal(canio_trace_format(buf, sizeof buf, &g, "vcan0", 0), CANIO_TRACE_EFRAME);
  g.flags = CANIO_FLAG_ERR;
  g.id = 0x20000000;
  assert_int_equal(canio_trace_format(buf, sizeof buf, &g, "vcan0", 0), CANIO_TRACE_EFRAME);
  assert_string_equal(canio_trace_strerror(CANIO_TRACE_EFRAME),
                      "frame cannot be written in candump format");
}

/* ------------------------------------------------------------------ reader */

static void test_round_trip(void **state) {
  (void)state;
  const canio_frame_t frames[] = {
      mk(0x123, 0, 1436509052249713000u, "DEADBEEF"),
      mk(0x000, 0, 0, ""),
      mk(0x7FF, 0, 999999000u, "0102030405060708"),
      mk(0x12345678, CANIO_FLAG_EXT, 1700000000123456000u, "00FF"),
      mk(0x1FFFFFFF, CANIO_FLAG_EXT, 5000u, ""),
      mk(0x321, CANIO_FLAG_RTR, 1000u, ""),
      mk(0x1ABCDEF0, CANIO_FLAG_RTR | CANIO_FLAG_EXT, 1000u, ""),
      mk(0x004, CANIO_FLAG_ERR, 3000000u, "0010000000000000"),
      mk(0x040 | 0x100, CANIO_FLAG_ERR, 3000000u, "0000000000008000"),
      mk(0x123, CANIO_FLAG_FD | CANIO_TRACE_FLAG_BRS, 7000u, "DEADBEEF"),
      mk(0x123, CANIO_FLAG_FD | CANIO_TRACE_FLAG_ESI, 7000u, ""),
      mk(0x10000, CANIO_FLAG_FD | CANIO_FLAG_EXT, 7000u, "0011223344556677"),
      mk(0x555, CANIO_FLAG_TX, 8000u, "55"),
  };
  for (size_t i = 0; i < sizeof frames / sizeof frames[0]; i++) {
    canio_frame_t f = frames[i];
    if (f.flags & CANIO_FLAG_RTR) f.len = (uint8_t)(i % 9); /* R, R1..R8 */
    for (unsigned opts = 0; opts <= CANIO_TRACE_DIRECTION; opts += CANIO_TRACE_DIRECTION) {
      char line[CANIO_TRACE_FMT_MAX], ifname[16], err[128];
      int n = canio_trace_format(line, sizeof line, &f, "vcan0", opts);
      assert_true(n > 0);
      canio_frame_t g;
      memset(&g, 0xA5, sizeof g);
      int rc = canio_trace_parse_line(line, &g, ifname, sizeof ifname, err, sizeof err);
      if (rc != 1) fail_msg("frame %zu \"%s\": %d %s", i, line, rc, err);
      assert_string_equal(ifname, "vcan0");
      canio_frame_t want = f;
      if (!(opts & CANIO_TRACE_DIRECTION)) want.flags &= (uint8_t)~CANIO_FLAG_TX;
      assert_frame_eq(&g, &want);
      /* and the same text again */
      char again[CANIO_TRACE_FMT_MAX];
      canio_trace_format(again, sizeof again, &g, ifname, opts);
      assert_string_equal(again, line);
    }
  }
}

static void test_parse_variants(void **state) {
  (void)state;
  canio_frame_t f;
  char ifname[16], err[128];
  /* lower case, separators, CRLF, several spaces (candump pads names) */
  assert_int_equal(canio_trace_parse_line("(1436509052.249713)   vcan0  1a3#de.ad.be.ef\r\n", &f,
                                          ifname, sizeof ifname, err, sizeof err),
                   1);
  assert_int_equal(f.id, 0x1A3);
  assert_int_equal(f.len, 4);
  assert_int_equal(f.data[0], 0xDE);
  assert_int_equal(f.data[3], 0xEF);
  assert_int_equal(f.flags, 0);
  assert_true(f.t_ns == 1436509052249713000u);
  assert_string_equal(ifname, "vcan0");
  /* raw DLC suffix of newer can-utils (len8_dlc), dropped */
  assert_int_equal(canio_trace_parse_line("(0.000001) can0 123#0102030405060708_C", &f, NULL, 0,
                                          err, sizeof err),
                   1);
  assert_int_equal(f.len, 8);
  assert_int_equal(canio_trace_parse_line("(0.000001) can0 123#R8_9", &f, NULL, 0, err, sizeof err),
                   1);
  assert_int_equal(f.flags, CANIO_FLAG_RTR);
  assert_int_equal(f.len, 8);
  assert_int_equal(canio_trace_parse_line("(0.000001) can0 123#r", &f, NULL, 0, err, sizeof err),
                   1);
  assert_int_equal(f.flags, CANIO_FLAG_RTR);
  assert_int_equal(f.len, 0);
  /* direction of candump -x; tabs */
  assert_int_equal(
      canio_trace_parse_line("(0.000001)\tcan0\t123#01\tT\n", &f, NULL, 0, err, sizeof err), 1);
  assert_int_equal(f.flags, CANIO_FLAG_TX);
  assert_int_equal(canio_trace_parse_line("(0.000001) can0 123#01 R", &f, NULL, 0, err, sizeof err),
                   1);
  assert_int_equal(f.flags, 0);
  /* FD flags digit 5 = FDF (newer kernels) | BRS; FDF is implied by '##' */
  assert_int_equal(canio_trace_parse_line("(0.000001) can0 123##5AA", &f, NULL, 0, err, sizeof err),
                   1);
  assert_int_equal(f.flags, CANIO_FLAG_FD | CANIO_TRACE_FLAG_BRS);
  /* a 64-byte FD frame: len 64, the first 8 bytes kept */
  char line[300];
  int n = snprintf(line, sizeof line, "(0.000001) can0 123##0");
  for (int i = 0; i < 64; i++)
    n += snprintf(line + n, sizeof line - (size_t)n, "%02X", i);
  assert_int_equal(canio_trace_parse_line(line, &f, NULL, 0, err, sizeof err), 1);
  assert_int_equal(f.len, 64);
  assert_int_equal(f.data[7], 7);
  /* blank and comment lines */
  memset(&f, 0x5A, sizeof f);
  canio_frame_t untouched = f;
  assert_int_equal(canio_trace_parse_line("", &f, NULL, 0, err, sizeof err), 0);
  assert_int_equal(canio_trace_parse_line("   \t\r\n", &f, NULL, 0, err, sizeof err), 0);
  assert_int_equal(canio_trace_parse_line("# recorded by hugbench\n", &f, NULL, 0, err, sizeof err),
                   0);
  assert_int_equal(
      canio_trace_parse_line("DROPCOUNT: dropped 3 CAN frames on 'can0' socket (total drops 3)", &f,
                             NULL, 0, err, sizeof err),
      0);
  assert_memory_equal(&f, &untouched, sizeof f);
  /* interface buffer too small */
  assert_int_equal(canio_trace_parse_line("(0.000001) vcan0 123#", &f, ifname, 5, err, sizeof err),
                   CANIO_TRACE_EINVAL);
  assert_int_equal(canio_trace_parse_line(NULL, &f, NULL, 0, err, sizeof err), CANIO_TRACE_EINVAL);
  /* err may be NULL */
  assert_int_equal(canio_trace_parse_line("nonsense", &f, NULL, 0, NULL, 0), CANIO_TRACE_EPARSE);
}

static void test_parse_malformed(void **state) {
  (void)state;
  char toolong[400];
  memset(toolong, 0, sizeof toolong);
  strcpy(toolong, "(1436509052.249713) vcan0 123#00 ");
  memset(toolong + strlen(toolong), 'x', 300);

  static const char T[] = "(1436509052.249713) vcan0 ";
  char fd65[300], fd9[300];
  int n = snprintf(fd65, sizeof fd65, "%s123##0", T);
  for (int i = 0; i < 65; i++)
    n += snprintf(fd65 + n, sizeof fd65 - (size_t)n, "00");
  n = snprintf(fd9, sizeof fd9, "%s123##0", T);
  for (int i = 0; i < 9; i++)
    n += snprintf(fd9 + n, sizeof fd9 - (size_t)n, "00");

  const struct {
    const char *line;
    const char *what; /* expected message, including the column */
  } cases[] = {
      {"hello", "column 1: expected '(' and a timestamp at the start of the line"},
      {" (1436509052.249713) vcan0 123#00", "column 1: expected '('"},
      {"(1436509052 249713) vcan0 123#00",
       "column 12: bad timestamp: expected '.' after the seconds"},
      {"(1436509052249713) vcan0 123#00", "column 2: bad timestamp: seconds out of range"},
      {"(14365x9052.249713) vcan0 123#00", "column 7: bad timestamp: expected '.'"},
      {"(.249713) vcan0 123#00", "column 2: bad timestamp: expected seconds"},
      {"(1436509052.24971) vcan0 123#00",
       "column 13: bad timestamp: expected 6 digits of microseconds"},
      {"(1436509052.2497130) vcan0 123#00", "column 13: bad timestamp: expected 6 digits"},
      {"(1436509052.24971x) vcan0 123#00", "column 13: bad timestamp: expected 6 digits"},
      {"(1436509052.249713 vcan0 123#00", "column 19: bad timestamp: expected ')'"},
      {"(99999999999999999999.000000) vcan0 123#00",
       "column 2: bad timestamp: seconds out of range"},
      {"(1436509052.249713)", "column 20: missing interface name"},
      {"(1436509052.249713)   ", "column 23: missing interface name"},
      {"(1436509052.249713)vcan0 123#00", "column 20: expected a space after the timestamp"},
      {"(1436509052.249713) vcan0", "column 26: missing frame after the interface name"},
      {"(1436509052.249713) vcan0 \r\n", "column 27: missing frame"},
      {"(1436509052.249713) abcdefghijklmnop 123#00", "column 21: interface name longer than 15"},
      {"(1436509052.249713) vcan0 12300", "column 27: missing '#' in the frame"},
      {"(1436509052.249713) vcan0 1234#00",
       "column 27: identifier must have 3 or 8 hex digits, not 4"},
      {"(1436509052.249713) vcan0 #00", "column 27: identifier must have 3 or 8 hex digits, not 0"},
      {"(1436509052.249713) vcan0 12G#00", "column 29: bad hex digit 'G' in the identifier"},
      {"(1436509052.249713) vcan0 800#00", "column 27: standard identifier 800 is above 7FF"},
      {"(1436509052.249713) vcan0 80000000#00",
       "column 27: extended identifier 80000000 is above 1FFFFFFF"},
      {"(1436509052.249713) vcan0 A0000004#00",
       "column 27: error frame identifier A0000004 has EFF/RTR bits set"},
      {"(1436509052.249713) vcan0 123#DEADBEEG", "column 38: bad hex digit 'G' in the data"},
      {"(1436509052.249713) vcan0 123#DEADBXEF", "column 36: bad hex digit 'X' in the data"},
      {"(1436509052.249713) vcan0 123#DEADBEE", "column 31: odd number of hex digits in the data"},
      {"(1436509052.249713) vcan0 123#DE.A.BE", "column 31: odd number of hex digits"},
      {"(1436509052.249713) vcan0 123#DEADBEEF.", "column 39: bad hex digit '.' in the data"},
      {"(1436509052.249713) vcan0 123#001122334455667788",
       "column 47: data longer than 8 bytes (classic CAN)"},
      {"(1436509052.249713) vcan0 123#0011223344556677_8", "column 47: bad hex digit '_'"},
      {fd65, "column 161: data longer than 64 bytes"},
      {fd9, "column 33: 9 bytes is not a CAN FD length"},
      {"(1436509052.249713) vcan0 123##", "column 32: missing CAN FD flags digit after '##'"},
      {"(1436509052.249713) vcan0 123##8", "column 32: unknown CAN FD flags 8"},
      {"(1436509052.249713) vcan0 123##G00", "column 32: bad hex digit 'G' in the CAN FD flags"},
      {"(1436509052.249713) vcan0 123#R9",
       "column 32: remote frame length must be a digit 0..8, not '9'"},
      {"(1436509052.249713) vcan0 123#R4x", "column 33: unexpected 'x' after the remote frame"},
      {"(1436509052.249713) vcan0 20000004#R",
       "column 36: an error frame cannot be a remote frame"},
      {"(1436509052.249713) vcan0 20000004##000",
       "column 36: an error frame cannot be a CAN FD frame"},
      {"(1436509052.249713) vcan0 123#00 extra", "column 34: unexpected text after the frame"},
      {"(1436509052.249713) vcan0 123#00 T x", "column 36: unexpected text after the frame"},
      {"(1436509052.249713) vcan0 123#00\r\r\n", "column 33: stray line-end character"},
      {toolong, "column 256: line too long (333 characters, at most 255)"},
  };
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
    canio_frame_t f;
    memset(&f, 0x5A, sizeof f);
    canio_frame_t untouched = f;
    char err[160] = "unset";
    int rc = canio_trace_parse_line(cases[i].line, &f, NULL, 0, err, sizeof err);
    if (rc != CANIO_TRACE_EPARSE || strncmp(err, cases[i].what, strlen(cases[i].what)) != 0)
      fail_msg("case %zu \"%.60s\": rc %d \"%s\", want \"%s...\"", i, cases[i].line, rc, err,
               cases[i].what);
    assert_memory_equal(&f, &untouched, sizeof f); /* *f unchanged on error */
  }
}

/* ------------------------------------------------------------ file reader */

typedef struct {
  canio_frame_t f[16];
  char ifname[16][16];
  unsigned long line[16];
  size_t n;
  size_t stop_after;
} collect_t;

static int collect(void *user, const canio_frame_t *f, const char *ifname, unsigned long line) {
  collect_t *c = user;
  if (c->n < 16) {
    c->f[c->n] = *f;
    snprintf(c->ifname[c->n], 16, "%s", ifname);
    c->line[c->n] = line;
  }
  c->n++;
  return c->stop_after && c->n >= c->stop_after;
}

static void test_file_bad_line_in_the_middle(void **state) {
  (void)state;
  char path[64], err[256], want[128];
  tmpfile_with(path, "# hugbench trace\n"
                     "\n"
                     "(1436509052.249713) vcan0 123#DEADBEEF\r\n"
                     "(1436509052.249714) vcan1 12345678#R\n"
                     "(1436509052.249715) vcan0 20000004#0010000000000000\n"
                     "(1436509052.249716) vcan0 124#ABC\n"
                     "(1436509052.249717) vcan0 125#00\n");
  collect_t c;
  memset(&c, 0, sizeof c);
  unsigned long n = 99;
  int rc = canio_trace_read_file(path, collect, &c, &n, err, sizeof err);
  assert_int_equal(rc, CANIO_TRACE_EPARSE);
  snprintf(want, sizeof want, "%s:6: column 31: odd number of hex digits in the data", path);
  assert_string_equal(err, want);
  assert_int_equal(n, 3);
  assert_int_equal(c.n, 3);
  assert_int_equal(c.f[0].id, 0x123);
  assert_int_equal(c.f[0].len, 4);
  assert_int_equal(c.line[0], 3);
  assert_string_equal(c.ifname[0], "vcan0");
  assert_int_equal(c.f[1].flags, CANIO_FLAG_EXT | CANIO_FLAG_RTR);
  assert_string_equal(c.ifname[1], "vcan1");
  assert_int_equal(c.f[2].flags, CANIO_FLAG_ERR);
  assert_int_equal(c.f[2].id, 0x004);
  assert_int_equal(c.line[2], 5);

  /* the array reader keeps the same frames */
  canio_frame_t arr[8];
  size_t got = 0;
  assert_int_equal(canio_trace_read_array(path, arr, 8, &got, err, sizeof err), CANIO_TRACE_EPARSE);
  assert_string_equal(err, want);
  assert_int_equal(got, 3);
  assert_frame_eq(&arr[2], &c.f[2]);
  unlink(path);
}

static void test_file_every_kind_reports_its_line(void **state) {
  (void)state;
  /* each malformed kind, as line 3 of a file after a comment and a good line */
  const struct {
    const char *bad, *what;
  } cases[] = {
      {"(1436509052.249713) vcan0 123#DEADBEEG", "column 38: bad hex digit 'G' in the data"},
      {"(1436509052.249713) vcan0 123#DEADBEE", "column 31: odd number of hex digits"},
      {"(1436509052.249713) vcan0 123#001122334455667788", "column 47: data longer than 8 bytes"},
      {"(1436509052.24971) vcan0 123#00", "column 13: bad timestamp"},
      {"(1436509052.249713)", "column 20: missing interface name"},
      {"(1436509052.249713) vcan0", "column 26: missing frame"},
      {"(1436509052.249713) vcan0 123#00\r", NULL}, /* CRLF: fine */
      {"garbage", "column 1: expected '('"},
  };
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
    char text[512], path[64], err[256], want[256];
    snprintf(text, sizeof text, "# comment\n(0.000001) vcan0 001#01\n%s\n(0.000002) vcan0 002#\n",
             cases[i].bad);
    tmpfile_with(path, text);
    collect_t c;
    memset(&c, 0, sizeof c);
    unsigned long n = 0;
    int rc = canio_trace_read_file(path, collect, &c, &n, err, sizeof err);
    if (!cases[i].what) {
      assert_int_equal(rc, CANIO_TRACE_OK);
      assert_int_equal(n, 3);
    } else {
      snprintf(want, sizeof want, "%s:3: %s", path, cases[i].what);
      if (rc != CANIO_TRACE_EPARSE || strncmp(err, want, strlen(want)) != 0)
        fail_msg("case %zu: rc %d \"%s\", want \"%s...\"", i, rc, err, want);
      assert_int_equal(n, 1);
      assert_int_equal(c.f[0].id, 1);
    }
    unlink(path);
  }
}

static void test_file_too_long_line(void **state) {
  (void)state;
  char text[1024], path[64], err[256], want[128];
  int n = snprintf(text, sizeof text, "(0.000001) vcan0 001#01\n(0.000002) vcan0 002#02\n# ");
  memset(text + n, 'c', 600);
  strcpy(text + n + 600, "\n(0.000003) vcan0 003#03\n");
  tmpfile_with(path, text);
  collect_t c;
  memset(&c, 0, sizeof c);
  unsigned long got = 0;
  assert_int_equal(canio_trace_read_file(path, collect, &c, &got, err, sizeof err),
                   CANIO_TRACE_EPARSE);
  snprintf(want, sizeof want, "%s:3: line too long (more than 255 characters)", path);
  assert_string_equal(err, want);
  assert_int_equal(got, 2);
  unlink(path);

  /* a line of exactly CANIO_TRACE_LINE_MAX characters is fine, one more is not */
  char line[300];
  n = snprintf(line, sizeof line, "(0.000001) vcan0 001#01");
  memset(line + n, ' ', (size_t)(CANIO_TRACE_LINE_MAX - n));
  line[CANIO_TRACE_LINE_MAX] = '\0';
  snprintf(text, sizeof text, "%s\r\n%s \n", line, line);
  tmpfile_with(path, text);
  memset(&c, 0, sizeof c);
  assert_int_equal(canio_trace_read_file(path, collect, &c, &got, err, sizeof err),
                   CANIO_TRACE_EPARSE);
  assert_int_equal(got, 1);
  snprintf(want, sizeof want, "%s:2: column 256: line too long (256 characters, at most 255)",
           path);
  assert_string_equal(err, want);
  unlink(path);
}

static void test_file_misc(void **state) {
  (void)state;
  char path[64], err[256], want[128];
  /* missing file */
  assert_int_equal(
      canio_trace_read_file("/nonexistent/trace.log", collect, NULL, NULL, err, sizeof err),
      CANIO_TRACE_EIO);
  assert_string_equal(err, "/nonexistent/trace.log: No such file or directory");
  /* a FIFO with no writer and a device are refused at once, never read */
  char fifo[64];
  snprintf(fifo, sizeof fifo, "/tmp/hug-trace-fifo-%d", (int)getpid());
  unlink(fifo);
  assert_int_equal(mkfifo(fifo, 0600), 0);
  assert_int_equal(canio_trace_read_file(fifo, collect, NULL, NULL, err, sizeof err),
                   CANIO_TRACE_EIO);
  assert_non_null(strstr(err, ": not a regular file (a FIFO)"));
  unlink(fifo);
  assert_int_equal(canio_trace_read_file("/dev/zero", collect, NULL, NULL, err, sizeof err),
                   CANIO_TRACE_EIO);
  assert_string_equal(err, "/dev/zero: not a regular file");
  /* no final newline, empty file */
  tmpfile_with(path, "(0.000001) vcan0 001#01\n(0.000002) vcan0 002#02");
  canio_frame_t arr[2];
  size_t got = 0;
  assert_int_equal(canio_trace_read_array(path, arr, 2, &got, err, sizeof err), CANIO_TRACE_OK);
  assert_int_equal(got, 2);
  assert_int_equal(arr[1].data[0], 2);
  /* capacity */
  assert_int_equal(canio_trace_read_array(path, arr, 1, &got, err, sizeof err), CANIO_TRACE_EFULL);
  assert_int_equal(got, 1);
  snprintf(want, sizeof want, "%s:2: more than 1 frames", path);
  assert_string_equal(err, want);
  /* callback stops */
  collect_t c;
  memset(&c, 0, sizeof c);
  c.stop_after = 1;
  unsigned long n = 0;
  assert_int_equal(canio_trace_read_file(path, collect, &c, &n, err, sizeof err),
                   CANIO_TRACE_ESTOP);
  assert_int_equal(n, 1);
  unlink(path);
  tmpfile_with(path, "");
  assert_int_equal(canio_trace_read_array(path, arr, 2, &got, err, sizeof err), CANIO_TRACE_OK);
  assert_int_equal(got, 0);
  unlink(path);
  /* a NUL byte inside a line */
  snprintf(path, sizeof path, "/tmp/hugtraceXXXXXX");
  int fd = mkstemp(path);
  assert_true(fd >= 0);
  static const char nul[] = "(0.000001) vcan0 001#01\n(0.000002) vc\0an0 002#02\n";
  assert_int_equal(write(fd, nul, sizeof nul - 1), (int)(sizeof nul - 1));
  close(fd);
  assert_int_equal(canio_trace_read_array(path, arr, 2, &got, err, sizeof err), CANIO_TRACE_EPARSE);
  assert_int_equal(got, 1);
  assert_non_null(strstr(err, ":2: "));
  unlink(path);
  assert_string_equal(canio_trace_strerror(CANIO_TRACE_EPARSE), "malformed trace line");
}

/* Writes frames with canio_trace_write, reads them back; log2asc converts the
 * file when can-utils is installed (no CAN interface needed for that). */
static void test_write_read_log2asc(void **state) {
  (void)state;
  char path[64], err[256];
  tmpfile_with(path, "");
  FILE *fp = fopen(path, "w");
  assert_non_null(fp);
  const canio_frame_t frames[] = {
      mk(0x123, 0, 1436509052249713000u, "DEADBEEF"),
      mk(0x12345678, CANIO_FLAG_EXT | CANIO_FLAG_TX, 1436509052249813000u, "01"),
      mk(0x321, CANIO_FLAG_RTR, 1436509052249913000u, ""),
      mk(0x004, CANIO_FLAG_ERR, 1436509052250013000u, "0010000000000000"),
      mk(0x7FF, CANIO_FLAG_TX, 1436509052250113000u, ""),
  };
  const size_t nf = sizeof frames / sizeof frames[0];
  for (size_t i = 0; i < nf; i++)
    assert_int_equal(canio_trace_write(fp, &frames[i], "vcan0", CANIO_TRACE_DIRECTION),
                     CANIO_TRACE_OK);
  assert_int_equal(canio_trace_write(NULL, &frames[0], "vcan0", 0), CANIO_TRACE_EINVAL);
  canio_frame_t bad = frames[0];
  bad.len = 9;
  assert_int_equal(canio_trace_write(fp, &bad, "vcan0", 0), CANIO_TRACE_EFRAME);
  assert_int_equal(fclose(fp), 0);

  canio_frame_t back[8];
  size_t got = 0;
  assert_int_equal(canio_trace_read_array(path, back, 8, &got, err, sizeof err), CANIO_TRACE_OK);
  assert_int_equal(got, nf);
  for (size_t i = 0; i < nf; i++)
    assert_frame_eq(&back[i], &frames[i]);

  if (system("command -v log2asc >/dev/null 2>&1") != 0) {
    printf("log2asc not installed (can-utils): conversion not checked\n");
  } else {
    char cmd[256], out[80];
    snprintf(out, sizeof out, "%s.asc", path);
    snprintf(cmd, sizeof cmd, "log2asc -I %s -O %s vcan0", path, out);
    assert_int_equal(system(cmd), 0);
    FILE *a = fopen(out, "r");
    assert_non_null(a);
    char line[256];
    int rx = 0, tx = 0, errf = 0;
    while (fgets(line, sizeof line, a)) {
      if (strstr(line, "ErrorFrame")) errf++;
      if (strstr(line, " Rx ")) rx++;
      if (strstr(line, " Tx ")) tx++;
    }
    fclose(a);
    printf("log2asc: %d Rx, %d Tx, %d error frame lines\n", rx, tx, errf);
    assert_int_equal(rx, 2);
    assert_int_equal(tx, 2);
    assert_int_equal(errf, 1);
    unlink(out);
  }
  unlink(path);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_format_exact),
      cmocka_unit_test(test_format_errors),
      cmocka_unit_test(test_round_trip),
      cmocka_unit_test(test_parse_variants),
      cmocka_unit_test(test_parse_malformed),
      cmocka_unit_test(test_file_bad_line_in_the_middle),
      cmocka_unit_test(test_file_every_kind_reports_its_line),
      cmocka_unit_test(test_file_too_long_line),
      cmocka_unit_test(test_file_misc),
      cmocka_unit_test(test_write_read_log2asc),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
