/* The telemetry columns the reports know, from their table
 * (hug/rpt_signals.def): SIG_<name> indexes them (SIG_depth_m), SIG_NONE is
 * none.  A record is read by column name (rpt_column), so these give the
 * names to look up; a record may have columns the table lacks. */
#ifndef RPT_SIGNALS_H
#define RPT_SIGNALS_H

enum {
  SIG_NONE = -1,
#define SIGNAL(name, unit, precision, source, expression) SIG_##name,
#include "hug/rpt_signals.def"
  SIG_COUNT
};

/* The name of column SIG_x ("depth_m"); NULL for SIG_NONE or out of range.
 * Static. */
const char *rpt_signal_name(int sig);

/* The unit of the column named col ("m", "deg/s"; "" for flags and codes,
 * and for a column the table lacks).  Static. */
const char *rpt_signal_unit(const char *col);

#endif
