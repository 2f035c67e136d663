/* Exact intersection areas (lib/overlap.h), each worked out by hand. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

#include "geom.h"
#include "overlap.h"

static double overlap(const cdsr_polygon_t *a, const cdsr_polygon_t *b)
{
    double area = -1;
    assert_int_equal(cdsr_overlap_area(a, b, &area), CDSR_OVERLAP_OK);
    return area;
}

/* [0,1]² ∩ [0.5,1.5]×[0,1] = [0.5,1]×[0,1]: 0.5. */
static void test_unit_squares_offset_by_half(void **state)
{
    (void)state;
    cdsr_polygon_t a = {4, {{0, 0}, {1, 0}, {1, 1}, {0, 1}}};
    cdsr_polygon_t b = {4, {{0.5, 0}, {1.5, 0}, {1.5, 1}, {0.5, 1}}};
    assert_float_equal(overlap(&a, &b), 0.5, 1e-15);
    assert_float_equal(overlap(&b, &a), 0.5, 1e-15);
}

/* Offset diagonally by (0.5, 0.5): a quarter of the square, 0.25. */
static void test_diagonal_offset(void **state)
{
    (void)state;
    cdsr_polygon_t a = {4, {{0, 0}, {1, 0}, {1, 1}, {0, 1}}};
    cdsr_polygon_t b = {4, {{0.5, 0.5}, {1.5, 0.5}, {1.5, 1.5}, {0.5, 1.5}}};
    assert_float_equal(overlap(&a, &b), 0.25, 1e-15);
}

/* A triangle (1,1) (3,1) (1,2) inside a 4×4 square: its own area, 1. */
static void test_triangle_inside_square(void **state)
{
    (void)state;
    cdsr_polygon_t sq = {4, {{0, 0}, {4, 0}, {4, 4}, {0, 4}}};
    cdsr_polygon_t tri = {3, {{1, 1}, {3, 1}, {1, 2}}};
    assert_float_equal(overlap(&sq, &tri), 1.0, 1e-15);
    assert_float_equal(overlap(&tri, &sq), 1.0, 1e-15);
}

/* A triangle sharing two of the square's edges: half the square. */
static void test_triangle_on_the_boundary(void **state)
{
    (void)state;
    cdsr_polygon_t sq = {4, {{0, 0}, {2, 0}, {2, 2}, {0, 2}}};
    cdsr_polygon_t tri = {3, {{0, 0}, {2, 0}, {0, 2}}};
    assert_float_equal(overlap(&sq, &tri), 2.0, 1e-15);
}

static void test_disjoint_and_touching(void **state)
{
    (void)state;
    cdsr_polygon_t a = {4, {{0, 0}, {1, 0}, {1, 1}, {0, 1}}};
    cdsr_polygon_t far = {4, {{5, 5}, {6, 5}, {6, 6}, {5, 6}}};
    cdsr_polygon_t edge = {4, {{1, 0}, {2, 0}, {2, 1}, {1, 1}}};  /* shares an edge only */
    assert_float_equal(overlap(&a, &far), 0.0, 0.0);
    assert_float_equal(overlap(&a, &edge), 0.0, 0.0);
}

/* L = [0,2]×[0,2] minus [1,2]×[1,2] (area 3); with [0.5,2.5]×[0.5,1.5]:
 * the strip [0.5,2]×[0.5,1] (0.75) plus [0.5,1]×[1,1.5] (0.25) = 1. */
static void test_non_convex_L(void **state)
{
    (void)state;
    cdsr_polygon_t L = {6, {{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}}};
    cdsr_polygon_t bar = {4, {{0.5, 0.5}, {2.5, 0.5}, {2.5, 1.5}, {0.5, 1.5}}};
    assert_float_equal(overlap(&L, &L), 3.0, 1e-15);
    assert_float_equal(overlap(&L, &bar), 1.0, 1e-15);
    /* Two L's: the intersection of an L and its point mirror about (1,1),
     * which is [1,2]x[1,2] removed at the other corner: the square minus two
     * unit corners = 2. */
    cdsr_polygon_t M = {6, {{2, 2}, {0, 2}, {0, 1}, {1, 1}, {1, 0}, {2, 0}}};
    assert_float_equal(overlap(&L, &M), 2.0, 1e-15);
}

/* Two L's whose intersection is two separate pieces: a U shape cut by a bar. */
static void test_two_pieces(void **state)
{
    (void)state;
    /* U: [0,3]×[0,3] minus [1,2]×[1,3]; area 9 - 2 = 7. */
    cdsr_polygon_t U = {8, {{0, 0}, {3, 0}, {3, 3}, {2, 3}, {2, 1}, {1, 1}, {1, 3}, {0, 3}}};
    cdsr_polygon_t bar = {4, {{-1, 2}, {4, 2}, {4, 2.5}, {-1, 2.5}}};
    /* two 1×0.5 pieces */
    assert_float_equal(overlap(&U, &bar), 1.0, 1e-15);
}

/* Clockwise input and a repeated vertex are accepted; a bow tie and a
 * degenerate polygon are refused. */
static void test_winding_and_invalid(void **state)
{
    (void)state;
    cdsr_polygon_t ccw = {4, {{0, 0}, {1, 0}, {1, 1}, {0, 1}}};
    cdsr_polygon_t cw = {5, {{0.5, 0}, {0.5, 1}, {1.5, 1}, {1.5, 0}, {0.5, 0}}};
    assert_float_equal(overlap(&ccw, &cw), 0.5, 1e-15);
    cdsr_polygon_t bowtie = {4, {{0, 0}, {1, 1}, {1, 0}, {0, 1}}};
    cdsr_polygon_t line = {3, {{0, 0}, {1, 1}, {2, 2}}};
    double area = 7;
    assert_int_equal(cdsr_overlap_area(&ccw, &bowtie, &area), CDSR_OVERLAP_EINVALID);
    assert_float_equal(area, 0.0, 0.0);
    assert_int_equal(cdsr_overlap_area(&line, &ccw, &area), CDSR_OVERLAP_EINVALID);
    cdsr_polygon_t two = {2, {{0, 0}, {1, 1}}};
    assert_int_equal(cdsr_overlap_area(&two, &ccw, &area), CDSR_OVERLAP_EINVALID);
}

/* Far from the origin: half of a unit square at (1000, 1000). */
static void test_far_from_origin(void **state)
{
    (void)state;
    cdsr_polygon_t sq = {4, {{1000, 1000}, {1001, 1000}, {1001, 1001}, {1000, 1001}}};
    cdsr_polygon_t tilted = {3, {{1000, 1000}, {1001, 1000}, {1000, 1001}}};
    assert_float_equal(overlap(&sq, &tilted), 0.5, 1e-12);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_unit_squares_offset_by_half),
        cmocka_unit_test(test_diagonal_offset),
        cmocka_unit_test(test_triangle_inside_square),
        cmocka_unit_test(test_triangle_on_the_boundary),
        cmocka_unit_test(test_disjoint_and_touching),
        cmocka_unit_test(test_non_convex_L),
        cmocka_unit_test(test_two_pieces),
        cmocka_unit_test(test_winding_and_invalid),
        cmocka_unit_test(test_far_from_origin),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
