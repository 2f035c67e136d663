/* Tour validation: is every leg of the tour free for a robot of a given
 * radius? The robot follows each leg nearly on the straight line (it turns
 * in place before driving), so the swept area is the leg's capsule. */
#include <math.h>
#include <stdio.h>

#include "sim_internal.h"

static double seg_seg_dist(cdsr_vec2_t a, cdsr_vec2_t b, cdsr_vec2_t c, cdsr_vec2_t d)
{
    if (cdsr_segments_intersect(a, b, c, d))
        return 0.0;
    double m = cdsr_point_segment_dist(a, c, d);
    m = fmin(m, cdsr_point_segment_dist(b, c, d));
    m = fmin(m, cdsr_point_segment_dist(c, a, b));
    m = fmin(m, cdsr_point_segment_dist(d, a, b));
    return m;
}

/* The smallest distance from the leg ab to any wall or object footprint;
 * what names the nearest one ("wall 3 (0.00, 0.00)-(8.00, 0.00)",
 * "object Desk4"). A leg with an end inside a footprint is at distance 0. */
double cdsr_sim_leg_clearance(const cdsr_world_t *w, cdsr_vec2_t a, cdsr_vec2_t b,
                              char *what, size_t whatlen)
{
    double best = INFINITY;
    if (whatlen)
        what[0] = '\0';
    for (int i = 0; i < w->nwalls; i++) {
        const cdsr_segment_t *s = &w->walls[i];
        double d = seg_seg_dist(a, b, s->a, s->b);
        if (d < best) {
            best = d;
            snprintf(what, whatlen, "wall %d (%.2f, %.2f)-(%.2f, %.2f)", i, s->a.x, s->a.y, s->b.x, s->b.y);
        }
    }
    for (int i = 0; i < w->nobjects; i++) {
        const cdsr_world_object_t *o = &w->objects[i];
        const cdsr_polygon_t *p = &o->footprint;
        double d = INFINITY;
        if (cdsr_polygon_contains(p, a) || cdsr_polygon_contains(p, b))
            d = 0.0;
        for (int k = 0; k < p->n && d > 0.0; k++)
            d = fmin(d, seg_seg_dist(a, b, p->v[k], p->v[(k + 1) % p->n]));
        if (d < best) {
            best = d;
            snprintf(what, whatlen, "object %s", o->id);
        }
    }
    return best;
}

int cdsr_sim_check_tour(const cdsr_world_t *w, double radius, char *err, size_t errlen)
{
    const char *src = w->path[0] ? w->path : w->name[0] ? w->name : "world";
    char what[160];
    cdsr_vec2_t prev = {w->tour_start.x, w->tour_start.y};
    double c0 = cdsr_sim_leg_clearance(w, prev, prev, what, sizeof what);
    if (c0 < radius) {
        snprintf(err, errlen, "%s: tour start (%.2f, %.2f) is %.2f m from %s (robot radius %.2f)",
                 src, prev.x, prev.y, c0, what, radius);
        return -1;
    }
    for (int i = 0; i < w->nwaypoints; i++) {
        cdsr_vec2_t next = w->waypoints[i];
        double c = cdsr_sim_leg_clearance(w, prev, next, what, sizeof what);
        if (c < radius) {
            char from[32];
            if (i == 0)
                snprintf(from, sizeof from, "the start");
            else
                snprintf(from, sizeof from, "waypoint %d", i - 1);
            snprintf(err, errlen,
                     "%s: waypoint %d (%.2f, %.2f): the leg from %s passes %.2f m from %s (robot radius %.2f)",
                     src, i, next.x, next.y, from, c, what, radius);
            return -1;
        }
        prev = next;
    }
    return 0;
}
