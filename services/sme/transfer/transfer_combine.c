/* Combining the bases' answers (transfer.h, cdsr_transfer_combine).
 *
 * Why an expectation of sets: each base's transfer is one guess at where
 * the region lies in the target, and bases err in different directions
 * (one carries the region a desk row too far, another too near). A point
 * that more of the weighted guesses cover is likelier in the region. The
 * bases agree on how large the region is far better than on where it is,
 * so the answer is the level set of the coverage that is as large as a
 * typical guess (the votes blurred first by how far people's outlines
 * of a region differ: blur(), below): the Vorob'ev expectation of a
 * random set, whose size is the mean area; here the weighted median
 * area, so that one wedge to the
 * far corner of the room (issue 15) does not inflate the answer with a
 * tail toward it. (The set covered by half the weight instead shrinks to
 * the few cells the guesses share when they are shifted against each
 * other.) When some answers come from teachings encoded from people's
 * drawings (library.h, cdsr_library_region_drawn), the median is of
 * theirs alone: a boundary written by hand names the things that define
 * the region and hugs them (the evaluation's rooms, answered with their
 * own hand-written regions, cover about 0.6 of what their annotators draw
 * for Front Rows, Kitchen or Office), while a drawing says how far people
 * take it; every answer still votes on where the region lies. Each drawn
 * answer gives two sizes to that median: the area its polygon covers
 * here, and the area people drew in its base scaled by the rooms' areas
 * (cdsr_transfer_result_t.drawn_area). The first a wrong correspondence
 * squeezes (a bed's margin anchored on a nightstand that maps to the
 * wrong corner: drawn answers covered 0.63 of the drawn area for
 * Sleeping, 0.68 for Kitchen), the second knows nothing of the room's
 * furniture; the median of both was nearer the drawings for most region
 * types (README, Asking for regions, "As drawn in the bases"). A drawn
 * answer whose anchors the fallback carried (transfer_fallback.c) gives
 * only the second: where a carried corner lands is a guess, and so is
 * the area it encloses (Workstation's answers, carried in most labs, came
 * out 0.72 of the drawings' size by the geometric mean, 0.86 without
 * their own areas: README, "Carried answers say no size"). The
 * weights are the choice's votes, so both rules see the same evidence.
 * Only answers that overlap the chosen one vote: the choice, with its
 * content check, decides where the region is, and the others only how it
 * is shaped there; when most bases put a classroom's front at
 * its back, as in classroom-islands24, the vote of all would follow them
 * (pipeline maps: Front p .61 -> .54 with every answer voting, .63 with
 * those that agree with the choice). */
#include "transfer.h"

#include <math.h>
#include <stdlib.h>

#include "outline.h"
#include "overlap.h"
#include "transfer_internal.h"
#include "transfer_poly.h"

/* The grid's box, outward to a whole number of these (m): the answers'
 * vertices may differ in their last bits when the same room's entities
 * are named or listed otherwise (SME sums scores, and so picks among equal
 * mappings, in another order), and the outline's vertices, which the
 * simplification compares, are the grid's. */
#define GRID_SNAP_M 1e-6

/* The k-th largest of v[0..n) (k from 0), v reordered: a selection by
 * three-way partitions, expected O(n), where sorting the raster's cells
 * took about a sixth of the combination. */
static double kth_largest(double *v, size_t n, size_t k)
{
    size_t lo = 0, hi = n; /* the answer lies in v[lo..hi) */
    while (hi - lo > 1) {
        double pivot = v[lo + (hi - lo) / 2], t;
        /* [lo,a) above the pivot, [a,b) equal to it, [c,hi) below */
        size_t a = lo, b = lo, c = hi;
        while (b < c) {
            if (v[b] > pivot)
                t = v[a], v[a++] = v[b], v[b++] = t;
            else if (v[b] < pivot)
                t = v[--c], v[c] = v[b], v[b] = t;
            else
                b++;
        }
        if (k < a)
            hi = a;
        else if (k < b)
            return pivot;
        else
            lo = b;
    }
    return v[lo];
}

/* How far past the voters' box the blurred votes are kept, in blur
 * standard deviations: 3 keeps all but 0.3% of an answer's vote. But
 * never more than this many cells each side: answers a few centimetres
 * across have cells of a few hundredths of a millimetre, and 3 blurs of
 * them would be a raster of gigabytes. The blur is then narrowed to what
 * the margin holds (a third of it), else it would spread every answer
 * evenly over the whole raster. */
#define BLUR_REACH 3.0
#define BLUR_PAD_MAX (CDSR_TRANSFER_COMBINE_GRID * 3 / 2)

/* One pass of a box filter of radius r along rows (step 1, nx per line)
 * or columns (step nx, ny per line) of the grid: a running sum, zero
 * beyond the grid. */
static void box_pass(const double *in, double *out, int nlines, int len, int step, int line_step, int r)
{
    double norm = 1.0 / (2 * r + 1);
    for (int l = 0; l < nlines; l++) {
        const double *a = in + (size_t)l * line_step;
        double *b = out + (size_t)l * line_step;
        double sum = 0;
        for (int i = 0; i < r && i < len; i++)
            sum += a[(size_t)i * step];
        for (int i = 0; i < len; i++) {
            if (i + r < len)
                sum += a[(size_t)(i + r) * step];
            if (i - r - 1 >= 0)
                sum -= a[(size_t)(i - r - 1) * step];
            b[(size_t)i * step] = sum * norm;
        }
    }
}

/* The votes blurred by a Gaussian of standard deviation sigma_m (three
 * box filters each way, whose variance is the Gaussian's to within the
 * box's whole cells), tmp as large as vote. Why: an answer's boundary
 * is no surer than people's boundaries of the same region, which differ
 * by 0.23 m at the median between two annotators of one room (the mean
 * distance between their outlines, the symmetric difference over the
 * mean perimeter, 246 pairs of the dataset's drawings, the rooms kept
 * out of tuning left out; README, "Blurred votes"): about 0.2 m each. So each
 * answer votes for a point as likely as that uncertainty makes it to lie
 * inside, and a sliver one answer's edge leaves between others, or a
 * spike a few of them share, no longer decides the outline. */
static void blur(const cdsr_outline_grid_t *g, double sigma_m, double *vote, double *tmp)
{
    double s = sigma_m / g->cell; /* in cells */
    int r = (int)lround((sqrt(4 * s * s + 1) - 1) / 2); /* 3 boxes of 2r+1: variance ((2r+1)^2 - 1) / 4 */
    if (!(sigma_m > 0) || r < 1)
        return;
    for (int k = 0; k < 3; k++) {
        box_pass(vote, tmp, g->ny, g->nx, 1, g->nx, r);
        box_pass(tmp, vote, g->nx, g->ny, g->nx, 1, r);
    }
}

/* The size (in cells) at which half the weight lies on either side: one
 * huge answer (a wedge to the far corner) does not move it as it would
 * move the mean. */
static double weighted_median(const int *size, const double *w, int m)
{
    double total = 0;
    for (int a = 0; a < m; a++)
        total += w[a];
    /* the smallest size whose answers and the smaller ones hold half the weight */
    double best = INFINITY;
    for (int a = 0; a < m; a++) {
        double below = 0;
        for (int b = 0; b < m; b++)
            below += size[b] <= size[a] ? w[b] : 0;
        if (below >= 0.5 * total && size[a] < best)
            best = size[a];
    }
    return isfinite(best) ? best : 0;
}

/* Whether a vertex of a lies inside b, farther than OVERLAP_SURE_M from
 * its boundary: then a disk around it lies in b and meets a's interior
 * (a simple polygon has area next to each vertex), so the two share area
 * for certain, without the exact overlap (CGAL, ~0.2 ms a pair, and a
 * query combines tens of answers). */
#define OVERLAP_SURE_M 1e-6

static bool vertex_deep_inside(const cdsr_polygon_t *a, const cdsr_polygon_t *b)
{
    for (int v = 0; v < a->n; v++) {
        if (!cdsr_polygon_contains(b, a->v[v]))
            continue;
        bool deep = true;
        for (int e = 0; e < b->n && deep; e++)
            deep = cdsr_point_segment_dist(a->v[v], b->v[e], b->v[(e + 1) % b->n]) > OVERLAP_SURE_M;
        if (deep)
            return true;
    }
    return false;
}

/* Whether a and b share area: for certain when a vertex of one lies deep
 * inside the other, never when their bounding boxes share no interior,
 * else as the exact overlap says. */
static bool share_area(const cdsr_polygon_t *a, const cdsr_polygon_t *b)
{
    double ba[4] = {INFINITY, INFINITY, -INFINITY, -INFINITY}, bb[4] = {INFINITY, INFINITY, -INFINITY, -INFINITY};
    for (int v = 0; v < a->n; v++)
        ba[0] = fmin(ba[0], a->v[v].x), ba[1] = fmin(ba[1], a->v[v].y), ba[2] = fmax(ba[2], a->v[v].x),
        ba[3] = fmax(ba[3], a->v[v].y);
    for (int v = 0; v < b->n; v++)
        bb[0] = fmin(bb[0], b->v[v].x), bb[1] = fmin(bb[1], b->v[v].y), bb[2] = fmax(bb[2], b->v[v].x),
        bb[3] = fmax(bb[3], b->v[v].y);
    if (!(ba[0] < bb[2] && bb[0] < ba[2] && ba[1] < bb[3] && bb[1] < ba[3]))
        return false;
    if (vertex_deep_inside(a, b) || vertex_deep_inside(b, a))
        return true;
    double shared = 0;
    return cdsr_overlap_area(a, b, &shared) == CDSR_OVERLAP_OK && shared > 0;
}

/* The candidates of cdsr_transfer_choose() that overlap r[chosen]'s
 * polygon (all when chosen < 0) into idx; returns how many and their
 * bounding box and best score. */
static int candidates(const cdsr_transfer_result_t *const *r, int n, int chosen, int *idx, double box[4],
                      double *smax)
{
    bool plain = cdsr_transfer_any_plain(r, n);
    int m = 0;
    box[0] = box[1] = INFINITY;
    box[2] = box[3] = -INFINITY;
    *smax = 0;
    for (int i = 0; i < n && m < CDSR_TRANSFER_CHOOSE_MAX; i++) {
        if (!cdsr_transfer_is_candidate(r, i, plain) || r[i]->polygon.n < 3)
            continue;
        if (chosen >= 0 && i != chosen && !share_area(&r[i]->polygon, &r[chosen]->polygon))
            continue;
        idx[m++] = i;
        for (int v = 0; v < r[i]->polygon.n; v++) {
            cdsr_vec2_t p = r[i]->polygon.v[v];
            box[0] = fmin(box[0], p.x), box[1] = fmin(box[1], p.y);
            box[2] = fmax(box[2], p.x), box[3] = fmax(box[3], p.y);
        }
        *smax = fmax(*smax, r[i]->score);
    }
    return m;
}

/* Adds w to the vote of every cell whose centre p holds; returns the
 * number of such cells. A row at a time: where the row's centre line
 * crosses p's edges, computed as cdsr_polygon_contains computes them
 * (the same expression, so the same cells), and a centre is inside when
 * an odd number of crossings lie to its right. A cell at a time, the
 * polygon's every edge was tested for every cell of its box. */
static int add_votes(const cdsr_outline_grid_t *g, const cdsr_polygon_t *p, double w, double *vote)
{
    double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
    for (int v = 0; v < p->n; v++) {
        x0 = fmin(x0, p->v[v].x), x1 = fmax(x1, p->v[v].x);
        y0 = fmin(y0, p->v[v].y), y1 = fmax(y1, p->v[v].y);
    }
    int i0 = (int)fmax(0, floor((x0 - g->x0) / g->cell)), i1 = (int)fmin(g->nx - 1, floor((x1 - g->x0) / g->cell));
    int j0 = (int)fmax(0, floor((y0 - g->y0) / g->cell)), j1 = (int)fmin(g->ny - 1, floor((y1 - g->y0) / g->cell));
    int cells = 0;
    double cross[CDSR_POLYGON_MAX];
    for (int j = j0; j <= j1; j++) {
        double y = g->y0 + (j + 0.5) * g->cell;
        int k = 0;
        for (int i = 0, h = p->n - 1; i < p->n; h = i++) {
            const cdsr_vec2_t *a = &p->v[i], *b = &p->v[h];
            if ((a->y > y) != (b->y > y)) {
                double x = (b->x - a->x) * (y - a->y) / (b->y - a->y) + a->x;
                int at = k++;
                for (; at > 0 && cross[at - 1] > x; at--) /* kept sorted: a row crosses few edges */
                    cross[at] = cross[at - 1];
                cross[at] = x;
            }
        }
        for (int i = i0, left = 0; i <= i1 && k > 0; i++) {
            double x = g->x0 + (i + 0.5) * g->cell;
            while (left < k && !(x < cross[left])) /* crossings not to the right of the centre */
                left++;
            if ((k - left) & 1) {
                vote[j * g->nx + i] += w;
                cells++;
            }
        }
    }
    return cells;
}

int cdsr_transfer_combine(const cdsr_transfer_result_t *const *r, int n, int chosen,
                          const cdsr_transfer_options_t *opt, const cdsr_polygon_t *room, cdsr_polygon_t *out)
{
    cdsr_transfer_options_t def;
    if (!opt) {
        cdsr_transfer_options_default(&def);
        opt = &def;
    }
    out->n = 0;
    int *idx = malloc(((size_t)n + 1) * sizeof *idx);
    if (!idx)
        return -1;
    double box[4], smax;
    int m = candidates(r, n, chosen < n ? chosen : -1, idx, box, &smax);
    if (m < 3 || !(box[2] > box[0]) || !(box[3] > box[1])) {
        free(idx);
        return -1;
    }
    for (int k = 0; k < 4; k++)
        box[k] = (k < 2 ? floor(box[k] / GRID_SNAP_M) : ceil(box[k] / GRID_SNAP_M)) * GRID_SNAP_M;
    cdsr_outline_grid_t g = {.x0 = box[0], .y0 = box[1]};
    g.cell = fmax(box[2] - box[0], box[3] - box[1]) / CDSR_TRANSFER_COMBINE_GRID;
    /* room around the voters for the blurred votes to spread into */
    int pad = opt->combine_blur_m > 0 ? (int)fmin(BLUR_PAD_MAX, ceil(BLUR_REACH * opt->combine_blur_m / g.cell)) : 0;
    double sigma = fmin(opt->combine_blur_m, pad * g.cell / BLUR_REACH);
    g.x0 -= pad * g.cell, g.y0 -= pad * g.cell;
    g.nx = (int)fmax(1, ceil((box[2] - box[0]) / g.cell - 1e-9)) + 2 * pad;
    g.ny = (int)fmax(1, ceil((box[3] - box[1]) / g.cell - 1e-9)) + 2 * pad;
    size_t ncells = (size_t)g.nx * g.ny;
    double *vote = calloc(ncells, sizeof *vote), *work = malloc(ncells * sizeof *work);
    if (!vote || !work) {
        free(idx);
        free(vote);
        free(work);
        return -1;
    }
    /* each answer's size, then the drawn ones' sizes and second guesses */
    double *w = malloc(3 * (size_t)m * sizeof *w);
    int *size = malloc(3 * (size_t)m * sizeof *size);
    if (!w || !size) {
        free(idx);
        free(vote);
        free(work);
        free(w);
        free(size);
        return -1;
    }
    for (int a = 0; a < m; a++) {
        w[a] = cdsr_transfer_vote(r[idx[a]]->score, smax, opt);
        size[a] = add_votes(&g, &r[idx[a]]->polygon, w[a], vote);
    }
    /* When some answers are drawn, the size is theirs, each saying it
     * twice: the area its polygon covers here (unless carried anchors
     * make it), and the area people drew in its base scaled to this room
     * (drawn_area), which a wrong correspondence stretching or squeezing
     * the polygon does not move. */
    int *dsize = size + m, nd = 0;
    double *dw = w + m;
    for (int a = 0; a < m; a++) {
        const cdsr_transfer_result_t *x = r[idx[a]];
        if (!x->drawn)
            continue;
        if (x->ncarried == 0)
            dsize[nd] = size[a], dw[nd++] = w[a];
        if (x->drawn_area > 0)
            dsize[nd] = (int)fmin((double)ncells, ceil(x->drawn_area / (g.cell * g.cell))), dw[nd++] = w[a];
    }
    double typical = nd > 0 ? weighted_median(dsize, dw, nd) : weighted_median(size, w, m);
    free(w);
    free(size);
    blur(&g, sigma, vote, work);
    /* the level: the vote of the cell that makes the set as large as the
     * typical answer (ties at that vote are all kept) */
    for (size_t k = 0; k < ncells; k++)
        work[k] = vote[k];
    size_t want = (size_t)fmin((double)ncells, fmax(1, ceil(typical)));
    double level = kth_largest(work, ncells, want - 1);
    for (size_t k = 0; k < ncells; k++)
        vote[k] = level > 0 && vote[k] >= level ? vote[k] : 0;
    int cells = cdsr_outline_trace(&g, vote, out);
    free(vote);
    free(work);
    free(idx);
    if (cells > 0 && room && room->n >= 3) {
        cdsr_polygon_t whole = *out;
        if (cdsr_transfer_clip(&whole, room, out) < 1)
            cells = 0;
    }
    if (cells <= 0) {
        out->n = 0;
        return -1;
    }
    return m;
}
