/* The world-file parser on hand-checked files, the broken-file corpus
 * (test/world/broken/NAME.world with the message NAME.expected, without the
 * leading "PATH:"), the type library, and every room in data/worlds.
 * Run from the repository root (make test-world does). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "world.h"

#define EPS 1e-9

static void assert_point(cdsr_vec2_t p, double x, double y)
{
    if (fabs(p.x - x) > 1e-6 || fabs(p.y - y) > 1e-6)
        fail_msg("point (%.9g, %.9g), expected (%.9g, %.9g)", p.x, p.y, x, y);
}

static void assert_segment(cdsr_segment_t s, double x0, double y0, double x1, double y1)
{
    assert_point(s.a, x0, y0);
    assert_point(s.b, x1, y1);
}

static cdsr_world_t *load_ok(const char *path)
{
    char err[CDSR_WORLD_ERROR_MAX];
    cdsr_world_t *w = NULL;
    cdsr_world_status_t st = cdsr_world_load(path, &w, err);
    if (st != CDSR_WORLD_OK)
        fail_msg("%s", err);
    assert_non_null(w);
    return w;
}

static void test_small_classroom(void **state)
{
    (void)state;
    cdsr_world_t *w = load_ok("test/world/good/small.world");
    assert_string_equal(w->name, "small-classroom");
    assert_string_equal(w->kind, "classroom");
    assert_string_equal(w->room_entity, "Room1");
    assert_int_equal(w->outline.n, 4);
    assert_float_equal(cdsr_polygon_signed_area(&w->outline), 24.0, EPS);

    /* Outline edges in order, the south one split by the door at x 1.5..2.5,
     * the east one by the door at y 0.55..1.45, then the extra wall. */
    assert_int_equal(w->nwalls, 7);
    assert_segment(w->walls[0], 0, 0, 1.5, 0);
    assert_segment(w->walls[1], 2.5, 0, 6, 0);
    assert_segment(w->walls[2], 6, 0, 6, 0.55);
    assert_segment(w->walls[3], 6, 1.45, 6, 4);
    assert_segment(w->walls[4], 6, 4, 0, 4);
    assert_segment(w->walls[5], 0, 4, 0, 0);
    assert_segment(w->walls[6], 3, 4, 3, 3.5);

    assert_int_equal(w->nobjects, 6);
    /* Desk heading 90: its 0.6 depth runs along y, its 1.2 width along x. */
    const cdsr_world_object_t *d1 = &w->objects[cdsr_world_find_object(w, "Desk1")];
    assert_string_equal(d1->type, "Desk");
    assert_float_equal(d1->pose.theta, M_PI / 2, EPS);
    assert_false(d1->laser_visible);
    assert_int_equal(d1->footprint.n, 4);
    assert_point(d1->footprint.v[0], 2.6, 1.7);
    assert_point(d1->footprint.v[1], 2.6, 2.3);
    assert_point(d1->footprint.v[2], 1.4, 2.3);
    assert_point(d1->footprint.v[3], 1.4, 1.7);
    /* Own size, visibility from its type (TeacherDesk: seen). */
    const cdsr_world_object_t *td = &w->objects[cdsr_world_find_object(w, "TD")];
    assert_true(td->laser_visible);
    assert_float_equal(td->pose.theta, -M_PI / 2, EPS);
    assert_float_equal(cdsr_polygon_area(&td->footprint), 0.7 * 1.5, 1e-9);
    assert_point(td->footprint.v[0], 2.25, 3.65);
    assert_point(td->footprint.v[2], 3.75, 2.95);
    /* A polygon footprint moved into the room frame. */
    const cdsr_world_object_t *bin = &w->objects[cdsr_world_find_object(w, "Bin1")];
    assert_int_equal(bin->footprint.n, 3);
    assert_point(bin->footprint.v[0], 5.3, 3.3);
    assert_point(bin->footprint.v[2], 5.5, 3.7);
    assert_true(bin->laser_visible);
    /* `unseen` overrides the Bin type's `seen`. */
    assert_false(w->objects[cdsr_world_find_object(w, "B2")].laser_visible);
    assert_int_equal(cdsr_world_find_object(w, "Nope"), -1);

    assert_int_equal(w->ngroups, 1);
    assert_string_equal(w->groups[0].type, "Desk");
    assert_int_equal(w->groups[0].nmembers, 2);
    assert_int_equal(w->groups[0].members[0], 0);
    assert_int_equal(w->groups[0].members[1], 1);

    assert_float_equal(w->tour_start.x, 1, EPS);
    assert_float_equal(w->tour_start.theta, 0, EPS);
    assert_int_equal(w->nwaypoints, 2);
    assert_point(w->waypoints[1], 5, 3);

    const cdsr_world_region_t *r = cdsr_world_find_region(w, "FrontRegion");
    assert_non_null(r);
    assert_null(cdsr_world_find_region(w, "BackRegion"));
    assert_string_equal(r->name, "CDSR1");
    assert_int_equal(r->nboundary, 3);
    /* Spaces inside the parentheses are normalised away. */
    assert_string_equal(r->boundary[2].anchor_from, "(XMaxYMostFn Group1)");
    assert_string_equal(r->boundary[2].anchor_to, "(XMinYMostFn Group1)");
    cdsr_polygon_t poly;
    assert_int_equal(cdsr_world_region_polygon(w, r, &poly), 0);
    /* Room corners top-left, top-right; then the desks' top edge ends
     * (the group's y band is 2.27..2.3; ties go to y = 2.3). */
    assert_int_equal(poly.n, 4);
    assert_point(poly.v[0], 0, 4);
    assert_point(poly.v[1], 6, 4);
    assert_point(poly.v[2], 4.6, 2.3);
    assert_point(poly.v[3], 1.4, 2.3);

    assert_int_equal(w->nannotations, 2);
    assert_string_equal(w->annotations[1].annotator, "bob");
    /* Given clockwise, stored counter-clockwise. */
    assert_float_equal(cdsr_polygon_signed_area(&w->annotations[1].polygon), 6.0, EPS);
    cdsr_world_free(w);
}

static void test_anchor_points(void **state)
{
    (void)state;
    char err[CDSR_WORLD_ERROR_MAX];
    cdsr_world_t *w;
    const char *text = "room r\nkind test\n"
                       "outline 0 0 6 0 6 4 0 4\n"
                       "type Square 1 1 seen\n"
                       "object Sq Square 3 2 45\n";
    assert_int_equal(cdsr_world_parse(text, "test/world/good/mem.world", &w, err), CDSR_WORLD_OK);
    cdsr_vec2_t p;
    /* The 45-degree square's x extent is +-0.7071 about 3; the band at max x
     * starts 0.0707 in, where its edges are 0.0707 above and below y = 2. */
    double h = sqrt(0.5);
    assert_int_equal(cdsr_world_anchor_point(w, "(YMaxXMostFn Sq)", &p), 0);
    assert_point(p, 3 + 0.9 * h, 2 + 0.1 * h);
    assert_int_equal(cdsr_world_anchor_point(w, "(YMinXMostFn Sq)", &p), 0);
    assert_point(p, 3 + 0.9 * h, 2 - 0.1 * h);
    assert_int_equal(cdsr_world_anchor_point(w, "(XMaxYMostFn Sq)", &p), 0);
    assert_point(p, 3 + 0.1 * h, 2 + 0.9 * h);
    assert_int_equal(cdsr_world_anchor_point(w, "(XMidYFewestFn Room)", &p), 0);
    assert_point(p, 3, 0);
    assert_int_equal(cdsr_world_anchor_point(w, "(YMinXFewestFn Room)", &p), 0);
    assert_point(p, 0, 0);
    assert_int_equal(cdsr_world_anchor_point(w, "(YMinXFewestFn Nobody)", &p), -1);
    assert_int_equal(cdsr_world_anchor_point(w, "(YMinFn Room)", &p), -1);
    cdsr_world_free(w);
}

/* Statements in any order: names resolve after the last line. */
static void test_order_free_and_doors(void **state)
{
    (void)state;
    char err[CDSR_WORLD_ERROR_MAX];
    cdsr_world_t *w;
    const char *text = "room r\n"
                       "region C FrontRegion\n"
                       "boundary (YMaxXFewestFn G) (YMaxXMostFn G)\n"
                       "boundary (YMaxXMostFn G) (XMidYMostFn Room)\n"
                       "group G Box A B\n"
                       "door 4 0 1\n"
                       "door 1 0 1\n"
                       "object A Box 1 1 0\n"
                       "object B Box 3 1 0\n"
                       "type Box 1 2 unseen\n"
                       "kind test\n"
                       "outline 0 0 6 0 6 4 0 4\n";
    if (cdsr_world_parse_with_types(text, "mem", NULL, &w, err) != CDSR_WORLD_OK)
        fail_msg("%s", err);
    assert_int_equal(w->groups[0].members[1], 1);
    assert_false(w->objects[0].laser_visible);
    /* Two gaps in the south edge, given right to left: x 0.5..1.5, 3.5..4.5. */
    assert_int_equal(w->nwalls, 6);
    assert_segment(w->walls[0], 0, 0, 0.5, 0);
    assert_segment(w->walls[1], 1.5, 0, 3.5, 0);
    assert_segment(w->walls[2], 4.5, 0, 6, 0);
    cdsr_polygon_t poly;
    assert_int_equal(cdsr_world_region_polygon(w, &w->regions[0], &poly), 0);
    /* Box heading 0: 1 deep in x, 2 wide in y, so the group spans y 0..2. */
    assert_int_equal(poly.n, 3);
    assert_point(poly.v[0], 0.5, 2);
    assert_point(poly.v[1], 3.5, 2);
    assert_point(poly.v[2], 3, 4);
    cdsr_world_free(w);

    /* Without a library, a library type is unknown, and the message says so. */
    assert_int_equal(cdsr_world_parse_with_types("room r\nkind k\noutline 0 0 1 0 0 1\nobject D Desk 0.2 0.2 0\n",
                                                 "mem", NULL, &w, err),
                     CDSR_WORLD_ERR_SYNTAX);
    assert_null(w);
    assert_string_equal(err, "mem:4:10: unknown type 'Desk': expected a type defined in this file (no type "
                             "library was found; see data/README.md)");
}

/* A door on a 45-degree wall, its centre given 0.14 m off the wall: the
 * gap is centred on the centre's projection, (6, 5), and is 1.414 m long,
 * so it runs from (6.5, 4.5) to (5.5, 5.5). */
static void test_angled_door(void **state)
{
    (void)state;
    char err[CDSR_WORLD_ERROR_MAX];
    cdsr_world_t *w;
    const char *text = "room pentagon\nkind test\n"
                       "outline 0 0 8 0 8 3 4 7 0 7\n"
                       "door 6.1 5.1 1.41421356237\n";
    if (cdsr_world_parse_with_types(text, "mem", NULL, &w, err) != CDSR_WORLD_OK)
        fail_msg("%s", err);
    assert_int_equal(w->nwalls, 6);
    assert_segment(w->walls[1], 8, 0, 8, 3);
    assert_segment(w->walls[2], 8, 3, 6.5, 4.5);
    assert_segment(w->walls[3], 5.5, 5.5, 4, 7);
    assert_segment(w->walls[4], 4, 7, 0, 7);
    cdsr_world_free(w);
}

static void test_io_error(void **state)
{
    (void)state;
    char err[CDSR_WORLD_ERROR_MAX];
    cdsr_world_t *w = (cdsr_world_t *)1;
    assert_int_equal(cdsr_world_load("test/world/no-such.world", &w, err), CDSR_WORLD_ERR_IO);
    assert_null(w);
    assert_string_equal(err, "test/world/no-such.world: cannot open: No such file or directory");
}

static void test_type_library(void **state)
{
    (void)state;
    char err[CDSR_WORLD_ERROR_MAX];
    cdsr_world_types_t t;
    if (cdsr_world_types_load("data/types.txt", &t, err) != CDSR_WORLD_OK)
        fail_msg("%s", err);
    const char *issue[] = {"Desk", "Chair", "TeacherDesk", "Whiteboard", "ProjectorScreen", "Bookshelf",
                           "Bin", "Cupboard", "Bed", "Sofa", "Armchair", "CoffeeTable", "TV",
                           "KitchenCounter", "Sink", "Stove", "Fridge", "DiningTable", "OfficeDesk",
                           "OfficeChair", "Wardrobe", "MeetingTable"};
    for (size_t i = 0; i < sizeof issue / sizeof issue[0]; i++)
        if (!cdsr_world_types_find(&t, issue[i]))
            fail_msg("data/types.txt has no %s", issue[i]);
    const cdsr_world_type_t *d = cdsr_world_types_find(&t, "Desk");
    assert_float_equal(d->depth, 0.6, EPS);
    assert_float_equal(d->width, 1.2, EPS);
    assert_false(d->laser_visible);
    assert_true(cdsr_world_types_find(&t, "Bin")->laser_visible);
    assert_true(cdsr_world_types_find(&t, "Cupboard")->laser_visible);
    assert_null(cdsr_world_types_find(&t, "Dragon"));

    /* A library holds type statements only. */
    assert_int_equal(cdsr_world_types_parse("type A 1 1 seen\nobject X A 0 0 0\n", "lib", &t, err),
                     CDSR_WORLD_ERR_SYNTAX);
    assert_string_equal(err, "lib:2:1: unexpected 'object': a type library holds only 'type NAME DEPTH WIDTH "
                             "seen|unseen' and 'class KIND TYPE ...'");

    /* Classes: a type of one kind, named after it is defined. */
    assert_int_equal(cdsr_world_types_parse("type A 1 1 seen\ntype B 1 1 seen\ntype C 1 1 seen\nclass K A B\n", "lib",
                                            &t, err),
                     CDSR_WORLD_OK);
    assert_string_equal(cdsr_world_types_kind(&t, "A"), "K");
    assert_string_equal(cdsr_world_types_kind(&t, "B"), "K");
    assert_null(cdsr_world_types_kind(&t, "C"));
    assert_null(cdsr_world_types_kind(&t, "D"));
    assert_null(cdsr_world_types_kind(NULL, "A"));
    assert_int_equal(cdsr_world_types_parse("type A 1 1 seen\nclass K A Z\n", "lib", &t, err), CDSR_WORLD_ERR_SYNTAX);
    assert_string_equal(err, "lib:2:11: class K: unknown type 'Z' (define it with 'type' above)");
    assert_int_equal(cdsr_world_types_parse("type A 1 1 seen\nclass K A\nclass L A\n", "lib", &t, err),
                     CDSR_WORLD_ERR_SYNTAX);
    assert_string_equal(err, "lib:3:9: type 'A' is already of class K");
    assert_int_equal(cdsr_world_types_parse("type A 1 1 seen\nclass K\n", "lib", &t, err), CDSR_WORLD_ERR_SYNTAX);

    /* The search: a world under data/worlds finds data/types.txt. */
    char where[256];
    unsetenv("CDSR_TYPES");
    assert_int_equal(cdsr_world_types_locate("data/worlds/x.world", where, sizeof where), 0);
    assert_string_equal(where, "data/worlds/../types.txt");
    setenv("CDSR_TYPES", "/elsewhere/t.txt", 1);
    assert_int_equal(cdsr_world_types_locate("data/worlds/x.world", where, sizeof where), 0);
    assert_string_equal(where, "/elsewhere/t.txt");
    cdsr_world_t *w;
    assert_int_equal(cdsr_world_load("test/world/good/small.world", &w, err), CDSR_WORLD_ERR_IO);
    assert_string_equal(err, "/elsewhere/t.txt: cannot open: No such file or directory");
    unsetenv("CDSR_TYPES");
}

static char *slurp(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    static char buf[4096];
    size_t n = fread(buf, 1, sizeof buf - 1, f);
    fclose(f);
    buf[n] = '\0';
    while (n > 0 && (buf[n - 1] == '\n' || buf[n - 1] == '\r'))
        buf[--n] = '\0';
    return buf;
}

static int by_name(const void *a, const void *b) { return strcmp(*(char *const *)a, *(char *const *)b); }

/* The .world files in dir, sorted; returns the count. */
static int list_worlds(const char *dir, char names[][256], int max)
{
    DIR *d = opendir(dir);
    if (!d)
        return 0;
    int n = 0;
    struct dirent *e;
    while ((e = readdir(d)) && n < max) {
        size_t len = strlen(e->d_name);
        if (len > 6 && strcmp(e->d_name + len - 6, ".world") == 0)
            snprintf(names[n++], 256, "%s/%s", dir, e->d_name);
    }
    closedir(d);
    char *ptr[512];
    for (int i = 0; i < n; i++)
        ptr[i] = names[i];
    qsort(ptr, n, sizeof ptr[0], by_name);
    static char sorted[512][256];
    for (int i = 0; i < n; i++)
        memcpy(sorted[i], ptr[i], 256);
    memcpy(names, sorted, (size_t)n * 256);
    return n;
}

static void test_broken_corpus(void **state)
{
    (void)state;
    static char names[512][256];
    int n = list_worlds("test/world/broken", names, 512);
    assert_true(n >= 40);
    int bad = 0;
    for (int i = 0; i < n; i++) {
        char exp_path[300], want[4096 + 300], err[CDSR_WORLD_ERROR_MAX];
        snprintf(exp_path, sizeof exp_path, "%.*s.expected", (int)strlen(names[i]) - 6, names[i]);
        const char *exp = slurp(exp_path);
        if (!exp) {
            print_error("%s: no %s\n", names[i], exp_path);
            bad++;
            continue;
        }
        snprintf(want, sizeof want, "%s:%s", names[i], exp);
        cdsr_world_t *w = NULL;
        cdsr_world_status_t st = cdsr_world_load(names[i], &w, err);
        if (st != CDSR_WORLD_ERR_SYNTAX || w != NULL || strcmp(err, want) != 0) {
            print_error("%s: status %d\n  got:      %s\n  expected: %s\n", names[i], st, st ? err : "(parsed)",
                        want);
            cdsr_world_free(w);
            bad++;
        }
    }
    print_message("%d broken files, %d with the expected message\n", n, n - bad);
    assert_int_equal(bad, 0);
}

static void test_dataset_parses(void **state)
{
    (void)state;
    static char names[512][256];
    int n = list_worlds("data/worlds", names, 512);
    int bad = 0;
    for (int i = 0; i < n; i++) {
        char err[CDSR_WORLD_ERROR_MAX];
        cdsr_world_t *w;
        if (cdsr_world_load(names[i], &w, err) != CDSR_WORLD_OK) {
            print_error("%s\n", err);
            bad++;
            continue;
        }
        for (int r = 0; r < w->nregions; r++) {
            cdsr_polygon_t p;
            if (cdsr_world_region_polygon(w, &w->regions[r], &p) != 0) {
                print_error("%s: region %s has no polygon\n", names[i], w->regions[r].name);
                bad++;
            }
        }
        cdsr_world_free(w);
    }
    print_message("data/worlds: %d files, %d parse\n", n, n - bad);
    assert_int_equal(bad, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_small_classroom),   cmocka_unit_test(test_anchor_points),
        cmocka_unit_test(test_order_free_and_doors), cmocka_unit_test(test_angled_door),
        cmocka_unit_test(test_io_error),
        cmocka_unit_test(test_type_library),      cmocka_unit_test(test_broken_corpus),
        cmocka_unit_test(test_dataset_parses),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
