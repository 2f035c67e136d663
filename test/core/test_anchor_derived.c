/* Derived anchors (lib/anchor_derived.h) on hand-computed boxes. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <math.h>
#include <string.h>
#include <cmocka.h>

#include "anchor.h"
#include "anchor_derived.h"

#define EPS 1e-9

/* The 12 plain anchors of the box [x0, x1] x [y0, y1] (lib/anchor.h). */
static void box_anchors(double x0, double y0, double x1, double y1, cdsr_vec2_t a[CDSR_ANCHOR_NFUNCTIONS])
{
    cdsr_polygon_t p = {.n = 4, .v = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}};
    const cdsr_polygon_t *polys[1] = {&p};
    assert_int_equal(cdsr_anchor_eval_all(polys, 1, CDSR_ANCHOR_BAND, a), 0);
}

static void eval_named(const cdsr_vec2_t a[CDSR_ANCHOR_NFUNCTIONS], const char *name, double x, double y)
{
    cdsr_anchor_derived_t d;
    assert_int_equal(cdsr_anchor_derived_parse(name, &d), 0);
    cdsr_vec2_t q;
    assert_int_equal(cdsr_anchor_derived_eval(a, &d, &q), 0);
    assert_true(fabs(q.x - x) < EPS);
    assert_true(fabs(q.y - y) < EPS);
}

static void test_parse_and_format(void **state)
{
    (void)state;
    cdsr_anchor_derived_t d;
    assert_int_equal(cdsr_anchor_derived_parse("XMaxYMostOut50CmFn", &d), 0);
    assert_int_equal(d.kind, CDSR_ANCHOR_OUT_CM);
    assert_int_equal(d.base, 0);
    assert_int_equal(d.amount, 50);
    assert_int_equal(cdsr_anchor_derived_parse("YMidXFewestOut25PcFn", &d), 0);
    assert_int_equal(d.kind, CDSR_ANCHOR_OUT_PC);
    assert_int_equal(d.base, 11);
    char buf[64];
    assert_int_equal(cdsr_anchor_derived_format(&d, buf, sizeof buf), 0);
    assert_string_equal(buf, "YMidXFewestOut25PcFn");
    assert_int_equal(cdsr_anchor_derived_parse("CentreFn", &d), 0);
    assert_int_equal(d.kind, CDSR_ANCHOR_CENTRE);
    assert_int_equal(cdsr_anchor_derived_parse("XMinYMostFn", &d), 0);
    assert_int_equal(d.kind, CDSR_ANCHOR_PLAIN);
    assert_int_equal(d.base, 2);
    const char *bad[] = {"XMaxYMostOut0CmFn", "XMaxYMostOut1001CmFn", "XMaxYMostOut50Fn", "XMaxYMostOut05CmFn",
                         "OutFn", "XMaxYOut50CmFn", "XMaxYMostOut50CmFnx", "XMaxYMostOut-5CmFn", "Centre"};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++)
        assert_int_equal(cdsr_anchor_derived_parse(bad[i], NULL), -1);
    assert_int_equal(cdsr_anchor_derived_format(&d, buf, 5), -1);
}

/* A 2 x 1 desk at [1, 3] x [2, 3]. */
static void test_out_margin_and_fraction(void **state)
{
    (void)state;
    cdsr_vec2_t a[CDSR_ANCHOR_NFUNCTIONS];
    box_anchors(1, 2, 3, 3, a);
    /* Corners of the box grown by 0.5 m: [0.5, 3.5] x [1.5, 3.5]. */
    eval_named(a, "XMaxYMostOut50CmFn", 3.5, 3.5);
    eval_named(a, "YMaxXMostOut50CmFn", 3.5, 3.5);
    eval_named(a, "XMinYFewestOut50CmFn", 0.5, 1.5);
    eval_named(a, "YMinXMostOut50CmFn", 3.5, 1.5);
    eval_named(a, "YMaxXFewestOut50CmFn", 0.5, 3.5);
    /* Mid anchors move along one axis only: the top side's middle goes up. */
    eval_named(a, "XMidYMostOut50CmFn", 2.0, 3.5);
    eval_named(a, "YMidXFewestOut50CmFn", 0.5, 2.5);
    /* 25 % of the extent: 0.5 m along x (2 m), 0.25 m along y (1 m). */
    eval_named(a, "XMaxYMostOut25PcFn", 3.5, 3.25);
    eval_named(a, "XMinYFewestOut25PcFn", 0.5, 1.75);
    eval_named(a, "XMidYFewestOut100PcFn", 2.0, 1.0);
    eval_named(a, "CentreFn", 2.0, 2.5);
    eval_named(a, "XMinYMostFn", 1.0, 3.0);
}

/* The same desk turned by 30 degrees about the origin: the margin follows
 * its sides, as anchors computed in a turned room's frame and stored in map
 * coordinates do (services/qsr). */
static void test_turned_frame(void **state)
{
    (void)state;
    cdsr_vec2_t a[CDSR_ANCHOR_NFUNCTIONS];
    box_anchors(1, 2, 3, 3, a);
    double c = cos(M_PI / 6), s = sin(M_PI / 6);
    for (int i = 0; i < CDSR_ANCHOR_NFUNCTIONS; i++)
        a[i] = (cdsr_vec2_t){c * a[i].x - s * a[i].y, s * a[i].x + c * a[i].y};
    /* (3.5, 3.5) turned. */
    eval_named(a, "XMaxYMostOut50CmFn", c * 3.5 - s * 3.5, s * 3.5 + c * 3.5);
    eval_named(a, "CentreFn", c * 2.0 - s * 2.5, s * 2.0 + c * 2.5);
}

/* A wall-thin board along x at y = 5 from x = 0 to 4: no y extent, so y is
 * x turned left; a point entity has no axes. */
static void test_flat_and_point(void **state)
{
    (void)state;
    cdsr_vec2_t a[CDSR_ANCHOR_NFUNCTIONS];
    cdsr_polygon_t seg = {.n = 2, .v = {{0, 5}, {4, 5}}};
    const cdsr_polygon_t *polys[1] = {&seg};
    assert_int_equal(cdsr_anchor_eval_all(polys, 1, CDSR_ANCHOR_BAND, a), 0);
    eval_named(a, "XMaxYFewestOut20CmFn", 4.2, 4.8);
    eval_named(a, "XMidYMostOut20CmFn", 2.0, 5.2);
    for (int i = 0; i < CDSR_ANCHOR_NFUNCTIONS; i++)
        a[i] = (cdsr_vec2_t){1, 1};
    cdsr_anchor_derived_t d;
    assert_int_equal(cdsr_anchor_derived_parse("XMaxYMostOut20CmFn", &d), 0);
    cdsr_vec2_t q;
    assert_int_equal(cdsr_anchor_derived_eval(a, &d, &q), -1);
}

/* From a case's anchor table, as transfer and the evaluation look them up. */
static void test_lookup_in_case(void **state)
{
    (void)state;
    cdsr_vec2_t a[CDSR_ANCHOR_NFUNCTIONS];
    box_anchors(1, 2, 3, 3, a);
    cdsr_case_t c;
    cdsr_case_init(&c);
    for (int i = 0; i < CDSR_ANCHOR_NFUNCTIONS; i++)
        assert_int_equal(cdsr_case_add_anchor(&c, "Desk1", cdsr_anchor_name(i), a[i]), 0);
    assert_int_equal(cdsr_case_add_anchor(&c, "Desk2", "XMaxYMostFn", (cdsr_vec2_t){9, 9}), 0);
    cdsr_vec2_t q;
    assert_int_equal(cdsr_anchor_derived_lookup(&c, "Desk1", "XMinYMostOut10CmFn", &q), 0);
    assert_true(fabs(q.x - 0.9) < EPS && fabs(q.y - 3.1) < EPS);
    assert_int_equal(cdsr_anchor_derived_lookup(&c, "Desk2", "XMaxYMostFn", &q), 0);
    assert_true(q.x == 9 && q.y == 9);
    /* Desk2 has one row of 12: nothing to derive from. */
    assert_int_equal(cdsr_anchor_derived_lookup(&c, "Desk2", "CentreFn", &q), -1);
    assert_int_equal(cdsr_anchor_derived_lookup(&c, "Desk3", "XMaxYMostFn", &q), -1);
    assert_int_equal(cdsr_anchor_derived_lookup(&c, "Desk1", "NoSuchFn", &q), -1);
    cdsr_case_clear(&c);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_parse_and_format),
        cmocka_unit_test(test_out_margin_and_fraction),
        cmocka_unit_test(test_turned_frame),
        cmocka_unit_test(test_flat_and_point),
        cmocka_unit_test(test_lookup_in_case),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
