/* cdsr-slam-eval: the accuracy of a SLAM run on a simulated tour (accuracy.h),
 * either from an lcm-logger log of a live cdsr-sim + cdsr-slam run or from a
 * run of the same libraries in this process (--run), which takes seconds
 * and so serves for tuning the parameters. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <lcm/eventlog.h>

#include "cdsr_detections_t.h"
#include "cdsr_map_msg_t.h"
#include "cdsr_pose_t.h"
#include "cdsr_sim_truth_t.h"
#include "cdsr_wire_schema.h"

#include "map.h"
#include "map_msg.h"
#include "services/slam/accuracy.h"
#include "services/slam/scans_file.h"
#include "services/slam/slam.h"
#include "source.h"
#include "world.h"

#define MAX_POSES 2000000

typedef struct {
    int64_t utime;
    cdsr_pose2_t p;
} stamped_t;

typedef struct {
    int n, cap;
    stamped_t *v;
} track_t;

static int track_push(track_t *t, int64_t utime, cdsr_pose2_t p)
{
    if (t->n >= t->cap) {
        if (t->cap >= MAX_POSES) return -1;
        int cap = t->cap ? 2 * t->cap : 4096;
        stamped_t *v = realloc(t->v, sizeof *v * (size_t)cap);
        if (!v) return -1;
        t->v = v;
        t->cap = cap;
    }
    t->v[t->n++] = (stamped_t){utime, p};
    return 0;
}

/* The entry of t with this utime (t is in utime order), or NULL. */
static const stamped_t *track_at(const track_t *t, int64_t utime)
{
    int lo = 0, hi = t->n - 1;
    while (lo <= hi) {
        int mid = (lo + hi) / 2;
        if (t->v[mid].utime == utime) return &t->v[mid];
        if (t->v[mid].utime < utime)
            lo = mid + 1;
        else
            hi = mid - 1;
    }
    return NULL;
}

/* The three tracks of one run (estimate may hold instants truth lacks),
 * and which of the world's objects the recogniser reported. */
typedef struct {
    track_t truth, odom, estimate;
    int failed;              /* a track outgrew MAX_POSES or memory */
    const cdsr_world_t *world;
    unsigned char seen[CDSR_WORLD_MAX_OBJECTS];
    FILE *scans_out, *gt_out; /* --write-scans: the run as a dataset, or NULL */
} run_tracks_t;

static void mark_seen(run_tracks_t *r, const char *object_id)
{
    for (int k = 0; k < r->world->nobjects; k++)
        if (!strcmp(r->world->objects[k].id, object_id)) r->seen[k] = 1;
}

static int count_seen(const run_tracks_t *r)
{
    int n = 0;
    for (int k = 0; k < r->world->nobjects; k++) n += r->seen[k];
    return n;
}

static void tracks_free(run_tracks_t *r)
{
    free(r->truth.v);
    free(r->odom.v);
    free(r->estimate.v);
}

static void usage(FILE *f)
{
    fprintf(f, "usage: cdsr-slam-eval LOG --world FILE [--print-map]\n"
               "       cdsr-slam-eval --run --world FILE [--seed N] [--set NAME=VALUE]... [--print-map]\n"
               "                      [--laser-sigma M] [--laser-dropout P] [--odom-noise K]\n"
               "                      [--write-scans PREFIX]\n"
               "LOG: an lcm-logger log of a cdsr-sim + cdsr-slam run of FILE's tour.\n"
               "--run: instead, run the simulator and SLAM libraries over the tour in this\n"
               "  process (seed N, default 1; --set a cdsr_slam_params_t field by name,\n"
               "  services/slam/slam.h) and measure that run. A noisier room: --laser-sigma M\n"
               "  (range sd), --laser-dropout P, --odom-noise K (the four odometry noise terms\n"
               "  times K); cdsr-sim's defaults otherwise. --write-scans PREFIX: also write the\n"
               "  run's scans and odometry to PREFIX.scans.txt and the true poses to\n"
               "  PREFIX.gt.txt, in ../shared/datasets' format (for cdsr-slam-replay and\n"
               "  tools/mrpt/icp-slam-compare.sh).\n"
               "Prints name value unit lines: ATE (RMSE after a best-fit rigid 2D alignment,\n"
               "and without alignment) of the SLAM pose and of odometry against the truth,\n"
               "the distance of each segment end of the last map (moved by the trajectory's\n"
               "alignment) to the nearest true wall or object side (RMS, max), and the\n"
               "object position error (RMS, max) over the objects found by name, and how\n"
               "many objects the recogniser reported (DETECTIONS).\n"
               "--print-map: also each segment end and its error, and each object missing\n"
               "  from the map, as '# ' lines.\n"
               "Exit: 0 done, 1 the log or world could not be read, the run failed or no\n"
               "poses were found, 2 usage.\n");
}

/* Reads the log's SIM_TRUTH, POSE, DETECTIONS and last MAP (*have_map 0
 * when it has none). Returns 0, or -1 with a message on stderr. */
static int tracks_from_log(const char *path, run_tracks_t *r, cdsr_map_t *map, int *have_map)
{
    lcm_eventlog_t *log = lcm_eventlog_create(path, "r");
    if (!log) {
        fprintf(stderr, "cdsr-slam-eval: cannot read %s\n", path);
        return -1;
    }
    cdsr_map_msg_t last;
    int have_last = 0;
    /* A log holds whatever was on the bus: each message is checked before
     * it is decoded (lib/wire.h); one that fails is skipped. */
    char why[CDSR_WIRE_WHY_MAX];
    for (lcm_eventlog_event_t *ev; (ev = lcm_eventlog_read_next_event(log));) {
        if (!strcmp(ev->channel, "SIM_TRUTH")) {
            cdsr_sim_truth_t m;
            if (cdsr_wire_decode(&cdsr_wire_cdsr_sim_truth_t, ev->data, (size_t)ev->datalen, &m, why, sizeof why) == 0) {
                r->failed |= track_push(&r->truth, m.utime, (cdsr_pose2_t){m.x, m.y, m.theta});
                r->failed |= track_push(&r->odom, m.utime, (cdsr_pose2_t){m.odom_x, m.odom_y, m.odom_theta});
                cdsr_wire_cleanup(&cdsr_wire_cdsr_sim_truth_t, &m);
            }
        } else if (!strcmp(ev->channel, "POSE")) {
            cdsr_pose_t m;
            if (cdsr_wire_decode(&cdsr_wire_cdsr_pose_t, ev->data, (size_t)ev->datalen, &m, why, sizeof why) == 0) {
                r->failed |= track_push(&r->estimate, m.utime, (cdsr_pose2_t){m.x, m.y, m.theta});
                cdsr_wire_cleanup(&cdsr_wire_cdsr_pose_t, &m);
            }
        } else if (!strcmp(ev->channel, "DETECTIONS")) {
            cdsr_detections_t m;
            if (cdsr_wire_decode(&cdsr_wire_cdsr_detections_t, ev->data, (size_t)ev->datalen, &m, why, sizeof why) == 0) {
                for (int i = 0; i < m.ndetections; i++)
                    if (m.detections[i].object_id) mark_seen(r, m.detections[i].object_id);
                cdsr_wire_cleanup(&cdsr_wire_cdsr_detections_t, &m);
            }
        } else if (!strcmp(ev->channel, "MAP")) {
            if (have_last) cdsr_wire_cleanup(&cdsr_wire_cdsr_map_msg_t, &last);
            have_last = cdsr_wire_decode(&cdsr_wire_cdsr_map_msg_t, ev->data, (size_t)ev->datalen, &last, why, sizeof why) == 0;
        }
        lcm_eventlog_free_event(ev);
    }
    lcm_eventlog_destroy(log);
    *have_map = 0;
    if (have_last) {
        if (cdsr_map_from_msg(&last, map, why, sizeof why) != 0) {
            fprintf(stderr, "cdsr-slam-eval: %s: the last MAP: %s\n", path, why);
            cdsr_wire_cleanup(&cdsr_wire_cdsr_map_msg_t, &last);
            return -1;
        }
        *have_map = 1;
        cdsr_wire_cleanup(&cdsr_wire_cdsr_map_msg_t, &last);
    }
    return 0;
}

static void on_frame(void *user, int64_t utime, cdsr_pose2_t truth, cdsr_pose2_t odom, cdsr_pose2_t estimate,
                     const cdsr_slam_detection_t *d, int nd)
{
    run_tracks_t *r = user;
    for (int i = 0; i < nd; i++) mark_seen(r, d[i].object_id);
    r->failed |= track_push(&r->truth, utime, truth);
    r->failed |= track_push(&r->odom, utime, odom);
    r->failed |= track_push(&r->estimate, utime, estimate);
}

static void on_scan(void *user, const cdsr_slam_scan_t *scan, cdsr_pose2_t odom, cdsr_pose2_t truth)
{
    run_tracks_t *r = user;
    cdsr_slam_scans_write_scan(r->scans_out, scan->utime, odom, scan);
    fprintf(r->gt_out, "%lld %.6f %.6f %.6f\n", (long long)scan->utime, truth.x, truth.y, truth.theta);
}

static int tracks_from_run(const cdsr_world_t *world, uint64_t seed, const cdsr_slam_params_t *params,
                           const double sim_noise[3], run_tracks_t *r, cdsr_map_t *map)
{
    cdsr_eval_pipeline_options_t o;
    cdsr_eval_pipeline_options_default(&o);
    o.seed = seed;
    o.laser_sigma = sim_noise[0];
    o.laser_dropout = sim_noise[1];
    o.odom_noise = sim_noise[2];
    o.slam_params = params;
    o.on_frame = on_frame;
    o.on_scan = r->scans_out ? on_scan : NULL;
    o.user = r;
    char err[512];
    if (cdsr_eval_pipeline_map(world, &o, map, NULL, err, sizeof err) != 0) {
        fprintf(stderr, "cdsr-slam-eval: %s\n", err);
        return -1;
    }
    return 0;
}

int main(int argc, char **argv)
{
    const char *log_path = NULL, *world_path = NULL, *write_prefix = NULL;
    int print_map = 0, run = 0;
    unsigned long long seed = 1;
    double sim_noise[3] = {-1, -1, -1}; /* --laser-sigma, --laser-dropout, --odom-noise */
    cdsr_slam_params_t params;
    cdsr_slam_params_default(&params);
    for (int i = 1; i < argc; i++) {
        char name[64];
        double v;
        if (!strcmp(argv[i], "--help")) {
            usage(stdout);
            return 0;
        } else if (!strcmp(argv[i], "--print-map")) {
            print_map = 1;
        } else if (!strcmp(argv[i], "--run")) {
            run = 1;
        } else if (!strcmp(argv[i], "--write-scans") && i + 1 < argc) {
            write_prefix = argv[++i];
        } else if (!strcmp(argv[i], "--world") && i + 1 < argc) {
            world_path = argv[++i];
        } else if (!strcmp(argv[i], "--seed") && i + 1 < argc) {
            if (sscanf(argv[++i], "%llu", &seed) != 1) {
                fprintf(stderr, "cdsr-slam-eval: bad --seed %s\n", argv[i]);
                return 2;
            }
        } else if ((!strcmp(argv[i], "--laser-sigma") || !strcmp(argv[i], "--laser-dropout") ||
                    !strcmp(argv[i], "--odom-noise")) && i + 1 < argc) {
            int k = argv[i][2] == 'o' ? 2 : argv[i][8] == 'd' ? 1 : 0;
            char *end;
            sim_noise[k] = strtod(argv[i + 1], &end);
            if (*end || !(sim_noise[k] >= 0) || (k == 1 && sim_noise[k] > 1)) {
                fprintf(stderr, "cdsr-slam-eval: bad %s %s\n", argv[i], argv[i + 1]);
                return 2;
            }
            i++;
        } else if (!strcmp(argv[i], "--set") && i + 1 < argc) {
            if (sscanf(argv[++i], "%63[^=]=%lf", name, &v) != 2 || cdsr_slam_params_set(&params, name, v) != 0) {
                fprintf(stderr, "cdsr-slam-eval: bad --set %s (an unknown name or a bad value)\n", argv[i]);
                return 2;
            }
        } else if (argv[i][0] != '-' && !log_path) {
            log_path = argv[i];
        } else {
            usage(stderr);
            return 2;
        }
    }
    if (!world_path || (run ? log_path != NULL : log_path == NULL) || (write_prefix && !run)) {
        usage(stderr);
        return 2;
    }
    char err[CDSR_WORLD_ERROR_MAX];
    cdsr_world_t *world = NULL;
    if (cdsr_world_load(world_path, &world, err) != CDSR_WORLD_OK) {
        fprintf(stderr, "cdsr-slam-eval: %s\n", err);
        return 1;
    }
    cdsr_map_t *truth_map = cdsr_map_new(), *map = cdsr_map_new();
    run_tracks_t r = {.world = world};
    cdsr_pose2_t *e = NULL, *g = NULL, *o = NULL;
    int have_map = 1, rc = 1;
    if (!truth_map || !map || cdsr_map_from_world(truth_map, world) != 0) {
        fprintf(stderr, "cdsr-slam-eval: %s exceeds a map bound, or out of memory\n", world_path);
        goto done;
    }
    if (write_prefix) {
        char path[2][4096];
        if ((size_t)snprintf(path[0], sizeof path[0], "%s.scans.txt", write_prefix) >= sizeof path[0]) {
            fprintf(stderr, "cdsr-slam-eval: --write-scans %s: longer than %zu characters\n", write_prefix,
                    sizeof path[0] - 16);
            goto done;
        }
        snprintf(path[1], sizeof path[1], "%s.gt.txt", write_prefix);
        r.scans_out = fopen(path[0], "w");
        r.gt_out = fopen(path[1], "w");
        if (!r.scans_out || !r.gt_out) {
            fprintf(stderr, "cdsr-slam-eval: %s: cannot write\n", path[r.scans_out ? 1 : 0]);
            goto done;
        }
        fprintf(r.scans_out, "# cdsr-slam-eval --run --world %s --seed %llu (laser sigma %g, dropout %g, odometry noise x%g; <0: the default)\n",
                world_path, seed, sim_noise[0], sim_noise[1], sim_noise[2]);
        cdsr_slam_scans_write_header(r.scans_out, (cdsr_pose2_t){0, 0, 0});
        fprintf(r.gt_out, "# utime_us x y theta: the true pose of each scan of %s.scans.txt\n", write_prefix);
    }
    if (run ? tracks_from_run(world, seed, &params, sim_noise, &r, map) : tracks_from_log(log_path, &r, map, &have_map))
        goto done;
    if (r.scans_out && (ferror(r.scans_out) | ferror(r.gt_out))) {
        fprintf(stderr, "cdsr-slam-eval: %s.*.txt: write failed\n", write_prefix);
        goto done;
    }
    if (r.failed) {
        fprintf(stderr, "cdsr-slam-eval: more than %d poses, or out of memory\n", MAX_POSES);
        goto done;
    }
    /* Pair every estimate with the truth and odometry of its utime. */
    e = malloc(sizeof *e * (size_t)(r.estimate.n + 1));
    g = malloc(sizeof *g * (size_t)(r.estimate.n + 1));
    o = malloc(sizeof *o * (size_t)(r.estimate.n + 1));
    if (!e || !g || !o) {
        fprintf(stderr, "cdsr-slam-eval: out of memory\n");
        goto done;
    }
    int n = 0;
    for (int i = 0; i < r.estimate.n; i++) {
        const stamped_t *t = track_at(&r.truth, r.estimate.v[i].utime), *q = track_at(&r.odom, r.estimate.v[i].utime);
        if (!t || !q) continue;
        e[n] = r.estimate.v[i].p;
        g[n] = t->p;
        o[n] = q->p;
        n++;
    }
    if (n == 0) {
        fprintf(stderr, "cdsr-slam-eval: %s: no POSE with a SIM_TRUTH of the same utime\n", run ? world_path : log_path);
        goto done;
    }
    cdsr_slam_accuracy_t acc;
    cdsr_slam_accuracy(e, g, o, n, have_map ? map : NULL, truth_map, print_map ? stdout : NULL, &acc);
    acc.seen_objects = count_seen(&r);
    cdsr_slam_accuracy_print(stdout, &acc, have_map);
    rc = 0;
done:
    if (r.scans_out && fclose(r.scans_out) != 0)
        rc = 1;
    if (r.gt_out && fclose(r.gt_out) != 0)
        rc = 1;
    free(e);
    free(g);
    free(o);
    tracks_free(&r);
    cdsr_map_free(map);
    cdsr_map_free(truth_map);
    cdsr_world_free(world);
    return rc;
}
