/* Object fusion: a detection's pose composed with the robot's, matched by
 * type and distance, averaged (circular mean for the heading). */
#include "slam_objects.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

cdsr_pose2_t cdsr_slam_object_pose(const cdsr_slam_object_t *o)
{
    return (cdsr_pose2_t){o->sx / o->count, o->sy / o->count, atan2(o->ss, o->sc)};
}

static int check(const cdsr_slam_detection_t *d, int i, char *err, size_t errlen)
{
    if (!isfinite(d->pose.x) || !isfinite(d->pose.y) || !isfinite(d->pose.theta)) {
        snprintf(err, errlen, "detections[%d]: pose not finite", i);
        return -1;
    }
    if (d->footprint.n < 3 || d->footprint.n > CDSR_MAP_FOOTPRINT_MAX) {
        snprintf(err, errlen, "detections[%d]: footprint has %d vertices, not 3..%d", i, d->footprint.n,
                 CDSR_MAP_FOOTPRINT_MAX);
        return -1;
    }
    for (int k = 0; k < d->footprint.n; k++)
        if (!isfinite(d->footprint.v[k].x) || !isfinite(d->footprint.v[k].y)) {
            snprintf(err, errlen, "detections[%d]: footprint vertex %d not finite", i, k);
            return -1;
        }
    if (d->type[0] == '\0' || !memchr(d->type, '\0', sizeof d->type) ||
        !memchr(d->object_id, '\0', sizeof d->object_id)) {
        snprintf(err, errlen, "detections[%d]: type empty or a name too long", i);
        return -1;
    }
    return 0;
}

int cdsr_slam_objects_fuse(cdsr_slam_objects_t *t, cdsr_pose2_t robot, const cdsr_slam_detection_t *d,
                           int n, double assoc_dist, int key, char *err, size_t errlen)
{
    if (n < 0 || n > CDSR_SLAM_MAX_DETECTIONS) {
        snprintf(err, errlen, "detections: count %d outside 0..%d", n, CDSR_SLAM_MAX_DETECTIONS);
        return -1;
    }
    for (int i = 0; i < n; i++)
        if (check(&d[i], i, err, errlen) < 0)
            return -1;
    for (int i = 0; i < n; i++) {
        cdsr_vec2_t p = cdsr_pose2_to_world(robot, (cdsr_vec2_t){d[i].pose.x, d[i].pose.y});
        double th = cdsr_angle_wrap(robot.theta + d[i].pose.theta);
        int best = -1;
        double bd = assoc_dist;
        for (int k = 0; k < t->n; k++) {
            if (strcmp(t->o[k].type, d[i].type) != 0)
                continue;
            cdsr_pose2_t q = cdsr_slam_object_pose(&t->o[k]);
            double dist = hypot(q.x - p.x, q.y - p.y);
            if (dist <= bd) {
                bd = dist;
                best = k;
            }
        }
        if (best < 0) {
            if (t->n >= CDSR_SLAM_MAX_OBJECTS) {
                snprintf(err, errlen, "detections[%d]: object table full (%d)", i, CDSR_SLAM_MAX_OBJECTS);
                return -1;
            }
            best = t->n++;
            cdsr_slam_object_t *o = &t->o[best];
            memset(o, 0, sizeof *o);
            o->rid = d[i].id;
            memcpy(o->object_id, d[i].object_id, sizeof o->object_id);
            memcpy(o->type, d[i].type, sizeof o->type);
            t->grew = 1;
        }
        cdsr_slam_object_t *o = &t->o[best];
        o->sx += p.x;
        o->sy += p.y;
        o->sc += cos(th);
        o->ss += sin(th);
        o->count++;
        o->footprint = d[i].footprint;
        o->key = key;
    }
    return 0;
}

double cdsr_slam_objects_move(cdsr_slam_objects_t *t, const cdsr_pose2_t *move, int nmove)
{
    double far = 0;
    for (int k = 0; k < t->n && nmove > 0; k++) {
        cdsr_slam_object_t *o = &t->o[k];
        cdsr_pose2_t mv = move[o->key < 0 ? 0 : o->key >= nmove ? nmove - 1 : o->key];
        double c = cos(mv.theta), s = sin(mv.theta);
        cdsr_pose2_t before = cdsr_slam_object_pose(o);
        /* Sums of positions and of unit headings: each moves as its mean does. */
        double sx = o->sx, sy = o->sy, sc = o->sc, ss = o->ss;
        o->sx = c * sx - s * sy + o->count * mv.x;
        o->sy = s * sx + c * sy + o->count * mv.y;
        o->sc = c * sc - s * ss;
        o->ss = s * sc + c * ss;
        cdsr_pose2_t after = cdsr_slam_object_pose(o);
        far = fmax(far, hypot(after.x - before.x, after.y - before.y));
    }
    return far;
}

int cdsr_slam_objects_changed(const cdsr_slam_objects_t *t, double dist)
{
    if (t->grew)
        return 1;
    for (int k = 0; k < t->n; k++) {
        cdsr_pose2_t q = cdsr_slam_object_pose(&t->o[k]);
        if (!t->o[k].published || hypot(q.x - t->o[k].pub_pose.x, q.y - t->o[k].pub_pose.y) > dist ||
            fabs(cdsr_angle_wrap(q.theta - t->o[k].pub_pose.theta)) > 0.05)
            return 1;
    }
    return 0;
}

void cdsr_slam_objects_mark_published(cdsr_slam_objects_t *t)
{
    t->grew = 0;
    for (int k = 0; k < t->n; k++) {
        t->o[k].pub_pose = cdsr_slam_object_pose(&t->o[k]);
        t->o[k].published = 1;
    }
}

int cdsr_slam_objects_export(const cdsr_slam_objects_t *t, cdsr_map_t *map)
{
    int n = t->n < CDSR_MAP_MAX_OBJECTS ? t->n : CDSR_MAP_MAX_OBJECTS;
    for (int k = 0; k < n; k++) {
        const cdsr_slam_object_t *o = &t->o[k];
        cdsr_map_object_t *m = &map->objects[k];
        memcpy(m->id, o->object_id, sizeof m->id);
        memcpy(m->type, o->type, sizeof m->type);
        m->pose = cdsr_slam_object_pose(o);
        cdsr_polygon_transform(&m->footprint, &o->footprint, m->pose);
        m->observations = o->count;
    }
    map->nobjects = n;
    return t->n > CDSR_MAP_MAX_OBJECTS ? -1 : 0;
}
