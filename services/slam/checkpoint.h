/* The SLAM's checkpoint: a journal of every input cdsr_slam_process() and
 * cdsr_slam_detections() were given, appended record by record. The SLAM is
 * deterministic, so replaying the journal into a new instance rebuilds the
 * very state (map, pose, covariance) the killed process had: a restart
 * answers exactly as an uninterrupted run would have up to the kill.
 *
 * Atomic: each record is one write() framed by a magic, its length and a
 * CRC-32 of its bytes; a kill -9 at any moment leaves a valid prefix, and
 * opening cuts a torn last record off. No LCM here.
 * Ownership: the journal is the caller's, ended by cdsr_slam_checkpoint_close(). */
#ifndef CDSR_SLAM_CHECKPOINT_H
#define CDSR_SLAM_CHECKPOINT_H

#include <stddef.h>
#include <stdint.h>

#include "slam.h"

typedef struct cdsr_slam_checkpoint cdsr_slam_checkpoint_t;

typedef struct {
    int64_t scans, detection_frames; /* records replayed */
    int64_t torn_bytes;              /* bytes of a torn last record cut off */
    int64_t last_utime;              /* of the last record, 0 when none */
} cdsr_slam_checkpoint_stats_t;

/* Called after every record read, with the counts replayed so far: a replay
 * of a whole tour takes tens of seconds, in which the caller keeps its
 * heartbeat going. A non-zero return stops the replay (the open fails,
 * the journal untouched). */
typedef int (*cdsr_slam_checkpoint_progress_fn)(void *user, const cdsr_slam_checkpoint_stats_t *so_far);

/* Opens (or creates) the journal at path and replays what it holds into
 * slam, which must be new. A journal of another build's record layout, or
 * a record that fails its CRC before the end, is an error: NULL, with
 * "path: why" in err. stats and progress may be NULL. */
cdsr_slam_checkpoint_t *cdsr_slam_checkpoint_open(const char *path, cdsr_slam_t *slam,
                                                  cdsr_slam_checkpoint_stats_t *stats,
                                                  cdsr_slam_checkpoint_progress_fn progress, void *user, char *err,
                                                  size_t errlen);

/* Appends one scan and the odometry it is processed with, or one frame of
 * n (<= CDSR_SLAM_MAX_DETECTIONS) detections. Call before handing them to
 * the SLAM. Returns 0, or -1 with a message in err (the journal then stops
 * growing: a later restart resumes from what was written). */
int cdsr_slam_checkpoint_scan(cdsr_slam_checkpoint_t *c, const cdsr_slam_scan_t *scan, cdsr_pose2_t odom,
                              char *err, size_t errlen);
int cdsr_slam_checkpoint_detections(cdsr_slam_checkpoint_t *c, const cdsr_slam_detection_t *d, int n,
                                    char *err, size_t errlen);

void cdsr_slam_checkpoint_close(cdsr_slam_checkpoint_t *c);

#endif
