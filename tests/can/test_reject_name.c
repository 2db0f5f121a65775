/* The one naming rule of rejected frames (can_io/INTEGRATION.md, "What the
 * bench counts and logs"): canio_reject_name and canio_reject_msg for every
 * kind of reject, and the frame_rejected event of events.csv
 * (bench_writer_event_label, bench_writer_event_text) that uses them. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "hug/bench_writer.h"
#include "hug/can_io.h"

static const struct {
  uint32_t id;
  int reason, msg;
  const char *name;
} CASES[] = {
    /* an identifier of a message names it, whatever the frame's kind */
    {0x101, CANIO_ERTR, CANIO_MSG_BE_CMD, "BE_CMD: remote frame"},
    {0x101, CANIO_EFD, CANIO_MSG_BE_CMD, "BE_CMD: CAN FD frame"},
    {0x101, CANIO_EEXT, CANIO_MSG_BE_CMD, "BE_CMD: extended identifier"},
    {0x101, CANIO_ELEN, CANIO_MSG_BE_CMD, "BE_CMD: wrong data length"},
    {0x101, CANIO_ECRC, CANIO_MSG_BE_CMD, "BE_CMD: CRC mismatch"},
    {0x101, CANIO_ECOUNTER, CANIO_MSG_BE_CMD, "BE_CMD: alive counter stuck"},
    {0x103, CANIO_ERANGE, CANIO_MSG_RUDDER_CMD, "RUDDER_CMD: signal out of range"},
    /* a message of the other node is not the receiver's: unknown, by name */
    {0x200, CANIO_EUNKNOWN, CANIO_MSG_BENCH_HEARTBEAT, "BENCH_HEARTBEAT: unknown identifier"},
    /* an identifier of no message, in hex: 3 digits standard, 8 extended */
    {0x7FF, CANIO_EUNKNOWN, -1, "0x7FF: unknown identifier"},
    {0x7FF, CANIO_ERTR, -1, "0x7FF: remote frame"},
    {0x12345678, CANIO_EEXT, -1, "0x12345678: extended identifier"},
    /* an error frame has no identifier: its class */
    {0x004, CANIO_EERRFRAME, -1, "error class 0x004: error frame"},
    {0x101, CANIO_EERRFRAME, -1, "error class 0x101: error frame"},
};

static void test_rule(void **state) {
  (void)state;
  for (size_t i = 0; i < sizeof CASES / sizeof CASES[0]; i++) {
    char buf[96];
    assert_string_equal(canio_reject_name(CASES[i].id, CASES[i].reason, buf, sizeof buf),
                        CASES[i].name);
    assert_int_equal(canio_reject_msg(CASES[i].id, CASES[i].reason), CASES[i].msg);
  }
  char small[8];
  assert_string_equal(canio_reject_name(0x101, CANIO_ECRC, small, sizeof small), "BE_CMD:");
  assert_null(canio_reject_name(0x101, CANIO_ECRC, NULL, 8));
}

/* events.csv's name and text of a frame_rejected event follow the rule */
static void test_events_csv(void **state) {
  (void)state;
  static bench_writer_t w;
  memset(&w, 0, sizeof w);
  for (size_t i = 0; i < sizeof CASES / sizeof CASES[0]; i++) {
    bench_event_t e = {1.0, BENCH_EV_RX_REJECT, (int32_t)CASES[i].id, CASES[i].reason};
    assert_string_equal(bench_writer_event_label(&w, &e), CASES[i].name);
    char text[BENCH_EVENT_TEXT_MAX], want[160];
    bench_writer_event_text(&w, &e, text, sizeof text);
    snprintf(want, sizeof want, "frame rejected: %s", CASES[i].name);
    assert_string_equal(text, want);
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_rule),
      cmocka_unit_test(test_events_csv),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
