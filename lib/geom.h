/* Plane geometry that more than one module needs: points, poses, segments,
 * polygons. Plain value types with fixed capacity, so they can be copied,
 * embedded in other structs and freed with their owner. */
#ifndef CDSR_GEOM_H
#define CDSR_GEOM_H

#include <stdbool.h>
#include <stddef.h>

/* A polygon has at most this many vertices (a footprint, a region, an
 * annotation, a room outline). Exceeding it is an error at the input. */
#define CDSR_POLYGON_MAX 256

typedef struct { double x, y; } cdsr_vec2_t;
typedef struct { double x, y, theta; } cdsr_pose2_t;
typedef struct { cdsr_vec2_t a, b; } cdsr_segment_t;

typedef struct {
    int n;
    cdsr_vec2_t v[CDSR_POLYGON_MAX];
} cdsr_polygon_t;

cdsr_vec2_t cdsr_vec2_sub(cdsr_vec2_t a, cdsr_vec2_t b);
double cdsr_vec2_dot(cdsr_vec2_t a, cdsr_vec2_t b);
double cdsr_vec2_cross(cdsr_vec2_t a, cdsr_vec2_t b);
double cdsr_vec2_dist(cdsr_vec2_t a, cdsr_vec2_t b);

/* Wraps an angle into (-pi, pi]. */
double cdsr_angle_wrap(double a);

/* p expressed in the frame of pose (inverse), and back (compose). */
cdsr_vec2_t cdsr_pose2_to_local(cdsr_pose2_t pose, cdsr_vec2_t world);
cdsr_vec2_t cdsr_pose2_to_world(cdsr_pose2_t pose, cdsr_vec2_t local);

/* Signed area: positive when counter-clockwise. */
double cdsr_polygon_signed_area(const cdsr_polygon_t *p);
double cdsr_polygon_area(const cdsr_polygon_t *p);
/* Area centroid; the vertex mean for a degenerate (zero-area) polygon. */
cdsr_vec2_t cdsr_polygon_centroid(const cdsr_polygon_t *p);
/* Makes the vertex order counter-clockwise. */
void cdsr_polygon_make_ccw(cdsr_polygon_t *p);
/* Even-odd test; a point on the boundary may go either way. */
bool cdsr_polygon_contains(const cdsr_polygon_t *p, cdsr_vec2_t q);
/* True when every vertex is finite (no NaN, no infinity). */
bool cdsr_polygon_finite(const cdsr_polygon_t *p);
/* The first pair of non-adjacent edges that touch or cross, as the start
 * vertices i < j of the edges (i, i+1) and (j, j+1), in order of i then j;
 * false when there is none. ei, ej may be NULL. The one edge-crossing
 * test of the code base. */
bool cdsr_polygon_find_crossing(const cdsr_polygon_t *p, int *ei, int *ej);
/* True when two non-adjacent edges touch or cross. */
bool cdsr_polygon_self_intersects(const cdsr_polygon_t *p);
/* Axis-aligned box of half-sizes (hx, hy) at pose, as a CCW polygon. */
void cdsr_polygon_box(cdsr_polygon_t *out, cdsr_pose2_t pose, double hx, double hy);
/* Every vertex moved from the local frame of pose into the world. */
void cdsr_polygon_transform(cdsr_polygon_t *out, const cdsr_polygon_t *local, cdsr_pose2_t pose);

/* True when the closed segments ab and cd share a point. */
bool cdsr_segments_intersect(cdsr_vec2_t a, cdsr_vec2_t b, cdsr_vec2_t c, cdsr_vec2_t d);
/* Distance from q to the closed segment ab. */
double cdsr_point_segment_dist(cdsr_vec2_t q, cdsr_vec2_t a, cdsr_vec2_t b);

#endif
