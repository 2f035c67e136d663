/* Exact overlap of two polygons, for precision and recall (paper, Eqs. 2
 * and 3). The intersection is constructed with CGAL's exact construction
 * kernel, so a region that shares an edge with an annotation, or lies inside
 * it, gets its area without rounding; only the final area is rounded to a
 * double. The only C++ of the evaluation is overlap.cpp; no C++ type crosses
 * this header. Nothing is allocated for the caller. */
#ifndef CDSR_EVAL_OVERLAP_H
#define CDSR_EVAL_OVERLAP_H

#include "geom.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum {
    CDSR_OVERLAP_OK = 0,
    CDSR_OVERLAP_EINVALID = -1, /* a polygon is not simple, has < 3 distinct vertices or no area */
    CDSR_OVERLAP_EFAIL = -2,    /* CGAL failed (out of memory, a precondition) */
} cdsr_overlap_status_t;

/* area(a ∩ b) into *area (m²). Either winding; repeated consecutive vertices
 * are ignored. The polygons must be simple (lib/geom.h's
 * cdsr_polygon_self_intersects() says whether they are). On an error *area
 * is 0. */
int cdsr_overlap_area(const cdsr_polygon_t *a, const cdsr_polygon_t *b, double *area);

#ifdef __cplusplus
}
#endif

#endif
