/* The bench's live state on DDS (hug/ddspub.h). */
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <dds/dds.h>

#include "hug/ddspub.h"
#include "hugbench_msgs.h"
#include "lopin.h"

/* The two namings share one layout: the same template, field for field. */
_Static_assert(sizeof(hugbench_VehicleState) == sizeof(hugbench_msgs_msg_dds__VehicleState_),
               "layout");
_Static_assert(sizeof(hugbench_Sensors) == sizeof(hugbench_msgs_msg_dds__Sensors_), "layout");
_Static_assert(sizeof(hugbench_Actuators) == sizeof(hugbench_msgs_msg_dds__Actuators_), "layout");
_Static_assert(sizeof(hugbench_BenchStatus) == sizeof(hugbench_msgs_msg_dds__BenchStatus_),
               "layout");
_Static_assert(sizeof(hugbench_Verdict) == sizeof(hugbench_msgs_msg_dds__Verdict_), "layout");

const char *ddspub_strerror(int code) {
  switch (code) {
  case DDSPUB_OK:
    return "ok";
  case DDSPUB_EINVAL:
    return "invalid argument";
  case DDSPUB_EDDS:
    return "DDS error";
  case DDSPUB_ENOMEM:
    return "out of memory";
  default:
    return "unknown error";
  }
}

void ddspub_opts_default(ddspub_opts_t *o) {
  o->domain = -1;
  o->config = NULL;
  o->naming = DDSPUB_NAMES_NATIVE;
}

static const char *const k_topics[2][DDSPUB_N_TOPICS] = {
    {"hugbench/state", "hugbench/sensors", "hugbench/actuators", "hugbench/status",
     "hugbench/verdicts"},
    {"rt/hugbench/state", "rt/hugbench/sensors", "rt/hugbench/actuators", "rt/hugbench/status",
     "rt/hugbench/verdicts"}};

static const dds_topic_descriptor_t *const k_desc[2][DDSPUB_N_TOPICS] = {
    {&hugbench_VehicleState_desc, &hugbench_Sensors_desc, &hugbench_Actuators_desc,
     &hugbench_BenchStatus_desc, &hugbench_Verdict_desc},
    {&hugbench_msgs_msg_dds__VehicleState__desc, &hugbench_msgs_msg_dds__Sensors__desc,
     &hugbench_msgs_msg_dds__Actuators__desc, &hugbench_msgs_msg_dds__BenchStatus__desc,
     &hugbench_msgs_msg_dds__Verdict__desc}};

/* Which namings a naming publishes: bit 0 native, bit 1 ROS 2. */
static unsigned naming_set(ddspub_naming_t n) {
  return n == DDSPUB_NAMES_BOTH ? 3u : n == DDSPUB_NAMES_ROS2 ? 2u : 1u;
}

static const char *const k_ros2_topics[DDSPUB_N_ROS2] = {"rt/hugbench/imu", "rt/hugbench/depth",
                                                         "rt/hugbench/gps", "rt/hugbench/odom"};
static const dds_topic_descriptor_t *const k_ros2_desc[DDSPUB_N_ROS2] = {
    &sensor_msgs_msg_dds__Imu__desc, &sensor_msgs_msg_dds__FluidPressure__desc,
    &sensor_msgs_msg_dds__NavSatFix__desc, &nav_msgs_msg_dds__Odometry__desc};

const char *ddspub_ros2_topic_name(ddspub_ros2_topic_t t) {
  return (unsigned)t < DDSPUB_N_ROS2 ? k_ros2_topics[t] : NULL;
}

const char *ddspub_ros2_type_name(ddspub_ros2_topic_t t) {
  return (unsigned)t < DDSPUB_N_ROS2 ? k_ros2_desc[t]->m_typename : NULL;
}

const char *ddspub_topic_name(ddspub_naming_t naming, ddspub_topic_t t) {
  return (unsigned)naming < 2 && (unsigned)t < DDSPUB_N_TOPICS ? k_topics[naming][t] : NULL;
}

const char *ddspub_type_name(ddspub_naming_t naming, ddspub_topic_t t) {
  return (unsigned)naming < 2 && (unsigned)t < DDSPUB_N_TOPICS ? k_desc[naming][t]->m_typename
                                                               : NULL;
}

/* QoS of a topic (dds/README.md): streams best-effort keep-last 1; status
 * and verdicts reliable, transient-local, so that a late reader gets the
 * latest status and every verdict so far. */
static dds_qos_t *topic_qos(ddspub_topic_t t) {
  dds_qos_t *q = dds_create_qos();
  if (!q) return NULL;
  if (t == DDSPUB_T_STATUS || t == DDSPUB_T_VERDICTS) {
    dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
    dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
    int depth = t == DDSPUB_T_VERDICTS ? DDSPUB_MAX_VERDICTS : 1;
    dds_qset_history(q, DDS_HISTORY_KEEP_LAST, depth);
    /* what a late reader gets: Cyclone keeps durability_service.history of
     * a transient-local writer's samples (default: the last one only) */
    dds_qset_durability_service(q, 0, DDS_HISTORY_KEEP_LAST, depth, DDS_LENGTH_UNLIMITED,
                                DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
  } else {
    dds_qset_reliability(q, DDS_RELIABILITY_BEST_EFFORT, 0);
    dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
    dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 1);
  }
  return q;
}

typedef struct {
  dds_entity_t domain, participant;
  dds_entity_t topic[2][DDSPUB_N_TOPICS]; /* per naming (0: not in use) */
} conn_t;

static int fail(char *err, size_t n, const char *what, dds_return_t rc) {
  if (err && n) snprintf(err, n, "DDS: %s: %s", what, dds_strretcode(rc));
  return DDSPUB_EDDS;
}

/* DDS refused because the built-in configuration's sockets cannot be kept
 * on loopback (the domain, if created, deleted). */
static int lo_fail(conn_t *c, char *err, size_t n, const char *why) {
  if (c->domain > 0) dds_delete(c->domain);
  c->domain = 0;
  if (err && n)
    snprintf(err, n,
             "DDS: cannot keep the loopback configuration's sockets on loopback (%s); "
             "--dds-config or CYCLONEDDS_URI publishes anyway",
             why);
  return DDSPUB_EDDS;
}

/* The files a configuration (--dds-config or CYCLONEDDS_URI) names, as
 * Cyclone would read them: a comma-separated list of paths or file://
 * URIs (text with '<' in it is XML, not checked here).  Each must be a
 * regular file of at most 1 MiB: Cyclone would block for ever on a FIFO
 * and read /dev/zero until memory ran out.  0, or -1 with err set. */
static int config_files_ok(const char *config, const char *what, char *err, size_t n) {
  if (config == NULL || strchr(config, '<') != NULL) return 0;
  for (const char *p = config; *p;) {
    size_t l = strcspn(p, ",");
    char path[4096];
    const char *q = p;
    while (l > 0 && (*q == ' ' || *q == '\t'))
      q++, l--;
    while (l > 0 && (q[l - 1] == ' ' || q[l - 1] == '\t'))
      l--;
    if (l >= 7 && strncmp(q, "file://", 7) == 0) q += 7, l -= 7;
    if (l > 0) {
      struct stat st;
      int fd = -1;
      const char *bad = l >= sizeof path ? "the path is too long" : NULL;
      if (!bad) {
        memcpy(path, q, l);
        path[l] = '\0';
        fd = open(path, O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
        bad = fd < 0                          ? strerror(errno)
              : fstat(fd, &st) != 0           ? strerror(errno)
              : !S_ISREG(st.st_mode)          ? "not a regular file"
              : st.st_size > (off_t)(1 << 20) ? "larger than 1 MiB"
                                              : NULL;
        if (fd >= 0) close(fd);
      }
      if (bad) {
        if (err && n)
          snprintf(err, n, "DDS: %s: %.200s: %s", what, l >= sizeof path ? q : path, bad);
        return -1;
      }
    }
    p += strcspn(p, ",");
    if (*p == ',') p++;
  }
  return 0;
}

/* Participant and topics (the domain created with the configuration when
 * one is given). */
static int conn_open(conn_t *c, const ddspub_opts_t *o, char *err, size_t n) {
  memset(c, 0, sizeof *c);
  if (o->domain < -1 || o->domain > 230 || (unsigned)o->naming > DDSPUB_NAMES_BOTH) {
    if (err && n) snprintf(err, n, "DDS: domain %d (0..230) or naming out of range", o->domain);
    return DDSPUB_EINVAL;
  }
  dds_domainid_t id = o->domain < 0 ? DDS_DOMAIN_DEFAULT : (dds_domainid_t)o->domain;
  const char *uri = getenv("CYCLONEDDS_URI");
  /* the built-in configuration when neither o->config nor CYCLONEDDS_URI
   * names one (Cyclone reads the variable itself) */
  const int pin = !o->config && !(uri && uri[0]);
  if (config_files_ok(o->config, "--dds-config", err, n) != 0 ||
      (!o->config && config_files_ok(uri, "CYCLONEDDS_URI", err, n) != 0))
    return DDSPUB_EINVAL;
  const char *config = o->config ? o->config : pin ? DDSPUB_LOOPBACK_CONFIG : NULL;
  /* The built-in configuration keeps every socket on loopback: Cyclone
   * binds its receive sockets to all addresses, so they are bound to the
   * device lo as soon as they exist, before the participant announces
   * itself (lopin.h); if that is not possible, DDS does not start. */
  ddspub_lo_t before;
  char why[160];
  if (pin && ddspub_lo_mark(&before, why, sizeof why) != 0) return lo_fail(c, err, n, why);
  if (config) {
    if (o->domain < 0) id = 0;
    c->domain = dds_create_domain(id, config);
    if (c->domain < 0) return fail(err, n, "configuration not accepted", c->domain);
  }
  if (pin && ddspub_lo_pin(&before, why, sizeof why) < 0) return lo_fail(c, err, n, why);
  c->participant = dds_create_participant(id, NULL, NULL);
  if (c->participant < 0) {
    dds_return_t rc = c->participant;
    if (c->domain > 0) dds_delete(c->domain);
    return fail(err, n, "cannot create a participant", rc);
  }
  if (pin && ddspub_lo_pin(&before, why, sizeof why) < 0) {
    dds_delete(c->participant);
    return lo_fail(c, err, n, why);
  }
  for (int k = 0; k < 2; k++) {
    if (!(naming_set(o->naming) & 1u << k)) continue;
    for (int t = 0; t < DDSPUB_N_TOPICS; t++) {
      c->topic[k][t] = dds_create_topic(c->participant, k_desc[k][t], k_topics[k][t], NULL, NULL);
      if (c->topic[k][t] < 0) {
        dds_return_t rc = c->topic[k][t];
        dds_delete(c->participant);
        if (c->domain > 0) dds_delete(c->domain);
        return fail(err, n, k_topics[k][t], rc);
      }
    }
  }
  return DDSPUB_OK;
}

static void conn_close(conn_t *c) {
  if (c->participant > 0) dds_delete(c->participant);
  if (c->domain > 0) dds_delete(c->domain);
}

/* ---- publisher ------------------------------------------------------------- */
struct ddspub {
  conn_t c;
  dds_entity_t writer[2][DDSPUB_N_TOPICS]; /* per naming (0: not in use) */
  dds_entity_t ros2_topic[DDSPUB_N_ROS2], ros2_writer[DDSPUB_N_ROS2]; /* 0: not in use */
  uint64_t errors;
};

/* ROS 2's sensor-data QoS (rmw_qos_profile_sensor_data): best-effort,
 * volatile, keep last 5. */
static dds_qos_t *sensor_data_qos(void) {
  dds_qos_t *q = dds_create_qos();
  if (!q) return NULL;
  dds_qset_reliability(q, DDS_RELIABILITY_BEST_EFFORT, 0);
  dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 5);
  return q;
}

static int open_writers(ddspub_t *p, unsigned set, char *err, size_t errlen) {
  for (int k = 0; k < 2; k++) {
    if (!(set & 1u << k)) continue;
    for (int t = 0; t < DDSPUB_N_TOPICS; t++) {
      dds_qos_t *q = topic_qos((ddspub_topic_t)t);
      p->writer[k][t] = dds_create_writer(p->c.participant, p->c.topic[k][t], q, NULL);
      dds_delete_qos(q);
      if (p->writer[k][t] < 0) return fail(err, errlen, "cannot create a writer", p->writer[k][t]);
    }
  }
  if (!(set & 2u)) return DDSPUB_OK;
  for (int t = 0; t < DDSPUB_N_ROS2; t++) {
    p->ros2_topic[t] =
        dds_create_topic(p->c.participant, k_ros2_desc[t], k_ros2_topics[t], NULL, NULL);
    if (p->ros2_topic[t] < 0) return fail(err, errlen, k_ros2_topics[t], p->ros2_topic[t]);
    dds_qos_t *q = sensor_data_qos();
    p->ros2_writer[t] = dds_create_writer(p->c.participant, p->ros2_topic[t], q, NULL);
    dds_delete_qos(q);
    if (p->ros2_writer[t] < 0)
      return fail(err, errlen, "cannot create a writer", p->ros2_writer[t]);
  }
  return DDSPUB_OK;
}

int ddspub_open(ddspub_t **out, const ddspub_opts_t *o, char *err, size_t errlen) {
  if (!out || !o) return DDSPUB_EINVAL;
  ddspub_t *p = calloc(1, sizeof *p);
  if (!p) return DDSPUB_ENOMEM;
  int rc = conn_open(&p->c, o, err, errlen);
  if (rc != DDSPUB_OK) {
    free(p);
    return rc;
  }
  rc = open_writers(p, naming_set(o->naming), err, errlen);
  if (rc != DDSPUB_OK) {
    conn_close(&p->c);
    free(p);
    return rc;
  }
  *out = p;
  return DDSPUB_OK;
}

/* Writes s on a writer (0: not in use, nothing written). */
static int put_on(ddspub_t *p, dds_entity_t w, const void *s) {
  if (w == 0) return DDSPUB_OK;
  if (dds_write(w, s) < 0) {
    p->errors++;
    return DDSPUB_EDDS;
  }
  return DDSPUB_OK;
}

/* In each naming published (the two share one layout). */
static int put(ddspub_t *p, ddspub_topic_t t, const void *s) {
  if (!p || !s) return DDSPUB_EINVAL;
  int a = put_on(p, p->writer[0][t], s), b = put_on(p, p->writer[1][t], s);
  return a != DDSPUB_OK ? a : b;
}

int ddspub_write_state(ddspub_t *p, const hugbench_VehicleState *s) {
  return put(p, DDSPUB_T_STATE, s);
}
int ddspub_write_sensors(ddspub_t *p, const hugbench_Sensors *s) {
  return put(p, DDSPUB_T_SENSORS, s);
}
int ddspub_write_actuators(ddspub_t *p, const hugbench_Actuators *s) {
  return put(p, DDSPUB_T_ACTUATORS, s);
}
int ddspub_write_status(ddspub_t *p, const hugbench_BenchStatus *s) {
  return put(p, DDSPUB_T_STATUS, s);
}
int ddspub_write_verdict(ddspub_t *p, const hugbench_Verdict *s) {
  return put(p, DDSPUB_T_VERDICTS, s);
}

int ddspub_ros2_std(const ddspub_t *p) {
  return p && p->ros2_writer[DDSPUB_R_IMU] > 0;
}

int ddspub_write_imu(ddspub_t *p, const ddspub_imu_t *m) {
  if (!p || !m) return DDSPUB_EINVAL;
  sensor_msgs_msg_dds__Imu_ s;
  ddspub_ros2_imu(m, &s);
  return put_on(p, p->ros2_writer[DDSPUB_R_IMU], &s);
}

int ddspub_write_pressure(ddspub_t *p, const ddspub_pressure_t *m) {
  if (!p || !m) return DDSPUB_EINVAL;
  sensor_msgs_msg_dds__FluidPressure_ s;
  ddspub_ros2_pressure(m, &s);
  return put_on(p, p->ros2_writer[DDSPUB_R_DEPTH], &s);
}

int ddspub_write_fix(ddspub_t *p, const ddspub_fix_t *m) {
  if (!p || !m) return DDSPUB_EINVAL;
  sensor_msgs_msg_dds__NavSatFix_ s;
  ddspub_ros2_fix(m, &s);
  return put_on(p, p->ros2_writer[DDSPUB_R_GPS], &s);
}

int ddspub_write_odom(ddspub_t *p, const ddspub_odom_t *m) {
  if (!p || !m) return DDSPUB_EINVAL;
  nav_msgs_msg_dds__Odometry_ s;
  ddspub_ros2_odom(m, &s);
  return put_on(p, p->ros2_writer[DDSPUB_R_ODOM], &s);
}

int ddspub_state_readers(const ddspub_t *p) {
  if (!p) return 0;
  int n = 0;
  for (int k = 0; k < 2; k++) {
    dds_publication_matched_status_t st;
    if (p->writer[k][DDSPUB_T_STATE] > 0 &&
        dds_get_publication_matched_status(p->writer[k][DDSPUB_T_STATE], &st) >= 0)
      n += (int)st.current_count;
  }
  return n;
}

uint64_t ddspub_write_errors(const ddspub_t *p) {
  return p ? p->errors : 0;
}

void ddspub_close(ddspub_t *p) {
  if (!p) return;
  /* the last status and verdicts reach the readers before the writers go */
  for (int k = 0; k < 2; k++) {
    if (p->writer[k][DDSPUB_T_STATUS] <= 0) continue;
    dds_wait_for_acks(p->writer[k][DDSPUB_T_STATUS], DDS_SECS(1));
    dds_wait_for_acks(p->writer[k][DDSPUB_T_VERDICTS], DDS_SECS(1));
  }
  conn_close(&p->c);
  free(p);
}

/* ---- subscriber ------------------------------------------------------------ */
#define STATE_BUF 256
struct ddspub_sub {
  conn_t c;
  ddspub_naming_t naming;
  dds_entity_t reader[DDSPUB_N_TOPICS];
  dds_entity_t waitset;
  /* the samples taken into (Cyclone manages their strings) */
  hugbench_VehicleState states[STATE_BUF];
  hugbench_Sensors sensors[16];
  hugbench_Actuators actuators[16];
  hugbench_BenchStatus status[DDSPUB_MAX_STATUS];
  hugbench_Verdict verdicts[DDSPUB_MAX_VERDICTS];
};

int ddspub_sub_open(ddspub_sub_t **out, const ddspub_opts_t *o, char *err, size_t errlen) {
  if (!out || !o) return DDSPUB_EINVAL;
  ddspub_sub_t *s = calloc(1, sizeof *s);
  if (!s) return DDSPUB_ENOMEM;
  s->naming = o->naming;
  if ((unsigned)o->naming > DDSPUB_NAMES_ROS2) {
    free(s);
    if (err && errlen) snprintf(err, errlen, "DDS: a subscriber takes one naming");
    return DDSPUB_EINVAL;
  }
  int rc = conn_open(&s->c, o, err, errlen);
  if (rc != DDSPUB_OK) {
    free(s);
    return rc;
  }
  s->waitset = dds_create_waitset(s->c.participant);
  for (int t = 0; t < DDSPUB_N_TOPICS && s->waitset > 0; t++) {
    dds_qos_t *q = topic_qos((ddspub_topic_t)t);
    /* the reader keeps every state sample between two polls (for --csv) */
    if (t == DDSPUB_T_STATE) dds_qset_history(q, DDS_HISTORY_KEEP_LAST, STATE_BUF);
    /* and every status: several runs on a domain share the (keyless) topic,
     * and one run's latest must not push out another's (its end, say) */
    if (t == DDSPUB_T_STATUS) dds_qset_history(q, DDS_HISTORY_KEEP_LAST, DDSPUB_MAX_STATUS);
    s->reader[t] = dds_create_reader(s->c.participant, s->c.topic[s->naming][t], q, NULL);
    dds_delete_qos(q);
    if (s->reader[t] < 0) {
      rc = fail(err, errlen, "cannot create a reader", s->reader[t]);
      conn_close(&s->c);
      free(s);
      return rc;
    }
    dds_set_status_mask(s->reader[t], DDS_DATA_AVAILABLE_STATUS);
    dds_waitset_attach(s->waitset, s->reader[t], (dds_attach_t)t);
  }
  if (s->waitset < 0) {
    rc = fail(err, errlen, "cannot create a waitset", s->waitset);
    conn_close(&s->c);
    free(s);
    return rc;
  }
  *out = s;
  return DDSPUB_OK;
}

#define SAMPLE_MAX 512
_Static_assert(sizeof(hugbench_VehicleState) <= SAMPLE_MAX &&
                   sizeof(hugbench_Sensors) <= SAMPLE_MAX &&
                   sizeof(hugbench_Actuators) <= SAMPLE_MAX &&
                   sizeof(hugbench_BenchStatus) <= SAMPLE_MAX &&
                   sizeof(hugbench_Verdict) <= SAMPLE_MAX,
               "a sample fits the swap buffer");

/* Takes up to n samples of a topic into buf (of element size sz). */
static int take(ddspub_sub_t *s, ddspub_topic_t t, void *buf, size_t sz, int n) {
  void *ptrs[STATE_BUF];
  dds_sample_info_t info[STATE_BUF];
  for (int i = 0; i < n; i++)
    ptrs[i] = (char *)buf + (size_t)i * sz;
  int got = dds_take(s->reader[t], ptrs, info, (size_t)n, (uint32_t)n);
  if (got < 0) return got;
  /* keep only valid data, in order */
  int k = 0;
  for (int i = 0; i < got; i++) {
    if (!info[i].valid_data) continue;
    if (k != i) {
      /* swap, so that every slot keeps a string buffer Cyclone owns */
      unsigned char tmp[SAMPLE_MAX];
      memcpy(tmp, ptrs[k], sz);
      memcpy(ptrs[k], ptrs[i], sz);
      memcpy(ptrs[i], tmp, sz);
    }
    k++;
  }
  return k;
}

int ddspub_sub_poll(ddspub_sub_t *s, double timeout_s, ddspub_take_t *t) {
  if (!s || !t) return DDSPUB_EINVAL;
  t->have_state = t->have_sensors = t->have_actuators = t->have_status = 0;
  t->n_verdicts = t->n_states = t->n_statuses = 0;
  dds_attach_t trig[DDSPUB_N_TOPICS];
  dds_return_t w =
      dds_waitset_wait(s->waitset, trig, DDSPUB_N_TOPICS, (dds_duration_t)(timeout_s * 1e9));
  if (w < 0) return DDSPUB_EDDS;
  int total = 0, n;
  if ((n = take(s, DDSPUB_T_STATE, s->states, sizeof s->states[0], STATE_BUF)) > 0) {
    memcpy(t->states, s->states, (size_t)n * sizeof s->states[0]);
    t->n_states = n;
    t->state = s->states[n - 1];
    t->have_state = 1;
    total += n;
  }
  if ((n = take(s, DDSPUB_T_SENSORS, s->sensors, sizeof s->sensors[0], 16)) > 0) {
    t->sensors = s->sensors[n - 1];
    t->have_sensors = 1;
    total += n;
  }
  if ((n = take(s, DDSPUB_T_ACTUATORS, s->actuators, sizeof s->actuators[0], 16)) > 0) {
    t->actuators = s->actuators[n - 1];
    t->have_actuators = 1;
    total += n;
  }
  if ((n = take(s, DDSPUB_T_STATUS, s->status, sizeof s->status[0], DDSPUB_MAX_STATUS)) > 0) {
    memcpy(t->statuses, s->status, (size_t)n * sizeof s->status[0]);
    t->n_statuses = n;
    t->status = s->status[n - 1];
    t->have_status = 1;
    total += n;
  }
  if ((n = take(s, DDSPUB_T_VERDICTS, s->verdicts, sizeof s->verdicts[0], DDSPUB_MAX_VERDICTS)) >
      0) {
    memcpy(t->verdicts, s->verdicts, (size_t)n * sizeof s->verdicts[0]);
    t->n_verdicts = n;
    total += n;
  }
  return total;
}

void ddspub_sub_close(ddspub_sub_t *s) {
  if (!s) return;
  conn_close(&s->c); /* the readers' samples are freed with them */
  for (int i = 0; i < STATE_BUF; i++)
    dds_sample_free(&s->states[i], &hugbench_VehicleState_desc, DDS_FREE_CONTENTS);
  for (int i = 0; i < 16; i++) {
    dds_sample_free(&s->sensors[i], &hugbench_Sensors_desc, DDS_FREE_CONTENTS);
    dds_sample_free(&s->actuators[i], &hugbench_Actuators_desc, DDS_FREE_CONTENTS);
  }
  for (int i = 0; i < DDSPUB_MAX_STATUS; i++)
    dds_sample_free(&s->status[i], &hugbench_BenchStatus_desc, DDS_FREE_CONTENTS);
  for (int i = 0; i < DDSPUB_MAX_VERDICTS; i++)
    dds_sample_free(&s->verdicts[i], &hugbench_Verdict_desc, DDS_FREE_CONTENTS);
  free(s);
}
