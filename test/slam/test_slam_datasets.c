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

#include "services/slam/noise.h"
#include "services/slam/scans_file.h"
#include "services/slam/slam.h"

#define DATASETS "../shared/datasets"

/* Runs the SLAM with default parameters over path; NULL (skipped) when the
 * file is absent. est gets the pose after every scan when not NULL. */
static cdsr_slam_t *replay_noisy(const char *path, int level, cdsr_slam_scans_t *sc, cdsr_pose2_t **est)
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
    cdsr_slam_t *s = cdsr_slam_new(NULL, sc->sensor, err, sizeof err);
    assert_non_null(s);
    if (est) *est = malloc(sizeof **est * (size_t)sc->n);
    for (int i = 0; i < sc->n; i++) {
        assert_int_equal(cdsr_slam_process(s, &sc->scans[i].scan, sc->scans[i].odom, err, sizeof err), 0);
        if (est) (*est)[i] = cdsr_slam_pose(s);
    }
    return s;
}

static cdsr_slam_t *replay(const char *path, cdsr_slam_scans_t *sc, cdsr_pose2_t **est)
{
    return replay_noisy(path, 0, sc, est);
}

/* Two segments of different landmarks are one wall mapped twice when they
 * face the same way within 10 degrees, the second lies within 1 m of the
 * first's line and they overlap by 0.5 m or more along it. */
static int doubled(const cdsr_slam_segment_t *a, const cdsr_slam_segment_t *b)
{
    if (a->rho == b->rho && a->alpha == b->alpha) return 0; /* pieces of one landmark */
    double da = fabs(cdsr_angle_wrap(a->alpha - b->alpha));
    if (da > M_PI / 2) da = M_PI - da;
    if (da > 10 * M_PI / 180) return 0;
    double c = cos(a->alpha), s = sin(a->alpha);
    if (fabs(b->seg.a.x * c + b->seg.a.y * s - a->rho) > 1.0 || fabs(b->seg.b.x * c + b->seg.b.y * s - a->rho) > 1.0)
        return 0;
    double u0 = -a->seg.a.x * s + a->seg.a.y * c, u1 = -a->seg.b.x * s + a->seg.b.y * c;
    double v0 = -b->seg.a.x * s + b->seg.a.y * c, v1 = -b->seg.b.x * s + b->seg.b.y * c;
    double overlap = fmin(fmax(u0, u1), fmax(v0, v1)) - fmax(fmin(u0, u1), fmin(v0, v1));
    return overlap >= 0.5;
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
    int twice = 0;
    for (int i = 0; i < n; i++) {
        length += cdsr_vec2_dist(segs[i].seg.a, segs[i].seg.b);
        for (int j = i + 1; j < n; j++)
            if (doubled(&segs[i], &segs[j])) {
                print_message("doubled: (%.2f, %.2f)-(%.2f, %.2f) and (%.2f, %.2f)-(%.2f, %.2f)\n", segs[i].seg.a.x,
                              segs[i].seg.a.y, segs[i].seg.b.x, segs[i].seg.b.y, segs[j].seg.a.x, segs[j].seg.a.y,
                              segs[j].seg.b.x, segs[j].seg.b.y);
                twice++;
            }
    }
    assert_int_equal(twice, 0);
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
static int simul_ate(int level, double *m, double *om)
{
    cdsr_slam_scans_t sc;
    cdsr_pose2_t *est = NULL;
    cdsr_slam_t *s = replay_noisy(DATASETS "/simul.scans.txt", level, &sc, &est);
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
    free(odo);
    free(est);
    cdsr_slam_traj_free(&gt);
    cdsr_slam_free(s);
    cdsr_slam_scans_free(&sc);
    return 0;
}

/* The target: 0.05 m (measured 0.0426 m; MRPT icp-slam with its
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
 * and 0.2683 m. Measured here 0.0427 and 0.1251 m. */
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

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sena_walls_mapped_once),
        cmocka_unit_test(test_simul_ate_beats_mrpt),
        cmocka_unit_test(test_simul_noisy_beats_mrpt),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
