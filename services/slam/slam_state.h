/* The state of a cdsr_slam_t, shared by services/slam/slam.c (the
 * per-scan loop: predict, associate, update, add, merge, extents) and
 * services/slam/slam_keyframes.c (the keyframes' pose graph beside the
 * filter, its optimisation's thread and the map's re-anchoring). Not part
 * of the interface: slam.h is. cdsr_slam_new() allocates it and its parts
 * (ekf, icp, graph, key_pose, key_utime), and cdsr_slam_free() frees them,
 * after joining an optimisation's thread still running. */
#ifndef CDSR_SLAM_STATE_H
#define CDSR_SLAM_STATE_H

#include "slam.h"
#include "ekf.h"
#include "icp.h"
#include "graph.h"
#include "slam_objects.h"

#include <pthread.h>

/* An observed piece of a landmark's line, kept as two map-frame points so
 * it can be projected again on the line as the estimate moves. */
typedef struct {
    cdsr_vec2_t a, b;
} piece_t;

typedef struct {
    int npieces;
    piece_t pieces[CDSR_SLAM_MAX_EXTENTS];
    int observations;
    int key;                 /* the latest keyframe when it was last seen: the one it is re-anchored on */
    /* The span last counted as published, for map_version. */
    cdsr_vec2_t pub_a, pub_b;
    int pub_npieces;
} landmark_t;

/* One optimisation of the pose graph, on its own thread: a copy of the
 * graph as it was when it started (the SLAM's own goes on growing), applied
 * once the SLAM has processed apply_at scans. */
typedef struct {
    int pending;             /* started and not yet applied */
    int threaded;            /* thread is to be joined */
    pthread_t thread;
    cdsr_slam_graph_t *g;    /* the copy, optimised in place */
    int64_t apply_at;
    int rc;                  /* of cdsr_slam_graph_optimize() */
    cdsr_slam_graph_result_t res;
    double cpu_ms;
    char err[160];
} cdsr_slam_graph_job_t;

struct cdsr_slam {
    cdsr_slam_params_t p;
    cdsr_pose2_t sensor;
    cdsr_slam_ekf_t *ekf;
    cdsr_slam_icp_t *icp;
    cdsr_pose2_t last_key;
    int have_key;
    double icp_xy[2 * CDSR_SLAM_MAX_BEAMS], icp_nxy[2 * CDSR_SLAM_MAX_BEAMS];
    /* The last scan match (match_scan() in slam.c), for the loop test at a keyframe. */
    int match_ok;
    cdsr_pose2_t match_pose;
    double match_R[9];
    /* The pose graph: node k is keyframe k of the point map, put in at
     * key_pose[k] (the cells it laid down are where that pose put them). */
    cdsr_slam_graph_t *graph;
    cdsr_pose2_t *key_pose;
    int64_t *key_utime;
    int nkeys, last_loop_key, loops, graph_dirty;
    cdsr_slam_graph_job_t job;
    cdsr_slam_graph_result_t last_res;
    int64_t nscans;          /* processed, the clock an optimisation is applied by */
    int started;
    cdsr_pose2_t last_odom;
    int64_t last_utime;
    landmark_t lm[CDSR_SLAM_MAX_LANDMARKS];
    cdsr_slam_objects_t objects;
    cdsr_slam_stats_t stats;
    uint64_t version;
    int pub_nlandmarks;
};

/* b expressed in the frame of a (slam.c). */
cdsr_pose2_t cdsr_slam_between(cdsr_pose2_t a, cdsr_pose2_t b);
/* The motion model's covariance Q (3x3, row-major) for the odometry step u
 * (slam.c). */
void cdsr_slam_motion_noise(const cdsr_slam_params_t *p, cdsr_pose2_t u, double Q[9]);

/* Keyframe k just went into the point map at pose: its node, its odometry
 * edge, and a loop edge when this scan's match closes one
 * (slam_keyframes.c). */
void cdsr_slam_keyframe_add(cdsr_slam_t *s, cdsr_pose2_t pose, int64_t utime, int npts);

/* At the start of each scan: applies the optimisation under way once its
 * scan has come, waiting for its thread if need be (slam_keyframes.c). */
void cdsr_slam_graph_poll(cdsr_slam_t *s);

/* Waits for an optimisation under way and frees it unapplied (slam_keyframes.c). */
void cdsr_slam_graph_job_drop(cdsr_slam_t *s);

/* Landmark i's observed pieces moved by mv, a rigid motion of the map (its
 * line moves in the EKF, cdsr_slam_ekf_move); returns the farthest a piece
 * end moved (slam.c). */
double cdsr_slam_landmark_pieces_move(cdsr_slam_t *s, int i, cdsr_pose2_t mv);

#endif
