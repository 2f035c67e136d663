/* The convex hull, the one the code base uses (the room of a QSR case, the
 * transfer's fallback for a tangled region and its non-convex rooms). No
 * allocation for the caller. */
#ifndef CDSR_HULL_H
#define CDSR_HULL_H

#include "geom.h"

/* The convex hull of n points into out (room for n points): counter-
 * clockwise from the lowest-x (then lowest-y) point, collinear and repeated
 * points dropped (a turn counts only when its cross product is > 0, no
 * tolerance). Returns the number of hull vertices (1 for one distinct
 * point, 2 for collinear ones, 0 for n <= 0), or -1 out of memory. */
int cdsr_convex_hull(const cdsr_vec2_t *pts, int n, cdsr_vec2_t *out);

#endif
