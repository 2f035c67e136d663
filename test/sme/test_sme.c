/* Unit tests of the Structure-Mapping Engine (services/sme): known answers
 * from the SME papers and the cdsr paper, pragmatic constraints, strengths,
 * malformed cases. */
#include <dirent.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "services/sme/engine/sme.h"
#include "services/sme/engine/sme_internal.h" /* the case's kept signature */

static cdsr_sme_case_t *parse(const char *text)
{
    cdsr_sme_case_t *c = NULL;
    char err[CDSR_SME_ERROR_MAX] = "";
    int rc = cdsr_sme_case_parse(text, "t.case", NULL, &c, err);
    if (rc != 0)
        fail_msg("parse failed: %s", err);
    return c;
}

static cdsr_sme_result_t *match(const cdsr_sme_case_t *b, const cdsr_sme_case_t *t, const cdsr_sme_options_t *o)
{
    cdsr_sme_result_t *r = NULL;
    char err[CDSR_SME_ERROR_MAX] = "";
    int rc = cdsr_sme_match(b, t, o, &r, err);
    if (rc != 0)
        fail_msg("match failed: %s", err);
    return r;
}

static int find_inference(const cdsr_sme_mapping_t *m, const char *text)
{
    for (int i = 0; i < cdsr_sme_mapping_ninferences(m); i++)
        if (strcmp(cdsr_sme_mapping_inference(m, i)->text, text) == 0)
            return i;
    return -1;
}

static int expect_error(const char *text, const cdsr_sme_vocab_t *v, char *err)
{
    cdsr_sme_case_t *c = NULL;
    err[0] = '\0';
    int rc = cdsr_sme_case_parse(text, "t.case", v, &c, err);
    assert_null(c);
    return rc;
}

/* A classroom case like ../shared/bench-cases: rows x cols desks with all
 * eight directional relations between neighbours, a group, a room. */
static char *classroom(int rows, int cols, const char *desk, const char *group, const char *room, bool base)
{
    static const struct { int dx, dy; const char *name; } dirs[8] = {
        {0, 1, "xZeroYPlus"},    {1, 1, "xPlusYPlus"},     {1, 0, "xPlusYZero"},   {1, -1, "xPlusYMinus"},
        {0, -1, "xZeroYMinus"}, {-1, -1, "xMinusYMinus"}, {-1, 0, "xMinusYZero"}, {-1, 1, "xMinusYPlus"}};
    size_t cap = 1 << 16, n = 0;
    char *s = malloc(cap);
#define OUT(...) (n += (size_t)snprintf(s + n, cap - n, __VA_ARGS__))
    for (int i = 1; i <= rows * cols; i++)
        OUT("(isa %s%d Desk)\n", desk, i);
    for (int i = 1; i <= rows * cols; i++)
        OUT("(groupMember %s %s%d)\n", group, desk, i);
    OUT("(isa %s DeskGroup)\n(isa %s Room)\n", group, room);
    for (int r = 0; r < rows; r++)
        for (int c = 0; c < cols; c++)
            for (int d = 0; d < 8; d++) {
                int r2 = r + dirs[d].dy, c2 = c + dirs[d].dx;
                if (r2 >= 0 && r2 < rows && c2 >= 0 && c2 < cols)
                    OUT("(%s %s%d %s%d)\n", dirs[d].name, desk, r * cols + c + 1, desk, r2 * cols + c2 + 1);
            }
    if (base) {
        OUT("(regionType CDSR9 FrontRegion)\n");
        OUT("(boundarySegment CDSR9 (YMaxXFewestFn %s) (YMinXFewestFn %s))\n", room, room);
        OUT("(boundarySegment CDSR9 (YMinXFewestFn %s) (YMinXFewestFn %s))\n", room, group);
        OUT("(boundarySegment CDSR9 (YMinXFewestFn %s) (YMaxXFewestFn %s))\n", group, group);
        OUT("(boundarySegment CDSR9 (YMaxXFewestFn %s) (YMaxXFewestFn %s))\n", group, room);
    } else {
        OUT("(regionType CDSR2 FrontRegion)\n");
    }
#undef OUT
    return s;
}

/* n facts, all binary and mapped, SME v4 defaults, strengths off:
 * each contributes 0.0005 (its own MH) + 2 x 8 x 0.0005 (trickled to its two
 * argument MHs) = 0.0085; 37 target facts: 0.3145. */
static void test_score_formula_classroom(void **state)
{
    (void)state;
    char *bt = classroom(2, 4, "Desk", "Group1", "Room3", true), *tt = classroom(2, 3, "TDesk", "Group2", "Room7", false);
    cdsr_sme_case_t *b = parse(bt), *t = parse(tt);
    assert_int_equal(cdsr_sme_case_nfacts(t), 37);
    cdsr_sme_options_t o;
    cdsr_sme_options_default(&o);
    o.use_strengths = false;
    cdsr_sme_result_t *r = match(b, t, &o);
    assert_true(cdsr_sme_result_nmappings(r) >= 1);
    const cdsr_sme_mapping_t *m = cdsr_sme_result_mapping(r, 0);
    assert_float_equal(cdsr_sme_mapping_score(m), 37 * 0.0005 * 17, 1e-12);
    assert_float_equal(cdsr_sme_mapping_score(m), 0.3145, 1e-12);
    assert_int_equal(cdsr_sme_mapping_ntarget_facts(m), 37);
    /* the room and group anchors come over: four boundarySegment inferences */
    assert_true(find_inference(m, "(boundarySegment CDSR2 (YMaxXFewestFn Room7) (YMinXFewestFn Room7))") >= 0);
    assert_true(find_inference(m, "(boundarySegment CDSR2 (YMinXFewestFn Group2) (YMaxXFewestFn Group2))") >= 0);
    assert_string_equal(cdsr_sme_mapping_target_of(m, "Group1"), "Group2");
    assert_string_equal(cdsr_sme_mapping_target_of(m, "Room3"), "Room7");
    assert_string_equal(cdsr_sme_mapping_base_of(m, "CDSR2"), "CDSR9");
    cdsr_sme_result_free(r);
    cdsr_sme_case_free(b);
    cdsr_sme_case_free(t);
    free(bt);
    free(tt);
}

/* A compacted case holds less and matches as before: the 8-desk score
 * and its inferences; a fact added after still goes in. */
static void test_compact_matches_the_same(void **state)
{
    (void)state;
    char *bt = classroom(2, 4, "Desk", "Group1", "Room3", true), *tt = classroom(2, 3, "TDesk", "Group2", "Room7", false);
    cdsr_sme_case_t *b = parse(bt), *t = parse(tt);
    size_t before = cdsr_sme_case_bytes(b);
    cdsr_sme_case_compact(b);
    cdsr_sme_case_compact(t);
    size_t after = cdsr_sme_case_bytes(b);
    assert_true(after < before);
    /* Exact lengths: nothing left to cut. */
    cdsr_sme_case_compact(b);
    assert_int_equal(cdsr_sme_case_bytes(b), after);
    cdsr_sme_options_t o;
    cdsr_sme_options_default(&o);
    o.use_strengths = false;
    cdsr_sme_result_t *r = match(b, t, &o);
    const cdsr_sme_mapping_t *m = cdsr_sme_result_mapping(r, 0);
    assert_float_equal(cdsr_sme_mapping_score(m), 0.3145, 1e-12);
    assert_int_equal(cdsr_sme_mapping_ntarget_facts(m), 37);
    assert_true(find_inference(m, "(boundarySegment CDSR2 (YMaxXFewestFn Room7) (YMinXFewestFn Room7))") >= 0);
    cdsr_sme_result_free(r);
    char err[CDSR_SME_ERROR_MAX] = "";
    int n = cdsr_sme_case_nfacts(t);
    assert_int_equal(cdsr_sme_case_add_fact(t, "(isa TDesk9 Desk)", 1.0, NULL, 0, err), 0);
    assert_int_equal(cdsr_sme_case_nfacts(t), n + 1);
    assert_true(cdsr_sme_case_bytes(t) > 0);
    cdsr_sme_case_free(b);
    cdsr_sme_case_free(t);
    free(bt);
    free(tt);
}

/* The same at 20 desks (4x5 base, 3x5 target: 109 facts, 0.9265), and a
 * larger pair where SME v4's greedy merge is partial but ours is complete
 * (5x8 base, 5x6 target: 241 facts, 2.0485). */
static void test_score_formula_larger(void **state)
{
    (void)state;
    struct { int br, bc, tr, tc, facts; } sizes[] = {{4, 5, 3, 5, 109}, {5, 8, 5, 6, 241}};
    for (int i = 0; i < 2; i++) {
        char *bt = classroom(sizes[i].br, sizes[i].bc, "Desk", "Group1", "Room3", true);
        char *tt = classroom(sizes[i].tr, sizes[i].tc, "TDesk", "Group2", "Room7", false);
        cdsr_sme_case_t *b = parse(bt), *t = parse(tt);
        assert_int_equal(cdsr_sme_case_nfacts(t), sizes[i].facts);
        cdsr_sme_result_t *r = match(b, t, NULL); /* no strengths in the case: same with them on */
        const cdsr_sme_mapping_t *m = cdsr_sme_result_mapping(r, 0);
        assert_non_null(m);
        assert_float_equal(cdsr_sme_mapping_score(m), sizes[i].facts * 0.0085, 1e-9);
        assert_int_equal(cdsr_sme_mapping_ntarget_facts(m), sizes[i].facts);
        cdsr_sme_result_free(r);
        cdsr_sme_case_free(b);
        cdsr_sme_case_free(t);
        free(bt);
        free(tt);
    }
}

/* Arity enters the formula: a unary and a ternary fact, 0.0005 x (1 + 8)
 * + 0.0005 x (1 + 24) = 0.017. */
static void test_score_formula_arity(void **state)
{
    (void)state;
    cdsr_sme_case_t *b = parse("(p a)\n(q a b c)\n"), *t = parse("(p x)\n(q x y z)\n");
    cdsr_sme_result_t *r = match(b, t, NULL);
    assert_int_equal(cdsr_sme_result_nmappings(r), 1);
    const cdsr_sme_mapping_t *m = cdsr_sme_result_mapping(r, 0);
    assert_float_equal(cdsr_sme_mapping_score(m), 0.017, 1e-12);
    assert_int_equal(cdsr_sme_mapping_ncorrespondences(m), 5);
    /* a's MH gets trickle-down from both parents: 8 x (0.0005 + 0.0005) */
    bool seen = false;
    for (int i = 0; i < cdsr_sme_mapping_ncorrespondences(m); i++) {
        const cdsr_sme_corr_t *c = cdsr_sme_mapping_correspondence(m, i);
        if (strcmp(c->base, "a") == 0) {
            assert_string_equal(c->target, "x");
            assert_true(c->is_entity);
            assert_float_equal(c->score, 0.008, 1e-12);
            seen = true;
        }
    }
    assert_true(seen);
    cdsr_sme_result_free(r);
    cdsr_sme_case_free(b);
    cdsr_sme_case_free(t);
}

/* The cdsr paper's Figure 3: six base expressions, three target ones. */
static const char *FIG3_BASE = "(group Desk1 Desk2)\n"
                               "(xMinusYZero Desk1 Desk2)\n"
                               "(xMinusYZero Desk3 Desk4)\n"
                               "(regionType CDSR1 FrontRegion)\n"
                               "(boundarySegment CDSR1 (XMaxYMostFn Desk1) (XMinYMostFn Desk2))\n"
                               "(touches Desk3 Desk4)\n";
static const char *FIG3_TARGET = "(group Desk11 Desk12)\n"
                                 "(xMinusYZero Desk11 Desk12)\n"
                                 "(regionType CDSR2 FrontRegion)\n";

static void test_paper_figure3(void **state)
{
    (void)state;
    cdsr_sme_case_t *b = parse(FIG3_BASE), *t = parse(FIG3_TARGET);
    cdsr_sme_result_t *r = match(b, t, NULL);
    /* the mapping of the other xMinusYZero (with regionType) scores 2/3 of
     * the best, below the 0.8 cut-off */
    assert_int_equal(cdsr_sme_result_nmappings(r), 1);
    const cdsr_sme_mapping_t *m = cdsr_sme_result_mapping(r, 0);
    assert_string_equal(cdsr_sme_mapping_target_of(m, "Desk1"), "Desk11");
    assert_string_equal(cdsr_sme_mapping_target_of(m, "Desk2"), "Desk12");
    assert_string_equal(cdsr_sme_mapping_target_of(m, "CDSR1"), "CDSR2");
    assert_string_equal(cdsr_sme_mapping_target_of(m, "(xMinusYZero Desk1 Desk2)"), "(xMinusYZero Desk11 Desk12)");
    assert_null(cdsr_sme_mapping_target_of(m, "Desk3"));
    assert_null(cdsr_sme_mapping_target_of(m, "(xMinusYZero Desk3 Desk4)"));
    assert_int_equal(cdsr_sme_mapping_ntarget_facts(m), 3);
    assert_float_equal(cdsr_sme_mapping_score(m), 3 * 0.0085, 1e-12);
    /* exactly one inference; none for the entirely unmapped expressions */
    assert_int_equal(cdsr_sme_mapping_ninferences(m), 1);
    const cdsr_sme_inference_t *inf = cdsr_sme_mapping_inference(m, 0);
    assert_string_equal(inf->text, "(boundarySegment CDSR2 (XMaxYMostFn Desk11) (XMinYMostFn Desk12))");
    assert_string_equal(inf->base_text, "(boundarySegment CDSR1 (XMaxYMostFn Desk1) (XMinYMostFn Desk2))");
    assert_int_equal(inf->nskolems, 0);
    const cdsr_sme_term_t *e = inf->expr;
    assert_int_equal(e->kind, CDSR_SME_TERM_EXPR);
    assert_int_equal(e->nargs, 3);
    assert_int_equal(e->args[1].kind, CDSR_SME_TERM_EXPR);
    assert_string_equal(e->args[1].name, "XMaxYMostFn");
    assert_int_equal(e->args[1].args[0].kind, CDSR_SME_TERM_ENTITY);
    assert_string_equal(e->args[1].args[0].name, "Desk11");
    cdsr_sme_result_free(r);
    /* with no cut-off the second mapping appears, scored 2/3 of the first */
    cdsr_sme_options_t o;
    cdsr_sme_options_default(&o);
    o.cutoff = 0;
    r = match(b, t, &o);
    assert_int_equal(cdsr_sme_result_nmappings(r), 2);
    m = cdsr_sme_result_mapping(r, 1);
    assert_float_equal(cdsr_sme_mapping_score(m), 2 * 0.0085, 1e-12);
    assert_string_equal(cdsr_sme_mapping_target_of(m, "Desk3"), "Desk11");
    cdsr_sme_result_free(r);
    cdsr_sme_case_free(b);
    cdsr_sme_case_free(t);
}

/* Figure 3 again, keeping only the entity correspondences (what a transfer
 * reads): the same mapping, score and inference; its four entity pairs
 * (the desks, the regions, and FrontRegion, an argument of regionType)
 * kept, and its three fact pairs counted but not kept. */
static void test_entities_only(void **state)
{
    (void)state;
    cdsr_sme_case_t *b = parse(FIG3_BASE), *t = parse(FIG3_TARGET);
    cdsr_sme_options_t o;
    cdsr_sme_options_default(&o);
    cdsr_sme_result_t *full = match(b, t, &o);
    o.entities_only = true;
    cdsr_sme_result_t *r = match(b, t, &o);
    const cdsr_sme_mapping_t *mf = cdsr_sme_result_mapping(full, 0), *m = cdsr_sme_result_mapping(r, 0);
    assert_int_equal(cdsr_sme_result_nmappings(r), cdsr_sme_result_nmappings(full));
    assert_int_equal(cdsr_sme_mapping_ncorrespondences(mf), 7);
    assert_int_equal(cdsr_sme_mapping_nmapped(mf), 7);
    assert_int_equal(cdsr_sme_mapping_nmapped(m), 7);
    assert_int_equal(cdsr_sme_mapping_ncorrespondences(m), 4);
    for (int i = 0; i < 4; i++) {
        const cdsr_sme_corr_t *c = cdsr_sme_mapping_correspondence(m, i), *cf = cdsr_sme_mapping_correspondence(mf, 3 + i);
        assert_true(c->is_entity);
        assert_string_equal(c->base, cf->base);
        assert_string_equal(c->target, cf->target);
        assert_float_equal(c->score, cf->score, 0);
    }
    assert_string_equal(cdsr_sme_mapping_target_of(m, "Desk1"), "Desk11");
    assert_string_equal(cdsr_sme_mapping_target_of(m, "FrontRegion"), "FrontRegion");
    assert_null(cdsr_sme_mapping_target_of(m, "(xMinusYZero Desk1 Desk2)"));
    assert_float_equal(cdsr_sme_mapping_score(m), 3 * 0.0085, 1e-12);
    assert_int_equal(cdsr_sme_mapping_ntarget_facts(m), 3);
    assert_int_equal(cdsr_sme_mapping_ninferences(m), 1);
    assert_string_equal(cdsr_sme_mapping_inference(m, 0)->text,
                        "(boundarySegment CDSR2 (XMaxYMostFn Desk11) (XMinYMostFn Desk12))");
    cdsr_sme_result_free(r);
    cdsr_sme_result_free(full);
    cdsr_sme_case_free(b);
    cdsr_sme_case_free(t);
}

static const char *WATER = ";@function pressure 1\n;@function diameter 1\n"
                           ";@attribute clear\n;@attribute liquid\n;@attribute flat-top\n"
                           "(cause (greater (pressure beaker) (pressure vial)) (flow beaker vial water pipe))\n"
                           "(greater (diameter beaker) (diameter vial))\n"
                           "(clear beaker)\n(liquid water)\n(flat-top water)\n";
static const char *HEAT = ";@function temperature 1\n;@attribute liquid\n;@attribute flat-top\n"
                          "(greater (temperature coffee) (temperature ice-cube))\n"
                          "(flow coffee ice-cube heat bar)\n"
                          "(liquid coffee)\n(flat-top coffee)\n";

static void check_water_heat(const cdsr_sme_mapping_t *m)
{
    assert_string_equal(cdsr_sme_mapping_target_of(m, "beaker"), "coffee");
    assert_string_equal(cdsr_sme_mapping_target_of(m, "vial"), "ice-cube");
    assert_string_equal(cdsr_sme_mapping_target_of(m, "water"), "heat");
    assert_string_equal(cdsr_sme_mapping_target_of(m, "pipe"), "bar");
    /* pressure, not diameter, aligns with temperature: it is the one in the
     * causal structure */
    assert_string_equal(cdsr_sme_mapping_target_of(m, "(pressure beaker)"), "(temperature coffee)");
    assert_null(cdsr_sme_mapping_target_of(m, "(diameter beaker)"));
    int i = find_inference(m, "(cause (greater (temperature coffee) (temperature ice-cube)) (flow coffee ice-cube heat bar))");
    assert_true(i >= 0);
    assert_int_equal(cdsr_sme_mapping_inference(m, i)->nskolems, 0);
}

/* Falkenhainer, Forbus & Gentner 1989: water flow -> heat flow. The
 * temperature difference is inferred to cause the heat flow. */
static void test_water_heat(void **state)
{
    (void)state;
    cdsr_sme_case_t *b = parse(WATER), *t = parse(HEAT);
    cdsr_sme_options_t o;
    cdsr_sme_options_default(&o);
    o.match_attributes = false; /* SME's analogy rules */
    cdsr_sme_result_t *r = match(b, t, &o);
    assert_true(cdsr_sme_result_nmappings(r) >= 1);
    const cdsr_sme_mapping_t *m = cdsr_sme_result_mapping(r, 0);
    check_water_heat(m);
    /* flow (4 args) + greater with two function MHs:
     * flow 0.0005 + 4 x 0.004; greater 0.0005, fn MHs 0.0002 + 0.004 each,
     * entity MHs under them 8 x 0.0042 each; beaker and vial also get 0.004 from flow */
    double expect = (0.0005 + 4 * 0.004) + (0.0005 + 2 * 0.0042 + 2 * 8 * 0.0042);
    assert_float_equal(cdsr_sme_mapping_score(m), expect, 1e-12);
    cdsr_sme_result_free(r);
    /* literal similarity (attributes match): the liquid/flat-top overlap maps
     * water to coffee in a weaker mapping; the analogy still wins */
    r = match(b, t, NULL);
    check_water_heat(cdsr_sme_result_mapping(r, 0));
    cdsr_sme_result_free(r);
    cdsr_sme_case_free(b);
    /* the diameter fact first: pressure still wins, by the causal structure
     * above it, not by the order of the facts */
    b = parse(";@function pressure 1\n;@function diameter 1\n"
              "(greater (diameter beaker) (diameter vial))\n"
              "(cause (greater (pressure beaker) (pressure vial)) (flow beaker vial water pipe))\n");
    r = match(b, t, &o);
    check_water_heat(cdsr_sme_result_mapping(r, 0));
    cdsr_sme_result_free(r);
    cdsr_sme_case_free(b);
    cdsr_sme_case_free(t);
}

/* Falkenhainer, Forbus & Gentner 1989: solar system -> Rutherford atom. The
 * attraction (with the mass difference) is inferred to cause the revolution. */
static void test_solar_rutherford(void **state)
{
    (void)state;
    cdsr_sme_case_t *b = parse(";@function mass 1\n;@function temperature 1\n;@function gravity 2\n"
                               "(cause (and (greater (mass sun) (mass planet)) (attracts sun planet)) (revolve-around planet sun))\n"
                               "(greater (temperature sun) (temperature planet))\n"
                               "(cause (gravity (mass sun) (mass planet)) (attracts sun planet))\n");
    cdsr_sme_case_t *t = parse(";@function mass 1\n;@function charge 1\n"
                               "(greater (mass nucleus) (mass electron))\n"
                               "(attracts nucleus electron)\n"
                               "(revolve-around electron nucleus)\n"
                               "(cause (opposite-sign (charge nucleus) (charge electron)) (attracts nucleus electron))\n");
    cdsr_sme_result_t *r = match(b, t, NULL);
    const cdsr_sme_mapping_t *m = cdsr_sme_result_mapping(r, 0);
    assert_non_null(m);
    assert_string_equal(cdsr_sme_mapping_target_of(m, "sun"), "nucleus");
    assert_string_equal(cdsr_sme_mapping_target_of(m, "planet"), "electron");
    assert_string_equal(cdsr_sme_mapping_target_of(m, "(attracts sun planet)"), "(attracts nucleus electron)");
    assert_string_equal(cdsr_sme_mapping_target_of(m, "(greater (mass sun) (mass planet))"),
                        "(greater (mass nucleus) (mass electron))");
    assert_int_equal(cdsr_sme_mapping_ntarget_facts(m), 3);
    assert_true(find_inference(m, "(cause (and (greater (mass nucleus) (mass electron)) (attracts nucleus electron)) "
                                  "(revolve-around electron nucleus))") >= 0);
    assert_true(find_inference(m, "(cause (gravity (mass nucleus) (mass electron)) (attracts nucleus electron))") >= 0);
    assert_true(find_inference(m, "(greater (temperature nucleus) (temperature electron))") >= 0);
    cdsr_sme_result_free(r);
    cdsr_sme_case_free(b);
    cdsr_sme_case_free(t);
}

/* A base built so that the best mapping uses B, and a constraint forces A. */
static const char *PRAG_BASE = "(on A X)\n(on B Y)\n(red B)\n(big Y)\n";
static const char *PRAG_TARGET = "(on P Q)\n(red P)\n(big Q)\n";

static void test_pragmatic_must_map(void **state)
{
    (void)state;
    cdsr_sme_case_t *b = parse(PRAG_BASE), *t = parse(PRAG_TARGET);
    cdsr_sme_result_t *r = match(b, t, NULL);
    assert_int_equal(cdsr_sme_result_nmappings(r), 1);
    const cdsr_sme_mapping_t *m = cdsr_sme_result_mapping(r, 0);
    assert_string_equal(cdsr_sme_mapping_target_of(m, "B"), "P");
    assert_float_equal(cdsr_sme_mapping_score(m), 0.0085 + 2 * 0.0045, 1e-12);
    cdsr_sme_result_free(r);

    cdsr_sme_options_t o;
    cdsr_sme_options_default(&o);
    const char *must[] = {"A"};
    o.must_map = must;
    o.nmust_map = 1;
    r = match(b, t, &o);
    assert_int_equal(cdsr_sme_result_nmappings(r), 1);
    m = cdsr_sme_result_mapping(r, 0);
    assert_string_equal(cdsr_sme_mapping_target_of(m, "A"), "P");
    assert_string_equal(cdsr_sme_mapping_target_of(m, "X"), "Q");
    assert_null(cdsr_sme_mapping_target_of(m, "B"));
    assert_float_equal(cdsr_sme_mapping_score(m), 0.0085, 1e-12);
    /* B's facts touch nothing mapped: no inferences */
    assert_int_equal(cdsr_sme_mapping_ninferences(m), 0);
    cdsr_sme_result_free(r);

    /* the same through a required correspondence */
    cdsr_sme_options_default(&o);
    cdsr_sme_pair_t req = {"A", "P"};
    o.required = &req;
    o.nrequired = 1;
    r = match(b, t, &o);
    assert_int_equal(cdsr_sme_result_nmappings(r), 1);
    assert_string_equal(cdsr_sme_mapping_target_of(cdsr_sme_result_mapping(r, 0), "A"), "P");
    cdsr_sme_result_free(r);

    /* a must-map entity that cannot map: no mapping at all */
    cdsr_sme_case_t *b2 = parse("(on A X)\n(under Z A)\n");
    cdsr_sme_options_default(&o);
    const char *must2[] = {"Z"};
    o.must_map = must2;
    o.nmust_map = 1;
    r = match(b2, t, &o);
    assert_int_equal(cdsr_sme_result_nmappings(r), 0);
    cdsr_sme_result_free(r);
    cdsr_sme_case_free(b2);
    cdsr_sme_case_free(b);
    cdsr_sme_case_free(t);
}

static void test_pragmatic_excluded(void **state)
{
    (void)state;
    cdsr_sme_case_t *b = parse(PRAG_BASE), *t = parse(PRAG_TARGET);
    cdsr_sme_options_t o;
    cdsr_sme_options_default(&o);
    o.cutoff = 0;
    cdsr_sme_result_t *r = match(b, t, &o);
    assert_int_equal(cdsr_sme_result_nmappings(r), 2);
    assert_string_equal(cdsr_sme_mapping_target_of(cdsr_sme_result_mapping(r, 0), "B"), "P");
    assert_string_equal(cdsr_sme_mapping_target_of(cdsr_sme_result_mapping(r, 1), "A"), "P");
    cdsr_sme_result_free(r);
    cdsr_sme_pair_t exc = {"B", "P"};
    o.excluded = &exc;
    o.nexcluded = 1;
    r = match(b, t, &o);
    /* the B mapping is gone; (big Y)<->(big Q) alone is a mapping now */
    for (int i = 0; i < cdsr_sme_result_nmappings(r); i++)
        assert_null(cdsr_sme_mapping_target_of(cdsr_sme_result_mapping(r, i), "B"));
    assert_string_equal(cdsr_sme_mapping_target_of(cdsr_sme_result_mapping(r, 0), "A"), "P");
    cdsr_sme_result_free(r);
    /* an excluded expression correspondence */
    cdsr_sme_pair_t exc2 = {"(on B Y)", "(on P Q)"};
    o.excluded = &exc2;
    r = match(b, t, &o);
    for (int i = 0; i < cdsr_sme_result_nmappings(r); i++)
        assert_null(cdsr_sme_mapping_target_of(cdsr_sme_result_mapping(r, i), "(on B Y)"));
    cdsr_sme_result_free(r);
    /* both at once, each given twenty times (a set, not a list: the type
     * guard's exclusions repeat): the B mapping is gone as above */
    cdsr_sme_pair_t many[40];
    for (int i = 0; i < 40; i++)
        many[i] = i % 2 ? exc2 : exc;
    o.excluded = many;
    o.nexcluded = 40;
    r = match(b, t, &o);
    assert_true(cdsr_sme_result_nmappings(r) > 0);
    for (int i = 0; i < cdsr_sme_result_nmappings(r); i++) {
        assert_null(cdsr_sme_mapping_target_of(cdsr_sme_result_mapping(r, i), "B"));
        assert_null(cdsr_sme_mapping_target_of(cdsr_sme_result_mapping(r, i), "(on B Y)"));
    }
    assert_string_equal(cdsr_sme_mapping_target_of(cdsr_sme_result_mapping(r, 0), "A"), "P");
    cdsr_sme_result_free(r);
    cdsr_sme_case_free(b);
    cdsr_sme_case_free(t);
}

/* Sorts: the same constraint as excluding (B, P), given as classes of
 * entities, and a name no case has is refused with the name. */
static void test_pragmatic_sorts(void **state)
{
    (void)state;
    cdsr_sme_case_t *b = parse(PRAG_BASE), *t = parse(PRAG_TARGET);
    cdsr_sme_options_t o;
    cdsr_sme_options_default(&o);
    o.cutoff = 0;
    /* B is of sort 1, P of sort 2: never paired; the others unlisted: any */
    cdsr_sme_sorts_t bs[] = {{"B", 1}}, ts[] = {{"P", 2}};
    o.base_sorts = bs;
    o.nbase_sorts = 1;
    o.target_sorts = ts;
    o.ntarget_sorts = 1;
    cdsr_sme_result_t *r = match(b, t, &o);
    assert_true(cdsr_sme_result_nmappings(r) > 0);
    for (int i = 0; i < cdsr_sme_result_nmappings(r); i++)
        assert_null(cdsr_sme_mapping_target_of(cdsr_sme_result_mapping(r, i), "B"));
    assert_string_equal(cdsr_sme_mapping_target_of(cdsr_sme_result_mapping(r, 0), "A"), "P");
    cdsr_sme_result_free(r);
    /* sharing a bit, B may go to P again: the best mapping of no constraint */
    bs[0].sorts = 3;
    r = match(b, t, &o);
    assert_string_equal(cdsr_sme_mapping_target_of(cdsr_sme_result_mapping(r, 0), "B"), "P");
    cdsr_sme_result_free(r);
    /* A of a sort P lacks too: neither maps to P */
    cdsr_sme_sorts_t bs2[] = {{"B", 1}, {"A", 4}};
    o.base_sorts = bs2;
    o.nbase_sorts = 2;
    r = match(b, t, &o);
    for (int i = 0; i < cdsr_sme_result_nmappings(r); i++) {
        assert_null(cdsr_sme_mapping_target_of(cdsr_sme_result_mapping(r, i), "A"));
        assert_null(cdsr_sme_mapping_target_of(cdsr_sme_result_mapping(r, i), "B"));
    }
    cdsr_sme_result_free(r);
    cdsr_sme_sorts_t bad[] = {{"Nobody", 1}};
    o.base_sorts = bad;
    o.nbase_sorts = 1;
    char err[CDSR_SME_ERROR_MAX];
    cdsr_sme_result_t *none = NULL;
    assert_int_equal(cdsr_sme_match(b, t, &o, &none, err), CDSR_SME_ECONSTRAINT);
    assert_non_null(strstr(err, "Nobody"));
    /* a count without its array */
    o.base_sorts = NULL;
    assert_int_equal(cdsr_sme_match(b, t, &o, &none, err), CDSR_SME_EARG);
    cdsr_sme_case_free(b);
    cdsr_sme_case_free(t);
}

/* try_map: the merge seeds and fills for the items as must_map does, but
 * a mapping that leaves one out is still returned, and a name the base
 * lacks is no error. */
static void test_try_map(void **state)
{
    (void)state;
    cdsr_sme_case_t *b = parse(PRAG_BASE), *t = parse(PRAG_TARGET);
    cdsr_sme_options_t o;
    cdsr_sme_options_default(&o);
    o.cutoff = 0;
    const char *try[] = {"A", "Nowhere"};
    o.try_map = try;
    o.ntry_map = 2;
    cdsr_sme_result_t *r = match(b, t, &o);
    /* the best is still B -> P (must_map A keeps only the A mapping, 0.0085) */
    assert_int_equal(cdsr_sme_result_nmappings(r), 2);
    assert_string_equal(cdsr_sme_mapping_target_of(cdsr_sme_result_mapping(r, 0), "B"), "P");
    assert_float_equal(cdsr_sme_mapping_score(cdsr_sme_result_mapping(r, 0)), 0.0085 + 2 * 0.0045, 1e-12);
    assert_string_equal(cdsr_sme_mapping_target_of(cdsr_sme_result_mapping(r, 1), "A"), "P");
    assert_float_equal(cdsr_sme_mapping_score(cdsr_sme_result_mapping(r, 1)), 0.0085, 1e-12);
    cdsr_sme_result_free(r);
    /* an entity that cannot map: the mapping without it (must_map: none) */
    cdsr_sme_case_t *b2 = parse("(on A X)\n(under Z A)\n");
    const char *try2[] = {"Z"};
    o.try_map = try2;
    o.ntry_map = 1;
    r = match(b2, t, &o);
    assert_int_equal(cdsr_sme_result_nmappings(r), 1);
    assert_string_equal(cdsr_sme_mapping_target_of(cdsr_sme_result_mapping(r, 0), "A"), "P");
    assert_null(cdsr_sme_mapping_target_of(cdsr_sme_result_mapping(r, 0), "Z"));
    cdsr_sme_result_free(r);
    cdsr_sme_case_free(b2);
    cdsr_sme_case_free(b);
    cdsr_sme_case_free(t);
}

/* infer_only: the candidate inferences of one functor's facts only. */
static void test_infer_only(void **state)
{
    (void)state;
    cdsr_sme_case_t *b = parse("(on A X)\n(near A X)\n(red A)\n"), *t = parse("(on P Q)\n");
    static const struct {
        const char *only;
        int n;
        const char *first;
    } cases[] = {{NULL, 2, "(near P Q)"}, {"near", 1, "(near P Q)"}, {"red", 1, "(red P)"}, {"under", 0, NULL}};
    for (size_t c = 0; c < sizeof cases / sizeof *cases; c++) {
        cdsr_sme_options_t o;
        cdsr_sme_options_default(&o);
        o.infer_only = cases[c].only;
        cdsr_sme_result_t *r = match(b, t, &o);
        const cdsr_sme_mapping_t *m = cdsr_sme_result_mapping(r, 0);
        assert_non_null(m);
        assert_string_equal(cdsr_sme_mapping_target_of(m, "A"), "P");
        assert_int_equal(cdsr_sme_mapping_ninferences(m), cases[c].n);
        if (cases[c].first)
            assert_string_equal(cdsr_sme_mapping_inference(m, 0)->text, cases[c].first);
        cdsr_sme_result_free(r);
    }
    cdsr_sme_case_free(b);
    cdsr_sme_case_free(t);
}

/* A constraint naming an item missing from its case is an error. */
static void test_pragmatic_missing_item(void **state)
{
    (void)state;
    cdsr_sme_case_t *b = parse(PRAG_BASE), *t = parse(PRAG_TARGET);
    cdsr_sme_options_t o;
    cdsr_sme_options_default(&o);
    const char *must[] = {"Nowhere"};
    o.must_map = must;
    o.nmust_map = 1;
    cdsr_sme_result_t *r = NULL;
    char err[CDSR_SME_ERROR_MAX] = "";
    assert_int_equal(cdsr_sme_match(b, t, &o, &r, err), CDSR_SME_ECONSTRAINT);
    assert_null(r);
    assert_non_null(strstr(err, "Nowhere"));
    cdsr_sme_options_default(&o);
    cdsr_sme_pair_t exc = {"B", "Q2"};
    o.excluded = &exc;
    o.nexcluded = 1;
    assert_int_equal(cdsr_sme_match(b, t, &o, &r, err), CDSR_SME_ECONSTRAINT);
    assert_non_null(strstr(err, "Q2"));
    cdsr_sme_case_free(b);
    cdsr_sme_case_free(t);
}

/* Of two otherwise identical target facts, the one whose strength is closer
 * to the base fact's wins; the local score is scaled by 1 - |sb - st|. */
static void test_strengths(void **state)
{
    (void)state;
    cdsr_sme_case_t *b = parse("(xPlusYZero a b) 0.9\n");
    cdsr_sme_case_t *t = parse("(xPlusYZero x y) 0.3\n(xPlusYZero u v) 0.85\n");
    cdsr_sme_result_t *r = match(b, t, NULL);
    const cdsr_sme_mapping_t *m = cdsr_sme_result_mapping(r, 0);
    assert_string_equal(cdsr_sme_mapping_target_of(m, "a"), "u");
    assert_float_equal(cdsr_sme_mapping_score(m), 0.0005 * (1 - 0.05) * 17, 1e-12);
    cdsr_sme_result_free(r);
    /* reversed order in the file: the same winner */
    cdsr_sme_case_t *t2 = parse("(xPlusYZero u v) 0.85\n(xPlusYZero x y) 0.3\n");
    r = match(b, t2, NULL);
    assert_string_equal(cdsr_sme_mapping_target_of(cdsr_sme_result_mapping(r, 0), "a"), "u");
    cdsr_sme_result_free(r);
    /* strengths off: a tie, both scored alike */
    cdsr_sme_options_t o;
    cdsr_sme_options_default(&o);
    o.use_strengths = false;
    o.cutoff = 0;
    r = match(b, t, &o);
    assert_int_equal(cdsr_sme_result_nmappings(r), 2);
    assert_float_equal(cdsr_sme_mapping_score(cdsr_sme_result_mapping(r, 0)), 0.0085, 1e-12);
    assert_float_equal(cdsr_sme_mapping_score(cdsr_sme_result_mapping(r, 1)), 0.0085, 1e-12);
    cdsr_sme_result_free(r);
    cdsr_sme_case_free(b);
    cdsr_sme_case_free(t);
    cdsr_sme_case_free(t2);
}

/* Unmapped base entities in an inference are skolems. */
static void test_skolems(void **state)
{
    (void)state;
    cdsr_sme_case_t *b = parse("(r a b)\n(s b c)\n(t c d)\n"), *t = parse("(r x y)\n");
    cdsr_sme_result_t *r = match(b, t, NULL);
    const cdsr_sme_mapping_t *m = cdsr_sme_result_mapping(r, 0);
    /* (s b c) is grounded through b; (t c d) touches nothing mapped */
    assert_int_equal(cdsr_sme_mapping_ninferences(m), 1);
    const cdsr_sme_inference_t *inf = cdsr_sme_mapping_inference(m, 0);
    assert_string_equal(inf->text, "(s y (:skolem c))");
    assert_int_equal(inf->nskolems, 1);
    assert_int_equal(inf->expr->args[0].kind, CDSR_SME_TERM_ENTITY);
    assert_int_equal(inf->expr->args[1].kind, CDSR_SME_TERM_SKOLEM);
    assert_string_equal(inf->expr->args[1].base_name, "c");
    char buf[8];
    assert_int_equal(cdsr_sme_term_format(inf->expr, buf, sizeof buf), (int)strlen("(s y (:skolem c))"));
    assert_string_equal(buf, "(s y (:");
    cdsr_sme_result_free(r);
    cdsr_sme_case_free(b);
    cdsr_sme_case_free(t);
}

/* One-to-one inside an MH: (r a a) cannot map to (r x y). */
static void test_inconsistent_mh(void **state)
{
    (void)state;
    cdsr_sme_case_t *b = parse("(r a a)\n"), *t = parse("(r x y)\n");
    cdsr_sme_result_t *r = match(b, t, NULL);
    assert_int_equal(cdsr_sme_result_nmappings(r), 0);
    cdsr_sme_stats_t s;
    cdsr_sme_result_stats(r, &s);
    assert_int_equal(s.kernels, 0);
    cdsr_sme_result_free(r);
    cdsr_sme_case_free(b);
    cdsr_sme_case_free(t);
}

/* One grammar: the same text loads in cdsr_case_read (lib/case.h) and in
 * cdsr_sme_case_parse, or fails in both. A fact spanning two lines fails
 * in both (cdsr-match took it, cdsr_case_load did not); a declaration
 * line and anchors load in both, and the declaration binds SME. */
static void test_one_case_grammar(void **state)
{
    (void)state;
    const char *texts[] = {
        "(isa Desk1\n   Desk)\n",
        "(isa Desk1 Desk) ; a desk\n(xPlusYZero Desk1 Desk2) 0.5\n",
        ";@relation isa 2\n;@anchor Desk1 XMaxYMostFn 1 2\n(isa Desk1 Desk)\n",
        "(isa Desk1 (Desk)\n",
    };
    const bool ok[] = {false, true, true, false};
    for (size_t i = 0; i < sizeof texts / sizeof texts[0]; i++) {
        char err[CDSR_SME_ERROR_MAX] = "";
        cdsr_case_t c;
        cdsr_case_init(&c);
        FILE *f = fmemopen((void *)texts[i], strlen(texts[i]), "r");
        assert_non_null(f);
        int lib_rc = cdsr_case_read(&c, f, "t.case", err);
        fclose(f);
        cdsr_case_clear(&c);
        cdsr_sme_case_t *sc = NULL;
        int sme_rc = cdsr_sme_case_parse(texts[i], "t.case", NULL, &sc, err);
        if ((lib_rc == 0) != ok[i] || (sme_rc == 0) != ok[i])
            fail_msg("text %zu: lib/case %d, SME %d (%s)", i, lib_rc, sme_rc, err);
        cdsr_sme_case_free(sc);
    }
    char err[CDSR_SME_ERROR_MAX] = "";
    assert_int_equal(expect_error("(isa Desk1\n   Desk)\n", NULL, err), CDSR_SME_EPARSE);
    assert_string_equal(err, "t.case:1:1: unbalanced parentheses: expected ')'");
    assert_int_equal(expect_error(";@relation isa 2\n(isa a b c)\n", NULL, err), CDSR_SME_EVOCAB);
}

static void test_malformed(void **state)
{
    (void)state;
    char err[CDSR_SME_ERROR_MAX];
    assert_int_equal(expect_error("(isa Desk1 Desk)\n(isa Desk2 Desk\n", NULL, err), CDSR_SME_EPARSE);
    assert_non_null(strstr(err, "t.case:2:"));
    assert_non_null(strstr(err, "unbalanced"));
    assert_int_equal(expect_error("(isa Desk1 Desk))\n", NULL, err), CDSR_SME_EPARSE);
    assert_non_null(strstr(err, "t.case:1:17"));
    assert_int_equal(expect_error("; c\n(xPlusYZero a b)\n  (xPlusYZero a b c)\n", NULL, err), CDSR_SME_EVOCAB);
    assert_non_null(strstr(err, "t.case:3:4"));
    assert_non_null(strstr(err, "arity mismatch"));
    assert_int_equal(expect_error("(r (YMaxFn a) b)\n(r (YMaxFn a b) b)\n", NULL, err), CDSR_SME_EVOCAB);
    assert_non_null(strstr(err, "t.case:2:5"));
    assert_int_equal(expect_error("Desk1\n", NULL, err), CDSR_SME_EPARSE);
    assert_int_equal(expect_error("()\n", NULL, err), CDSR_SME_EPARSE);
    assert_int_equal(expect_error("(r a b) 1.5\n", NULL, err), CDSR_SME_EPARSE);
    assert_non_null(strstr(err, "t.case:1:9"));
    assert_int_equal(expect_error("(YMaxXFewestFn Room3)\n", NULL, err), CDSR_SME_EVOCAB);
    /* declarations: required, and an attribute's arity */
    cdsr_sme_vocab_t *v = cdsr_sme_vocab_new();
    assert_int_equal(cdsr_sme_vocab_declare(v, "isa", CDSR_SME_RELATION, 2, err), 0);
    cdsr_sme_vocab_require_declarations(v, true);
    assert_int_equal(expect_error("(isa a b)\n(groupMember g a)\n", v, err), CDSR_SME_EVOCAB);
    assert_non_null(strstr(err, "t.case:2:2"));
    assert_non_null(strstr(err, "undeclared functor groupMember"));
    assert_int_equal(expect_error("(isa a b c)\n", v, err), CDSR_SME_EVOCAB);
    assert_int_equal(cdsr_sme_vocab_declare(v, "isa", CDSR_SME_FUNCTION, 2, err), CDSR_SME_EVOCAB);
    cdsr_sme_vocab_free(v);
    assert_int_equal(expect_error(";@attribute red\n(red a b)\n", NULL, err), CDSR_SME_EVOCAB);
    assert_non_null(strstr(err, "t.case:2:"));
    /* limits: nesting, arity, symbol length */
    char deep[512] = "(r a)";
    for (int i = 0; i < CDSR_SME_MAX_DEPTH + 1; i++) {
        char tmp[512];
        snprintf(tmp, sizeof tmp, "(r %s)", deep);
        strcpy(deep, tmp);
    }
    assert_int_equal(expect_error(deep, NULL, err), CDSR_SME_ELIMIT);
    assert_int_equal(expect_error("(r a b c d e f g h i j k l m n o p q)\n", NULL, err), CDSR_SME_ELIMIT);
    char longname[CDSR_SME_MAX_NAME + 16] = "(r ";
    memset(longname + 3, 'x', CDSR_SME_MAX_NAME);
    strcpy(longname + 3 + CDSR_SME_MAX_NAME, ")");
    assert_int_equal(expect_error(longname, NULL, err), CDSR_SME_ELIMIT);
    /* a fact longer than CDSR_SME_MAX_FACT_TEXT: 16 x 16 arguments of 20 characters */
    char *big = malloc(8192);
    size_t n = (size_t)sprintf(big, "(r");
    for (int i = 0; i < 16; i++) {
        n += (size_t)sprintf(big + n, " (f");
        for (int j = 0; j < 16; j++)
            n += (size_t)sprintf(big + n, " entity%02d%02dxxxxxxxxxx", i, j);
        n += (size_t)sprintf(big + n, ")");
    }
    sprintf(big + n, ")\n");
    assert_true(strlen(big) > CDSR_SME_MAX_FACT_TEXT);
    assert_int_equal(expect_error(big, NULL, err), CDSR_SME_ELIMIT);
    assert_non_null(strstr(err, "longer than"));
    free(big);
}

/* A match that would exceed CDSR_SME_MAX_MHS is refused before it is made. */
static void test_mh_limit(void **state)
{
    (void)state;
    int n = 3000; /* 3000 x 3000 candidate pairs x 3 > CDSR_SME_MAX_MHS */
    char *text = malloc((size_t)n * 32);
    size_t len = 0;
    for (int i = 0; i < n; i++)
        len += (size_t)sprintf(text + len, "(near e%d f%d)\n", i, i);
    cdsr_sme_case_t *b = parse(text), *t = parse(text);
    cdsr_sme_result_t *r = NULL;
    char err[CDSR_SME_ERROR_MAX] = "";
    assert_int_equal(cdsr_sme_match(b, t, NULL, &r, err), CDSR_SME_ELIMIT);
    assert_null(r);
    assert_non_null(strstr(err, "limit"));
    cdsr_sme_case_free(b);
    cdsr_sme_case_free(t);
    free(text);
}

/* lib/case.h cases parse too, with errors naming the fact. */
static void test_from_case(void **state)
{
    (void)state;
    cdsr_case_t c;
    cdsr_case_init(&c);
    assert_int_equal(cdsr_case_add_fact(&c, "(xPlusYZero Desk1 Desk2)", true, 0.75), 0);
    assert_int_equal(cdsr_case_add_fact(&c, "(isa Desk1 Desk)", false, 0), 0);
    cdsr_sme_case_t *s = NULL;
    char err[CDSR_SME_ERROR_MAX] = "";
    assert_int_equal(cdsr_sme_case_from_case(&c, "room", NULL, &s, err), 0);
    assert_int_equal(cdsr_sme_case_nfacts(s), 2);
    assert_int_equal(cdsr_sme_case_nentities(s), 3);
    char *buf = NULL;
    size_t n = 0;
    FILE *f = open_memstream(&buf, &n);
    assert_int_equal(cdsr_sme_case_write(s, f), 0);
    fclose(f);
    assert_string_equal(buf, "(xPlusYZero Desk1 Desk2) 0.75\n(isa Desk1 Desk)\n");
    /* what it writes parses back to the same */
    cdsr_sme_case_t *s2 = parse(buf);
    assert_int_equal(cdsr_sme_case_nfacts(s2), 2);
    free(buf);
    cdsr_sme_case_free(s);
    cdsr_sme_case_free(s2);
    assert_int_equal(cdsr_case_add_fact(&c, "(isa Desk2 Desk Chair)", false, 0), 0);
    assert_int_equal(cdsr_sme_case_from_case(&c, "room", NULL, &s, err), CDSR_SME_EVOCAB);
    assert_null(s);
    assert_non_null(strstr(err, "room: fact 3, col 2"));
    cdsr_case_clear(&c);
}

/* Comments, canonical spacing, repeated facts (a fact is one line: test_one_case_grammar). */
static void test_parse_forms(void **state)
{
    (void)state;
    cdsr_sme_case_t *c = parse("; a comment\n"
                               "  (boundarySegment CDSR9   (YMaxXFewestFn Room3) (YMinXFewestFn Room3)) 0.5 ; the top\n"
                               "(isa  Room3   Room)\n"
                               "(isa Room3 Room)\n");
    assert_int_equal(cdsr_sme_case_nfacts(c), 2);
    char *buf = NULL;
    size_t n = 0;
    FILE *f = open_memstream(&buf, &n);
    cdsr_sme_case_write(c, f);
    fclose(f);
    assert_string_equal(buf, "(boundarySegment CDSR9 (YMaxXFewestFn Room3) (YMinXFewestFn Room3)) 0.5\n"
                             "(isa Room3 Room)\n");
    free(buf);
    cdsr_sme_case_free(c);
}

/* Same cases, same answer, in the same order. */
static void test_deterministic(void **state)
{
    (void)state;
    char *bt = classroom(4, 5, "Desk", "Group1", "Room3", true), *tt = classroom(3, 5, "TDesk", "Group2", "Room7", false);
    cdsr_sme_case_t *b = parse(bt), *t = parse(tt);
    cdsr_sme_result_t *r1 = match(b, t, NULL), *r2 = match(b, t, NULL);
    assert_int_equal(cdsr_sme_result_nmappings(r1), cdsr_sme_result_nmappings(r2));
    for (int i = 0; i < cdsr_sme_result_nmappings(r1); i++) {
        const cdsr_sme_mapping_t *a = cdsr_sme_result_mapping(r1, i), *c = cdsr_sme_result_mapping(r2, i);
        assert_true(cdsr_sme_mapping_score(a) == cdsr_sme_mapping_score(c));
        assert_int_equal(cdsr_sme_mapping_ncorrespondences(a), cdsr_sme_mapping_ncorrespondences(c));
        for (int k = 0; k < cdsr_sme_mapping_ncorrespondences(a); k++) {
            assert_string_equal(cdsr_sme_mapping_correspondence(a, k)->base, cdsr_sme_mapping_correspondence(c, k)->base);
            assert_string_equal(cdsr_sme_mapping_correspondence(a, k)->target, cdsr_sme_mapping_correspondence(c, k)->target);
        }
        assert_int_equal(cdsr_sme_mapping_ninferences(a), cdsr_sme_mapping_ninferences(c));
        for (int k = 0; k < cdsr_sme_mapping_ninferences(a); k++)
            assert_string_equal(cdsr_sme_mapping_inference(a, k)->text, cdsr_sme_mapping_inference(c, k)->text);
    }
    /* results outlive their cases */
    cdsr_sme_case_free(b);
    cdsr_sme_case_free(t);
    assert_string_equal(cdsr_sme_mapping_target_of(cdsr_sme_result_mapping(r1, 0), "Room3"), "Room7");
    cdsr_sme_result_free(r1);
    cdsr_sme_result_free(r2);
    free(bt);
    free(tt);
}

/* Fact order does not decide whether the complete grid mapping is found. */
static void test_order_independent_complete(void **state)
{
    (void)state;
    char *bt = classroom(5, 8, "Desk", "Group1", "Room3", true), *tt = classroom(5, 6, "TDesk", "Group2", "Room7", false);
    /* reverse the target's lines */
    size_t n = strlen(tt);
    char *rev = malloc(n + 2);
    size_t o = 0;
    for (size_t end = n; end > 0;) {
        size_t start = end - 1;
        while (start > 0 && tt[start - 1] != '\n')
            start--;
        memcpy(rev + o, tt + start, end - start);
        o += end - start;
        end = start;
    }
    rev[o] = '\0';
    cdsr_sme_case_t *b = parse(bt), *t = parse(rev);
    cdsr_sme_result_t *r = match(b, t, NULL);
    assert_float_equal(cdsr_sme_mapping_score(cdsr_sme_result_mapping(r, 0)), 241 * 0.0085, 1e-9);
    cdsr_sme_result_free(r);
    cdsr_sme_case_free(b);
    cdsr_sme_case_free(t);
    free(bt);
    free(tt);
    free(rev);
}

/* SME v4 puts no cap on an MH's score by default; max_score sets one. */
static void test_max_score(void **state)
{
    (void)state;
    /* (g (h (f a))) nested three deep: a's MH gets 8^3 x 0.0005 = 0.256 and
     * more with a larger trickle-down; cap it */
    cdsr_sme_case_t *b = parse("(p (q (r (s a))))\n"), *t = parse("(p (q (r (s x))))\n");
    cdsr_sme_options_t o;
    cdsr_sme_options_default(&o);
    o.trickle_down = 20;
    cdsr_sme_result_t *r = match(b, t, &o);
    const cdsr_sme_mapping_t *m = cdsr_sme_result_mapping(r, 0);
    /* p 0.0005, q 0.0005 + 20 x 0.0005 = 0.0105, r 0.0005 + 0.21 = 0.2105,
     * s 0.0005 + 4.21 = 4.2105, a 84.21 */
    assert_float_equal(cdsr_sme_mapping_score(m), 0.0005 + 0.0105 + 0.2105 + 4.2105 + 84.21, 1e-9);
    cdsr_sme_result_free(r);
    o.max_score = 1.0;
    r = match(b, t, &o);
    /* s capped at 1, so a gets 20 and is capped at 1 too */
    assert_float_equal(cdsr_sme_mapping_score(cdsr_sme_result_mapping(r, 0)), 0.0005 + 0.0105 + 0.2105 + 1 + 1, 1e-9);
    cdsr_sme_result_free(r);
    cdsr_sme_case_free(b);
    cdsr_sme_case_free(t);
}

static void test_options_checked(void **state)
{
    (void)state;
    cdsr_sme_case_t *b = parse("(r a b)\n"), *t = parse("(r x y)\n");
    cdsr_sme_options_t o;
    cdsr_sme_options_default(&o);
    o.max_mappings = 0;
    cdsr_sme_result_t *r = NULL;
    char err[CDSR_SME_ERROR_MAX];
    assert_int_equal(cdsr_sme_match(b, t, &o, &r, err), CDSR_SME_EARG);
    cdsr_sme_options_default(&o);
    o.cutoff = 1.5;
    assert_int_equal(cdsr_sme_match(b, t, &o, &r, err), CDSR_SME_EARG);
    cdsr_sme_case_free(b);
    cdsr_sme_case_free(t);
}

static const char *bench_dir(void);

/* The benchmark files, when present, as the README reports them. */
static void test_bench_cases(void **state)
{
    (void)state;
    const char *dir = bench_dir();
    static const struct { int n; double score; } want[] = {{8, 0.3145}, {20, 0.9265}, {40, 2.0485}, {60, 3.1705}};
    for (int i = 0; i < 4; i++) {
        char bp[256], tp[256], err[CDSR_SME_ERROR_MAX];
        snprintf(bp, sizeof bp, "%s/classroom-%d-base.case", dir, want[i].n);
        snprintf(tp, sizeof tp, "%s/classroom-%d-target.case", dir, want[i].n);
        cdsr_sme_case_t *b = NULL, *t = NULL;
        if (cdsr_sme_case_load(bp, NULL, &b, err) != 0) {
            print_message("skipping %s: %s\n", bp, err);
            continue;
        }
        assert_int_equal(cdsr_sme_case_load(tp, NULL, &t, err), 0);
        cdsr_sme_result_t *r = match(b, t, NULL);
        const cdsr_sme_mapping_t *m = cdsr_sme_result_mapping(r, 0);
        assert_float_equal(cdsr_sme_mapping_score(m), want[i].score, 1e-9);
        int segs = 0;
        for (int k = 0; k < cdsr_sme_mapping_ninferences(m); k++)
            if (strncmp(cdsr_sme_mapping_inference(m, k)->text, "(boundarySegment CDSR2 ", 23) == 0) {
                segs++;
                assert_int_equal(cdsr_sme_mapping_inference(m, k)->nskolems, 0);
            }
        assert_int_equal(segs, 5);
        cdsr_sme_result_free(r);
        cdsr_sme_case_free(b);
        cdsr_sme_case_free(t);
    }
}

/* The project vocabulary declares everything the classroom cases use. */
static void test_project_vocabulary(void **state)
{
    (void)state;
    cdsr_sme_vocab_t *v = cdsr_sme_vocab_new();
    char err[CDSR_SME_ERROR_MAX] = "";
    assert_int_equal(cdsr_sme_vocab_load(v, "services/sme/engine/cdsr.vocab", err), 0);
    cdsr_sme_vocab_require_declarations(v, true);
    char *bt = classroom(2, 4, "Desk", "Group1", "Room3", true);
    cdsr_sme_case_t *c = NULL;
    assert_int_equal(cdsr_sme_case_parse(bt, "t.case", v, &c, err), 0);
    cdsr_sme_case_free(c);
    assert_int_equal(expect_error("(isa a b)\n(nearTo a b)\n", v, err), CDSR_SME_EVOCAB);
    assert_non_null(strstr(err, "nearTo"));
    free(bt);
    cdsr_sme_vocab_free(v);
    /* a bad vocabulary line names its file and line */
    FILE *f = fopen("build/test-sme.vocab", "w");
    assert_non_null(f);
    fputs("relation r 2\nfunctoid f 1\n", f);
    fclose(f);
    v = cdsr_sme_vocab_new();
    assert_int_equal(cdsr_sme_vocab_load(v, "build/test-sme.vocab", err), CDSR_SME_EVOCAB);
    assert_non_null(strstr(err, "build/test-sme.vocab:2:"));
    cdsr_sme_vocab_free(v);
    remove("build/test-sme.vocab");
}


/* ---- issue 16 and 23.7: what the merge must find, whatever the names,
 * the fact order or the number of mappings asked for ---- */

/* The benchmark directory: $CDSR_BENCH_CASES, else ../shared/bench-cases. */
static const char *bench_dir(void)
{
    const char *d = getenv("CDSR_BENCH_CASES");
    return d && *d ? d : "../shared/bench-cases";
}

static char *read_text(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *s = malloc((size_t)n + 1);
    size_t got = fread(s, 1, (size_t)n, f);
    s[got] = '\0';
    fclose(f);
    return s;
}

/* Every entity of the base maps to the target entity of the same name
 * (prefixed by prefix in the target), and every target fact is mapped. */
static void assert_identity(const cdsr_sme_mapping_t *m, const cdsr_sme_case_t *t, const char *prefix)
{
    assert_int_equal(cdsr_sme_mapping_ntarget_facts(m), cdsr_sme_case_nfacts(t));
    int entities = 0;
    for (int i = 0; i < cdsr_sme_mapping_ncorrespondences(m); i++) {
        const cdsr_sme_corr_t *c = cdsr_sme_mapping_correspondence(m, i);
        if (!c->is_entity)
            continue;
        char want[256], query[256];
        snprintf(want, sizeof want, "%s%s", prefix, c->base);
        snprintf(query, sizeof query, "%sQueryRegion", prefix);
        if (strcmp(c->target, query) == 0)
            continue; /* the region asked about, named differently on purpose */
        if (strcmp(c->target, want) != 0)
            fail_msg("%s -> %s, not %s", c->base, c->target, want);
        entities++;
    }
    assert_true(entities > 0);
}

/* Facts one a line, shuffled by a fixed LCG, every entity renamed
 * prefix + name (numbers and functors kept), comments dropped. */
static char *rename_shuffle(const char *text, const char *prefix, unsigned seed)
{
    size_t n = strlen(text), nl = 0, cap = 64;
    char **lines = malloc(cap * sizeof *lines);
    char *copy = strdup(text);
    for (char *save = NULL, *l = strtok_r(copy, "\n", &save); l; l = strtok_r(NULL, "\n", &save)) {
        if (l[0] != '(')
            continue;
        if (nl == cap)
            lines = realloc(lines, (cap *= 2) * sizeof *lines);
        lines[nl++] = l;
    }
    for (size_t i = nl; i > 1; i--) {
        seed = seed * 1103515245u + 12345u;
        size_t j = (seed >> 8) % i;
        char *t = lines[i - 1];
        lines[i - 1] = lines[j];
        lines[j] = t;
    }
    char *out = malloc(n * 3 + 16), *o = out;
    for (size_t i = 0; i < nl; i++) {
        const char *p = lines[i];
        bool head = false; /* the next symbol is a functor */
        while (*p) {
            if (*p == '(') {
                head = true;
                *o++ = *p++;
            } else if (*p == ')' || *p == ' ' || *p == '\t') {
                *o++ = *p++;
            } else {
                const char *e = p;
                while (*e && *e != ' ' && *e != ')' && *e != '(' && *e != '\t')
                    e++;
                bool number = (*p >= '0' && *p <= '9') || *p == '-' || *p == '.';
                if (!head && !number) {
                    strcpy(o, prefix);
                    o += strlen(prefix);
                }
                memcpy(o, p, (size_t)(e - p));
                o += e - p;
                p = e;
                head = false;
            }
        }
        *o++ = '\n';
    }
    *o = '\0';
    free(lines);
    free(copy);
    return out;
}

static cdsr_sme_case_t *load_bench(const char *file)
{
    char path[1024], err[CDSR_SME_ERROR_MAX];
    snprintf(path, sizeof path, "%s/real/%s", bench_dir(), file);
    cdsr_sme_case_t *c = NULL;
    if (cdsr_sme_case_load(path, NULL, &c, err) != 0)
        return NULL;
    return c;
}

/* rows16-rot23 -> rows16 (the same relation facts, one room turned 23
 * degrees): SME v4's greedy merge finds the identity, 3.5320, 416 of 416;
 * ours must too, with strengths and without. studio-long -> studio-ell:
 * SME v4 0.3655 without strengths. */
static void test_real_pairs(void **state)
{
    (void)state;
    cdsr_sme_case_t *b = load_bench("rows16-rot23-to-rows16-front-base.case");
    cdsr_sme_case_t *t = load_bench("rows16-rot23-to-rows16-front-target.case");
    if (!b || !t) {
        print_message("skipping: no %s/real (set CDSR_BENCH_CASES)\n", bench_dir());
        cdsr_sme_case_free(b);
        cdsr_sme_case_free(t);
        return;
    }
    cdsr_sme_options_t o;
    cdsr_sme_options_default(&o);
    for (int strengths = 0; strengths < 2; strengths++) {
        o.use_strengths = strengths;
        cdsr_sme_result_t *r = match(b, t, &o);
        const cdsr_sme_mapping_t *m = cdsr_sme_result_mapping(r, 0);
        assert_non_null(m);
        assert_identity(m, t, "");
        assert_true(cdsr_sme_mapping_score(m) >= 3.5320);
        cdsr_sme_result_free(r);
    }
    cdsr_sme_case_free(b);
    cdsr_sme_case_free(t);
    b = load_bench("studio-long-to-studio-ell-kitchen-base.case");
    t = load_bench("studio-long-to-studio-ell-kitchen-target.case");
    assert_non_null(b);
    assert_non_null(t);
    o.use_strengths = false;
    cdsr_sme_result_t *r = match(b, t, &o);
    assert_true(cdsr_sme_mapping_score(cdsr_sme_result_mapping(r, 0)) >= 0.3655 - 1e-9);
    cdsr_sme_result_free(r);
    cdsr_sme_case_free(b);
    cdsr_sme_case_free(t);
}

/* A room of the dataset (its library case, taught regions included)
 * against its own facts without the regions, as the query path asks: the
 * identity, every target fact. */
static void test_room_against_itself(void **state)
{
    (void)state;
    static const char *rooms[] = {"data/library/classroom-rows16.case", "data/library/studio-ell.case",
                                  "data/library/classroom-u12.case", "data/library/classroom-seminar6.case"};
    for (size_t i = 0; i < sizeof rooms / sizeof *rooms; i++) {
        char err[CDSR_SME_ERROR_MAX];
        cdsr_sme_case_t *c = NULL;
        assert_int_equal(cdsr_sme_case_load(rooms[i], NULL, &c, err), 0);
        char *text = read_text(rooms[i]);
        assert_non_null(text);
        char *facts = malloc(strlen(text) + 2), *o = facts;
        for (char *save = NULL, *l = strtok_r(text, "\n", &save); l; l = strtok_r(NULL, "\n", &save))
            if (strncmp(l, "(regionType ", 12) != 0 && strncmp(l, "(boundarySegment ", 17) != 0)
                o += sprintf(o, "%s\n", l);
        *o = '\0';
        cdsr_sme_case_t *t = parse(facts);
        free(facts);
        assert_true(cdsr_sme_case_nfacts(t) < cdsr_sme_case_nfacts(c));
        for (int strengths = 0; strengths < 2; strengths++) {
            cdsr_sme_options_t opt;
            cdsr_sme_options_default(&opt);
            opt.use_strengths = strengths;
            cdsr_sme_result_t *r = match(c, t, &opt);
            assert_identity(cdsr_sme_result_mapping(r, 0), t, "");
            cdsr_sme_result_free(r);
        }
        cdsr_sme_case_free(t);
        cdsr_sme_case_free(c);
        free(text);
    }
}

/* Every library room (taught regions included) against itself and against
 * itself with every entity renamed and the facts shuffled: every fact
 * mapped to itself, with strengths and without (issue 16: a mapping the
 * tests can construct by hand). Where the case has a symmetry the mapping
 * may be it (classroom-row5's FrontRows and BackRows regions are one
 * polygon, so renamed they can come out swapped); it is still checked to
 * carry every fact onto its image. Anchor functions of one region used to
 * pair with another's, and identity pairs of well-related objects were
 * hubs that growth would not follow. */
/* The mapping maps every fact, and each expression correspondence is its
 * base text with the entities renamed by the mapping's entity pairs: an
 * automorphism of the case (composed with the renaming prefix). Returns how
 * many entities it does not map to themselves (0: the identity). */
static int assert_automorphism(const cdsr_sme_mapping_t *m, const char *prefix)
{
    int moved = 0;
    for (int i = 0; i < cdsr_sme_mapping_ncorrespondences(m); i++) {
        const cdsr_sme_corr_t *c = cdsr_sme_mapping_correspondence(m, i);
        char want[4096], *o = want;
        if (c->is_entity) {
            snprintf(want, sizeof want, "%s%s", prefix, c->base);
            moved += strcmp(c->target, want) != 0;
            continue;
        }
        for (const char *p = c->base; *p;) {
            if (*p == '(' || *p == ')' || *p == ' ') {
                *o++ = *p++;
                continue;
            }
            const char *e = p;
            while (*e && *e != ' ' && *e != ')' && *e != '(')
                e++;
            char tok[256];
            snprintf(tok, sizeof tok, "%.*s", (int)(e - p), p);
            const char *to = p[-1] == '(' ? NULL : cdsr_sme_mapping_target_of(m, tok);
            o += sprintf(o, "%s", to ? to : tok);
            p = e;
        }
        *o = '\0';
        if (strcmp(want, c->target) != 0)
            fail_msg("%s -> %s, not %s", c->base, c->target, want);
    }
    return moved;
}

static int cmp_str(const void *a, const void *b) { return strcmp(*(char *const *)a, *(char *const *)b); }

static void test_library_against_itself(void **state)
{
    (void)state;
    DIR *d = opendir("data/library");
    assert_non_null(d);
    char *names[64];
    int n = 0;
    for (struct dirent *e; (e = readdir(d)) != NULL;) {
        size_t len = strlen(e->d_name);
        if (len > 5 && strcmp(e->d_name + len - 5, ".case") == 0) {
            assert_true(n < 64);
            names[n++] = strdup(e->d_name);
        }
    }
    closedir(d);
    qsort(names, (size_t)n, sizeof *names, cmp_str);
    assert_true(n >= 18);
    for (int i = 0; i < n; i++) {
        char path[512];
        snprintf(path, sizeof path, "data/library/%s", names[i]);
        char *text = read_text(path);
        assert_non_null(text);
        char *moved = rename_shuffle(text, "Zq", 17u + (unsigned)i);
        cdsr_sme_case_t *c = parse(text), *t = parse(moved);
        assert_int_equal(cdsr_sme_case_nfacts(t), cdsr_sme_case_nfacts(c));
        for (int strengths = 0; strengths < 2; strengths++) {
            cdsr_sme_options_t o;
            cdsr_sme_options_default(&o);
            o.use_strengths = strengths;
            for (int renamed = 0; renamed < 2; renamed++) {
                cdsr_sme_result_t *r = match(c, renamed ? t : c, &o);
                const cdsr_sme_mapping_t *m = cdsr_sme_result_mapping(r, 0);
                assert_non_null(m);
                if (cdsr_sme_mapping_ntarget_facts(m) != cdsr_sme_case_nfacts(c))
                    fail_msg("%s%s%s: %d of %d facts", names[i], renamed ? " renamed" : "",
                             strengths ? "" : " no strengths", cdsr_sme_mapping_ntarget_facts(m), cdsr_sme_case_nfacts(c));
                int moved_entities = assert_automorphism(m, renamed ? "Zq" : "");
                if (moved_entities)
                    print_message("%s%s%s: the identity up to a symmetry (%d entities swapped)\n", names[i],
                                  renamed ? " renamed" : "", strengths ? "" : " no strengths", moved_entities);
                cdsr_sme_result_free(r);
            }
        }
        cdsr_sme_case_free(c);
        cdsr_sme_case_free(t);
        free(moved);
        free(text);
        free(names[i]);
    }
}

/* Renaming every entity and shuffling the facts of the target gives the
 * same mapping (up to the renaming) and the same score. */
static void test_rename_shuffle(void **state)
{
    (void)state;
    char path[1024];
    snprintf(path, sizeof path, "%s/real/rows16-rot23-to-rows16-front-target.case", bench_dir());
    char *text = read_text(path);
    cdsr_sme_case_t *b = load_bench("rows16-rot23-to-rows16-front-base.case");
    if (!text || !b) {
        print_message("skipping: no %s/real (set CDSR_BENCH_CASES)\n", bench_dir());
        free(text);
        cdsr_sme_case_free(b);
        return;
    }
    for (unsigned seed = 1; seed <= 3; seed++) {
        char *moved = rename_shuffle(text, "Zq", seed);
        cdsr_sme_case_t *t = parse(moved);
        for (int strengths = 0; strengths < 2; strengths++) {
            cdsr_sme_options_t o;
            cdsr_sme_options_default(&o);
            o.use_strengths = strengths;
            cdsr_sme_result_t *r = match(b, t, &o);
            assert_identity(cdsr_sme_result_mapping(r, 0), t, "Zq");
            cdsr_sme_result_free(r);
        }
        cdsr_sme_case_free(t);
        free(moved);
    }
    free(text);
    cdsr_sme_case_free(b);
    /* a pair with no complete mapping: the studio rooms, base and target
     * both renamed and shuffled, the same score and correspondences */
    cdsr_sme_case_t *sb = load_bench("studio-long-to-studio-ell-kitchen-base.case");
    cdsr_sme_case_t *st = load_bench("studio-long-to-studio-ell-kitchen-target.case");
    assert_non_null(sb);
    assert_non_null(st);
    cdsr_sme_options_t o;
    cdsr_sme_options_default(&o);
    o.use_strengths = false;
    cdsr_sme_result_t *r0 = match(sb, st, &o);
    const cdsr_sme_mapping_t *m0 = cdsr_sme_result_mapping(r0, 0);
    snprintf(path, sizeof path, "%s/real/studio-long-to-studio-ell-kitchen-target.case", bench_dir());
    char *tt = read_text(path);
    snprintf(path, sizeof path, "%s/real/studio-long-to-studio-ell-kitchen-base.case", bench_dir());
    char *bt = read_text(path);
    for (unsigned seed = 7; seed <= 9; seed++) {
        char *mb = rename_shuffle(bt, "Yb", seed), *mt = rename_shuffle(tt, "Zq", seed * 31);
        cdsr_sme_case_t *b2 = parse(mb), *t2 = parse(mt);
        cdsr_sme_result_t *r = match(b2, t2, &o);
        const cdsr_sme_mapping_t *m = cdsr_sme_result_mapping(r, 0);
        assert_float_equal(cdsr_sme_mapping_score(m), cdsr_sme_mapping_score(m0), 1e-9);
        assert_int_equal(cdsr_sme_mapping_ncorrespondences(m), cdsr_sme_mapping_ncorrespondences(m0));
        for (int i = 0; i < cdsr_sme_mapping_ncorrespondences(m0); i++) {
            const cdsr_sme_corr_t *c = cdsr_sme_mapping_correspondence(m0, i);
            if (!c->is_entity)
                continue;
            char bn[256], tn[256];
            snprintf(bn, sizeof bn, "Yb%s", c->base);
            snprintf(tn, sizeof tn, "Zq%s", c->target);
            const char *got = cdsr_sme_mapping_target_of(m, bn);
            if (!got || strcmp(got, tn) != 0)
                fail_msg("seed %u: %s -> %s, not %s", seed, bn, got ? got : "(none)", tn);
        }
        cdsr_sme_result_free(r);
        cdsr_sme_case_free(b2);
        cdsr_sme_case_free(t2);
        free(mb);
        free(mt);
    }
    free(tt);
    free(bt);
    cdsr_sme_result_free(r0);
    cdsr_sme_case_free(sb);
    cdsr_sme_case_free(st);
}

/* A case of data/library (always in the checkout, unlike the benchmark
 * files), or NULL. */
static cdsr_sme_case_t *load_library(const char *room)
{
    char path[256], err[CDSR_SME_ERROR_MAX];
    snprintf(path, sizeof path, "data/library/%s.case", room);
    cdsr_sme_case_t *c = NULL;
    return cdsr_sme_case_load(path, NULL, &c, err) == 0 ? c : NULL;
}

/* The best mapping does not depend on how many are asked for (issue 23.7:
 * -n 1, 3 and 8 gave 2.754, 3.263 and 3.541). The library pair fails when
 * the merge's seed count follows max_mappings (-n 1, 3, 8 then give 0.5647,
 * 0.6222, 0.6746); the grid pair alone does not. */
static void test_best_independent_of_n(void **state)
{
    (void)state;
    char *bt = classroom(5, 8, "Desk", "Group1", "Room3", true), *tt = classroom(5, 6, "TDesk", "Group2", "Room7", false);
    cdsr_sme_case_t *cases[6] = {parse(bt), parse(tt), load_bench("studio-long-to-studio-ell-kitchen-base.case"),
                                 load_bench("studio-long-to-studio-ell-kitchen-target.case"),
                                 load_library("classroom-u12"), load_library("studio-ell")};
    assert_non_null(cases[4]);
    assert_non_null(cases[5]);
    for (int p = 0; p < 3; p++) {
        if (!cases[2 * p] || !cases[2 * p + 1])
            continue;
        cdsr_sme_options_t o;
        cdsr_sme_options_default(&o);
        o.max_mappings = 1;
        cdsr_sme_result_t *r1 = match(cases[2 * p], cases[2 * p + 1], &o);
        const cdsr_sme_mapping_t *a = cdsr_sme_result_mapping(r1, 0);
        static const int ns[] = {2, 3, 8, 20, 64};
        for (size_t k = 0; k < sizeof ns / sizeof *ns; k++) {
            o.max_mappings = ns[k];
            cdsr_sme_result_t *r = match(cases[2 * p], cases[2 * p + 1], &o);
            const cdsr_sme_mapping_t *m = cdsr_sme_result_mapping(r, 0);
            assert_true(cdsr_sme_mapping_score(m) == cdsr_sme_mapping_score(a));
            assert_int_equal(cdsr_sme_mapping_ncorrespondences(m), cdsr_sme_mapping_ncorrespondences(a));
            for (int i = 0; i < cdsr_sme_mapping_ncorrespondences(a); i++)
                assert_string_equal(cdsr_sme_mapping_correspondence(m, i)->target,
                                    cdsr_sme_mapping_correspondence(a, i)->target);
            cdsr_sme_result_free(r);
        }
        cdsr_sme_result_free(r1);
    }
    for (int i = 0; i < 6; i++)
        cdsr_sme_case_free(cases[i]);
    free(bt);
    free(tt);
}

/* A grid against its mirrored copy (x directions swapped) and its copy
 * turned by 180 degrees (x and y swapped): the complete mapping is the
 * mirror or the turn, desk (r, c) to the desk at the image of (r, c). */
static char *swap_functors(const char *text, bool x, bool y)
{
    size_t n = strlen(text);
    char *out = malloc(n * 2 + 1), *o = out;
    for (const char *p = text; *p;) {
        if (p[0] == '(' && p[1] == 'x' && (strncmp(p + 2, "Plus", 4) == 0 || strncmp(p + 2, "Minus", 5) == 0 ||
                                           strncmp(p + 2, "Zero", 4) == 0)) {
            const char *xs = p + 2;
            int xl = xs[0] == 'M' ? 5 : 4;
            const char *ys = xs + xl + 1; /* after 'Y' */
            int yl = ys[0] == 'M' ? 5 : 4;
            const char *xn = x && xs[0] == 'P' ? "Minus" : x && xs[0] == 'M' ? "Plus" : NULL;
            const char *yn = y && ys[0] == 'P' ? "Minus" : y && ys[0] == 'M' ? "Plus" : NULL;
            o += sprintf(o, "(x%.*sY%.*s", xn ? (int)strlen(xn) : xl, xn ? xn : xs, yn ? (int)strlen(yn) : yl,
                         yn ? yn : ys);
            p = ys + yl;
        } else {
            *o++ = *p++;
        }
    }
    *o = '\0';
    return out;
}

static void test_turned_and_mirrored(void **state)
{
    (void)state;
    const int rows = 4, cols = 5;
    char *bt = classroom(rows, cols, "Desk", "Group1", "Room3", true);
    char *tt = classroom(rows, cols, "TDesk", "Group2", "Room7", false);
    cdsr_sme_case_t *b = parse(bt);
    for (int turn = 0; turn < 2; turn++) {
        char *ct = swap_functors(tt, true, turn == 1);
        cdsr_sme_case_t *t = parse(ct);
        for (int n = 1; n <= 3; n += 2) {
            cdsr_sme_options_t o;
            cdsr_sme_options_default(&o);
            o.max_mappings = n;
            cdsr_sme_result_t *r = match(b, t, &o);
            const cdsr_sme_mapping_t *m = cdsr_sme_result_mapping(r, 0);
            assert_int_equal(cdsr_sme_mapping_ntarget_facts(m), cdsr_sme_case_nfacts(t));
            assert_float_equal(cdsr_sme_mapping_score(m), cdsr_sme_case_nfacts(t) * 0.0085, 1e-9);
            for (int rr = 0; rr < rows; rr++)
                for (int cc = 0; cc < cols; cc++) {
                    int r2 = turn ? rows - 1 - rr : rr, c2 = cols - 1 - cc;
                    char bn[32], tn[32];
                    snprintf(bn, sizeof bn, "Desk%d", rr * cols + cc + 1);
                    snprintf(tn, sizeof tn, "TDesk%d", r2 * cols + c2 + 1);
                    assert_string_equal(cdsr_sme_mapping_target_of(m, bn), tn);
                }
            assert_string_equal(cdsr_sme_mapping_target_of(m, "Room3"), "Room7");
            cdsr_sme_result_free(r);
        }
        cdsr_sme_case_free(t);
        free(ct);
    }
    cdsr_sme_case_free(b);
    free(bt);
    free(tt);
}

/* A target keeps its colour refinement after a match (sme_sig.c; a base
 * does not) and drops it when a fact is added: a target grown after its
 * first match maps as a freshly parsed copy of it does (the whole 4 x 5
 * grid onto itself, 0.0085 a fact), not by the colours of its first half. */
static void test_signature_kept(void **state)
{
    (void)state;
    char *bt = classroom(4, 5, "Desk", "Group1", "Room3", true);
    char *tt = classroom(4, 5, "TDesk", "Group2", "Room7", false);
    char *half = strdup(tt), *cut = half + strlen(half) / 2;
    while (*cut != '\n')
        cut++;
    cut[1] = '\0';
    const char *rest = tt + (cut + 1 - half);
    cdsr_sme_case_t *b = parse(bt), *t = parse(half), *whole = parse(tt);
    assert_null(atomic_load(&t->sig));
    cdsr_sme_result_free(match(b, t, NULL));
    assert_null(atomic_load(&b->sig));
    assert_non_null(atomic_load(&t->sig));
    char err[CDSR_SME_ERROR_MAX], line[256];
    for (const char *p = rest; *p;) {
        size_t n = strcspn(p, "\n");
        snprintf(line, sizeof line, "%.*s", (int)n, p);
        assert_int_equal(cdsr_sme_case_add_fact(t, line, 1.0, "grown", 1, err), 0);
        p += n + (p[n] == '\n');
    }
    assert_null(atomic_load(&t->sig));
    assert_int_equal(cdsr_sme_case_nfacts(t), cdsr_sme_case_nfacts(whole));
    cdsr_sme_result_t *grown = match(b, t, NULL), *fresh = match(b, whole, NULL);
    const cdsr_sme_mapping_t *g = cdsr_sme_result_mapping(grown, 0), *f = cdsr_sme_result_mapping(fresh, 0);
    assert_float_equal(cdsr_sme_mapping_score(f), cdsr_sme_case_nfacts(whole) * 0.0085, 1e-9);
    assert_float_equal(cdsr_sme_mapping_score(g), cdsr_sme_mapping_score(f), 1e-12);
    for (int i = 1; i <= 20; i++) {
        char bn[32];
        snprintf(bn, sizeof bn, "Desk%d", i);
        assert_string_equal(cdsr_sme_mapping_target_of(g, bn), cdsr_sme_mapping_target_of(f, bn));
    }
    cdsr_sme_result_free(grown);
    cdsr_sme_result_free(fresh);
    cdsr_sme_case_free(b);
    cdsr_sme_case_free(t);
    cdsr_sme_case_free(whole);
    free(half);
    free(bt);
    free(tt);
}

typedef struct {
    const cdsr_sme_case_t *b, *t;
    double score[8];
} match_job_t;

static void *match_eight(void *arg)
{
    match_job_t *j = arg;
    for (int i = 0; i < 8; i++) {
        cdsr_sme_result_t *r = NULL;
        char err[CDSR_SME_ERROR_MAX];
        j->score[i] = cdsr_sme_match(j->b, j->t, NULL, &r, err) == 0 ? cdsr_sme_mapping_score(cdsr_sme_result_mapping(r, 0)) : -1;
        cdsr_sme_result_free(r);
    }
    return NULL;
}

/* Two threads matching the same new cases at once (as cdsr-sme's two
 * transfer threads match one query): one signature is kept, and every
 * match scores what the first complete mapping does. */
static void test_signature_two_threads(void **state)
{
    (void)state;
    char *bt = classroom(4, 5, "Desk", "Group1", "Room3", true);
    char *tt = classroom(4, 5, "TDesk", "Group2", "Room7", false);
    cdsr_sme_case_t *b = parse(bt), *t = parse(tt);
    match_job_t jobs[2] = {{.b = b, .t = t}, {.b = b, .t = t}};
    pthread_t th[2];
    for (int i = 0; i < 2; i++)
        assert_int_equal(pthread_create(&th[i], NULL, match_eight, &jobs[i]), 0);
    for (int i = 0; i < 2; i++)
        pthread_join(th[i], NULL);
    for (int i = 0; i < 2; i++)
        for (int k = 0; k < 8; k++)
            assert_float_equal(jobs[i].score[k], cdsr_sme_case_nfacts(t) * 0.0085, 1e-9);
    assert_non_null(atomic_load(&t->sig));
    cdsr_sme_case_free(b);
    cdsr_sme_case_free(t);
    free(bt);
    free(tt);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_score_formula_classroom),
        cmocka_unit_test(test_score_formula_larger),
        cmocka_unit_test(test_score_formula_arity),
        cmocka_unit_test(test_paper_figure3),
        cmocka_unit_test(test_entities_only),
        cmocka_unit_test(test_water_heat),
        cmocka_unit_test(test_solar_rutherford),
        cmocka_unit_test(test_pragmatic_must_map),
        cmocka_unit_test(test_try_map),
        cmocka_unit_test(test_infer_only),
        cmocka_unit_test(test_pragmatic_excluded),
        cmocka_unit_test(test_pragmatic_sorts),
        cmocka_unit_test(test_pragmatic_missing_item),
        cmocka_unit_test(test_strengths),
        cmocka_unit_test(test_skolems),
        cmocka_unit_test(test_inconsistent_mh),
        cmocka_unit_test(test_malformed),
        cmocka_unit_test(test_one_case_grammar),
        cmocka_unit_test(test_mh_limit),
        cmocka_unit_test(test_from_case),
        cmocka_unit_test(test_parse_forms),
        cmocka_unit_test(test_deterministic),
        cmocka_unit_test(test_order_independent_complete),
        cmocka_unit_test(test_max_score),
        cmocka_unit_test(test_compact_matches_the_same),
        cmocka_unit_test(test_options_checked),
        cmocka_unit_test(test_bench_cases),
        cmocka_unit_test(test_project_vocabulary),
        cmocka_unit_test(test_real_pairs),
        cmocka_unit_test(test_room_against_itself),
        cmocka_unit_test(test_library_against_itself),
        cmocka_unit_test(test_rename_shuffle),
        cmocka_unit_test(test_best_independent_of_n),
        cmocka_unit_test(test_turned_and_mirrored),
        cmocka_unit_test(test_signature_kept),
        cmocka_unit_test(test_signature_two_threads),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
