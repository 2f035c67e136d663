/* The one JSON string escaper (lib/json.h), byte by byte. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <cmocka.h>

#include "json.h"

static void check(const char *in, const char *want)
{
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    assert_non_null(f);
    assert_int_equal(cdsr_json_string(f, in), 0);
    fclose(f);
    assert_string_equal(buf, want);
    free(buf);
}

static void test_escapes(void **state)
{
    (void)state;
    check("plain", "\"plain\"");
    check("a \"q\" \\ b", "\"a \\\"q\\\" \\\\ b\"");
    check("line\nnext\ttab", "\"line\\nnext\\ttab\"");
    check("\x01\x1f\r", "\"\\u0001\\u001f\\u000d\"");
    check("caf\xc3\xa9", "\"caf\xc3\xa9\"");
    check("", "\"\"");
    check(NULL, "\"\"");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_escapes),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
