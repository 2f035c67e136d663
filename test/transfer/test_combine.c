/* cdsr_transfer_combine on hand-made transfers: the Vorob'ev expectation
 * of shifted answers, the weights, the drawn teachings' size, who takes
 * part, the blurred votes. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "services/sme/transfer/transfer.h"

static void ok_result(cdsr_transfer_result_t *r, double score, double x0, double x1)
{
    memset(r, 0, sizeof *r);
    r->status = CDSR_TRANSFER_OK;
    r->score = score;
    r->polygon.n = 4;
    r->polygon.v[0] = (cdsr_vec2_t){x0, 0};
    r->polygon.v[1] = (cdsr_vec2_t){x1, 0};
    r->polygon.v[2] = (cdsr_vec2_t){x1, 2};
    r->polygon.v[3] = (cdsr_vec2_t){x0, 2};
}

/* The raster's rules on their own, without the blur of the votes (the
 * last test has it): exact edges, to within a cell. */
static const cdsr_transfer_options_t *unblurred(void)
{
    static cdsr_transfer_options_t o;
    cdsr_transfer_options_default(&o);
    o.combine_blur_m = 0;
    return &o;
}

static void box_of(const cdsr_polygon_t *p, double b[4])
{
    b[0] = b[1] = INFINITY;
    b[2] = b[3] = -INFINITY;
    for (int k = 0; k < p->n; k++) {
        b[0] = fmin(b[0], p->v[k].x), b[1] = fmin(b[1], p->v[k].y);
        b[2] = fmax(b[2], p->v[k].x), b[3] = fmax(b[3], p->v[k].y);
    }
}

/* [0,4], [1,5] and [2,6] x [0,2], equal scores: covered three times on
 * [2,4], twice on [1,2] and [4,5]. The answers' mean area is 8 m2, and the
 * level set of that size is [1,5] x [0,2] (at least two votes). The grid
 * has 6/128 m cells, so edges fall within one cell of the exact ones. */
static void test_shifted_answers(void **state)
{
    (void)state;
    cdsr_transfer_result_t *r = malloc(3 * sizeof *r);
    ok_result(&r[0], 1, 0, 4);
    ok_result(&r[1], 1, 1, 5);
    ok_result(&r[2], 1, 2, 6);
    const cdsr_transfer_result_t *p[3] = {&r[0], &r[1], &r[2]};
    cdsr_polygon_t out;
    assert_int_equal(cdsr_transfer_combine(p, 3, -1, unblurred(), NULL, &out), 3);
    double cell = 6.0 / CDSR_TRANSFER_COMBINE_GRID, b[4];
    box_of(&out, b);
    assert_true(fabs(b[0] - 1) <= cell && fabs(b[2] - 5) <= cell);
    assert_true(fabs(b[1] - 0) <= cell && fabs(b[3] - 2) <= cell);
    assert_true(fabs(cdsr_polygon_signed_area(&out) - 8) <= 2 * 2 * cell);
    free(r);
}

/* Answers shifted by most of their width, [0,2], [1.5,3.5] and [3,5]:
 * half the weight covers only [1.5,2] and [3,3.5] (a median would answer
 * half a metre of the two metres each says), but the expectation keeps
 * the size of the answers: the level of at least one vote, [0,5]. */
static void test_as_large_as_the_answers(void **state)
{
    (void)state;
    cdsr_transfer_result_t *r = malloc(3 * sizeof *r);
    ok_result(&r[0], 1, 0, 2);
    ok_result(&r[1], 1, 1.5, 3.5);
    ok_result(&r[2], 1, 3, 5);
    const cdsr_transfer_result_t *p[3] = {&r[0], &r[1], &r[2]};
    cdsr_polygon_t out;
    assert_int_equal(cdsr_transfer_combine(p, 3, -1, unblurred(), NULL, &out), 3);
    double cell = 5.0 / CDSR_TRANSFER_COMBINE_GRID;
    assert_true(fabs(cdsr_polygon_signed_area(&out) - 10) <= 2 * 2 * cell);
    free(r);
}

/* Weights: two answers on [0,4] with score 1 and one on [6,10] with score
 * .2 (weight .2 at consensus_power 1): [0,4] holds 2 of 2.2, the level
 * set of the mean area (4 x 2) is [0,4] x [0,2]. */
static void test_weighted(void **state)
{
    (void)state;
    cdsr_transfer_result_t *r = malloc(3 * sizeof *r);
    ok_result(&r[0], 0.2, 6, 10);
    ok_result(&r[1], 1, 0, 4);
    ok_result(&r[2], 1, 0, 4);
    const cdsr_transfer_result_t *p[3] = {&r[0], &r[1], &r[2]};
    cdsr_polygon_t out;
    assert_int_equal(cdsr_transfer_combine(p, 3, -1, unblurred(), NULL, &out), 3);
    double cell = 10.0 / CDSR_TRANSFER_COMBINE_GRID, b[4];
    box_of(&out, b);
    assert_true(b[2] <= 4 + cell);
    assert_true(fabs(cdsr_polygon_signed_area(&out) - 8) <= 2 * 2 * cell);
    free(r);
}

/* Only answers that overlap the chosen one vote: the choice (with its
 * content check) decides where the region is, the others how it is
 * shaped there. Three answers at [0,6] (score 1) outvote three at [20,25]
 * (score .5) unless the chosen one is among the latter; then [20,24] x
 * [0,2] (median width 4, covered at least twice). */
static void test_agrees_with_the_choice(void **state)
{
    (void)state;
    cdsr_transfer_result_t *r = malloc(6 * sizeof *r);
    ok_result(&r[0], 1, 0, 4);
    ok_result(&r[1], 1, 1, 5);
    ok_result(&r[2], 1, 2, 6);
    ok_result(&r[3], 0.5, 20, 24);
    ok_result(&r[4], 0.5, 20, 24);
    ok_result(&r[5], 0.5, 21, 25);
    const cdsr_transfer_result_t *p[6] = {&r[0], &r[1], &r[2], &r[3], &r[4], &r[5]};
    cdsr_polygon_t out;
    assert_int_equal(cdsr_transfer_combine(p, 6, 4, unblurred(), NULL, &out), 3);
    double cell = 25.0 / CDSR_TRANSFER_COMBINE_GRID, b[4];
    box_of(&out, b);
    assert_true(fabs(b[0] - 20) <= cell && fabs(b[2] - 24) <= cell);
    assert_int_equal(cdsr_transfer_combine(p, 6, -1, unblurred(), NULL, &out), 6); /* all vote: the left three win */
    box_of(&out, b);
    assert_true(b[2] < 10);
    free(r);
}

/* Three hand-written teachings answer [0,2] and two drawn ones [0,4],
 * all x [0,2], equal scores: every answer votes, so [0,2] is covered five
 * times and [2,4] twice, but the size is the drawn answers' (8 m2), so the
 * level set is [0,4] x [0,2]. Taught by hand alone, the median answer is
 * 4 m2 and the answer [0,2] x [0,2]. */
static void test_as_large_as_the_drawings(void **state)
{
    (void)state;
    cdsr_transfer_result_t *r = malloc(5 * sizeof *r);
    for (int k = 0; k < 5; k++) {
        ok_result(&r[k], 1, 0, k < 3 ? 2 : 4);
        r[k].drawn = k >= 3;
    }
    const cdsr_transfer_result_t *p[5] = {&r[0], &r[1], &r[2], &r[3], &r[4]};
    cdsr_polygon_t out;
    double cell = 4.0 / CDSR_TRANSFER_COMBINE_GRID, b[4];
    assert_int_equal(cdsr_transfer_combine(p, 5, -1, unblurred(), NULL, &out), 5);
    box_of(&out, b);
    assert_true(fabs(b[0]) <= cell && fabs(b[2] - 4) <= cell);
    assert_true(fabs(cdsr_polygon_signed_area(&out) - 8) <= 2 * 2 * cell);
    r[3].drawn = r[4].drawn = false;
    assert_int_equal(cdsr_transfer_combine(p, 5, -1, unblurred(), NULL, &out), 5);
    box_of(&out, b);
    assert_true(fabs(b[2] - 2) <= cell);
    assert_true(fabs(cdsr_polygon_signed_area(&out) - 4) <= 2 * 2 * cell);
    free(r);
}

/* Three drawn answers, [0,2], [0,2] and [0,4] x [0,2] (4, 4 and 8 m2),
 * on the heap (the caller frees them). */
static cdsr_transfer_result_t *three_drawn(void)
{
    cdsr_transfer_result_t *r = malloc(3 * sizeof *r);
    assert_non_null(r);
    ok_result(&r[0], 1, 0, 2);
    ok_result(&r[1], 1, 0, 2);
    ok_result(&r[2], 1, 0, 4);
    for (int k = 0; k < 3; k++)
        r[k].drawn = true;
    return r;
}

/* Drawn answers say their size twice: [0,2], [0,2] and [0,4] x [0,2]
 * (4, 4, 8 m2: the median 4, answered [0,2]); people drew each 8 m2 in
 * its base, scaled to this room (drawn_area), and the pooled median 8
 * answers [0,4], where the cells [2,4] have the most votes after [0,2]. */
static void test_as_large_as_drawn_in_the_bases(void **state)
{
    (void)state;
    cdsr_transfer_result_t *r = three_drawn();
    const cdsr_transfer_result_t *p[3] = {&r[0], &r[1], &r[2]};
    cdsr_polygon_t out;
    double cell = 4.0 / CDSR_TRANSFER_COMBINE_GRID, b[4];
    assert_int_equal(cdsr_transfer_combine(p, 3, -1, unblurred(), NULL, &out), 3);
    box_of(&out, b);
    assert_true(fabs(b[0]) <= cell && fabs(b[2] - 2) <= cell);
    for (int k = 0; k < 3; k++)
        r[k].drawn_area = 8;
    assert_int_equal(cdsr_transfer_combine(p, 3, -1, unblurred(), NULL, &out), 3);
    box_of(&out, b);
    assert_true(fabs(b[0]) <= cell && fabs(b[2] - 4) <= cell);
    assert_true(fabs(cdsr_polygon_signed_area(&out) - 8) <= 2 * 2 * cell);
    free(r);
}

/* A drawn answer whose anchors the fallback carried (ncarried > 0) is
 * sized by that guess: it votes on where the region lies, not on how
 * large it is. Of the three drawn answers of the test above, the two
 * [0,2] ones carried leave the size to the [0,4] one: 8 m2, the square
 * all three cover and the half only it does. Counted, they made it 4. */
static void test_carried_answers_say_no_size(void **state)
{
    (void)state;
    cdsr_transfer_result_t *r = three_drawn();
    r[0].ncarried = r[1].ncarried = 1;
    const cdsr_transfer_result_t *p[3] = {&r[0], &r[1], &r[2]};
    cdsr_polygon_t out;
    double cell = 4.0 / CDSR_TRANSFER_COMBINE_GRID, b[4];
    assert_int_equal(cdsr_transfer_combine(p, 3, -1, unblurred(), NULL, &out), 3);
    box_of(&out, b);
    assert_true(fabs(b[0]) <= cell && fabs(b[2] - 4) <= cell);
    assert_true(fabs(cdsr_polygon_signed_area(&out) - 8) <= 2 * 2 * cell);
    /* their second guesses, as drawn in their bases, still count */
    r[0].drawn_area = r[1].drawn_area = 4;
    assert_int_equal(cdsr_transfer_combine(p, 3, -1, unblurred(), NULL, &out), 3);
    box_of(&out, b);
    assert_true(fabs(b[2] - 2) <= cell);
    free(r);
}

/* Two answers have no majority; failures and, while a plain answer
 * exists, foreign guesses take no part. */
static void test_who_takes_part(void **state)
{
    (void)state;
    cdsr_transfer_result_t *r = malloc(5 * sizeof *r);
    ok_result(&r[0], 1, 0, 4);
    ok_result(&r[1], 1, 1, 5);
    ok_result(&r[2], 1, 2, 6);
    ok_result(&r[3], 1, 20, 30);
    ok_result(&r[4], 1, 40, 50);
    const cdsr_transfer_result_t *p[5] = {&r[0], &r[1], &r[2], &r[3], &r[4]};
    cdsr_polygon_t out;
    assert_int_equal(cdsr_transfer_combine(p, 2, -1, unblurred(), NULL, &out), -1);
    assert_int_equal(out.n, 0);
    r[3].status = CDSR_TRANSFER_NO_MAPPING;
    r[4].foreign_guess = true;
    assert_int_equal(cdsr_transfer_combine(p, 5, -1, unblurred(), NULL, &out), 3);
    double b[4];
    box_of(&out, b);
    assert_true(b[2] < 6);
    r[0].foreign_guess = r[1].foreign_guess = r[2].foreign_guess = true; /* only guesses: all take part */
    assert_int_equal(cdsr_transfer_combine(p, 5, -1, unblurred(), NULL, &out), 4);
    free(r);
}

/* Four answers on the square [0,2] x [0,2], three of them with a spike
 * [2,4] x [0.95,1.05] (4.2 m2). The median size, 4.2 m2, is the square and
 * the 0.2 m2 of the spike, whose cells three of the four votes cover, as
 * the raster alone takes it. Blurred by 0.2 m, how far people's
 * boundaries differ, a spike a tenth of a metre wide keeps under a
 * fifth of its votes, less than the square's keep a few centimetres
 * outside its edge: the answer is the square, grown by a few
 * centimetres all round, with no spike, and its corners rounded off. */
static void test_blurred_votes(void **state)
{
    (void)state;
    cdsr_transfer_result_t *r = malloc(4 * sizeof *r);
    for (int k = 0; k < 4; k++) {
        ok_result(&r[k], 1, 0, 2);
        if (k > 0) {
            cdsr_polygon_t *q = &r[k].polygon;
            q->n = 8;
            q->v[0] = (cdsr_vec2_t){0, 0};
            q->v[1] = (cdsr_vec2_t){2, 0};
            q->v[2] = (cdsr_vec2_t){2, 0.95};
            q->v[3] = (cdsr_vec2_t){4, 0.95};
            q->v[4] = (cdsr_vec2_t){4, 1.05};
            q->v[5] = (cdsr_vec2_t){2, 1.05};
            q->v[6] = (cdsr_vec2_t){2, 2};
            q->v[7] = (cdsr_vec2_t){0, 2};
        }
    }
    const cdsr_transfer_result_t *p[4] = {&r[0], &r[1], &r[2], &r[3]};
    cdsr_polygon_t out;
    double cell = 4.0 / CDSR_TRANSFER_COMBINE_GRID, b[4];
    assert_int_equal(cdsr_transfer_combine(p, 4, -1, unblurred(), NULL, &out), 4);
    box_of(&out, b);
    assert_true(fabs(b[2] - 4) <= cell); /* the spike, as three votes say */
    assert_true(fabs(cdsr_polygon_signed_area(&out) - 4.2) <= 0.2);
    assert_int_equal(cdsr_transfer_combine(p, 4, -1, NULL, NULL, &out), 4); /* the defaults: blurred */
    box_of(&out, b);
    assert_true(b[2] < 2.25);                                 /* no spike */
    assert_true(b[0] > -0.15 && b[1] > -0.15 && b[3] < 2.15); /* the square, a little grown */
    assert_true(fabs(cdsr_polygon_signed_area(&out) - 4.2) <= 0.2);
    assert_true(cdsr_polygon_contains(&out, (cdsr_vec2_t){1, 1}));
    assert_true(cdsr_polygon_contains(&out, (cdsr_vec2_t){-0.02, 1}));  /* past the edge's middle */
    assert_false(cdsr_polygon_contains(&out, (cdsr_vec2_t){0.01, 0.01})); /* the corner cut */
    free(r);
}

/* Answers a centimetre across (cells of 80 µm): the blur's margin is
 * bounded, so the raster stays a few hundred cells a side rather than
 * tens of thousands, and the answer is still about the answers' size,
 * where they are. */
static void test_tiny_answers(void **state)
{
    (void)state;
    cdsr_transfer_result_t *r = malloc(3 * sizeof *r);
    for (int k = 0; k < 3; k++) {
        ok_result(&r[k], 1, 0, 0.01);
        for (int v = 0; v < 4; v++)
            r[k].polygon.v[v].y *= 0.005; /* [0,0.01] x [0,0.01] */
    }
    const cdsr_transfer_result_t *p[3] = {&r[0], &r[1], &r[2]};
    cdsr_polygon_t out;
    assert_int_equal(cdsr_transfer_combine(p, 3, -1, NULL, NULL, &out), 3);
    double b[4];
    box_of(&out, b);
    assert_true(fabs(cdsr_polygon_signed_area(&out) - 1e-4) <= 0.2e-4);
    assert_true(b[0] > -0.002 && b[2] < 0.012 && b[1] > -0.002 && b[3] < 0.012);
    free(r);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_shifted_answers),
        cmocka_unit_test(test_as_large_as_the_answers),
        cmocka_unit_test(test_weighted),
        cmocka_unit_test(test_agrees_with_the_choice),
        cmocka_unit_test(test_as_large_as_the_drawings),
        cmocka_unit_test(test_as_large_as_drawn_in_the_bases),
        cmocka_unit_test(test_carried_answers_say_no_size),
        cmocka_unit_test(test_who_takes_part),
        cmocka_unit_test(test_blurred_votes),
        cmocka_unit_test(test_tiny_answers),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
