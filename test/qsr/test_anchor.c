/* Anchor functions on shapes whose anchors were worked out by hand. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <cmocka.h>

#include "anchor.h"

typedef struct {
    const char *fn;
    double x, y;
} expect_t;

static void polygon_of(cdsr_polygon_t *p, const double *xy, int n)
{
    p->n = n;
    for (int i = 0; i < n; i++)
        p->v[i] = (cdsr_vec2_t){xy[2 * i], xy[2 * i + 1]};
}

static void check_all(const cdsr_polygon_t *p, const expect_t *e, int n)
{
    const cdsr_polygon_t *polys[1] = {p};
    for (int i = 0; i < n; i++) {
        cdsr_vec2_t q;
        assert_int_equal(cdsr_anchor_eval_named(polys, 1, e[i].fn, CDSR_ANCHOR_BAND, &q), 0);
        if (fabs(q.x - e[i].x) > 1e-9 || fabs(q.y - e[i].y) > 1e-9)
            fail_msg("%s: got (%.12g, %.12g), expected (%g, %g)", e[i].fn, q.x, q.y, e[i].x, e[i].y);
    }
}

static void test_names_round_trip(void **state)
{
    (void)state;
    for (int i = 0; i < CDSR_ANCHOR_NFUNCTIONS; i++) {
        cdsr_anchor_fn_t fn;
        assert_int_equal(cdsr_anchor_parse(cdsr_anchor_name(i), &fn), i);
    }
    cdsr_anchor_fn_t fn;
    assert_int_equal(cdsr_anchor_parse("YMidXFewestFn", &fn), 11);
    assert_int_equal(fn.axis, 1);
    assert_int_equal(fn.pick, CDSR_ANCHOR_MID);
    assert_false(fn.most);
    assert_int_equal(cdsr_anchor_parse("XMaxYMostFn", &fn), 0);
    assert_int_equal(fn.axis, 0);
    assert_int_equal(fn.pick, CDSR_ANCHOR_MAX);
    assert_true(fn.most);
    assert_int_equal(cdsr_anchor_parse("XMaxXMostFn", NULL), -1);
    assert_int_equal(cdsr_anchor_parse("Room", NULL), -1);
    assert_null(cdsr_anchor_name(12));
}

/* 4 x 2 axis-aligned: the y band is 0.1 deep, the x band 0.2 wide; every
 * Max/Min anchor is a corner, every Mid the middle of a side. */
static void test_rectangle(void **state)
{
    (void)state;
    static const double xy[] = {0, 0, 4, 0, 4, 2, 0, 2};
    cdsr_polygon_t p;
    polygon_of(&p, xy, 4);
    static const expect_t e[] = {
        {"XMaxYMostFn", 4, 2},   {"XMaxYFewestFn", 4, 0}, {"XMinYMostFn", 0, 2},   {"XMinYFewestFn", 0, 0},
        {"YMaxXMostFn", 4, 2},   {"YMaxXFewestFn", 0, 2}, {"YMinXMostFn", 4, 0},   {"YMinXFewestFn", 0, 0},
        {"XMidYMostFn", 2, 2},   {"XMidYFewestFn", 2, 0}, {"YMidXMostFn", 4, 1},   {"YMidXFewestFn", 0, 1},
    };
    check_all(&p, e, 12);
}

/* The rectangle (0,0) (3,3) (2,4) (-1,1), turned 45 degrees. y spans 0..4
 * (band 0.2), x spans -1..3 (band 0.2). The top band y >= 3.8 is a triangle
 * under (2,4) whose base meets the edges at x = 3 - 0.8 = 2.2 and at
 * x = 2 - 3 * (0.2 / 3) = 1.8; the other bands likewise. */
static void test_rotated_rectangle(void **state)
{
    (void)state;
    static const double xy[] = {0, 0, 3, 3, 2, 4, -1, 1};
    cdsr_polygon_t p;
    polygon_of(&p, xy, 4);
    static const expect_t e[] = {
        {"XMaxYMostFn", 2.2, 3.8},  {"XMinYMostFn", 1.8, 3.8},  {"XMidYMostFn", 2.0, 4.0},
        {"XMaxYFewestFn", 0.2, 0.2}, {"XMinYFewestFn", -0.2, 0.2}, {"XMidYFewestFn", 0.0, 0.0},
        {"YMaxXMostFn", 2.8, 3.2},  {"YMinXMostFn", 2.8, 2.8},  {"YMidXMostFn", 3.0, 3.0},
        {"YMaxXFewestFn", -0.8, 1.2}, {"YMinXFewestFn", -0.8, 0.8}, {"YMidXFewestFn", -1.0, 1.0},
    };
    check_all(&p, e, 12);
}

/* An L: a 4 x 1 foot with a 1 x 2 arm up the left. The top band (y >= 2.85)
 * is only the arm, the right band (x >= 3.8) only the foot; the ties on the
 * arm's right side and the foot's top go to the point deepest in the band. */
static void test_l_shape(void **state)
{
    (void)state;
    static const double xy[] = {0, 0, 4, 0, 4, 1, 1, 1, 1, 3, 0, 3};
    cdsr_polygon_t p;
    polygon_of(&p, xy, 6);
    static const expect_t e[] = {
        {"XMaxYMostFn", 1, 3},   {"XMinYMostFn", 0, 3},   {"XMidYMostFn", 0.5, 3},
        {"XMaxYFewestFn", 4, 0}, {"XMinYFewestFn", 0, 0}, {"XMidYFewestFn", 2, 0},
        {"YMaxXMostFn", 4, 1},   {"YMinXMostFn", 4, 0},   {"YMidXMostFn", 4, 0.5},
        {"YMaxXFewestFn", 0, 3}, {"YMinXFewestFn", 0, 0}, {"YMidXFewestFn", 0, 1.5},
    };
    check_all(&p, e, 12);
}

/* Two desks side by side as one group: the group's anchors span both. */
static void test_two_polygons(void **state)
{
    (void)state;
    static const double a[] = {0, 0, 1, 0, 1, 1, 0, 1};
    static const double b[] = {2, 0, 3, 0, 3, 1, 2, 1};
    cdsr_polygon_t pa, pb;
    polygon_of(&pa, a, 4);
    polygon_of(&pb, b, 4);
    const cdsr_polygon_t *polys[2] = {&pa, &pb};
    cdsr_vec2_t q;
    assert_int_equal(cdsr_anchor_eval_named(polys, 2, "YMinXFewestFn", CDSR_ANCHOR_BAND, &q), 0);
    assert_float_equal(q.x, 0, 1e-12);
    assert_float_equal(q.y, 0, 1e-12);
    assert_int_equal(cdsr_anchor_eval_named(polys, 2, "XMidYMostFn", CDSR_ANCHOR_BAND, &q), 0);
    assert_float_equal(q.x, 1.5, 1e-12);
    assert_float_equal(q.y, 1, 1e-12);
    assert_int_equal(cdsr_anchor_eval_named(polys, 2, "YMaxXMostFn", CDSR_ANCHOR_BAND, &q), 0);
    assert_float_equal(q.x, 3, 1e-12);
    assert_float_equal(q.y, 1, 1e-12);
}

/* A bare point set: only the points count, no edge crossings. */
static void test_points(void **state)
{
    (void)state;
    static const cdsr_vec2_t pts[] = {{0, 0}, {10, 0.4}, {5, 10}, {6, 9.6}, {4, 9.4}};
    cdsr_anchor_fn_t fn;
    cdsr_vec2_t q;
    /* y spans 0..10, the top band is y >= 9.5: (5,10) and (6,9.6). */
    cdsr_anchor_parse("XMaxYMostFn", &fn);
    assert_int_equal(cdsr_anchor_eval_points(pts, 5, fn, CDSR_ANCHOR_BAND, &q), 0);
    assert_float_equal(q.x, 6, 1e-12);
    assert_float_equal(q.y, 9.6, 1e-12);
    cdsr_anchor_parse("XMinYMostFn", &fn);
    assert_int_equal(cdsr_anchor_eval_points(pts, 5, fn, CDSR_ANCHOR_BAND, &q), 0);
    assert_float_equal(q.x, 5, 1e-12);
    /* The bottom band y <= 0.5 holds (0,0) and (10,0.4). */
    cdsr_anchor_parse("XMidYFewestFn", &fn);
    assert_int_equal(cdsr_anchor_eval_points(pts, 5, fn, CDSR_ANCHOR_BAND, &q), 0);
    assert_float_equal(q.x, 5, 1e-12);
    assert_float_equal(q.y, 0, 1e-12);
    assert_int_equal(cdsr_anchor_eval_points(pts, 0, fn, CDSR_ANCHOR_BAND, &q), -1);
    assert_int_equal(cdsr_anchor_eval_points(pts, 5, fn, 1.5, &q), -1);
}

/* A mapped room whose right side leans in by 0.09 m over 9.5 m: the band
 * y >= 9.025 meets that side at x = 10.53 - 0.09 * 9.025 / 9.5 = 10.4445;
 * the corner (10.44, 9.5) is within the tie (1% of the 10.53 m x extent) of
 * it and deeper in the band, so it is the anchor. A side leaning in by 3 m
 * is a real slope: the band meets it at x = 10 - 3 * 0.95 = 7.15, 0.15 m
 * (more than the tie of 0.1 m) beyond the corner (7, 9.5), and that
 * crossing stays the anchor. */
static void test_leaning_side_ties_to_the_corner(void **state)
{
    (void)state;
    cdsr_polygon_t p;
    const double lean[] = {0, 0, 10.53, 0, 10.44, 9.5, 0, 9.5};
    polygon_of(&p, lean, 4);
    const expect_t e[] = {{"XMaxYMostFn", 10.44, 9.5}, {"XMaxYFewestFn", 10.53, 0}, {"YMaxXMostFn", 10.44, 9.5}};
    check_all(&p, e, 3);
    const double slope[] = {0, 0, 10, 0, 7, 9.5, 0, 9.5};
    polygon_of(&p, slope, 4);
    const expect_t f[] = {{"XMaxYMostFn", 7.15, 9.025}, {"XMaxYFewestFn", 10, 0}};
    check_all(&p, f, 2);
}

/* A NaN vertex: every evaluation fails, none returns a made-up point
 * (an empty band used to leave the anchor at (0,0)). */
static void test_nan_vertex_fails(void **state)
{
    (void)state;
    cdsr_polygon_t p;
    polygon_of(&p, (double[]){0, 0, 2, 0, 2, NAN, 0, 2}, 4);
    const cdsr_polygon_t *polys[1] = {&p};
    cdsr_vec2_t q, all[CDSR_ANCHOR_NFUNCTIONS];
    for (int i = 0; i < CDSR_ANCHOR_NFUNCTIONS; i++)
        assert_int_equal(cdsr_anchor_eval_named(polys, 1, cdsr_anchor_name(i), CDSR_ANCHOR_BAND, &q), -1);
    assert_int_equal(cdsr_anchor_eval_all(polys, 1, CDSR_ANCHOR_BAND, all), -1);
    cdsr_anchor_fn_t fn;
    cdsr_anchor_function(0, &fn);
    assert_int_equal(cdsr_anchor_eval_points(p.v, p.n, fn, CDSR_ANCHOR_BAND, &q), -1);
    cdsr_vec2_t first_nan[2] = {{NAN, 0}, {1, 1}};
    assert_int_equal(cdsr_anchor_eval_points(first_nan, 2, fn, CDSR_ANCHOR_BAND, &q), -1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_names_round_trip), cmocka_unit_test(test_rectangle),
        cmocka_unit_test(test_rotated_rectangle), cmocka_unit_test(test_l_shape),
        cmocka_unit_test(test_two_polygons), cmocka_unit_test(test_points),
        cmocka_unit_test(test_leaning_side_ties_to_the_corner),
        cmocka_unit_test(test_nan_vertex_fails),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
