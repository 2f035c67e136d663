/* Point map on a hashed grid and point-to-line ICP (Gauss-Newton, Huber). */
#include "icp.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define TABLE_BITS 19

typedef struct {
    int32_t ix, iy;
    float x, y, nx, ny;
    int32_t key;    /* the keyframe it came from first */
    int32_t cnt;    /* points summed (accumulating maps) */
    float sx, sy, sxx, sxy, syy; /* their sums, relative to the cell's corner */
} cell_t;

struct cdsr_slam_icp {
    double cell;
    int n;
    cell_t *pts;
    int32_t *table; /* index into pts, -1 empty; 2x the points, linear probing */
    int accum_keys; /* 0: a cell keeps its first point; else see cdsr_slam_icp_accumulate() */
    int nkeys, capkeys;
    double (*key_cov)[9]; /* each keyframe's pose covariance when it was inserted */
};

static uint32_t hash(int32_t ix, int32_t iy)
{
    uint32_t h = (uint32_t)ix * 73856093u ^ (uint32_t)iy * 19349663u;
    return (h * 2654435761u) >> (32 - TABLE_BITS);
}

cdsr_slam_icp_t *cdsr_slam_icp_new(double cell)
{
    cdsr_slam_icp_t *m = calloc(1, sizeof *m);
    if (!m)
        return NULL;
    m->cell = cell;
    m->pts = malloc(sizeof *m->pts * CDSR_SLAM_ICP_MAX_POINTS);
    m->table = malloc(sizeof *m->table << TABLE_BITS);
    if (!m->pts || !m->table) {
        cdsr_slam_icp_free(m);
        return NULL;
    }
    memset(m->table, 0xff, sizeof *m->table << TABLE_BITS);
    return m;
}

void cdsr_slam_icp_free(cdsr_slam_icp_t *m)
{
    if (!m)
        return;
    free(m->pts);
    free(m->table);
    free(m->key_cov);
    free(m);
}

int cdsr_slam_icp_npoints(const cdsr_slam_icp_t *m) { return m->n; }
int cdsr_slam_icp_nkeys(const cdsr_slam_icp_t *m) { return m->nkeys; }

void cdsr_slam_icp_accumulate(cdsr_slam_icp_t *m, int keys) { m->accum_keys = keys > 0 ? keys : 0; }

static const cell_t *find(const cdsr_slam_icp_t *m, int32_t ix, int32_t iy, uint32_t *slot)
{
    uint32_t h = hash(ix, iy), mask = (1u << TABLE_BITS) - 1;
    for (;; h = (h + 1) & mask) {
        int32_t k = m->table[h];
        if (k < 0) {
            if (slot)
                *slot = h;
            return NULL;
        }
        if (m->pts[k].ix == ix && m->pts[k].iy == iy)
            return &m->pts[k];
    }
}

int cdsr_slam_icp_points(const cdsr_slam_params_t *p, const cdsr_slam_scan_t *scan, cdsr_pose2_t sensor,
                         double *xy, double *nxy)
{
    double rmax = scan->range_max < p->range_use_max ? scan->range_max : p->range_use_max;
    double cs = cos(sensor.theta), ss = sin(sensor.theta);
    /* 64 KB of points: on the heap, not a thread's stack */
    double *px = malloc(2 * CDSR_SLAM_MAX_BEAMS * sizeof *px);
    if (!px)
        return -1;
    double *py = px + CDSR_SLAM_MAX_BEAMS;
    int np = 0;
    for (int i = 0; i < scan->nranges; i++) {
        double r = scan->ranges[i];
        if (!isfinite(r) || r <= p->range_min || r >= rmax)
            continue;
        double a = scan->angle_min + i * scan->angle_step;
        double lx = r * cos(a), ly = r * sin(a);
        px[np] = sensor.x + cs * lx - ss * ly;
        py[np] = sensor.y + ss * lx + cs * ly;
        np++;
    }
    /* Normal from the neighbours within icp_normal_radius (scan order). */
    int n = 0;
    double rad2 = p->icp_normal_radius * p->icp_normal_radius;
    for (int i = 0; i < np; i++) {
        double mx = 0, my = 0;
        int k = 0, lo = i, hi = i;
        while (lo > 0 && i - lo < p->icp_normal_beams && (px[lo - 1] - px[i]) * (px[lo - 1] - px[i]) + (py[lo - 1] - py[i]) * (py[lo - 1] - py[i]) < rad2)
            lo--;
        while (hi + 1 < np && hi - i < p->icp_normal_beams && (px[hi + 1] - px[i]) * (px[hi + 1] - px[i]) + (py[hi + 1] - py[i]) * (py[hi + 1] - py[i]) < rad2)
            hi++;
        if (hi - lo < 2)
            continue;
        for (int j = lo; j <= hi; j++, k++) {
            mx += px[j];
            my += py[j];
        }
        mx /= k;
        my /= k;
        double sxx = 0, syy = 0, sxy = 0;
        for (int j = lo; j <= hi; j++) {
            sxx += (px[j] - mx) * (px[j] - mx);
            syy += (py[j] - my) * (py[j] - my);
            sxy += (px[j] - mx) * (py[j] - my);
        }
        double a = 0.5 * atan2(-2.0 * sxy, syy - sxx);
        xy[2 * n] = px[i];
        xy[2 * n + 1] = py[i];
        nxy[2 * n] = cos(a);
        nxy[2 * n + 1] = sin(a);
        n++;
    }
    free(px);
    return n;
}

/* A cell's point and normal from the points summed in it and its eight
 * neighbours: the mean of its own points, the normal of the 3x3 patch's
 * scatter (a patch of 3 cells spans a wall far longer than the noise is
 * wide, where one scan's few neighbouring returns do not). */
static void refit(cdsr_slam_icp_t *m, cell_t *c)
{
    double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0;
    for (int dx = -1; dx <= 1; dx++)
        for (int dy = -1; dy <= 1; dy++) {
            const cell_t *q = find(m, c->ix + dx, c->iy + dy, NULL);
            if (!q || q->cnt == 0)
                continue;
            /* Sums are relative to each cell's corner: shift to c's. */
            double ox = dx * m->cell, oy = dy * m->cell;
            sx += q->sx + q->cnt * ox;
            sy += q->sy + q->cnt * oy;
            sxx += q->sxx + 2 * ox * q->sx + q->cnt * ox * ox;
            syy += q->syy + 2 * oy * q->sy + q->cnt * oy * oy;
            sxy += q->sxy + ox * q->sy + oy * q->sx + q->cnt * ox * oy;
            n += q->cnt;
        }
    double x0 = c->ix * m->cell, y0 = c->iy * m->cell;
    c->x = (float)(x0 + c->sx / c->cnt);
    c->y = (float)(y0 + c->sy / c->cnt);
    if (n < 5)
        return;
    double mx = sx / n, my = sy / n;
    double cxx = sxx / n - mx * mx, cyy = syy / n - my * my, cxy = sxy / n - mx * my;
    double a = 0.5 * atan2(-2.0 * cxy, cyy - cxx);
    double nx = cos(a), ny = sin(a);
    /* Keep the side the scans saw it from. */
    if (nx * c->nx + ny * c->ny < 0) {
        nx = -nx;
        ny = -ny;
    }
    c->nx = (float)nx;
    c->ny = (float)ny;
    /* A wall as noisy as its cells are wide fills a band of them, each
     * mean on its own side: put the point on the patch's line. */
    {
        double d = nx * (c->x - (x0 + mx)) + ny * (c->y - (y0 + my));
        c->x = (float)(c->x - d * nx);
        c->y = (float)(c->y - d * ny);
    }
}

int cdsr_slam_icp_insert(cdsr_slam_icp_t *m, cdsr_pose2_t pose, const double pose_cov[9], const double *xy,
                         const double *nxy, int n)
{
    if (m->nkeys == m->capkeys) {
        int cap = m->capkeys ? 2 * m->capkeys : 256;
        double(*k)[9] = realloc(m->key_cov, sizeof *k * (size_t)cap);
        if (!k)
            return -1;
        m->key_cov = k;
        m->capkeys = cap;
    }
    int key = m->nkeys++;
    memcpy(m->key_cov[key], pose_cov, sizeof m->key_cov[key]);
    double c = cos(pose.theta), s = sin(pose.theta);
    int32_t touched[CDSR_SLAM_MAX_BEAMS];
    int nt = 0;
    for (int i = 0; i < n && m->n < CDSR_SLAM_ICP_MAX_POINTS; i++) {
        double x = pose.x + c * xy[2 * i] - s * xy[2 * i + 1];
        double y = pose.y + s * xy[2 * i] + c * xy[2 * i + 1];
        int32_t ix = (int32_t)floor(x / m->cell), iy = (int32_t)floor(y / m->cell);
        uint32_t slot;
        cell_t *q = (cell_t *)find(m, ix, iy, &slot);
        if (!q) {
            m->table[slot] = m->n;
            q = &m->pts[m->n++];
            *q = (cell_t){ix, iy, (float)x, (float)y, (float)(c * nxy[2 * i] - s * nxy[2 * i + 1]),
                          (float)(s * nxy[2 * i] + c * nxy[2 * i + 1]), key, 0, 0, 0, 0, 0, 0};
        } else if (!m->accum_keys || key - q->key > m->accum_keys) {
            /* Seen long before: the early points stay as they were, so
             * that coming back to them closes the loop. */
            continue;
        }
        if (!m->accum_keys)
            continue;
        double lx = x - ix * m->cell, ly = y - iy * m->cell;
        q->cnt++;
        q->sx += (float)lx;
        q->sy += (float)ly;
        q->sxx += (float)(lx * lx);
        q->sxy += (float)(lx * ly);
        q->syy += (float)(ly * ly);
        if (nt < CDSR_SLAM_MAX_BEAMS)
            touched[nt++] = (int32_t)(q - m->pts);
    }
    /* Each touched cell and its neighbours see new sums; refitting the
     * touched ones is enough: a neighbour is refitted when it is hit. */
    for (int k = 0; k < nt; k++)
        refit(m, &m->pts[touched[k]]);
    return 0;
}

/* Where a moved cell goes: the cell its point lies in, else the free one
 * of the eight around it whose centre is nearest the point (a match looks
 * at the cells around a point's own, so it still finds it there), else
 * nowhere (0). A cell's first point is anywhere in it, so moving every
 * point by a few centimetres puts a good share of them into cells whose
 * own point stayed: on simul's first loop, 40% of the map. */
static int place_moved(const cdsr_slam_icp_t *m, double x, double y, int32_t *ix, int32_t *iy, uint32_t *slot)
{
    int32_t cx = (int32_t)floor(x / m->cell), cy = (int32_t)floor(y / m->cell);
    double best = INFINITY;
    for (int dx = -1; dx <= 1; dx++)
        for (int dy = -1; dy <= 1; dy++) {
            uint32_t h;
            if (find(m, cx + dx, cy + dy, &h))
                continue;
            double ex = (cx + dx + 0.5) * m->cell - x, ey = (cy + dy + 0.5) * m->cell - y;
            double d = (dx || dy) ? ex * ex + ey * ey : -1; /* its own cell first */
            if (d < best) {
                best = d;
                *ix = cx + dx;
                *iy = cy + dy;
                *slot = h;
            }
        }
    return best < INFINITY;
}

int cdsr_slam_icp_move(cdsr_slam_icp_t *m, const cdsr_pose2_t *move, int nmove)
{
    if (nmove < 1)
        return 0;
    memset(m->table, 0xff, sizeof *m->table << TABLE_BITS);
    int kept = 0, dropped = 0;
    for (int i = 0; i < m->n; i++) {
        cell_t q = m->pts[i];
        cdsr_pose2_t mv = move[q.key < 0 ? 0 : q.key >= nmove ? nmove - 1 : q.key];
        double c = cos(mv.theta), s = sin(mv.theta);
        double x = c * q.x - s * q.y + mv.x, y = s * q.x + c * q.y + mv.y;
        int32_t ix = 0, iy = 0;
        uint32_t slot = 0;
        if (!place_moved(m, x, y, &ix, &iy, &slot)) {
            dropped++; /* earlier keyframes' cells all around: they stay, as insert keeps them */
            continue;
        }
        if (q.cnt > 0) {
            /* The sums are of points relative to the cell's corner: with
             * r = p - corner, the moved r' = R r + d, d the old corner
             * moved less the new corner. */
            double cx = q.ix * m->cell, cy = q.iy * m->cell;
            double dx = c * cx - s * cy + mv.x - ix * m->cell, dy = s * cx + c * cy + mv.y - iy * m->cell;
            double rx = c * q.sx - s * q.sy, ry = s * q.sx + c * q.sy; /* R s */
            double Sxx = c * c * q.sxx - 2 * c * s * q.sxy + s * s * q.syy;
            double Syy = s * s * q.sxx + 2 * c * s * q.sxy + c * c * q.syy;
            double Sxy = c * s * (q.sxx - q.syy) + (c * c - s * s) * q.sxy;
            q.sxx = (float)(Sxx + 2 * rx * dx + q.cnt * dx * dx);
            q.syy = (float)(Syy + 2 * ry * dy + q.cnt * dy * dy);
            q.sxy = (float)(Sxy + rx * dy + ry * dx + q.cnt * dx * dy);
            q.sx = (float)(rx + q.cnt * dx);
            q.sy = (float)(ry + q.cnt * dy);
        }
        double nx = c * q.nx - s * q.ny, ny = s * q.nx + c * q.ny;
        q.x = (float)x;
        q.y = (float)y;
        q.nx = (float)nx;
        q.ny = (float)ny;
        q.ix = ix;
        q.iy = iy;
        m->table[slot] = kept;
        m->pts[kept++] = q;
    }
    m->n = kept;
    return dropped;
}

static int solve3(const double A[9], const double b[3], double x[3])
{
    double det = A[0] * (A[4] * A[8] - A[5] * A[7]) - A[1] * (A[3] * A[8] - A[5] * A[6]) +
                 A[2] * (A[3] * A[7] - A[4] * A[6]);
    if (!(fabs(det) > 1e-18))
        return -1;
    double inv[9] = {A[4] * A[8] - A[5] * A[7], A[2] * A[7] - A[1] * A[8], A[1] * A[5] - A[2] * A[4],
                     A[5] * A[6] - A[3] * A[8], A[0] * A[8] - A[2] * A[6], A[2] * A[3] - A[0] * A[5],
                     A[3] * A[7] - A[4] * A[6], A[1] * A[6] - A[0] * A[7], A[0] * A[4] - A[1] * A[3]};
    for (int i = 0; i < 3; i++)
        x[i] = (inv[3 * i] * b[0] + inv[3 * i + 1] * b[1] + inv[3 * i + 2] * b[2]) / det;
    return 0;
}

/* The k-th smallest of a[0..n-1] (reorders a); Hoare's selection. */
static double select_kth(double *a, int n, int k)
{
    int lo = 0, hi = n - 1;
    while (lo < hi) {
        double pivot = a[(lo + hi) / 2];
        int i = lo, j = hi;
        while (i <= j) {
            while (a[i] < pivot)
                i++;
            while (a[j] > pivot)
                j--;
            if (i <= j) {
                double t = a[i];
                a[i++] = a[j];
                a[j--] = t;
            }
        }
        if (k <= j)
            hi = j;
        else if (k >= i)
            lo = i;
        else
            break;
    }
    return a[k];
}

/* The weight of a residual r under the loss of scale c: Huber's is 1 inside
 * c and falls as c/|r|; Cauchy's falls as 1/(1 + (r/c)^2), so that far
 * outliers (clutter, spurious returns, a door opened since) count for
 * almost nothing instead of pulling linearly. */
static double loss_weight(int loss, double r, double c)
{
    double ar = fabs(r);
    if (loss == 1)
        return 1.0 / (1.0 + (ar / c) * (ar / c));
    return ar <= c ? 1.0 : c / ar;
}

/* A dense scanner gives more points than the pose needs: the cost stays
 * that of icp_max_points. */
static int point_stride(const cdsr_slam_params_t *p, int n)
{
    int stride = p->icp_stride;
    if (p->icp_max_points > 0 && (n + p->icp_max_points - 1) / p->icp_max_points > stride)
        stride = (n + p->icp_max_points - 1) / p->icp_max_points;
    return stride;
}

/* The map cell nearest (wx, wy) among the (2 win + 1)^2 around it. */
static const cell_t *nearest(const cdsr_slam_icp_t *m, double wx, double wy, int win)
{
    int32_t ix = (int32_t)floor(wx / m->cell), iy = (int32_t)floor(wy / m->cell);
    const cell_t *best = NULL;
    double bd = INFINITY;
    for (int dx = -win; dx <= win; dx++)
        for (int dy = -win; dy <= win; dy++) {
            const cell_t *q = find(m, ix + dx, iy + dy, NULL);
            if (!q)
                continue;
            double d = (q->x - wx) * (q->x - wx) + (q->y - wy) * (q->y - wy);
            if (d < bd) {
                bd = d;
                best = q;
            }
        }
    return best;
}

/* The distances of the points (every stride-th) at pose from their nearest
 * cell's line, into r, and (keys not NULL) that cell's keyframe; returns
 * how many had a cell near. */
static int distances(const cdsr_slam_icp_t *m, const cdsr_slam_params_t *p, cdsr_pose2_t pose, const double *xy,
                     int n, double *r, int *keys)
{
    int stride = point_stride(p, n), k = 0;
    double c = cos(pose.theta), s = sin(pose.theta);
    for (int i = 0; i < n; i += stride) {
        double lx = xy[2 * i], ly = xy[2 * i + 1];
        double wx = pose.x + c * lx - s * ly, wy = pose.y + s * lx + c * ly;
        const cell_t *q = nearest(m, wx, wy, 1);
        if (!q)
            continue;
        if (keys)
            keys[k] = q->key;
        r[k++] = fabs(q->nx * (wx - q->x) + q->ny * (wy - q->y));
    }
    return k;
}

int cdsr_slam_icp_inliers(const cdsr_slam_icp_t *m, const cdsr_slam_params_t *p, cdsr_pose2_t pose,
                          const double *xy, int n, double tol)
{
    double r[CDSR_SLAM_MAX_BEAMS];
    int k = distances(m, p, pose, xy, n, r, NULL), in = 0;
    for (int i = 0; i < k; i++)
        in += r[i] <= tol;
    return in;
}

static double select_kth(double *a, int n, int k);

int cdsr_slam_icp_old_matches(const cdsr_slam_icp_t *m, const cdsr_slam_params_t *p, cdsr_pose2_t pose,
                              const double *xy, int n, double tol, int before, int *median_key)
{
    /* The old keys go over r (k <= i): one array less on the stack. */
    double r[CDSR_SLAM_MAX_BEAMS], *keys = r;
    int kk[CDSR_SLAM_MAX_BEAMS], nd = distances(m, p, pose, xy, n, r, kk), k = 0;
    for (int i = 0; i < nd; i++)
        if (kk[i] < before && r[i] <= tol)
            keys[k++] = kk[i];
    *median_key = k > 0 ? (int)select_kth(keys, k, k / 2) : -1;
    return k;
}

double cdsr_slam_icp_residual_sigma(const cdsr_slam_icp_t *m, const cdsr_slam_params_t *p, cdsr_pose2_t pose,
                                    const double *xy, int n)
{
    double r[CDSR_SLAM_MAX_BEAMS];
    int k = distances(m, p, pose, xy, n, r, NULL);
    return k > 0 ? 1.4826 * select_kth(r, k, k / 2) : 0;
}

int cdsr_slam_icp_align(const cdsr_slam_icp_t *m, const cdsr_slam_params_t *p, cdsr_pose2_t guess,
                        const double *xy, int n, cdsr_pose2_t *out, double cov[9])
{
    cdsr_pose2_t x = guess;
    double H[9] = {0}, sse = 0, map_cov[9] = {0}, wsum = 0;
    int used = 0;
    /* The loss's scale follows the residuals when icp_scale_mad is set: a
     * fixed scale fit for 1 cm range noise treats every point of a 10 cm
     * noisy scan as an outlier. */
    double scale = p->icp_huber, absr[CDSR_SLAM_MAX_BEAMS];
    int stride = point_stride(p, n);
    for (int it = 0; it < p->icp_max_iter; it++) {
        int win = it < 2 ? p->icp_search_cells : 1;
        double g[3] = {0, 0, 0};
        memset(H, 0, sizeof H);
        memset(map_cov, 0, sizeof map_cov);
        sse = 0;
        wsum = 0;
        used = 0;
        double c = cos(x.theta), s = sin(x.theta);
        for (int i = 0; i < n; i += stride) {
            double lx = xy[2 * i], ly = xy[2 * i + 1];
            double wx = x.x + c * lx - s * ly, wy = x.y + s * lx + c * ly;
            const cell_t *best = nearest(m, wx, wy, win);
            if (!best)
                continue;
            double r = best->nx * (wx - best->x) + best->ny * (wy - best->y);
            double J[3] = {best->nx, best->ny, best->nx * (-s * lx - c * ly) + best->ny * (c * lx - s * ly)};
            double w = loss_weight(p->icp_loss, r, scale);
            absr[used] = fabs(r);
            for (int a = 0; a < 3; a++) {
                g[a] += w * J[a] * r;
                for (int b = 0; b < 3; b++)
                    H[3 * a + b] += w * J[a] * J[b];
            }
            sse += w * r * r;
            for (int a = 0; a < 9; a++)
                map_cov[a] += w * m->key_cov[best->key][a];
            wsum += w;
            used++;
        }
        if (used < p->icp_min_points)
            return -1;
        if (p->icp_scale_mad > 0) {
            double sigma = 1.4826 * select_kth(absr, used, used / 2);
            scale = fmax(p->icp_huber, p->icp_scale_mad * sigma);
        }
        double Hd[9];
        memcpy(Hd, H, sizeof H);
        /* A little damping keeps a corridor's unconstrained direction put. */
        for (int a = 0; a < 3; a++)
            Hd[4 * a] += 1e-3 * (H[0] + H[4] + H[8]) / 3 + 1e-9;
        double d[3], mg[3] = {-g[0], -g[1], -g[2]};
        if (solve3(Hd, mg, d) < 0)
            return -1;
        x.x += d[0];
        x.y += d[1];
        x.theta = cdsr_angle_wrap(x.theta + d[2]);
        if (fabs(d[0]) + fabs(d[1]) < 5e-4 && fabs(d[2]) < 5e-5)
            break;
    }
    /* Residual scale, floored, times an inflation for the correlation
     * between neighbouring points and cells. */
    double s2 = used > 3 ? sse / (used - 3) : 1.0;
    if (s2 < p->icp_sigma_min * p->icp_sigma_min)
        s2 = p->icp_sigma_min * p->icp_sigma_min;
    s2 *= p->icp_cov_scale;
    double Hr[9];
    memcpy(Hr, H, sizeof H);
    for (int a = 0; a < 3; a++)
        Hr[4 * a] += 1e-6 * (H[0] + H[4] + H[8]) + 1e-9;
    for (int k = 0; k < 3; k++) {
        double e[3] = {k == 0, k == 1, k == 2}, col[3];
        if (solve3(Hr, e, col) < 0)
            return -1;
        for (int a = 0; a < 3; a++)
            cov[3 * a + k] = col[a] * s2;
    }
    /* The result is the pose relative to the map's points, which are no
     * surer than the keyframe poses they were put in at: add those poses'
     * mean covariance, so that a map drifted with its keyframes does not make
     * the filter overconfident, and returning to points laid down early, with
     * a small covariance, pulls a drifted pose back (loop closure). */
    if (p->icp_map_cov > 0 && wsum > 0)
        for (int a = 0; a < 9; a++)
            cov[a] += p->icp_map_cov * map_cov[a] / wsum;
    *out = x;
    return 0;
}
