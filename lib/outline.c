#include "outline.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

/* The grid is padded by one empty cell on every side, so that the outside
 * is one connected ring and no neighbour test leaves the array. */
typedef struct {
    int w, h;       /* padded: nx + 2, ny + 2 */
    uint8_t *in;    /* w * h */
    int *queue;     /* w * h */
} mask_t;

static int at(const mask_t *m, int x, int y) { return y * m->w + x; }

/* The weight of padded cell (x, y), inside the grid. */
static double weight_of(const cdsr_outline_grid_t *g, const double *weight, int x, int y)
{
    return weight[(y - 1) * g->nx + (x - 1)];
}

/* Labels the components of marked cells (8-connected: cells that touch
 * at a corner are one region, joined below) and keeps the heaviest. */
static void keep_heaviest(mask_t *m, const cdsr_outline_grid_t *g, const double *weight, int *label)
{
    int nlabels = 0, best = -1;
    double best_mass = 0;
    for (int k = 0; k < m->w * m->h; k++)
        label[k] = -1;
    for (int y = 1; y <= g->ny; y++)
        for (int x = 1; x <= g->nx; x++) {
            int s = at(m, x, y);
            if (label[s] >= 0 || !(weight_of(g, weight, x, y) > 0))
                continue;
            int head = 0, tail = 0, id = nlabels++;
            double mass = 0;
            label[s] = id;
            m->queue[tail++] = s;
            while (head < tail) {
                int c = m->queue[head++], cx = c % m->w, cy = c / m->w;
                mass += weight_of(g, weight, cx, cy);
                for (int q = 0; q < 9; q++) {
                    int nx = cx + q % 3 - 1, ny = cy + q / 3 - 1;
                    if (nx < 1 || ny < 1 || nx > g->nx || ny > g->ny)
                        continue;
                    int n = at(m, nx, ny);
                    if (label[n] < 0 && weight_of(g, weight, nx, ny) > 0) {
                        label[n] = id;
                        m->queue[tail++] = n;
                    }
                }
            }
            if (best < 0 || mass > best_mass) /* ties: the first in scan order */
                best = id, best_mass = mass;
        }
    for (int k = 0; k < m->w * m->h; k++)
        m->in[k] = best >= 0 && label[k] == best;
}

/* Marks every unmarked cell the padding ring cannot reach (4-connected):
 * the holes. Returns whether any was marked. */
static int fill_holes(mask_t *m, uint8_t *outside)
{
    memset(outside, 0, (size_t)m->w * m->h);
    int head = 0, tail = 0;
    outside[0] = 1;
    m->queue[tail++] = 0;
    while (head < tail) {
        int c = m->queue[head++], cx = c % m->w, cy = c / m->w;
        const int nb[4][2] = {{cx + 1, cy}, {cx - 1, cy}, {cx, cy + 1}, {cx, cy - 1}};
        for (int q = 0; q < 4; q++) {
            int nx = nb[q][0], ny = nb[q][1];
            if (nx < 0 || ny < 0 || nx >= m->w || ny >= m->h)
                continue;
            int n = at(m, nx, ny);
            if (!outside[n] && !m->in[n]) {
                outside[n] = 1;
                m->queue[tail++] = n;
            }
        }
    }
    int changed = 0;
    for (int k = 0; k < m->w * m->h; k++)
        if (!m->in[k] && !outside[k])
            m->in[k] = 1, changed = 1;
    return changed;
}

/* Closes each 2 x 2 block whose marked cells touch only at a corner by
 * marking the heavier of its two unmarked cells (both lie inside the
 * grid, between the marked two). Returns whether any was marked. */
static int close_pinches(mask_t *m, const cdsr_outline_grid_t *g, const double *weight)
{
    int changed = 0;
    for (int y = 0; y + 1 < m->h; y++)
        for (int x = 0; x + 1 < m->w; x++) {
            int a = m->in[at(m, x, y)], b = m->in[at(m, x + 1, y)];
            int c = m->in[at(m, x, y + 1)], d = m->in[at(m, x + 1, y + 1)];
            if (a && d && !b && !c) {
                bool right = weight_of(g, weight, x + 1, y) >= weight_of(g, weight, x, y + 1);
                m->in[right ? at(m, x + 1, y) : at(m, x, y + 1)] = 1;
                changed = 1;
            } else if (b && c && !a && !d) {
                bool left = weight_of(g, weight, x, y) >= weight_of(g, weight, x + 1, y + 1);
                m->in[left ? at(m, x, y) : at(m, x + 1, y + 1)] = 1;
                changed = 1;
            }
        }
    return changed;
}

/* Directions east, north, west, south; the cells left and right of the
 * unit edge leaving lattice point (x, y) that way (cell (i, j) has its
 * smallest corner at lattice point (i, j)). */
static const int step[4][2] = {{1, 0}, {0, 1}, {-1, 0}, {0, -1}};
static const int left_cell[4][2] = {{0, 0}, {-1, 0}, {-1, -1}, {0, -1}};
static const int right_cell[4][2] = {{0, -1}, {0, 0}, {-1, 0}, {-1, -1}};

static int edge_ok(const mask_t *m, int x, int y, int d)
{
    int lx = x + left_cell[d][0], ly = y + left_cell[d][1], rx = x + right_cell[d][0], ry = y + right_cell[d][1];
    int l = lx >= 0 && ly >= 0 && lx < m->w && ly < m->h && m->in[at(m, lx, ly)];
    int r = rx >= 0 && ry >= 0 && rx < m->w && ry < m->h && m->in[at(m, rx, ry)];
    return l && !r;
}

/* The corners of the boundary, counter-clockwise (the region on the left),
 * as padded lattice points into pts (room for w * h); returns how many, or
 * -1 when the walk does not close (not well-composed: a bug). */
static int trace(const mask_t *m, int (*pts)[2])
{
    int sx = -1, sy = -1;
    for (int k = 0; k < m->w * m->h && sx < 0; k++)
        if (m->in[k])
            sx = k % m->w, sy = k / m->w;
    if (sx < 0)
        return 0;
    /* the lowest row's first cell: its bottom edge runs east, the cell above */
    int x = sx, y = sy, d = 0, n = 0, limit = 4 * m->w * m->h;
    do {
        int nx = x + step[d][0], ny = y + step[d][1], nd = -1;
        for (int turn = 1; turn >= -1 && nd < 0; turn--) { /* left, straight, right */
            int e = (d + turn + 4) % 4;
            if (edge_ok(m, nx, ny, e))
                nd = e;
        }
        if (nd < 0 || --limit < 0)
            return -1;
        if (nd != d) {
            pts[n][0] = nx;
            pts[n][1] = ny;
            n++;
        }
        x = nx, y = ny, d = nd;
    } while (!(x == sx && y == sy && d == 0));
    return n;
}

/* Douglas-Peucker on the chain v[i..j] (j may be n, meaning v[0]): marks
 * the vertices kept. stack holds 2 n ints. */
static void simplify_chain(const cdsr_vec2_t *v, int n, int i, int j, double tol, uint8_t *keep, int *stack)
{
    int top = 0;
    stack[top++] = i;
    stack[top++] = j;
    while (top > 0) {
        int b = stack[--top], a = stack[--top];
        int far = -1;
        double fd = tol;
        for (int k = a + 1; k < b; k++) {
            double dist = cdsr_point_segment_dist(v[k], v[a], v[b % n]);
            if (dist > fd)
                fd = dist, far = k;
        }
        if (far < 0)
            continue;
        keep[far] = 1;
        stack[top++] = a;
        stack[top++] = far;
        stack[top++] = far;
        stack[top++] = b;
    }
}

static int simplify(const cdsr_vec2_t *v, int n, double tol, uint8_t *keep, int *stack, cdsr_polygon_t *out)
{
    memset(keep, 0, (size_t)n);
    int far = 0;
    double fd = -1;
    for (int k = 1; k < n; k++) {
        double d = cdsr_vec2_dist(v[k], v[0]);
        if (d > fd)
            fd = d, far = k;
    }
    keep[0] = keep[far] = 1;
    simplify_chain(v, n, 0, far, tol, keep, stack);
    simplify_chain(v, n, far, n, tol, keep, stack);
    out->n = 0;
    for (int k = 0; k < n; k++)
        if (keep[k]) {
            if (out->n == CDSR_POLYGON_MAX)
                return -1;
            out->v[out->n++] = v[k];
        }
    return out->n >= 3 && !cdsr_polygon_self_intersects(out) && cdsr_polygon_signed_area(out) > 0 ? 0 : -1;
}

int cdsr_outline_trace(const cdsr_outline_grid_t *g, const double *weight, cdsr_polygon_t *out)
{
    out->n = 0;
    if (g->nx <= 0 || g->ny <= 0 || !(g->cell > 0))
        return -1;
    mask_t m = {.w = g->nx + 2, .h = g->ny + 2};
    size_t cells = (size_t)m.w * m.h;
    m.in = calloc(cells, 1);
    m.queue = malloc(cells * sizeof *m.queue);
    int *label = malloc(cells * sizeof *label);
    uint8_t *outside = malloc(cells);
    int (*pts)[2] = malloc(cells * sizeof *pts);
    cdsr_vec2_t *v = malloc(cells * sizeof *v);
    uint8_t *keep = malloc(cells);
    int *stack = malloc(4 * cells * sizeof *stack);
    int rc = -1;
    if (!m.in || !m.queue || !label || !outside || !pts || !v || !keep || !stack)
        goto done;
    keep_heaviest(&m, g, weight, label);
    while (fill_holes(&m, outside) | close_pinches(&m, g, weight))
        ;
    int n = trace(&m, pts);
    if (n <= 0) {
        rc = n;
        goto done;
    }
    for (int k = 0; k < n; k++)
        v[k] = (cdsr_vec2_t){g->x0 + (pts[k][0] - 1) * g->cell, g->y0 + (pts[k][1] - 1) * g->cell};
    static const double tolerances[] = {1.0, 1.5, 2.25, 3.4, 5.1, 7.6};
    int ok = -1;
    for (size_t t = 0; t < sizeof tolerances / sizeof *tolerances && ok != 0; t++)
        ok = simplify(v, n, tolerances[t] * g->cell, keep, stack, out);
    if (ok != 0) /* a region of a few cells: its corners as they are */
        ok = simplify(v, n, 0, keep, stack, out);
    if (ok == 0) {
        rc = 0;
        for (size_t k = 0; k < cells; k++)
            rc += m.in[k];
    } else {
        out->n = 0;
    }
done:
    free(m.in);
    free(m.queue);
    free(label);
    free(outside);
    free(pts);
    free(v);
    free(keep);
    free(stack);
    return rc;
}
