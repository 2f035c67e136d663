#include "fixture.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

cdsr_world_t *fixture_room(double w, double h)
{
    cdsr_world_t *world = calloc(1, sizeof *world);
    snprintf(world->name, sizeof world->name, "test-room");
    snprintf(world->kind, sizeof world->kind, "classroom");
    snprintf(world->room_entity, sizeof world->room_entity, "Room");
    cdsr_vec2_t c[4] = {{0, 0}, {w, 0}, {w, h}, {0, h}};
    world->outline.n = 4;
    for (int i = 0; i < 4; i++) {
        world->outline.v[i] = c[i];
        world->walls[i] = (cdsr_segment_t){c[i], c[(i + 1) % 4]};
    }
    world->nwalls = 4;
    world->tour_start = (cdsr_pose2_t){1, 1, 0};
    return world;
}

int fixture_box(cdsr_world_t *world, const char *id, const char *type, double x, double y,
                double heading_deg, double depth, double width, bool laser_visible)
{
    int i = world->nobjects++;
    cdsr_world_object_t *o = &world->objects[i];
    snprintf(o->id, sizeof o->id, "%s", id);
    snprintf(o->type, sizeof o->type, "%s", type);
    o->pose = (cdsr_pose2_t){x, y, heading_deg * M_PI / 180.0};
    cdsr_polygon_box(&o->footprint, o->pose, depth / 2, width / 2);
    o->laser_visible = laser_visible;
    return i;
}

void fixture_wall(cdsr_world_t *world, double x0, double y0, double x1, double y1)
{
    world->walls[world->nwalls++] = (cdsr_segment_t){{x0, y0}, {x1, y1}};
}

void fixture_waypoint(cdsr_world_t *world, double x, double y)
{
    world->waypoints[world->nwaypoints++] = (cdsr_vec2_t){x, y};
}
