/* Whether a transferred region holds what the taught one held (transfer.h,
 * cdsr_transfer_content_disagreement): the paper's future work of checking
 * a transfer's QSRs against the base's.
 *
 * Why these two measures: a region found by analogy can land on a part of
 * the room that is structurally alike but placed differently (the back row
 * of desks for the front one, a side table for the presentation wall).
 * What it contains (the share of each type's objects inside) and where it
 * lies relative to each kind of object (the distance from its centroid to
 * the nearest object of the type, over the room's diagonal) tell those
 * apart, and neither depends on the room's orientation. */
#include "transfer.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "centroids.h"
#include "fact.h"

#define MAX_TYPES 64

typedef struct {
    cdsr_vec2_t sum;  /* the centroid (centroids.h) */
    int type;         /* index into the type table, -1 untyped */
    bool room;        /* the room entity itself: never counted */
} ent_t;

typedef struct cdsr_transfer_content {
    int nents, ntypes;
    ent_t *ents;
    char types[MAX_TYPES][CDSR_CASE_NAME_MAX];
    double diag;
} profile_t;

static int profile(const cdsr_case_t *c, profile_t *p)
{
    memset(p, 0, sizeof *p);
    cdsr_centroids_t cent;
    if (cdsr_centroids_make(c, &cent) != 0)
        return -1;
    p->ents = calloc((size_t)cent.n + 1, sizeof *p->ents);
    if (!p->ents) {
        cdsr_centroids_free(&cent);
        return -1;
    }
    /* ents[k] is cent.v[k]'s entity, the room's left untyped (it has no isa) */
    for (int k = 0; k < cent.n; k++) {
        p->ents[k].sum = cent.v[k].point;
        p->ents[k].type = -1;
        p->ents[k].room = strcmp(cent.v[k].entity, c->room) == 0;
    }
    p->nents = cent.n;
    for (int i = 0; i < c->nfacts; i++) {
        if (strncmp(c->facts[i].text, "(isa ", 5) != 0)
            continue;
        cdsr_fact_parts_t f;
        char err[64];
        if (cdsr_fact_split(c->facts[i].text, &f, err, sizeof err) != 0 || f.nargs != 2)
            continue;
        const cdsr_centroid_t *e = cdsr_centroids_find(&cent, f.args[0]);
        int k = e ? (int)(e - cent.v) : -1;
        if (k < 0 || p->ents[k].room || p->ents[k].type >= 0)
            continue;
        int t = 0;
        while (t < p->ntypes && strcmp(p->types[t], f.args[1]) != 0)
            t++;
        if (t == p->ntypes) {
            if (p->ntypes == MAX_TYPES)
                continue;
            snprintf(p->types[p->ntypes++], CDSR_CASE_NAME_MAX, "%.63s", f.args[1]);
        }
        p->ents[k].type = t;
    }
    cdsr_centroids_free(&cent);
    double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
    for (int i = 0; i < c->room_polygon.n; i++) {
        cdsr_vec2_t v = c->room_polygon.v[i];
        x0 = fmin(x0, v.x), x1 = fmax(x1, v.x), y0 = fmin(y0, v.y), y1 = fmax(y1, v.y);
    }
    for (int i = 0; i < p->nents && c->room_polygon.n < 3; i++) {
        cdsr_vec2_t v = p->ents[i].sum;
        if (!p->ents[i].room)
            x0 = fmin(x0, v.x), x1 = fmax(x1, v.x), y0 = fmin(y0, v.y), y1 = fmax(y1, v.y);
    }
    p->diag = x1 > x0 && y1 > y0 ? hypot(x1 - x0, y1 - y0) : 1;
    return 0;
}

/* Per type t: the share of its objects inside poly, the distance from
 * poly's centroid to the nearest one (over the diagonal), -1 when none. */
static void measure(const profile_t *p, const cdsr_polygon_t *poly, int t, double *inside, double *dist)
{
    cdsr_vec2_t c = cdsr_polygon_centroid(poly);
    int n = 0, in = 0;
    double best = INFINITY;
    for (int i = 0; i < p->nents; i++) {
        if (p->ents[i].type != t)
            continue;
        n++;
        in += cdsr_polygon_contains(poly, p->ents[i].sum);
        best = fmin(best, cdsr_vec2_dist(c, p->ents[i].sum));
    }
    *inside = n ? (double)in / n : -1;
    *dist = n ? best / p->diag : -1;
}

cdsr_transfer_content_t *cdsr_transfer_content_new(const cdsr_case_t *c)
{
    profile_t *p = c ? malloc(sizeof *p) : NULL;
    if (p && profile(c, p) != 0) {
        free(p);
        p = NULL;
    }
    return p;
}

void cdsr_transfer_content_free(cdsr_transfer_content_t *p)
{
    if (!p)
        return;
    free(p->ents);
    free(p);
}

double cdsr_transfer_content_compare(const cdsr_transfer_content_t *b, const cdsr_polygon_t *base_region,
                                     const cdsr_transfer_content_t *t, const cdsr_polygon_t *found)
{
    if (!b || !t || !base_region || !found || base_region->n < 3 || found->n < 3)
        return 0;
    double sum = 0;
    int n = 0;
    for (int i = 0; i < b->ntypes; i++) {
        int j = 0;
        while (j < t->ntypes && strcmp(b->types[i], t->types[j]) != 0)
            j++;
        if (j == t->ntypes)
            continue;
        double bi, bd, ti, td;
        measure(b, base_region, i, &bi, &bd);
        measure(t, found, j, &ti, &td);
        if (bi < 0 || ti < 0)
            continue;
        sum += fabs(bi - ti) + fabs(bd - td);
        n++;
    }
    return n ? sum / n : 0;
}

double cdsr_transfer_content_disagreement(const cdsr_case_t *base, const cdsr_polygon_t *base_region,
                                          const cdsr_case_t *target, const cdsr_polygon_t *found)
{
    if (!base || !target || !base_region || !found || base_region->n < 3 || found->n < 3)
        return 0;
    cdsr_transfer_content_t *b = cdsr_transfer_content_new(base), *t = b ? cdsr_transfer_content_new(target) : NULL;
    double d = cdsr_transfer_content_compare(b, base_region, t, found);
    cdsr_transfer_content_free(b);
    cdsr_transfer_content_free(t);
    return d;
}
