/* cdsr_sim: laser against analytic distances, the recogniser's field of
 * view and occlusion, odometry noise against its own covariance, the tour
 * follower, tour validation and determinism. */
#include <glob.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "fixture.h"
#include "services/sim/rng.h"
#include "services/sim/sim.h"

#define DEG (M_PI / 180.0)

static cdsr_sim_t *make_sim(const cdsr_world_t *w, const cdsr_sim_options_t *o)
{
    char err[CDSR_SIM_ERROR_MAX];
    cdsr_sim_t *sim = NULL;
    int rc = cdsr_sim_create(w, o, &sim, err, sizeof err);
    if (rc != 0)
        fprintf(stderr, "cdsr_sim_create: %s\n", err);
    assert_int_equal(rc, 0);
    assert_non_null(sim);
    return sim;
}

/* Distance from (x, y) inside [0,W]x[0,H] to the boundary along angle a. */
static double box_range(double W, double H, double x, double y, double a)
{
    double c = cos(a), s = sin(a), t = INFINITY;
    if (c > 1e-12) t = fmin(t, (W - x) / c);
    if (c < -1e-12) t = fmin(t, -x / c);
    if (s > 1e-12) t = fmin(t, (H - y) / s);
    if (s < -1e-12) t = fmin(t, -y / s);
    return t;
}

static void test_ranges_noise_free_match_rectangle(void **state)
{
    (void)state;
    cdsr_world_t *w = fixture_room(10, 6);
    cdsr_sim_options_t o;
    cdsr_sim_options_default(&o);
    o.laser_sigma = o.laser_sigma_per_m = o.laser_dropout = 0;
    cdsr_sim_t *sim = make_sim(w, &o);
    cdsr_pose2_t pose = {3.0, 2.0, 0.3};
    float *r = calloc(CDSR_SIM_MAX_BEAMS, sizeof *r);
    cdsr_sim_scan(sim, pose, r);
    double rad0 = -135 * DEG, step = 270 * DEG / 1080;
    for (int i = 0; i < 1081; i++) {
        double expect = box_range(10, 6, pose.x, pose.y, pose.theta + rad0 + i * step);
        if (fabs(r[i] - expect) > 2e-4)
            fail_msg("beam %d: %.6f, expected %.6f", i, r[i], expect);
    }
    /* Spot values worked by hand: beam 540 looks along the heading, 0.3 rad,
     * and meets the top wall: (6 - 2) / sin(0.3) = 13.53 m is beyond the
     * right wall's (10 - 3) / cos(0.3) = 7.3282 m. */
    assert_float_equal(r[540], 7.0 / cos(0.3), 2e-4);
    /* Beam 180 at 0.3 - 90 deg: down to y = 0: 2 / cos(0.3) = 2.0934 m. */
    assert_float_equal(r[180], 2.0 / cos(0.3), 2e-4);
    free(r);
    cdsr_sim_free(sim);
    free(w);
}

static void test_ranges_noisy_within_noise_model(void **state)
{
    (void)state;
    cdsr_world_t *w = fixture_room(10, 6);
    cdsr_sim_options_t o;
    cdsr_sim_options_default(&o);
    o.laser_dropout = 0.01; /* ~11 of 1081: enough to see, few enough to bound */
    cdsr_sim_t *sim = make_sim(w, &o);
    cdsr_pose2_t pose = {6.5, 4.0, -2.0};
    float *r = calloc(CDSR_SIM_MAX_BEAMS, sizeof *r);
    double sum = 0, sum2 = 0;
    int n = 0, dropouts = 0;
    for (int rep = 0; rep < 4; rep++) {
        cdsr_sim_scan(sim, pose, r);
        for (int i = 0; i < 1081; i++) {
            double expect = box_range(10, 6, pose.x, pose.y, pose.theta - 135 * DEG + i * 270 * DEG / 1080);
            if (r[i] == 30.0f) {
                dropouts++;
                continue;
            }
            double sd = o.laser_sigma + o.laser_sigma_per_m * expect;
            double z = (r[i] - expect) / sd;
            if (fabs(z) > 5.5)
                fail_msg("beam %d: %.4f vs %.4f is %.1f sd off", i, r[i], expect, z);
            sum += z;
            sum2 += z * z;
            n++;
        }
    }
    /* 4324 beams at p = 0.01: mean 43, sd 6.6. */
    assert_in_range(dropouts, 20, 70);
    double mean = sum / n, sd = sqrt(sum2 / n - mean * mean);
    assert_true(fabs(mean) < 0.1);
    assert_true(sd > 0.93 && sd < 1.07);
    free(r);
    cdsr_sim_free(sim);
    free(w);
}

static void test_laser_sees_visible_objects_only(void **state)
{
    (void)state;
    cdsr_world_t *w = fixture_room(10, 6);
    fixture_box(w, "Cupboard1", "Cupboard", 6.0, 3.0, 0, 1.0, 2.0, true); /* x 5.5..6.5 */
    fixture_box(w, "Desk1", "Desk", 3.0, 3.0, 0, 0.6, 1.2, false);
    cdsr_sim_options_t o;
    cdsr_sim_options_default(&o);
    o.laser_sigma = o.laser_sigma_per_m = o.laser_dropout = 0;
    cdsr_sim_t *sim = make_sim(w, &o);
    /* From (1, 3) heading 0 the middle beam passes over the desk (unseen)
     * and stops on the cupboard's near face at x = 5.5. */
    float *r = calloc(CDSR_SIM_MAX_BEAMS, sizeof *r);
    cdsr_sim_scan(sim, (cdsr_pose2_t){1, 3, 0}, r);
    assert_float_equal(r[540], 4.5, 1e-4);
    /* Backwards (beam 540 +- 180 deg is outside a 270 deg fan), so look at
     * beam 180 (-90 deg): the bottom wall 3 m away. */
    assert_float_equal(r[180], 3.0, 1e-4);
    free(r);
    cdsr_sim_free(sim);
    free(w);
}

static const cdsr_sim_detection_t *find_det(const cdsr_sim_detection_t *d, int n, const char *id)
{
    for (int i = 0; i < n; i++)
        if (strcmp(d[i].object_id, id) == 0)
            return &d[i];
    return NULL;
}

static void test_wall_occludes_object(void **state)
{
    (void)state;
    cdsr_world_t *w = fixture_room(10, 6);
    fixture_wall(w, 5, 1, 5, 5);                                         /* a partition */
    fixture_box(w, "Bin1", "Bin", 8.0, 3.0, 0, 0.4, 0.4, true);          /* behind it */
    fixture_box(w, "Chair1", "Chair", 4.0, 3.5, 90, 0.5, 0.5, false);    /* in front */
    cdsr_sim_options_t o;
    cdsr_sim_options_default(&o);
    o.det_sigma_xy = o.det_sigma_theta = 0;
    cdsr_sim_t *sim = make_sim(w, &o);
    cdsr_sim_detection_t *d = calloc(CDSR_SIM_MAX_DETECTIONS, sizeof *d);

    int n = cdsr_sim_detect(sim, (cdsr_pose2_t){2, 3, 0}, d, CDSR_SIM_MAX_DETECTIONS);
    assert_int_equal(n, 1);
    assert_string_equal(d[0].object_id, "Chair1");
    assert_string_equal(d[0].type, "Chair");
    assert_int_equal(d[0].id, 1);
    /* Robot at (2,3) heading 0: the chair is 2 ahead, 0.5 left, turned 90. */
    assert_float_equal(d[0].pose.x, 2.0, 1e-12);
    assert_float_equal(d[0].pose.y, 0.5, 1e-12);
    assert_float_equal(d[0].pose.theta, M_PI / 2, 1e-12);
    /* Footprint in the chair's own frame: the 0.5 x 0.5 box about its centre. */
    assert_int_equal(d[0].nfootprint, 4);
    for (int k = 0; k < 4; k++) {
        assert_float_equal(fabs(d[0].footprint[k].x), 0.25, 1e-12);
        assert_float_equal(fabs(d[0].footprint[k].y), 0.25, 1e-12);
    }

    /* Past the partition the bin is in view (and the chair behind). */
    n = cdsr_sim_detect(sim, (cdsr_pose2_t){6, 3, 0}, d, CDSR_SIM_MAX_DETECTIONS);
    assert_int_equal(n, 1);
    assert_string_equal(d[0].object_id, "Bin1");
    assert_float_equal(d[0].pose.x, 2.0, 1e-12);
    assert_float_equal(d[0].pose.y, 0.0, 1e-12);

    /* A laser-visible object hides what is behind it too; an unseen one does not. */
    fixture_box(w, "Cupboard1", "Cupboard", 3.0, 3.5, 0, 0.5, 1.0, true);
    cdsr_sim_free(sim);
    sim = make_sim(w, &o);
    n = cdsr_sim_detect(sim, (cdsr_pose2_t){2, 3.5, 0}, d, CDSR_SIM_MAX_DETECTIONS);
    assert_null(find_det(d, n, "Chair1"));
    assert_non_null(find_det(d, n, "Cupboard1"));
    free(d);
    cdsr_sim_free(sim);
    free(w);
}

static void test_outside_fov_or_range_not_reported(void **state)
{
    (void)state;
    cdsr_world_t *w = fixture_room(12, 12);
    /* From (1, 1) heading 45 deg, with a 60 deg camera of 6 m range: */
    fixture_box(w, "In", "Bin", 1 + 4 * cos(70 * DEG), 1 + 4 * sin(70 * DEG), 0, 0.3, 0.3, true);   /* bearing +25 */
    fixture_box(w, "Left", "Bin", 1 + 4 * cos(80 * DEG), 1 + 4 * sin(80 * DEG), 0, 0.3, 0.3, true); /* +35 */
    fixture_box(w, "Right", "Bin", 1 + 4 * cos(5 * DEG), 1 + 4 * sin(5 * DEG), 0, 0.3, 0.3, true);  /* -40 */
    fixture_box(w, "Far", "Bin", 1 + 7 * cos(45 * DEG), 1 + 7 * sin(45 * DEG), 0, 0.3, 0.3, true);  /* 7 m */
    fixture_box(w, "Near", "Bin", 1 + 5.5 * cos(40 * DEG), 1 + 5.5 * sin(40 * DEG), 0, 0.3, 0.3, true);
    cdsr_sim_options_t o;
    cdsr_sim_options_default(&o);
    cdsr_sim_t *sim = make_sim(w, &o);
    cdsr_sim_detection_t *d = calloc(CDSR_SIM_MAX_DETECTIONS, sizeof *d);
    int n = cdsr_sim_detect(sim, (cdsr_pose2_t){1, 1, 45 * DEG}, d, CDSR_SIM_MAX_DETECTIONS);
    assert_int_equal(n, 2);
    assert_non_null(find_det(d, n, "In"));
    assert_non_null(find_det(d, n, "Near"));
    /* Noise is in the robot frame, a few cm: "In" is 4 m at +25 deg. */
    const cdsr_sim_detection_t *in = find_det(d, n, "In");
    assert_true(fabs(in->pose.x - 4 * cos(25 * DEG)) < 0.15);
    assert_true(fabs(in->pose.y - 4 * sin(25 * DEG)) < 0.15);
    /* Turn left 15 deg: "Left" (now +20) comes in, "Near" (-20) stays. */
    n = cdsr_sim_detect(sim, (cdsr_pose2_t){1, 1, 60 * DEG}, d, CDSR_SIM_MAX_DETECTIONS);
    assert_non_null(find_det(d, n, "Left"));
    assert_null(find_det(d, n, "Right"));
    assert_null(find_det(d, n, "Far"));
    free(d);
    cdsr_sim_free(sim);
    free(w);
}

static cdsr_world_t *tour_world(void)
{
    cdsr_world_t *w = fixture_room(10, 6);
    fixture_box(w, "Desk1", "Desk", 5.0, 3.0, 0, 0.6, 1.2, false);
    fixture_box(w, "Bin1", "Bin", 9.0, 1.0, 0, 0.4, 0.4, true);
    w->tour_start = (cdsr_pose2_t){1, 1, 0};
    fixture_waypoint(w, 2, 5);
    fixture_waypoint(w, 8, 5);
    fixture_waypoint(w, 8, 2.5);
    fixture_waypoint(w, 6.2, 1.2);
    return w;
}

static void test_tour_through_furniture_rejected(void **state)
{
    (void)state;
    cdsr_world_t *w = tour_world();
    char err[CDSR_SIM_ERROR_MAX];
    assert_int_equal(cdsr_sim_check_tour(w, 0.25, err, sizeof err), 0);
    /* Waypoint 4 back across the room, through the desk's corner. */
    fixture_waypoint(w, 4, 4);
    cdsr_sim_options_t o;
    cdsr_sim_options_default(&o);
    cdsr_sim_t *sim = (cdsr_sim_t *)1;
    assert_int_equal(cdsr_sim_create(w, &o, &sim, err, sizeof err), -1);
    assert_null(sim);
    assert_non_null(strstr(err, "waypoint 4 (4.00, 4.00)"));
    assert_non_null(strstr(err, "from waypoint 3"));
    assert_non_null(strstr(err, "Desk1"));
    assert_non_null(strstr(err, "0.00 m"));

    /* Sweeping by the radius: a leg 0.20 m beside the desk's edge (y = 3.6)
     * is too close for a 0.25 m robot, 0.30 m is not. */
    w->nwaypoints = 4;
    w->waypoints[2] = (cdsr_vec2_t){8, 3.8};
    w->waypoints[3] = (cdsr_vec2_t){2, 3.8};
    assert_int_equal(cdsr_sim_check_tour(w, 0.25, err, sizeof err), -1);
    assert_non_null(strstr(err, "waypoint 3 (2.00, 3.80)"));
    assert_non_null(strstr(err, "0.20 m from object Desk1"));
    w->waypoints[2] = (cdsr_vec2_t){8, 3.9};
    w->waypoints[3] = (cdsr_vec2_t){2, 3.9};
    assert_int_equal(cdsr_sim_check_tour(w, 0.25, err, sizeof err), 0);

    /* Through a wall: a leg out of the room. */
    w->waypoints[3] = (cdsr_vec2_t){8, 7};
    assert_int_equal(cdsr_sim_check_tour(w, 0.25, err, sizeof err), -1);
    assert_non_null(strstr(err, "waypoint 3"));
    assert_non_null(strstr(err, "wall 2"));
    free(w);
}

static double dist_to_objects_and_walls(const cdsr_world_t *w, cdsr_vec2_t p)
{
    double m = INFINITY;
    for (int i = 0; i < w->nwalls; i++)
        m = fmin(m, cdsr_point_segment_dist(p, w->walls[i].a, w->walls[i].b));
    for (int i = 0; i < w->nobjects; i++) {
        const cdsr_polygon_t *f = &w->objects[i].footprint;
        for (int k = 0; k < f->n; k++)
            m = fmin(m, cdsr_point_segment_dist(p, f->v[k], f->v[(k + 1) % f->n]));
    }
    return m;
}

static void test_tour_driven_within_limits(void **state)
{
    (void)state;
    cdsr_world_t *w = tour_world();
    cdsr_sim_options_t o;
    cdsr_sim_options_default(&o);
    o.laser_beams = 181;
    cdsr_sim_t *sim = make_sim(w, &o);
    cdsr_sim_frame_t *f = cdsr_sim_frame_new();
    assert_false(cdsr_sim_tick(sim, f)); /* WAITING: nothing */
    assert_true(cdsr_sim_start(sim));
    /* Tour length: 4.123 + 6 + 2.5 + 2.163 */
    double len = sqrt(17) + 6 + 2.5 + sqrt(1.8 * 1.8 + 1.3 * 1.3);
    assert_float_equal(cdsr_sim_tour_length(sim), len, 1e-9);
    cdsr_pose2_t prev = cdsr_sim_true_pose(sim);
    double dt = 0.025, last_progress = 0;
    int ticks = 0, camera = 0;
    while (cdsr_sim_tick(sim, f)) {
        ticks++;
        assert_true(f->utime == ticks * 25000);
        double step = hypot(f->truth.x - prev.x, f->truth.y - prev.y);
        if (step > o.max_speed * dt + 1e-9)
            fail_msg("tick %d: moved %.6f m from (%.4f, %.4f, %.4f)", ticks, step, prev.x, prev.y, prev.theta);
        assert_true(fabs(cdsr_angle_wrap(f->truth.theta - prev.theta)) <= o.max_turn_rate * dt + 1e-9);
        assert_true(dist_to_objects_and_walls(w, (cdsr_vec2_t){f->truth.x, f->truth.y}) > o.robot_radius);
        assert_true(cdsr_sim_progress(sim) >= last_progress);
        last_progress = cdsr_sim_progress(sim);
        camera += f->has_detections;
        prev = f->truth;
        assert_true(ticks < 20000);
    }
    assert_int_equal(cdsr_sim_state(sim), CDSR_SIM_DONE);
    assert_float_equal(cdsr_sim_progress(sim), 1.0, 0);
    assert_true(hypot(prev.x - 6.2, prev.y - 1.2) <= o.waypoint_tolerance);
    /* 14.8 m at 0.5 m/s is 29.6 s; the turns on the spot add a few seconds. */
    assert_in_range(ticks, 1184, 1184 + 600);
    assert_int_equal(cdsr_sim_scans(sim), ticks);
    /* 40 Hz laser, 5 Hz camera: every 8th tick, the first included. */
    assert_int_equal(camera, (ticks + 7) / 8);
    cdsr_sim_frame_free(f);
    cdsr_sim_free(sim);
    free(w);
}

static void test_odometry_exact_without_noise(void **state)
{
    (void)state;
    cdsr_world_t *w = tour_world();
    cdsr_sim_options_t o;
    cdsr_sim_options_default(&o);
    o.laser_beams = 11;
    o.odom_rr = o.odom_rt = o.odom_tt = o.odom_tr = 0;
    cdsr_sim_t *sim = make_sim(w, &o);
    cdsr_sim_frame_t *f = cdsr_sim_frame_new();
    cdsr_sim_start(sim);
    while (cdsr_sim_tick(sim, f)) {
        assert_float_equal(f->odom.x, f->truth.x, 1e-9);
        assert_float_equal(f->odom.y, f->truth.y, 1e-9);
        assert_float_equal(cdsr_angle_wrap(f->odom.theta - f->truth.theta), 0, 1e-9);
        for (int i = 0; i < 9; i++)
            assert_float_equal(f->odom_cov[i], 0, 0);
    }
    cdsr_sim_frame_free(f);
    cdsr_sim_free(sim);

    /* From the origin instead: the same motion in the odometry frame. */
    o.odom_from_origin = true;
    sim = make_sim(w, &o);
    f = cdsr_sim_frame_new();
    cdsr_sim_start(sim);
    for (int i = 0; i < 100 && cdsr_sim_tick(sim, f); i++) {
        cdsr_pose2_t start = w->tour_start;
        cdsr_vec2_t rel = cdsr_pose2_to_local(start, (cdsr_vec2_t){f->truth.x, f->truth.y});
        assert_float_equal(f->odom.x, rel.x, 1e-9);
        assert_float_equal(f->odom.y, rel.y, 1e-9);
    }
    cdsr_sim_frame_free(f);
    cdsr_sim_free(sim);
    free(w);
}

/* Drive 10 m straight by teleop under many seeds: the spread of the
 * odometry's error must match the covariance it reports. Hand figures for
 * the defaults: var(x) = odom_tt * 10 = 0.004 m^2; var(theta) = odom_rt *
 * 10 = 0.001 rad^2; var(y) ~ odom_rt * 10^3 / 3 = 0.033 m^2 (heading error
 * integrated along the way). */
static void test_odometry_spread_matches_covariance(void **state)
{
    (void)state;
    cdsr_world_t *w = fixture_room(14, 4);
    w->tour_start = (cdsr_pose2_t){1, 2, 0};
    cdsr_sim_options_t o;
    cdsr_sim_options_default(&o);
    o.laser_beams = 1;
    cdsr_sim_frame_t *f = cdsr_sim_frame_new();
    const int runs = 300;
    double sx = 0, sy = 0, sxx = 0, syy = 0, stt = 0, cov[9] = {0};
    for (int run = 0; run < runs; run++) {
        o.seed = 1000 + run;
        cdsr_sim_t *sim = make_sim(w, &o);
        cdsr_sim_teleop(sim, 0.5, 0);
        for (int i = 0; i < 800; i++)
            assert_true(cdsr_sim_tick(sim, f));
        assert_float_equal(f->truth.x, 11.0, 1e-9);
        double ex = f->odom.x - f->truth.x, ey = f->odom.y - f->truth.y;
        sx += ex; sy += ey;
        sxx += ex * ex; syy += ey * ey;
        stt += f->odom.theta * f->odom.theta;
        memcpy(cov, f->odom_cov, sizeof cov);
        cdsr_sim_free(sim);
    }
    /* The covariance depends only on the (noisy) motion: nearly the same each run. */
    assert_float_equal(cov[0], 0.004, 0.0004);
    assert_float_equal(cov[8], 0.001, 0.0001);
    assert_float_equal(cov[4], 0.0001 * 1000 / 3, 0.004);
    double vx = sxx / runs, vy = syy / runs, vt = stt / runs;
    /* Sample variances of 300 runs: within +-25 % (4 standard errors). */
    assert_true(vx > 0.75 * cov[0] && vx < 1.25 * cov[0]);
    assert_true(vy > 0.75 * cov[4] && vy < 1.25 * cov[4]);
    assert_true(vt > 0.75 * cov[8] && vt < 1.25 * cov[8]);
    assert_true(fabs(sx / runs) < 0.02 && fabs(sy / runs) < 0.04);
    cdsr_sim_frame_free(f);
    free(w);
}

static bool frames_equal(const cdsr_sim_frame_t *a, const cdsr_sim_frame_t *b)
{
    return a->utime == b->utime && memcmp(&a->truth, &b->truth, sizeof a->truth) == 0 &&
           memcmp(&a->odom, &b->odom, sizeof a->odom) == 0 &&
           memcmp(a->odom_cov, b->odom_cov, sizeof a->odom_cov) == 0 && a->nranges == b->nranges &&
           memcmp(a->ranges, b->ranges, a->nranges * sizeof(float)) == 0 &&
           a->has_detections == b->has_detections && a->ndetections == b->ndetections &&
           memcmp(a->detections, b->detections, a->ndetections * sizeof a->detections[0]) == 0;
}

/* Three simulators in lock step: two with one seed, one with another. */
static void test_determinism_for_a_seed(void **state)
{
    (void)state;
    cdsr_world_t *w = tour_world();
    fixture_box(w, "Board", "Whiteboard", 5, 5.9, -90, 0.1, 2.0, true);
    cdsr_sim_options_t o;
    cdsr_sim_options_default(&o);
    cdsr_sim_t *sim[3];
    cdsr_sim_frame_t *f[3];
    for (int k = 0; k < 3; k++) {
        o.seed = k < 2 ? 42 : 43;
        sim[k] = make_sim(w, &o);
        f[k] = cdsr_sim_frame_new();
        cdsr_sim_start(sim[k]);
    }
    int same_other_seed = 0, detections = 0, ticks = 0;
    while (cdsr_sim_tick(sim[0], f[0])) {
        assert_true(cdsr_sim_tick(sim[1], f[1]));
        assert_true(cdsr_sim_tick(sim[2], f[2]));
        if (!frames_equal(f[0], f[1]))
            fail_msg("frame %d differs for the same seed", ticks);
        same_other_seed += frames_equal(f[0], f[2]);
        detections += f[0]->ndetections;
        ticks++;
    }
    assert_false(cdsr_sim_tick(sim[1], f[1])); /* both done at the same tick */
    assert_true(ticks > 1000);
    assert_int_equal(same_other_seed, 0);
    assert_true(detections > 0); /* the recogniser's noise is part of the check */
    for (int k = 0; k < 3; k++) {
        cdsr_sim_frame_free(f[k]);
        cdsr_sim_free(sim[k]);
    }
    free(w);
}

static void test_teleop_bumper_and_commands(void **state)
{
    (void)state;
    cdsr_world_t *w = fixture_room(6, 4);
    w->tour_start = (cdsr_pose2_t){3, 2, 0};
    cdsr_sim_options_t o;
    cdsr_sim_options_default(&o);
    o.laser_beams = 1;
    cdsr_sim_t *sim = make_sim(w, &o);
    cdsr_sim_frame_t *f = cdsr_sim_frame_new();
    assert_true(cdsr_sim_start(sim));
    assert_int_equal(cdsr_sim_state(sim), CDSR_SIM_DONE); /* no waypoints */
    assert_true(cdsr_sim_teleop(sim, 5.0, 0.0));          /* clamped to 0.5 m/s */
    assert_int_equal(cdsr_sim_state(sim), CDSR_SIM_TELEOP);
    for (int i = 0; i < 400; i++)
        assert_true(cdsr_sim_tick(sim, f));
    /* Stopped against the wall at x = 6, never touching it, and within one
     * step (0.0125 m) of touching. */
    assert_true(f->truth.x < 6 - o.robot_radius);
    assert_true(f->truth.x > 6 - o.robot_radius - 0.0125 - 0.011);
    assert_true(cdsr_sim_pause(sim));
    assert_false(cdsr_sim_tick(sim, f));
    assert_false(cdsr_sim_start(sim));
    assert_true(cdsr_sim_resume(sim));
    assert_true(cdsr_sim_tour(sim));
    assert_int_equal(cdsr_sim_state(sim), CDSR_SIM_DONE);
    cdsr_sim_frame_free(f);
    cdsr_sim_free(sim);
    free(w);
}

static void test_bad_options_named(void **state)
{
    (void)state;
    cdsr_sim_options_t o;
    cdsr_sim_options_default(&o);
    char err[CDSR_SIM_ERROR_MAX];
    assert_int_equal(cdsr_sim_options_check(&o, err, sizeof err), 0);
    o.laser_beams = 5000;
    assert_int_equal(cdsr_sim_options_check(&o, err, sizeof err), -1);
    assert_non_null(strstr(err, "laser_beams"));
    cdsr_sim_options_default(&o);
    o.laser_sigma = NAN;
    assert_int_equal(cdsr_sim_options_check(&o, err, sizeof err), -1);
    assert_non_null(strstr(err, "laser_sigma"));
}

static void test_rng_moments_and_streams(void **state)
{
    (void)state;
    cdsr_rng_t a, b;
    cdsr_rng_seed(&a, 7, 1);
    cdsr_rng_seed(&b, 7, 2);
    double s = 0, s2 = 0, u = 0;
    int same = 0;
    const int n = 200000;
    for (int i = 0; i < n; i++) {
        double g = cdsr_rng_normal(&a);
        s += g;
        s2 += g * g;
        u += cdsr_rng_uniform(&b);
    }
    for (int i = 0; i < 1000; i++)
        same += cdsr_rng_next(&a) == cdsr_rng_next(&b);
    assert_true(fabs(s / n) < 0.01);
    assert_true(fabs(s2 / n - 1) < 0.02);
    assert_true(fabs(u / n - 0.5) < 0.005);
    assert_int_equal(same, 0);
}

/* Every room of the dataset: its tour loads, is driven to the end without
 * the robot touching anything, the laser sees the room, and the recogniser
 * sees most of the furniture at some point of the tour. */
static void test_data_worlds_tours(void **state)
{
    (void)state;
    glob_t g;
    if (glob("data/worlds/*.world", 0, NULL, &g) != 0) {
        skip();
        return;
    }
    cdsr_sim_frame_t *f = cdsr_sim_frame_new();
    for (size_t k = 0; k < g.gl_pathc; k++) {
        cdsr_world_t *w = NULL;
        char err[CDSR_WORLD_ERROR_MAX + CDSR_SIM_ERROR_MAX];
        if (cdsr_world_load(g.gl_pathv[k], &w, err) != CDSR_WORLD_OK)
            fail_msg("%s", err);
        if (w->nwaypoints == 0) {
            cdsr_world_free(w);
            continue;
        }
        cdsr_sim_options_t o;
        cdsr_sim_options_default(&o);
        cdsr_sim_t *sim = make_sim(w, &o);
        /* The full scan at the start: a closed room returns most beams. */
        float *r = calloc(CDSR_SIM_MAX_BEAMS, sizeof *r);
        cdsr_sim_scan(sim, w->tour_start, r);
        int returns = 0;
        for (int i = 0; i < o.laser_beams; i++) {
            assert_true(r[i] >= 0 && r[i] <= o.laser_range_max);
            returns += r[i] < o.laser_range_max;
        }
        free(r);
        cdsr_sim_free(sim);
        o.laser_beams = 1;
        sim = make_sim(w, &o);
        cdsr_sim_start(sim);
        bool *seen = calloc((size_t)w->nobjects, sizeof *seen);
        double closest = INFINITY;
        long ticks = 0;
        while (cdsr_sim_tick(sim, f)) {
            closest = fmin(closest, dist_to_objects_and_walls(w, (cdsr_vec2_t){f->truth.x, f->truth.y}));
            for (int i = 0; i < f->ndetections; i++)
                seen[f->detections[i].id] = true;
            if (++ticks > 200000)
                fail_msg("%s: the tour does not end", g.gl_pathv[k]);
        }
        int nseen = 0;
        for (int i = 0; i < w->nobjects; i++)
            nseen += seen[i];
        printf("# %s: %ld ticks, %.1f m, closest approach %.3f m, %d/%d beams return at the start, "
               "%d/%d objects recognised\n", g.gl_pathv[k], ticks, cdsr_sim_tour_length(sim), closest, returns,
               1081, nseen, w->nobjects);
        assert_int_equal(cdsr_sim_state(sim), CDSR_SIM_DONE);
        assert_true(closest > o.robot_radius - 0.01);
        assert_true(returns > 1081 * 0.9);
        assert_true(nseen * 2 >= w->nobjects);
        free(seen);
        cdsr_sim_free(sim);
        cdsr_world_free(w);
    }
    cdsr_sim_frame_free(f);
    globfree(&g);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_ranges_noise_free_match_rectangle),
        cmocka_unit_test(test_ranges_noisy_within_noise_model),
        cmocka_unit_test(test_laser_sees_visible_objects_only),
        cmocka_unit_test(test_wall_occludes_object),
        cmocka_unit_test(test_outside_fov_or_range_not_reported),
        cmocka_unit_test(test_tour_through_furniture_rejected),
        cmocka_unit_test(test_tour_driven_within_limits),
        cmocka_unit_test(test_odometry_exact_without_noise),
        cmocka_unit_test(test_odometry_spread_matches_covariance),
        cmocka_unit_test(test_determinism_for_a_seed),
        cmocka_unit_test(test_teleop_bumper_and_commands),
        cmocka_unit_test(test_bad_options_named),
        cmocka_unit_test(test_rng_moments_and_streams),
        cmocka_unit_test(test_data_worlds_tours),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
