/* One fact_t to its text "(predicate arg ...)" and back, for the region
 * facts of REGION_TEACH (whole cases travel through lib/case_msg.h). No
 * bus here; the LCM types only.
 *
 * Ownership: cdsr_casemsg_fact_from_text allocates the fact's strings and
 * array, released with cdsr_casemsg_fact_free (never with LCM's
 * decode_cleanup, which is for decoded messages). */
#ifndef CDSR_TRANSFER_MSG_H
#define CDSR_TRANSFER_MSG_H

#include <stddef.h>

#include "cdsr_fact_t.h"

/* "(predicate a1 a2 ...)" into buf: 0, or -1 when it does not fit. */
int cdsr_casemsg_fact_text(const cdsr_fact_t *f, char *buf, size_t n);
/* The reverse: 0, or -1 with err (not a fact, more than MAX_ARGS arguments). */
int cdsr_casemsg_fact_from_text(const char *text, int has_strength, double strength, cdsr_fact_t *out, char *err,
                                size_t errlen);
void cdsr_casemsg_fact_free(cdsr_fact_t *f);

#endif
