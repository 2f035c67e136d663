/* The room's canonical frame (qsr.h, canonical_frame): the directional
 * relations and anchor functions are defined on the x and y axes, so a room
 * built at 23 degrees to the map's axes would be described as if every
 * desk were diagonal to its neighbours. Its walls say how it stands: the
 * length-weighted mean of the segments' directions folded mod 90 degrees
 * (as a circular mean of 4 x angle, so walls at 89 and 1 degree agree on
 * 0, not 45). */
#include "qsr.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Below this (radians, 2 degrees) the room counts as axis-aligned and is
 * not turned, so an axis-aligned room's case is exactly what it was
 * without frames: a few diagonal pieces of furniture tilt the mean
 * (studio-long's come to -0.6 degrees), and a slight turn moves anchors
 * that sit on an axis-aligned side by up to the 5% band (anchor.h's tie
 * rule), for no better description of the room. */
#define FRAME_EPS (2.0 * M_PI / 180.0)

static void accumulate(cdsr_vec2_t a, cdsr_vec2_t b, double *sx, double *sy)
{
    double dx = b.x - a.x, dy = b.y - a.y, len = hypot(dx, dy);
    if (!(len > 0.0) || !isfinite(len))
        return;
    double q = 4.0 * atan2(dy, dx);
    *sx += len * cos(q);
    *sy += len * sin(q);
}

double cdsr_qsr_frame_angle(const cdsr_qsr_input_t *in)
{
    double sx = 0.0, sy = 0.0;
    for (int i = 0; i < in->nsegments; i++)
        accumulate(in->segments[i].a, in->segments[i].b, &sx, &sy);
    if (in->nsegments == 0) /* no walls yet: the objects' sides */
        for (int i = 0; i < in->nobjects; i++) {
            const cdsr_polygon_t *p = &in->objects[i].footprint;
            for (int k = 0; k < p->n; k++)
                accumulate(p->v[k], p->v[(k + 1) % p->n], &sx, &sy);
        }
    if (hypot(sx, sy) < 1e-12)
        return 0.0;
    double a = atan2(sy, sx) / 4.0; /* in [-45, 45] degrees */
    return fabs(a) < FRAME_EPS ? 0.0 : a;
}

static cdsr_vec2_t turn(cdsr_vec2_t p, double c, double s) { return (cdsr_vec2_t){c * p.x - s * p.y, s * p.x + c * p.y}; }

int cdsr_qsr_frame_turn(const cdsr_qsr_input_t *in, double angle, cdsr_qsr_input_t *out, cdsr_segment_t **segs,
                        cdsr_map_object_t **objs)
{
    double c = cos(angle), s = sin(angle);
    *segs = malloc((size_t)(in->nsegments > 0 ? in->nsegments : 1) * sizeof **segs);
    *objs = malloc((size_t)(in->nobjects > 0 ? in->nobjects : 1) * sizeof **objs);
    if (!*segs || !*objs) {
        free(*segs);
        free(*objs);
        *segs = NULL;
        *objs = NULL;
        return -1;
    }
    for (int i = 0; i < in->nsegments; i++)
        (*segs)[i] = (cdsr_segment_t){turn(in->segments[i].a, c, s), turn(in->segments[i].b, c, s)};
    for (int i = 0; i < in->nobjects; i++) {
        cdsr_map_object_t *o = &(*objs)[i];
        const cdsr_map_object_t *src = &in->objects[i];
        memcpy(o->id, src->id, sizeof o->id);
        memcpy(o->type, src->type, sizeof o->type);
        o->observations = src->observations;
        cdsr_vec2_t pos = turn((cdsr_vec2_t){src->pose.x, src->pose.y}, c, s);
        o->pose = (cdsr_pose2_t){pos.x, pos.y, src->pose.theta + angle};
        int n = src->footprint.n < 0 ? 0 : src->footprint.n > CDSR_POLYGON_MAX ? CDSR_POLYGON_MAX : src->footprint.n;
        o->footprint.n = src->footprint.n;
        for (int k = 0; k < n; k++)
            o->footprint.v[k] = turn(src->footprint.v[k], c, s);
    }
    *out = (cdsr_qsr_input_t){in->nsegments, *segs, in->nobjects, *objs};
    return 0;
}

void cdsr_qsr_frame_turn_case(cdsr_case_t *kase, double angle)
{
    double c = cos(angle), s = sin(angle);
    for (int i = 0; i < kase->nanchors; i++)
        kase->anchors[i].point = turn(kase->anchors[i].point, c, s);
    for (int k = 0; k < kase->room_polygon.n; k++)
        kase->room_polygon.v[k] = turn(kase->room_polygon.v[k], c, s);
}

void cdsr_qsr_frame_square_objects(cdsr_map_object_t *objs, int n, double tolerance)
{
    const double quarter = M_PI / 2;
    for (int i = 0; i < n; i++) {
        cdsr_map_object_t *o = &objs[i];
        double off = o->pose.theta - quarter * round(o->pose.theta / quarter);
        if (!(fabs(off) < tolerance) || off == 0.0)
            continue;
        double c = cos(-off), s = sin(-off);
        int nv = o->footprint.n < 0 ? 0 : o->footprint.n > CDSR_POLYGON_MAX ? CDSR_POLYGON_MAX : o->footprint.n;
        for (int k = 0; k < nv; k++) {
            cdsr_vec2_t r = turn((cdsr_vec2_t){o->footprint.v[k].x - o->pose.x, o->footprint.v[k].y - o->pose.y}, c, s);
            o->footprint.v[k] = (cdsr_vec2_t){o->pose.x + r.x, o->pose.y + r.y};
        }
        o->pose.theta -= off;
    }
}
