/* cdsr-slam-replay: runs cdsr_slam over a dataset's scans file and reports
 * the trajectory, a picture of the map and, with ground truth, the ATE. */
#include "png.h"
#include "scans_file.h"
#include "slam.h"
#include "graph.h"
#include "walls.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static void usage(FILE *f)
{
    fprintf(f,
            "usage: cdsr-slam-replay FILE.scans.txt [-o TRAJ.txt] [--png MAP.png] [--gt FILE.gt.txt]\n"
            "                        [--points] [--draw-gt] [--odometry] [--print-map] [--set NAME=VALUE]...\n"
            "Runs the line SLAM over every scan of FILE (format: ../shared/datasets/README.md).\n"
            "  -o TRAJ.txt    the estimated robot pose per scan: utime_us x y theta\n"
            "  --png MAP.png  the map: segments black, objects green, trajectory blue\n"
            "  --points       also draw every scan's points (grey) at the estimated pose\n"
            "  --box X0,Y0,X1,Y1  draw only this part of the map (metres)\n"
            "  --draw-gt      draw points and trajectory at the ground-truth poses\n"
            "  --odometry     use raw odometry instead of the estimate for the picture and -o\n"
            "  --print-map    also each map segment as a '# segment' line, and each doubled pair as '# doubled'\n"
            "  --set N=V      a parameter of cdsr_slam_params_t by field name (slam.h)\n"
            "  --perturb F    with --gt: instead, the ATE with each parameter changed by -F and +F\n"
            "                 in turn (e.g. 0.1), and their median and maximum\n"
            "  --gt FILE      ground truth (utime_us x y theta per scan): prints the ATE\n"
            "                 (RMSE after a best-fit rigid 2D alignment) of estimate and odometry\n"
            "Prints 'name value unit' lines. Exit: 0 ok, 1 error, 2 usage.\n");
}

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return ts.tv_sec + ts.tv_nsec * 1e-9;
}

/* '# segment' lines: each published segment with its line's (rho, alpha). */
static void print_segments(const cdsr_slam_t *slam)
{
    int n = cdsr_slam_segments(slam, NULL, 0);
    cdsr_slam_segment_t *segs = malloc(sizeof *segs * (size_t)(n + 1));
    if (!segs) return;
    cdsr_slam_segments(slam, segs, n);
    for (int i = 0; i < n; i++)
        printf("# segment %d (%.3f, %.3f) (%.3f, %.3f) rho %.3f alpha %.2f deg, %d observations\n", i, segs[i].seg.a.x,
               segs[i].seg.a.y, segs[i].seg.b.x, segs[i].seg.b.y, segs[i].rho, segs[i].alpha * 180 / M_PI,
               segs[i].observations);
    free(segs);
}

typedef struct {
    int failed, icp_applied, icp_seeded, key_deferred, loops;
    double loop_ms_max; /* the slowest scan that closed a loop */
    int graph_applied;  /* pose graph optimisations the map was re-anchored on */
    double graph_cpu_ms_max, graph_wait_ms_max, graph_moved_m_max, graph_apply_ms_max;
    long matched, lines;
} run_stats_t;

/* Every scan of sc through slam; est and odo get the pose per scan. */
static void run(cdsr_slam_t *slam, const cdsr_slam_scans_t *sc, cdsr_pose2_t *est, cdsr_pose2_t *odo,
                run_stats_t *rs)
{
    char err[512];
    memset(rs, 0, sizeof *rs);
    for (int i = 0; i < sc->n; i++) {
        double t0 = now_s();
        int prc = cdsr_slam_process(slam, &sc->scans[i].scan, sc->scans[i].odom, err, sizeof err);
        double t1 = now_s();
        if (prc < 0) {
            fprintf(stderr, "cdsr-slam-replay: scan %d: %s\n", i, err);
            rs->failed++;
        }
        cdsr_slam_stats_t st = cdsr_slam_last_stats(slam);
        rs->icp_applied += st.icp;
        rs->icp_seeded += st.icp_seeded;
        rs->key_deferred += st.key_deferred;
        if (st.loop_closed) {
            rs->loops++;
            rs->loop_ms_max = fmax(rs->loop_ms_max, 1e3 * (t1 - t0));
        }
        if (st.graph_applied) {
            rs->graph_applied++;
            rs->graph_cpu_ms_max = fmax(rs->graph_cpu_ms_max, st.graph_cpu_ms);
            rs->graph_wait_ms_max = fmax(rs->graph_wait_ms_max, st.graph_wait_ms);
            rs->graph_moved_m_max = fmax(rs->graph_moved_m_max, st.graph_moved_m);
            rs->graph_apply_ms_max = fmax(rs->graph_apply_ms_max, 1e3 * (t1 - t0));
        }
        rs->matched += st.matched;
        rs->lines += st.lines;
        est[i] = cdsr_slam_pose(slam);
        odo[i] = sc->scans[i].odom;
    }
}

/* The pose graph's keyframes as optimised against the filter's poses at
 * the same scans, both scored on the ground truth. */
static void keyframe_ate(const cdsr_slam_t *slam, const cdsr_slam_scans_t *sc, const cdsr_pose2_t *est,
                         const cdsr_pose2_t *gt)
{
    int nk = cdsr_slam_keyframes(slam, NULL, NULL, 0);
    if (nk < 2)
        return;
    cdsr_pose2_t *kp = malloc(sizeof *kp * (size_t)nk * 4);
    int64_t *kt = malloc(sizeof *kt * (size_t)nk);
    if (!kp || !kt) {
        free(kp), free(kt);
        return;
    }
    cdsr_pose2_t *ke = kp + nk, *kg = kp + 2 * nk;
    cdsr_slam_keyframes(slam, kp, kt, nk);
    int m = 0;
    for (int k = 0, i = 0; k < nk; k++) {
        while (i < sc->n && sc->scans[i].scan.utime != kt[k])
            i++;
        if (i == sc->n)
            break;
        kp[m] = kp[k];
        ke[m] = est[i];
        kg[m] = gt[i];
        m++;
    }
    double a, b, r;
    cdsr_slam_ate(ke, kg, m, &a, &r);
    cdsr_slam_ate(kp, kg, m, &b, &r);
    printf("slam_keyframes_ate_m %.4f m (the filter's poses at %d keyframes)\n", a, m);
    printf("slam_graph_ate_m %.4f m (the same keyframes after the pose graph, %d loops)\n", b,
           cdsr_slam_loops(slam));
    free(kp);
    free(kt);
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

/* --perturb: the ATE with every parameter in turn changed by -frac and
 * +frac (ints by at least 1; the switches icp_enable and icp_loss and
 * parameters at 0 are left alone), as '# perturb' lines, then the median
 * and the maximum over all of them. */
static int perturb(const cdsr_slam_params_t *base, const cdsr_slam_scans_t *sc, const cdsr_pose2_t *gt,
                   double frac)
{
    int np = cdsr_slam_params_count(), nr = 0;
    double *ate = malloc(sizeof *ate * (size_t)(2 * np + 1));
    cdsr_pose2_t *est = malloc(sizeof *est * (size_t)(sc->n + 1)), *odo = malloc(sizeof *odo * (size_t)(sc->n + 1));
    if (!ate || !est || !odo) {
        free(ate), free(est), free(odo);
        fprintf(stderr, "cdsr-slam-replay: out of memory\n");
        return 1;
    }
    double worst = -1;
    char worst_name[80] = "";
    for (int k = 0; k < np; k++) {
        int is_int;
        const char *name = cdsr_slam_params_name(k, &is_int);
        double v0;
        cdsr_slam_params_get(base, name, &v0);
        if (!strcmp(name, "icp_enable") || !strcmp(name, "icp_loss") || v0 == 0)
            continue;
        for (int sgn = -1; sgn <= 1; sgn += 2) {
            double v = v0 * (1 + sgn * frac);
            if (is_int) {
                v = round(v);
                if (v == v0)
                    v = v0 + sgn;
            }
            cdsr_slam_params_t p = *base;
            char err[512];
            cdsr_slam_t *slam = NULL;
            if (cdsr_slam_params_set(&p, name, v) == 0)
                slam = cdsr_slam_new(&p, sc->sensor, err, sizeof err);
            if (!slam) {
                printf("# perturb %s %g invalid\n", name, v);
                continue;
            }
            run_stats_t rs;
            run(slam, sc, est, odo, &rs);
            cdsr_slam_free(slam);
            double m, a;
            cdsr_slam_ate(est, gt, sc->n, &m, &a);
            printf("# perturb %s %g ate %.4f m\n", name, v, m);
            fflush(stdout);
            if (m > worst) {
                worst = m;
                snprintf(worst_name, sizeof worst_name, "%s=%g", name, v);
            }
            ate[nr++] = m;
        }
    }
    qsort(ate, (size_t)nr, sizeof *ate, cmp_double);
    double med = nr ? (nr % 2 ? ate[nr / 2] : 0.5 * (ate[nr / 2 - 1] + ate[nr / 2])) : 0;
    printf("slam_perturb_runs %d runs (+-%.0f %%)\n", nr, 100 * frac);
    printf("slam_perturb_ate_median_m %.4f m\n", med);
    printf("slam_perturb_ate_max_m %.4f m (%s)\n", worst, worst_name);
    printf("slam_perturb_max_over_median %.2f\n", med > 0 ? worst / med : 0);
    free(ate);
    free(est);
    free(odo);
    return 0;
}

static double box[4];
static int have_box;

static void draw(const char *path, const cdsr_slam_t *slam, const cdsr_slam_scans_t *sc,
                 const cdsr_pose2_t *traj, int points)
{
    int nseg = cdsr_slam_segments(slam, NULL, 0);
    cdsr_slam_segment_t *segs = malloc(sizeof *segs * (size_t)(nseg + 1));
    cdsr_map_t *map = cdsr_map_new();
    if (!segs || !map) {
        fprintf(stderr, "cdsr-slam-replay: out of memory for the picture\n");
        free(segs);
        cdsr_map_free(map);
        return;
    }
    cdsr_slam_segments(slam, segs, nseg);
    cdsr_slam_export(slam, map);
    double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
#define GROW(px, py)                                                                                       \
    do {                                                                                                   \
        x0 = fmin(x0, px);                                                                                 \
        y0 = fmin(y0, py);                                                                                 \
        x1 = fmax(x1, px);                                                                                 \
        y1 = fmax(y1, py);                                                                                 \
    } while (0)
    for (int i = 0; i < nseg; i++) {
        GROW(segs[i].seg.a.x, segs[i].seg.a.y);
        GROW(segs[i].seg.b.x, segs[i].seg.b.y);
    }
    for (int i = 0; i < sc->n; i++)
        GROW(traj[i].x, traj[i].y);
    if (have_box) {
        x0 = box[0];
        y0 = box[1];
        x1 = box[2];
        y1 = box[3];
    }
    double span = fmax(x1 - x0, y1 - y0) + 2.0;
    double scale = fmin(100.0, 2000.0 / span); /* pixels per metre */
    int w = (int)((x1 - x0 + 2.0) * scale) + 1, h = (int)((y1 - y0 + 2.0) * scale) + 1;
    cdsr_slam_img_t *img = cdsr_slam_img_new(w, h);
    if (!img) {
        fprintf(stderr, "cdsr-slam-replay: cannot make a %dx%d picture\n", w, h);
        free(segs);
        cdsr_map_free(map);
        return;
    }
#define PX(x) (((x) - x0 + 1.0) * scale)
#define PY(y) (h - 1 - ((y) - y0 + 1.0) * scale)
    if (points) {
        for (int i = 0; i < sc->n; i++) {
            const cdsr_slam_scan_t *s = &sc->scans[i].scan;
            for (int k = 0; k < s->nranges; k++) {
                double r = s->ranges[k];
                if (r <= 0.05 || r >= s->range_max || r > 30)
                    continue;
                double a = s->angle_min + k * s->angle_step;
                cdsr_vec2_t p = cdsr_pose2_to_world(traj[i], (cdsr_vec2_t){sc->sensor.x + r * cos(a),
                                                                            sc->sensor.y + r * sin(a)});
                cdsr_slam_img_line(img, PX(p.x), PY(p.y), PX(p.x), PY(p.y), 0xb0b0b0);
            }
        }
    }
    for (int i = 1; i < sc->n; i++)
        cdsr_slam_img_line(img, PX(traj[i - 1].x), PY(traj[i - 1].y), PX(traj[i].x), PY(traj[i].y), 0x2060ff);
    for (int i = 0; i < nseg; i++)
        cdsr_slam_img_line(img, PX(segs[i].seg.a.x), PY(segs[i].seg.a.y), PX(segs[i].seg.b.x),
                           PY(segs[i].seg.b.y), 0x000000);
    for (int i = 0; i < map->nobjects; i++) {
        const cdsr_polygon_t *f = &map->objects[i].footprint;
        for (int k = 0; k < f->n; k++) {
            cdsr_vec2_t a = f->v[k], b = f->v[(k + 1) % f->n];
            cdsr_slam_img_line(img, PX(a.x), PY(a.y), PX(b.x), PY(b.y), 0x00a000);
        }
    }
    char err[256];
    if (cdsr_slam_img_write_png(img, path, err, sizeof err) < 0)
        fprintf(stderr, "cdsr-slam-replay: %s\n", err);
    cdsr_slam_img_free(img);
    free(segs);
    cdsr_map_free(map);
}

int main(int argc, char **argv)
{
    const char *in = NULL, *out = NULL, *png = NULL, *gt = NULL;
    int points = 0, use_odom = 0, draw_gt = 0, print_map = 0;
    double perturb_frac = 0;
    cdsr_slam_params_t params;
    cdsr_slam_params_default(&params);
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h")) {
            usage(stdout);
            return 0;
        } else if (!strcmp(argv[i], "--print-map")) {
            print_map = 1;
        } else if (!strcmp(argv[i], "-o") && i + 1 < argc) {
            out = argv[++i];
        } else if (!strcmp(argv[i], "--png") && i + 1 < argc) {
            png = argv[++i];
        } else if (!strcmp(argv[i], "--gt") && i + 1 < argc) {
            gt = argv[++i];
        } else if (!strcmp(argv[i], "--set") && i + 1 < argc) {
            char name[64];
            double v;
            if (sscanf(argv[++i], "%63[^=]=%lf", name, &v) != 2 || cdsr_slam_params_set(&params, name, v) < 0) {
                fprintf(stderr, "cdsr-slam-replay: bad --set %s\n", argv[i]);
                return 2;
            }
        } else if (!strcmp(argv[i], "--perturb") && i + 1 < argc) {
            char *end;
            perturb_frac = strtod(argv[++i], &end);
            if (*end || !(perturb_frac > 0 && perturb_frac < 1)) {
                fprintf(stderr, "cdsr-slam-replay: --perturb wants a fraction in (0, 1)\n");
                return 2;
            }
        } else if (!strcmp(argv[i], "--points")) {
            points = 1;
        } else if (!strcmp(argv[i], "--box") && i + 1 < argc) {
            if (sscanf(argv[++i], "%lf,%lf,%lf,%lf", &box[0], &box[1], &box[2], &box[3]) != 4 ||
                !(box[2] > box[0]) || !(box[3] > box[1])) {
                fprintf(stderr, "cdsr-slam-replay: --box wants X0,Y0,X1,Y1\n");
                return 2;
            }
            have_box = 1;
        } else if (!strcmp(argv[i], "--draw-gt")) {
            draw_gt = 1;
        } else if (!strcmp(argv[i], "--odometry")) {
            use_odom = 1;
        } else if (argv[i][0] != '-' && !in) {
            in = argv[i];
        } else {
            usage(stderr);
            return 2;
        }
    }
    if (!in) {
        usage(stderr);
        return 2;
    }
    char err[512];
    cdsr_slam_scans_t sc;
    if (cdsr_slam_scans_read(in, &sc, err, sizeof err) < 0) {
        fprintf(stderr, "cdsr-slam-replay: %s\n", err);
        return 1;
    }
    if (perturb_frac > 0) {
        cdsr_slam_traj_t g;
        int rc = 1;
        if (!gt)
            fprintf(stderr, "cdsr-slam-replay: --perturb needs --gt\n");
        else if (cdsr_slam_traj_read(gt, &g, err, sizeof err) < 0)
            fprintf(stderr, "cdsr-slam-replay: %s\n", err);
        else {
            if (g.n != sc.n)
                fprintf(stderr, "cdsr-slam-replay: %s has %d poses for %d scans\n", gt, g.n, sc.n);
            else
                rc = perturb(&params, &sc, g.pose, perturb_frac);
            cdsr_slam_traj_free(&g);
        }
        cdsr_slam_scans_free(&sc);
        return rc;
    }
    cdsr_slam_t *slam = cdsr_slam_new(&params, sc.sensor, err, sizeof err);
    cdsr_pose2_t *est = malloc(sizeof *est * (size_t)(sc.n + 1));
    cdsr_pose2_t *odo = malloc(sizeof *odo * (size_t)(sc.n + 1));
    if (!slam || !est || !odo) {
        fprintf(stderr, "cdsr-slam-replay: %s\n", slam ? "out of memory" : err);
        return 1;
    }
    run_stats_t rs;
    double t0 = now_s();
    run(slam, &sc, est, odo, &rs);
    double dt = now_s() - t0;
    {
        cdsr_slam_graph_result_t gr;
        double g0 = now_s();
        int grc = cdsr_slam_graph_update(slam, &gr, err, sizeof err);
        double gms = 1e3 * (now_s() - g0);
        if (grc < 0)
            fprintf(stderr, "cdsr-slam-replay: pose graph: %s\n", err);
        else
            printf("slam_replay_graph_ms %.2f ms (CPU time; %d keyframes, %d Gauss-Newton steps, chi2 %.1f -> %.1f)\n", gms,
                   cdsr_slam_keyframes(slam, NULL, NULL, 0), gr.iterations, gr.chi2_before, gr.chi2_after);
    }
    cdsr_pose2_t *traj = use_odom ? odo : est;
    printf("slam_replay_scans %d scans\n", sc.n);
    printf("slam_replay_failed %d scans\n", rs.failed);
    printf("slam_replay_icp_applied %d scans\n", rs.icp_applied);
    printf("slam_replay_icp_seeded %d scans (the match also started from turned guesses)\n", rs.icp_seeded);
    printf("slam_replay_keyframes_deferred %d scans (a keyframe due, its pose unconfirmed and uncertain)\n",
           rs.key_deferred);
    printf("slam_replay_loops %d closures, the slowest scan with one %.2f ms (CPU time)\n", rs.loops, rs.loop_ms_max);
    printf("slam_replay_graph_applied %d times (the map re-anchored on an optimised pose graph; per time at most: "
           "%.2f ms CPU on its thread, %.2f ms waited for, the scan that applied it %.2f ms, the map moved %.4f m)\n",
           rs.graph_applied, rs.graph_cpu_ms_max, rs.graph_wait_ms_max, rs.graph_apply_ms_max, rs.graph_moved_m_max);
    printf("slam_replay_lines_matched %.1f %%\n", rs.lines ? 100.0 * rs.matched / rs.lines : 0.0);
    printf("slam_replay_landmarks %d lines\n", cdsr_slam_nlandmarks(slam));
    printf("slam_replay_segments %d segments\n", cdsr_slam_segments(slam, NULL, 0));
    {
        int ns = cdsr_slam_segments(slam, NULL, 0);
        cdsr_slam_segment_t *segs = malloc(sizeof *segs * (size_t)(ns + 1));
        if (segs) {
            cdsr_slam_segments(slam, segs, ns);
            /* The issue-17 test of one trace per wall. */
            int pairs[2 * 32];
            int nd = cdsr_slam_walls_doubled(segs, ns, 0.3, 5 * M_PI / 180, 0.0, pairs, 32);
            printf("slam_replay_doubled_walls %d pairs (parallel within 5 deg and 0.3 m, overlapping)\n", nd);
            for (int k = 0; print_map && k < nd && k < 32; k++) {
                const cdsr_segment_t *a = &segs[pairs[2 * k]].seg, *b = &segs[pairs[2 * k + 1]].seg;
                printf("# doubled (%.2f, %.2f)-(%.2f, %.2f) and (%.2f, %.2f)-(%.2f, %.2f)\n", a->a.x, a->a.y, a->b.x,
                       a->b.y, b->a.x, b->a.y, b->b.x, b->b.y);
            }
            free(segs);
        }
    }
    if (print_map) print_segments(slam);
    printf("slam_replay_hz %.0f scans/s (CPU time)\n", sc.n / (dt > 0 ? dt : 1e-9));
    int rc = 0;
    if (out) {
        FILE *f = fopen(out, "w");
        if (!f) {
            perror(out);
            rc = 1;
        } else {
            for (int i = 0; i < sc.n; i++)
                fprintf(f, "%lld %.6f %.6f %.6f\n", (long long)sc.scans[i].utime, traj[i].x, traj[i].y,
                        traj[i].theta);
            if (fclose(f) != 0)
                rc = 1;
        }
    }
    if (gt) {
        cdsr_slam_traj_t g;
        if (cdsr_slam_traj_read(gt, &g, err, sizeof err) < 0) {
            fprintf(stderr, "cdsr-slam-replay: %s\n", err);
            rc = 1;
        } else if (g.n != sc.n) {
            fprintf(stderr, "cdsr-slam-replay: %s has %d poses for %d scans\n", gt, g.n, sc.n);
            rc = 1;
        } else {
            double m, a;
            cdsr_slam_ate(est, g.pose, sc.n, &m, &a);
            printf("slam_ate_m %.4f m\nslam_ate_deg %.3f deg\n", m, a * 180 / M_PI);
            cdsr_slam_ate(odo, g.pose, sc.n, &m, &a);
            printf("odometry_ate_m %.4f m\nodometry_ate_deg %.3f deg\n", m, a * 180 / M_PI);
            keyframe_ate(slam, &sc, est, g.pose);
        }
        cdsr_slam_traj_free(&g);
    }
    if (png && draw_gt) {
        cdsr_slam_traj_t g;
        if (gt && cdsr_slam_traj_read(gt, &g, err, sizeof err) == 0 && g.n == sc.n) {
            draw(png, slam, &sc, g.pose, points);
            cdsr_slam_traj_free(&g);
        } else {
            fprintf(stderr, "cdsr-slam-replay: --draw-gt needs a matching --gt\n");
            rc = 1;
        }
    } else if (png) {
        draw(png, slam, &sc, traj, points);
    }
    free(est);
    free(odo);
    cdsr_slam_free(slam);
    cdsr_slam_scans_free(&sc);
    return rc;
}
