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
    assert_int_equal(cdsr_case_add_fact(&c, "(xZeroYPlus A B)", true, 0.25), 0);
    assert_int_equal(cdsr_case_add_anchor(&c, "A", "XMaxYMostFn", (cdsr_vec2_t){0.1, 1.0 / 3.0}), 0);
    FILE *f = tmpfile();
    assert_int_equal(cdsr_case_write(&c, f), 0);
    rewind(f);
    char err[CDSR_CASE_ERROR_MAX];
    assert_int_equal(cdsr_case_read(&d, f, "x", err), 0);
    assert_int_equal(d.nfacts, 1);
    assert_float_equal(d.facts[0].strength, 0.25, 1e-9);
    assert_float_equal(d.anchors[0].point.y, 1.0 / 3.0, 0);
    assert_float_equal(d.room_polygon.v[2].x, 0.1, 0);
    assert_string_equal(d.room, "Room");
    assert_true(cdsr_case_equal(&c, &d));
    d.anchors[0].point.x = 0.2;
    assert_false(cdsr_case_equal(&c, &d));
    d.anchors[0].point.x = 0.1;
    d.facts[0].strength = 0.5;
    assert_false(cdsr_case_equal(&c, &d));
    d.facts[0].strength = 0.25;
    assert_int_equal(cdsr_case_add_fact(&d, "(isa B Desk)", false, 0), 0);
    assert_false(cdsr_case_equal(&c, &d));
    fclose(f);
    cdsr_case_clear(&c);
    cdsr_case_clear(&d);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_read_facts_strengths_and_directives),
        cmocka_unit_test(test_errors_name_line_and_column),
        cmocka_unit_test(test_write_then_read_is_identity),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
