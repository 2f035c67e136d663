/* Anchor-point functions (paper, "Representing CDSRs"; DESIGN.md): a
 * symbolic name such as (XMaxYMostFn Desk1) for one point of an entity,
 * evaluated on the entity's geometry. Shared by cdsr-qsr (which tabulates
 * them for a case), the renderer and whoever turns a taught boundary into a
 * polygon.
 *
 * The names are {X,Y}{Max,Min,Mid}{Y,X}{Most,Fewest}Fn. Take XMaxYMostFn:
 * the *band* is the part of E whose y is within 5% of E's y extent of E's
 * maximum y (Fewest: of its minimum y); the anchor is the band's point of
 * largest x (Min: smallest x). Where several band points share that x, to
 * within CDSR_ANCHOR_TIE of E's x extent, the one deepest in the band wins:
 * the largest y for Most, the smallest for Fewest. So a rectangle's anchors
 * are its corners, and so are those of a mapped room whose side leans in
 * by a fraction of a degree (a SLAM map's walls): without the tolerance the
 * anchor would slide down that side to the band's inner edge, 5% of the
 * room away from the corner.
 * Mid: the middle of the band's extent along the picked axis, with the
 * band's end (E's maximum y for Most, minimum for Fewest) as the other
 * coordinate: YMidXFewestFn of an axis-aligned rectangle is the middle of
 * its left side.
 *
 * "Within 5%" is measured against E's extent along the band axis, not the
 * coordinate's magnitude, so an anchor does not move with the frame's origin.
 *
 * E's points are the filled area of its polygons (a footprint, a group's
 * member footprints, the room), not only their vertices: a rotated
 * rectangle's top band is a small triangle under its top corner, and the
 * band's far ends lie on its edges. For a bare point set only the points
 * count.
 *
 * No allocation; nothing to free. */
#ifndef CDSR_ANCHOR_H
#define CDSR_ANCHOR_H

#include <stdbool.h>

#include "geom.h"

#define CDSR_ANCHOR_BAND 0.05           /* the paper's 5% */
#define CDSR_ANCHOR_TIE 0.01            /* ties along the picked axis: 1% of the extent */
#define CDSR_ANCHOR_NFUNCTIONS 12       /* the 8 of the paper (0..7), then the 4 Mid ones */

typedef enum { CDSR_ANCHOR_MAX, CDSR_ANCHOR_MIN, CDSR_ANCHOR_MID } cdsr_anchor_pick_t;

typedef struct {
    int axis;                 /* the picked axis: 0 = x, 1 = y; the band is on the other */
    cdsr_anchor_pick_t pick;
    bool most;                /* band at the maximum (Most) or minimum (Fewest) */
} cdsr_anchor_fn_t;

/* The i-th function's name ("XMaxYMostFn"), or NULL out of range. */
const char *cdsr_anchor_name(int i);
/* The i-th function; 0, or -1 out of range. */
int cdsr_anchor_function(int i, cdsr_anchor_fn_t *out);
/* Its index (and *out when out is not NULL), or -1 for an unknown name. */
int cdsr_anchor_parse(const char *name, cdsr_anchor_fn_t *out);

/* The anchor point of the union of polygons' areas (a polygon of 1 or 2
 * vertices is a point or a segment): 0, or -1 when there is no vertex, a
 * vertex is not finite or band is not in [0, 1]. */
int cdsr_anchor_eval_polygons(const cdsr_polygon_t *const *polys, int npolys, cdsr_anchor_fn_t fn, double band,
                              cdsr_vec2_t *out);
/* Every function at once, out[i] for function i: the points of
 * CDSR_ANCHOR_NFUNCTIONS calls above, with the extents measured once; 0 or
 * -1 as above. */
int cdsr_anchor_eval_all(const cdsr_polygon_t *const *polys, int npolys, double band,
                         cdsr_vec2_t out[CDSR_ANCHOR_NFUNCTIONS]);
/* The same over a set of points (-1 also when a point is not finite). */
int cdsr_anchor_eval_points(const cdsr_vec2_t *pts, int npts, cdsr_anchor_fn_t fn, double band, cdsr_vec2_t *out);
/* By name: -1 also for an unknown name. */
int cdsr_anchor_eval_named(const cdsr_polygon_t *const *polys, int npolys, const char *name, double band,
                           cdsr_vec2_t *out);

#endif
