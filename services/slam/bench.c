/* cdsr-bench-slam: scans per second through line extraction alone and
 * through the whole SLAM step, for 361-beam (the `simul` dataset when it is
 * there, else synthetic) and 1081-beam (synthetic) scans, with p99 per-scan
 * latency, and the ATE on `simul`. Times are process CPU time, so that other
 * work on a shared machine does not count. Prints `name value unit`. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "scans_file.h"
#include "slam.h"

/* The process's CPU time (the scan path and the pose graph's thread). */
static double cpu_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return ts.tv_sec + ts.tv_nsec * 1e-9;
}

/* This thread's: a scan's own latency, without the pose graph's
 * optimisation running beside it on its thread (reported apart). */
static double thread_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return ts.tv_sec + ts.tv_nsec * 1e-9;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

/* A 14 x 9 m office: outer walls, a pillar and two cabinets, as segments. */
static const double walls[][4] = {
    {0, 0, 14, 0},   {14, 0, 14, 9},   {14, 9, 0, 9},    {0, 9, 0, 0},       {6, 4, 7, 4},
    {7, 4, 7, 5},    {7, 5, 6, 5},     {6, 5, 6, 4},     {2, 7.5, 4.5, 7.5}, {4.5, 7.5, 4.5, 9},
    {10, 0, 10, 1.5}, {10, 1.5, 12, 1.5}, {12, 1.5, 12, 0},
};

static uint64_t rng = 88172645463325252ull;
static double gauss(void)
{
    /* xorshift64 and Box-Muller: a fixed sequence, so every run is alike. */
    double u[2];
    for (int k = 0; k < 2; k++) {
        rng ^= rng << 13;
        rng ^= rng >> 7;
        rng ^= rng << 17;
        u[k] = ((rng >> 11) + 0.5) / 9007199254740992.0;
    }
    return sqrt(-2 * log(u[0])) * cos(2 * M_PI * u[1]);
}

static void synth_scan(cdsr_pose2_t pose, int n, double fov, float *r)
{
    double a0 = -fov / 2, step = fov / (n - 1);
    for (int i = 0; i < n; i++) {
        double a = pose.theta + a0 + i * step, dx = cos(a), dy = sin(a), best = 30.0;
        for (size_t k = 0; k < sizeof walls / sizeof walls[0]; k++) {
            double px = walls[k][0], py = walls[k][1], ex = walls[k][2] - px, ey = walls[k][3] - py;
            double den = dx * ey - dy * ex;
            if (fabs(den) < 1e-12)
                continue;
            double t = ((px - pose.x) * ey - (py - pose.y) * ex) / den;
            double u = ((px - pose.x) * dy - (py - pose.y) * dx) / den;
            if (t > 0 && u >= 0 && u <= 1 && t < best)
                best = t;
        }
        r[i] = (float)(best + 0.01 * gauss());
    }
}

/* A loop round the office, 0.05 m a scan. */
static cdsr_pose2_t tour(int i, int n)
{
    double t = 2 * M_PI * i / n;
    return (cdsr_pose2_t){7 + 4.5 * cos(t), 4.5 + 2.5 * sin(t) * (1 + 0.2 * sin(3 * t)),
                          cdsr_angle_wrap(t + M_PI / 2)};
}

typedef struct {
    int n;
    cdsr_slam_scan_t *scans;
    cdsr_pose2_t *odom;
    float *ranges;
} set_t;

static int synth_set(set_t *s, int nscans, int nbeams, double fov)
{
    s->n = nscans;
    s->scans = calloc((size_t)nscans, sizeof *s->scans);
    s->odom = calloc((size_t)nscans, sizeof *s->odom);
    s->ranges = calloc((size_t)nscans * nbeams, sizeof *s->ranges);
    if (!s->scans || !s->odom || !s->ranges)
        return -1;
    cdsr_pose2_t drift = {0, 0, 0};
    for (int i = 0; i < nscans; i++) {
        cdsr_pose2_t truth = tour(i, nscans);
        float *r = s->ranges + (size_t)i * nbeams;
        synth_scan(truth, nbeams, fov, r);
        s->scans[i] = (cdsr_slam_scan_t){i * 50000LL, nbeams, r, -fov / 2, fov / (nbeams - 1), 30.0};
        /* Odometry with a slowly growing error. */
        drift.x += 0.002 * gauss();
        drift.y += 0.002 * gauss();
        drift.theta += 0.001 * gauss();
        s->odom[i] = (cdsr_pose2_t){truth.x + drift.x, truth.y + drift.y, cdsr_angle_wrap(truth.theta + drift.theta)};
    }
    return 0;
}

static void bench_extract(const char *name, const cdsr_slam_params_t *p, const set_t *s, cdsr_pose2_t sensor)
{
    cdsr_slam_line_t lines[CDSR_SLAM_MAX_LINES];
    char err[256];
    long total = 0;
    int reps = 0;
    double t0 = cpu_s(), t;
    do {
        for (int i = 0; i < s->n; i++)
            total += cdsr_slam_extract(p, &s->scans[i], sensor, lines, CDSR_SLAM_MAX_LINES, err, sizeof err);
        reps++;
        t = cpu_s() - t0;
    } while (t < 0.5);
    printf("slam_extract_hz_%s %.0f scans/s\n", name, reps * s->n / t);
    printf("slam_extract_lines_%s %.1f lines/scan\n", name, (double)total / (reps * s->n));
}

static void bench_update(const char *name, const cdsr_slam_params_t *p, const set_t *s, cdsr_pose2_t sensor,
                         cdsr_pose2_t *est)
{
    char err[256];
    cdsr_slam_t *slam = cdsr_slam_new(p, sensor, err, sizeof err);
    double *lat = malloc(sizeof *lat * (size_t)s->n);
    if (!slam || !lat) {
        fprintf(stderr, "cdsr-bench-slam: %s\n", slam ? "out of memory" : err);
        cdsr_slam_free(slam);
        free(lat);
        return;
    }
    double t0 = cpu_s(), graph_ms = 0, graph_max_ms = 0, wait_max_ms = 0;
    int graphs = 0;
    for (int i = 0; i < s->n; i++) {
        double a = thread_s();
        cdsr_slam_process(slam, &s->scans[i], s->odom[i], err, sizeof err);
        lat[i] = thread_s() - a;
        if (est)
            est[i] = cdsr_slam_pose(slam);
        cdsr_slam_stats_t st = cdsr_slam_last_stats(slam);
        if (st.graph_applied) {
            graphs++;
            graph_ms += st.graph_cpu_ms;
            graph_max_ms = st.graph_cpu_ms > graph_max_ms ? st.graph_cpu_ms : graph_max_ms;
            wait_max_ms = st.graph_wait_ms > wait_max_ms ? st.graph_wait_ms : wait_max_ms;
        }
    }
    double t = cpu_s() - t0;
    qsort(lat, (size_t)s->n, sizeof *lat, cmp_double);
    printf("slam_update_hz_%s %.0f scans/s\n", name, s->n / t);
    printf("slam_update_p50_us_%s %.1f us\n", name, 1e6 * lat[s->n / 2]);
    printf("slam_update_p99_us_%s %.1f us\n", name, 1e6 * lat[(int)(0.99 * (s->n - 1))]);
    printf("slam_update_landmarks_%s %d lines\n", name, cdsr_slam_nlandmarks(slam));
    printf("slam_graph_runs_%s %d optimisations (the map re-anchored on each)\n", name, graphs);
    printf("slam_graph_ms_mean_%s %.2f ms (CPU time on its own thread)\n", name, graphs ? graph_ms / graphs : 0.0);
    printf("slam_graph_ms_max_%s %.2f ms\n", name, graph_max_ms);
    printf("slam_graph_wait_ms_max_%s %.3f ms (the longest a scan waited for one)\n", name, wait_max_ms);
    cdsr_slam_free(slam);
    free(lat);
}

int main(int argc, char **argv)
{
    const char *dir = "../shared/datasets";
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--help")) {
            printf("usage: cdsr-bench-slam [--datasets DIR]\n"
                   "Prints name value unit lines: extraction and SLAM-step rates (CPU time of the\n"
                   "process) and p50/p99 latency (the scan's own thread) for 361- and 1081-beam\n"
                   "scans, the pose graph's optimisations (their own thread's CPU time) and the\n"
                   "longest a scan waited for one; ATE on DIR/simul (default %s).\n"
                   "Exit: 0 (it reports, it does not judge), 2 bad usage.\n",
                   dir);
            return 0;
        } else if (!strcmp(argv[i], "--datasets") && i + 1 < argc) {
            dir = argv[++i];
        } else {
            fprintf(stderr, "usage: cdsr-bench-slam [--datasets DIR]\n");
            return 2;
        }
    }
    cdsr_slam_params_t p;
    cdsr_slam_params_default(&p);
    char path[1024], err[512];
    cdsr_slam_scans_t sc;
    snprintf(path, sizeof path, "%s/simul.scans.txt", dir);
    set_t s361;
    int have_simul = cdsr_slam_scans_read(path, &sc, err, sizeof err) == 0;
    if (have_simul) {
        s361.n = sc.n;
        s361.scans = malloc(sizeof *s361.scans * (size_t)sc.n);
        s361.odom = malloc(sizeof *s361.odom * (size_t)sc.n);
        s361.ranges = NULL;
        for (int i = 0; i < sc.n; i++) {
            s361.scans[i] = sc.scans[i].scan;
            s361.odom[i] = sc.scans[i].odom;
        }
        cdsr_pose2_t *est = malloc(sizeof *est * (size_t)sc.n);
        bench_extract("361", &p, &s361, sc.sensor);
        bench_update("361", &p, &s361, sc.sensor, est);
        cdsr_slam_traj_t gt;
        snprintf(path, sizeof path, "%s/simul.gt.txt", dir);
        if (cdsr_slam_traj_read(path, &gt, err, sizeof err) == 0 && gt.n == sc.n) {
            double m, a, om, oa;
            cdsr_slam_ate(est, gt.pose, sc.n, &m, &a);
            cdsr_slam_ate(s361.odom, gt.pose, sc.n, &om, &oa);
            printf("slam_simul_ate_m %.4f m\n", m);
            printf("slam_simul_odometry_ate_m %.4f m\n", om);
            cdsr_slam_traj_free(&gt);
        }
        free(est);
    } else {
        fprintf(stderr, "cdsr-bench-slam: %s; 361-beam figures from a synthetic tour\n", err);
        if (synth_set(&s361, 1000, 361, M_PI) == 0) {
            bench_extract("361", &p, &s361, (cdsr_pose2_t){0, 0, 0});
            bench_update("361", &p, &s361, (cdsr_pose2_t){0, 0, 0}, NULL);
        }
    }
    set_t s1081;
    if (synth_set(&s1081, 2000, 1081, 1.5 * M_PI) == 0) {
        bench_extract("1081", &p, &s1081, (cdsr_pose2_t){0, 0, 0});
        bench_update("1081", &p, &s1081, (cdsr_pose2_t){0, 0, 0}, NULL);
    }
    return 0;
}
