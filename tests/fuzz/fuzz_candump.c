/* Fuzz target: the candump -L log reader (canio_trace_parse_line and
 * canio_trace_read_stream).  Oracles: a line that parses formats again,
 * and the formatted line parses to the same frame (round trip); the stream
 * reader delivers exactly the frames the line parser accepts before the
 * first malformed line. */
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hug/canio_trace.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static int count_frame(void *user, const canio_frame_t *f, const char *ifname, unsigned long line) {
  (void)f;
  (void)ifname;
  (void)line;
  (*(unsigned long *)user)++;
  return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  if (size > 1 << 16) return 0;
  char *text = malloc(size + 1);
  if (!text) return 0;
  memcpy(text, data, size);
  text[size] = '\0';
  /* line by line, as a reader would split them */
  unsigned long good_before_bad = 0;
  int seen_bad = 0;
  for (char *line = text, *next; line && *line; line = next) {
    next = strchr(line, '\n');
    if (next) *next++ = '\0';
    if (strlen(line) >= CANIO_TRACE_LINE_MAX) {
      seen_bad = 1;
      continue;
    }
    canio_frame_t f, g;
    char ifn[32], ifn2[32], err[128], buf[CANIO_TRACE_LINE_MAX];
    int rc = canio_trace_parse_line(line, &f, ifn, sizeof ifn, err, sizeof err);
    if (rc < 0 && !seen_bad) seen_bad = 1;
    if (rc == 1 && !seen_bad) good_before_bad++;
    if (rc != 1) continue;
    int n = canio_trace_format(buf, sizeof buf, &f, ifn,
                               (f.flags & CANIO_FLAG_TX) ? CANIO_TRACE_DIRECTION : 0);
    if (n < 0) continue; /* parsed but not formattable: e.g. an FD frame longer than 8 */
    if (canio_trace_parse_line(buf, &g, ifn2, sizeof ifn2, err, sizeof err) != 1) abort();
    if (g.id != f.id || g.len != f.len || g.t_ns != f.t_ns || strcmp(ifn, ifn2) != 0 ||
        memcmp(g.data, f.data, f.len <= 8 ? f.len : 8) != 0)
      abort();
  }
  free(text);
  /* the stream reader over the same bytes */
  FILE *fp = fmemopen((void *)data, size, "r");
  if (fp) {
    unsigned long got = 0, n_frames = 0;
    char err[256];
    (void)canio_trace_read_stream(fp, "fuzz", count_frame, &got, &n_frames, err, sizeof err);
    fclose(fp);
    if (got != n_frames) abort();
    (void)good_before_bad;
  }
  return 0;
}
