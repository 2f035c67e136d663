/* Anchor points evaluated on a world's true geometry: the taught regions as
 * polygons, for the renderer and for the evaluation's "manually encoded"
 * baseline. */
#include <stdio.h>
#include <string.h>

#include "anchor.h"
#include "world.h"

int cdsr_world_entity_polygons(const cdsr_world_t *world, const char *entity, const cdsr_polygon_t **polys, int max)
{
    if (strcmp(entity, world->room_entity) == 0) {
        if (max < 1)
            return -1;
        polys[0] = &world->outline;
        return 1;
    }
    int k = cdsr_world_find_object(world, entity);
    if (k >= 0) {
        if (max < 1)
            return -1;
        polys[0] = &world->objects[k].footprint;
        return 1;
    }
    k = cdsr_world_find_group(world, entity);
    if (k >= 0) {
        const cdsr_world_group_t *g = &world->groups[k];
        if (g->nmembers > max)
            return -1;
        for (int i = 0; i < g->nmembers; i++)
            polys[i] = &world->objects[g->members[i]].footprint;
        return g->nmembers;
    }
    return -1;
}

int cdsr_world_anchor_point(const cdsr_world_t *world, const char *expr, cdsr_vec2_t *out)
{
    char fn[32], entity[CDSR_NAME_MAX];
    char close;
    if (sscanf(expr, " (%31s %63[^) \t] %c", fn, entity, &close) != 3 || close != ')')
        return -1;
    cdsr_anchor_fn_t f;
    if (cdsr_anchor_parse(fn, &f) < 0)
        return -1;
    const cdsr_polygon_t *polys[CDSR_WORLD_MAX_GROUP_MEMBERS];
    int n = cdsr_world_entity_polygons(world, entity, polys, CDSR_WORLD_MAX_GROUP_MEMBERS);
    if (n <= 0)
        return -1;
    return cdsr_anchor_eval_polygons(polys, n, f, CDSR_ANCHOR_BAND, out);
}

static int add_point(cdsr_polygon_t *out, cdsr_vec2_t p)
{
    if (out->n > 0 && cdsr_vec2_dist(out->v[out->n - 1], p) < 1e-9)
        return 0;
    if (out->n >= CDSR_POLYGON_MAX)
        return -1;
    out->v[out->n++] = p;
    return 0;
}

int cdsr_world_region_polygon(const cdsr_world_t *world, const cdsr_world_region_t *region, cdsr_polygon_t *out)
{
    out->n = 0;
    for (int b = 0; b < region->nboundary; b++) {
        cdsr_vec2_t p, q;
        if (cdsr_world_anchor_point(world, region->boundary[b].anchor_from, &p) != 0 ||
            cdsr_world_anchor_point(world, region->boundary[b].anchor_to, &q) != 0)
            return -1;
        if (add_point(out, p) != 0 || add_point(out, q) != 0)
            return -1;
    }
    while (out->n > 1 && cdsr_vec2_dist(out->v[out->n - 1], out->v[0]) < 1e-9)
        out->n--;
    return out->n >= 3 ? 0 : -1;
}
