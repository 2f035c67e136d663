/* The three sensors: laser, odometry, recogniser. */
#include <math.h>
#include <string.h>

#include "sim_internal.h"

void cdsr_sim_scan(cdsr_sim_t *sim, cdsr_pose2_t pose, float *ranges)
{
    const cdsr_sim_options_t *o = &sim->opt;
    int n = o->laser_beams;
    /* Rotate the robot-frame beam table into the room frame in place of a
     * sin/cos per beam. */
    double *dirs = sim->fan_dirs;
    double c = cos(pose.theta), s = sin(pose.theta);
    for (int i = 0; i < n; i++) {
        double bx = sim->beam_dirs[2 * i], by = sim->beam_dirs[2 * i + 1];
        dirs[2 * i] = c * bx - s * by;
        dirs[2 * i + 1] = s * bx + c * by;
    }
    float rmax = (float)o->laser_range_max;
    cdsr_b2_fan(sim->b2, pose.x, pose.y, dirs, n, o->laser_range_max, ranges);
    /* Noise after the casts. Every beam draws one normal whatever it hit,
     * so one beam's outcome never shifts another's noise; dropouts come from
     * their own stream as gaps between dropped beams, running on across
     * scans, one draw per dropout. */
    for (int i = 0; i < n; i++) {
        double g = cdsr_rng_normal(&sim->rng_laser);
        bool drop = sim->next_dropout == 0;
        if (drop)
            sim->next_dropout = cdsr_rng_geometric(&sim->rng_drop, o->laser_dropout);
        else if (sim->next_dropout != INT64_MAX)
            sim->next_dropout--;
        float r = ranges[i];
        if (r >= rmax || drop) {
            ranges[i] = rmax;
            continue;
        }
        double noisy = r + g * (o->laser_sigma + o->laser_sigma_per_m * r);
        /* A real return must stay a return: keep it below range_max. */
        if (noisy < 0.0)
            noisy = 0.0;
        if (noisy > rmax * 0.9999)
            noisy = rmax * 0.9999;
        ranges[i] = (float)noisy;
    }
}

double cdsr_sim_ray(const cdsr_sim_t *sim, double x, double y, double a)
{
    double R = sim->opt.laser_range_max, f;
    cdsr_b2_raycast(sim->b2, x, y, x + R * cos(a), y + R * sin(a), CDSR_B2_TAG_NONE, &f, NULL);
    return f * R;
}

/* True when nothing but the object itself (and the robot) is on the line
 * from the robot to target. */
static bool clear_to(const cdsr_sim_t *sim, cdsr_pose2_t pose, cdsr_vec2_t target, int tag)
{
    if (hypot(target.x - pose.x, target.y - pose.y) < 1e-6)
        return true;
    return !cdsr_b2_raycast(sim->b2, pose.x, pose.y, target.x, target.y, tag, NULL, NULL);
}

static bool line_of_sight(const cdsr_sim_t *sim, cdsr_pose2_t pose, const cdsr_world_object_t *obj, int tag)
{
    cdsr_vec2_t c = {obj->pose.x, obj->pose.y};
    if (clear_to(sim, pose, c, tag))
        return true;
    /* Corners pulled in so that a corner touching a wall is not hidden by
     * that wall; a few suffice for a big polygon. */
    const cdsr_polygon_t *p = &obj->footprint;
    int step = p->n > 8 ? p->n / 8 : 1;
    for (int k = 0; k < p->n; k += step) {
        cdsr_vec2_t q = {p->v[k].x + 0.1 * (c.x - p->v[k].x), p->v[k].y + 0.1 * (c.y - p->v[k].y)};
        if (clear_to(sim, pose, q, tag))
            return true;
    }
    return false;
}

int cdsr_sim_detect(cdsr_sim_t *sim, cdsr_pose2_t pose, cdsr_sim_detection_t *out, int max)
{
    const cdsr_world_t *w = sim->world;
    const cdsr_sim_options_t *o = &sim->opt;
    int n = 0;
    for (int i = 0; i < w->nobjects && n < max; i++) {
        const cdsr_world_object_t *obj = &w->objects[i];
        cdsr_vec2_t local = cdsr_pose2_to_local(pose, (cdsr_vec2_t){obj->pose.x, obj->pose.y});
        double range = hypot(local.x, local.y);
        double bearing = atan2(local.y, local.x);
        if (range > o->cam_range || fabs(bearing) > 0.5 * o->cam_fov)
            continue;
        if (!line_of_sight(sim, pose, obj, i))
            continue;
        cdsr_sim_detection_t *d = &out[n++];
        memset(d, 0, sizeof *d);
        d->id = i;
        memcpy(d->object_id, obj->id, sizeof d->object_id);
        memcpy(d->type, obj->type, sizeof d->type);
        d->object_id[CDSR_NAME_MAX - 1] = d->type[CDSR_NAME_MAX - 1] = '\0';
        d->pose.x = local.x + o->det_sigma_xy * cdsr_rng_normal(&sim->rng_det);
        d->pose.y = local.y + o->det_sigma_xy * cdsr_rng_normal(&sim->rng_det);
        d->pose.theta = cdsr_angle_wrap(obj->pose.theta - pose.theta +
                                        o->det_sigma_theta * cdsr_rng_normal(&sim->rng_det));
        d->nfootprint = obj->footprint.n;
        for (int k = 0; k < obj->footprint.n; k++)
            d->footprint[k] = cdsr_pose2_to_local(obj->pose, obj->footprint.v[k]);
    }
    return n;
}

/* C = A * B for 3x3 row-major. */
static void mat3_mul(const double *A, const double *B, double *C)
{
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 3; c++)
            C[3 * r + c] = A[3 * r] * B[c] + A[3 * r + 1] * B[3 + c] + A[3 * r + 2] * B[6 + c];
}

static void mat3_transpose(const double *A, double *T)
{
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 3; c++)
            T[3 * c + r] = A[3 * r + c];
}

/* out = J S J^T */
static void mat3_sandwich(const double *J, const double *S, double *out)
{
    double JS[9], Jt[9];
    mat3_mul(J, S, JS);
    mat3_transpose(J, Jt);
    mat3_mul(JS, Jt, out);
}

void cdsr_sim_odom_step(cdsr_sim_t *sim, cdsr_pose2_t from, cdsr_pose2_t to)
{
    const cdsr_sim_options_t *o = &sim->opt;
    double dx = to.x - from.x, dy = to.y - from.y;
    double trans = hypot(dx, dy);
    double rot1 = 0.0;
    if (trans > 1e-9) {
        rot1 = cdsr_angle_wrap(atan2(dy, dx) - from.theta);
        /* Driving backwards: a negative translation, not a half turn. */
        if (fabs(rot1) > M_PI / 2) {
            rot1 = cdsr_angle_wrap(rot1 - M_PI);
            trans = -trans;
        }
    }
    double rot2 = cdsr_angle_wrap(to.theta - from.theta - rot1);
    double at = fabs(trans), ar = fabs(rot1) + fabs(rot2);
    double v_r1 = o->odom_rr * fabs(rot1) + o->odom_rt * at * 0.5;
    double v_r2 = o->odom_rr * fabs(rot2) + o->odom_rt * at * 0.5;
    double v_t = o->odom_tt * at + o->odom_tr * ar;
    /* Always three draws, so the stream stays aligned when standing still. */
    double n1 = cdsr_rng_normal(&sim->rng_odom);
    double n2 = cdsr_rng_normal(&sim->rng_odom);
    double n3 = cdsr_rng_normal(&sim->rng_odom);
    double r1 = rot1 + sqrt(v_r1) * n1;
    double t = trans + sqrt(v_t) * n2;
    double r2 = rot2 + sqrt(v_r2) * n3;

    cdsr_pose2_t *p = &sim->odom;
    double phi = p->theta + r1;
    double c = cos(phi), s = sin(phi);
    /* First-order propagation: G (wrt the pose) and V (wrt r1, t, r2). */
    double G[9] = {1, 0, -t * s, 0, 1, t * c, 0, 0, 1};
    double V[9] = {-t * s, c, 0, t * c, s, 0, 1, 0, 1};
    double M[9] = {v_r1, 0, 0, 0, v_t, 0, 0, 0, v_r2};
    double a[9], b[9];
    mat3_sandwich(G, sim->odom_cov, a);
    mat3_sandwich(V, M, b);
    for (int i = 0; i < 9; i++)
        sim->odom_cov[i] = a[i] + b[i];
    /* Keep it exactly symmetric against rounding. */
    sim->odom_cov[3] = sim->odom_cov[1] = 0.5 * (sim->odom_cov[1] + sim->odom_cov[3]);
    sim->odom_cov[6] = sim->odom_cov[2] = 0.5 * (sim->odom_cov[2] + sim->odom_cov[6]);
    sim->odom_cov[7] = sim->odom_cov[5] = 0.5 * (sim->odom_cov[5] + sim->odom_cov[7]);

    p->x += t * c;
    p->y += t * s;
    p->theta = cdsr_angle_wrap(p->theta + r1 + r2);
}
