#include "transfer_poly.h"

#include "hull.h"
#include "overlap.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static bool same_point(cdsr_vec2_t a, cdsr_vec2_t b) { return cdsr_vec2_dist(a, b) <= CDSR_TRANSFER_EPS; }

static int push(cdsr_polygon_t *p, cdsr_vec2_t q)
{
    if (p->n > 0 && same_point(p->v[p->n - 1], q))
        return 0;
    if (p->n >= CDSR_POLYGON_MAX)
        return -1;
    p->v[p->n++] = q;
    return 0;
}

int cdsr_transfer_chain(const cdsr_transfer_segment_t *segs, int n, cdsr_polygon_t *out, char *err, size_t errlen)
{
    out->n = 0;
    if (n < 1 || n > CDSR_TRANSFER_MAX_SEGMENTS) {
        snprintf(err, errlen, "%d boundary segments: expected 1..%d", n, CDSR_TRANSFER_MAX_SEGMENTS);
        return -1;
    }
    bool used[CDSR_TRANSFER_MAX_SEGMENTS] = {false};
    const char *end = NULL;
    for (int k = 0; k < n; k++) {
        int pick = -1;
        bool reversed = false;
        if (end) {
            for (int i = 0; i < n && pick < 0; i++)
                if (!used[i] && strcmp(segs[i].from, end) == 0)
                    pick = i;
            for (int i = 0; i < n && pick < 0; i++)
                if (!used[i] && strcmp(segs[i].to, end) == 0) {
                    pick = i;
                    reversed = true;
                }
        }
        for (int i = 0; i < n && pick < 0; i++)
            if (!used[i])
                pick = i;
        used[pick] = true;
        const cdsr_transfer_segment_t *s = &segs[pick];
        cdsr_vec2_t a = reversed ? s->b : s->a, b = reversed ? s->a : s->b;
        if (push(out, a) != 0 || push(out, b) != 0) {
            snprintf(err, errlen, "the chained polygon has more than %d vertices", CDSR_POLYGON_MAX);
            return -1;
        }
        end = reversed ? s->from : s->to;
    }
    if (out->n > 1 && same_point(out->v[0], out->v[out->n - 1]))
        out->n--;
    return 0;
}

/* |sin| of the turn at b is below this: b is on the line through a and c. */
#define COLLINEAR_SIN 1e-9

static bool collinear(cdsr_vec2_t a, cdsr_vec2_t b, cdsr_vec2_t c)
{
    cdsr_vec2_t u = cdsr_vec2_sub(b, a), w = cdsr_vec2_sub(c, b);
    double lu = hypot(u.x, u.y), lw = hypot(w.x, w.y);
    if (lu <= CDSR_TRANSFER_EPS || lw <= CDSR_TRANSFER_EPS)
        return true;
    return fabs(cdsr_vec2_cross(u, w)) <= COLLINEAR_SIN * lu * lw;
}

static void remove_at(cdsr_polygon_t *p, int i)
{
    memmove(&p->v[i], &p->v[i + 1], (size_t)(p->n - i - 1) * sizeof p->v[0]);
    p->n--;
}

void cdsr_transfer_clean(cdsr_polygon_t *p)
{
    bool changed = true;
    while (changed && p->n >= 3) {
        changed = false;
        for (int i = 0; i < p->n && p->n >= 3; i++) {
            cdsr_vec2_t a = p->v[(i + p->n - 1) % p->n], b = p->v[i], c = p->v[(i + 1) % p->n];
            if (collinear(a, b, c)) {
                remove_at(p, i);
                changed = true;
                i--;
            }
        }
    }
    if (p->n == 2 && same_point(p->v[0], p->v[1]))
        p->n = 1;
}

void cdsr_transfer_convex_hull(const cdsr_polygon_t *p, cdsr_polygon_t *out)
{
    int m = cdsr_convex_hull(p->v, p->n, out->v);
    out->n = m > 0 ? m : 0;
}

bool cdsr_transfer_is_convex(const cdsr_polygon_t *p)
{
    int sign = 0;
    double turning = 0;
    for (int i = 0; i < p->n; i++) {
        cdsr_vec2_t a = p->v[i], b = p->v[(i + 1) % p->n], c = p->v[(i + 2) % p->n];
        cdsr_vec2_t u = cdsr_vec2_sub(b, a), w = cdsr_vec2_sub(c, b);
        double t = cdsr_vec2_cross(u, w);
        int s = (t > 1e-12) - (t < -1e-12);
        if (s == 0)
            continue;
        if (sign == 0)
            sign = s;
        else if (s != sign)
            return false;
        turning += atan2(t, cdsr_vec2_dot(u, w));
    }
    /* Turns all one way go round once in a convex polygon, twice or more in
     * a star (a pentagram's turns are all left too). */
    return fabs(turning) < 3 * M_PI;
}

int cdsr_transfer_make_simple(cdsr_polygon_t *p)
{
    if (!cdsr_polygon_finite(p))
        return -1;
    cdsr_transfer_clean(p);
    /* No area test yet: a bow tie's signed area is zero until uncrossed. */
    if (p->n < 3)
        return -1;
    int how = CDSR_SIMPLE_ALREADY;
    int limit = 4 * p->n * p->n;
    int i, j;
    while (cdsr_polygon_find_crossing(p, &i, &j)) {
        if (limit-- <= 0) {
            cdsr_polygon_t h;
            cdsr_transfer_convex_hull(p, &h);
            *p = h;
            how = CDSR_SIMPLE_HULL;
            break;
        }
        /* Edges (vi, vi+1) and (vj, vj+1) become (vi, vj) and (vi+1, vj+1). */
        for (int a = i + 1, b = j; a < b; a++, b--) {
            cdsr_vec2_t t = p->v[a];
            p->v[a] = p->v[b];
            p->v[b] = t;
        }
        cdsr_transfer_clean(p);
        how = CDSR_SIMPLE_UNTANGLED;
        if (p->n < 3)
            return -1;
    }
    if (p->n < 3 || !(cdsr_polygon_area(p) > CDSR_TRANSFER_EPS))
        return -1;
    cdsr_polygon_make_ccw(p);
    return how;
}

/* Whether p is inside the convex polygon clip (either winding) or on its
 * boundary: no side's orientation test says it is outside beyond the
 * rounding of a 2x2 determinant of differences (Shewchuk's first error
 * bound), so a point that is outside is so by less than about 1e-15 of
 * the room's size. */
static bool inside_convex(cdsr_vec2_t p, const cdsr_polygon_t *clip, double winding)
{
    const double bound = 3.3306690738754716e-16; /* (3 + 16 eps) eps */
    for (int i = 0; i < clip->n; i++) {
        cdsr_vec2_t a = clip->v[i], b = clip->v[(i + 1) % clip->n];
        double l = (b.x - a.x) * (p.y - a.y), r = (b.y - a.y) * (p.x - a.x);
        double det = winding * (l - r);
        if (!(det >= -bound * (fabs(l) + fabs(r))))
            return false;
    }
    return true;
}

/* Both clips: with whole_inside, a subject inside the convex room (or on
 * its walls) is returned as it is, without CGAL. */
static int clip(const cdsr_polygon_t *subject, const cdsr_polygon_t *room, bool whole_inside, cdsr_polygon_t *out)
{
    out->n = 0;
    if (!cdsr_polygon_finite(subject) || !cdsr_polygon_finite(room))
        return -1;
    cdsr_polygon_t hull, piece;
    if (cdsr_transfer_is_convex(room)) {
        hull = *room;
        cdsr_transfer_clean(&hull);
    } else {
        cdsr_transfer_convex_hull(room, &hull);
    }
    /* A subject whose every vertex is inside the convex clip or on its
     * boundary is its own intersection with it, whole: exact arithmetic
     * would give back its vertices (or, for a vertex outside by a rounding
     * error, one as close), from another start. Most transferred regions
     * lie inside their room, many with vertices on its walls; CGAL's exact
     * clip was a twentieth of a room's first query. */
    int npieces = 0;
    double winding = cdsr_polygon_signed_area(&hull) < 0 ? -1.0 : 1.0;
    bool inside = whole_inside && hull.n >= 3 && subject->n >= 3;
    for (int i = 0; i < subject->n && inside; i++)
        inside = inside_convex(subject->v[i], &hull, winding);
    if (inside && !cdsr_polygon_self_intersects(subject)) {
        piece = *subject;
        npieces = 1;
    } else if (cdsr_overlap_intersection(subject, &hull, &piece, &npieces) != CDSR_OVERLAP_OK || npieces == 0) {
        return -1;
    }
    cdsr_transfer_clean(&piece);
    /* Rounding CGAL's exact vertices to doubles could, in principle, make
     * two edges touch. */
    if (piece.n < 3 || !(cdsr_polygon_area(&piece) > CDSR_TRANSFER_EPS) || cdsr_polygon_self_intersects(&piece))
        return -1;
    cdsr_polygon_make_ccw(&piece);
    *out = piece;
    return npieces;
}

int cdsr_transfer_clip(const cdsr_polygon_t *subject, const cdsr_polygon_t *room, cdsr_polygon_t *out)
{
    return clip(subject, room, true, out);
}

int cdsr_transfer_clip_exact(const cdsr_polygon_t *subject, const cdsr_polygon_t *room, cdsr_polygon_t *out)
{
    return clip(subject, room, false, out);
}
