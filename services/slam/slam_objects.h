/* Object fusion for cdsr_slam: detections moved into the map frame and
 * averaged per object. The caller owns the (fixed-size) table. */
#ifndef CDSR_SLAM_OBJECTS_H
#define CDSR_SLAM_OBJECTS_H

#include "slam.h"

typedef struct {
    int32_t rid;                 /* the recogniser's id at the first sighting */
    char object_id[CDSR_NAME_MAX];
    char type[CDSR_NAME_MAX];
    double sx, sy, sc, ss;       /* sums of x, y, cos, sin over sightings */
    int count;
    cdsr_polygon_t footprint;    /* object frame, from the latest sighting */
    cdsr_pose2_t pub_pose;       /* pose last counted as published */
    int published;
    int key;                     /* the latest keyframe at its latest sighting (-1: none yet) */
} cdsr_slam_object_t;

typedef struct {
    int n;
    cdsr_slam_object_t o[CDSR_SLAM_MAX_OBJECTS];
    int grew;                    /* an object was added since last published */
} cdsr_slam_objects_t;

/* The fused (mean) pose of one object. */
cdsr_pose2_t cdsr_slam_object_pose(const cdsr_slam_object_t *o);

/* Validates all n detections first (n in 0..CDSR_SLAM_MAX_DETECTIONS,
 * finite poses, 3..CDSR_MAP_FOOTPRINT_MAX finite footprint vertices, a
 * type), then fuses each: same type within assoc_dist of the fused pose,
 * nearest first, else a new object. Returns 0, or -1 with a message. */
int cdsr_slam_objects_fuse(cdsr_slam_objects_t *t, cdsr_pose2_t robot, const cdsr_slam_detection_t *d,
                           int n, double assoc_dist, int key, char *err, size_t errlen);

/* Re-anchors each object on its keyframe: its fused pose goes by
 * move[key] (keys outside 0..nmove-1 take the nearest), as the point map's
 * cells do (icp.h). Returns the farthest an object moved [m]. */
double cdsr_slam_objects_move(cdsr_slam_objects_t *t, const cdsr_pose2_t *move, int nmove);

int cdsr_slam_objects_changed(const cdsr_slam_objects_t *t, double dist);
void cdsr_slam_objects_mark_published(cdsr_slam_objects_t *t);

/* Writes the objects into map (footprints in the map frame). Returns 0, or
 * -1 when there are more than CDSR_MAP_MAX_OBJECTS. */
int cdsr_slam_objects_export(const cdsr_slam_objects_t *t, cdsr_map_t *map);

/* The objects of a SLAM instance (read-only), e.g. for their recogniser ids. */
const cdsr_slam_objects_t *cdsr_slam_objects(const cdsr_slam_t *s);

#endif
