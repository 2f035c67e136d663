/* Orientation variants (services/sme/transfer/orient.h): the relabelling of the 8
 * directional predicates and the 12 anchor functions equals turning the
 * geometry, checked by evaluating lib/anchor.h on turned shapes; and a
 * base transfers into a target turned by 90 degrees. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "anchor.h"
#include "services/sme/library/library.h"
#include "services/sme/transfer/orient.h"
#include "services/sme/transfer/transfer.h"

static void test_names_by_hand(void **state)
{
    (void)state;
    /* x' = -y, y' = x (rot90): the top band's right end becomes the left
     * band's top end. */
    assert_string_equal(cdsr_orient_name(1, "XMaxYMostFn"), "YMaxXFewestFn");
    assert_string_equal(cdsr_orient_name(1, "XMidYMostFn"), "YMidXFewestFn");
    assert_string_equal(cdsr_orient_name(2, "XMaxYMostFn"), "XMinYFewestFn");
    /* Mirror x -> -x: the top band's right end becomes its left end. */
    assert_string_equal(cdsr_orient_name(4, "XMaxYMostFn"), "XMinYMostFn");
    assert_string_equal(cdsr_orient_name(4, "YMidXMostFn"), "YMidXFewestFn");
    assert_string_equal(cdsr_orient_name(1, "xPlusYZero"), "xZeroYPlus");
    assert_string_equal(cdsr_orient_name(3, "xPlusYPlus"), "xPlusYMinus");
    assert_string_equal(cdsr_orient_name(4, "xPlusYPlus"), "xMinusYPlus");
    assert_string_equal(cdsr_orient_name(5, "xPlusYZero"), "xZeroYMinus"); /* mirror: -x, then rot90: -y */
    /* the facing attributes (qsr.h) turn as their directions do */
    assert_string_equal(cdsr_orient_name(1, "xPlusYZeroFacing"), "xZeroYPlusFacing");
    assert_string_equal(cdsr_orient_name(2, "xZeroYMinusFacing"), "xZeroYPlusFacing");
    assert_string_equal(cdsr_orient_name(4, "xPlusYZeroFacing"), "xMinusYZeroFacing");
    assert_string_equal(cdsr_orient_name(4, "xZeroYPlusFacing"), "xZeroYPlusFacing");
    assert_string_equal(cdsr_orient_name(5, "xPlusYZeroFacing"), "xZeroYMinusFacing");
    assert_null(cdsr_orient_name(1, "Facing"));
    assert_null(cdsr_orient_name(1, "xPlusYZeroFacings"));
    assert_null(cdsr_orient_name(1, "Desk1"));
    assert_null(cdsr_orient_name(1, "boundarySegment"));
    char out[128];
    assert_int_equal(cdsr_orient_text(1, "(boundarySegment R (XMaxYMostFn Desk1) (YMinXFewestFn Group-2))", out,
                                      sizeof out),
                     0);
    assert_string_equal(out, "(boundarySegment R (YMaxXFewestFn Desk1) (XMaxYFewestFn Group-2))");
    /* Derived anchors (lib/anchor_derived.h): the plain part turns, the margin stays. */
    assert_int_equal(cdsr_orient_text(1, "(boundarySegment R (XMaxYMostOut50CmFn Desk1) (CentreFn G))", out,
                                      sizeof out),
                     0);
    assert_string_equal(out, "(boundarySegment R (YMaxXFewestOut50CmFn Desk1) (CentreFn G))");
    assert_int_equal(cdsr_orient_text(4, "(XMidYMostOut25PcFn Desk1)", out, sizeof out), 0);
    assert_string_equal(out, "(XMidYMostOut25PcFn Desk1)");
    assert_int_equal(cdsr_orient_text(4, "(YMidXMostOut25PcFn Desk1)", out, sizeof out), 0);
    assert_string_equal(out, "(YMidXFewestOut25PcFn Desk1)");
    assert_int_equal(cdsr_orient_text(0, "(xPlusYZero A B)", out, sizeof out), 0);
    assert_string_equal(out, "(xPlusYZero A B)");
    assert_int_equal(cdsr_orient_text(2, "(xPlusYZero A B)", out, 8), -1);
}

/* Every variant permutes each vocabulary: no two names map to one. */
static void test_permutations(void **state)
{
    (void)state;
    for (int v = 0; v < CDSR_ORIENT_NVARIANTS; v++) {
        bool seen[CDSR_ANCHOR_NFUNCTIONS] = {false}, dseen[8] = {false};
        for (int i = 0; i < CDSR_ANCHOR_NFUNCTIONS; i++) {
            const char *n = cdsr_orient_name(v, cdsr_anchor_name(i));
            assert_non_null(n);
            int j = cdsr_anchor_parse(n, NULL);
            assert_true(j >= 0 && !seen[j]);
            seen[j] = true;
            if (v == 0)
                assert_int_equal(i, j);
        }
        for (int k = 0; k < 8; k++) {
            int j = cdsr_orient_direction_index(cdsr_orient_name(v, cdsr_orient_direction_name(k)));
            assert_true(j >= 0 && !dseen[j]);
            dseen[j] = true;
        }
    }
}

/* A directional predicate's canonical vector (45k degrees), turned, is the
 * renamed predicate's. */
static void test_directions_turn_with_the_frame(void **state)
{
    (void)state;
    for (int v = 0; v < CDSR_ORIENT_NVARIANTS; v++)
        for (int k = 0; k < 8; k++) {
            double a = k * M_PI / 4;
            cdsr_vec2_t t = cdsr_orient_point(v, (cdsr_vec2_t){cos(a), sin(a)});
            int j = cdsr_orient_direction_index(cdsr_orient_name(v, cdsr_orient_direction_name(k)));
            assert_float_equal(t.x, cos(j * M_PI / 4), 1e-12);
            assert_float_equal(t.y, sin(j * M_PI / 4), 1e-12);
        }
}

static cdsr_polygon_t turned(int v, const cdsr_polygon_t *p)
{
    cdsr_polygon_t q = *p;
    for (int i = 0; i < p->n; i++)
        q.v[i] = cdsr_orient_point(v, p->v[i]);
    return q;
}

/* anchor(turn(P), renamed f) == turn(anchor(P, f)) for every function and
 * variant, on an L-shape (axis-aligned sides: the tie rule matters) and on
 * a skewed quadrilateral (bands cut its edges). */
static void test_anchors_turn_with_the_frame(void **state)
{
    (void)state;
    cdsr_polygon_t ell = {.n = 6, .v = {{0, 0}, {4, 0}, {4, 1}, {1, 1}, {1, 3}, {0, 3}}};
    cdsr_polygon_t quad = {.n = 4, .v = {{0.3, 0.1}, {5, 1.2}, {4.1, 3.7}, {-0.8, 2.2}}};
    const cdsr_polygon_t *shapes[] = {&ell, &quad};
    for (int s = 0; s < 2; s++)
        for (int v = 0; v < CDSR_ORIENT_NVARIANTS; v++) {
            cdsr_polygon_t t = turned(v, shapes[s]);
            const cdsr_polygon_t *tp = &t, *op = shapes[s];
            for (int i = 0; i < CDSR_ANCHOR_NFUNCTIONS; i++) {
                cdsr_vec2_t a, b;
                assert_int_equal(cdsr_anchor_eval_named(&op, 1, cdsr_anchor_name(i), CDSR_ANCHOR_BAND, &a), 0);
                assert_int_equal(
                    cdsr_anchor_eval_named(&tp, 1, cdsr_orient_name(v, cdsr_anchor_name(i)), CDSR_ANCHOR_BAND, &b),
                    0);
                cdsr_vec2_t ta = cdsr_orient_point(v, a);
                assert_float_equal(ta.x, b.x, 1e-9);
                assert_float_equal(ta.y, b.y, 1e-9);
            }
        }
    /* By hand, the L's XMaxYMostFn is (1, 3) (top band y >= 2.85, x <= 1);
     * turned by 90 it is (-3, 1), the turned L's YMaxXFewestFn. */
    cdsr_polygon_t t = turned(1, &ell);
    const cdsr_polygon_t *tp = &t;
    cdsr_vec2_t b;
    assert_int_equal(cdsr_anchor_eval_named(&tp, 1, "YMaxXFewestFn", CDSR_ANCHOR_BAND, &b), 0);
    assert_float_equal(b.x, -3, 1e-12);
    assert_float_equal(b.y, 1, 1e-12);
}

static void box_anchors(cdsr_case_t *c, const char *e, double x0, double y0, double x1, double y1)
{
    cdsr_polygon_t p = {.n = 4, .v = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}};
    const cdsr_polygon_t *pp = &p;
    for (int i = 0; i < CDSR_ANCHOR_NFUNCTIONS; i++) {
        cdsr_vec2_t a;
        assert_int_equal(cdsr_anchor_eval_named(&pp, 1, cdsr_anchor_name(i), CDSR_ANCHOR_BAND, &a), 0);
        assert_int_equal(cdsr_case_add_anchor(c, e, cdsr_anchor_name(i), a), 0);
    }
}

/* The paper's Figure 3 base, the gap between two desks ([2,3] x [1,2]),
 * and a target that is the base turned by 90 degrees: Desk11 = turned Desk1
 * at [-2,-1] x [3,4], Desk12 = turned Desk2 at [-2,-1] x [1,2], and
 * xMinusYZero turned is xZeroYMinus. The gap turned is [-2,-1] x [2,3]. */
static void test_transfer_into_a_turned_room(void **state)
{
    (void)state;
    const char *base[] = {"(group Desk1 Desk2)", "(xMinusYZero Desk1 Desk2)", "(xMinusYZero Desk3 Desk4)",
                          "(isa Desk3 Desk)", "(regionType CDSR1 FrontRegion)",
                          "(boundarySegment CDSR1 (XMinYMostFn Desk1) (XMaxYMostFn Desk2))",
                          "(boundarySegment CDSR1 (XMaxYMostFn Desk2) (XMaxYFewestFn Desk2))",
                          "(boundarySegment CDSR1 (XMaxYFewestFn Desk2) (XMinYFewestFn Desk1))",
                          "(boundarySegment CDSR1 (XMinYFewestFn Desk1) (XMinYMostFn Desk1))", NULL};
    cdsr_case_t b, t;
    cdsr_case_init(&b);
    strcpy(b.room, "Room3");
    for (int i = 0; base[i]; i++)
        assert_int_equal(cdsr_case_add_fact(&b, base[i], false, 0), 0);
    box_anchors(&b, "Desk1", 3, 1, 4, 2);
    box_anchors(&b, "Desk2", 1, 1, 2, 2);
    cdsr_library_entry_t e;
    char err[CDSR_LIBRARY_ERROR_MAX];
    assert_int_equal(cdsr_library_entry_from_case(&e, "fig3", &b, err, sizeof err), 0);
    cdsr_case_clear(&b);

    cdsr_case_init(&t);
    strcpy(t.room, "Room7");
    assert_int_equal(cdsr_case_add_fact(&t, "(group Desk11 Desk12)", false, 0), 0);
    assert_int_equal(cdsr_case_add_fact(&t, "(xZeroYMinus Desk11 Desk12)", false, 0), 0);
    box_anchors(&t, "Desk11", -2, 3, -1, 4);
    box_anchors(&t, "Desk12", -2, 1, -1, 2);
    t.room_polygon = (cdsr_polygon_t){.n = 4, .v = {{-5, 0}, {0, 0}, {0, 5}, {-5, 5}}};

    cdsr_transfer_result_t *r = malloc(sizeof *r), *r0 = malloc(sizeof *r0);
    assert_int_equal(cdsr_transfer_from_base(&e, &e.regions[0], &t, NULL, r), CDSR_TRANSFER_OK);
    /* rot90 and mirror-rot270 both turn xMinusYZero into xZeroYMinus; the
     * tie goes to the lower variant. */
    assert_int_equal(r->orientation, 1);
    assert_float_equal(cdsr_polygon_signed_area(&r->polygon), 1.0, 1e-9);
    for (int i = 0; i < r->polygon.n; i++) {
        assert_true(r->polygon.v[i].x >= -2 - 1e-9 && r->polygon.v[i].x <= -1 + 1e-9);
        assert_true(r->polygon.v[i].y >= 2 - 1e-9 && r->polygon.v[i].y <= 3 + 1e-9);
    }
    assert_string_equal(r->segments[0].from, "(YMinXFewestFn Desk11)"); /* XMinYMostFn turned */

    /* As taught only: the group alone maps, at a lower score, and the
     * region lands elsewhere (the desks' "top" edges are their right ones). */
    cdsr_transfer_options_t o;
    cdsr_transfer_options_default(&o);
    o.orientations = false;
    assert_int_equal(cdsr_transfer_from_base(&e, &e.regions[0], &t, &o, r0), CDSR_TRANSFER_OK);
    assert_int_equal(r0->orientation, 0);
    assert_true(r0->score < r->score);
    free(r);
    free(r0);
    cdsr_case_clear(&t);
    cdsr_library_entry_free(&e);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_names_by_hand),
        cmocka_unit_test(test_permutations),
        cmocka_unit_test(test_directions_turn_with_the_frame),
        cmocka_unit_test(test_anchors_turn_with_the_frame),
        cmocka_unit_test(test_transfer_into_a_turned_room),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
