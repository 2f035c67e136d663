/* Choosing among per-base transfers (transfer.h, cdsr_transfer_choose).
 *
 * Why consensus: the structural score says how well a base's room matches
 * the target's, not whether its region landed in the right place; two rows
 * of desks look alike to SME, and a base that maps the back row to the
 * front scores as well as one that does not. Independent bases that put
 * the region in the same place are unlikely to share one mistake, so the
 * transfer that overlaps the others most (a medoid) is chosen, each other
 * transfer's vote weighted by its normalised score.
 *
 * Overlap is measured on a raster over the polygons' common bounding box:
 * exact areas are not needed to rank agreement, and a raster makes each
 * pair a few hundred word operations. */
#include "transfer.h"
#include "transfer_internal.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#define GRID 64                       /* raster cells per side */
#define WORDS (GRID * GRID / 64)

typedef struct {
    uint64_t bits[WORDS];
    int count;
} raster_t;

static void rasterise(const cdsr_polygon_t *p, double x0, double y0, double dx, double dy, raster_t *out)
{
    memset(out, 0, sizeof *out);
    for (int j = 0; j < GRID; j++)
        for (int i = 0; i < GRID; i++) {
            cdsr_vec2_t q = {x0 + (i + 0.5) * dx, y0 + (j + 0.5) * dy};
            if (cdsr_polygon_contains(p, q)) {
                int k = j * GRID + i;
                out->bits[k / 64] |= (uint64_t)1 << (k % 64);
                out->count++;
            }
        }
}

static double iou(const raster_t *a, const raster_t *b)
{
    int inter = 0;
    for (int w = 0; w < WORDS; w++)
        inter += __builtin_popcountll(a->bits[w] & b->bits[w]);
    int uni = a->count + b->count - inter;
    return uni > 0 ? (double)inter / uni : 0;
}

bool cdsr_transfer_is_candidate(const cdsr_transfer_result_t *const *r, int i, bool plain_exists)
{
    return r[i] && r[i]->status == CDSR_TRANSFER_OK && !(plain_exists && r[i]->foreign_guess);
}

double cdsr_transfer_vote(double score, double smax, const cdsr_transfer_options_t *opt)
{
    return smax > 0 ? pow(score / smax, opt->consensus_power) : 1;
}

bool cdsr_transfer_any_plain(const cdsr_transfer_result_t *const *r, int n)
{
    for (int i = 0; i < n; i++)
        if (r[i] && r[i]->status == CDSR_TRANSFER_OK && !r[i]->foreign_guess)
            return true;
    return false;
}

/* The best score minus the content penalty, scores relative to the best. */
static int best_score(const cdsr_transfer_result_t *const *r, int n, double content_weight)
{
    bool plain = cdsr_transfer_any_plain(r, n);
    double smax = 0;
    for (int i = 0; i < n; i++)
        if (cdsr_transfer_is_candidate(r, i, plain))
            smax = fmax(smax, r[i]->score);
    int best = -1;
    double bv = 0;
    for (int i = 0; i < n; i++) {
        if (!cdsr_transfer_is_candidate(r, i, plain))
            continue;
        double v = (smax > 0 ? r[i]->score / smax : 0) - content_weight * r[i]->content;
        if (best < 0 || v > bv + 1e-12)
            best = i, bv = v;
    }
    return best;
}

int cdsr_transfer_choose(const cdsr_transfer_result_t *const *r, int n, const cdsr_transfer_options_t *opt,
                         double *agreement)
{
    cdsr_transfer_options_t def;
    if (!opt) {
        cdsr_transfer_options_default(&def);
        opt = &def;
    }
    for (int i = 0; i < n && agreement; i++)
        agreement[i] = 0;
    int best = best_score(r, n, opt->content_weight);
    if (opt->choice != CDSR_TRANSFER_CHOOSE_CONSENSUS || best < 0)
        return best;
    int idx[CDSR_TRANSFER_CHOOSE_MAX], m = 0;
    double xmin = INFINITY, ymin = INFINITY, xmax = -INFINITY, ymax = -INFINITY, smax = 0;
    bool plain = cdsr_transfer_any_plain(r, n);
    for (int i = 0; i < n && m < CDSR_TRANSFER_CHOOSE_MAX; i++) {
        if (!cdsr_transfer_is_candidate(r, i, plain) || r[i]->polygon.n < 3)
            continue;
        idx[m++] = i;
        for (int v = 0; v < r[i]->polygon.n; v++) {
            cdsr_vec2_t p = r[i]->polygon.v[v];
            xmin = fmin(xmin, p.x), xmax = fmax(xmax, p.x), ymin = fmin(ymin, p.y), ymax = fmax(ymax, p.y);
        }
        smax = fmax(smax, r[i]->score);
    }
    if (m < 3 || !(xmax > xmin) || !(ymax > ymin))
        return best; /* two transfers that disagree say nothing about which is right */
    raster_t *ras = malloc((size_t)m * sizeof *ras);
    if (!ras)
        return best;
    double dx = (xmax - xmin) / GRID, dy = (ymax - ymin) / GRID;
    for (int a = 0; a < m; a++)
        rasterise(&r[idx[a]]->polygon, xmin, ymin, dx, dy, &ras[a]);
    int chosen = best;
    double chosen_val = -1;
    for (int a = 0; a < m; a++) {
        double num = 0, den = 0;
        for (int b = 0; b < m; b++) {
            if (a == b)
                continue;
            double w = cdsr_transfer_vote(r[idx[b]]->score, smax, opt);
            num += w * iou(&ras[a], &ras[b]);
            den += w;
        }
        double agree = den > 0 ? num / den : 0;
        double own = smax > 0 ? r[idx[a]]->score / smax : 0;
        double val = agree + opt->consensus_own * own - opt->content_weight * r[idx[a]]->content;
        if (agreement)
            agreement[idx[a]] = agree;
        /* ties to the first in order, as with the best score */
        if (val > chosen_val + 1e-12) {
            chosen_val = val;
            chosen = idx[a];
        }
    }
    free(ras);
    return chosen;
}
