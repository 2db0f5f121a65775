/* dds_bench: the publish-to-receive latency of the bench's state topic on
 * loopback, next to Cyclone DDS's own ddsperf measured in the same run.
 *
 *   dds_bench [SECONDS]
 *
 * Both are ping-pong between two processes at 1 kHz, best-effort, on the
 * configuration of CYCLONEDDS_URI (the tests' loopback one, say):
 *   - ours: a hugbench VehicleState (the type of hugbench/state) written on
 *     a ping topic, echoed by a second process on a pong topic, through the
 *     same generated type and QoS as the state topic (waitset readers);
 *   - ddsperf: `ddsperf -u pong waitset` and `ddsperf -u ping 1kHz size N waitset`
 *     with N the serialized size of a VehicleState.
 * It prints the round-trip medians and 99th percentiles and their ratio. */
#include <dds/dds.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "hugbench.h"

#define DOMAIN 97

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

static dds_qos_t *stream_qos(void) {
  dds_qos_t *q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_BEST_EFFORT, 0);
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 1);
  return q;
}

/* One side: reads `in`, and (echo) writes each sample back on `out`. */
typedef struct {
  dds_entity_t pp, rd, wr, ws;
} side_t;

static int side_open(side_t *s, const char *in, const char *out) {
  s->pp = dds_create_participant(DOMAIN, NULL, NULL);
  if (s->pp < 0) return -1;
  dds_qos_t *q = stream_qos();
  dds_entity_t ti = dds_create_topic(s->pp, &hugbench_VehicleState_desc, in, NULL, NULL);
  dds_entity_t to = dds_create_topic(s->pp, &hugbench_VehicleState_desc, out, NULL, NULL);
  s->rd = dds_create_reader(s->pp, ti, q, NULL);
  s->wr = dds_create_writer(s->pp, to, q, NULL);
  dds_delete_qos(q);
  s->ws = dds_create_waitset(s->pp);
  dds_set_status_mask(s->rd, DDS_DATA_AVAILABLE_STATUS);
  dds_waitset_attach(s->ws, s->rd, 0);
  return s->rd > 0 && s->wr > 0 && s->ws > 0 ? 0 : -1;
}

static void echo(void) {
  side_t s;
  if (side_open(&s, "bench/ping", "bench/pong") != 0) _exit(1);
  for (;;) {
    dds_waitset_wait(s.ws, NULL, 0, DDS_SECS(1));
    void *buf[1] = {NULL};
    dds_sample_info_t info;
    while (dds_take(s.rd, buf, &info, 1, 1) > 0) {
      if (info.valid_data) dds_write(s.wr, buf[0]);
      dds_return_loan(s.rd, buf, 1);
      buf[0] = NULL;
    }
  }
}

static int cmp(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return x < y ? -1 : x > y;
}

/* ddsperf's last summary line: "... 50% Xus 90% Yus 99% Zus ..." */
static int ddsperf(double secs, int size, double *p50, double *p99) {
  char cmd[512];
  snprintf(cmd, sizeof cmd,
           "ddsperf -i %d -D %.0f -u pong waitset >/dev/null 2>&1 & pp=$!; sleep 0.5; "
           "ddsperf -i %d -D %.0f -u ping 1kHz size %d waitset 2>&1; kill $pp 2>/dev/null; wait",
           DOMAIN + 1, secs + 2, DOMAIN + 1, secs, size);
  FILE *f = popen(cmd, "r");
  if (!f) return -1;
  char line[512];
  int got = 0;
  while (fgets(line, sizeof line, f)) {
    const char *a = strstr(line, " 50% "), *b = strstr(line, " 99% ");
    if (a && b && strstr(line, "size ")) {
      *p50 = strtod(a + 5, NULL);
      *p99 = strtod(b + 5, NULL);
      got = 1;
    }
  }
  pclose(f);
  return got ? 0 : -1;
}

int main(int argc, char **argv) {
  double secs = argc > 1 ? atof(argv[1]) : 5.0;
  if (!(secs >= 1 && secs <= 600)) {
    fprintf(stderr, "usage: dds_bench [SECONDS 1..600]\n");
    return 2;
  }
  if (!getenv("CYCLONEDDS_URI"))
    fprintf(stderr, "dds_bench: note: CYCLONEDDS_URI not set: Cyclone's defaults (multicast on the "
                    "default interface)\n");
  pid_t child = fork();
  if (child == 0) echo();
  side_t s;
  if (side_open(&s, "bench/pong", "bench/ping") != 0) {
    fprintf(stderr, "dds_bench: DDS cannot start\n");
    kill(child, SIGKILL);
    return 1;
  }
  /* the serialized size of a state sample, for ddsperf's payload */
  char id[] = "dds-bench-0000000000-run";
  hugbench_VehicleState v = {.run_id = id};
  int size = 4 /* encapsulation */ + 4 + (int)sizeof id + 21 * 8;
  int n = (int)(secs * 1000.0), got = 0, lost = 0;
  double *rtt = calloc((size_t)n, sizeof *rtt);
  /* wait for the echo to match */
  for (int i = 0; i < 500; i++) {
    dds_publication_matched_status_t st;
    dds_get_publication_matched_status(s.wr, &st);
    if (st.current_count > 0) break;
    usleep(10000);
  }
  usleep(200000);
  double next = now_s();
  for (int i = 0; i < n; i++) {
    next += 1e-3;
    double t0 = now_s();
    v.t = t0;
    v.north = i;
    dds_write(s.wr, &v);
    int back = 0;
    while (!back && now_s() < t0 + 0.05) {
      dds_waitset_wait(s.ws, NULL, 0, DDS_MSECS(50));
      void *buf[1] = {NULL};
      dds_sample_info_t info;
      while (dds_take(s.rd, buf, &info, 1, 1) > 0) {
        const hugbench_VehicleState *r = buf[0];
        if (info.valid_data && r->north == i) {
          rtt[got++] = (now_s() - t0) * 1e6;
          back = 1;
        }
        dds_return_loan(s.rd, buf, 1);
        buf[0] = NULL;
      }
    }
    lost += !back;
    double w = next - now_s();
    if (w > 0) usleep((useconds_t)(w * 1e6));
  }
  kill(child, SIGKILL);
  waitpid(child, NULL, 0);
  dds_delete(s.pp);
  if (got == 0) {
    fprintf(stderr, "dds_bench: no round trip\n");
    return 1;
  }
  qsort(rtt, (size_t)got, sizeof *rtt, cmp);
  double m50 = rtt[got / 2], m99 = rtt[(int)(0.99 * (got - 1))];
  printf("hugbench/state type, ping-pong at 1 kHz, best-effort, %d round trips (%d lost): "
         "RTT median %.1f us, p99 %.1f us\n",
         got, lost, m50, m99);
  double d50, d99;
  if (ddsperf(secs, size, &d50, &d99) != 0) {
    fprintf(stderr, "dds_bench: ddsperf gave no figures (is cyclonedds-tools installed?)\n");
    return 1;
  }
  printf("ddsperf ping/pong, %d-byte payload, same rate and QoS:            RTT median %.1f us, "
         "p99 %.1f us\n",
         size, d50, d99);
  printf("ratio ours / ddsperf: median %.2f, p99 %.2f (one way: about half the RTT)\n", m50 / d50,
         m99 / d99);
  free(rtt);
  return 0;
}
