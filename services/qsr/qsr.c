/* cdsr_qsr_extract: entities, groups, relations and anchors (see qsr.h);
 * the groups themselves are built and named in qsr_groups.c. */
#include "qsr_internal.h"

#include <ctype.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "anchor.h"

void cdsr_qsr_options_default(cdsr_qsr_options_t *opt)
{
    memset(opt, 0, sizeof *opt);
    opt->floor = 0.0;
    opt->per_pair = 1;
    opt->sample_spacing = 0.5;
    opt->room_spacing = 1.0;
    opt->min_shared = 0.01;
    opt->band = CDSR_ANCHOR_BAND;
    opt->group_relations = true;
    opt->canonical_frame = true;
    opt->square_objects = 5.0 * M_PI / 180.0;
    opt->add_world_groups = true;
    opt->rows = true;
    opt->facing = true;
    opt->row_tolerance = CDSR_QSR_ROW_TOLERANCE;
    strcpy(opt->room_entity, "Room");
    opt->names = NULL;
}

void cdsr_qsr_options_from_world(cdsr_qsr_options_t *opt, const cdsr_world_t *world)
{
    cdsr_qsr_options_default(opt);
    if (world->room_entity[0])
        snprintf(opt->room_entity, sizeof opt->room_entity, "%s", world->room_entity);
    opt->names = world;
}

/* ---- the extraction ---- */

/* Blocks, rows and halves relate to their own kind only. */
static int kind_of(const group_t *g) { return g->half ? 2 : g->row ? 1 : 0; }

static bool valid_name(const char *s)
{
    if (!isalpha((unsigned char)s[0]))
        return false;
    size_t n = 0;
    for (; s[n]; n++)
        if (!isalnum((unsigned char)s[n]) && s[n] != '_' && s[n] != '-')
            return false;
    return n < CDSR_NAME_MAX;
}

static bool finite2(cdsr_vec2_t p) { return isfinite(p.x) && isfinite(p.y); }

int cdsr_qsr_fail(ctx_t *c, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(c->err, CDSR_QSR_ERROR_MAX, fmt, ap);
    va_end(ap);
    return -1;
}

static int check_map(ctx_t *c)
{
    const cdsr_qsr_input_t *m = c->map;
    if (m->nsegments < 0 || m->nsegments > CDSR_QSR_MAX_SEGMENTS)
        return fail(c, "map: %d segments is outside 0..%d", m->nsegments, CDSR_QSR_MAX_SEGMENTS);
    if (m->nobjects < 0 || m->nobjects > CDSR_QSR_MAX_OBJECTS)
        return fail(c, "map: %d objects is outside 0..%d", m->nobjects, CDSR_QSR_MAX_OBJECTS);
    for (int i = 0; i < m->nsegments; i++)
        if (!finite2(m->segments[i].a) || !finite2(m->segments[i].b))
            return fail(c, "map: segment %d has a coordinate that is not finite", i);
    for (int i = 0; i < m->nobjects; i++) {
        const cdsr_map_object_t *o = &m->objects[i];
        if (!valid_name(o->id))
            return fail(c, "map: object %s (index %d): the id is not a name [A-Za-z][A-Za-z0-9_-]*", o->id, i);
        if (!valid_name(o->type))
            return fail(c, "map: object %s (index %d): the type is not a name [A-Za-z][A-Za-z0-9_-]*", o->id, i);
        if (o->footprint.n < 1 || o->footprint.n > CDSR_MAP_FOOTPRINT_MAX)
            return fail(c, "map: object %s (index %d): footprint has %d vertices, outside 1..%d", o->id, i, o->footprint.n, CDSR_MAP_FOOTPRINT_MAX);
        for (int k = 0; k < o->footprint.n; k++)
            if (!finite2(o->footprint.v[k]))
                return fail(c, "map: object %s (index %d): a footprint coordinate is not finite", o->id, i);
        if (!isfinite(o->pose.theta))
            return fail(c, "map: object %s (index %d): the heading is not finite", o->id, i);
    }
    return 0;
}

static double diameter(const cdsr_polygon_t *p)
{
    double best = 0.0;
    for (int i = 0; i < p->n; i++)
        for (int j = i + 1; j < p->n; j++) {
            double d = cdsr_vec2_dist(p->v[i], p->v[j]);
            if (d > best)
                best = d;
        }
    return best;
}

static int add_fact(ctx_t *c, bool has_strength, double s, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));
static int add_fact(ctx_t *c, bool has_strength, double s, const char *fmt, ...)
{
    char text[CDSR_CASE_FACT_MAX];
    va_list ap;
    va_start(ap, fmt);
    int len = vsnprintf(text, sizeof text, fmt, ap);
    va_end(ap);
    if (len < 0 || len >= (int)sizeof text || cdsr_case_add_fact(c->out, text, has_strength, s) != 0) {
        snprintf(c->err, CDSR_QSR_ERROR_MAX, "case: cannot add %.80s (longer than %d characters, or %d facts)",
                 text, CDSR_CASE_FACT_MAX - 1, CDSR_CASE_MAX_FACTS);
        return -1;
    }
    return 0;
}

/* Eq. 1 for every relation of the ordered pair; emits the strongest
 * per_pair of those with s > 0 and s >= floor. */
static int relate(ctx_t *c, const char *lname, cdsr_vec2_t lpos, const char *nname, cdsr_vec2_t npos)
{
    double s[CDSR_QSR_NRELATIONS];
    cdsr_qsr_strengths(cdsr_vec2_sub(npos, lpos), c->d_max, s);
    int keep = c->opt->per_pair > 0 && c->opt->per_pair < CDSR_QSR_NRELATIONS ? c->opt->per_pair
                                                                              : CDSR_QSR_NRELATIONS;
    bool used[CDSR_QSR_NRELATIONS] = {false};
    for (int k = 0; k < keep; k++) {
        int best = -1;
        for (int r = 0; r < CDSR_QSR_NRELATIONS; r++)
            if (!used[r] && (best < 0 || s[r] > s[best]))
                best = r;
        if (best < 0 || !(s[best] > 0.0) || s[best] < c->opt->floor)
            break;
        used[best] = true;
        if (add_fact(c, true, s[best], "(%s %s %s)", cdsr_qsr_relation_name(best), lname, nname) != 0)
            return -1;
        c->rep->nrelations++;
    }
    return 0;
}

static int build_adjacency(ctx_t *c, const cdsr_qsr_pair_t *pairs, int npairs)
{
    int n = c->map->nobjects;
    c->adj_start = calloc((size_t)n + 1, sizeof *c->adj_start);
    c->adj = malloc((size_t)(2 * npairs + 1) * sizeof *c->adj);
    if (!c->adj_start || !c->adj)
        return fail(c, "adjacency: out of memory (%d pairs)", npairs);
    for (int k = 0; k < npairs; k++) {
        c->adj_start[pairs[k].a + 1]++;
        c->adj_start[pairs[k].b + 1]++;
    }
    for (int i = 0; i < n; i++)
        c->adj_start[i + 1] += c->adj_start[i];
    int *fill = malloc((size_t)(n > 0 ? n : 1) * sizeof *fill);
    if (!fill)
        return fail(c, "adjacency: out of memory (%d pairs)", npairs);
    memcpy(fill, c->adj_start, (size_t)n * sizeof *fill);
    /* Pairs come sorted by (a, b), so every list ends up in index order. */
    for (int k = 0; k < npairs; k++)
        c->adj[fill[pairs[k].a]++] = pairs[k].b;
    for (int k = 0; k < npairs; k++)
        c->adj[fill[pairs[k].b]++] = pairs[k].a;
    free(fill);
    for (int i = 0; i < n; i++) {
        int *l = c->adj + c->adj_start[i];
        int m = c->adj_start[i + 1] - c->adj_start[i];
        for (int x = 1; x < m; x++)   /* short lists, nearly sorted */
            for (int y = x; y > 0 && l[y - 1] > l[y]; y--) {
                int t = l[y];
                l[y] = l[y - 1];
                l[y - 1] = t;
            }
    }
    return 0;
}

/* Which way an object faces (its heading, in the room's frame), as the
 * axis direction nearest it: (xMinusYZeroFacing Desk1) for a desk whose
 * user looks towards -x. Where a room has no whiteboard in view (the robot
 * never looked at it), which end of a desk block is the front is told only
 * by how the desks and chairs face; and in every room it ties a seat to
 * what it faces. The name is a direction's (the paper's eight) with
 * "Facing", so a base turned or mirrored (orient.h) renames it with the
 * directions. Every object gets one, a table or a plant too, whose
 * heading says only how its footprint lies: like-typed objects alone
 * correspond through it, and the evaluations scored the same with a list
 * of front-less types left out. facing_of gives the index, into
 * cdsr_qsr_relation_name, of the axis direction nearest a heading. */
static int facing_of(double heading)
{
    static const int relation_of_axis[4] = {2, 0, 6, 4}; /* +x xPlusYZero, +y, -x, -y */
    /* into [-pi, pi] first: any finite heading, however many turns */
    int k = (int)lround(atan2(sin(heading), cos(heading)) / (M_PI / 2));
    return relation_of_axis[((k % 4) + 4) % 4];
}

/* A group faces where all its members do, when they do. */
static int emit_facing(ctx_t *c)
{
    const cdsr_qsr_input_t *m = c->map;
    if (!c->opt->facing)
        return 0;
    for (int i = 0; i < m->nobjects; i++)
        if (add_fact(c, false, 0, "(%sFacing %s)", cdsr_qsr_relation_name(facing_of(m->objects[i].pose.theta)),
                     m->objects[i].id) != 0)
            return -1;
    for (int g = 0; g < c->ngroups; g++) {
        const group_t *gr = &c->groups[g];
        int f = -1;
        for (int k = 0; k < gr->nmembers && f != -2; k++) {
            int fk = facing_of(m->objects[c->members[gr->first + k]].pose.theta);
            f = f < 0 || fk == f ? fk : -2;
        }
        if (f >= 0 && add_fact(c, false, 0, "(%sFacing %s)", cdsr_qsr_relation_name(f), gr->name) != 0)
            return -1;
    }
    return 0;
}

static int emit_entities(ctx_t *c)
{
    const cdsr_qsr_input_t *m = c->map;
    if (add_fact(c, false, 0, "(isa %s Room)", c->opt->room_entity) != 0)
        return -1;
    for (int i = 0; i < m->nobjects; i++)
        if (add_fact(c, false, 0, "(isa %s %s)", m->objects[i].id, m->objects[i].type) != 0)
            return -1;
    for (int g = 0; g < c->ngroups; g++) {
        const group_t *gr = &c->groups[g];
        if (add_fact(c, false, 0, "(isa %s %s%s)", gr->name, gr->type, gr->half ? "Rows" : gr->row ? "Row" : "Group") != 0)
            return -1;
        for (int k = 0; k < gr->nmembers; k++)
            if (add_fact(c, false, 0, "(groupMember %s %s)", gr->name, m->objects[c->members[gr->first + k]].id) != 0)
                return -1;
    }
    return 0;
}

static bool in_row(const ctx_t *c, int i)
{
    for (int t = c->in_start[i]; t < c->in_start[i + 1]; t++)
        if (c->groups[c->in[t]].row)
            return true;
    return false;
}

static int emit_relations(ctx_t *c)
{
    const cdsr_qsr_input_t *m = c->map;
    for (int i = 0; i < m->nobjects; i++)
        for (int k = c->adj_start[i]; k < c->adj_start[i + 1]; k++) {
            int j = c->adj[k];
            if (relate(c, m->objects[i].id, c->centroid[i], m->objects[j].id, c->centroid[j]) != 0)
                return -1;
        }
    if (!c->opt->group_relations || c->ngroups == 0)
        return 0;
    int n = m->nobjects;
    int *mstamp = malloc((size_t)n * sizeof *mstamp);   /* member of group g */
    int *ostamp = malloc((size_t)n * sizeof *ostamp), *olist = malloc((size_t)n * sizeof *olist);
    int *gstamp = malloc((size_t)c->ngroups * sizeof *gstamp), *glist = malloc((size_t)c->ngroups * sizeof *glist);
    int rc = 0;
    if (!mstamp || !ostamp || !olist || !gstamp || !glist) {
        rc = fail(c, "groups: out of memory relating %d groups", c->ngroups);
        goto done;
    }
    for (int i = 0; i < n; i++)
        mstamp[i] = ostamp[i] = -1;
    for (int g = 0; g < c->ngroups; g++)
        gstamp[g] = -1;
    for (int g = 0; g < c->ngroups && rc == 0; g++) {
        const group_t *gr = &c->groups[g];
        for (int k = 0; k < gr->nmembers; k++)
            mstamp[c->members[gr->first + k]] = g;
        /* A row speaks of the structure around it: the rows beside it and
         * the objects in no row (a whiteboard, a teacher's desk), not each
         * desk of the next row, which its row stands for. */
        int no = 0, ng = 0;
        for (int k = 0; k < gr->nmembers; k++) {
            int i = c->members[gr->first + k];
            for (int q = c->adj_start[i]; q < c->adj_start[i + 1]; q++) {
                int j = c->adj[q];
                if (mstamp[j] == g)
                    continue;
                if (ostamp[j] != g && (kind_of(gr) == 0 || !in_row(c, j))) {
                    ostamp[j] = g;
                    olist[no++] = j;
                }
                /* Groups that share a member (a declared subgroup and its
                 * computed group) are not in a direction from each other. */
                for (int t = c->in_start[j]; t < c->in_start[j + 1]; t++) {
                    int h = c->in[t];
                    if (gstamp[h] == g || kind_of(&c->groups[h]) != kind_of(gr))
                        continue;
                    gstamp[h] = g;
                    bool disjoint = true;
                    for (int x = 0; x < c->groups[h].nmembers && disjoint; x++)
                        disjoint = mstamp[c->members[c->groups[h].first + x]] != g;
                    if (disjoint)
                        glist[ng++] = h;
                }
            }
        }
        /* A half is related to its other half, adjacent or not (the
         * middle row of three stands between them). */
        if (gr->half && gr->sibling >= 0 && gstamp[gr->sibling] != g) {
            gstamp[gr->sibling] = g;
            glist[ng++] = gr->sibling;
        }
        qsort(olist, (size_t)no, sizeof *olist, cmp_int);
        qsort(glist, (size_t)ng, sizeof *glist, cmp_int);
        for (int k = 0; k < no && rc == 0; k++) {
            int j = olist[k];
            rc = relate(c, gr->name, gr->location, m->objects[j].id, c->centroid[j]);
            if (rc == 0)
                rc = relate(c, m->objects[j].id, c->centroid[j], gr->name, gr->location);
        }
        /* Each group pair is seen from both sides, so one direction here. */
        for (int k = 0; k < ng && rc == 0; k++)
            rc = relate(c, gr->name, gr->location, c->groups[glist[k]].name, c->groups[glist[k]].location);
    }
done:
    free(mstamp);
    free(ostamp);
    free(olist);
    free(gstamp);
    free(glist);
    return rc;
}

static int add_anchors(ctx_t *c, const char *entity, const cdsr_polygon_t *const *polys, int npolys)
{
    cdsr_vec2_t p[CDSR_ANCHOR_NFUNCTIONS];
    if (cdsr_anchor_eval_all(polys, npolys, c->opt->band, p) != 0)
        return fail(c, "anchors: %s: cannot evaluate (no points, or band outside 0..1)", entity);
    for (int f = 0; f < CDSR_ANCHOR_NFUNCTIONS; f++)
        if (cdsr_case_add_anchor(c->out, entity, cdsr_anchor_name(f), p[f]) != 0)
            return fail(c, "anchors: %s: more than %d anchors", entity, CDSR_CASE_MAX_ANCHORS);
    return 0;
}

static int emit_anchors(ctx_t *c)
{
    const cdsr_qsr_input_t *m = c->map;
    const cdsr_polygon_t *room = &c->out->room_polygon;
    if (add_anchors(c, c->opt->room_entity, &room, 1) != 0)
        return -1;
    for (int i = 0; i < m->nobjects; i++) {
        const cdsr_polygon_t *fp = &m->objects[i].footprint;
        if (add_anchors(c, m->objects[i].id, &fp, 1) != 0)
            return -1;
    }
    if (c->ngroups == 0)
        return 0;
    const cdsr_polygon_t **polys = malloc((size_t)m->nobjects * sizeof *polys);
    if (!polys)
        return fail(c, "anchors: out of memory for %d groups", c->ngroups);
    int rc = 0;
    for (int g = 0; g < c->ngroups && rc == 0; g++) {
        const group_t *gr = &c->groups[g];
        for (int k = 0; k < gr->nmembers; k++)
            polys[k] = &m->objects[c->members[gr->first + k]].footprint;
        rc = add_anchors(c, gr->name, polys, gr->nmembers);
    }
    free(polys);
    return rc;
}

int cdsr_qsr_extract(const cdsr_map_t *map, const cdsr_qsr_options_t *opt, cdsr_case_t *out,
                     cdsr_qsr_report_t *report, char *err)
{
    cdsr_qsr_input_t in = cdsr_qsr_input_of_map(map);
    return cdsr_qsr_extract_input(&in, opt, out, report, err);
}

static int extract_in_frame(const cdsr_qsr_input_t *map, const cdsr_qsr_options_t *opt, cdsr_case_t *out,
                            cdsr_qsr_report_t *report, char *err);

int cdsr_qsr_extract_input(const cdsr_qsr_input_t *map, const cdsr_qsr_options_t *opt, cdsr_case_t *out,
                           cdsr_qsr_report_t *report, char *err)
{
    double angle = opt->canonical_frame ? cdsr_qsr_frame_angle(map) : 0.0;
    if (angle == 0.0 && !(opt->square_objects > 0.0)) {
        int rc = extract_in_frame(map, opt, out, report, err);
        if (rc == 0 && report)
            report->frame_angle = 0.0;
        return rc;
    }
    cdsr_qsr_input_t turned;
    cdsr_segment_t *segs = NULL;
    cdsr_map_object_t *objs = NULL;
    if (cdsr_qsr_frame_turn(map, -angle, &turned, &segs, &objs) != 0) {
        cdsr_case_clear(out);
        snprintf(err, CDSR_QSR_ERROR_MAX, "map: out of memory turning %d objects to the room's frame",
                 map->nobjects);
        return -1;
    }
    if (opt->square_objects > 0.0)
        cdsr_qsr_frame_square_objects(objs, turned.nobjects, opt->square_objects);
    int rc = extract_in_frame(&turned, opt, out, report, err);
    free(segs);
    free(objs);
    if (rc == 0) {
        cdsr_qsr_frame_turn_case(out, angle);
        if (report)
            report->frame_angle = angle;
    }
    return rc;
}

static int extract_in_frame(const cdsr_qsr_input_t *map, const cdsr_qsr_options_t *opt, cdsr_case_t *out,
                            cdsr_qsr_report_t *report, char *err)
{
    cdsr_qsr_report_t local_report;
    ctx_t ctx = {.map = map, .opt = opt, .out = out, .rep = report ? report : &local_report, .err = err};
    ctx_t *c = &ctx;
    memset(c->rep, 0, sizeof *c->rep);
    cdsr_case_clear(out);
    cdsr_qsr_pair_t *pairs = NULL;
    int rc = -1;
    if (!valid_name(opt->room_entity)) {
        fail(c, "options: the room entity '%s' is not a name [A-Za-z][A-Za-z0-9_-]*", opt->room_entity);
        goto done;
    }
    if (!(opt->sample_spacing > 0.0) || !(opt->room_spacing > 0.0) || !(opt->band >= 0.0 && opt->band <= 1.0) || !isfinite(opt->floor) ||
        !(opt->min_shared >= 0.0) || !(opt->square_objects >= 0.0 && opt->square_objects <= M_PI / 4)) {
        fail(c, "options: sample_spacing and room_spacing must be > 0, band in 0..1, floor finite, min_shared >= 0, "
                "square_objects in 0..pi/4");
        goto done;
    }
    if (check_map(c) != 0)
        goto done;
    snprintf(out->room, sizeof out->room, "%s", opt->room_entity);
    if (cdsr_qsr_room(map, &out->room_polygon, err) != 0)
        goto done;
    c->d_max = diameter(&out->room_polygon);
    c->rep->d_max = c->d_max;
    c->rep->nobjects = map->nobjects;

    int n = map->nobjects;
    c->centroid = malloc((size_t)(n > 0 ? n : 1) * sizeof *c->centroid);
    if (!c->centroid) {
        fail(c, "map: out of memory for %d objects", n);
        goto done;
    }
    for (int i = 0; i < n; i++)
        c->centroid[i] = cdsr_polygon_centroid(&map->objects[i].footprint);

    int npairs = cdsr_qsr_adjacency(map, &out->room_polygon, opt->sample_spacing, opt->room_spacing,
                                    opt->min_shared, &pairs, err);
    if (npairs < 0)
        goto done;
    c->rep->npairs = npairs;
    if (build_adjacency(c, pairs, npairs) != 0 || cdsr_qsr_groups_build(c) != 0 || cdsr_qsr_groups_add_rows(c) != 0)
        goto done;
    if (cdsr_qsr_groups_name(c) != 0 || cdsr_qsr_groups_memberships(c) != 0)
        goto done;
    c->rep->ngroups = c->ngroups;
    if (emit_entities(c) != 0 || emit_facing(c) != 0 || emit_relations(c) != 0 || emit_anchors(c) != 0)
        goto done;
    rc = 0;
done:
    if (rc != 0)
        cdsr_case_clear(out);
    free(pairs);
    free(c->centroid);
    free(c->adj_start);
    free(c->adj);
    free(c->group_of);
    free(c->groups);
    free(c->members);
    free(c->in_start);
    free(c->in);
    return rc;
}

int cdsr_qsr_add_regions(cdsr_case_t *c, const cdsr_world_t *world, char *err)
{
    char text[CDSR_CASE_FACT_MAX];
    for (int r = 0; r < world->nregions; r++) {
        const cdsr_world_region_t *reg = &world->regions[r];
        int len = snprintf(text, sizeof text, "(regionType %s %s)", reg->name, reg->type);
        if (len < 0 || len >= (int)sizeof text || cdsr_case_add_fact(c, text, false, 0) != 0) {
            snprintf(err, CDSR_QSR_ERROR_MAX, "region %s: cannot add its regionType fact", reg->name);
            return -1;
        }
        for (int b = 0; b < reg->nboundary; b++) {
            len = snprintf(text, sizeof text, "(boundarySegment %s %s %s)", reg->name, reg->boundary[b].anchor_from,
                           reg->boundary[b].anchor_to);
            if (len < 0 || len >= (int)sizeof text || cdsr_case_add_fact(c, text, false, 0) != 0) {
                snprintf(err, CDSR_QSR_ERROR_MAX, "region %s: boundary %d is longer than %d characters as a fact",
                         reg->name, b + 1, CDSR_CASE_FACT_MAX - 1);
                return -1;
            }
        }
    }
    return 0;
}
