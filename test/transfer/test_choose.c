/* cdsr_transfer_choose and cdsr_transfer_content_disagreement on hand-made
 * transfers and rooms. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "services/sme/transfer/transfer.h"

static void rect(cdsr_polygon_t *p, double x0, double y0, double x1, double y1)
{
    p->n = 4;
    p->v[0] = (cdsr_vec2_t){x0, y0};
    p->v[1] = (cdsr_vec2_t){x1, y0};
    p->v[2] = (cdsr_vec2_t){x1, y1};
    p->v[3] = (cdsr_vec2_t){x0, y1};
}

static void ok_result(cdsr_transfer_result_t *r, double score, double content, double x0, double x1)
{
    memset(r, 0, sizeof *r);
    r->status = CDSR_TRANSFER_OK;
    r->score = score;
    r->content = content;
    rect(&r->polygon, x0, 0, x1, 2);
}

/* Best score: 1.0 with content .5 scores 1 - .5 = .5 against .8 - 0. */
static void test_best_score_content(void **state)
{
    (void)state;
    cdsr_transfer_result_t *r = malloc(2 * sizeof *r);
    ok_result(&r[0], 1.0, 0.5, 0, 2);
    ok_result(&r[1], 0.8, 0.0, 5, 7);
    const cdsr_transfer_result_t *p[3] = {&r[0], NULL, &r[1]};
    cdsr_transfer_options_t o;
    cdsr_transfer_options_default(&o);
    o.content_weight = 0;
    assert_int_equal(cdsr_transfer_choose(p, 3, &o, NULL), 0);
    o.content_weight = 1;
    assert_int_equal(cdsr_transfer_choose(p, 3, &o, NULL), 2);
    r[1].status = CDSR_TRANSFER_NO_MAPPING;
    assert_int_equal(cdsr_transfer_choose(p, 3, &o, NULL), 0);
    r[0].status = CDSR_TRANSFER_NO_MAPPING;
    assert_int_equal(cdsr_transfer_choose(p, 3, &o, NULL), -1);
    free(r);
}

/* Consensus: A [0,2]x[0,2] and B [0.2,2.2]x[0,2] agree (IoU 3.6/4.4 =
 * .818), C [5,7]x[0,2] has the best score but overlaps neither. A's
 * agreement is .5 x .818 / (.5 + 1) = .273 (score-weighted), B's the same:
 * the tie goes to A. */
static void test_consensus(void **state)
{
    (void)state;
    cdsr_transfer_result_t *r = malloc(3 * sizeof *r);
    ok_result(&r[0], 0.5, 0, 0, 2);
    ok_result(&r[1], 0.5, 0, 0.2, 2.2);
    ok_result(&r[2], 1.0, 0, 5, 7);
    const cdsr_transfer_result_t *p[3] = {&r[0], &r[1], &r[2]};
    cdsr_transfer_options_t o;
    cdsr_transfer_options_default(&o);
    o.content_weight = 0;
    o.choice = CDSR_TRANSFER_CHOOSE_BEST_SCORE;
    assert_int_equal(cdsr_transfer_choose(p, 3, &o, NULL), 2);
    o.choice = CDSR_TRANSFER_CHOOSE_CONSENSUS; /* the default */
    double agree[3];
    assert_int_equal(cdsr_transfer_choose(p, 3, &o, agree), 0);
    assert_float_equal(agree[0], 0.5 * (3.6 / 4.4) / 1.5, 0.02); /* a 64x64 raster */
    assert_float_equal(agree[1], agree[0], 1e-9);
    assert_float_equal(agree[2], 0, 1e-9);
    /* its own score weighing enough: C */
    o.consensus_own = 1;
    assert_int_equal(cdsr_transfer_choose(p, 3, &o, NULL), 2);
    /* two transfers say nothing about each other: the best score */
    o.consensus_own = 0;
    assert_int_equal(cdsr_transfer_choose(p + 1, 2, &o, NULL), 1);
    free(r);
}

/* A guess whose region holds foreign content (foreign_guess) is chosen only
 * when every answer is one: B scores twice A's, but is such a guess; with A
 * failed, B answers rather than nothing. The same under consensus, where
 * B and C agree with each other and A with neither. */
static void test_foreign_guess_last(void **state)
{
    (void)state;
    cdsr_transfer_result_t *r = malloc(3 * sizeof *r);
    ok_result(&r[0], 0.5, 0, 0, 2);
    ok_result(&r[1], 1.0, 0, 5, 7);
    ok_result(&r[2], 1.0, 0, 5, 7);
    r[1].foreign_guess = r[2].foreign_guess = true;
    const cdsr_transfer_result_t *p[3] = {&r[0], &r[1], &r[2]};
    cdsr_transfer_options_t o;
    cdsr_transfer_options_default(&o);
    assert_int_equal(cdsr_transfer_choose(p, 2, &o, NULL), 0);
    o.choice = CDSR_TRANSFER_CHOOSE_CONSENSUS;
    assert_int_equal(cdsr_transfer_choose(p, 3, &o, NULL), 0);
    r[0].status = CDSR_TRANSFER_NO_MAPPING;
    assert_int_equal(cdsr_transfer_choose(p, 3, &o, NULL), 1);
    o.choice = CDSR_TRANSFER_CHOOSE_BEST_SCORE;
    assert_int_equal(cdsr_transfer_choose(p, 2, &o, NULL), 1);
    /* without the flag, the better score wins as ever */
    r[0].status = CDSR_TRANSFER_OK;
    r[1].foreign_guess = false;
    assert_int_equal(cdsr_transfer_choose(p, 2, &o, NULL), 1);
    free(r);
}

static void anchor(cdsr_case_t *c, const char *e, double x, double y)
{
    assert_int_equal(cdsr_case_add_anchor(c, e, "XMaxYMostFn", (cdsr_vec2_t){x, y}), 0);
}

/* A 10 x 10 room (diagonal 14.142) with a board at (0,5) and desks at
 * (2,5) and (8,5). The region [1,4]x[3,7] holds desk 1 (share .5), its
 * centroid (2.5,5) is 2.5 from the board and .5 from a desk. Moved to
 * [6,9]x[3,7] it holds desk 2 (share .5, .5 from it) but lies 7.5 from the
 * board: disagreement (5 / 14.142 + 0) / 2 types = .17678. */
static void test_content(void **state)
{
    (void)state;
    cdsr_case_t c;
    cdsr_case_init(&c);
    strcpy(c.room, "Room");
    rect(&c.room_polygon, 0, 0, 10, 10);
    anchor(&c, "Room", 10, 10);
    anchor(&c, "Board", 0, 5);
    anchor(&c, "Desk1", 2, 5);
    anchor(&c, "Desk2", 8, 5);
    assert_int_equal(cdsr_case_add_fact(&c, "(isa Board Whiteboard)", false, 0), 0);
    assert_int_equal(cdsr_case_add_fact(&c, "(isa Desk1 Desk)", false, 0), 0);
    assert_int_equal(cdsr_case_add_fact(&c, "(isa Desk2 Desk)", false, 0), 0);
    cdsr_polygon_t taught, moved;
    rect(&taught, 1, 3, 4, 7);
    rect(&moved, 6, 3, 9, 7);
    assert_float_equal(cdsr_transfer_content_disagreement(&c, &taught, &c, &taught), 0, 1e-12);
    assert_float_equal(cdsr_transfer_content_disagreement(&c, &taught, &c, &moved), 5 / (2 * sqrt(200)), 1e-9);
    /* the rooms read once and compared with each answer: the same */
    cdsr_transfer_content_t *room = cdsr_transfer_content_new(&c);
    assert_non_null(room);
    assert_float_equal(cdsr_transfer_content_compare(room, &taught, room, &moved), 5 / (2 * sqrt(200)), 1e-9);
    assert_float_equal(cdsr_transfer_content_compare(NULL, &taught, room, &moved), 0, 1e-12);
    cdsr_transfer_content_free(room);
    moved.n = 2;
    assert_float_equal(cdsr_transfer_content_disagreement(&c, &taught, &c, &moved), 0, 1e-12);
    cdsr_case_clear(&c);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_best_score_content),
        cmocka_unit_test(test_consensus),
        cmocka_unit_test(test_foreign_guess_last),
        cmocka_unit_test(test_content),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
