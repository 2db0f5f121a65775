/* The CAN controller behind an interface (hug/canio_ctl.h): its kind over
 * rtnetlink, the rest through libsocketcan. */
#include <errno.h>
#include <libsocketcan.h>
#include <linux/can/netlink.h>
#include <linux/if_link.h>
#include <linux/netlink.h>
#include <linux/rtnetlink.h>
#include <math.h>
#include <net/if.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <unistd.h>

#include "hug/can_io.h"
#include "hug/canio_ctl.h"

const char *canio_ctl_state_name(int state) {
  switch (state) {
  case CAN_STATE_ERROR_ACTIVE:
    return "error-active";
  case CAN_STATE_ERROR_WARNING:
    return "error-warning";
  case CAN_STATE_ERROR_PASSIVE:
    return "error-passive";
  case CAN_STATE_BUS_OFF:
    return "bus-off";
  case CAN_STATE_STOPPED:
    return "stopped";
  case CAN_STATE_SLEEPING:
    return "sleeping";
  default:
    return "unknown";
  }
}

int canio_bitrate_parse(const char *s, uint32_t *bps, char *err, size_t errlen) {
  char *end = NULL;
  double x = s && *s ? strtod(s, &end) : -1.0;
  double scale = 1.0;
  if (end && (*end == 'k' || *end == 'K'))
    scale = 1e3, end++;
  else if (end && *end == 'M')
    scale = 1e6, end++;
  double v = x * scale;
  if (!end || end == s || *end != '\0' || !isfinite(v) || v != floor(v) || v < 1000.0 ||
      v > 1000000.0) {
    snprintf(err, errlen,
             "'%s' is not a bitrate: bit/s from 1000 to 1000000, as a number or with k or M "
             "(500000, 500k, 1M)",
             s ? s : "");
    return -1;
  }
  *bps = (uint32_t)v;
  return 0;
}

int canio_bitrate_check(uint32_t bps, char *err, size_t errlen) {
  if (bps == CANIO_BITRATE) return 0;
  snprintf(err, errlen,
           "%u bit/s disagrees with the protocol's %d bit/s (can_io/hug.dbc: BA_ \"Baudrate\" "
           "%d): a board on that bus would not hear the bench; the bench refuses it",
           (unsigned)bps, CANIO_BITRATE, CANIO_BITRATE);
  return -1;
}

int canio_ctl_needs_set(const canio_ctl_info_t *info, uint32_t bitrate, uint32_t restart_ms) {
  return !info->have_bitrate || info->bitrate != bitrate || info->restart_ms != restart_ms;
}

canio_ctl_kind_t canio_ctl_kind_of(const char *k) {
  if (!strcmp(k, "can")) return CANIO_CTL_CONTROLLER;
  if (!strcmp(k, "vcan") || !strcmp(k, "vxcan")) return CANIO_CTL_VIRTUAL;
  return CANIO_CTL_UNKNOWN;
}

/* The attributes from a to a + len: the one of type `type`, or NULL; *bad
 * set when one is cut short. */
static const struct rtattr *find_attr(const struct rtattr *a, size_t len, unsigned type, int *bad) {
  while (len >= sizeof *a) {
    if (a->rta_len < sizeof *a || a->rta_len > len) {
      *bad = 1;
      return NULL;
    }
    if ((a->rta_type & NLA_TYPE_MASK) == type) return a;
    size_t step = RTA_ALIGN(a->rta_len);
    if (step >= len) break;
    len -= step;
    a = (const struct rtattr *)(const void *)((const char *)a + step);
  }
  return NULL;
}

int canio_ctl_parse_kind(const void *msg, size_t len, char *kind, size_t n) {
  const struct nlmsghdr *h = msg;
  if (n) kind[0] = '\0';
  if (len < NLMSG_HDRLEN || h->nlmsg_len > len ||
      h->nlmsg_len < NLMSG_LENGTH(sizeof(struct ifinfomsg)) || h->nlmsg_type != RTM_NEWLINK)
    return -1;
  const struct ifinfomsg *ifi = NLMSG_DATA(h);
  size_t alen = h->nlmsg_len - NLMSG_LENGTH(sizeof *ifi);
  int bad = 0;
  const struct rtattr *li = find_attr(IFLA_RTA(ifi), alen, IFLA_LINKINFO, &bad);
  if (bad) return -1;
  if (!li) return 0;
  const struct rtattr *k = find_attr(RTA_DATA(li), RTA_PAYLOAD(li), IFLA_INFO_KIND, &bad);
  if (bad) return -1;
  if (!k) return 0;
  size_t kl = RTA_PAYLOAD(k);
  const char *s = RTA_DATA(k);
  while (kl > 0 && s[kl - 1] == '\0')
    kl--;
  if (kl + 1 > n) kl = n ? n - 1 : 0;
  if (n) {
    memcpy(kind, s, kl);
    kind[kl] = '\0';
  }
  return 1;
}

/* RTM_GETLINK of one interface by name: its link kind ("" if none). */
static int link_kind(const char *ifname, char *kind, size_t n, char *err, size_t errlen) {
  unsigned idx = if_nametoindex(ifname);
  if (idx == 0) {
    snprintf(err, errlen, "%s: no such interface", ifname);
    return -1;
  }
  int fd = socket(AF_NETLINK, SOCK_RAW | SOCK_CLOEXEC, NETLINK_ROUTE);
  if (fd < 0) {
    snprintf(err, errlen, "%s: netlink socket: %s", ifname, strerror(errno));
    return -1;
  }
  struct {
    struct nlmsghdr h;
    struct ifinfomsg i;
  } req;
  memset(&req, 0, sizeof req);
  req.h.nlmsg_len = NLMSG_LENGTH(sizeof req.i);
  req.h.nlmsg_type = RTM_GETLINK;
  req.h.nlmsg_flags = NLM_F_REQUEST;
  req.h.nlmsg_seq = 1;
  req.i.ifi_family = AF_UNSPEC;
  req.i.ifi_index = (int)idx;
  struct timeval tv = {2, 0}; /* the kernel answers at once; a bound all the same */
  setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  char buf[16384];
  ssize_t got = -1;
  if (send(fd, &req, req.h.nlmsg_len, 0) == (ssize_t)req.h.nlmsg_len)
    got = recv(fd, buf, sizeof buf, 0);
  int e = errno;
  close(fd);
  if (got <= 0) {
    snprintf(err, errlen, "%s: netlink RTM_GETLINK: %s", ifname,
             got < 0 ? strerror(e) : "no answer");
    return -1;
  }
  const struct nlmsghdr *h = (const void *)buf;
  if (h->nlmsg_type == NLMSG_ERROR) {
    const struct nlmsgerr *ne = NLMSG_DATA(h);
    snprintf(err, errlen, "%s: netlink RTM_GETLINK: %s", ifname, strerror(-ne->error));
    return -1;
  }
  if (canio_ctl_parse_kind(buf, (size_t)got, kind, n) < 0) {
    snprintf(err, errlen, "%s: netlink RTM_GETLINK: a malformed answer", ifname);
    return -1;
  }
  return 0;
}

int canio_ctl_read(const char *ifname, canio_ctl_info_t *info, char *err, size_t errlen) {
  canio_ctl_info_t r;
  memset(&r, 0, sizeof r);
  if (link_kind(ifname, r.link_kind, sizeof r.link_kind, err, errlen) != 0) return -1;
  r.kind = canio_ctl_kind_of(r.link_kind);
  if (r.kind == CANIO_CTL_CONTROLLER) {
    struct can_bittiming bt;
    memset(&bt, 0, sizeof bt);
    if (can_get_bittiming(ifname, &bt) == 0) {
      r.have_bitrate = 1;
      r.bitrate = bt.bitrate;
      __u32 ms = 0;
      if (can_get_restart_ms(ifname, &ms) == 0) r.restart_ms = ms;
    }
    int st = -1;
    if (can_get_state(ifname, &st) == 0) {
      r.have_state = 1;
      r.state = st;
    }
    struct can_berr_counter bc;
    if (can_get_berr_counter(ifname, &bc) == 0) {
      r.have_berr = 1;
      r.tx_errors = bc.txerr;
      r.rx_errors = bc.rxerr;
    }
    struct can_device_stats ds;
    if (can_get_device_stats(ifname, &ds) == 0) {
      r.have_stats = 1;
      r.bus_errors = ds.bus_error;
      r.error_warning = ds.error_warning;
      r.error_passive = ds.error_passive;
      r.bus_off = ds.bus_off;
      r.arbitration_lost = ds.arbitration_lost;
      r.restarts = ds.restarts;
    }
  }
  *info = r;
  return 0;
}

int canio_ctl_configure(const char *ifname, uint32_t bitrate, uint32_t restart_ms, int *changed,
                        char *err, size_t errlen) {
  canio_ctl_info_t now;
  *changed = 0;
  if (canio_ctl_read(ifname, &now, err, errlen) != 0) return -1;
  if (now.kind != CANIO_CTL_CONTROLLER) {
    snprintf(err, errlen, "%s (link kind '%s') is not a CAN controller: its bitrate cannot be set",
             ifname, now.link_kind);
    return -1;
  }
  if (!canio_ctl_needs_set(&now, bitrate, restart_ms)) return 0;
  const char *step = "stop";
  errno = 0;
  if (can_do_stop(ifname) == 0) {
    step = "set the bitrate of";
    errno = 0;
    if (can_set_bitrate(ifname, bitrate) == 0) {
      step = "set restart-ms of";
      errno = 0;
      if (can_set_restart_ms(ifname, restart_ms) == 0) {
        step = "start";
        errno = 0;
        if (can_do_start(ifname) == 0) {
          *changed = 1;
          return 0;
        }
      }
    }
  }
  int e = errno;
  snprintf(err, errlen, "%s: cannot %s the interface (bitrate %u bit/s, restart-ms %u): %s%s",
           ifname, step, (unsigned)bitrate, (unsigned)restart_ms,
           e ? strerror(e) : "the kernel refused",
           e == EPERM ? " (needs root or CAP_NET_ADMIN; or set it by hand: ip link set IF type can "
                        "bitrate B restart-ms MS)"
                      : "");
  if (strcmp(step, "stop") != 0) can_do_start(ifname); /* leave it up as it was */
  return -1;
}
