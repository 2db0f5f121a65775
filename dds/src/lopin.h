/*
 * lopin.h - keeping Cyclone DDS 0.10's wildcard receive sockets on loopback
 * (private to hug_dds; dds/README.md, "What binds where").
 *
 * Cyclone DDS 0.10 binds its unicast receive sockets (and multicast ones)
 * to INADDR_ANY / in6addr_any whatever the configured interface; no setting
 * changes that.  With the built-in loopback configuration hug_dds therefore
 * binds each of them to the device "lo" (SO_BINDTODEVICE) right after
 * Cyclone opened them: the kernel then delivers to them only what arrives
 * on lo, i.e. what this machine sent.  Cyclone's sockets are told apart
 * from the process's other ones as the wildcard-bound UDP sockets that did
 * not exist when ddspub_lo_mark() was called.
 *
 * Linux only (/proc/self/fd).  Setting SO_BINDTODEVICE on a socket bound to
 * no device needs Linux 5.7 or later, or CAP_NET_RAW.  Neither function
 * allocates nor blocks; not thread-safe against another thread opening
 * sockets between the two calls (such a wildcard UDP socket would be bound
 * to lo too).
 */
#ifndef HUG_DDS_LOPIN_H
#define HUG_DDS_LOPIN_H

#include <stddef.h>

#define DDSPUB_LO_MAX 64 /* wildcard UDP sockets that may exist before */

typedef struct {
  unsigned long inode[DDSPUB_LO_MAX]; /* the socket inodes seen by ddspub_lo_mark */
  int n;
} ddspub_lo_t;

/* Records the wildcard-bound UDP sockets open now.  Returns 0, or -1 with
 * the reason in err (/proc/self/fd unreadable, more than DDSPUB_LO_MAX). */
int ddspub_lo_mark(ddspub_lo_t *m, char *err, size_t n);

/* Binds every wildcard-bound UDP socket not recorded in m, and bound to no
 * device yet, to the device "lo".  Returns how many it bound (0 or more),
 * or -1 with the reason in err (the first socket it could not bind; those
 * before it stay bound to lo). */
int ddspub_lo_pin(const ddspub_lo_t *m, char *err, size_t n);

#endif
