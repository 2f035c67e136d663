/* The log degradation of noise.h. */
#include "noise.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* splitmix64: small, fast, and the same on every platform. */
static uint64_t next_u64(uint64_t *s)
{
    uint64_t z = (*s += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

static double uniform(uint64_t *s) { return (double)(next_u64(s) >> 11) * (1.0 / 9007199254740992.0); }

static double gauss(uint64_t *s)
{
    double u = uniform(s), v = uniform(s);
    return sqrt(-2.0 * log(u > 1e-300 ? u : 1e-300)) * cos(2.0 * M_PI * v);
}

int cdsr_slam_noise_preset(int level, cdsr_slam_noise_t *n)
{
    /* Bearing noise and the rest grow with the range noise; level 10 has
     * the upper bounds (0.5 deg, several percent of scale). */
    static const struct {
        int level;
        cdsr_slam_noise_t n;
    } t[] = {
        {1, {0.01, 0.1 * M_PI / 180, 0.02, 0.01, 0.1, 0.02, 0.02, 0.005, 0.001, 1}},
        {3, {0.03, 0.25 * M_PI / 180, 0.05, 0.02, 0.1, 0.04, 0.03, 0.01, 0.002, 3}},
        {10, {0.10, 0.5 * M_PI / 180, 0.10, 0.05, 0.1, 0.06, 0.05, 0.02, 0.003, 10}},
    };
    for (size_t i = 0; i < sizeof t / sizeof t[0]; i++)
        if (t[i].level == level) {
            *n = t[i].n;
            return 0;
        }
    return -1;
}

static int bad(double v) { return !isfinite(v) || v < 0; }

/* b expressed in the frame of a, and its inverse. */
static cdsr_pose2_t between(cdsr_pose2_t a, cdsr_pose2_t b)
{
    double c = cos(a.theta), s = sin(a.theta), dx = b.x - a.x, dy = b.y - a.y;
    return (cdsr_pose2_t){c * dx + s * dy, -s * dx + c * dy, cdsr_angle_wrap(b.theta - a.theta)};
}

static cdsr_pose2_t compose(cdsr_pose2_t a, cdsr_pose2_t u)
{
    double c = cos(a.theta), s = sin(a.theta);
    return (cdsr_pose2_t){a.x + c * u.x - s * u.y, a.y + s * u.x + c * u.y, cdsr_angle_wrap(a.theta + u.theta)};
}

static int valid(double r, double rmax) { return r > 0 && r < rmax && isfinite(r); }

/* The range a beam reads when it really went fi beams off its nominal
 * direction: interpolated between the neighbours when both hit the same
 * surface (close ranges), else the nearer neighbour's. */
static double at_fraction(const float *r0, int nr, double fi, double rmax)
{
    if (fi < 0)
        fi = 0;
    if (fi > nr - 1)
        fi = nr - 1;
    int i = (int)floor(fi);
    double t = fi - i;
    if (i + 1 >= nr)
        return r0[i];
    double a = r0[i], b = r0[i + 1];
    if (valid(a, rmax) && valid(b, rmax) && fabs(a - b) < 0.2)
        return a + t * (b - a);
    return t < 0.5 ? a : b;
}

int cdsr_slam_noise_apply(const cdsr_slam_noise_t *n, cdsr_slam_scans_t *sc)
{
    if (bad(n->range_sigma) || bad(n->bearing_sigma) || bad(n->drop) || n->drop > 1 || bad(n->spurious) ||
        n->spurious > 1 || bad(n->range_min) || !isfinite(n->odo_scale) || !isfinite(n->odo_turn_scale) ||
        !isfinite(n->odo_drift_per_m) || bad(n->odo_sigma_th))
        return -1;
    uint64_t rng = n->seed * 0x2545f4914f6cdd1dull + 1;
    float r0[CDSR_SLAM_MAX_BEAMS];
    cdsr_pose2_t prev_in = {0, 0, 0}, prev_out = {0, 0, 0};
    for (int k = 0; k < sc->n; k++) {
        cdsr_slam_file_scan_t *f = &sc->scans[k];
        /* The scans' ranges point into sc->ranges, which this owns. */
        float *r = (float *)f->scan.ranges;
        int nr = f->scan.nranges;
        double rmax = f->scan.range_max;
        memcpy(r0, r, sizeof r0[0] * (size_t)nr);
        for (int i = 0; i < nr; i++) {
            double v = r0[i];
            if (n->bearing_sigma > 0 && f->scan.angle_step != 0)
                v = at_fraction(r0, nr, i + n->bearing_sigma * gauss(&rng) / fabs(f->scan.angle_step), rmax);
            if (valid(v, rmax)) {
                v += n->range_sigma * gauss(&rng);
                if (uniform(&rng) < n->drop)
                    v = 0;
            }
            if (uniform(&rng) < n->spurious) {
                double top = valid(v, rmax) ? v : fmin(rmax, 8.0);
                if (top > n->range_min)
                    v = n->range_min + uniform(&rng) * (top - n->range_min);
            }
            /* Millimetres and micro-units, as the file format writes
             * them, so a log made here equals one read back from a file. */
            r[i] = valid(v, rmax) ? (float)(round(v * 1000.0) / 1000.0) : 0.0f;
        }
        /* Odometry: each increment scaled, biased in heading by the
         * distance moved, and jittered, then integrated again. */
        cdsr_pose2_t in = f->odom;
        if (k > 0) {
            cdsr_pose2_t u = between(prev_in, in);
            double d = hypot(u.x, u.y);
            u.x *= 1 + n->odo_scale;
            u.y *= 1 + n->odo_scale;
            u.theta = u.theta * (1 + n->odo_turn_scale) + n->odo_drift_per_m * d + n->odo_sigma_th * gauss(&rng);
            cdsr_pose2_t o = compose(prev_out, u);
            f->odom = (cdsr_pose2_t){round(o.x * 1e6) / 1e6, round(o.y * 1e6) / 1e6, round(o.theta * 1e6) / 1e6};
        }
        prev_in = in;
        prev_out = f->odom;
    }
    return 0;
}
