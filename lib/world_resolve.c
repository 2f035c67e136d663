/* The world-file reader's checks after the last line (lib/world_parse.c
 * reads the lines): everything that names something defined elsewhere in
 * the file (types, group members, anchor entities, the outline for doors
 * and waypoints) is resolved here, so the order of statements does not
 * matter. Each deferred check kept the line and column it came from, so its
 * message points at the right place. */
#include "world_parse_internal.h"

#include <math.h>
#include <string.h>

#define DOOR_SNAP 0.5     /* how far a door's centre may be from its wall */

static const cdsr_world_type_t *find_type(const ctx_t *c, const char *name)
{
    const cdsr_world_type_t *t = cdsr_world_types_find(c->local, name);
    if (!t && c->lib)
        t = cdsr_world_types_find(c->lib, name);
    return t;
}

/* How far a footprint corner may stand beyond the outline: an object
 * against a wall may touch it, give or take a rounding. */
#define OBJECT_SLACK 0.05

static bool outside_outline(const cdsr_polygon_t *outline, const cdsr_polygon_t *fp)
{
    for (int k = 0; k < fp->n; k++) {
        if (cdsr_polygon_contains(outline, fp->v[k]))
            continue;
        double d = INFINITY;
        for (int e = 0; e < outline->n; e++)
            d = fmin(d, cdsr_point_segment_dist(fp->v[k], outline->v[e], outline->v[(e + 1) % outline->n]));
        if (d > OBJECT_SLACK)
            return true;
    }
    return false;
}

static int resolve_objects(ctx_t *c)
{
    cdsr_world_t *w = c->w;
    for (int i = 0; i < w->nobjects; i++) {
        cdsr_world_object_t *o = &w->objects[i];
        const object_extra_t *x = &c->obj[i];
        const cdsr_world_type_t *t = find_type(c, o->type);
        if (!t) {
            if (c->lib && c->lib->path[0])
                return fail_w(c, x->type_at,
                              "unknown type '%s': expected a type defined in this file or in the type library %s",
                              o->type, c->lib->path);
            return fail_w(c, x->type_at,
                          "unknown type '%s': expected a type defined in this file (no type library was found; "
                          "see data/README.md)",
                          o->type);
        }
        if (x->kind == FOOT_TYPE_BOX)
            cdsr_polygon_box(&o->footprint, o->pose, 0.5 * t->depth, 0.5 * t->width);
        else if (x->kind == FOOT_SIZE)
            cdsr_polygon_box(&o->footprint, o->pose, 0.5 * x->depth, 0.5 * x->width);
        o->laser_visible = x->seen >= 0 ? x->seen == 1 : t->laser_visible;
        if (outside_outline(&w->outline, &o->footprint))
            return fail_w(c, x->at,
                          "object '%s' at (%g, %g) is outside the room outline, expected its footprint inside "
                          "(within %g m)",
                          o->id, o->pose.x, o->pose.y, OBJECT_SLACK);
    }
    return 0;
}

static int resolve_groups(ctx_t *c)
{
    cdsr_world_t *w = c->w;
    for (int gi = 0; gi < w->ngroups; gi++) {
        cdsr_world_group_t *g = &w->groups[gi];
        if (!find_type(c, g->type))
            return cdsr_world_fail_at(c, c->group_at[gi].line, c->group_at[gi].col + (int)strlen(g->name) + 1,
                           "unknown type '%s' for the group's members", g->type);
        for (int m = 0; m < g->nmembers; m++) {
            int k = cdsr_world_find_object(w, c->member_name[gi][m]);
            if (k < 0)
                return fail_w(c, c->member_at[gi][m], "group '%s' member '%s' is not an object, expected an object id",
                              g->name, c->member_name[gi][m]);
            if (strcmp(w->objects[k].type, g->type) != 0)
                return fail_w(c, c->member_at[gi][m], "group '%s' member '%s' is a %s, expected a %s", g->name,
                              c->member_name[gi][m], w->objects[k].type, g->type);
            g->members[m] = k;
        }
    }
    return 0;
}

static int resolve_regions(ctx_t *c)
{
    cdsr_world_t *w = c->w;
    for (int ri = 0; ri < w->nregions; ri++) {
        const cdsr_world_region_t *r = &w->regions[ri];
        if (r->nboundary < 2)
            return fail_w(c, c->region_at[ri], "region '%s' has %d boundary segment%s, expected at least 2", r->name,
                          r->nboundary, r->nboundary == 1 ? "" : "s");
        for (int b = 0; b < r->nboundary; b++)
            for (int e = 0; e < 2; e++) {
                const char *expr = e == 0 ? r->boundary[b].anchor_from : r->boundary[b].anchor_to;
                const char *ent = strchr(expr, ' ') + 1;
                char name[CDSR_NAME_MAX];
                size_t n = strlen(ent) - 1;
                memcpy(name, ent, n);
                name[n] = '\0';
                const cdsr_polygon_t *polys[CDSR_WORLD_MAX_GROUP_MEMBERS];
                if (cdsr_world_entity_polygons(w, name, polys, CDSR_WORLD_MAX_GROUP_MEMBERS) < 0)
                    return fail_w(c, c->boundary_at[ri][b][e],
                                  "anchor %s names '%s', expected the room entity '%s', an object id or a group name",
                                  expr, name, w->room_entity);
            }
    }
    return 0;
}

static int cut_walls(ctx_t *c)
{
    cdsr_world_t *w = c->w;
    const cdsr_polygon_t *o = &w->outline;
    /* Per edge, the door gaps as [t0, t1] in metres from the edge's start. */
    double gap0[MAX_DOORS], gap1[MAX_DOORS];
    int gap_edge[MAX_DOORS];
    for (int d = 0; d < c->ndoors; d++) {
        const door_t *door = &c->doors[d];
        cdsr_vec2_t q = {door->x, door->y};
        int best = 0;
        double bd = INFINITY;
        for (int e = 0; e < o->n; e++) {
            double dist = cdsr_point_segment_dist(q, o->v[e], o->v[(e + 1) % o->n]);
            if (dist < bd) {
                bd = dist;
                best = e;
            }
        }
        if (bd > DOOR_SNAP)
            return fail_w(c, door->at, "door at (%g, %g) is %.2f m from the nearest outline wall, expected within %g m",
                          door->x, door->y, bd, DOOR_SNAP);
        cdsr_vec2_t a = o->v[best], b = o->v[(best + 1) % o->n];
        double len = cdsr_vec2_dist(a, b);
        double t = cdsr_vec2_dot(cdsr_vec2_sub(q, a), cdsr_vec2_sub(b, a)) / len;
        double t0 = t - 0.5 * door->width, t1 = t + 0.5 * door->width;
        if (t0 < -GEOM_EPS || t1 > len + GEOM_EPS)
            return fail_w(c, door->at,
                          "door of width %g at (%g, %g) does not fit in its wall (outline edge %d, %.2f m long)",
                          door->width, door->x, door->y, best + 1, len);
        for (int k = 0; k < d; k++)
            if (gap_edge[k] == best && t0 < gap1[k] && gap0[k] < t1)
                return fail_w(c, door->at, "door at (%g, %g) overlaps the door at line %d", door->x, door->y,
                              c->doors[k].at.line);
        gap_edge[d] = best;
        gap0[d] = fmax(t0, 0.0);
        gap1[d] = fmin(t1, len);
    }
    w->nwalls = 0;
    for (int e = 0; e < o->n; e++) {
        cdsr_vec2_t a = o->v[e], b = o->v[(e + 1) % o->n];
        double len = cdsr_vec2_dist(a, b);
        cdsr_vec2_t dir = {(b.x - a.x) / len, (b.y - a.y) / len};
        /* This edge's gaps in order along it; the wall pieces lie between. */
        int order[MAX_DOORS], n = 0;
        for (int d = 0; d < c->ndoors; d++)
            if (gap_edge[d] == e) {
                int k = n++;
                while (k > 0 && gap0[order[k - 1]] > gap0[d]) {
                    order[k] = order[k - 1];
                    k--;
                }
                order[k] = d;
            }
        double at = 0.0;
        for (int k = 0; k <= n; k++) {
            double stop = k < n ? gap0[order[k]] : len;
            if (stop - at > GEOM_EPS) {
                if (w->nwalls >= CDSR_WORLD_MAX_WALLS)
                    return fail_w(c, c->outline_at, "too many wall segments (at most %d)", CDSR_WORLD_MAX_WALLS);
                w->walls[w->nwalls++] = (cdsr_segment_t){{a.x + dir.x * at, a.y + dir.y * at},
                                                         {a.x + dir.x * stop, a.y + dir.y * stop}};
            }
            if (k < n)
                at = gap1[order[k]];
        }
    }
    for (int i = 0; i < c->nextra; i++) {
        if (w->nwalls >= CDSR_WORLD_MAX_WALLS)
            return fail_w(c, c->extra_at[i], "too many wall segments (at most %d, outline edges and doors included)",
                          CDSR_WORLD_MAX_WALLS);
        w->walls[w->nwalls++] = c->extra[i];
    }
    return 0;
}

int cdsr_world_resolve(ctx_t *c)
{
    cdsr_world_t *w = c->w;
    if (!c->have_room)
        return cdsr_world_fail_at(c, 1, 1, "expected 'room NAME' as the first statement, got an empty file");
    if (!c->have_kind)
        return fail_w(c, c->room_at, "room '%s' has no 'kind KIND' statement, expected one", w->name);
    if (!c->have_outline)
        return fail_w(c, c->room_at, "room '%s' has no 'outline X1 Y1 ...' statement, expected one", w->name);
    if (!c->have_entity) {
        /* The default entity name must not clash with an id either. */
        where_t at;
        if (cdsr_world_entity_kind(c, "Room", &at))
            return fail_w(c, at, "duplicate id 'Room': it is the room's default entity name (set another with "
                                 "'entity NAME')");
        strcpy(w->room_entity, "Room");
    }
    if (resolve_objects(c) != 0 || resolve_groups(c) != 0 || cut_walls(c) != 0)
        return -1;
    if (w->nwaypoints > 0 && !c->have_start)
        return fail_w(c, c->waypoint_at[0], "waypoints need a start pose, expected a 'start X Y HEADING' statement");
    if (c->have_start && !cdsr_polygon_contains(&w->outline, (cdsr_vec2_t){w->tour_start.x, w->tour_start.y}))
        return fail_w(c, c->start_at, "the start (%g, %g) is outside the room outline, expected a point inside",
                      w->tour_start.x, w->tour_start.y);
    for (int i = 0; i < w->nwaypoints; i++)
        if (!cdsr_polygon_contains(&w->outline, w->waypoints[i]))
            return fail_w(c, c->waypoint_at[i], "waypoint (%g, %g) is outside the room outline, expected a point inside",
                          w->waypoints[i].x, w->waypoints[i].y);
    return resolve_regions(c);
}
