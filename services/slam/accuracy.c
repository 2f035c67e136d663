#include "accuracy.h"

#include <math.h>
#include <string.h>

#include "scans_file.h"

static double raw_rmse(const cdsr_pose2_t *a, const cdsr_pose2_t *b, int n)
{
    double s = 0;
    for (int i = 0; i < n; i++) s += (a[i].x - b[i].x) * (a[i].x - b[i].x) + (a[i].y - b[i].y) * (a[i].y - b[i].y);
    return sqrt(s / n);
}

static double nearest_true_side(cdsr_vec2_t p, const cdsr_map_t *truth)
{
    double best = INFINITY;
    for (int w = 0; w < truth->nsegments; w++) {
        double d = cdsr_point_segment_dist(p, truth->segments[w].a, truth->segments[w].b);
        best = d < best ? d : best;
    }
    return best;
}

static void endpoint_error(const cdsr_map_t *map, const cdsr_map_t *truth, cdsr_pose2_t T, FILE *log,
                           cdsr_slam_accuracy_t *out)
{
    double s2 = 0, mx = 0;
    int k = 0;
    for (int i = 0; i < map->nsegments; i++) {
        cdsr_vec2_t ends[2] = {cdsr_pose2_to_world(T, map->segments[i].a), cdsr_pose2_to_world(T, map->segments[i].b)};
        for (int j = 0; j < 2; j++) {
            double d = nearest_true_side(ends[j], truth);
            if (log) fprintf(log, "# segment %d end %d (%.3f, %.3f) off %.3f m\n", i, j, ends[j].x, ends[j].y, d);
            s2 += d * d;
            mx = d > mx ? d : mx;
            k++;
        }
    }
    out->segments = map->nsegments;
    out->endpoint_rms_m = k ? sqrt(s2 / k) : 0.0;
    out->endpoint_max_m = mx;
}

static void object_error(const cdsr_map_t *map, const cdsr_map_t *truth, cdsr_pose2_t T, FILE *log,
                         cdsr_slam_accuracy_t *out)
{
    for (int w = 0; log && w < truth->nobjects; w++) {
        int found = 0;
        for (int i = 0; i < map->nobjects && !found; i++) found = !strcmp(truth->objects[w].id, map->objects[i].id);
        if (!found) fprintf(log, "# object %s not in the map\n", truth->objects[w].id);
    }
    double s2 = 0, mx = 0;
    int k = 0;
    for (int i = 0; i < map->nobjects; i++) {
        const cdsr_map_object_t *ob = &map->objects[i];
        for (int w = 0; w < truth->nobjects; w++) {
            if (strcmp(truth->objects[w].id, ob->id) != 0) continue;
            cdsr_vec2_t p = cdsr_pose2_to_world(T, (cdsr_vec2_t){ob->pose.x, ob->pose.y});
            double d = hypot(p.x - truth->objects[w].pose.x, p.y - truth->objects[w].pose.y);
            s2 += d * d;
            mx = d > mx ? d : mx;
            k++;
            break;
        }
    }
    out->objects = map->nobjects;
    out->true_objects = truth->nobjects;
    out->object_rms_m = k ? sqrt(s2 / k) : 0.0;
    out->object_max_m = mx;
}

int cdsr_slam_accuracy(const cdsr_pose2_t *est, const cdsr_pose2_t *truth, const cdsr_pose2_t *odom, int n,
                       const cdsr_map_t *map, const cdsr_map_t *truth_map, FILE *segment_log,
                       cdsr_slam_accuracy_t *out)
{
    memset(out, 0, sizeof *out);
    out->seen_objects = -1;
    if (n < 1) return -1;
    out->poses = n;
    cdsr_slam_ate(est, truth, n, &out->ate_m, &out->ate_rad);
    out->unaligned_m = raw_rmse(est, truth, n);
    cdsr_slam_ate(odom, truth, n, &out->odom_ate_m, &out->odom_ate_rad);
    out->odom_unaligned_m = raw_rmse(odom, truth, n);
    if (map) {
        cdsr_pose2_t T;
        cdsr_slam_align(est, truth, n, &T);
        endpoint_error(map, truth_map, T, segment_log, out);
        object_error(map, truth_map, T, segment_log, out);
    }
    return 0;
}

void cdsr_slam_accuracy_print(FILE *f, const cdsr_slam_accuracy_t *a, int with_map)
{
    fprintf(f, "slam_eval_poses %d poses\n", a->poses);
    fprintf(f, "slam_eval_ate_m %.4f m\nslam_eval_ate_deg %.3f deg\n", a->ate_m, a->ate_rad * 180 / M_PI);
    fprintf(f, "slam_eval_error_unaligned_m %.4f m\n", a->unaligned_m);
    fprintf(f, "odometry_eval_ate_m %.4f m\nodometry_eval_ate_deg %.3f deg\n", a->odom_ate_m,
            a->odom_ate_rad * 180 / M_PI);
    fprintf(f, "odometry_eval_error_unaligned_m %.4f m\n", a->odom_unaligned_m);
    if (!with_map) {
        fprintf(f, "slam_eval_map_segments 0 segments\n");
        return;
    }
    fprintf(f, "slam_eval_map_segments %d segments\n", a->segments);
    fprintf(f, "slam_eval_map_endpoint_rms_m %.4f m\nslam_eval_map_endpoint_max_m %.4f m\n", a->endpoint_rms_m,
            a->endpoint_max_m);
    fprintf(f, "slam_eval_objects %d of %d\n", a->objects, a->true_objects);
    if (a->seen_objects >= 0) fprintf(f, "slam_eval_objects_detected %d of %d\n", a->seen_objects, a->true_objects);
    fprintf(f, "slam_eval_object_rms_m %.4f m\nslam_eval_object_max_m %.4f m\n", a->object_rms_m, a->object_max_m);
}
