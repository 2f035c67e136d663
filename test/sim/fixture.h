/* Worlds built in code for the simulator's tests. */
#ifndef CDSR_TEST_SIM_FIXTURE_H
#define CDSR_TEST_SIM_FIXTURE_H

#include "world.h"

/* A w x h rectangular room with its corner at the origin, four walls,
 * nothing in it, the tour start at (1, 1) heading 0. Free with free(). */
cdsr_world_t *fixture_room(double w, double h);
/* Adds a box object (depth along heading, width across); returns its index. */
int fixture_box(cdsr_world_t *world, const char *id, const char *type, double x, double y,
                double heading_deg, double depth, double width, bool laser_visible);
void fixture_wall(cdsr_world_t *world, double x0, double y0, double x1, double y1);
void fixture_waypoint(cdsr_world_t *world, double x, double y);

#endif
