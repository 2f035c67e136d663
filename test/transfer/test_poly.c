/* The transfer's geometry: chaining, making simple, clipping. Every
 * expected value is computed by hand in the comment next to it. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <cmocka.h>

#include "services/sme/transfer/transfer_poly.h"

static cdsr_transfer_segment_t seg(const char *from, double ax, double ay, const char *to, double bx, double by)
{
    cdsr_transfer_segment_t s;
    memset(&s, 0, sizeof s);
    snprintf(s.from, sizeof s.from, "%s", from);
    snprintf(s.to, sizeof s.to, "%s", to);
    s.a = (cdsr_vec2_t){ax, ay};
    s.b = (cdsr_vec2_t){bx, by};
    return s;
}

static void assert_vertex(const cdsr_polygon_t *p, int i, double x, double y)
{
    assert_true(i < p->n);
    assert_float_equal(p->v[i].x, x, 1e-9);
    assert_float_equal(p->v[i].y, y, 1e-9);
}

static cdsr_polygon_t poly(int n, const double *xy)
{
    cdsr_polygon_t p = {.n = n};
    for (int i = 0; i < n; i++)
        p.v[i] = (cdsr_vec2_t){xy[2 * i], xy[2 * i + 1]};
    return p;
}

/* The paper's front region of the benchmark classroom, laid out in a
 * 10 x 8 room with the desk group spanning x in [2, 9], y in [1, 7]:
 * (YMaxXFewestFn Room) (0,8) -> (YMinXFewestFn Room) (0,0) -> (YMinXFewestFn
 * Group1) (2,1) -> (YMidXFewestFn Group1) (2,4) -> (YMaxXFewestFn Group1)
 * (2,7) -> back to (0,8). (2,4) is on the line (2,1)-(2,7) and goes; the
 * trapezoid left has parallel sides 8 and 6, width 2: area 14. */
static void test_chain_front_region(void **state)
{
    (void)state;
    cdsr_transfer_segment_t s[5] = {
        seg("(YMaxXFewestFn Room)", 0, 8, "(YMinXFewestFn Room)", 0, 0),
        seg("(YMinXFewestFn Room)", 0, 0, "(YMinXFewestFn Group1)", 2, 1),
        seg("(YMinXFewestFn Group1)", 2, 1, "(YMidXFewestFn Group1)", 2, 4),
        seg("(YMidXFewestFn Group1)", 2, 4, "(YMaxXFewestFn Group1)", 2, 7),
        seg("(YMaxXFewestFn Group1)", 2, 7, "(YMaxXFewestFn Room)", 0, 8),
    };
    cdsr_polygon_t p;
    char err[256];
    assert_int_equal(cdsr_transfer_chain(s, 5, &p, err, sizeof err), 0);
    assert_int_equal(p.n, 5);
    assert_vertex(&p, 0, 0, 8);
    assert_vertex(&p, 3, 2, 4);
    assert_vertex(&p, 4, 2, 7);
    assert_int_equal(cdsr_transfer_make_simple(&p), CDSR_SIMPLE_ALREADY);
    assert_int_equal(p.n, 4);
    assert_float_equal(cdsr_polygon_signed_area(&p), 14.0, 1e-9);
}

/* The same square's segments in any order, one of them reversed, chain by
 * their expressions into A B C D. */
static void test_chain_by_expression(void **state)
{
    (void)state;
    cdsr_transfer_segment_t s[4] = {
        seg("A", 0, 0, "B", 1, 0),
        seg("C", 1, 1, "D", 0, 1),
        seg("C", 1, 1, "B", 1, 0), /* reversed: B -> C */
        seg("D", 0, 1, "A", 0, 0),
    };
    cdsr_polygon_t p;
    char err[256];
    assert_int_equal(cdsr_transfer_chain(s, 4, &p, err, sizeof err), 0);
    assert_int_equal(p.n, 4);
    assert_vertex(&p, 0, 0, 0);
    assert_vertex(&p, 1, 1, 0);
    assert_vertex(&p, 2, 1, 1);
    assert_vertex(&p, 3, 0, 1);
    assert_float_equal(cdsr_polygon_signed_area(&p), 1.0, 1e-12);
}

/* Segments that share no expression keep the input order (the world
 * parser's rule): (0,0)(3,0) then (3,2)(0,2) -> a 3 x 2 rectangle. */
static void test_chain_unlinked_keeps_order(void **state)
{
    (void)state;
    cdsr_transfer_segment_t s[2] = {seg("P", 0, 0, "Q", 3, 0), seg("R", 3, 2, "S", 0, 2)};
    cdsr_polygon_t p;
    char err[256];
    assert_int_equal(cdsr_transfer_chain(s, 2, &p, err, sizeof err), 0);
    assert_int_equal(p.n, 4);
    assert_float_equal(cdsr_polygon_signed_area(&p), 6.0, 1e-12);
    assert_int_equal(cdsr_transfer_chain(s, 0, &p, err, sizeof err), -1);
    assert_non_null(strstr(err, "0 boundary segments"));
}

/* A bow tie (0,0) (2,2) (2,0) (0,2): edges 0 and 2 cross at (1,1);
 * reversing vertices 1..2 gives the square (0,0) (2,0) (2,2) (0,2), area 4. */
static void test_untangle_bow_tie(void **state)
{
    (void)state;
    cdsr_polygon_t p = poly(4, (double[]){0, 0, 2, 2, 2, 0, 0, 2});
    assert_true(cdsr_polygon_self_intersects(&p));
    assert_int_equal(cdsr_transfer_make_simple(&p), CDSR_SIMPLE_UNTANGLED);
    assert_false(cdsr_polygon_self_intersects(&p));
    assert_int_equal(p.n, 4);
    assert_float_equal(cdsr_polygon_signed_area(&p), 4.0, 1e-12);
}

/* (0,2) (2,0) (3,0) (1,0) (0,0): the spike at (3,0) and then the
 * collinear (1,0) go, leaving the clockwise triangle (0,2) (2,0) (0,0),
 * turned counter-clockwise: area 2. */
static void test_clean_and_orient(void **state)
{
    (void)state;
    cdsr_polygon_t p = poly(5, (double[]){0, 2, 2, 0, 3, 0, 1, 0, 0, 0});
    assert_true(cdsr_transfer_make_simple(&p) >= 0);
    assert_int_equal(p.n, 3);
    assert_float_equal(cdsr_polygon_signed_area(&p), 2.0, 1e-12);
    cdsr_polygon_t line = poly(3, (double[]){0, 0, 1, 1, 2, 2});
    assert_int_equal(cdsr_transfer_make_simple(&line), -1);
    cdsr_polygon_t dot = poly(3, (double[]){5, 5, 5, 5, 5, 5});
    assert_int_equal(cdsr_transfer_make_simple(&dot), -1);
}

/* The square [-1,1]^2 clipped to the room [0,4]^2 is [0,1]^2: area 1. */
static void test_clip_square(void **state)
{
    (void)state;
    cdsr_polygon_t s = poly(4, (double[]){-1, -1, 1, -1, 1, 1, -1, 1});
    cdsr_polygon_t room = poly(4, (double[]){0, 0, 4, 0, 4, 4, 0, 4});
    cdsr_polygon_t out;
    assert_int_equal(cdsr_transfer_clip(&s, &room, &out), 1);
    assert_int_equal(out.n, 4);
    assert_float_equal(cdsr_polygon_signed_area(&out), 1.0, 1e-12);
    for (int i = 0; i < out.n; i++) {
        assert_true(out.v[i].x >= -1e-12 && out.v[i].x <= 1 + 1e-12);
        assert_true(out.v[i].y >= -1e-12 && out.v[i].y <= 1 + 1e-12);
    }
    /* Wholly outside: no area. */
    cdsr_polygon_t far = poly(3, (double[]){10, 10, 11, 10, 10, 11});
    assert_int_equal(cdsr_transfer_clip(&far, &room, &out), -1);
    assert_int_equal(out.n, 0);
}

/* A subject inside the room, or on its walls, is its own clip: the same
 * vertices (counter-clockwise), where CGAL's exact clip starts elsewhere. The L of
 * area 7 fills two walls of [0,4]^2; a square given clockwise sits in a
 * corner. A vertex a micrometre outside is cut off. */
static void test_clip_inside_kept_whole(void **state)
{
    (void)state;
    cdsr_polygon_t room = poly(4, (double[]){0, 0, 4, 0, 4, 4, 0, 4});
    cdsr_polygon_t l = poly(6, (double[]){0, 0, 4, 0, 4, 1, 1, 1, 1, 4, 0, 4});
    cdsr_polygon_t out;
    assert_int_equal(cdsr_transfer_clip(&l, &room, &out), 1);
    assert_int_equal(out.n, 6);
    for (int i = 0; i < 6; i++) {
        assert_true(out.v[i].x == l.v[i].x);
        assert_true(out.v[i].y == l.v[i].y);
    }
    assert_float_equal(cdsr_polygon_signed_area(&out), 7.0, 0);
    /* CGAL's clip: the same six vertices, from the leftmost top one */
    cdsr_polygon_t exact;
    assert_int_equal(cdsr_transfer_clip_exact(&l, &room, &exact), 1);
    assert_int_equal(exact.n, 6);
    assert_true(exact.v[0].x == 0 && exact.v[0].y == 4);
    for (int i = 0; i < 6; i++)
        assert_true(exact.v[(i + 1) % 6].x == l.v[i].x && exact.v[(i + 1) % 6].y == l.v[i].y);
    double third = 1.0 / 3.0;
    cdsr_polygon_t cw = poly(4, (double[]){0, 0, 0, 2 + third, 2 + third, 2 + third, 2 + third, 0});
    assert_int_equal(cdsr_transfer_clip(&cw, &room, &out), 1);
    assert_int_equal(out.n, 4);
    assert_true(cdsr_polygon_signed_area(&out) > 0);
    for (int i = 0; i < 4; i++) {
        bool same = false;
        for (int k = 0; k < 4; k++)
            same |= out.v[i].x == cw.v[k].x && out.v[i].y == cw.v[k].y;
        assert_true(same);
    }
    cdsr_polygon_t over = poly(4, (double[]){0, 0, 2, 0, 2, 2, -1e-6, 2});
    assert_int_equal(cdsr_transfer_clip(&over, &room, &out), 1);
    assert_float_equal(cdsr_polygon_signed_area(&out), 4.0, 1e-9);
    assert_true(cdsr_polygon_signed_area(&out) < cdsr_polygon_signed_area(&over));
    for (int i = 0; i < out.n; i++)
        assert_true(out.v[i].x >= 0);
}

/* A concave subject, the L (0,0) (4,0) (4,1) (1,1) (1,4) (0,4) of area 7,
 * clipped to the triangle x + y <= 4: the bottom bar loses the corner
 * triangle (3,1) (4,0) (4,1) of area 0.5, the upright bar the triangle
 * (1,3) (1,4) (0,4) of area 0.5: 7 - 1 = 6. A clockwise room works too. */
static void test_clip_concave_subject(void **state)
{
    (void)state;
    cdsr_polygon_t l = poly(6, (double[]){0, 0, 4, 0, 4, 1, 1, 1, 1, 4, 0, 4});
    cdsr_polygon_t tri = poly(3, (double[]){0, 0, 0, 4, 4, 0});
    cdsr_polygon_t out;
    assert_int_equal(cdsr_transfer_clip(&l, &tri, &out), 1);
    assert_float_equal(cdsr_polygon_signed_area(&out), 6.0, 1e-9);
}

/* A room that is not convex is replaced by its hull: the L above has hull
 * (0,0) (4,0) (4,1) (1,4) (0,4), whose edge (4,1)-(1,4) is x + y = 5; the
 * square [2,3]^2 loses the corner x + y > 5, a triangle of area 0.5. */
static void test_clip_to_hull_of_concave_room(void **state)
{
    (void)state;
    cdsr_polygon_t l = poly(6, (double[]){0, 0, 4, 0, 4, 1, 1, 1, 1, 4, 0, 4});
    assert_false(cdsr_transfer_is_convex(&l));
    cdsr_polygon_t h;
    cdsr_transfer_convex_hull(&l, &h);
    assert_int_equal(h.n, 5);
    assert_float_equal(cdsr_polygon_signed_area(&h), 16.0 - 4.5, 1e-9); /* 4x4 minus the triangle (1,4)(4,4)(4,1) */
    cdsr_polygon_t sq = poly(4, (double[]){2, 2, 3, 2, 3, 3, 2, 3});
    cdsr_polygon_t out;
    assert_int_equal(cdsr_transfer_clip(&sq, &l, &out), 1);
    assert_float_equal(cdsr_polygon_signed_area(&out), 0.5, 1e-9);
}

/* The hull of a square's corners, its centre and an edge midpoint is the
 * four corners, counter-clockwise. */
static void test_hull(void **state)
{
    (void)state;
    cdsr_polygon_t p = poly(6, (double[]){0, 0, 1, 1, 2, 0, 2, 2, 1, 0, 0, 2});
    cdsr_polygon_t h;
    cdsr_transfer_convex_hull(&p, &h);
    assert_int_equal(h.n, 4);
    assert_float_equal(cdsr_polygon_signed_area(&h), 4.0, 1e-12);
    assert_true(cdsr_transfer_is_convex(&h));
}

/* A concave subject whose two arms the room cuts apart: the U (0,0) (3,0)
 * (3,3) (1.5,3) (1.5,1) (1,1) (1,3) (0,3) in the room y >= 2 is the left
 * arm [0,1] x [2,3] (area 1) and the right one [1.5,3] x [2,3] (area
 * 1.5). One polygon cannot be both without bridge edges along the room's
 * side, which make it not simple; the clip gives the larger piece, simple,
 * and says there were two. */
static void test_clip_into_pieces(void **state)
{
    (void)state;
    cdsr_polygon_t u = poly(8, (double[]){0, 0, 3, 0, 3, 3, 1.5, 3, 1.5, 1, 1, 1, 1, 3, 0, 3});
    cdsr_polygon_t room = poly(4, (double[]){-1, 2, 4, 2, 4, 4, -1, 4});
    cdsr_polygon_t out;
    assert_int_equal(cdsr_transfer_clip(&u, &room, &out), 2);
    assert_false(cdsr_polygon_self_intersects(&out));
    assert_int_equal(out.n, 4);
    assert_float_equal(cdsr_polygon_signed_area(&out), 1.5, 1e-12);
    for (int i = 0; i < out.n; i++)
        assert_true(out.v[i].x >= 1.5 && out.v[i].x <= 3 && out.v[i].y >= 2 && out.v[i].y <= 3);
}

/* A room that is not simple, the pentagram of the regular pentagon's
 * corners (every turn the same way, so it looked convex), is replaced by
 * the convex hull of its corners, the pentagon: a square well inside it is
 * kept whole. */
static void test_clip_to_pentagram_room(void **state)
{
    (void)state;
    cdsr_polygon_t star;
    star.n = 5;
    for (int k = 0; k < 5; k++) {
        double a = M_PI / 2 + 2 * (2 * M_PI / 5) * k;
        star.v[k] = (cdsr_vec2_t){10 * cos(a), 10 * sin(a)};
    }
    assert_true(cdsr_polygon_self_intersects(&star));
    assert_false(cdsr_transfer_is_convex(&star)); /* its turns are all left, but go round twice */
    cdsr_polygon_t sq = poly(4, (double[]){-2, -2, 2, -2, 2, 2, -2, 2});
    cdsr_polygon_t out;
    assert_int_equal(cdsr_transfer_clip(&sq, &star, &out), 1);
    assert_float_equal(cdsr_polygon_signed_area(&out), 16.0, 1e-9);
}

/* A NaN vertex is no polygon: neither made simple nor clipped, as
 * subject or as room (an area test written "area <= eps" lets NaN by). */
static void test_nan_rejected(void **state)
{
    (void)state;
    cdsr_polygon_t p = poly(4, (double[]){0, 0, 2, 0, NAN, 2, 0, 2});
    assert_int_equal(cdsr_transfer_make_simple(&p), -1);
    cdsr_polygon_t sq = poly(4, (double[]){0, 0, 2, 0, 2, 2, 0, 2});
    cdsr_polygon_t nan_sq = poly(4, (double[]){0, 0, 2, 0, 2, NAN, 0, 2});
    cdsr_polygon_t out;
    assert_int_equal(cdsr_transfer_clip(&nan_sq, &sq, &out), -1);
    assert_int_equal(out.n, 0);
    assert_int_equal(cdsr_transfer_clip(&sq, &nan_sq, &out), -1);
    assert_int_equal(out.n, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_chain_front_region),
        cmocka_unit_test(test_chain_by_expression),
        cmocka_unit_test(test_chain_unlinked_keeps_order),
        cmocka_unit_test(test_untangle_bow_tie),
        cmocka_unit_test(test_clean_and_orient),
        cmocka_unit_test(test_clip_square),
        cmocka_unit_test(test_clip_inside_kept_whole),
        cmocka_unit_test(test_clip_concave_subject),
        cmocka_unit_test(test_clip_to_hull_of_concave_room),
        cmocka_unit_test(test_hull),
        cmocka_unit_test(test_nan_rejected),
        cmocka_unit_test(test_clip_into_pieces),
        cmocka_unit_test(test_clip_to_pentagram_room),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
