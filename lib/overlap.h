/* Exact intersection of two simple polygons: its area, for precision and
 * recall (paper, Eqs. 2 and 3), and its pieces, for clipping a transferred
 * region to its room (services/sme/transfer/transfer_poly.h). The intersection is
 * constructed with CGAL's exact construction kernel, so a region that
 * shares an edge with an annotation, or lies inside it, gets its area
 * without rounding; only the final area or vertices are rounded to
 * doubles. CGAL is in overlap.cpp only (one translation unit: CGAL is slow
 * to compile); no C++ type crosses this header. Nothing is allocated for
 * the caller. */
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

/* The largest piece of a ∩ b into out, simple and counter-clockwise, its
 * vertices rounded to doubles; *npieces the number of pieces (separate
 * polygons) the intersection has, 0 with out empty when it is empty.
 * a ∩ b of two simple polygons has no holes (the complement of each is
 * connected and unbounded, so is their union), so a piece is its outer
 * boundary. The polygons as cdsr_overlap_area() wants them; EFAIL also
 * when the piece has more than CDSR_POLYGON_MAX vertices. On an error out
 * is empty and *npieces 0. */
int cdsr_overlap_intersection(const cdsr_polygon_t *a, const cdsr_polygon_t *b, cdsr_polygon_t *out, int *npieces);

#ifdef __cplusplus
}
#endif

#endif
