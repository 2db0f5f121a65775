/*
 * hug/rpt_campaign.h - the HTML report of a campaign (hugbench campaign),
 * made from its campaign.json (fixtures/campaigns/README.md).
 *
 * One self-contained page (inline SVG, no external assets):
 *   - the verdict and the totals, the failing runs first: every run that
 *     failed, broke or is missing, with the checks that failed (or the
 *     reason), its parameters and the command that reproduces it;
 *   - pass rates per scenario and per check (the lowest first);
 *   - a histogram of each main metric over the runs (maximum depth, steady
 *     path angle, steady horizontal speed, energy used, time to surface,
 *     controller faults);
 *   - each metric against each dispersed parameter (a scatter, a point per
 *     run, coloured by its verdict);
 *   - the worst run by each metric, with its parameters and command.
 *
 * Not for the real-time path: it reads a file and allocates.
 */
#ifndef HUG_RPT_CAMPAIGN_H
#define HUG_RPT_CAMPAIGN_H

#include <stddef.h>
#include <stdio.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Writes the report of the campaign whose campaign.json is at path to f.
 * Returns 0; RPT_ENOENT (the file cannot be read) or RPT_EFORMAT (it is not
 * JSON, or not a campaign: err names the file and, for JSON errors, the line
 * and column); RPT_ENOMEM; RPT_EIO (writing f failed); RPT_EINVAL for NULL
 * f or path.  err (may be NULL) gets a one-line message on error. */
int rpt_write_campaign_html(FILE *f, const char *path, char *err, size_t errlen);

#ifdef __cplusplus
}
#endif
#endif
