/* The encoding of a drawn region (services/sme/transfer/encode.h) on hand-made rooms. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <cmocka.h>

#include "anchor.h"
#include "anchor_derived.h"
#include "services/sme/transfer/encode.h"

static cdsr_polygon_t box(double x0, double y0, double x1, double y1)
{
    return (cdsr_polygon_t){.n = 4, .v = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}};
}

static void add_entity(cdsr_case_t *c, const char *name, cdsr_polygon_t p)
{
    const cdsr_polygon_t *polys[1] = {&p};
    cdsr_vec2_t a[CDSR_ANCHOR_NFUNCTIONS];
    assert_int_equal(cdsr_anchor_eval_all(polys, 1, CDSR_ANCHOR_BAND, a), 0);
    for (int i = 0; i < CDSR_ANCHOR_NFUNCTIONS; i++)
        assert_int_equal(cdsr_case_add_anchor(c, name, cdsr_anchor_name(i), a[i]), 0);
}

/* A 10 x 8 room with a desk at [2, 4] x [3, 4], a chair below it and a
 * bookshelf against the far wall. */
static void office(cdsr_case_t *c)
{
    cdsr_case_init(c);
    strcpy(c->room, "Room");
    c->room_polygon = box(0, 0, 10, 8);
    add_entity(c, "Room", c->room_polygon);
    add_entity(c, "Desk1", box(2, 3, 4, 4));
    add_entity(c, "Chair1", box(2.7, 2.2, 3.3, 2.8));
    add_entity(c, "Bookshelf1", box(9.6, 1, 10, 7));
}

static bool uses(const cdsr_encode_result_t *r, const char *entity)
{
    char needle[64];
    snprintf(needle, sizeof needle, " %s)", entity);
    for (int i = 0; i < r->n; i++)
        if (strstr(r->expr[i], needle))
            return true;
    return false;
}

static void test_rectangle_around_the_desk(void **state)
{
    (void)state;
    cdsr_case_t c;
    office(&c);
    cdsr_polygon_t d = box(2, 3, 4, 4);
    cdsr_encode_result_t r;
    char msg[CDSR_ENCODE_MSG_MAX];
    assert_int_equal(cdsr_encode_polygon(&c, &d, NULL, &r, msg, sizeof msg), CDSR_ENCODE_OK);
    assert_true(r.iou > 0.999);
    assert_int_equal(r.nroom, 0);
    assert_int_equal(r.nderived, 0);
    for (int i = 0; i < r.n; i++)
        assert_non_null(strstr(r.expr[i], " Desk1)"));
    assert_true(fabs(cdsr_polygon_area(&r.polygon) - 2.0) < 1e-9);
    cdsr_case_clear(&c);
}

/* "The area around the desk": drawn half a metre out, a little off by
 * hand. The desk's anchors pushed out by 50 cm give it. */
static void test_area_around_the_desk(void **state)
{
    (void)state;
    cdsr_case_t c;
    office(&c);
    cdsr_polygon_t d = {.n = 5, .v = {{1.52, 2.49}, {4.5, 2.5}, {4.49, 3.6}, {4.5, 4.52}, {1.5, 4.5}}};
    cdsr_encode_result_t r;
    char msg[CDSR_ENCODE_MSG_MAX];
    assert_int_equal(cdsr_encode_polygon(&c, &d, NULL, &r, msg, sizeof msg), CDSR_ENCODE_OK);
    assert_true(r.iou > 0.98);
    assert_true(uses(&r, "Desk1"));
    assert_int_equal(r.nroom, 0);
    assert_true(r.nderived >= 3);
    /* Without derived anchors the best is much worse: the chair and desk
     * corners are all inside. */
    cdsr_encode_options_t opt;
    cdsr_encode_defaults(&opt);
    opt.derived = false;
    opt.min_iou = 0.0;
    cdsr_encode_result_t plain;
    assert_int_equal(cdsr_encode_polygon(&c, &d, &opt, &plain, msg, sizeof msg), CDSR_ENCODE_OK);
    assert_true(plain.iou < 0.7);
    cdsr_case_clear(&c);
}

/* The strip along the bookshelf wall: on the bookshelf and the room. */
static void test_strip_by_the_wall(void **state)
{
    (void)state;
    cdsr_case_t c;
    office(&c);
    cdsr_polygon_t d = box(9.6, 1, 10, 7);
    cdsr_encode_result_t r;
    char msg[CDSR_ENCODE_MSG_MAX];
    assert_int_equal(cdsr_encode_polygon(&c, &d, NULL, &r, msg, sizeof msg), CDSR_ENCODE_OK);
    assert_true(r.iou > 0.999);
    assert_true(uses(&r, "Bookshelf1"));
    char facts[CDSR_ENCODE_MAX_VERTICES][CDSR_CASE_FACT_MAX];
    assert_int_equal(cdsr_encode_facts(&r, "CDSR1", facts), r.n);
    /* A cycle: each segment ends where the next begins. */
    /* room for two whole expressions: the test's own buffer, not a fact's bound */
    char first[2 * sizeof r.expr[0] + 64];
    snprintf(first, sizeof first, "(boundarySegment CDSR1 %s %s)", r.expr[0], r.expr[1]);
    assert_string_equal(facts[0], first);
    assert_non_null(strstr(facts[r.n - 1], r.expr[0]));
    cdsr_case_clear(&c);
}

/* Two desks side by side, perceived as a row: the drawing of the pair has
 * its corners on the row and on the desks alike, and the encoding takes
 * the row's, which another room's row has wherever its desks stand. With
 * no groupMember facts the same entities are three unrelated objects, and
 * the desks (first by name) are taken. */
static void test_drawn_on_the_row(void **state)
{
    (void)state;
    for (int grouped = 1; grouped >= 0; grouped--) {
        cdsr_case_t c;
        office(&c);
        add_entity(&c, "Desk2", box(4, 3, 6, 4));
        add_entity(&c, "Row1", box(2, 3, 6, 4));
        if (grouped) {
            assert_int_equal(cdsr_case_add_fact(&c, "(groupMember Row1 Desk1)", false, 0), 0);
            assert_int_equal(cdsr_case_add_fact(&c, "(groupMember Row1 Desk2)", false, 0), 0);
        }
        cdsr_polygon_t d = box(2, 3, 6, 4);
        cdsr_encode_result_t r;
        char msg[CDSR_ENCODE_MSG_MAX];
        assert_int_equal(cdsr_encode_polygon(&c, &d, NULL, &r, msg, sizeof msg), CDSR_ENCODE_OK);
        assert_true(r.iou > 0.999);
        if (grouped) {
            for (int i = 0; i < r.n; i++)
                assert_non_null(strstr(r.expr[i], " Row1)"));
        } else {
            assert_true(uses(&r, "Desk1") || uses(&r, "Desk2"));
        }
        cdsr_case_clear(&c);
    }
}

/* A small triangle in the empty middle of the room: nothing reproduces it. */
static void test_refused(void **state)
{
    (void)state;
    cdsr_case_t c;
    office(&c);
    cdsr_polygon_t d = {.n = 3, .v = {{6, 5}, {7, 5}, {6.5, 6}}};
    cdsr_encode_result_t r;
    char msg[CDSR_ENCODE_MSG_MAX];
    assert_int_equal(cdsr_encode_polygon(&c, &d, NULL, &r, msg, sizeof msg), CDSR_ENCODE_EPOOR);
    assert_true(r.iou < CDSR_ENCODE_MIN_IOU);
    assert_non_null(strstr(msg, "IoU"));
    /* A bow tie is no region; a drawing outside the room neither. */
    cdsr_polygon_t bow = {.n = 4, .v = {{1, 1}, {3, 3}, {3, 1}, {1, 3}}};
    assert_int_equal(cdsr_encode_polygon(&c, &bow, NULL, &r, msg, sizeof msg), CDSR_ENCODE_EBAD);
    cdsr_polygon_t away = box(20, 20, 21, 21);
    assert_int_equal(cdsr_encode_polygon(&c, &away, NULL, &r, msg, sizeof msg), CDSR_ENCODE_EBAD);
    cdsr_case_clear(&c);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_rectangle_around_the_desk),
        cmocka_unit_test(test_area_around_the_desk),
        cmocka_unit_test(test_strip_by_the_wall),
        cmocka_unit_test(test_drawn_on_the_row),
        cmocka_unit_test(test_refused),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
