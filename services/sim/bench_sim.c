/* cdsr-bench-sim: how fast the simulator scans, against Box2D itself.
 *
 * In the most cluttered room of data/worlds (most Box2D segments), or in a
 * synthetic room of 200 obstacles when there is none, it takes 1081-beam
 * scans at poses along the tour and times (a) the library's scan
 * (cdsr_sim_scan: beam table, Box2D ray casts, noise) and (b) the same rays
 * cast by the bare closest-hit b2World::RayCast loop, end points computed
 * beforehand. Prints `name value unit` lines:
 *   sim_scan_rate_hz, box2d_raw_rate_hz, sim_vs_raw (a / b, target >= 0.8),
 *   sim_tick_rate_hz (a whole tick: motion, odometry, scan, detections),
 *   odom_drift_pct (final odometry position error / tour length, default
 *   noise, the mean of 10 seeds).
 * Exit status: 0, or 1 when no room could be set up. Never fails on a figure. */
#include <glob.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "b2.h"
#include "rng.h"
#include "sim.h"
#include "world.h"

#define NPOSES 64

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + ts.tv_nsec * 1e-9;
}

static int box2d_segments(const cdsr_world_t *w)
{
    int n = w->nwalls;
    for (int i = 0; i < w->nobjects; i++)
        if (w->objects[i].laser_visible)
            n += w->objects[i].footprint.n;
    return n;
}

/* 200 boxes in 10 rows of 20, turned at random, with a serpentine tour
 * through the aisles between the rows. */
static cdsr_world_t *synthetic_room(void)
{
    cdsr_world_t *w = calloc(1, sizeof *w);
    if (!w)
        return NULL;
    snprintf(w->name, sizeof w->name, "synthetic-200");
    snprintf(w->path, sizeof w->path, "(synthetic 200-obstacle room)");
    const double W = 20, H = 15;
    cdsr_vec2_t c[4] = {{0, 0}, {W, 0}, {W, H}, {0, H}};
    w->outline.n = 4;
    for (int i = 0; i < 4; i++) {
        w->outline.v[i] = c[i];
        w->walls[w->nwalls++] = (cdsr_segment_t){c[i], c[(i + 1) % 4]};
    }
    cdsr_rng_t rng;
    cdsr_rng_seed(&rng, 2024, 0);
    for (int j = 0; j < 10; j++)
        for (int i = 0; i < 20; i++) {
            cdsr_world_object_t *o = &w->objects[w->nobjects++];
            snprintf(o->id, sizeof o->id, "Box%d", w->nobjects);
            snprintf(o->type, sizeof o->type, "Bin");
            o->pose = (cdsr_pose2_t){1 + i * 0.9, 1 + j * 1.4, cdsr_rng_uniform(&rng) * M_PI};
            cdsr_polygon_box(&o->footprint, o->pose, 0.2, 0.2);
            o->laser_visible = true;
        }
    w->tour_start = (cdsr_pose2_t){0.45, 1.7, 0};
    for (int j = 0; j < 9; j++) {
        double y = 1.7 + j * 1.4;
        bool right = j % 2 == 0;
        if (j > 0)
            w->waypoints[w->nwaypoints++] = (cdsr_vec2_t){right ? 0.45 : W - 0.8, y};
        w->waypoints[w->nwaypoints++] = (cdsr_vec2_t){right ? W - 0.8 : 0.45, y};
    }
    return w;
}

/* The most cluttered room of data/worlds that loads, or NULL. */
static cdsr_world_t *most_cluttered(void)
{
    glob_t g;
    cdsr_world_t *best = NULL;
    if (glob("data/worlds/*.world", 0, NULL, &g) != 0)
        return NULL;
    for (size_t i = 0; i < g.gl_pathc; i++) {
        cdsr_world_t *w = NULL;
        char err[CDSR_WORLD_ERROR_MAX];
        if (cdsr_world_load(g.gl_pathv[i], &w, err) != CDSR_WORLD_OK) {
            fprintf(stderr, "cdsr-bench-sim: skipping %s\n", err);
            continue;
        }
        if (w->nwaypoints == 0 || (best && box2d_segments(w) <= box2d_segments(best))) {
            cdsr_world_free(w);
            continue;
        }
        cdsr_world_free(best);
        best = w;
    }
    globfree(&g);
    return best;
}

int main(int argc, char **argv)
{
    if (argc > 1) {
        printf("usage: %s   (run from the checkout's top directory)\n"
               "Scan rate of cdsr_sim against a bare Box2D ray-cast loop, in the most\n"
               "cluttered room of data/worlds (or a synthetic 200-obstacle room).\n"
               "Prints: sim_scan_rate_hz box2d_raw_rate_hz sim_vs_raw sim_tick_rate_hz\n"
               "odom_drift_pct. Exit 0, or 1 when no room could be set up.\n", argv[0]);
        return strcmp(argv[1], "--help") == 0 ? 0 : 1;
    }
    bool from_file = true;
    cdsr_world_t *w = most_cluttered();
    if (!w) {
        from_file = false;
        w = synthetic_room();
    }
    cdsr_sim_options_t opt;
    cdsr_sim_options_default(&opt);
    char err[CDSR_SIM_ERROR_MAX];
    cdsr_sim_t *sim = NULL;
    if (!w || cdsr_sim_create(w, &opt, &sim, err, sizeof err) != 0) {
        fprintf(stderr, "cdsr-bench-sim: %s\n", w ? err : "out of memory");
        return 1;
    }
    fprintf(stderr, "cdsr-bench-sim: %s, %d Box2D segments, %d objects\n", w->path,
            box2d_segments(w), w->nobjects);

    /* A whole tick at full size, for a while. */
    cdsr_sim_frame_t *f = cdsr_sim_frame_new();
    cdsr_sim_start(sim);
    int nticks = 0;
    double t0 = now_s();
    while (nticks < 2000 && cdsr_sim_tick(sim, f))
        nticks++;
    double tick_s = now_s() - t0;
    /* Poses: the whole tour driven by a one-beam twin (the same motion:
     * each sensor has its own random stream), sampled evenly. The twin also
     * gives the odometry drift, averaged over 10 seeds (one run says little). */
    cdsr_sim_options_t lean = opt;
    lean.laser_beams = 1;
    lean.cam_rate_hz = 0.1;
    cdsr_sim_frame_t *g = cdsr_sim_frame_new();
    cdsr_pose2_t *trail = malloc(sizeof *trail * 200000);
    int ntrail = 0;
    double drift_sum = 0;
    const int seeds = 10;
    for (int s = 0; s < seeds; s++) {
        cdsr_sim_t *twin = NULL;
        lean.seed = opt.seed + (uint64_t)s;
        if (cdsr_sim_create(w, &lean, &twin, err, sizeof err) != 0) {
            fprintf(stderr, "cdsr-bench-sim: %s\n", err);
            return 1;
        }
        cdsr_sim_start(twin);
        int nt = 0;
        while (nt < 200000 && cdsr_sim_tick(twin, g)) {
            if (s == 0)
                trail[ntrail++] = g->truth;
            nt++;
        }
        drift_sum += hypot(g->odom.x - g->truth.x, g->odom.y - g->truth.y);
        cdsr_sim_free(twin);
    }
    if (ntrail < 2 || nticks < 1) {
        fprintf(stderr, "cdsr-bench-sim: the tour of %s gave no scans\n", w->path);
        return 1;
    }
    double drift = drift_sum / seeds;
    double tour_len = cdsr_sim_tour_length(sim);
    cdsr_sim_frame_free(g);
    cdsr_pose2_t poses[NPOSES];
    for (int i = 0; i < NPOSES; i++)
        poses[i] = trail[(long)i * (ntrail - 1) / (NPOSES - 1)];

    int n = opt.laser_beams;
    float *ranges = malloc(sizeof(float) * n);
    float *rays = malloc(sizeof(float) * 4 * n * NPOSES);
    float *fr = malloc(sizeof(float) * n);
    for (int p = 0; p < NPOSES; p++)
        for (int i = 0; i < n; i++) {
            double a = poses[p].theta + (double)f->rad0 + i * (double)f->radstep;
            float *r = &rays[4 * ((long)p * n + i)];
            r[0] = (float)poses[p].x;
            r[1] = (float)poses[p].y;
            r[2] = (float)(poses[p].x + opt.laser_range_max * cos(a));
            r[3] = (float)(poses[p].y + opt.laser_range_max * sin(a));
        }

    /* Alternate the two loops and keep each one's best round, so a busy
     * machine slows both alike rather than one. */
    const int reps = 8;
    double best_sim = INFINITY, best_raw = INFINITY;
    volatile float sink = 0;
    for (int round = 0; round < 5; round++) {
        double t = now_s();
        for (int r = 0; r < reps; r++)
            for (int p = 0; p < NPOSES; p++) {
                cdsr_sim_set_pose(sim, poses[p]);
                cdsr_sim_scan(sim, poses[p], ranges);
                sink += ranges[n / 2];
            }
        best_sim = fmin(best_sim, now_s() - t);
        t = now_s();
        for (int r = 0; r < reps; r++)
            for (int p = 0; p < NPOSES; p++) {
                cdsr_sim_set_pose(sim, poses[p]);
                cdsr_b2_bench_raw_rays(cdsr_sim_box2d(sim), &rays[4L * p * n], n, fr);
                sink += fr[n / 2];
            }
        best_raw = fmin(best_raw, now_s() - t);
    }
    double sim_hz = reps * NPOSES / best_sim, raw_hz = reps * NPOSES / best_raw;
    printf("sim_scan_rate_hz %.1f Hz\n", sim_hz);
    printf("box2d_raw_rate_hz %.1f Hz\n", raw_hz);
    printf("sim_vs_raw %.3f ratio\n", sim_hz / raw_hz);
    printf("sim_tick_rate_hz %.1f Hz\n", nticks / tick_s);
    printf("odom_drift_pct %.2f %%\n", tour_len > 0 ? 100.0 * drift / tour_len : 0.0);
    fprintf(stderr, "cdsr-bench-sim: %s room, %d ticks on a %.1f m tour, final odometry error %.3f m (mean of 10 seeds)\n",
            from_file ? "file" : "synthetic", ntrail, tour_len, drift);
    free(ranges);
    free(rays);
    free(fr);
    free(trail);
    cdsr_sim_frame_free(f);
    cdsr_sim_free(sim);
    if (from_file)
        cdsr_world_free(w);
    else
        free(w);
    return 0;
}
