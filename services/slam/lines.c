/* Line extraction: split-and-merge, then a weighted total-least-squares fit
 * of each segment in Hessian normal form with its covariance. */
#include "slam.h"
#include "slam_internal.h"

#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct {
    double x, y;     /* robot frame */
    double r, beam;  /* range, beam direction in the robot frame */
    int index;
} point_t;

void cdsr_slam_params_default(cdsr_slam_params_t *p)
{
    *p = (cdsr_slam_params_t){
        .range_min = 0.05,
        .range_use_max = 30.0,
        .line_range_max = 30.0,
        .max_gap = 0.3,
        .gap_factor = 4.0,
        .split_dist = 0.06,
        .min_points = 8,
        .min_length = 0.4,
        .range_sigma = 0.01,
        .bearing_sigma = 0.0005,
        .line_sigma_rho_min = 0.03,
        .line_sigma_alpha_min = 0.015,
        .bow_sigmas = 2.0,
        .bow_min = 0.005,
        .odo_sigma_xy_per_m = 0.1,
        .odo_sigma_th_per_rad = 0.08,
        .odo_sigma_th_per_m = 0.03,
        .odo_sigma_xy_min = 0.005,
        .odo_sigma_th_min = 0.003,
        .odo_var_th_per_rad = 0.0015,
        .gate_max_dalpha = 0.35,
        .gate_max_drho = 2.0,
        .max_updates = 10,
        .gate_chi2 = 9.21,
        .new_chi2 = 280.0,
        .assoc_max_gap = 1.5,
        .new_min_points = 12,
        .new_min_length = 1.0,
        .merge_chi2 = 9.21,
        .merge_dist = 0.05,
        .merge_dalpha = 0.03,
        .extent_shrink = 0.05,
        .extent_join_gap = 0.4,
        .extent_max_offset = 0.12,
        .icp_enable = 1,
        .icp_map_cov = 0.5,
        .icp_cell = 0.2,
        .icp_normal_radius = 0.3,
        .icp_normal_beams = 4,
        .icp_loss = 1,
        .icp_scale_mad = 2.0,
        .icp_max_iter = 10,
        .icp_stride = 1,
        .icp_max_points = 400,
        .icp_search_cells = 2,
        .icp_huber = 0.05,
        .icp_min_points = 40,
        .icp_sigma_min = 0.01,
        .icp_cov_scale = 20.0,
        .icp_gate_chi2 = 30.0,
        .icp_accum_keys = 30,
        .icp_seed_sigmas = 3,
        .graph_enable = 1,
        .graph_loop_keys = 100,
        .graph_loop_frac = 0.3,
        .graph_loop_every = 10,
        .graph_apply_scans = 40,
        .icp_key_dist = 0.3,
        .icp_key_angle = 0.15,
        .object_assoc_dist = 0.3,
        .map_change_dist = 0.05,
    };
}

#define P_(f) {#f, offsetof(cdsr_slam_params_t, f), 0}
#define PI_(f) {#f, offsetof(cdsr_slam_params_t, f), 1}
static const struct {
    const char *name;
    size_t off;
    int is_int;
} param_table[] = {
    P_(range_min), P_(range_use_max), P_(line_range_max), P_(max_gap), P_(gap_factor), P_(split_dist), PI_(min_points),
    P_(min_length), P_(range_sigma), P_(bearing_sigma), P_(line_sigma_rho_min), P_(line_sigma_alpha_min), P_(bow_sigmas), P_(bow_min),
    P_(odo_sigma_xy_per_m), P_(odo_sigma_th_per_rad), P_(odo_sigma_th_per_m), P_(odo_sigma_xy_min),
    P_(odo_sigma_th_min), P_(odo_var_th_per_rad), P_(gate_max_dalpha), P_(gate_max_drho), PI_(max_updates), P_(gate_chi2), P_(new_chi2), P_(assoc_max_gap), PI_(new_min_points),
    P_(new_min_length), P_(merge_chi2), P_(merge_dist), P_(merge_dalpha), P_(extent_shrink), P_(extent_join_gap), P_(extent_max_offset), P_(object_assoc_dist), PI_(icp_enable), P_(icp_cell), P_(icp_normal_radius), PI_(icp_normal_beams), PI_(icp_loss), P_(icp_scale_mad), PI_(icp_max_iter),
    PI_(icp_stride), PI_(icp_max_points), PI_(icp_search_cells), P_(icp_huber), PI_(icp_min_points), P_(icp_sigma_min), P_(icp_cov_scale),
    P_(icp_gate_chi2), P_(icp_map_cov), PI_(icp_accum_keys), P_(icp_seed_sigmas), P_(icp_key_dist), P_(icp_key_angle),
    PI_(graph_enable), PI_(graph_loop_keys), P_(graph_loop_frac), PI_(graph_loop_every), PI_(graph_apply_scans),
    P_(map_change_dist),
};

int cdsr_slam_params_set(cdsr_slam_params_t *p, const char *name, double value)
{
    for (size_t i = 0; i < sizeof param_table / sizeof param_table[0]; i++) {
        if (strcmp(param_table[i].name, name) != 0)
            continue;
        if (!isfinite(value))
            return -1;
        char *base = (char *)p + param_table[i].off;
        if (param_table[i].is_int) {
            if (value != (int)value)
                return -1;
            *(int *)base = (int)value;
        } else {
            *(double *)base = value;
        }
        return 0;
    }
    return -1;
}

int cdsr_slam_params_count(void) { return (int)(sizeof param_table / sizeof param_table[0]); }

const char *cdsr_slam_params_name(int i, int *is_int)
{
    if (i < 0 || i >= cdsr_slam_params_count())
        return NULL;
    if (is_int)
        *is_int = param_table[i].is_int;
    return param_table[i].name;
}

int cdsr_slam_params_get(const cdsr_slam_params_t *p, const char *name, double *value)
{
    for (size_t i = 0; i < sizeof param_table / sizeof param_table[0]; i++) {
        if (strcmp(param_table[i].name, name) != 0)
            continue;
        const char *base = (const char *)p + param_table[i].off;
        *value = param_table[i].is_int ? *(const int *)base : *(const double *)base;
        return 0;
    }
    return -1;
}

/* Total least squares over pts[i0..i1], weighted when w != NULL. */
static void tls(const point_t *pts, int i0, int i1, const double *w, double *rho, double *alpha,
                double *mx_out, double *my_out, double *sw_out)
{
    double sw = 0, mx = 0, my = 0;
    for (int i = i0; i <= i1; i++) {
        double wi = w ? w[i - i0] : 1.0;
        sw += wi;
        mx += wi * pts[i].x;
        my += wi * pts[i].y;
    }
    mx /= sw;
    my /= sw;
    double sxx = 0, syy = 0, sxy = 0;
    for (int i = i0; i <= i1; i++) {
        double wi = w ? w[i - i0] : 1.0;
        double dx = pts[i].x - mx, dy = pts[i].y - my;
        sxx += wi * dx * dx;
        syy += wi * dy * dy;
        sxy += wi * dx * dy;
    }
    /* The normal is the direction of least spread. */
    double a = 0.5 * atan2(-2.0 * sxy, syy - sxx);
    double r = mx * cos(a) + my * sin(a);
    if (r < 0) {
        r = -r;
        a += M_PI;
    }
    *alpha = cdsr_angle_wrap(a);
    *rho = r;
    *mx_out = mx;
    *my_out = my;
    *sw_out = sw;
}

static double chord_farthest(const point_t *pts, int i0, int i1, int *at)
{
    double ax = pts[i0].x, ay = pts[i0].y;
    double dx = pts[i1].x - ax, dy = pts[i1].y - ay;
    double len = hypot(dx, dy);
    double best = -1;
    *at = i0;
    if (len < 1e-12)
        return 0;
    for (int i = i0 + 1; i < i1; i++) {
        double d = fabs((pts[i].x - ax) * dy - (pts[i].y - ay) * dx) / len;
        if (d > best) {
            best = d;
            *at = i;
        }
    }
    return best;
}

static double max_residual(const point_t *pts, int i0, int i1)
{
    double rho, alpha, mx, my, sw;
    tls(pts, i0, i1, NULL, &rho, &alpha, &mx, &my, &sw);
    double c = cos(alpha), s = sin(alpha), m = 0;
    for (int i = i0; i <= i1; i++) {
        double d = fabs(pts[i].x * c + pts[i].y * s - rho);
        if (d > m)
            m = d;
    }
    return m;
}

static double dist_to(const point_t *q, double rho, double alpha)
{
    return fabs(q->x * cos(alpha) + q->y * sin(alpha) - rho);
}

/* Segments [lo, *a1] and [*b0, hi] meet at *a1 + 1 == *b0; the boundary may
 * move by up to R points either way to the position that best splits the
 * points around it between the two lines (fitted away from the boundary). */
static void refine_boundary(const point_t *pts, int *a1, int *b0, int lo, int hi)
{
    enum { R = 3 };
    if (*a1 - R - 2 < lo || *b0 + R + 2 > hi)
        return;
    double ra, aa, rb, ab, mx, my, sw;
    tls(pts, lo, *a1 - R, NULL, &ra, &aa, &mx, &my, &sw);
    tls(pts, *b0 + R, hi, NULL, &rb, &ab, &mx, &my, &sw);
    int best = *a1;
    double bcost = INFINITY;
    for (int cut = *a1 - R; cut <= *a1 + R; cut++) {
        double c = 0;
        for (int i = *a1 - R; i <= *b0 + R; i++)
            c += i <= cut ? dist_to(&pts[i], ra, aa) : dist_to(&pts[i], rb, ab);
        if (c < bcost) {
            bcost = c;
            best = cut;
        }
    }
    *a1 = best;
    *b0 = best + 1;
}

/* The weighted fit of pts[i0..i1] and its covariance (w: room for the
 * points' weights); returns 0, or -1 when the segment is degenerate or too
 * short. */
static int fit_line(const cdsr_slam_params_t *p, const point_t *pts, int i0, int i1, double *w, cdsr_slam_line_t *out)
{
    double rho, alpha, mx, my, sw;
    tls(pts, i0, i1, NULL, &rho, &alpha, &mx, &my, &sw);
    /* Each point's noise across the line: range noise along the beam and
     * bearing noise across it, projected on the line's normal. */
    double sr2 = p->range_sigma * p->range_sigma, sb2 = p->bearing_sigma * p->bearing_sigma;
    for (int i = i0; i <= i1; i++) {
        double inc = pts[i].beam - alpha;
        double c = cos(inc), s = sin(inc);
        double var = sr2 * c * c + pts[i].r * pts[i].r * sb2 * s * s;
        w[i - i0] = 1.0 / (var > 1e-12 ? var : 1e-12);
    }
    tls(pts, i0, i1, w, &rho, &alpha, &mx, &my, &sw);
    double c = cos(alpha), s = sin(alpha);
    /* Along-line coordinate t = p . d, d = (-sin, cos). */
    double tbar = -mx * s + my * c;
    double stt = 0, chi2 = 0;
    for (int i = i0; i <= i1; i++) {
        double t = -pts[i].x * s + pts[i].y * c - tbar;
        double res = pts[i].x * c + pts[i].y * s - rho;
        stt += w[i - i0] * t * t;
        chi2 += w[i - i0] * res * res;
    }
    if (stt <= 0)
        return -1;
    int n = i1 - i0 + 1;
    /* A wall is straight, an arc is not: the chord of a curved surface
     * moves as the robot does. Compare the mean residual of the middle
     * third with that of the outer thirds (a bow shows as a difference). */
    if (n >= 9) {
        double mid = 0, ends = 0, wm = 0, we = 0;
        for (int i = i0; i <= i1; i++) {
            double res = pts[i].x * c + pts[i].y * s - rho, wi = w[i - i0];
            if (3 * (i - i0) >= n && 3 * (i - i0) < 2 * n) {
                mid += wi * res;
                wm += wi;
            } else {
                ends += wi * res;
                we += wi;
            }
        }
        double bow = fabs(mid / wm - ends / we), sd = sqrt(1.0 / wm + 1.0 / we);
        if (bow > p->bow_sigmas * sd && bow > p->bow_min)
            return -1;
    }
    /* Residuals larger than the noise model says (walls are not perfectly
     * flat, beams not perfectly modelled) widen the covariance. */
    double scale = n > 2 ? chi2 / (n - 2) : 1.0;
    if (scale < 1.0)
        scale = 1.0;
    double va = scale / stt;
    double vd = scale / sw;
    out->rho = rho;
    out->alpha = alpha;
    out->cov[0] = vd + tbar * tbar * va + p->line_sigma_rho_min * p->line_sigma_rho_min;
    out->cov[1] = out->cov[2] = tbar * va;
    out->cov[3] = va + p->line_sigma_alpha_min * p->line_sigma_alpha_min;
    double t0 = -pts[i0].x * s + pts[i0].y * c, t1 = -pts[i1].x * s + pts[i1].y * c;
    out->a = (cdsr_vec2_t){rho * c - t0 * s, rho * s + t0 * c};
    out->b = (cdsr_vec2_t){rho * c - t1 * s, rho * s + t1 * c};
    out->npoints = n;
    out->first = pts[i0].index;
    out->last = pts[i1].index;
    if (fabs(t1 - t0) < p->min_length)
        return -1;
    return 0;
}

int cdsr_slam_scan_check(const cdsr_slam_scan_t *scan, char *err, size_t errlen)
{
    if (scan->nranges < 1 || scan->nranges > CDSR_SLAM_MAX_BEAMS) {
        snprintf(err, errlen, "scan: nranges %d outside 1..%d", scan->nranges, CDSR_SLAM_MAX_BEAMS);
        return -1;
    }
    if (!scan->ranges) {
        snprintf(err, errlen, "scan: ranges is NULL");
        return -1;
    }
    if (!isfinite(scan->angle_min) || !isfinite(scan->angle_step) || !(scan->angle_step > 0) ||
        !isfinite(scan->range_max) || !(scan->range_max > 0)) {
        snprintf(err, errlen, "scan: angle_min/angle_step/range_max not finite and positive");
        return -1;
    }
    return 0;
}

/* A scan's points, index ranges and fit weights, ~420 KB at CDSR_SLAM_MAX_BEAMS: on the
 * heap, not a thread's stack. */
typedef struct {
    point_t pts[CDSR_SLAM_MAX_BEAMS], tmp[CDSR_SLAM_MAX_BEAMS];
    int seg0[CDSR_SLAM_MAX_BEAMS], seg1[CDSR_SLAM_MAX_BEAMS], st0[CDSR_SLAM_MAX_BEAMS], st1[CDSR_SLAM_MAX_BEAMS];
    double weight[CDSR_SLAM_MAX_BEAMS];
} extract_work_t;

static int extract(const cdsr_slam_params_t *p, const cdsr_slam_scan_t *scan, cdsr_pose2_t sensor,
                   cdsr_slam_line_t *lines, int max_lines, extract_work_t *w);

int cdsr_slam_extract(const cdsr_slam_params_t *p, const cdsr_slam_scan_t *scan,
                      cdsr_pose2_t sensor, cdsr_slam_line_t *lines, int max_lines,
                      char *err, size_t errlen)
{
    if (cdsr_slam_scan_check(scan, err, errlen) < 0)
        return -1;
    if (max_lines < 0 || max_lines > CDSR_SLAM_MAX_LINES) {
        snprintf(err, errlen, "extract: max_lines %d outside 0..%d", max_lines, CDSR_SLAM_MAX_LINES);
        return -1;
    }
    extract_work_t *w = malloc(sizeof *w);
    if (!w) {
        snprintf(err, errlen, "extract: out of memory");
        return -1;
    }
    int n = extract(p, scan, sensor, lines, max_lines, w);
    free(w);
    return n;
}

static int extract(const cdsr_slam_params_t *p, const cdsr_slam_scan_t *scan, cdsr_pose2_t sensor,
                   cdsr_slam_line_t *lines, int max_lines, extract_work_t *w)
{
    point_t *pts = w->pts;
    int npts = 0;
    double rmax = scan->range_max < p->line_range_max ? scan->range_max : p->line_range_max;
    double cs = cos(sensor.theta), ss = sin(sensor.theta);
    for (int i = 0; i < scan->nranges; i++) {
        double r = scan->ranges[i];
        if (!isfinite(r) || r <= p->range_min || r >= rmax || r >= scan->range_max)
            continue;
        double a = scan->angle_min + i * scan->angle_step;
        double lx = r * cos(a), ly = r * sin(a);
        pts[npts] = (point_t){sensor.x + cs * lx - ss * ly, sensor.y + ss * lx + cs * ly, r,
                              a + sensor.theta, i};
        npts++;
    }
    /* A scan all the way round has no first beam: start it where the
     * clusters would break anyway (the widest gap) or, in a closed room,
     * at the sharpest corner, so that no wall is cut in two at beam 0. */
    if (npts > 2 * p->min_points && scan->angle_step * scan->nranges >= 2 * M_PI - 1e-6) {
        int start = 0;
        double widest = -1;
        for (int i = 0; i < npts; i++) {
            const point_t *u = &pts[(i + npts - 1) % npts], *v = &pts[i];
            double g = hypot(v->x - u->x, v->y - u->y);
            if (g > widest) {
                widest = g;
                start = i;
            }
        }
        const point_t *u = &pts[(start + npts - 1) % npts];
        if (widest <= p->max_gap || widest <= p->gap_factor * u->r * scan->angle_step) {
            int w = p->min_points / 2 > 1 ? p->min_points / 2 : 1;
            double sharpest = -1;
            for (int i = 0; i < npts; i++) {
                const point_t *a = &pts[(i + npts - w) % npts], *b = &pts[(i + w) % npts], *c = &pts[i];
                double dx = b->x - a->x, dy = b->y - a->y, len = hypot(dx, dy);
                double d = len > 0 ? fabs((c->x - a->x) * dy - (c->y - a->y) * dx) / len : 0;
                if (d > sharpest) {
                    sharpest = d;
                    start = i;
                }
            }
        }
        if (start > 0) {
            point_t *tmp = w->tmp;
            for (int i = 0; i < npts; i++)
                tmp[i] = pts[(start + i) % npts];
            memcpy(pts, tmp, sizeof pts[0] * (size_t)npts);
        }
    }
    /* Segments as index ranges into pts; a stack of ranges still to split. */
    int *seg0 = w->seg0, *seg1 = w->seg1, nseg = 0;
    int *st0 = w->st0, *st1 = w->st1;
    int c0 = 0;
    while (c0 < npts) {
        int c1 = c0;
        while (c1 + 1 < npts) {
            double gap = hypot(pts[c1 + 1].x - pts[c1].x, pts[c1 + 1].y - pts[c1].y);
            int missed = (pts[c1 + 1].index - pts[c1].index + scan->nranges) % scan->nranges;
            double spacing = p->gap_factor * pts[c1].r * scan->angle_step * missed;
            if (gap > p->max_gap && gap > spacing)
                break;
            c1++;
        }
        int first_of_cluster = nseg;
        if (c1 - c0 + 1 >= p->min_points) {
            /* Iterative end-point fit; ranges pop left first so segments
             * come out in beam order. */
            int nst = 0;
            st0[nst] = c0;
            st1[nst] = c1;
            nst++;
            while (nst > 0) {
                nst--;
                int i0 = st0[nst], i1 = st1[nst];
                int at = i0;
                double d = i1 - i0 >= 2 ? chord_farthest(pts, i0, i1, &at) : 0;
                if (d > p->split_dist && at > i0 && at < i1) {
                    st0[nst] = at + 1;
                    st1[nst] = i1;
                    nst++;
                    st0[nst] = i0;
                    st1[nst] = at;
                    nst++;
                } else {
                    seg0[nseg] = i0;
                    seg1[nseg] = i1;
                    nseg++;
                }
            }
            /* Merge neighbours that one line fits within split_dist. */
            int k = first_of_cluster;
            for (int j = first_of_cluster + 1; j < nseg; j++) {
                if (max_residual(pts, seg0[k], seg1[j]) <= p->split_dist) {
                    seg1[k] = seg1[j];
                } else {
                    k++;
                    seg0[k] = seg0[j];
                    seg1[k] = seg1[j];
                }
            }
            nseg = k + 1;
            /* The split point is the farthest from a chord, which at a corner
             * may be a point just past it: move each boundary to where the
             * points near it fit the neighbouring lines best. */
            for (int j = first_of_cluster; j + 1 < nseg; j++)
                refine_boundary(pts, &seg1[j], &seg0[j + 1], seg0[j], seg1[j + 1]);
        }
        c0 = c1 + 1;
    }
    int n = 0;
    for (int j = 0; j < nseg && n < max_lines; j++) {
        if (seg1[j] - seg0[j] + 1 < p->min_points)
            continue;
        if (fit_line(p, pts, seg0[j], seg1[j], w->weight, &lines[n]) == 0)
            n++;
    }
    return n;
}
