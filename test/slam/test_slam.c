/* cdsr_slam: extraction on synthetic polygon scans, the EKF on a noiseless
 * tour, gating, object fusion and rejection of bad input. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>
#include <cmocka.h>

#include "services/slam/ekf.h"
#include "services/slam/icp.h"
#include "services/slam/slam.h"
#include "services/slam/walls.h"

/* A scan of the inside of polygon room from the sensor at sensor (robot
 * frame) on the robot at pose, n beams over [a0, a0 + (n-1) step]. */
static void raycast(const cdsr_polygon_t *room, cdsr_pose2_t pose, cdsr_pose2_t sensor, int n, double a0,
                    double step, float *ranges)
{
    cdsr_vec2_t o = cdsr_pose2_to_world(pose, (cdsr_vec2_t){sensor.x, sensor.y});
    for (int i = 0; i < n; i++) {
        double a = pose.theta + sensor.theta + a0 + i * step;
        double dx = cos(a), dy = sin(a), best = 80.0;
        for (int k = 0; k < room->n; k++) {
            cdsr_vec2_t p = room->v[k], q = room->v[(k + 1) % room->n];
            double ex = q.x - p.x, ey = q.y - p.y;
            double den = dx * ey - dy * ex;
            if (fabs(den) < 1e-12)
                continue;
            double t = ((p.x - o.x) * ey - (p.y - o.y) * ex) / den;
            double u = ((p.x - o.x) * dy - (p.y - o.y) * dx) / den;
            if (t > 0 && u >= 0 && u <= 1 && t < best)
                best = t;
        }
        ranges[i] = (float)best;
    }
}

static double line_rho(cdsr_vec2_t p, cdsr_vec2_t q, double *alpha)
{
    /* The line through p and q in Hessian normal form, rho >= 0. */
    double a = atan2(q.y - p.y, q.x - p.x) + M_PI / 2;
    double r = p.x * cos(a) + p.y * sin(a);
    if (r < 0) {
        r = -r;
        a += M_PI;
    }
    *alpha = cdsr_angle_wrap(a);
    return r;
}

static const cdsr_polygon_t pentagon = {5, {{-2, -1.5}, {3, -2}, {4, 1}, {1, 3.5}, {-2.5, 2}}};

static void test_extract_recovers_polygon_sides(void **state)
{
    (void)state;
    cdsr_slam_params_t p;
    cdsr_slam_params_default(&p);
    enum { N = 1081 };
    float r[N];
    cdsr_pose2_t sensor = {0.2, 0.0, 0.0};
    double a0 = -M_PI, step = 2 * M_PI / N;
    raycast(&pentagon, (cdsr_pose2_t){0, 0, 0}, sensor, N, a0, step, r);
    cdsr_slam_scan_t scan = {1, N, r, a0, step, 80.0};
    cdsr_slam_line_t lines[CDSR_SLAM_MAX_LINES];
    char err[256];
    int n = cdsr_slam_extract(&p, &scan, sensor, lines, CDSR_SLAM_MAX_LINES, err, sizeof err);
    assert_int_equal(n, 5);
    /* The robot is at the origin, so robot frame = polygon frame. */
    for (int k = 0; k < 5; k++) {
        double alpha, rho = line_rho(pentagon.v[k], pentagon.v[(k + 1) % 5], &alpha);
        int found = 0;
        for (int j = 0; j < n; j++)
            if (fabs(lines[j].rho - rho) < 0.01 && fabs(cdsr_angle_wrap(lines[j].alpha - alpha)) < 0.5 * M_PI / 180)
                found++;
        assert_int_equal(found, 1);
    }
    for (int j = 0; j < n; j++) {
        assert_true(lines[j].cov[0] > 0 && lines[j].cov[3] > 0);
        assert_true(lines[j].cov[0] * lines[j].cov[3] > lines[j].cov[1] * lines[j].cov[2]);
    }
}

static void test_extract_rectangle_from_rotated_robot(void **state)
{
    (void)state;
    cdsr_slam_params_t p;
    cdsr_slam_params_default(&p);
    enum { N = 361 };
    float r[N];
    cdsr_pose2_t sensor = {0, 0, 0};
    cdsr_polygon_t box = {4, {{-3, -2}, {3, -2}, {3, 2}, {-3, 2}}};
    /* Facing +y: the 180-degree scan sees the walls at x = +-3 and y = 2,
     * which in the robot frame are rho 3 at alpha -90 and 90 degrees and
     * rho 2 at alpha 0. */
    double a0 = -M_PI / 2, step = M_PI / (N - 1);
    raycast(&box, (cdsr_pose2_t){0, 0, M_PI / 2}, sensor, N, a0, step, r);
    cdsr_slam_scan_t scan = {1, N, r, a0, step, 80.0};
    cdsr_slam_line_t lines[CDSR_SLAM_MAX_LINES];
    char err[256];
    int n = cdsr_slam_extract(&p, &scan, sensor, lines, CDSR_SLAM_MAX_LINES, err, sizeof err);
    assert_int_equal(n, 3);
    double want[3][2] = {{3, -M_PI / 2}, {2, 0}, {3, M_PI / 2}};
    for (int k = 0; k < 3; k++) {
        assert_float_equal(lines[k].rho, want[k][0], 0.01);
        assert_float_equal(cdsr_angle_wrap(lines[k].alpha - want[k][1]), 0.0, 0.5 * M_PI / 180);
    }
}

/* An L-shaped room and a tour through it. */
static const cdsr_polygon_t lroom = {6, {{-1, -1}, {8, -1}, {8, 5}, {4, 5}, {4, 2}, {-1, 2}}};

static cdsr_pose2_t tour(int i)
{
    /* Along the bottom arm, then up into the tall part, turning. */
    if (i < 40)
        return (cdsr_pose2_t){0.15 * i, 0.3, 0.0};
    double t = (i - 40) * 0.05;
    return (cdsr_pose2_t){6.0, 0.3 + 0.1 * (i - 40), t > M_PI / 2 ? M_PI / 2 : t};
}

static void test_noiseless_tour_returns_true_poses(void **state)
{
    (void)state;
    enum { N = 361 };
    float r[N];
    cdsr_pose2_t sensor = {0.2, 0, 0};
    double a0 = -M_PI / 2, step = M_PI / (N - 1);
    char err[256];
    /* The EKF over lines alone (the point matching's grid would add its
     * own quantisation). */
    cdsr_slam_params_t p;
    cdsr_slam_params_default(&p);
    p.icp_enable = 0;
    cdsr_slam_t *s = cdsr_slam_new(&p, sensor, err, sizeof err);
    assert_non_null(s);
    for (int i = 0; i < 75; i++) {
        cdsr_pose2_t truth = tour(i);
        raycast(&lroom, truth, sensor, N, a0, step, r);
        cdsr_slam_scan_t scan = {1000 * i, N, r, a0, step, 80.0};
        assert_int_equal(cdsr_slam_process(s, &scan, truth, err, sizeof err), 0);
        cdsr_pose2_t e = cdsr_slam_pose(s);
        assert_float_equal(e.x, truth.x, 1e-3);
        assert_float_equal(e.y, truth.y, 1e-3);
        assert_float_equal(cdsr_angle_wrap(e.theta - truth.theta), 0.0, 1e-3);
        cdsr_slam_stats_t st = cdsr_slam_last_stats(s);
        /* Nothing is rejected but a first glimpse too short to start a landmark. */
        assert_true(st.matched + st.added + st.rejected == st.lines);
        assert_true(st.rejected <= 1);
    }
    /* Every landmark is one of the room's walls, and no wall is two. */
    cdsr_slam_segment_t segs[64];
    int nseg = cdsr_slam_segments(s, segs, 64);
    int per_wall[6] = {0};
    for (int j = 0; j < nseg; j++) {
        int wall = -1;
        for (int k = 0; k < lroom.n; k++) {
            double alpha, rho = line_rho(lroom.v[k], lroom.v[(k + 1) % lroom.n], &alpha);
            if (fabs(segs[j].rho - rho) < 1e-3 && fabs(cdsr_angle_wrap(segs[j].alpha - alpha)) < 1e-3)
                wall = k;
        }
        assert_true(wall >= 0);
        per_wall[wall]++;
    }
    int walls = 0;
    for (int k = 0; k < 6; k++)
        walls += per_wall[k] > 0;
    assert_int_equal(cdsr_slam_nlandmarks(s), walls);
    assert_true(walls >= 5);
    cdsr_slam_free(s);
}

static cdsr_slam_t *box_map(double odo_sigma)
{
    cdsr_slam_params_t p;
    cdsr_slam_params_default(&p);
    p.odo_sigma_xy_min = odo_sigma;
    p.odo_sigma_th_min = odo_sigma;
    char err[256];
    cdsr_slam_t *s = cdsr_slam_new(&p, (cdsr_pose2_t){0, 0, 0}, err, sizeof err);
    return s;
}

static void box_scan(cdsr_pose2_t truth, float *r, cdsr_slam_scan_t *scan)
{
    enum { N = 721 };
    cdsr_polygon_t box = {4, {{-3, -2}, {3, -2}, {3, 2}, {-3, 2}}};
    double a0 = -M_PI, step = 2 * M_PI / N;
    raycast(&box, truth, (cdsr_pose2_t){0, 0, 0}, N, a0, step, r);
    *scan = (cdsr_slam_scan_t){1, N, r, a0, step, 80.0};
}

static void test_gating_rejects_wrong_association(void **state)
{
    (void)state;
    float r[721];
    cdsr_slam_scan_t scan;
    char err[256];
    cdsr_slam_t *s = box_map(0.001);
    box_scan((cdsr_pose2_t){0, 0, 0}, r, &scan);
    assert_int_equal(cdsr_slam_process(s, &scan, (cdsr_pose2_t){0, 0, 0}, err, sizeof err), 0);
    assert_int_equal(cdsr_slam_nlandmarks(s), 4);
    /* The robot really moved 0.5 m along x, the odometry says it did not
     * (and is sure to a millimetre): the walls x = +-3 are now predicted
     * 0.5 m off, far outside the gate, so only the two walls along x match
     * and the pose is not dragged. */
    box_scan((cdsr_pose2_t){0.5, 0, 0}, r, &scan);
    assert_int_equal(cdsr_slam_process(s, &scan, (cdsr_pose2_t){0, 0, 0}, err, sizeof err), 0);
    cdsr_slam_stats_t st = cdsr_slam_last_stats(s);
    assert_int_equal(st.lines, 4);
    assert_int_equal(st.matched, 2);
    assert_float_equal(cdsr_slam_pose(s).x, 0.0, 0.01);
    cdsr_slam_free(s);

    /* The same 0.5 m with a vague odometry (0.5 m std. dev.) is within the
     * gate: all four match and the pose moves to the truth. */
    s = box_map(0.5);
    box_scan((cdsr_pose2_t){0, 0, 0}, r, &scan);
    assert_int_equal(cdsr_slam_process(s, &scan, (cdsr_pose2_t){0, 0, 0}, err, sizeof err), 0);
    box_scan((cdsr_pose2_t){0.5, 0, 0}, r, &scan);
    assert_int_equal(cdsr_slam_process(s, &scan, (cdsr_pose2_t){0, 0, 0}, err, sizeof err), 0);
    st = cdsr_slam_last_stats(s);
    assert_int_equal(st.matched, 4);
    assert_float_equal(cdsr_slam_pose(s).x, 0.5, 0.01);
    cdsr_slam_free(s);
}

static cdsr_slam_detection_t desk(double x, double y, double th, const char *type)
{
    cdsr_slam_detection_t d;
    memset(&d, 0, sizeof d);
    d.id = 7;
    strcpy(d.object_id, "Desk3");
    strcpy(d.type, type);
    d.pose = (cdsr_pose2_t){x, y, th};
    cdsr_polygon_box(&d.footprint, (cdsr_pose2_t){0, 0, 0}, 0.6, 0.3);
    return d;
}

static void test_object_fusion_averages(void **state)
{
    (void)state;
    float r[721];
    cdsr_slam_scan_t scan;
    char err[256];
    cdsr_slam_t *s = box_map(0.001);
    /* Robot at (1, 0) facing +y (the map frame is the first odometry pose). */
    box_scan((cdsr_pose2_t){1, 0, M_PI / 2}, r, &scan);
    assert_int_equal(cdsr_slam_process(s, &scan, (cdsr_pose2_t){1, 0, M_PI / 2}, err, sizeof err), 0);
    /* A desk 1 m ahead seen twice: (1.1, 0) and (0.9, 0.2) in the robot
     * frame, headings 0.1 and -0.1; in the map (1, 1.1) and (0.8, 0.9),
     * mean (0.9, 1.0), heading pi/2. */
    cdsr_slam_detection_t d[3] = {desk(1.1, 0, 0.1, "Desk"), desk(0.9, 0.2, -0.1, "Desk"),
                                  desk(1.0, 0.1, 0, "Chair")};
    assert_int_equal(cdsr_slam_detections(s, d, 1, err, sizeof err), 0);
    assert_int_equal(cdsr_slam_detections(s, d + 1, 2, err, sizeof err), 0);
    cdsr_map_t *map = cdsr_map_new();
    assert_int_equal(cdsr_slam_export(s, map), 0);
    assert_int_equal(map->nobjects, 2); /* the chair is another object */
    assert_string_equal(map->objects[0].type, "Desk");
    assert_string_equal(map->objects[0].id, "Desk3");
    assert_int_equal(map->objects[0].observations, 2);
    assert_float_equal(map->objects[0].pose.x, 0.9, 1e-9);
    assert_float_equal(map->objects[0].pose.y, 1.0, 1e-9);
    assert_float_equal(map->objects[0].pose.theta, M_PI / 2, 1e-9);
    /* Footprint 1.2 x 0.6 turned by 90 degrees about (0.9, 1.0). */
    const cdsr_polygon_t *f = &map->objects[0].footprint;
    assert_int_equal(f->n, 4);
    double x0 = 9, x1 = -9, y0 = 9, y1 = -9;
    for (int k = 0; k < f->n; k++) {
        x0 = fmin(x0, f->v[k].x), x1 = fmax(x1, f->v[k].x);
        y0 = fmin(y0, f->v[k].y), y1 = fmax(y1, f->v[k].y);
    }
    assert_float_equal(x0, 0.6, 1e-9);
    assert_float_equal(x1, 1.2, 1e-9);
    assert_float_equal(y0, 0.4, 1e-9);
    assert_float_equal(y1, 1.6, 1e-9);
    /* A desk 2 m from the first is a new object. */
    cdsr_slam_detection_t far = desk(3.0, 0, 0, "Desk");
    assert_int_equal(cdsr_slam_detections(s, &far, 1, err, sizeof err), 0);
    assert_int_equal(cdsr_slam_export(s, map), 0);
    assert_int_equal(map->nobjects, 3);
    cdsr_map_free(map);
    cdsr_slam_free(s);
}

static void test_bad_input_is_refused(void **state)
{
    (void)state;
    float r[721];
    cdsr_slam_scan_t scan;
    char err[256];
    cdsr_slam_t *s = box_map(0.001);
    box_scan((cdsr_pose2_t){0, 0, 0}, r, &scan);
    assert_int_equal(cdsr_slam_process(s, &scan, (cdsr_pose2_t){0, 0, 0}, err, sizeof err), 0);
    cdsr_pose2_t before = cdsr_slam_pose(s);
    assert_int_equal(cdsr_slam_process(s, &scan, (cdsr_pose2_t){NAN, 0, 0}, err, sizeof err), -1);
    assert_non_null(strstr(err, "odometry"));
    cdsr_slam_scan_t bad = scan;
    bad.nranges = CDSR_SLAM_MAX_BEAMS + 1;
    assert_int_equal(cdsr_slam_process(s, &bad, (cdsr_pose2_t){1, 0, 0}, err, sizeof err), -1);
    assert_non_null(strstr(err, "nranges"));
    bad = scan;
    bad.angle_step = NAN;
    assert_int_equal(cdsr_slam_process(s, &bad, (cdsr_pose2_t){1, 0, 0}, err, sizeof err), -1);
    cdsr_pose2_t after = cdsr_slam_pose(s);
    assert_memory_equal(&before, &after, sizeof before);
    cdsr_slam_detection_t d[2] = {desk(1, 0, 0, "Desk"), desk(NAN, 0, 0, "Desk")};
    assert_int_equal(cdsr_slam_detections(s, d, 2, err, sizeof err), -1);
    assert_non_null(strstr(err, "detections[1]"));
    d[1] = desk(1, 0, 0, "Desk");
    d[1].footprint.n = 2;
    assert_int_equal(cdsr_slam_detections(s, d, 2, err, sizeof err), -1);
    cdsr_map_t *map = cdsr_map_new();
    cdsr_slam_export(s, map);
    assert_int_equal(map->nobjects, 0); /* a bad message fuses nothing */
    cdsr_map_free(map);
    cdsr_slam_free(s);
}

/* A SLAM with p that makes no lines, after its first scan of the box from
 * the origin: the pose comes from the points or the prediction alone. */
static cdsr_slam_t *lineless_slam_started(cdsr_slam_params_t *p, float *r, cdsr_slam_scan_t *scan)
{
    p->min_length = 100;
    p->new_min_length = 100;
    char err[256];
    cdsr_slam_t *s = cdsr_slam_new(p, (cdsr_pose2_t){0, 0, 0}, err, sizeof err);
    assert_non_null(s);
    box_scan((cdsr_pose2_t){0, 0, 0}, r, scan);
    assert_int_equal(cdsr_slam_process(s, scan, (cdsr_pose2_t){0, 0, 0}, err, sizeof err), 0);
    return s;
}

static void test_scan_matching_recovers_a_shift(void **state)
{
    (void)state;
    cdsr_slam_params_t p;
    cdsr_slam_params_default(&p);
    p.odo_sigma_xy_min = 0.3;
    p.odo_sigma_th_min = 0.1;
    char err[256];
    float r[721];
    cdsr_slam_scan_t scan;
    cdsr_slam_t *s = lineless_slam_started(&p, r, &scan);
    /* Moved by (0.12, -0.07, 0.03) while the odometry says nothing. */
    box_scan((cdsr_pose2_t){0.12, -0.07, 0.03}, r, &scan);
    assert_int_equal(cdsr_slam_process(s, &scan, (cdsr_pose2_t){0, 0, 0}, err, sizeof err), 0);
    assert_int_equal(cdsr_slam_last_stats(s).icp, 1);
    assert_int_equal(cdsr_slam_nlandmarks(s), 0);
    cdsr_pose2_t e = cdsr_slam_pose(s);
    assert_float_equal(e.x, 0.12, 0.01);
    assert_float_equal(e.y, -0.07, 0.01);
    assert_float_equal(e.theta, 0.03, 0.003);
    cdsr_slam_free(s);
}

/* A turn the odometry missed by 0.25 rad in a 24 x 16 m hall with alcoves,
 * the heading std. dev. predicted 0.07 rad: the walls 8-12 m away are 2-3 m
 * from where the guess puts them, outside the nearest-neighbour match's
 * basin, and from the guess alone the match settles near 0.08 rad (and is
 * applied); the starts turned by -+3 std. devs. (icp_seed_sigmas) put one
 * within 0.04 rad, and it wins by the points it puts on the walls. */
static void test_scan_match_starts_from_turned_guesses(void **state)
{
    (void)state;
    static const cdsr_polygon_t hall = {12, {{-12, -8}, {12, -8}, {12, 8}, {4, 8}, {4, 6}, {2, 6}, {2, 8},
                                             {-2, 8}, {-2, 7}, {-6, 7}, {-6, 8}, {-12, 8}}};
    enum { N = 721 };
    double a0 = -M_PI, step = 2 * M_PI / N;
    for (int seeded = 0; seeded <= 1; seeded++) {
        cdsr_slam_params_t p;
        cdsr_slam_params_default(&p);
        p.min_length = 100; /* no lines: the pose is the match's */
        p.new_min_length = 100;
        p.odo_sigma_th_min = 0.07;
        p.icp_seed_sigmas = seeded ? 3 : 0;
        char err[256];
        float r[N];
        cdsr_slam_t *s = cdsr_slam_new(&p, (cdsr_pose2_t){0, 0, 0}, err, sizeof err);
        assert_non_null(s);
        cdsr_slam_scan_t scan = {1, N, r, a0, step, 80.0};
        raycast(&hall, (cdsr_pose2_t){0, 0, 0}, (cdsr_pose2_t){0, 0, 0}, N, a0, step, r);
        assert_int_equal(cdsr_slam_process(s, &scan, (cdsr_pose2_t){0, 0, 0}, err, sizeof err), 0);
        raycast(&hall, (cdsr_pose2_t){0, 0, 0.25}, (cdsr_pose2_t){0, 0, 0}, N, a0, step, r);
        assert_int_equal(cdsr_slam_process(s, &scan, (cdsr_pose2_t){0, 0, 0}, err, sizeof err), 0);
        cdsr_pose2_t e = cdsr_slam_pose(s);
        assert_int_equal(cdsr_slam_last_stats(s).icp_seeded, seeded);
        assert_int_equal(cdsr_slam_last_stats(s).icp, 1);
        if (seeded) {
            assert_float_equal(e.theta, 0.25, 0.003);
            assert_float_equal(e.x, 0, 0.01);
            assert_float_equal(e.y, 0, 0.01);
        } else {
            assert_true(fabs(e.theta - 0.25) > 0.1);
        }
        cdsr_slam_free(s);
    }
}

/* The scan match is a pose relative to the map's points, so its covariance
 * is the fit's plus icp_map_cov times the covariance the keyframe pose had
 * when the points went in: the same scan against the same points, once put
 * in with a zero and once with a known covariance P, differs by exactly
 * icp_map_cov * P. */
static void test_scan_match_carries_the_map_covariance(void **state)
{
    (void)state;
    cdsr_slam_params_t p;
    cdsr_slam_params_default(&p);
    p.icp_map_cov = 0.5;
    float r[721];
    cdsr_slam_scan_t scan;
    box_scan((cdsr_pose2_t){0, 0, 0}, r, &scan);
    static double xy[2 * CDSR_SLAM_MAX_BEAMS], nxy[2 * CDSR_SLAM_MAX_BEAMS];
    int n = cdsr_slam_icp_points(&p, &scan, (cdsr_pose2_t){0, 0, 0}, xy, nxy);
    assert_true(n > 600);
    const double zero[9] = {0}, P[9] = {0.04, 0.01, 0, 0.01, 0.09, 0.002, 0, 0.002, 0.0025};
    double cov0[9], cov1[9];
    cdsr_pose2_t got0, got1, guess = {0.05, -0.03, 0.01};
    cdsr_slam_icp_t *m0 = cdsr_slam_icp_new(p.icp_cell), *m1 = cdsr_slam_icp_new(p.icp_cell);
    assert_int_equal(cdsr_slam_icp_insert(m0, (cdsr_pose2_t){0, 0, 0}, zero, xy, nxy, n), 0);
    assert_int_equal(cdsr_slam_icp_insert(m1, (cdsr_pose2_t){0, 0, 0}, P, xy, nxy, n), 0);
    assert_int_equal(cdsr_slam_icp_align(m0, &p, guess, xy, n, &got0, cov0), 0);
    assert_int_equal(cdsr_slam_icp_align(m1, &p, guess, xy, n, &got1, cov1), 0);
    /* Both find the true pose (the scan is the map), the same way. */
    assert_float_equal(got0.x, 0, 0.005);
    assert_float_equal(got0.y, 0, 0.005);
    assert_float_equal(got0.theta, 0, 0.001);
    assert_true(got0.x == got1.x && got0.y == got1.y && got0.theta == got1.theta);
    for (int k = 0; k < 9; k++) assert_float_equal(cov1[k] - cov0[k], 0.5 * P[k], 1e-12);
    cdsr_slam_icp_free(m0);
    cdsr_slam_icp_free(m1);
}

/* The heading noise of the motion model: a random walk in the angle turned
 * (odo_var_th_per_rad) on top of the std. dev. linear in the motion. A
 * turn on the spot by 0.2 rad with only those two terms: variance
 * (0.1 * 0.2)^2 + 0.005 * 0.2 = 0.0014. */
static void test_motion_model_heading_variance(void **state)
{
    (void)state;
    cdsr_slam_params_t p;
    cdsr_slam_params_default(&p);
    p.odo_sigma_th_per_rad = 0.1;
    p.odo_sigma_th_per_m = 0;
    p.odo_sigma_th_min = 0;
    p.odo_var_th_per_rad = 0.005;
    p.icp_enable = 0;
    char err[256];
    float r[721];
    cdsr_slam_scan_t scan;
    cdsr_slam_t *s = lineless_slam_started(&p, r, &scan);
    assert_int_equal(cdsr_slam_process(s, &scan, (cdsr_pose2_t){0, 0, 0.2}, err, sizeof err), 0);
    double cov[9];
    cdsr_slam_pose_cov(s, cov);
    assert_float_equal(cov[8], 0.0014, 1e-12);
    cdsr_slam_free(s);
}

/* Like raycast(), against free segments (walls with gaps). */
static void raycast_segs(const cdsr_segment_t *w, int nw, cdsr_pose2_t pose, int n, double a0, double step,
                         float *ranges)
{
    for (int i = 0; i < n; i++) {
        double a = pose.theta + a0 + i * step, dx = cos(a), dy = sin(a), best = 80.0;
        for (int k = 0; k < nw; k++) {
            double ex = w[k].b.x - w[k].a.x, ey = w[k].b.y - w[k].a.y, den = dx * ey - dy * ex;
            if (fabs(den) < 1e-12)
                continue;
            double t = ((w[k].a.x - pose.x) * ey - (w[k].a.y - pose.y) * ex) / den;
            double u = ((w[k].a.x - pose.x) * dy - (w[k].a.y - pose.y) * dx) / den;
            if (t > 0 && u >= 0 && u <= 1 && t < best)
                best = t;
        }
        ranges[i] = (float)best;
    }
}

/* A 10 x 4 m room whose wall y = 2 has a gap of `gap` metres at x = 1; the
 * robot drives along it. Returns how many map segments lie on y = 2. */
static int wall_pieces(double gap, int *landmarks_on_line)
{
    cdsr_segment_t w[5] = {{{-5, -2}, {5, -2}}, {{5, -2}, {5, 2}}, {{5, 2}, {1 + gap, 2}},
                           {{1, 2}, {-5, 2}},   {{-5, 2}, {-5, -2}}};
    enum { N = 1081 };
    float r[N];
    double a0 = -M_PI, step = 2 * M_PI / N;
    char err[256];
    cdsr_slam_t *s = cdsr_slam_new(NULL, (cdsr_pose2_t){0, 0, 0}, err, sizeof err);
    for (int i = 0; i < 30; i++) {
        cdsr_pose2_t pose = {-3 + 0.2 * i, 0, 0};
        raycast_segs(w, 5, pose, N, a0, step, r);
        cdsr_slam_scan_t scan = {i, N, r, a0, step, 80.0};
        cdsr_slam_process(s, &scan, pose, err, sizeof err);
    }
    cdsr_slam_segment_t segs[64];
    int n = cdsr_slam_segments(s, segs, 64), on = 0;
    double last_rho = -1;
    *landmarks_on_line = 0;
    for (int j = 0; j < n; j++)
        if (fabs(segs[j].seg.a.y - 2) < 0.01 && fabs(segs[j].seg.b.y - 2) < 0.01) {
            on++;
            if (segs[j].rho != last_rho)
                (*landmarks_on_line)++;
            last_rho = segs[j].rho;
        }
    cdsr_slam_free(s);
    return on;
}

static void test_collinear_pieces_join_into_long_walls(void **state)
{
    (void)state;
    int lms;
    /* A 0.2 m gap (a pillar's shadow, a seam) joins: one wall. */
    assert_int_equal(wall_pieces(0.2, &lms), 1);
    assert_int_equal(lms, 1);
    /* A 1 m door stays a gap: two segments of one line. */
    assert_int_equal(wall_pieces(1.0, &lms), 2);
    assert_int_equal(lms, 1);
}

static void test_map_version_counts_changes(void **state)
{
    (void)state;
    float r[721];
    cdsr_slam_scan_t scan;
    char err[256];
    cdsr_slam_t *s = box_map(0.001);
    assert_int_equal(cdsr_slam_map_version(s), 0);
    box_scan((cdsr_pose2_t){0, 0, 0}, r, &scan);
    assert_int_equal(cdsr_slam_process(s, &scan, (cdsr_pose2_t){0, 0, 0}, err, sizeof err), 0);
    uint64_t v = cdsr_slam_map_version(s);
    assert_true(v > 0);
    /* The same scan again changes nothing worth a MAP. */
    assert_int_equal(cdsr_slam_process(s, &scan, (cdsr_pose2_t){0, 0, 0}, err, sizeof err), 0);
    assert_int_equal(cdsr_slam_map_version(s), v);
    /* A new object does. */
    cdsr_slam_detection_t d = desk(1, 0, 0, "Desk");
    assert_int_equal(cdsr_slam_detections(s, &d, 1, err, sizeof err), 0);
    assert_int_equal(cdsr_slam_map_version(s), v + 1);
    cdsr_slam_free(s);
}

/* The doubled-wall check on hand-made segments along y = 0 (rho 0,
 * alpha 90 degrees) and y = d (rho d). */
static cdsr_slam_segment_t wall(double x0, double y0, double x1, double y1)
{
    cdsr_slam_segment_t w = {.seg = {{x0, y0}, {x1, y1}}};
    double a = atan2(y1 - y0, x1 - x0) + M_PI / 2;
    w.alpha = cdsr_angle_wrap(a);
    w.rho = x0 * cos(a) + y0 * sin(a);
    return w;
}

static void test_doubled_walls(void **state)
{
    (void)state;
    cdsr_slam_segment_t a = wall(0, 0, 4, 0);
    cdsr_slam_segment_t segs[] = {
        a,
        wall(2, 0.2, 6, 0.2),               /* 0.2 m off, overlapping 2 m: doubled */
        wall(2, 0.4, 6, 0.4),               /* 0.4 m off: another wall */
        wall(4.5, 0.1, 6, 0.1),             /* no overlap along the line */
        wall(2, 0.05, 2 + 3 * cos(0.14), 0.05 + 3 * sin(0.14)), /* 8 degrees turned */
    };
    double deg5 = 5 * M_PI / 180;
    assert_true(cdsr_slam_wall_doubled(&a, &segs[1], 0.3, deg5, 0.0));
    assert_false(cdsr_slam_wall_doubled(&a, &segs[2], 0.3, deg5, 0.0));
    assert_false(cdsr_slam_wall_doubled(&a, &segs[3], 0.3, deg5, 0.0));
    assert_false(cdsr_slam_wall_doubled(&a, &segs[4], 0.3, deg5, 0.0));
    assert_true(cdsr_slam_wall_doubled(&a, &segs[4], 0.5, 10 * M_PI / 180, 0.0));
    /* Same line parameters: pieces of one landmark, never doubled. */
    assert_false(cdsr_slam_wall_doubled(&a, &a, 0.3, deg5, 0.0));
    int pairs[8];
    /* 1 with 0; 2 with 1 (0.2 m apart, overlapping 4 m); 3 with 1 and 2
     * (0.1 m off both, overlapping 1.5 m); 4 with 0 is 8 degrees. */
    assert_int_equal(cdsr_slam_walls_doubled(segs, 5, 0.3, deg5, 0.0, pairs, 4), 4);
    assert_int_equal(pairs[0], 0);
    assert_int_equal(pairs[1], 1);
    assert_int_equal(pairs[2], 1);
    assert_int_equal(pairs[3], 2);
}

/* An update too big for memory is -1, not a C++ exception thrown through
 * C frames (which ends the process): in a child under an address-space
 * limit of what it uses plus 64 MB, 2000 observations of one landmark need
 * a 4000 x 4000 innovation covariance, 128 MB. Not under AddressSanitizer,
 * which reserves terabytes of address space. */
static void test_ekf_out_of_memory_is_an_error(void **state)
{
    (void)state;
#ifndef __SANITIZE_ADDRESS__
    pid_t pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        double pose[3] = {0, 0, 0}, cov[9] = {1e-2, 0, 0, 0, 1e-2, 0, 0, 0, 1e-2};
        double z[2] = {2, 0}, R[4] = {1e-2, 0, 0, 1e-3};
        cdsr_slam_ekf_t *e = cdsr_slam_ekf_new(4, pose, cov);
        if (!e || cdsr_slam_ekf_add(e, z, R) != 0)
            _exit(2);
        enum { K = 2000 };
        static int lm[K];
        static double zz[2 * K], rr[4 * K];
        for (int j = 0; j < K; j++) {
            memcpy(&zz[2 * j], z, sizeof z);
            memcpy(&rr[4 * j], R, sizeof R);
        }
        long pages = 0;
        FILE *f = fopen("/proc/self/statm", "r");
        if (!f || fscanf(f, "%ld", &pages) != 1)
            _exit(4);
        fclose(f);
        struct rlimit rl = {.rlim_cur = (rlim_t)pages * (rlim_t)sysconf(_SC_PAGESIZE) + (64u << 20)};
        rl.rlim_max = rl.rlim_cur;
        if (setrlimit(RLIMIT_AS, &rl) != 0)
            _exit(5);
        _exit(cdsr_slam_ekf_update(e, K, lm, zz, rr) == -1 ? 0 : 3);
    }
    int st = 0;
    assert_int_equal(waitpid(pid, &st, 0), pid);
    assert_true(WIFEXITED(st));
    assert_int_equal(WEXITSTATUS(st), 0);
#endif
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_doubled_walls),
        cmocka_unit_test(test_extract_recovers_polygon_sides),
        cmocka_unit_test(test_ekf_out_of_memory_is_an_error),
        cmocka_unit_test(test_extract_rectangle_from_rotated_robot),
        cmocka_unit_test(test_noiseless_tour_returns_true_poses),
        cmocka_unit_test(test_gating_rejects_wrong_association),
        cmocka_unit_test(test_object_fusion_averages),
        cmocka_unit_test(test_bad_input_is_refused),
        cmocka_unit_test(test_scan_matching_recovers_a_shift),
        cmocka_unit_test(test_scan_match_carries_the_map_covariance),
        cmocka_unit_test(test_scan_match_starts_from_turned_guesses),
        cmocka_unit_test(test_motion_model_heading_variance),
        cmocka_unit_test(test_collinear_pieces_join_into_long_walls),
        cmocka_unit_test(test_map_version_counts_changes),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
