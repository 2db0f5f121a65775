/*
 * hug/canio_trace.h - CAN traces in candump's log format (`candump -L`/-l).
 *
 * One line per frame, exactly as can-utils writes it:
 *
 *     (1436509052.249713) vcan0 123#DEADBEEF
 *
 *   (SECONDS.MICROSECONDS)  seconds zero-padded to 10 digits, always 6 digits
 *                           of microseconds (t_ns is truncated to us);
 *   INTERFACE               the name given to the writer;
 *   FRAME                   as can-utils' lib.c sprint_canframe(), uppercase:
 *     123#DEADBEEF          standard id: 3 hex digits, then 0..8 data bytes
 *     12345678#00           extended id: 8 hex digits
 *     123#R  123#R4         remote frame; the length digit only for len 1..8
 *     20000004#0004...      error frame: CAN_ERR_FLAG | class bits, 8 digits
 *                           (CANIO_FLAG_ERR; a RTR flag on it is ignored)
 *     123##1DEADBEEF        CAN FD: '##', one hex digit of FD flags
 *                           (1 = BRS, 2 = ESI), then 0..64 data bytes
 *   [ T| R]                 optional direction, as `candump -L -x` writes
 *                           (MSG_DONTROUTE); only with CANIO_TRACE_DIRECTION.
 *                           can-utils' canplayer ignores it, log2asc shows
 *                           it as Tx/Rx.
 *
 * canplayer (`canplayer -I FILE vcan0=vcan0`) and log2asc (`log2asc -I FILE
 * vcan0`) read these files.
 *
 * The reader accepts what the writer writes and what can-utils writes: upper
 * or lower case hex, '.' between data bytes, a raw-DLC suffix `_9`..`_F` after
 * 8-byte classic frames (len8_dlc; accepted and dropped: canio_frame_t has no
 * place for it), CRLF line ends, blank lines and comment lines starting with
 * '#' or "DROPCOUNT:" (candump -l writes those).  Anything else is an error
 * naming the column and the problem.
 *
 * canio_frame_t keeps 8 data bytes.  A CAN FD line with more than 8 bytes is
 * read with f->len = its length and the first 8 bytes (the rest is lost; the
 * transport never receives FD frames), and such a frame cannot be written
 * (CANIO_TRACE_EFRAME).
 *
 * Nothing here allocates.  The formatter is for a non-real-time writer
 * thread (it is fast and lock-free, but the FILE* functions block on I/O).
 */
#ifndef HUG_CANIO_TRACE_H
#define HUG_CANIO_TRACE_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "hug/canio_frame.h"

#ifdef __cplusplus
extern "C" {
#endif

enum {
  CANIO_TRACE_OK = 0,
  CANIO_TRACE_EINVAL = -1, /* NULL argument, bad interface name */
  CANIO_TRACE_EPARSE = -2, /* malformed line (message says where and what) */
  CANIO_TRACE_EIO = -3,    /* file could not be opened, read or written */
  CANIO_TRACE_ENOSPC = -4, /* caller buffer too small (nothing useful written) */
  CANIO_TRACE_EFULL = -5,  /* canio_trace_read_array(): more frames than capacity */
  CANIO_TRACE_ESTOP = -6,  /* the callback asked to stop */
  CANIO_TRACE_EFRAME = -7, /* frame cannot be written (len > 8 classic / > 8 FD, id out of range) */
};

/* CAN FD flags of a frame (aliases of CANIO_FLAG_BRS/ESI of canio_frame.h).
 * Meaningful with CANIO_FLAG_FD. */
enum {
  CANIO_TRACE_FLAG_BRS = CANIO_FLAG_BRS, /* bit-rate switch (CANFD_BRS) */
  CANIO_TRACE_FLAG_ESI = CANIO_FLAG_ESI, /* error state indicator (CANFD_ESI) */
};

/* Writer options (bit set). */
enum {
  CANIO_TRACE_DIRECTION = 1u << 0, /* append " T" (CANIO_FLAG_TX) or " R" */
};

/* Longest line the reader accepts, without the line end.  A 64-byte FD frame
 * with a 15-character interface name and direction is 178 characters. */
#define CANIO_TRACE_LINE_MAX 255
/* A buffer of this size always holds a formatted line of a writable frame
 * (canio_frame_t: at most 8 data bytes) and its NUL. */
#define CANIO_TRACE_FMT_MAX 96
/* Longest interface name (IFNAMSIZ - 1). */
#define CANIO_TRACE_IFNAME_MAX 15

/* Formats one line (no line end) into buf[size].
 * ifname: 1..15 characters, no whitespace.  opts: CANIO_TRACE_DIRECTION or 0.
 * Returns the length written (excluding the NUL, always written when size > 0),
 * CANIO_TRACE_EINVAL (NULL, bad ifname), CANIO_TRACE_EFRAME (len > 8, id out
 * of range for its kind), CANIO_TRACE_ENOSPC (size too small; buf holds "").
 * Allocates nothing; never blocks; thread-safe. */
int canio_trace_format(char *buf, size_t size, const canio_frame_t *f, const char *ifname,
                       unsigned opts);

/* Formats a line and writes it with '\n' to fp.
 * Returns CANIO_TRACE_OK, the errors of canio_trace_format(), or
 * CANIO_TRACE_EIO when the write fails.  Blocks on fp; no allocation. */
int canio_trace_write(FILE *fp, const canio_frame_t *f, const char *ifname, unsigned opts);

/* Parses one line (NUL-terminated; a trailing "\n" or "\r\n" is allowed).
 * Returns 1: a frame, in *f (t_ns from the timestamp, flags EXT/RTR/ERR/FD,
 *            CANIO_TRACE_FLAG_BRS/ESI, CANIO_FLAG_TX for a " T" direction)
 *            and the interface name in ifname[ifn] (ifname may be NULL);
 *         0: blank or comment line (*f untouched);
 *         CANIO_TRACE_EPARSE: malformed; err[errlen] (may be NULL) says what
 *            and at which column (1-based), e.g. "column 27: bad hex digit 'G'";
 *         CANIO_TRACE_EINVAL: line or f NULL, or ifn too small for the name.
 * Allocates nothing; thread-safe. */
int canio_trace_parse_line(const char *line, canio_frame_t *f, char *ifname, size_t ifn, char *err,
                           size_t errlen);

/* Called per frame by the readers; `line` is the 1-based line number.
 * Return 0 to go on, nonzero to stop (the reader then returns CANIO_TRACE_ESTOP). */
typedef int (*canio_trace_frame_cb)(void *user, const canio_frame_t *f, const char *ifname,
                                    unsigned long line);

/* Reads fp line by line, calling cb for each frame, until EOF or the first
 * malformed line.  name: how the file is named in messages.
 * *n_frames (may be NULL): frames passed to cb, also on error.
 * Returns CANIO_TRACE_OK; CANIO_TRACE_EPARSE with err = "NAME:LINE: what"
 * (frames before that line were delivered); CANIO_TRACE_EIO (read error);
 * CANIO_TRACE_ESTOP; CANIO_TRACE_EINVAL.  Lines longer than
 * CANIO_TRACE_LINE_MAX are malformed ("line too long").
 * Blocks on fp; allocates nothing (one line buffer on the stack). */
int canio_trace_read_stream(FILE *fp, const char *name, canio_trace_frame_cb cb, void *user,
                            unsigned long *n_frames, char *err, size_t errlen);

/* As canio_trace_read_stream() on the file at path (opened and closed here;
 * CANIO_TRACE_EIO "PATH: <strerror>" if it cannot be opened, "PATH: not a
 * regular file (a FIFO)" for a FIFO, device or folder, refused at once, and
 * "PATH: larger than 64 GiB"). */
#define CANIO_TRACE_FILE_MAX (64ULL << 30)
#define CANIO_TRACE_FILE_MAX_TEXT "64 GiB"
int canio_trace_read_file(const char *path, canio_trace_frame_cb cb, void *user,
                          unsigned long *n_frames, char *err, size_t errlen);

/* Reads the file at path into frames[cap]; *n (required) = frames stored,
 * also on error.  Interface names are not kept.
 * Returns as canio_trace_read_file(), and CANIO_TRACE_EFULL with
 * "PATH:LINE: more than CAP frames" when the array is full. */
int canio_trace_read_array(const char *path, canio_frame_t *frames, size_t cap, size_t *n,
                           char *err, size_t errlen);

/* Static description of a CANIO_TRACE_* code.  Never NULL. */
const char *canio_trace_strerror(int rc);

#ifdef __cplusplus
}
#endif
#endif
