/* Cyclone DDS 0.10's wildcard receive sockets bound to lo (lopin.h). */
#include <dirent.h>
#include <errno.h>
#include <netinet/in.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/stat.h>

#include "lopin.h"

/* 1 and the socket's inode if fd is a UDP socket bound to the wildcard
 * address (IPv4 or IPv6) and to no device; 0 otherwise. */
static int wildcard_udp(int fd, unsigned long *inode) {
  struct stat st;
  if (fstat(fd, &st) != 0 || !S_ISSOCK(st.st_mode)) return 0;
  int type = 0;
  socklen_t len = sizeof type;
  if (getsockopt(fd, SOL_SOCKET, SO_TYPE, &type, &len) != 0 || type != SOCK_DGRAM) return 0;
  struct sockaddr_storage a;
  len = sizeof a;
  if (getsockname(fd, (struct sockaddr *)&a, &len) != 0) return 0;
  if (a.ss_family == AF_INET) {
    if (((const struct sockaddr_in *)&a)->sin_addr.s_addr != htonl(INADDR_ANY)) return 0;
  } else if (a.ss_family == AF_INET6) {
    if (!IN6_IS_ADDR_UNSPECIFIED(&((const struct sockaddr_in6 *)&a)->sin6_addr)) return 0;
  } else {
    return 0;
  }
  char dev[32] = "";
  len = sizeof dev;
  if (getsockopt(fd, SOL_SOCKET, SO_BINDTODEVICE, dev, &len) == 0 && len > 0 && dev[0]) return 0;
  *inode = (unsigned long)st.st_ino;
  return 1;
}

/* Calls each(fd, inode, ctx) for every wildcard UDP socket of the process;
 * stops at the first non-zero return and returns it; -2 when /proc/self/fd
 * cannot be read. */
static int each_wildcard_udp(int (*each)(int, unsigned long, void *), void *ctx) {
  DIR *d = opendir("/proc/self/fd");
  if (!d) return -2;
  int self = dirfd(d), rc = 0;
  struct dirent *e;
  while (rc == 0 && (e = readdir(d)) != NULL) {
    char *end;
    long fd = strtol(e->d_name, &end, 10);
    unsigned long inode;
    if (end == e->d_name || *end || fd < 0 || fd == self) continue;
    if (wildcard_udp((int)fd, &inode)) rc = each((int)fd, inode, ctx);
  }
  closedir(d);
  return rc;
}

static int mark_one(int fd, unsigned long inode, void *ctx) {
  (void)fd;
  ddspub_lo_t *m = ctx;
  if (m->n >= DDSPUB_LO_MAX) return -1;
  m->inode[m->n++] = inode;
  return 0;
}

int ddspub_lo_mark(ddspub_lo_t *m, char *err, size_t n) {
  m->n = 0;
  int rc = each_wildcard_udp(mark_one, m);
  if (rc == 0) return 0;
  if (err && n) {
    if (rc == -2)
      snprintf(err, n, "cannot read /proc/self/fd: %s", strerror(errno));
    else
      snprintf(err, n, "more than %d UDP sockets on all addresses", DDSPUB_LO_MAX);
  }
  return -1;
}

typedef struct {
  const ddspub_lo_t *m;
  int pinned, fd, errnum;
} pin_ctx_t;

static int pin_one(int fd, unsigned long inode, void *ctx) {
  pin_ctx_t *p = ctx;
  for (int i = 0; i < p->m->n; i++)
    if (p->m->inode[i] == inode) return 0;
  static const char lo[] = "lo";
  if (setsockopt(fd, SOL_SOCKET, SO_BINDTODEVICE, lo, (socklen_t)sizeof lo) != 0) {
    p->fd = fd;
    p->errnum = errno;
    return -1;
  }
  p->pinned++;
  return 0;
}

int ddspub_lo_pin(const ddspub_lo_t *m, char *err, size_t n) {
  pin_ctx_t p = {m, 0, -1, 0};
  int rc = each_wildcard_udp(pin_one, &p);
  if (rc == 0) return p.pinned;
  if (err && n) {
    if (rc == -2)
      snprintf(err, n, "cannot read /proc/self/fd: %s", strerror(errno));
    else
      snprintf(err, n,
               "SO_BINDTODEVICE lo on socket %d: %s (needs Linux 5.7 or later, or CAP_NET_RAW)",
               p.fd, strerror(p.errnum));
  }
  return -1;
}
