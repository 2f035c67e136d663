/* REGION_TEACH's fact conversion and cdsr-query's JSON. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "services/sme/transfer_msg.h"
#include "tools/query/query_json.h"

static void test_fact_round_trip(void **state)
{
    (void)state;
    cdsr_fact_t f;
    char err[256], text[256];
    assert_int_equal(cdsr_casemsg_fact_from_text("(boundarySegment R1 (YMaxXFewestFn  Room) (f (g a) b))", 1, 0.25,
                                                 &f, err, sizeof err),
                     0);
    assert_string_equal(f.predicate, "boundarySegment");
    assert_int_equal(f.nargs, 3);
    assert_string_equal(f.args[1], "(YMaxXFewestFn Room)");
    assert_string_equal(f.args[2], "(f (g a) b)");
    assert_true(f.has_strength);
    assert_float_equal(f.strength, 0.25, 0);
    assert_int_equal(cdsr_casemsg_fact_text(&f, text, sizeof text), 0);
    assert_string_equal(text, "(boundarySegment R1 (YMaxXFewestFn Room) (f (g a) b))");
    /* Exactly as long as the buffer allows, and one character more. */
    size_t n = strlen(text) + 1;
    assert_int_equal(cdsr_casemsg_fact_text(&f, text, n), 0);
    assert_int_equal(cdsr_casemsg_fact_text(&f, text, n - 1), -1);
    cdsr_casemsg_fact_free(&f);
    assert_int_equal(cdsr_casemsg_fact_from_text("(r a b c d e f g h i)", 0, 0, &f, err, sizeof err), -1);
    assert_int_equal(cdsr_casemsg_fact_from_text("r a b", 0, 0, &f, err, sizeof err), -1);
}

/* What fn writes, as a malloc'd string. */
static char *capture(void (*fn)(FILE *, void *), void *arg)
{
    FILE *f = tmpfile();
    fn(f, arg);
    long n = ftell(f);
    rewind(f);
    char *s = calloc((size_t)n + 1, 1);
    assert_int_equal(fread(s, 1, (size_t)n, f), (size_t)n);
    fclose(f);
    return s;
}

static void write_string(FILE *f, void *arg) { cdsr_json_string(f, arg); }

static void test_json_string_escapes(void **state)
{
    (void)state;
    char *s = capture(write_string, "a\"b\\c\nd\te\001");
    assert_string_equal(s, "\"a\\\"b\\\\c\\nd\\te\\u0001\"");
    free(s);
}

static void write_log(FILE *f, void *arg)
{
    cdsr_region_result_t *r = arg;
    cdsr_json_query_t q = {.query_id = 7, .request = "find", .region_type = "FrontRegion", .base_room = "",
                           .target_case = NULL};
    cdsr_json_log_line(f, 123, &q, "answered", 456, r, 2.0);
    cdsr_json_log_line(f, 124, &q, "timeout", 2000000, NULL, 0);
}

static void test_log_lines(void **state)
{
    (void)state;
    double xs[] = {0, 1, 1}, ys[] = {0, 0, 4};
    char *types[] = {"FrontRegion"};
    cdsr_region_result_t r = {.query_id = 7, .status = 0, .message = "from b", .region_type = "FrontRegion",
                              .npoints = 3, .xs = xs, .ys = ys, .base_room = "b", .mapping_rank = 0, .score = 0.5,
                              .ncorrespondences = 5, .ninferences = 4, .elapsed_us = 99, .ntypes = 1, .types = types};
    char *s = capture(write_log, &r);
    char *nl = strchr(s, '\n');
    assert_non_null(nl);
    assert_non_null(strchr(nl + 1, '\n'));
    *nl = '\0';
    assert_non_null(strstr(s, "\"utime\":123,\"query\":{\"query_id\":7,\"request\":\"find\""));
    assert_non_null(strstr(s, "\"target_case\":null"));
    assert_non_null(strstr(s, "\"outcome\":\"answered\",\"roundtrip_us\":456"));
    assert_non_null(strstr(s, "\"polygon\":[[0.000000,0.000000],[1.000000,0.000000],[1.000000,4.000000]]"));
    assert_non_null(strstr(s, "\"area\":2.000000"));
    assert_non_null(strstr(s, "\"status_name\":\"ok\""));
    assert_non_null(strstr(nl + 1, "\"outcome\":\"timeout\""));
    assert_non_null(strstr(nl + 1, "\"result\":null}"));
    free(s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_fact_round_trip),
        cmocka_unit_test(test_json_string_escapes),
        cmocka_unit_test(test_log_lines),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
