/* Fuzz target: the bench's Modbus request handling (bench/io/src/mbio.c):
 * bench_mbio_check_request on TCP-framed (7-byte MBAP header) and RTU-framed
 * (slave byte) requests, and the RTU framer's length rule.  Oracles: no
 * read outside the request (ASan), an answer that is 0, -1 or a Modbus
 * exception code 1..3, writes only for the write function codes, each to
 * an index of the map with a value in its range (0/1 for a coil); and the
 * TCP framer (bench_mbio_tcp_frame): a frame it takes or drops lies within the
 * input, 8..260 bytes, as its MBAP length says, and one it serves has
 * protocol id 0 and a request's function code. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <modbus.h>

#include "hug/bench_mbio.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static void one(const uint8_t *q, int len, int hl) {
  bench_mbio_cmd_t cmds[64];
  int n = -1;
  int rc = bench_mbio_check_request(q, len, hl, cmds, &n);
  if (rc != 0 && rc != -1 && rc != MODBUS_EXCEPTION_ILLEGAL_FUNCTION &&
      rc != MODBUS_EXCEPTION_ILLEGAL_DATA_ADDRESS && rc != MODBUS_EXCEPTION_ILLEGAL_DATA_VALUE)
    abort();
  if (n < 0 || n > 64) abort();
  if (rc != 0 && n != 0 && rc != MODBUS_EXCEPTION_ILLEGAL_DATA_ADDRESS &&
      rc != MODBUS_EXCEPTION_ILLEGAL_DATA_VALUE)
    abort();
  if (rc == 0 && n > 0) {
    int fc = q[hl];
    if (fc != MODBUS_FC_WRITE_SINGLE_COIL && fc != MODBUS_FC_WRITE_MULTIPLE_COILS &&
        fc != MODBUS_FC_WRITE_SINGLE_REGISTER && fc != MODBUS_FC_WRITE_MULTIPLE_REGISTERS)
      abort();
    for (int k = 0; k < n; k++) {
      if (cmds[k].is_hreg) {
        if (cmds[k].index < 0 || cmds[k].index >= MBIO_N_HREGS) abort();
      } else if (cmds[k].index < 0 || cmds[k].index >= MBIO_N_COILS ||
                 cmds[k].index == MBIO_COIL_RUN || (cmds[k].value != 0 && cmds[k].value != 1)) {
        abort();
      }
    }
  }
}

static void frame(const uint8_t *b, int n) {
  int flen = -1;
  int rc = bench_mbio_tcp_frame(b, n, &flen);
  if (rc == 0 || rc == MBIO_FRAME_BAD_LENGTH) {
    if (flen != 0) abort();
    return;
  }
  if (rc != MBIO_FRAME_BAD_PROTOCOL && rc != MBIO_FRAME_BAD_PDU && rc != flen) abort();
  if (flen < 8 || flen > 260 || flen > n || flen != 6 + (b[4] << 8 | b[5])) abort();
  if (rc > 0 && (b[2] != 0 || b[3] != 0 || b[7] == 0 || b[7] >= 0x80)) abort();
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  if (size > 300) return 0;
  /* an exact-size copy, so that ASan sees a read one past the request */
  uint8_t *q = malloc(size ? size : 1);
  if (!q) return 0;
  memcpy(q, data, size);
  one(q, (int)size, 7);
  one(q, (int)size, 1);
  frame(q, (int)size);
  int want = bench_mbio_rtu_request_length(q, (int)size);
  if (want < 0 || want > 9 + 255) abort();
  free(q);
  return 0;
}
