#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>
#include <cmocka.h>

#include "case.h"

static FILE *text_file(const char *text)
{
    FILE *f = tmpfile();
    fputs(text, f);
    rewind(f);
    return f;
}

static void test_read_facts_strengths_and_directives(void **state)
{
    (void)state;
    FILE *f = text_file("; a comment\n"
                        ";@roomentity Room3\n"
                        ";@room 0 0 4 0 4 3\n"
                        ";@anchor Room3 XMaxYMostFn 4 3\n"
                        "(isa Desk1 Desk)\n"
                        "  (xPlusYZero Desk1 Desk2) 0.83\n"
                        "(boundarySegment CDSR9 (YMaxXFewestFn Room3) (YMinXFewestFn Room3)) ; why\n");
    cdsr_case_t c;
    cdsr_case_init(&c);
    char err[CDSR_CASE_ERROR_MAX] = "";
    assert_int_equal(cdsr_case_read(&c, f, "t.case", err), 0);
    assert_int_equal(c.nfacts, 3);
    assert_string_equal(c.facts[1].text, "(xPlusYZero Desk1 Desk2)");
    assert_true(c.facts[1].has_strength);
    assert_float_equal(c.facts[1].strength, 0.83, 1e-12);
    assert_false(c.facts[2].has_strength);
    assert_string_equal(c.facts[2].text, "(boundarySegment CDSR9 (YMaxXFewestFn Room3) (YMinXFewestFn Room3))");
    assert_string_equal(c.room, "Room3");
    assert_int_equal(c.room_polygon.n, 3);
    const cdsr_case_anchor_t *a = cdsr_case_find_anchor(&c, "Room3", "XMaxYMostFn");
    assert_non_null(a);
    assert_float_equal(a->point.x, 4.0, 0);
    assert_null(cdsr_case_find_anchor(&c, "Room3", "XMinYMostFn"));
    cdsr_case_clear(&c);
    fclose(f);
}

static void test_errors_name_line_and_column(void **state)
{
    (void)state;
    char err[CDSR_CASE_ERROR_MAX];
    cdsr_case_t c;
    const char *bad[][2] = {
        {"(isa A B)\n(isa C D\n", "t.case:2:1: unbalanced parentheses: expected ')'"},
        {"isa A B\n", "t.case:1:1: expected '(' to start a fact"},
        {"(isa A B) 1.5\n", "t.case:1:11: expected a strength in [0, 1] after the fact"},
        {";@anchor Room X 1\n", "t.case:1:3: expected ;@anchor ENTITY FUNCTION X Y"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        cdsr_case_init(&c);
        FILE *f = text_file(bad[i][0]);
        assert_int_equal(cdsr_case_read(&c, f, "t.case", err), -1);
        assert_string_equal(err, bad[i][1]);
        cdsr_case_clear(&c);
        fclose(f);
    }
}

static void test_write_then_read_is_identity(void **state)
{
    (void)state;
    cdsr_case_t c, d;
    cdsr_case_init(&c);
    cdsr_case_init(&d);
    strcpy(c.room, "Room");
    c.room_polygon = (cdsr_polygon_t){3, {{0, 0}, {1, 0}, {0.1, 0.7}}};
    assert_int_equal(cdsr_case_add_fact(&c, "(xZeroYPlus A B)", true, 0.836154123456789), 0);
    assert_int_equal(cdsr_case_add_anchor(&c, "A", "XMaxYMostFn", (cdsr_vec2_t){0.1, 1.0 / 3.0}), 0);
    FILE *f = tmpfile();
    assert_int_equal(cdsr_case_write(&c, f), 0);
    rewind(f);
    char err[CDSR_CASE_ERROR_MAX];
    assert_int_equal(cdsr_case_read(&d, f, "x", err), 0);
    assert_int_equal(d.nfacts, 1);
    assert_true(d.facts[0].strength == 0.836154123456789); /* written exactly (was %.6g: 0.836154) */
    assert_float_equal(d.anchors[0].point.y, 1.0 / 3.0, 0);
    assert_float_equal(d.room_polygon.v[2].x, 0.1, 0);
    assert_string_equal(d.room, "Room");
    assert_true(cdsr_case_equal(&c, &d));
    d.anchors[0].point.x = 0.2;
    assert_false(cdsr_case_equal(&c, &d));
    d.anchors[0].point.x = 0.1;
    d.facts[0].strength = 0.5;
    assert_false(cdsr_case_equal(&c, &d));
    d.facts[0].strength = 0.836154123456789;
    assert_int_equal(cdsr_case_add_fact(&d, "(isa B Desk)", false, 0), 0);
    assert_false(cdsr_case_equal(&c, &d));
    fclose(f);
    cdsr_case_clear(&c);
    cdsr_case_clear(&d);
}

/* Anchors of one entity share its name, and anchors share their
 * functions' names; compacting packs every string into one block and
 * keeps both the texts and the sharing. */
static void test_strings_shared_and_compacted(void **state)
{
    (void)state;
    cdsr_case_t c;
    cdsr_case_init(&c);
    const char *fns[] = {"XMaxYMostFn", "XMinYMostFn", "YMaxXFewestFn"};
    char name[32], fact[64];
    for (int e = 0; e < 40; e++) {
        snprintf(name, sizeof name, "Desk%d", e + 1);
        for (int k = 0; k < 3; k++)
            assert_int_equal(cdsr_case_add_anchor(&c, name, fns[k], (cdsr_vec2_t){e, k}), 0);
        snprintf(fact, sizeof fact, "(isa Desk%d Desk)", e + 1);
        assert_int_equal(cdsr_case_add_fact(&c, fact, e % 2 == 0, 0.5), 0);
    }
    /* 40 facts of about 17 characters and 43 names: several blocks. */
    assert_ptr_equal(c.anchors[3].entity, c.anchors[5].entity);
    assert_ptr_equal(c.anchors[0].function, c.anchors[3].function);
    assert_ptr_not_equal(c.anchors[0].entity, c.anchors[3].entity);
    cdsr_case_t before;
    cdsr_case_init(&before);
    strcpy(before.room, c.room);
    for (int i = 0; i < c.nanchors; i++)
        assert_int_equal(cdsr_case_add_anchor(&before, c.anchors[i].entity, c.anchors[i].function, c.anchors[i].point), 0);
    for (int i = 0; i < c.nfacts; i++)
        assert_int_equal(cdsr_case_add_fact(&before, c.facts[i].text, c.facts[i].has_strength, c.facts[i].strength), 0);
    cdsr_case_compact(&c);
    assert_true(cdsr_case_equal(&c, &before));
    assert_int_equal(c.facts_cap, 40);
    assert_int_equal(c.anchors_cap, 120);
    assert_string_equal(c.facts[39].text, "(isa Desk40 Desk)");
    assert_string_equal(c.anchors[119].entity, "Desk40");
    assert_string_equal(c.anchors[119].function, "YMaxXFewestFn");
    assert_ptr_equal(c.anchors[3].entity, c.anchors[5].entity);
    assert_ptr_equal(c.anchors[0].function, c.anchors[117].function);
    /* One block holds every distinct string once, in a row: from the
     * first fact's text to the last anchor's name. */
    size_t total = 0;
    for (int i = 0; i < c.nfacts; i++)
        total += strlen(c.facts[i].text) + 1;
    total += 9 * sizeof "Desk1" + 31 * sizeof "Desk10"; /* Desk1 .. Desk40, with their NULs */
    total += sizeof "XMaxYMostFn" + sizeof "XMinYMostFn" + sizeof "YMaxXFewestFn";
    const char *lo = c.facts[0].text, *hi = c.facts[0].text;
    for (int i = 0; i < c.nanchors; i++) {
        const char *s[2] = {c.anchors[i].entity, c.anchors[i].function};
        for (int k = 0; k < 2; k++) {
            if (s[k] < lo)
                lo = s[k];
            if (s[k] + strlen(s[k]) + 1 > hi)
                hi = s[k] + strlen(s[k]) + 1;
        }
    }
    for (int i = 0; i < c.nfacts; i++)
        if (c.facts[i].text + strlen(c.facts[i].text) + 1 > hi)
            hi = c.facts[i].text + strlen(c.facts[i].text) + 1;
    assert_int_equal((size_t)(hi - lo), total);
    /* Still a case: more can be added, and a text replaced. */
    assert_int_equal(cdsr_case_add_anchor(&c, "Desk40", "XMinYMostFn", (cdsr_vec2_t){1, 1}), 0);
    assert_ptr_equal(c.anchors[120].entity, c.anchors[119].entity);
    assert_int_equal(cdsr_case_set_fact_text(&c, 0, "(isa Desk1 Table)"), 0);
    assert_string_equal(c.facts[0].text, "(isa Desk1 Table)");
    assert_string_equal(c.facts[1].text, "(isa Desk2 Desk)");
    char too_long[CDSR_CASE_FACT_MAX + 1];
    memset(too_long, 'x', CDSR_CASE_FACT_MAX);
    too_long[CDSR_CASE_FACT_MAX] = '\0';
    assert_int_equal(cdsr_case_set_fact_text(&c, 1, too_long), -1);
    assert_string_equal(c.facts[1].text, "(isa Desk2 Desk)");
    assert_int_equal(cdsr_case_set_fact_text(&c, 40, "(isa A B)"), -1);
    cdsr_case_clear(&c);
    cdsr_case_clear(&before);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_read_facts_strengths_and_directives),
        cmocka_unit_test(test_errors_name_line_and_column),
        cmocka_unit_test(test_write_then_read_is_identity),
        cmocka_unit_test(test_strings_shared_and_compacted),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
