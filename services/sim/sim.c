/* The simulator's life cycle, its clock and the robot's motion. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sim_internal.h"

#define DEG (M_PI / 180.0)

void cdsr_sim_options_default(cdsr_sim_options_t *o)
{
    memset(o, 0, sizeof *o);
    o->seed = 1;
    o->robot_radius = 0.25;
    o->max_speed = 0.5;
    o->max_turn_rate = 1.0;
    o->turn_gain = 3.0;
    o->turn_in_place = 0.1;
    o->waypoint_tolerance = 0.05;
    o->laser_fov = 270.0 * DEG;
    o->laser_beams = 1081;
    o->laser_range_max = 30.0;
    o->laser_rate_hz = 40.0;
    o->laser_sigma = 0.01;
    o->laser_sigma_per_m = 0.001;
    o->laser_dropout = 0.001;
    o->odom_rr = 0.0025;
    o->odom_rt = 0.0001;
    o->odom_tt = 0.0004;
    o->odom_tr = 0.0001;
    o->odom_from_origin = false;
    o->cam_fov = 60.0 * DEG;
    o->cam_range = 6.0;
    o->cam_rate_hz = 5.0;
    o->det_sigma_xy = 0.03;
    o->det_sigma_theta = 0.03;
}

static int fail(char *err, size_t errlen, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    if (errlen)
        vsnprintf(err, errlen, fmt, ap);
    va_end(ap);
    return -1;
}

/* lo < v <= hi (open below) or lo <= v <= hi (closed), and finite. */
static bool in_range(double v, double lo, double hi, bool open_lo)
{
    return isfinite(v) && (open_lo ? v > lo : v >= lo) && v <= hi;
}

int cdsr_sim_options_check(const cdsr_sim_options_t *o, char *err, size_t errlen)
{
    struct { const char *name; double v, lo, hi; bool open; } f[] = {
        {"robot_radius", o->robot_radius, 0, 5, true},
        {"max_speed", o->max_speed, 0, 10, true},
        {"max_turn_rate", o->max_turn_rate, 0, 20, true},
        {"turn_gain", o->turn_gain, 0, 1000, true},
        {"turn_in_place", o->turn_in_place, 0, M_PI, true},
        {"waypoint_tolerance", o->waypoint_tolerance, 0, 5, true},
        {"laser_fov", o->laser_fov, 0, 2 * M_PI, true},
        {"laser_range_max", o->laser_range_max, 0, 1000, true},
        {"laser_rate_hz", o->laser_rate_hz, 0, 1000, true},
        {"laser_sigma", o->laser_sigma, 0, 10, false},
        {"laser_sigma_per_m", o->laser_sigma_per_m, 0, 1, false},
        {"laser_dropout", o->laser_dropout, 0, 1, false},
        {"odom_rr", o->odom_rr, 0, 10, false},
        {"odom_rt", o->odom_rt, 0, 10, false},
        {"odom_tt", o->odom_tt, 0, 10, false},
        {"odom_tr", o->odom_tr, 0, 10, false},
        {"cam_fov", o->cam_fov, 0, 2 * M_PI, true},
        {"cam_range", o->cam_range, 0, 1000, true},
        {"cam_rate_hz", o->cam_rate_hz, 0, o->laser_rate_hz, true},
        {"det_sigma_xy", o->det_sigma_xy, 0, 10, false},
        {"det_sigma_theta", o->det_sigma_theta, 0, 10, false},
    };
    for (size_t i = 0; i < sizeof f / sizeof f[0]; i++)
        if (!in_range(f[i].v, f[i].lo, f[i].hi, f[i].open))
            return fail(err, errlen, "option %s = %g: must be in %s%g, %g]", f[i].name, f[i].v,
                        f[i].open ? "(" : "[", f[i].lo, f[i].hi);
    if (o->laser_beams < 1 || o->laser_beams > CDSR_SIM_MAX_BEAMS)
        return fail(err, errlen, "option laser_beams = %d: must be in [1, %d]", o->laser_beams,
                    CDSR_SIM_MAX_BEAMS);
    return 0;
}

static int build_world(cdsr_sim_t *sim, char *err, size_t errlen)
{
    const cdsr_world_t *w = sim->world;
    /* A wall piece shorter than Box2D's slop (a sliver left by a door cut)
     * cannot stop a beam anyway; it is left out. */
    for (int i = 0; i < w->nwalls; i++)
        cdsr_b2_add_segment(sim->b2, w->walls[i].a.x, w->walls[i].a.y, w->walls[i].b.x,
                            w->walls[i].b.y, CDSR_B2_TAG_WALL);
    for (int i = 0; i < w->nobjects; i++) {
        const cdsr_world_object_t *obj = &w->objects[i];
        const cdsr_polygon_t *p = &obj->footprint;
        if (p->n < 3 || p->n > CDSR_SIM_MAX_FOOTPRINT)
            return fail(err, errlen, "object %s: footprint has %d vertices, the simulator takes 3..%d",
                        obj->id, p->n, CDSR_SIM_MAX_FOOTPRINT);
        if (!obj->laser_visible)
            continue;
        for (int k = 0; k < p->n; k++) {
            cdsr_vec2_t a = p->v[k], b = p->v[(k + 1) % p->n];
            cdsr_b2_add_segment(sim->b2, a.x, a.y, b.x, b.y, i);
        }
    }
    cdsr_b2_add_robot(sim->b2, sim->opt.robot_radius);
    return 0;
}

int cdsr_sim_create(const cdsr_world_t *world, const cdsr_sim_options_t *opt, cdsr_sim_t **out,
                    char *err, size_t errlen)
{
    *out = NULL;
    if (cdsr_sim_options_check(opt, err, errlen) != 0)
        return -1;
    if (world->nwaypoints > 0 && cdsr_sim_check_tour(world, opt->robot_radius, err, errlen) != 0)
        return -1;
    cdsr_sim_t *sim = calloc(1, sizeof *sim);
    if (!sim)
        return fail(err, errlen, "out of memory");
    sim->world = world;
    sim->opt = *opt;
    int n = opt->laser_beams;
    sim->b2 = cdsr_b2_create();
    sim->beam_dirs = malloc(2 * (size_t)n * sizeof(double));
    sim->fan_dirs = malloc(2 * (size_t)n * sizeof(double));
    sim->leg_len = calloc((size_t)world->nwaypoints + 1, sizeof(double));
    if (!sim->b2 || !sim->beam_dirs || !sim->fan_dirs || !sim->leg_len) {
        cdsr_sim_free(sim);
        return fail(err, errlen, "out of memory");
    }
    if (build_world(sim, err, errlen) != 0) {
        cdsr_sim_free(sim);
        return -1;
    }
    /* A full circle must not repeat its first beam as its last. */
    bool full = opt->laser_fov > 2 * M_PI - 1e-9;
    double step = n == 1 ? opt->laser_fov : opt->laser_fov / (full ? n : n - 1);
    double a0 = n == 1 ? 0.0 : -0.5 * opt->laser_fov;
    if (full && n > 1)
        a0 = -M_PI;
    sim->rad0 = (float)a0;
    sim->radstep = (float)step;
    for (int i = 0; i < n; i++) {
        /* The angle the message will advertise, in float, so a consumer
         * rebuilding rad0 + i*radstep gets our beam direction. */
        double a = (double)sim->rad0 + i * (double)sim->radstep;
        sim->beam_dirs[2 * i] = cos(a);
        sim->beam_dirs[2 * i + 1] = sin(a);
    }
    cdsr_rng_seed(&sim->rng_laser, opt->seed, 1);
    cdsr_rng_seed(&sim->rng_odom, opt->seed, 2);
    cdsr_rng_seed(&sim->rng_det, opt->seed, 3);
    cdsr_rng_seed(&sim->rng_drop, opt->seed, 4);
    sim->next_dropout = cdsr_rng_geometric(&sim->rng_drop, opt->laser_dropout);

    cdsr_vec2_t prev = {world->tour_start.x, world->tour_start.y};
    for (int i = 0; i < world->nwaypoints; i++) {
        sim->leg_len[i] = cdsr_vec2_dist(prev, world->waypoints[i]);
        sim->tour_len += sim->leg_len[i];
        prev = world->waypoints[i];
    }
    sim->period_us = llround(1e6 / opt->laser_rate_hz);
    long every = lround(opt->laser_rate_hz / opt->cam_rate_hz);
    sim->cam_every = every < 1 ? 1 : (int)every;
    sim->state = CDSR_SIM_WAITING;
    sim->truth = world->tour_start;
    sim->truth.theta = cdsr_angle_wrap(sim->truth.theta);
    if (!opt->odom_from_origin)
        sim->odom = sim->truth;
    cdsr_b2_set_robot(sim->b2, sim->truth.x, sim->truth.y, sim->truth.theta);
    *out = sim;
    return 0;
}

void cdsr_sim_free(cdsr_sim_t *sim)
{
    if (!sim)
        return;
    cdsr_b2_free(sim->b2);
    free(sim->beam_dirs);
    free(sim->fan_dirs);
    free(sim->leg_len);
    free(sim);
}

cdsr_sim_frame_t *cdsr_sim_frame_new(void) { return calloc(1, sizeof(cdsr_sim_frame_t)); }
void cdsr_sim_frame_free(cdsr_sim_frame_t *f) { free(f); }

bool cdsr_sim_start(cdsr_sim_t *sim)
{
    if (sim->state != CDSR_SIM_WAITING)
        return false;
    sim->state = sim->world->nwaypoints > 0 ? CDSR_SIM_RUNNING : CDSR_SIM_DONE;
    if (sim->state == CDSR_SIM_DONE)
        sim->progress = 1.0;
    return true;
}

bool cdsr_sim_pause(cdsr_sim_t *sim)
{
    if (sim->state != CDSR_SIM_RUNNING && sim->state != CDSR_SIM_TELEOP)
        return false;
    sim->paused_from = sim->state;
    sim->state = CDSR_SIM_PAUSED;
    return true;
}

bool cdsr_sim_resume(cdsr_sim_t *sim)
{
    if (sim->state != CDSR_SIM_PAUSED)
        return false;
    sim->state = sim->paused_from;
    return true;
}

static double clamp(double v, double lim) { return v > lim ? lim : v < -lim ? -lim : v; }

bool cdsr_sim_teleop(cdsr_sim_t *sim, double v, double omega)
{
    if (!isfinite(v) || !isfinite(omega))
        return false;
    if (sim->state == CDSR_SIM_PAUSED && sim->paused_from == CDSR_SIM_TELEOP) {
        /* new velocities while paused apply on resume */
    } else if (sim->state == CDSR_SIM_PAUSED) {
        return false;
    } else {
        sim->state = CDSR_SIM_TELEOP;
    }
    sim->teleop_v = clamp(v, sim->opt.max_speed);
    sim->teleop_w = clamp(omega, sim->opt.max_turn_rate);
    return true;
}

bool cdsr_sim_tour(cdsr_sim_t *sim)
{
    if (sim->state != CDSR_SIM_TELEOP)
        return false;
    sim->state = sim->waypoint < sim->world->nwaypoints ? CDSR_SIM_RUNNING : CDSR_SIM_DONE;
    return true;
}

bool cdsr_sim_stop(cdsr_sim_t *sim)
{
    if (sim->state == CDSR_SIM_DONE)
        return false;
    sim->state = CDSR_SIM_DONE;
    return true;
}

/* The tour follower: turn towards the next waypoint on the spot when far
 * off its bearing, else drive at it while correcting the heading. Sets
 * DONE when the last waypoint is reached. */
static void follow_tour(cdsr_sim_t *sim, double dt, double *v, double *w)
{
    const cdsr_world_t *world = sim->world;
    const cdsr_sim_options_t *o = &sim->opt;
    *v = *w = 0.0;
    double d = 0.0;
    cdsr_vec2_t tgt = {0, 0};
    while (sim->waypoint < world->nwaypoints) {
        tgt = world->waypoints[sim->waypoint];
        d = hypot(tgt.x - sim->truth.x, tgt.y - sim->truth.y);
        if (d > o->waypoint_tolerance)
            break;
        sim->waypoint++;
    }
    if (sim->waypoint >= world->nwaypoints) {
        sim->state = CDSR_SIM_DONE;
        sim->progress = 1.0;
        return;
    }
    double e = cdsr_angle_wrap(atan2(tgt.y - sim->truth.y, tgt.x - sim->truth.x) - sim->truth.theta);
    *w = clamp(o->turn_gain * e, o->max_turn_rate);
    if (fabs(*w * dt) > fabs(e))
        *w = e / dt; /* land on the bearing instead of overshooting it */
    if (fabs(e) <= o->turn_in_place)
        *v = fmin(o->max_speed, d / dt);
}

/* Exact motion on the arc, written as its chord (length v dt sinc(w dt/2),
 * at the mean heading) so that a tiny turn rate loses no precision. */
static cdsr_pose2_t integrate(cdsr_pose2_t p, double v, double w, double dt)
{
    double half = 0.5 * w * dt;
    double sinc = fabs(half) < 1e-4 ? 1.0 - half * half / 6.0 : sin(half) / half;
    double chord = v * dt * sinc;
    cdsr_pose2_t q = p;
    q.x += chord * cos(p.theta + half);
    q.y += chord * sin(p.theta + half);
    q.theta = cdsr_angle_wrap(p.theta + 2.0 * half);
    return q;
}

static void update_progress(cdsr_sim_t *sim)
{
    if (sim->state == CDSR_SIM_DONE || sim->tour_len <= 0.0) {
        if (sim->state == CDSR_SIM_DONE)
            sim->progress = 1.0;
        return;
    }
    if (sim->waypoint >= sim->world->nwaypoints)
        return;
    double done = 0.0;
    for (int i = 0; i < sim->waypoint; i++)
        done += sim->leg_len[i];
    cdsr_vec2_t tgt = sim->world->waypoints[sim->waypoint];
    double left = hypot(tgt.x - sim->truth.x, tgt.y - sim->truth.y);
    double cur = sim->leg_len[sim->waypoint] - left;
    if (cur < 0.0)
        cur = 0.0;
    double p = (done + cur) / sim->tour_len;
    if (p > 1.0)
        p = 1.0;
    if (p > sim->progress)
        sim->progress = p;
}

bool cdsr_sim_tick(cdsr_sim_t *sim, cdsr_sim_frame_t *f)
{
    if (sim->state != CDSR_SIM_RUNNING && sim->state != CDSR_SIM_TELEOP)
        return false;
    double dt = sim->period_us * 1e-6;
    double v, w;
    if (sim->state == CDSR_SIM_RUNNING) {
        follow_tour(sim, dt, &v, &w);
        if (sim->state == CDSR_SIM_DONE)
            return false;
    } else {
        v = sim->teleop_v;
        w = sim->teleop_w;
    }
    cdsr_pose2_t prev = sim->truth;
    cdsr_pose2_t next = integrate(prev, v, w, dt);
    if (sim->state == CDSR_SIM_TELEOP &&
        cdsr_b2_circle_overlaps(sim->b2, next.x, next.y, sim->opt.robot_radius)) {
        /* The bumper: the robot may still turn where it stands. */
        next.x = prev.x;
        next.y = prev.y;
    }
    sim->truth = next;
    cdsr_b2_set_robot(sim->b2, next.x, next.y, next.theta);
    cdsr_sim_odom_step(sim, prev, next);
    update_progress(sim);
    sim->utime += sim->period_us;

    f->utime = sim->utime;
    f->truth = sim->truth;
    f->odom = sim->odom;
    memcpy(f->odom_cov, sim->odom_cov, sizeof f->odom_cov);
    f->nranges = sim->opt.laser_beams;
    f->rad0 = sim->rad0;
    f->radstep = sim->radstep;
    f->range_max = (float)sim->opt.laser_range_max;
    cdsr_sim_scan(sim, sim->truth, f->ranges);
    f->has_detections = sim->ticks % sim->cam_every == 0;
    f->ndetections = f->has_detections
                         ? cdsr_sim_detect(sim, sim->truth, f->detections, CDSR_SIM_MAX_DETECTIONS)
                         : 0;
    sim->ticks++;
    sim->scans++;
    return true;
}

void cdsr_sim_set_pose(cdsr_sim_t *sim, cdsr_pose2_t pose)
{
    sim->truth = pose;
    cdsr_b2_set_robot(sim->b2, pose.x, pose.y, pose.theta);
}

cdsr_sim_state_t cdsr_sim_state(const cdsr_sim_t *sim) { return sim->state; }
int cdsr_sim_waypoint(const cdsr_sim_t *sim) { return sim->waypoint; }
double cdsr_sim_progress(const cdsr_sim_t *sim) { return sim->progress; }
double cdsr_sim_tour_length(const cdsr_sim_t *sim) { return sim->tour_len; }
int64_t cdsr_sim_utime(const cdsr_sim_t *sim) { return sim->utime; }
int64_t cdsr_sim_period_us(const cdsr_sim_t *sim) { return sim->period_us; }
int64_t cdsr_sim_scans(const cdsr_sim_t *sim) { return sim->scans; }
cdsr_pose2_t cdsr_sim_true_pose(const cdsr_sim_t *sim) { return sim->truth; }
const struct cdsr_b2 *cdsr_sim_box2d(const cdsr_sim_t *sim) { return sim->b2; }
