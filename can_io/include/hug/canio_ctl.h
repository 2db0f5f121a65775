/*
 * hug/canio_ctl.h - the CAN controller behind a SocketCAN interface: its
 * bitrate and restart-ms (checked or set), its state (error-active,
 * error-warning, error-passive, bus-off) and its error counters.
 *
 * Library hug_can_ctl (can_io/CMakeLists.txt), apart from hug_can_io so
 * that the reference controller does not need it.  The interface's kind
 * comes from one rtnetlink RTM_GETLINK request (IFLA_INFO_KIND: "can" for a
 * controller driven by the kernel's can-dev, "vcan"/"vxcan" for virtual
 * ones); the controller itself is read and set through Debian's
 * libsocketcan (can_get_bittiming, can_get_state, can_get_berr_counter,
 * can_get_device_stats, can_set_bitrate, can_set_restart_ms), which speaks
 * the same rtnetlink and is what can-utils' users know.
 *
 * canio_ctl_read() and canio_ctl_configure() talk to the kernel over
 * netlink: they block (briefly) and must never be called from the
 * real-time loop; call them before, after, or from a non-real-time thread.
 * The parsing and decision functions are pure: no allocation, no I/O.
 */
#ifndef HUG_CANIO_CTL_H
#define HUG_CANIO_CTL_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef enum {
  CANIO_CTL_NONE = 0,       /* not read (the in-process bus) */
  CANIO_CTL_VIRTUAL = 1,    /* vcan, vxcan: no bitrate, no controller state, no error counters */
  CANIO_CTL_CONTROLLER = 2, /* a CAN controller driven by can-dev (link kind "can") */
  CANIO_CTL_UNKNOWN = 3     /* another kind (slcan on older kernels, ...): not configurable here */
} canio_ctl_kind_t;

/* What was read of one interface (caller-owned; zeroed fields not read). */
typedef struct {
  canio_ctl_kind_t kind;
  char link_kind[16]; /* IFLA_INFO_KIND as the kernel says it; "" when none */
  int have_bitrate;
  uint32_t bitrate;    /* bit/s */
  uint32_t restart_ms; /* automatic restart after bus-off, ms (0: none) */
  int have_state;
  int state; /* CAN_STATE_* of linux/can/netlink.h */
  int have_berr;
  uint16_t tx_errors, rx_errors; /* the controller's TEC and REC */
  int have_stats;
  uint32_t bus_errors, error_warning, error_passive, bus_off, arbitration_lost, restarts;
} canio_ctl_info_t;

/* "error-active", "error-warning", "error-passive", "bus-off", "stopped",
 * "sleeping", else "unknown".  A static string. */
const char *canio_ctl_state_name(int state);

/* Parses a bitrate: bit/s as a number, or with a suffix k (x1000) or M
 * (x1000000): "500000", "500k", "125k", "1M", "62.5k".  It must come to a
 * whole number of bit/s in [1000, 1000000] (classic CAN).  Returns 0 and
 * sets *bps, or -1 with a message in err (*bps unchanged). */
int canio_bitrate_parse(const char *s, uint32_t *bps, char *err, size_t errlen);

/* Checks a bitrate against the protocol's (CANIO_BITRATE, hug.dbc's
 * BA_ "Baudrate").  Returns 0 when they agree, -1 with a message in err. */
int canio_bitrate_check(uint32_t bps, char *err, size_t errlen);

/* 1 when the controller as read (info) must be set to reach bitrate and
 * restart_ms, 0 when it runs so already. */
int canio_ctl_needs_set(const canio_ctl_info_t *info, uint32_t bitrate, uint32_t restart_ms);

/* The link kind in an rtnetlink RTM_NEWLINK message (the answer to
 * RTM_GETLINK): IFLA_LINKINFO / IFLA_INFO_KIND.  Returns 1 with the kind in
 * kind, 0 when the message has none, -1 when it is not an RTM_NEWLINK
 * message or is malformed (truncated attributes).  Pure. */
int canio_ctl_parse_kind(const void *msg, size_t len, char *kind, size_t n);

/* The kind a link kind makes ("can" -> CONTROLLER, "vcan"/"vxcan" ->
 * VIRTUAL, else UNKNOWN). */
canio_ctl_kind_t canio_ctl_kind_of(const char *link_kind);

/* Reads the interface: its kind, and for a controller its bitrate,
 * restart-ms, state, error counters and the driver's statistics (what
 * cannot be read stays have_* = 0).  Returns 0, or -1 with a message in
 * err (no such interface, netlink refused).  Blocks on netlink. */
int canio_ctl_read(const char *ifname, canio_ctl_info_t *info, char *err, size_t errlen);

/* Sets a controller's bitrate and restart-ms when they differ (the
 * interface is taken down, set, and brought up again); *changed says
 * whether it had to.  Returns 0, or -1 with a message in err (not a
 * controller, not permitted, the driver refused the bitrate).  Needs
 * CAP_NET_ADMIN to change anything.  Blocks on netlink. */
int canio_ctl_configure(const char *ifname, uint32_t bitrate, uint32_t restart_ms, int *changed,
                        char *err, size_t errlen);

#ifdef __cplusplus
}
#endif

#endif
