/* Region transfer over SME: the paper's Figure 3, polygons computed by
 * hand, fallbacks between bases, and every error status. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "services/sme/library/library.h"
#include "services/sme/engine/sme.h"
#include "services/sme/transfer/transfer.h"
#include "services/sme/transfer/transfer_internal.h" /* a result packed for the cache */
#include "services/sme/transfer/transfer_cache.h"

static void add_facts(cdsr_case_t *c, const char *const *facts)
{
    for (int i = 0; facts[i]; i++)
        assert_int_equal(cdsr_case_add_fact(c, facts[i], false, 0), 0);
}

/* The anchors of an axis-aligned box [x0,x1] x [y0,y1] (data/README.md:
 * for a rectangle (YMaxXFewestFn E) is its top-left corner, etc.). */
static void box_anchors(cdsr_case_t *c, const char *e, double x0, double y0, double x1, double y1)
{
    struct { const char *fn; double x, y; } a[] = {
        {"XMaxYMostFn", x1, y1},   {"XMinYMostFn", x0, y1},   {"XMaxYFewestFn", x1, y0}, {"XMinYFewestFn", x0, y0},
        {"YMaxXMostFn", x1, y1},   {"YMinXMostFn", x1, y0},   {"YMaxXFewestFn", x0, y1}, {"YMinXFewestFn", x0, y0},
        {"XMidYMostFn", (x0 + x1) / 2, y1}, {"XMidYFewestFn", (x0 + x1) / 2, y0},
        {"YMidXMostFn", x1, (y0 + y1) / 2}, {"YMidXFewestFn", x0, (y0 + y1) / 2},
    };
    for (size_t i = 0; i < sizeof a / sizeof a[0]; i++)
        assert_int_equal(cdsr_case_add_anchor(c, e, a[i].fn, (cdsr_vec2_t){a[i].x, a[i].y}), 0);
}

/* The paper's Figure 3: six base expressions, three target ones. */
static const char *fig3_base[] = {
    "(group Desk1 Desk2)",
    "(xMinusYZero Desk1 Desk2)",
    "(xMinusYZero Desk3 Desk4)",
    "(isa Desk3 Desk)",
    "(regionType CDSR1 FrontRegion)",
    "(boundarySegment CDSR1 (XMinYMostFn Desk1) (XMaxYMostFn Desk2))",
    NULL,
};
static const char *fig3_target[] = {
    "(group Desk11 Desk12)",
    "(xMinusYZero Desk11 Desk12)",
    NULL,
};

/* Target layout: Desk12 left of Desk11, as xMinusYZero says. */
static void fig3_target_case(cdsr_case_t *t, double room_h)
{
    cdsr_case_init(t);
    strcpy(t->room, "Room7");
    add_facts(t, fig3_target);
    box_anchors(t, "Desk11", 3, 1, 4, 2);
    box_anchors(t, "Desk12", 1, 1, 2, 2);
    t->room_polygon = (cdsr_polygon_t){.n = 4, .v = {{0, 0}, {5, 0}, {5, room_h}, {0, room_h}}};
}

static void fig3_base_case(cdsr_case_t *b)
{
    cdsr_case_init(b);
    strcpy(b->room, "Room3");
    add_facts(b, fig3_base);
    box_anchors(b, "Desk1", 3, 1, 4, 2);
    box_anchors(b, "Desk2", 1, 1, 2, 2);
    box_anchors(b, "Desk3", 3, 4, 4, 5);
    box_anchors(b, "Desk4", 1, 4, 2, 5);
}

/* SME on Figure 3 with the target's (regionType CDSR2 FrontRegion): the
 * correspondences Desk1-Desk11, Desk2-Desk12, CDSR1-CDSR2 and exactly one
 * candidate inference, the boundarySegment about the target's desks. */
static void test_figure3_inference(void **state)
{
    (void)state;
    char err[CDSR_SME_ERROR_MAX];
    cdsr_sme_case_t *b = NULL, *t = NULL;
    char btext[1024] = "", ttext[1024] = "";
    for (int i = 0; fig3_base[i]; i++)
        strcat(strcat(btext, fig3_base[i]), "\n");
    for (int i = 0; fig3_target[i]; i++)
        strcat(strcat(ttext, fig3_target[i]), "\n");
    strcat(ttext, "(regionType CDSR2 FrontRegion)\n");
    assert_int_equal(cdsr_sme_case_parse(btext, "base", NULL, &b, err), 0);
    assert_int_equal(cdsr_sme_case_parse(ttext, "target", NULL, &t, err), 0);
    cdsr_sme_options_t o;
    cdsr_sme_options_default(&o);
    const char *must[] = {"Desk1", "Desk2"};
    o.must_map = must;
    o.nmust_map = 2;
    cdsr_sme_result_t *r = NULL;
    assert_int_equal(cdsr_sme_match(b, t, &o, &r, err), 0);
    assert_true(cdsr_sme_result_nmappings(r) >= 1);
    const cdsr_sme_mapping_t *m = cdsr_sme_result_mapping(r, 0);
    assert_string_equal(cdsr_sme_mapping_target_of(m, "Desk1"), "Desk11");
    assert_string_equal(cdsr_sme_mapping_target_of(m, "Desk2"), "Desk12");
    assert_string_equal(cdsr_sme_mapping_target_of(m, "CDSR1"), "CDSR2");
    assert_null(cdsr_sme_mapping_target_of(m, "Desk3"));
    assert_int_equal(cdsr_sme_mapping_ninferences(m), 1);
    assert_string_equal(cdsr_sme_mapping_inference(m, 0)->text,
                        "(boundarySegment CDSR2 (XMinYMostFn Desk11) (XMaxYMostFn Desk12))");
    cdsr_sme_result_free(r);
    cdsr_sme_case_free(b);
    cdsr_sme_case_free(t);
}

/* The same through the transfer: that one segment runs from Desk11's
 * top-left (3,2) to Desk12's top-right (2,2); a line has no area, so the
 * only mapping fails and the status says so. */
static void test_figure3_transfer_single_segment(void **state)
{
    (void)state;
    cdsr_case_t base, target;
    fig3_base_case(&base);
    fig3_target_case(&target, 3);
    cdsr_library_entry_t e;
    char err[CDSR_LIBRARY_ERROR_MAX];
    /* The loader wants 2 segments; build the entry by hand for this one. */
    cdsr_case_t roomonly;
    cdsr_case_init(&roomonly);
    for (int i = 0; i < 4; i++)
        cdsr_case_add_fact(&roomonly, fig3_base[i], false, 0);
    roomonly.anchors = base.anchors;
    roomonly.nanchors = base.nanchors;
    cdsr_library_segment_t seg = {"(XMinYMostFn Desk1)", "(XMaxYMostFn Desk2)"};
    cdsr_library_region_t reg = {.entity = "CDSR1", .type = "FrontRegion", .nsegments = 1, .seg = &seg};
    memset(&e, 0, sizeof e);
    strcpy(e.name, "fig3");
    e.room = &roomonly; /* borrowed */
    e.nregions = 1;
    e.regions = &reg;
    cdsr_transfer_result_t *r = malloc(sizeof *r);
    assert_int_equal(cdsr_transfer_from_base(&e, &reg, &target, NULL, r), CDSR_TRANSFER_NO_MAPPING);
    assert_non_null(strstr(r->message, "enclose no area"));
    (void)err;
    free(r);
    roomonly.anchors = NULL;
    roomonly.nanchors = 0;
    cdsr_case_clear(&roomonly);
    cdsr_case_clear(&base);
    cdsr_case_clear(&target);
}

/* Figure 3 with the region closed around the gap between the two desks:
 * (XMinYMostFn Desk1) -> (XMaxYMostFn Desk2) -> (XMaxYFewestFn Desk2) ->
 * (XMinYFewestFn Desk1) -> back. In the target: (3,2) (2,2) (2,1) (3,1),
 * the unit square [2,3] x [1,2]. In a room only 1.5 high it is clipped to
 * [2,3] x [1,1.5]: area 0.5. */
static const char *gap_region[] = {
    "(regionType CDSR1 FrontRegion)",
    "(boundarySegment CDSR1 (XMinYMostFn Desk1) (XMaxYMostFn Desk2))",
    "(boundarySegment CDSR1 (XMaxYMostFn Desk2) (XMaxYFewestFn Desk2))",
    "(boundarySegment CDSR1 (XMaxYFewestFn Desk2) (XMinYFewestFn Desk1))",
    "(boundarySegment CDSR1 (XMinYFewestFn Desk1) (XMinYMostFn Desk1))",
    NULL,
};

/* Figure 3's base room (its facts but the region, Desk1 and Desk2's
 * boxes) taught the regions' facts: each of regions[] is a NULL-ended list,
 * regions itself NULL-ended. */
static void fig3_entry(cdsr_library_entry_t *e, const char *name, const char **const *regions)
{
    cdsr_case_t b;
    cdsr_case_init(&b);
    strcpy(b.room, "Room3");
    for (int i = 0; i < 4; i++)
        cdsr_case_add_fact(&b, fig3_base[i], false, 0);
    for (int k = 0; regions[k]; k++)
        add_facts(&b, regions[k]);
    box_anchors(&b, "Desk1", 3, 1, 4, 2);
    box_anchors(&b, "Desk2", 1, 1, 2, 2);
    char err[CDSR_LIBRARY_ERROR_MAX];
    assert_int_equal(cdsr_library_entry_from_case(e, name, &b, err, sizeof err), 0);
    cdsr_case_clear(&b);
}

static void gap_entry(cdsr_library_entry_t *e, const char *name)
{
    const char **const regions[] = {gap_region, NULL};
    fig3_entry(e, name, regions);
}

static void test_figure3_closed_region(void **state)
{
    (void)state;
    cdsr_library_entry_t e;
    gap_entry(&e, "fig3");
    cdsr_case_t target;
    fig3_target_case(&target, 3);
    cdsr_transfer_result_t *r = malloc(sizeof *r);
    assert_int_equal(cdsr_transfer_from_base(&e, &e.regions[0], &target, NULL, r), CDSR_TRANSFER_OK);
    assert_int_equal(r->polygon.n, 4);
    assert_float_equal(cdsr_polygon_signed_area(&r->polygon), 1.0, 1e-9);
    for (int i = 0; i < 4; i++) {
        assert_true(r->polygon.v[i].x >= 2 - 1e-9 && r->polygon.v[i].x <= 3 + 1e-9);
        assert_true(r->polygon.v[i].y >= 1 - 1e-9 && r->polygon.v[i].y <= 2 + 1e-9);
    }
    assert_int_equal(r->nsegments, 4);
    assert_string_equal(r->segments[0].from, "(XMinYMostFn Desk11)");
    assert_string_equal(r->segments[0].to, "(XMaxYMostFn Desk12)");
    assert_float_equal(r->segments[0].a.x, 3, 0);
    assert_float_equal(r->segments[0].b.x, 2, 0);
    assert_int_equal(r->mapping_rank, 0);
    assert_true(r->score > 0);
    assert_int_equal(r->ninferences, 4);
    assert_int_equal(r->ncorrespondences, 4); /* 2 facts, 2 desks: the target says nothing of the region */
    assert_true(r->clipped);
    /* A lower room clips it. */
    cdsr_case_clear(&target);
    fig3_target_case(&target, 1.5);
    assert_int_equal(cdsr_transfer_from_base(&e, &e.regions[0], &target, NULL, r), CDSR_TRANSFER_OK);
    assert_float_equal(cdsr_polygon_signed_area(&r->polygon), 0.5, 1e-9);
    /* A target without Desk11's anchors: the mapping cannot place the
     * region, without the fallback. */
    cdsr_case_clear(&target);
    cdsr_case_init(&target);
    add_facts(&target, fig3_target);
    box_anchors(&target, "Desk12", 1, 1, 2, 2);
    cdsr_transfer_options_t o;
    cdsr_transfer_options_default(&o);
    o.fallbacks = false;
    assert_int_equal(cdsr_transfer_from_base(&e, &e.regions[0], &target, &o, r), CDSR_TRANSFER_NO_MAPPING);
    assert_non_null(strstr(r->message, "no anchor (XMinYMostFn Desk11)"));
    assert_int_equal(r->ncarried, 0);
    /* With it, Desk1's two corners move with the one mapped object with a
     * place, Desk2 -> Desk12 (too few for a similarity), whose boxes
     * coincide: a shift by 0, so the gap [2,3] x [1,2] as before, at half
     * the confidence. */
    double full = 0;
    cdsr_case_t whole;
    fig3_target_case(&whole, 3);
    assert_int_equal(cdsr_transfer_from_base(&e, &e.regions[0], &whole, NULL, r), CDSR_TRANSFER_OK);
    full = r->score;
    cdsr_case_clear(&whole);
    o.fallbacks = true;
    assert_int_equal(cdsr_transfer_from_base(&e, &e.regions[0], &target, &o, r), CDSR_TRANSFER_OK);
    assert_int_equal(r->ncarried, 2);
    assert_non_null(strstr(r->how, "FALLBACK: 2 anchor points"));
    assert_non_null(strstr(r->how, "2 re-anchored on the nearest one"));
    assert_float_equal(cdsr_polygon_signed_area(&r->polygon), 1.0, 1e-9);
    for (int i = 0; i < r->polygon.n; i++)
        assert_true(r->polygon.v[i].x >= 2 - 1e-9 && r->polygon.v[i].x <= 3 + 1e-9);
    assert_true(r->score < full);
    free(r);
    cdsr_case_clear(&target);
    cdsr_library_entry_free(&e);
}

/* The fallback carries derived anchors too (lib/anchor_derived.h): a
 * region taught a margin out from Desk1, in a target where Desk1's match
 * has no anchors. Desk1 [3,4] x [1,2]: (XMinYMostOut50CmFn Desk1) is
 * (2.5, 2.5), (XMinYFewestOut50CmFn Desk1) (2.5, 0.5); with Desk2's
 * corners (2, 2) and (2, 1) a trapezoid of area (1 + 2) / 2 * 0.5 = 0.75.
 * The one placed object, Desk2 -> Desk12, has the same box, so the points
 * move by 0. (The fallback once looked derived names up in the anchor
 * table, found none and refused: "the base lacks it".) */
static void test_fallback_carries_derived_anchors(void **state)
{
    (void)state;
    static const char *margin_region[] = {
        "(regionType CDSR1 FrontRegion)",
        "(boundarySegment CDSR1 (XMinYMostOut50CmFn Desk1) (XMaxYMostFn Desk2))",
        "(boundarySegment CDSR1 (XMaxYMostFn Desk2) (XMaxYFewestFn Desk2))",
        "(boundarySegment CDSR1 (XMaxYFewestFn Desk2) (XMinYFewestOut50CmFn Desk1))",
        "(boundarySegment CDSR1 (XMinYFewestOut50CmFn Desk1) (XMinYMostOut50CmFn Desk1))",
        NULL,
    };
    cdsr_library_entry_t e;
    const char **const regions[] = {margin_region, NULL};
    fig3_entry(&e, "margin", regions);
    cdsr_case_t target;
    cdsr_case_init(&target);
    strcpy(target.room, "Room7");
    add_facts(&target, fig3_target);
    box_anchors(&target, "Desk12", 1, 1, 2, 2);
    target.room_polygon = (cdsr_polygon_t){.n = 4, .v = {{0, 0}, {5, 0}, {5, 3}, {0, 3}}};
    cdsr_transfer_result_t *r = malloc(sizeof *r);
    assert_int_equal(cdsr_transfer_from_base(&e, &e.regions[0], &target, NULL, r), CDSR_TRANSFER_OK);
    assert_int_equal(r->ncarried, 2);
    assert_float_equal(cdsr_polygon_signed_area(&r->polygon), 0.75, 1e-9);
    for (int i = 0; i < r->polygon.n; i++)
        assert_true(r->polygon.v[i].x >= 2 - 1e-9 && r->polygon.v[i].x <= 2.5 + 1e-9);
    free(r);
    cdsr_case_clear(&target);
    cdsr_library_entry_free(&e);
}

/* The fallback's content check (cdsr_transfer_foreign_content): a carried
 * region over a Bin, a type the base has but its taught region holds
 * none of, is refused; over the centre of a group of chairs whose members
 * lie outside it, it is not (the group's box [0,4]^2 has its centre (2, 2)
 * in the found square [1.5,2.5]^2; its chairs sit in the corners). */
static void test_foreign_content_judges_groups_by_members(void **state)
{
    (void)state;
    cdsr_case_t base, target;
    cdsr_case_init(&base);
    cdsr_case_init(&target);
    const char *bf[] = {"(isa G9 OfficeChairGroup)", "(groupMember G9 X1)", "(isa X1 OfficeChair)", "(isa B9 Bin)",
                        NULL};
    add_facts(&base, bf);
    box_anchors(&base, "G9", 10, 10, 11, 11);
    box_anchors(&base, "X1", 10, 10, 11, 11);
    box_anchors(&base, "B9", 12, 12, 13, 13);
    cdsr_polygon_t taught = {.n = 4, .v = {{0, 0}, {1, 0}, {1, 1}, {0, 1}}};
    const char *tf[] = {"(isa Group1 OfficeChairGroup)", "(groupMember Group1 C1)", "(groupMember Group1 C2)",
                        "(isa C1 OfficeChair)", "(isa C2 OfficeChair)", NULL};
    add_facts(&target, tf);
    box_anchors(&target, "Group1", 0, 0, 4, 4);
    box_anchors(&target, "C1", 0, 0, 1, 1);
    box_anchors(&target, "C2", 3, 3, 4, 4);
    cdsr_polygon_t found = {.n = 4, .v = {{1.5, 1.5}, {2.5, 1.5}, {2.5, 2.5}, {1.5, 2.5}}};
    char why[256] = "";
    assert_int_equal(cdsr_transfer_foreign_content(&base, &taught, &target, &found, NULL, why, sizeof why), 0);
    /* A bin in the middle is foreign. */
    const char *bin[] = {"(isa Bin1 Bin)", NULL};
    add_facts(&target, bin);
    box_anchors(&target, "Bin1", 1.8, 1.8, 2.2, 2.2);
    assert_int_equal(cdsr_transfer_foreign_content(&base, &taught, &target, &found, NULL, why, sizeof why), 1);
    assert_non_null(strstr(why, "Bin1, a Bin"));
    cdsr_case_clear(&base);
    cdsr_case_clear(&target);
}

/* A library of two bases: "a-chairs" anchors its region on a chair known
 * only by its type, which the target does not have (no mapping can map it,
 * in any orientation), or (chairs_map) on Chair1 and Chair2, whose
 * (xPlusYZero Chair1 Chair2) maps to the target's xPlusYZero, or mirrored
 * to its xMinusYZero; "b-desks" is Figure 3's closed region. The find
 * falls back to b-desks and says so. */
static void chairs_library(cdsr_library_t *lib, bool chairs_map)
{
    cdsr_library_init(lib);
    strcpy(lib->dir, "(in memory)");
    cdsr_library_entry_t *a = calloc(1, sizeof *a), *b = calloc(1, sizeof *b);
    cdsr_case_t c;
    cdsr_case_init(&c);
    strcpy(c.room, "RoomA");
    const char *facts[] = {"(isa Chair1 Chair)", "(isa Chair3 Chair)", "(xPlusYZero Chair1 Chair2)",
                           "(regionType RA FrontRegion)",
                           "(boundarySegment RA (XMinYMostFn Chair3) (XMaxYMostFn Chair2))",
                           "(boundarySegment RA (XMaxYMostFn Chair2) (XMaxYFewestFn Chair3))", NULL};
    const char *mapping[] = {"(isa Chair1 Chair)", "(xPlusYZero Chair1 Chair2)", "(regionType RA FrontRegion)",
                             "(boundarySegment RA (XMinYMostFn Chair1) (XMaxYMostFn Chair2))",
                             "(boundarySegment RA (XMaxYMostFn Chair2) (XMaxYFewestFn Chair1))", NULL};
    add_facts(&c, chairs_map ? mapping : facts);
    box_anchors(&c, "Chair1", 0, 0, 1, 1);
    box_anchors(&c, "Chair2", 2, 0, 3, 1);
    box_anchors(&c, "Chair3", 4, 0, 5, 1);
    char err[CDSR_LIBRARY_ERROR_MAX];
    assert_int_equal(cdsr_library_entry_from_case(a, "a-chairs", &c, err, sizeof err), 0);
    cdsr_case_clear(&c);
    gap_entry(b, "b-desks");
    lib->entries = calloc(2, sizeof *lib->entries);
    lib->entries[0] = a;
    lib->entries[1] = b;
    lib->nentries = 2;
}

static void two_base_library(cdsr_library_t *lib) { chairs_library(lib, false); }

static void test_fallback_to_next_base(void **state)
{
    (void)state;
    cdsr_library_t lib;
    two_base_library(&lib);
    cdsr_case_t target;
    fig3_target_case(&target, 3);
    cdsr_transfer_result_t *r = malloc(sizeof *r);
    assert_int_equal(cdsr_transfer_find(&lib, &target, "FrontRegion", NULL, NULL, r), CDSR_TRANSFER_OK);
    assert_string_equal(r->base_room, "b-desks");
    assert_int_equal(r->bases_tried, 2);
    assert_non_null(strstr(r->message, "a-chairs"));
    assert_float_equal(cdsr_polygon_signed_area(&r->polygon), 1.0, 1e-9);
    /* Named base: only that one (without the fallback, which could carry
     * Chair3's corners through the chairs around it). */
    cdsr_transfer_options_t o;
    cdsr_transfer_options_default(&o);
    o.fallbacks = false;
    assert_int_equal(cdsr_transfer_find(&lib, &target, "FrontRegion", "a-chairs", &o, r), CDSR_TRANSFER_NO_MAPPING);
    assert_int_equal(r->bases_tried, 1);
    assert_int_equal(r->polygon.n, 0);
    /* Excluded: a-chairs never tried. */
    cdsr_transfer_options_default(&o);
    o.exclude_base = "a-chairs";
    o.choice = CDSR_TRANSFER_CHOOSE_FIRST;
    assert_int_equal(cdsr_transfer_find(&lib, &target, "FrontRegion", NULL, &o, r), CDSR_TRANSFER_OK);
    assert_int_equal(r->bases_tried, 1);
    free(r);
    cdsr_case_clear(&target);
    cdsr_library_free(&lib);
}

/* Of two bases that both transfer, the better structural score wins by
 * default; "first" takes library order. c-more-desks has the same desks
 * plus one more mapped fact (xPlusYZero Desk2 Desk1 <-> the target's),
 * so its mapping scores higher. */
static void test_choice_by_score(void **state)
{
    (void)state;
    cdsr_library_t lib;
    chairs_library(&lib, true);
    cdsr_library_entry_t *c = calloc(1, sizeof *c);
    cdsr_case_t cc;
    cdsr_case_init(&cc);
    strcpy(cc.room, "Room3");
    for (int i = 0; i < 4; i++)
        cdsr_case_add_fact(&cc, fig3_base[i], false, 0);
    cdsr_case_add_fact(&cc, "(xPlusYZero Desk2 Desk1)", false, 0);
    add_facts(&cc, gap_region);
    box_anchors(&cc, "Desk1", 3, 1, 4, 2);
    box_anchors(&cc, "Desk2", 1, 1, 2, 2);
    char err[CDSR_LIBRARY_ERROR_MAX];
    assert_int_equal(cdsr_library_entry_from_case(c, "c-more-desks", &cc, err, sizeof err), 0);
    cdsr_case_clear(&cc);
    lib.entries = realloc(lib.entries, 3 * sizeof *lib.entries);
    lib.entries[2] = c;
    lib.nentries = 3;
    cdsr_case_t target;
    fig3_target_case(&target, 3);
    cdsr_case_add_fact(&target, "(xPlusYZero Desk12 Desk11)", false, 0);
    cdsr_transfer_result_t *r = malloc(sizeof *r), *r2 = malloc(sizeof *r2);
    cdsr_transfer_options_t o;
    cdsr_transfer_options_default(&o);
    o.score_norm = CDSR_TRANSFER_NORM_RAW;
    o.choice = CDSR_TRANSFER_CHOOSE_BEST_SCORE; /* the rule this tests (not the default) */
    assert_int_equal(cdsr_transfer_find(&lib, &target, "FrontRegion", NULL, &o, r), CDSR_TRANSFER_OK);
    assert_string_equal(r->base_room, "c-more-desks");
    assert_int_equal(cdsr_transfer_find(&lib, &target, "FrontRegion", "b-desks", &o, r2), CDSR_TRANSFER_OK);
    assert_true(r->score > r2->score);
    assert_float_equal(r->score, r->sme_score, 0);
    /* By default the score is divided by the larger room's facts, the
     * region facts not counted: the target's 3, c-more-desks's 5,
     * a-chairs's 2. Each mapped fact scores s and gives each of its two
     * desks 8 s: c maps 3 facts, 3 s + 2 x 24 s = 51 s, / 5; a-chairs
     * one, s + 2 x 8 s = 17 s, / 3: c-more-desks wins. */
    double raw_c = r->sme_score;
    assert_int_equal(cdsr_transfer_find(&lib, &target, "FrontRegion", "a-chairs", NULL, r2), CDSR_TRANSFER_OK);
    assert_float_equal(r2->score, r2->sme_score / 3, 1e-12);
    assert_float_equal(r2->sme_score, raw_c / 3, 1e-12);
    cdsr_transfer_options_t by_score;
    cdsr_transfer_options_default(&by_score);
    by_score.choice = CDSR_TRANSFER_CHOOSE_BEST_SCORE;
    assert_int_equal(cdsr_transfer_find(&lib, &target, "FrontRegion", NULL, &by_score, r), CDSR_TRANSFER_OK);
    assert_string_equal(r->base_room, "c-more-desks");
    assert_float_equal(r->score, raw_c / 5, 1e-12);
    assert_int_equal(cdsr_transfer_find(&lib, &target, "FrontRegion", "b-desks", &o, r2), CDSR_TRANSFER_OK);
    o.score_norm = CDSR_TRANSFER_NORM_RAW;
    o.choice = CDSR_TRANSFER_CHOOSE_FIRST;
    assert_int_equal(cdsr_transfer_find(&lib, &target, "FrontRegion", NULL, &o, r), CDSR_TRANSFER_OK);
    /* With that fact a-chairs transfers too: (xPlusYZero Chair1 Chair2)
     * maps Chair1 -> Desk12, Chair2 -> Desk11, so its region is (1,2)
     * (4,2) (2,1): area |(-6 + 0 + 3)| / 2 = 1.5; first in order, it wins
     * under "first" though its score is lower. */
    assert_string_equal(r->base_room, "a-chairs");
    assert_int_equal(r->bases_tried, 1);
    assert_float_equal(cdsr_polygon_signed_area(&r->polygon), 1.5, 1e-9);
    assert_true(r->score < r2->score);
    free(r);
    free(r2);
    cdsr_case_clear(&target);
    cdsr_library_free(&lib);
}

/* Every error status, each from a cause. */
static void test_error_statuses(void **state)
{
    (void)state;
    cdsr_library_t lib, empty;
    two_base_library(&lib);
    cdsr_library_init(&empty);
    cdsr_case_t target;
    fig3_target_case(&target, 3);
    cdsr_transfer_result_t *r = malloc(sizeof *r);

    assert_int_equal(cdsr_transfer_find(&lib, NULL, "FrontRegion", NULL, NULL, r), CDSR_TRANSFER_NO_TARGET_CASE);
    assert_int_equal(cdsr_transfer_find(&lib, &target, "KitchenRegion", NULL, NULL, r),
                     CDSR_TRANSFER_UNKNOWN_REGION_TYPE);
    assert_non_null(strstr(r->message, "FrontRegion")); /* lists the known types */
    assert_int_equal(cdsr_transfer_find(&empty, &target, "FrontRegion", NULL, NULL, r), CDSR_TRANSFER_NO_TAUGHT_ROOM);
    assert_int_equal(cdsr_transfer_find(&lib, &target, "FrontRegion", "z-room", NULL, r), CDSR_TRANSFER_NO_TAUGHT_ROOM);
    assert_non_null(strstr(r->message, "not in the library"));
    assert_int_equal(cdsr_transfer_find(&lib, &target, "Front Region", NULL, NULL, r), CDSR_TRANSFER_BAD_REQUEST);
    assert_int_equal(cdsr_transfer_find(&lib, &target, "", NULL, NULL, r), CDSR_TRANSFER_BAD_REQUEST);

    /* No mapping: a target with nothing in common. */
    cdsr_case_t bare;
    cdsr_case_init(&bare);
    cdsr_case_add_fact(&bare, "(isa Bed1 Bed)", false, 0);
    assert_int_equal(cdsr_transfer_find(&lib, &bare, "FrontRegion", NULL, NULL, r), CDSR_TRANSFER_NO_MAPPING);
    assert_non_null(strstr(r->message, "a-chairs"));
    assert_non_null(strstr(r->message, "b-desks"));

    /* A 1 us budget is gone after the first base tried. Bases are tried
     * most relevant first (the directional structure they share with the
     * target, orient.h): b-desks, Figure 3's room, before a-chairs, which
     * is first in library order but shares none of it; so the one base
     * tried answers; a cut search says so in its status and message, and
     * keeps the polygon of the base it tried. */
    cdsr_transfer_options_t o;
    cdsr_transfer_options_default(&o);
    o.budget_us = 1;
    o.fallbacks = false; /* y-chairs must fail for the search to time out with nothing */
    assert_int_equal(cdsr_transfer_find(&lib, &target, "FrontRegion", NULL, &o, r), CDSR_TRANSFER_TIMED_OUT);
    assert_string_equal(r->base_room, "b-desks");
    assert_int_equal(r->bases_tried, 1);
    assert_true(r->polygon.n >= 3);
    assert_non_null(strstr(r->message, "budget cut the search after 1 of 2 bases"));
    /* No budget: both bases tried, an ordinary answer. */
    o.budget_us = 0;
    assert_int_equal(cdsr_transfer_find(&lib, &target, "FrontRegion", NULL, &o, r), CDSR_TRANSFER_OK);
    assert_int_equal(r->bases_tried, 2);
    assert_null(strstr(r->message, "budget"));
    o.budget_us = 1;
    /* Timed out: the bare target shares no structure with either, so
     * library order holds: a-chairs, which fails, and b-desks is never
     * tried. */
    assert_int_equal(cdsr_transfer_find(&lib, &bare, "FrontRegion", NULL, &o, r), CDSR_TRANSFER_TIMED_OUT);
    assert_int_equal(r->bases_tried, 1);

    /* Every room that has the type excluded: no taught room left. */
    cdsr_library_t one;
    cdsr_library_init(&one);
    one.entries = calloc(1, sizeof *one.entries);
    one.entries[0] = calloc(1, sizeof **one.entries);
    gap_entry(one.entries[0], "only");
    one.nentries = 1;
    cdsr_transfer_options_default(&o);
    o.exclude_base = "only";
    assert_int_equal(cdsr_transfer_find(&one, &target, "FrontRegion", NULL, &o, r), CDSR_TRANSFER_NO_TAUGHT_ROOM);
    assert_non_null(strstr(r->message, "excluded"));
    cdsr_library_free(&one);

    /* A malformed target case is a bad request. */
    cdsr_case_add_fact(&bare, "(xPlusYZero Bed1", false, 0);
    assert_int_equal(cdsr_transfer_find(&lib, &bare, "FrontRegion", NULL, NULL, r), CDSR_TRANSFER_BAD_REQUEST);

    /* Internal: SME refuses the base (a functor with two arities). */
    cdsr_library_t bad;
    cdsr_library_init(&bad);
    cdsr_library_entry_t *e = calloc(1, sizeof *e);
    cdsr_case_t c;
    cdsr_case_init(&c);
    const char *facts[] = {"(group Desk1 Desk2)", "(group Desk1)", "(regionType R FrontRegion)",
                           "(boundarySegment R (XMinYMostFn Desk1) (XMaxYMostFn Desk2))",
                           "(boundarySegment R (XMaxYMostFn Desk2) (XMaxYFewestFn Desk1))", NULL};
    add_facts(&c, facts);
    char err[CDSR_LIBRARY_ERROR_MAX];
    assert_int_equal(cdsr_library_entry_from_case(e, "clash", &c, err, sizeof err), 0);
    bad.entries = calloc(1, sizeof *bad.entries);
    bad.entries[0] = e;
    bad.nentries = 1;
    assert_int_equal(cdsr_transfer_find(&bad, &target, "FrontRegion", NULL, NULL, r), CDSR_TRANSFER_INTERNAL_ERROR);
    assert_non_null(strstr(r->message, "clash"));

    free(r);
    cdsr_case_clear(&c);
    cdsr_case_clear(&bare);
    cdsr_case_clear(&target);
    cdsr_library_free(&bad);
    cdsr_library_free(&lib);
}

/* The caching tests' library (two bases), target (room height 3) and
 * options: a new cache, target key 1. */
static void cache_fixture(cdsr_library_t *lib, cdsr_case_t *target, cdsr_transfer_options_t *o)
{
    two_base_library(lib);
    fig3_target_case(target, 3);
    cdsr_transfer_options_default(o);
    o->cache = cdsr_transfer_cache_new();
    o->target_key = 1;
}

/* A cache whose budget keeps no base case answers as one that keeps them,
 * and holds none; the default keeps them, within its budget. */
static void test_cache_budget(void **state)
{
    (void)state;
    cdsr_library_t lib;
    cdsr_case_t target;
    cdsr_transfer_options_t o;
    cache_fixture(&lib, &target, &o);
    cdsr_transfer_result_t *r = malloc(sizeof *r), *r0 = malloc(sizeof *r0);
    assert_int_equal(cdsr_transfer_find(&lib, &target, "FrontRegion", NULL, &o, r0), CDSR_TRANSFER_OK);
    size_t kept = cdsr_transfer_cache_base_bytes(o.cache);
    assert_true(kept > 0 && kept <= CDSR_TRANSFER_CACHE_BASE_BYTES);
    cdsr_transfer_cache_free(o.cache);
    o.cache = cdsr_transfer_cache_new();
    cdsr_transfer_cache_set_base_budget(o.cache, 0);
    for (int k = 0; k < 2; k++) {
        o.target_key = 1 + k; /* a new key: not answered from the cache */
        assert_int_equal(cdsr_transfer_find(&lib, &target, "FrontRegion", NULL, &o, r), CDSR_TRANSFER_OK);
        assert_int_equal(cdsr_transfer_cache_base_bytes(o.cache), 0);
        assert_string_equal(r->base_room, r0->base_room);
        assert_float_equal(r->score, r0->score, 0);
        assert_int_equal(r->polygon.n, r0->polygon.n);
        for (int i = 0; i < r->polygon.n; i++) {
            assert_float_equal(r->polygon.v[i].x, r0->polygon.v[i].x, 0);
            assert_float_equal(r->polygon.v[i].y, r0->polygon.v[i].y, 0);
        }
    }
    cdsr_transfer_cache_free(o.cache);
    free(r);
    free(r0);
    cdsr_case_clear(&target);
    cdsr_library_free(&lib);
}

/* A library whose rooms sleep (library.h) answers as one that keeps them
 * all unpacked: the bases MAC retrieves are woken, and the rooms indexed
 * are put back to sleep as they are indexed. classroom-rows6's front
 * and back, from the dataset's other rooms. */
static void test_sleeping_rooms_answer_the_same(void **state)
{
    (void)state;
    char err[CDSR_LIBRARY_ERROR_MAX];
    cdsr_library_t all, kept;
    cdsr_library_init(&all);
    cdsr_library_init(&kept);
    kept.awake_budget = 1;
    assert_int_equal(cdsr_library_load(&all, "data/library", err, sizeof err), 0);
    assert_int_equal(cdsr_library_load(&kept, "data/library", err, sizeof err), 0);
    const cdsr_library_entry_t *room = cdsr_library_find(&all, "classroom-rows6");
    assert_non_null(room);
    static const char *types[] = {"FrontRegion", "BackRegion"};
    cdsr_transfer_result_t *a = malloc(sizeof *a), *k = malloc(sizeof *k);
    for (int t = 0; t < 2; t++) {
        cdsr_transfer_options_t oa, ok;
        cdsr_transfer_options_default(&oa);
        oa.exclude_base = "classroom-rows6";
        oa.retrieve_k = 4; /* fewer than the candidates: MAC chooses */
        ok = oa;
        oa.cache = cdsr_transfer_cache_new();
        ok.cache = cdsr_transfer_cache_new();
        oa.target_key = ok.target_key = 1;
        assert_int_equal(cdsr_transfer_find(&all, room->room, types[t], NULL, &oa, a), CDSR_TRANSFER_OK);
        assert_int_equal(cdsr_transfer_find(&kept, room->room, types[t], NULL, &ok, k), CDSR_TRANSFER_OK);
        assert_string_equal(k->base_room, a->base_room);
        assert_float_equal(k->score, a->score, 0);
        assert_int_equal(k->polygon.n, a->polygon.n);
        for (int i = 0; i < a->polygon.n; i++) {
            assert_float_equal(k->polygon.v[i].x, a->polygon.v[i].x, 0);
            assert_float_equal(k->polygon.v[i].y, a->polygon.v[i].y, 0);
        }
        /* The query woke its four bases, and only those. */
        int awake = 0;
        for (int i = 0; i < kept.nentries; i++)
            awake += !kept.entries[i]->asleep;
        assert_int_equal(awake, 4);
        cdsr_library_rest(&kept);
        for (int i = 0; i < kept.nentries; i++)
            assert_true(kept.entries[i]->asleep);
        cdsr_transfer_cache_free(oa.cache);
        cdsr_transfer_cache_free(ok.cache);
    }
    free(a);
    free(k);
    cdsr_library_free(&all);
    cdsr_library_free(&kept);
}

/* The default options with a cache of their own, the target named 1. */
static void options_with_cache(cdsr_transfer_options_t *o)
{
    cdsr_transfer_options_default(o);
    o->cache = cdsr_transfer_cache_new();
    o->target_key = 1;
}

/* An in-memory library of one room, fig3_entry's: its entry. */
static cdsr_library_entry_t *fig3_library(cdsr_library_t *lib, const char *name, const char **const *regions)
{
    cdsr_library_init(lib);
    strcpy(lib->dir, "(in memory)");
    cdsr_library_entry_t *e = calloc(1, sizeof *e);
    fig3_entry(e, name, regions);
    lib->entries = calloc(1, sizeof *lib->entries);
    lib->entries[0] = e;
    lib->nentries = 1;
    return e;
}

/* A base taught two region types, Front on the gap between its desks and
 * Back on Desk2's box: one match per orientation serves both. The second
 * type's query makes no match of its own (the cache holds the same
 * matches, none added), and answers as a query without any cache does:
 * Desk2 -> Desk12, the box (1,1)-(2,2). */
static void test_cache_one_match_per_room(void **state)
{
    (void)state;
    static const char *back[] = {
        "(regionType CDSR2 BackRegion)",
        "(boundarySegment CDSR2 (XMinYMostFn Desk2) (XMaxYMostFn Desk2))",
        "(boundarySegment CDSR2 (XMaxYMostFn Desk2) (XMaxYFewestFn Desk2))",
        "(boundarySegment CDSR2 (XMaxYFewestFn Desk2) (XMinYFewestFn Desk2))",
        "(boundarySegment CDSR2 (XMinYFewestFn Desk2) (XMinYMostFn Desk2))",
        NULL,
    };
    cdsr_library_t lib;
    const char **const regions[] = {gap_region, back, NULL};
    fig3_library(&lib, "two-types", regions);
    cdsr_case_t target;
    fig3_target_case(&target, 3);
    cdsr_transfer_options_t o;
    options_with_cache(&o);
    cdsr_transfer_result_t *r = malloc(sizeof *r), *alone = malloc(sizeof *alone);
    assert_int_equal(cdsr_transfer_find(&lib, &target, "FrontRegion", NULL, &o, r), CDSR_TRANSFER_OK);
    assert_float_equal(cdsr_polygon_signed_area(&r->polygon), 1.0, 1e-9);
    const cdsr_sme_result_t *made[CDSR_ORIENT_NVARIANTS];
    int nmade = 0;
    for (int v = 0; v < CDSR_ORIENT_NVARIANTS; v++) {
        made[v] = cdsr_transfer_cached_match(o.cache, lib.generation, 1, "two-types", v, &o);
        nmade += made[v] != NULL;
    }
    assert_true(nmade >= 1);
    assert_non_null(made[r->orientation]);
    assert_int_equal(cdsr_transfer_cache_matches_made(o.cache), nmade);
    assert_int_equal(cdsr_transfer_find(&lib, &target, "BackRegion", NULL, &o, r), CDSR_TRANSFER_OK);
    assert_int_equal(cdsr_transfer_cache_matches_made(o.cache), nmade);
    for (int v = 0; v < CDSR_ORIENT_NVARIANTS; v++)
        assert_ptr_equal(cdsr_transfer_cached_match(o.cache, lib.generation, 1, "two-types", v, &o), made[v]);
    cdsr_transfer_options_t none;
    cdsr_transfer_options_default(&none);
    assert_int_equal(cdsr_transfer_find(&lib, &target, "BackRegion", NULL, &none, alone), CDSR_TRANSFER_OK);
    assert_float_equal(r->score, alone->score, 0);
    assert_int_equal(r->orientation, alone->orientation);
    assert_int_equal(r->polygon.n, 4);
    assert_int_equal(r->polygon.n, alone->polygon.n);
    for (int i = 0; i < r->polygon.n; i++) {
        assert_float_equal(r->polygon.v[i].x, alone->polygon.v[i].x, 0);
        assert_float_equal(r->polygon.v[i].y, alone->polygon.v[i].y, 0);
        assert_true(r->polygon.v[i].x >= 1 - 1e-9 && r->polygon.v[i].x <= 2 + 1e-9);
        assert_true(r->polygon.v[i].y >= 1 - 1e-9 && r->polygon.v[i].y <= 2 + 1e-9);
    }
    assert_float_equal(cdsr_polygon_signed_area(&r->polygon), 1.0, 1e-9);
    /* another room: its own matches */
    o.target_key = 2;
    assert_int_equal(cdsr_transfer_find(&lib, &target, "BackRegion", NULL, &o, r), CDSR_TRANSFER_OK);
    assert_int_equal(cdsr_transfer_cache_matches_made(o.cache), 2 * nmade);
    /* the same room after the library changed (a region taught at run
     * time): matched again */
    cdsr_library_touch(&lib);
    assert_int_equal(cdsr_transfer_find(&lib, &target, "BackRegion", NULL, &o, r), CDSR_TRANSFER_OK);
    assert_int_equal(cdsr_transfer_cache_matches_made(o.cache), 3 * nmade);
    for (int v = 0; v < CDSR_ORIENT_NVARIANTS; v++)
        assert_null(cdsr_transfer_cached_match(o.cache, lib.generation, 1, "two-types", v, &o));
    cdsr_transfer_cache_free(o.cache);
    free(r);
    free(alone);
    cdsr_case_clear(&target);
    cdsr_library_free(&lib);
}

/* A type taught twice in one room (library.h's teachings): the gap between
 * the two desks (gap_region) and, second, both desks with the gap. Each teaching
 * answers, from the same matches: SME runs once a variant, as for one
 * teaching, and the query names one base and two teachings. */
static void test_teachings_share_the_matches(void **state)
{
    (void)state;
    static const char *pair[] = {
        "(regionType CDSR2 FrontRegion)",
        "(boundarySegment CDSR2 (XMinYMostFn Desk2) (XMaxYMostFn Desk1))",
        "(boundarySegment CDSR2 (XMaxYMostFn Desk1) (XMaxYFewestFn Desk1))",
        "(boundarySegment CDSR2 (XMaxYFewestFn Desk1) (XMinYFewestFn Desk2))",
        "(boundarySegment CDSR2 (XMinYFewestFn Desk2) (XMinYMostFn Desk2))",
        NULL,
    };
    cdsr_library_t lib;
    const char **const regions[] = {gap_region, pair, NULL};
    cdsr_library_entry_t *e = fig3_library(&lib, "twice", regions);
    const cdsr_library_region_t *t[4];
    assert_int_equal(cdsr_library_entry_teachings(e, "FrontRegion", t, 4), 2);
    cdsr_case_t target;
    fig3_target_case(&target, 3);
    cdsr_transfer_options_t o;
    options_with_cache(&o);
    cdsr_transfer_result_t *r = malloc(sizeof *r), *each = malloc(sizeof *each);
    assert_int_equal(cdsr_transfer_find(&lib, &target, "FrontRegion", NULL, &o, r), CDSR_TRANSFER_OK);
    int nmade = 0;
    for (int v = 0; v < CDSR_ORIENT_NVARIANTS; v++)
        nmade += cdsr_transfer_cached_match(o.cache, lib.generation, 1, "twice", v, &o) != NULL;
    assert_true(nmade >= 1);
    assert_int_equal(cdsr_transfer_cache_matches_made(o.cache), nmade);
    assert_int_equal(r->bases_tried, 1);
    assert_non_null(strstr(r->message, "1 bases tried (2 teachings)"));
    /* the answer is one teaching's own transfer: in the target the gap,
     * [2,3] x [1,2], or the desks with it, [1,4] x [1,2] */
    bool found = false;
    for (int k = 0; k < 2; k++) {
        cdsr_transfer_options_t none;
        cdsr_transfer_options_default(&none);
        assert_int_equal(cdsr_transfer_from_base(e, t[k], &target, &none, each), CDSR_TRANSFER_OK);
        assert_float_equal(cdsr_polygon_signed_area(&each->polygon), k == 0 ? 1.0 : 3.0, 1e-9);
        found |= each->polygon.n == r->polygon.n && cdsr_polygon_signed_area(&each->polygon) ==
                                                        cdsr_polygon_signed_area(&r->polygon);
    }
    assert_true(found);
    cdsr_transfer_cache_free(o.cache);
    free(r);
    free(each);
    cdsr_case_clear(&target);
    cdsr_library_free(&lib);
}

/* The base "ab" (its facts and regions, A's unit box at the origin and
 * B's at x 3..4) and the target (on P Q) (red P) (big Q), P's unit box at
 * (1, 1), Q's at (5, 5): the pair of the two tests below. */
static void ab_entry_and_target(const char *const *facts, cdsr_library_entry_t *e, cdsr_case_t *t)
{
    static const char *tfacts[] = {"(on P Q)", "(red P)", "(big Q)", NULL};
    cdsr_case_t b;
    cdsr_case_init(&b);
    strcpy(b.room, "RoomB");
    add_facts(&b, facts);
    box_anchors(&b, "A", 0, 0, 1, 1);
    box_anchors(&b, "B", 3, 0, 4, 1);
    char err[CDSR_LIBRARY_ERROR_MAX];
    assert_int_equal(cdsr_library_entry_from_case(e, "ab", &b, err, sizeof err), 0);
    cdsr_case_clear(&b);
    cdsr_case_init(t);
    strcpy(t->room, "RoomT");
    add_facts(t, tfacts);
    box_anchors(t, "P", 1, 1, 2, 2);
    box_anchors(t, "Q", 5, 5, 6, 6);
}

/* A region the shared mappings leave out. The base's best mapping pairs B
 * with the target's P ((on B Y) (red B) (big Y) against (on P Q) (red P)
 * (big Q): 0.0175), the one with A (0.0085) falls below the cutoff, so
 * OnA, taught on A's box, finds A unmapped (so no inference about it) in
 * every mapping of the base's match; the match that requires A (must-map) places it on P's box,
 * [1,2] x [1,2]. OnB reads its region off the shared best mapping. */
static void test_region_the_shared_mappings_leave_out(void **state)
{
    (void)state;
    static const char *facts[] = {
        "(on A X)", "(on B Y)", "(red B)", "(big Y)",
        "(regionType R1 OnA)",
        "(boundarySegment R1 (XMinYFewestFn A) (XMaxYFewestFn A))",
        "(boundarySegment R1 (XMaxYFewestFn A) (XMaxYMostFn A))",
        "(boundarySegment R1 (XMaxYMostFn A) (XMinYMostFn A))",
        "(boundarySegment R1 (XMinYMostFn A) (XMinYFewestFn A))",
        "(regionType R2 OnB)",
        "(boundarySegment R2 (XMinYFewestFn B) (XMaxYFewestFn B))",
        "(boundarySegment R2 (XMaxYFewestFn B) (XMaxYMostFn B))",
        "(boundarySegment R2 (XMaxYMostFn B) (XMinYMostFn B))",
        "(boundarySegment R2 (XMinYMostFn B) (XMinYFewestFn B))",
        NULL,
    };
    cdsr_library_entry_t e;
    cdsr_case_t t;
    ab_entry_and_target(facts, &e, &t);
    cdsr_transfer_result_t *r = malloc(sizeof *r);
    for (int k = 0; k < 2; k++) {
        assert_int_equal(cdsr_transfer_from_base(&e, &e.regions[k], &t, NULL, r), CDSR_TRANSFER_OK);
        assert_string_equal(r->region_type, k == 0 ? "OnA" : "OnB");
        assert_int_equal(r->ncarried, 0);
        assert_float_equal(cdsr_polygon_signed_area(&r->polygon), 1.0, 1e-9);
        for (int i = 0; i < r->polygon.n; i++) {
            assert_true(r->polygon.v[i].x >= 1 - 1e-9 && r->polygon.v[i].x <= 2 + 1e-9);
            assert_true(r->polygon.v[i].y >= 1 - 1e-9 && r->polygon.v[i].y <= 2 + 1e-9);
        }
        /* OnA: the shared best mapping had nothing about A to infer */
        assert_true((strstr(r->message, "mapping 0: no candidate inference for segment (XMinYFewestFn A) "
                                        "(XMaxYFewestFn A) (anchor entity A unmapped)") != NULL) ==
                    (k == 0));
    }
    free(r);
    cdsr_case_clear(&t);
    cdsr_library_entry_free(&e);
}

/* A type's second teaching that the shared mappings leave unplaced: the
 * base teaches OnX on B's box, then on A's (as a drawing might), and its
 * best mapping pairs B with P and leaves A out (as above). The second
 * teaching then falls back on that mapping, without a match of its own:
 * A's four anchor points carried through the mapped B (re-anchored on it),
 * A's unit box moved as B moved to P, by (-2, +1): [-2,-1] x [1,2], and
 * its size as drawn is scaled by the rooms' areas. With the fallback off
 * it does not answer. */
static void test_second_teaching_falls_back(void **state)
{
    (void)state;
    static const char *facts[] = {
        "(on A X)", "(on B Y)", "(red B)", "(big Y)",
        "(regionType R1 OnX)",
        "(boundarySegment R1 (XMinYFewestFn B) (XMaxYFewestFn B))",
        "(boundarySegment R1 (XMaxYFewestFn B) (XMaxYMostFn B))",
        "(boundarySegment R1 (XMaxYMostFn B) (XMinYMostFn B))",
        "(boundarySegment R1 (XMinYMostFn B) (XMinYFewestFn B))",
        "(regionType R1Drawn OnX)",
        "(boundarySegment R1Drawn (XMinYFewestFn A) (XMaxYFewestFn A))",
        "(boundarySegment R1Drawn (XMaxYFewestFn A) (XMaxYMostFn A))",
        "(boundarySegment R1Drawn (XMaxYMostFn A) (XMinYMostFn A))",
        "(boundarySegment R1Drawn (XMinYMostFn A) (XMinYFewestFn A))",
        NULL,
    };
    cdsr_library_entry_t e;
    cdsr_case_t t;
    ab_entry_and_target(facts, &e, &t);
    const cdsr_library_region_t *teach[2];
    assert_int_equal(cdsr_library_entry_teachings(&e, "OnX", teach, 2), 2);
    cdsr_transfer_result_t *r = malloc(sizeof *r);
    assert_int_equal(cdsr_transfer_from_base(&e, teach[0], &t, NULL, r), CDSR_TRANSFER_OK);
    assert_int_equal(r->ncarried, 0);
    assert_false(r->drawn);
    assert_int_equal(cdsr_transfer_from_base(&e, teach[1], &t, NULL, r), CDSR_TRANSFER_OK);
    assert_true(r->drawn);
    assert_int_equal(r->ncarried, 4);
    assert_non_null(strstr(r->how, "FALLBACK"));
    assert_float_equal(cdsr_polygon_signed_area(&r->polygon), 1.0, 1e-9);
    for (int i = 0; i < r->polygon.n; i++) {
        assert_true(r->polygon.v[i].x >= -2 - 1e-9 && r->polygon.v[i].x <= -1 + 1e-9);
        assert_true(r->polygon.v[i].y >= 1 - 1e-9 && r->polygon.v[i].y <= 2 + 1e-9);
    }
    assert_float_equal(r->drawn_area, 0, 0); /* no rooms to scale by */
    /* The drawn teaching, A's unit box, in a base room of 5 x 2 m; the
     * target's room is 10 x 7: people would draw it 1 * 70 / 10 m2 there. */
    cdsr_polygon_t broom = {4, {{0, 0}, {5, 0}, {5, 2}, {0, 2}}}, troom = {4, {{-3, 0}, {7, 0}, {7, 7}, {-3, 7}}};
    e.room->room_polygon = broom;
    t.room_polygon = troom;
    assert_int_equal(cdsr_transfer_from_base(&e, teach[1], &t, NULL, r), CDSR_TRANSFER_OK);
    assert_float_equal(cdsr_polygon_signed_area(&r->polygon), 1.0, 1e-9);
    assert_float_equal(r->drawn_area, 7.0, 1e-9);
    assert_int_equal(cdsr_transfer_from_base(&e, teach[0], &t, NULL, r), CDSR_TRANSFER_OK);
    assert_float_equal(r->drawn_area, 0, 0); /* taught by hand */
    cdsr_transfer_options_t o;
    cdsr_transfer_options_default(&o);
    o.fallbacks = false;
    assert_int_equal(cdsr_transfer_from_base(&e, teach[1], &t, &o, r), CDSR_TRANSFER_NO_MAPPING);
    assert_non_null(strstr(r->message, "leave the OnX teaching R1Drawn unplaced"));
    free(r);
    cdsr_case_clear(&t);
    cdsr_library_entry_free(&e);
}

/* With a cache the answers are the same; a new library generation or a new
 * target key is seen: after the base's region is replaced by hand (and the
 * library touched) the cached base is not reused. */
static void test_cache(void **state)
{
    (void)state;
    cdsr_library_t lib;
    cdsr_case_t target;
    cdsr_transfer_options_t o;
    cache_fixture(&lib, &target, &o);
    cdsr_transfer_result_t *r = malloc(sizeof *r);
    for (int k = 0; k < 3; k++) {
        assert_int_equal(cdsr_transfer_find(&lib, &target, "FrontRegion", NULL, &o, r), CDSR_TRANSFER_OK);
        assert_string_equal(r->base_room, "b-desks");
        assert_float_equal(cdsr_polygon_signed_area(&r->polygon), 1.0, 1e-9);
        /* the same question on the same room: the kept answer */
        assert_true((strstr(r->message, "answered from the cache") != NULL) == (k > 0));
    }
    /* A new target under a new key: a lower room clips to area 0.5. */
    cdsr_case_clear(&target);
    fig3_target_case(&target, 1.5);
    o.target_key = 2;
    assert_int_equal(cdsr_transfer_find(&lib, &target, "FrontRegion", NULL, &o, r), CDSR_TRANSFER_OK);
    assert_float_equal(cdsr_polygon_signed_area(&r->polygon), 0.5, 1e-9);
    /* b-desks' region replaced by hand: renamed CDSR7 and cut to its first
     * two segments, the triangle (3,2) (2,2) (2,1) of area 0.5. A stale
     * cached base would still say CDSR1, whose inferences do not name the
     * new region: the find would fail. */
    cdsr_case_clear(&target);
    fig3_target_case(&target, 3);
    o.target_key = 3;
    cdsr_library_region_t *reg = &lib.entries[1]->regions[0];
    strcpy(reg->entity, "CDSR7");
    reg->nsegments = 2;
    cdsr_library_touch(&lib);
    assert_int_equal(cdsr_transfer_find(&lib, &target, "FrontRegion", NULL, &o, r), CDSR_TRANSFER_OK);
    assert_float_equal(cdsr_polygon_signed_area(&r->polygon), 0.5, 1e-9);
    assert_null(strstr(r->message, "answered from the cache"));
    cdsr_transfer_cache_free(o.cache);
    free(r);
    cdsr_case_clear(&target);
    cdsr_library_free(&lib);
}

/* A result packed for the cache comes back the same, its arrays' unused
 * tails zero, in a fraction of the struct's size; at full size too. */
static void test_result_packed(void **state)
{
    (void)state;
    cdsr_transfer_result_t *r = malloc(sizeof *r), *back = malloc(sizeof *back);
    memset(r, 0xab, sizeof *r); /* what init leaves alone is not zero */
    cdsr_transfer_result_init(r, "FrontRegion");
    cdsr_transfer_note(r, "from b-desks");
    strcpy(r->base_room, "b-desks");
    r->polygon.n = 3;
    r->polygon.v[0] = (cdsr_vec2_t){2, 1}, r->polygon.v[1] = (cdsr_vec2_t){3, 2}, r->polygon.v[2] = (cdsr_vec2_t){2, 2};
    r->nsegments = 2;
    strcpy(r->segments[1].to, "(XMinYMostFn Desk1)");
    r->segments[1].b = (cdsr_vec2_t){2, 2};
    r->score = 0.25;
    r->combined = 7;
    void *p = cdsr_transfer_result_pack(r);
    assert_non_null(p);
    cdsr_transfer_result_unpack(p, back);
    assert_string_equal(back->region_type, "FrontRegion");
    assert_string_equal(back->message, "from b-desks");
    assert_string_equal(back->base_room, "b-desks");
    assert_int_equal(back->polygon.n, 3);
    assert_memory_equal(back->polygon.v, r->polygon.v, 3 * sizeof r->polygon.v[0]);
    assert_float_equal(back->polygon.v[3].x, 0, 0); /* the tail: zero, not 0xab */
    assert_int_equal(back->nsegments, 2);
    assert_memory_equal(back->segments, r->segments, 2 * sizeof r->segments[0]);
    assert_int_equal(back->segments[2].from[0], 0);
    assert_float_equal(back->score, 0.25, 0);
    assert_int_equal(back->combined, 7);
    free(p);
    /* every vertex and segment in use: the whole struct, byte for byte */
    memset(r, 0x5c, sizeof *r);
    r->polygon.n = CDSR_POLYGON_MAX;
    r->nsegments = CDSR_TRANSFER_MAX_SEGMENTS;
    p = cdsr_transfer_result_pack(r);
    cdsr_transfer_result_unpack(p, back);
    assert_memory_equal(back, r, sizeof *r);
    free(p);
    free(r);
    free(back);
}

/* The type guard: the region is anchored on chair A; the target has only
 * desks. Without the guard SME maps A to desk X through (left A B) and the
 * type symbols (Chair <-> Desk), and the region lands on X: the triangle
 * (3,2) (4,2) (4,1) of X's box [3,4] x [1,2], area 0.5. With it, A may
 * only map to a Chair: no mapping. */
static void test_type_guard(void **state)
{
    (void)state;
    cdsr_case_t b, t;
    cdsr_case_init(&b);
    cdsr_case_init(&t);
    const char *bf[] = {"(isa A Chair)", "(isa B Desk)", "(left A B)", "(regionType R FrontRegion)",
                        "(boundarySegment R (XMinYMostFn A) (XMaxYMostFn A))",
                        "(boundarySegment R (XMaxYMostFn A) (XMaxYFewestFn A))", NULL};
    const char *tf[] = {"(isa X Desk)", "(isa Y Desk)", "(left X Y)", NULL};
    add_facts(&b, bf);
    add_facts(&t, tf);
    box_anchors(&b, "A", 0, 0, 1, 1);
    box_anchors(&t, "X", 3, 1, 4, 2);
    box_anchors(&t, "Y", 1, 1, 2, 2);
    cdsr_library_entry_t e;
    char err[CDSR_LIBRARY_ERROR_MAX];
    assert_int_equal(cdsr_library_entry_from_case(&e, "chairs", &b, err, sizeof err), 0);
    cdsr_transfer_options_t o;
    cdsr_transfer_options_default(&o);
    assert_true(o.type_guard);
    cdsr_transfer_result_t *r = malloc(sizeof *r);
    assert_int_equal(cdsr_transfer_from_base(&e, &e.regions[0], &t, &o, r), CDSR_TRANSFER_NO_MAPPING);
    o.type_guard = false;
    assert_int_equal(cdsr_transfer_from_base(&e, &e.regions[0], &t, &o, r), CDSR_TRANSFER_OK);
    assert_string_equal(r->segments[0].from, "(XMinYMostFn X)");
    assert_float_equal(cdsr_polygon_signed_area(&r->polygon), 0.5, 1e-9);
    free(r);
    cdsr_library_entry_free(&e);
    cdsr_case_clear(&b);
    cdsr_case_clear(&t);
}

/* Kinds of things: the region is anchored on an armchair A beside desk
 * B; the target has no armchair but a sofa S beside its desk D. Without
 * classes the guard keeps A off S (no mapping, the fallback off); with
 * Seating over both, S stands in for A at kind_cost, the region on S's
 * box [3,4] x [1,2] (area 0.5, a triangle of its corners). A target with
 * an armchair too keeps A on it: a substitute is for what is missing. */
static void test_kinds(void **state)
{
    (void)state;
    cdsr_world_types_t kinds;
    char werr[CDSR_WORLD_ERROR_MAX];
    assert_int_equal(cdsr_world_types_parse("type Armchair 1 1 seen\ntype Sofa 1 2 seen\ntype Desk 1 1 unseen\n"
                                            "class Seating Armchair Sofa\n",
                                            "kinds", &kinds, werr),
                     CDSR_WORLD_OK);
    cdsr_case_t b, t, t2;
    cdsr_case_init(&b);
    cdsr_case_init(&t);
    cdsr_case_init(&t2);
    const char *bf[] = {"(isa A Armchair)", "(isa B Desk)", "(left A B)", "(regionType R LivingRegion)",
                        "(boundarySegment R (XMinYMostFn A) (XMaxYMostFn A))",
                        "(boundarySegment R (XMaxYMostFn A) (XMaxYFewestFn A))", NULL};
    const char *tf[] = {"(isa S Sofa)", "(isa D Desk)", "(left S D)", NULL};
    const char *tf2[] = {"(isa S Sofa)", "(isa D Desk)", "(left S D)", "(isa C Armchair)", "(left C D)", NULL};
    add_facts(&b, bf);
    add_facts(&t, tf);
    add_facts(&t2, tf2);
    box_anchors(&b, "A", 0, 0, 1, 1);
    box_anchors(&b, "B", 2, 0, 3, 1);
    box_anchors(&t, "S", 3, 1, 4, 2);
    box_anchors(&t, "D", 5, 1, 6, 2);
    box_anchors(&t2, "S", 3, 1, 4, 2);
    box_anchors(&t2, "D", 5, 1, 6, 2);
    box_anchors(&t2, "C", 0, 4, 1, 5);
    cdsr_library_entry_t e;
    char err[CDSR_LIBRARY_ERROR_MAX];
    assert_int_equal(cdsr_library_entry_from_case(&e, "armchair", &b, err, sizeof err), 0);
    cdsr_transfer_options_t o;
    cdsr_transfer_options_default(&o);
    o.fallbacks = false;
    o.orientations = false;
    cdsr_transfer_result_t *r = malloc(sizeof *r);
    assert_int_equal(cdsr_transfer_from_base(&e, &e.regions[0], &t, &o, r), CDSR_TRANSFER_NO_MAPPING);
    o.kinds = &kinds;
    assert_int_equal(cdsr_transfer_from_base(&e, &e.regions[0], &t, &o, r), CDSR_TRANSFER_OK);
    assert_int_equal(r->nascended, 1);
    assert_string_equal(r->segments[0].from, "(XMinYMostFn S)");
    assert_float_equal(cdsr_polygon_signed_area(&r->polygon), 0.5, 1e-9);
    assert_non_null(strstr(r->how, "S (Sofa) stands in for A (Armchair), both Seating"));
    assert_int_equal(cdsr_transfer_from_base(&e, &e.regions[0], &t2, &o, r), CDSR_TRANSFER_OK);
    assert_int_equal(r->nascended, 0);
    assert_string_equal(r->segments[0].from, "(XMinYMostFn C)");
    assert_string_equal(r->how, "");
    free(r);
    cdsr_library_entry_free(&e);
    cdsr_case_clear(&b);
    cdsr_case_clear(&t);
    cdsr_case_clear(&t2);
}

/* A failed base never wins the choice: a-chairs fails (Chair3 is known
 * only by its type, which the target lacks), b-desks transfers. With its
 * Desk3 placed and the target's desks typed, b-desks' region differs in
 * content from the taught one (the nearest desk is 1 away in the target,
 * sqrt(10) in the base: content > 0), so a huge content_weight makes its value
 * (1 - weight x content) negative; the failure, at 0, must still not be
 * picked, under any rule. */
static void test_failed_base_never_chosen(void **state)
{
    (void)state;
    cdsr_library_t lib;
    two_base_library(&lib);
    box_anchors(lib.entries[1]->room, "Desk3", 3, 4, 4, 5);
    cdsr_case_t target;
    fig3_target_case(&target, 3);
    cdsr_case_add_fact(&target, "(isa Desk11 Desk)", false, 0);
    cdsr_case_add_fact(&target, "(isa Desk12 Desk)", false, 0);
    cdsr_transfer_result_t *r = malloc(sizeof *r);
    cdsr_transfer_options_t o;
    cdsr_transfer_options_default(&o);
    assert_int_equal(cdsr_transfer_from_base(lib.entries[1], &lib.entries[1]->regions[0], &target, &o, r),
                     CDSR_TRANSFER_OK);
    assert_true(r->content > 0);
    assert_int_equal(cdsr_transfer_from_base(lib.entries[0], &lib.entries[0]->regions[0], &target, &o, r),
                     CDSR_TRANSFER_NO_MAPPING);
    assert_int_equal(r->status, CDSR_TRANSFER_NO_MAPPING);
    const cdsr_transfer_choice_t rules[] = {CDSR_TRANSFER_CHOOSE_BEST_SCORE, CDSR_TRANSFER_CHOOSE_CONSENSUS,
                                            CDSR_TRANSFER_CHOOSE_FIRST};
    for (int k = 0; k < 3; k++) {
        o.choice = rules[k];
        o.content_weight = 1e6;
        assert_int_equal(cdsr_transfer_find(&lib, &target, "FrontRegion", NULL, &o, r), CDSR_TRANSFER_OK);
        assert_string_equal(r->base_room, "b-desks");
        assert_int_equal(r->polygon.n, 4);
        assert_float_equal(cdsr_polygon_signed_area(&r->polygon), 1.0, 1e-9);
    }
    free(r);
    cdsr_case_clear(&target);
    cdsr_library_free(&lib);
}

/* A budget cut keeps each base's own trial: in library order b-desks,
 * then y-chairs, which shares the target's one directional fact exactly
 * (relevance 1, b-desks 1/2), so with a 1 us budget y-chairs is the only
 * base tried; it fails (Chair3 is known only by its type), and the answer
 * says so in y-chairs' own words. */
static void test_budget_keeps_each_base_trial(void **state)
{
    (void)state;
    cdsr_library_t lib;
    cdsr_library_init(&lib);
    strcpy(lib.dir, "(in memory)");
    cdsr_library_entry_t *b = calloc(1, sizeof *b), *y = calloc(1, sizeof *y);
    gap_entry(b, "b-desks");
    cdsr_case_t c;
    cdsr_case_init(&c);
    strcpy(c.room, "RoomY");
    const char *facts[] = {"(isa Chair3 Chair)", "(xMinusYZero Chair1 Chair2)", "(regionType RY FrontRegion)",
                           "(boundarySegment RY (XMinYMostFn Chair3) (XMaxYMostFn Chair2))",
                           "(boundarySegment RY (XMaxYMostFn Chair2) (XMaxYFewestFn Chair3))", NULL};
    add_facts(&c, facts);
    box_anchors(&c, "Chair1", 0, 0, 1, 1);
    box_anchors(&c, "Chair2", 2, 0, 3, 1);
    box_anchors(&c, "Chair3", 4, 0, 5, 1);
    char err[CDSR_LIBRARY_ERROR_MAX];
    assert_int_equal(cdsr_library_entry_from_case(y, "y-chairs", &c, err, sizeof err), 0);
    cdsr_case_clear(&c);
    lib.entries = calloc(2, sizeof *lib.entries);
    lib.entries[0] = b;
    lib.entries[1] = y;
    lib.nentries = 2;
    cdsr_case_t target;
    fig3_target_case(&target, 3);
    cdsr_transfer_options_t o;
    cdsr_transfer_options_default(&o);
    o.budget_us = 1;
    o.fallbacks = false; /* y-chairs must fail for the search to time out with nothing */
    cdsr_transfer_result_t *r = malloc(sizeof *r);
    assert_int_equal(cdsr_transfer_find(&lib, &target, "FrontRegion", NULL, &o, r), CDSR_TRANSFER_TIMED_OUT);
    assert_int_equal(r->bases_tried, 1);
    assert_non_null(strstr(r->message, "y-chairs"));
    assert_null(strstr(r->message, "b-desks"));
    assert_int_equal(r->polygon.n, 0);
    free(r);
    cdsr_case_clear(&target);
    cdsr_library_free(&lib);
}

/* The guard covers every typed entity, not only the anchors: the base's
 * chain chair A - desk D - desk row R matches the target's chair X1 -
 * desk row Q - desk E better than the pair chair X2 - desk E2, but only
 * by pairing D with the row Q (the type symbols Desk <-> DeskRow); with
 * the guard the region on A lands on X2, whose desk is a desk. */
static void test_type_guard_every_entity(void **state)
{
    (void)state;
    cdsr_case_t b, t;
    cdsr_case_init(&b);
    cdsr_case_init(&t);
    const char *bf[] = {"(isa A Chair)", "(isa D Desk)", "(isa R DeskRow)", "(near A D)", "(near D R)",
                        "(regionType R1 FrontRegion)", "(boundarySegment R1 (XMinYMostFn A) (XMaxYMostFn A))",
                        "(boundarySegment R1 (XMaxYMostFn A) (XMaxYFewestFn A))", NULL};
    const char *tf[] = {"(isa X1 Chair)", "(isa Q DeskRow)", "(isa E Desk)", "(near X1 Q)", "(near Q E)",
                        "(isa X2 Chair)", "(isa E2 Desk)", "(near X2 E2)", NULL};
    add_facts(&b, bf);
    add_facts(&t, tf);
    box_anchors(&b, "A", 0, 0, 1, 1);
    box_anchors(&t, "X1", 3, 1, 4, 2);
    box_anchors(&t, "X2", 6, 1, 7, 2);
    cdsr_library_entry_t e;
    char err[CDSR_LIBRARY_ERROR_MAX];
    assert_int_equal(cdsr_library_entry_from_case(&e, "rows", &b, err, sizeof err), 0);
    cdsr_transfer_options_t o;
    cdsr_transfer_options_default(&o);
    o.orientations = false;
    cdsr_transfer_result_t *r = malloc(sizeof *r);
    assert_int_equal(cdsr_transfer_from_base(&e, &e.regions[0], &t, &o, r), CDSR_TRANSFER_OK);
    assert_string_equal(r->segments[0].from, "(XMinYMostFn X2)");
    /* A target of more types than SME's sorts have bits: the guard falls
     * back to a list of excluded pairs, with the same answer. */
    cdsr_case_t many;
    cdsr_case_init(&many);
    add_facts(&many, tf);
    box_anchors(&many, "X1", 3, 1, 4, 2);
    box_anchors(&many, "X2", 6, 1, 7, 2);
    for (int k = 0; k < 70; k++) {
        char f[64];
        snprintf(f, sizeof f, "(isa Thing%d Kind%d)", k, k);
        assert_int_equal(cdsr_case_add_fact(&many, f, false, 0), 0);
    }
    assert_int_equal(cdsr_transfer_from_base(&e, &e.regions[0], &many, &o, r), CDSR_TRANSFER_OK);
    assert_string_equal(r->segments[0].from, "(XMinYMostFn X2)");
    cdsr_case_clear(&many);
    o.type_guard = false;
    assert_int_equal(cdsr_transfer_from_base(&e, &e.regions[0], &t, &o, r), CDSR_TRANSFER_OK);
    assert_string_equal(r->segments[0].from, "(XMinYMostFn X1)");
    free(r);
    cdsr_library_entry_free(&e);
    cdsr_case_clear(&b);
    cdsr_case_clear(&t);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_figure3_inference),
        cmocka_unit_test(test_figure3_transfer_single_segment),
        cmocka_unit_test(test_figure3_closed_region),
        cmocka_unit_test(test_fallback_carries_derived_anchors),
        cmocka_unit_test(test_foreign_content_judges_groups_by_members),
        cmocka_unit_test(test_fallback_to_next_base),
        cmocka_unit_test(test_choice_by_score),
        cmocka_unit_test(test_error_statuses),
        cmocka_unit_test(test_cache),
        cmocka_unit_test(test_result_packed),
        cmocka_unit_test(test_cache_one_match_per_room),
        cmocka_unit_test(test_teachings_share_the_matches),
        cmocka_unit_test(test_region_the_shared_mappings_leave_out),
        cmocka_unit_test(test_second_teaching_falls_back),
        cmocka_unit_test(test_cache_budget),
        cmocka_unit_test(test_sleeping_rooms_answer_the_same),
        cmocka_unit_test(test_type_guard),
        cmocka_unit_test(test_kinds),
        cmocka_unit_test(test_failed_base_never_chosen),
        cmocka_unit_test(test_budget_keeps_each_base_trial),
        cmocka_unit_test(test_type_guard_every_entity),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
