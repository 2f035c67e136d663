/* The case library: splitting cases into rooms and regions, teaching,
 * loading what was taught, errors, and atomic writes under kill -9. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>
#include <cmocka.h>

#include "services/sme/library/library.h"
#include "fact.h"

static char dir[256];

static int make_tmpdir(void **state)
{
    (void)state;
    snprintf(dir, sizeof dir, "/tmp/cdsr-test-library-XXXXXX");
    return mkdtemp(dir) ? 0 : -1;
}

static int remove_tmpdir(void **state)
{
    (void)state;
    char cmd[300];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    return system(cmd) == 0 ? 0 : -1;
}

/* A small room: two desks in a 4 x 3 room, with anchors. */
static void small_room(cdsr_case_t *c, const char *roomname)
{
    cdsr_case_init(c);
    strcpy(c->room, roomname);
    c->room_polygon = (cdsr_polygon_t){.n = 4, .v = {{0, 0}, {4, 0}, {4, 3}, {0, 3}}};
    char f[128];
    snprintf(f, sizeof f, "(isa %s Room)", roomname);
    cdsr_case_add_fact(c, f, false, 0);
    cdsr_case_add_fact(c, "(isa Desk1 Desk)", false, 0);
    cdsr_case_add_fact(c, "(isa Desk2 Desk)", false, 0);
    cdsr_case_add_fact(c, "(xPlusYZero Desk1 Desk2)", true, 0.75);
    cdsr_case_add_anchor(c, roomname, "YMaxXFewestFn", (cdsr_vec2_t){0, 3});
    cdsr_case_add_anchor(c, roomname, "YMinXFewestFn", (cdsr_vec2_t){0, 0});
    cdsr_case_add_anchor(c, "Desk1", "YMinXFewestFn", (cdsr_vec2_t){1, 1});
    cdsr_case_add_anchor(c, "Desk1", "YMaxXFewestFn", (cdsr_vec2_t){1, 2});
}

static const char *front_facts[] = {
    "(regionType R1 FrontRegion)",
    "(boundarySegment R1 (YMaxXFewestFn Room) (YMinXFewestFn Room))",
    "(boundarySegment R1 (YMinXFewestFn Room) (YMinXFewestFn Desk1))",
    "(boundarySegment R1 (YMinXFewestFn Desk1) (YMaxXFewestFn Desk1))",
};

/* A room's turned and mirrored copies are the room (the evaluation keeps
 * them out of the bases when it is asked about); near names are not. */
static void test_same_room(void **state)
{
    (void)state;
    assert_true(cdsr_library_same_room("classroom-u12", "classroom-u12"));
    assert_true(cdsr_library_same_room("classroom-u12", "classroom-u12-rot325"));
    assert_true(cdsr_library_same_room("classroom-u12-rot325", "classroom-u12"));
    assert_true(cdsr_library_same_room("classroom-pairs30-mirror", "classroom-pairs30"));
    assert_true(cdsr_library_same_room("classroom-pairs30-mirror", "classroom-pairs30-rot90"));
    assert_false(cdsr_library_same_room("classroom-u12", "classroom-u1"));
    assert_false(cdsr_library_same_room("classroom-rows16", "classroom-rows6"));
    assert_false(cdsr_library_same_room("classroom-rows16", "classroom-rows16-rot"));
    assert_false(cdsr_library_same_room("classroom-rows16", "classroom-rows16-rotten"));
    assert_false(cdsr_library_same_room("studio-ell", "studio-ell-mirrored"));
    assert_false(cdsr_library_same_room("-mirror", ""));
}

static void test_fact_split(void **state)
{
    (void)state;
    cdsr_fact_parts_t p;
    char err[256];
    assert_int_equal(cdsr_fact_split("( boundarySegment  R1 (YMaxXFewestFn   Room ) ( f (g a) b))", &p, err, sizeof err), 0);
    assert_string_equal(p.functor, "boundarySegment");
    assert_int_equal(p.nargs, 3);
    assert_string_equal(p.args[0], "R1");
    assert_string_equal(p.args[1], "(YMaxXFewestFn Room)");
    assert_string_equal(p.args[2], "(f (g a) b)");
    assert_int_equal(cdsr_fact_split("(f a (b c)", &p, err, sizeof err), -1);
    assert_int_equal(cdsr_fact_split("(f a) x", &p, err, sizeof err), -1);
    assert_non_null(strstr(err, "after the fact"));
    char fn[64], ent[64];
    assert_int_equal(cdsr_fact_anchor("(XMidYMostFn Group1)", fn, ent, sizeof fn), 0);
    assert_string_equal(fn, "XMidYMostFn");
    assert_string_equal(ent, "Group1");
    assert_int_equal(cdsr_fact_anchor("(LeftOfFn Group1)", fn, ent, sizeof fn), -1);
    assert_int_equal(cdsr_fact_anchor("(XMidYMostFn (f Group1))", fn, ent, sizeof fn), -1);
    assert_true(cdsr_fact_name_ok("classroom-a"));
    assert_false(cdsr_fact_name_ok("../etc"));
    assert_false(cdsr_fact_name_ok(""));
}

static void test_teach_then_load(void **state)
{
    (void)state;
    cdsr_library_t lib;
    cdsr_library_init(&lib);
    char err[CDSR_LIBRARY_ERROR_MAX];
    assert_int_equal(cdsr_library_load(&lib, dir, err, sizeof err), 0);
    assert_int_equal(lib.nentries, 0);
    cdsr_case_t room;
    small_room(&room, "Room");
    assert_int_equal(cdsr_library_teach(&lib, "room-b", &room, "FrontRegion", front_facts, 4, err, sizeof err), 0);
    /* Taught without regionType: the entity comes from the segments. */
    assert_int_equal(cdsr_library_teach(&lib, "room-b", NULL, "BackRegion", front_facts + 1, 3, err, sizeof err),
                     CDSR_LIBRARY_EBAD); /* R1 already names the FrontRegion */
    const char *back[] = {"(boundarySegment R2 (YMaxXFewestFn Desk1) (YMinXFewestFn Desk1))",
                          "(boundarySegment R2 (YMinXFewestFn Desk1) (YMinXFewestFn Room))"};
    assert_int_equal(cdsr_library_teach(&lib, "room-b", NULL, "BackRegion", back, 2, err, sizeof err), 0);
    assert_int_equal(cdsr_library_teach(&lib, "room-a", &room, "FrontRegion", front_facts, 4, err, sizeof err), 0);
    assert_int_equal(lib.nentries, 2);
    assert_string_equal(lib.entries[0]->name, "room-a"); /* sorted */
    const char *types[8];
    assert_int_equal(cdsr_library_types(&lib, types, 8), 2);
    assert_string_equal(types[0], "BackRegion");
    assert_string_equal(types[1], "FrontRegion");

    cdsr_library_t again;
    cdsr_library_init(&again);
    assert_int_equal(cdsr_library_load(&again, dir, err, sizeof err), 0);
    assert_int_equal(again.nentries, 2);
    const cdsr_library_entry_t *b = cdsr_library_find(&again, "room-b");
    assert_non_null(b);
    assert_int_equal(b->nregions, 2);
    assert_int_equal(b->room->nfacts, 4); /* the room's facts only */
    assert_int_equal(b->room->nanchors, 4);
    assert_int_equal(b->room->room_polygon.n, 4);
    assert_string_equal(b->room->room, "Room");
    assert_float_equal(b->room->facts[3].strength, 0.75, 1e-9);
    const cdsr_library_region_t *r = cdsr_library_entry_region(b, "BackRegion");
    assert_non_null(r);
    assert_string_equal(r->entity, "R2");
    assert_int_equal(r->nsegments, 2);
    assert_string_equal(r->seg[1].to, "(YMinXFewestFn Room)");
    r = cdsr_library_entry_region(b, "FrontRegion");
    assert_int_equal(r->nsegments, 3);
    assert_string_equal(r->seg[2].from, "(YMinXFewestFn Desk1)");
    /* Stored exactly: the 5 segments in one block, each region's in a row,
     * in the order the regions were named. */
    assert_int_equal(b->regions_cap, 2);
    assert_ptr_equal(b->regions[0].seg, b->segs);
    assert_ptr_equal(b->regions[1].seg, b->segs + b->regions[0].nsegments);
    /* A working copy has its own segments. */
    cdsr_library_region_buf_t *buf = malloc(sizeof *buf);
    cdsr_library_region_t *w = cdsr_library_region_buf_init(buf);
    assert_int_equal(w->nsegments, 0);
    cdsr_library_region_copy(w, r);
    assert_string_equal(w->type, "FrontRegion");
    assert_int_equal(w->nsegments, 3);
    assert_ptr_not_equal(w->seg, r->seg);
    strcpy(w->seg[2].from, "(XMinYMostFn Desk1)");
    assert_string_equal(r->seg[2].from, "(YMinXFewestFn Desk1)");
    free(buf);
    /* The base case of a transfer: the room plus that region only. */
    cdsr_case_t bc;
    assert_int_equal(cdsr_library_entry_case(b, r, &bc), 0);
    assert_int_equal(bc.nfacts, 4 + 1 + 3);
    assert_string_equal(bc.facts[4].text, "(regionType R1 FrontRegion)");
    cdsr_case_clear(&bc);

    /* Replacing a type keeps one region of it. */
    const char *front2[] = {"(boundarySegment R1 (YMaxXFewestFn Room) (YMinXFewestFn Room))",
                            "(boundarySegment R1 (YMinXFewestFn Room) (YMaxXFewestFn Desk1))"};
    assert_int_equal(cdsr_library_teach(&again, "room-b", NULL, "FrontRegion", front2, 2, err, sizeof err), 0);
    b = cdsr_library_find(&again, "room-b");
    assert_int_equal(b->nregions, 2);
    assert_int_equal(cdsr_library_entry_region(b, "FrontRegion")->nsegments, 2);
    cdsr_library_free(&again);
    cdsr_library_free(&lib);
    cdsr_case_clear(&room);
}

static int awake_rooms(const cdsr_library_t *lib)
{
    int n = 0;
    for (int i = 0; i < lib->nentries; i++)
        n += !lib->entries[i]->asleep;
    return n;
}

/* With an awake budget, the rooms beyond it sleep from the load on; a
 * woken room is the room loaded without one, the oldest woken sleeps
 * first, a room asleep gives no case, and a teach without a room case
 * wakes the room it keeps. */
static void test_rooms_sleep_and_wake(void **state)
{
    (void)state;
    char err[CDSR_LIBRARY_ERROR_MAX];
    cdsr_library_t all, kept;
    cdsr_library_init(&all);
    cdsr_library_init(&kept);
    assert_int_equal(cdsr_library_load(&all, "data/library", err, sizeof err), 0);
    kept.awake_budget = 1; /* no room fits: all asleep */
    assert_int_equal(cdsr_library_load(&kept, "data/library", err, sizeof err), 0);
    assert_int_equal(kept.awake_budget, 1);
    assert_int_equal(kept.nentries, all.nentries);
    assert_int_equal(awake_rooms(&kept), 0);
    assert_int_equal(awake_rooms(&all), all.nentries);
    for (int i = 0; i < kept.nentries; i++) {
        cdsr_library_entry_t *e = kept.entries[i];
        /* Asleep: no room case at all, and none to read. */
        assert_null(e->room);
        cdsr_case_t c;
        assert_int_equal(cdsr_library_entry_case(e, NULL, &c), -1);
        cdsr_case_clear(&c);
        assert_int_equal(cdsr_library_entry_bytes(e), 0);
        assert_int_equal(e->nregions, all.entries[i]->nregions);
        assert_null(e->segs);
        assert_int_equal(cdsr_library_entry_wake(e), 0);
        assert_true(cdsr_case_equal(e->room, all.entries[i]->room));
        assert_true(cdsr_library_entry_bytes(e) > sizeof *e->room + cdsr_case_bytes(e->room));
        /* Its regions and segments come back: the file's case again. */
        cdsr_case_t woke, loaded;
        assert_int_equal(cdsr_library_entry_case(e, NULL, &woke), 0);
        assert_int_equal(cdsr_library_entry_case(all.entries[i], NULL, &loaded), 0);
        assert_true(cdsr_case_equal(&woke, &loaded));
        cdsr_case_clear(&woke);
        cdsr_case_clear(&loaded);
    }
    assert_int_equal(awake_rooms(&kept), kept.nentries);
    /* A budget of the two rooms woken last: the others sleep. */
    size_t two = cdsr_library_entry_bytes(kept.entries[3]) + cdsr_library_entry_bytes(kept.entries[1]);
    assert_int_equal(cdsr_library_entry_wake(kept.entries[3]), 0);
    assert_int_equal(cdsr_library_entry_wake(kept.entries[1]), 0);
    kept.awake_budget = two;
    cdsr_library_rest(&kept);
    assert_int_equal(awake_rooms(&kept), 2);
    assert_false(kept.entries[1]->asleep);
    assert_false(kept.entries[3]->asleep);
    /* Without a budget, rest keeps everything. */
    cdsr_library_rest(&all);
    assert_int_equal(awake_rooms(&all), all.nentries);
    cdsr_library_free(&kept);
    assert_int_equal(kept.nentries, 0);
    cdsr_library_free(&all);

    /* A teach without a room case, into a room asleep, keeps its facts. */
    cdsr_library_t lib;
    cdsr_library_init(&lib);
    lib.awake_budget = 1;
    assert_int_equal(cdsr_library_load(&lib, dir, err, sizeof err), 0);
    cdsr_case_t room;
    small_room(&room, "Room");
    assert_int_equal(cdsr_library_teach(&lib, "room-s", &room, "FrontRegion", front_facts, 4, err, sizeof err), 0);
    cdsr_library_rest(&lib);
    cdsr_library_entry_t *s = NULL;
    for (int i = 0; i < lib.nentries; i++)
        if (strcmp(lib.entries[i]->name, "room-s") == 0)
            s = lib.entries[i];
    assert_non_null(s);
    assert_true(s->asleep);
    const char *back[] = {"(boundarySegment R2 (YMaxXFewestFn Desk1) (YMinXFewestFn Desk1))",
                          "(boundarySegment R2 (YMinXFewestFn Desk1) (YMinXFewestFn Room))"};
    assert_int_equal(cdsr_library_teach(&lib, "room-s", NULL, "BackRegion", back, 2, err, sizeof err), 0);
    cdsr_library_t again;
    cdsr_library_init(&again);
    assert_int_equal(cdsr_library_load(&again, dir, err, sizeof err), 0);
    const cdsr_library_entry_t *b = cdsr_library_find(&again, "room-s");
    assert_non_null(b);
    assert_int_equal(b->nregions, 2);
    assert_int_equal(b->room->nfacts, 4);
    assert_int_equal(b->room->nanchors, 4);
    cdsr_library_free(&again);
    cdsr_library_free(&lib);
    cdsr_case_clear(&room);
}

static void test_teach_errors(void **state)
{
    (void)state;
    cdsr_library_t lib;
    cdsr_library_init(&lib);
    char err[CDSR_LIBRARY_ERROR_MAX];
    assert_int_equal(cdsr_library_load(&lib, dir, err, sizeof err), 0);
    cdsr_case_t room;
    small_room(&room, "Room");
    int n0 = lib.nentries;
    assert_int_equal(cdsr_library_teach(&lib, "nowhere", NULL, "FrontRegion", front_facts, 4, err, sizeof err),
                     CDSR_LIBRARY_ENOROOM);
    const char *badfn[] = {"(boundarySegment R1 (LeftFn Room) (YMinXFewestFn Room))",
                           "(boundarySegment R1 (YMinXFewestFn Room) (YMaxXFewestFn Desk1))"};
    assert_int_equal(cdsr_library_teach(&lib, "x", &room, "FrontRegion", badfn, 2, err, sizeof err),
                     CDSR_LIBRARY_EBAD);
    assert_non_null(strstr(err, "(LeftFn Room)"));
    const char *badent[] = {"(boundarySegment R1 (YMaxXFewestFn Room) (YMinXFewestFn Room))",
                            "(boundarySegment R1 (YMinXFewestFn Room) (YMaxXFewestFn Desk9))"};
    assert_int_equal(cdsr_library_teach(&lib, "x", &room, "FrontRegion", badent, 2, err, sizeof err),
                     CDSR_LIBRARY_EBAD);
    assert_non_null(strstr(err, "Desk9"));
    assert_int_equal(cdsr_library_teach(&lib, "x", &room, "FrontRegion", badent, 1, err, sizeof err),
                     CDSR_LIBRARY_EBAD); /* one segment */
    const char *other[] = {"(isa R1 Thing)"};
    assert_int_equal(cdsr_library_teach(&lib, "x", &room, "FrontRegion", other, 1, err, sizeof err),
                     CDSR_LIBRARY_EBAD);
    const char *wrongtype[] = {"(regionType R1 BackRegion)", front_facts[1], front_facts[2]};
    assert_int_equal(cdsr_library_teach(&lib, "x", &room, "FrontRegion", wrongtype, 3, err, sizeof err),
                     CDSR_LIBRARY_EBAD);
    assert_int_equal(cdsr_library_teach(&lib, "../x", &room, "FrontRegion", front_facts, 4, err, sizeof err),
                     CDSR_LIBRARY_EBAD);
    assert_int_equal(lib.nentries, n0);
    /* A library that cannot be written: the teach fails and memory keeps
     * the old state. */
    cdsr_library_t ro;
    cdsr_library_init(&ro);
    char blocked[300], lpath[320];
    snprintf(blocked, sizeof blocked, "%s/blocker", dir);
    snprintf(lpath, sizeof lpath, "%s/lib", blocked);
    assert_int_equal(cdsr_library_load(&ro, lpath, err, sizeof err), 0); /* absent: empty */
    FILE *f = fopen(blocked, "w"); /* now the directory cannot be made */
    fclose(f);
    assert_int_equal(cdsr_library_teach(&ro, "x", &room, "FrontRegion", front_facts, 4, err, sizeof err),
                     CDSR_LIBRARY_EIO);
    assert_int_equal(ro.nentries, 0);
    cdsr_library_free(&ro);
    cdsr_library_free(&lib);
    cdsr_case_clear(&room);
}

/* Issue 18 D2: a teach whose room case is the library's own file (region
 * facts and all) keeps the room's other regions; a room case that lacks a
 * region's anchors refuses the teach and writes nothing. */
static void test_teach_keeps_regions(void **state)
{
    (void)state;
    cdsr_library_t lib;
    cdsr_library_init(&lib);
    char err[CDSR_LIBRARY_ERROR_MAX], sub[300];
    snprintf(sub, sizeof sub, "%s/keep", dir);
    assert_int_equal(cdsr_library_load(&lib, sub, err, sizeof err), 0);
    cdsr_case_t room;
    small_room(&room, "Room");
    assert_int_equal(cdsr_library_teach(&lib, "k", &room, "FrontRegion", front_facts, 4, err, sizeof err), 0);
    cdsr_case_t whole; /* the room with its FrontRegion facts, as the .case file has it */
    assert_int_equal(cdsr_library_entry_case(cdsr_library_find(&lib, "k"), NULL, &whole), 0);
    assert_int_equal(whole.nfacts, 4 + 1 + 3);
    const char *back[] = {"(boundarySegment R2 (YMaxXFewestFn Desk1) (YMinXFewestFn Desk1))",
                          "(boundarySegment R2 (YMinXFewestFn Desk1) (YMinXFewestFn Room))"};
    assert_int_equal(cdsr_library_teach(&lib, "k", &whole, "BackRegion", back, 2, err, sizeof err), 0);
    assert_null(strstr(err, "dropped"));
    const cdsr_library_entry_t *e = cdsr_library_find(&lib, "k");
    assert_int_equal(e->nregions, 2);
    assert_non_null(cdsr_library_entry_region(e, "FrontRegion"));
    assert_int_equal(e->room->nfacts, 4);

    /* A room without Desk1: FrontRegion and BackRegion would be lost. */
    cdsr_case_t bare;
    cdsr_case_init(&bare);
    strcpy(bare.room, "Room");
    bare.room_polygon = room.room_polygon;
    cdsr_case_add_fact(&bare, "(isa Room Room)", false, 0);
    cdsr_case_add_anchor(&bare, "Room", "YMaxXFewestFn", (cdsr_vec2_t){0, 3});
    cdsr_case_add_anchor(&bare, "Room", "YMinXFewestFn", (cdsr_vec2_t){0, 0});
    const char *side[] = {"(boundarySegment R3 (YMaxXFewestFn Room) (YMinXFewestFn Room))",
                          "(boundarySegment R3 (YMinXFewestFn Room) (YMaxXFewestFn Room))"};
    assert_int_equal(cdsr_library_teach(&lib, "k", &bare, "SideRegion", side, 2, err, sizeof err),
                     CDSR_LIBRARY_EBAD);
    assert_non_null(strstr(err, "FrontRegion"));
    assert_non_null(strstr(err, "BackRegion"));
    cdsr_library_t again;
    cdsr_library_init(&again);
    assert_int_equal(cdsr_library_load(&again, sub, err, sizeof err), 0);
    assert_int_equal(cdsr_library_find(&again, "k")->nregions, 2);
    assert_int_equal(cdsr_library_find(&lib, "k")->nregions, 2);
    cdsr_library_free(&again);
    cdsr_case_clear(&bare);
    cdsr_case_clear(&whole);
    cdsr_case_clear(&room);
    cdsr_library_free(&lib);
}

static void write_text(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
}

static void test_load_errors_and_leftovers(void **state)
{
    (void)state;
    char sub[300], path[400], err[CDSR_LIBRARY_ERROR_MAX];
    snprintf(sub, sizeof sub, "%s/bad", dir);
    mkdir(sub, 0755);
    snprintf(path, sizeof path, "%s/.old.case.tmp", sub);
    write_text(path, "(torn");
    snprintf(path, sizeof path, "%s/ok.case", sub);
    write_text(path, "(isa Desk1 Desk)\n(regionType R Front)\n"
                     "(boundarySegment R (XMaxYMostFn Desk1) (XMinYMostFn Desk1))\n"
                     "(boundarySegment R (XMinYMostFn Desk1) (XMinYFewestFn Desk1))\n");
    cdsr_library_t lib;
    cdsr_library_init(&lib);
    assert_int_equal(cdsr_library_load(&lib, sub, err, sizeof err), 0);
    assert_int_equal(lib.nentries, 1);
    snprintf(path, sizeof path, "%s/.old.case.tmp", sub);
    assert_int_equal(access(path, F_OK), -1); /* removed */
    snprintf(path, sizeof path, "%s/broken.case", sub);
    write_text(path, "(isa Desk1 Desk)\n(boundarySegment R (XMaxYMostFn Desk1) (XMinYMostFn Desk1))\n");
    assert_int_equal(cdsr_library_load(&lib, sub, err, sizeof err), CDSR_LIBRARY_EBAD);
    assert_non_null(strstr(err, "broken.case"));
    assert_non_null(strstr(err, "no regionType"));
    assert_int_equal(lib.nentries, 0);
    write_text(path, "(isa Desk1 Desk\n");
    assert_int_equal(cdsr_library_load(&lib, sub, err, sizeof err), CDSR_LIBRARY_EBAD);
    assert_non_null(strstr(err, "broken.case:1:"));
    /* A duplicate region names the line it is on in the file (issue 18:
     * it named a fact index, the 3rd fact here, on line 5). */
    write_text(path, "; a comment\n(isa Desk1 Desk)\n(regionType R Front)\n\n(regionType R Back)\n"
                     "(boundarySegment R (XMaxYMostFn Desk1) (XMinYMostFn Desk1))\n");
    assert_int_equal(cdsr_library_load(&lib, sub, err, sizeof err), CDSR_LIBRARY_EBAD);
    assert_non_null(strstr(err, "broken.case: line 5: a second region R"));
    /* A type taught twice, by two region entities: two teachings, in the
     * file's order, the first of them the entry's region of that type. */
    write_text(path, "(isa Desk1 Desk)\n(regionType R Front)\n(regionType R2 Front)\n(regionType B Back)\n"
                     "(boundarySegment R (XMaxYMostFn Desk1) (XMinYMostFn Desk1))\n"
                     "(boundarySegment R (XMinYMostFn Desk1) (XMinYFewestFn Desk1))\n"
                     "(boundarySegment R2 (XMaxYMostFn Desk1) (XMinYFewestFn Desk1))\n"
                     "(boundarySegment R2 (XMinYFewestFn Desk1) (XMaxYFewestFn Desk1))\n"
                     "(boundarySegment B (XMaxYMostFn Desk1) (XMinYMostFn Desk1))\n"
                     "(boundarySegment B (XMinYMostFn Desk1) (XMinYFewestFn Desk1))\n");
    assert_int_equal(cdsr_library_load(&lib, sub, err, sizeof err), CDSR_LIBRARY_OK);
    const cdsr_library_entry_t *two = cdsr_library_find(&lib, "broken");
    assert_non_null(two);
    const cdsr_library_region_t *t[4];
    assert_int_equal(cdsr_library_entry_teachings(two, "Front", t, 4), 2);
    assert_string_equal(t[0]->entity, "R");
    assert_string_equal(t[1]->entity, "R2");
    assert_string_equal(t[1]->seg[1].to, "(XMaxYFewestFn Desk1)");
    assert_ptr_equal(cdsr_library_entry_region(two, "Front"), t[0]);
    assert_int_equal(cdsr_library_entry_teachings(two, "Back", t, 4), 1);
    assert_int_equal(cdsr_library_entry_teachings(two, "Side", t, 4), 0);
    assert_int_equal(cdsr_library_entry_teachings(two, "Front", t, 1), 2); /* counts past max */
    /* A teaching encoded from a drawing says so by its entity's name. */
    assert_false(cdsr_library_region_drawn(t[1]));
    cdsr_library_region_t drawn = {.entity = "CDSR1" CDSR_LIBRARY_DRAWN_SUFFIX};
    assert_true(cdsr_library_region_drawn(&drawn));
    const char *types[8];
    assert_int_equal(cdsr_library_types(&lib, types, 8), 2); /* Back, Front: each once */
    /* A 0-byte or comments-only .case is not a taught room: an error that
     * names it (issue 18: it was counted as one). */
    write_text(path, "");
    assert_int_equal(cdsr_library_load(&lib, sub, err, sizeof err), CDSR_LIBRARY_EBAD);
    assert_non_null(strstr(err, "broken.case: no taught region"));
    assert_int_equal(lib.nentries, 0);
    write_text(path, "; nothing but a comment\n");
    assert_int_equal(cdsr_library_load(&lib, sub, err, sizeof err), CDSR_LIBRARY_EBAD);
    assert_non_null(strstr(err, "broken.case: no taught region"));
    cdsr_library_free(&lib);
}

/* kill -9 a writer at random moments while it alternates two versions of a
 * large entry: every time, the file is exactly one of the two. */
static void test_atomic_write_under_kill(void **state)
{
    (void)state;
    char sub[300], err[CDSR_LIBRARY_ERROR_MAX];
    snprintf(sub, sizeof sub, "%s/atomic", dir);
    cdsr_case_t room;
    small_room(&room, "Room");
    /* Big enough that a write takes many syscalls: 20000 facts. */
    for (int i = 0; i < 20000; i++) {
        char f[96];
        snprintf(f, sizeof f, "(xZeroYPlus Desk%d Desk%d)", i, i + 1);
        cdsr_case_add_fact(&room, f, true, 0.5);
    }
    const char *v1[] = {front_facts[1], front_facts[2]};
    const char *v2[] = {front_facts[1], front_facts[2], front_facts[3]};
    cdsr_library_t lib;
    cdsr_library_init(&lib);
    assert_int_equal(cdsr_library_load(&lib, sub, err, sizeof err), 0);
    assert_int_equal(cdsr_library_teach(&lib, "big", &room, "FrontRegion", v1, 2, err, sizeof err), 0);
    srand((unsigned)time(NULL));
    int seen[2] = {0, 0};
    for (int round = 0; round < 25; round++) {
        pid_t pid = fork();
        assert_true(pid >= 0);
        if (pid == 0) {
            char e[CDSR_LIBRARY_ERROR_MAX];
            for (int k = 0;; k++)
                cdsr_library_teach(&lib, "big", NULL, "FrontRegion", k % 2 ? v1 : v2, k % 2 ? 2 : 3, e, sizeof e);
        }
        usleep(2000 + (useconds_t)(rand() % 40000));
        kill(pid, SIGKILL);
        waitpid(pid, NULL, 0);
        cdsr_library_t back;
        cdsr_library_init(&back);
        assert_int_equal(cdsr_library_load(&back, sub, err, sizeof err), 0);
        assert_int_equal(back.nentries, 1);
        const cdsr_library_entry_t *e = back.entries[0];
        assert_int_equal(e->room->nfacts, room.nfacts);
        int nseg = cdsr_library_entry_region(e, "FrontRegion")->nsegments;
        assert_true(nseg == 2 || nseg == 3);
        seen[nseg - 2]++;
        cdsr_library_free(&back);
    }
    /* Every round loaded one of the two versions, never a torn file. */
    assert_true(seen[0] + seen[1] == 25);
    print_message("atomic: %d rounds ended on version 1, %d on version 2\n", seen[0], seen[1]);
    cdsr_library_free(&lib);
    cdsr_case_clear(&room);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_same_room),
        cmocka_unit_test(test_fact_split),
        cmocka_unit_test(test_teach_then_load),
        cmocka_unit_test(test_rooms_sleep_and_wake),
        cmocka_unit_test(test_teach_errors),
        cmocka_unit_test(test_teach_keeps_regions),
        cmocka_unit_test(test_load_errors_and_leftovers),
        cmocka_unit_test(test_atomic_write_under_kill),
    };
    return cmocka_run_group_tests(tests, make_tmpdir, remove_tmpdir);
}
