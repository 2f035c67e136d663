/* The keyframe pose graph kept beside the filter (slam.h): each keyframe
 * of the point map a node, the odometry between consecutive ones an edge,
 * a loop edge where a scan's match closes one. When a loop closes, a copy
 * of the graph is optimised on a thread of its own and, graph_apply_scans
 * scans later, the map is re-anchored on the result: each line, object and
 * point-map cell moved as the keyframe it hangs on moved, the pose as the
 * newest keyframe did. Applying it at a fixed scan, not when the thread
 * happens to finish, keeps the SLAM a function of its input (the
 * checkpoint's replay and the evaluation rebuild the very map a live run
 * had). The filter's loop is slam.c, the graph's optimiser graph.cpp. */
#include "slam_state.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static double thread_cpu_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return ts.tv_sec * 1e3 + ts.tv_nsec / 1e6;
}

static double wall_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec * 1e3 + ts.tv_nsec / 1e6;
}

/* The rigid motion of the map that takes pose a to pose b. */
static cdsr_pose2_t motion_between(cdsr_pose2_t a, cdsr_pose2_t b)
{
    double dth = cdsr_angle_wrap(b.theta - a.theta), c = cos(dth), s = sin(dth);
    return (cdsr_pose2_t){b.x - (c * a.x - s * a.y), b.y - (s * a.x + c * a.y), dth};
}

static cdsr_pose2_t motion_apply(cdsr_pose2_t mv, cdsr_pose2_t p)
{
    cdsr_vec2_t q = cdsr_pose2_to_world(mv, (cdsr_vec2_t){p.x, p.y});
    return (cdsr_pose2_t){q.x, q.y, cdsr_angle_wrap(p.theta + mv.theta)};
}

/* Information (inverse) of a 3x3 covariance; 0, or -1 when singular. */
static int info_of(const double C[9], double I[9])
{
    double det = C[0] * (C[4] * C[8] - C[5] * C[7]) - C[1] * (C[3] * C[8] - C[5] * C[6]) +
                 C[2] * (C[3] * C[7] - C[4] * C[6]);
    if (!(det > 1e-30))
        return -1;
    double adj[9] = {C[4] * C[8] - C[5] * C[7], C[2] * C[7] - C[1] * C[8], C[1] * C[5] - C[2] * C[4],
                     C[5] * C[6] - C[3] * C[8], C[0] * C[8] - C[2] * C[6], C[2] * C[3] - C[0] * C[5],
                     C[3] * C[7] - C[4] * C[6], C[1] * C[6] - C[0] * C[7], C[0] * C[4] - C[1] * C[3]};
    for (int i = 0; i < 9; i++)
        I[i] = adj[i] / det;
    /* Exactly symmetric, as the graph checks. */
    for (int i = 0; i < 3; i++)
        for (int j = i + 1; j < 3; j++)
            I[3 * i + j] = I[3 * j + i] = 0.5 * (I[3 * i + j] + I[3 * j + i]);
    return 0;
}

/* Keyframe k just went into the point map at pose: a graph node, an edge
 * from keyframe k-1 (the motion between them, with the motion model's
 * noise for it), and, when this scan's match put a good share of its
 * points on cells laid down graph_loop_keys keyframes or more before, a
 * robust loop edge from the median such keyframe; the optimisation waits
 * for cdsr_slam_graph_update(), off the per-scan path.
 * The match is relative to those cells, which sit where key_pose[old] put
 * them, so the edge is the matched pose seen from key_pose[old]. */
void cdsr_slam_keyframe_add(cdsr_slam_t *s, cdsr_pose2_t pose, int64_t utime, int npts)
{
    if (!s->graph || s->nkeys >= CDSR_SLAM_MAX_KEYFRAMES ||
        s->nkeys != cdsr_slam_icp_nkeys(s->icp) - 1) /* out of step (a full graph): stop */
        return;
    char err[160];
    double x[3] = {pose.x, pose.y, pose.theta}, I[9], Q[9];
    int k = cdsr_slam_graph_add_node(s->graph, x);
    if (k < 0)
        return;
    s->key_pose[k] = pose;
    s->key_utime[k] = utime;
    s->nkeys = k + 1;
    if (k > 0) {
        cdsr_pose2_t u = cdsr_slam_between(s->key_pose[k - 1], pose);
        double z[3] = {u.x, u.y, u.theta};
        cdsr_slam_motion_noise(&s->p, u, Q);
        if (info_of(Q, I) == 0)
            cdsr_slam_graph_add_edge(s->graph, k - 1, k, z, I, 0, err, sizeof err);
    }
    /* A match the filter gated out (a wrong basin, most often) is no loop:
     * the graph, re-anchoring the map on it, would drag the map after it. */
    if (!s->match_ok || !s->stats.icp || k - s->last_loop_key < s->p.graph_loop_every || k < s->p.graph_loop_keys)
        return;
    double tol = 2 * fmax(s->p.icp_huber, cdsr_slam_icp_residual_sigma(s->icp, &s->p, s->match_pose, s->icp_xy, npts));
    int old;
    int nold = cdsr_slam_icp_old_matches(s->icp, &s->p, s->match_pose, s->icp_xy, npts, tol,
                                         k - s->p.graph_loop_keys, &old);
    int used = cdsr_slam_icp_inliers(s->icp, &s->p, s->match_pose, s->icp_xy, npts, INFINITY);
    if (old < 0 || nold < s->p.icp_min_points || nold < s->p.graph_loop_frac * used ||
        info_of(s->match_R, I) < 0)
        return;
    cdsr_pose2_t u = cdsr_slam_between(s->key_pose[old], s->match_pose);
    double z[3] = {u.x, u.y, u.theta};
    /* Robust: a closure off by many std. devs. from what the rest says
     * counts little (graph.h). */
    if (cdsr_slam_graph_add_edge(s->graph, old, k, z, I, 3.0, err, sizeof err) < 0)
        return;
    s->last_loop_key = k;
    s->loops++;
    s->graph_dirty = 1;
    s->stats.loop_closed = 1;
}

static void *optimise_main(void *arg)
{
    cdsr_slam_graph_job_t *j = arg;
    double t0 = thread_cpu_ms();
    j->rc = cdsr_slam_graph_optimize(j->g, 20, &j->res, j->err, sizeof j->err);
    j->cpu_ms = thread_cpu_ms() - t0;
    return NULL;
}

/* Starts optimising a copy of the graph as it is: on a thread when
 * threaded and one can be had, else here and now. -1: no memory for the
 * copy (the loops stay to be optimised later). */
static int job_start(cdsr_slam_t *s, int threaded)
{
    cdsr_slam_graph_job_t *j = &s->job;
    memset(j, 0, sizeof *j);
    j->g = cdsr_slam_graph_clone(s->graph);
    if (!j->g)
        return -1;
    j->apply_at = s->nscans + s->p.graph_apply_scans;
    j->pending = 1;
    s->graph_dirty = 0;
    j->threaded = threaded && pthread_create(&j->thread, NULL, optimise_main, j) == 0;
    if (!j->threaded)
        optimise_main(j);
    return 0;
}

static void job_wait(cdsr_slam_graph_job_t *j)
{
    if (j->threaded)
        pthread_join(j->thread, NULL);
    j->threaded = 0;
}

void cdsr_slam_graph_job_drop(cdsr_slam_t *s)
{
    job_wait(&s->job);
    cdsr_slam_graph_free(s->job.g);
    memset(&s->job, 0, sizeof s->job);
}

/* A part's keyframe as an index of move[nk] (-1, seen before any: the first). */
static int key_index(int key, int nk) { return key < 0 ? 0 : key >= nk ? nk - 1 : key; }

/* The map re-anchored on the optimised graph g: keyframe k moved by the
 * motion from where it was to where g has it (keyframes after g's last by
 * the last's), every part of the map by its keyframe's motion. -1: no memory
 * (nothing moved, unless the filter ran out within its move: ekf.h). */
static int reanchor(cdsr_slam_t *s, const cdsr_slam_graph_t *g)
{
    int ng = cdsr_slam_graph_nnodes(g), nk = s->nkeys, nl = cdsr_slam_ekf_nlandmarks(s->ekf);
    if (ng < 1 || nk < ng)
        return 0;
    cdsr_pose2_t *move = malloc(sizeof *move * (size_t)nk);
    double *lm_move = malloc(sizeof *lm_move * 3 * (size_t)(nl > 0 ? nl : 1));
    if (!move || !lm_move) {
        free(move);
        free(lm_move);
        return -1;
    }
    for (int k = 0; k < nk; k++) {
        double x[3];
        if (k < ng)
            cdsr_slam_graph_node(g, k, x);
        move[k] = k < ng ? motion_between(s->key_pose[k], (cdsr_pose2_t){x[0], x[1], x[2]}) : move[ng - 1];
    }
    cdsr_pose2_t last = move[nk - 1];
    for (int i = 0; i < nl; i++) {
        int key = key_index(s->lm[i].key, nk);
        lm_move[3 * i] = move[key].x;
        lm_move[3 * i + 1] = move[key].y;
        lm_move[3 * i + 2] = move[key].theta;
    }
    cdsr_pose2_t before = cdsr_slam_pose(s);
    if (cdsr_slam_ekf_move(s->ekf, (const double[3]){last.x, last.y, last.theta}, lm_move) < 0) {
        free(move);
        free(lm_move);
        return -1;
    }
    cdsr_pose2_t after = cdsr_slam_pose(s);
    double far = hypot(after.x - before.x, after.y - before.y);
    for (int i = 0; i < nl; i++)
        far = fmax(far, cdsr_slam_landmark_pieces_move(s, i, move[key_index(s->lm[i].key, nk)]));
    far = fmax(far, cdsr_slam_objects_move(&s->objects, move, nk));
    cdsr_slam_icp_move(s->icp, move, nk);
    for (int k = 0; k < nk; k++) {
        s->key_pose[k] = motion_apply(move[k], s->key_pose[k]);
        if (k > 0)
            cdsr_slam_graph_set_node(s->graph, k, (const double[3]){s->key_pose[k].x, s->key_pose[k].y,
                                                                    s->key_pose[k].theta});
    }
    s->last_key = motion_apply(last, s->last_key);
    s->stats.graph_moved_m = far;
    free(move);
    free(lm_move);
    return 0;
}

/* Waits for the optimisation under way and applies it. 1 applied, 0 none
 * under way, -1 with a message (as reanchor() leaves the map). */
static int job_finish(cdsr_slam_t *s, char *err, size_t errlen)
{
    cdsr_slam_graph_job_t *j = &s->job;
    if (!j->pending)
        return 0;
    double w0 = wall_ms();
    job_wait(j);
    s->stats.graph_wait_ms = wall_ms() - w0;
    int rc = j->rc;
    if (rc < 0)
        snprintf(err, errlen, "pose graph: %s", j->err);
    else if (reanchor(s, j->g) < 0) {
        snprintf(err, errlen, "pose graph: out of memory to re-anchor the map");
        rc = -1;
    }
    if (rc == 0) {
        s->last_res = j->res;
        s->stats.graph_applied = 1;
        s->stats.graph_keyframes = cdsr_slam_graph_nnodes(j->g);
        s->stats.graph_cpu_ms = j->cpu_ms;
    } else {
        s->graph_dirty = 1; /* its loops are still to be optimised */
    }
    cdsr_slam_graph_job_drop(s);
    return rc < 0 ? -1 : 1;
}

void cdsr_slam_graph_poll(cdsr_slam_t *s)
{
    char err[200];
    if (!s->job.pending && s->graph_dirty)
        job_start(s, s->p.graph_apply_scans > 0);
    if (s->job.pending && s->nscans >= s->job.apply_at)
        job_finish(s, err, sizeof err); /* a failure leaves the loops for the next one */
}

int cdsr_slam_graph_update(cdsr_slam_t *s, cdsr_slam_graph_result_t *res, char *err, size_t errlen)
{
    int applied = job_finish(s, err, errlen), rc;
    if (applied < 0)
        return -1;
    if (s->graph && s->graph_dirty) {
        if (job_start(s, 0) < 0) {
            snprintf(err, errlen, "pose graph: out of memory for its copy");
            return -1;
        }
        rc = job_finish(s, err, errlen);
        if (rc < 0)
            return -1;
        applied |= rc;
    }
    if (res)
        *res = s->last_res;
    return applied;
}

int cdsr_slam_keyframes(const cdsr_slam_t *s, cdsr_pose2_t *pose, int64_t *utime, int max)
{
    for (int k = 0; k < s->nkeys && k < max; k++) {
        pose[k] = s->key_pose[k];
        utime[k] = s->key_utime[k];
    }
    return s->nkeys;
}

int cdsr_slam_loops(const cdsr_slam_t *s) { return s->loops; }
