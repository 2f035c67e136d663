/* The evaluation protocol (tools/eval/protocol.h) on three small rooms
 * written here, whose regions and annotations are rectangles worked out by
 * hand, with the truth map source. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <cmocka.h>

#include "services/sme/transfer/transfer.h"
#include "tools/eval/protocol.h"
#include "tools/eval/results.h"

/* A 10 x 8 room, desks in a column, front on the left wall. The taught
 * front is the left half: (0,8) (0,0) (5,0) (5,8), area 40, by anchors of
 * the room alone. Annotator u1 drew [0,4]x[0,8] (32 m²), u2 [0,5]x[0,8]. */
static const char *ROOM_TEXT =
    "room %s\n"
    "kind classroom\n"
    "outline 0 0 %g 0 %g 8 0 8\n"
    "type Desk 0.6 1.2 unseen\n"
    "type Whiteboard 0.1 2 seen\n"
    "object Desk1 Desk 3 2 180\n"
    "object Desk2 Desk 3 4 180\n"
    "object Desk3 Desk 3 6 180\n"
    "%s"
    "object Whiteboard1 Whiteboard 0.1 4 0\n"
    "region CDSR1 FrontRegion\n"
    "boundary (YMaxXFewestFn Room) (YMinXFewestFn Room)\n"
    "boundary (YMinXFewestFn Room) (XMidYFewestFn Room)\n"
    "boundary (XMidYFewestFn Room) (XMidYMostFn Room)\n"
    "annotation FrontRegion u1 0 0 4 0 4 8 0 8\n"
    "annotation FrontRegion u2 0 0 5 0 5 8 0 8\n";

static char dir[64];

static void write_room(const char *name, double width, const char *extra)
{
    char path[128];
    snprintf(path, sizeof path, "%s/%s.world", dir, name);
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fprintf(f, ROOM_TEXT, name, width, width, extra);
    fclose(f);
}

static int setup(void **state)
{
    (void)state;
    snprintf(dir, sizeof dir, "/tmp/cdsr-test-eval-XXXXXX");
    if (!mkdtemp(dir)) return -1;
    write_room("alpha", 10, "");
    write_room("beta", 10, "");
    write_room("gamma", 12, "object Desk4 Desk 5 4 180\n");
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    const char *names[] = {"alpha", "beta", "gamma"};
    char path[128];
    for (int i = 0; i < 3; i++) {
        snprintf(path, sizeof path, "%s/%s.world", dir, names[i]);
        unlink(path);
    }
    rmdir(dir);
    return 0;
}

static void load(cdsr_eval_rooms_t *rooms, cdsr_library_t *lib)
{
    char err[CDSR_EVAL_ERROR_MAX] = "";
    assert_int_equal(cdsr_eval_rooms_load(rooms, dir, err, sizeof err), 3);
    for (int i = 0; i < 3; i++)
        if (!rooms->rooms[i].world) fail_msg("%s", rooms->rooms[i].error);
    assert_int_equal(cdsr_eval_rooms_build(rooms, CDSR_EVAL_SOURCE_TRUTH, NULL, 1, NULL, NULL), 3);
    int n = cdsr_eval_library_of_rooms(rooms, lib, err, sizeof err);
    if (n < 0) fail_msg("%s", err);
    assert_int_equal(n, 3);
}

static const cdsr_eval_row_t *find_row(const cdsr_eval_results_t *res, const char *room, cdsr_eval_kind_t kind,
                                       const char *base, const char *annotator)
{
    for (int i = 0; i < res->nrows; i++) {
        const cdsr_eval_row_t *r = &res->rows[i];
        if (strcmp(r->room, room) == 0 && r->kind == kind && strcmp(r->base, base) == 0 &&
            strcmp(r->annotator, annotator) == 0)
            return r;
    }
    fail_msg("no row %s %d %s %s", room, kind, base, annotator);
    return NULL;
}

static void test_manual_polygon_from_the_case(void **state)
{
    (void)state;
    cdsr_eval_rooms_t rooms;
    cdsr_library_t lib;
    load(&rooms, &lib);
    const cdsr_eval_room_t *alpha = &rooms.rooms[0];
    assert_string_equal(alpha->world->name, "alpha");
    cdsr_polygon_t p;
    char why[256] = "";
    assert_int_equal(cdsr_eval_manual_polygon(&alpha->world->regions[0], &alpha->kase, &p, why, sizeof why), 0);
    assert_float_equal(cdsr_polygon_area(&p), 40.0, 1e-9);
    assert_true(cdsr_polygon_signed_area(&p) > 0);
    /* A case without the anchors: no polygon, and why. */
    cdsr_case_t empty;
    cdsr_case_init(&empty);
    assert_int_equal(cdsr_eval_manual_polygon(&alpha->world->regions[0], &empty, &p, why, sizeof why), -1);
    assert_non_null(strstr(why, "(YMaxXFewestFn Room) is not in the case"));
    cdsr_library_free(&lib);
    cdsr_eval_rooms_free(&rooms);
}

static void test_rows_and_hand_computed_scores(void **state)
{
    (void)state;
    cdsr_eval_rooms_t rooms;
    cdsr_library_t lib;
    load(&rooms, &lib);
    cdsr_eval_results_t res;
    cdsr_eval_results_init(&res, "truth");
    char err[CDSR_EVAL_ERROR_MAX] = "";
    int n = cdsr_eval_run(&rooms, &lib, NULL, &res, err, sizeof err);
    if (n < 0) fail_msg("%s", err);
    assert_int_equal(n, 3);
    /* per room: 2 bases x 2 annotators transferred, 2 chosen, 2 combined, 2 manual, 2 room,
     * and each annotator's drawing against the other's */
    assert_int_equal(res.nrows, 3 * (4 + 2 + 2 + 2 + 2 + 2));

    /* manual in alpha: 32/40 and 32/32; 40/40 and 40/40 */
    const cdsr_eval_row_t *r = find_row(&res, "alpha", CDSR_EVAL_MANUAL, "alpha", "u1");
    assert_float_equal(r->p, 0.8, 1e-12);
    assert_float_equal(r->r, 1.0, 1e-12);
    assert_float_equal(r->found_area, 40.0, 1e-9);
    assert_float_equal(r->truth_area, 32.0, 1e-9);
    r = find_row(&res, "alpha", CDSR_EVAL_MANUAL, "alpha", "u2");
    assert_float_equal(r->p, 1.0, 1e-12);
    /* the whole room: 32/80, 1; gamma's room is 12 wide: 40/96 */
    r = find_row(&res, "alpha", CDSR_EVAL_ROOM, "", "u1");
    assert_float_equal(r->p, 0.4, 1e-12);
    assert_float_equal(r->r, 1.0, 1e-12);
    r = find_row(&res, "gamma", CDSR_EVAL_ROOM, "", "u2");
    assert_float_equal(r->p, 40.0 / 96.0, 1e-12);
    /* another person: u1's 32 m2 against u2's 40, u2's against u1's */
    r = find_row(&res, "alpha", CDSR_EVAL_PERSON, "u1", "u2");
    assert_float_equal(r->p, 1.0, 1e-12);
    assert_float_equal(r->r, 0.8, 1e-12);
    r = find_row(&res, "alpha", CDSR_EVAL_PERSON, "u2", "u1");
    assert_float_equal(r->p, 0.8, 1e-12);
    assert_float_equal(r->r, 1.0, 1e-12);
    /* transferred into alpha from beta: anchors evaluated in alpha give
     * alpha's own half; into gamma (12 wide) the half is 48 m²: u1 32/48. */
    r = find_row(&res, "alpha", CDSR_EVAL_TRANSFERRED, "beta", "u1");
    assert_string_equal(r->status, "ok");
    assert_float_equal(r->p, 0.8, 1e-9);
    assert_float_equal(r->r, 1.0, 1e-9);
    r = find_row(&res, "gamma", CDSR_EVAL_TRANSFERRED, "alpha", "u1");
    assert_float_equal(r->found_area, 48.0, 1e-9);
    assert_float_equal(r->p, 32.0 / 48.0, 1e-9);
    cdsr_eval_results_clear(&res);
    cdsr_library_free(&lib);
    cdsr_eval_rooms_free(&rooms);
}

/* The chosen base is derived from the per-base transfers; it must be what
 * the query path answers itself, and so must the combined row (two bases
 * answer here: too few to combine, so the chosen base's polygon). */
/* What the query path answers for room's front, the room kept out of its
 * bases as the evaluation keeps it. */
static void query_front(const cdsr_library_t *lib, const cdsr_eval_room_t *room, cdsr_transfer_result_t *t)
{
    cdsr_transfer_options_t o;
    cdsr_transfer_options_default(&o);
    o.exclude_base = room->world->name;
    assert_int_equal(cdsr_transfer_find(lib, &room->target, "FrontRegion", NULL, &o, t), CDSR_TRANSFER_OK);
}

static void test_chosen_is_what_the_query_path_answers(void **state)
{
    (void)state;
    cdsr_eval_rooms_t rooms;
    cdsr_library_t lib;
    load(&rooms, &lib);
    cdsr_eval_results_t res;
    cdsr_eval_results_init(&res, "truth");
    char err[CDSR_EVAL_ERROR_MAX] = "";
    assert_int_equal(cdsr_eval_run(&rooms, &lib, NULL, &res, err, sizeof err), 3);
    for (int i = 0; i < rooms.nrooms; i++) {
        const cdsr_eval_room_t *room = &rooms.rooms[i];
        cdsr_transfer_result_t t;
        query_front(&lib, room, &t);
        const cdsr_eval_row_t *r = find_row(&res, room->world->name, CDSR_EVAL_CHOSEN, t.base_room, "u1");
        assert_string_equal(r->status, "ok");
        assert_float_equal(r->found_area, cdsr_polygon_area(&t.polygon), 1e-9);
        assert_int_equal(t.combined, 0);
        r = find_row(&res, room->world->name, CDSR_EVAL_COMBINED, t.base_room, "u1");
        assert_float_equal(r->found_area, cdsr_polygon_area(&t.polygon), 1e-9);
    }
    cdsr_eval_results_clear(&res);
    cdsr_library_free(&lib);
    cdsr_eval_rooms_free(&rooms);
}

/* Taught both ways (cdsr-eval --taught-from both, its default), each base
 * teaches the front twice: by hand as CDSR1 and from its drawings as
 * CDSR1Drawn (library.h's teachings), and each teaching answers. */
static void test_taught_both_ways(void **state)
{
    (void)state;
    cdsr_eval_rooms_t rooms;
    cdsr_library_t lib;
    char err[CDSR_EVAL_ERROR_MAX] = "";
    assert_int_equal(cdsr_eval_rooms_load(&rooms, dir, err, sizeof err), 3);
    assert_int_equal(cdsr_eval_rooms_build(&rooms, CDSR_EVAL_SOURCE_TRUTH, NULL, 1, NULL, NULL), 3);
    rooms.with_drawings = true;
    int n = cdsr_eval_library_of_rooms(&rooms, &lib, err, sizeof err);
    if (n < 0) fail_msg("%s", err);
    assert_int_equal(n, 3);
    for (int i = 0; i < 3; i++) {
        const cdsr_library_region_t *t[4];
        assert_int_equal(cdsr_library_entry_teachings(lib.entries[i], "FrontRegion", t, 4), 2);
        assert_string_equal(t[0]->entity, "CDSR1");
        assert_string_equal(t[1]->entity, "CDSR1Drawn");
        /* by hand the room's left half, 5 m of its width, on the room's
         * anchors; the drawings' teaching follows u1's 4 m or u2's 5 m on
         * the desks' and the room's anchors: another boundary */
        bool same = t[0]->nsegments == t[1]->nsegments;
        for (int k = 0; same && k < t[0]->nsegments; k++)
            same = strcmp(t[0]->seg[k].from, t[1]->seg[k].from) == 0 && strcmp(t[0]->seg[k].to, t[1]->seg[k].to) == 0;
        assert_false(same);
    }
    cdsr_eval_results_t res;
    cdsr_eval_results_init(&res, "truth");
    assert_int_equal(cdsr_eval_run(&rooms, &lib, NULL, &res, err, sizeof err), 3);
    /* each room from the other two, each teaching, each annotator */
    int transferred = 0;
    for (int i = 0; i < res.nrows; i++)
        transferred += res.rows[i].kind == CDSR_EVAL_TRANSFERRED;
    assert_int_equal(transferred, 3 * 2 * 2 * 2);
    /* and the chosen and combined answers are the query path's over the
     * teachings */
    for (int i = 0; i < rooms.nrooms; i++) {
        const cdsr_eval_room_t *room = &rooms.rooms[i];
        cdsr_transfer_result_t t;
        query_front(&lib, room, &t);
        assert_int_equal(t.bases_tried, 2);
        assert_non_null(strstr(t.message, "2 bases tried (4 teachings)"));
        const cdsr_eval_row_t *r = find_row(&res, room->world->name, CDSR_EVAL_COMBINED, t.base_room, "u1");
        assert_float_equal(r->found_area, cdsr_polygon_area(&t.polygon), 1e-9);
    }
    cdsr_eval_results_clear(&res);
    cdsr_library_free(&lib);
    cdsr_eval_rooms_free(&rooms);
}

/* Whether some fact or anchor of c names name. */
static bool case_mentions(const cdsr_case_t *c, const char *name)
{
    for (int k = 0; k < c->nfacts; k++)
        if (strstr(c->facts[k].text, name)) return true;
    for (int k = 0; k < c->nanchors; k++)
        if (strstr(c->anchors[k].entity, name)) return true;
    return false;
}

/* A target is known only through perception: a world `group` of two of
 * alpha's three desks (no computed group equals it, so cdsr_qsr would add
 * it given the world) and a world room name reach alpha's base case and
 * not its target case, which is the case of the map alone. */
static void test_target_case_holds_nothing_of_the_world(void **state)
{
    (void)state;
    char path[128];
    snprintf(path, sizeof path, "%s/alpha.world", dir);
    FILE *f = fopen(path, "a");
    assert_non_null(f);
    fputs("group FrontDesks Desk Desk1 Desk2\n", f);
    fclose(f);
    cdsr_eval_rooms_t rooms;
    cdsr_library_t lib;
    load(&rooms, &lib);
    const cdsr_eval_room_t *alpha = &rooms.rooms[0];
    assert_string_equal(alpha->world->name, "alpha");
    assert_true(case_mentions(&alpha->kase, "FrontDesks"));
    assert_false(case_mentions(&alpha->target, "FrontDesks"));
    cdsr_case_t plain;
    char err[CDSR_EVAL_ERROR_MAX] = "";
    assert_int_equal(cdsr_eval_target_case_of_map("alpha", alpha->map, &plain, err, sizeof err), 0);
    assert_int_equal(alpha->target.nfacts, plain.nfacts);
    for (int k = 0; k < plain.nfacts; k++) assert_string_equal(alpha->target.facts[k].text, plain.facts[k].text);
    assert_string_equal(alpha->target.room, "Room");
    cdsr_case_clear(&plain);
    cdsr_library_free(&lib);
    cdsr_eval_rooms_free(&rooms);
    write_room("alpha", 10, "");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_manual_polygon_from_the_case),
        cmocka_unit_test(test_rows_and_hand_computed_scores),
        cmocka_unit_test(test_chosen_is_what_the_query_path_answers),
        cmocka_unit_test(test_target_case_holds_nothing_of_the_world),
        cmocka_unit_test(test_taught_both_ways),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
