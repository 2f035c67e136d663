/* Re-anchoring the map on an optimised pose graph (issue 17): the EKF's
 * lines and pose, the point map's cells and the fused objects each moved by
 * a rigid motion of the plane, checked against hand-computed values; the
 * graph's copy that an optimisation runs on. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "services/slam/ekf.h"
#include "services/slam/graph.h"
#include "services/slam/icp.h"
#include "services/slam/slam.h"
#include "services/slam/slam_objects.h"

/* The robot at (1, 0, 0), pose variances (0.01, 0.04, 0.001), sees the
 * line x = 3 (robot frame rho 2, alpha 0): in the map rho 3, alpha 0. */
static cdsr_slam_ekf_t *one_line_filter(void)
{
    double pose[3] = {1, 0, 0}, cov[9] = {0.01, 0, 0, 0, 0.04, 0, 0, 0, 0.001};
    cdsr_slam_ekf_t *e = cdsr_slam_ekf_new(4, pose, cov);
    assert_non_null(e);
    double z[2] = {2, 0}, R[4] = {0.01, 0, 0, 0.0004};
    assert_int_equal(cdsr_slam_ekf_add(e, z, R), 0);
    return e;
}

/* Turned by 90 degrees about the origin: the line x = 3 becomes y = 3
 * (rho 3, alpha pi/2), the robot (1, 0, 0) goes to (0, 1, pi/2), and its
 * x and y variances swap. */
static void test_ekf_move_turns_pose_and_line(void **state)
{
    (void)state;
    cdsr_slam_ekf_t *e = one_line_filter();
    double z[2], c[4], pose[3], pc[9], before[4];
    cdsr_slam_ekf_landmark(e, 0, z, before);
    double quarter[3] = {0, 0, M_PI / 2};
    assert_int_equal(cdsr_slam_ekf_move(e, quarter, quarter), 0);
    cdsr_slam_ekf_pose(e, pose, pc);
    assert_float_equal(pose[0], 0, 1e-12);
    assert_float_equal(pose[1], 1, 1e-12);
    assert_float_equal(pose[2], M_PI / 2, 1e-12);
    double vx = pc[0], vy = pc[4];
    cdsr_slam_ekf_landmark(e, 0, z, c);
    assert_float_equal(z[0], 3, 1e-12);
    assert_float_equal(z[1], M_PI / 2, 1e-12);
    /* A turn about the origin moves no line along its normal: J = I. */
    for (int i = 0; i < 4; i++)
        assert_float_equal(c[i], before[i], 1e-15);
    /* Before the move the pose's variances were (x, y) = (a, b); now (b, a). */
    cdsr_slam_ekf_free(e);
    e = one_line_filter();
    cdsr_slam_ekf_pose(e, pose, pc);
    assert_float_equal(vx, pc[4], 1e-15);
    assert_float_equal(vy, pc[0], 1e-15);
    cdsr_slam_ekf_free(e);
}

/* Shifted by (0.5, 1): the pose to (1.5, 1, 0); the line x = 3 to x = 3.5
 * (rho 3.5), and its covariance through J = [1 1; 0 1] (d rho' / d alpha =
 * -sin(0) 0.5 + cos(0) 1 = 1): C = [a b; b c] -> [a + 2b + c, b + c; b + c, c]. */
static void test_ekf_move_shifts_pose_and_line(void **state)
{
    (void)state;
    cdsr_slam_ekf_t *e = one_line_filter();
    double z[2], c0[4], c[4], pose[3], pc[9];
    cdsr_slam_ekf_landmark(e, 0, z, c0);
    double shift[3] = {0.5, 1, 0};
    assert_int_equal(cdsr_slam_ekf_move(e, shift, shift), 0);
    cdsr_slam_ekf_pose(e, pose, pc);
    assert_float_equal(pose[0], 1.5, 1e-12);
    assert_float_equal(pose[1], 1, 1e-12);
    assert_float_equal(pose[2], 0, 1e-12);
    cdsr_slam_ekf_landmark(e, 0, z, c);
    assert_float_equal(z[0], 3.5, 1e-12);
    assert_float_equal(z[1], 0, 1e-12);
    assert_float_equal(c[0], c0[0] + 2 * c0[1] + c0[3], 1e-15);
    assert_float_equal(c[1], c0[1] + c0[3], 1e-15);
    assert_float_equal(c[2], c0[1] + c0[3], 1e-15);
    assert_float_equal(c[3], c0[3], 1e-15);
    cdsr_slam_ekf_free(e);
}

/* A wall x = 2 from y = -1 to 1 and a wall y = 1.5 from x = 0 to 2, 1 cm
 * apart, normals facing the robot at the origin. */
static int corner_points(double *xy, double *nxy)
{
    int n = 0;
    for (int i = 0; i <= 200; i++, n++) {
        xy[2 * n] = 2, xy[2 * n + 1] = -1 + 0.01 * i;
        nxy[2 * n] = -1, nxy[2 * n + 1] = 0;
    }
    for (int i = 0; i < 200; i++, n++) {
        xy[2 * n] = 0.01 * i, xy[2 * n + 1] = 1.5;
        nxy[2 * n] = 0, nxy[2 * n + 1] = -1;
    }
    return n;
}

/* A map of 5 cm cells (averaging over 30 keyframes or not) with the
 * corner laid down by keyframe 0 from the origin. */
static cdsr_slam_icp_t *corner_map(int accumulate, double *xy, double *nxy, int *n)
{
    *n = corner_points(xy, nxy);
    cdsr_slam_icp_t *m = cdsr_slam_icp_new(0.05);
    assert_non_null(m);
    if (accumulate)
        cdsr_slam_icp_accumulate(m, 30);
    double cov[9] = {0};
    assert_int_equal(cdsr_slam_icp_insert(m, (cdsr_pose2_t){0, 0, 0}, cov, xy, nxy, *n), 0);
    return m;
}

/* The points a keyframe laid down move with it: after moving keyframe 0 by
 * (0.3, -0.2, 0.1), its own scan fits the map from (0.3, -0.2, 0.1) as it
 * fitted from where it was taken, and no longer fits from there. The turn
 * puts some cells' points into cells others took (10 of 81 here, 5 cm
 * cells): they go to a free cell beside, where a match still looks, and
 * none is lost. */
static void test_icp_move_carries_cells(void **state)
{
    (void)state;
    cdsr_slam_params_t p;
    cdsr_slam_params_default(&p);
    static double xy[2 * 401], nxy[2 * 401];
    int n;
    cdsr_slam_icp_t *m = corner_map(0, xy, nxy, &n);
    int cells = cdsr_slam_icp_npoints(m);
    int all = cdsr_slam_icp_inliers(m, &p, (cdsr_pose2_t){0, 0, 0}, xy, n, 0.001);
    cdsr_pose2_t mv = {0.3, -0.2, 0.1};
    int dropped = cdsr_slam_icp_move(m, &mv, 1);
    print_message("%d cells, %d dropped; %d of %d points within 1 mm\n", cells, dropped, all, n);
    assert_int_equal(dropped, 0);
    assert_int_equal(cdsr_slam_icp_npoints(m), cells);
    assert_int_equal(cdsr_slam_icp_inliers(m, &p, mv, xy, n, 0.001), all);
    assert_true(cdsr_slam_icp_inliers(m, &p, (cdsr_pose2_t){0, 0, 0}, xy, n, 0.001) < all / 10);
    cdsr_slam_icp_free(m);
}

/* An averaging map keeps the sums of each cell's points; moved, they must
 * move too, or the next keyframe's refit pulls each cell back to the old
 * place. Keyframe 0 lays the corner down, is moved by (0.23, 0.07, 0.05)
 * (no whole number of cells), and keyframe 1 sees the same corner from
 * there: its points then fit the map within a millimetre as keyframe 0's
 * did (with the sums left as they were, 1 of 201 does). */
static void test_icp_move_carries_sums(void **state)
{
    (void)state;
    cdsr_slam_params_t p;
    cdsr_slam_params_default(&p);
    static double xy[2 * 401], nxy[2 * 401];
    int n;
    cdsr_slam_icp_t *m = corner_map(1, xy, nxy, &n);
    double cov[9] = {0};
    int fit = cdsr_slam_icp_inliers(m, &p, (cdsr_pose2_t){0, 0, 0}, xy, n, 0.001);
    cdsr_pose2_t mv = {0.23, 0.07, 0.05};
    assert_int_equal(cdsr_slam_icp_move(m, &mv, 1), 0);
    assert_int_equal(cdsr_slam_icp_insert(m, mv, cov, xy, nxy, n), 0);
    int moved = cdsr_slam_icp_inliers(m, &p, mv, xy, n, 0.001);
    print_message("%d of %d points within 1 mm before, %d after\n", fit, n, moved);
    assert_int_equal(moved, fit);
    cdsr_slam_icp_free(m);
}

/* An object fused at (1, 0) heading 0 on keyframe 0, moved by a quarter
 * turn about the origin: at (0, 1) heading pi/2, having moved sqrt 2. */
static void test_objects_move(void **state)
{
    (void)state;
    static cdsr_slam_objects_t t;
    memset(&t, 0, sizeof t);
    cdsr_slam_detection_t d;
    memset(&d, 0, sizeof d);
    snprintf(d.type, sizeof d.type, "Desk");
    snprintf(d.object_id, sizeof d.object_id, "desk-1");
    d.pose = (cdsr_pose2_t){1, 0, 0};
    cdsr_polygon_box(&d.footprint, (cdsr_pose2_t){0, 0, 0}, 0.5, 0.3);
    char err[128];
    assert_int_equal(cdsr_slam_objects_fuse(&t, (cdsr_pose2_t){0, 0, 0}, &d, 1, 0.3, 0, err, sizeof err), 0);
    cdsr_pose2_t mv = {0, 0, M_PI / 2};
    assert_float_equal(cdsr_slam_objects_move(&t, &mv, 1), sqrt(2), 1e-12);
    cdsr_pose2_t q = cdsr_slam_object_pose(&t.o[0]);
    assert_float_equal(q.x, 0, 1e-12);
    assert_float_equal(q.y, 1, 1e-12);
    assert_float_equal(q.theta, M_PI / 2, 1e-12);
}

/* The copy an optimisation runs on has the graph's nodes and edges, holds
 * no more, and optimising it leaves the graph as it was. */
static void test_graph_clone(void **state)
{
    (void)state;
    cdsr_slam_graph_t *g = cdsr_slam_graph_new(8, 8);
    assert_non_null(g);
    double x[3][3] = {{0, 0, 0}, {1.1, 0, 0}, {2.05, 0.1, 0}};
    double I[9] = {100, 0, 0, 0, 100, 0, 0, 0, 100}, z[3] = {1, 0, 0}, z2[3] = {2, 0, 0};
    char err[128];
    for (int i = 0; i < 3; i++)
        assert_int_equal(cdsr_slam_graph_add_node(g, x[i]), i);
    assert_int_equal(cdsr_slam_graph_add_edge(g, 0, 1, z, I, 0, err, sizeof err), 0);
    assert_int_equal(cdsr_slam_graph_add_edge(g, 1, 2, z, I, 0, err, sizeof err), 1);
    assert_int_equal(cdsr_slam_graph_add_edge(g, 0, 2, z2, I, 0, err, sizeof err), 2);
    cdsr_slam_graph_t *c = cdsr_slam_graph_clone(g);
    assert_non_null(c);
    assert_int_equal(cdsr_slam_graph_nnodes(c), 3);
    assert_int_equal(cdsr_slam_graph_nedges(c), 3);
    assert_int_equal(cdsr_slam_graph_add_node(c, x[0]), -1);
    cdsr_slam_graph_result_t r;
    assert_int_equal(cdsr_slam_graph_optimize(c, 20, &r, err, sizeof err), 0);
    double a[3], b[3];
    cdsr_slam_graph_node(c, 2, a);
    cdsr_slam_graph_node(g, 2, b);
    assert_float_equal(a[0], 2, 1e-6); /* three consistent edges: the chain straightened */
    assert_float_equal(a[1], 0, 1e-6);
    assert_float_equal(b[0], 2.05, 1e-15);
    cdsr_slam_graph_free(c);
    cdsr_slam_graph_free(g);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_ekf_move_turns_pose_and_line),
        cmocka_unit_test(test_ekf_move_shifts_pose_and_line),
        cmocka_unit_test(test_icp_move_carries_cells),
        cmocka_unit_test(test_icp_move_carries_sums),
        cmocka_unit_test(test_objects_move),
        cmocka_unit_test(test_graph_clone),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
