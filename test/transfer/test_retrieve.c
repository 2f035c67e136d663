/* MAC retrieval (services/sme/transfer/retrieve.h): content vectors computed by
 * hand, a room's turned copy ranked first, vectors kept across queries
 * and made again for a new entry, and the shipped library's rooms finding
 * their own turned copies. */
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
#include "services/sme/transfer/retrieve.h"
#include "services/sme/transfer/transfer.h"

typedef struct {
    const char *text;
    double s; /* < 0: no strength */
} fact_t;

static void make_case(cdsr_case_t *c, const fact_t *f, int n)
{
    cdsr_case_init(c);
    strcpy(c->room, "Room");
    for (int i = 0; i < n; i++)
        assert_int_equal(cdsr_case_add_fact(c, f[i].text, f[i].s >= 0, f[i].s >= 0 ? f[i].s : 0), 0);
}

/* A: two desks, a whiteboard right of desk 1, the desks adjacent. */
static const fact_t A[] = {{"(isa D1 Desk)", -1},         {"(isa D2 Desk)", -1},       {"(isa W Whiteboard)", -1},
                           {"(xPlusYZero D1 W)", 0.5},    {"(adjacent D1 D2)", -1}};
/* A turned by 90 degrees: the whiteboard above desk 1; other names. */
static const fact_t A_TURNED[] = {{"(isa Q2 Desk)", -1},      {"(isa Q1 Desk)", -1},  {"(isa B Whiteboard)", -1},
                                  {"(xZeroYPlus Q1 B)", 0.5}, {"(adjacent Q1 Q2)", -1}};
/* C: one desk, the whiteboard right of it. */
static const fact_t C[] = {{"(isa D1 Desk)", -1}, {"(isa W Whiteboard)", -1}, {"(xPlusYZero D1 W)", 0.5}};
/* E: chairs only. */
static const fact_t E[] = {{"(isa C1 Chair)", -1}, {"(isa C2 Chair)", -1}, {"(adjacent C1 C2)", -1}};
/* A with a region fact, which the vector ignores. */
static const fact_t A_REGION[] = {{"(isa D1 Desk)", -1},      {"(isa D2 Desk)", -1},
                                  {"(isa W Whiteboard)", -1}, {"(xPlusYZero D1 W)", 0.5},
                                  {"(adjacent D1 D2)", -1},   {"(regionType R1 FrontRegion)", -1}};

static cdsr_retrieve_vec_t *vec_of(const fact_t *f, int n)
{
    cdsr_case_t c;
    make_case(&c, f, n);
    cdsr_retrieve_vec_t *v = cdsr_retrieve_vec_new(&c);
    cdsr_case_clear(&c);
    assert_non_null(v);
    return v;
}

#define VEC(x) vec_of(x, (int)(sizeof x / sizeof x[0]))

static void test_vectors_by_hand(void **state)
{
    (void)state;
    cdsr_retrieve_vec_t *a = VEC(A), *t = VEC(A_TURNED), *c = VEC(C), *e = VEC(E), *ar = VEC(A_REGION);
    /* A: isa Desk 2, isa Whiteboard 1, dir Desk Whiteboard 0.5, adjacent
     * Desk Desk 1: length 2.5. C: 1, 1, 0.5: length 1.5. */
    assert_int_equal(cdsr_retrieve_vec_nfeatures(a), 4);
    assert_int_equal(cdsr_retrieve_vec_nfeatures(c), 3);
    assert_int_equal(cdsr_retrieve_vec_nfeatures(ar), 4);
    /* cos(A, C) = (2 + 1 + 0.25) / (2.5 x 1.5) = 0.8667 */
    assert_true(fabs(cdsr_retrieve_cosine(a, c) - 3.25 / 3.75) < 1e-9);
    assert_true(fabs(cdsr_retrieve_cosine(a, t) - 1) < 1e-9);
    assert_true(fabs(cdsr_retrieve_cosine(a, ar) - 1) < 1e-9);
    assert_true(fabs(cdsr_retrieve_cosine(a, e)) < 1e-12);
    /* Pre-scores: A's turned copy matches its one direction in the turned
     * orientation (0.5 of 0.5), C too (0.5 of 0.5); E has none (0 of 0.5). */
    assert_true(fabs(cdsr_retrieve_similarity(a, t) - 1) < 1e-9);
    assert_true(fabs(cdsr_retrieve_similarity(t, a) - 1) < 1e-9);
    assert_true(fabs(cdsr_retrieve_similarity(c, a) - (3.25 / 3.75 + 1) / 2) < 1e-9);
    assert_true(fabs(cdsr_retrieve_similarity(e, a)) < 1e-12);
    /* Cases with no directions at all agree on them: E against itself. */
    assert_true(fabs(cdsr_retrieve_similarity(e, e) - 1) < 1e-9);
    cdsr_retrieve_vec_free(a);
    cdsr_retrieve_vec_free(t);
    cdsr_retrieve_vec_free(c);
    cdsr_retrieve_vec_free(e);
    cdsr_retrieve_vec_free(ar);
}

static int by_name(const void *a, const void *b)
{
    return strcmp((*(cdsr_library_entry_t *const *)a)->name, (*(cdsr_library_entry_t *const *)b)->name);
}

/* Adds an entry made of facts to lib (kept sorted by name, as the library
 * keeps it), replacing one of the same name. */
static void put(cdsr_library_t *lib, const char *name, const fact_t *f, int n)
{
    cdsr_case_t c;
    make_case(&c, f, n);
    cdsr_library_entry_t *e = calloc(1, sizeof *e);
    char err[256];
    assert_int_equal(cdsr_library_entry_from_case(e, name, &c, err, sizeof err), CDSR_LIBRARY_OK);
    cdsr_case_clear(&c);
    for (int i = 0; i < lib->nentries; i++)
        if (strcmp(lib->entries[i]->name, name) == 0) {
            cdsr_library_entry_free(lib->entries[i]);
            free(lib->entries[i]);
            lib->entries[i] = e;
            cdsr_library_touch(lib);
            return;
        }
    lib->entries = realloc(lib->entries, (size_t)(lib->nentries + 1) * sizeof *lib->entries);
    lib->entries[lib->nentries++] = e;
    qsort(lib->entries, (size_t)lib->nentries, sizeof *lib->entries, by_name);
    cdsr_library_touch(lib);
}

static bool not_b(const cdsr_library_entry_t *e, void *user)
{
    (void)user;
    return strcmp(e->name, "b") != 0;
}

static void test_rank(void **state)
{
    (void)state;
    cdsr_library_t lib;
    cdsr_library_init(&lib);
    /* Library order a, b, c: C, E, A turned. */
    put(&lib, "a", C, 3);
    put(&lib, "b", E, 3);
    put(&lib, "c", A_TURNED, 5);
    cdsr_retrieve_index_t *x = cdsr_retrieve_index_new();
    cdsr_retrieve_vec_t *target = VEC(A);
    cdsr_retrieve_hit_t hits[3];
    assert_int_equal(cdsr_retrieve_rank(x, &lib, target, NULL, NULL, hits, 3), 3);
    assert_int_equal(hits[0].entry, 2); /* the turned copy first */
    assert_true(fabs(hits[0].similarity - 1) < 1e-9);
    assert_int_equal(hits[1].entry, 0);
    assert_true(fabs(hits[1].similarity - (3.25 / 3.75 + 1) / 2) < 1e-9);
    assert_int_equal(hits[2].entry, 1);
    /* max bounds the hits, not the count; a filter leaves entries out. */
    assert_int_equal(cdsr_retrieve_rank(x, &lib, target, NULL, NULL, hits, 1), 3);
    assert_int_equal(hits[0].entry, 2);
    assert_int_equal(cdsr_retrieve_rank(x, &lib, target, not_b, NULL, hits, 3), 2);
    assert_int_equal(hits[1].entry, 0);
    /* The index keeps each entry's orientation profile for the transfer:
     * the turned copy's one directional fact of strength 0.5, C's the same;
     * E has none. */
    const cdsr_orient_profile_t *pc = cdsr_retrieve_index_profile(x, lib.entries[2]);
    assert_non_null(pc);
    assert_float_equal(cdsr_orient_profile_mass(pc), 0.5, 1e-12);
    assert_float_equal(cdsr_orient_profile_mass(cdsr_retrieve_index_profile(x, lib.entries[1])), 0, 0);
    assert_null(cdsr_retrieve_index_profile(NULL, lib.entries[2]));
    /* Teaching "a" anew (a new entry, same name) makes its vector again:
     * now it is A itself, tied with the turned copy, first by library order. */
    put(&lib, "a", A, 5);
    assert_null(cdsr_retrieve_index_profile(x, lib.entries[0])); /* not synced to the new entry yet */
    assert_int_equal(cdsr_retrieve_rank(x, &lib, target, NULL, NULL, hits, 3), 3);
    assert_int_equal(hits[0].entry, 0);
    assert_int_equal(hits[1].entry, 2);
    assert_true(fabs(hits[0].similarity - 1) < 1e-9);
    assert_non_null(cdsr_retrieve_index_profile(x, lib.entries[0]));
    /* A new room in the middle of the order. */
    put(&lib, "ab", E, 3);
    assert_int_equal(cdsr_retrieve_rank(x, &lib, target, NULL, NULL, hits, 3), 4);
    assert_int_equal(hits[0].entry, 0);
    assert_int_equal(hits[1].entry, 3);
    cdsr_retrieve_vec_free(target);
    cdsr_retrieve_index_free(x);
    cdsr_library_free(&lib);
}

/* The shipped library: each room that has a turned or mirrored copy in it
 * finds, after itself, that copy first. */
static void test_library_copies_first(void **state)
{
    (void)state;
    cdsr_library_t lib;
    cdsr_library_init(&lib);
    char err[CDSR_LIBRARY_ERROR_MAX];
    assert_int_equal(cdsr_library_load(&lib, "data/library", err, sizeof err), CDSR_LIBRARY_OK);
    cdsr_retrieve_index_t *x = cdsr_retrieve_index_new();
    cdsr_retrieve_hit_t *hits = malloc((size_t)lib.nentries * sizeof *hits);
    int checked = 0;
    for (int i = 0; i < lib.nentries; i++) {
        const char *name = lib.entries[i]->name;
        int copy = -1;
        for (int j = 0; j < lib.nentries; j++)
            if (j != i && cdsr_library_same_room(name, lib.entries[j]->name))
                copy = j;
        if (copy < 0)
            continue;
        cdsr_retrieve_vec_t *t = cdsr_retrieve_vec_new(lib.entries[i]->room);
        assert_int_equal(cdsr_retrieve_rank(x, &lib, t, NULL, NULL, hits, lib.nentries), lib.nentries);
        assert_true(fabs(hits[0].similarity - 1) < 1e-9 || hits[0].entry == i);
        int pos_self = -1, pos_copy = -1;
        for (int k = 0; k < lib.nentries; k++) {
            if (hits[k].entry == i) pos_self = k;
            if (hits[k].entry == copy) pos_copy = k;
        }
        if (pos_self > 1 || pos_copy > 1)
            fprintf(stderr, "%s: itself at %d, %s at %d\n", name, pos_self, lib.entries[copy]->name, pos_copy);
        assert_true(pos_self <= 1 && pos_copy <= 1);
        cdsr_retrieve_vec_free(t);
        checked++;
    }
    assert_true(checked >= 6);
    free(hits);
    cdsr_retrieve_index_free(x);
    cdsr_library_free(&lib);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_vectors_by_hand),
        cmocka_unit_test(test_rank),
        cmocka_unit_test(test_library_copies_first),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
