/* The transfer's fallback (transfer_cache.h): a region whose anchors a
 * mapping does not all cover, carried through the correspondences it has.
 *
 * Why a similarity fitted to the nearest mapped objects: the region was
 * taught relative to the things around it; where the target lacks one of
 * them (no bookshelf) or SME left it unmapped, the objects mapped around it
 * say how that part of the base room sits in the target (shifted, turned,
 * mirrored, a little larger), and a similarity (rotation, uniform scale,
 * translation, with the reflection of the mapping's orientation variant)
 * is the most a handful of point pairs determine without bending the
 * region. With a single mapped object near, the point moves with it (the
 * region re-anchored on its nearest mapped neighbour). Every other endpoint
 * is the mapped entity's own anchor, as the candidate inference gives it. */
#include "transfer_cache.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "library_fact.h"

/* The mapped objects the fit uses around a carried point: enough to fix a
 * rotation and scale against one misplaced object, few enough to stay
 * local (a room's other side may be arranged differently). */
#define FIT_NEIGHBOURS 4
/* A fit scaling the base by more than this (or less than its inverse) is
 * no likeness of the room: the point is not carried. */
#define FIT_MAX_SCALE 2.0

typedef struct {
    cdsr_vec2_t b, t; /* the entity's centroid in the base and the target */
    double d;         /* its base distance to the point being carried */
} pair_t;

/* The mean of an entity's anchor points: its centroid, near enough. */
static bool centroid(const cdsr_case_t *c, const char *entity, cdsr_vec2_t *out)
{
    double x = 0, y = 0;
    int n = 0;
    for (int i = 0; i < c->nanchors; i++)
        if (strcmp(c->anchors[i].entity, entity) == 0) {
            x += c->anchors[i].point.x;
            y += c->anchors[i].point.y;
            n++;
        }
    if (n == 0)
        return false;
    *out = (cdsr_vec2_t){x / n, y / n};
    return true;
}

/* The mapping's entity pairs with a place in both rooms (type symbols have
 * none); *pairs malloc'd. */
static int mapped_pairs(const cdsr_sme_mapping_t *m, const cdsr_case_t *base, const cdsr_case_t *target,
                        pair_t **pairs)
{
    int nc = cdsr_sme_mapping_ncorrespondences(m), n = 0;
    *pairs = malloc(((size_t)nc + 1) * sizeof **pairs);
    if (!*pairs)
        return -1;
    for (int i = 0; i < nc; i++) {
        const cdsr_sme_corr_t *c = cdsr_sme_mapping_correspondence(m, i);
        if (!c->is_entity || strcmp(c->base, base->room) == 0)
            continue;
        pair_t p;
        if (centroid(base, c->base, &p.b) && centroid(target, c->target, &p.t))
            (*pairs)[n++] = p;
    }
    return n;
}

static int by_distance(const void *a, const void *b)
{
    double x = ((const pair_t *)a)->d, y = ((const pair_t *)b)->d;
    return (x > y) - (x < y);
}

/* P carried through the similarity fitted (least squares, as complex
 * numbers: t = s z + c, z = b or its conjugate) to the k pairs nearest it;
 * 0, or -1 when the fit is no likeness (scale out of bounds). */
static int carry(cdsr_vec2_t p, pair_t *pairs, int n, bool mirrored, cdsr_vec2_t *out, int *used)
{
    for (int i = 0; i < n; i++)
        pairs[i].d = hypot(pairs[i].b.x - p.x, pairs[i].b.y - p.y);
    qsort(pairs, (size_t)n, sizeof *pairs, by_distance);
    int k = n < FIT_NEIGHBOURS ? n : FIT_NEIGHBOURS;
    *used = k;
    double my = mirrored ? -1 : 1;
    double bx = 0, by = 0, tx = 0, ty = 0;
    for (int i = 0; i < k; i++) {
        bx += pairs[i].b.x, by += my * pairs[i].b.y;
        tx += pairs[i].t.x, ty += pairs[i].t.y;
    }
    bx /= k, by /= k, tx /= k, ty /= k;
    double sr = 0, si = 0, ss = 0;
    for (int i = 0; i < k; i++) {
        double zx = pairs[i].b.x - bx, zy = my * pairs[i].b.y - by;
        double wx = pairs[i].t.x - tx, wy = pairs[i].t.y - ty;
        sr += wx * zx + wy * zy; /* w conj(z) */
        si += wy * zx - wx * zy;
        ss += zx * zx + zy * zy;
    }
    double ar = 1, ai = 0;
    /* Spread under 10 cm: the neighbours fix a shift, not a turn. */
    if (k >= 2 && ss > 0.01) {
        ar = sr / ss, ai = si / ss;
        double scale = hypot(ar, ai);
        if (scale > FIT_MAX_SCALE || scale < 1 / FIT_MAX_SCALE)
            return -1;
    } else if (mirrored) {
        return -1; /* a shift alone cannot mirror */
    }
    double zx = p.x - bx, zy = my * p.y - by;
    *out = (cdsr_vec2_t){tx + ar * zx - ai * zy, ty + ai * zx + ar * zy};
    return 0;
}

int cdsr_transfer_fallback_segments(const cdsr_sme_mapping_t *m, const cdsr_library_region_t *turned,
                                    const cdsr_library_region_t *taught, const cdsr_case_t *base,
                                    const cdsr_case_t *target, bool mirrored, cdsr_transfer_segment_t *segs,
                                    int *carried, int *fitted, char *why, size_t whylen)
{
    *carried = *fitted = 0;
    pair_t *pairs = NULL;
    int np = mapped_pairs(m, base, target, &pairs);
    if (np < 0) {
        snprintf(why, whylen, "fallback: out of memory");
        return -1;
    }
    if (np == 0) {
        free(pairs);
        snprintf(why, whylen, "fallback: the mapping places no object");
        return -1;
    }
    int rc = 0;
    const char *seen[2 * CDSR_TRANSFER_MAX_SEGMENTS]; /* the distinct points carried */
    for (int s = 0; s < turned->nsegments && rc == 0; s++)
        for (int k = 0; k < 2 && rc == 0; k++) {
            const char *x = k ? turned->to[s] : turned->from[s];
            char fn[CDSR_FACT_ARG_MAX], ent[CDSR_FACT_ARG_MAX];
            if (cdsr_fact_anchor(x, fn, ent, sizeof fn) != 0) {
                snprintf(why, whylen, "fallback: %s is not an anchor expression", x);
                rc = -1;
                break;
            }
            const char *te = cdsr_sme_mapping_target_of(m, ent);
            const cdsr_case_anchor_t *an = te ? cdsr_case_find_anchor(target, te, fn) : NULL;
            cdsr_vec2_t pt;
            char *expr = k ? segs[s].to : segs[s].from;
            if (an) {
                pt = an->point;
                snprintf(expr, CDSR_TRANSFER_EXPR_MAX, "(%.60s %.60s)", fn, te);
            } else {
                /* The point as taught, in the base's own frame (the fit
                 * takes the orientation). */
                char tfn[CDSR_FACT_ARG_MAX], tent[CDSR_FACT_ARG_MAX];
                const cdsr_case_anchor_t *ba = NULL;
                if (cdsr_fact_anchor(k ? taught->to[s] : taught->from[s], tfn, tent, sizeof tfn) == 0)
                    ba = cdsr_case_find_anchor(base, tent, tfn);
                int used = 0;
                if (!ba || carry(ba->point, pairs, np, mirrored, &pt, &used) != 0) {
                    snprintf(why, whylen, "fallback: %s cannot be carried (%s)", x,
                             ba ? "the nearest mapped objects fit no similarity" : "the base lacks it");
                    rc = -1;
                    break;
                }
                snprintf(expr, CDSR_TRANSFER_EXPR_MAX, "(carried %.100s)", ent);
                bool again = false;
                for (int i = 0; i < *carried && !again; i++)
                    again = strcmp(seen[i], x) == 0;
                if (!again)
                    seen[(*carried)++] = x;
                if (used > *fitted)
                    *fitted = used;
            }
            if (k)
                segs[s].b = pt;
            else
                segs[s].a = pt;
        }
    free(pairs);
    return rc;
}
