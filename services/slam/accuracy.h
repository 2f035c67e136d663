/* The accuracy of a SLAM run on a simulated tour, against the world's truth:
 * the trajectory error of the estimate and of raw odometry, the distance of
 * the map's segment ends to the true walls and object sides, and the object
 * position error. cdsr-slam-eval computes it from a log of a live run or
 * from a run of the libraries in one process. No LCM in here. */
#ifndef CDSR_SLAM_ACCURACY_H
#define CDSR_SLAM_ACCURACY_H

#include <stdio.h>

#include "geom.h"
#include "map.h"

typedef struct {
    int poses;
    double ate_m, ate_rad;        /* estimate: RMSE after the best rigid fit onto the truth */
    double unaligned_m;           /* ... and without that fit */
    double odom_ate_m, odom_ate_rad, odom_unaligned_m;
    int segments;
    double endpoint_rms_m, endpoint_max_m;
    int objects, true_objects;    /* in the map, in the world */
    int seen_objects;             /* the world's objects the recogniser reported; -1 unknown (the caller's) */
    double object_rms_m, object_max_m;  /* over the mapped objects found in the world by id */
} cdsr_slam_accuracy_t;

/* est, truth and odom hold the same n >= 1 instants. The map (may be NULL:
 * no map figures) is moved into the world frame by the trajectory's fit
 * before it is compared with truth_map. With segment_log, each segment end
 * and its error, and each true object missing from the map, is written
 * there as a '# ' line. Returns 0, or -1 when
 * n < 1. */
int cdsr_slam_accuracy(const cdsr_pose2_t *est, const cdsr_pose2_t *truth, const cdsr_pose2_t *odom, int n,
                       const cdsr_map_t *map, const cdsr_map_t *truth_map, FILE *segment_log,
                       cdsr_slam_accuracy_t *out);

/* "name value unit" lines, the names cdsr-slam-eval documents. */
void cdsr_slam_accuracy_print(FILE *f, const cdsr_slam_accuracy_t *a, int with_map);

#endif
