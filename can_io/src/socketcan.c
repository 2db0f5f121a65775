/*
 * socketcan.c - CAN_RAW transport (hug/canio_socket.h).
 *
 * Notes on kernel behaviour this relies on (net/can/raw.c, net/can/af_can.c):
 *  - `ip link set IF down` sets sk_err = ENETDOWN on every socket bound to IF:
 *    the next recvmsg() (when the queue is empty) or sendmsg() reports it once;
 *    while IF is down, send fails with ENETDOWN and recv finds nothing.
 *  - deleting IF sets sk_err = ENODEV and unbinds the socket; sends then fail
 *    with ENXIO.  Such a socket is useless even if an IF of the same name comes
 *    back (a new ifindex), so it is re-created.
 *  - without CAN_RAW_FD_FRAMES the kernel drops CAN FD frames for this socket
 *    before queueing them (raw_rcv), so they can only be counted with count_fd.
 *  - SO_RXQ_OVFL delivers the socket's u32 sk_drops with every frame.
 *  - recvmsg() flags: MSG_DONTROUTE = sent from this host, MSG_CONFIRM = sent
 *    by this very socket (CAN_RAW_RECV_OWN_MSGS).
 */
#include "hug/canio_socket.h"

#include <errno.h>
#include <fcntl.h>
#include <net/if.h>
#include <poll.h>
#include <stdio.h>
#include <string.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>

#ifndef CAN_ERR_CRTL_ACTIVE
#define CAN_ERR_CRTL_ACTIVE 0x40 /* recovered to error active state (Linux >= 5.x) */
#endif
#ifndef CAN_ERR_CNT
#define CAN_ERR_CNT 0x200U /* TX error counter / data[6], RX error counter / data[7] */
#endif
#ifndef SO_RXQ_OVFL
#define SO_RXQ_OVFL 40
#endif

_Static_assert(CANIO_SOCK_IFNAMSIZ == IFNAMSIZ, "CANIO_SOCK_IFNAMSIZ must equal IFNAMSIZ");

#define SKIP_MAX 64 /* consumed frames skipped per canio_sock_recv() call */

/* ---------------------------------------------------------------- helpers */

static void set_msg(canio_sock_t *s, int err, const char *what) {
  char eb[96];
  if (err != 0)
    snprintf(s->errmsg, sizeof s->errmsg, "CAN interface '%s': %s (%s)", s->ifname, what,
             strerror_r(err, eb, sizeof eb)); /* GNU's: the message, in eb or static */
  else
    snprintf(s->errmsg, sizeof s->errmsg, "CAN interface '%s': %s", s->ifname, what);
}

static void ifreq_name(struct ifreq *ifr, const char *name) {
  memset(ifr, 0, sizeof *ifr);
  size_t n = strlen(name);
  if (n >= sizeof ifr->ifr_name) n = sizeof ifr->ifr_name - 1;
  memcpy(ifr->ifr_name, name, n);
}

static uint64_t mono_ms(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (uint64_t)ts.tv_sec * 1000u + (uint64_t)ts.tv_nsec / 1000000u;
}

/* Interface went down (reopen = 0) or away (reopen = 1). */
static void mark_down(canio_sock_t *s, int reopen) {
  if (!s->link_down) {
    s->link_down = 1;
    s->stats.netdown++;
  }
  if (reopen) s->reopen = 1;
}

/* Clears a pending socket error (e.g. a stale ENETDOWN from a past down). */
static void clear_sock_error(int fd) {
  int e = 0;
  socklen_t l = sizeof e;
  (void)getsockopt(fd, SOL_SOCKET, SO_ERROR, &e, &l);
}

/* A frame was sent: the interface is up (can_send() checks IFF_UP). */
static void note_up(canio_sock_t *s) {
  if (s->link_down && !s->reopen) {
    s->link_down = 0;
    s->bus_state = CANIO_SOCK_ST_UP;
    s->stats.recoveries++;
    clear_sock_error(s->fd);
  }
}

/* Creates, configures and binds a socket for s's interface and settings.
 * On success stores the fd and ifindex and returns OK; else a code, with
 * s->errmsg / s->last_errno set.  Does not touch s->fd. */
static int sock_setup(canio_sock_t *s, int *fd_out, int *ifindex_out, int *is_up) {
  int fd = socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0) {
    s->last_errno = errno;
    set_msg(s, errno, "socket(PF_CAN, SOCK_RAW, CAN_RAW) failed (no CAN in this kernel?)");
    return CANIO_SOCK_ESOCKET;
  }
  struct ifreq ifr;
  ifreq_name(&ifr, s->ifname);
  if (ioctl(fd, SIOCGIFINDEX, &ifr) < 0) {
    int e = errno;
    s->last_errno = e;
    close(fd);
    set_msg(s, e, "no such interface");
    return (e == ENODEV || e == ENXIO) ? CANIO_SOCK_ENODEV : CANIO_SOCK_ESOCKET;
  }
  int ifindex = ifr.ifr_ifindex;
  ifreq_name(&ifr, s->ifname);
  int up = 0;
  if (ioctl(fd, SIOCGIFFLAGS, &ifr) == 0) up = (ifr.ifr_flags & IFF_UP) != 0;

  const char *what = NULL;
  if (s->n_ids > 0) {
    struct can_filter flt[CANIO_SOCK_MAX_IDS];
    for (uint32_t i = 0; i < s->n_ids; i++) {
      flt[i].can_id = s->ids[i];
      flt[i].can_mask = CAN_EFF_FLAG | CAN_SFF_MASK; /* data and remote, standard only */
    }
    if (setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, flt, (socklen_t)(s->n_ids * sizeof flt[0])) < 0)
      what = "setsockopt(CAN_RAW_FILTER) failed";
  }
  can_err_mask_t em = s->opts.err_mask ? (s->opts.err_mask & CAN_ERR_MASK) : CAN_ERR_MASK;
  int one = 1, zero = 0;
  if (!what && setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &em, sizeof em) < 0)
    what = "setsockopt(CAN_RAW_ERR_FILTER) failed";
  if (!what && s->opts.no_loopback &&
      setsockopt(fd, SOL_CAN_RAW, CAN_RAW_LOOPBACK, &zero, sizeof zero) < 0)
    what = "setsockopt(CAN_RAW_LOOPBACK) failed";
  if (!what && s->opts.recv_own &&
      setsockopt(fd, SOL_CAN_RAW, CAN_RAW_RECV_OWN_MSGS, &one, sizeof one) < 0)
    what = "setsockopt(CAN_RAW_RECV_OWN_MSGS) failed";
  if (!what && (s->opts.count_fd || s->opts.return_fd) &&
      setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &one, sizeof one) < 0)
    what = "setsockopt(CAN_RAW_FD_FRAMES) failed";
  if (!what && setsockopt(fd, SOL_SOCKET, SO_TIMESTAMPNS, &one, sizeof one) < 0)
    what = "setsockopt(SO_TIMESTAMPNS) failed";
  if (!what && setsockopt(fd, SOL_SOCKET, SO_RXQ_OVFL, &one, sizeof one) < 0)
    what = "setsockopt(SO_RXQ_OVFL) failed";
  if (!what && s->opts.rcvbuf > 0 &&
      setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &s->opts.rcvbuf, sizeof s->opts.rcvbuf) < 0)
    what = "setsockopt(SO_RCVBUF) failed";
  if (!what && s->opts.sndbuf > 0 &&
      setsockopt(fd, SOL_SOCKET, SO_SNDBUF, &s->opts.sndbuf, sizeof s->opts.sndbuf) < 0)
    what = "setsockopt(SO_SNDBUF) failed";
  if (what) {
    int e = errno;
    s->last_errno = e;
    close(fd);
    set_msg(s, e, what);
    return CANIO_SOCK_ESOCKET;
  }

  struct sockaddr_can addr;
  memset(&addr, 0, sizeof addr);
  addr.can_family = AF_CAN;
  addr.can_ifindex = ifindex;
  if (bind(fd, (struct sockaddr *)&addr, sizeof addr) < 0) {
    int e = errno;
    s->last_errno = e;
    close(fd);
    if (e == ENODEV) {
      set_msg(s, 0, "not a CAN interface (bind: wrong device type)");
      return CANIO_SOCK_ENODEV;
    }
    set_msg(s, e, "bind() failed");
    return CANIO_SOCK_ESOCKET;
  }
  /* Binding to a down interface leaves sk_err = ENETDOWN: the state says DOWN
   * already, so drop it rather than report the same event twice. */
  clear_sock_error(fd);
  *fd_out = fd;
  *ifindex_out = ifindex;
  *is_up = up;
  return CANIO_SOCK_OK;
}

/* ------------------------------------------------------------------- API */

void canio_sock_opts_default(canio_sock_opts_t *o) {
  if (o) memset(o, 0, sizeof *o);
}

int canio_sock_open(canio_sock_t *s, const char *ifname, const uint32_t *ids, size_t n_ids,
                    const canio_sock_opts_t *opts) {
  if (!s) return CANIO_SOCK_EINVAL;
  memset(s, 0, sizeof *s);
  s->fd = -1;
  if (!ifname || ifname[0] == '\0') {
    snprintf(s->errmsg, sizeof s->errmsg, "CAN interface name is empty");
    return CANIO_SOCK_EINVAL;
  }
  size_t nl = strlen(ifname);
  if (nl >= CANIO_SOCK_IFNAMSIZ) {
    snprintf(s->errmsg, sizeof s->errmsg,
             "CAN interface name '%.40s%s' is longer than %d characters", ifname,
             nl > 40 ? "..." : "", CANIO_SOCK_IFNAMSIZ - 1);
    return CANIO_SOCK_EINVAL;
  }
  memcpy(s->ifname, ifname, nl + 1);
  if (n_ids > CANIO_SOCK_MAX_IDS || (n_ids > 0 && !ids)) {
    set_msg(s, 0,
            n_ids > CANIO_SOCK_MAX_IDS ? "more receive ids than CANIO_SOCK_MAX_IDS"
                                       : "receive id list is NULL");
    return CANIO_SOCK_EINVAL;
  }
  for (size_t i = 0; i < n_ids; i++) {
    if (ids[i] > CAN_SFF_MASK) {
      char what[80];
      snprintf(what, sizeof what, "receive id 0x%X is not a standard (11-bit) id",
               (unsigned)ids[i]);
      set_msg(s, 0, what);
      return CANIO_SOCK_EINVAL;
    }
    s->ids[i] = ids[i];
  }
  s->n_ids = (uint32_t)n_ids;
  if (opts) s->opts = *opts;

  int fd = -1, ifindex = 0, up = 0;
  int rc = sock_setup(s, &fd, &ifindex, &up);
  if (rc < 0) return rc;
  s->fd = fd;
  s->ifindex = ifindex;
  s->is_open = 1;
  s->bus_state = CANIO_SOCK_ST_UP;
  if (!up) mark_down(s, 0);
  return CANIO_SOCK_OK;
}

void canio_sock_close(canio_sock_t *s) {
  if (!s) return;
  if (s->is_open && s->fd >= 0) close(s->fd);
  s->fd = -1;
  s->is_open = 0;
  s->rx_pending = 0;
}

/* Updates state and counters from an error frame (classic, can_id has CAN_ERR_FLAG). */
static void decode_error(canio_sock_t *s, const struct can_frame *cf) {
  canid_t cls = cf->can_id & CAN_ERR_MASK;
  uint8_t len = cf->can_dlc > 8 ? 8 : cf->can_dlc;
  uint8_t d[8] = {0};
  memcpy(d, cf->data, len);
  s->stats.err_frames++;
  if (cls & CAN_ERR_CRTL) {
    if (d[1] & (CAN_ERR_CRTL_RX_OVERFLOW | CAN_ERR_CRTL_TX_OVERFLOW)) s->stats.err_ctrl_overflow++;
    if (d[1] & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) {
      s->stats.err_passive++;
      s->bus_state = CANIO_SOCK_ST_ERR_PASSIVE;
    } else if (d[1] & (CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING)) {
      s->stats.err_warning++;
      s->bus_state = CANIO_SOCK_ST_ERR_WARNING;
    }
    if (d[1] & CAN_ERR_CRTL_ACTIVE) {
      s->stats.err_active++;
      s->bus_state = CANIO_SOCK_ST_UP;
    }
  }
  if (cls & (CAN_ERR_PROT | CAN_ERR_BUSERROR)) {
    s->stats.err_bus++;
    if ((cls & CAN_ERR_PROT) && (d[2] & CAN_ERR_PROT_ACTIVE)) {
      s->stats.err_active++;
      s->bus_state = CANIO_SOCK_ST_UP;
    }
  }
  if (cls & CAN_ERR_ACK) s->stats.err_no_ack++;
  if (cls & CAN_ERR_RESTARTED) {
    s->stats.restarted++;
    s->bus_state = CANIO_SOCK_ST_UP;
  }
  if (cls & CAN_ERR_BUSOFF) { /* wins over anything else in the same frame */
    s->stats.bus_off++;
    s->bus_state = CANIO_SOCK_ST_BUS_OFF;
  }
  if ((cls & CAN_ERR_CNT) || d[6] || d[7]) {
    s->stats.tec = d[6];
    s->stats.rec = d[7];
  }
}

/* The control-message buffer of one received frame: its timestamp and the
 * drop count (and room for what else the kernel may add). */
typedef struct {
  _Alignas(struct cmsghdr) char buf[CMSG_SPACE(sizeof(struct timespec)) +
                                    CMSG_SPACE(sizeof(uint32_t)) + 64];
} rx_ctl_t;

static void rx_msghdr(struct msghdr *msg, struct iovec *iov, struct canfd_frame *cf,
                      rx_ctl_t *ctl) {
  iov->iov_base = cf;
  iov->iov_len = sizeof *cf;
  memset(msg, 0, sizeof *msg);
  msg->msg_iov = iov;
  msg->msg_iovlen = 1;
  msg->msg_control = ctl->buf;
  msg->msg_controllen = sizeof ctl->buf;
}

/* A failed recvmsg()/recvmmsg() (errno e): 0 for nothing pending, 1 for
 * EINTR (try again), else the code, counted. */
static int rx_failed(canio_sock_t *s, int e) {
  if (e == EAGAIN || e == EWOULDBLOCK) return 0;
  if (e == EINTR) return 1;
  s->last_errno = e;
  if (e == ENETDOWN) {
    mark_down(s, 0);
    return CANIO_SOCK_ENETDOWN;
  }
  if (e == ENODEV || e == ENXIO) {
    mark_down(s, 1);
    return CANIO_SOCK_ENETDOWN;
  }
  s->stats.rx_errors++;
  return CANIO_SOCK_EIO;
}

/* A CAN FD frame as the protocol layer sees it (return_fd): flagged, its
 * first 8 data bytes. */
static void take_fd(const struct canfd_frame *cf, canio_frame_t *f) {
  memset(f, 0, sizeof *f);
  f->len = cf->len > 8 ? 8 : cf->len;
  f->flags = CANIO_FLAG_FD | ((cf->flags & CANFD_BRS) ? CANIO_FLAG_BRS : 0) |
             ((cf->flags & CANFD_ESI) ? CANIO_FLAG_ESI : 0);
  if (cf->can_id & CAN_EFF_FLAG) {
    f->id = cf->can_id & CAN_EFF_MASK;
    f->flags |= CANIO_FLAG_EXT;
  } else {
    f->id = cf->can_id & CAN_SFF_MASK;
  }
  memcpy(f->data, cf->data, f->len);
}

/* A classic frame.  Returns 0 when it is an error frame consumed here
 * (consume_err), else 1. */
static int take_classic(canio_sock_t *s, const struct can_frame *cc, canio_frame_t *f) {
  memset(f, 0, sizeof *f);
  f->len = cc->can_dlc > 8 ? 8 : cc->can_dlc;
  if (cc->can_id & CAN_ERR_FLAG) {
    decode_error(s, cc);
    if (s->opts.consume_err) return 0;
    f->id = cc->can_id & CAN_ERR_MASK;
    f->flags = CANIO_FLAG_ERR;
  } else if (cc->can_id & CAN_EFF_FLAG) {
    f->id = cc->can_id & CAN_EFF_MASK;
    f->flags = CANIO_FLAG_EXT;
  } else {
    f->id = cc->can_id & CAN_SFF_MASK;
  }
  if ((cc->can_id & CAN_RTR_FLAG) && !(cc->can_id & CAN_ERR_FLAG))
    f->flags |= CANIO_FLAG_RTR;
  else
    memcpy(f->data, cc->data, f->len);
  return 1;
}

/* One received message of n bytes: the checks and counters of
 * canio_sock_recv().  Returns 1 (a frame in *f) or 0 (consumed: an FD
 * frame without return_fd, a short read, an error frame with consume_err). */
static int rx_take(canio_sock_t *s, struct msghdr *msg, ssize_t n, const struct canfd_frame *cf,
                   canio_frame_t *f, uint64_t now_ns) {
  int have_ts = 0;
  uint64_t ts_ns = 0;
  for (struct cmsghdr *c = CMSG_FIRSTHDR(msg); c; c = CMSG_NXTHDR(msg, c)) {
    if (c->cmsg_level != SOL_SOCKET) continue;
    if (c->cmsg_type == SCM_TIMESTAMPNS && c->cmsg_len >= CMSG_LEN(sizeof(struct timespec))) {
      struct timespec ts;
      memcpy(&ts, CMSG_DATA(c), sizeof ts);
      ts_ns = (uint64_t)ts.tv_sec * 1000000000u + (uint64_t)ts.tv_nsec;
      have_ts = 1;
    } else if (c->cmsg_type == SO_RXQ_OVFL && c->cmsg_len >= CMSG_LEN(sizeof(uint32_t))) {
      uint32_t cnt;
      memcpy(&cnt, CMSG_DATA(c), sizeof cnt);
      /* u32 modular difference: correct across the kernel counter's wrap */
      s->stats.rx_overflow_drops += (uint32_t)(cnt - s->last_dropcnt);
      s->last_dropcnt = cnt;
    }
  }

  if (n == (ssize_t)CANFD_MTU) { /* only with count_fd or return_fd */
    if (!s->opts.return_fd) {
      s->stats.rx_fd_rejected++;
      return 0;
    }
    take_fd(cf, f);
  } else if (n != (ssize_t)CAN_MTU) {
    s->stats.rx_errors++;
    return 0;
  } else if (!take_classic(s, (const struct can_frame *)(const void *)cf, f)) {
    return 0; /* an error frame, consumed */
  }
  /* no note_up() here: a frame queued before a down proves nothing */
  if (msg->msg_flags & MSG_CONFIRM) {
    f->flags |= CANIO_FLAG_TX;
    s->stats.rx_own++;
  }
  if (have_ts) {
    f->t_ns = ts_ns;
  } else {
    f->t_ns = now_ns;
    s->stats.rx_no_timestamp++;
  }
  s->stats.rx++;
  return 1;
}

/* An error that canio_sock_recv_many() met after it had taken frames. */
static int rx_pending(canio_sock_t *s) {
  int rc = s->rx_pending;
  s->rx_pending = 0;
  return rc;
}

int canio_sock_recv(canio_sock_t *s, canio_frame_t *f, uint64_t now_ns) {
  if (!s || !f) return CANIO_SOCK_EINVAL;
  if (s->is_open && s->rx_pending) return rx_pending(s);
  if (!s->is_open || s->fd < 0 || s->reopen) return CANIO_SOCK_ECLOSED;

  for (int skipped = 0; skipped < SKIP_MAX; skipped++) {
    struct canfd_frame cf;
    rx_ctl_t ctl;
    struct iovec iov;
    struct msghdr msg;
    rx_msghdr(&msg, &iov, &cf, &ctl);
    ssize_t n = recvmsg(s->fd, &msg, MSG_DONTWAIT);
    if (n < 0) {
      int rc = rx_failed(s, errno);
      if (rc == 1) continue; /* EINTR */
      return rc;
    }
    if (rx_take(s, &msg, n, &cf, f, now_ns)) return 1;
  }
  return 0;
}

int canio_sock_recv_many(canio_sock_t *s, canio_frame_t *f, int max, uint64_t now_ns) {
  if (!s || (!f && max > 0) || max < 0) return CANIO_SOCK_EINVAL;
  if (s->is_open && s->rx_pending) return rx_pending(s);
  if (!s->is_open || s->fd < 0 || s->reopen) return CANIO_SOCK_ECLOSED;

  int got = 0, skipped = 0;
  while (got < max && skipped < SKIP_MAX) {
    struct canfd_frame cf[CANIO_SOCK_BATCH];
    rx_ctl_t ctl[CANIO_SOCK_BATCH];
    struct iovec iov[CANIO_SOCK_BATCH];
    struct mmsghdr mh[CANIO_SOCK_BATCH];
    /* no more messages than frames wanted: each one may be a frame */
    int k = max - got < CANIO_SOCK_BATCH ? max - got : CANIO_SOCK_BATCH;
    for (int i = 0; i < k; i++) {
      rx_msghdr(&mh[i].msg_hdr, &iov[i], &cf[i], &ctl[i]);
      mh[i].msg_len = 0;
    }
    int r = recvmmsg(s->fd, mh, (unsigned)k, MSG_DONTWAIT, NULL);
    if (r < 0) {
      int rc = rx_failed(s, errno);
      if (rc == 1) { /* EINTR */
        skipped++;
        continue;
      }
      if (got == 0) return rc;
      /* an error after frames: they are returned now, the error by the
       * next receive (the kernel has handed it over already) */
      if (rc < 0) s->rx_pending = rc;
      return got;
    }
    for (int i = 0; i < r; i++) {
      if (rx_take(s, &mh[i].msg_hdr, (ssize_t)mh[i].msg_len, &cf[i], &f[got], now_ns))
        got++;
      else
        skipped++;
    }
    if (r < k) break; /* the queue is empty: no call just to hear EAGAIN */
  }
  return got;
}

/* Builds the kernel frame; returns OK or EINVAL. */
static int to_can_frame(const canio_frame_t *f, struct can_frame *cf) {
  if (f->len > 8 || (f->flags & CANIO_FLAG_FD)) return CANIO_SOCK_EINVAL;
  memset(cf, 0, sizeof *cf);
  if (f->flags & CANIO_FLAG_ERR) {
    if (f->id & ~(uint32_t)CAN_ERR_MASK) return CANIO_SOCK_EINVAL;
    cf->can_id = f->id | CAN_ERR_FLAG;
  } else if (f->flags & CANIO_FLAG_EXT) {
    if (f->id > CAN_EFF_MASK) return CANIO_SOCK_EINVAL;
    cf->can_id = f->id | CAN_EFF_FLAG;
  } else {
    if (f->id > CAN_SFF_MASK) return CANIO_SOCK_EINVAL;
    cf->can_id = f->id;
  }
  if ((f->flags & CANIO_FLAG_RTR) && !(f->flags & CANIO_FLAG_ERR)) cf->can_id |= CAN_RTR_FLAG;
  cf->can_dlc = f->len;
  if (!(cf->can_id & CAN_RTR_FLAG)) memcpy(cf->data, f->data, f->len);
  return CANIO_SOCK_OK;
}

/* One send attempt.  Returns OK, or the errno-derived code with *err set;
 * counts nothing except state changes. */
static int send_once(canio_sock_t *s, const struct can_frame *cf, int *err) {
  *err = 0;
  for (int tries = 0; tries < 2; tries++) {
    ssize_t n = send(s->fd, cf, sizeof *cf, MSG_DONTWAIT);
    if (n == (ssize_t)sizeof *cf) {
      note_up(s);
      return CANIO_SOCK_OK;
    }
    int e = n < 0 ? errno : EIO;
    if (e == EINTR) continue;
    *err = e;
    s->last_errno = e;
    if (e == EAGAIN || e == EWOULDBLOCK || e == ENOBUFS) return CANIO_SOCK_EAGAIN;
    if (e == ENETDOWN) {
      mark_down(s, 0);
      return CANIO_SOCK_ENETDOWN;
    }
    if (e == ENXIO || e == ENODEV) {
      mark_down(s, 1);
      return CANIO_SOCK_ENETDOWN;
    }
    return CANIO_SOCK_EIO;
  }
  *err = EINTR;
  return CANIO_SOCK_EIO;
}

static int send_common(canio_sock_t *s, const canio_frame_t *f, int timeout_ms) {
  if (!s || !f) return CANIO_SOCK_EINVAL;
  struct can_frame cf;
  if (to_can_frame(f, &cf) < 0) return CANIO_SOCK_EINVAL;
  if (!s->is_open || s->fd < 0) return CANIO_SOCK_ECLOSED;
  if (s->reopen) { /* unbound socket: do not even try */
    s->stats.tx_errors++;
    return CANIO_SOCK_ENETDOWN;
  }
  int err = 0;
  int rc = send_once(s, &cf, &err);
  if (rc == CANIO_SOCK_EAGAIN && timeout_ms > 0) {
    uint64_t deadline = mono_ms() + (uint64_t)timeout_ms;
    while (rc == CANIO_SOCK_EAGAIN) {
      uint64_t now = mono_ms();
      if (now >= deadline) {
        rc = CANIO_SOCK_ETIMEDOUT;
        break;
      }
      int left = (int)(deadline - now);
      if (err == ENOBUFS) {
        /* the qdisc/driver queue is full while the socket buffer has room:
         * POLLOUT would be immediate, so wait a little instead */
        (void)poll(NULL, 0, left < 2 ? left : 2);
      } else {
        struct pollfd p = {.fd = s->fd, .events = POLLOUT, .revents = 0};
        (void)poll(&p, 1, left);
      }
      rc = send_once(s, &cf, &err);
    }
  }
  if (rc == CANIO_SOCK_OK)
    s->stats.tx++;
  else if (rc == CANIO_SOCK_EAGAIN || rc == CANIO_SOCK_ETIMEDOUT)
    s->stats.tx_dropped++;
  else
    s->stats.tx_errors++;
  return rc;
}

int canio_sock_send(canio_sock_t *s, const canio_frame_t *f) {
  return send_common(s, f, 0);
}

int canio_sock_send_many(canio_sock_t *s, const canio_frame_t *f, int n) {
  if (!s || (!f && n > 0) || n < 0) return CANIO_SOCK_EINVAL;
  if (!s->is_open || s->fd < 0) return CANIO_SOCK_ECLOSED;
  int done = 0;
  while (done < n) {
    struct can_frame cf[CANIO_SOCK_BATCH];
    struct mmsghdr mh[CANIO_SOCK_BATCH];
    struct iovec iov[CANIO_SOCK_BATCH];
    int k = 0;
    for (; k < CANIO_SOCK_BATCH && done + k < n; k++) {
      if (to_can_frame(&f[done + k], &cf[k]) < 0) break;
      iov[k].iov_base = &cf[k];
      iov[k].iov_len = sizeof cf[k];
      memset(&mh[k], 0, sizeof mh[k]);
      mh[k].msg_hdr.msg_iov = &iov[k];
      mh[k].msg_hdr.msg_iovlen = 1;
    }
    if (k == 0) { /* an invalid frame: count it, go on */
      s->stats.tx_errors++;
      done++;
      continue;
    }
    if (s->reopen) {
      s->stats.tx_errors += (uint64_t)(n - done);
      return done > 0 ? done : CANIO_SOCK_ENETDOWN;
    }
    int r = sendmmsg(s->fd, mh, (unsigned)k, MSG_DONTWAIT);
    if (r > 0) {
      note_up(s);
      s->stats.tx += (uint64_t)r;
      done += r;
      continue;
    }
    /* the first frame of the batch failed: classify it as a single send */
    int err = 0;
    int rc = send_once(s, &cf[0], &err);
    if (rc == CANIO_SOCK_OK) {
      s->stats.tx++;
      done++;
      continue;
    }
    uint64_t left = (uint64_t)(n - done);
    if (rc == CANIO_SOCK_EAGAIN)
      s->stats.tx_dropped += left;
    else
      s->stats.tx_errors += left;
    return done > 0 ? done : rc;
  }
  return done;
}

int canio_sock_send_wait(canio_sock_t *s, const canio_frame_t *f, int timeout_ms) {
  return send_common(s, f, timeout_ms < 0 ? 0 : timeout_ms);
}

/* Replaces the socket by a fresh one on the (re-created) interface, keeping
 * the fd number.  Returns OK or a negative code (state unchanged). */
static int reopen(canio_sock_t *s) {
  int fd = -1, ifindex = 0, up = 0;
  int rc = sock_setup(s, &fd, &ifindex, &up);
  if (rc < 0) return rc;
  if (s->fd >= 0 && fd != s->fd) {
    if (dup2(fd, s->fd) < 0) {
      s->last_errno = errno;
      close(fd);
      set_msg(s, s->last_errno, "re-open: dup2() failed");
      return CANIO_SOCK_ESOCKET;
    }
    close(fd);
    (void)fcntl(s->fd, F_SETFD, FD_CLOEXEC); /* dup2 clears it; O_NONBLOCK is kept */
  } else {
    s->fd = fd;
  }
  s->ifindex = ifindex;
  s->last_dropcnt = 0; /* a new socket's sk_drops starts at 0 */
  s->reopen = 0;
  s->stats.reopens++;
  return CANIO_SOCK_OK;
}

int canio_sock_poll_health(canio_sock_t *s) {
  if (!s) return CANIO_SOCK_EINVAL;
  if (!s->is_open || s->fd < 0) return CANIO_SOCK_ECLOSED;
  struct ifreq ifr;
  ifreq_name(&ifr, s->ifname);
  if (ioctl(s->fd, SIOCGIFINDEX, &ifr) < 0) { /* interface gone */
    s->last_errno = errno;
    mark_down(s, 1);
    return (int)canio_sock_state(s);
  }
  int ifindex = ifr.ifr_ifindex;
  ifreq_name(&ifr, s->ifname);
  if (ioctl(s->fd, SIOCGIFFLAGS, &ifr) < 0) {
    s->last_errno = errno;
    mark_down(s, 1);
    return (int)canio_sock_state(s);
  }
  if (ifindex != s->ifindex) mark_down(s, 1); /* deleted and re-created since */
  if (!(ifr.ifr_flags & IFF_UP)) {
    mark_down(s, 0);
    return (int)canio_sock_state(s);
  }
  if (s->reopen && reopen(s) < 0) return (int)canio_sock_state(s);
  if (s->link_down) {
    s->link_down = 0;
    s->bus_state = CANIO_SOCK_ST_UP; /* a controller restarts error-active */
    s->stats.recoveries++;
    clear_sock_error(s->fd);
  }
  return (int)canio_sock_state(s);
}

canio_sock_state_t canio_sock_state(const canio_sock_t *s) {
  if (!s || !s->is_open) return CANIO_SOCK_ST_CLOSED;
  if (s->link_down) return CANIO_SOCK_ST_DOWN;
  return (canio_sock_state_t)s->bus_state;
}

void canio_sock_stats(const canio_sock_t *s, canio_sock_stats_t *out) {
  if (!s || !out) return;
  *out = s->stats;
}

int canio_sock_fd(const canio_sock_t *s) {
  return (s && s->is_open) ? s->fd : -1;
}

const char *canio_sock_errmsg(const canio_sock_t *s) {
  return s ? s->errmsg : "";
}

int canio_sock_errno(const canio_sock_t *s) {
  return s ? s->last_errno : 0;
}

const char *canio_sock_strerror(int rc) {
  switch (rc) {
  case CANIO_SOCK_OK:
    return "success";
  case CANIO_SOCK_EINVAL:
    return "invalid argument";
  case CANIO_SOCK_ENODEV:
    return "no such CAN interface";
  case CANIO_SOCK_ESOCKET:
    return "CAN socket setup failed";
  case CANIO_SOCK_EAGAIN:
    return "transmit queue full, frame dropped";
  case CANIO_SOCK_ENETDOWN:
    return "CAN interface down";
  case CANIO_SOCK_ETIMEDOUT:
    return "timed out waiting for transmit queue space";
  case CANIO_SOCK_EIO:
    return "CAN socket I/O error";
  case CANIO_SOCK_ECLOSED:
    return "CAN socket not open";
  default:
    return rc > 0 ? "success" : "unknown CAN socket error";
  }
}

const char *canio_sock_state_name(canio_sock_state_t st) {
  switch (st) {
  case CANIO_SOCK_ST_CLOSED:
    return "closed";
  case CANIO_SOCK_ST_UP:
    return "up";
  case CANIO_SOCK_ST_ERR_WARNING:
    return "error-warning";
  case CANIO_SOCK_ST_ERR_PASSIVE:
    return "error-passive";
  case CANIO_SOCK_ST_BUS_OFF:
    return "bus-off";
  case CANIO_SOCK_ST_DOWN:
    return "down";
  }
  return "unknown";
}
