/* cdsr-sim: the simulator on the bus. Loads a world, drives its tour and
 * publishes, per tick of sim time (one laser period), in this order:
 *   ODOMETRY (cdsr_pose_t), LASER (cdsr_laser_t), DETECTIONS
 *   (cdsr_detections_t, on camera ticks), SIM_TRUTH (cdsr_sim_truth_t),
 * all with the same utime; SIM_STATUS (cdsr_sim_status_t) at 5 Hz of wall
 * time and on every change of state; CDSR_STATUS (the runtime's 1 Hz
 * heartbeat). Listens to SIM_CMD (cdsr_sim_cmd_t) and, with --speed max,
 * to the acknowledgement channel (POSE by default).
 *
 * Pacing:
 *   --speed 1   sim time runs at wall-clock speed;
 *   --speed N   N times faster (a real number > 0);
 *   --speed max as fast as the consumer keeps up, by acknowledgement:
 *     cdsr-slam publishes POSE with the utime of each scan it processed; the
 *     simulator keeps at most --window W scans (default 4) published beyond
 *     the newest utime acknowledged. When no acknowledgement arrives for
 *     --ack-timeout MS (default 500) with the window full, the whole window
 *     is taken as acknowledged, so a run without a consumer still advances
 *     (W scans per timeout) and never floods the bus.
 *
 * Starting: at once, on SIM_CMD START (--no-autostart), or with
 * --start-after NAMES once a CDSR_STATUS heartbeat of every named service
 * has been heard: a service heartbeats only from its main loop, after it
 * subscribed, so no scan is published before cdsr-slam listens (the
 * launcher starts the pipeline so, and a live run then maps what
 * cdsr-eval --source pipeline maps).
 *
 * Exit codes: 0 stopped by a signal, or the tour done with --exit-when-done;
 * 1 LCM failed; 2 bad usage or option; 3 the world does not load or its tour
 * is blocked. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "cdsr_detections_t.h"
#include "cdsr_laser_t.h"
#include "cdsr_pose_t.h"
#include "cdsr_sim_cmd_t.h"
#include "cdsr_sim_status_t.h"
#include "cdsr_sim_truth_t.h"
#include "cdsr_status_t.h"
#include "runtime.h"
#include "sim.h"
#include "validate.h"
#include "world.h"

#define DEG (M_PI / 180.0)
#define STATUS_PERIOD_US 200000
#define MAX_START_AFTER 8 /* services --start-after may name */

typedef struct {
    cdsr_runtime_t *rt;
    lcm_t *lcm;
    cdsr_sim_t *sim;
    cdsr_world_t *world;
    cdsr_sim_frame_t *frame;
    const char *world_path;
    double speed;            /* 0 for max */
    int window;
    int64_t ack_timeout_us;
    bool exit_when_done;
    /* --start-after: the services whose heartbeat starts the tour */
    int nwait;
    char wait_for[MAX_START_AFTER][64];
    bool heard[MAX_START_AFTER];
    lcm_subscription_t *status_sub; /* NULL once all are heard */
    bool all_heard;
    /* pacing by the clock */
    int64_t base_wall_us, base_sim_us;
    /* pacing by acknowledgement */
    int64_t last_ack_utime;  /* newest utime acknowledged */
    int64_t last_ack_wall_us;/* when the window last moved */
    int64_t ack_timeouts;
    /* status */
    int64_t next_status_us;
    int last_state;          /* -1 before the first status */
    bool done_reported;
    /* messages built once, refilled per frame */
    cdsr_detection_t dets[CDSR_SIM_MAX_DETECTIONS];
    double fx[CDSR_SIM_MAX_DETECTIONS][CDSR_SIM_MAX_FOOTPRINT];
    double fy[CDSR_SIM_MAX_DETECTIONS][CDSR_SIM_MAX_FOOTPRINT];
} app_t;

static int64_t mono_us(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (int64_t)ts.tv_sec * 1000000 + ts.tv_nsec / 1000;
}

static void rebase_clock(app_t *a)
{
    a->base_wall_us = mono_us();
    a->base_sim_us = cdsr_sim_utime(a->sim);
    a->last_ack_wall_us = a->base_wall_us;
}

static void publish_status(app_t *a)
{
    cdsr_sim_status_t m = {
        .utime = cdsr_sim_utime(a->sim),
        .world = (char *)a->world_path,
        .state = (int8_t)cdsr_sim_state(a->sim),
        .waypoint = cdsr_sim_waypoint(a->sim),
        .nwaypoints = a->world->nwaypoints,
        .progress = cdsr_sim_progress(a->sim),
        .scans = cdsr_sim_scans(a->sim),
    };
    if (m.waypoint > m.nwaypoints)
        m.waypoint = m.nwaypoints;
    cdsr_sim_status_t_publish(a->lcm, "SIM_STATUS", &m);
    a->last_state = (int)cdsr_sim_state(a->sim);
}

static void publish_frame(app_t *a)
{
    const cdsr_sim_frame_t *f = a->frame;
    cdsr_pose_t odo = {.utime = f->utime, .x = f->odom.x, .y = f->odom.y, .theta = f->odom.theta};
    memcpy(odo.cov, f->odom_cov, sizeof odo.cov);
    cdsr_pose_t_publish(a->lcm, "ODOMETRY", &odo);

    cdsr_laser_t las = {
        .utime = f->utime,
        .nranges = f->nranges,
        .ranges = (float *)f->ranges,
        .rad0 = f->rad0,
        .radstep = f->radstep,
        .range_max = f->range_max,
    };
    cdsr_laser_t_publish(a->lcm, "LASER", &las);
    int out = 2;

    if (f->has_detections) {
        for (int i = 0; i < f->ndetections; i++) {
            const cdsr_sim_detection_t *d = &f->detections[i];
            for (int k = 0; k < d->nfootprint; k++) {
                a->fx[i][k] = d->footprint[k].x;
                a->fy[i][k] = d->footprint[k].y;
            }
            a->dets[i] = (cdsr_detection_t){
                .id = d->id,
                .object_id = (char *)d->object_id,
                .type = (char *)d->type,
                .x = d->pose.x,
                .y = d->pose.y,
                .theta = d->pose.theta,
                .nfootprint = d->nfootprint,
                .footprint_x = a->fx[i],
                .footprint_y = a->fy[i],
            };
        }
        cdsr_detections_t dm = {.utime = f->utime, .ndetections = f->ndetections, .detections = a->dets};
        cdsr_detections_t_publish(a->lcm, "DETECTIONS", &dm);
        out++;
    }

    cdsr_sim_truth_t tr = {
        .utime = f->utime,
        .x = f->truth.x, .y = f->truth.y, .theta = f->truth.theta,
        .odom_x = f->odom.x, .odom_y = f->odom.y, .odom_theta = f->odom.theta,
    };
    cdsr_sim_truth_t_publish(a->lcm, "SIM_TRUTH", &tr);
    out++;
    for (int i = 0; i < out; i++)
        cdsr_runtime_count_out(a->rt);
}

/* One tick of the simulation and its messages; false when the sim did not
 * advance (waiting, paused, done). */
static bool step(app_t *a)
{
    if (!cdsr_sim_tick(a->sim, a->frame))
        return false;
    publish_frame(a);
    return true;
}

static void on_cmd(app_t *a, const cdsr_sim_cmd_t *m)
{
    bool ok = false;
    switch (m->command) {
    case CDSR_SIM_CMD_T_START: ok = cdsr_sim_start(a->sim); break;
    case CDSR_SIM_CMD_T_PAUSE: ok = cdsr_sim_pause(a->sim); break;
    case CDSR_SIM_CMD_T_RESUME: ok = cdsr_sim_resume(a->sim); break;
    case CDSR_SIM_CMD_T_STOP: ok = cdsr_sim_stop(a->sim); break;
    case CDSR_SIM_CMD_T_TELEOP: ok = cdsr_sim_teleop(a->sim, m->v, m->omega); break;
    case CDSR_SIM_CMD_T_TOUR: ok = cdsr_sim_tour(a->sim); break;
    }
    if (!ok)
        CDSR_WARN("SIM_CMD command %d does not apply in state %d; ignored", m->command, cdsr_sim_state(a->sim));
    /* Time may have stood still: pace from now, with no catch-up burst. */
    rebase_clock(a);
    publish_status(a);
}
CDSR_RUNTIME_HANDLER(handle_cmd, cdsr_sim_cmd_t, app_t, cdsr_validate_sim_cmd, on_cmd)

static void on_ack(app_t *a, const cdsr_pose_t *m)
{
    if (m->utime > a->last_ack_utime) {
        a->last_ack_utime = m->utime;
        a->last_ack_wall_us = mono_us();
    }
}
CDSR_RUNTIME_HANDLER(handle_ack, cdsr_pose_t, app_t, cdsr_validate_pose, on_ack)

static void on_heartbeat(app_t *a, const cdsr_status_t *m)
{
    int missing = 0;
    for (int i = 0; i < a->nwait; i++) {
        a->heard[i] |= strcmp(m->name, a->wait_for[i]) == 0;
        missing += !a->heard[i];
    }
    if (missing || a->all_heard)
        return;
    a->all_heard = true;
    /* A SIM_CMD may have started or stopped it meanwhile: that stands. */
    if (cdsr_sim_state(a->sim) == CDSR_SIM_WAITING && cdsr_sim_start(a->sim)) {
        CDSR_INFO("every --start-after service heartbeats: starting the tour");
        rebase_clock(a);
        publish_status(a);
    }
}
CDSR_RUNTIME_HANDLER(handle_heartbeat, cdsr_status_t, app_t, cdsr_validate_status, on_heartbeat)

/* --speed max: publish while the window has room, handling the bus in
 * between, for up to 20 ms (then the runtime gets its turn: heartbeat). */
static void run_by_ack(app_t *a)
{
    int64_t until = mono_us() + 20000;
    int64_t period = cdsr_sim_period_us(a->sim);
    while (!cdsr_runtime_stopping(a->rt) && mono_us() < until) {
        while (lcm_handle_timeout(a->lcm, 0) > 0) {
        }
        int64_t ahead = (cdsr_sim_utime(a->sim) - a->last_ack_utime) / period;
        if (ahead < a->window) {
            if (!step(a))
                return;
            continue;
        }
        if (mono_us() - a->last_ack_wall_us > a->ack_timeout_us) {
            if (a->ack_timeouts++ == 0)
                CDSR_WARN("no acknowledgement for %lld ms: releasing the window (logged once)",
                          (long long)(a->ack_timeout_us / 1000));
            a->last_ack_utime = cdsr_sim_utime(a->sim);
            a->last_ack_wall_us = mono_us();
            continue;
        }
        if (lcm_handle_timeout(a->lcm, 1) < 0 && errno != EINTR)
            return;
    }
}

/* --speed N: every tick whose time has come, at most 200 a call. */
static void run_by_clock(app_t *a)
{
    int64_t now = mono_us();
    for (int i = 0; i < 200; i++) {
        int64_t due = a->base_wall_us +
                      (int64_t)((cdsr_sim_utime(a->sim) + cdsr_sim_period_us(a->sim) - a->base_sim_us) / a->speed);
        if (due > now || !step(a))
            return;
    }
}

static int on_tick(void *user, int64_t now_us)
{
    (void)now_us;
    app_t *a = user;
    /* Not from inside the handler: LCM is dispatching to it then. */
    if (a->all_heard && a->status_sub) {
        lcm_unsubscribe(a->lcm, a->status_sub);
        a->status_sub = NULL;
    }
    cdsr_sim_state_t st = cdsr_sim_state(a->sim);
    if (st == CDSR_SIM_RUNNING || st == CDSR_SIM_TELEOP) {
        if (a->speed > 0)
            run_by_clock(a);
        else
            run_by_ack(a);
    }
    int64_t t = mono_us();
    if ((int)cdsr_sim_state(a->sim) != a->last_state || t >= a->next_status_us) {
        publish_status(a);
        a->next_status_us = t + STATUS_PERIOD_US;
    }
    if (cdsr_sim_state(a->sim) == CDSR_SIM_DONE && !a->done_reported) {
        a->done_reported = true;
        CDSR_INFO("tour done: %lld scans, %.3f s of sim time", (long long)cdsr_sim_scans(a->sim),
                  cdsr_sim_utime(a->sim) * 1e-6);
        if (a->exit_when_done)
            return 1;
    }
    return 0;
}

/* ---- options ---- */

typedef enum { OPT_DOUBLE, OPT_DEG, OPT_INT } opt_kind_t;
typedef struct {
    const char *name;
    opt_kind_t kind;
    void *field;
} num_opt_t;

static void usage(FILE *out)
{
    cdsr_sim_options_t defaults;
    cdsr_sim_options_default(&defaults);
    const cdsr_sim_options_t *d = &defaults;
    fprintf(out,
            "usage: cdsr-sim --world FILE [--speed 1|N|max] [--seed S] [options]\n"
            "Simulates the world's tour with Box2D: publishes ODOMETRY, LASER, DETECTIONS,\n"
            "SIM_TRUTH (one laser period apart, same utime) and SIM_STATUS; obeys SIM_CMD.\n"
            "\n"
            "  --world FILE         the world file (required)\n"
            "  --speed S            1: real time; N: N times faster; max: paced by\n"
            "                       acknowledgement (default 1)\n"
            "  --window W           --speed max: scans allowed beyond the newest\n"
            "                       acknowledged (default 4)\n"
            "  --ack-channel NAME   --speed max: the acknowledgement channel (default POSE)\n"
            "  --ack-timeout MS     --speed max: release the window after MS ms without an\n"
            "                       acknowledgement (default 500)\n"
            "  --seed S             noise seed (default %llu)\n"
            "  --no-autostart       wait for SIM_CMD START (default: start at once)\n"
            "  --autostart          start at once\n"
            "  --start-after NAMES  start once a CDSR_STATUS heartbeat of each of NAMES\n"
            "                       (comma-separated, at most 8, e.g. cdsr-slam,cdsr-qsr)\n"
            "                       has been heard (the launcher names the pipeline's\n"
            "                       consumers, so no scan is lost before they listen)\n"
            "  --exit-when-done     exit 0 when the tour is done (default: stay, heartbeating)\n"
            "  --odom-noise K       multiply the four odometry noise terms by K\n"
            "  --odom-from-origin   odometry starts at (0, 0, 0), not at the tour start\n"
            "  --robot-radius M (%g)  --max-speed M/S (%g)  --max-turn-rate RAD/S (%g)\n"
            "  --laser-fov DEG (270)  --laser-beams N (%d)  --laser-range M (%g)\n"
            "  --laser-rate HZ (%g)  --laser-sigma M (%g)  --laser-sigma-per-m K (%g)\n"
            "  --laser-dropout P (%g)\n"
            "  --odom-rr, --odom-rt, --odom-tt, --odom-tr  odometry noise terms (%g %g %g %g;\n"
            "                       see services/sim/sim.h)\n"
            "  --cam-fov DEG (60)  --cam-range M (%g)  --cam-rate HZ (%g)\n"
            "  --det-sigma-xy M (%g)  --det-sigma-theta RAD (%g)\n"
            "%s"
            "Exit: 0 signal or done with --exit-when-done; 1 LCM failed; 2 bad usage;\n"
            "3 the world does not load or its tour is blocked.\n",
            (unsigned long long)d->seed, d->robot_radius, d->max_speed, d->max_turn_rate, d->laser_beams,
            d->laser_range_max, d->laser_rate_hz, d->laser_sigma, d->laser_sigma_per_m, d->laser_dropout,
            d->odom_rr, d->odom_rt, d->odom_tt, d->odom_tr, d->cam_range, d->cam_rate_hz, d->det_sigma_xy,
            d->det_sigma_theta, cdsr_runtime_options_help());
}

static bool parse_double(const char *s, double *out)
{
    char *end;
    errno = 0;
    double v = strtod(s, &end);
    if (errno || end == s || *end || !isfinite(v))
        return false;
    *out = v;
    return true;
}

typedef struct {
    const char *world;
    double speed;
    int window;
    double ack_timeout_ms;
    const char *ack_channel;
    bool autostart, exit_when_done;
    const char *start_after;
} main_opts_t;

static int parse_args(int argc, char **argv, main_opts_t *m, cdsr_sim_options_t *o)
{
    double odom_k = 1.0, seed = (double)o->seed;
    num_opt_t nums[] = {
        {"--robot-radius", OPT_DOUBLE, &o->robot_radius},
        {"--max-speed", OPT_DOUBLE, &o->max_speed},
        {"--max-turn-rate", OPT_DOUBLE, &o->max_turn_rate},
        {"--laser-fov", OPT_DEG, &o->laser_fov},
        {"--laser-beams", OPT_INT, &o->laser_beams},
        {"--laser-range", OPT_DOUBLE, &o->laser_range_max},
        {"--laser-rate", OPT_DOUBLE, &o->laser_rate_hz},
        {"--laser-sigma", OPT_DOUBLE, &o->laser_sigma},
        {"--laser-sigma-per-m", OPT_DOUBLE, &o->laser_sigma_per_m},
        {"--laser-dropout", OPT_DOUBLE, &o->laser_dropout},
        {"--odom-rr", OPT_DOUBLE, &o->odom_rr},
        {"--odom-rt", OPT_DOUBLE, &o->odom_rt},
        {"--odom-tt", OPT_DOUBLE, &o->odom_tt},
        {"--odom-tr", OPT_DOUBLE, &o->odom_tr},
        {"--odom-noise", OPT_DOUBLE, &odom_k},
        {"--cam-fov", OPT_DEG, &o->cam_fov},
        {"--cam-range", OPT_DOUBLE, &o->cam_range},
        {"--cam-rate", OPT_DOUBLE, &o->cam_rate_hz},
        {"--det-sigma-xy", OPT_DOUBLE, &o->det_sigma_xy},
        {"--det-sigma-theta", OPT_DOUBLE, &o->det_sigma_theta},
        {"--ack-timeout", OPT_DOUBLE, &m->ack_timeout_ms},
        {"--window", OPT_INT, &m->window},
        {"--seed", OPT_DOUBLE, &seed},
    };
    for (int i = 1; i < argc; i++) {
        const char *arg = argv[i];
        if (strcmp(arg, "--autostart") == 0) { m->autostart = true; continue; }
        if (strcmp(arg, "--no-autostart") == 0) { m->autostart = false; continue; }
        if (strcmp(arg, "--exit-when-done") == 0) { m->exit_when_done = true; continue; }
        if (strcmp(arg, "--odom-from-origin") == 0) { o->odom_from_origin = true; continue; }
        if (i + 1 >= argc) {
            fprintf(stderr, "cdsr-sim: %s: unknown option or missing value (see --help)\n", arg);
            return -1;
        }
        const char *val = argv[i + 1];
        if (strcmp(arg, "--world") == 0) { m->world = val; i++; continue; }
        if (strcmp(arg, "--ack-channel") == 0) { m->ack_channel = val; i++; continue; }
        if (strcmp(arg, "--start-after") == 0) { m->start_after = val; i++; continue; }
        if (strcmp(arg, "--speed") == 0) {
            i++;
            if (strcmp(val, "max") == 0) {
                m->speed = 0;
                continue;
            }
            if (!parse_double(val, &m->speed) || m->speed <= 0 || m->speed > 1e6) {
                fprintf(stderr, "cdsr-sim: --speed %s: expected 1, a number > 0, or max\n", val);
                return -1;
            }
            continue;
        }
        size_t k = 0;
        while (k < sizeof nums / sizeof nums[0] && strcmp(nums[k].name, arg) != 0)
            k++;
        if (k == sizeof nums / sizeof nums[0]) {
            fprintf(stderr, "cdsr-sim: %s: unknown option (see --help)\n", arg);
            return -1;
        }
        double v;
        if (!parse_double(val, &v) || (nums[k].kind == OPT_INT && (v != floor(v) || fabs(v) > 1e9))) {
            fprintf(stderr, "cdsr-sim: %s %s: expected a%s number\n", arg, val,
                    nums[k].kind == OPT_INT ? "n integer" : "");
            return -1;
        }
        if (nums[k].kind == OPT_INT)
            *(int *)nums[k].field = (int)v;
        else
            *(double *)nums[k].field = nums[k].kind == OPT_DEG ? v * DEG : v;
        i++;
    }
    if (seed < 0 || seed != floor(seed) || seed > 9.0e15) {
        fprintf(stderr, "cdsr-sim: --seed: expected a whole number in [0, 9e15]\n");
        return -1;
    }
    o->seed = (uint64_t)seed;
    if (odom_k < 0) {
        fprintf(stderr, "cdsr-sim: --odom-noise: expected K >= 0\n");
        return -1;
    }
    o->odom_rr *= odom_k;
    o->odom_rt *= odom_k;
    o->odom_tt *= odom_k;
    o->odom_tr *= odom_k;
    if (!m->world) {
        fprintf(stderr, "cdsr-sim: --world FILE is required (see --help)\n");
        return -1;
    }
    if (m->window < 1 || m->window > 1000 || m->ack_timeout_ms <= 0) {
        fprintf(stderr, "cdsr-sim: --window must be in 1..1000 and --ack-timeout > 0\n");
        return -1;
    }
    char err[CDSR_SIM_ERROR_MAX];
    if (cdsr_sim_options_check(o, err, sizeof err) != 0) {
        fprintf(stderr, "cdsr-sim: %s\n", err);
        return -1;
    }
    return 0;
}

/* --start-after's comma-separated names into a->wait_for. */
static int split_names(const char *list, app_t *a)
{
    const char *p = list;
    while (*p) {
        size_t len = strcspn(p, ",");
        if (len == 0 || len >= sizeof a->wait_for[0] || a->nwait == MAX_START_AFTER) {
            fprintf(stderr, "cdsr-sim: --start-after %s: expected 1..%d comma-separated names of 1..%zu characters\n",
                    list, MAX_START_AFTER, sizeof a->wait_for[0] - 1);
            return -1;
        }
        memcpy(a->wait_for[a->nwait], p, len);
        a->wait_for[a->nwait++][len] = '\0';
        p += len + (p[len] == ',');
    }
    if (a->nwait == 0) {
        fprintf(stderr, "cdsr-sim: --start-after: no service named\n");
        return -1;
    }
    return 0;
}

int main(int argc, char **argv)
{
    char err[CDSR_WORLD_ERROR_MAX + CDSR_SIM_ERROR_MAX];
    cdsr_runtime_options_t ropt;
    cdsr_sim_options_t so;
    cdsr_sim_options_default(&so);
    int rc = cdsr_runtime_main_start("cdsr-sim", &ropt, &argc, argv, usage);
    if (rc >= 0)
        return rc;
    main_opts_t mo = {.speed = 1, .window = 4, .ack_timeout_ms = 500, .ack_channel = "POSE", .autostart = true};
    if (parse_args(argc, argv, &mo, &so) != 0)
        return 2;

    static app_t app; /* big (the detection buffers): not on the stack */
    app_t *a = &app;
    a->world_path = mo.world;
    a->speed = mo.speed;
    a->window = mo.window;
    a->ack_timeout_us = (int64_t)(mo.ack_timeout_ms * 1000);
    a->exit_when_done = mo.exit_when_done;
    if (mo.start_after && split_names(mo.start_after, a) != 0)
        return 2;
    if (cdsr_world_load(mo.world, &a->world, err) != CDSR_WORLD_OK) {
        CDSR_ERROR("%s", err);
        return 3;
    }
    if (cdsr_sim_create(a->world, &so, &a->sim, err, sizeof err) != 0) {
        CDSR_ERROR("%s", err);
        cdsr_world_free(a->world);
        return 3;
    }
    a->frame = cdsr_sim_frame_new();
    a->rt = cdsr_runtime_create("cdsr-sim", &ropt, err, sizeof err);
    if (!a->frame || !a->rt) {
        CDSR_ERROR("%s", a->rt ? "out of memory" : err);
        return 1;
    }
    a->lcm = cdsr_runtime_lcm(a->rt);
    cdsr_runtime_subscribe(a->rt, "SIM_CMD", handle_cmd, a);
    if (a->speed == 0)
        cdsr_runtime_subscribe(a->rt, mo.ack_channel, handle_ack, a);
    char speed[32];
    if (a->speed == 0)
        snprintf(speed, sizeof speed, "max (window %d)", a->window);
    else
        snprintf(speed, sizeof speed, "x%g", a->speed);
    CDSR_INFO("world %s: %d walls, %d objects, %d waypoints, tour %.1f m; speed %s", mo.world,
              a->world->nwalls, a->world->nobjects, a->world->nwaypoints, cdsr_sim_tour_length(a->sim), speed);
    if (mo.autostart && a->nwait > 0) {
        a->status_sub = cdsr_runtime_subscribe(a->rt, "CDSR_STATUS", handle_heartbeat, a);
        CDSR_INFO("starting the tour once %s heartbeat%s", mo.start_after, a->nwait > 1 ? "" : "s");
    } else if (mo.autostart) {
        cdsr_sim_start(a->sim);
    }
    rebase_clock(a);
    a->last_state = -1;
    rc = cdsr_runtime_run(a->rt, on_tick, a, 1);
    cdsr_runtime_destroy(a->rt);
    cdsr_sim_frame_free(a->frame);
    cdsr_sim_free(a->sim);
    cdsr_world_free(a->world);
    return rc == 0 ? 0 : 1;
}
