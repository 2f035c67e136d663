/* cdsr-slam-eval: the accuracy of a SLAM run on a simulated tour, from an
 * lcm-logger log of it: the trajectory error of POSE and of ODOMETRY against
 * SIM_TRUTH, the error of the last MAP's segment endpoints against the
 * world's true walls and object sides, and its object position error. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <lcm/eventlog.h>

#include "cdsr_map_msg_t.h"
#include "cdsr_pose_t.h"
#include "cdsr_sim_truth_t.h"

#include "map.h"
#include "scans_file.h"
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

static int push(track_t *t, int64_t utime, cdsr_pose2_t p)
{
    if (t->n >= t->cap) {
        if (t->cap >= MAX_POSES)
            return -1;
        int cap = t->cap ? 2 * t->cap : 4096;
        stamped_t *v = realloc(t->v, sizeof *v * (size_t)cap);
        if (!v)
            return -1;
        t->v = v;
        t->cap = cap;
    }
    t->v[t->n++] = (stamped_t){utime, p};
    return 0;
}

/* The entry of t with this utime (t is in utime order), or NULL. */
static const stamped_t *at(const track_t *t, int64_t utime)
{
    int lo = 0, hi = t->n - 1;
    while (lo <= hi) {
        int mid = (lo + hi) / 2;
        if (t->v[mid].utime == utime)
            return &t->v[mid];
        if (t->v[mid].utime < utime)
            lo = mid + 1;
        else
            hi = mid - 1;
    }
    return NULL;
}

static void usage(FILE *f)
{
    fprintf(f, "usage: cdsr-slam-eval LOG --world FILE [--print-map]\n"
               "LOG: an lcm-logger log of a cdsr-sim + cdsr-slam run of FILE's tour.\n"
               "Prints name value unit lines: ATE (RMSE after a best-fit rigid 2D alignment,\n"
               "and without alignment) of POSE and of ODOMETRY against SIM_TRUTH, the\n"
               "distance of each segment end of the last MAP (moved by the trajectory's alignment) to the nearest true wall or\n"
               "object side (RMS, max), and the object position error (RMS, max) by name.\n"
               "--print-map: also each segment end and its error, as '# ' lines.\n"
               "Exit: 0 done, 1 the log or world could not be read or holds no poses, 2 usage.\n");
}

static double raw_rmse(const cdsr_pose2_t *a, const cdsr_pose2_t *b, int n)
{
    double s = 0;
    for (int i = 0; i < n; i++)
        s += (a[i].x - b[i].x) * (a[i].x - b[i].x) + (a[i].y - b[i].y) * (a[i].y - b[i].y);
    return sqrt(s / n);
}

int main(int argc, char **argv)
{
    const char *log_path = NULL, *world_path = NULL;
    int print_map = 0;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--help")) {
            usage(stdout);
            return 0;
        } else if (!strcmp(argv[i], "--print-map")) {
            print_map = 1;
        } else if (!strcmp(argv[i], "--world") && i + 1 < argc) {
            world_path = argv[++i];
        } else if (argv[i][0] != '-' && !log_path) {
            log_path = argv[i];
        } else {
            usage(stderr);
            return 2;
        }
    }
    if (!log_path || !world_path) {
        usage(stderr);
        return 2;
    }
    char err[CDSR_WORLD_ERROR_MAX];
    cdsr_world_t *world = NULL;
    if (cdsr_world_load(world_path, &world, err) != CDSR_WORLD_OK) {
        fprintf(stderr, "cdsr-slam-eval: %s\n", err);
        return 1;
    }
    cdsr_map_t *truth_map = cdsr_map_new();
    if (!truth_map || cdsr_map_from_world(truth_map, world) != 0) {
        fprintf(stderr, "cdsr-slam-eval: %s exceeds a map bound\n", world_path);
        return 1;
    }
    lcm_eventlog_t *log = lcm_eventlog_create(log_path, "r");
    if (!log) {
        fprintf(stderr, "cdsr-slam-eval: cannot read %s\n", log_path);
        return 1;
    }
    track_t truth = {0}, odom = {0}, pose = {0};
    cdsr_map_msg_t last_map;
    int have_map = 0;
    for (lcm_eventlog_event_t *ev; (ev = lcm_eventlog_read_next_event(log));) {
        if (!strcmp(ev->channel, "SIM_TRUTH")) {
            cdsr_sim_truth_t m;
            if (cdsr_sim_truth_t_decode(ev->data, 0, ev->datalen, &m) >= 0) {
                push(&truth, m.utime, (cdsr_pose2_t){m.x, m.y, m.theta});
                push(&odom, m.utime, (cdsr_pose2_t){m.odom_x, m.odom_y, m.odom_theta});
                cdsr_sim_truth_t_decode_cleanup(&m);
            }
        } else if (!strcmp(ev->channel, "POSE")) {
            cdsr_pose_t m;
            if (cdsr_pose_t_decode(ev->data, 0, ev->datalen, &m) >= 0) {
                push(&pose, m.utime, (cdsr_pose2_t){m.x, m.y, m.theta});
                cdsr_pose_t_decode_cleanup(&m);
            }
        } else if (!strcmp(ev->channel, "MAP")) {
            if (have_map)
                cdsr_map_msg_t_decode_cleanup(&last_map);
            have_map = cdsr_map_msg_t_decode(ev->data, 0, ev->datalen, &last_map) >= 0;
        }
        lcm_eventlog_free_event(ev);
    }
    lcm_eventlog_destroy(log);

    /* Pair every POSE with the truth and odometry of its utime. */
    cdsr_pose2_t *e = malloc(sizeof *e * (size_t)(pose.n + 1)), *g = malloc(sizeof *g * (size_t)(pose.n + 1)),
                 *o = malloc(sizeof *o * (size_t)(pose.n + 1));
    int n = 0;
    for (int i = 0; e && g && o && i < pose.n; i++) {
        const stamped_t *t = at(&truth, pose.v[i].utime), *q = at(&odom, pose.v[i].utime);
        if (!t || !q)
            continue;
        e[n] = pose.v[i].p;
        g[n] = t->p;
        o[n] = q->p;
        n++;
    }
    if (n == 0) {
        fprintf(stderr, "cdsr-slam-eval: %s: no POSE with a SIM_TRUTH of the same utime\n", log_path);
        return 1;
    }
    double m, a;
    printf("slam_eval_poses %d poses\n", n);
    cdsr_slam_ate(e, g, n, &m, &a);
    printf("slam_eval_ate_m %.4f m\nslam_eval_ate_deg %.3f deg\n", m, a * 180 / M_PI);
    printf("slam_eval_error_unaligned_m %.4f m\n", raw_rmse(e, g, n));
    cdsr_slam_ate(o, g, n, &m, &a);
    printf("odometry_eval_ate_m %.4f m\nodometry_eval_ate_deg %.3f deg\n", m, a * 180 / M_PI);
    printf("odometry_eval_error_unaligned_m %.4f m\n", raw_rmse(o, g, n));
    cdsr_pose2_t T;
    cdsr_slam_align(e, g, n, &T);
    if (have_map) {
        /* The map in the world frame by the trajectory's alignment. */
        double s2 = 0, mx = 0;
        int k = 0;
        for (int i = 0; i < last_map.nsegments; i++) {
            const cdsr_map_segment_t *sg = &last_map.segments[i];
            cdsr_vec2_t ends[2] = {cdsr_pose2_to_world(T, (cdsr_vec2_t){sg->x0, sg->y0}),
                                   cdsr_pose2_to_world(T, (cdsr_vec2_t){sg->x1, sg->y1})};
            for (int j = 0; j < 2; j++) {
                double best = INFINITY;
                for (int w = 0; w < truth_map->nsegments; w++) {
                    double d = cdsr_point_segment_dist(ends[j], truth_map->segments[w].a, truth_map->segments[w].b);
                    best = d < best ? d : best;
                }
                if (print_map)
                    printf("# segment %d end %d (%.3f, %.3f) off %.3f m, %d observations\n", i, j, ends[j].x,
                           ends[j].y, best, sg->observations);
                s2 += best * best;
                mx = best > mx ? best : mx;
                k++;
            }
        }
        printf("slam_eval_map_segments %d segments\n", last_map.nsegments);
        printf("slam_eval_map_endpoint_rms_m %.4f m\nslam_eval_map_endpoint_max_m %.4f m\n", k ? sqrt(s2 / k) : 0.0,
               mx);
        s2 = 0;
        mx = 0;
        k = 0;
        for (int i = 0; i < last_map.nobjects; i++) {
            const cdsr_map_object_msg_t *ob = &last_map.objects[i];
            for (int w = 0; w < truth_map->nobjects; w++)
                if (!strcmp(truth_map->objects[w].id, ob->object_id)) {
                    cdsr_vec2_t p = cdsr_pose2_to_world(T, (cdsr_vec2_t){ob->x, ob->y});
                    double d = hypot(p.x - truth_map->objects[w].pose.x, p.y - truth_map->objects[w].pose.y);
                    s2 += d * d;
                    mx = d > mx ? d : mx;
                    k++;
                    break;
                }
        }
        printf("slam_eval_objects %d of %d\n", last_map.nobjects, truth_map->nobjects);
        printf("slam_eval_object_rms_m %.4f m\nslam_eval_object_max_m %.4f m\n", k ? sqrt(s2 / k) : 0.0, mx);
        cdsr_map_msg_t_decode_cleanup(&last_map);
    } else {
        printf("slam_eval_map_segments 0 segments\n");
    }
    free(e);
    free(g);
    free(o);
    free(truth.v);
    free(odom.v);
    free(pose.v);
    cdsr_map_free(truth_map);
    cdsr_world_free(world);
    return 0;
}
