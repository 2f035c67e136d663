/* Anchor-point functions (paper, "Representing CDSRs"; DESIGN.md):
 * (XMaxYMostFn E) is the point of E with the largest x among E's points whose
 * y is within a band (5% of E's y extent) of E's maximum y; Fewest takes the
 * band at the minimum; Mid takes the middle of the band's extent along the
 * picked axis. E is given as polygons (its filled area) or as points.
 * No allocation; nothing to free. */
#ifndef CDSR_ANCHOR_H
#define CDSR_ANCHOR_H

#include <stdbool.h>

#include "geom.h"

#define CDSR_ANCHOR_BAND 0.05           /* the paper's 5% */
#define CDSR_ANCHOR_NFUNCTIONS 12       /* the 8 of the paper, then the 4 Mid ones */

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

/* The anchor point of the union of polygons' areas: 0, or -1 when there is
 * no vertex or band is not in [0, 1]. Ties along the picked axis go to the
 * point farthest into the band's end. */
int cdsr_anchor_eval_polygons(const cdsr_polygon_t *const *polys, int npolys, cdsr_anchor_fn_t fn, double band,
                              cdsr_vec2_t *out);
/* The same over a set of points. */
int cdsr_anchor_eval_points(const cdsr_vec2_t *pts, int npts, cdsr_anchor_fn_t fn, double band, cdsr_vec2_t *out);
/* By name: -1 also for an unknown name. */
int cdsr_anchor_eval_named(const cdsr_polygon_t *const *polys, int npolys, const char *name, double band,
                           cdsr_vec2_t *out);

#endif
