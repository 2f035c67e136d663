#include "bench_room.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "anchor.h"
#include "geom.h"

#define SPACING 1.5

static int add_anchors(cdsr_case_t *c, const char *entity, const cdsr_polygon_t *const *polys, int n)
{
    for (int k = 0; k < CDSR_ANCHOR_NFUNCTIONS; k++) {
        cdsr_anchor_fn_t fn;
        cdsr_vec2_t p;
        if (cdsr_anchor_function(k, &fn) != 0 || cdsr_anchor_eval_polygons(polys, n, fn, CDSR_ANCHOR_BAND, &p) != 0)
            return -1;
        if (cdsr_case_add_anchor(c, entity, cdsr_anchor_name(k), p) != 0)
            return -1;
    }
    return 0;
}

static const char *relation(int dx, int dy)
{
    static const char *names[3][3] = {{"xMinusYMinus", "xMinusYZero", "xMinusYPlus"},
                                      {"xZeroYMinus", NULL, "xZeroYPlus"},
                                      {"xPlusYMinus", "xPlusYZero", "xPlusYPlus"}};
    return names[dx + 1][dy + 1];
}

int cdsr_bench_classroom(cdsr_case_t *c, int rows, int cols, const char *desk_prefix, const char *room,
                         const char *group, bool with_region)
{
    cdsr_case_init(c);
    snprintf(c->room, sizeof c->room, "%s", room);
    double w = 2 + SPACING * cols + 1, h = SPACING * rows + 2;
    c->room_polygon = (cdsr_polygon_t){.n = 4, .v = {{0, 0}, {w, 0}, {w, h}, {0, h}}};
    double dmax = hypot(w, h);
    static cdsr_polygon_t desks[64];
    const cdsr_polygon_t *all[64];
    int n = rows * cols;
    if (n > 64)
        return -1;
    char f[CDSR_CASE_FACT_MAX], name[64], other[64];
    int rc = 0;
    for (int i = 0; i < n; i++) {
        snprintf(name, sizeof name, "%s%d", desk_prefix, i + 1);
        snprintf(f, sizeof f, "(isa %s Desk)", name);
        rc |= cdsr_case_add_fact(c, f, false, 0);
        cdsr_pose2_t pose = {2 + SPACING * (i % cols), 1.5 + SPACING * (i / cols), 0};
        cdsr_polygon_box(&desks[i], pose, 0.6, 0.3);
        all[i] = &desks[i];
        rc |= add_anchors(c, name, &all[i], 1);
    }
    for (int i = 0; i < n; i++) {
        snprintf(f, sizeof f, "(groupMember %s %s%d)", group, desk_prefix, i + 1);
        rc |= cdsr_case_add_fact(c, f, false, 0);
    }
    snprintf(f, sizeof f, "(isa %s DeskGroup)", group);
    rc |= cdsr_case_add_fact(c, f, false, 0);
    snprintf(f, sizeof f, "(isa %s Room)", room);
    rc |= cdsr_case_add_fact(c, f, false, 0);
    rc |= add_anchors(c, group, all, n);
    const cdsr_polygon_t *rp = &c->room_polygon;
    rc |= add_anchors(c, room, &rp, 1);
    /* Grid neighbours lie exactly along a canonical vector, so theta = 0
     * and Eq. 1 leaves s = 1 - d / d_max. */
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) {
            int dx = j % cols - i % cols, dy = j / cols - i / cols;
            if (i == j || dx < -1 || dx > 1 || dy < -1 || dy > 1)
                continue;
            snprintf(name, sizeof name, "%s%d", desk_prefix, i + 1);
            snprintf(other, sizeof other, "%s%d", desk_prefix, j + 1);
            snprintf(f, sizeof f, "(%s %s %s)", relation(dx, dy), name, other);
            rc |= cdsr_case_add_fact(c, f, true, 1 - SPACING * hypot(dx, dy) / dmax);
        }
    if (with_region) {
        /* Around the front: the room's left wall, then the group's left side. */
        const char *fns[5] = {"YMaxXFewestFn", "YMinXFewestFn", "YMinXFewestFn", "YMidXFewestFn", "YMaxXFewestFn"};
        const bool on_room[5] = {true, true, false, false, false};
        rc |= cdsr_case_add_fact(c, "(regionType CDSR9 FrontRegion)", false, 0);
        for (int s = 0; s < 5; s++) {
            int t = (s + 1) % 5;
            snprintf(f, sizeof f, "(boundarySegment CDSR9 (%s %s) (%s %s))", fns[s], on_room[s] ? room : group, fns[t],
                     on_room[t] ? room : group);
            rc |= cdsr_case_add_fact(c, f, false, 0);
        }
    }
    return rc ? -1 : 0;
}
