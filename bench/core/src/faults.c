/* Fault names and the command-line form of a fault. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hug/bench_fault.h"
#include "hug/can_io.h"

static const char *const NAMES[BENCH_FAULT_KIND_COUNT] = {
    [BENCH_FAULT_STUCK] = "stuck",
    [BENCH_FAULT_OFFSET] = "offset",
    [BENCH_FAULT_DRIFT] = "drift",
    [BENCH_FAULT_SCALE] = "scale",
    [BENCH_FAULT_NOISE] = "noise",
    [BENCH_FAULT_OUT_OF_RANGE] = "out_of_range",
    [BENCH_FAULT_NAN] = "nan",
    [BENCH_FAULT_DROPOUT] = "dropout",
    [BENCH_FAULT_DROP] = "drop",
    [BENCH_FAULT_DELAY] = "delay",
    [BENCH_FAULT_DUPLICATE] = "duplicate",
    [BENCH_FAULT_WRONG_LENGTH] = "wrong_length",
    [BENCH_FAULT_BAD_CRC] = "bad_crc",
    [BENCH_FAULT_COUNTER_FREEZE] = "counter_freeze",
    [BENCH_FAULT_COUNTER_JUMP] = "counter_jump",
    [BENCH_FAULT_BE_JAMMED] = "be_jammed",
    [BENCH_FAULT_SHIFTER_STUCK] = "shifter_stuck",
    [BENCH_FAULT_RUDDER_STUCK] = "rudder_stuck",
    [BENCH_FAULT_THRUSTER_FAILED] = "thruster_failed",
    [BENCH_FAULT_LEAK] = "leak",
    [BENCH_FAULT_SILENCE] = "silence",
    [BENCH_FAULT_FLOOD] = "flood",
    [BENCH_FAULT_BUS_OFF] = "bus_off",
    [BENCH_FAULT_CTRL_SILENT] = "controller_silent",
    [BENCH_FAULT_LINK_DOWN] = "link_down",
    [BENCH_FAULT_CURRENT] = "current",
    [BENCH_FAULT_DENSITY] = "density",
    [BENCH_FAULT_SEABED] = "seabed",
    [BENCH_FAULT_CTRL_CRASH] = "controller_crash",
    [BENCH_FAULT_CTRL_HANG] = "controller_hang",
};

int bench_fault_is_env(int k) {
  return k == BENCH_FAULT_CURRENT || k == BENCH_FAULT_DENSITY || k == BENCH_FAULT_SEABED;
}

const char *bench_fault_name(int kind) {
  return kind > 0 && kind < BENCH_FAULT_KIND_COUNT ? NAMES[kind] : NULL;
}

int bench_fault_kind(const char *name) {
  for (int k = 1; k < BENCH_FAULT_KIND_COUNT; k++)
    if (NAMES[k] && !strcmp(NAMES[k], name)) return k;
  return -1;
}

static int needs_signal(int k) {
  return k >= BENCH_FAULT_STUCK && k <= BENCH_FAULT_NAN;
}

static int needs_message(int k) {
  return (k >= BENCH_FAULT_STUCK && k <= BENCH_FAULT_COUNTER_JUMP) || k == BENCH_FAULT_FLOOD;
}

static int needs_value(int k) {
  return k == BENCH_FAULT_OFFSET || k == BENCH_FAULT_DRIFT || k == BENCH_FAULT_SCALE ||
         k == BENCH_FAULT_NOISE || k == BENCH_FAULT_DROP || k == BENCH_FAULT_DELAY ||
         k == BENCH_FAULT_COUNTER_JUMP || k == BENCH_FAULT_FLOOD || bench_fault_is_env(k);
}

int bench_fault_parse(const char *spec, double duration, bench_fault_t *out, char *err,
                      size_t errlen) {
  char buf[160];
  if (strlen(spec) >= sizeof buf) {
    snprintf(err, errlen, "fault '%.40s...': too long", spec);
    return -1;
  }
  strcpy(buf, spec);
  char *at = strchr(buf, '@');
  if (!at) {
    snprintf(err, errlen, "fault '%s': expected KIND[:MSG[.SIG]][:VALUE]@START-END", spec);
    return -1;
  }
  *at++ = '\0';
  bench_fault_t f;
  memset(&f, 0, sizeof f);
  f.msg = f.sig = -1;
  char *tok = strtok(buf, ":");
  int k = tok ? bench_fault_kind(tok) : -1;
  if (k < 0) {
    snprintf(err, errlen, "fault '%s': unknown kind '%s'", spec, tok ? tok : "");
    return -1;
  }
  f.kind = k;
  if (needs_message(k)) {
    char *m = strtok(NULL, ":");
    char *dot = m ? strchr(m, '.') : NULL;
    if (dot) *dot++ = '\0';
    for (int i = 0; m && i < CANIO_MSG_COUNT; i++)
      if (!strcmp(canio_messages[i].name, m)) f.msg = i;
    if (f.msg < 0 || canio_messages[f.msg].sender != CANIO_NODE_BENCH) {
      snprintf(err, errlen, "fault '%s': '%s' is not a message the bench sends", spec, m ? m : "");
      return -1;
    }
    if (needs_signal(k)) {
      const canio_message_t *mm = &canio_messages[f.msg];
      for (int i = 2; dot && i < mm->n_signals; i++)
        if (!strcmp(mm->signals[i].name, dot)) f.sig = i;
      if (f.sig < 0) {
        snprintf(err, errlen, "fault '%s': message %s has no data signal '%s'", spec, mm->name,
                 dot ? dot : "");
        return -1;
      }
    }
  }
  if (needs_value(k)) {
    char *v = strtok(NULL, ":"), *end;
    f.value = v ? strtod(v, &end) : 0.0;
    if (v && k == BENCH_FAULT_CURRENT && *end == ',') /* NORTH,EAST */
      f.value2 = strtod(end + 1, &end);
    if (!v || *end) {
      snprintf(err, errlen, "fault '%s': %s needs a number", spec, NAMES[k]);
      return -1;
    }
    if ((k == BENCH_FAULT_DROP && !(f.value >= 0.0 && f.value <= 100.0)) ||
        (k == BENCH_FAULT_DELAY && !(f.value > 0.0 && f.value <= 5.0)) ||
        (k == BENCH_FAULT_COUNTER_JUMP && !(f.value >= 1.0 && f.value <= 14.0)) ||
        (k == BENCH_FAULT_FLOOD && !(f.value > 0.0 && f.value <= 10000.0)) ||
        (k == BENCH_FAULT_CURRENT && !(fabs(f.value) <= 5.0 && fabs(f.value2) <= 5.0)) ||
        (k == BENCH_FAULT_DENSITY && !(f.value >= 900.0 && f.value <= 1100.0)) ||
        (k == BENCH_FAULT_SEABED && !(f.value > 0.0 && f.value <= 11000.0))) {
      snprintf(err, errlen,
               "fault '%s': value out of range (drop 0..100 %%, delay (0, 5] s, "
               "counter_jump 1..14, flood (0, 10000] frames/s, current |v| <= 5 m/s, "
               "density 900..1100 kg/m^3, seabed (0, 11000] m)",
               spec);
      return -1;
    }
  }
  if (strtok(NULL, ":")) {
    snprintf(err, errlen, "fault '%s': too many fields", spec);
    return -1;
  }
  char *dash = strchr(at, '-'), *e1, *e2;
  if (!dash) {
    snprintf(err, errlen, "fault '%s': expected @START-END", spec);
    return -1;
  }
  *dash++ = '\0';
  f.start = strtod(at, &e1);
  f.end = !strcmp(dash, "end") ? duration + 1.0 : strtod(dash, &e2);
  if (*e1 || (strcmp(dash, "end") && *e2) || !(f.start >= 0.0) || !(f.end > f.start)) {
    snprintf(err, errlen, "fault '%s': bad window (0 <= START < END)", spec);
    return -1;
  }
  *out = f;
  return 0;
}
