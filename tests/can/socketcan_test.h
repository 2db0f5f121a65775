/* test_socketcan's helpers, shared by its files (test_socketcan.c, where
 * they are defined, test_socketcan_link.c and test_socketcan_recv.c). */
#ifndef HUG_TEST_SOCKETCAN_H
#define HUG_TEST_SOCKETCAN_H

#include <stdint.h>
#include <sys/types.h>

#include "hug/can_io.h"
#include "hug/canio_socket.h"

extern const char *IF;  /* from HUG_VCAN_IF */
extern pid_t child_pid; /* a sender process the teardown stops */

/* Runs the shell command printf(fmt, ...); its exit status, or -1. */
#if defined(__GNUC__)
__attribute__((format(printf, 1, 2)))
#endif
int sh(const char *fmt, ...);
uint64_t real_ns(void); /* CLOCK_REALTIME, ns */
uint64_t mono_ms(void); /* CLOCK_MONOTONIC, ms */
void sleep_ms(int ms);
/* A frame: data bytes fill, fill + 1, ... (none for a remote frame). */
canio_frame_t frame(uint32_t id, unsigned flags, uint8_t len, uint8_t fill);
/* Waits up to ms for a frame; returns canio_sock_recv()'s last result. */
int recv_wait(canio_sock_t *s, canio_frame_t *f, int ms);
/* Receives everything pending (waiting `quiet_ms` for stragglers). */
int drain(canio_sock_t *s, int quiet_ms);
/* canio_sock_open(), failing the test on error. */
void open_ok(canio_sock_t *s, const char *ifname, const uint32_t *ids, size_t n,
             const canio_sock_opts_t *o);
void assert_same_frame(const canio_frame_t *got, const canio_frame_t *want);
/* Root and ip(8). */
int have_root_tools(void);

/* test_socketcan_link.c */
void test_link_down_up(void **state);
void test_interface_recreated(void **state);
/* test_socketcan_recv.c */
void test_recv_many(void **state);

#endif
