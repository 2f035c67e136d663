/* The only door to Box2D 2.4: a static world of segments (walls and the
 * sides of laser-visible objects), one kinematic circle for the robot, and
 * the queries the simulator needs. Implemented in b2.cpp; no C++ type
 * crosses this header. Box2D computes in float, so results are good to
 * about a micrometre in a room tens of metres across.
 *
 * Ownership: cdsr_b2_create() returns a world freed with cdsr_b2_free(). */
#ifndef CDSR_SIM_B2_H
#define CDSR_SIM_B2_H

#include <stdbool.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Fixture tags: >= 0 is an object index; these two are the rest. */
#define CDSR_B2_TAG_WALL (-1)
#define CDSR_B2_TAG_ROBOT (-2)
#define CDSR_B2_TAG_NONE (-3)   /* "ignore nothing" in the queries below */

typedef struct cdsr_b2 cdsr_b2_t;

/* NULL when out of memory. */
cdsr_b2_t *cdsr_b2_create(void);
void cdsr_b2_free(cdsr_b2_t *b);

/* A two-sided static segment. Returns false (and adds nothing) when the
 * segment is shorter than Box2D's linear slop (5 mm). */
bool cdsr_b2_add_segment(cdsr_b2_t *b, double ax, double ay, double bx, double by, int tag);
/* The robot: a circle of radius r, moved by cdsr_b2_set_robot(). Rays that
 * start inside it (the laser's) never hit it. Returns false on a second call. */
bool cdsr_b2_add_robot(cdsr_b2_t *b, double radius);
void cdsr_b2_set_robot(cdsr_b2_t *b, double x, double y, double theta);
int cdsr_b2_segment_count(const cdsr_b2_t *b);

/* The closest hit on (x1,y1)->(x2,y2) of a fixture whose tag is not
 * ignore_tag (nor the robot's). True on a hit, with *fraction in [0,1] of
 * the way along and *tag the fixture's tag (either may be NULL). */
bool cdsr_b2_raycast(const cdsr_b2_t *b, double x1, double y1, double x2, double y2,
                     int ignore_tag, double *fraction, int *tag);

/* A fan of n rays from (x, y): ray i has direction (dirs[2i], dirs[2i+1]),
 * a unit vector, and length range. out[i] is the distance to the closest
 * hit, or range when nothing is hit. The laser's inner loop. */
void cdsr_b2_fan(const cdsr_b2_t *b, double x, double y, const double *dirs, int n,
                 double range, float *out);

/* True when a circle of radius r at (x, y) touches any fixture but the robot. */
bool cdsr_b2_circle_overlaps(const cdsr_b2_t *b, double x, double y, double r);

/* For the benchmark only: n rays given by their end points (rays[4i..4i+3] =
 * x1 y1 x2 y2) cast by the plainest closest-hit loop over b2World::RayCast,
 * no filtering, no conversion; out[i] the hit fraction, 1 for none. */
void cdsr_b2_bench_raw_rays(const cdsr_b2_t *b, const float *rays, int n, float *out);

#ifdef __cplusplus
}
#endif

#endif
