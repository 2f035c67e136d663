#include "anchor.h"

#include <math.h>
#include <string.h>

static const char *const names[CDSR_ANCHOR_NFUNCTIONS] = {
    "XMaxYMostFn", "XMaxYFewestFn", "XMinYMostFn", "XMinYFewestFn",
    "YMaxXMostFn", "YMaxXFewestFn", "YMinXMostFn", "YMinXFewestFn",
    "XMidYMostFn", "XMidYFewestFn", "YMidXMostFn", "YMidXFewestFn",
};

const char *cdsr_anchor_name(int i)
{
    return i >= 0 && i < CDSR_ANCHOR_NFUNCTIONS ? names[i] : NULL;
}

int cdsr_anchor_function(int i, cdsr_anchor_fn_t *out)
{
    if (i < 0 || i >= CDSR_ANCHOR_NFUNCTIONS)
        return -1;
    const char *s = names[i];
    out->axis = s[0] == 'X' ? 0 : 1;
    out->pick = strncmp(s + 1, "Max", 3) == 0 ? CDSR_ANCHOR_MAX
              : strncmp(s + 1, "Min", 3) == 0 ? CDSR_ANCHOR_MIN : CDSR_ANCHOR_MID;
    out->most = strncmp(s + 5, "Most", 4) == 0;
    return 0;
}

int cdsr_anchor_parse(const char *name, cdsr_anchor_fn_t *out)
{
    for (int i = 0; i < CDSR_ANCHOR_NFUNCTIONS; i++)
        if (strcmp(name, names[i]) == 0) {
            if (out)
                cdsr_anchor_function(i, out);
            return i;
        }
    return -1;
}

static double coord(cdsr_vec2_t p, int axis) { return axis == 0 ? p.x : p.y; }

/* The choice among the band's candidate points, in two passes over them:
 * the first finds the extreme coordinate along the picked axis (and, for
 * Mid, the band's extent), the second takes, among the candidates within
 * tie of that extreme, the one deepest in the band. a is the picked axis,
 * b the band axis. */
typedef struct {
    cdsr_anchor_fn_t fn;
    double threshold;          /* the band's inner edge on the band axis */
    double tie;                /* candidates this close to the extreme tie */
    int pass;                  /* 0: extreme, 1: deepest among the ties */
    bool any;
    double extreme;            /* pass 0's result along the picked axis */
    cdsr_vec2_t best;
    double amin, amax;         /* Mid: the band's extent along the picked axis */
} chooser_t;

static bool in_band(const chooser_t *c, double b)
{
    return c->fn.most ? b >= c->threshold : b <= c->threshold;
}

static void offer(chooser_t *c, cdsr_vec2_t p)
{
    int a = c->fn.axis, b = 1 - a;
    double pa = coord(p, a), pb = coord(p, b);
    if (c->pass == 0) {
        if (!c->any || pa < c->amin)
            c->amin = pa;
        if (!c->any || pa > c->amax)
            c->amax = pa;
        c->any = true;
        c->extreme = c->fn.pick == CDSR_ANCHOR_MAX ? c->amax : c->amin;
        return;
    }
    if (fabs(pa - c->extreme) > c->tie)
        return;
    double bb = coord(c->best, b), ba = coord(c->best, a);
    bool deeper = c->fn.most ? pb > bb : pb < bb;
    bool level = pb == bb && (c->fn.pick == CDSR_ANCHOR_MAX ? pa > ba : pa < ba);
    if (!c->any || deeper || level) {
        c->best = p;
        c->any = true;
    }
}

/* Band-axis extent of every vertex; false when there is none or one is
 * not finite (a NaN is in no band: the anchor would be made up). */
static bool extent(const cdsr_polygon_t *const *polys, int npolys, int b, double *lo, double *hi)
{
    bool any = false;
    for (int k = 0; k < npolys; k++)
        for (int i = 0; i < polys[k]->n; i++) {
            if (!isfinite(polys[k]->v[i].x) || !isfinite(polys[k]->v[i].y))
                return false;
            double v = coord(polys[k]->v[i], b);
            if (!any || v < *lo)
                *lo = v;
            if (!any || v > *hi)
                *hi = v;
            any = true;
        }
    return any;
}

static void setup(chooser_t *c, cdsr_anchor_fn_t fn, double band, double lo, double hi, double aspan)
{
    memset(c, 0, sizeof *c);
    c->fn = fn;
    double w = band * (hi - lo);
    c->threshold = fn.most ? hi - w : lo + w;
    double scale = fmax(fmax(fabs(hi - lo), aspan), 1.0);
    c->tie = fmax(CDSR_ANCHOR_TIE * aspan, 1e-9 * scale);
}

/* After pass 0: the second pass starts from nothing. */
static void start_second_pass(chooser_t *c)
{
    c->pass = 1;
    c->any = false;
}

static void finish(const chooser_t *c, double lo, double hi, cdsr_vec2_t *out)
{
    if (c->fn.pick != CDSR_ANCHOR_MID) {
        *out = c->best;
        return;
    }
    double mid = 0.5 * (c->amin + c->amax);
    double other = c->fn.most ? hi : lo;
    *out = c->fn.axis == 0 ? (cdsr_vec2_t){mid, other} : (cdsr_vec2_t){other, mid};
}

/* Offers c every candidate point of the band of polys. The band's region
 * is bounded by pieces of the polygons' edges and the band line, so its
 * extreme points are vertices inside the band or points where an edge
 * crosses the band line. */
static void offer_band(chooser_t *c, const cdsr_polygon_t *const *polys, int npolys)
{
    int b = 1 - c->fn.axis;
    for (int k = 0; k < npolys; k++) {
        const cdsr_polygon_t *p = polys[k];
        for (int i = 0; i < p->n; i++) {
            cdsr_vec2_t u = p->v[i], w = p->v[i + 1 < p->n ? i + 1 : 0];
            double ub = coord(u, b), wb = coord(w, b);
            if (in_band(c, ub))
                offer(c, u);
            if ((ub - c->threshold) * (wb - c->threshold) < 0.0) {
                double t = (c->threshold - ub) / (wb - ub);
                cdsr_vec2_t q = {u.x + t * (w.x - u.x), u.y + t * (w.y - u.y)};
                /* Exactly on the line, not a rounding step off it. */
                if (b == 0)
                    q.x = c->threshold;
                else
                    q.y = c->threshold;
                offer(c, q);
            }
        }
    }
}

/* fn on polys, given the extents along the band axis (lo, hi) and the
 * picked axis (its span sets the tie tolerance). */
static void eval_with_extent(const cdsr_polygon_t *const *polys, int npolys, cdsr_anchor_fn_t fn, double band,
                             double lo, double hi, double aspan, cdsr_vec2_t *out)
{
    chooser_t c;
    setup(&c, fn, band, lo, hi, aspan);
    offer_band(&c, polys, npolys);
    if (fn.pick != CDSR_ANCHOR_MID) {
        start_second_pass(&c);
        offer_band(&c, polys, npolys);
    }
    finish(&c, lo, hi, out);
}

int cdsr_anchor_eval_polygons(const cdsr_polygon_t *const *polys, int npolys, cdsr_anchor_fn_t fn, double band,
                              cdsr_vec2_t *out)
{
    if (!(band >= 0.0 && band <= 1.0))
        return -1;
    int a = fn.axis, b = 1 - a;
    double lo = 0, hi = 0, alo = 0, ahi = 0;
    if (!extent(polys, npolys, b, &lo, &hi))
        return -1;
    extent(polys, npolys, a, &alo, &ahi);
    eval_with_extent(polys, npolys, fn, band, lo, hi, ahi - alo, out);
    return 0;
}

int cdsr_anchor_eval_all(const cdsr_polygon_t *const *polys, int npolys, double band,
                         cdsr_vec2_t out[CDSR_ANCHOR_NFUNCTIONS])
{
    if (!(band >= 0.0 && band <= 1.0))
        return -1;
    double lo[2] = {0, 0}, hi[2] = {0, 0};
    if (!extent(polys, npolys, 0, &lo[0], &hi[0]))
        return -1;
    extent(polys, npolys, 1, &lo[1], &hi[1]);
    for (int i = 0; i < CDSR_ANCHOR_NFUNCTIONS; i++) {
        cdsr_anchor_fn_t fn;
        cdsr_anchor_function(i, &fn);
        int a = fn.axis, b = 1 - a;
        eval_with_extent(polys, npolys, fn, band, lo[b], hi[b], hi[a] - lo[a], &out[i]);
    }
    return 0;
}

int cdsr_anchor_eval_points(const cdsr_vec2_t *pts, int npts, cdsr_anchor_fn_t fn, double band, cdsr_vec2_t *out)
{
    if (!(band >= 0.0 && band <= 1.0) || npts <= 0)
        return -1;
    for (int i = 0; i < npts; i++)
        if (!isfinite(pts[i].x) || !isfinite(pts[i].y))
            return -1;
    int a = fn.axis, b = 1 - a;
    double lo = coord(pts[0], b), hi = lo, alo = coord(pts[0], a), ahi = alo;
    for (int i = 1; i < npts; i++) {
        lo = fmin(lo, coord(pts[i], b));
        hi = fmax(hi, coord(pts[i], b));
        alo = fmin(alo, coord(pts[i], a));
        ahi = fmax(ahi, coord(pts[i], a));
    }
    chooser_t c;
    setup(&c, fn, band, lo, hi, ahi - alo);
    for (int pass = 0; pass < (fn.pick == CDSR_ANCHOR_MID ? 1 : 2); pass++) {
        if (pass == 1)
            start_second_pass(&c);
        for (int i = 0; i < npts; i++)
            if (in_band(&c, coord(pts[i], b)))
                offer(&c, pts[i]);
    }
    finish(&c, lo, hi, out);
    return 0;
}

int cdsr_anchor_eval_named(const cdsr_polygon_t *const *polys, int npolys, const char *name, double band,
                           cdsr_vec2_t *out)
{
    cdsr_anchor_fn_t fn;
    if (cdsr_anchor_parse(name, &fn) < 0)
        return -1;
    return cdsr_anchor_eval_polygons(polys, npolys, fn, band, out);
}
