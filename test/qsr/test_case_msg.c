/* lib/case_msg: a case as a QSR_CASE message and back, through the wire. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "case_msg.h"
#include "validate.h"

static void test_split(void **state)
{
    (void)state;
    char buf[CDSR_CASE_FACT_MAX];
    const char *pred, *args[8];
    assert_int_equal(cdsr_case_fact_split("(boundarySegment CDSR9 (YMaxXFewestFn Room3) (YMinXFewestFn Group1))", buf,
                                          sizeof buf, &pred, args, 8),
                     3);
    assert_string_equal(pred, "boundarySegment");
    assert_string_equal(args[0], "CDSR9");
    assert_string_equal(args[1], "(YMaxXFewestFn Room3)");
    assert_string_equal(args[2], "(YMinXFewestFn Group1)");
    assert_int_equal(cdsr_case_fact_split("(isa  Desk1 Desk)", buf, sizeof buf, &pred, args, 8), 2);
    assert_string_equal(args[0], "Desk1");
    assert_int_equal(cdsr_case_fact_split("(f (g (h x)) y)", buf, sizeof buf, &pred, args, 8), 2);
    assert_string_equal(args[0], "(g (h x))");
    assert_int_equal(cdsr_case_fact_split("(tick)", buf, sizeof buf, &pred, args, 8), 0);
    assert_string_equal(pred, "tick");
    /* Not facts. */
    assert_int_equal(cdsr_case_fact_split("(a (b c)", buf, sizeof buf, &pred, args, 8), -1);
    assert_int_equal(cdsr_case_fact_split("(a b) c)", buf, sizeof buf, &pred, args, 8), -1);
    assert_int_equal(cdsr_case_fact_split("()", buf, sizeof buf, &pred, args, 8), -1);
    assert_int_equal(cdsr_case_fact_split("((f x) y)", buf, sizeof buf, &pred, args, 8), -1);
    assert_int_equal(cdsr_case_fact_split("isa a b", buf, sizeof buf, &pred, args, 8), -1);
    assert_int_equal(cdsr_case_fact_split("(p a b c d e f g h i)", buf, sizeof buf, &pred, args, 8), -1);
    assert_int_equal(cdsr_case_fact_split("(p a b c d e f g h)", buf, sizeof buf, &pred, args, 8), 8);
}

static void sample_case(cdsr_case_t *c)
{
    cdsr_case_init(c);
    strcpy(c->room, "Room3");
    c->room_polygon.n = 4;
    c->room_polygon.v[0] = (cdsr_vec2_t){0, 0};
    c->room_polygon.v[1] = (cdsr_vec2_t){8, 0};
    c->room_polygon.v[2] = (cdsr_vec2_t){8, 7};
    c->room_polygon.v[3] = (cdsr_vec2_t){0, 7};
    cdsr_case_add_fact(c, "(isa Room3 Room)", false, 0);
    cdsr_case_add_fact(c, "(isa Desk1 Desk)", false, 0);
    cdsr_case_add_fact(c, "(isa Desk2 Desk)", false, 0);
    cdsr_case_add_fact(c, "(isa Group1 DeskGroup)", false, 0);
    cdsr_case_add_fact(c, "(groupMember Group1 Desk1)", false, 0);
    cdsr_case_add_fact(c, "(xPlusYZero Desk1 Desk2)", true, 0.83);
    cdsr_case_add_fact(c, "(boundarySegment CDSR9 (YMaxXFewestFn Room3) (YMinXFewestFn Group1))", false, 0);
    cdsr_case_add_anchor(c, "Room3", "YMaxXFewestFn", (cdsr_vec2_t){0, 7});
    cdsr_case_add_anchor(c, "Group1", "YMinXFewestFn", (cdsr_vec2_t){2.7, 0.4});
    cdsr_case_add_anchor(c, "Chair9", "XMaxYMostFn", (cdsr_vec2_t){1.5, -2.25});
}

static void test_round_trip_over_the_wire(void **state)
{
    (void)state;
    cdsr_case_t c;
    sample_case(&c);
    cdsr_qsr_case_t msg;
    char err[CDSR_CASE_ERROR_MAX] = "";
    assert_int_equal(cdsr_case_to_msg(&c, 123456, &msg, err), 0);
    assert_int_equal(msg.utime, 123456);
    assert_string_equal(msg.room, "Room3");
    /* The room, the typed entities, then the anchor table's others. */
    assert_int_equal(msg.nentities, 5);
    const char *ents[5] = {"Room3", "Desk1", "Desk2", "Group1", "Chair9"};
    for (int i = 0; i < 5; i++)
        assert_string_equal(msg.entities[i], ents[i]);
    assert_int_equal(msg.nfacts, 7);
    assert_string_equal(msg.facts[5].predicate, "xPlusYZero");
    assert_int_equal(msg.facts[5].nargs, 2);
    assert_string_equal(msg.facts[5].args[1], "Desk2");
    assert_true(msg.facts[5].has_strength);
    assert_float_equal(msg.facts[5].strength, 0.83, 0);
    assert_int_equal(msg.facts[6].nargs, 3);
    assert_string_equal(msg.facts[6].args[1], "(YMaxXFewestFn Room3)");
    assert_false(msg.facts[6].has_strength);
    assert_int_equal(msg.nanchors, 3);
    assert_string_equal(msg.anchors[1].entity, "Group1");
    assert_float_equal(msg.anchors[1].x, 2.7, 0);
    assert_int_equal(msg.nroom, 4);
    assert_float_equal(msg.room_y[2], 7, 0);
    char why[256] = "";
    assert_int_equal(cdsr_validate_qsr_case(&msg, why, sizeof why), 0);

    int size = cdsr_qsr_case_t_encoded_size(&msg);
    void *wire = malloc((size_t)size);
    assert_int_equal(cdsr_qsr_case_t_encode(wire, 0, size, &msg), size);
    cdsr_case_msg_free(&msg);
    assert_null(msg.facts);
    cdsr_qsr_case_t got;
    assert_int_equal(cdsr_qsr_case_t_decode(wire, 0, size, &got), size);
    free(wire);

    cdsr_case_t back;
    cdsr_case_init(&back);
    assert_int_equal(cdsr_case_from_msg(&got, &back, err), 0);
    cdsr_qsr_case_t_decode_cleanup(&got);
    assert_string_equal(back.room, "Room3");
    assert_int_equal(back.nfacts, c.nfacts);
    for (int i = 0; i < c.nfacts; i++) {
        assert_string_equal(back.facts[i].text, c.facts[i].text);
        assert_int_equal(back.facts[i].has_strength, c.facts[i].has_strength);
        assert_float_equal(back.facts[i].strength, c.facts[i].strength, 0);
    }
    assert_int_equal(back.nanchors, 3);
    const cdsr_case_anchor_t *a = cdsr_case_find_anchor(&back, "Chair9", "XMaxYMostFn");
    assert_non_null(a);
    assert_float_equal(a->point.y, -2.25, 0);
    assert_int_equal(back.room_polygon.n, 4);
    assert_float_equal(back.room_polygon.v[1].x, 8, 0);
    cdsr_case_clear(&back);
    cdsr_case_clear(&c);
}

static void test_bounds(void **state)
{
    (void)state;
    cdsr_case_t c;
    sample_case(&c);
    cdsr_qsr_case_t msg;
    char err[CDSR_CASE_ERROR_MAX] = "";
    cdsr_case_add_fact(&c, "(p a b c d e f g h i)", false, 0);
    assert_int_equal(cdsr_case_to_msg(&c, 0, &msg, err), -1);
    assert_non_null(strstr(err, "fact 8"));
    assert_int_equal(msg.nfacts, 0);
    c.nfacts--;
    for (int i = 0; i < CDSR_QSR_CASE_T_MAX_ENTITIES; i++) {
        char t[64];
        snprintf(t, sizeof t, "(isa Thing%d Thing)", i);
        cdsr_case_add_fact(&c, t, false, 0);
    }
    assert_int_equal(cdsr_case_to_msg(&c, 0, &msg, err), -1);
    assert_non_null(strstr(err, "entities"));
    cdsr_case_clear(&c);

    /* A message room larger than a case's polygon. */
    cdsr_qsr_case_t big;
    memset(&big, 0, sizeof big);
    big.room = "Room";
    big.nroom = CDSR_POLYGON_MAX + 1;
    double *xy = calloc((size_t)big.nroom, sizeof *xy);
    big.room_x = big.room_y = xy;
    cdsr_case_t out;
    cdsr_case_init(&out);
    assert_int_equal(cdsr_case_from_msg(&big, &out, err), -1);
    assert_non_null(strstr(err, "CDSR_POLYGON_MAX"));
    free(xy);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_split),
        cmocka_unit_test(test_round_trip_over_the_wire),
        cmocka_unit_test(test_bounds),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
