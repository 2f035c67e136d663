/* Rows (services/qsr/qsr_rows.c) and teaching through perception
 * (qsr_teach.c) on small classrooms written as world files. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "services/qsr/qsr.h"

/* Three rows of three desks (0.6 deep, 1.2 wide, 1.5 m apart), each with
 * a chair 0.58 m behind it, facing a whiteboard on the wall x = 0. */
static const char *ROOM =
    "room test-rows\nkind classroom\n"
    "type Desk 0.60 1.20 unseen\ntype Chair 0.45 0.45 unseen\ntype Whiteboard 0.05 2.40 unseen\n"
    "outline 0 0 8 0 8 6 0 6\n"
    "object Desk1 Desk 3 1.5 180\nobject Desk2 Desk 3 3 180\nobject Desk3 Desk 3 4.5 180\n"
    "object Desk4 Desk 4.6 1.5 180\nobject Desk5 Desk 4.6 3 180\nobject Desk6 Desk 4.6 4.5 180\n"
    "object Chair1 Chair 3.58 1.5 180\nobject Chair2 Chair 3.58 3 180\nobject Chair3 Chair 3.58 4.5 180\n"
    "object Chair4 Chair 5.18 1.5 180\nobject Chair5 Chair 5.18 3 180\nobject Chair6 Chair 5.18 4.5 180\n"
    "object Desk7 Desk 6.2 1.5 180\nobject Desk8 Desk 6.2 3 180\nobject Desk9 Desk 6.2 4.5 180\n"
    "object Chair7 Chair 6.78 1.5 180\nobject Chair8 Chair 6.78 3 180\nobject Chair9 Chair 6.78 4.5 180\n"
    "object Whiteboard1 Whiteboard 0.03 3 0\n"
    "group Front Desk Desk1 Desk2 Desk3\n"
    "group Both Desk Desk1 Desk2 Desk3 Desk4 Desk5 Desk6\n"
    "group Odd Desk Desk1 Desk2 Desk4\n"
    "group Square Desk Desk1 Desk2 Desk4 Desk5\n"
    "region CDSR1 FrontRowsRegion\n"
    "boundary (YMaxXFewestFn Both) (YMinXFewestFn Both)\nboundary (YMinXFewestFn Both) (YMinXMostFn Both)\n"
    "boundary (YMinXMostFn Both) (YMaxXMostFn Both)\nboundary (YMaxXMostFn Both) (YMaxXFewestFn Both)\n"
    "region CDSR2 OddRegion\n"
    "boundary (YMinXFewestFn Odd) (YMinXMostFn Odd)\nboundary (YMinXMostFn Odd) (YMaxXFewestFn Odd)\n"
    "boundary (YMaxXFewestFn Odd) (YMinXFewestFn Odd)\n"
    "region CDSR3 MidRegion\n"
    "boundary (XMidYMostFn Square) (YMinXFewestFn Square)\nboundary (YMinXFewestFn Square) (YMinXMostFn Square)\n"
    "boundary (YMinXMostFn Square) (XMidYMostFn Square)\n"
    "region CDSR4 FirstRowRegion\n"
    "boundary (YMaxXFewestFn Front) (YMinXFewestFn Front)\nboundary (YMinXFewestFn Front) (YMinXMostFn Front)\n"
    "boundary (YMinXMostFn Front) (YMaxXFewestFn Front)\n";

static cdsr_world_t *world_of(const char *text, const char *file)
{
    cdsr_world_t *w = NULL;
    char err[CDSR_WORLD_ERROR_MAX] = "";
    if (cdsr_world_parse(text, file, &w, err) != CDSR_WORLD_OK)
        fail_msg("%s", err);
    return w;
}

static cdsr_world_t *room_world(void) { return world_of(ROOM, "test-rows.world"); }

static bool has(const cdsr_case_t *c, const char *text)
{
    for (int i = 0; i < c->nfacts; i++)
        if (strcmp(c->facts[i].text, text) == 0)
            return true;
    return false;
}

/* The name of the group of type TYPE that has member, or NULL. */
static const char *group_with(const cdsr_case_t *c, const char *type, const char *member, char *buf)
{
    for (int i = 0; i < c->nfacts; i++) {
        char g[64], m[64], isa[160];
        if (sscanf(c->facts[i].text, "(groupMember %63s %63[^)])", g, m) != 2 || strcmp(m, member) != 0)
            continue;
        snprintf(isa, sizeof isa, "(isa %s %s)", g, type);
        if (has(c, isa)) {
            strcpy(buf, g);
            return buf;
        }
    }
    return NULL;
}

/* Relations between a and b, either way. */
static int related(const cdsr_case_t *c, const char *a, const char *b)
{
    int n = 0;
    for (int i = 0; i < c->nfacts; i++) {
        char r[64], x[64], y[64];
        if (!c->facts[i].has_strength || sscanf(c->facts[i].text, "(%63s %63s %63[^)])", r, x, y) != 3)
            continue;
        n += (strcmp(x, a) == 0 && strcmp(y, b) == 0) || (strcmp(x, b) == 0 && strcmp(y, a) == 0);
    }
    return n;
}

/* The world's map turned by angle about the origin, mirrored first (x -> -x) when asked. */
static void transform(cdsr_map_t *m, double angle, bool mirror)
{
    double co = cos(angle), si = sin(angle);
#define T(p)                                                                                                   \
    do {                                                                                                       \
        double x = mirror ? -(p).x : (p).x, y = (p).y;                                                         \
        (p).x = co * x - si * y;                                                                               \
        (p).y = si * x + co * y;                                                                               \
    } while (0)
    for (int i = 0; i < m->nsegments; i++) {
        T(m->segments[i].a);
        T(m->segments[i].b);
    }
    for (int i = 0; i < m->nobjects; i++)
        for (int k = 0; k < m->objects[i].footprint.n; k++)
            T(m->objects[i].footprint.v[k]);
#undef T
}

/* m's case into c with the default options (the test fails on an error). */
static void check_extract(const cdsr_map_t *m, cdsr_case_t *c, cdsr_qsr_report_t *rep)
{
    cdsr_qsr_options_t opt;
    cdsr_qsr_options_default(&opt);
    char err[CDSR_QSR_ERROR_MAX] = "";
    if (cdsr_qsr_extract(m, &opt, c, rep, err) != 0)
        fail_msg("%s", err);
}

static void check_rows(const cdsr_map_t *m)
{
    cdsr_case_t c;
    cdsr_case_init(&c);
    cdsr_qsr_report_t rep;
    check_extract(m, &c, &rep);
    /* Three rows of desks and three of chairs; no desk, chair, desk line. */
    assert_int_equal(rep.nrows, 6);
    char front[64], back[64], chairs[64];
    assert_non_null(group_with(&c, "DeskRow", "Desk1", front));
    assert_non_null(group_with(&c, "DeskRow", "Desk4", back));
    assert_non_null(group_with(&c, "ChairRow", "Chair1", chairs));
    assert_string_not_equal(front, back);
    assert_null(group_with(&c, "DeskRow", "Chair1", (char[64]){0}));
    /* The row nearest the board is related to it, the other is not; the
     * front desks' chairs stand between the two desk rows. */
    assert_int_equal(related(&c, front, "Whiteboard1"), 2);
    assert_int_equal(related(&c, back, "Whiteboard1"), 0);
    assert_int_equal(related(&c, front, chairs), 2);
    assert_true(related(&c, back, chairs) >= 1);
    /* A row stands for its desks: no row speaks of a desk of another row. */
    assert_int_equal(related(&c, front, "Desk4"), 0);
    /* The halves of the three desk rows: the first row and the last, not
     * the middle one; the near half is the one related to the board, and
     * the two halves are related to each other though the middle row
     * stands between them. */
    char near[64], far[64];
    assert_non_null(group_with(&c, "DeskRows", "Desk1", near));
    assert_non_null(group_with(&c, "DeskRows", "Desk7", far));
    assert_null(group_with(&c, "DeskRows", "Desk4", (char[64]){0}));
    assert_non_null(group_with(&c, "ChairRows", "Chair7", (char[64]){0}));
    assert_int_equal(related(&c, near, "Whiteboard1"), 2);
    assert_int_equal(related(&c, far, "Whiteboard1"), 0);
    assert_int_equal(related(&c, near, far), 2);
    assert_int_equal(related(&c, near, front), 0);
    cdsr_case_clear(&c);
}

static void test_rows_in_any_frame(void **state)
{
    (void)state;
    cdsr_world_t *w = room_world();
    cdsr_map_t *m = cdsr_map_new();
    const double angles[] = {0.0, 0.5236, -1.1, 3.0};
    for (int k = 0; k < 4; k++)
        for (int mirror = 0; mirror < 2; mirror++) {
            assert_int_equal(cdsr_map_from_world(m, w), 0);
            transform(m, angles[k], mirror);
            check_rows(m);
        }
    cdsr_map_free(m);
    cdsr_world_free(w);
}

/* A desk 0.04 m off the line is in it; 0.1 m off it is not. */
static void test_row_tolerance(void **state)
{
    (void)state;
    cdsr_world_t *w = room_world();
    cdsr_map_t *m = cdsr_map_new();
    cdsr_qsr_options_t opt;
    cdsr_qsr_options_default(&opt);
    cdsr_case_t c;
    cdsr_case_init(&c);
    cdsr_qsr_report_t rep;
    char err[CDSR_QSR_ERROR_MAX] = "", g[64];
    for (int pass = 0; pass < 2; pass++) {
        assert_int_equal(cdsr_map_from_world(m, w), 0);
        double dx = pass == 0 ? 0.04 : 0.10;
        for (int k = 0; k < m->objects[1].footprint.n; k++)   /* Desk2 */
            m->objects[1].footprint.v[k].x += dx;
        assert_int_equal(cdsr_qsr_extract(m, &opt, &c, &rep, err), 0);
        if (pass == 0) {
            assert_int_equal(rep.nrows, 6);
            assert_non_null(group_with(&c, "DeskRow", "Desk2", g));
        } else {
            /* Its row is gone, and so is its chairs' row, whose strip it
             * now reaches into (its back edge at x = 3.4, theirs at 3.355). */
            assert_int_equal(rep.nrows, 4);
            assert_null(group_with(&c, "DeskRow", "Desk2", g));
        }
    }
    cdsr_case_clear(&c);
    cdsr_map_free(m);
    cdsr_world_free(w);
}

static void test_regions_taught_on_rows(void **state)
{
    (void)state;
    cdsr_world_t *w = room_world();
    cdsr_map_t *m = cdsr_map_new();
    assert_int_equal(cdsr_map_from_world(m, w), 0);
    cdsr_qsr_options_t opt;
    cdsr_qsr_options_default(&opt);
    cdsr_case_t c;
    cdsr_case_init(&c);
    char err[CDSR_QSR_ERROR_MAX] = "", notes[1024] = "", front[64], back[64], want[256];
    assert_int_equal(cdsr_qsr_extract(m, &opt, &c, NULL, err), 0);
    cdsr_qsr_input_t in = cdsr_qsr_input_of_map(m);
    assert_int_equal(cdsr_qsr_add_perceived_regions(&c, &in, w, &opt, notes, sizeof notes, err), 3);
    /* The first row is also the near half of the rows (same members): the
     * half is taught on, as it says where in the rows it lies. */
    assert_non_null(group_with(&c, "DeskRows", "Desk1", front));
    assert_non_null(group_with(&c, "DeskRow", "Desk4", back));
    /* Both rows: the front corners on the front row (its half), the back ones on the back row. */
    snprintf(want, sizeof want, "(boundarySegment CDSR1 (YMaxXFewestFn %s) (YMinXFewestFn %s))", front, front);
    assert_true(has(&c, want));
    snprintf(want, sizeof want, "(boundarySegment CDSR1 (YMinXFewestFn %s) (YMinXMostFn %s))", front, back);
    assert_true(has(&c, want));
    /* Desks 1, 2 and 4 are no union of rows: their own corners. */
    assert_true(has(&c, "(boundarySegment CDSR2 (YMinXFewestFn Desk1) (YMinXMostFn Desk4))"));
    assert_true(has(&c, "(boundarySegment CDSR2 (YMinXMostFn Desk4) (YMaxXFewestFn Desk2))"));
    /* The middle of the top edge of desks 1, 2, 4 and 5 (no union of rows)
     * is on no desk. */
    assert_false(has(&c, "(regionType CDSR3 MidRegion)"));
    assert_non_null(strstr(notes, "CDSR3 MidRegion: (XMidYMostFn Square)"));
    assert_null(strchr(notes, '\n'));
    snprintf(want, sizeof want, "(boundarySegment CDSR4 (YMaxXFewestFn %s) (YMinXFewestFn %s))", front, front);
    assert_true(has(&c, want));
    cdsr_case_clear(&c);
    cdsr_map_free(m);
    cdsr_world_free(w);
}

/* Which rows make one set (qsr_rows.c): a long row of six chairs, and in
 * its span two short rows of three, as at a lab's meeting table beside its
 * row of desk chairs; and, apart, two uneven rows of stools (four and
 * three) one behind the other. */
static const char *SETS =
    "room test-sets\nkind lab\n"
    "type Chair 0.30 0.30 unseen\ntype Stool 0.30 0.30 unseen\n"
    "outline 0 0 16 0 16 6 0 6\n"
    "object Long1 Chair 1.1 1 0\nobject Long2 Chair 2.1 1 0\nobject Long3 Chair 3.1 1 0\n"
    "object Long4 Chair 4.1 1 0\nobject Long5 Chair 5.1 1 0\nobject Long6 Chair 6.1 1 0\n"
    "object Near1 Chair 3 3 0\nobject Near2 Chair 4 3 0\nobject Near3 Chair 5 3 0\n"
    "object Far1 Chair 3 4.5 0\nobject Far2 Chair 4 4.5 0\nobject Far3 Chair 5 4.5 0\n"
    "object Four1 Stool 10 1 0\nobject Four2 Stool 11 1 0\nobject Four3 Stool 12 1 0\nobject Four4 Stool 13 1 0\n"
    "object Three1 Stool 10 2.5 0\nobject Three2 Stool 11 2.5 0\nobject Three3 Stool 12 2.5 0\n";

static void test_row_sets(void **state)
{
    (void)state;
    cdsr_world_t *w = world_of(SETS, "test-sets.world");
    cdsr_map_t *m = cdsr_map_new();
    assert_int_equal(cdsr_map_from_world(m, w), 0);
    cdsr_case_t c;
    cdsr_case_init(&c);
    cdsr_qsr_report_t rep;
    check_extract(m, &c, &rep);
    char lng[64], near[64], far[64], four[64], three[64];
    assert_int_equal(rep.nrows, 5);
    /* The short rows overlap the long one by 2 m of its 5: a set of their
     * own, whose halves are each of them; the long row is a set of one.
     * (Counted with the long row, the near short row was in no half.) */
    assert_non_null(group_with(&c, "ChairRows", "Long1", lng));
    assert_non_null(group_with(&c, "ChairRows", "Near1", near));
    assert_non_null(group_with(&c, "ChairRows", "Far1", far));
    assert_string_not_equal(near, far);
    assert_string_not_equal(lng, near);
    assert_string_not_equal(lng, far);
    /* The uneven stools overlap by 2 m of the longer's 3: one set, whose
     * halves are the two rows. */
    assert_non_null(group_with(&c, "StoolRows", "Four1", four));
    assert_non_null(group_with(&c, "StoolRows", "Three1", three));
    assert_string_not_equal(four, three);
    assert_int_equal(related(&c, four, three), 2);
    cdsr_case_clear(&c);
    cdsr_map_free(m);
    cdsr_world_free(w);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_rows_in_any_frame),
        cmocka_unit_test(test_row_tolerance),
        cmocka_unit_test(test_regions_taught_on_rows),
        cmocka_unit_test(test_row_sets),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
