/* cdsr_sim: the simulator as a library, with no LCM in it.
 *
 * A world file's room becomes a Box2D world: walls and the footprint sides of
 * laser-visible objects are static segments; the robot is a circle (0.5 m
 * across by default) moved kinematically, either along the world's tour
 * (differential drive within speed and turn-rate limits) or by teleop
 * velocities. Every tick advances sim time by one laser period and yields a
 * frame: the true pose, the odometry pose with its covariance, a laser scan,
 * and every camera period the object recogniser's detections.
 *
 * Sensors (defaults in cdsr_sim_options_default()):
 * - Laser: Hokuyo UTM-30LX-like, 270 deg, 1081 beams, 30 m, 40 Hz, mounted
 *   at the robot centre. Each beam is a Box2D ray cast (closest hit); the
 *   return is corrupted by Gaussian noise of sd laser_sigma +
 *   laser_sigma_per_m * range, and with probability laser_dropout (each beam
 *   independently) it is lost and reported as range_max (a "no return").
 *   A beam that hits nothing within range_max is also reported as range_max.
 * - Odometry: the true motion of each tick, decomposed into rotation,
 *   translation, rotation (rot1, trans, rot2, the usual odometry model),
 *   each corrupted by zero-mean Gaussian noise whose VARIANCE grows linearly
 *   with the motion:  var(rot1) = odom_rr*|rot1| + odom_rt*|trans|/2 (rot2
 *   the same), var(trans) = odom_tt*|trans| + odom_tr*(|rot1|+|rot2|).
 *   Linear (not quadratic) in the motion so the drift per metre does not
 *   depend on the tick rate. The noisy motion is integrated into a pose, and
 *   its covariance propagated to first order. The odometry frame starts at
 *   the tour's start pose (so the map frame SLAM builds is the room frame up
 *   to drift), unless odom_from_origin is set.
 * - Recogniser: as the paper's simulated one, it knows every object's type
 *   and pose (laser-visible or not) and reports an object when its centre is
 *   inside the camera's field of view (cam_fov, centred on the heading) and
 *   range, and the line of sight is clear: a ray cast from the robot to the
 *   object's centre, or to one of its footprint corners pulled 10% towards
 *   the centre, meets no wall or other laser-visible object. The reported
 *   pose is the true pose in the robot frame plus Gaussian noise (det_sigma_xy
 *   on x and y, det_sigma_theta on the heading); the footprint is exact, in
 *   the object's frame.
 *
 * Determinism: every random draw comes from rng.h seeded with options.seed
 * (one stream per sensor), so the same world, options and seed give the same
 * frames bit for bit.
 *
 * Loading validates the tour: each leg (start -> waypoint 0 -> waypoint 1 ...)
 * swept by the robot's radius must not touch a wall or any object's footprint
 * (furniture the laser does not see included: a robot cannot drive through
 * a desk either); the error names the waypoint and what is in the way.
 *
 * On the bus (services/sim/main.c, the cdsr-sim process) each tick becomes
 * ODOMETRY, LASER, DETECTIONS (camera ticks), SIM_TRUTH with one utime.
 * --speed max paces by acknowledgement: at most --window (4) scans beyond
 * the newest utime acknowledged on POSE; after --ack-timeout (500 ms) with
 * no acknowledgement the window is released, so it never floods the bus.
 *
 * Ownership: cdsr_sim_create() returns a simulator freed with cdsr_sim_free().
 * It keeps a pointer to the world, which must outlive it. Frames are the
 * caller's (cdsr_sim_frame_new()/cdsr_sim_frame_free(); they are large). */
#ifndef CDSR_SIM_H
#define CDSR_SIM_H

#include <stddef.h>
#include <stdint.h>
#include <stdbool.h>

#include "geom.h"
#include "world.h"

#define CDSR_SIM_MAX_BEAMS 4096        /* = laser_t.MAX_RANGES */
#define CDSR_SIM_MAX_DETECTIONS 256    /* = detections_t.MAX_DETECTIONS */
#define CDSR_SIM_MAX_FOOTPRINT 64      /* = detection_t.MAX_FOOTPRINT; a world with a
                                          bigger footprint is rejected at load */
#define CDSR_SIM_ERROR_MAX 512

typedef struct {
    uint64_t seed;             /* 1 */
    /* robot */
    double robot_radius;       /* 0.25 m */
    double max_speed;          /* 0.5 m/s */
    double max_turn_rate;      /* 1.0 rad/s */
    double turn_gain;          /* 3.0 1/s: turn rate per radian of heading error */
    double turn_in_place;      /* 0.1 rad: heading error above which the robot stops to turn */
    double waypoint_tolerance; /* 0.05 m: a waypoint within this is reached */
    /* laser */
    double laser_fov;          /* 270 deg, in radians */
    int laser_beams;           /* 1081, 1..CDSR_SIM_MAX_BEAMS */
    double laser_range_max;    /* 30 m */
    double laser_rate_hz;      /* 40 Hz: also the tick rate */
    double laser_sigma;        /* 0.01 m */
    double laser_sigma_per_m;  /* 0.001: extra sd per metre of range */
    double laser_dropout;      /* 0.001: probability a beam returns nothing */
    /* odometry: variances per unit of motion, see above */
    double odom_rr;            /* 0.0025 rad^2 per rad turned */
    double odom_rt;            /* 0.0001 rad^2 per m driven */
    double odom_tt;            /* 0.0004 m^2 per m driven */
    double odom_tr;            /* 0.0001 m^2 per rad turned */
    bool odom_from_origin;     /* false: odometry starts at the tour start pose */
    /* recogniser */
    double cam_fov;            /* 60 deg, in radians */
    double cam_range;          /* 6 m */
    double cam_rate_hz;        /* 5 Hz: detections every round(laser_rate/cam_rate) ticks */
    double det_sigma_xy;       /* 0.03 m */
    double det_sigma_theta;    /* 0.03 rad */
} cdsr_sim_options_t;

void cdsr_sim_options_default(cdsr_sim_options_t *opt);
/* 0 when the options are usable, else -1 with a message naming the field. */
int cdsr_sim_options_check(const cdsr_sim_options_t *opt, char *err, size_t errlen);

/* The states of sim_status_t, in the same order. */
typedef enum {
    CDSR_SIM_WAITING = 0,  /* created, not started: ticks produce nothing */
    CDSR_SIM_RUNNING = 1,  /* driving the tour */
    CDSR_SIM_PAUSED = 2,   /* time stands still */
    CDSR_SIM_DONE = 3,     /* the last waypoint is reached */
    CDSR_SIM_TELEOP = 4,   /* driving by velocity commands */
} cdsr_sim_state_t;

typedef struct {
    int id;                           /* the object's index in the world */
    char object_id[CDSR_NAME_MAX];
    char type[CDSR_NAME_MAX];
    cdsr_pose2_t pose;                /* in the robot frame, with noise */
    int nfootprint;                   /* 3..CDSR_SIM_MAX_FOOTPRINT */
    cdsr_vec2_t footprint[CDSR_SIM_MAX_FOOTPRINT]; /* in the object's frame */
} cdsr_sim_detection_t;

typedef struct {
    int64_t utime;             /* sim time, microseconds from 0 at start */
    cdsr_pose2_t truth;        /* room frame */
    cdsr_pose2_t odom;         /* odometry frame */
    double odom_cov[9];        /* row-major covariance of (x, y, theta) */
    int nranges;
    float rad0, radstep, range_max;
    float ranges[CDSR_SIM_MAX_BEAMS];
    bool has_detections;       /* true on camera ticks (even when none is seen) */
    int ndetections;
    cdsr_sim_detection_t detections[CDSR_SIM_MAX_DETECTIONS];
} cdsr_sim_frame_t;

typedef struct cdsr_sim cdsr_sim_t;

/* Builds the simulator for world. Returns 0, or -1 with *out NULL and a
 * message in err: bad options, an object footprint over the bounds, a
 * degenerate geometry, or a tour leg blocked ("waypoint 3 (2.00, 1.50): the
 * leg from waypoint 2 passes 0.12 m from object Desk4 (robot radius 0.25)"). */
int cdsr_sim_create(const cdsr_world_t *world, const cdsr_sim_options_t *opt, cdsr_sim_t **out,
                    char *err, size_t errlen);
void cdsr_sim_free(cdsr_sim_t *sim);

/* The tour check on its own (cdsr_sim_create() runs it): 0 or -1 with a
 * message naming the blocked waypoint. */
int cdsr_sim_check_tour(const cdsr_world_t *world, double radius, char *err, size_t errlen);

/* Commands, as SIM_CMD gives them. start: WAITING -> RUNNING (a tour with no
 * waypoints is DONE at once); pause/resume: RUNNING|TELEOP <-> PAUSED;
 * teleop: drive with (v, omega), clamped to the limits, until tour();
 * tour: back to the tour from where the robot is (the leg from there to the
 * next waypoint is driven straight and was not validated: the tour follower
 * has no bumper); stop: see below. Return false when the
 * command does not apply in the current state (and nothing changes). */
bool cdsr_sim_start(cdsr_sim_t *sim);
bool cdsr_sim_pause(cdsr_sim_t *sim);
bool cdsr_sim_resume(cdsr_sim_t *sim);
bool cdsr_sim_teleop(cdsr_sim_t *sim, double v, double omega);
bool cdsr_sim_tour(cdsr_sim_t *sim);
/* Ends the tour where the robot stands: any state but DONE -> DONE
 * (teleop still works afterwards). */
bool cdsr_sim_stop(cdsr_sim_t *sim);

/* One tick: when RUNNING or TELEOP, moves the robot for one laser period
 * and fills frame (all of it); returns true. In any other state nothing
 * happens and it returns false. In TELEOP a move that would make the robot
 * touch a wall or a laser-visible object is not made (a bumper). */
bool cdsr_sim_tick(cdsr_sim_t *sim, cdsr_sim_frame_t *frame);

cdsr_sim_frame_t *cdsr_sim_frame_new(void);
void cdsr_sim_frame_free(cdsr_sim_frame_t *frame);

/* Progress and state. */
cdsr_sim_state_t cdsr_sim_state(const cdsr_sim_t *sim);
int cdsr_sim_waypoint(const cdsr_sim_t *sim);      /* index being driven to */
double cdsr_sim_progress(const cdsr_sim_t *sim);   /* 0..1 of the tour's length */
double cdsr_sim_tour_length(const cdsr_sim_t *sim);/* metres, start through every waypoint */
int64_t cdsr_sim_utime(const cdsr_sim_t *sim);
int64_t cdsr_sim_period_us(const cdsr_sim_t *sim); /* one tick */
int64_t cdsr_sim_scans(const cdsr_sim_t *sim);     /* frames produced */
cdsr_pose2_t cdsr_sim_true_pose(const cdsr_sim_t *sim);

/* Sensors on their own, at any pose (tests, the benchmark, the evaluation);
 * they draw from the same noise streams as tick does. */
/* Puts the robot (true pose) at pose, without odometry. */
void cdsr_sim_set_pose(cdsr_sim_t *sim, cdsr_pose2_t pose);
/* A scan from pose into ranges[opt.laser_beams]. */
void cdsr_sim_scan(cdsr_sim_t *sim, cdsr_pose2_t pose, float *ranges);
/* The recogniser at pose: fills out[max] and returns how many (at most
 * max; objects are taken in world order). */
int cdsr_sim_detect(cdsr_sim_t *sim, cdsr_pose2_t pose, cdsr_sim_detection_t *out, int max);
/* Noise-free range of one ray from (x, y) along angle a (room frame). */
double cdsr_sim_ray(const cdsr_sim_t *sim, double x, double y, double a);

/* The adapter underneath, for the benchmark's bare reference loop. */
struct cdsr_b2;
const struct cdsr_b2 *cdsr_sim_box2d(const cdsr_sim_t *sim);

#endif
