/* The SLAM loop of slam.h: predict, associate, update, add, merge, and the
 * bookkeeping of each landmark's observed extent. Objects are in objects.c,
 * the keyframe pose graph in slam_keyframes.c. */
#include "slam_state.h"
#include "slam_internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* b expressed in the frame of a. */
cdsr_pose2_t cdsr_slam_between(cdsr_pose2_t a, cdsr_pose2_t b)
{
    double c = cos(a.theta), s = sin(a.theta);
    double dx = b.x - a.x, dy = b.y - a.y;
    return (cdsr_pose2_t){c * dx + s * dy, -s * dx + c * dy, cdsr_angle_wrap(b.theta - a.theta)};
}

static int check_params(const cdsr_slam_params_t *p, char *err, size_t errlen)
{
    const struct {
        const char *name;
        double v;
    } pos[] = {
        {"max_gap", p->max_gap},         {"split_dist", p->split_dist},
        {"range_sigma", p->range_sigma}, {"bearing_sigma", p->bearing_sigma},
        {"gate_chi2", p->gate_chi2},     {"new_chi2", p->new_chi2},
        {"merge_chi2", p->merge_chi2},   {"range_use_max", p->range_use_max},
        {"object_assoc_dist", p->object_assoc_dist},
    };
    for (size_t i = 0; i < sizeof pos / sizeof pos[0]; i++)
        if (!(pos[i].v > 0) || !isfinite(pos[i].v)) {
            snprintf(err, errlen, "params: %s must be finite and > 0 (is %g)", pos[i].name, pos[i].v);
            return -1;
        }
    if (p->min_points < 3 || p->new_min_points < p->min_points) {
        snprintf(err, errlen, "params: need 3 <= min_points <= new_min_points");
        return -1;
    }
    if (p->graph_apply_scans < 0) {
        snprintf(err, errlen, "params: graph_apply_scans must be >= 0 (is %d)", p->graph_apply_scans);
        return -1;
    }
    if (p->new_chi2 < p->gate_chi2) {
        snprintf(err, errlen, "params: new_chi2 must be >= gate_chi2");
        return -1;
    }
    return 0;
}

cdsr_slam_t *cdsr_slam_new(const cdsr_slam_params_t *p, cdsr_pose2_t sensor_pose, char *err,
                           size_t errlen)
{
    cdsr_slam_params_t def;
    if (!p) {
        cdsr_slam_params_default(&def);
        p = &def;
    }
    if (check_params(p, err, errlen) < 0)
        return NULL;
    cdsr_slam_t *s = calloc(1, sizeof *s);
    if (!s) {
        snprintf(err, errlen, "slam: out of memory");
        return NULL;
    }
    s->p = *p;
    s->sensor = sensor_pose;
    double pose[3] = {0, 0, 0}, cov[9] = {0};
    s->ekf = cdsr_slam_ekf_new(CDSR_SLAM_MAX_LANDMARKS, pose, cov);
    s->icp = cdsr_slam_icp_new(p->icp_cell);
    if (s->icp)
        cdsr_slam_icp_accumulate(s->icp, p->icp_accum_keys);
    if (p->graph_enable) {
        s->graph = cdsr_slam_graph_new(CDSR_SLAM_MAX_KEYFRAMES, 2 * CDSR_SLAM_MAX_KEYFRAMES);
        s->key_pose = malloc(sizeof *s->key_pose * CDSR_SLAM_MAX_KEYFRAMES);
        s->key_utime = malloc(sizeof *s->key_utime * CDSR_SLAM_MAX_KEYFRAMES);
        s->last_loop_key = -1000000;
        if (!s->graph || !s->key_pose || !s->key_utime) {
            cdsr_slam_free(s);
            snprintf(err, errlen, "slam: out of memory for the pose graph");
            return NULL;
        }
    }
    if (!s->ekf || !s->icp) {
        cdsr_slam_free(s);
        snprintf(err, errlen, "slam: out of memory for the EKF or the point map");
        return NULL;
    }
    return s;
}

void cdsr_slam_free(cdsr_slam_t *s)
{
    if (!s)
        return;
    cdsr_slam_graph_job_drop(s);
    cdsr_slam_ekf_free(s->ekf);
    cdsr_slam_icp_free(s->icp);
    cdsr_slam_graph_free(s->graph);
    free(s->key_pose);
    free(s->key_utime);
    free(s);
}

/* Landmark i's line: foot point and direction. */
static void line_frame(const cdsr_slam_t *s, int i, cdsr_vec2_t *foot, cdsr_vec2_t *dir)
{
    double z[2], cov[4];
    cdsr_slam_ekf_landmark(s->ekf, i, z, cov);
    double c = cos(z[1]), sn = sin(z[1]);
    *foot = (cdsr_vec2_t){z[0] * c, z[0] * sn};
    *dir = (cdsr_vec2_t){-sn, c};
}

static void interval(cdsr_vec2_t dir, cdsr_vec2_t a, cdsr_vec2_t b, double *t0, double *t1)
{
    double u = cdsr_vec2_dot(a, dir), v = cdsr_vec2_dot(b, dir);
    *t0 = u < v ? u : v;
    *t1 = u < v ? v : u;
}

/* Distance along landmark i's line from [t0, t1] to its nearest piece. */
static double extent_gap(const cdsr_slam_t *s, int i, double t0, double t1)
{
    cdsr_vec2_t foot, dir;
    line_frame(s, i, &foot, &dir);
    double best = INFINITY;
    for (int k = 0; k < s->lm[i].npieces; k++) {
        double u0, u1;
        interval(dir, s->lm[i].pieces[k].a, s->lm[i].pieces[k].b, &u0, &u1);
        double g = t0 > u1 ? t0 - u1 : (u0 > t1 ? u0 - t1 : 0.0);
        if (g < best)
            best = g;
    }
    return best;
}

/* Adds the map-frame piece ab to landmark i: the pieces are re-projected on
 * the current line, sorted, and joined where closer than extent_join_gap. */
static void add_piece(cdsr_slam_t *s, int i, cdsr_vec2_t a, cdsr_vec2_t b)
{
    landmark_t *L = &s->lm[i];
    cdsr_vec2_t foot, dir;
    line_frame(s, i, &foot, &dir);
    double t0[CDSR_SLAM_MAX_EXTENTS + 1], t1[CDSR_SLAM_MAX_EXTENTS + 1];
    int n = 0;
    for (int k = 0; k < L->npieces; k++, n++)
        interval(dir, L->pieces[k].a, L->pieces[k].b, &t0[n], &t1[n]);
    interval(dir, a, b, &t0[n], &t1[n]);
    n++;
    /* Insertion sort by start: n is small. */
    for (int k = 1; k < n; k++) {
        double u0 = t0[k], u1 = t1[k];
        int j = k - 1;
        while (j >= 0 && t0[j] > u0) {
            t0[j + 1] = t0[j];
            t1[j + 1] = t1[j];
            j--;
        }
        t0[j + 1] = u0;
        t1[j + 1] = u1;
    }
    int m = 0;
    for (int k = 1; k < n; k++) {
        if (t0[k] <= t1[m] + s->p.extent_join_gap) {
            if (t1[k] > t1[m])
                t1[m] = t1[k];
        } else {
            m++;
            t0[m] = t0[k];
            t1[m] = t1[k];
        }
    }
    m++;
    while (m > CDSR_SLAM_MAX_EXTENTS) {
        /* Too many pieces: join the two closest. */
        int bk = 0;
        for (int k = 1; k + 1 < m; k++)
            if (t0[k + 1] - t1[k] < t0[bk + 1] - t1[bk])
                bk = k;
        t1[bk] = t1[bk + 1];
        for (int k = bk + 1; k + 1 < m; k++) {
            t0[k] = t0[k + 1];
            t1[k] = t1[k + 1];
        }
        m--;
    }
    for (int k = 0; k < m; k++) {
        L->pieces[k].a = (cdsr_vec2_t){foot.x + t0[k] * dir.x, foot.y + t0[k] * dir.y};
        L->pieces[k].b = (cdsr_vec2_t){foot.x + t1[k] * dir.x, foot.y + t1[k] * dir.y};
    }
    L->npieces = m;
}

double cdsr_slam_landmark_pieces_move(cdsr_slam_t *s, int i, cdsr_pose2_t mv)
{
    double far = 0;
    for (int k = 0; k < s->lm[i].npieces; k++) {
        piece_t *q = &s->lm[i].pieces[k];
        cdsr_vec2_t a = cdsr_pose2_to_world(mv, q->a), b = cdsr_pose2_to_world(mv, q->b);
        far = fmax(far, fmax(cdsr_vec2_dist(a, q->a), cdsr_vec2_dist(b, q->b)));
        q->a = a;
        q->b = b;
    }
    return far;
}

/* How far the farther end of the map-frame piece ab lies from landmark i's line. */
static double piece_offset(const cdsr_slam_t *s, int i, cdsr_vec2_t a, cdsr_vec2_t b)
{
    double z[2], cov[4];
    cdsr_slam_ekf_landmark(s->ekf, i, z, cov);
    double c = cos(z[1]), sn = sin(z[1]);
    return fmax(fabs(a.x * c + a.y * sn - z[0]), fabs(b.x * c + b.y * sn - z[0]));
}

/* The line's piece in the map frame as seen from pose. */
static void piece_in_map(cdsr_pose2_t pose, const cdsr_slam_line_t *ln, cdsr_vec2_t *a, cdsr_vec2_t *b)
{
    *a = cdsr_pose2_to_world(pose, ln->a);
    *b = cdsr_pose2_to_world(pose, ln->b);
}

static void remove_landmark_meta(cdsr_slam_t *s, int j, int n)
{
    memmove(&s->lm[j], &s->lm[j + 1], (size_t)(n - j - 1) * sizeof s->lm[0]);
}

static int same_line(const cdsr_slam_t *s, int i, int j)
{
    double zi[2], zj[2], c[4];
    cdsr_slam_ekf_landmark(s->ekf, i, zi, c);
    cdsr_slam_ekf_landmark(s->ekf, j, zj, c);
    double da = fabs(cdsr_angle_wrap(zi[1] - zj[1]));
    if (da > M_PI / 2)
        da = M_PI - da;
    if (da > s->p.merge_dalpha)
        return 0;
    double ci = cos(zi[1]), si = sin(zi[1]);
    for (int k = 0; k < s->lm[j].npieces; k++) {
        cdsr_vec2_t a = s->lm[j].pieces[k].a, b = s->lm[j].pieces[k].b;
        if (fabs(a.x * ci + a.y * si - zi[0]) > s->p.merge_dist || fabs(b.x * ci + b.y * si - zi[0]) > s->p.merge_dist)
            return 0;
    }
    return s->lm[j].npieces > 0;
}

/* Merges every pair among the touched landmarks and the rest that have
 * become the same line with extents that meet. */
static void merge_pass(cdsr_slam_t *s, unsigned char *touched)
{
    int n = cdsr_slam_ekf_nlandmarks(s->ekf);
    for (int i = 0; i < n; i++) {
        if (!touched[i])
            continue;
        for (int j = 0; j < n; j++) {
            if (j == i)
                continue;
            int flip;
            double d2 = cdsr_slam_ekf_landmark_chi2(s->ekf, i, j, &flip);
            /* The same line statistically, or plainly: every end of j's
             * pieces within merge_dist of i's line and the directions
             * within merge_dalpha (two confident estimates of one wall,
             * one made while the pose was off, never pass the test). */
            if (!(d2 < s->p.merge_chi2) && !same_line(s, i, j))
                continue;
            cdsr_vec2_t foot, dir;
            line_frame(s, i, &foot, &dir);
            double gap = INFINITY;
            for (int k = 0; k < s->lm[j].npieces; k++) {
                double t0, t1;
                interval(dir, s->lm[j].pieces[k].a, s->lm[j].pieces[k].b, &t0, &t1);
                double g = extent_gap(s, i, t0, t1);
                if (g < gap)
                    gap = g;
            }
            if (gap > s->p.extent_join_gap)
                continue;
            int keep = i < j ? i : j, drop = i < j ? j : i;
            if (cdsr_slam_ekf_merge(s->ekf, keep, drop) < 0)
                continue;
            landmark_t gone = s->lm[drop];
            s->lm[keep].observations += gone.observations;
            if (gone.key > s->lm[keep].key)
                s->lm[keep].key = gone.key;
            touched[keep] = 1;
            remove_landmark_meta(s, drop, n);
            memmove(&touched[drop], &touched[drop + 1], (size_t)(n - drop - 1));
            n--;
            for (int k = 0; k < gone.npieces; k++)
                add_piece(s, keep, gone.pieces[k].a, gone.pieces[k].b);
            s->stats.merged++;
            /* Indices moved: start this landmark's scan again. */
            i = keep;
            j = -1;
        }
    }
}

/* Whether the map moved enough since it was last counted as changed. */
static void update_version(cdsr_slam_t *s)
{
    int n = cdsr_slam_ekf_nlandmarks(s->ekf);
    int changed = n != s->pub_nlandmarks || cdsr_slam_objects_changed(&s->objects, s->p.map_change_dist);
    cdsr_vec2_t a[CDSR_SLAM_MAX_LANDMARKS], b[CDSR_SLAM_MAX_LANDMARKS];
    for (int i = 0; i < n; i++) {
        const landmark_t *L = &s->lm[i];
        cdsr_vec2_t foot, dir;
        line_frame(s, i, &foot, &dir);
        double lo = INFINITY, hi = -INFINITY;
        for (int k = 0; k < L->npieces; k++) {
            double t0, t1;
            interval(dir, L->pieces[k].a, L->pieces[k].b, &t0, &t1);
            lo = t0 < lo ? t0 : lo;
            hi = t1 > hi ? t1 : hi;
        }
        a[i] = (cdsr_vec2_t){foot.x + lo * dir.x, foot.y + lo * dir.y};
        b[i] = (cdsr_vec2_t){foot.x + hi * dir.x, foot.y + hi * dir.y};
        if (!changed && (L->npieces != L->pub_npieces || cdsr_vec2_dist(a[i], L->pub_a) > s->p.map_change_dist ||
                         cdsr_vec2_dist(b[i], L->pub_b) > s->p.map_change_dist))
            changed = 1;
    }
    if (!changed)
        return;
    s->version++;
    s->pub_nlandmarks = n;
    for (int i = 0; i < n; i++) {
        s->lm[i].pub_a = a[i];
        s->lm[i].pub_b = b[i];
        s->lm[i].pub_npieces = s->lm[i].npieces;
    }
    cdsr_slam_objects_mark_published(&s->objects);
}

void cdsr_slam_motion_noise(const cdsr_slam_params_t *p, cdsr_pose2_t u, double Q[9])
{
    double d = hypot(u.x, u.y);
    double sxy = p->odo_sigma_xy_per_m * d;
    double sth = p->odo_sigma_th_per_rad * fabs(u.theta) + p->odo_sigma_th_per_m * d;
    if (sxy < p->odo_sigma_xy_min)
        sxy = p->odo_sigma_xy_min;
    if (sth < p->odo_sigma_th_min)
        sth = p->odo_sigma_th_min;
    memset(Q, 0, 9 * sizeof Q[0]);
    Q[0] = Q[4] = sxy * sxy;
    Q[8] = sth * sth + p->odo_var_th_per_rad * fabs(u.theta);
}

/* The mean range of this scan's ICP points (npts > 0). */
static double mean_range(const cdsr_slam_t *s, int npts)
{
    double sum = 0;
    for (int i = 0; i < npts; i++)
        sum += hypot(s->icp_xy[2 * i], s->icp_xy[2 * i + 1]);
    return sum / npts;
}

/* The scan-to-map match from the predicted pose. Nearest-neighbour ICP
 * converges only from within about a cell of the truth at the points'
 * range; a step whose odometry turned several of the motion model's
 * std. devs. wrong (a fast turn) starts it outside, and which wrong local
 * minimum it then falls into changes with any parameter (the cell size,
 * the search window), which is what made the ATE jump with them. So the
 * match also starts from the guess turned by -+icp_seed_sigmas of the
 * predicted heading std. dev., and the result that puts most points on
 * the map's lines wins: a discrete choice between basins that is the same
 * for nearby parameters, where the outcome from one start was not. */
static int match_scan(cdsr_slam_t *s, int npts, cdsr_pose2_t *got, double R[9])
{
    cdsr_pose2_t guess = cdsr_slam_pose(s);
    double cov[9];
    cdsr_slam_pose_cov(s, cov);
    double dth = s->p.icp_seed_sigmas * sqrt(cov[8] > 0 ? cov[8] : 0);
    /* Only where the turned starts put the points more than a cell away
     * (at their mean range) are they in another basin; elsewhere they
     * would converge to the same minimum, at twice the cost. */
    int nseeds = npts > 0 && dth * mean_range(s, npts) > s->p.icp_cell ? 3 : 1;
    s->stats.icp_seeded = nseeds > 1;
    cdsr_pose2_t x[3];
    double Rk[3][9], sigma[3], tol = INFINITY;
    int ok[3];
    for (int k = 0; k < nseeds; k++) {
        cdsr_pose2_t g = guess;
        g.theta = cdsr_angle_wrap(g.theta + (k == 0 ? 0 : k == 1 ? -dth : dth));
        ok[k] = cdsr_slam_icp_align(s->icp, &s->p, g, s->icp_xy, npts, &x[k], Rk[k]) == 0;
        if (ok[k] && nseeds > 1) {
            sigma[k] = cdsr_slam_icp_residual_sigma(s->icp, &s->p, x[k], s->icp_xy, npts);
            tol = fmin(tol, 2 * fmax(s->p.icp_huber, sigma[k]));
        }
    }
    /* A point counts as on the map within twice the noise of the best
     * start's fit (at least icp_huber): a fixed tolerance fit for 1 cm
     * ranges would count noise, not basins, on a 10 cm noisy scan, and a
     * wrong basin's own noise would call every point on. A turned start
     * wins only by more than the count's chance difference (2 sqrt(n)):
     * a noisy scan's starts that reach the same basin differ by about
     * that, a wrong basin leaves far more points off. */
    int best = -1, best_in = -1;
    for (int k = 0; k < nseeds; k++) {
        if (!ok[k])
            continue;
        int in = nseeds > 1 ? cdsr_slam_icp_inliers(s->icp, &s->p, x[k], s->icp_xy, npts, tol) : 0;
        if (best < 0 || in > best_in + 2 * sqrt((double)best_in)) {
            best = k;
            best_in = in;
        }
    }
    if (best < 0)
        return -1;
    *got = x[best];
    memcpy(R, Rk[best], sizeof Rk[best]);
    s->match_ok = 1;
    s->match_pose = *got;
    memcpy(s->match_R, R, sizeof s->match_R);
    return 0;
}

/* Whether this scan's points would be laid down from a pose nothing
 * confirmed: the scan match did not take, and the pose is uncertain by
 * more than a cell where the points are (its position, or its heading at
 * their mean range). Laid down, they become the map the next scans match
 * against, and the error stays: after a 2.3 s gap in a noisy log, every
 * start of the match failed at a junction and the pose kept the
 * odometry's 4.4 degrees from then on. A keyframe waits for a scan that
 * matches (or an odometry that is sure enough). */
static bool unconfirmed(const cdsr_slam_t *s, const double cov[9], int npts)
{
    if (s->stats.icp || !s->have_key || npts <= 0 || cdsr_slam_icp_npoints(s->icp) == 0)
        return false;
    double pos = sqrt(fmax(cov[0], 0) + fmax(cov[4], 0)), th = sqrt(fmax(cov[8], 0));
    return pos > s->p.icp_cell || th * mean_range(s, npts) > s->p.icp_cell;
}

int cdsr_slam_process(cdsr_slam_t *s, const cdsr_slam_scan_t *scan, cdsr_pose2_t odom, char *err,
                      size_t errlen)
{
    if (!isfinite(odom.x) || !isfinite(odom.y) || !isfinite(odom.theta)) {
        snprintf(err, errlen, "odometry: pose not finite");
        return -1;
    }
    cdsr_slam_line_t lines[CDSR_SLAM_MAX_LINES];
    int nl = cdsr_slam_extract(&s->p, scan, s->sensor, lines, CDSR_SLAM_MAX_LINES, err, errlen);
    if (nl < 0)
        return -1;
    memset(&s->stats, 0, sizeof s->stats);
    s->stats.lines = nl;
    cdsr_slam_graph_poll(s);
    if (!s->started) {
        /* The map frame is the odometry frame at the first scan. */
        double pose[3] = {odom.x, odom.y, cdsr_angle_wrap(odom.theta)}, cov[9] = {0};
        cdsr_slam_ekf_free(s->ekf);
        s->ekf = cdsr_slam_ekf_new(CDSR_SLAM_MAX_LANDMARKS, pose, cov);
        if (!s->ekf) {
            snprintf(err, errlen, "slam: out of memory for the EKF");
            return -1;
        }
        s->started = 1;
    } else {
        cdsr_pose2_t u = cdsr_slam_between(s->last_odom, odom);
        double uu[3] = {u.x, u.y, u.theta}, Q[9];
        cdsr_slam_motion_noise(&s->p, u, Q);
        cdsr_slam_ekf_predict(s->ekf, uu, Q);
    }
    s->last_odom = odom;
    s->last_utime = scan->utime;

    int npts = 0;
    s->match_ok = 0;
    if (s->p.icp_enable) {
        npts = cdsr_slam_icp_points(&s->p, scan, s->sensor, s->icp_xy, s->icp_nxy);
        if (npts < 0) {
            snprintf(err, errlen, "slam: out of memory for ICP's points");
            return -1;
        }
        cdsr_pose2_t got = {0, 0, 0};
        double R[9], d2;
        if (cdsr_slam_icp_npoints(s->icp) > 0 && match_scan(s, npts, &got, R) == 0) {
            double z[3] = {got.x, got.y, got.theta};
            s->stats.icp = cdsr_slam_ekf_update_pose(s->ekf, z, R, s->p.icp_gate_chi2, &d2) == 1;
        }
    }

    /* Association against the predicted state. */
    int n = cdsr_slam_ekf_nlandmarks(s->ekf);
    cdsr_pose2_t pose = cdsr_slam_pose(s);
    int match[CDSR_SLAM_MAX_LINES];
    int mk = 0, mlm[CDSR_SLAM_MAX_LINES], mline[CDSR_SLAM_MAX_LINES];
    double mz[2 * CDSR_SLAM_MAX_LINES], mR[4 * CDSR_SLAM_MAX_LINES];
    double zhat[2 * CDSR_SLAM_MAX_LANDMARKS];
    cdsr_slam_ekf_predict_all(s->ekf, zhat);
    for (int j = 0; j < nl; j++) {
        double z[2] = {lines[j].rho, lines[j].alpha};
        cdsr_vec2_t a, b;
        piece_in_map(pose, &lines[j], &a, &b);
        double best = INFINITY;
        int bi = -1;
        for (int i = 0; i < n; i++) {
            /* A cheap bound first: most landmarks face another way. */
            if (fabs(cdsr_angle_wrap(z[1] - zhat[2 * i + 1])) > s->p.gate_max_dalpha ||
                fabs(z[0] - zhat[2 * i]) > s->p.gate_max_drho)
                continue;
            double innov[2];
            double d2 = cdsr_slam_ekf_gate(s->ekf, i, z, lines[j].cov, innov);
            if (!(d2 < s->p.new_chi2) || d2 >= best)
                continue;
            cdsr_vec2_t foot, dir;
            line_frame(s, i, &foot, &dir);
            double t0, t1;
            interval(dir, a, b, &t0, &t1);
            if (extent_gap(s, i, t0, t1) > s->p.assoc_max_gap)
                continue;
            best = d2;
            bi = i;
        }
        match[j] = -2; /* rejected */
        if (bi >= 0 && best < s->p.gate_chi2) {
            match[j] = bi;
            mline[mk] = j;
            mlm[mk] = bi;
            mz[2 * mk] = z[0];
            mz[2 * mk + 1] = z[1];
            memcpy(&mR[4 * mk], lines[j].cov, sizeof lines[j].cov);
            mk++;
            s->stats.d2_sum += best;
        } else if (bi < 0 && lines[j].npoints >= s->p.new_min_points &&
                   cdsr_vec2_dist(lines[j].a, lines[j].b) >= s->p.new_min_length) {
            match[j] = -1; /* new */
        } else if (bi >= 0) {
            s->stats.ambiguous++;
        }
    }
    /* The update costs the state size squared times the matches: keep the
     * lines with the most points; the others still extend their landmarks. */
    while (mk > s->p.max_updates) {
        int worst = 0;
        for (int k = 1; k < mk; k++)
            if (lines[mline[k]].npoints < lines[mline[worst]].npoints)
                worst = k;
        int tail = mk - worst - 1;
        memmove(&mline[worst], &mline[worst + 1], sizeof mline[0] * (size_t)tail);
        memmove(&mlm[worst], &mlm[worst + 1], sizeof mlm[0] * (size_t)tail);
        memmove(&mz[2 * worst], &mz[2 * worst + 2], sizeof mz[0] * 2 * (size_t)tail);
        memmove(&mR[4 * worst], &mR[4 * worst + 4], sizeof mR[0] * 4 * (size_t)tail);
        mk--;
    }
    if (mk > 0 && cdsr_slam_ekf_update(s->ekf, mk, mlm, mz, mR) < 0) {
        /* A numerically bad batch: keep the prediction, drop the matches. */
        for (int j = 0; j < nl; j++)
            if (match[j] >= 0)
                match[j] = -2;
        mk = 0;
    }
    pose = cdsr_slam_pose(s);
    unsigned char touched[CDSR_SLAM_MAX_LANDMARKS] = {0};
    for (int j = 0; j < nl; j++) {
        cdsr_vec2_t a, b;
        piece_in_map(pose, &lines[j], &a, &b);
        int i = match[j];
        if (i == -1) {
            double z[2] = {lines[j].rho, lines[j].alpha};
            i = cdsr_slam_ekf_add(s->ekf, z, lines[j].cov);
            if (i < 0) {
                s->stats.rejected++;
                continue;
            }
            memset(&s->lm[i], 0, sizeof s->lm[i]);
            s->stats.added++;
        } else if (i >= 0) {
            s->stats.matched++;
        } else {
            s->stats.rejected++;
            continue;
        }
        s->lm[i].observations++;
        s->lm[i].key = s->nkeys - 1;
        /* The map's extent is the union of what was seen, and a union of
         * many noisy ends overshoots by their spread: take each piece in
         * by extent_shrink at both ends (a short piece stays a point). */
        double len = cdsr_vec2_dist(a, b), k = len > 2 * s->p.extent_shrink ? s->p.extent_shrink / len : 0.5;
        cdsr_vec2_t a2 = {a.x + k * (b.x - a.x), a.y + k * (b.y - a.y)}, b2 = {b.x + k * (a.x - b.x), b.y + k * (a.y - b.y)};
        /* A matched piece off the line by more than extent_max_offset is a
         * neighbouring face taken in by a wide gate (a far look, a
         * shelf in front of a cupboard): it corrects the line but does not
         * stretch it. */
        if (match[j] < 0 || piece_offset(s, i, a2, b2) <= s->p.extent_max_offset)
            add_piece(s, i, a2, b2);
        touched[i] = 1;
    }
    merge_pass(s, touched);
    if (s->p.icp_enable) {
        pose = cdsr_slam_pose(s);
        double cov[9];
        cdsr_slam_pose_cov(s, cov);
        bool due = !s->have_key || hypot(pose.x - s->last_key.x, pose.y - s->last_key.y) > s->p.icp_key_dist ||
                   fabs(cdsr_angle_wrap(pose.theta - s->last_key.theta)) > s->p.icp_key_angle;
        s->stats.key_deferred = due && unconfirmed(s, cov, npts);
        if (due && !s->stats.key_deferred) {
            /* Out of memory: no keyframe this time; the next scan tries again. */
            if (cdsr_slam_icp_insert(s->icp, pose, cov, s->icp_xy, s->icp_nxy, npts) == 0) {
                s->last_key = pose;
                s->have_key = 1;
                cdsr_slam_keyframe_add(s, pose, scan->utime, npts);
            }
        }
    }
    update_version(s);
    s->nscans++;
    return 0;
}

int cdsr_slam_detections(cdsr_slam_t *s, const cdsr_slam_detection_t *d, int n, char *err, size_t errlen)
{
    int rc = cdsr_slam_objects_fuse(&s->objects, cdsr_slam_pose(s), d, n, s->p.object_assoc_dist, s->nkeys - 1,
                                    err, errlen);
    update_version(s);
    return rc;
}

cdsr_pose2_t cdsr_slam_pose(const cdsr_slam_t *s)
{
    double pose[3], cov[9];
    cdsr_slam_ekf_pose(s->ekf, pose, cov);
    return (cdsr_pose2_t){pose[0], pose[1], pose[2]};
}

void cdsr_slam_pose_cov(const cdsr_slam_t *s, double cov[9])
{
    double pose[3];
    cdsr_slam_ekf_pose(s->ekf, pose, cov);
}

cdsr_slam_stats_t cdsr_slam_last_stats(const cdsr_slam_t *s) { return s->stats; }
int cdsr_slam_nlandmarks(const cdsr_slam_t *s) { return cdsr_slam_ekf_nlandmarks(s->ekf); }
int64_t cdsr_slam_last_utime(const cdsr_slam_t *s) { return s->last_utime; }
uint64_t cdsr_slam_map_version(const cdsr_slam_t *s) { return s->version; }

int cdsr_slam_segments(const cdsr_slam_t *s, cdsr_slam_segment_t *out, int max)
{
    int n = cdsr_slam_ekf_nlandmarks(s->ekf), total = 0;
    for (int i = 0; i < n; i++) {
        double z[2], cov[4];
        cdsr_slam_ekf_landmark(s->ekf, i, z, cov);
        if (z[0] < 0) {
            /* Publish rho >= 0; alpha + pi leaves the covariance as is
             * except for the sign of the cross term. */
            z[0] = -z[0];
            z[1] = cdsr_angle_wrap(z[1] + M_PI);
            cov[1] = -cov[1];
            cov[2] = -cov[2];
        }
        cdsr_vec2_t foot, dir;
        line_frame(s, i, &foot, &dir);
        for (int k = 0; k < s->lm[i].npieces; k++, total++) {
            if (total >= max)
                continue;
            double t0, t1;
            interval(dir, s->lm[i].pieces[k].a, s->lm[i].pieces[k].b, &t0, &t1);
            cdsr_slam_segment_t *o = &out[total];
            o->seg.a = (cdsr_vec2_t){foot.x + t0 * dir.x, foot.y + t0 * dir.y};
            o->seg.b = (cdsr_vec2_t){foot.x + t1 * dir.x, foot.y + t1 * dir.y};
            o->rho = z[0];
            o->alpha = z[1];
            memcpy(o->cov, cov, sizeof o->cov);
            o->observations = s->lm[i].observations;
        }
    }
    return total;
}

int cdsr_slam_export(const cdsr_slam_t *s, cdsr_map_t *map)
{
    static const int max = CDSR_MAP_MAX_SEGMENTS;
    cdsr_slam_segment_t *segs = malloc(sizeof *segs * (size_t)max);
    if (!segs)
        return -1;
    int total = cdsr_slam_segments(s, segs, max);
    map->nsegments = total < max ? total : max;
    for (int i = 0; i < map->nsegments; i++)
        map->segments[i] = segs[i].seg;
    free(segs);
    int rc = cdsr_slam_objects_export(&s->objects, map);
    return total > max || rc < 0 ? -1 : 0;
}

const cdsr_slam_objects_t *cdsr_slam_objects(const cdsr_slam_t *s) { return &s->objects; }
