/* Derived anchor points (issue 22): "the area around the desk", which the
 * paper's anchors cannot say (its worst regions, Office and Living, are
 * drawn a margin out from the furniture). Each is computed from an
 * entity's 12 plain anchors (lib/anchor.h), so any case's anchor table
 * yields it with no new geometry, in the base and in the target alike:
 *
 *   FOut<N>CmFn  plain anchor F pushed out from the entity by N cm along
 *                each axis F names (XMaxYMostFn: +x and +y of the frame the
 *                anchors were computed in; XMidYMostFn: +y only); a corner
 *                of the entity's box becomes the corner of the box grown
 *                by N cm on every side;
 *   FOut<N>PcFn  the same by N % of the entity's extent along each axis;
 *   CentreFn     the middle of the entity's box: the mean of its 4 Mid
 *                anchors (a group's centroid, as far as its box goes).
 *
 * F is a plain name without its "Fn" ("XMaxYMostOut50CmFn"). The frame's
 * axes come from the Mid anchors (YMidXMost - YMidXFewest lies along x), so
 * an entity whose anchors were computed in a turned room's frame is pushed
 * along that room's walls. An entity flat along one axis (a wall, a board)
 * takes that axis perpendicular to the other; a point has no axes (-1).
 * Turning or mirroring a derived name relabels F and keeps the suffix.
 *
 * No allocation. */
#ifndef CDSR_ANCHOR_DERIVED_H
#define CDSR_ANCHOR_DERIVED_H

#include <stddef.h>

#include "anchor.h"
#include "case.h"

#define CDSR_ANCHOR_DERIVED_MAX_AMOUNT 1000   /* N of Out<N>Cm / Out<N>Pc: 1..1000 */

typedef enum {
    CDSR_ANCHOR_PLAIN = 0,     /* one of lib/anchor.h's 12 */
    CDSR_ANCHOR_OUT_CM,        /* pushed out by a margin */
    CDSR_ANCHOR_OUT_PC,        /* pushed out by a fraction of the entity's extent */
    CDSR_ANCHOR_CENTRE,
} cdsr_anchor_kind_t;

typedef struct {
    cdsr_anchor_kind_t kind;
    int base;        /* the plain function's index, -1 for CENTRE */
    int amount;      /* N: centimetres or percent; 0 for PLAIN and CENTRE */
} cdsr_anchor_derived_t;

/* Parses any anchor function name, plain or derived: 0, or -1 for an
 * unknown name or N out of 1..CDSR_ANCHOR_DERIVED_MAX_AMOUNT. */
int cdsr_anchor_derived_parse(const char *name, cdsr_anchor_derived_t *out);
/* The name of d into buf: 0, or -1 when it does not fit or d is malformed. */
int cdsr_anchor_derived_format(const cdsr_anchor_derived_t *d, char *buf, size_t n);
/* d's point from an entity's plain anchors (plain[i] for function i of
 * lib/anchor.h): 0, or -1 when the entity has no axes (see above). */
int cdsr_anchor_derived_eval(const cdsr_vec2_t plain[CDSR_ANCHOR_NFUNCTIONS], const cdsr_anchor_derived_t *d,
                             cdsr_vec2_t *out);
/* The signs along the frame's x and y that plain function i pushes out
 * by (-1, 0 or +1 each). */
void cdsr_anchor_derived_signs(int i, int *sx, int *sy);

/* The point of (function entity) in case c: its anchor table's row for a
 * plain name, computed from the entity's 12 rows for a derived one. 0, or
 * -1 when the table lacks a row needed or the name is unknown. Linear in
 * the table. */
int cdsr_anchor_derived_lookup(const cdsr_case_t *c, const char *entity, const char *function, cdsr_vec2_t *out);

#endif
