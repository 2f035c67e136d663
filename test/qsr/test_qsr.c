/* cdsr_qsr on maps built in code, against values worked out by hand. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "anchor.h"
#include "services/qsr/qsr.h"
#include "services/qsr/qsr_cgal.h"

/* ---- helpers ---- */

static void add_wall_box(cdsr_map_t *m, double w, double h)
{
    cdsr_vec2_t c[4] = {{0, 0}, {w, 0}, {w, h}, {0, h}};
    for (int i = 0; i < 4; i++)
        m->segments[m->nsegments++] = (cdsr_segment_t){c[i], c[(i + 1) % 4]};
}

static void add_object(cdsr_map_t *m, const char *id, const char *type, double x, double y, double hx, double hy)
{
    cdsr_map_object_t *o = &m->objects[m->nobjects++];
    memset(o, 0, sizeof *o);
    snprintf(o->id, sizeof o->id, "%s", id);
    snprintf(o->type, sizeof o->type, "%s", type);
    o->pose = (cdsr_pose2_t){x, y, 0};
    cdsr_polygon_box(&o->footprint, o->pose, hx, hy);
    o->observations = 1;
}

static bool has_pair(const cdsr_qsr_pair_t *p, int n, int a, int b)
{
    for (int i = 0; i < n; i++)
        if (p[i].a == a && p[i].b == b)
            return true;
    return false;
}

/* The fact with this text, or NULL. */
static const cdsr_case_fact_t *fact(const cdsr_case_t *c, const char *text)
{
    for (int i = 0; i < c->nfacts; i++)
        if (strcmp(c->facts[i].text, text) == 0)
            return &c->facts[i];
    return NULL;
}

static int count_prefix(const cdsr_case_t *c, const char *prefix)
{
    int n = 0;
    for (int i = 0; i < c->nfacts; i++)
        if (strncmp(c->facts[i].text, prefix, strlen(prefix)) == 0)
            n++;
    return n;
}

/* Relations (facts with a strength) from a to b. */
static int count_between(const cdsr_case_t *c, const char *a, const char *b)
{
    char tail[160];
    snprintf(tail, sizeof tail, " %s %s)", a, b);
    int n = 0;
    for (int i = 0; i < c->nfacts; i++) {
        size_t lt = strlen(tail), lf = strlen(c->facts[i].text);
        if (c->facts[i].has_strength && lf > lt && strcmp(c->facts[i].text + lf - lt, tail) == 0)
            n++;
    }
    return n;
}

static void assert_strength(const cdsr_case_t *c, const char *text, double s)
{
    const cdsr_case_fact_t *f = fact(c, text);
    if (!f)
        fail_msg("missing fact %s", text);
    assert_true(f->has_strength);
    if (fabs(f->strength - s) > 1e-9)
        fail_msg("%s: strength %.12g, expected %.12g", text, f->strength, s);
}

/* ---- Eq. 1 ---- */

/* 45 degrees at d_max / 2: xPlusYPlus is on the direction (1 * 0.5),
 * xPlusYZero and xZeroYPlus are 45 degrees off ((1 - 45/90) * 0.5), every
 * other canonical vector is 90 degrees or more away. */
static void test_strength_45_degrees_half_dmax(void **state)
{
    (void)state;
    double d_max = 10.0;
    double a = 5.0 / sqrt(2.0);
    cdsr_vec2_t off = {a, a};
    const double expect[8] = {0.25, 0.5, 0.25, 0, 0, 0, 0, 0};
    for (int r = 0; r < 8; r++)
        assert_float_equal(cdsr_qsr_strength(r, off, d_max), expect[r], 1e-12);
    assert_string_equal(cdsr_qsr_relation_name(1), "xPlusYPlus");
    assert_string_equal(cdsr_qsr_relation_name(7), "xMinusYPlus");
    assert_null(cdsr_qsr_relation_name(8));
    /* Straight left at d_max / 4: xMinusYZero 0.75, its neighbours 0.375. */
    cdsr_vec2_t left = {-2.5, 0};
    assert_float_equal(cdsr_qsr_strength(6, left, d_max), 0.75, 1e-12);
    assert_float_equal(cdsr_qsr_strength(5, left, d_max), 0.375, 1e-12);
    assert_float_equal(cdsr_qsr_strength(7, left, d_max), 0.375, 1e-12);
    assert_float_equal(cdsr_qsr_strength(2, left, d_max), 0.0, 1e-12);
    /* All around the compass, against theta from the dot product with the
     * canonical vectors <0,1>, <1,1>, <1,0>, ... <-1,1>. */
    static const double cv[8][2] = {{0, 1}, {1, 1}, {1, 0}, {1, -1}, {0, -1}, {-1, -1}, {-1, 0}, {-1, 1}};
    for (int k = 0; k < 720; k++) {
        double phi = k * M_PI / 360.0, d = 0.1 + 9.0 * k / 720.0;
        cdsr_vec2_t o = {d * cos(phi), d * sin(phi)};
        for (int r = 0; r < 8; r++) {
            double cosang = (o.x * cv[r][0] + o.y * cv[r][1]) / (d * hypot(cv[r][0], cv[r][1]));
            double theta = acos(fmax(-1.0, fmin(1.0, cosang))) * 180.0 / M_PI;
            double want = theta <= 90.0 ? (1.0 - theta / 90.0) * (1.0 - d / d_max) : 0.0;
            assert_float_equal(cdsr_qsr_strength(r, o, d_max), want, 1e-9);
        }
    }
    /* Beyond d_max and at the landmark itself there is no relation. */
    cdsr_vec2_t far = {0, 11}, zero = {0, 0};
    assert_float_equal(cdsr_qsr_strength(0, far, d_max), 0.0, 0);
    assert_float_equal(cdsr_qsr_strength(0, zero, d_max), 0.0, 0);
}

/* The same through the whole extraction: a 10 x 10 room (d_max = 10 sqrt 2),
 * two small boxes 5 sqrt 2 = d_max / 2 apart on the diagonal. */
static void test_extract_45_degrees(void **state)
{
    (void)state;
    cdsr_map_t *m = cdsr_map_new();
    add_wall_box(m, 10, 10);
    add_object(m, "BoxA", "Box", 2.5, 2.5, 0.1, 0.1);
    add_object(m, "BinB", "Bin", 7.5, 7.5, 0.1, 0.1);
    cdsr_qsr_options_t opt;
    cdsr_qsr_options_default(&opt);
    opt.per_pair = 0;
    cdsr_case_t c;
    cdsr_case_init(&c);
    cdsr_qsr_report_t rep;
    char err[CDSR_QSR_ERROR_MAX] = "";
    assert_int_equal(cdsr_qsr_extract(m, &opt, &c, &rep, err), 0);
    assert_float_equal(rep.d_max, 10 * sqrt(2.0), 1e-12);
    assert_int_equal(rep.npairs, 1);
    assert_int_equal(rep.ngroups, 0);
    assert_strength(&c, "(xPlusYPlus BoxA BinB)", 0.5);
    assert_strength(&c, "(xPlusYZero BoxA BinB)", 0.25);
    assert_strength(&c, "(xZeroYPlus BoxA BinB)", 0.25);
    assert_strength(&c, "(xMinusYMinus BinB BoxA)", 0.5);
    assert_strength(&c, "(xMinusYZero BinB BoxA)", 0.25);
    assert_strength(&c, "(xZeroYMinus BinB BoxA)", 0.25);
    assert_int_equal(count_between(&c, "BoxA", "BinB"), 3);
    assert_int_equal(count_between(&c, "BinB", "BoxA"), 3);
    assert_int_equal(rep.nrelations, 6);
    assert_non_null(fact(&c, "(isa Room Room)"));
    assert_non_null(fact(&c, "(isa BoxA Box)"));
    /* 3 isa, 2 facing (heading 0: +x), 6 relations */
    assert_non_null(fact(&c, "(xPlusYZeroFacing BinB)"));
    assert_int_equal(c.nfacts, 3 + 2 + 6);
    /* The default keeps only the strongest of each ordered pair; a floor
     * above 0.25 keeps the 0.5 ones only as well. */
    opt.per_pair = 1;
    assert_int_equal(cdsr_qsr_extract(m, &opt, &c, &rep, err), 0);
    assert_int_equal(rep.nrelations, 2);
    assert_strength(&c, "(xPlusYPlus BoxA BinB)", 0.5);
    opt.per_pair = 0;
    opt.floor = 0.3;
    assert_int_equal(cdsr_qsr_extract(m, &opt, &c, &rep, err), 0);
    assert_int_equal(rep.nrelations, 2);
    assert_null(fact(&c, "(xPlusYZero BoxA BinB)"));
    cdsr_case_clear(&c);
    cdsr_map_free(m);
}

/* ---- adjacency and groups ---- */

/* Four 1.2 x 0.6 desks in a row at x = 2, 4, 6, 8, y = 3, in a 10 x 6 room:
 * each touches only its neighbours in the row. */
static cdsr_map_t *row_of_desks(double y)
{
    cdsr_map_t *m = cdsr_map_new();
    add_wall_box(m, 10, 6);
    for (int i = 0; i < 4; i++) {
        char id[16];
        snprintf(id, sizeof id, "Desk%d", i + 1);
        add_object(m, id, "Desk", 2 + 2 * i, y, 0.6, 0.3);
    }
    return m;
}

/* The room of a map with walls segs[0 .. n) and no object: its area, its
 * vertex count in *nv (NULL: not asked), and whether it has vertex at. */
static double room_of_walls(cdsr_map_t *m, const cdsr_segment_t *segs, int n, int *nv, cdsr_vec2_t at, bool *has_at)
{
    m->nsegments = 0;
    m->nobjects = 0;
    for (int i = 0; i < n; i++)
        m->segments[m->nsegments++] = segs[i];
    cdsr_qsr_input_t in = cdsr_qsr_input_of_map(m);
    cdsr_polygon_t room;
    char err[CDSR_QSR_ERROR_MAX] = "";
    assert_int_equal(cdsr_qsr_room(&in, &room, err), 0);
    if (nv)
        *nv = room.n;
    if (has_at) {
        *has_at = false;
        for (int i = 0; i < room.n; i++)
            *has_at = *has_at || cdsr_vec2_dist(room.v[i], at) < 1e-9;
    }
    return cdsr_polygon_area(&room);
}

/* The room's outline from the walls seen (qsr_room.c). An 8 x 5 room
 * whose walls end short of the corner (8, 0), where a bed would hide
 * them: the bottom wall seen to x = 6, the right one from y = 2. The hull
 * of what was seen cuts the corner with the chord (6, 0)-(8, 2) (38 m2);
 * the room puts it back (40 m2). */
static void test_room_corner_hidden(void **state)
{
    (void)state;
    cdsr_map_t *m = cdsr_map_new();
    assert_non_null(m);
    int nv;
    bool corner;
    const cdsr_segment_t walls[] = {{{0, 0}, {6, 0}}, {{8, 2}, {8, 5}}, {{8, 5}, {0, 5}}, {{0, 5}, {0, 0}}};
    assert_float_equal(room_of_walls(m, walls, 4, &nv, (cdsr_vec2_t){8, 0}, &corner), 40, 1e-9);
    assert_int_equal(nv, 4);
    assert_true(corner);
    /* the same corner hidden at each corner of the room in turn (the room
     * turned by 90 degrees about its centre): wherever the hull's vertex
     * order starts, even when the run of chords closes it, 40 m2 */
    for (int turn = 1; turn < 4; turn++) {
        cdsr_segment_t turned[4];
        for (int i = 0; i < 4; i++) {
            cdsr_vec2_t e[2] = {walls[i].a, walls[i].b};
            for (int k = 0; k < 2; k++)
                for (int q = 0; q < turn; q++) /* (x, y) -> (4 - (y - 2.5), 2.5 + (x - 4)) */
                    e[k] = (cdsr_vec2_t){4 - (e[k].y - 2.5), 2.5 + (e[k].x - 4)};
            turned[i] = (cdsr_segment_t){e[0], e[1]};
        }
        assert_float_equal(room_of_walls(m, turned, 4, &nv, (cdsr_vec2_t){0, 0}, NULL), 40, 1e-9);
        assert_int_equal(nv, 4);
    }
    /* the top wall unseen but for its last 10 cm: the chord (0, 5)-(8, 5)
     * lies between parallel walls, which meet nowhere, and the corner
     * (8, 0) is still put back */
    const cdsr_segment_t no_top[] = {{{0, 0}, {6, 0}}, {{8, 2}, {8, 5}}, {{8, 4.9}, {8, 5}}, {{0, 5}, {0, 0}}};
    assert_float_equal(room_of_walls(m, no_top, 4, NULL, (cdsr_vec2_t){0, 0}, NULL), 40, 1e-9);
    /* every wall seen, the bottom one in pieces around a door gap: the hull */
    const cdsr_segment_t pieces[] = {{{0, 0}, {3, 0}}, {{4, 0}, {8, 0}}, {{8, 0}, {8, 5}}, {{8, 5}, {0, 5}}, {{0, 5}, {0, 0}}};
    assert_float_equal(room_of_walls(m, pieces, 5, NULL, (cdsr_vec2_t){0, 0}, NULL), 40, 1e-9);
    /* an L-shaped room, every wall seen: the hull's chord (4.5, 8)-(0, 4)
     * across the notch is between walls that turn inward where they end,
     * and stays (the hull's 55 m2); extended, they would meet at (0, 8),
     * outside the room */
    const cdsr_segment_t ell[] = {{{0, 0}, {8, 0}}, {{8, 0}, {8, 8}}, {{8, 8}, {4.5, 8}},
                                  {{4.5, 8}, {4.5, 4}}, {{4.5, 4}, {0, 4}}, {{0, 4}, {0, 0}}};
    assert_float_equal(room_of_walls(m, ell, 6, NULL, (cdsr_vec2_t){0, 0}, NULL), 55, 1e-9);
    /* walls turning by more than a corner's 120 degrees meet at no wall
     * corner: the chord (4, 0)-(9, 2) stays, the hull's 17.5 m2 */
    const cdsr_segment_t wedge[] = {{{0, 0}, {4, 0}}, {{9, 2}, {0, 3}}, {{0, 3}, {0, 0}}};
    assert_float_equal(room_of_walls(m, wedge, 3, &nv, (cdsr_vec2_t){0, 0}, NULL), 17.5, 1e-9);
    assert_int_equal(nv, 4);
    cdsr_map_free(m);
}

static void test_row_of_four_desks(void **state)
{
    (void)state;
    cdsr_map_t *m = row_of_desks(3);
    cdsr_qsr_input_t in = cdsr_qsr_input_of_map(m);
    cdsr_polygon_t room;
    char err[CDSR_QSR_ERROR_MAX] = "";
    assert_int_equal(cdsr_qsr_room(&in, &room, err), 0);
    assert_int_equal(room.n, 4);
    assert_float_equal(cdsr_polygon_area(&room), 60, 1e-9);
    cdsr_qsr_pair_t *pairs = NULL;
    int np = cdsr_qsr_adjacency(&in, &room, 0.5, 1.0, 0.01, &pairs, err);
    assert_int_equal(np, 3);
    assert_true(has_pair(pairs, np, 0, 1));
    assert_true(has_pair(pairs, np, 1, 2));
    assert_true(has_pair(pairs, np, 2, 3));
    /* Desks 2 m apart share the middle of the line x = 3 between them,
     * from y = 7.45 / 5.4 (where the bottom wall's samples become nearer)
     * to 24.95 / 5.4 (the top wall's): about 3.24 m. */
    assert_true(pairs[0].shared > 2.9 && pairs[0].shared < 3.6);
    free(pairs);

    cdsr_qsr_options_t opt;
    cdsr_qsr_options_default(&opt);
    cdsr_case_t c;
    cdsr_case_init(&c);
    cdsr_qsr_report_t rep;
    /* Perceiving rows, the block is one line of desks: it is that row;
     * a set of one row has one half, that row's desks. */
    assert_int_equal(cdsr_qsr_extract(m, &opt, &c, &rep, err), 0);
    assert_int_equal(rep.ngroups, 2);
    assert_int_equal(rep.nrows, 1);
    assert_non_null(fact(&c, "(isa Row1 DeskRow)"));
    assert_int_equal(count_prefix(&c, "(groupMember Row1 "), 4);
    assert_non_null(fact(&c, "(isa Half1 DeskRows)"));
    assert_int_equal(count_prefix(&c, "(groupMember Half1 "), 4);
    /* The rest is about the block as adjacency makes it. */
    opt.rows = false;
    assert_int_equal(cdsr_qsr_extract(m, &opt, &c, &rep, err), 0);
    assert_int_equal(rep.ngroups, 1);
    assert_int_equal(rep.nrows, 0);
    assert_non_null(fact(&c, "(isa Group1 DeskGroup)"));
    assert_int_equal(count_prefix(&c, "(groupMember Group1 "), 4);
    for (int i = 1; i <= 4; i++) {
        char t[64];
        snprintf(t, sizeof t, "(groupMember Group1 Desk%d)", i);
        assert_non_null(fact(&c, t));
    }
    /* d_max = sqrt(10^2 + 6^2); neighbours 2 m apart straight along x. */
    double s = 1.0 - 2.0 / sqrt(136.0);
    assert_strength(&c, "(xPlusYZero Desk1 Desk2)", s);
    assert_strength(&c, "(xMinusYZero Desk2 Desk1)", s);
    assert_strength(&c, "(xPlusYZero Desk3 Desk4)", s);
    assert_null(fact(&c, "(xPlusYZero Desk1 Desk3)"));
    assert_int_equal(rep.nrelations, 6);
    /* Anchors: 12 for the room, each desk and the group. The group's
     * leftmost band is Desk1's left side, its top band every desk's top. */
    assert_int_equal(c.nanchors, 12 * 6);
    const cdsr_case_anchor_t *a = cdsr_case_find_anchor(&c, "Group1", "YMinXFewestFn");
    assert_non_null(a);
    assert_float_equal(a->point.x, 1.4, 1e-12);
    assert_float_equal(a->point.y, 2.7, 1e-12);
    a = cdsr_case_find_anchor(&c, "Group1", "XMaxYMostFn");
    assert_float_equal(a->point.x, 8.6, 1e-12);
    assert_float_equal(a->point.y, 3.3, 1e-12);
    a = cdsr_case_find_anchor(&c, "Group1", "YMidXFewestFn");
    assert_float_equal(a->point.x, 1.4, 1e-12);
    assert_float_equal(a->point.y, 3.0, 1e-12);
    a = cdsr_case_find_anchor(&c, "Room", "YMaxXMostFn");
    assert_float_equal(a->point.x, 10, 1e-12);
    assert_float_equal(a->point.y, 6, 1e-12);
    a = cdsr_case_find_anchor(&c, "Desk3", "XMinYFewestFn");
    assert_float_equal(a->point.x, 5.4, 1e-12);
    assert_float_equal(a->point.y, 2.7, 1e-12);
    assert_string_equal(c.room, "Room");
    assert_int_equal(c.room_polygon.n, 4);

    /* The text form reads back as the same case. */
    FILE *f = tmpfile();
    assert_int_equal(cdsr_case_write(&c, f), 0);
    rewind(f);
    cdsr_case_t back;
    cdsr_case_init(&back);
    char rerr[CDSR_CASE_ERROR_MAX] = "";
    assert_int_equal(cdsr_case_read(&back, f, "row.case", rerr), 0);
    fclose(f);
    assert_int_equal(back.nfacts, c.nfacts);
    for (int i = 0; i < c.nfacts; i++) {
        assert_string_equal(back.facts[i].text, c.facts[i].text);
        assert_float_equal(back.facts[i].strength, c.facts[i].strength, 1e-6);
    }
    assert_int_equal(back.nanchors, c.nanchors);
    assert_string_equal(back.room, "Room");
    assert_int_equal(back.room_polygon.n, 4);
    cdsr_case_clear(&back);
    cdsr_case_clear(&c);
    cdsr_map_free(m);
}

/* A 9 m whiteboard along the top wall over the row (desks at y = 5): every
 * desk faces part of it, so every desk is adjacent to it. With centroids the
 * end desks would not be: Desk1's centroid (2, 5) is nearer Desk2's (4, 5)
 * than the board's (5, 5.8) wherever it is as near the board as Desk2. */
static void test_long_whiteboard_is_adjacent_to_every_desk(void **state)
{
    (void)state;
    cdsr_map_t *m = row_of_desks(5);
    add_object(m, "Whiteboard1", "Whiteboard", 5, 5.8, 4.5, 0.05);
    cdsr_qsr_options_t opt;
    cdsr_qsr_options_default(&opt);
    opt.rows = false;   /* the block as adjacency makes it */
    cdsr_case_t c;
    cdsr_case_init(&c);
    cdsr_qsr_report_t rep;
    char err[CDSR_QSR_ERROR_MAX] = "";
    assert_int_equal(cdsr_qsr_extract(m, &opt, &c, &rep, err), 0);
    assert_int_equal(rep.npairs, 3 + 4);
    assert_int_equal(rep.ngroups, 1);
    for (int i = 1; i <= 4; i++) {
        char a[32];
        snprintf(a, sizeof a, "Desk%d", i);
        assert_int_equal(count_between(&c, a, "Whiteboard1"), 1);
        assert_int_equal(count_between(&c, "Whiteboard1", a), 1);
    }
    /* The group (mean of the desks' centroids: (5, 5)) has the board 0.8
     * straight above it. */
    double s = 1.0 - 0.8 / sqrt(136.0);
    assert_strength(&c, "(xZeroYPlus Group1 Whiteboard1)", s);
    assert_strength(&c, "(xZeroYMinus Whiteboard1 Group1)", s);
    assert_int_equal(count_between(&c, "Group1", "Desk1"), 0);
    cdsr_case_clear(&c);
    cdsr_map_free(m);
}

/* A row of chairs between two rows of desks splits the desks into two
 * groups; each desk group relates to the chairs and to the chair group. */
static void test_groups_split_by_another_type(void **state)
{
    (void)state;
    cdsr_map_t *m = cdsr_map_new();
    add_wall_box(m, 10, 9);
    add_object(m, "DeskA", "Desk", 3, 2, 0.6, 0.3);
    add_object(m, "DeskB", "Desk", 5, 2, 0.6, 0.3);
    add_object(m, "ChairA", "Chair", 3, 4.5, 0.25, 0.25);
    add_object(m, "ChairB", "Chair", 5, 4.5, 0.25, 0.25);
    add_object(m, "DeskC", "Desk", 3, 7, 0.6, 0.3);
    add_object(m, "DeskD", "Desk", 5, 7, 0.6, 0.3);
    cdsr_qsr_options_t opt;
    cdsr_qsr_options_default(&opt);
    cdsr_case_t c;
    cdsr_case_init(&c);
    cdsr_qsr_report_t rep;
    char err[CDSR_QSR_ERROR_MAX] = "";
    assert_int_equal(cdsr_qsr_extract(m, &opt, &c, &rep, err), 0);
    assert_int_equal(rep.ngroups, 3);
    assert_non_null(fact(&c, "(isa Group1 DeskGroup)"));
    assert_non_null(fact(&c, "(groupMember Group1 DeskA)"));
    assert_non_null(fact(&c, "(groupMember Group1 DeskB)"));
    assert_non_null(fact(&c, "(isa Group2 ChairGroup)"));
    assert_non_null(fact(&c, "(groupMember Group3 DeskD)"));
    /* Group1 at (4, 2), the chairs at (3, 4.5), (5, 4.5), Group2 at (4, 4.5). */
    double s = 1.0 - 2.5 / sqrt(181.0);
    assert_strength(&c, "(xZeroYPlus Group1 Group2)", s);
    assert_strength(&c, "(xZeroYMinus Group2 Group1)", s);
    assert_int_equal(count_between(&c, "Group1", "ChairA"), 1);
    assert_int_equal(count_between(&c, "ChairB", "Group3"), 1);
    /* The chairs separate the desk rows: no Group1 - Group3 relation. */
    assert_int_equal(count_between(&c, "Group1", "Group3"), 0);
    cdsr_case_clear(&c);
    cdsr_map_free(m);
}

/* ---- group names from a world ---- */

static cdsr_world_t *world_row(void)
{
    cdsr_world_t *w = calloc(1, sizeof *w);
    strcpy(w->name, "row");
    strcpy(w->room_entity, "Room3");
    cdsr_vec2_t c[4] = {{0, 0}, {10, 0}, {10, 6}, {0, 6}};
    w->outline.n = 4;
    for (int i = 0; i < 4; i++) {
        w->outline.v[i] = c[i];
        w->walls[w->nwalls++] = (cdsr_segment_t){c[i], c[(i + 1) % 4]};
    }
    for (int i = 0; i < 4; i++) {
        cdsr_world_object_t *o = &w->objects[w->nobjects++];
        snprintf(o->id, sizeof o->id, "Desk%d", i + 1);
        strcpy(o->type, "Desk");
        o->pose = (cdsr_pose2_t){2 + 2 * i, 3, 0};
        cdsr_polygon_box(&o->footprint, o->pose, 0.6, 0.3);
    }
    return w;
}

static void test_group_takes_world_name(void **state)
{
    (void)state;
    cdsr_world_t *w = world_row();
    cdsr_world_group_t *g = &w->groups[w->ngroups++];
    strcpy(g->name, "Front");
    strcpy(g->type, "Desk");
    g->nmembers = 4;
    for (int i = 0; i < 4; i++)
        g->members[i] = 3 - i;
    cdsr_map_t *m = cdsr_map_new();
    assert_int_equal(cdsr_map_from_world(m, w), 0);
    cdsr_qsr_options_t opt;
    cdsr_qsr_options_from_world(&opt, w);
    opt.rows = false;   /* the blocks adjacency makes, and the paper's case */
    cdsr_case_t c;
    cdsr_case_init(&c);
    cdsr_qsr_report_t rep;
    char err[CDSR_QSR_ERROR_MAX] = "";
    assert_int_equal(cdsr_qsr_extract(m, &opt, &c, &rep, err), 0);
    assert_int_equal(rep.nnamed, 1);
    assert_int_equal(rep.nunmatched, 0);
    assert_non_null(fact(&c, "(isa Front DeskGroup)"));
    assert_non_null(fact(&c, "(isa Room3 Room)"));
    assert_string_equal(c.room, "Room3");
    assert_non_null(cdsr_case_find_anchor(&c, "Front", "YMinXFewestFn"));
    assert_non_null(cdsr_case_find_anchor(&c, "Room3", "YMinXFewestFn"));

    /* A world group of three of the four desks (Desk2..Desk4) equals no
     * computed group: it is added as given, and the computed group gets a
     * fresh name, skipping an object called Group1. */
    g->nmembers = 3;
    strcpy(m->objects[0].id, "Group1");
    strcpy(w->objects[0].id, "Group1");
    assert_int_equal(cdsr_qsr_extract(m, &opt, &c, &rep, err), 0);
    assert_int_equal(rep.nnamed, 0);
    assert_int_equal(rep.nadded, 1);
    assert_int_equal(rep.nunmatched, 0);
    assert_int_equal(rep.ngroups, 2);
    assert_non_null(fact(&c, "(isa Group2 DeskGroup)"));
    assert_non_null(fact(&c, "(groupMember Group2 Group1)"));
    assert_non_null(fact(&c, "(isa Front DeskGroup)"));
    assert_int_equal(count_prefix(&c, "(groupMember Front "), 3);
    assert_null(fact(&c, "(groupMember Front Group1)"));
    /* Front (at the mean of (4,3), (6,3), (8,3)) has its one non-member
     * neighbour, the object Group1 at (2, 3), 4 m straight to its left; it
     * shares members with Group2, so the two are not related. */
    assert_strength(&c, "(xMinusYZero Front Group1)", 1.0 - 4.0 / sqrt(136.0));
    assert_strength(&c, "(xPlusYZero Group1 Front)", 1.0 - 4.0 / sqrt(136.0));
    assert_int_equal(count_between(&c, "Front", "Group2"), 0);
    assert_int_equal(count_between(&c, "Group2", "Front"), 0);
    const cdsr_case_anchor_t *a = cdsr_case_find_anchor(&c, "Front", "YMinXFewestFn");
    assert_non_null(a);
    assert_float_equal(a->point.x, 3.4, 1e-12);
    assert_float_equal(a->point.y, 2.7, 1e-12);

    /* Without adding, it is reported and left out. */
    opt.add_world_groups = false;
    assert_int_equal(cdsr_qsr_extract(m, &opt, &c, &rep, err), 0);
    assert_int_equal(rep.nadded, 0);
    assert_int_equal(rep.nunmatched, 1);
    assert_string_equal(rep.unmatched, "Front");
    assert_null(fact(&c, "(isa Front DeskGroup)"));
    assert_non_null(fact(&c, "(isa Group2 DeskGroup)"));
    cdsr_case_clear(&c);
    cdsr_map_free(m);
    free(w);
}

/* ---- a classroom like the paper's top room ---- */

/* Distinct arguments of every fact, atoms and (Fn E) terms alike: how the
 * paper counts "entities" (8 desks, the group, the room, their types, the
 * CDSR, its type and the anchor terms of its boundary). */
static int count_entities(const cdsr_case_t *c)
{
    char (*seen)[CDSR_CASE_FACT_MAX] = calloc((size_t)c->nfacts * 8, sizeof *seen);
    int n = 0;
    for (int i = 0; i < c->nfacts; i++) {
        const char *s = c->facts[i].text + 1;
        while (*s && *s != ' ')
            s++;                       /* the predicate */
        while (*s == ' ') {
            s++;
            const char *b = s;
            int depth = 0;
            while (*s && (depth > 0 || (*s != ' ' && *s != ')'))) {
                depth += *s == '(' ? 1 : *s == ')' ? -1 : 0;
                s++;
            }
            char arg[CDSR_CASE_FACT_MAX];
            snprintf(arg, sizeof arg, "%.*s", (int)(s - b), b);
            int k = 0;
            while (k < n && strcmp(seen[k], arg) != 0)
                k++;
            if (k == n)
                strcpy(seen[n++], arg);
        }
    }
    free(seen);
    return n;
}

static void test_paper_sized_classroom(void **state)
{
    (void)state;
    /* Two rows of four 0.6 x 1.2 desks, 1.7 m apart along y and 1.6 m between rows, in
     * an 8 x 7 room, taught with the front region of the paper's Fig. 2. */
    cdsr_world_t *w = calloc(1, sizeof *w);
    strcpy(w->room_entity, "Room3");
    cdsr_vec2_t c4[4] = {{0, 0}, {8, 0}, {8, 7}, {0, 7}};
    for (int i = 0; i < 4; i++)
        w->walls[w->nwalls++] = (cdsr_segment_t){c4[i], c4[(i + 1) % 4]};
    for (int r = 0; r < 2; r++)
        for (int k = 0; k < 4; k++) {
            cdsr_world_object_t *o = &w->objects[w->nobjects++];
            snprintf(o->id, sizeof o->id, "Desk%d", w->nobjects);
            strcpy(o->type, "Desk");
            o->pose = (cdsr_pose2_t){3.0 + 1.6 * r, 1.0 + 1.7 * k, 0};
            cdsr_polygon_box(&o->footprint, o->pose, 0.3, 0.6);
        }
    cdsr_world_group_t *g = &w->groups[w->ngroups++];
    strcpy(g->name, "Group1");
    strcpy(g->type, "Desk");
    g->nmembers = 8;
    for (int i = 0; i < 8; i++)
        g->members[i] = i;
    cdsr_world_region_t *reg = &w->regions[w->nregions++];
    strcpy(reg->name, "CDSR9");
    strcpy(reg->type, "FrontRegion");
    const char *bs[5][2] = {
        {"(YMaxXFewestFn Room3)", "(YMinXFewestFn Room3)"},
        {"(YMinXFewestFn Room3)", "(YMinXFewestFn Group1)"},
        {"(YMinXFewestFn Group1)", "(YMidXFewestFn Group1)"},
        {"(YMidXFewestFn Group1)", "(YMaxXFewestFn Group1)"},
        {"(YMaxXFewestFn Group1)", "(YMaxXFewestFn Room3)"},
    };
    for (int b = 0; b < 5; b++) {
        strcpy(reg->boundary[b].anchor_from, bs[b][0]);
        strcpy(reg->boundary[b].anchor_to, bs[b][1]);
    }
    reg->nboundary = 5;

    cdsr_map_t *m = cdsr_map_new();
    assert_int_equal(cdsr_map_from_world(m, w), 0);
    cdsr_qsr_options_t opt;
    cdsr_qsr_options_from_world(&opt, w);
    opt.rows = false;   /* the blocks adjacency makes, and the paper's case */
    cdsr_case_t c;
    cdsr_case_init(&c);
    cdsr_qsr_report_t rep;
    char err[CDSR_QSR_ERROR_MAX] = "";
    assert_int_equal(cdsr_qsr_extract(m, &opt, &c, &rep, err), 0);
    assert_int_equal(cdsr_qsr_add_regions(&c, w, err), 0);
    /* The 2 x 4 grid: 6 pairs along the rows and 4 across; the diagonal
     * cells of a perfect grid meet in a point and do not count. */
    assert_int_equal(rep.npairs, 10);
    assert_int_equal(rep.ngroups, 1);
    assert_int_equal(rep.nnamed, 1);
    assert_int_equal(rep.nrelations, 20);
    assert_int_equal(count_prefix(&c, "(regionType "), 1);
    assert_int_equal(count_prefix(&c, "(boundarySegment "), 5);
    /* 1 + 8 + 1 isa, 8 members, 20 relations, 6 region facts and which
     * way the 8 desks and their group face: 53. */
    assert_int_equal(c.nfacts, 53);
    assert_int_equal(count_prefix(&c, "(xPlusYZeroFacing "), 9);
    assert_int_equal(count_entities(&c), 20);
    /* Without facing, the paper's facts: 44, near its 50 (its grid was not
     * perfect, so some diagonals counted). */
    cdsr_case_t paper;
    cdsr_case_init(&paper);
    opt.facing = false;
    assert_int_equal(cdsr_qsr_extract(m, &opt, &paper, NULL, err), 0);
    assert_int_equal(cdsr_qsr_add_regions(&paper, w, err), 0);
    assert_int_equal(paper.nfacts, 44);
    cdsr_case_clear(&paper);
    /* Every anchor the region uses is in the table. */
    assert_non_null(cdsr_case_find_anchor(&c, "Group1", "YMidXFewestFn"));
    assert_non_null(cdsr_case_find_anchor(&c, "Room3", "YMaxXFewestFn"));
    /* The front-left corner of the group: Desk1's lower left corner. */
    const cdsr_case_anchor_t *a = cdsr_case_find_anchor(&c, "Group1", "YMinXFewestFn");
    assert_float_equal(a->point.x, 2.7, 1e-12);
    assert_float_equal(a->point.y, 0.4, 1e-12);
    cdsr_case_clear(&c);
    cdsr_map_free(m);
    free(w);
}

/* ---- errors ---- */

static void test_bad_maps_are_refused(void **state)
{
    (void)state;
    cdsr_qsr_options_t opt;
    cdsr_qsr_options_default(&opt);
    cdsr_case_t c;
    cdsr_case_init(&c);
    char err[CDSR_QSR_ERROR_MAX] = "";

    cdsr_map_t *m = cdsr_map_new();
    assert_int_equal(cdsr_qsr_extract(m, &opt, &c, NULL, err), -1);
    assert_non_null(strstr(err, "room"));
    cdsr_map_free(m);

    m = row_of_desks(3);
    strcpy(m->objects[2].id, "Desk1");
    assert_int_equal(cdsr_qsr_extract(m, &opt, &c, NULL, err), -1);
    assert_non_null(strstr(err, "Desk1"));
    assert_non_null(strstr(err, "twice"));
    assert_int_equal(c.nfacts, 0);

    strcpy(m->objects[2].id, "Desk 3");
    assert_int_equal(cdsr_qsr_extract(m, &opt, &c, NULL, err), -1);
    assert_non_null(strstr(err, "index 2"));

    strcpy(m->objects[2].id, "Desk3");
    m->objects[1].footprint.v[0].x = NAN;
    assert_int_equal(cdsr_qsr_extract(m, &opt, &c, NULL, err), -1);
    assert_non_null(strstr(err, "Desk2"));
    m->objects[1].footprint.v[0].x = 3.4;

    m->objects[3].footprint.n = 0;
    assert_int_equal(cdsr_qsr_extract(m, &opt, &c, NULL, err), -1);
    assert_non_null(strstr(err, "Desk4"));
    m->objects[3].footprint.n = 4;

    m->objects[0].pose.theta = INFINITY; /* which way it faces (Facing) */
    assert_int_equal(cdsr_qsr_extract(m, &opt, &c, NULL, err), -1);
    assert_non_null(strstr(err, "Desk1"));
    assert_non_null(strstr(err, "heading"));
    m->objects[0].pose.theta = 0;

    opt.sample_spacing = 0;
    assert_int_equal(cdsr_qsr_extract(m, &opt, &c, NULL, err), -1);
    assert_non_null(strstr(err, "sample_spacing"));
    cdsr_qsr_options_default(&opt);
    assert_int_equal(cdsr_qsr_extract(m, &opt, &c, NULL, err), 0);
    cdsr_case_clear(&c);
    cdsr_map_free(m);
}

/* Without segments the room is the hull of the footprints. */
static void test_room_from_footprints(void **state)
{
    (void)state;
    cdsr_map_t *m = row_of_desks(3);
    m->nsegments = 0;
    cdsr_qsr_input_t in = cdsr_qsr_input_of_map(m);
    cdsr_polygon_t room;
    char err[CDSR_QSR_ERROR_MAX] = "";
    assert_int_equal(cdsr_qsr_room(&in, &room, err), 0);
    assert_int_equal(room.n, 4);
    assert_float_equal(cdsr_polygon_area(&room), (8.6 - 1.4) * 0.6, 1e-9);
    cdsr_map_free(m);
}

/* Degenerate site sets: points in a line (a 1-D triangulation), one
 * object, none. */
static void test_adjacency_degenerate(void **state)
{
    (void)state;
    cdsr_map_t *m = cdsr_map_new();
    for (int i = 0; i < 3; i++) {
        cdsr_map_object_t *o = &m->objects[m->nobjects++];
        snprintf(o->id, sizeof o->id, "P%d", i);
        strcpy(o->type, "Post");
        o->footprint.n = 1;
        o->footprint.v[0] = (cdsr_vec2_t){2.0 * i, 1.0};
    }
    cdsr_qsr_input_t in = cdsr_qsr_input_of_map(m);
    cdsr_qsr_pair_t *pairs = NULL;
    char err[CDSR_QSR_ERROR_MAX] = "";
    int np = cdsr_qsr_adjacency(&in, NULL, 0.5, 1.0, 0.01, &pairs, err);
    assert_int_equal(np, 2);
    assert_true(has_pair(pairs, np, 0, 1));
    assert_true(has_pair(pairs, np, 1, 2));
    free(pairs);
    in.nobjects = 1;
    assert_int_equal(cdsr_qsr_adjacency(&in, NULL, 0.5, 1.0, 0.01, &pairs, err), 0);
    assert_null(pairs);
    in.nobjects = 0;
    assert_int_equal(cdsr_qsr_adjacency(&in, NULL, 0.5, 1.0, 0.01, &pairs, err), 0);
    assert_int_equal(cdsr_qsr_adjacency(&in, NULL, 0, 1.0, 0.01, &pairs, err), -1);
    cdsr_map_free(m);
}

/* Sites at equal coordinates: the first object's label stays. A bounding
 * site on object 0's only site does not take it (object 0 keeps its cell
 * against object 1 across x = 2); an object listed second at the same
 * site does not take it either, so object 0 still borders objects 1 and
 * 2. */
static bool has_cgal_pair(const cdsr_qsr_cgal_pair_t *p, int n, int a, int b)
{
    for (int i = 0; i < n; i++)
        if (p[i].a == a && p[i].b == b)
            return true;
    return false;
}

static void test_coincident_sites_keep_the_first_label(void **state)
{
    (void)state;
    cdsr_qsr_cgal_pair_t *pairs = NULL;
    const cdsr_vec2_t s1[] = {{0, 0}, {4, 0}, {0, 0}, {2, 3}, {2, -3}};
    const int l1[] = {0, 1, -1, -1, -1};
    int np = cdsr_qsr_cgal_adjacency(s1, l1, 5, 0, &pairs);
    assert_int_equal(np, 1);
    assert_true(has_cgal_pair(pairs, np, 0, 1));
    /* on the bisector x = 2, between the circumcentres (2, 5/6) and
     * (2, -5/6) of the triangles with (2,3) and (2,-3): 4 + y^2 = (3 - y)^2 */
    assert_float_equal(pairs[0].shared, 5.0 / 3.0, 1e-9);
    free(pairs);
    const cdsr_vec2_t s2[] = {{0, 0}, {0, 0}, {4, 0}, {2, 3}};
    const int l2[] = {0, 1, 1, 2};
    np = cdsr_qsr_cgal_adjacency(s2, l2, 4, 0, &pairs);
    assert_int_equal(np, 3);
    assert_true(has_cgal_pair(pairs, np, 0, 1));
    assert_true(has_cgal_pair(pairs, np, 0, 2));
    assert_true(has_cgal_pair(pairs, np, 1, 2));
    free(pairs);
}

/* ---- the room's canonical frame ---- */

static cdsr_vec2_t rot(cdsr_vec2_t p, double a)
{
    return (cdsr_vec2_t){cos(a) * p.x - sin(a) * p.y, sin(a) * p.x + cos(a) * p.y};
}

/* A 10 x 6 room with a whiteboard and five desks set irregularly (no
 * Voronoi ties), and the same map turned by angle about the origin. */
/* m turned about the origin by angle: walls, footprints and poses. */
static void turn_map(cdsr_map_t *m, double angle)
{
    for (int i = 0; i < m->nsegments; i++)
        m->segments[i] = (cdsr_segment_t){rot(m->segments[i].a, angle), rot(m->segments[i].b, angle)};
    for (int i = 0; i < m->nobjects; i++) {
        cdsr_map_object_t *o = &m->objects[i];
        for (int k = 0; k < o->footprint.n; k++)
            o->footprint.v[k] = rot(o->footprint.v[k], angle);
        cdsr_vec2_t p = rot((cdsr_vec2_t){o->pose.x, o->pose.y}, angle);
        o->pose = (cdsr_pose2_t){p.x, p.y, o->pose.theta + angle};
    }
}

static void frame_room(cdsr_map_t *m, double angle)
{
    memset(m, 0, sizeof *m);
    add_wall_box(m, 10, 6);
    add_object(m, "Whiteboard1", "Whiteboard", 5, 5.8, 1.5, 0.1);
    add_object(m, "Desk1", "Desk", 2.1, 3.9, 0.6, 0.4);
    add_object(m, "Desk2", "Desk", 5.0, 4.1, 0.6, 0.4);
    add_object(m, "Desk3", "Desk", 6.6, 3.8, 0.6, 0.4);
    add_object(m, "Desk4", "Desk", 3.2, 1.7, 0.6, 0.4);
    add_object(m, "Desk5", "Desk", 7.4, 1.9, 0.6, 0.4);
    turn_map(m, angle);
}

/* Which way things face: the axis direction nearest each heading, in the
 * room's frame; a group faces where all its members do. Desks whose users
 * look at the whiteboard (+y), the whiteboard facing into the room (-y),
 * two chairs that face different ways (one given five turns more than
 * +y), a bin at 44 degrees (nearer +x) and a cupboard at 136 (nearer -x). The same room turned by 30 degrees, its
 * headings with it, faces the same ways. */
static void facing_room(cdsr_map_t *m, double angle)
{
    memset(m, 0, sizeof *m);
    add_wall_box(m, 10, 6);
    add_object(m, "Whiteboard1", "Whiteboard", 5, 5.8, 1.5, 0.1);
    add_object(m, "Desk1", "Desk", 3.0, 3.2, 0.6, 0.4);
    add_object(m, "Desk2", "Desk", 4.3, 3.2, 0.6, 0.4);
    add_object(m, "Chair1", "Chair", 3.0, 2.2, 0.25, 0.25);
    add_object(m, "Chair2", "Chair", 3.7, 2.2, 0.25, 0.25);
    add_object(m, "Bin1", "Bin", 9.0, 0.5, 0.2, 0.2);
    add_object(m, "Cupboard1", "Cupboard", 0.5, 0.5, 0.3, 0.3);
    const double deg[] = {-90, 90, 90, 90 + 5 * 360, 0, 44, 136}; /* Chair1: five turns more */
    for (int i = 0; i < m->nobjects; i++)
        m->objects[i].pose.theta = deg[i] * M_PI / 180.0;
    turn_map(m, angle);
}

static void test_facing(void **state)
{
    (void)state;
    cdsr_map_t *m = cdsr_map_new();
    cdsr_qsr_options_t o;
    cdsr_qsr_options_default(&o);
    char err[CDSR_QSR_ERROR_MAX];
    for (int turned = 0; turned < 2; turned++) {
        facing_room(m, turned ? 30.0 * M_PI / 180.0 : 0);
        cdsr_case_t c;
        cdsr_case_init(&c);
        cdsr_qsr_report_t r;
        assert_int_equal(cdsr_qsr_extract(m, &o, &c, &r, err), 0);
        assert_int_equal(r.ngroups, 2);
        assert_non_null(fact(&c, "(xZeroYMinusFacing Whiteboard1)"));
        assert_non_null(fact(&c, "(xZeroYPlusFacing Desk1)"));
        assert_non_null(fact(&c, "(xZeroYPlusFacing Desk2)"));
        assert_non_null(fact(&c, "(xZeroYPlusFacing Chair1)"));
        assert_non_null(fact(&c, "(xPlusYZeroFacing Chair2)"));
        assert_non_null(fact(&c, "(xPlusYZeroFacing Bin1)"));
        assert_non_null(fact(&c, "(xMinusYZeroFacing Cupboard1)"));
        /* the desks' group faces +y; the chairs' faces no one way */
        assert_non_null(fact(&c, "(isa Group1 DeskGroup)"));
        assert_non_null(fact(&c, "(isa Group2 ChairGroup)"));
        assert_non_null(fact(&c, "(xZeroYPlusFacing Group1)"));
        int n = 0;
        for (int i = 0; i < c.nfacts; i++) {
            const char *t = c.facts[i].text;
            size_t len = strlen(t);
            if (len > 8 && strcmp(t + len - 8, " Group2)") == 0 && strstr(t, "Facing "))
                fail_msg("the chairs' group faces: %s", t);
            n += strstr(t, "Facing ") != NULL;
            assert_false(strstr(t, "Facing ") && c.facts[i].has_strength);
        }
        assert_int_equal(n, 8);
        cdsr_case_clear(&c);
    }
    o.facing = false;
    cdsr_case_t c;
    cdsr_case_init(&c);
    assert_int_equal(cdsr_qsr_extract(m, &o, &c, NULL, err), 0);
    assert_null(fact(&c, "(xZeroYPlusFacing Desk1)"));
    cdsr_case_clear(&c);
    cdsr_map_free(m);
}

/* Turned by 30 degrees, the room is described as it stands: the same facts
 * and strengths as the axis-aligned room, its anchors the axis-aligned
 * room's turned back into the map; without the frame the facts differ. */
static void test_canonical_frame(void **state)
{
    (void)state;
    const double a = 30.0 * M_PI / 180.0;
    cdsr_map_t *m0 = cdsr_map_new(), *m1 = cdsr_map_new();
    frame_room(m0, 0);
    frame_room(m1, a);
    cdsr_qsr_options_t o;
    cdsr_qsr_options_default(&o);
    cdsr_case_t c0, c1, c2;
    cdsr_case_init(&c0);
    cdsr_case_init(&c1);
    cdsr_case_init(&c2);
    cdsr_qsr_report_t r0, r1;
    char err[CDSR_QSR_ERROR_MAX];
    assert_int_equal(cdsr_qsr_extract(m0, &o, &c0, &r0, err), 0);
    assert_int_equal(cdsr_qsr_extract(m1, &o, &c1, &r1, err), 0);
    assert_float_equal(r0.frame_angle, 0, 0);
    assert_float_equal(r1.frame_angle, a, 1e-9);
    assert_int_equal(c0.nfacts, c1.nfacts);
    assert_true(c0.nfacts > 12);
    for (int i = 0; i < c0.nfacts; i++) {
        assert_string_equal(c0.facts[i].text, c1.facts[i].text);
        assert_float_equal(c0.facts[i].strength, c1.facts[i].strength, 1e-9);
    }
    assert_int_equal(c0.nanchors, c1.nanchors);
    for (int i = 0; i < c0.nanchors; i++) {
        cdsr_vec2_t t = rot(c0.anchors[i].point, a);
        assert_string_equal(c0.anchors[i].function, c1.anchors[i].function);
        assert_float_equal(t.x, c1.anchors[i].point.x, 1e-9);
        assert_float_equal(t.y, c1.anchors[i].point.y, 1e-9);
    }
    /* The whiteboard's top-right corner (6.5, 5.9), turned into the map. */
    const cdsr_case_anchor_t *wb = cdsr_case_find_anchor(&c1, "Whiteboard1", "XMaxYMostFn");
    assert_non_null(wb);
    cdsr_vec2_t corner = rot((cdsr_vec2_t){6.5, 5.9}, a);
    assert_float_equal(wb->point.x, corner.x, 1e-9);
    assert_float_equal(wb->point.y, corner.y, 1e-9);
    /* Desk2 is straight below the whiteboard: xZeroYMinus in its frame,
     * xPlusYMinus (300 degrees) in the map's. */
    assert_non_null(fact(&c1, "(xZeroYMinus Whiteboard1 Desk2)"));
    o.canonical_frame = false;
    assert_int_equal(cdsr_qsr_extract(m1, &o, &c2, NULL, err), 0);
    assert_null(fact(&c2, "(xZeroYMinus Whiteboard1 Desk2)"));
    assert_non_null(fact(&c2, "(xPlusYMinus Whiteboard1 Desk2)"));
    /* A room within 2 degrees of the axes is not turned. */
    frame_room(m1, 1.5 * M_PI / 180.0);
    o.canonical_frame = true;
    assert_int_equal(cdsr_qsr_extract(m1, &o, &c2, &r1, err), 0);
    assert_float_equal(r1.frame_angle, 0, 0);
    cdsr_case_clear(&c0);
    cdsr_case_clear(&c1);
    cdsr_case_clear(&c2);
    cdsr_map_free(m0);
    cdsr_map_free(m1);
}

/* o turned about its position by a (footprint and heading). */
static void turn_object(cdsr_map_object_t *o, double a)
{
    for (int k = 0; k < o->footprint.n; k++) {
        cdsr_vec2_t r = rot((cdsr_vec2_t){o->footprint.v[k].x - o->pose.x, o->footprint.v[k].y - o->pose.y}, a);
        o->footprint.v[k] = (cdsr_vec2_t){o->pose.x + r.x, o->pose.y + r.y};
    }
    o->pose.theta += a;
}

/* frame_room(m, 0) with each object turned about its position by a few
 * tenths of a degree, as a mapped object's averaged heading is. */
static void jitter_headings(cdsr_map_t *m)
{
    static const double deg[] = {0.4, -0.7, 0.3, -0.2, 0.6, -0.5};
    for (int i = 0; i < m->nobjects; i++) turn_object(&m->objects[i], deg[i % 6] * M_PI / 180.0);
}

/* Objects a few tenths of a degree off square are squared to the room
 * before the relations are computed: the case is the square room's, facts,
 * strengths and anchors; with square_objects = 0 the anchors move with the
 * tilt. An object 10 degrees off is a real angle and stays as it is. */
static void test_mapped_objects_are_squared(void **state)
{
    (void)state;
    cdsr_map_t *m0 = cdsr_map_new(), *m1 = cdsr_map_new();
    frame_room(m0, 0);
    frame_room(m1, 0);
    jitter_headings(m1);
    cdsr_qsr_options_t o;
    cdsr_qsr_options_default(&o);
    assert_float_equal(o.square_objects, 5.0 * M_PI / 180.0, 1e-15);
    cdsr_case_t c0, c1;
    cdsr_case_init(&c0);
    cdsr_case_init(&c1);
    char err[CDSR_QSR_ERROR_MAX];
    assert_int_equal(cdsr_qsr_extract(m0, &o, &c0, NULL, err), 0);
    assert_int_equal(cdsr_qsr_extract(m1, &o, &c1, NULL, err), 0);
    assert_int_equal(c0.nfacts, c1.nfacts);
    for (int i = 0; i < c0.nfacts; i++) {
        assert_string_equal(c0.facts[i].text, c1.facts[i].text);
        assert_float_equal(c0.facts[i].strength, c1.facts[i].strength, 1e-9);
    }
    assert_int_equal(c0.nanchors, c1.nanchors);
    for (int i = 0; i < c0.nanchors; i++) {
        assert_float_equal(c0.anchors[i].point.x, c1.anchors[i].point.x, 1e-9);
        assert_float_equal(c0.anchors[i].point.y, c1.anchors[i].point.y, 1e-9);
    }
    /* Unsquared, Desk1's corner (1.5, 4.3) moves with its 0.7 degree turn. */
    o.square_objects = 0;
    assert_int_equal(cdsr_qsr_extract(m1, &o, &c1, NULL, err), 0);
    const cdsr_case_anchor_t *d = cdsr_case_find_anchor(&c1, "Desk1", "XMinYMostFn");
    assert_non_null(d);
    assert_true(fabs(d->point.x - 1.5) > 1e-3 || fabs(d->point.y - 4.3) > 1e-3);
    o.square_objects = 1.0; /* more than 45 degrees: refused */
    assert_int_equal(cdsr_qsr_extract(m1, &o, &c1, NULL, err), -1);
    /* 10 degrees off: kept. */
    cdsr_map_object_t desk = m0->objects[1];
    cdsr_polygon_t before;
    turn_object(&desk, 10 * M_PI / 180);
    before = desk.footprint;
    cdsr_qsr_frame_square_objects(&desk, 1, 5.0 * M_PI / 180.0);
    assert_float_equal(desk.pose.theta, 10 * M_PI / 180, 0);
    for (int k = 0; k < desk.footprint.n; k++) {
        assert_float_equal(desk.footprint.v[k].x, before.v[k].x, 0);
        assert_float_equal(desk.footprint.v[k].y, before.v[k].y, 0);
    }
    cdsr_case_clear(&c0);
    cdsr_case_clear(&c1);
    cdsr_map_free(m0);
    cdsr_map_free(m1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_strength_45_degrees_half_dmax),
        cmocka_unit_test(test_extract_45_degrees),
        cmocka_unit_test(test_room_corner_hidden),
        cmocka_unit_test(test_row_of_four_desks),
        cmocka_unit_test(test_long_whiteboard_is_adjacent_to_every_desk),
        cmocka_unit_test(test_groups_split_by_another_type),
        cmocka_unit_test(test_group_takes_world_name),
        cmocka_unit_test(test_paper_sized_classroom),
        cmocka_unit_test(test_bad_maps_are_refused),
        cmocka_unit_test(test_room_from_footprints),
        cmocka_unit_test(test_adjacency_degenerate),
        cmocka_unit_test(test_coincident_sites_keep_the_first_label),
        cmocka_unit_test(test_canonical_frame),
        cmocka_unit_test(test_mapped_objects_are_squared),
        cmocka_unit_test(test_facing),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
