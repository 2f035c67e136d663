/* cdsr_slam: line-feature SLAM with recognised objects placed in the map.
 * No LCM in here: main.c decodes messages and calls these functions, and the
 * replay and benchmark programs call them on recorded scans.
 *
 * Pipeline per scan:
 *  1. Line extraction (lines.c): split-and-merge (iterative end-point fit) on
 *     clusters of consecutive returns, then a weighted total-least-squares
 *     fit of each segment in Hessian normal form rho = x cos(a) + y sin(a)
 *     with its 2x2 covariance from the range/bearing noise.
 *  2. EKF prediction with the odometry increment as the motion model, then
 *     an EKF update with a pose measurement from scan-to-map matching
 *     (icp.h: point-to-line ICP of the scan's points against a grid of
 *     points from earlier keyframes, covariance from its Hessian plus part
 *     of the covariance those keyframes' poses had: the match is relative to
 *     a map that drifted with them, and a filter that took it as exact
 *     would grow too sure to close a loop). Lines
 *     alone are too few and too biased where walls are short, curved or,
 *     in a grid-based simulator, stair-stepped; the points constrain the
 *     pose there, and the lines still carry the map (icp_enable = 0 turns
 *     the matching off).
 *  3. Data association by Mahalanobis gating (chi-square, 2 dof) against the
 *     line landmarks, with a check that the observed piece lies near the
 *     landmark's observed extent; one batch EKF update with every match;
 *     unmatched reliable lines become new landmarks; landmarks that have
 *     become the same line (chi-square on their difference, extents close)
 *     are merged.
 *  4. Each landmark keeps the intervals of its line actually observed; the
 *     map's segments are those intervals, with collinear overlapping pieces
 *     joined into long walls.
 *  5. Detections (robot frame) are moved into the map frame with the current
 *     pose and fused with an object of the same type nearby, or added.
 *
 * Why an EKF rather than a pose graph: the maps here are rooms and a floor
 * of corridors, tens to a few hundred lines, so the full covariance is small
 * (state <= 3 + 2 * CDSR_SLAM_MAX_LANDMARKS) and one batch update per scan
 * stays well under a millisecond; it gives the pose and landmark covariances
 * the gating needs at every scan without a separate marginalisation step,
 * and it is a simple, incremental, deterministic function of its inputs.
 * The cost grows with the square of the number of landmarks, which is why
 * the number of landmarks is bounded. A keyframe pose graph (graph.h) is
 * kept beside the filter: each keyframe a node, loop edges where a
 * keyframe's scan matches the cells laid down long before (and the filter
 * took that match). When a loop closes, a copy of the graph is optimised
 * on a thread of its own, and graph_apply_scans scans later the map is
 * re-anchored on the result: each line, object and point-map cell moved as
 * the keyframe it was last seen from (or laid down by) moved, the pose and
 * its covariance as the newest keyframe did (slam_keyframes.c).
 *
 * Determinism: every function is a pure function of its inputs (no
 * randomness; a clock only in the stats' timings): the pose graph's thread is joined at a fixed scan, not
 * when it happens to finish, so a replay gives the same map to the bit.
 *
 * Ownership: cdsr_slam_new() allocates a cdsr_slam_t, cdsr_slam_free()
 * releases it; every other function writes into caller-owned memory. */
#ifndef CDSR_SLAM_H
#define CDSR_SLAM_H

#include <stddef.h>
#include <stdint.h>

#include "geom.h"
#include "map.h"

#define CDSR_SLAM_MAX_BEAMS 4096        /* beams in one scan */
#define CDSR_SLAM_MAX_LINES 256         /* lines extracted from one scan */
#define CDSR_SLAM_MAX_LANDMARKS 400     /* line landmarks in the state */
#define CDSR_SLAM_MAX_EXTENTS 16        /* observed intervals per landmark */
#define CDSR_SLAM_MAX_DETECTIONS 256    /* detections in one message */
#define CDSR_SLAM_MAX_OBJECTS CDSR_MAP_MAX_OBJECTS
#define CDSR_SLAM_MAX_KEYFRAMES 20000   /* pose graph nodes; later keyframes are not in it */

/* The parameters, each with its default. The motion model's heading terms,
 * icp_cov_scale, icp_map_cov and new_chi2 were chosen together by a random
 * search (160 settings) scored on the recorded data: the ATE on
 * ../shared/datasets/simul and the number of doubled walls in the map of the
 * real sena loop, each the median over five small (+-7 %) perturbations of
 * the setting, because a single run changes in steps with the parameters
 * (an association or a gate decision flips). The simulated rooms were the
 * check (cdsr-slam-eval --run). new_chi2 is high because a line near a
 * landmark but outside its gate is far more often that wall seen from a
 * slightly drifted pose, which would double it, than a second wall
 * parallel within a few centimetres; such lines are dropped, not added.
 * The scan matching's icp_cell, icp_stride, icp_cov_scale, icp_loss,
 * icp_scale_mad and icp_accum_keys were chosen afterwards on simul and the
 * logs cdsr-slam-noise derives from it (levels 1, 3, 10): a map whose cells
 * average their points and a loss whose scale follows the residuals keep
 * the pose where the ranges are 10 cm noisy and the lines are gone. */
typedef struct cdsr_slam_params {
    /* Line extraction. */
    double range_min;        /* returns below this are invalid [m], 0.05 */
    double range_use_max;    /* returns beyond this are not matched [m], 30 */
    double line_range_max;   /* ... nor make lines [m], 30 */
    double max_gap;          /* a cluster breaks where neighbours are farther apart [m], 0.3 */
    double gap_factor;       /* ... or more than this times the beam spacing at that range, 4 */
    double split_dist;       /* split where a point is farther from the chord [m], 0.06 */
    int min_points;          /* fewest points in a line, 8 */
    double min_length;       /* shortest line [m], 0.4 */
    double range_sigma;      /* range noise [m], 0.01 */
    double bearing_sigma;    /* bearing noise [rad], 0.0005 */
    double line_sigma_rho_min;   /* added to every line's rho std. dev. [m], 0.03 */
    double line_sigma_alpha_min; /* ... and alpha std. dev. [rad], 0.015 */
    double bow_sigmas;       /* a line is curved, and dropped, when its middle third's mean */
    double bow_min;          /* residual differs from its ends' by this many std. devs., 2, and metres, 0.005 */
    /* Motion model: std. dev. of each odometry increment. */
    double odo_sigma_xy_per_m;   /* translation noise per metre moved, 0.1 */
    double odo_sigma_th_per_rad; /* heading noise per radian turned, 0.08 */
    double odo_sigma_th_per_m;   /* heading noise per metre moved [rad/m], 0.03 */
    double odo_sigma_xy_min;     /* per step floor [m], 0.005 */
    double odo_sigma_th_min;     /* per step floor [rad], 0.003 */
    double odo_var_th_per_rad;   /* ... plus a random walk: heading variance per radian turned [rad^2/rad], 0.0015 */
    /* Association and landmarks. */
    double gate_max_dalpha;  /* landmarks farther than this in angle are not tested [rad], 0.35 */
    double gate_max_drho;    /* ... or in rho [m], 2.0 */
    int max_updates;         /* matched lines in one update, most points first, 10 */
    double gate_chi2;        /* match when d^2 is below this (99 %, 2 dof), 9.21 */
    double new_chi2;         /* a new landmark only when every d^2 exceeds this, 280 */
    double assoc_max_gap;    /* observed piece at most this far beyond the landmark's extent [m], 1.5 */
    int new_min_points;      /* a new landmark needs this many points, 12 */
    double new_min_length;   /* ... and this length [m], 1.0 */
    double merge_chi2;       /* landmarks merge when their difference's d^2 is below this, 9.21 */
    double merge_dist;       /* ... or when j's pieces lie this close to i's line [m], 0.05 */
    double merge_dalpha;     /* ... and their directions differ less than this [rad], 0.03 */
    double extent_shrink;    /* each observed piece is taken in by this at both ends [m], 0.05 */
    double extent_join_gap;  /* collinear pieces closer than this join [m], 0.4 */
    double extent_max_offset;/* a matched piece farther off the line does not extend it [m], 0.12 */
    /* Scan-to-map matching (icp.h): a pose measurement from the points. */
    int icp_enable;          /* 1 */
    double icp_cell;         /* point map cell [m], 0.2 */
    double icp_normal_radius;/* neighbours for a point's normal [m], 0.3 */
    int icp_normal_beams;    /* ... at most this many beams either side, 4 */
    int icp_max_iter;        /* 10 */
    int icp_stride;          /* use every n-th point, 1 */
    int icp_max_points;      /* ... or fewer, so that at most this many are used (0: all), 400 */
    int icp_search_cells;    /* first iterations look this many cells around a point, 2 */
    double icp_huber;        /* residual where the weight starts falling [m], 0.05 */
    int icp_loss;            /* robust loss: 0 Huber, 1 Cauchy (scale icp_huber), 1 */
    double icp_scale_mad;    /* the loss's scale is at least this times the residuals' robust
                              * std. dev. (1.4826 MAD) of the last iteration; 0: fixed, 2 */
    int icp_min_points;      /* fewest matched points for a measurement, 40 */
    double icp_sigma_min;    /* floor of the residual std. dev. [m], 0.01 */
    double icp_cov_scale;    /* covariance inflation for correlated points, 20 */
    double icp_gate_chi2;    /* measurement refused beyond this d^2 (3 dof), 30 */
    double icp_map_cov;      /* weight of the matched keyframes' pose covariance added (icp.h), 0.5 */
    int icp_accum_keys;      /* map cells average points over this many keyframes (icp.h), 30 */
    double icp_seed_sigmas;  /* the match also starts from the guess turned by -+ this many
                              * predicted heading std. devs., and the start whose result fits
                              * most points wins (0: the guess only), 3 */
    double icp_key_dist;     /* points join the map after this much motion [m], 0.3 */
    double icp_key_angle;    /* ... or turn [rad], 0.15; from a pose the scan match confirmed, or one
                                certain to within icp_cell where the points are (key_deferred) */
    /* The keyframe pose graph (graph.h): every keyframe a node, odometry
     * between consecutive ones an edge, and a loop edge where a keyframe's
     * scan matched cells laid down by keyframes long before; optimised on
     * its own thread when a loop closes, and the map (lines, objects, the
     * point map, the pose) re-anchored on the optimised keyframes. */
    int graph_enable;        /* 1 */
    int graph_loop_keys;     /* a loop needs cells from keyframes at least this many before, 100 */
    double graph_loop_frac;  /* ... matching at least this share of the scan's points, 0.3 */
    int graph_loop_every;    /* keyframes from one loop edge to the next, 10 */
    int graph_apply_scans;   /* the optimisation is applied this many scans after it started
                              * (waiting for it then if need be), so the map is the same however
                              * fast the machine is; 0: at once, on the calling thread; 40 */
    /* Objects. */
    double object_assoc_dist;/* same type within this distance is the same object [m], 0.3 */
    /* Publishing: the map counts as changed when a landmark or object is
     * added or removed or a segment end moved more than this [m], 0.05. */
    double map_change_dist;
} cdsr_slam_params_t;

/* One scan, beams in the sensor frame: beam i at angle_min + i * angle_step. */
typedef struct cdsr_slam_scan {
    int64_t utime;
    int nranges;             /* 1..CDSR_SLAM_MAX_BEAMS */
    const float *ranges;     /* metres; <= range_min or >= range_max: no return */
    double angle_min, angle_step, range_max;
} cdsr_slam_scan_t;

/* One extracted line, in the robot frame. */
typedef struct {
    double rho, alpha;       /* rho >= 0, alpha in (-pi, pi] */
    double cov[4];           /* (rho, alpha) row-major */
    cdsr_vec2_t a, b;        /* first and last point projected on the line */
    int npoints;
    int first, last;         /* beam indices */
} cdsr_slam_line_t;

/* One detection, as cdsr_detection_t carries it. */
typedef struct cdsr_slam_detection {
    int32_t id;
    char object_id[CDSR_NAME_MAX];
    char type[CDSR_NAME_MAX];
    cdsr_pose2_t pose;       /* robot frame */
    cdsr_polygon_t footprint;/* object frame, 3..CDSR_MAP_FOOTPRINT_MAX vertices */
} cdsr_slam_detection_t;

/* One published segment with its line's parameters (map frame). */
typedef struct {
    cdsr_segment_t seg;
    double rho, alpha, cov[4];
    int observations;
} cdsr_slam_segment_t;

/* What the last call to cdsr_slam_process() did. */
typedef struct {
    int lines;               /* extracted */
    int matched;             /* associated with a landmark */
    int added;               /* became new landmarks */
    int rejected;            /* neither (ambiguous, or too short to start one) */
    int ambiguous;           /* ... of which a landmark was near but outside the gate */
    double d2_sum;           /* sum of the matched lines' squared Mahalanobis distances */
    int merged;              /* landmark pairs merged */
    int icp;                 /* 1 when the scan-to-map pose measurement was applied */
    int icp_seeded;          /* 1 when the match also started from turned guesses (icp_seed_sigmas) */
    int key_deferred;        /* 1 when a keyframe was due but its pose unconfirmed: the scan match did not
                                take and the pose is uncertain by more than icp_cell where its points are */
    int loop_closed;         /* 1 when a loop edge was added to the pose graph */
    /* On the scan where an optimised pose graph re-anchored the map: */
    int graph_applied;       /* 1 */
    int graph_keyframes;     /* keyframes it optimised */
    double graph_cpu_ms;     /* the optimisation's CPU time (its own thread's) */
    double graph_wait_ms;    /* how long this scan waited for it (0 when it was done) */
    double graph_moved_m;    /* the farthest a line end, object or the pose moved */
} cdsr_slam_stats_t;

typedef struct cdsr_slam cdsr_slam_t;

void cdsr_slam_params_default(cdsr_slam_params_t *p);
/* Sets the parameter of that field name (e.g. "split_dist"); returns 0, or
 * -1 for an unknown name, a non-finite value or a fraction for an int. */
int cdsr_slam_params_set(cdsr_slam_params_t *p, const char *name, double value);
/* The settable parameters by index 0..cdsr_slam_params_count()-1: the
 * field name (NULL past the end) and whether it is an int. */
int cdsr_slam_params_count(void);
const char *cdsr_slam_params_name(int i, int *is_int);
/* The value of the parameter of that name; 0, or -1 for an unknown name. */
int cdsr_slam_params_get(const cdsr_slam_params_t *p, const char *name, double *value);

/* Lines of one scan in the robot frame, the sensor at sensor_pose on the
 * robot. Writes at most max_lines (<= CDSR_SLAM_MAX_LINES) lines; returns
 * their number, or -1 with a message in err for a bad scan (or no memory
 * for its ~420 KB of working storage). */
int cdsr_slam_extract(const cdsr_slam_params_t *p, const cdsr_slam_scan_t *scan,
                      cdsr_pose2_t sensor_pose, cdsr_slam_line_t *lines, int max_lines,
                      char *err, size_t errlen);

/* A SLAM instance; p is copied (NULL: defaults). NULL with a message in err
 * when the parameters are invalid or memory runs out. */
cdsr_slam_t *cdsr_slam_new(const cdsr_slam_params_t *p, cdsr_pose2_t sensor_pose,
                           char *err, size_t errlen);
void cdsr_slam_free(cdsr_slam_t *s);

/* Folds in one scan taken at odometry pose odom (odometry frame). The map
 * frame is the odometry frame at the first scan. Returns 0, or -1 with a
 * message (bad scan, non-finite odometry); the state is then unchanged. */
int cdsr_slam_process(cdsr_slam_t *s, const cdsr_slam_scan_t *scan, cdsr_pose2_t odom,
                      char *err, size_t errlen);

/* Folds in detections (robot frame) seen at the current pose. Returns 0, or
 * -1 when n or a detection is invalid (nothing is fused then). */
int cdsr_slam_detections(cdsr_slam_t *s, const cdsr_slam_detection_t *d, int n,
                         char *err, size_t errlen);

cdsr_pose2_t cdsr_slam_pose(const cdsr_slam_t *s);
void cdsr_slam_pose_cov(const cdsr_slam_t *s, double cov[9]);
cdsr_slam_stats_t cdsr_slam_last_stats(const cdsr_slam_t *s);
int cdsr_slam_nlandmarks(const cdsr_slam_t *s);
int64_t cdsr_slam_last_utime(const cdsr_slam_t *s);

/* Increases every time the map changes meaningfully (see map_change_dist). */
uint64_t cdsr_slam_map_version(const cdsr_slam_t *s);

/* The map's segments; writes at most max; returns how many there are in all
 * (so a return above max means the output was cut). */
int cdsr_slam_segments(const cdsr_slam_t *s, cdsr_slam_segment_t *out, int max);

/* The pose graph now: waits for an optimisation under way, runs one on
 * this thread for loops closed since it started, and re-anchors the map on
 * the result (cdsr_slam_process() does the same on its own, a thread and
 * graph_apply_scans scans later; a replay calls this at its end). Returns
 * 1 when it re-anchored the map, 0 when no loop had closed since the last
 * time, -1 with a message (the optimisation failed: the map is as it was;
 * or memory ran out). res (may be NULL) gets what the last optimisation
 * did. */
struct cdsr_slam_graph_result;
int cdsr_slam_graph_update(cdsr_slam_t *s, struct cdsr_slam_graph_result *res, char *err, size_t errlen);
/* The keyframes of the pose graph, as last re-anchored: writes at most max poses and their scans' times;
 * returns how many there are in all. */
int cdsr_slam_keyframes(const cdsr_slam_t *s, cdsr_pose2_t *pose, int64_t *utime, int max);
/* Loop edges in the pose graph so far. */
int cdsr_slam_loops(const cdsr_slam_t *s);

/* The map: segments and objects (footprints in the map frame). Returns 0, or
 * -1 when a bound of cdsr_map_t was exceeded (the map then holds the first
 * CDSR_MAP_MAX_* of each). */
int cdsr_slam_export(const cdsr_slam_t *s, cdsr_map_t *map);

#endif
