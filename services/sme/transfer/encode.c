#include "encode.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "anchor_derived.h"
#include "overlap.h"

/* Penalties, in IoU: what an anchor must gain to be taken over a preferred
 * one. A room corner is where any room has one, so a region taught on it
 * transfers to the corner whatever the target's furniture; an object the
 * region does not touch is not what it is about. */
#define PENALTY_ROOM 0.015
#define PENALTY_FAR 0.015
#define PENALTY_DERIVED 0.003
#define PENALTY_VERTEX 0.002
/* An object that belongs to a perceived group (a row, a half of the rows,
 * a block) shares its outer corners with the group: a drawing's corner
 * there is the group's, which another room's group has wherever its
 * members stand, while which desk stands at the corner is this room's
 * accident. So a point on a member costs this much more than as good a
 * point on its group (the least penalty: it decides between points about
 * equally good). */
#define PENALTY_MEMBER 0.001
/* An entity touches the drawing when one of its anchors is this near it (m). */
#define TOUCH_M 0.3
/* Metres per unit of penalty when picking a drawn vertex's first anchor. */
#define PENALTY_M 10.0
#define NEAREST 12
#define INSERT_NEAREST 6
#define MAX_PASSES 8
/* The objective of an encoding that makes no polygon. */
#define NONE (-1e9)

typedef struct {
    char expr[CDSR_TRANSFER_EXPR_MAX];
    cdsr_vec2_t p;
    double penalty;
    bool room, derived;
} cand_t;

typedef struct {
    const cdsr_case_t *c;
    cdsr_polygon_t room;        /* the room's convex outline, CCW (empty: none) */
    cdsr_polygon_t target;      /* the drawing clipped to the room, CCW */
    cdsr_polygon_t drawing, start; /* as given (CCW); its vertices the search starts from */
    double target_area;
    cand_t *cand;
    int ncand;
    int entity_start;           /* the first candidate of the entity being added */
    char (*members)[CDSR_CASE_NAME_MAX]; /* every group member of the case, sorted */
    int nmembers;
    int evaluations;
} ctx_t;

void cdsr_encode_defaults(cdsr_encode_options_t *opt)
{
    memset(opt, 0, sizeof *opt);
    opt->min_iou = CDSR_ENCODE_MIN_IOU;
    opt->derived = true;
    static const int m[] = {10, 25, 50, 75, 100, 150};
    for (size_t i = 0; i < sizeof m / sizeof m[0]; i++)
        opt->margins_cm[i] = m[i];
}

static double dist_to_polygon(const cdsr_polygon_t *p, cdsr_vec2_t q)
{
    if (cdsr_polygon_contains(p, q))
        return 0.0;
    double d = INFINITY;
    for (int i = 0; i < p->n; i++)
        d = fmin(d, cdsr_point_segment_dist(q, p->v[i], p->v[(i + 1) % p->n]));
    return d;
}

static int add_cand(ctx_t *x, const char *fn, const char *entity, cdsr_vec2_t p, double penalty, bool room,
                    bool derived)
{
    /* The same point on the same entity under another name: the first (plain) stays. */
    (void)entity;
    for (int i = x->entity_start; i < x->ncand; i++)
        if (cdsr_vec2_dist(x->cand[i].p, p) < 1e-9)
            return 0;
    if (x->ncand >= CDSR_ENCODE_MAX_CANDIDATES)
        return -1;
    cand_t *k = &x->cand[x->ncand];
    int w = snprintf(k->expr, sizeof k->expr, "(%s %s)", fn, entity);
    if (w < 0 || (size_t)w >= sizeof k->expr)
        return -1;
    k->p = p;
    k->penalty = penalty;
    k->room = room;
    k->derived = derived;
    x->ncand++;
    return 0;
}

static int cmp_name(const void *a, const void *b) { return strcmp(a, b); }

/* The case's group members (the M of every (groupMember G M)) into
 * x->members, sorted: 0, or -1 out of memory. */
static int collect_members(ctx_t *x)
{
    const cdsr_case_t *c = x->c;
    x->members = malloc((size_t)(c->nfacts > 0 ? c->nfacts : 1) * sizeof *x->members);
    if (!x->members)
        return -1;
    x->nmembers = 0;
    for (int i = 0; i < c->nfacts; i++) {
        char g[CDSR_CASE_NAME_MAX], m[CDSR_CASE_NAME_MAX];
        if (strncmp(c->facts[i].text, "(groupMember ", 13) == 0 &&
            sscanf(c->facts[i].text, "(groupMember %63s %63[^) ])", g, m) == 2)
            memcpy(x->members[x->nmembers++], m, sizeof m);
    }
    qsort(x->members, (size_t)x->nmembers, sizeof x->members[0], cmp_name);
    return 0;
}

/* One entity's candidates, its rows rows[0..nrows) of the anchor table. */
static int entity_cands(ctx_t *x, const cdsr_encode_options_t *opt, const char *entity,
                        const cdsr_case_anchor_t *const *rows, int nrows)
{
    cdsr_vec2_t plain[CDSR_ANCHOR_NFUNCTIONS];
    bool have[CDSR_ANCHOR_NFUNCTIONS] = {false};
    int nhave = 0;
    bool touches = false;
    for (int r = 0; r < nrows; r++) {
        int k = cdsr_anchor_parse(rows[r]->function, NULL);
        if (k >= 0 && !have[k]) {
            plain[k] = rows[r]->point;
            have[k] = true;
            nhave++;
        }
        if (dist_to_polygon(&x->target, rows[r]->point) <= TOUCH_M)
            touches = true;
    }
    bool room = strcmp(entity, x->c->room) == 0;
    x->entity_start = x->ncand;
    double base = room ? PENALTY_ROOM : touches ? 0.0 : PENALTY_FAR;
    if (x->nmembers > 0 && bsearch(entity, x->members, (size_t)x->nmembers, sizeof x->members[0], cmp_name))
        base += PENALTY_MEMBER;
    for (int k = 0; k < CDSR_ANCHOR_NFUNCTIONS; k++)
        if (have[k] && add_cand(x, cdsr_anchor_name(k), entity, plain[k], base, room, false) != 0)
            return -1;
    if (room || !opt->derived || nhave < CDSR_ANCHOR_NFUNCTIONS)
        return 0;
    cdsr_anchor_derived_t d = {CDSR_ANCHOR_CENTRE, -1, 0};
    cdsr_vec2_t q;
    char name[64];
    if (cdsr_anchor_derived_eval(plain, &d, &q) == 0 && cdsr_anchor_derived_format(&d, name, sizeof name) == 0 &&
        add_cand(x, name, entity, q, base + PENALTY_DERIVED, false, true) != 0)
        return -1;
    for (int m = 0; m < 8 && opt->margins_cm[m] > 0; m++)
        for (int k = 0; k < CDSR_ANCHOR_NFUNCTIONS; k++) {
            d = (cdsr_anchor_derived_t){CDSR_ANCHOR_OUT_CM, k, opt->margins_cm[m]};
            if (cdsr_anchor_derived_eval(plain, &d, &q) != 0 || cdsr_anchor_derived_format(&d, name, sizeof name) != 0)
                continue;
            /* Pushed out through a wall is no point of this room. */
            if (x->c->room_polygon.n >= 3 && dist_to_polygon(&x->c->room_polygon, q) > 0.05)
                continue;
            if (add_cand(x, name, entity, q, base + PENALTY_DERIVED, false, true) != 0)
                return -1;
        }
    return 0;
}

static int cmp_rows(const void *a, const void *b)
{
    const cdsr_case_anchor_t *const *x = a, *const *y = b;
    return strcmp((*x)->entity, (*y)->entity);
}

static int make_cands(ctx_t *x, const cdsr_encode_options_t *opt)
{
    const cdsr_case_t *c = x->c;
    const cdsr_case_anchor_t **rows = malloc((size_t)(c->nanchors > 0 ? c->nanchors : 1) * sizeof *rows);
    if (!rows)
        return -1;
    for (int i = 0; i < c->nanchors; i++)
        rows[i] = &c->anchors[i];
    /* By entity (stable enough: the table lists an entity's rows together,
     * and the order of candidates only breaks exact ties). */
    qsort(rows, (size_t)c->nanchors, sizeof *rows, cmp_rows);
    int rc = collect_members(x);
    for (int i = 0; i < c->nanchors && rc == 0;) {
        int j = i;
        while (j < c->nanchors && strcmp(rows[j]->entity, rows[i]->entity) == 0)
            j++;
        rc = entity_cands(x, opt, rows[i]->entity, rows + i, j - i);
        i = j;
    }
    free(rows);
    free(x->members);
    x->members = NULL;
    return rc;
}

/* Sutherland-Hodgman: the signed area of p clipped to the convex CCW
 * polygon c. For a simple p the clipped ring may run along c's edges both
 * ways where p leaves and re-enters, which adds no area, so the area is
 * that of p ∩ c. */
#define CLIP_MAX (CDSR_ENCODE_MAX_VERTICES + CDSR_POLYGON_MAX + 8)
static double clip_area(const cdsr_vec2_t *p, int n, const cdsr_vec2_t *c, int nc)
{
    cdsr_vec2_t a[CLIP_MAX], b[CLIP_MAX];
    int na = n;
    memcpy(a, p, sizeof a[0] * (size_t)n);
    for (int e = 0; e < nc && na > 0; e++) {
        cdsr_vec2_t u = c[e], w = c[(e + 1) % nc];
        cdsr_vec2_t d = cdsr_vec2_sub(w, u);
        int nb = 0;
        for (int i = 0; i < na && nb < CLIP_MAX - 2; i++) {
            cdsr_vec2_t s = a[i], t = a[(i + 1) % na];
            double ss = cdsr_vec2_cross(d, cdsr_vec2_sub(s, u)), st = cdsr_vec2_cross(d, cdsr_vec2_sub(t, u));
            if (ss >= 0)
                b[nb++] = s;
            if ((ss >= 0) != (st >= 0)) {
                double k = ss / (ss - st);
                b[nb++] = (cdsr_vec2_t){s.x + k * (t.x - s.x), s.y + k * (t.y - s.y)};
            }
        }
        memcpy(a, b, sizeof a[0] * (size_t)nb);
        na = nb;
    }
    double area = 0;
    for (int i = 0; i < na; i++)
        area += cdsr_vec2_cross(a[i], a[(i + 1) % na]);
    return 0.5 * area;
}

/* area(p ∩ target) by the target's signed fan (the triangles from its
 * first vertex to each edge add up, with their signs, to the target), each
 * a convex clip. */
static double target_inter(const ctx_t *x, const cdsr_polygon_t *p)
{
    const cdsr_polygon_t *t = &x->target;
    double sum = 0;
    for (int i = 1; i + 1 < t->n; i++) {
        cdsr_vec2_t tri[3] = {t->v[0], t->v[i], t->v[i + 1]};
        double s = cdsr_vec2_cross(cdsr_vec2_sub(tri[1], tri[0]), cdsr_vec2_sub(tri[2], tri[0]));
        if (s == 0)
            continue;
        if (s < 0) {
            cdsr_vec2_t k = tri[1];
            tri[1] = tri[2];
            tri[2] = k;
        }
        sum += (s > 0 ? 1 : -1) * clip_area(p->v, p->n, tri, 3);
    }
    return sum;
}

/* The search's IoU: double arithmetic, every piece of the clip counted;
 * the result's IoU is evaluate()'s, exact. */
/* The encoding idx[0..n)'s vertices made a simple polygon: 0, or -1 when
 * they make none. */
static int simple_of(ctx_t *x, const int *idx, int n, cdsr_polygon_t *p)
{
    x->evaluations++;
    p->n = 0;
    for (int i = 0; i < n; i++)
        p->v[p->n++] = x->cand[idx[i]].p;
    return cdsr_transfer_make_simple(p) < 0 ? -1 : 0;
}

static double quick_iou(ctx_t *x, const int *idx, int n)
{
    cdsr_polygon_t p;
    if (simple_of(x, idx, n, &p) != 0)
        return -1;
    double area = x->room.n >= 3 ? clip_area(p.v, p.n, x->room.v, x->room.n) : cdsr_polygon_area(&p);
    double inter = target_inter(x, &p);
    double uni = area + x->target_area - inter;
    return area > 1e-9 && uni > 0 ? fmax(0.0, inter / uni) : -1;
}

/* The encoding idx[0..n)'s polygon and IoU; -1 when it has none. */
static double evaluate(ctx_t *x, const int *idx, int n, cdsr_polygon_t *poly)
{
    cdsr_polygon_t p;
    if (simple_of(x, idx, n, &p) != 0)
        return -1;
    cdsr_polygon_t piece;
    if (x->c->room_polygon.n >= 3) {
        if (cdsr_transfer_clip_exact(&p, &x->c->room_polygon, &piece) < 0)
            return -1;
    } else {
        piece = p;
    }
    double inter = 0;
    if (cdsr_overlap_area(&piece, &x->target, &inter) != CDSR_OVERLAP_OK)
        return -1;
    if (poly)
        *poly = piece;
    double uni = cdsr_polygon_area(&piece) + x->target_area - inter;
    return uni > 0 ? inter / uni : 0.0;
}

static double objective(ctx_t *x, const int *idx, int n, double *iou)
{
    double v = quick_iou(x, idx, n);
    if (iou)
        *iou = v;
    if (v < 0)
        return NONE;
    double pen = PENALTY_VERTEX * n;
    for (int i = 0; i < n; i++)
        pen += x->cand[idx[i]].penalty;
    return v - pen;
}

/* The k candidates nearest q into out (k or fewer); returns how many. */
static int nearest(const ctx_t *x, cdsr_vec2_t q, int k, int *out)
{
    double d[NEAREST];
    int m = 0;
    for (int i = 0; i < x->ncand; i++) {
        double di = cdsr_vec2_dist(x->cand[i].p, q);
        if (m == k && di >= d[m - 1])
            continue;
        int j = m < k ? m++ : m - 1;
        while (j > 0 && d[j - 1] > di) {
            d[j] = d[j - 1];
            out[j] = out[j - 1];
            j--;
        }
        d[j] = di;
        out[j] = i;
    }
    return m;
}

/* The candidate for a drawn vertex: near it, and preferred. */
static int first_pick(const ctx_t *x, cdsr_vec2_t q)
{
    int best = -1;
    double bd = INFINITY;
    for (int i = 0; i < x->ncand; i++) {
        double d = cdsr_vec2_dist(x->cand[i].p, q) + PENALTY_M * x->cand[i].penalty;
        if (d < bd) {
            bd = d;
            best = i;
        }
    }
    return best;
}

/* Hill-climbing from idx: each pass tries, at every vertex, its nearest
 * candidates instead and its removal, then each drawn vertex's nearest
 * candidates inserted where the drawn vertex is nearest the encoding's
 * edge; a change is kept when the objective rises. */
static void climb(ctx_t *x, int *idx, int *n, double *best)
{
    for (int pass = 0; pass < MAX_PASSES; pass++) {
        bool improved = false;
        for (int i = 0; i < *n; i++) {
            int near[NEAREST];
            int m = nearest(x, x->cand[idx[i]].p, NEAREST, near);
            int keep = idx[i];
            for (int k = 0; k < m; k++) {
                if (near[k] == keep)
                    continue;
                int old = idx[i];
                idx[i] = near[k];
                double v = objective(x, idx, *n, NULL);
                if (v > *best + 1e-9) {
                    *best = v;
                    improved = true;
                } else {
                    idx[i] = old;
                }
            }
            if (*n > 3) {
                int t[CDSR_ENCODE_MAX_VERTICES], tn = 0;
                for (int j = 0; j < *n; j++)
                    if (j != i)
                        t[tn++] = idx[j];
                double v = objective(x, t, tn, NULL);
                if (v > *best + 1e-9) {
                    *best = v;
                    memcpy(idx, t, sizeof t[0] * (size_t)tn);
                    *n = tn;
                    improved = true;
                    i--;
                }
            }
        }
        for (int tv = 0; tv < x->target.n && *n < CDSR_ENCODE_MAX_VERTICES; tv++) {
            cdsr_vec2_t q = x->target.v[tv];
            int at = 0;
            double ad = INFINITY;
            for (int j = 0; j < *n; j++) {
                double d = cdsr_point_segment_dist(q, x->cand[idx[j]].p, x->cand[idx[(j + 1) % *n]].p);
                if (d < ad) {
                    ad = d;
                    at = j + 1;
                }
            }
            int near[NEAREST];
            int m = nearest(x, q, INSERT_NEAREST, near);
            int bestk = -1;
            double bv = *best;
            for (int k = 0; k < m; k++) {
                int t[CDSR_ENCODE_MAX_VERTICES];
                memcpy(t, idx, sizeof t[0] * (size_t)at);
                t[at] = near[k];
                memcpy(t + at + 1, idx + at, sizeof t[0] * (size_t)(*n - at));
                double v = objective(x, t, *n + 1, NULL);
                if (v > bv + 1e-9) {
                    bv = v;
                    bestk = near[k];
                }
            }
            if (bestk >= 0) {
                memmove(idx + at + 1, idx + at, sizeof idx[0] * (size_t)(*n - at));
                idx[at] = bestk;
                (*n)++;
                *best = bv;
                improved = true;
            }
        }
        if (!improved)
            break;
    }
}

/* Drops the vertex whose removal changes the area least until at most max remain. */
static void reduce(cdsr_polygon_t *p, int max)
{
    while (p->n > max) {
        int best = 0;
        double bd = INFINITY;
        for (int i = 0; i < p->n; i++) {
            cdsr_vec2_t a = p->v[(i + p->n - 1) % p->n], b = p->v[i], c = p->v[(i + 1) % p->n];
            double d = fabs(cdsr_vec2_cross(cdsr_vec2_sub(b, a), cdsr_vec2_sub(c, a)));
            if (d < bd) {
                bd = d;
                best = i;
            }
        }
        memmove(&p->v[best], &p->v[best + 1], sizeof p->v[0] * (size_t)(p->n - best - 1));
        p->n--;
    }
}

static int encode(ctx_t *xp, const cdsr_case_t *c, const cdsr_polygon_t *drawing, const cdsr_encode_options_t *opt,
                  cdsr_encode_result_t *out, char *msg, size_t msglen);

int cdsr_encode_polygon(const cdsr_case_t *c, const cdsr_polygon_t *drawing, const cdsr_encode_options_t *opt,
                        cdsr_encode_result_t *out, char *msg, size_t msglen)
{
    memset(out, 0, sizeof *out);
    out->iou = 0;
    cdsr_encode_options_t def;
    if (!opt) {
        cdsr_encode_defaults(&def);
        opt = &def;
    }
    /* On the heap: three polygons are 12 KB, over a library frame's budget. */
    ctx_t *xp = calloc(1, sizeof *xp);
    if (!xp) {
        snprintf(msg, msglen, "out of memory");
        return CDSR_ENCODE_ELIMIT;
    }
    int rc = encode(xp, c, drawing, opt, out, msg, msglen);
    free(xp->cand);
    free(xp);
    return rc;
}

static int encode(ctx_t *xp, const cdsr_case_t *c, const cdsr_polygon_t *drawing, const cdsr_encode_options_t *opt,
                  cdsr_encode_result_t *out, char *msg, size_t msglen)
{
    xp->c = c;
    xp->drawing = *drawing;

    if (xp->drawing.n < 3 || !cdsr_polygon_finite(&xp->drawing) || cdsr_polygon_self_intersects(&xp->drawing) || !(cdsr_polygon_area(&xp->drawing) > 1e-9)) {
        snprintf(msg, msglen, "the drawing (%d points) is not a simple polygon with an area", drawing->n);
        return CDSR_ENCODE_EBAD;
    }
    cdsr_polygon_make_ccw(&xp->drawing);
    if (c->room_polygon.n >= 3) {
        if (cdsr_transfer_clip_exact(&xp->drawing, &c->room_polygon, &xp->target) < 0) {
            snprintf(msg, msglen, "the drawing lies outside the room");
            return CDSR_ENCODE_EBAD;
        }
    } else {
        xp->target = xp->drawing;
    }
    cdsr_polygon_make_ccw(&xp->target);
    xp->target_area = cdsr_polygon_area(&xp->target);
    if (c->room_polygon.n >= 3) {
        if (cdsr_transfer_is_convex(&c->room_polygon)) {
            xp->room = c->room_polygon;
            cdsr_transfer_clean(&xp->room);
        } else {
            cdsr_transfer_convex_hull(&c->room_polygon, &xp->room);
        }
        cdsr_polygon_make_ccw(&xp->room);
    }
    if (c->nanchors == 0) {
        snprintf(msg, msglen, "the room's case has no anchor table");
        return CDSR_ENCODE_EBAD;
    }
    xp->cand = malloc(sizeof *xp->cand * CDSR_ENCODE_MAX_CANDIDATES);
    if (!xp->cand) {
        snprintf(msg, msglen, "out of memory");
        return CDSR_ENCODE_ELIMIT;
    }
    if (make_cands(xp, opt) != 0) {
        snprintf(msg, msglen, "more than %d anchor points in the room", CDSR_ENCODE_MAX_CANDIDATES);
        return CDSR_ENCODE_ELIMIT;
    }
    xp->start = xp->target;
    reduce(&xp->start, CDSR_ENCODE_MAX_VERTICES - 1);
    int idx[CDSR_ENCODE_MAX_VERTICES], n = 0;
    for (int i = 0; i < xp->start.n; i++) {
        int k = first_pick(xp, xp->start.v[i]);
        if (k >= 0 && (n == 0 || idx[n - 1] != k))
            idx[n++] = k;
    }
    if (n > 1 && idx[n - 1] == idx[0])
        n--;
    double best = n >= 3 ? objective(xp, idx, n, NULL) : NONE;
    if (best <= NONE) {
        /* The drawn vertices' picks make no polygon: the drawing's
         * bounding corners' nearest anchors, whatever their kind. */
        n = 0;
        double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
        for (int i = 0; i < xp->target.n; i++) {
            x0 = fmin(x0, xp->target.v[i].x);
            y0 = fmin(y0, xp->target.v[i].y);
            x1 = fmax(x1, xp->target.v[i].x);
            y1 = fmax(y1, xp->target.v[i].y);
        }
        cdsr_vec2_t box[4] = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
        for (int i = 0; i < 4; i++) {
            int near[NEAREST], m = nearest(xp, box[i], NEAREST, near);
            for (int k = 0; k < m; k++) {
                bool used = false;
                for (int j = 0; j < n; j++)
                    used |= idx[j] == near[k] || cdsr_vec2_dist(xp->cand[idx[j]].p, xp->cand[near[k]].p) < 1e-6;
                if (!used) {
                    idx[n++] = near[k];
                    break;
                }
            }
        }
        best = n >= 3 ? objective(xp, idx, n, NULL) : NONE;
    }
    if (best <= NONE) {
        snprintf(msg, msglen,
                 "no encoding reproduces the drawing: best IoU 0.000 < %.2f: no anchor points of the room "
                 "(%d of them) make a polygon near it",
                 opt->min_iou, xp->ncand);
        return CDSR_ENCODE_EPOOR;
    }
    climb(xp, idx, &n, &best);
    out->n = n;
    for (int i = 0; i < n; i++) {
        snprintf(out->expr[i], sizeof out->expr[i], "%s", xp->cand[idx[i]].expr);
        out->nroom += xp->cand[idx[i]].room;
        out->nderived += xp->cand[idx[i]].derived;
    }
    out->iou = evaluate(xp, idx, n, &out->polygon);
    out->evaluations = xp->evaluations;
    if (out->iou < opt->min_iou) {
        double inter = 0;
        cdsr_overlap_area(&out->polygon, &xp->target, &inter);
        snprintf(msg, msglen,
                 "no encoding reproduces the drawing: the best of %d tried has IoU %.3f < %.2f; it misses "
                 "%.2f m2 of the drawing's %.2f m2 and adds %.2f m2 outside it: the room's objects have no "
                 "anchor points along the drawing's edges",
                 out->evaluations, out->iou, opt->min_iou, xp->target_area - inter, xp->target_area,
                 cdsr_polygon_area(&out->polygon) - inter);
        return CDSR_ENCODE_EPOOR;
    }
    snprintf(msg, msglen, "encoded on %d anchor points (%d on the room, %d derived): IoU %.3f", n, out->nroom,
             out->nderived, out->iou);
    return CDSR_ENCODE_OK;
}

int cdsr_encode_facts(const cdsr_encode_result_t *r, const char *entity, char facts[][CDSR_CASE_FACT_MAX])
{
    for (int i = 0; i < r->n; i++) {
        int w = snprintf(facts[i], CDSR_CASE_FACT_MAX, "(boundarySegment %s %s %s)", entity, r->expr[i],
                         r->expr[(i + 1) % r->n]);
        if (w < 0 || w >= CDSR_CASE_FACT_MAX)
            return -1;
    }
    return r->n;
}
