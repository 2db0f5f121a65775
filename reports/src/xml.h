/* Private: escaping for XML, HTML and SVG output. */
#ifndef RPT_XML_H
#define RPT_XML_H

#include <stddef.h>
#include <stdio.h>

#include "hug/rpt.h"

/* Writes s (UTF-8, possibly invalid) to f as XML character data that is safe
 * both in text and in a double- or single-quoted attribute: & < > " ' are
 * entities, tab/newline/CR are character references when in_attr, other
 * control characters, invalid UTF-8 and U+FFFE/U+FFFF become U+FFFD.  At most
 * max bytes of s are written; a longer s is cut at a character boundary and
 * "... [truncated, N bytes]" is appended.  NULL prints nothing. */
void rpt_xml_put(FILE *f, const char *s, size_t max, int in_attr);

/* The run summary (plain text, not escaped), for <system-out> and the HTML.
 * Returns a malloc'd string, NULL on allocation failure. */
char *rpt_summary_text(const rpt_run_t *run);

/* Simulated duration of the run: last minus first telemetry time (0 if none). */
double rpt_duration(const rpt_run_t *run);

#endif
