/* cdsr-slam-noise's model (services/slam/noise.h) on a synthetic log: each
 * degradation measured against what was asked, the same seed giving the
 * same log, and the text format written and read back. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <cmocka.h>

#include "services/slam/noise.h"
#include "services/slam/scans_file.h"

#define NS 200
#define NB 361
#define R0 5.0f

/* NS scans of NB beams all at R0 (a round room), the robot moving 0.1 m
 * straight ahead each scan. */
static void make_log(cdsr_slam_scans_t *sc)
{
    memset(sc, 0, sizeof *sc);
    sc->sensor = (cdsr_pose2_t){0.2, 0, 0};
    sc->n = NS;
    sc->scans = calloc(NS, sizeof *sc->scans);
    sc->ranges = malloc(sizeof *sc->ranges * NS * NB);
    assert_non_null(sc->scans);
    assert_non_null(sc->ranges);
    for (int i = 0; i < NS; i++) {
        for (int k = 0; k < NB; k++)
            sc->ranges[i * NB + k] = R0;
        sc->scans[i].utime = 1000000 + 50000 * i;
        sc->scans[i].odom = (cdsr_pose2_t){0.1 * i, 0, 0};
        sc->scans[i].scan = (cdsr_slam_scan_t){sc->scans[i].utime, NB, sc->ranges + i * NB, -M_PI / 2, M_PI / (NB - 1), 80.0};
    }
}

static void test_range_noise_drop_spurious(void **state)
{
    (void)state;
    cdsr_slam_scans_t sc;
    make_log(&sc);
    /* The range noise alone first. */
    cdsr_slam_noise_t n = {.range_sigma = 0.03, .seed = 7};
    assert_int_equal(cdsr_slam_noise_apply(&n, &sc), 0);
    double s = 0, s2 = 0, N = NS * NB;
    for (int i = 0; i < NS * NB; i++) {
        s += sc.ranges[i] - R0;
        s2 += (sc.ranges[i] - R0) * (sc.ranges[i] - R0);
    }
    double mean = s / N, sd = sqrt(s2 / N - mean * mean);
    /* 72,200 beams: the standard error of sd is 0.03 / sqrt(2 N), 0.3 %. */
    assert_true(fabs(mean) < 0.0005);
    assert_true(sd > 0.0297 && sd < 0.0303);
    cdsr_slam_scans_free(&sc);

    make_log(&sc);
    n = (cdsr_slam_noise_t){.drop = 0.1, .spurious = 0.05, .range_min = 0.1, .seed = 7};
    assert_int_equal(cdsr_slam_noise_apply(&n, &sc), 0);
    int zero = 0, shorter = 0, other = 0;
    for (int i = 0; i < NS * NB; i++) {
        double r = sc.ranges[i];
        if (r == 0)
            zero++;
        else if (r == R0)
            ;
        else if (r < R0 && r >= 0.1)
            shorter++;
        else
            other++;
    }
    print_message("dropped %.4f, short %.4f, other %d\n", zero / N, shorter / N, other);
    /* A dropped beam stays 0 unless a spurious return replaces it (then
     * it is short of the 8 m a missing return stands for, or of R0). */
    double pz = 0.1 * 0.95, ps = 0.05;
    assert_true(zero / N > 0.97 * pz && zero / N < 1.03 * pz);
    assert_true(shorter + other > 0.97 * ps * N && shorter + other < 1.03 * ps * N);
    assert_true(other < 0.1 * 0.05 * 0.7 * N);
    cdsr_slam_scans_free(&sc);
}

static void test_odometry_scale_and_drift(void **state)
{
    (void)state;
    cdsr_slam_scans_t sc;
    make_log(&sc);
    /* 19.9 m straight: 5 % long, and a heading bias of 0.001 rad/m turns
     * the path left by 0.0199 rad in all; no random part. */
    cdsr_slam_noise_t n = {.odo_scale = 0.05, .odo_drift_per_m = 0.001};
    assert_int_equal(cdsr_slam_noise_apply(&n, &sc), 0);
    cdsr_pose2_t last = sc.scans[NS - 1].odom;
    assert_float_equal(last.theta, 0.001 * 0.1 * (NS - 1), 1e-9);
    assert_float_equal(hypot(last.x, last.y), 0.105 * (NS - 1), 1e-3);
    /* Bent left: the end lies above the x axis by about L^2 k / 2. */
    assert_float_equal(last.y, 0.105 * 0.1 * 0.001 * (NS - 1) * (NS - 2) / 2, 1e-3);
    assert_true(last.y > 0.1);
    cdsr_slam_scans_free(&sc);
}

static void test_same_seed_same_log(void **state)
{
    (void)state;
    cdsr_slam_scans_t a, b, c;
    make_log(&a);
    make_log(&b);
    make_log(&c);
    cdsr_slam_noise_t n;
    assert_int_equal(cdsr_slam_noise_preset(3, &n), 0);
    assert_float_equal(n.range_sigma, 0.03, 1e-12);
    assert_int_equal(cdsr_slam_noise_apply(&n, &a), 0);
    assert_int_equal(cdsr_slam_noise_apply(&n, &b), 0);
    n.seed++;
    assert_int_equal(cdsr_slam_noise_apply(&n, &c), 0);
    assert_memory_equal(a.ranges, b.ranges, sizeof *a.ranges * NS * NB);
    assert_memory_not_equal(a.ranges, c.ranges, sizeof *a.ranges * NS * NB);
    for (int i = 0; i < NS; i++) {
        assert_true(a.scans[i].odom.x == b.scans[i].odom.x && a.scans[i].odom.theta == b.scans[i].odom.theta);
    }
    assert_int_equal(cdsr_slam_noise_preset(2, &n), -1);
    n.drop = 1.5;
    assert_int_equal(cdsr_slam_noise_apply(&n, &a), -1);
    n.drop = 0;
    n.range_sigma = NAN;
    assert_int_equal(cdsr_slam_noise_apply(&n, &a), -1);
    cdsr_slam_scans_free(&a);
    cdsr_slam_scans_free(&b);
    cdsr_slam_scans_free(&c);
}

static void test_write_read_back(void **state)
{
    (void)state;
    cdsr_slam_scans_t a, b;
    make_log(&a);
    cdsr_slam_noise_t n;
    assert_int_equal(cdsr_slam_noise_preset(10, &n), 0);
    assert_int_equal(cdsr_slam_noise_apply(&n, &a), 0);
    char path[] = "/tmp/cdsr-slam-noise-XXXXXX", err[512];
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    close(fd);
    assert_int_equal(cdsr_slam_scans_write(path, &a, "# a test log\n", err, sizeof err), 0);
    assert_int_equal(cdsr_slam_scans_read(path, &b, err, sizeof err), 0);
    unlink(path);
    assert_int_equal(b.n, NS);
    assert_float_equal(b.sensor.x, 0.2, 1e-9);
    for (int i = 0; i < NS; i++) {
        assert_true(b.scans[i].utime == a.scans[i].utime);
        assert_int_equal(b.scans[i].scan.nranges, NB);
        assert_float_equal(b.scans[i].odom.theta, a.scans[i].odom.theta, 1e-6);
        assert_float_equal(b.scans[i].scan.angle_step, a.scans[i].scan.angle_step, 1e-9);
        for (int k = 0; k < NB; k++)
            assert_float_equal(b.scans[i].scan.ranges[k], a.scans[i].scan.ranges[k], 0.0006);
    }
    cdsr_slam_scans_free(&a);
    cdsr_slam_scans_free(&b);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_range_noise_drop_spurious),
        cmocka_unit_test(test_odometry_scale_and_drift),
        cmocka_unit_test(test_same_seed_same_log),
        cmocka_unit_test(test_write_read_back),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
