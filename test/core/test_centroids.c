/* lib/centroids.h: entity centroids, hand-computed, and the same bits as a
 * scan of the case in its own order. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

#include "centroids.h"

static void test_means_counts_and_misses(void **state)
{
    (void)state;
    cdsr_case_t c;
    cdsr_case_init(&c);
    /* Desk2's anchors come in two runs, split by Chair1's: still one entry. */
    assert_int_equal(cdsr_case_add_anchor(&c, "Desk2", "XMinYMostFn", (cdsr_vec2_t){1, 2}), 0);
    assert_int_equal(cdsr_case_add_anchor(&c, "Desk2", "XMaxYMostFn", (cdsr_vec2_t){3, 2}), 0);
    assert_int_equal(cdsr_case_add_anchor(&c, "Chair1", "XMinYMostFn", (cdsr_vec2_t){0, 0}), 0);
    assert_int_equal(cdsr_case_add_anchor(&c, "Desk2", "XMaxYFewestFn", (cdsr_vec2_t){3, 0}), 0);
    assert_int_equal(cdsr_case_add_anchor(&c, "Desk10", "XMinYMostFn", (cdsr_vec2_t){-4, 8}), 0);
    cdsr_centroids_t t;
    assert_int_equal(cdsr_centroids_make(&c, &t), 0);
    assert_int_equal(t.n, 3);
    const cdsr_centroid_t *d = cdsr_centroids_find(&t, "Desk2");
    assert_non_null(d);
    assert_int_equal(d->nanchors, 3);
    assert_float_equal(d->point.x, 7.0 / 3.0, 1e-15);
    assert_float_equal(d->point.y, 4.0 / 3.0, 1e-15);
    const cdsr_centroid_t *ch = cdsr_centroids_find(&t, "Chair1");
    assert_non_null(ch);
    assert_int_equal(ch->nanchors, 1);
    assert_float_equal(ch->point.x, 0, 0);
    const cdsr_centroid_t *d10 = cdsr_centroids_find(&t, "Desk10");
    assert_non_null(d10);
    assert_float_equal(d10->point.y, 8, 0);
    assert_null(cdsr_centroids_find(&t, "Desk1"));
    assert_null(cdsr_centroids_find(&t, "Desk3"));
    cdsr_centroids_free(&t);
    assert_int_equal(t.n, 0);
    cdsr_case_clear(&c);
}

/* Sums whose rounding depends on their order: the table must add an
 * entity's points in the case's order, as the scans it replaced did. */
static void test_same_bits_as_a_scan_in_case_order(void **state)
{
    (void)state;
    cdsr_case_t c;
    cdsr_case_init(&c);
    /* A in case order: 1e16 + 1 rounds back to 1e16, twice; A's second
     * run summed on its own first (1 + 1 = 2) would give 1e16 + 2. */
    const double xs[] = {1e16, 0.1, 1.0, 1.0, 0.3, 0.7};
    const char *es[] = {"A", "B", "A", "A", "B", "B"};
    for (int i = 0; i < 6; i++)
        assert_int_equal(cdsr_case_add_anchor(&c, es[i], "XMinYMostFn", (cdsr_vec2_t){xs[i], -xs[i]}), 0);
    cdsr_centroids_t t;
    assert_int_equal(cdsr_centroids_make(&c, &t), 0);
    for (int e = 0; e < 2; e++) {
        const char *name = e ? "B" : "A";
        double x = 0;
        int n = 0;
        for (int i = 0; i < c.nanchors; i++)
            if (es[i][0] == name[0]) {
                x += c.anchors[i].point.x;
                n++;
            }
        const cdsr_centroid_t *r = cdsr_centroids_find(&t, name);
        assert_non_null(r);
        assert_int_equal(r->nanchors, n);
        assert_true(r->point.x == x / n); /* to the bit */
        if (e == 0)
            assert_true(r->point.x == 1e16 / 3);
    }
    cdsr_centroids_free(&t);
    cdsr_case_clear(&c);
}

static void test_empty_case(void **state)
{
    (void)state;
    cdsr_case_t c;
    cdsr_case_init(&c);
    cdsr_centroids_t t;
    assert_int_equal(cdsr_centroids_make(&c, &t), 0);
    assert_int_equal(t.n, 0);
    assert_null(cdsr_centroids_find(&t, "Room"));
    cdsr_centroids_free(&t);
    cdsr_case_clear(&c);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_means_counts_and_misses),
        cmocka_unit_test(test_same_bits_as_a_scan_in_case_order),
        cmocka_unit_test(test_empty_case),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
