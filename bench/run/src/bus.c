/* The run's bus: the in-process bus (lockstep) -- two frame queues, bench
 * <-> controller, and the link state; frames pass through the same
 * encoders, checks and faults as on a CAN interface, only the kernel is
 * left out -- or a SocketCAN interface. */
#include <errno.h>
#include <net/if.h>
#include <stdio.h>
#include <string.h>
#include <sys/ioctl.h>

#include "run_priv.h"

static int mem_send(void *ctx, const canio_frame_t *f) {
  membus_t *b = ctx;
  if (!b->link_up) {
    b->dropped_down++;
    return -1;
  }
  if (ses_memq_push(&b->to_ctl, f) != 0) {
    b->overflow++;
    return -1;
  }
  return 0;
}

static int mem_recv(void *ctx, canio_frame_t *f) {
  return ses_memq_pop(&((membus_t *)ctx)->to_bench, f);
}

/* ---- the SocketCAN bus ---------------------------------------------------- */
static int sock_send(void *ctx, const canio_frame_t *f) {
  return canio_sock_send(ctx, f);
}

static int sock_send_many(void *ctx, const canio_frame_t *f, int n) {
  return canio_sock_send_many(ctx, f, n);
}

static int sock_recv(void *ctx, canio_frame_t *f) {
  return canio_sock_recv(ctx, f, 0);
}

static int sock_recv_many(void *ctx, canio_frame_t *f, int max) {
  return canio_sock_recv_many(ctx, f, max, 0);
}

/* Takes a network interface up or down (needs CAP_NET_ADMIN).  Returns 0
 * or -errno. */
int bench_session_link_set(int fd, const char *ifname, int up) {
  struct ifreq ifr;
  memset(&ifr, 0, sizeof ifr);
  snprintf(ifr.ifr_name, sizeof ifr.ifr_name, "%s", ifname);
  if (ioctl(fd, SIOCGIFFLAGS, &ifr) != 0) return -errno;
  if (up)
    ifr.ifr_flags = (short)(ifr.ifr_flags | IFF_UP);
  else
    ifr.ifr_flags = (short)(ifr.ifr_flags & ~IFF_UP);
  if (ioctl(fd, SIOCSIFFLAGS, &ifr) != 0) return -errno;
  return 0;
}

/* The loop core's bus for the run's o->bus. */
bench_bus_t bench_session_bus(bench_session_t *S) {
  return S->o->bus == SES_BUS_MEMORY
             ? (bench_bus_t){mem_send, mem_recv, &S->mem, NULL, NULL}
             : (bench_bus_t){sock_send, sock_recv, &S->sock, sock_send_many, sock_recv_many};
}
