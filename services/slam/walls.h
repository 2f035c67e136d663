/* A check of a map's walls: pairs of segments that are one wall traced
 * twice (parallel, close, overlapping along their length). The replay and
 * the dataset test use it on the real sena loop, which has no ground truth.
 * Caller-owned memory only. */
#ifndef CDSR_SLAM_WALLS_H
#define CDSR_SLAM_WALLS_H

#include "slam.h"

/* Whether a and b, segments of different landmarks, face the same way
 * within max_angle [rad], each end of b lies within max_dist [m] of a's
 * line, and they overlap by more than min_overlap [m] along it. */
int cdsr_slam_wall_doubled(const cdsr_slam_segment_t *a, const cdsr_slam_segment_t *b, double max_dist,
                           double max_angle, double min_overlap);

/* The number of such pairs among segs[0..n-1]; the first max_out of them
 * are written to pairs (2 indices each) when pairs is not NULL. */
int cdsr_slam_walls_doubled(const cdsr_slam_segment_t *segs, int n, double max_dist, double max_angle,
                            double min_overlap, int *pairs, int max_out);

#endif
