/* A case (lib/case.h) as a QSR_CASE message (cdsr_qsr_case_t) and back:
 * cdsr-qsr sends one, cdsr-sme turns what it receives into a case. No
 * transport here, only the conversion.
 *
 * Facts travel split: "(boundarySegment CDSR9 (YMaxXFewestFn Room3) (X Y))"
 * is predicate "boundarySegment" with the arguments "CDSR9",
 * "(YMaxXFewestFn Room3)" and "(X Y)" (a nested expression stays one
 * argument, in the notation). The message's entity list is the room, then
 * every entity some (isa E T) fact types, then every other entity of the
 * anchor table, each once, in that order.
 *
 * Ownership: cdsr_case_to_msg() fills a message whose strings and arrays it
 * allocates; release them with cdsr_case_msg_free() (not with the LCM
 * decode cleanup). cdsr_case_from_msg() fills a case the caller clears. */
#ifndef CDSR_CASE_MSG_H
#define CDSR_CASE_MSG_H

#include <stdint.h>

#include "case.h"
#include "cdsr_qsr_case_t.h"

/* Returns 0, or -1 with err (CDSR_CASE_ERROR_MAX bytes) when the case
 * exceeds a message bound (CDSR_QSR_CASE_T_MAX_*, CDSR_FACT_T_MAX_ARGS), a
 * fact is not "(predicate args...)", or memory runs out; msg is then empty. */
int cdsr_case_to_msg(const cdsr_case_t *c, int64_t utime, cdsr_qsr_case_t *msg, char *err);
void cdsr_case_msg_free(cdsr_qsr_case_t *msg);

/* The case of a message (which should have passed cdsr_validate_qsr_case).
 * out must be initialised (cdsr_case_init) or hold a case; it is cleared first. Returns 0, or -1 with err when a fact is too long
 * for a case, the room has more than CDSR_POLYGON_MAX points, or memory runs
 * out; out is then empty. */
int cdsr_case_from_msg(const cdsr_qsr_case_t *msg, cdsr_case_t *out, char *err);

/* Splits fact text into its predicate and up to max_args arguments, each
 * written as a NUL-terminated string into buf (bufsize bytes: the text's
 * length + 1 is always enough); pred and args[] point into buf. Returns the
 * number of arguments, or -1 when the text is not one balanced
 * "(predicate args...)" or has more than max_args arguments. */
int cdsr_case_fact_split(const char *text, char *buf, size_t bufsize, const char **pred, const char **args,
                         int max_args);

#endif
