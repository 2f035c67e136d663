/* A room's skeleton and the orientations it ranks
 * (services/sme/transfer/orient_skeleton.h): which facts a skeleton keeps,
 * worked out by hand; the stable order; a library room against its own
 * turned copy ranks the turn that undoes it first; and classroom-
 * islands24, whose front the pre-score put at its back (Front p .05,
 * truth maps), is answered at its whiteboard. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "services/sme/library/library.h"
#include "services/sme/transfer/orient.h"
#include "services/sme/transfer/orient_skeleton.h"
#include "services/sme/transfer/transfer.h"
#include "services/sme/transfer/transfer_cache.h"
#include "tools/eval/source.h"

static void test_skeleton_by_hand(void **state)
{
    (void)state;
    const char *facts[] = {"(isa Room Room)", "(isa Desk1 Desk)", "(isa Desk2 Desk)", "(isa Desk3 Desk)",
                           "(isa Cupboard1 Cupboard)", "(isa Cupboard2 Cupboard)", "(isa Whiteboard1 Whiteboard)",
                           "(isa Desk10 Lectern)", "(isa Group1 DeskGroup)", "(groupMember Group1 Desk1)",
                           "(xPlusYZero Desk1 Desk2)", "(xMinusYZero Whiteboard1 Cupboard1)",
                           "(xPlusYZero Group1 Whiteboard1)", "(xZeroYPlus Desk10 Desk3)",
                           "(xZeroYMinus Desk10 Whiteboard1)", "(regionType R1 FrontRegion)",
                           "(boundarySegment R1 (XMinYMostFn Room) (XMaxYMostFn Room))", NULL};
    cdsr_case_t c, s;
    cdsr_case_init(&c);
    strcpy(c.room, "Room");
    for (int i = 0; facts[i]; i++)
        assert_int_equal(cdsr_case_add_fact(&c, facts[i], i == 11, 0.5), 0);
    assert_int_equal(cdsr_skeleton_make(&c, &s), 0);
    /* Desk has three (Desk1..3, out with every fact that names one);
     * Cupboard two, Lectern one (Desk10 is not Desk1); no region facts. */
    const char *want[] = {"(isa Room Room)", "(isa Cupboard1 Cupboard)", "(isa Cupboard2 Cupboard)",
                          "(isa Whiteboard1 Whiteboard)", "(isa Desk10 Lectern)", "(isa Group1 DeskGroup)",
                          "(xMinusYZero Whiteboard1 Cupboard1)", "(xPlusYZero Group1 Whiteboard1)",
                          "(xZeroYMinus Desk10 Whiteboard1)", NULL};
    int n = 0;
    for (; want[n]; n++) {
        assert_true(n < s.nfacts);
        assert_string_equal(s.facts[n].text, want[n]);
    }
    assert_int_equal(s.nfacts, n);
    assert_true(s.facts[6].has_strength);
    assert_float_equal(s.facts[6].strength, 0.5, 1e-12);
    assert_false(s.facts[7].has_strength);
    assert_string_equal(s.room, "Room");
    /* 9 of 17 facts: more than half, so no ranking (every score 0) */
    cdsr_sme_case_t *ts = cdsr_skeleton_sme_case(&c);
    assert_non_null(ts);
    assert_int_equal(cdsr_sme_case_nfacts(ts), 9);
    double score[CDSR_ORIENT_NVARIANTS];
    assert_int_equal(cdsr_skeleton_scores(&c, ts, true, score), 1);
    for (int v = 0; v < CDSR_ORIENT_NVARIANTS; v++)
        assert_float_equal(score[v], 0, 0);
    cdsr_sme_case_free(ts);
    cdsr_case_clear(&s);
    cdsr_case_clear(&c);
}

static void test_order_is_stable(void **state)
{
    (void)state;
    const double score[CDSR_ORIENT_NVARIANTS] = {0.1, 0.3, 0, 0.3, 0.2, 0, 0.1, 0.05};
    int order[CDSR_ORIENT_NVARIANTS] = {6, 0, 3, 1, 2, 4, 5, 7}; /* a pre-score's order */
    cdsr_skeleton_order(score, order);
    const int want[CDSR_ORIENT_NVARIANTS] = {3, 1, 4, 6, 0, 7, 2, 5};
    for (int i = 0; i < CDSR_ORIENT_NVARIANTS; i++)
        assert_int_equal(order[i], want[i]);
}

static void test_near_ones(void **state)
{
    (void)state;
    const double score[CDSR_ORIENT_NVARIANTS] = {0.50, 0.49, 0.486, 0.48, 0.41, 0, 0, 0};
    const int order[CDSR_ORIENT_NVARIANTS] = {0, 1, 2, 3, 4, 5, 6, 7};
    assert_int_equal(cdsr_skeleton_near(score, order, 4, 0.03), 3);  /* 0.486 >= 0.485 > 0.48 */
    assert_int_equal(cdsr_skeleton_near(score, order, 4, 0.01), 1);  /* 0.49 < 0.495 */
    assert_int_equal(cdsr_skeleton_near(score, order, 2, 0.03), 2);  /* at most max */
    assert_int_equal(cdsr_skeleton_near(score, order, 4, 1), 4);     /* 1: every one up to max */
    assert_int_equal(cdsr_skeleton_near(score, order, 8, 0.2), 5);   /* 0.41 >= 0.40 */
    const double none[CDSR_ORIENT_NVARIANTS] = {0};
    assert_int_equal(cdsr_skeleton_near(none, order, 4, 0.03), 4);   /* nothing ranked */
}

/* classroom-u12's library case against itself turned by rot180: the base
 * turned the same way is the same skeleton, so it scores highest, and
 * above the base as taught (its front at the target's back). */
static void test_turned_copy(void **state)
{
    (void)state;
    cdsr_case_t base, target;
    char err[CDSR_CASE_ERROR_MAX];
    cdsr_case_init(&base);
    cdsr_case_init(&target);
    assert_int_equal(cdsr_case_load(&base, "data/library/classroom-u12.case", err), 0);
    assert_int_equal(cdsr_case_load(&target, "data/library/classroom-u12.case", err), 0);
    assert_int_equal(cdsr_orient_case(2, &target), 0);
    cdsr_sme_case_t *ts = cdsr_skeleton_sme_case(&target);
    assert_non_null(ts);
    assert_true(cdsr_sme_case_nfacts(ts) > 10);
    double score[CDSR_ORIENT_NVARIANTS];
    assert_int_equal(cdsr_skeleton_scores(&base, ts, true, score), 0);
    for (int v = 0; v < CDSR_ORIENT_NVARIANTS; v++)
        assert_true(score[2] >= score[v]);
    assert_true(score[2] > score[0]);
    cdsr_sme_case_free(ts);
    cdsr_case_clear(&base);
    cdsr_case_clear(&target);
}

/* The whole query, as cdsr-sme answers it: classroom-islands24 known only
 * through its truth map, its copies out of the bases. Its whiteboard is on
 * the right wall (x = 10.97 of 0..11). */
static void test_islands_front_at_the_whiteboard(void **state)
{
    (void)state;
    cdsr_library_t lib;
    char err[CDSR_LIBRARY_ERROR_MAX] = "";
    cdsr_library_init(&lib);
    assert_int_equal(cdsr_library_load(&lib, "data/library", err, sizeof err), CDSR_LIBRARY_OK);
    cdsr_world_t *w = NULL;
    assert_int_equal(cdsr_world_load("data/worlds/classroom-islands24.world", &w, err), CDSR_WORLD_OK);
    cdsr_map_t *map = cdsr_map_new();
    cdsr_case_t target;
    assert_int_equal(cdsr_eval_map(w, CDSR_EVAL_SOURCE_TRUTH, NULL, map, err, sizeof err), 0);
    assert_int_equal(cdsr_eval_target_case_of_map(w->path, map, &target, err, sizeof err), 0);
    cdsr_world_types_t *kinds = malloc(sizeof *kinds); /* as cdsr-sme reads them */
    assert_int_equal(cdsr_world_types_load("data/types.txt", kinds, err), CDSR_WORLD_OK);
    cdsr_transfer_options_t o;
    cdsr_transfer_options_default(&o);
    o.kinds = kinds;
    o.exclude_base = "classroom-islands24";
    cdsr_transfer_result_t *r = malloc(sizeof *r);
    assert_int_equal(cdsr_transfer_find(&lib, &target, "FrontRegion", NULL, &o, r), CDSR_TRANSFER_OK);
    /* the answer (the bases' combined) lies in the whiteboard's half */
    double cx = 0;
    for (int i = 0; i < r->polygon.n; i++)
        cx += r->polygon.v[i].x / r->polygon.n;
    assert_true(cx > 5.5);
    free(r);
    free(kinds);
    cdsr_case_clear(&target);
    cdsr_map_free(map);
    cdsr_world_free(w);
    cdsr_library_free(&lib);
}

/* A room's other region types rank the same bases the same way: the scores
 * are kept per (generation, room key, base, strengths), and only so. */
static void test_cache_keeps_scores(void **state)
{
    (void)state;
    cdsr_transfer_cache_t *c = cdsr_transfer_cache_new();
    const double s[CDSR_ORIENT_NVARIANTS] = {0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8};
    double got[CDSR_ORIENT_NVARIANTS] = {0};
    assert_false(cdsr_transfer_cached_skeleton(c, 1, 7, "classroom-u12", true, got));
    cdsr_transfer_keep_skeleton(c, 1, 7, "classroom-u12", true, s);
    assert_true(cdsr_transfer_cached_skeleton(c, 1, 7, "classroom-u12", true, got));
    for (int v = 0; v < CDSR_ORIENT_NVARIANTS; v++)
        assert_float_equal(got[v], s[v], 0);
    assert_false(cdsr_transfer_cached_skeleton(c, 2, 7, "classroom-u12", true, got)); /* library changed */
    assert_false(cdsr_transfer_cached_skeleton(c, 1, 8, "classroom-u12", true, got)); /* another room */
    assert_false(cdsr_transfer_cached_skeleton(c, 1, 7, "classroom-u12", false, got));
    assert_false(cdsr_transfer_cached_skeleton(c, 1, 7, "classroom-row5", true, got));
    cdsr_transfer_keep_skeleton(c, 1, 0, "classroom-row5", true, s); /* key 0: never kept */
    assert_false(cdsr_transfer_cached_skeleton(c, 1, 0, "classroom-row5", true, got));
    /* 1,024 newer ones push the first out */
    char name[32];
    for (int i = 0; i < 1024; i++) {
        snprintf(name, sizeof name, "room%d", i);
        cdsr_transfer_keep_skeleton(c, 1, 7, name, true, s);
    }
    assert_false(cdsr_transfer_cached_skeleton(c, 1, 7, "classroom-u12", true, got));
    assert_true(cdsr_transfer_cached_skeleton(c, 1, 7, "room1023", true, got));
    cdsr_transfer_cache_free(c);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_skeleton_by_hand),
        cmocka_unit_test(test_order_is_stable),
        cmocka_unit_test(test_near_ones),
        cmocka_unit_test(test_turned_copy),
        cmocka_unit_test(test_islands_front_at_the_whiteboard),
        cmocka_unit_test(test_cache_keeps_scores),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
