/* MAP message -> lib/map.h map. */
#include "map_msg.h"

#include <stdio.h>
#include <string.h>

int cdsr_map_from_msg(const cdsr_map_msg_t *msg, cdsr_map_t *map, char *why, size_t n)
{
    if (msg->nsegments < 0 || msg->nsegments > CDSR_MAP_MAX_SEGMENTS) {
        snprintf(why, n, "nsegments %d not in 0..%d", msg->nsegments, CDSR_MAP_MAX_SEGMENTS);
        return -1;
    }
    if (msg->nobjects < 0 || msg->nobjects > CDSR_MAP_MAX_OBJECTS) {
        snprintf(why, n, "nobjects %d not in 0..%d", msg->nobjects, CDSR_MAP_MAX_OBJECTS);
        return -1;
    }
    map->nsegments = msg->nsegments;
    for (int i = 0; i < msg->nsegments; i++) {
        const cdsr_map_segment_t *s = &msg->segments[i];
        map->segments[i] = (cdsr_segment_t){{s->x0, s->y0}, {s->x1, s->y1}};
    }
    map->nobjects = msg->nobjects;
    for (int i = 0; i < msg->nobjects; i++) {
        const cdsr_map_object_msg_t *o = &msg->objects[i];
        cdsr_map_object_t *m = &map->objects[i];
        if (!o->object_id || !o->type || strlen(o->object_id) >= sizeof m->id || strlen(o->type) >= sizeof m->type) {
            snprintf(why, n, "objects[%d]: object_id or type missing or over %d characters", i,
                     (int)sizeof m->id - 1);
            return -1;
        }
        if (o->nfootprint < 1 || o->nfootprint > CDSR_MAP_FOOTPRINT_MAX) {
            snprintf(why, n, "objects[%d] (%s): nfootprint %d not in 1..%d", i, o->object_id, o->nfootprint,
                     CDSR_MAP_FOOTPRINT_MAX);
            return -1;
        }
        memset(m, 0, sizeof *m);
        strcpy(m->id, o->object_id);
        strcpy(m->type, o->type);
        m->pose = (cdsr_pose2_t){o->x, o->y, o->theta};
        m->footprint.n = o->nfootprint;
        for (int k = 0; k < o->nfootprint; k++)
            m->footprint.v[k] = (cdsr_vec2_t){o->footprint_x[k], o->footprint_y[k]};
        m->observations = o->observations;
    }
    return 0;
}
