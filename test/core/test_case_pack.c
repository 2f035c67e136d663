/* lib/case_pack.h: a packed case unpacks to the same case, lines and
 * columns included, for texts the notation spaces and texts it does not,
 * and for every room of the dataset's library; and it is smaller. */
#include <dirent.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>
#include <cmocka.h>

#include "case_pack.h"

static void assert_same_case(const cdsr_case_t *a, const cdsr_case_t *b)
{
    assert_true(cdsr_case_equal(a, b));
    for (int i = 0; i < a->nfacts; i++) {
        assert_int_equal(a->facts[i].line, b->facts[i].line);
        assert_int_equal(a->facts[i].col, b->facts[i].col);
    }
}

static cdsr_case_t *round_trip(const cdsr_case_t *c, cdsr_case_t *back)
{
    cdsr_case_pack_t *p = cdsr_case_pack(c);
    assert_non_null(p);
    assert_int_equal(cdsr_case_unpack(p, back), 0);
    cdsr_case_pack_free(p);
    return back;
}

static void test_texts_values_and_places_come_back(void **state)
{
    (void)state;
    cdsr_case_t c, back;
    cdsr_case_init(&c);
    strcpy(c.room, "Room");
    c.room_polygon.n = 3;
    c.room_polygon.v[0] = (cdsr_vec2_t){0, 0};
    c.room_polygon.v[1] = (cdsr_vec2_t){-0.0, 4.5};
    c.room_polygon.v[2] = (cdsr_vec2_t){3.25, 0};
    const char *texts[] = {
        "(xPlusYZero Desk1 Desk2)",
        "(boundarySegment R1 (XMaxYMostFn Desk1) (YMinXFewestFn Room))",
        "(f  a)",        /* two spaces: kept as text */
        "( f a )",       /* spaces inside the parentheses: kept as text */
        "bare",          /* not an expression */
        "(isa Desk1 Desk)",
        "(xPlusYZero Desk2 Desk1)",
    };
    for (int i = 0; i < 7; i++) {
        assert_int_equal(cdsr_case_add_fact(&c, texts[i], i % 2 == 0, i % 2 == 0 ? 0.1 * i : 0), 0);
        c.facts[i].line = i == 3 ? 2 : 10 + 3 * i; /* a line going back, too */
        c.facts[i].col = i == 4 ? 17 : 1;
    }
    assert_int_equal(cdsr_case_add_anchor(&c, "Desk1", "XMaxYMostFn", (cdsr_vec2_t){1.0 / 3.0, 2}), 0);
    assert_int_equal(cdsr_case_add_anchor(&c, "Desk1", "YMaxXMostFn", (cdsr_vec2_t){1.0 / 3.0, 2}), 0);
    assert_int_equal(cdsr_case_add_anchor(&c, "Room", "XMinYFewestFn", (cdsr_vec2_t){-0.0, 0.0}), 0);
    round_trip(&c, &back);
    assert_same_case(&c, &back);
    assert_string_equal(back.room, "Room");
    for (int i = 0; i < 7; i++)
        assert_string_equal(back.facts[i].text, texts[i]);
    assert_float_equal(back.facts[4].strength, 0.4, 0);
    assert_int_equal(back.facts[3].line, 2);
    assert_int_equal(back.facts[4].col, 17);
    /* -0.0 and 0.0 are two values: the sign comes back. */
    assert_true(signbit(back.anchors[2].point.x));
    assert_false(signbit(back.anchors[2].point.y));
    assert_true(signbit(back.room_polygon.v[1].x));
    cdsr_case_clear(&back);
    cdsr_case_clear(&c);
}

static void test_empty_case(void **state)
{
    (void)state;
    cdsr_case_t c, back;
    cdsr_case_init(&c);
    round_trip(&c, &back);
    assert_same_case(&c, &back);
    assert_int_equal(back.nfacts, 0);
    assert_int_equal(back.nanchors, 0);
    assert_int_equal(back.room_polygon.n, 0);
    cdsr_case_clear(&back);
}

/* The case's own footprint: its arrays and its strings, once each. */
static size_t case_bytes(const cdsr_case_t *c)
{
    size_t n = (size_t)c->nfacts * sizeof *c->facts + (size_t)c->nanchors * sizeof *c->anchors;
    for (int i = 0; i < c->nfacts; i++)
        n += strlen(c->facts[i].text) + 1;
    return n;
}

static void test_every_library_room(void **state)
{
    (void)state;
    DIR *d = opendir("data/library");
    assert_non_null(d);
    struct dirent *de;
    int rooms = 0;
    while ((de = readdir(d))) {
        size_t len = strlen(de->d_name);
        if (len < 6 || strcmp(de->d_name + len - 5, ".case") != 0)
            continue;
        char path[512], err[CDSR_CASE_ERROR_MAX];
        snprintf(path, sizeof path, "data/library/%s", de->d_name);
        cdsr_case_t c, back;
        assert_int_equal(cdsr_case_load(&c, path, err), 0);
        cdsr_case_pack_t *p = cdsr_case_pack(&c);
        assert_non_null(p);
        assert_int_equal(cdsr_case_unpack(p, &back), 0);
        assert_same_case(&c, &back);
        /* Under a quarter of the case (4.4 to 9.1 times smaller here,
         * deflated), the anchor names not even counted. */
        if (c.nfacts > 100)
            assert_true(cdsr_case_pack_bytes(p) * 4 < case_bytes(&c));
        cdsr_case_pack_free(p);
        cdsr_case_clear(&back);
        cdsr_case_clear(&c);
        rooms++;
    }
    closedir(d);
    assert_true(rooms >= 18);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_texts_values_and_places_come_back),
        cmocka_unit_test(test_empty_case),
        cmocka_unit_test(test_every_library_room),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
