/* Issue 23 item 7 at the transfer level: what cdsr-sme answers for a room
 * does not depend on the order of its case's facts and anchors or on its
 * entities' names. The target is made as the evaluation makes it
 * (tools/eval/source.h): the world's true map, QSR of the map alone, so
 * nothing of the world file reaches it; the bases are data/library without
 * the room itself (it has no turned or mirrored copy there). Before issue
 * 16's structural tie-breaks, classroom-seminar6's BackRowsRegion moved
 * between u12-rot325 variant 7, variant 1 and u12 variant 5 as its facts
 * were shuffled; with the kernel order's tie-breaks cut back to score and
 * creation order (sme_rank.c sort_kernels), the room as perceived and
 * seeds 1 and 2 here give SME score 0.6559, seed 3 0.6726 (measured). */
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

#define ROOM "classroom-seminar6"

static cdsr_library_t lib;
static cdsr_case_t target;

static int setup(void **state)
{
    (void)state;
    if (test_library_load(&lib) != 0)
        return -1;
    return test_perceived_room("data/worlds/" ROOM ".world", NULL, 0, &target);
}

static int teardown(void **state)
{
    (void)state;
    cdsr_case_clear(&target);
    cdsr_library_free(&lib);
    return 0;
}

static unsigned lcg(unsigned *s)
{
    *s = *s * 1103515245u + 12345u;
    return *s >> 8;
}

/* order = a permutation of 0..n-1 (Fisher-Yates on the LCG). */
static void shuffle(int *order, int n, unsigned *seed)
{
    for (int i = 0; i < n; i++) order[i] = i;
    for (int i = n; i > 1; i--) {
        int j = (int)(lcg(seed) % (unsigned)i), t = order[i - 1];
        order[i - 1] = order[j];
        order[j] = t;
    }
}

static bool same_name(const char *s, const char *name, size_t len)
{
    return strlen(s) == len && strncmp(s, name, len) == 0;
}

/* Whether name is an entity of c to rename: its room or an anchor's entity
 * (QSR gives every object and group it names anchors), unless it is also a
 * type, as the room is in (isa Room Room): to SME that is one item, and
 * renaming it would split it in two, another structure. */
static bool renamed(const cdsr_case_t *c, const char *name, size_t len)
{
    for (int i = 0; i < c->nfacts; i++) {
        const char *t = c->facts[i].text, *last = strrchr(t, ' ');
        if (strncmp(t, "(isa ", 5) == 0 && last && strlen(last + 1) == len + 1 && strncmp(last + 1, name, len) == 0)
            return false;
    }
    if (same_name(c->room, name, len)) return true;
    for (int i = 0; i < c->nanchors; i++)
        if (same_name(c->anchors[i].entity, name, len)) return true;
    return false;
}

/* c with its facts and anchors shuffled by seed and every entity renamed
 * prefix + name (predicates, functions and types kept). out is initialised
 * here. (Facts are flat: an argument is a name.) */
static void moved_case(const cdsr_case_t *c, unsigned seed, const char *prefix, cdsr_case_t *out)
{
    cdsr_case_init(out);
    char room[2 * CDSR_CASE_NAME_MAX];
    snprintf(room, sizeof room, "%s%s", renamed(c, c->room, strlen(c->room)) ? prefix : "", c->room);
    assert_true(strlen(room) < sizeof out->room);
    strcpy(out->room, room);
    out->room_polygon = c->room_polygon;
    int *order = malloc(((size_t)c->nfacts + (size_t)c->nanchors + 1) * sizeof *order);
    assert_non_null(order);
    shuffle(order, c->nfacts, &seed);
    for (int k = 0; k < c->nfacts; k++) {
        const cdsr_case_fact_t *f = &c->facts[order[k]];
        char text[2 * CDSR_CASE_FACT_MAX], *o = text; /* a prefix per entity; add_fact checks the bound */
        for (const char *p = f->text; *p;) {
            size_t len = strcspn(p, "() \t");
            if (len == 0) {
                *o++ = *p++;
                continue;
            }
            if (p[-1] != '(' && renamed(c, p, len)) o += sprintf(o, "%s", prefix);
            memcpy(o, p, len);
            o += len;
            p += len;
        }
        *o = '\0';
        assert_int_equal(cdsr_case_add_fact(out, text, f->has_strength, f->strength), 0);
    }
    shuffle(order, c->nanchors, &seed);
    for (int k = 0; k < c->nanchors; k++) {
        const cdsr_case_anchor_t *a = &c->anchors[order[k]];
        char e[2 * CDSR_CASE_NAME_MAX]; /* add_anchor checks the bound */
        snprintf(e, sizeof e, "%s%s", renamed(c, a->entity, strlen(a->entity)) ? prefix : "", a->entity);
        assert_int_equal(cdsr_case_add_anchor(out, e, a->function, a->point), 0);
    }
    free(order);
}

static void find(const cdsr_case_t *t, const char *type, cdsr_transfer_result_t *r)
{
    cdsr_transfer_options_t o;
    cdsr_transfer_options_default(&o);
    o.exclude_base = ROOM;
    cdsr_transfer_find(&lib, t, type, NULL, &o, r);
}

static void test_seminar6_back_rows(void **state)
{
    (void)state;
    cdsr_transfer_result_t *r0 = malloc(sizeof *r0), *r = malloc(sizeof *r);
    assert_non_null(r0);
    assert_non_null(r);
    find(&target, "BackRowsRegion", r0);
    print_message("as perceived: %s %s variant %d rank %d score %.6f sme %.6f, %d vertices\n",
                  cdsr_transfer_status_name(r0->status), r0->base_room, r0->orientation, r0->mapping_rank, r0->score,
                  r0->sme_score, r0->polygon.n);
    assert_int_equal(r0->status, CDSR_TRANSFER_OK);
    assert_true(r0->polygon.n >= 3);
    static const char *prefixes[] = {"", "Zq", "Aa"}; /* shuffled only, and renamed two ways */
    for (unsigned seed = 1; seed <= 3; seed++) {
        cdsr_case_t moved;
        moved_case(&target, seed, prefixes[seed % 3], &moved);
        find(&moved, "BackRowsRegion", r);
        print_message("seed %u: %s %s variant %d rank %d score %.6f sme %.6f, %d vertices\n", seed,
                      cdsr_transfer_status_name(r->status), r->base_room, r->orientation, r->mapping_rank, r->score,
                      r->sme_score, r->polygon.n);
        assert_int_equal(r->status, r0->status);
        assert_string_equal(r->base_room, r0->base_room);
        assert_int_equal(r->orientation, r0->orientation);
        assert_int_equal(r->mapping_rank, r0->mapping_rank);
        assert_float_equal(r->sme_score, r0->sme_score, 1e-9);
        assert_int_equal(r->ncorrespondences, r0->ncorrespondences);
        assert_int_equal(r->polygon.n, r0->polygon.n);
        for (int i = 0; i < r0->polygon.n; i++) {
            assert_float_equal(r->polygon.v[i].x, r0->polygon.v[i].x, 1e-9);
            assert_float_equal(r->polygon.v[i].y, r0->polygon.v[i].y, 1e-9);
        }
        cdsr_case_clear(&moved);
    }
    free(r0);
    free(r);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_seminar6_back_rows),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
