/* The keyframe pose graph kept beside the filter (slam.h): each keyframe
 * of the point map a node, the odometry between consecutive ones an edge,
 * a loop edge where a scan's match closes one; optimised on request, off
 * the per-scan path (cdsr_slam_graph_update()). The filter's loop is
 * slam.c, the graph's optimiser graph.cpp. */
#include "slam_state.h"

#include <math.h>
#include <string.h>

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
    if (!s->match_ok || k - s->last_loop_key < s->p.graph_loop_every || k < s->p.graph_loop_keys)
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

int cdsr_slam_graph_update(cdsr_slam_t *s, cdsr_slam_graph_result_t *res, char *err, size_t errlen)
{
    if (!s->graph || !s->graph_dirty) {
        if (res)
            *res = (cdsr_slam_graph_result_t){0, 0, 0, 1};
        return 0;
    }
    if (cdsr_slam_graph_optimize(s->graph, 20, res, err, errlen) < 0)
        return -1;
    s->graph_dirty = 0;
    return 1;
}

int cdsr_slam_keyframes(const cdsr_slam_t *s, cdsr_pose2_t *pose, int64_t *utime, int max)
{
    for (int k = 0; k < s->nkeys && k < max; k++) {
        double x[3];
        cdsr_slam_graph_node(s->graph, k, x);
        pose[k] = (cdsr_pose2_t){x[0], x[1], x[2]};
        utime[k] = s->key_utime[k];
    }
    return s->nkeys;
}

int cdsr_slam_loops(const cdsr_slam_t *s) { return s->loops; }
