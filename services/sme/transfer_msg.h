/* Between the messages and the case of lib/case.h: a QSR_CASE (or the case
 * inside a REGION_QUERY or REGION_TEACH) to a cdsr_case_t and back, and one
 * fact_t to its text "(predicate arg ...)" and back. No bus here; the LCM
 * types only.
 *
 * Ownership: cdsr_casemsg_to_case fills a case the caller owns (clear it
 * with cdsr_case_clear); cdsr_casemsg_from_case and cdsr_casemsg_fact_from_text
 * allocate the message's strings and arrays, released with
 * cdsr_casemsg_free / cdsr_casemsg_fact_free (never with LCM's
 * decode_cleanup, which is for decoded messages). */
#ifndef CDSR_TRANSFER_MSG_H
#define CDSR_TRANSFER_MSG_H

#include <stddef.h>

#include "case.h"
#include "cdsr_fact_t.h"
#include "cdsr_qsr_case_t.h"

/* "(predicate a1 a2 ...)" into buf: 0, or -1 when it does not fit. */
int cdsr_casemsg_fact_text(const cdsr_fact_t *f, char *buf, size_t n);
/* The reverse: 0, or -1 with err (not a fact, more than MAX_ARGS arguments). */
int cdsr_casemsg_fact_from_text(const char *text, int has_strength, double strength, cdsr_fact_t *out, char *err,
                                size_t errlen);
void cdsr_casemsg_fact_free(cdsr_fact_t *f);

/* A validated message (lib/validate.h) to a case: 0, or -1 with err when a
 * fact is too long or a bound of lib/case.h or lib/geom.h is exceeded. */
int cdsr_casemsg_to_case(const cdsr_qsr_case_t *m, cdsr_case_t *out, char *err, size_t errlen);
/* A case to a message (entities: every symbol that is an argument of a fact
 * or an anchor's entity, each once): 0, or -1 with err. */
int cdsr_casemsg_from_case(const cdsr_case_t *c, cdsr_qsr_case_t *m, char *err, size_t errlen);
void cdsr_casemsg_free(cdsr_qsr_case_t *m);

#endif
