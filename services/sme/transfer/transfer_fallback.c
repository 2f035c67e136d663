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
 * region. Where they fit no likeness (a single mapped object near, or a
 * scale out of bounds), the point moves with its nearest mapped object
 * (the region re-anchored on its nearest mapped neighbour), turned as the
 * mapping's orientation variant turns the base. Every other endpoint
 * is the mapped entity's own anchor, as the candidate inference gives it. */
#include "transfer_cache.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "anchor_derived.h"
#include "centroids.h"
#include "fact.h"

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

/* The mean of an entity's anchor points (centroids.h): its centroid, near enough. */
static bool centroid(const cdsr_centroids_t *t, const char *entity, cdsr_vec2_t *out)
{
    const cdsr_centroid_t *c = cdsr_centroids_find(t, entity);
    if (c)
        *out = c->point;
    return c != NULL;
}

/* The mapping's entity pairs with a place in both rooms (type symbols have
 * none); *pairs malloc'd. */
static int mapped_pairs(const cdsr_sme_mapping_t *m, const cdsr_case_t *base, const cdsr_case_t *target,
                        pair_t **pairs)
{
    int nc = cdsr_sme_mapping_ncorrespondences(m), n = 0;
    cdsr_centroids_t bc, tc;
    *pairs = malloc(((size_t)nc + 1) * sizeof **pairs);
    bool made = *pairs && cdsr_centroids_make(base, &bc) == 0;
    if (made && cdsr_centroids_make(target, &tc) != 0) {
        cdsr_centroids_free(&bc);
        made = false;
    }
    if (!made) {
        free(*pairs);
        *pairs = NULL;
        return -1;
    }
    for (int i = 0; i < nc; i++) {
        const cdsr_sme_corr_t *c = cdsr_sme_mapping_correspondence(m, i);
        if (!c->is_entity || strcmp(c->base, base->room) == 0)
            continue;
        pair_t p;
        if (centroid(&bc, c->base, &p.b) && centroid(&tc, c->target, &p.t))
            (*pairs)[n++] = p;
    }
    cdsr_centroids_free(&bc);
    cdsr_centroids_free(&tc);
    return n;
}

static int by_distance(const void *a, const void *b)
{
    double x = ((const pair_t *)a)->d, y = ((const pair_t *)b)->d;
    return (x > y) - (x < y);
}

/* The offset (dx, dy) in the base turned as orientation variant v says
 * (orient.h: mirror x when v >= 4, then (v & 3) x 90 degrees
 * counter-clockwise). */
static cdsr_vec2_t turn(int v, double dx, double dy)
{
    if (v >= 4)
        dx = -dx;
    for (int k = 0; k < (v & 3); k++) {
        double t = dx;
        dx = -dy;
        dy = t;
    }
    return (cdsr_vec2_t){dx, dy};
}

/* P carried through the similarity fitted (least squares, as complex
 * numbers: t = s z + c, z = b or its conjugate when the variant mirrors)
 * to the k pairs nearest it: 1. When they fit no likeness (too few, too
 * close together, or a scale out of bounds), P re-anchored on the nearest
 * mapped object, its offset turned as the variant turns the base: 2. */
static int carry(cdsr_vec2_t p, pair_t *pairs, int n, int variant, cdsr_vec2_t *out, int *used)
{
    for (int i = 0; i < n; i++)
        pairs[i].d = hypot(pairs[i].b.x - p.x, pairs[i].b.y - p.y);
    qsort(pairs, (size_t)n, sizeof *pairs, by_distance);
    int k = n < FIT_NEIGHBOURS ? n : FIT_NEIGHBOURS;
    double my = variant >= 4 ? -1 : 1;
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
    /* A spread under 10 cm fixes a shift, not a turn. */
    if (k >= 2 && ss > 0.01) {
        double ar = sr / ss, ai = si / ss, scale = hypot(ar, ai);
        if (scale <= FIT_MAX_SCALE && scale >= 1 / FIT_MAX_SCALE) {
            double zx = p.x - bx, zy = my * p.y - by;
            *out = (cdsr_vec2_t){tx + ar * zx - ai * zy, ty + ai * zx + ar * zy};
            *used = k;
            return 1;
        }
    }
    cdsr_vec2_t d = turn(variant, p.x - pairs[0].b.x, p.y - pairs[0].b.y);
    *out = (cdsr_vec2_t){pairs[0].t.x + d.x, pairs[0].t.y + d.y};
    *used = 0;
    return 2;
}

int cdsr_transfer_fallback_segments(const cdsr_sme_mapping_t *m, const cdsr_library_region_t *turned,
                                    const cdsr_library_region_t *taught, const cdsr_case_t *base,
                                    const cdsr_case_t *target, int variant, cdsr_transfer_segment_t *segs,
                                    int *carried, int *fitted, int *reanchored, char *why, size_t whylen)
{
    *carried = *fitted = *reanchored = 0;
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
            const char *x = k ? turned->seg[s].to : turned->seg[s].from;
            char fn[CDSR_FACT_ARG_MAX], ent[CDSR_FACT_ARG_MAX];
            if (cdsr_fact_anchor(x, fn, ent, sizeof fn) != 0) {
                snprintf(why, whylen, "fallback: %s is not an anchor expression", x);
                rc = -1;
                break;
            }
            const char *te = cdsr_sme_mapping_target_of(m, ent);
            cdsr_vec2_t pt;
            char *expr = k ? segs[s].to : segs[s].from;
            /* Derived anchors (Out<N>Cm, Centre: lib/anchor_derived.h) are
             * computed from the plain rows, on either side. */
            if (te && cdsr_anchor_derived_lookup(target, te, fn, &pt) == 0) {
                snprintf(expr, CDSR_TRANSFER_EXPR_MAX, "(%.60s %.60s)", fn, te);
            } else {
                /* The point as taught, in the base's own frame (the fit
                 * takes the orientation). */
                char tfn[CDSR_FACT_ARG_MAX], tent[CDSR_FACT_ARG_MAX];
                cdsr_vec2_t ba;
                int used = 0, how = 0;
                if (cdsr_fact_anchor(k ? taught->seg[s].to : taught->seg[s].from, tfn, tent, sizeof tfn) != 0 ||
                    cdsr_anchor_derived_lookup(base, tent, tfn, &ba) != 0) {
                    snprintf(why, whylen, "fallback: %s cannot be carried (the base lacks it)", x);
                    rc = -1;
                    break;
                }
                how = carry(ba, pairs, np, variant, &pt, &used);
                snprintf(expr, CDSR_TRANSFER_EXPR_MAX, "(carried %.100s)", ent);
                bool again = false;
                for (int i = 0; i < *carried && !again; i++)
                    again = strcmp(seen[i], x) == 0;
                if (!again) {
                    seen[(*carried)++] = x;
                    *reanchored += how == 2;
                }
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

/* Whether any of c's typed objects of type `type` has its centroid
 * (cent, c's) in p. */
static bool holds_type(const cdsr_case_t *c, const cdsr_centroids_t *cent, const cdsr_polygon_t *p, const char *type)
{
    for (int i = 0; i < c->nfacts; i++) {
        cdsr_fact_parts_t f;
        char err[64];
        cdsr_vec2_t q;
        if (strncmp(c->facts[i].text, "(isa ", 5) == 0 && cdsr_fact_split(c->facts[i].text, &f, err, sizeof err) == 0 &&
            f.nargs == 2 && strcmp(f.args[1], type) == 0 && centroid(cent, f.args[0], &q) && cdsr_polygon_contains(p, q))
            return true;
    }
    return false;
}

/* Whether any of c's objects has type `type`. */
static bool has_type(const cdsr_case_t *c, const char *type)
{
    char needle[CDSR_FACT_ARG_MAX + 4];
    snprintf(needle, sizeof needle, " %s)", type);
    for (int i = 0; i < c->nfacts; i++)
        if (strncmp(c->facts[i].text, "(isa ", 5) == 0 && strstr(c->facts[i].text, needle))
            return true;
    return false;
}

/* Whether entity e of c is a group (it has groupMember facts). */
static bool is_group(const cdsr_case_t *c, const char *e)
{
    char prefix[CDSR_FACT_ARG_MAX + 16];
    int n = snprintf(prefix, sizeof prefix, "(groupMember %s ", e);
    for (int i = 0; i < c->nfacts; i++)
        if (strncmp(c->facts[i].text, prefix, (size_t)n) == 0)
            return true;
    return false;
}

/* cdsr_transfer_foreign_content with the two rooms' centroids. */
static int foreign_content(const cdsr_case_t *base, const cdsr_centroids_t *bc, const cdsr_polygon_t *taught,
                           const cdsr_case_t *target, const cdsr_centroids_t *tc, const cdsr_polygon_t *found,
                           const cdsr_world_types_t *kinds, char *why, size_t whylen)
{
    for (int i = 0; i < target->nfacts; i++) {
        cdsr_fact_parts_t f;
        char err[64];
        cdsr_vec2_t q;
        if (strncmp(target->facts[i].text, "(isa ", 5) != 0 ||
            cdsr_fact_split(target->facts[i].text, &f, err, sizeof err) != 0 || f.nargs != 2 ||
            !centroid(tc, f.args[0], &q) || !cdsr_polygon_contains(found, q))
            continue;
        /* A group is judged by its members, which are objects here too: its
         * centre need not lie on any of them (an L of chairs has it in the
         * crook, in the middle of the region the chairs surround). */
        if (is_group(target, f.args[0]))
            continue;
        const char *type = f.args[1];
        /* A type the base room lacks says nothing either way. */
        if (!has_type(base, type) || holds_type(base, bc, taught, type))
            continue;
        /* Nor does one whose kind the taught region holds (a sofa where
         * it held an armchair). */
        bool kin = false;
        const char *kind = cdsr_world_types_kind(kinds, type);
        for (int k = 0; kind && k < kinds->ntypes && !kin; k++) {
            const char *other = kinds->types[k].name;
            kin = strcmp(other, type) != 0 && cdsr_transfer_same_kind(kinds, type, other) &&
                  holds_type(base, bc, taught, other);
        }
        if (kin)
            continue;
        snprintf(why, whylen, "fallback: the region would hold %s, a %s, which the taught one holds none of",
                 f.args[0], type);
        return 1;
    }
    return 0;
}

int cdsr_transfer_foreign_content(const cdsr_case_t *base, const cdsr_polygon_t *taught, const cdsr_case_t *target,
                                  const cdsr_polygon_t *found, const cdsr_world_types_t *kinds, char *why,
                                  size_t whylen)
{
    cdsr_centroids_t bc, tc;
    bool made = cdsr_centroids_make(base, &bc) == 0;
    if (made && cdsr_centroids_make(target, &tc) != 0) {
        cdsr_centroids_free(&bc);
        made = false;
    }
    if (!made) {
        snprintf(why, whylen, "fallback: out of memory for the content check");
        return 1;
    }
    int rc = foreign_content(base, &bc, taught, target, &tc, found, kinds, why, whylen);
    cdsr_centroids_free(&bc);
    cdsr_centroids_free(&tc);
    return rc;
}
