/* cdsr-slam: the SLAM process. Subscribes LASER, ODOMETRY and DETECTIONS,
 * publishes POSE after every scan (with the scan's utime: the simulator
 * paces itself on it) and MAP when the map changed, at most once per
 * --map-period of sim time. When the data stops (the tour is done, the
 * simulator paused) a map with changes not yet sent is flushed after
 * --idle-flush of wall time, so the last scans of a tour reach cdsr-qsr.
 * With --republish, the map is sent again while the data has stopped, so a
 * receiver on another host that lost the last one (a lossy or cut link) gets
 * it once the link carries it. Every MAP is numbered (seq) for the
 * receiver's lost count.
 * This file decodes, validates, calls and encodes; the work is in slam.h. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "cdsr_detections_t.h"
#include "cdsr_laser_t.h"
#include "cdsr_map_msg_t.h"
#include "cdsr_pose_t.h"
#include "validate.h"

#include "checkpoint.h"
#include "runtime.h"
#include "slam.h"
#include "slam_objects.h"

enum { EXIT_BUS = 1, EXIT_USAGE = 2, EXIT_SETUP = 3 };

typedef struct {
    cdsr_runtime_t *rt;
    cdsr_slam_t *slam;
    int have_odom;
    cdsr_pose_t odom;
    int64_t map_period_us;
    int64_t last_map_utime;
    int map_sent;
    uint64_t sent_version;
    int64_t map_seq;               /* MAPs published */
    int64_t republish_us;          /* 0: never */
    int64_t last_map_wall_us;      /* when the last MAP went out (tick's clock) */
    int64_t scans, odom_mismatch, scan_errors;
    int64_t last_data_utime;       /* sim time of the newest scan or detections */
    int64_t last_data_wall_us;     /* when it arrived (monotonic, cdsr_runtime_run's clock) */
    int64_t idle_flush_us;
    int64_t data_seen, data_at_last_map; /* scans + detection frames folded in */
    cdsr_slam_segment_t *segs;     /* CDSR_MAP_MAX_SEGMENTS, for MAP */
    cdsr_slam_detection_t dets[CDSR_SLAM_MAX_DETECTIONS];
    cdsr_slam_checkpoint_t *ckpt;  /* --checkpoint: every input journalled, NULL without */
} state_t;

static void usage(FILE *f)
{
    fprintf(f,
            "usage: cdsr-slam [options]\n"
            "Line-feature SLAM: subscribes LASER, ODOMETRY, DETECTIONS; publishes POSE (every\n"
            "scan, the scan's utime) and MAP (line segments and placed objects, when changed).\n"
            "\n"
            "  --map-period MS     least sim time between two MAP messages (default 250)\n"
            "  --idle-flush MS     wall time without data after which unsent map changes\n"
            "                      are published (default 300)\n"
            "  --republish MS      while no data arrives, send the last map again every MS\n"
            "                      of wall time, for receivers across a lossy link (default 0:\n"
            "                      never)\n"
            "  --sensor X,Y,YAW    the laser's pose on the robot (default 0,0,0: the centre)\n"
            "  --set NAME=VALUE    a parameter of cdsr_slam_params_t by its field name\n"
            "                      (services/slam/slam.h), e.g. --set split_dist=0.05\n"
            "  --checkpoint FILE   journal every scan and detection into FILE, and first\n"
            "                      replay what FILE holds: restarted after a kill, the map\n"
            "                      is the one the killed process had (checkpoint.h)\n"
            "%s"
            "\n"
            "Exit status: 0 stopped by SIGINT/SIGTERM; 1 the bus failed; 2 bad options;\n"
            "3 the SLAM could not be set up.\n",
            cdsr_runtime_options_help());
}

static void publish_pose(state_t *s, int64_t utime)
{
    cdsr_pose2_t p = cdsr_slam_pose(s->slam);
    cdsr_pose_t m = {.utime = utime, .x = p.x, .y = p.y, .theta = p.theta};
    cdsr_slam_pose_cov(s->slam, m.cov);
    if (cdsr_pose_t_publish(cdsr_runtime_lcm(s->rt), "POSE", &m) == 0)
        cdsr_runtime_count_out(s->rt);
    else
        cdsr_runtime_error(s->rt, "publish POSE failed");
}

static void publish_map(state_t *s, int64_t utime)
{
    s->data_at_last_map = s->data_seen;
    int total = cdsr_slam_segments(s->slam, s->segs, CDSR_MAP_MAX_SEGMENTS);
    if (total > CDSR_MAP_MAX_SEGMENTS) {
        cdsr_runtime_error(s->rt, "MAP: %d segments, only the first %d sent", total, CDSR_MAP_MAX_SEGMENTS);
        total = CDSR_MAP_MAX_SEGMENTS;
    }
    const cdsr_slam_objects_t *objs = cdsr_slam_objects(s->slam);
    int nobj = objs->n < CDSR_MAP_MAX_OBJECTS ? objs->n : CDSR_MAP_MAX_OBJECTS;
    cdsr_map_msg_t m = {.utime = utime, .seq = s->map_seq + 1, .nsegments = total, .nobjects = nobj};
    m.segments = calloc((size_t)total + 1, sizeof *m.segments);
    m.objects = calloc((size_t)nobj + 1, sizeof *m.objects);
    /* One block for every footprint coordinate. */
    double *fp = calloc((size_t)nobj * 2 * CDSR_MAP_FOOTPRINT_MAX + 1, sizeof *fp);
    if (!m.segments || !m.objects || !fp) {
        cdsr_runtime_error(s->rt, "MAP: out of memory");
        goto done;
    }
    for (int i = 0; i < total; i++) {
        const cdsr_slam_segment_t *g = &s->segs[i];
        cdsr_map_segment_t *o = &m.segments[i];
        o->x0 = g->seg.a.x;
        o->y0 = g->seg.a.y;
        o->x1 = g->seg.b.x;
        o->y1 = g->seg.b.y;
        o->rho = g->rho;
        o->alpha = g->alpha;
        memcpy(o->cov, g->cov, sizeof o->cov);
        o->observations = g->observations;
    }
    for (int i = 0; i < nobj; i++) {
        const cdsr_slam_object_t *src = &objs->o[i];
        cdsr_map_object_msg_t *o = &m.objects[i];
        cdsr_pose2_t pose = cdsr_slam_object_pose(src);
        cdsr_polygon_t poly;
        cdsr_polygon_transform(&poly, &src->footprint, pose);
        o->id = src->rid;
        o->object_id = (char *)src->object_id;
        o->type = (char *)src->type;
        o->x = pose.x;
        o->y = pose.y;
        o->theta = pose.theta;
        o->nfootprint = poly.n;
        o->footprint_x = fp + (size_t)i * 2 * CDSR_MAP_FOOTPRINT_MAX;
        o->footprint_y = o->footprint_x + CDSR_MAP_FOOTPRINT_MAX;
        for (int k = 0; k < poly.n; k++) {
            o->footprint_x[k] = poly.v[k].x;
            o->footprint_y[k] = poly.v[k].y;
        }
        o->observations = src->count;
    }
    if (cdsr_map_msg_t_publish(cdsr_runtime_lcm(s->rt), "MAP", &m) == 0) {
        cdsr_runtime_count_out(s->rt);
        s->map_seq++;
        s->last_map_wall_us = 0; /* the next tick stamps it */
        s->map_sent = 1;
        s->last_map_utime = utime;
        s->sent_version = cdsr_slam_map_version(s->slam);
    } else {
        cdsr_runtime_error(s->rt, "publish MAP failed");
    }
done:
    free(m.segments);
    free(m.objects);
    free(fp);
}

static void maybe_publish_map(state_t *s, int64_t utime)
{
    if (s->map_sent && cdsr_slam_map_version(s->slam) == s->sent_version)
        return;
    if (s->map_sent && utime - s->last_map_utime < s->map_period_us && utime >= s->last_map_utime)
        return;
    publish_map(s, utime);
}

/* Flushes the unsent map once the data has stopped for idle_flush_us. */
static int tick(void *user, int64_t now_us)
{
    state_t *s = user;
    if (s->last_data_wall_us == 0) {
        s->last_data_wall_us = now_us;
        return 0;
    }
    /* Anything folded in since the last MAP counts here, however small: the
     * final map of a tour is what cdsr-qsr should describe. */
    if (s->data_seen == s->data_at_last_map) {
        if (s->map_sent && s->republish_us > 0) {
            if (s->last_map_wall_us == 0)
                s->last_map_wall_us = now_us;
            else if (now_us - s->last_map_wall_us >= s->republish_us && now_us - s->last_data_wall_us >= s->idle_flush_us)
                publish_map(s, s->last_map_utime);
        }
        return 0;
    }
    if (s->last_data_utime > 0 && now_us - s->last_data_wall_us >= s->idle_flush_us)
        publish_map(s, s->last_data_utime);
    return 0;
}

static void on_odometry(state_t *s, const cdsr_pose_t *m)
{
    s->odom = *m;
    s->have_odom = 1;
}

static void on_laser(state_t *s, const cdsr_laser_t *m)
{
    if (!s->have_odom) {
        /* Without odometry there is no motion model yet: skip, but still
         * acknowledge so that a paced simulator goes on. */
        cdsr_runtime_error(s->rt, "LASER at %lld before any ODOMETRY: skipped", (long long)m->utime);
        publish_pose(s, m->utime);
        return;
    }
    if (s->odom.utime != m->utime)
        s->odom_mismatch++;
    cdsr_slam_scan_t scan = {m->utime, m->nranges, m->ranges, m->rad0, m->radstep, m->range_max};
    char err[256];
    cdsr_pose2_t odom = {s->odom.x, s->odom.y, s->odom.theta};
    if (s->ckpt && cdsr_slam_checkpoint_scan(s->ckpt, &scan, odom, err, sizeof err) != 0)
        cdsr_runtime_error(s->rt, "checkpoint: %s", err);
    if (cdsr_slam_process(s->slam, &scan, odom, err, sizeof err) != 0) {
        s->scan_errors++;
        cdsr_runtime_error(s->rt, "LASER at %lld: %s", (long long)m->utime, err);
    } else {
        s->scans++;
        cdsr_slam_stats_t st = cdsr_slam_last_stats(s->slam);
        if (st.graph_applied)
            CDSR_INFO("pose graph: %d keyframes, %d loops; the map re-anchored on it, moved %.3f m at most "
                      "(optimised in %.2f ms CPU on its own thread; this scan waited %.2f ms for it)",
                      st.graph_keyframes, cdsr_slam_loops(s->slam), st.graph_moved_m, st.graph_cpu_ms,
                      st.graph_wait_ms);
    }
    s->data_seen++;
    s->last_data_utime = m->utime;
    s->last_data_wall_us = 0; /* the next tick stamps it with its clock */
    publish_pose(s, m->utime);
    maybe_publish_map(s, m->utime);
}

static void on_detections(state_t *s, const cdsr_detections_t *m)
{
    if (m->ndetections > CDSR_SLAM_MAX_DETECTIONS) {
        cdsr_runtime_invalid(s->rt, "DETECTIONS", "more detections than cdsr-slam takes");
        return;
    }
    for (int i = 0; i < m->ndetections; i++) {
        const cdsr_detection_t *d = &m->detections[i];
        cdsr_slam_detection_t *o = &s->dets[i];
        memset(o, 0, sizeof *o);
        o->id = d->id;
        snprintf(o->object_id, sizeof o->object_id, "%s", d->object_id);
        snprintf(o->type, sizeof o->type, "%s", d->type);
        o->pose = (cdsr_pose2_t){d->x, d->y, d->theta};
        int nf = d->nfootprint > CDSR_POLYGON_MAX ? CDSR_POLYGON_MAX : d->nfootprint;
        o->footprint.n = d->nfootprint;
        for (int k = 0; k < nf; k++)
            o->footprint.v[k] = (cdsr_vec2_t){d->footprint_x[k], d->footprint_y[k]};
        if (strlen(d->object_id) >= sizeof o->object_id || strlen(d->type) >= sizeof o->type) {
            cdsr_runtime_invalid(s->rt, "DETECTIONS", "a name is longer than CDSR_NAME_MAX");
            return;
        }
    }
    char err[256];
    if (s->ckpt && cdsr_slam_checkpoint_detections(s->ckpt, s->dets, m->ndetections, err, sizeof err) != 0)
        cdsr_runtime_error(s->rt, "checkpoint: %s", err);
    if (cdsr_slam_detections(s->slam, s->dets, m->ndetections, err, sizeof err) != 0) {
        cdsr_runtime_invalid(s->rt, "DETECTIONS", err);
        return;
    }
    s->data_seen++;
    if (m->utime > s->last_data_utime)
        s->last_data_utime = m->utime;
    s->last_data_wall_us = 0;
    maybe_publish_map(s, m->utime);
}

/* During the replay: the heartbeat goes on (a tour's journal takes tens of
 * seconds), and SIGINT/SIGTERM stop it. */
static int replay_progress(void *user, const cdsr_slam_checkpoint_stats_t *so_far)
{
    (void)so_far;
    state_t *s = user;
    cdsr_runtime_heartbeat(s->rt);
    return cdsr_runtime_stopping(s->rt);
}

/* Replays the checkpoint into the new SLAM; the rebuilt map goes out at the
 * first idle tick, like the last map of a tour. */
static int resume(state_t *s, const char *path)
{
    char err[1200];
    cdsr_slam_checkpoint_stats_t st;
    struct stat fs;
    if (stat(path, &fs) == 0 && fs.st_size > 0)
        CDSR_INFO("replaying checkpoint %s (%lld bytes)", path, (long long)fs.st_size);
    s->ckpt = cdsr_slam_checkpoint_open(path, s->slam, &st, replay_progress, s, err, sizeof err);
    if (!s->ckpt) {
        fprintf(stderr, "cdsr-slam: checkpoint %s\n", err);
        return -1;
    }
    if (st.scans + st.detection_frames > 0)
        CDSR_INFO("resumed from %s: %lld scans and %lld detection frames replayed (to utime %lld)%s", path,
                  (long long)st.scans, (long long)st.detection_frames, (long long)st.last_utime,
                  st.torn_bytes ? ", a torn last record cut off" : "");
    s->scans = st.scans;
    s->data_seen = st.scans + st.detection_frames;
    s->last_data_utime = st.last_utime;
    return 0;
}

CDSR_RUNTIME_HANDLER(handle_odometry, cdsr_pose_t, state_t, cdsr_validate_pose, on_odometry)
CDSR_RUNTIME_HANDLER(handle_laser, cdsr_laser_t, state_t, cdsr_validate_laser, on_laser)
CDSR_RUNTIME_HANDLER(handle_detections, cdsr_detections_t, state_t, cdsr_validate_detections, on_detections)

int main(int argc, char **argv)
{
    char err[512];
    cdsr_runtime_options_t opt;
    int rc = cdsr_runtime_main_start("cdsr-slam", &opt, &argc, argv, usage);
    if (rc >= 0)
        return rc;
    cdsr_slam_params_t params;
    cdsr_slam_params_default(&params);
    cdsr_pose2_t sensor = {0, 0, 0};
    double period_ms = 250, idle_flush_ms = 300, republish_ms = 0;
    const char *ckpt_path = NULL;
    for (int i = 1; i < argc; i++) {
        char name[64], *end;
        double v;
        if (!strcmp(argv[i], "--map-period") && i + 1 < argc) {
            errno = 0;
            period_ms = strtod(argv[++i], &end);
            if (errno || *end || !(period_ms >= 0) || !isfinite(period_ms)) {
                fprintf(stderr, "cdsr-slam: bad --map-period %s\n", argv[i]);
                return EXIT_USAGE;
            }
        } else if (!strcmp(argv[i], "--idle-flush") && i + 1 < argc) {
            errno = 0;
            idle_flush_ms = strtod(argv[++i], &end);
            if (errno || *end || !(idle_flush_ms > 0) || !isfinite(idle_flush_ms)) {
                fprintf(stderr, "cdsr-slam: bad --idle-flush %s (milliseconds, > 0)\n", argv[i]);
                return EXIT_USAGE;
            }
        } else if (!strcmp(argv[i], "--republish") && i + 1 < argc) {
            errno = 0;
            republish_ms = strtod(argv[++i], &end);
            if (errno || *end || !(republish_ms >= 0) || !isfinite(republish_ms)) {
                fprintf(stderr, "cdsr-slam: bad --republish %s (milliseconds, >= 0)\n", argv[i]);
                return EXIT_USAGE;
            }
        } else if (!strcmp(argv[i], "--sensor") && i + 1 < argc) {
            if (sscanf(argv[++i], "%lf,%lf,%lf", &sensor.x, &sensor.y, &sensor.theta) != 3 ||
                !isfinite(sensor.x) || !isfinite(sensor.y) || !isfinite(sensor.theta)) {
                fprintf(stderr, "cdsr-slam: bad --sensor %s (X,Y,YAW)\n", argv[i]);
                return EXIT_USAGE;
            }
        } else if (!strcmp(argv[i], "--checkpoint") && i + 1 < argc) {
            ckpt_path = argv[++i];
        } else if (!strcmp(argv[i], "--set") && i + 1 < argc) {
            if (sscanf(argv[++i], "%63[^=]=%lf", name, &v) != 2 || cdsr_slam_params_set(&params, name, v) != 0) {
                fprintf(stderr, "cdsr-slam: bad --set %s\n", argv[i]);
                return EXIT_USAGE;
            }
        } else {
            fprintf(stderr, "cdsr-slam: unknown argument %s\n", argv[i]);
            usage(stderr);
            return EXIT_USAGE;
        }
    }
    static state_t s;
    s.map_period_us = (int64_t)(period_ms * 1000.0);
    s.idle_flush_us = (int64_t)(idle_flush_ms * 1000.0);
    s.republish_us = (int64_t)(republish_ms * 1000.0);
    s.slam = cdsr_slam_new(&params, sensor, err, sizeof err);
    s.segs = malloc(sizeof *s.segs * CDSR_MAP_MAX_SEGMENTS);
    if (!s.slam || !s.segs) {
        fprintf(stderr, "cdsr-slam: %s\n", s.slam ? "out of memory" : err);
        return EXIT_SETUP;
    }
    s.rt = cdsr_runtime_create("cdsr-slam", &opt, err, sizeof err);
    if (!s.rt) {
        fprintf(stderr, "cdsr-slam: %s\n", err);
        return EXIT_BUS;
    }
    /* Subscribed before the replay: what arrives meanwhile waits in LCM's
     * queue and is folded in after the journal, in order. */
    cdsr_runtime_subscribe(s.rt, "ODOMETRY", handle_odometry, &s);
    cdsr_runtime_subscribe(s.rt, "LASER", handle_laser, &s);
    cdsr_runtime_subscribe(s.rt, "DETECTIONS", handle_detections, &s);
    if (ckpt_path && resume(&s, ckpt_path) != 0) {
        int stopped = cdsr_runtime_stopping(s.rt);
        cdsr_runtime_destroy(s.rt);
        cdsr_slam_free(s.slam);
        free(s.segs);
        return stopped ? 0 : EXIT_SETUP;
    }
    CDSR_INFO("running: map period %.0f ms sim time, sensor (%g, %g, %g)", period_ms, sensor.x, sensor.y,
              sensor.theta);
    rc = cdsr_runtime_run(s.rt, tick, &s, 50);
    CDSR_INFO("stopped: %lld scans, %lld failed, %lld without odometry of the same utime, %d landmarks",
              (long long)s.scans, (long long)s.scan_errors, (long long)s.odom_mismatch,
              cdsr_slam_nlandmarks(s.slam));
    cdsr_runtime_destroy(s.rt);
    cdsr_slam_checkpoint_close(s.ckpt);
    cdsr_slam_free(s.slam);
    free(s.segs);
    return rc == 0 ? 0 : EXIT_BUS;
}
