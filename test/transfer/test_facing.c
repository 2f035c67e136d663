/* Which way the desks face tells a classroom's front from its back where
 * the robot never saw its whiteboard (qsr.h, Facing). classroom-rows2-bare
 * as its tour perceives it: the true map without the whiteboard, the
 * teacher's desk and chair, which the camera never has in view (README,
 * rows2-bare). Its eight desks face -x, towards the wall where the
 * whiteboard hangs (x = 0; the room is 7.5 m deep). Bases seminar6 and
 * rows6, each alone: with the cases' facing facts their Front lands at
 * the -x end; with the target's facing facts struck out (as a case was
 * before), at the +x end, the wrong one (measured, pipeline maps too:
 * both bases answered p = 0 there before). From every base, as cdsr-query
 * asks, the answer is at the front only with both the facing facts and
 * the consensus choice. */
#include <setjmp.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "perceived.h"
#include "services/sme/library/library.h"
#include "services/sme/transfer/transfer.h"

#define ROOM "classroom-rows2-bare"
#define ROOM_DEPTH 7.5

static cdsr_library_t lib;
static cdsr_case_t target, target_unfacing;

static bool is_facing(const char *fact)
{
    size_t n = strcspn(fact + 1, " )");
    return n > 6 && strncmp(fact + 1 + n - 6, "Facing", 6) == 0;
}

static int setup(void **state)
{
    (void)state;
    static const char *const unseen[] = {"Whiteboard1", "TeacherDesk1", "TeacherChair"};
    if (test_library_load(&lib) != 0 || test_perceived_room("data/worlds/" ROOM ".world", unseen, 3, &target) != 0)
        return -1;
    cdsr_case_init(&target_unfacing);
    target_unfacing.room_polygon = target.room_polygon;
    strcpy(target_unfacing.room, target.room);
    int rc = 0;
    for (int i = 0; rc == 0 && i < target.nfacts; i++)
        if (!is_facing(target.facts[i].text))
            rc = cdsr_case_add_fact(&target_unfacing, target.facts[i].text, target.facts[i].has_strength,
                                    target.facts[i].strength);
    for (int i = 0; rc == 0 && i < target.nanchors; i++)
        rc = cdsr_case_add_anchor(&target_unfacing, target.anchors[i].entity, target.anchors[i].function,
                                  target.anchors[i].point);
    return rc;
}

static int teardown(void **state)
{
    (void)state;
    cdsr_case_clear(&target);
    cdsr_case_clear(&target_unfacing);
    cdsr_library_free(&lib);
    return 0;
}

/* The mean x of the answer's vertices, from base alone (NULL: every
 * base but the room itself, as cdsr-query asks). */
static double front_x_by(const cdsr_case_t *t, const char *base, cdsr_transfer_choice_t choice)
{
    cdsr_transfer_options_t o;
    cdsr_transfer_options_default(&o);
    o.exclude_base = ROOM;
    o.choice = choice;
    cdsr_transfer_result_t *r = malloc(sizeof *r);
    assert_non_null(r);
    assert_int_equal(cdsr_transfer_find(&lib, t, "FrontRegion", base, &o, r), CDSR_TRANSFER_OK);
    assert_true(r->polygon.n >= 3);
    double x = 0;
    for (int i = 0; i < r->polygon.n; i++)
        x += r->polygon.v[i].x / r->polygon.n;
    print_message("%s from %s (%s): base %s variant %d, %d combined, mean x %.2f\n",
                  t == &target ? "facing" : "without facing", base ? base : "every base",
                  choice == CDSR_TRANSFER_CHOOSE_CONSENSUS ? "consensus" : "best score", r->base_room,
                  r->orientation, r->combined, x);
    free(r);
    return x;
}

static double front_x(const cdsr_case_t *t, const char *base)
{
    return front_x_by(t, base, CDSR_TRANSFER_CHOOSE_CONSENSUS);
}

static void test_front_where_the_desks_face(void **state)
{
    (void)state;
    int n = 0;
    for (int i = 0; i < target.nfacts; i++)
        n += strncmp(target.facts[i].text, "(xMinusYZeroFacing Desk", 23) == 0;
    assert_int_equal(n, 8);
    /* one a perceived object (8 desks, the bin, the bookshelf) and one a
     * group (the block, its two rows, their two halves: all face -x) */
    assert_int_equal(target.nfacts - target_unfacing.nfacts, 10 + 5);
    static const char *bases[] = {"classroom-seminar6", "classroom-rows6"};
    for (int b = 0; b < 2; b++) {
        assert_true(front_x(&target, bases[b]) < ROOM_DEPTH / 2);
        assert_true(front_x(&target_unfacing, bases[b]) > ROOM_DEPTH / 2);
    }
    /* What cdsr-query answers, from every base: the answer most of them
     * agree with (transfer.c, consensus) is at the front only with the
     * facing facts; the best-scoring base's (row5's, measured) is at the
     * back with them or without. */
    assert_true(front_x(&target, NULL) < ROOM_DEPTH / 2);
    assert_true(front_x(&target_unfacing, NULL) > ROOM_DEPTH / 2);
    assert_true(front_x_by(&target, NULL, CDSR_TRANSFER_CHOOSE_BEST_SCORE) > ROOM_DEPTH / 2);
    assert_true(front_x_by(&target_unfacing, NULL, CDSR_TRANSFER_CHOOSE_BEST_SCORE) > ROOM_DEPTH / 2);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_front_where_the_desks_face),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
