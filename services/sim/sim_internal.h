/* The simulator's state, shared by its .c files (not part of the API). */
#ifndef CDSR_SIM_INTERNAL_H
#define CDSR_SIM_INTERNAL_H

#include "b2.h"
#include "rng.h"
#include "sim.h"

struct cdsr_sim {
    const cdsr_world_t *world;
    cdsr_sim_options_t opt;
    cdsr_b2_t *b2;
    cdsr_rng_t rng_laser, rng_odom, rng_det, rng_drop;
    int64_t next_dropout;         /* beams (counted over all scans) until the next dropout */
    double *beam_dirs;            /* 2*laser_beams: unit vectors in the robot frame */
    double *fan_dirs;             /* 2*laser_beams: the same rotated to the scan's heading */
    float rad0, radstep;

    cdsr_sim_state_t state;
    cdsr_sim_state_t paused_from; /* RUNNING or TELEOP */
    cdsr_pose2_t truth;
    cdsr_pose2_t odom;
    double odom_cov[9];
    double teleop_v, teleop_w;
    int waypoint;                 /* next waypoint index */
    double *leg_len;              /* nwaypoints: length of the leg ending at waypoint i */
    double tour_len;
    double progress;
    int64_t utime, period_us, scans, ticks;
    int cam_every;                /* detections every this many ticks */
};

/* sensors.c */
void cdsr_sim_odom_step(cdsr_sim_t *sim, cdsr_pose2_t from, cdsr_pose2_t to);
/* tour.c */
double cdsr_sim_leg_clearance(const cdsr_world_t *world, cdsr_vec2_t a, cdsr_vec2_t b,
                              char *what, size_t whatlen);

#endif
