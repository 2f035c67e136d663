/* The geometry of a region transfer: the boundary segments a transfer
 * yields, as points, chained into a polygon, made simple and clipped to the
 * room. Plain functions on value types (lib/geom.h); nothing for the
 * caller to free (the hull and the clip allocate working storage of their
 * own, and fail as documented when there is none).
 *
 * Why a chain is built from expressions first: candidate inferences need not
 * come out in the order the region was taught, but the anchor expression at
 * the end of one segment is, by construction, the one at the start of the
 * next (data/README.md, "region"). Where no expression links two segments
 * the input order is kept, which is the rule the world parser applies to a
 * manually encoded region, so a transferred and a taught region made of the
 * same segments give the same polygon. */
#ifndef CDSR_TRANSFER_POLY_H
#define CDSR_TRANSFER_POLY_H

#include <stddef.h>

#include "geom.h"
#include "services/sme/library/library.h"

/* A transfer carries a taught region's segments: the library's bounds. */
#define CDSR_TRANSFER_EXPR_MAX CDSR_LIBRARY_EXPR_MAX
#define CDSR_TRANSFER_MAX_SEGMENTS CDSR_LIBRARY_MAX_SEGMENTS
/* Two anchor points closer than this (metres) are one vertex. */
#define CDSR_TRANSFER_EPS 1e-9

typedef struct {
    char from[CDSR_TRANSFER_EXPR_MAX], to[CDSR_TRANSFER_EXPR_MAX];
    cdsr_vec2_t a, b;                /* the points of from and to */
} cdsr_transfer_segment_t;

/* How cdsr_transfer_make_simple() got a simple polygon. */
typedef enum {
    CDSR_SIMPLE_ALREADY = 0,   /* it was simple */
    CDSR_SIMPLE_UNTANGLED,     /* crossing edges were uncrossed (2-opt), every vertex kept */
    CDSR_SIMPLE_HULL,          /* untangling did not converge: its convex hull */
} cdsr_simple_how_t;

/* Chains n segments (1..CDSR_TRANSFER_MAX_SEGMENTS) into the vertex
 * sequence of a polygon: starts with segment 0, then repeatedly takes the
 * first unused segment whose `from` is the current end's expression, else
 * one whose `to` is (reversed), else the next unused one in order; a point
 * equal to the one before it, or at the end to the first, is dropped.
 * Returns 0, or -1 with err set (bad n, too many vertices). The result may
 * self-intersect or be degenerate. */
int cdsr_transfer_chain(const cdsr_transfer_segment_t *segs, int n, cdsr_polygon_t *out, char *err, size_t errlen);

/* Drops repeated and collinear vertices (including spikes). */
void cdsr_transfer_clean(cdsr_polygon_t *p);

/* Makes p simple and counter-clockwise: cleans it, then while two edges
 * cross reverses the vertices between them (each reversal shortens the
 * perimeter, so it ends), falling back to the convex hull after a bounded
 * number of steps. Returns how, or -1 when p has a vertex that is not
 * finite, fewer than 3 distinct vertices or no area. */
int cdsr_transfer_make_simple(cdsr_polygon_t *p);

/* The convex hull of p's vertices (lib/hull.h's), CCW, without collinear
 * points; empty when out of memory. */
void cdsr_transfer_convex_hull(const cdsr_polygon_t *p, cdsr_polygon_t *out);
/* True when p is convex and simple (either winding; collinear vertices
 * allowed): its turns are all one way and go round once. */
bool cdsr_transfer_is_convex(const cdsr_polygon_t *p);

/* The largest piece of subject ∩ room into out, simple, CCW and cleaned;
 * returns how many pieces the intersection has (a concave region that the
 * room's side cuts across falls apart), or -1 when either has a vertex
 * that is not finite, subject is not simple, the intersection has no
 * area, its largest piece rounded to doubles is not simple, or CGAL fails
 * (out of memory) (out is then empty). A room that is not convex is replaced by its
 * convex hull (the room of a QSR case is the convex hull of the map
 * anyway). Exact (lib/overlap.h, CGAL), then rounded to doubles; a
 * subject inside the room or on its walls is returned as it is (cleaned,
 * CCW), without CGAL. */
int cdsr_transfer_clip(const cdsr_polygon_t *subject, const cdsr_polygon_t *room, cdsr_polygon_t *out);
/* The same, always through CGAL, whose result starts at one vertex
 * whichever vertex the subject starts at. For the drawing encoder
 * (encode.c): its search among equally good encodings follows the vertex
 * order, so a drawing must reach it with one start; the subject's own,
 * which the shortcut keeps, moved the drawing-taught evaluation by up to
 * .04. */
int cdsr_transfer_clip_exact(const cdsr_polygon_t *subject, const cdsr_polygon_t *room, cdsr_polygon_t *out);

#endif
