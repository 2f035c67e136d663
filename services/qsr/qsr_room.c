/* The room (convex hull of the map's lines) and the Voronoi adjacency of
 * the objects, sampled for the CGAL adapter. */
#include "qsr.h"

#include "hull.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

cdsr_qsr_input_t cdsr_qsr_input_of_map(const cdsr_map_t *map)
{
    return (cdsr_qsr_input_t){map->nsegments, map->segments, map->nobjects, map->objects};
}

int cdsr_qsr_room(const cdsr_qsr_input_t *map, cdsr_polygon_t *room, char *err)
{
    int n = 0;
    bool from_segments = map->nsegments > 0;
    if (from_segments)
        n = 2 * map->nsegments;
    else
        for (int i = 0; i < map->nobjects; i++)
            n += map->objects[i].footprint.n;
    if (n < 3) {
        snprintf(err, CDSR_QSR_ERROR_MAX, "room: the map has %d points, a room needs 3", n);
        return -1;
    }
    cdsr_vec2_t *pts = calloc(2 * (size_t)n, sizeof *pts);
    if (!pts) {
        snprintf(err, CDSR_QSR_ERROR_MAX, "room: out of memory");
        return -1;
    }
    int k = 0;
    if (from_segments)
        for (int i = 0; i < map->nsegments; i++) {
            pts[k++] = map->segments[i].a;
            pts[k++] = map->segments[i].b;
        }
    else
        for (int i = 0; i < map->nobjects; i++)
            for (int j = 0; j < map->objects[i].footprint.n; j++)
                pts[k++] = map->objects[i].footprint.v[j];
    cdsr_vec2_t *hull = pts + n;
    int h = cdsr_convex_hull(pts, n, hull);
    int rc = 0;
    if (h < 3 || h > CDSR_POLYGON_MAX) {
        snprintf(err, CDSR_QSR_ERROR_MAX, "room: the hull of the map's %s has %d vertices (needs 3..%d)",
                 from_segments ? "segments" : "object footprints", h, CDSR_POLYGON_MAX);
        rc = -1;
    } else {
        room->n = h;
        for (int i = 0; i < h; i++)
            room->v[i] = hull[i];
    }
    free(pts);
    return rc;
}

/* Points along the closed polygon p, at most spacing apart, vertices
 * included. With out NULL only counts them. */
static int sample_polygon(const cdsr_polygon_t *p, double spacing, cdsr_vec2_t *out)
{
    if (p->n == 1) {
        if (out)
            out[0] = p->v[0];
        return 1;
    }
    int k = 0;
    for (int i = 0; i < p->n; i++) {
        cdsr_vec2_t u = p->v[i], w = p->v[(i + 1) % p->n];
        double len = cdsr_vec2_dist(u, w);
        int pieces = (int)ceil(len / spacing);
        if (pieces < 1)
            pieces = 1;
        for (int j = 0; j < pieces; j++) {
            if (out) {
                double t = (double)j / pieces;
                out[k] = (cdsr_vec2_t){u.x + t * (w.x - u.x), u.y + t * (w.y - u.y)};
            }
            k++;
        }
    }
    return k;
}

int cdsr_qsr_adjacency(const cdsr_qsr_input_t *map, const cdsr_polygon_t *room, double sample_spacing,
                       double room_spacing, double min_shared, cdsr_qsr_pair_t **pairs, char *err)
{
    *pairs = NULL;
    if (!(sample_spacing > 0.0) || !(room_spacing > 0.0)) {
        snprintf(err, CDSR_QSR_ERROR_MAX, "adjacency: sample spacings %g, %g are not > 0", sample_spacing,
                 room_spacing);
        return -1;
    }
    /* A sample count is bounded by a polygon's perimeter over the spacing;
     * refuse absurd ones instead of allocating them. */
    const double max_sites = 5e7;
    double total = 0;
    for (int i = 0; i < map->nobjects; i++)
        total += sample_polygon(&map->objects[i].footprint, sample_spacing, NULL);
    if (room)
        total += sample_polygon(room, room_spacing, NULL);
    if (total > max_sites) {
        snprintf(err, CDSR_QSR_ERROR_MAX, "adjacency: %.0f footprint samples at spacing %g exceed %.0f", total,
                 sample_spacing, max_sites);
        return -1;
    }
    int n = (int)total;
    cdsr_vec2_t *sites = malloc((size_t)(n > 0 ? n : 1) * sizeof *sites);
    int *labels = malloc((size_t)(n > 0 ? n : 1) * sizeof *labels);
    if (!sites || !labels) {
        free(sites);
        free(labels);
        snprintf(err, CDSR_QSR_ERROR_MAX, "adjacency: out of memory for %d sites", n);
        return -1;
    }
    int k = 0;
    for (int i = 0; i < map->nobjects; i++) {
        int m = sample_polygon(&map->objects[i].footprint, sample_spacing, sites + k);
        for (int j = 0; j < m; j++)
            labels[k + j] = i;
        k += m;
    }
    if (room) {
        int m = sample_polygon(room, room_spacing, sites + k);
        for (int j = 0; j < m; j++)
            labels[k + j] = -1;
        k += m;
    }
    int np = cdsr_qsr_cgal_adjacency(sites, labels, k, min_shared, pairs);
    free(sites);
    free(labels);
    if (np < 0) {
        snprintf(err, CDSR_QSR_ERROR_MAX, "adjacency: the Delaunay triangulation of %d sites failed", k);
        return -1;
    }
    return np;
}
