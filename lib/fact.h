/* Reading the few facts the case library, the transfer and the tools take
 * apart: (regionType R T), (boundarySegment R FROM TO) and anchor expressions
 * (FUNCTION ENTITY). Not a general parser (the SME's case reader is one):
 * a fact is split into its functor and its top-level arguments, each either
 * a symbol or a nested expression printed back with single spaces. */
#ifndef CDSR_FACT_H
#define CDSR_FACT_H

#include <stdbool.h>
#include <stddef.h>

#define CDSR_FACT_MAX_ARGS 8
#define CDSR_FACT_ARG_MAX 128       /* one argument's text, with the NUL */

typedef struct {
    char functor[CDSR_FACT_ARG_MAX];
    int nargs;
    char args[CDSR_FACT_MAX_ARGS][CDSR_FACT_ARG_MAX];
} cdsr_fact_parts_t;

/* Splits "(f a (g b) c)". Returns 0, or -1 with err saying what is wrong
 * and at which character. */
int cdsr_fact_split(const char *text, cdsr_fact_parts_t *out, char *err, size_t errlen);
/* "(YMaxXFewestFn Room3)" -> function and entity; 0, or -1 when the text is
 * not an expression of one symbol applied to one symbol, or the function is
 * not an anchor function of lib/anchor.h. */
int cdsr_fact_anchor(const char *expr, char *function, char *entity, size_t n);
/* A name usable as an entity, region type or library entry name:
 * [A-Za-z0-9_.-], 1..63 characters, not starting with '.' or '-'. */
int cdsr_fact_name_ok(const char *s);
/* Whether c may stand in such a name. */
bool cdsr_fact_name_char(char c);
/* Whether the functor of text is name (spaces and parentheses before it
 * skipped). */
bool cdsr_fact_functor_is(const char *text, const char *name);
/* Whether text is a region fact, (regionType ...) or (boundarySegment ...):
 * what a taught room adds to its case, and what a target's case must not
 * bring to its own question. */
bool cdsr_fact_is_region(const char *text);

#endif
