/* The telemetry columns, from their table (hug/rpt_signals.def). */
#include "signals.h"

#include <stddef.h>
#include <string.h>

static const struct {
  const char *name, *unit;
} k_signals[SIG_COUNT] = {
#define SIGNAL(name, unit, precision, source, expression) {#name, unit},
#include "hug/rpt_signals.def"
};

const char *rpt_signal_name(int sig) {
  return sig >= 0 && sig < SIG_COUNT ? k_signals[sig].name : NULL;
}

const char *rpt_signal_unit(const char *col) {
  for (size_t i = 0; col && i < SIG_COUNT; i++)
    if (!strcmp(k_signals[i].name, col)) return k_signals[i].unit;
  return "";
}
