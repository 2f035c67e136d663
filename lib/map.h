/* A metric map as cdsr-slam builds it and cdsr-qsr reads it: line segments
 * (walls, flat objects) and placed objects, in one frame. It is the seam
 * between SLAM and QSR, and cdsr_map_from_world() makes one from a world's
 * true geometry so QSR can run without a robot.
 *
 * Ownership: the caller owns a map; cdsr_map_new() allocates an empty one
 * with the bounds below, cdsr_map_free() releases it. */
#ifndef CDSR_MAP_H
#define CDSR_MAP_H

#include "geom.h"
#include "world.h"

#define CDSR_MAP_MAX_SEGMENTS 4096
#define CDSR_MAP_MAX_OBJECTS 1024
#define CDSR_MAP_FOOTPRINT_MAX 64     /* vertices of a placed footprint */

typedef struct {
    char id[CDSR_NAME_MAX];           /* entity name, e.g. "Desk3" */
    char type[CDSR_NAME_MAX];
    cdsr_pose2_t pose;
    cdsr_polygon_t footprint;         /* map frame */
    int observations;
} cdsr_map_object_t;

typedef struct {
    int nsegments;
    cdsr_segment_t segments[CDSR_MAP_MAX_SEGMENTS];
    int nobjects;
    cdsr_map_object_t objects[CDSR_MAP_MAX_OBJECTS];
} cdsr_map_t;

cdsr_map_t *cdsr_map_new(void);
void cdsr_map_free(cdsr_map_t *map);
/* Walls and laser-visible object sides become segments; every object is
 * placed with its true pose and footprint. Returns 0, or -1 when the world
 * exceeds a map bound. */
int cdsr_map_from_world(cdsr_map_t *map, const cdsr_world_t *world);

#endif
