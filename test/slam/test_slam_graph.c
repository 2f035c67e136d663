/* cdsr_slam_graph (services/slam/graph.h): a hand-made loop. A 10 m square
 * driven in 40 one-metre steps whose odometry turns a known delta too far
 * at every step: dead reckoning ends metres from the start; one loop edge
 * (end = start) and the optimisation must bring the end back within a
 * tolerance computed from the edges' information, not chosen. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>
#include <cmocka.h>

#include "services/slam/graph.h"

#define SIDE 10
#define NSTEP (4 * SIDE)
#define DELTA 0.008   /* heading error of every odometry step [rad] */
#define SO_XY 0.05    /* odometry std. devs. */
#define SO_TH 0.01
#define SL_XY 0.01    /* loop closure std. devs. */
#define SL_TH 0.002

/* True pose k: along the square's sides, heading along its side (a corner
 * already faces the next side: the step onto it turns a quarter). */
static void truth(int k, double x[3])
{
    static const double cx[4] = {0, SIDE, SIDE, 0}, cy[4] = {0, 0, SIDE, SIDE};
    int side = (k / SIDE) % 4, t = k % SIDE;
    double th = side * M_PI / 2;
    x[0] = cx[side] + t * cos(th);
    x[1] = cy[side] + t * sin(th);
    x[2] = atan2(sin(th), cos(th));
}

/* The odometry step k -> k+1 in k's frame: the true one, heading off by
 * DELTA. */
static void odometry(int k, double z[3])
{
    double a[3], b[3];
    truth(k, a);
    truth(k + 1, b);
    double c = cos(a[2]), s = sin(a[2]), dx = b[0] - a[0], dy = b[1] - a[1];
    z[0] = c * dx + s * dy;
    z[1] = -s * dx + c * dy;
    z[2] = atan2(sin(b[2] - a[2]), cos(b[2] - a[2])) + DELTA;
}

static void compose(const double a[3], const double z[3], double out[3])
{
    double c = cos(a[2]), s = sin(a[2]);
    out[0] = a[0] + c * z[0] - s * z[1];
    out[1] = a[1] + s * z[0] + c * z[1];
    out[2] = atan2(sin(a[2] + z[2]), cos(a[2] + z[2]));
}

static void diag_info(double sxy, double sth, double info[9])
{
    for (int i = 0; i < 9; i++)
        info[i] = 0;
    info[0] = info[4] = 1 / (sxy * sxy);
    info[8] = 1 / (sth * sth);
}

/* The square's graph, nodes at the dead-reckoned poses. */
static cdsr_slam_graph_t *square(void)
{
    char err[160];
    cdsr_slam_graph_t *g = cdsr_slam_graph_new(NSTEP + 1, NSTEP + 4);
    assert_non_null(g);
    double x[3] = {0, 0, 0}, info[9];
    assert_int_equal(cdsr_slam_graph_add_node(g, x), 0);
    diag_info(SO_XY, SO_TH, info);
    for (int k = 0; k < NSTEP; k++) {
        double z[3], nx[3];
        odometry(k, z);
        compose(x, z, nx);
        assert_int_equal(cdsr_slam_graph_add_node(g, nx), k + 1);
        assert_true(cdsr_slam_graph_add_edge(g, k, k + 1, z, info, 0, err, sizeof err) >= 0);
        x[0] = nx[0], x[1] = nx[1], x[2] = nx[2];
    }
    return g;
}

static double pos_err(const cdsr_slam_graph_t *g, int k)
{
    double x[3], t[3];
    cdsr_slam_graph_node(g, k, x);
    truth(k, t);
    return hypot(x[0] - t[0], x[1] - t[1]);
}

static double max_pos_err(const cdsr_slam_graph_t *g)
{
    double m = 0;
    for (int k = 0; k <= NSTEP; k++)
        m = fmax(m, pos_err(g, k));
    return m;
}

static void test_loop_closure_brings_the_end_back(void **state)
{
    (void)state;
    char err[160];
    cdsr_slam_graph_t *g = square();
    double end[3];
    cdsr_slam_graph_node(g, NSTEP, end);
    double drift = hypot(end[0], end[1]);
    /* Dead reckoning: 40 steps of 0.008 rad turn the square into a spiral
     * whose end is over two metres off (2.17 m). */
    assert_true(drift > 2.0);
    double before = max_pos_err(g);

    double z[3] = {0, 0, 0}, info[9];
    diag_info(SL_XY, SL_TH, info);
    assert_true(cdsr_slam_graph_add_edge(g, 0, NSTEP, z, info, 0, err, sizeof err) >= 0);
    cdsr_slam_graph_result_t r;
    assert_int_equal(cdsr_slam_graph_optimize(g, 20, &r, err, sizeof err), 0);
    assert_true(r.converged);
    assert_true(r.chi2_after < r.chi2_before);

    /* The tolerance: the true poses satisfy every edge but the odometry's
     * heading, so their cost is NSTEP (DELTA / SO_TH)^2; the optimum costs
     * no more, and so its loop edge alone costs no more, which bounds the
     * end's distance from the start by SL_XY sqrt(that cost) and its
     * heading by SL_TH sqrt(that cost). */
    double chi2_truth = NSTEP * (DELTA / SO_TH) * (DELTA / SO_TH);
    assert_true(r.chi2_after <= chi2_truth * (1 + 1e-9));
    cdsr_slam_graph_node(g, NSTEP, end);
    assert_true(hypot(end[0], end[1]) <= SL_XY * sqrt(chi2_truth));
    assert_true(fabs(end[2]) <= SL_TH * sqrt(chi2_truth));
    /* And the whole loop, not only its end, is pulled back towards the
     * truth: every odometry edge's error is at most sqrt(cost) of its
     * std. devs., so a node k steps from either end is off by at most
     * about min(k, NSTEP - k) of them; the bound over the loop is the
     * middle's, well under the dead-reckoned error. */
    double after = max_pos_err(g);
    assert_true(after < 0.25 * before);
    cdsr_slam_graph_free(g);
}

/* A false closure (the far corner said to be the start) with a Cauchy
 * kernel: the true closure and the odometry outvote it, so the end still
 * closes within the tolerance above; without the kernel it drags the
 * loop metres off. */
static void test_robust_kernel_outvotes_a_false_closure(void **state)
{
    (void)state;
    char err[160];
    double z[3] = {0, 0, 0}, info[9], end[3];
    diag_info(SL_XY, SL_TH, info);
    double chi2_truth = NSTEP * (DELTA / SO_TH) * (DELTA / SO_TH);
    for (int robust = 0; robust <= 1; robust++) {
        cdsr_slam_graph_t *g = square();
        assert_true(cdsr_slam_graph_add_edge(g, 0, NSTEP, z, info, robust ? 3.0 : 0, err, sizeof err) >= 0);
        int bad = cdsr_slam_graph_add_edge(g, 0, NSTEP / 2, z, info, robust ? 3.0 : 0, err, sizeof err);
        assert_true(bad >= 0);
        assert_int_equal(cdsr_slam_graph_optimize(g, 50, NULL, err, sizeof err), 0);
        cdsr_slam_graph_node(g, NSTEP, end);
        double far = pos_err(g, NSTEP / 2);
        if (robust) {
            assert_true(hypot(end[0], end[1]) <= SL_XY * sqrt(chi2_truth));
            assert_true(far < 1.0);
            /* The false edge is left unsatisfied: far outside its 3 sigma. */
            assert_true(cdsr_slam_graph_edge_chi2(g, bad) > 100);
        } else {
            assert_true(far > 5.0);
        }
        cdsr_slam_graph_free(g);
    }
}

static void test_bad_input_is_refused(void **state)
{
    (void)state;
    char err[160];
    cdsr_slam_graph_t *g = cdsr_slam_graph_new(2, 1);
    double x[3] = {0, 0, 0}, z[3] = {1, 0, 0}, info[9];
    diag_info(0.1, 0.1, info);
    assert_int_equal(cdsr_slam_graph_add_node(g, x), 0);
    x[0] = NAN;
    assert_int_equal(cdsr_slam_graph_add_node(g, x), -1);
    x[0] = 1;
    assert_int_equal(cdsr_slam_graph_add_node(g, x), 1);
    assert_int_equal(cdsr_slam_graph_add_node(g, x), -1); /* full */
    assert_int_equal(cdsr_slam_graph_add_edge(g, 0, 2, z, info, 0, err, sizeof err), -1);
    assert_int_equal(cdsr_slam_graph_add_edge(g, 1, 1, z, info, 0, err, sizeof err), -1);
    info[8] = -1;
    assert_int_equal(cdsr_slam_graph_add_edge(g, 0, 1, z, info, 0, err, sizeof err), -1);
    assert_non_null(strstr(err, "positive definite"));
    info[8] = 100;
    info[1] = 5; /* not symmetric */
    assert_int_equal(cdsr_slam_graph_add_edge(g, 0, 1, z, info, 0, err, sizeof err), -1);
    info[1] = 0;
    assert_int_equal(cdsr_slam_graph_add_edge(g, 0, 1, z, info, 0, err, sizeof err), 0);
    assert_int_equal(cdsr_slam_graph_add_edge(g, 0, 1, z, info, 0, err, sizeof err), -1); /* full */
    /* One exact edge: one step puts node 1 where it says. */
    x[0] = 0.5, x[1] = 0.2, x[2] = 0.1;
    cdsr_slam_graph_set_node(g, 1, x);
    assert_int_equal(cdsr_slam_graph_optimize(g, 10, NULL, err, sizeof err), 0);
    cdsr_slam_graph_node(g, 1, x);
    assert_true(fabs(x[0] - 1) < 1e-9 && fabs(x[1]) < 1e-9 && fabs(x[2]) < 1e-9);
    cdsr_slam_graph_free(g);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_loop_closure_brings_the_end_back),
        cmocka_unit_test(test_robust_kernel_outvotes_a_false_closure),
        cmocka_unit_test(test_bad_input_is_refused),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
