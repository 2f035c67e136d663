/* cdsr_outline_trace on hand-drawn masks: the outline's corners, which
 * piece is kept, holes and pinches, and a staircase simplified. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "outline.h"

/* rows[j] is row j from the bottom: '#' a cell of weight 1, '9' of 9. */
static double *mask(const char *const *rows, int ny, cdsr_outline_grid_t *g, double x0, double y0, double cell)
{
    g->nx = (int)strlen(rows[0]);
    g->ny = ny;
    g->x0 = x0, g->y0 = y0, g->cell = cell;
    double *w = calloc((size_t)g->nx * ny, sizeof *w);
    for (int j = 0; j < ny; j++)
        for (int i = 0; i < g->nx; i++)
            w[j * g->nx + i] = rows[j][i] == '#' ? 1 : rows[j][i] == '9' ? 9 : 0;
    return w;
}

static void assert_vertex(const cdsr_polygon_t *p, double x, double y)
{
    for (int k = 0; k < p->n; k++)
        if (fabs(p->v[k].x - x) < 1e-9 && fabs(p->v[k].y - y) < 1e-9)
            return;
    fail_msg("no vertex (%g, %g)", x, y);
}

/* Three by two cells of 0.5 m from (1, 2): the rectangle (1, 2)-(2.5, 3),
 * counter-clockwise, four corners. */
static void test_rectangle(void **state)
{
    (void)state;
    static const char *const rows[] = {".....", ".###.", ".###.", "....."};
    cdsr_outline_grid_t g;
    double *w = mask(rows, 4, &g, 0.5, 1.5, 0.5);
    cdsr_polygon_t p;
    assert_int_equal(cdsr_outline_trace(&g, w, &p), 6);
    assert_int_equal(p.n, 4);
    assert_vertex(&p, 1.0, 2.0);
    assert_vertex(&p, 2.5, 2.0);
    assert_vertex(&p, 2.5, 3.0);
    assert_vertex(&p, 1.0, 3.0);
    assert_true(fabs(cdsr_polygon_signed_area(&p) - 1.5) < 1e-9);
    free(w);
}

/* The heavier piece wins, not the larger: one cell of 9 against three of 1. */
static void test_heaviest_piece(void **state)
{
    (void)state;
    static const char *const rows[] = {"###..9"};
    cdsr_outline_grid_t g;
    double *w = mask(rows, 1, &g, 0, 0, 1);
    cdsr_polygon_t p;
    assert_int_equal(cdsr_outline_trace(&g, w, &p), 1);
    assert_int_equal(p.n, 4);
    assert_vertex(&p, 5, 0);
    assert_vertex(&p, 6, 1);
    free(w);
}

/* A ring of eight cells: the hole is filled, the square is 3 x 3. */
static void test_hole_filled(void **state)
{
    (void)state;
    static const char *const rows[] = {"###", "#.#", "###"};
    cdsr_outline_grid_t g;
    double *w = mask(rows, 3, &g, 0, 0, 1);
    cdsr_polygon_t p;
    assert_int_equal(cdsr_outline_trace(&g, w, &p), 9);
    assert_int_equal(p.n, 4);
    assert_true(fabs(cdsr_polygon_area(&p) - 9) < 1e-9);
    free(w);
}

/* Two cells touching at a corner are one region, joined by the heavier of
 * the two cells between them (both 0 here: the tie goes to the one on the
 * right, (1, 0)). Without the joint the outline would touch itself at the
 * shared corner. */
static void test_pinch_closed(void **state)
{
    (void)state;
    static const char *const rows[] = {"#.", ".#"};
    cdsr_outline_grid_t g;
    double *w = mask(rows, 2, &g, 0, 0, 1); /* cells (0,0) and (1,1) */
    cdsr_polygon_t p;
    assert_int_equal(cdsr_outline_trace(&g, w, &p), 3);
    assert_false(cdsr_polygon_self_intersects(&p));
    assert_true(cdsr_polygon_signed_area(&p) > 0);
    /* the tie went to cell (1, 0): the outline reaches (2, 0) */
    bool right = false;
    for (int k = 0; k < p.n; k++)
        right |= fabs(p.v[k].x - 2) < 1e-9 && fabs(p.v[k].y) < 1e-9;
    assert_true(right);
    free(w);
}

/* A square turned 45 degrees, 10 m across, on 128 x 128 cells: the
 * staircase (some 500 corners) is simplified to a simple polygon within
 * CDSR_POLYGON_MAX whose area is that of the cells within the
 * simplification's first tolerance, a cell, along the perimeter
 * (28.3 m x 0.078 m = 2.2 m2). */
static void test_staircase_simplified(void **state)
{
    (void)state;
    cdsr_outline_grid_t g = {.nx = 128, .ny = 128, .x0 = -5, .y0 = -5, .cell = 10.0 / 128};
    double *w = calloc(128 * 128, sizeof *w);
    for (int j = 0; j < 128; j++)
        for (int i = 0; i < 128; i++) {
            double x = g.x0 + (i + 0.5) * g.cell, y = g.y0 + (j + 0.5) * g.cell;
            w[j * 128 + i] = fabs(x) + fabs(y) <= 5;
        }
    cdsr_polygon_t p;
    int cells = cdsr_outline_trace(&g, w, &p), marked = 0;
    for (int k = 0; k < 128 * 128; k++)
        marked += w[k] > 0;
    assert_int_equal(cells, marked);
    assert_true(p.n >= 4 && p.n <= CDSR_POLYGON_MAX);
    assert_false(cdsr_polygon_self_intersects(&p));
    assert_true(fabs(cdsr_polygon_signed_area(&p) - marked * g.cell * g.cell) < 2.2);
    free(w);
}

static void test_empty(void **state)
{
    (void)state;
    static const char *const rows[] = {"...", "..."};
    cdsr_outline_grid_t g;
    double *w = mask(rows, 2, &g, 0, 0, 1);
    cdsr_polygon_t p = {.n = 7};
    assert_int_equal(cdsr_outline_trace(&g, w, &p), 0);
    assert_int_equal(p.n, 0);
    free(w);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_rectangle),      cmocka_unit_test(test_heaviest_piece),
        cmocka_unit_test(test_hole_filled),    cmocka_unit_test(test_pinch_closed),
        cmocka_unit_test(test_staircase_simplified), cmocka_unit_test(test_empty),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
