#include "map.h"

#include <stdlib.h>
#include <string.h>

cdsr_map_t *cdsr_map_new(void) { return calloc(1, sizeof(cdsr_map_t)); }

void cdsr_map_free(cdsr_map_t *map) { free(map); }

static int map_add_segment(cdsr_map_t *map, cdsr_vec2_t a, cdsr_vec2_t b)
{
    if (map->nsegments >= CDSR_MAP_MAX_SEGMENTS)
        return -1;
    map->segments[map->nsegments++] = (cdsr_segment_t){a, b};
    return 0;
}

int cdsr_map_from_world(cdsr_map_t *map, const cdsr_world_t *world)
{
    map->nsegments = 0;
    map->nobjects = 0;
    for (int i = 0; i < world->nwalls; i++)
        if (map_add_segment(map, world->walls[i].a, world->walls[i].b) != 0)
            return -1;
    for (int i = 0; i < world->nobjects; i++) {
        const cdsr_world_object_t *o = &world->objects[i];
        if (o->laser_visible) {
            for (int k = 0; k < o->footprint.n; k++)
                if (map_add_segment(map, o->footprint.v[k], o->footprint.v[(k + 1) % o->footprint.n]) != 0)
                    return -1;
        }
        if (map->nobjects >= CDSR_MAP_MAX_OBJECTS || o->footprint.n > CDSR_MAP_FOOTPRINT_MAX)
            return -1;
        cdsr_map_object_t *m = &map->objects[map->nobjects++];
        memset(m, 0, sizeof *m);
        strcpy(m->id, o->id);
        strcpy(m->type, o->type);
        m->pose = o->pose;
        m->footprint = o->footprint;
        m->observations = 1;
    }
    return 0;
}
