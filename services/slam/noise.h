/* Deterministic degradation of a recorded log, to measure cdsr_slam on
 * noisier and more cluttered inputs than the datasets hold: range and
 * bearing noise, dropped beams, spurious short returns, and odometry whose
 * heading drifts and whose scale is off. The same settings and seed give
 * the same log to the bit (a private generator, no global state).
 * Ownership: everything is the caller's; the functions change the scans in
 * place. */
#ifndef CDSR_SLAM_NOISE_H
#define CDSR_SLAM_NOISE_H

#include <stdint.h>

#include "scans_file.h"

typedef struct {
    double range_sigma;      /* Gaussian range noise std. dev. [m] */
    double bearing_sigma;    /* std. dev. of the direction a beam really took [rad] */
    double drop;             /* probability a valid return is lost (written 0) */
    double spurious;         /* probability a beam returns short, uniform in (range_min, r) */
    double range_min;        /* shortest spurious return [m] */
    double odo_scale;        /* odometry translation scale error (0.03: reads 3 % long) */
    double odo_turn_scale;   /* odometry rotation scale error */
    double odo_drift_per_m;  /* heading bias added per metre moved [rad/m] */
    double odo_sigma_th;     /* random heading error per step [rad] */
    uint64_t seed;
} cdsr_slam_noise_t;

/* The settings of level 1, 3 or 10 (range sigma 0.01, 0.03, 0.10 m) that
 * the derived logs use; returns -1 for another level. */
int cdsr_slam_noise_preset(int level, cdsr_slam_noise_t *n);

/* Degrades every scan and the odometry of sc in place. Returns 0, or -1
 * when a setting is negative, not finite or a probability above 1. */
int cdsr_slam_noise_apply(const cdsr_slam_noise_t *n, cdsr_slam_scans_t *sc);

#endif
