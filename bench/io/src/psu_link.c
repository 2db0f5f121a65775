/* The bench power supply in a run (psu_link.h). */
#include "hug/bench_psu_link.h"

#include <stdio.h>
#include <string.h>
#include <time.h>

static void exec_one(bench_psu_link_t *l, const psu_req_t *q, psu_res_t *r) {
  memset(r, 0, sizeof *r);
  r->op = q->op;
  r->value = q->value;
  switch (q->op) {
  case PSU_OP_OUTPUT:
    r->rc = bench_psu_set_output(&l->psu, q->value > 0.5);
    break;
  case PSU_OP_VOLTAGE:
    r->rc = bench_psu_set_voltage(&l->psu, q->value);
    break;
  case PSU_OP_CURRENT_LIMIT:
    r->rc = bench_psu_set_current_limit(&l->psu, q->value);
    break;
  case PSU_OP_READ: {
    int on = 0;
    r->rc = bench_psu_read(&l->psu, &r->v, &r->a);
    if (r->rc == MBIO_PSU_OK) r->rc = bench_psu_get_output(&l->psu, &on);
    r->out = on;
    break;
  }
  default:
    r->rc = MBIO_PSU_EINVAL;
    break;
  }
}

int bench_psu_link_service(bench_psu_link_t *l) {
  psu_req_t q;
  int n = 0;
  while (bench_ring_pop(&l->req, &q)) {
    psu_res_t r;
    exec_one(l, &q, &r);
    l->served++;
    if (bench_ring_push(&l->res, &r) != 0) l->lost_results++;
    n++;
  }
  return n;
}

static void *serve(void *arg) {
  bench_psu_link_t *l = arg;
  while (!atomic_load(&l->stop)) {
    if (bench_psu_link_service(l) == 0) {
      struct timespec ts = {0, 1000000};
      nanosleep(&ts, NULL);
    }
  }
  bench_psu_link_service(l);
  return NULL;
}

int bench_psu_link_open(bench_psu_link_t *l, const char *desc_path, const scn_psu_t *cfg,
                        psu_res_t *first, char *err, size_t errlen) {
  bench_psu_desc_t d;
  char why[MBIO_PSU_ERROR_MAX + 64];
  memset(l, 0, sizeof *l);
  bench_ring_init(&l->req, l->req_buf, PSU_LINK_RING, sizeof(psu_req_t));
  bench_ring_init(&l->res, l->res_buf, PSU_LINK_RING, sizeof(psu_res_t));
  atomic_init(&l->stop, 0);
  if (bench_psu_desc_load(desc_path, &d, why, sizeof why) != MBIO_PSU_OK) {
    snprintf(err, errlen, "power supply: %s", why);
    return -1;
  }
  if (bench_psu_desc_open(&l->psu, &d, why, sizeof why) != MBIO_PSU_OK) {
    snprintf(err, errlen, "power supply: %s", why);
    return -1;
  }
  const char *step = "current limit";
  int rc = bench_psu_set_current_limit(&l->psu, cfg->current_limit);
  if (rc == MBIO_PSU_OK) {
    step = "voltage";
    rc = bench_psu_set_voltage(&l->psu, cfg->voltage);
  }
  if (rc == MBIO_PSU_OK) {
    step = "output on";
    rc = bench_psu_set_output(&l->psu, 1);
  }
  if (rc == MBIO_PSU_OK) {
    step = "first reading";
    psu_req_t q = {PSU_OP_READ, 0.0};
    exec_one(l, &q, first);
    rc = first->rc;
  }
  if (rc != MBIO_PSU_OK) {
    snprintf(err, errlen, "power supply %s: %s at the start: %s (%s)", d.name, step,
             bench_psu_desc_strerror(rc), bench_psu_last_error(&l->psu));
    bench_psu_close(&l->psu);
    return -1;
  }
  return 0;
}

int bench_psu_link_start(bench_psu_link_t *l) {
  if (pthread_create(&l->thread, NULL, serve, l) != 0) return -1;
  l->threaded = 1;
  return 0;
}

int bench_psu_link_close(bench_psu_link_t *l) {
  if (l->threaded) {
    atomic_store(&l->stop, 1);
    pthread_join(l->thread, NULL);
    l->threaded = 0;
  } else {
    bench_psu_link_service(l);
  }
  int rc = l->psu.ctx ? bench_psu_set_output(&l->psu, 0) : MBIO_PSU_EINVAL;
  bench_psu_close(&l->psu);
  return rc;
}
