/* Rows: same-type objects side by side along one of the room's axes
 * (qsr.h, "Rows"). The map is already in the room's canonical frame, so
 * "along an axis" is along x or y there, whatever the room's turn. */
#include "qsr.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* A uniform grid of the objects' bounding boxes, for "is anything on the
 * way between two centroids" without testing every object. */
typedef struct {
    double x0, y0, cell;
    int nx, ny;
    int *start, *items;       /* CSR: the objects whose box meets each cell */
    int *stamp;               /* per object, the last query that tested it */
    int query;
} grid_t;

typedef struct {
    double lo[2], hi[2];
} box_t;

static box_t box_of(const cdsr_polygon_t *p)
{
    box_t b = {{p->v[0].x, p->v[0].y}, {p->v[0].x, p->v[0].y}};
    for (int k = 1; k < p->n; k++) {
        b.lo[0] = fmin(b.lo[0], p->v[k].x);
        b.hi[0] = fmax(b.hi[0], p->v[k].x);
        b.lo[1] = fmin(b.lo[1], p->v[k].y);
        b.hi[1] = fmax(b.hi[1], p->v[k].y);
    }
    return b;
}

static int cell_index(const grid_t *g, double v, int axis)
{
    double o = axis == 0 ? g->x0 : g->y0;
    int n = axis == 0 ? g->nx : g->ny;
    int i = (int)floor((v - o) / g->cell);
    return i < 0 ? 0 : i >= n ? n - 1 : i;
}

static void grid_free(grid_t *g)
{
    free(g->start);
    free(g->items);
    free(g->stamp);
}

static int grid_build(grid_t *g, const cdsr_qsr_input_t *in, const box_t *boxes)
{
    int n = in->nobjects;
    memset(g, 0, sizeof *g);
    box_t all = boxes[0];
    for (int i = 1; i < n; i++)
        for (int a = 0; a < 2; a++) {
            all.lo[a] = fmin(all.lo[a], boxes[i].lo[a]);
            all.hi[a] = fmax(all.hi[a], boxes[i].hi[a]);
        }
    double w = all.hi[0] - all.lo[0], h = all.hi[1] - all.lo[1];
    /* About one cell per object, and never cells smaller than furniture. */
    g->cell = fmax(1.0, sqrt(w * h / n));
    g->x0 = all.lo[0];
    g->y0 = all.lo[1];
    g->nx = (int)(w / g->cell) + 1;
    g->ny = (int)(h / g->cell) + 1;
    size_t ncells = (size_t)g->nx * (size_t)g->ny;
    g->start = calloc(ncells + 1, sizeof *g->start);
    g->stamp = malloc((size_t)n * sizeof *g->stamp);
    if (!g->start || !g->stamp)
        return -1;
    for (int pass = 0; pass < 2; pass++) {
        for (int i = 0; i < n; i++) {
            int x0 = cell_index(g, boxes[i].lo[0], 0), x1 = cell_index(g, boxes[i].hi[0], 0);
            int y0 = cell_index(g, boxes[i].lo[1], 1), y1 = cell_index(g, boxes[i].hi[1], 1);
            for (int y = y0; y <= y1; y++)
                for (int x = x0; x <= x1; x++) {
                    size_t c = (size_t)y * (size_t)g->nx + (size_t)x;
                    if (pass == 0)
                        g->start[c + 1]++;
                    else
                        g->items[g->start[c]++] = i;
                }
        }
        if (pass == 0) {
            for (size_t c = 0; c < ncells; c++)
                g->start[c + 1] += g->start[c];
            g->items = malloc((size_t)(g->start[ncells] + 1) * sizeof *g->items);
            if (!g->items)
                return -1;
        } else {
            /* The second pass advanced each start to the next cell's. */
            for (size_t c = ncells; c > 0; c--)
                g->start[c] = g->start[c - 1];
            g->start[0] = 0;
        }
    }
    for (int i = 0; i < n; i++)
        g->stamp[i] = -1;
    return 0;
}

static bool footprint_meets_box(const cdsr_polygon_t *p, const box_t *r)
{
    cdsr_polygon_t rect = {.n = 4,
                           .v = {{r->lo[0], r->lo[1]}, {r->hi[0], r->lo[1]}, {r->hi[0], r->hi[1]}, {r->lo[0], r->hi[1]}}};
    cdsr_vec2_t v = p->v[0];
    if (v.x > r->lo[0] && v.x < r->hi[0] && v.y > r->lo[1] && v.y < r->hi[1])
        return true;
    if (p->n >= 3 && cdsr_polygon_contains(p, rect.v[0]))
        return true;
    for (int k = 0; k < p->n && p->n >= 2; k++)
        for (int e = 0; e < 4; e++)
            if (cdsr_segments_intersect(p->v[k], p->v[(k + 1) % p->n], rect.v[e], rect.v[(e + 1) % 4]))
                return true;
    return false;
}

/* Whether an object other than i and j stands in the strip between them:
 * from centroid to centroid along the axis, as wide across it as the
 * narrower of the two (less a millimetre, so that a neighbour touching an
 * edge does not count). Two desks with a gap between their chairs are not
 * side by side: the strip meets the chairs. */
static bool blocked(grid_t *g, const cdsr_qsr_input_t *in, const box_t *boxes, const cdsr_vec2_t *centroid, int axis,
                    int i, int j)
{
    int across = 1 - axis;
    double half = 0.5 * fmin(boxes[i].hi[across] - boxes[i].lo[across], boxes[j].hi[across] - boxes[j].lo[across]) -
                  1e-3;
    double mid = 0.5 * ((axis == 0 ? centroid[i].y : centroid[i].x) + (axis == 0 ? centroid[j].y : centroid[j].x));
    double a0 = axis == 0 ? centroid[i].x : centroid[i].y, a1 = axis == 0 ? centroid[j].x : centroid[j].y;
    box_t strip;
    strip.lo[axis] = fmin(a0, a1);
    strip.hi[axis] = fmax(a0, a1);
    strip.lo[across] = mid - fmax(half, 0.0);
    strip.hi[across] = mid + fmax(half, 0.0);
    int x0 = cell_index(g, strip.lo[0], 0), x1 = cell_index(g, strip.hi[0], 0);
    int y0 = cell_index(g, strip.lo[1], 1), y1 = cell_index(g, strip.hi[1], 1);
    int q = ++g->query;
    for (int y = y0; y <= y1; y++)
        for (int x = x0; x <= x1; x++) {
            size_t c = (size_t)y * (size_t)g->nx + (size_t)x;
            for (int t = g->start[c]; t < g->start[c + 1]; t++) {
                int k = g->items[t];
                if (k == i || k == j || g->stamp[k] == q)
                    continue;
                g->stamp[k] = q;
                if (boxes[k].hi[0] <= strip.lo[0] || boxes[k].lo[0] >= strip.hi[0] || boxes[k].hi[1] <= strip.lo[1] ||
                    boxes[k].lo[1] >= strip.hi[1])
                    continue;
                if (footprint_meets_box(&in->objects[k].footprint, &strip))
                    return true;
            }
        }
    return false;
}

typedef struct {
    const cdsr_qsr_input_t *in;
    const cdsr_vec2_t *centroid;
    int axis;                 /* the axis the row runs along */
} sort_ctx_t;

/* qsort has no context argument; the comparison reads this, set by the
 * caller for the one sort it does (rows are found on one thread per call,
 * but calls may run in parallel, hence thread-local). */
static _Thread_local const sort_ctx_t *sort_ctx;

static double coord(cdsr_vec2_t p, int axis) { return axis == 0 ? p.x : p.y; }

/* By type, then across the row's axis, then along it. */
static int cmp_line(const void *pa, const void *pb)
{
    int a = *(const int *)pa, b = *(const int *)pb;
    const sort_ctx_t *s = sort_ctx;
    int t = strcmp(s->in->objects[a].type, s->in->objects[b].type);
    if (t != 0)
        return t;
    double pa_ = coord(s->centroid[a], 1 - s->axis), pb_ = coord(s->centroid[b], 1 - s->axis);
    if (pa_ != pb_)
        return pa_ < pb_ ? -1 : 1;
    double la = coord(s->centroid[a], s->axis), lb = coord(s->centroid[b], s->axis);
    if (la != lb)
        return la < lb ? -1 : 1;
    return (a > b) - (a < b);
}

static int cmp_along(const void *pa, const void *pb)
{
    int a = *(const int *)pa, b = *(const int *)pb;
    const sort_ctx_t *s = sort_ctx;
    double la = coord(s->centroid[a], s->axis), lb = coord(s->centroid[b], s->axis);
    if (la != lb)
        return la < lb ? -1 : 1;
    return (a > b) - (a < b);
}

static int cmp_int(const void *a, const void *b)
{
    int x = *(const int *)a, y = *(const int *)b;
    return (x > y) - (x < y);
}

int cdsr_qsr_rows(const cdsr_qsr_input_t *in, const cdsr_vec2_t *centroid, double tolerance, cdsr_qsr_row_t **rows,
                  int **members)
{
    *rows = NULL;
    *members = NULL;
    int n = in->nobjects;
    if (n < CDSR_QSR_ROW_MIN)
        return 0;
    box_t *boxes = malloc((size_t)n * sizeof *boxes);
    int *order = malloc((size_t)n * sizeof *order);
    /* Each object is in at most one row per axis. */
    cdsr_qsr_row_t *out = malloc((size_t)(2 * n / CDSR_QSR_ROW_MIN + 1) * sizeof *out);
    int *mem = malloc((size_t)(2 * n + 1) * sizeof *mem);
    grid_t g;
    memset(&g, 0, sizeof g);
    int nrows = -1, nmem = 0;
    if (!boxes || !order || !out || !mem)
        goto done;
    for (int i = 0; i < n; i++)
        boxes[i] = box_of(&in->objects[i].footprint);
    if (grid_build(&g, in, boxes) != 0)
        goto done;
    nrows = 0;
    for (int axis = 0; axis < 2; axis++) {
        sort_ctx_t s = {in, centroid, axis};
        sort_ctx = &s;
        for (int i = 0; i < n; i++)
            order[i] = i;
        qsort(order, (size_t)n, sizeof *order, cmp_line);
        /* Lines: same type, each next within tolerance across the axis of
         * the one before (single linkage). */
        for (int lo = 0; lo < n;) {
            int hi = lo + 1;
            while (hi < n && strcmp(in->objects[order[hi]].type, in->objects[order[lo]].type) == 0 &&
                   coord(centroid[order[hi]], 1 - axis) - coord(centroid[order[hi - 1]], 1 - axis) <= tolerance)
                hi++;
            if (hi - lo >= CDSR_QSR_ROW_MIN) {
                qsort(order + lo, (size_t)(hi - lo), sizeof *order, cmp_along);
                /* A line is cut wherever something stands between two
                 * neighbours: a row is objects side by side. */
                for (int a0 = lo; a0 < hi;) {
                    int b0 = a0 + 1;
                    while (b0 < hi && !blocked(&g, in, boxes, centroid, axis, order[b0 - 1], order[b0]))
                        b0++;
                    /* and wherever neighbours stand more than twice the line's
                     * closest spacing apart (ROW_SPACING_RATIO, qsr.h). */
                    double least = INFINITY;
                    for (int k = a0 + 1; k < b0; k++)
                        least = fmin(least, coord(centroid[order[k]], axis) - coord(centroid[order[k - 1]], axis));
                    for (int a = a0, b; a < b0; a = b) {
                    b = a + 1;
                    while (b < b0 && coord(centroid[order[b]], axis) - coord(centroid[order[b - 1]], axis) <=
                                         CDSR_QSR_ROW_SPACING_RATIO * least + 1e-9)
                        b++;
                    if (b - a >= CDSR_QSR_ROW_MIN) {
                        out[nrows].axis = axis;
                        out[nrows].first = nmem;
                        out[nrows].nmembers = b - a;
                        memcpy(mem + nmem, order + a, (size_t)(b - a) * sizeof *mem);
                        qsort(mem + nmem, (size_t)(b - a), sizeof *mem, cmp_int);
                        nmem += b - a;
                        nrows++;
                    }
                    }
                    a0 = b0;
                }
            }
            lo = hi;
        }
        sort_ctx = NULL;
    }
done:
    grid_free(&g);
    free(boxes);
    free(order);
    if (nrows <= 0) {
        free(out);
        free(mem);
        return nrows;
    }
    *rows = out;
    *members = mem;
    return nrows;
}

/* The rows' sets (qsr.h, "Halves"): rows of one type and axis, each
 * behind the other, transitively (union-find over row indices). Two rows
 * stand behind one another when their spans along the axis overlap by at
 * least half the longer span. A short row within a long one's span stands
 * beside it: the three chairs on one side of a lab's meeting table, in the
 * span of the lab's row of desk chairs. Counted in that set, the table's
 * two sides became halves of the desk chairs' rows, which no meeting room
 * has. Uneven rows one behind the other still overlap by most of the
 * longer (every classroom of data/worlds keeps its sets). */
#define ROWS_SET_OVERLAP 0.5

static bool rows_one_set(double lo_a, double hi_a, double lo_b, double hi_b, double tolerance)
{
    double overlap = fmin(hi_a, hi_b) - fmax(lo_a, lo_b) + tolerance;
    return overlap >= ROWS_SET_OVERLAP * fmax(hi_a - lo_a, hi_b - lo_b);
}

static int set_root(int *parent, int i)
{
    while (parent[i] != i)
        i = parent[i] = parent[parent[i]];
    return i;
}

static _Thread_local const double *across_of;

static int cmp_across(const void *pa, const void *pb)
{
    int a = *(const int *)pa, b = *(const int *)pb;
    if (across_of[a] != across_of[b])
        return across_of[a] < across_of[b] ? -1 : 1;
    return (a > b) - (a < b);
}

int cdsr_qsr_row_halves(const cdsr_qsr_input_t *in, const cdsr_vec2_t *centroid, const cdsr_qsr_row_t *rows,
                        const int *members, int nrows, double tolerance, cdsr_qsr_half_t **halves, int **hmembers)
{
    *halves = NULL;
    *hmembers = NULL;
    if (nrows <= 0)
        return 0;
    int nmem = rows[nrows - 1].first + rows[nrows - 1].nmembers;
    double *lo = malloc((size_t)nrows * sizeof *lo), *hi = malloc((size_t)nrows * sizeof *hi);
    double *across = malloc((size_t)nrows * sizeof *across);
    int *parent = malloc((size_t)nrows * sizeof *parent), *order = malloc((size_t)nrows * sizeof *order);
    cdsr_qsr_half_t *out = malloc((size_t)(2 * nrows) * sizeof *out);
    int *mem = malloc((size_t)(2 * nmem + 1) * sizeof *mem);
    int nh = -1, nm = 0;
    if (!lo || !hi || !across || !parent || !order || !out || !mem)
        goto done;
    for (int r = 0; r < nrows; r++) {
        int ax = rows[r].axis;
        lo[r] = INFINITY;
        hi[r] = -INFINITY;
        across[r] = 0.0;
        for (int k = 0; k < rows[r].nmembers; k++) {
            cdsr_vec2_t p = centroid[members[rows[r].first + k]];
            lo[r] = fmin(lo[r], coord(p, ax));
            hi[r] = fmax(hi[r], coord(p, ax));
            across[r] += coord(p, 1 - ax) / rows[r].nmembers;
        }
        parent[r] = r;
    }
    for (int a = 0; a < nrows; a++)
        for (int b = a + 1; b < nrows; b++)
            if (rows[a].axis == rows[b].axis &&
                strcmp(in->objects[members[rows[a].first]].type, in->objects[members[rows[b].first]].type) == 0 &&
                rows_one_set(lo[a], hi[a], lo[b], hi[b], tolerance))
                parent[set_root(parent, a)] = set_root(parent, b);
    nh = 0;
    for (int r = 0; r < nrows; r++) {
        if (set_root(parent, r) != r)
            continue;
        int n = 0;
        for (int q = 0; q < nrows; q++)
            if (set_root(parent, q) == r)
                order[n++] = q;
        across_of = across;
        qsort(order, (size_t)n, sizeof *order, cmp_across);
        across_of = NULL;
        /* The near and the far rows: floor(n / 2) from each end, so the
         * two never share a row; one row is both, and one half. */
        int k = n / 2 > 0 ? n / 2 : 1;
        for (int side = 0; side < (n > 1 ? 2 : 1); side++) {
            cdsr_qsr_half_t *h = &out[nh];
            h->axis = rows[r].axis;
            h->first = nm;
            h->nmembers = 0;
            h->nrows = k;
            h->set_size = n;
            h->sibling = n > 1 ? (side == 0 ? nh + 1 : nh - 1) : -1;
            for (int t = 0; t < k; t++) {
                const cdsr_qsr_row_t *row = &rows[order[side == 0 ? t : n - 1 - t]];
                memcpy(mem + nm, members + row->first, (size_t)row->nmembers * sizeof *mem);
                nm += row->nmembers;
                h->nmembers += row->nmembers;
            }
            qsort(mem + h->first, (size_t)h->nmembers, sizeof *mem, cmp_int);
            nh++;
        }
    }
done:
    free(lo);
    free(hi);
    free(across);
    free(parent);
    free(order);
    if (nh <= 0) {
        free(out);
        free(mem);
        return nh;
    }
    *halves = out;
    *hmembers = mem;
    return nh;
}
