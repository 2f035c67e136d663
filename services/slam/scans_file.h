/* Reader of the datasets' NAME.scans.txt and NAME.gt.txt files (format in
 * their headers, ../shared/datasets/README.md), for the replay and bench.
 * Ownership: cdsr_slam_scans_read() allocates, cdsr_slam_scans_free() frees. */
#ifndef CDSR_SLAM_SCANS_FILE_H
#define CDSR_SLAM_SCANS_FILE_H

#include <stdio.h>

#include "slam.h"

#define CDSR_SLAM_FILE_MAX_SCANS 1000000

typedef struct {
    int64_t utime;
    cdsr_pose2_t odom;
    cdsr_slam_scan_t scan;   /* ranges point into the file's storage */
} cdsr_slam_file_scan_t;

typedef struct {
    cdsr_pose2_t sensor;     /* #SENSOR_POSE x y (yaw is already in the beam angles) */
    int n;
    cdsr_slam_file_scan_t *scans;
    float *ranges;
} cdsr_slam_scans_t;

typedef struct {
    int n;
    int64_t *utime;
    cdsr_pose2_t *pose;
} cdsr_slam_traj_t;

/* Returns 0, or -1 with "file:line: what" in err (a file without a scan
 * is an error). */
int cdsr_slam_scans_read(const char *path, cdsr_slam_scans_t *out, char *err, size_t errlen);
void cdsr_slam_scans_free(cdsr_slam_scans_t *s);
/* Writes s in the same format, after the '#' lines of header (may be NULL;
 * each of its lines should start with '#'). Returns 0, or -1 with a
 * message naming the file. */
int cdsr_slam_scans_write(const char *path, const cdsr_slam_scans_t *s, const char *header, char *err,
                          size_t errlen);
/* The same a scan at a time (a recorder that keeps nothing): the format
 * lines, then one line per scan (a range that is not finite as 0). */
void cdsr_slam_scans_write_header(FILE *f, cdsr_pose2_t sensor);
void cdsr_slam_scans_write_scan(FILE *f, int64_t utime, cdsr_pose2_t odom, const cdsr_slam_scan_t *scan);
/* Lines "utime x y theta"; '#' lines are comments. */
int cdsr_slam_traj_read(const char *path, cdsr_slam_traj_t *out, char *err, size_t errlen);
void cdsr_slam_traj_free(cdsr_slam_traj_t *t);

/* RMSE of the positions of est against gt after the rigid 2D motion that
 * fits est onto gt best (least squares); also the heading RMSE after it. */
/* The rigid motion T (a pose: gt = T (+) est) that fits est's positions onto
 * gt's best in least squares; 0, or -1 when n < 1. */
int cdsr_slam_align(const cdsr_pose2_t *est, const cdsr_pose2_t *gt, int n, cdsr_pose2_t *T);
int cdsr_slam_ate(const cdsr_pose2_t *est, const cdsr_pose2_t *gt, int n, double *rmse_m, double *rmse_rad);

#endif
