/* The groups cdsr_qsr_extract speaks of (see qsr.h): the connected blocks
 * of same-type objects, the rows and their halves (qsr_rows.c), the world's
 * declared groups, their names, and per object the groups it is in. The
 * extraction itself (relations, entities, anchors) is qsr.c. */
#include "qsr_internal.h"

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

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

static int find_root(int *parent, int i)
{
    while (parent[i] != i) {
        parent[i] = parent[parent[i]];
        i = parent[i];
    }
    return i;
}

int cdsr_qsr_groups_build(ctx_t *c)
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
int cdsr_qsr_groups_add_rows(ctx_t *c)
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

int cdsr_qsr_groups_name(ctx_t *c)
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
int cdsr_qsr_groups_memberships(ctx_t *c)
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
