#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

#include "geom.h"
#include "hull.h"

static void test_square_area_and_centroid(void **state)
{
    (void)state;
    cdsr_polygon_t p = {4, {{0, 0}, {2, 0}, {2, 2}, {0, 2}}};
    assert_float_equal(cdsr_polygon_signed_area(&p), 4.0, 1e-12);
    cdsr_vec2_t c = cdsr_polygon_centroid(&p);
    assert_float_equal(c.x, 1.0, 1e-12);
    assert_float_equal(c.y, 1.0, 1e-12);
}

static void test_clockwise_is_made_ccw(void **state)
{
    (void)state;
    cdsr_polygon_t p = {3, {{0, 0}, {0, 1}, {1, 0}}};
    assert_true(cdsr_polygon_signed_area(&p) < 0);
    cdsr_polygon_make_ccw(&p);
    assert_float_equal(cdsr_polygon_signed_area(&p), 0.5, 1e-12);
}

static void test_contains(void **state)
{
    (void)state;
    cdsr_polygon_t p = {4, {{0, 0}, {2, 0}, {2, 2}, {0, 2}}};
    assert_true(cdsr_polygon_contains(&p, (cdsr_vec2_t){1, 1}));
    assert_false(cdsr_polygon_contains(&p, (cdsr_vec2_t){3, 1}));
}

static void test_bowtie_self_intersects(void **state)
{
    (void)state;
    cdsr_polygon_t bowtie = {4, {{0, 0}, {2, 2}, {2, 0}, {0, 2}}};
    cdsr_polygon_t square = {4, {{0, 0}, {2, 0}, {2, 2}, {0, 2}}};
    assert_true(cdsr_polygon_self_intersects(&bowtie));
    assert_false(cdsr_polygon_self_intersects(&square));
    /* The crossing pair: edges (0,0)-(2,2) and (2,0)-(0,2), starts 0 and 2;
     * the closing edge of a square never pairs with its first. */
    int i = -1, j = -1;
    assert_true(cdsr_polygon_find_crossing(&bowtie, &i, &j));
    assert_int_equal(i, 0);
    assert_int_equal(j, 2);
    assert_false(cdsr_polygon_find_crossing(&square, &i, &j));
    /* A pentagram: its first edge (0) crosses edges 2 and 3, 2 first. */
    cdsr_polygon_t star = {5, {{0, 10}, {-5.9, -8.1}, {9.5, 3.1}, {-9.5, 3.1}, {5.9, -8.1}}};
    assert_true(cdsr_polygon_find_crossing(&star, &i, &j));
    assert_int_equal(i, 0);
    assert_int_equal(j, 2);
}

static void test_box_rotated_quarter_turn(void **state)
{
    (void)state;
    cdsr_polygon_t b;
    cdsr_polygon_box(&b, (cdsr_pose2_t){1, 1, M_PI / 2}, 2, 1);
    /* local (-2,-1) turned by 90 degrees is (1,-2), plus the centre (1,1) */
    assert_float_equal(b.v[0].x, 2.0, 1e-12);
    assert_float_equal(b.v[0].y, -1.0, 1e-12);
    assert_float_equal(cdsr_polygon_area(&b), 8.0, 1e-12);
}

static void test_pose_round_trip_and_wrap(void **state)
{
    (void)state;
    cdsr_pose2_t pose = {3, -2, 0.7};
    cdsr_vec2_t w = {5.5, 1.25};
    cdsr_vec2_t back = cdsr_pose2_to_world(pose, cdsr_pose2_to_local(pose, w));
    assert_float_equal(back.x, 5.5, 1e-12);
    assert_float_equal(back.y, 1.25, 1e-12);
    assert_float_equal(cdsr_angle_wrap(3 * M_PI), M_PI, 1e-12);
    assert_float_equal(cdsr_angle_wrap(-M_PI / 2 - 2 * M_PI), -M_PI / 2, 1e-12);
}

static void test_point_segment_distance(void **state)
{
    (void)state;
    assert_float_equal(cdsr_point_segment_dist((cdsr_vec2_t){1, 1}, (cdsr_vec2_t){0, 0}, (cdsr_vec2_t){2, 0}), 1.0, 1e-12);
    assert_float_equal(cdsr_point_segment_dist((cdsr_vec2_t){5, 4}, (cdsr_vec2_t){0, 0}, (cdsr_vec2_t){2, 0}), 5.0, 1e-12);
}

/* The one convex hull (lib/hull.h): a square's corners, its centre, an
 * edge midpoint and a repeated corner give the four corners, CCW from
 * (0,0); collinear points give their two ends; one point repeated, one. */
static void test_convex_hull(void **state)
{
    (void)state;
    const cdsr_vec2_t pts[] = {{2, 2}, {1, 1}, {0, 0}, {2, 0}, {1, 0}, {0, 2}, {2, 2}};
    cdsr_vec2_t h[7];
    assert_int_equal(cdsr_convex_hull(pts, 7, h), 4);
    const cdsr_vec2_t want[] = {{0, 0}, {2, 0}, {2, 2}, {0, 2}};
    for (int i = 0; i < 4; i++) {
        assert_float_equal(h[i].x, want[i].x, 0);
        assert_float_equal(h[i].y, want[i].y, 0);
    }
    const cdsr_vec2_t line[] = {{0, 0}, {3, 3}, {1, 1}, {2, 2}};
    assert_int_equal(cdsr_convex_hull(line, 4, h), 2);
    assert_float_equal(h[1].x, 3, 0);
    const cdsr_vec2_t dot[] = {{5, 5}, {5, 5}};
    assert_int_equal(cdsr_convex_hull(dot, 2, h), 1);
    assert_int_equal(cdsr_convex_hull(dot, 0, h), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_square_area_and_centroid),
        cmocka_unit_test(test_clockwise_is_made_ccw),
        cmocka_unit_test(test_contains),
        cmocka_unit_test(test_bowtie_self_intersects),
        cmocka_unit_test(test_box_rotated_quarter_turn),
        cmocka_unit_test(test_pose_round_trip_and_wrap),
        cmocka_unit_test(test_point_segment_distance),
        cmocka_unit_test(test_convex_hull),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
