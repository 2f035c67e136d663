/* Where the evaluation's maps come from, and the cases made of them.
 *
 *   truth     the world's true geometry (lib/map.h cdsr_map_from_world)
 *   pipeline  what the full pipeline builds on the room's tour: cdsr_sim
 *             drives the tour, every frame's scan and odometry go to
 *             cdsr_slam, and every camera frame's detections are fused at the
 *             pose SLAM has after that scan, the order in which cdsr-slam
 *             handles one frame's LASER, ODOMETRY and DETECTIONS; the map
 *             is exported when the tour is done.
 * Both then go through cdsr_qsr_extract twice:
 *   target case  perception only, the options cdsr-qsr runs with live (no
 *                --world): nothing of the world file (groups, names,
 *                regions, annotations) reaches the case a room is asked
 *                about, so the evaluation scores what a user gets;
 *   base case    with the world's room entity and group names
 *                (cdsr_qsr_options_from_world), so the regions taught on
 *                the world's groups keep their anchors when the room
 *                teaches (cdsr-library builds the shipped library so).
 *
 * Ownership: maps and cases are the caller's (cdsr_map_new/_free,
 * cdsr_case_init/_clear). */
#ifndef CDSR_EVAL_SOURCE_H
#define CDSR_EVAL_SOURCE_H

#include <stddef.h>
#include <stdint.h>

#include "case.h"
#include "map.h"
#include "world.h"

typedef enum {
    CDSR_EVAL_SOURCE_TRUTH = 0,
    CDSR_EVAL_SOURCE_PIPELINE = 1,
} cdsr_eval_source_t;

/* "truth", "pipeline"; parse returns -1 for anything else. */
const char *cdsr_eval_source_name(cdsr_eval_source_t s);
int cdsr_eval_source_parse(const char *name, cdsr_eval_source_t *out);

/* Called now and then during a pipeline run with the tour's progress (0..1). */
typedef void (*cdsr_eval_progress_fn)(void *user, double progress);
/* Called after every frame with its sim time, the true pose, the odometry,
 * the pose SLAM has after the scan and the frame's detections (n may be 0):
 * cdsr-slam-eval's tracks. */
struct cdsr_slam_detection;
typedef void (*cdsr_eval_frame_fn)(void *user, int64_t utime, cdsr_pose2_t truth, cdsr_pose2_t odom,
                                   cdsr_pose2_t estimate, const struct cdsr_slam_detection *d, int n);

/* Called before SLAM takes each scan, with the odometry and the true pose
 * (the sensor at the robot's origin): what a scans file records. */
struct cdsr_slam_scan;
typedef void (*cdsr_eval_scan_fn)(void *user, const struct cdsr_slam_scan *scan, cdsr_pose2_t odom,
                                  cdsr_pose2_t truth);

typedef struct {
    uint64_t seed;                 /* the simulator's seed; 1 */
    int64_t max_ticks;             /* a tour longer than this is an error; 400000 (10000 s at 40 Hz) */
    int64_t until_us;              /* stop after the frame at this sim time (0: the whole tour); for
                                      comparing with the last map a cdsr-slam process published */
    cdsr_eval_progress_fn progress;/* may be NULL */
    cdsr_eval_frame_fn on_frame;   /* may be NULL */
    cdsr_eval_scan_fn on_scan;     /* may be NULL */
    void *user;
    const struct cdsr_slam_params *slam_params; /* NULL: the defaults */
    /* The simulator's noise, for measuring SLAM on noisier rooms (< 0: the
     * sim's default): laser range sd [m] and dropout probability, and a
     * factor on the four odometry noise terms. -1 each. */
    double laser_sigma, laser_dropout, odom_noise;
} cdsr_eval_pipeline_options_t;

void cdsr_eval_pipeline_options_default(cdsr_eval_pipeline_options_t *o);

typedef struct {
    int64_t ticks;                 /* frames simulated */
    int64_t detections;            /* detections fused */
    int nsegments, nobjects;       /* in the exported map */
    int world_objects;             /* objects in the world, for comparison */
    double sim_seconds;            /* simulated tour time */
} cdsr_eval_pipeline_stats_t;

/* Runs sim -> SLAM on world's tour into map (cleared first). A world with
 * no tour is an error. Returns 0, or -1 with err. stats may be NULL. */
int cdsr_eval_pipeline_map(const cdsr_world_t *world, const cdsr_eval_pipeline_options_t *o, cdsr_map_t *map,
                           cdsr_eval_pipeline_stats_t *stats, char *err, size_t errlen);

/* The map of world from source (pipeline options may be NULL: defaults). */
int cdsr_eval_map(const cdsr_world_t *world, cdsr_eval_source_t source, const cdsr_eval_pipeline_options_t *po,
                  cdsr_map_t *map, char *err, size_t errlen);

/* The base case: QSR of map with world's names and groups into out
 * (initialised here). Returns 0 or -1 with err; out is then empty but
 * initialised. */
int cdsr_eval_case_of_map(const cdsr_world_t *world, const cdsr_map_t *map, cdsr_case_t *out, char *err,
                          size_t errlen);
/* The target case: QSR of map alone, as cdsr-qsr publishes it for that
 * MAP (cdsr_qsr_options_default). path only names the room in err. */
int cdsr_eval_target_case_of_map(const char *path, const cdsr_map_t *map, cdsr_case_t *out, char *err,
                                 size_t errlen);

#endif
