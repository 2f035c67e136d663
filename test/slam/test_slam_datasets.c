/* cdsr_slam on the recorded datasets (../shared/datasets, skipped when
 * absent): the real sena loop maps each wall once after the loop closes,
 * and the simulated office run `simul` is tracked at least as well as
 * MRPT's icp-slam (0.073 m in the issue; 0.0873 m on our rawlog of it), also
 * on the logs cdsr-slam-noise derives from it. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "services/slam/graph.h"
#include "services/slam/noise.h"
#include "services/slam/scans_file.h"
#include "services/slam/slam.h"
#include "services/slam/walls.h"

#define DATASETS "../shared/datasets"

/* What the last replay_noisy() saw of the pose graph: the times the map was
 * re-anchored on it and the farthest one of them moved it; and the
 * keyframes that waited for a confirmed pose. */
static int graph_applied;
static double graph_moved_max;
static int keys_deferred;

/* Runs the SLAM with parameters p (NULL: the defaults) over path; NULL
 * (skipped) when the file is absent. est gets the pose after every scan
 * when not NULL. */
static cdsr_slam_t *replay_with(const char *path, int level, const cdsr_slam_params_t *p, cdsr_slam_scans_t *sc,
                                cdsr_pose2_t **est)
{
    char err[512];
    if (cdsr_slam_scans_read(path, sc, err, sizeof err) != 0) {
        print_message("skipping: %s\n", err);
        return NULL;
    }
    cdsr_slam_noise_t nz;
    if (level) {
        assert_int_equal(cdsr_slam_noise_preset(level, &nz), 0);
        assert_int_equal(cdsr_slam_noise_apply(&nz, sc), 0);
    }
    cdsr_slam_t *s = cdsr_slam_new(p, sc->sensor, err, sizeof err);
    assert_non_null(s);
    if (est) *est = malloc(sizeof **est * (size_t)sc->n);
    graph_applied = 0;
    graph_moved_max = 0;
    keys_deferred = 0;
    for (int i = 0; i < sc->n; i++) {
        assert_int_equal(cdsr_slam_process(s, &sc->scans[i].scan, sc->scans[i].odom, err, sizeof err), 0);
        if (est) (*est)[i] = cdsr_slam_pose(s);
        cdsr_slam_stats_t st = cdsr_slam_last_stats(s);
        graph_applied += st.graph_applied;
        graph_moved_max = fmax(graph_moved_max, st.graph_moved_m);
        keys_deferred += st.key_deferred;
    }
    return s;
}

static cdsr_slam_t *replay_noisy(const char *path, int level, cdsr_slam_scans_t *sc, cdsr_pose2_t **est)
{
    return replay_with(path, level, NULL, sc, est);
}

static cdsr_slam_t *replay(const char *path, cdsr_slam_scans_t *sc, cdsr_pose2_t **est)
{
    return replay_noisy(path, 0, sc, est);
}

static void test_sena_walls_mapped_once(void **state)
{
    (void)state;
    cdsr_slam_scans_t sc;
    cdsr_slam_t *s = replay(DATASETS "/sena.scans.txt", &sc, NULL);
    if (!s) return;
    cdsr_slam_segment_t segs[512];
    int n = cdsr_slam_segments(s, segs, 512);
    assert_in_range(n, 1, 512);
    double length = 0;
    for (int i = 0; i < n; i++)
        length += cdsr_vec2_dist(segs[i].seg.a, segs[i].seg.b);
    /* One wall mapped twice: within 10 degrees, 1 m, overlapping by 0.5 m;
     * and the issue's test: within 5 degrees and 0.3 m, overlapping at all. */
    int pairs[2 * 16];
    int wide = cdsr_slam_walls_doubled(segs, n, 1.0, 10 * M_PI / 180, 0.5, pairs, 16);
    int issue = cdsr_slam_walls_doubled(segs, n, 0.3, 5 * M_PI / 180, 0.0, NULL, 0);
    for (int k = 0; k < wide && k < 16; k++) {
        const cdsr_segment_t *a = &segs[pairs[2 * k]].seg, *b = &segs[pairs[2 * k + 1]].seg;
        print_message("doubled: (%.2f, %.2f)-(%.2f, %.2f) and (%.2f, %.2f)-(%.2f, %.2f)\n", a->a.x, a->a.y, a->b.x,
                      a->b.y, b->a.x, b->a.y, b->b.x, b->b.y);
    }
    assert_int_equal(wide, 0);
    assert_int_equal(issue, 0);
    /* Not by mapping little: measured 26 segments, 130 m. (The map before the
     * loop-closing changes had 47 segments, 229 m: every wall of this one
     * plus 57 m of rotated copies, smeared points showing why.) */
    print_message("sena: %d segments, %.1f m\n", n, length);
    assert_true(n >= 20);
    assert_true(length >= 110);
    cdsr_slam_free(s);
    cdsr_slam_scans_free(&sc);
}

/* simul's ATE at a noise level of cdsr-slam-noise (0: as recorded). */
/* simul drives its loop more than once: the pose graph gets loop edges
 * (27 measured), each optimisation re-anchors the map during the run (22
 * times; the map moved 7.5 cm at most), and the graph's keyframes after
 * the last one are as close to the truth as the filter had them (measured
 * 0.0485 against 0.0488 m; within 5%, as the two differ by chance). */
static void graph_check(cdsr_slam_t *s, const cdsr_slam_scans_t *sc, const cdsr_pose2_t *est, const cdsr_pose2_t *gt)
{
    char err[512];
    assert_true(cdsr_slam_loops(s) >= 10);
    print_message("simul pose graph: re-anchored %d times, by %.4f m at most\n", graph_applied, graph_moved_max);
    assert_true(graph_applied >= 10);
    assert_true(graph_moved_max > 0.005 && graph_moved_max < 0.2);
    assert_in_range(cdsr_slam_graph_update(s, NULL, err, sizeof err), 0, 1);
    int nk = cdsr_slam_keyframes(s, NULL, NULL, 0);
    cdsr_pose2_t *kp = malloc(sizeof *kp * (size_t)nk * 3);
    int64_t *kt = malloc(sizeof *kt * (size_t)nk);
    cdsr_slam_keyframes(s, kp, kt, nk);
    int m = 0;
    for (int k = 0, i = 0; k < nk; k++) {
        while (i < sc->n && sc->scans[i].scan.utime != kt[k]) i++;
        assert_true(i < sc->n);
        kp[m] = kp[k], kp[nk + m] = est[i], kp[2 * nk + m] = gt[i];
        m++;
    }
    double before, after, r;
    cdsr_slam_ate(kp + nk, kp + 2 * nk, m, &before, &r);
    cdsr_slam_ate(kp, kp + 2 * nk, m, &after, &r);
    print_message("simul pose graph: %d loops, keyframe ATE %.4f -> %.4f m\n", cdsr_slam_loops(s), before, after);
    assert_true(after <= 1.05 * before);
    free(kp);
    free(kt);
}

static int simul_ate_with(int level, const cdsr_slam_params_t *p, double *m, double *om)
{
    cdsr_slam_scans_t sc;
    cdsr_pose2_t *est = NULL;
    cdsr_slam_t *s = replay_with(DATASETS "/simul.scans.txt", level, p, &sc, &est);
    if (!s) return -1;
    cdsr_slam_traj_t gt;
    char err[512];
    assert_int_equal(cdsr_slam_traj_read(DATASETS "/simul.gt.txt", &gt, err, sizeof err), 0);
    assert_int_equal(gt.n, sc.n);
    double a, oa;
    cdsr_slam_ate(est, gt.pose, sc.n, m, &a);
    cdsr_pose2_t *odo = malloc(sizeof *odo * (size_t)sc.n);
    for (int i = 0; i < sc.n; i++) odo[i] = sc.scans[i].odom;
    cdsr_slam_ate(odo, gt.pose, sc.n, om, &oa);
    print_message("simul level %d: ATE %.4f m, %.3f deg (odometry %.3f m)\n", level, *m, a * 180 / M_PI, *om);
    if (level == 0 && !p) {
        /* The optimisations run on their own thread and are applied a fixed
         * number of scans after they start: a second run gives the same
         * poses to the bit, however the threads were scheduled. */
        cdsr_slam_scans_t sc2;
        cdsr_pose2_t *est2 = NULL;
        cdsr_slam_t *s2 = replay_noisy(DATASETS "/simul.scans.txt", 0, &sc2, &est2);
        assert_non_null(s2);
        assert_memory_equal(est, est2, sizeof *est * (size_t)sc.n);
        cdsr_slam_free(s2);
        cdsr_slam_scans_free(&sc2);
        free(est2);
        graph_check(s, &sc, est, gt.pose);
    }
    free(odo);
    free(est);
    cdsr_slam_traj_free(&gt);
    cdsr_slam_free(s);
    cdsr_slam_scans_free(&sc);
    return 0;
}

static int simul_ate(int level, double *m, double *om)
{
    return simul_ate_with(level, NULL, m, om);
}

/* The issue's target: 0.05 m (measured 0.0399 m, 0.0426 m before the map was re-anchored; MRPT icp-slam with its
 * LM demo settings, on our rawlog of the same file, 0.0873 m). */
static void test_simul_ate_beats_mrpt(void **state)
{
    (void)state;
    double m, om;
    if (simul_ate(0, &m, &om) < 0) return;
    assert_true(m <= 0.05);
    assert_true(om > 5.0); /* the data are the hard ones: odometry alone is metres off */
}

/* The derived noisy logs (cdsr-slam-noise --level 3 and 10) against MRPT
 * icp-slam (LM) on the same files, tools/mrpt/icp-slam-compare.sh: 0.0888
 * and 0.2683 m. Measured here 0.0507 and 0.1221 m (0.0431 and 0.1251 m before the
 * map was re-anchored on the pose graph). */
static void test_simul_noisy_beats_mrpt(void **state)
{
    (void)state;
    double m, om;
    if (simul_ate(3, &m, &om) < 0) return;
    assert_true(m < 0.0888);
    assert_true(om > 10.0);
    assert_int_equal(simul_ate(10, &m, &om), 0);
    assert_true(m < 0.2683);
    assert_true(om > 10.0);
}

/* Level 10 with a one-cell search (a 10% change of icp_search_cells, the
 * perturbation's worst on 2026-12-24): after the log's 2.3 s gap at scan
 * 248 every start of the scan match fails at a junction, and the points
 * laid down from the odometry's pose (4.4 degrees off) held the error for
 * the rest of the tour, 0.80 m ATE. The keyframes that wait for a
 * confirmed pose (5 measured) keep it to 0.168 m; at the defaults none
 * waits and nothing changes (the level-10 test above). */
static void test_simul_noisy_unconfirmed_keyframes_wait(void **state)
{
    (void)state;
    cdsr_slam_params_t p;
    cdsr_slam_params_default(&p);
    p.icp_search_cells = 1;
    double m, om;
    if (simul_ate_with(10, &p, &m, &om) < 0) return;
    print_message("simul level 10, icp_search_cells 1: %d keyframes waited\n", keys_deferred);
    assert_true(keys_deferred >= 1);
    assert_true(m < 0.3);
    assert_int_equal(simul_ate(10, &m, &om), 0);
    assert_int_equal(keys_deferred, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sena_walls_mapped_once),
        cmocka_unit_test(test_simul_ate_beats_mrpt),
        cmocka_unit_test(test_simul_noisy_beats_mrpt),
        cmocka_unit_test(test_simul_noisy_unconfirmed_keyframes_wait),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
