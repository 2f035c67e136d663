/* Scan-to-map matching for cdsr_slam: a point map (one point and normal per
 * grid cell, from keyframe scans) and point-to-line ICP of a scan against
 * it. Its result is a pose measurement for the EKF: the lines alone are few
 * and short in open or curved places, where the points still constrain the
 * pose. Ownership: cdsr_slam_icp_new() allocates, _free() releases. */
#ifndef CDSR_SLAM_ICP_H
#define CDSR_SLAM_ICP_H

#include "slam.h"

#define CDSR_SLAM_ICP_MAX_POINTS (1 << 18)  /* map points; more are not stored */

typedef struct cdsr_slam_icp cdsr_slam_icp_t;

cdsr_slam_icp_t *cdsr_slam_icp_new(double cell);
void cdsr_slam_icp_free(cdsr_slam_icp_t *m);
int cdsr_slam_icp_npoints(const cdsr_slam_icp_t *m);
/* Keyframes put in so far (the k-th inserted is keyframe k). */
int cdsr_slam_icp_nkeys(const cdsr_slam_icp_t *m);

/* keys > 0: every point a keyframe puts in a cell is summed there, while
 * the cell is at most keys keyframes older than it, and the cell's point is
 * the mean and its normal that of its 3x3 neighbourhood's points, so that
 * noise averages out; later keyframes leave the cell as it was. keys = 0
 * (the default): a cell keeps the first point put in it. */
void cdsr_slam_icp_accumulate(cdsr_slam_icp_t *m, int keys);

/* The valid returns of scan in the robot frame (at most CDSR_SLAM_MAX_BEAMS),
 * with each point's normal from its neighbours; returns how many, or -1
 * when there is no memory for its 64 KB of working storage. */
int cdsr_slam_icp_points(const cdsr_slam_params_t *p, const cdsr_slam_scan_t *scan, cdsr_pose2_t sensor,
                         double *xy, double *nxy);

/* Adds the points (robot frame) seen from pose, whose covariance is
 * pose_cov, to cells still empty. Returns 0, or -1 when memory ran out
 * (nothing is added then). */
int cdsr_slam_icp_insert(cdsr_slam_icp_t *m, cdsr_pose2_t pose, const double pose_cov[9], const double *xy,
                         const double *nxy, int n);

/* Re-anchors the map on moved keyframes: every cell's point, normal and
 * sums go by move[key] (a point p to R(theta) p + (x, y)) of the keyframe
 * that laid it down (keys past nmove take the last), into the cell where
 * it then lies, or when an earlier one took that, the nearest free one
 * around it; with none free it is dropped. Returns how many were. */
int cdsr_slam_icp_move(cdsr_slam_icp_t *m, const cdsr_pose2_t *move, int nmove);
/* Aligns the points from the initial guess; writes the pose and its 3x3
 * covariance: the fit's, plus (icp_map_cov) the mean covariance of the
 * keyframes whose points it matched. Returns 0, or -1 when too few points
 * matched. */
int cdsr_slam_icp_align(const cdsr_slam_icp_t *m, const cdsr_slam_params_t *p, cdsr_pose2_t guess,
                        const double *xy, int n, cdsr_pose2_t *out, double cov[9]);

/* How many of the points (every stride-th, as _align() takes them) lie
 * within tol of the line of their nearest map cell (the 3x3 cells around)
 * at pose: the score by which the results of several starting guesses
 * are compared (a wrong local minimum leaves many points off). */
int cdsr_slam_icp_inliers(const cdsr_slam_icp_t *m, const cdsr_slam_params_t *p, cdsr_pose2_t pose,
                          const double *xy, int n, double tol);
/* Of the points within tol of their nearest cell's line at pose, how many
 * matched cells a keyframe before `before` laid down; *median_key gets
 * the median of those keyframes (-1 when none): where a scan matched the
 * map laid down long before, a loop closed. */
int cdsr_slam_icp_old_matches(const cdsr_slam_icp_t *m, const cdsr_slam_params_t *p, cdsr_pose2_t pose,
                              const double *xy, int n, double tol, int before, int *median_key);
/* The robust std. dev. (1.4826 MAD) of those points' distances at pose;
 * 0 when none has a cell near. */
double cdsr_slam_icp_residual_sigma(const cdsr_slam_icp_t *m, const cdsr_slam_params_t *p, cdsr_pose2_t pose,
                                    const double *xy, int n);

#endif
