/* modbus_bench: Modbus request round trips on loopback.
 *
 *   modbus_bench [PORT [SECONDS]]
 *
 * With a PORT (a bench serving `--modbus-listen 127.0.0.1:PORT`): polls every
 * table of the bench's map (coils, discrete inputs, input and holding
 * registers) as fast as it can for SECONDS (default 10) and prints the
 * request rate and the round trip (median, p99).  Without a PORT, or after
 * that: the same polling against a bare libmodbus server in this process
 * (modbus_reply on a mapping of the same size, no bench behind it), as the
 * baseline, and the ratio.
 *
 *   modbus_bench --storm PORT SECONDS [CONNECTIONS]
 *
 * A connection storm against the bench on PORT for SECONDS: opens
 * CONNECTIONS (default 1000) connections that send nothing, closes them,
 * and again, until the time is up; prints how many it opened. */
#include <arpa/inet.h>
#include <errno.h>
#include <modbus/modbus.h>
#include <netinet/in.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

static int cmp(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return x < y ? -1 : x > y;
}

/* Polls port for secs; returns the number of requests, fills median and p99 (us). */
static long poll_all(int port, double secs, double *med, double *p99, long *errors) {
  modbus_t *c = modbus_new_tcp("127.0.0.1", port);
  if (!c || modbus_connect(c) != 0) {
    fprintf(stderr, "modbus_bench: cannot connect to 127.0.0.1:%d: %s\n", port,
            modbus_strerror(errno));
    if (c) modbus_free(c);
    return -1;
  }
  modbus_set_response_timeout(c, 1, 0);
  size_t cap = 1u << 20;
  double *rt = malloc(cap * sizeof *rt);
  long n = 0;
  *errors = 0;
  uint16_t r[64];
  uint8_t b[64];
  double end = now_s() + secs;
  while (now_s() < end && (size_t)n + 4 < cap) {
    for (int k = 0; k < 4; k++) {
      double t0 = now_s();
      int rc = k == 0   ? modbus_read_input_registers(c, 0, 36, r)
               : k == 1 ? modbus_read_registers(c, 0, 6, r)
               : k == 2 ? modbus_read_bits(c, 0, 17, b)
                        : modbus_read_input_bits(c, 0, 4, b);
      if (rc < 0) {
        (*errors)++;
        continue;
      }
      rt[n++] = (now_s() - t0) * 1e6;
    }
  }
  modbus_close(c);
  modbus_free(c);
  if (n == 0) {
    free(rt);
    return 0;
  }
  qsort(rt, (size_t)n, sizeof *rt, cmp);
  *med = rt[n / 2];
  *p99 = rt[(long)(0.99 * (double)(n - 1))];
  free(rt);
  return n;
}

/* The baseline: a bare libmodbus server, one client. */
static int g_base_fd = -1, g_base_port;
static void *base_server(void *arg) {
  (void)arg;
  modbus_t *ctx = modbus_new_tcp("127.0.0.1", 0);
  modbus_mapping_t *map = modbus_mapping_new(17, 4, 6, 36);
  for (;;) {
    int fd = accept(g_base_fd, NULL, NULL);
    if (fd < 0) break;
    modbus_set_socket(ctx, fd);
    uint8_t q[MODBUS_TCP_MAX_ADU_LENGTH];
    int len;
    while ((len = modbus_receive(ctx, q)) >= 0)
      if (len > 0) modbus_reply(ctx, q, len, map);
    close(fd);
  }
  modbus_mapping_free(map);
  modbus_free(ctx);
  return NULL;
}

static int storm(int port, double secs, int conns) {
  struct sockaddr_in a = {.sin_family = AF_INET, .sin_port = htons((uint16_t)port)};
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  int *fd = calloc((size_t)conns, sizeof *fd);
  if (!fd) return 1;
  long opened = 0, failed = 0, rounds = 0;
  double t0 = now_s(), end = t0 + secs;
  while (now_s() < end) {
    int n = 0;
    for (; n < conns && now_s() < end; n++) {
      fd[n] = socket(AF_INET, SOCK_STREAM, 0);
      if (fd[n] < 0 || connect(fd[n], (struct sockaddr *)&a, sizeof a) != 0) {
        if (fd[n] >= 0) close(fd[n]);
        failed++;
        n--;
        if (failed > 100000) break;
        continue;
      }
      opened++;
    }
    for (int k = 0; k < n; k++)
      close(fd[k]);
    rounds++;
  }
  free(fd);
  printf("storm on 127.0.0.1:%d: %ld connections opened (%d at once, %ld rounds) in %.1f s, "
         "%ld failed\n",
         port, opened, conns, rounds, now_s() - t0, failed);
  return 0;
}

int main(int argc, char **argv) {
  if (argc >= 4 && strcmp(argv[1], "--storm") == 0) {
    int sport = atoi(argv[2]), conns = argc > 4 ? atoi(argv[4]) : 1000;
    double ssecs = atof(argv[3]);
    if (sport <= 0 || sport > 65535 || !(ssecs > 0 && ssecs <= 3600) || conns < 1 ||
        conns > 10000) {
      fprintf(stderr, "usage: modbus_bench --storm PORT SECONDS [CONNECTIONS]\n");
      return 2;
    }
    return storm(sport, ssecs, conns);
  }
  int port = argc > 1 ? atoi(argv[1]) : 0;
  double secs = argc > 2 ? atof(argv[2]) : 10.0;
  if (port < 0 || port > 65535 || !(secs > 0 && secs <= 3600)) {
    fprintf(stderr, "usage: modbus_bench [PORT [SECONDS]]\n");
    return 2;
  }
  double bm = 0, b99 = 0, m = 0, m99 = 0;
  long errors = 0, n = 0;
  if (port > 0) {
    n = poll_all(port, secs, &m, &m99, &errors);
    if (n <= 0) return 1;
    printf("bench on 127.0.0.1:%d: %ld requests in %.0f s (%.0f/s), %ld errors; round trip "
           "median %.1f us, p99 %.1f us\n",
           port, n, secs, (double)n / secs, errors, m, m99);
  }
  /* the baseline, in this run */
  modbus_t *l = modbus_new_tcp("127.0.0.1", 0);
  g_base_fd = modbus_tcp_listen(l, 1);
  struct sockaddr_in sa;
  socklen_t sl = sizeof sa;
  getsockname(g_base_fd, (struct sockaddr *)&sa, &sl);
  g_base_port = ntohs(sa.sin_port);
  pthread_t th;
  pthread_create(&th, NULL, base_server, NULL);
  long bn = poll_all(g_base_port, port > 0 ? secs : secs, &bm, &b99, &errors);
  if (bn <= 0) return 1;
  printf("bare libmodbus server (same requests, same run): %ld requests (%.0f/s); round trip "
         "median %.1f us, p99 %.1f us\n",
         bn, (double)bn / secs, bm, b99);
  if (port > 0) printf("ratio bench / bare server: median %.2f, p99 %.2f\n", m / bm, m99 / b99);
  return 0;
}
