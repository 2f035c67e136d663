#include "retrieve.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "orient.h"

/* A feature is its name's 64-bit FNV-1a hash: two names that collide
 * count as one, which at a few hundred features a room is negligible. */
typedef struct {
    uint64_t key;
    double w;
} feature_t;

struct cdsr_retrieve_vec {
    int n;
    feature_t *f;                  /* sorted by key */
    double norm;                   /* the vector's length */
    cdsr_orient_profile_t *prof;   /* NULL when out of memory: the pre-score part is then 0 */
    double mass;
};

static uint64_t fnv(uint64_t h, const char *s)
{
    for (; *s; s++)
        h = (h ^ (unsigned char)*s) * 1099511628211ull;
    return (h ^ ' ') * 1099511628211ull;
}

#define FNV_BASIS 1469598103934665603ull
#define TOKEN_MAX 64
#define MAX_ARGS 8

/* The functor and top-level arguments of a fact "(F A B ...)"; a nested
 * argument is "()" (its structure is SME's business). Returns the number
 * of arguments, or -1 when text is no fact. */
static int split(const char *text, char f[TOKEN_MAX], char args[MAX_ARGS][TOKEN_MAX])
{
    const char *p = text;
    while (*p == ' ')
        p++;
    if (*p++ != '(')
        return -1;
    int n = -1;
    while (*p && *p != ')') {
        while (*p == ' ')
            p++;
        if (*p == ')' || !*p)
            break;
        char *out = n < 0 ? f : n < MAX_ARGS ? args[n] : NULL;
        if (*p == '(') {
            int depth = 0;
            do {
                depth += *p == '(';
                depth -= *p == ')';
                p++;
            } while (*p && depth > 0);
            if (out)
                strcpy(out, "()");
        } else {
            size_t len = 0;
            while (*p && *p != ' ' && *p != ')' && *p != '(') {
                if (out && len + 1 < TOKEN_MAX)
                    out[len++] = *p;
                p++;
            }
            if (out)
                out[len] = '\0';
        }
        n++;
    }
    return n < 0 ? -1 : n > MAX_ARGS ? MAX_ARGS : n;
}

typedef struct {
    char e[TOKEN_MAX], t[TOKEN_MAX];
} typing_t;

static int by_entity(const void *a, const void *b) { return strcmp(((const typing_t *)a)->e, ((const typing_t *)b)->e); }

static int by_key(const void *a, const void *b)
{
    uint64_t x = ((const feature_t *)a)->key, y = ((const feature_t *)b)->key;
    return x < y ? -1 : x > y;
}

static const char *type_of(const typing_t *tab, int n, const char *e)
{
    typing_t k;
    strcpy(k.e, e);
    const typing_t *t = n > 0 ? bsearch(&k, tab, (size_t)n, sizeof *tab, by_entity) : NULL;
    return t ? t->t : "";
}

static bool is_region_functor(const char *f) { return strcmp(f, "regionType") == 0 || strcmp(f, "boundarySegment") == 0; }

cdsr_retrieve_vec_t *cdsr_retrieve_vec_new(const cdsr_case_t *c)
{
    cdsr_retrieve_vec_t *v = calloc(1, sizeof *v);
    typing_t *tab = malloc(((size_t)c->nfacts + 1) * sizeof *tab);
    feature_t *f = malloc(((size_t)c->nfacts + 1) * sizeof *f);
    if (!v || !tab || !f) {
        free(v);
        free(tab);
        free(f);
        return NULL;
    }
    char fn[TOKEN_MAX], args[MAX_ARGS][TOKEN_MAX];
    int nt = 0;
    for (int i = 0; i < c->nfacts; i++)
        if (split(c->facts[i].text, fn, args) == 2 && strcmp(fn, "isa") == 0) {
            strcpy(tab[nt].e, args[0]);
            strcpy(tab[nt].t, args[1]);
            nt++;
        }
    /* An entity with several types counts under the first in name order. */
    qsort(tab, (size_t)nt, sizeof *tab, by_entity);
    int n = 0;
    for (int i = 0; i < c->nfacts; i++) {
        int na = split(c->facts[i].text, fn, args);
        if (na < 0 || is_region_functor(fn))
            continue;
        uint64_t h;
        if (strcmp(fn, "isa") == 0 && na == 2)
            h = fnv(fnv(FNV_BASIS, "isa"), args[1]);
        else {
            h = fnv(FNV_BASIS, cdsr_orient_direction_index(fn) >= 0 ? "dir" : fn);
            for (int k = 0; k < na; k++)
                h = fnv(h, type_of(tab, nt, args[k]));
        }
        f[n].key = h;
        f[n].w = c->facts[i].has_strength ? c->facts[i].strength : 1.0;
        n++;
    }
    free(tab);
    qsort(f, (size_t)n, sizeof *f, by_key);
    int m = 0;
    for (int i = 0; i < n; i++) {
        if (m > 0 && f[m - 1].key == f[i].key)
            f[m - 1].w += f[i].w;
        else
            f[m++] = f[i];
    }
    double len = 0;
    for (int i = 0; i < m; i++)
        len += f[i].w * f[i].w;
    v->norm = sqrt(len);
    v->n = m;
    /* Kept for every library room as long as it runs: cut to its length
     * (a few dozen features where the room has hundreds of facts). */
    feature_t *cut = realloc(f, ((size_t)m + 1) * sizeof *f);
    v->f = cut ? cut : f;
    v->prof = cdsr_orient_profile_new(c);
    v->mass = v->prof ? cdsr_orient_profile_mass(v->prof) : 0;
    return v;
}

void cdsr_retrieve_vec_free(cdsr_retrieve_vec_t *v)
{
    if (!v)
        return;
    free(v->f);
    cdsr_orient_profile_free(v->prof);
    free(v);
}

int cdsr_retrieve_vec_nfeatures(const cdsr_retrieve_vec_t *v) { return v->n; }

double cdsr_retrieve_cosine(const cdsr_retrieve_vec_t *a, const cdsr_retrieve_vec_t *b)
{
    double dot = 0;
    for (int i = 0, j = 0; i < a->n && j < b->n;) {
        if (a->f[i].key < b->f[j].key)
            i++;
        else if (a->f[i].key > b->f[j].key)
            j++;
        else
            dot += a->f[i++].w * b->f[j++].w;
    }
    dot = a->norm > 0 && b->norm > 0 ? dot / (a->norm * b->norm) : 0;
    return dot > 1 ? 1 : dot;
}

double cdsr_retrieve_similarity(const cdsr_retrieve_vec_t *base, const cdsr_retrieve_vec_t *target)
{
    double pre = 0, mass = fmax(base->mass, target->mass);
    if (base->prof && target->prof && mass > 0) {
        double score[CDSR_ORIENT_NVARIANTS];
        int order[CDSR_ORIENT_NVARIANTS];
        cdsr_orient_rank(base->prof, target->prof, score, order);
        pre = score[order[0]] / mass;
    } else if (base->mass == 0 && target->mass == 0)
        pre = 1; /* neither has directions: they agree there */
    return (cdsr_retrieve_cosine(base, target) + (pre > 1 ? 1 : pre)) / 2;
}

/* The index: one slot per library entry, in library order. */
typedef struct {
    const cdsr_library_entry_t *e; /* compared, never read: it may have been freed since */
    char name[CDSR_LIBRARY_NAME_MAX];
    long version;
    cdsr_retrieve_vec_t *v;
} slot_t;

struct cdsr_retrieve_index {
    long generation; /* the library generation the slots follow; 0 none */
    const cdsr_library_t *lib;
    int n;
    slot_t *slots;
};

cdsr_retrieve_index_t *cdsr_retrieve_index_new(void) { return calloc(1, sizeof(cdsr_retrieve_index_t)); }

static void drop_slots(slot_t *s, int n)
{
    for (int i = 0; i < n; i++)
        cdsr_retrieve_vec_free(s[i].v);
    free(s);
}

void cdsr_retrieve_index_free(cdsr_retrieve_index_t *x)
{
    if (!x)
        return;
    drop_slots(x->slots, x->n);
    free(x);
}

int cdsr_retrieve_index_sync(cdsr_retrieve_index_t *x, const cdsr_library_t *lib)
{
    if (x->lib == lib && x->generation == lib->generation && x->n == lib->nentries)
        return 0;
    slot_t *s = calloc((size_t)lib->nentries + 1, sizeof *s);
    if (!s) {
        drop_slots(x->slots, x->n);
        x->slots = NULL;
        x->n = 0;
        x->generation = 0;
        return -1;
    }
    /* Both in name order: a merge keeps the vectors of unchanged entries. */
    int j = 0, rc = 0;
    for (int i = 0; i < lib->nentries; i++) {
        const cdsr_library_entry_t *e = lib->entries[i];
        while (j < x->n && strcmp(x->slots[j].name, e->name) < 0)
            j++;
        /* A reused pointer is told apart by its version, unique to each
         * entry made. */
        s[i].e = e;
        strcpy(s[i].name, e->name);
        s[i].version = e->version;
        if (j < x->n && x->slots[j].e == e && x->slots[j].version == e->version) {
            s[i].v = x->slots[j].v;
            x->slots[j].v = NULL;
            j++;
        } else {
            /* A sleeping room is woken for its vector and put back at once:
             * indexing a thousand rooms never holds them all unpacked. */
            if (cdsr_library_entry_wake(lib->entries[i]) != 0 || !(s[i].v = cdsr_retrieve_vec_new(e->room)))
                rc = -1;
            cdsr_library_rest(lib);
        }
    }
    drop_slots(x->slots, x->n);
    x->slots = s;
    x->n = lib->nentries;
    x->lib = lib;
    x->generation = rc == 0 ? lib->generation : 0;
    return rc;
}

const cdsr_orient_profile_t *cdsr_retrieve_index_profile(const cdsr_retrieve_index_t *x, const cdsr_library_entry_t *e)
{
    if (!x)
        return NULL;
    int lo = 0, hi = x->n - 1; /* slots in name order, as the library's entries */
    while (lo <= hi) {
        int mid = lo + (hi - lo) / 2, c = strcmp(x->slots[mid].name, e->name);
        if (c == 0)
            return x->slots[mid].e == e && x->slots[mid].version == e->version && x->slots[mid].v
                       ? x->slots[mid].v->prof
                       : NULL;
        if (c < 0)
            lo = mid + 1;
        else
            hi = mid - 1;
    }
    return NULL;
}

static int by_similarity(const void *a, const void *b)
{
    const cdsr_retrieve_hit_t *x = a, *y = b;
    if (x->similarity != y->similarity)
        return x->similarity > y->similarity ? -1 : 1;
    return (x->entry > y->entry) - (x->entry < y->entry);
}

int cdsr_retrieve_rank(cdsr_retrieve_index_t *x, const cdsr_library_t *lib, const cdsr_retrieve_vec_t *target,
                       cdsr_retrieve_filter_fn filter, void *user, cdsr_retrieve_hit_t *hits, int max)
{
    if (cdsr_retrieve_index_sync(x, lib) != 0)
        return -1;
    cdsr_retrieve_hit_t *all = malloc(((size_t)x->n + 1) * sizeof *all);
    if (!all)
        return -1;
    int n = 0;
    for (int i = 0; i < x->n; i++)
        if (!filter || filter(lib->entries[i], user))
            all[n++] = (cdsr_retrieve_hit_t){i, cdsr_retrieve_similarity(x->slots[i].v, target)};
    qsort(all, (size_t)n, sizeof *all, by_similarity);
    memcpy(hits, all, (size_t)(n < max ? n : max) * sizeof *hits);
    free(all);
    return n;
}
