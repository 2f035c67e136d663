/* A case as it travels between modules: facts in the notation of DESIGN.md
 * ("(xPlusYZero Desk1 Desk2)" with an optional strength), the anchor table
 * (function, entity) -> point, and the room polygon. cdsr-qsr makes one,
 * cdsr-sme parses its facts into its own structures, the library stores
 * them as text.
 *
 * The text form is the fact notation plus two kinds of directive lines that
 * a plain fact reader takes for comments:
 *     ;@anchor ENTITY FUNCTION X Y
 *     ;@room X1 Y1 X2 Y2 ...
 * so a case file is both a valid list of facts and a complete case.
 *
 * Ownership: the caller owns a cdsr_case_t; cdsr_case_init() makes it empty,
 * the _add functions grow it, cdsr_case_clear() frees what it holds. */
#ifndef CDSR_CASE_H
#define CDSR_CASE_H

#include <stdbool.h>
#include <stdio.h>

#include "geom.h"

#define CDSR_CASE_FACT_MAX 256        /* characters of one fact, with the NUL */
#define CDSR_CASE_NAME_MAX 64
#define CDSR_CASE_MAX_FACTS 1000000
#define CDSR_CASE_MAX_ANCHORS 1000000
#define CDSR_CASE_ERROR_MAX 512

/* The strings of a case's facts and anchors live in blocks the case owns
 * (a library keeps a thousand rooms: a fixed 256-byte text per fact and
 * 64-byte names per anchor held over 170 KB a room for about 30 KB of
 * text). They never move, so the pointers below stay valid until the case
 * is cleared or compacted. */
typedef struct cdsr_case_block cdsr_case_block_t;

typedef struct {
    const char *text;                 /* "(xPlusYZero Desk1 Desk2)", shorter than CDSR_CASE_FACT_MAX */
    bool has_strength;
    double strength;                  /* in [0, 1] when has_strength */
    int line, col;                    /* where cdsr_case_read found it (1-based); 0 when added in code */
} cdsr_case_fact_t;

typedef struct {
    const char *entity;               /* shorter than CDSR_CASE_NAME_MAX; */
    const char *function;             /* ... both shared with other anchors of the case */
    cdsr_vec2_t point;
} cdsr_case_anchor_t;

typedef struct {
    char room[CDSR_CASE_NAME_MAX];    /* the room's entity name */
    int nfacts, facts_cap;
    cdsr_case_fact_t *facts;
    int nanchors, anchors_cap;
    cdsr_case_anchor_t *anchors;
    cdsr_polygon_t room_polygon;
    cdsr_case_block_t *strings;       /* owned: the text the facts and anchors point at */
} cdsr_case_t;

void cdsr_case_init(cdsr_case_t *c);
void cdsr_case_clear(cdsr_case_t *c);
/* Returns 0, or -1 when a bound is reached or the text is too long. */
int cdsr_case_add_fact(cdsr_case_t *c, const char *text, bool has_strength, double strength);
/* Replaces fact i's text (0 <= i < nfacts); 0, or -1 as above. */
int cdsr_case_set_fact_text(cdsr_case_t *c, int i, const char *text);
int cdsr_case_add_anchor(cdsr_case_t *c, const char *entity, const char *function, cdsr_vec2_t p);
/* Cuts the arrays to their lengths and packs the strings into one block,
 * for a case kept a long time (a library room); pointers into the case's
 * strings taken before are invalid after. Out of memory: left as it was. */
void cdsr_case_compact(cdsr_case_t *c);
/* The heap memory the case holds: its arrays and string blocks as
 * allocated (the struct itself not counted). */
size_t cdsr_case_bytes(const cdsr_case_t *c);
/* True when a and b have the same room, outline, facts and anchors in the
 * same order (a case sent again). */
bool cdsr_case_equal(const cdsr_case_t *a, const cdsr_case_t *b);
/* Appends src's facts and anchors to dst and gives it src's room name and
 * polygon (dst empty: a copy, cdsr_case_equal to src but for the facts'
 * line numbers). 0, or -1 when a bound is reached (dst then holds part). */
int cdsr_case_copy(cdsr_case_t *dst, const cdsr_case_t *src);
/* The anchor's point, or NULL. Linear; callers that look up many build an index. */
const cdsr_case_anchor_t *cdsr_case_find_anchor(const cdsr_case_t *c, const char *entity, const char *function);

/* Writes the text form. Returns 0 or -1 on a write error. */
int cdsr_case_write(const cdsr_case_t *c, FILE *f);
/* The one reader of case text (cdsr-match's, through cdsr_sme_case_parse,
 * too). The text form: one fact a line (a fact ends on the line it starts
 * on), balanced parentheses, an optional strength in [0, 1] after it; ';'
 * comments; the directives above; any other ";@" line a comment, or given
 * to other() when there is one (SME's ";@relation NAME ARITY"
 * declarations). name stands for the file in errors ("name:line:col: ...",
 * an unbalanced fact at the column it starts). Returns 0, or with err set
 * CDSR_CASE_EPARSE (malformed), CDSR_CASE_ELIMIT (a line over 4095
 * characters, a fact over CDSR_CASE_FACT_MAX, too many facts or anchors)
 * or CDSR_CASE_EDIRECTIVE (other() returned non-zero; it set err). */
enum { CDSR_CASE_EPARSE = -1, CDSR_CASE_ELIMIT = -2, CDSR_CASE_EDIRECTIVE = -3 };
typedef int (*cdsr_case_directive_fn)(void *ctx, const char *directive, const char *name, int line, char *err);
int cdsr_case_read_with(cdsr_case_t *c, FILE *f, const char *name, cdsr_case_directive_fn other, void *ctx,
                        char *err);
int cdsr_case_read(cdsr_case_t *c, FILE *f, const char *name, char *err);
int cdsr_case_load(cdsr_case_t *c, const char *path, char *err);

#endif
