/* The CAN controller's decisions (hug/canio_ctl.h), without a device:
 * --bitrate parsed (500000, 500k, 1M), checked against the protocol's
 * (CANIO_BITRATE, which hug.dbc's BA_ "Baudrate" must state), whether a
 * controller must be set, the link kind in rtnetlink answers (a real
 * controller's, vcan's, none, malformed ones), the state names. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>
#include <linux/can/netlink.h>
#include <linux/if_link.h>
#include <linux/netlink.h>
#include <linux/rtnetlink.h>

#include "hug/can_io.h"
#include "hug/canio_ctl.h"

static void test_bitrate_parse(void **state) {
  (void)state;
  char err[256];
  static const struct {
    const char *s;
    uint32_t bps;
  } good[] = {{"500000", 500000}, {"500k", 500000}, {"500K", 500000}, {"125k", 125000},
              {"1M", 1000000},    {"62.5k", 62500}, {"10000", 10000}, {"1000", 1000}};
  for (size_t i = 0; i < sizeof good / sizeof *good; i++) {
    uint32_t b = 0;
    assert_int_equal(canio_bitrate_parse(good[i].s, &b, err, sizeof err), 0);
    assert_int_equal(b, good[i].bps);
  }
  const char *bad[] = {"", "k", "500x", "500kk", "-500k", "0", "999", "2M", "1.5", "0.5M1", "1e9"};
  for (size_t i = 0; i < sizeof bad / sizeof *bad; i++) {
    uint32_t b = 7;
    assert_int_equal(canio_bitrate_parse(bad[i], &b, err, sizeof err), -1);
    assert_int_equal(b, 7); /* unchanged */
    assert_non_null(strstr(err, "is not a bitrate"));
    assert_non_null(strstr(err, bad[i]));
  }
}

/* hug.dbc states the protocol's bitrate, and the check is against it. */
static void test_bitrate_against_dbc(void **state) {
  (void)state;
  FILE *f = fopen(HUG_SOURCE_DIR "/can_io/hug.dbc", "r");
  assert_non_null(f);
  char line[512];
  long dbc = -1;
  while (fgets(line, sizeof line, f))
    if (sscanf(line, "BA_ \"Baudrate\" %ld;", &dbc) == 1) break;
  fclose(f);
  assert_int_equal(dbc, CANIO_BITRATE);
  char err[512];
  assert_int_equal(canio_bitrate_check((uint32_t)dbc, err, sizeof err), 0);
  assert_int_equal(canio_bitrate_check(250000, err, sizeof err), -1);
  assert_string_equal(err,
                      "250000 bit/s disagrees with the protocol's 500000 bit/s (can_io/hug.dbc: "
                      "BA_ \"Baudrate\" 500000): a board on that bus would not hear the "
                      "bench; the bench refuses it");
  assert_int_equal(canio_bitrate_check(1000000, err, sizeof err), -1);
}

static void test_needs_set(void **state) {
  (void)state;
  canio_ctl_info_t c;
  memset(&c, 0, sizeof c);
  c.kind = CANIO_CTL_CONTROLLER;
  assert_int_equal(canio_ctl_needs_set(&c, 500000, 100), 1); /* bitrate not read */
  c.have_bitrate = 1;
  c.bitrate = 500000;
  c.restart_ms = 100;
  assert_int_equal(canio_ctl_needs_set(&c, 500000, 100), 0);
  assert_int_equal(canio_ctl_needs_set(&c, 500000, 0), 1);
  c.bitrate = 250000;
  assert_int_equal(canio_ctl_needs_set(&c, 500000, 100), 1);
}

/* An RTM_NEWLINK message with (kind != NULL) IFLA_LINKINFO / IFLA_INFO_KIND
 * and, for "can", IFLA_INFO_DATA with a state, as the kernel answers. */
static size_t newlink(unsigned char *buf, size_t n, const char *kind, uint16_t type) {
  memset(buf, 0, n);
  struct nlmsghdr *h = (struct nlmsghdr *)(void *)buf;
  h->nlmsg_type = type;
  size_t len = NLMSG_LENGTH(sizeof(struct ifinfomsg));
  struct rtattr *a = (struct rtattr *)(void *)(buf + NLMSG_ALIGN(len));
  a->rta_type = IFLA_MTU; /* an attribute before the one looked for */
  a->rta_len = RTA_LENGTH(4);
  len = NLMSG_ALIGN(len) + RTA_ALIGN(a->rta_len);
  if (kind) {
    struct rtattr *li = (struct rtattr *)(void *)(buf + len);
    li->rta_type = IFLA_LINKINFO | NLA_F_NESTED;
    struct rtattr *k = RTA_DATA(li);
    k->rta_type = IFLA_INFO_KIND;
    k->rta_len = (unsigned short)RTA_LENGTH(strlen(kind) + 1);
    memcpy(RTA_DATA(k), kind, strlen(kind) + 1);
    size_t inner = RTA_ALIGN(k->rta_len);
    if (!strcmp(kind, "can")) {
      struct rtattr *d = (struct rtattr *)(void *)((unsigned char *)k + inner);
      d->rta_type = IFLA_INFO_DATA;
      struct rtattr *st = RTA_DATA(d);
      st->rta_type = IFLA_CAN_STATE;
      st->rta_len = RTA_LENGTH(4);
      d->rta_len = (unsigned short)RTA_LENGTH(RTA_ALIGN(st->rta_len));
      inner += RTA_ALIGN(d->rta_len);
    }
    li->rta_len = (unsigned short)RTA_LENGTH(inner);
    len += RTA_ALIGN(li->rta_len);
  }
  h->nlmsg_len = (uint32_t)len;
  return len;
}

static void test_parse_kind(void **state) {
  (void)state;
  static unsigned char buf[1024];
  char kind[16];
  size_t n = newlink(buf, sizeof buf, "can", RTM_NEWLINK);
  assert_int_equal(canio_ctl_parse_kind(buf, n, kind, sizeof kind), 1);
  assert_string_equal(kind, "can");
  assert_int_equal(canio_ctl_kind_of(kind), CANIO_CTL_CONTROLLER);
  n = newlink(buf, sizeof buf, "vcan", RTM_NEWLINK);
  assert_int_equal(canio_ctl_parse_kind(buf, n, kind, sizeof kind), 1);
  assert_string_equal(kind, "vcan");
  assert_int_equal(canio_ctl_kind_of(kind), CANIO_CTL_VIRTUAL);
  assert_int_equal(canio_ctl_kind_of("vxcan"), CANIO_CTL_VIRTUAL);
  assert_int_equal(canio_ctl_kind_of("slcan"), CANIO_CTL_UNKNOWN);
  assert_int_equal(canio_ctl_kind_of(""), CANIO_CTL_UNKNOWN);
  /* a short buffer for the kind: cut, terminated */
  char k2[3];
  assert_int_equal(canio_ctl_parse_kind(buf, n, k2, sizeof k2), 1);
  assert_string_equal(k2, "vc");
  /* no link info: no kind */
  n = newlink(buf, sizeof buf, NULL, RTM_NEWLINK);
  assert_int_equal(canio_ctl_parse_kind(buf, n, kind, sizeof kind), 0);
  assert_string_equal(kind, "");
  /* not an RTM_NEWLINK; cut short; an attribute longer than the message */
  n = newlink(buf, sizeof buf, "can", NLMSG_ERROR);
  assert_int_equal(canio_ctl_parse_kind(buf, n, kind, sizeof kind), -1);
  n = newlink(buf, sizeof buf, "can", RTM_NEWLINK);
  assert_int_equal(canio_ctl_parse_kind(buf, n - 8, kind, sizeof kind), -1);
  assert_int_equal(canio_ctl_parse_kind(buf, 8, kind, sizeof kind), -1);
  struct rtattr *li =
      (struct rtattr *)(void *)(buf + NLMSG_ALIGN(NLMSG_LENGTH(sizeof(struct ifinfomsg))) +
                                RTA_ALIGN(RTA_LENGTH(4)));
  li->rta_len = 1000;
  assert_int_equal(canio_ctl_parse_kind(buf, n, kind, sizeof kind), -1);
}

static void test_state_names(void **state) {
  (void)state;
  assert_string_equal(canio_ctl_state_name(CAN_STATE_ERROR_ACTIVE), "error-active");
  assert_string_equal(canio_ctl_state_name(CAN_STATE_ERROR_WARNING), "error-warning");
  assert_string_equal(canio_ctl_state_name(CAN_STATE_ERROR_PASSIVE), "error-passive");
  assert_string_equal(canio_ctl_state_name(CAN_STATE_BUS_OFF), "bus-off");
  assert_string_equal(canio_ctl_state_name(CAN_STATE_STOPPED), "stopped");
  assert_string_equal(canio_ctl_state_name(-1), "unknown");
}

/* Reading an interface that is not there is an error that names it. */
static void test_read_missing(void **state) {
  (void)state;
  canio_ctl_info_t c;
  char err[256];
  memset(&c, 0x5A, sizeof c);
  assert_int_equal(canio_ctl_read("nosuchcan9", &c, err, sizeof err), -1);
  assert_string_equal(err, "nosuchcan9: no such interface");
  int changed = 7;
  assert_int_equal(canio_ctl_configure("nosuchcan9", 500000, 100, &changed, err, sizeof err), -1);
  assert_int_equal(changed, 0);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_bitrate_parse), cmocka_unit_test(test_bitrate_against_dbc),
      cmocka_unit_test(test_needs_set),     cmocka_unit_test(test_parse_kind),
      cmocka_unit_test(test_state_names),   cmocka_unit_test(test_read_missing),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
