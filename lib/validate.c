#include "validate.h"

#include "geom.h"

#include <math.h>
#include <stdlib.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

static int bad(char *why, size_t n, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static int bad(char *why, size_t n, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(why, n, fmt, ap);
    va_end(ap);
    return -1;
}

#define CHECK(cond, ...)                    \
    do {                                    \
        if (!(cond))                        \
            return bad(why, n, __VA_ARGS__); \
    } while (0)

static int coord_ok(double v) { return isfinite(v) && fabs(v) <= CDSR_VALIDATE_COORD_MAX; }
static int string_ok(const char *s) { return s && strnlen(s, CDSR_VALIDATE_STRING_MAX + 1) <= CDSR_VALIDATE_STRING_MAX; }
static int name_ok(const char *s) { return string_ok(s) && strlen(s) < 64; }

int cdsr_validate_laser(const cdsr_laser_t *m, char *why, size_t n)
{
    CHECK(m->nranges >= 1 && m->nranges <= CDSR_LASER_T_MAX_RANGES, "nranges %d not in 1..%d", m->nranges,
          CDSR_LASER_T_MAX_RANGES);
    CHECK(isfinite(m->rad0) && fabsf(m->rad0) <= 2 * M_PI, "rad0 %g not a finite angle", m->rad0);
    CHECK(isfinite(m->radstep) && m->radstep > 0 && m->radstep * m->nranges <= 2 * M_PI + 1e-3,
          "radstep %g not in (0, 2pi/nranges]", m->radstep);
    CHECK(isfinite(m->range_max) && m->range_max > 0 && m->range_max <= 1000, "range_max %g not in (0, 1000]",
          m->range_max);
    for (int i = 0; i < m->nranges; i++)
        CHECK(!isnan(m->ranges[i]) && m->ranges[i] >= 0, "ranges[%d] is %g", i, m->ranges[i]);
    return 0;
}

static int pose_fields_ok(double x, double y, double theta) { return coord_ok(x) && coord_ok(y) && isfinite(theta); }

int cdsr_validate_pose(const cdsr_pose_t *m, char *why, size_t n)
{
    CHECK(pose_fields_ok(m->x, m->y, m->theta), "pose (%g, %g, %g) is not finite and within range", m->x, m->y,
          m->theta);
    for (int i = 0; i < 9; i++)
        CHECK(isfinite(m->cov[i]), "cov[%d] is not finite", i);
    for (int i = 0; i < 3; i++)
        CHECK(m->cov[i * 4] >= 0, "cov[%d] (a variance) is negative", i * 4);
    return 0;
}

static int footprint_ok(int count, const double *xs, const double *ys, int max)
{
    if (count < 3 || count > max)
        return 0;
    for (int i = 0; i < count; i++)
        if (!coord_ok(xs[i]) || !coord_ok(ys[i]))
            return 0;
    return 1;
}

int cdsr_validate_detections(const cdsr_detections_t *m, char *why, size_t n)
{
    CHECK(m->ndetections >= 0 && m->ndetections <= CDSR_DETECTIONS_T_MAX_DETECTIONS, "ndetections %d not in 0..%d",
          m->ndetections, CDSR_DETECTIONS_T_MAX_DETECTIONS);
    for (int i = 0; i < m->ndetections; i++) {
        const cdsr_detection_t *d = &m->detections[i];
        CHECK(name_ok(d->object_id) && name_ok(d->type) && d->type[0], "detections[%d]: object_id or type empty or over 63 characters", i);
        CHECK(pose_fields_ok(d->x, d->y, d->theta), "detections[%d]: pose is not finite and within range", i);
        CHECK(footprint_ok(d->nfootprint, d->footprint_x, d->footprint_y, CDSR_DETECTION_T_MAX_FOOTPRINT),
              "detections[%d]: footprint needs 3..%d finite vertices", i, CDSR_DETECTION_T_MAX_FOOTPRINT);
    }
    return 0;
}

int cdsr_validate_map(const cdsr_map_msg_t *m, char *why, size_t n)
{
    CHECK(m->seq >= 0, "seq %lld is negative", (long long)m->seq);
    CHECK(m->nsegments >= 0 && m->nsegments <= CDSR_MAP_MSG_T_MAX_SEGMENTS, "nsegments %d not in 0..%d", m->nsegments,
          CDSR_MAP_MSG_T_MAX_SEGMENTS);
    CHECK(m->nobjects >= 0 && m->nobjects <= CDSR_MAP_MSG_T_MAX_OBJECTS, "nobjects %d not in 0..%d", m->nobjects,
          CDSR_MAP_MSG_T_MAX_OBJECTS);
    for (int i = 0; i < m->nsegments; i++) {
        const cdsr_map_segment_t *s = &m->segments[i];
        CHECK(coord_ok(s->x0) && coord_ok(s->y0) && coord_ok(s->x1) && coord_ok(s->y1) && isfinite(s->rho) &&
                  isfinite(s->alpha),
              "segments[%d]: endpoints or line not finite and within range", i);
    }
    for (int i = 0; i < m->nobjects; i++) {
        const cdsr_map_object_msg_t *o = &m->objects[i];
        CHECK(name_ok(o->object_id) && o->object_id[0] && name_ok(o->type) && o->type[0],
              "objects[%d]: object_id or type empty or over 63 characters", i);
        CHECK(pose_fields_ok(o->x, o->y, o->theta), "objects[%d]: pose is not finite and within range", i);
        CHECK(footprint_ok(o->nfootprint, o->footprint_x, o->footprint_y, CDSR_MAP_OBJECT_MSG_T_MAX_FOOTPRINT),
              "objects[%d]: footprint needs 3..%d finite vertices", i, CDSR_MAP_OBJECT_MSG_T_MAX_FOOTPRINT);
    }
    return 0;
}

static int fact_ok(const cdsr_fact_t *f, char *why, size_t n, const char *where, int i)
{
    CHECK(name_ok(f->predicate) && f->predicate[0], "%s[%d]: predicate empty or over 63 characters", where, i);
    CHECK(f->nargs >= 0 && f->nargs <= CDSR_FACT_T_MAX_ARGS, "%s[%d]: nargs %d not in 0..%d", where, i, f->nargs,
          CDSR_FACT_T_MAX_ARGS);
    for (int k = 0; k < f->nargs; k++)
        CHECK(string_ok(f->args[k]) && strlen(f->args[k]) < 256 && f->args[k][0], "%s[%d]: args[%d] empty or over 255 characters",
              where, i, k);
    CHECK(!f->has_strength || (isfinite(f->strength) && f->strength >= 0 && f->strength <= 1),
          "%s[%d]: strength %g not in [0, 1]", where, i, f->strength);
    return 0;
}

/* The room outline is one polygon (what a case holds, lib/geom.h) whose
 * edges meet only at shared corners: the transfer clips to it, and a
 * crossing outline has no inside to clip to. */
static int room_simple(const cdsr_qsr_case_t *m, char *why, size_t n)
{
    if (m->nroom == 0)
        return 0;
    CHECK(m->nroom <= CDSR_POLYGON_MAX, "the room outline has %d points, over %d", m->nroom, CDSR_POLYGON_MAX);
    cdsr_polygon_t *p = malloc(sizeof *p);
    CHECK(p != NULL, "out of memory checking the room outline");
    p->n = m->nroom;
    for (int i = 0; i < m->nroom; i++)
        p->v[i] = (cdsr_vec2_t){m->room_x[i], m->room_y[i]};
    bool crossed = cdsr_polygon_self_intersects(p);
    free(p);
    CHECK(!crossed, "the room outline is not simple (two of its edges touch or cross)");
    return 0;
}

int cdsr_validate_qsr_case(const cdsr_qsr_case_t *m, char *why, size_t n)
{
    CHECK(name_ok(m->room), "room name over 63 characters");
    CHECK(m->nentities >= 0 && m->nentities <= CDSR_QSR_CASE_T_MAX_ENTITIES, "nentities %d not in 0..%d",
          m->nentities, CDSR_QSR_CASE_T_MAX_ENTITIES);
    CHECK(m->nfacts >= 0 && m->nfacts <= CDSR_QSR_CASE_T_MAX_FACTS, "nfacts %d not in 0..%d", m->nfacts,
          CDSR_QSR_CASE_T_MAX_FACTS);
    CHECK(m->nanchors >= 0 && m->nanchors <= CDSR_QSR_CASE_T_MAX_ANCHORS, "nanchors %d not in 0..%d", m->nanchors,
          CDSR_QSR_CASE_T_MAX_ANCHORS);
    CHECK(m->nroom == 0 || (m->nroom >= 3 && m->nroom <= CDSR_QSR_CASE_T_MAX_ROOM_POINTS), "nroom %d not 0 or 3..%d",
          m->nroom, CDSR_QSR_CASE_T_MAX_ROOM_POINTS);
    for (int i = 0; i < m->nentities; i++)
        CHECK(name_ok(m->entities[i]) && m->entities[i][0], "entities[%d] empty or over 63 characters", i);
    for (int i = 0; i < m->nfacts; i++)
        if (fact_ok(&m->facts[i], why, n, "facts", i) != 0)
            return -1;
    for (int i = 0; i < m->nanchors; i++) {
        const cdsr_anchor_t *a = &m->anchors[i];
        CHECK(name_ok(a->entity) && a->entity[0] && name_ok(a->function) && a->function[0],
              "anchors[%d]: entity or function empty or over 63 characters", i);
        CHECK(coord_ok(a->x) && coord_ok(a->y), "anchors[%d]: point not finite and within range", i);
    }
    for (int i = 0; i < m->nroom; i++)
        CHECK(coord_ok(m->room_x[i]) && coord_ok(m->room_y[i]), "room point %d not finite and within range", i);
    return room_simple(m, why, n);
}

int cdsr_validate_region_query(const cdsr_region_query_t *m, char *why, size_t n)
{
    CHECK(m->request == CDSR_REGION_QUERY_T_FIND || m->request == CDSR_REGION_QUERY_T_LIST_TYPES,
          "request %d is neither FIND nor LIST_TYPES", m->request);
    CHECK(name_ok(m->region_type) && name_ok(m->base_room), "region_type or base_room over 63 characters");
    CHECK(m->request != CDSR_REGION_QUERY_T_FIND || m->region_type[0], "region_type is empty");
    if (m->has_target && cdsr_validate_qsr_case(&m->target, why, n) != 0)
        return -1;
    return 0;
}

int cdsr_validate_region_teach(const cdsr_region_teach_t *m, char *why, size_t n)
{
    CHECK(name_ok(m->room_name) && m->room_name[0], "room_name empty or over 63 characters");
    CHECK(name_ok(m->region_type) && m->region_type[0], "region_type empty or over 63 characters");
    CHECK(m->npolygon == 0 || (m->npolygon >= 3 && m->npolygon <= CDSR_REGION_TEACH_T_MAX_POLYGON),
          "npolygon %d not 0 or in 3..%d", m->npolygon, CDSR_REGION_TEACH_T_MAX_POLYGON);
    for (int i = 0; i < m->npolygon; i++)
        CHECK(coord_ok(m->polygon_x[i]) && coord_ok(m->polygon_y[i]), "polygon point %d not finite and within range",
              i);
    if (m->npolygon > 0)
        CHECK(m->nregion_facts == 0, "nregion_facts %d with a polygon: expected 0", m->nregion_facts);
    else
        CHECK(m->nregion_facts >= 1 && m->nregion_facts <= CDSR_REGION_TEACH_T_MAX_REGION_FACTS,
              "nregion_facts %d not in 1..%d", m->nregion_facts, CDSR_REGION_TEACH_T_MAX_REGION_FACTS);
    for (int i = 0; i < m->nregion_facts; i++)
        if (fact_ok(&m->region_facts[i], why, n, "region_facts", i) != 0)
            return -1;
    if (!m->use_current_room && cdsr_validate_qsr_case(&m->room_case, why, n) != 0)
        return -1;
    return 0;
}

int cdsr_validate_region_result(const cdsr_region_result_t *m, char *why, size_t n)
{
    CHECK(m->status >= CDSR_REGION_RESULT_T_OK && m->status <= CDSR_REGION_RESULT_T_NOT_ENCODABLE,
          "status %d unknown", m->status);
    CHECK(string_ok(m->message) && name_ok(m->region_type) && name_ok(m->base_room), "a string field is too long");
    CHECK(m->npoints >= 0 && m->npoints <= CDSR_REGION_RESULT_T_MAX_POINTS, "npoints %d not in 0..%d", m->npoints,
          CDSR_REGION_RESULT_T_MAX_POINTS);
    for (int i = 0; i < m->npoints; i++)
        CHECK(coord_ok(m->xs[i]) && coord_ok(m->ys[i]), "point %d not finite and within range", i);
    CHECK(isfinite(m->score), "score not finite");
    CHECK(m->ntypes >= 0 && m->ntypes <= CDSR_REGION_RESULT_T_MAX_TYPES, "ntypes %d not in 0..%d", m->ntypes,
          CDSR_REGION_RESULT_T_MAX_TYPES);
    for (int i = 0; i < m->ntypes; i++)
        CHECK(name_ok(m->types[i]), "types[%d] over 63 characters", i);
    return 0;
}

int cdsr_validate_sim_cmd(const cdsr_sim_cmd_t *m, char *why, size_t n)
{
    CHECK(m->command >= CDSR_SIM_CMD_T_START && m->command <= CDSR_SIM_CMD_T_TOUR, "command %d unknown", m->command);
    CHECK(isfinite(m->v) && fabs(m->v) <= 10 && isfinite(m->omega) && fabs(m->omega) <= 20,
          "v %g or omega %g not finite and within |v| <= 10 m/s, |omega| <= 20 rad/s", m->v, m->omega);
    return 0;
}

int cdsr_validate_sim_status(const cdsr_sim_status_t *m, char *why, size_t n)
{
    CHECK(string_ok(m->world), "world too long");
    CHECK(m->state >= CDSR_SIM_STATUS_T_WAITING && m->state <= CDSR_SIM_STATUS_T_TELEOP, "state %d unknown", m->state);
    CHECK(isfinite(m->progress) && m->progress >= 0 && m->progress <= 1, "progress %g not in [0, 1]", m->progress);
    CHECK(m->nwaypoints >= 0 && m->waypoint >= 0 && m->waypoint <= m->nwaypoints, "waypoint %d of %d", m->waypoint,
          m->nwaypoints);
    return 0;
}

int cdsr_validate_sim_truth(const cdsr_sim_truth_t *m, char *why, size_t n)
{
    CHECK(pose_fields_ok(m->x, m->y, m->theta) && pose_fields_ok(m->odom_x, m->odom_y, m->odom_theta),
          "a pose is not finite and within range");
    return 0;
}

int cdsr_validate_status(const cdsr_status_t *m, char *why, size_t n)
{
    CHECK(name_ok(m->name) && m->name[0], "name empty or over 63 characters");
    CHECK(name_ok(m->host), "host over 63 characters");
    CHECK(string_ok(m->last_error), "last_error too long");
    CHECK(m->uptime_us >= 0 && m->msgs_in >= 0 && m->msgs_out >= 0 && m->invalid >= 0 && m->dropped >= 0,
          "a counter is negative");
    return 0;
}

int cdsr_validate_ping(const cdsr_ping_t *m, char *why, size_t n)
{
    CHECK(m->seq >= 0, "seq %lld is negative", (long long)m->seq);
    return 0;
}
