/* cdsr_qsr_extract: entities, groups, relations and anchors (see qsr.h). */
#include "qsr.h"

#include <ctype.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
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

/* ---- a set of names (open addressing, FNV-1a), values are indices ---- */

typedef struct {
    const char **keys;
    int *vals;
    size_t mask;
} nameset_t;

static uint64_t hash_name(const char *s)
{
    uint64_t h = 1469598103934665603ull;
    for (; *s; s++)
        h = (h ^ (unsigned char)*s) * 1099511628211ull;
    return h;
}

static int nameset_init(nameset_t *s, int n)
{
    size_t cap = 16;
    while (cap < 2 * (size_t)n + 16)
        cap *= 2;
    s->keys = calloc(cap, sizeof *s->keys);
    s->vals = calloc(cap, sizeof *s->vals);
    s->mask = cap - 1;
    return s->keys && s->vals ? 0 : -1;
}

static void nameset_free(nameset_t *s)
{
    free(s->keys);
    free(s->vals);
    memset(s, 0, sizeof *s);
}

static size_t nameset_slot(const nameset_t *s, const char *key)
{
    size_t i = hash_name(key) & s->mask;
    while (s->keys[i] && strcmp(s->keys[i], key) != 0)
        i = (i + 1) & s->mask;
    return i;
}

static int nameset_find(const nameset_t *s, const char *key)
{
    size_t i = nameset_slot(s, key);
    return s->keys[i] ? s->vals[i] : -1;
}

/* The set is sized for every key it will hold; key must outlive it. */
static void nameset_put(nameset_t *s, const char *key, int val)
{
    size_t i = nameset_slot(s, key);
    s->keys[i] = key;
    s->vals[i] = val;
}

/* ---- the extraction ---- */

typedef struct {
    char name[CDSR_NAME_MAX];
    const char *type;         /* the members' type */
    int nmembers;
    int first;                /* into members[] */
    cdsr_vec2_t location;     /* mean of the members' centroids */
    bool declared;            /* a world group added as given, not computed */
    bool row;                 /* a row (qsr_rows.c), not a connected block */
    bool half;                /* a half of a set of rows (qsr_rows.c) */
    int sibling;              /* a half's other half (group index), or -1 */
} group_t;

/* Blocks, rows and halves relate to their own kind only. */
static int kind_of(const group_t *g) { return g->half ? 2 : g->row ? 1 : 0; }

typedef struct {
    const cdsr_qsr_input_t *map;
    const cdsr_qsr_options_t *opt;
    cdsr_case_t *out;
    cdsr_qsr_report_t *rep;
    char *err;
    double d_max;
    cdsr_vec2_t *centroid;    /* per object */
    int *adj_start, *adj;     /* adjacency lists, CSR */
    int *group_of;            /* per object: its computed group or -1 */
    int ngroups, ngroups_cap, nmembers_cap;
    group_t *groups;
    int *members;             /* group members, grouped */
    int nmem;                 /* members[] in use */
    int *in_start, *in;       /* per object: the groups it is in, CSR */
} ctx_t;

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

static int fail(ctx_t *c, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static int fail(ctx_t *c, const char *fmt, ...)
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

static int find_root(int *parent, int i)
{
    while (parent[i] != i) {
        parent[i] = parent[parent[i]];
        i = parent[i];
    }
    return i;
}

static int build_groups(ctx_t *c)
{
    const cdsr_qsr_input_t *m = c->map;
    int n = m->nobjects;
    int *parent = malloc((size_t)(n > 0 ? n : 1) * sizeof *parent);
    int *size = calloc((size_t)(n > 0 ? n : 1), sizeof *size);
    int *root_group = malloc((size_t)(n > 0 ? n : 1) * sizeof *root_group);
    c->group_of = malloc((size_t)(n > 0 ? n : 1) * sizeof *c->group_of);
    /* Room for the computed groups (at most n / 2) and every world group. */
    const cdsr_world_t *w = c->opt->names;
    c->ngroups_cap = n / 2 + 1 + (w ? w->ngroups : 0);
    c->nmembers_cap = n + 1;
    for (int k = 0; w && k < w->ngroups; k++)
        c->nmembers_cap += w->groups[k].nmembers;
    c->groups = calloc((size_t)c->ngroups_cap, sizeof *c->groups);
    c->members = malloc((size_t)c->nmembers_cap * sizeof *c->members);
    if (!parent || !size || !root_group || !c->group_of || !c->groups || !c->members) {
        free(parent);
        free(size);
        free(root_group);
        return fail(c, "groups: out of memory for %d objects", n);
    }
    for (int i = 0; i < n; i++)
        parent[i] = i;
    for (int i = 0; i < n; i++)
        for (int k = c->adj_start[i]; k < c->adj_start[i + 1]; k++) {
            int j = c->adj[k];
            if (j > i && strcmp(m->objects[i].type, m->objects[j].type) == 0) {
                int a = find_root(parent, i), b = find_root(parent, j);
                if (a != b)
                    parent[a > b ? a : b] = a < b ? a : b;
            }
        }
    for (int i = 0; i < n; i++) {
        size[find_root(parent, i)]++;
        root_group[i] = -1;
    }
    /* Groups in the order of their first member; members in index order. */
    int nmem = 0;
    for (int i = 0; i < n; i++) {
        int r = find_root(parent, i);
        c->group_of[i] = -1;
        if (size[r] < 2)
            continue;
        if (root_group[r] < 0) {
            group_t *g = &c->groups[c->ngroups];
            root_group[r] = c->ngroups++;
            g->first = nmem;
            g->type = m->objects[i].type;
            nmem += size[r];
        }
        int gi = root_group[r];
        group_t *g = &c->groups[gi];
        c->members[g->first + g->nmembers++] = i;
        c->group_of[i] = gi;
        g->location.x += c->centroid[i].x;
        g->location.y += c->centroid[i].y;
    }
    c->nmem = nmem;
    for (int g = 0; g < c->ngroups; g++) {
        c->groups[g].location.x /= c->groups[g].nmembers;
        c->groups[g].location.y /= c->groups[g].nmembers;
    }
    free(parent);
    free(size);
    free(root_group);
    return 0;
}

static int cmp_int(const void *a, const void *b)
{
    int x = *(const int *)a, y = *(const int *)b;
    return (x > y) - (x < y);
}

/* Room for n more groups of nmem members in all. */
static int grow_groups(ctx_t *c, int n, int nmem)
{
    group_t *groups = realloc(c->groups, (size_t)(c->ngroups_cap + n) * sizeof *groups);
    if (groups)
        c->groups = groups;
    int *members = groups ? realloc(c->members, (size_t)(c->nmembers_cap + nmem) * sizeof *members) : NULL;
    if (members)
        c->members = members;
    if (!groups || !members)
        return -1;
    c->ngroups_cap += n;
    c->nmembers_cap += nmem;
    return 0;
}

/* A computed group of the k objects mem[], unnamed, at their mean. */
static group_t *append_group(ctx_t *c, const int *mem, int k)
{
    group_t *g = &c->groups[c->ngroups++];
    memset(g, 0, sizeof *g);
    g->first = c->nmem;
    g->nmembers = k;
    g->type = c->map->objects[mem[0]].type;
    for (int j = 0; j < k; j++) {
        c->members[c->nmem++] = mem[j];
        g->location.x += c->centroid[mem[j]].x / k;
        g->location.y += c->centroid[mem[j]].y / k;
    }
    return g;
}

/* The halves of the rows' sets (qsr_rows.c) become groups after the rows:
 * "the front rows" of a room of any number of rows is the half of its
 * rows nearer the front, whatever their count. */
static int add_halves(ctx_t *c, const cdsr_qsr_row_t *rows, const int *rmem, int nrows)
{
    cdsr_qsr_half_t *halves = NULL;
    int *mem = NULL;
    int nh = cdsr_qsr_row_halves(c->map, c->centroid, rows, rmem, nrows, c->opt->row_tolerance, &halves, &mem);
    if (nh <= 0)
        return nh < 0 ? fail(c, "rows: out of memory for the halves of %d rows", nrows) : 0;
    if (grow_groups(c, nh, halves[nh - 1].first + halves[nh - 1].nmembers) != 0) {
        free(halves);
        free(mem);
        return fail(c, "rows: out of memory for %d halves", nh);
    }
    int base = c->ngroups;
    for (int h = 0; h < nh; h++) {
        group_t *g = append_group(c, mem + halves[h].first, halves[h].nmembers);
        g->half = true;
        g->sibling = halves[h].sibling >= 0 ? base + halves[h].sibling : -1;
    }
    free(halves);
    free(mem);
    return 0;
}

/* The rows (qsr_rows.c) become groups after the computed blocks. A block
 * that is one row (a single line of chairs) is that row: one entity for
 * one structure, of one kind whichever way the room groups it. */
static int add_rows(ctx_t *c)
{
    if (!c->opt->rows)
        return 0;
    cdsr_qsr_row_t *rows = NULL;
    int *mem = NULL;
    int nrows = cdsr_qsr_rows(c->map, c->centroid, c->opt->row_tolerance, &rows, &mem);
    if (nrows < 0)
        return fail(c, "rows: out of memory for %d objects", c->map->nobjects);
    int nmem = nrows > 0 ? rows[nrows - 1].first + rows[nrows - 1].nmembers : 0;
    if (grow_groups(c, nrows, nmem) != 0) {
        free(rows);
        free(mem);
        return fail(c, "rows: out of memory for %d rows", nrows);
    }
    /* Declared world groups go after the rows: move nothing, they come later. */
    for (int r = 0; r < nrows; r++) {
        const int *rm = mem + rows[r].first;
        int k = rows[r].nmembers, b = c->group_of[rm[0]];
        bool whole = b >= 0 && c->groups[b].nmembers == k;
        for (int j = 1; j < k && whole; j++)
            whole = c->group_of[rm[j]] == b;
        if (whole) {
            c->groups[b].row = true;
            c->rep->nrows++;
            continue;
        }
        append_group(c, rm, k)->row = true;
        c->rep->nrows++;
    }
    int rc = add_halves(c, rows, mem, nrows);
    free(rows);
    free(mem);
    return rc;
}

/* A world group no computed group equals, added as given: the members the
 * map has, in index order, each once. False when fewer than 2 are left. */
static bool add_declared(ctx_t *c, const cdsr_world_group_t *wg, const nameset_t *ids)
{
    const cdsr_world_t *w = c->opt->names;
    group_t *g = &c->groups[c->ngroups];
    memset(g, 0, sizeof *g);
    g->first = c->nmem;
    int *mem = c->members + g->first;
    for (int j = 0; j < wg->nmembers; j++) {
        int wi = wg->members[j];
        int mi = wi >= 0 && wi < w->nobjects ? nameset_find(ids, w->objects[wi].id) : -1;
        if (mi >= 0)
            mem[g->nmembers++] = mi;
    }
    qsort(mem, (size_t)g->nmembers, sizeof *mem, cmp_int);
    int k = 0;
    for (int j = 0; j < g->nmembers; j++)
        if (k == 0 || mem[k - 1] != mem[j])
            mem[k++] = mem[j];
    g->nmembers = k;
    if (k < 2)
        return false;
    snprintf(g->name, sizeof g->name, "%s", wg->name);
    g->type = wg->type[0] ? wg->type : c->map->objects[mem[0]].type;
    g->declared = true;
    for (int j = 0; j < k; j++) {
        g->location.x += c->centroid[mem[j]].x / k;
        g->location.y += c->centroid[mem[j]].y / k;
    }
    c->nmem += k;
    c->ngroups++;
    return true;
}

static int name_groups(ctx_t *c)
{
    const cdsr_qsr_input_t *m = c->map;
    const cdsr_world_t *w = c->opt->names;
    int nw = w ? w->ngroups : 0;
    int ncomputed = c->ngroups;
    nameset_t ids, used;
    if (nameset_init(&ids, m->nobjects) != 0 || nameset_init(&used, m->nobjects + nw + c->ngroups + 1) != 0) {
        nameset_free(&ids);
        nameset_free(&used);
        return fail(c, "groups: out of memory naming %d groups", c->ngroups);
    }
    int rc = 0;
    for (int i = 0; i < m->nobjects; i++) {
        if (nameset_find(&ids, m->objects[i].id) >= 0) {
            rc = fail(c, "map: object %s (index %d): the id is used twice", m->objects[i].id, i);
            goto done;
        }
        nameset_put(&ids, m->objects[i].id, i);
        nameset_put(&used, m->objects[i].id, i);
    }
    nameset_put(&used, c->opt->room_entity, -2);
    for (int k = 0; k < nw; k++)
        nameset_put(&used, w->groups[k].name, -3);
    for (int k = 0; k < nw; k++) {
        const cdsr_world_group_t *wg = &w->groups[k];
        int g = -1;
        bool ok = wg->nmembers >= 2;
        for (int j = 0; ok && j < wg->nmembers; j++) {
            int wi = wg->members[j];
            int mi = wi >= 0 && wi < w->nobjects ? nameset_find(&ids, w->objects[wi].id) : -1;
            int gj = mi >= 0 ? c->group_of[mi] : -1;
            if (gj < 0 || (g >= 0 && gj != g))
                ok = false;
            g = gj;
            /* A member listed twice would make the counts agree by accident. */
            for (int q = 0; ok && q < j; q++)
                if (wg->members[q] == wi)
                    ok = false;
        }
        if (ok && c->groups[g].nmembers == wg->nmembers && !c->groups[g].name[0]) {
            snprintf(c->groups[g].name, sizeof c->groups[g].name, "%s", wg->name);
            c->rep->nnamed++;
        } else if (c->opt->add_world_groups && add_declared(c, wg, &ids)) {
            c->rep->nadded++;
        } else if (c->rep->nunmatched++ == 0) {
            snprintf(c->rep->unmatched, sizeof c->rep->unmatched, "%s", wg->name);
        }
    }
    int next = 1, next_row = 1, next_half = 1;
    for (int g = 0; g < ncomputed; g++) {
        if (c->groups[g].name[0])
            continue;
        do {
            if (c->groups[g].half)
                snprintf(c->groups[g].name, sizeof c->groups[g].name, "Half%d", next_half++);
            else if (c->groups[g].row)
                snprintf(c->groups[g].name, sizeof c->groups[g].name, "Row%d", next_row++);
            else
                snprintf(c->groups[g].name, sizeof c->groups[g].name, "Group%d", next++);
        } while (nameset_find(&used, c->groups[g].name) != -1);
        nameset_put(&used, c->groups[g].name, -4);
    }
done:
    nameset_free(&ids);
    nameset_free(&used);
    return rc;
}

/* Per object, the groups it is in (computed and declared). */
static int build_memberships(ctx_t *c)
{
    int n = c->map->nobjects;
    c->in_start = calloc((size_t)n + 1, sizeof *c->in_start);
    c->in = malloc((size_t)(c->nmem + 1) * sizeof *c->in);
    int *fill = malloc((size_t)(n + 1) * sizeof *fill);
    if (!c->in_start || !c->in || !fill) {
        free(fill);
        return fail(c, "groups: out of memory for %d memberships", c->nmem);
    }
    for (int g = 0; g < c->ngroups; g++)
        for (int k = 0; k < c->groups[g].nmembers; k++)
            c->in_start[c->members[c->groups[g].first + k] + 1]++;
    for (int i = 0; i < n; i++)
        c->in_start[i + 1] += c->in_start[i];
    memcpy(fill, c->in_start, (size_t)n * sizeof *fill);
    for (int g = 0; g < c->ngroups; g++)
        for (int k = 0; k < c->groups[g].nmembers; k++)
            c->in[fill[c->members[c->groups[g].first + k]]++] = g;
    free(fill);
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
    if (build_adjacency(c, pairs, npairs) != 0 || build_groups(c) != 0 || add_rows(c) != 0)
        goto done;
    if (name_groups(c) != 0 || build_memberships(c) != 0)
        goto done;
    c->rep->ngroups = c->ngroups;
    if (emit_entities(c) != 0 || emit_relations(c) != 0 || emit_anchors(c) != 0)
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
