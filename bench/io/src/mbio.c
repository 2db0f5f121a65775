/* The bench as a Modbus TCP and RTU server (mbio.h), with libmodbus. */
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <modbus/modbus.h>
#include <poll.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include "hug/bench_mbio.h"

typedef enum { T_U16, T_S16, T_U32, T_S32 } typ_t;
#define U16 T_U16
#define S16 T_S16
#define U32 T_U32
#define S32 T_S32

typedef struct {
  int addr;
  const char *name, *doc;
} bit_t;
typedef struct {
  int addr;
  const char *name;
  typ_t type;
  double scale;
  const char *unit;
  double lo, hi;
  const char *doc;
} reg_t;

static const bit_t k_coils[] = {
#define COIL(a, n, d) {a, #n, d},
#include "hug/bench_mbio_map.def"
};
static const bit_t k_discs[] = {
#define DISC(a, n, d) {a, #n, d},
#include "hug/bench_mbio_map.def"
};
enum {
#define IREG(a, n, t, s, u, d) IR_##n,
#include "hug/bench_mbio_map.def"
  N_IREGS
};
static const reg_t k_iregs[] = {
#define IREG(a, n, t, s, u, d) {a, #n, t, s, u, 0, 0, d},
#include "hug/bench_mbio_map.def"
};
static const reg_t k_hregs[] = {
#define HREG(a, n, t, s, u, lo, hi, d) {a, #n, t, s, u, lo, hi, d},
#include "hug/bench_mbio_map.def"
};
#define N_COILS ((int)(sizeof k_coils / sizeof k_coils[0]))
#define N_DISCS ((int)(sizeof k_discs / sizeof k_discs[0]))
#define N_HREGS ((int)(sizeof k_hregs / sizeof k_hregs[0]))

static int words(typ_t t) {
  return t == T_U32 || t == T_S32 ? 2 : 1;
}

/* The extent of each table (highest address + 1). */
static int extent_bits(const bit_t *b, int n) {
  int e = 0;
  for (int i = 0; i < n; i++)
    if (b[i].addr + 1 > e) e = b[i].addr + 1;
  return e;
}
static int extent_regs(const reg_t *r, int n) {
  int e = 0;
  for (int i = 0; i < n; i++)
    if (r[i].addr + words(r[i].type) > e) e = r[i].addr + words(r[i].type);
  return e;
}

void bench_mbio_map_write(FILE *f, int md) {
  static const char *const tn[] = {"u16", "s16", "u32", "s32"};
  if (md)
    fputs("| table | address | name | type | scale | unit | range | meaning |\n"
          "|---|---|---|---|---|---|---|---|\n",
          f);
  else
    fputs("table,address,name,type,scale,unit,min,max,doc\n", f);
  for (int i = 0; i < N_COILS; i++)
    fprintf(f, md ? "| coil | %d | %s | bit | | | | %s |\n" : "coil,%d,%s,bit,1,,0,1,\"%s\"\n",
            k_coils[i].addr, k_coils[i].name, k_coils[i].doc);
  for (int i = 0; i < N_DISCS; i++)
    fprintf(f,
            md ? "| discrete input | %d | %s | bit | | | | %s |\n"
               : "discrete,%d,%s,bit,1,,0,1,\"%s\"\n",
            k_discs[i].addr, k_discs[i].name, k_discs[i].doc);
  for (int i = 0; i < N_IREGS; i++) {
    const reg_t *r = &k_iregs[i];
    if (md)
      fprintf(f, "| input register | %d%s | %s | %s | %g | %s | | %s |\n", r->addr,
              words(r->type) == 2 ? "-" : "", r->name, tn[r->type], r->scale, r->unit, r->doc);
    else
      fprintf(f, "input,%d,%s,%s,%g,%s,,,\"%s\"\n", r->addr, r->name, tn[r->type], r->scale,
              r->unit, r->doc);
  }
  for (int i = 0; i < N_HREGS; i++) {
    const reg_t *r = &k_hregs[i];
    if (md)
      fprintf(f, "| holding register | %d | %s | %s | %g | %s | %g .. %g | %s |\n", r->addr,
              r->name, tn[r->type], r->scale, r->unit, r->lo, r->hi, r->doc);
    else
      fprintf(f, "holding,%d,%s,%s,%g,%s,%g,%g,\"%s\"\n", r->addr, r->name, tn[r->type], r->scale,
              r->unit, r->lo, r->hi, r->doc);
  }
}

/* ---- the server ------------------------------------------------------------ */
#define MAX_CLIENTS MBIO_MAX_CLIENTS
#define MBAP_LEN 7               /* transaction, protocol, length, unit */
#define TCP_BUF (MBAP_LEN + 253) /* one whole ADU: the longest PDU is 253 bytes */

struct client {
  int fd;           /* -1: a free slot */
  int n;            /* bytes in buf */
  int served;       /* a whole frame has come (an active client, not a bare connection) */
  uint64_t last_ns; /* connected, or its last whole frame */
  uint8_t buf[TCP_BUF];
};

struct mbio {
  int listen_fd, port, max_clients, tcp; /* tcp: 1 when listening */
  uint64_t idle_ns;                      /* 0: no idle timeout */
  pthread_t tcp_thread;
  atomic_int stop;
  pthread_mutex_t mx; /* view, mapping, stats, the ring's producer side */
  bench_mbio_view_t view;
  modbus_mapping_t *map;
  bench_ring_t *cmds;
  bench_mbio_stats_t st;
  modbus_t *rtu; /* the RTU context (NULL: none) */
  pthread_t rtu_thread;
  int rtu_fd, rtu_slave, rtu_silence_ms;
  modbus_t *tcp_ctx; /* answers on each client's socket in turn (the TCP thread's) */
  struct client clients[MAX_CLIENTS];
};

static void put_reg(uint16_t *regs, const reg_t *r, double value) {
  double x = round(value / r->scale);
  switch (r->type) {
  case T_U16:
    regs[r->addr] = (uint16_t)(x < 0 ? 0 : x > 65535 ? 65535 : x);
    break;
  case T_S16:
    regs[r->addr] = (uint16_t)(int16_t)(x < -32768 ? -32768 : x > 32767 ? 32767 : x);
    break;
  case T_U32: {
    uint32_t u = (uint32_t)(x < 0 ? 0 : x > 4294967295.0 ? 4294967295.0 : x);
    regs[r->addr] = (uint16_t)(u >> 16);
    regs[r->addr + 1] = (uint16_t)u;
    break;
  }
  case T_S32: {
    int32_t s = (int32_t)(x < -2147483648.0 ? -2147483648.0 : x > 2147483647.0 ? 2147483647.0 : x);
    uint32_t u = (uint32_t)s;
    regs[r->addr] = (uint16_t)(u >> 16);
    regs[r->addr + 1] = (uint16_t)u;
    break;
  }
  }
}

static double get_reg(const reg_t *r, uint16_t raw) {
  return (r->type == T_S16 ? (double)(int16_t)raw : (double)raw) * r->scale;
}

static int decimals(double scale) {
  int d = 0;
  for (double s = scale; s < 0.999 && d < 6; s *= 10.0)
    d++;
  return d;
}

int bench_mbio_describe_write(int addr, uint16_t raw, char *buf, size_t n) {
  if (!buf || n == 0) return -1;
  if (addr >= 1000) {
    for (int i = 0; i < N_HREGS; i++) {
      const reg_t *r = &k_hregs[i];
      if (r->addr != addr - 1000) continue;
      snprintf(buf, n, "holding register %s = %.*f%s%s", r->name, decimals(r->scale),
               get_reg(r, raw), r->unit[0] ? " " : "", r->unit);
      return 0;
    }
    snprintf(buf, n, "holding register %d (not in the map) = raw %u", addr - 1000, (unsigned)raw);
    return -1;
  }
  for (int i = 0; i < N_COILS; i++)
    if (k_coils[i].addr == addr) {
      snprintf(buf, n, "coil %s %s", k_coils[i].name, raw ? "on" : "off");
      return 0;
    }
  snprintf(buf, n, "coil %d (not in the map) = %u", addr, (unsigned)raw);
  return -1;
}

#define DEG (180.0 / 3.14159265358979323846)

/* The mapping from the view (under mx). */
static void refresh(struct mbio *m) {
  const bench_mbio_view_t *v = &m->view;
  const bench_snapshot_t *s = &v->snap;
  uint16_t *ir = m->map->tab_input_registers;
  double heading = fmod(s->yaw * DEG + 360.0, 360.0);
  double val[N_IREGS] = {[IR_MAP_VERSION] = 2,
                         [IR_SIM_TIME] = s->t,
                         [IR_DEPTH] = s->pos[2],
                         [IR_PITCH] = s->pitch * DEG,
                         [IR_ROLL] = s->roll * DEG,
                         [IR_HEADING] = heading,
                         [IR_SPEED] = s->speed,
                         [IR_PATH_ANGLE] = s->path_angle * DEG,
                         [IR_BALLAST] = s->ballast * 1e6,
                         [IR_SHIFTER] = s->shifter * 1e3,
                         [IR_RUDDER] = s->rudder * DEG,
                         [IR_THRUSTER_RPM] = s->rpm,
                         [IR_BATTERY_VOLTAGE] = s->battery_v,
                         [IR_BATTERY_CURRENT] = s->battery_a,
                         [IR_BATTERY_ENERGY] = s->battery_wh,
                         [IR_LATENCY_P50] = (double)v->lat_p50_ns * 1e-3,
                         [IR_LATENCY_P99] = (double)v->lat_p99_ns * 1e-3,
                         [IR_LATENCY_MAX] = (double)v->lat_max_ns * 1e-3,
                         [IR_OVERRUNS] = (double)v->overruns,
                         [IR_CAN_TX] = (double)v->can_tx,
                         [IR_CAN_RX] = (double)v->can_rx,
                         [IR_CAN_RX_REJECTED] = (double)v->can_rejected,
                         [IR_CAN_TX_ERRORS] = (double)v->can_tx_errors,
                         [IR_ALTITUDE] = s->altitude,
                         [IR_FAULTS_ACTIVE] = (double)v->faults,
                         [IR_CHECKS_FAILED] = v->checks_failed};
  for (int i = 0; i < N_IREGS; i++)
    put_reg(ir, &k_iregs[i], val[i]);
  uint8_t *di = m->map->tab_input_bits;
  int dv[] = {s->leak != 0, s->watchdog != 0, v->check_failed, v->run_active, v->paused};
  _Static_assert(sizeof dv / sizeof dv[0] == N_DISCS, "a value per discrete input");
  for (int i = 0; i < N_DISCS; i++)
    di[k_discs[i].addr] = (uint8_t)dv[i];
  for (int i = 0; i < N_COILS; i++)
    m->map->tab_bits[k_coils[i].addr] = (uint8_t)v->coil[i];
  m->map->tab_bits[k_coils[MBIO_COIL_RUN].addr] = (uint8_t)v->run_active;
}

static int coil_at(int addr) {
  for (int i = 0; i < N_COILS; i++)
    if (k_coils[i].addr == addr) return i;
  return -1;
}
static int hreg_at(int addr) {
  for (int i = 0; i < N_HREGS; i++)
    if (k_hregs[i].addr == addr) return i;
  return -1;
}
static int ireg_covers(int addr) {
  for (int i = 0; i < N_IREGS; i++)
    if (addr >= k_iregs[i].addr && addr < k_iregs[i].addr + words(k_iregs[i].type)) return 1;
  return 0;
}
static int disc_at(int addr) {
  for (int i = 0; i < N_DISCS; i++)
    if (k_discs[i].addr == addr) return i;
  return -1;
}

int bench_mbio_check_request(const uint8_t *q, int len, int hl, bench_mbio_cmd_t *cmds,
                             int *n_cmds) {
  *n_cmds = 0;
  if (len < hl + 1) return -1;
  int fc = q[hl];
  if (fc == 0 || fc >= 0x80) return -1; /* no function code: 0 is none, 0x80.. are exceptions */
  int addr = len >= hl + 3 ? (q[hl + 1] << 8) | q[hl + 2] : -1;
  int count = len >= hl + 5 ? (q[hl + 3] << 8) | q[hl + 4] : -1;
  switch (fc) {
  case MODBUS_FC_READ_COILS:
  case MODBUS_FC_READ_DISCRETE_INPUTS:
  case MODBUS_FC_READ_HOLDING_REGISTERS:
  case MODBUS_FC_READ_INPUT_REGISTERS:
    if (addr < 0 || count < 1) return MODBUS_EXCEPTION_ILLEGAL_DATA_VALUE;
    for (int a = addr; a < addr + count; a++) {
      int ok = fc == MODBUS_FC_READ_COILS               ? coil_at(a) >= 0
               : fc == MODBUS_FC_READ_DISCRETE_INPUTS   ? disc_at(a) >= 0
               : fc == MODBUS_FC_READ_HOLDING_REGISTERS ? hreg_at(a) >= 0
                                                        : ireg_covers(a);
      /* reading across a gap is allowed only inside the table's extent */
      int ext = fc == MODBUS_FC_READ_COILS               ? extent_bits(k_coils, N_COILS)
                : fc == MODBUS_FC_READ_DISCRETE_INPUTS   ? extent_bits(k_discs, N_DISCS)
                : fc == MODBUS_FC_READ_HOLDING_REGISTERS ? extent_regs(k_hregs, N_HREGS)
                                                         : extent_regs(k_iregs, N_IREGS);
      if (a >= ext || (!ok && count == 1)) return MODBUS_EXCEPTION_ILLEGAL_DATA_ADDRESS;
    }
    return 0;
  case MODBUS_FC_WRITE_SINGLE_COIL: {
    if (count < 0) return MODBUS_EXCEPTION_ILLEGAL_DATA_VALUE; /* no value in the frame */
    int c = coil_at(addr);
    if (c < 0 || c == MBIO_COIL_RUN) return MODBUS_EXCEPTION_ILLEGAL_DATA_ADDRESS;
    if (count != 0xFF00 && count != 0x0000) return MODBUS_EXCEPTION_ILLEGAL_DATA_VALUE;
    cmds[(*n_cmds)++] = (bench_mbio_cmd_t){0, c, count == 0xFF00, (uint16_t)(count == 0xFF00)};
    return 0;
  }
  case MODBUS_FC_WRITE_MULTIPLE_COILS: {
    if (len < hl + 6 || count < 1 || count > 64) return MODBUS_EXCEPTION_ILLEGAL_DATA_VALUE;
    int nbytes = q[hl + 5];
    if (nbytes != (count + 7) / 8 || len < hl + 6 + nbytes)
      return MODBUS_EXCEPTION_ILLEGAL_DATA_VALUE;
    for (int k = 0; k < count; k++) {
      int c = coil_at(addr + k);
      if (c < 0 || c == MBIO_COIL_RUN) return MODBUS_EXCEPTION_ILLEGAL_DATA_ADDRESS;
      int bit = (q[hl + 6 + k / 8] >> (k % 8)) & 1;
      cmds[(*n_cmds)++] = (bench_mbio_cmd_t){0, c, bit, (uint16_t)bit};
    }
    return 0;
  }
  case MODBUS_FC_WRITE_SINGLE_REGISTER:
  case MODBUS_FC_WRITE_MULTIPLE_REGISTERS: {
    int n = fc == MODBUS_FC_WRITE_SINGLE_REGISTER ? 1 : count;
    const uint8_t *data = fc == MODBUS_FC_WRITE_SINGLE_REGISTER ? q + hl + 3 : q + hl + 6;
    if (fc == MODBUS_FC_WRITE_SINGLE_REGISTER && len < hl + 5)
      return MODBUS_EXCEPTION_ILLEGAL_DATA_VALUE; /* no value in the frame */
    if (fc == MODBUS_FC_WRITE_MULTIPLE_REGISTERS &&
        (len < hl + 6 || n < 1 || n > 16 || q[hl + 5] != 2 * n || len < hl + 6 + 2 * n))
      return MODBUS_EXCEPTION_ILLEGAL_DATA_VALUE;
    for (int k = 0; k < n; k++) {
      int h = hreg_at(addr + k);
      if (h < 0) return MODBUS_EXCEPTION_ILLEGAL_DATA_ADDRESS;
      uint16_t raw = (uint16_t)((data[2 * k] << 8) | data[2 * k + 1]);
      double v = get_reg(&k_hregs[h], raw);
      if (!(v >= k_hregs[h].lo - 1e-9 && v <= k_hregs[h].hi + 1e-9))
        return MODBUS_EXCEPTION_ILLEGAL_DATA_VALUE;
      cmds[(*n_cmds)++] = (bench_mbio_cmd_t){1, h, v, raw};
    }
    return 0;
  }
  default:
    return MODBUS_EXCEPTION_ILLEGAL_FUNCTION;
  }
}

/* Serves one request (both transports): counts it, checks it against the
 * map, queues its writes and answers (unless `answer` is 0: an RTU
 * broadcast).  Returns -1 when the answer could not be sent, else 0. */
static int serve_request(struct mbio *m, modbus_t *ctx, const uint8_t *q, int len, int hl,
                         int answer) {
  bench_mbio_cmd_t cmds[64];
  int n = 0;
  int ex = bench_mbio_check_request(q, len, hl, cmds, &n);
  pthread_mutex_lock(&m->mx);
  m->st.requests++;
  if (ex > 0) {
    if (ex == MODBUS_EXCEPTION_ILLEGAL_FUNCTION)
      m->st.ex_function++;
    else if (ex == MODBUS_EXCEPTION_ILLEGAL_DATA_ADDRESS)
      m->st.ex_address++;
    else
      m->st.ex_value++;
    pthread_mutex_unlock(&m->mx);
    if (answer && modbus_reply_exception(ctx, q, (unsigned)ex) < 0) return -1;
    return 0;
  }
  if (ex < 0) {
    m->st.malformed++;
    pthread_mutex_unlock(&m->mx);
    return 0;
  }
  refresh(m);
  /* writes: queued to the loop; the map shows them at once */
  for (int k = 0; k < n; k++) {
    if (bench_ring_push(m->cmds, &cmds[k]) != 0) continue;
    m->st.writes++;
    if (cmds[k].is_hreg)
      m->view.hreg[cmds[k].index] = cmds[k].value;
    else
      m->view.coil[cmds[k].index] = (int)cmds[k].value;
  }
  /* (libmodbus sends nothing for an RTU broadcast) */
  int r = modbus_reply(ctx, q, len, m->map);
  if (r >= 0 && answer) m->st.replies++;
  pthread_mutex_unlock(&m->mx);
  return r < 0 && answer ? -1 : 0;
}

/* ---- TCP ---------------------------------------------------------------------
 * One thread serves every client with poll(): no thread (and no stack,
 * which mlockall would pin) per client.  Frames are delimited by the MBAP
 * header's length field (Modbus messaging on TCP/IP implementation guide
 * 1.0b, 3.1.3), not by the function code. */
int bench_mbio_tcp_frame(const uint8_t *b, int n, int *frame_len) {
  *frame_len = 0;
  if (n < MBAP_LEN) return 0;
  int proto = b[2] << 8 | b[3], len = b[4] << 8 | b[5];
  if (len < 2 || len > 254) return MBIO_FRAME_BAD_LENGTH; /* unit id + a PDU of 1..253 bytes */
  if (n < 6 + len) return 0;
  *frame_len = 6 + len;
  if (proto != 0) return MBIO_FRAME_BAD_PROTOCOL;
  const uint8_t *pdu = b + MBAP_LEN;
  int pl = len - 1, fc = pdu[0];
  if (fc == 0 || fc >= 0x80)
    return MBIO_FRAME_BAD_PDU; /* 0 is no function; 0x80.. are exceptions */
  if (fc >= MODBUS_FC_READ_COILS && fc <= MODBUS_FC_WRITE_SINGLE_REGISTER && pl != 5)
    return MBIO_FRAME_BAD_PDU;
  if ((fc == MODBUS_FC_WRITE_MULTIPLE_COILS || fc == MODBUS_FC_WRITE_MULTIPLE_REGISTERS) &&
      (pl < 6 || pl != 6 + pdu[5]))
    return MBIO_FRAME_BAD_PDU;
  return *frame_len;
}

static uint64_t now_ns(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (uint64_t)ts.tv_sec * 1000000000u + (uint64_t)ts.tv_nsec;
}

static void count(struct mbio *m, uint64_t *counter) {
  pthread_mutex_lock(&m->mx);
  (*counter)++;
  pthread_mutex_unlock(&m->mx);
}

static void drop_client(struct client *c) {
  close(c->fd);
  c->fd = -1;
  c->n = 0;
}

/* The frames in c's buffer: served, or dropped and counted.  Returns -1
 * when the client is to be dropped (its framing is lost, or it does not
 * take its answers). */
static int client_frames(struct mbio *m, struct client *c, uint64_t now) {
  int off = 0, rc = 0;
  while (rc == 0) {
    int flen, k = bench_mbio_tcp_frame(c->buf + off, c->n - off, &flen);
    if (k == 0) break;
    if (k == MBIO_FRAME_BAD_LENGTH) {
      count(m, &m->st.malformed);
      rc = -1;
      break;
    }
    c->served = 1;
    c->last_ns = now;
    if (k < 0)
      count(m, &m->st.malformed);
    else {
      modbus_set_socket(m->tcp_ctx, c->fd);
      if (serve_request(m, m->tcp_ctx, c->buf + off, flen, MBAP_LEN, 1) != 0) rc = -1;
    }
    off += flen;
  }
  memmove(c->buf, c->buf + off, (size_t)(c->n - off));
  c->n -= off;
  return rc;
}

/* Reads what c has sent and serves its whole frames.  Returns -1 when the
 * client is gone or to be dropped. */
static int client_read(struct mbio *m, struct client *c, uint64_t now) {
  for (int round = 0; round < 16; round++) { /* a fair share, then the others */
    ssize_t r = recv(c->fd, c->buf + c->n, sizeof c->buf - (size_t)c->n, MSG_DONTWAIT);
    if (r < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR)) return 0;
    if (r <= 0) {
      if (c->n > 0) count(m, &m->st.malformed); /* a frame cut short by the close */
      return -1;
    }
    c->n += (int)r;
    if (client_frames(m, c, now) != 0) return -1;
  }
  return 0;
}

/* A slot for a new client when all are taken: the client that has been
 * quiet longest, first among those that never sent a whole frame (bare
 * connections), so that a storm of connections displaces its own before an
 * operator's. */
static int displace(struct mbio *m) {
  int best = -1;
  for (int i = 0; i < m->max_clients; i++) {
    const struct client *c = &m->clients[i];
    if (c->fd < 0) return i;
    if (best < 0 || c->served < m->clients[best].served ||
        (c->served == m->clients[best].served && c->last_ns < m->clients[best].last_ns))
      best = i;
  }
  drop_client(&m->clients[best]);
  count(m, &m->st.displaced);
  return best;
}

static void tcp_accept(struct mbio *m, uint64_t now) {
  for (int k = 0; k < 64; k++) { /* at most a backlog's worth per pass */
    int fd = accept4(m->listen_fd, NULL, NULL, SOCK_NONBLOCK | SOCK_CLOEXEC);
    if (fd < 0) {
      if (errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR && errno != ECONNABORTED)
        count(m, &m->st.clients_refused); /* out of descriptors: the connection is refused */
      return;
    }
    struct client *c = &m->clients[displace(m)];
    c->fd = fd;
    c->n = 0;
    c->served = 0;
    c->last_ns = now;
    count(m, &m->st.clients);
  }
}

static void *tcp_main(void *arg) {
  struct mbio *m = arg;
  struct pollfd p[MAX_CLIENTS + 1];
  int who[MAX_CLIENTS + 1];
  while (!atomic_load(&m->stop)) {
    int np = 0;
    p[np++] = (struct pollfd){.fd = m->listen_fd, .events = POLLIN};
    for (int i = 0; i < m->max_clients; i++)
      if (m->clients[i].fd >= 0) {
        who[np] = i;
        p[np++] = (struct pollfd){.fd = m->clients[i].fd, .events = POLLIN};
      }
    int k = poll(p, (nfds_t)np, 100); /* 100 ms: to look at `stop` and the idle clients */
    uint64_t now = now_ns();
    if (k < 0 && errno != EINTR) break;
    for (int j = 1; k > 0 && j < np; j++) {
      struct client *c = &m->clients[who[j]];
      if (p[j].revents && client_read(m, c, now) != 0) drop_client(c);
    }
    for (int i = 0; m->idle_ns && i < m->max_clients; i++) {
      struct client *c = &m->clients[i];
      if (c->fd >= 0 && now - c->last_ns > m->idle_ns) {
        drop_client(c);
        count(m, &m->st.timeouts);
      }
    }
    if (k > 0 && p[0].revents & POLLIN) tcp_accept(m, now);
  }
  for (int i = 0; i < m->max_clients; i++)
    if (m->clients[i].fd >= 0) drop_client(&m->clients[i]);
  return NULL;
}

/* ---- RTU ---------------------------------------------------------------------
 * Frames are delimited by the line's silence (Modbus over serial line 1.02,
 * 2.5.1.1: 3.5 character times), at least 5 ms here (pseudo-terminals and
 * USB adapters deliver in bursts).  The thread frames requests itself, as
 * hugpsu does, not with modbus_receive(): libmodbus 3.1.6 takes the frame
 * after a request for another slave to be that slave's answer and drops it,
 * which would lose our next request when that slave does not exist. */
static uint16_t rtu_crc(const uint8_t *p, size_t n) {
  uint16_t crc = 0xFFFF;
  for (size_t i = 0; i < n; i++) {
    crc ^= p[i];
    for (int b = 0; b < 8; b++)
      crc = (uint16_t)((crc >> 1) ^ ((crc & 1u) ? 0xA001u : 0u));
  }
  return crc;
}

int bench_mbio_rtu_request_length(const uint8_t *q, int len) {
  if (len < 2) return 0;
  int fc = q[1];
  if (fc >= MODBUS_FC_READ_COILS && fc <= MODBUS_FC_WRITE_SINGLE_REGISTER) return 8;
  if (fc == MODBUS_FC_WRITE_MULTIPLE_COILS || fc == MODBUS_FC_WRITE_MULTIPLE_REGISTERS)
    return len >= 7 ? 9 + q[6] : 9;
  return 0;
}

/* One frame into q: its length, 0 when `stop` was set or the frame was too
 * long (noise), -1 when the device failed. */
static int rtu_frame(struct mbio *m, uint8_t *q, int max) {
  int n = 0, overflow = 0;
  while (!atomic_load(&m->stop)) {
    struct pollfd p = {.fd = m->rtu_fd, .events = POLLIN};
    int k = poll(&p, 1, n > 0 ? m->rtu_silence_ms : 200);
    if (k < 0 && errno == EINTR) continue;
    if (k < 0) return -1;
    if (k == 0) {
      if (n > 0) return overflow ? 0 : n; /* the silence that ends a frame */
      continue;
    }
    uint8_t buf[256];
    ssize_t r = read(m->rtu_fd, buf, sizeof buf);
    if (r <= 0) { /* nobody on the other side (a pty): do not spin */
      if (r < 0 && errno != EAGAIN && errno != EINTR && errno != EIO) return -1;
      poll(NULL, 0, 50);
      continue;
    }
    if (n + r > max) {
      overflow = 1;
      n = 0;
    }
    memcpy(q + n, buf, (size_t)r);
    n += (int)r;
  }
  return 0;
}

static void *rtu_main(void *arg) {
  struct mbio *m = arg;
  uint8_t q[MODBUS_RTU_MAX_ADU_LENGTH + 256];
  int hl = modbus_get_header_length(m->rtu);
  int len;
  while ((len = rtu_frame(m, q, MODBUS_RTU_MAX_ADU_LENGTH)) >= 0 && !atomic_load(&m->stop)) {
    /* noise, a bad CRC, or a request for another slave: ignored, as on a
     * multi-drop line */
    if (len < 4 || rtu_crc(q, (size_t)len - 2) != (q[len - 2] | q[len - 1] << 8)) {
      if (len > 0) {
        pthread_mutex_lock(&m->mx);
        m->st.malformed++;
        pthread_mutex_unlock(&m->mx);
      }
      continue;
    }
    if (q[0] != m->rtu_slave && q[0] != 0) continue;
    int want = bench_mbio_rtu_request_length(q, len);
    if (want != 0 && want != len) {
      pthread_mutex_lock(&m->mx);
      m->st.malformed++;
      pthread_mutex_unlock(&m->mx);
      continue;
    }
    /* a broadcast: writes only, never answered */
    int write = q[1] == MODBUS_FC_WRITE_SINGLE_COIL || q[1] == MODBUS_FC_WRITE_SINGLE_REGISTER ||
                q[1] == MODBUS_FC_WRITE_MULTIPLE_COILS ||
                q[1] == MODBUS_FC_WRITE_MULTIPLE_REGISTERS;
    if (q[0] == 0 && !write) continue;
    serve_request(m, m->rtu, q, len, hl, q[0] != 0);
  }
  return NULL;
}

int bench_mbio_start_rtu(bench_mbio_t *m, const char *device, int baud, char parity, int slave,
                         char *err, size_t errlen) {
  if (m->rtu) {
    snprintf(err, errlen, "Modbus RTU: already serving");
    return -1;
  }
  modbus_t *ctx = modbus_new_rtu(device, baud, parity, 8, 1);
  if (!ctx || modbus_set_slave(ctx, slave) < 0 || modbus_connect(ctx) < 0) {
    snprintf(err, errlen, "Modbus RTU: cannot open %s: %s", device, modbus_strerror(errno));
    if (ctx) modbus_free(ctx);
    return -1;
  }
  double chars = (1.0 + 8 + (parity != 'N') + 1) / baud;
  int ms = (int)ceil(3.5 * chars * 1e3);
  m->rtu_silence_ms = ms > 5 ? ms : 5;
  m->rtu_slave = slave;
  m->rtu_fd = modbus_get_socket(ctx);
  m->rtu = ctx;
  if (pthread_create(&m->rtu_thread, NULL, rtu_main, m) != 0) {
    snprintf(err, errlen, "Modbus RTU: cannot start the server thread");
    m->rtu = NULL;
    modbus_close(ctx);
    modbus_free(ctx);
    return -1;
  }
  return 0;
}

int bench_mbio_start(bench_mbio_t **out, const char *host, int port, int max_clients, double idle_s,
                     bench_ring_t *cmds, const bench_mbio_view_t *initial, char *err,
                     size_t errlen) {
  struct mbio *m = calloc(1, sizeof *m);
  if (!m) {
    snprintf(err, errlen, "Modbus: out of memory");
    return -1;
  }
  m->cmds = cmds;
  m->max_clients = max_clients > 0 && max_clients <= MAX_CLIENTS ? max_clients : MAX_CLIENTS;
  m->idle_ns = idle_s > 0 ? (uint64_t)llround(idle_s * 1e9) : 0;
  for (int i = 0; i < MAX_CLIENTS; i++)
    m->clients[i].fd = -1;
  m->view = *initial;
  m->map = modbus_mapping_new(extent_bits(k_coils, N_COILS), extent_bits(k_discs, N_DISCS),
                              extent_regs(k_hregs, N_HREGS), extent_regs(k_iregs, N_IREGS));
  if (!m->map) {
    snprintf(err, errlen, "Modbus: out of memory");
    free(m);
    return -1;
  }
  for (int i = 0; i < N_HREGS; i++)
    put_reg(m->map->tab_registers, &k_hregs[i], m->view.hreg[i]);
  m->listen_fd = -1;
  pthread_mutex_init(&m->mx, NULL);
  atomic_init(&m->stop, 0);
  if (!host) { /* RTU only (bench_mbio_start_rtu) */
    *out = m;
    return 0;
  }
  m->tcp_ctx = modbus_new_tcp(host, port);
  if (m->tcp_ctx) m->listen_fd = modbus_tcp_listen(m->tcp_ctx, 128);
  if (m->listen_fd >= 0) fcntl(m->listen_fd, F_SETFL, fcntl(m->listen_fd, F_GETFL) | O_NONBLOCK);
  if (m->listen_fd < 0) {
    snprintf(err, errlen, "Modbus: cannot listen on %s:%d: %s", host, port, strerror(errno));
    goto fail;
  }
  struct sockaddr_storage sa;
  socklen_t sl = sizeof sa;
  m->port = port;
  if (getsockname(m->listen_fd, (struct sockaddr *)&sa, &sl) == 0 && sa.ss_family == AF_INET)
    m->port = ntohs(((struct sockaddr_in *)&sa)->sin_port);
  if (pthread_create(&m->tcp_thread, NULL, tcp_main, m) != 0) {
    snprintf(err, errlen, "Modbus: cannot start the server thread");
    close(m->listen_fd);
    goto fail;
  }
  m->tcp = 1;
  *out = m;
  return 0;
fail:
  if (m->tcp_ctx) modbus_free(m->tcp_ctx);
  modbus_mapping_free(m->map);
  pthread_mutex_destroy(&m->mx);
  free(m);
  return -1;
}

int bench_mbio_address(int is_hreg, int index) {
  if (index < 0 || index >= (is_hreg ? N_HREGS : N_COILS)) return -1;
  return is_hreg ? k_hregs[index].addr : k_coils[index].addr;
}

void bench_mbio_update(bench_mbio_t *m, const bench_mbio_view_t *v) {
  pthread_mutex_lock(&m->mx);
  /* the switches and holding values are the server's own (writes) */
  int coil[MBIO_N_COILS];
  double hreg[MBIO_N_HREGS];
  memcpy(coil, m->view.coil, sizeof coil);
  memcpy(hreg, m->view.hreg, sizeof hreg);
  m->view = *v;
  memcpy(m->view.coil, coil, sizeof coil);
  memcpy(m->view.hreg, hreg, sizeof hreg);
  pthread_mutex_unlock(&m->mx);
}

void bench_mbio_stats(bench_mbio_t *m, bench_mbio_stats_t *out) {
  pthread_mutex_lock(&m->mx);
  *out = m->st;
  pthread_mutex_unlock(&m->mx);
}

int bench_mbio_port(const bench_mbio_t *m) {
  return m->port;
}

void bench_mbio_stop(bench_mbio_t *m) {
  if (!m) return;
  atomic_store(&m->stop, 1);
  if (m->tcp) {
    pthread_join(m->tcp_thread, NULL);
    close(m->listen_fd);
  }
  if (m->rtu) {
    pthread_join(m->rtu_thread, NULL);
    modbus_close(m->rtu);
    modbus_free(m->rtu);
  }
  if (m->tcp_ctx) modbus_free(m->tcp_ctx); /* (its socket is a client's, closed already) */
  modbus_mapping_free(m->map);
  pthread_mutex_destroy(&m->mx);
  free(m);
}
