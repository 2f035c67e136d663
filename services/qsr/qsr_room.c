/* The room (convex hull of the map's lines and objects, with the corners
 * the furniture hid put back) and the Voronoi adjacency of
 * the objects, sampled for the CGAL adapter. */
#include "qsr.h"

#include "hull.h"

#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>

cdsr_qsr_input_t cdsr_qsr_input_of_map(const cdsr_map_t *map)
{
    return (cdsr_qsr_input_t){map->nsegments, map->segments, map->nobjects, map->objects};
}

/* A hull edge runs along a wall when a map segment lies on it: parallel
 * within WALL_ANGLE, both ends within WALL_TOL of its line, and along it
 * for more than WALL_TOL (a wall seen in pieces, a door gap between them,
 * is still the wall). cdsr-slam maps a segment's ends 0.012 m from the
 * truth on average, 0.041 m at most (README, cdsr-slam-eval): 0.10 m
 * holds the pieces of one wall with room to spare. */
#define WALL_TOL 0.10
#define WALL_ANGLE (5.0 * M_PI / 180.0)
/* A corner the hull cut is put back only at a wall corner's angle: the
 * walls turn there by at most this (90 degrees in a rectangular room). */
#define CORNER_TURN_MAX (120.0 * M_PI / 180.0)

static bool edge_on_wall(cdsr_vec2_t a, cdsr_vec2_t b, const cdsr_qsr_input_t *map)
{
    cdsr_vec2_t d = cdsr_vec2_sub(b, a);
    double len = hypot(d.x, d.y);
    if (len <= 0)
        return false;
    d = (cdsr_vec2_t){d.x / len, d.y / len};
    for (int i = 0; i < map->nsegments; i++) {
        cdsr_vec2_t p = cdsr_vec2_sub(map->segments[i].a, a), q = cdsr_vec2_sub(map->segments[i].b, a);
        cdsr_vec2_t e = cdsr_vec2_sub(q, p);
        double elen = hypot(e.x, e.y);
        if (elen <= 0 || fabs(cdsr_vec2_cross(d, e)) > sin(WALL_ANGLE) * elen)
            continue;
        if (fabs(cdsr_vec2_cross(d, p)) > WALL_TOL || fabs(cdsr_vec2_cross(d, q)) > WALL_TOL)
            continue;
        double s = cdsr_vec2_dot(d, p), t = cdsr_vec2_dot(d, q);
        if (fmin(fmax(s, t), len) - fmax(fmin(s, t), 0) > WALL_TOL)
            return true;
    }
    return false;
}

/* Whether a seen wall not along direction d (another wall, an object's
 * face) ends within TURN_M of p: the walls turn there, as at the inner
 * corner of an L-shaped room, whose hull is a chord across the notch
 * between walls that, extended, meet outside the room. */
#define TURN_M 0.25 /* a wall's mapped end, a few scans' gap short of the corner it turns at */
static bool wall_turns_at(cdsr_vec2_t p, cdsr_vec2_t d, const cdsr_qsr_input_t *map)
{
    double dl = hypot(d.x, d.y);
    for (int i = 0; i < map->nsegments; i++) {
        cdsr_vec2_t e = cdsr_vec2_sub(map->segments[i].b, map->segments[i].a);
        double el = hypot(e.x, e.y);
        if (el <= 0 || fabs(cdsr_vec2_cross(d, e)) <= sin(WALL_ANGLE) * dl * el)
            continue;
        if (cdsr_vec2_dist(map->segments[i].a, p) <= TURN_M || cdsr_vec2_dist(map->segments[i].b, p) <= TURN_M)
            return true;
    }
    return false;
}

/* Where the wall of edge i (v[i] -> v[i+1]) and the wall of edge i + j
 * meet beyond the run between them, at a turn of at most
 * CORNER_TURN_MAX: on the first wall's line past v[i+1] and the second's
 * before v[i+j]; nowhere when either wall turns where it ends. */
static bool walls_meet(const cdsr_vec2_t *v, int n, int i, int j, const cdsr_qsr_input_t *map, cdsr_vec2_t *corner)
{
    cdsr_vec2_t a = v[(i + 1) % n], b = v[(i + j) % n];
    cdsr_vec2_t d1 = cdsr_vec2_sub(a, v[i]), d2 = cdsr_vec2_sub(v[(i + j + 1) % n], b);
    if (wall_turns_at(a, d1, map) || wall_turns_at(b, d2, map))
        return false;
    double cross = cdsr_vec2_cross(d1, d2);
    if (!(cross > 0) || atan2(cross, cdsr_vec2_dot(d1, d2)) > CORNER_TURN_MAX)
        return false;
    cdsr_vec2_t ab = cdsr_vec2_sub(b, a);
    double s = cdsr_vec2_cross(ab, d2) / cross, u = cdsr_vec2_cross(d1, ab) / cross;
    if (s < 0 || u < 0)
        return false;
    *corner = (cdsr_vec2_t){a.x + s * d1.x, a.y + s * d1.y};
    return true;
}

/* Walls that the furniture hides near a corner (a bed or a wardrobe
 * against it) end short of it, and the hull of what was seen cuts the
 * corner with a chord: the room loses a triangle people draw regions in,
 * and its corner anchors move. Where a run of hull edges along no wall
 * lies between two edges along walls whose lines meet beyond the run, at
 * a turn a wall corner makes, the run is replaced by that corner. The
 * hull stays convex (the turn at the corner is the run's turns summed)
 * and only grows. Parallel walls around the run (a whole wall unseen) meet
 * nowhere and are left as the hull has them. Returns the new count. */
static int restore_corners(cdsr_vec2_t *v, int n, const cdsr_qsr_input_t *map)
{
    bool on[CDSR_POLYGON_MAX];
    int first = -1;
    for (int i = 0; i < n; i++) {
        on[i] = edge_on_wall(v[i], v[(i + 1) % n], map);
        if (on[i] && first < 0)
            first = i;
    }
    if (first < 0)
        return n;
    cdsr_vec2_t out[CDSR_POLYGON_MAX];
    int m = 0, i = first;
    bool emit = true, first_replaced = false;
    /* edge i runs from v[i] to v[i + 1]; done counts the edges walked */
    for (int done = 0; done < n;) {
        if (emit)
            out[m++] = v[i];
        emit = true;
        int j = 1; /* edges i + 1 .. i + j - 1 along no wall, i + j along one */
        while (on[i] && j < n && !on[(i + j) % n])
            j++;
        cdsr_vec2_t corner;
        if (on[i] && j > 1 && j < n && walls_meet(v, n, i, j, map, &corner)) {
            /* the run's vertices lie on the two walls short of the corner
             * or inside it: the corner replaces them */
            out[m++] = corner;
            done += j;
            i = (i + j) % n;
            emit = false; /* edge i now starts at the corner */
            first_replaced = first_replaced || i == first;
        } else {
            done++;
            i = (i + 1) % n;
        }
    }
    int skip = first_replaced ? 1 : 0; /* v[first] was a run's last vertex */
    for (int k = skip; k < m; k++)
        v[k - skip] = out[k];
    return m - skip;
}

int cdsr_qsr_room(const cdsr_qsr_input_t *map, cdsr_polygon_t *room, char *err)
{
    /* The walls seen, and the furniture, which stands inside the room: a
     * wall the tour never saw (behind a bed, a row of counters) still
     * runs beyond everything standing against it. */
    bool from_segments = map->nsegments > 0;
    int n = from_segments ? 2 * map->nsegments : 0;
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
    for (int i = 0; from_segments && i < map->nsegments; i++) {
        pts[k++] = map->segments[i].a;
        pts[k++] = map->segments[i].b;
    }
    for (int i = 0; i < map->nobjects; i++)
        for (int j = 0; j < map->objects[i].footprint.n; j++)
            pts[k++] = map->objects[i].footprint.v[j];
    cdsr_vec2_t *hull = pts + n;
    int h = cdsr_convex_hull(pts, n, hull);
    int rc = 0;
    if (h < 3 || h > CDSR_POLYGON_MAX) {
        snprintf(err, CDSR_QSR_ERROR_MAX, "room: the hull of the map's %s has %d vertices (needs 3..%d)",
                 from_segments ? "segments and object footprints" : "object footprints", h, CDSR_POLYGON_MAX);
        rc = -1;
    } else {
        if (from_segments)
            h = restore_corners(hull, h, map);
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
