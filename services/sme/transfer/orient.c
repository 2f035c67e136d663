#include "orient.h"

#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "anchor.h"
#include "anchor_derived.h"
#include "fact.h"

static const char *const variant_names[CDSR_ORIENT_NVARIANTS] = {
    "identity", "rot90", "rot180", "rot270", "mirror", "mirror-rot90", "mirror-rot180", "mirror-rot270",
};

static const char *const direction_names[8] = {
    "xPlusYZero", "xPlusYPlus", "xZeroYPlus", "xMinusYPlus", "xMinusYZero", "xMinusYMinus", "xZeroYMinus", "xPlusYMinus",
};

const char *cdsr_orient_variant_name(int v)
{
    return v >= 0 && v < CDSR_ORIENT_NVARIANTS ? variant_names[v] : NULL;
}

cdsr_vec2_t cdsr_orient_point(int v, cdsr_vec2_t p)
{
    if (v & 4)
        p.x = -p.x;
    for (int r = 0; r < (v & 3); r++)
        p = (cdsr_vec2_t){-p.y, p.x};
    return p;
}

const char *cdsr_orient_direction_name(int k) { return k >= 0 && k < 8 ? direction_names[k] : NULL; }

int cdsr_orient_direction_index(const char *name)
{
    for (int k = 0; k < 8; k++)
        if (strcmp(name, direction_names[k]) == 0)
            return k;
    return -1;
}

/* A direction index (45k degrees) under v: the mirror takes angle a to
 * 180 - a, each quarter turn adds 90. */
static int turn(int v, int k)
{
    if (v & 4)
        k = 4 - k;
    k += 2 * (v & 3);
    return ((k % 8) + 8) % 8;
}

/* An anchor function as two axis directions (even indices: 0 +x, 2 +y,
 * 4 -x, 6 -y): the band's end, and the pick's (-1 for Mid). */
static void fn_directions(cdsr_anchor_fn_t fn, int *band, int *pick)
{
    int b = 1 - fn.axis;
    *band = b == 0 ? (fn.most ? 0 : 4) : (fn.most ? 2 : 6);
    if (fn.pick == CDSR_ANCHOR_MID)
        *pick = -1;
    else
        *pick = fn.axis == 0 ? (fn.pick == CDSR_ANCHOR_MAX ? 0 : 4) : (fn.pick == CDSR_ANCHOR_MAX ? 2 : 6);
}

static const char *fn_name(int band, int pick)
{
    int b = (band / 2) % 2; /* 0, 4 -> x; 2, 6 -> y */
    int a = 1 - b;
    char name[32];
    snprintf(name, sizeof name, "%c%s%c%sFn", a == 0 ? 'X' : 'Y',
             pick < 0 ? "Mid" : (pick == 0 || pick == 2) ? "Max" : "Min", b == 0 ? 'X' : 'Y',
             (band == 0 || band == 2) ? "Most" : "Fewest");
    int i = cdsr_anchor_parse(name, NULL);
    return i < 0 ? NULL : cdsr_anchor_name(i);
}

/* cdsr-qsr's facing attributes (qsr.h): a direction's name + "Facing",
 * turned as the direction is. */
static const char *const facing_names[8] = {
    "xPlusYZeroFacing",  "xPlusYPlusFacing",   "xZeroYPlusFacing",  "xMinusYPlusFacing",
    "xMinusYZeroFacing", "xMinusYMinusFacing", "xZeroYMinusFacing", "xPlusYMinusFacing",
};

const char *cdsr_orient_name(int v, const char *name)
{
    int k = cdsr_orient_direction_index(name);
    if (k >= 0)
        return direction_names[turn(v, k)];
    for (k = 0; k < 8; k++)
        if (strcmp(name, facing_names[k]) == 0)
            return facing_names[turn(v, k)];
    cdsr_anchor_fn_t fn;
    if (cdsr_anchor_parse(name, &fn) < 0)
        return NULL;
    int band, pick;
    fn_directions(fn, &band, &pick);
    return fn_name(turn(v, band), pick < 0 ? -1 : turn(v, pick));
}

/* A derived anchor name (lib/anchor_derived.h) under v into buf: its plain
 * function turned, its suffix kept; NULL when name is not one. */
static const char *derived_name(int v, const char *name, char *buf, size_t n)
{
    cdsr_anchor_derived_t d;
    if (cdsr_anchor_derived_parse(name, &d) != 0 || d.kind == CDSR_ANCHOR_PLAIN || d.kind == CDSR_ANCHOR_CENTRE)
        return NULL;
    const char *turned = cdsr_orient_name(v, cdsr_anchor_name(d.base));
    if (!turned)
        return NULL;
    d.base = cdsr_anchor_parse(turned, NULL);
    return cdsr_anchor_derived_format(&d, buf, n) == 0 ? buf : NULL;
}

int cdsr_orient_text(int v, const char *in, char *out, size_t outlen)
{
    size_t n = 0;
    for (const char *p = in; *p;) {
        const char *s = p, *rep = NULL;
        char derived[64];
        size_t len = 1;
        if (cdsr_fact_name_char(*p)) {
            while (cdsr_fact_name_char(*p))
                p++;
            len = (size_t)(p - s);
            char tok[64];
            if (len < sizeof tok) {
                memcpy(tok, s, len);
                tok[len] = '\0';
                rep = cdsr_orient_name(v, tok);
                if (!rep)
                    rep = derived_name(v, tok, derived, sizeof derived);
            }
        } else
            p++;
        size_t rl = rep ? strlen(rep) : len;
        if (n + rl + 1 > outlen)
            return -1;
        memcpy(out + n, rep ? rep : s, rl);
        n += rl;
    }
    out[n] = '\0';
    return 0;
}

int cdsr_orient_case(int v, cdsr_case_t *c)
{
    if (v == 0)
        return 0;
    for (int i = 0; i < c->nfacts; i++) {
        char t[CDSR_CASE_FACT_MAX];
        if (cdsr_orient_text(v, c->facts[i].text, t, sizeof t) != 0 || cdsr_case_set_fact_text(c, i, t) != 0)
            return -1;
    }
    return 0;
}

int cdsr_orient_region(int v, const cdsr_library_region_t *in, cdsr_library_region_t *out)
{
    cdsr_library_region_copy(out, in);
    for (int s = 0; s < out->nsegments; s++) {
        char a[CDSR_LIBRARY_EXPR_MAX], b[CDSR_LIBRARY_EXPR_MAX];
        if (cdsr_orient_text(v, out->seg[s].from, a, sizeof a) != 0 ||
            cdsr_orient_text(v, out->seg[s].to, b, sizeof b) != 0)
            return -1;
        strcpy(out->seg[s].from, a);
        strcpy(out->seg[s].to, b);
    }
    return 0;
}

bool cdsr_orient_case_has_directions(const cdsr_case_t *c)
{
    for (int i = 0; i < c->nfacts; i++) {
        const char *t = c->facts[i].text;
        if (t[0] == '(' && t[1] == 'x' && (strncmp(t + 2, "Plus", 4) == 0 || strncmp(t + 2, "Minus", 5) == 0 ||
                                           strncmp(t + 2, "Zero", 4) == 0))
            return true;
    }
    return false;
}

/* --- profiles --- */

#include <stdlib.h>

typedef struct {
    char e[CDSR_CASE_NAME_MAX], t[CDSR_CASE_NAME_MAX];
} typing_t;

/* A type pair's directional weights while a profile is made. */
typedef struct {
    char ta[CDSR_CASE_NAME_MAX], tb[CDSR_CASE_NAME_MAX];
    double w[8];
} raw_pair_t;

/* The same as kept, small: a library of a thousand rooms keeps a profile
 * each, about 60 type pairs a room with about 100 weights that are not 0
 * among their 480, over about 10 type names. One block holds the
 * weights that are not 0, the pairs and each type name once. A pair
 * names its types by offset into the names and keeps only its weights
 * that are not 0, in pair order (strengths are never negative, so a 0
 * adds nothing to a mass or a pre-score: leaving it out changes no sum).
 * 80 bytes a pair were 5 MB at a thousand rooms; 1.3 KB a room now. */
typedef struct {
    uint16_t ta, tb;  /* the type names' offsets in names */
    uint8_t dirs;     /* bit k set: a weight in direction k, the pair's in k order */
} pair_t;

struct cdsr_orient_profile {
    int n;
    const double *w;      /* the pairs' weights that are not 0, pair by pair */
    const pair_t *pairs;  /* sorted by (ta, tb) */
    const char *names;    /* each type name once */
    double block[];       /* the three above */
};

/* A pair's weights in all 8 directions from at, its first; returns the
 * next pair's first. */
static const double *pair_weights(const pair_t *q, const double *at, double w[8])
{
    for (int k = 0; k < 8; k++)
        w[k] = q->dirs & (1u << k) ? *at++ : 0;
    return at;
}

/* The offset of name in the pool's first *len bytes, added when new;
 * -1 when the pool would outgrow a pair's offsets. */
static long intern(char *pool, size_t *len, const char *name)
{
    for (size_t at = 0; at < *len; at += strlen(pool + at) + 1)
        if (strcmp(pool + at, name) == 0)
            return (long)at;
    if (*len > UINT16_MAX)
        return -1;
    long at = (long)*len;
    *len = (size_t)(stpcpy(pool + *len, name) + 1 - pool);
    return at;
}

static int by_entity(const void *a, const void *b) { return strcmp(((const typing_t *)a)->e, ((const typing_t *)b)->e); }

/* Type pairs in name order: (ta, tb) against (ua, ub). */
static int type_pair_order(const char *ta, const char *tb, const char *ua, const char *ub)
{
    int c = strcmp(ta, ua);
    return c ? c : strcmp(tb, ub);
}

static int by_types(const void *a, const void *b)
{
    const raw_pair_t *x = a, *y = b;
    return type_pair_order(x->ta, x->tb, y->ta, y->tb);
}

/* The next symbol of a fact after p into out (at most n - 1 characters);
 * the position after it, or NULL when there is none. */
static const char *symbol(const char *p, char *out, size_t n)
{
    while (*p == ' ' || *p == '(')
        p++;
    size_t k = 0;
    while (cdsr_fact_name_char(*p)) {
        if (k + 1 < n)
            out[k++] = *p;
        p++;
    }
    out[k] = '\0';
    return k ? p : NULL;
}

static const char *type_of(const typing_t *tab, int n, const char *e)
{
    typing_t key;
    snprintf(key.e, sizeof key.e, "%s", e);
    const typing_t *t = bsearch(&key, tab, (size_t)n, sizeof *tab, by_entity);
    return t ? t->t : "";
}

cdsr_orient_profile_t *cdsr_orient_profile_new(const cdsr_case_t *c)
{
    typing_t *tab = malloc(((size_t)c->nfacts + 1) * sizeof *tab);
    raw_pair_t *raw = malloc(((size_t)c->nfacts + 1) * sizeof *raw);
    if (!tab || !raw) {
        free(tab);
        free(raw);
        return NULL;
    }
    int nt = 0, nr = 0;
    for (int i = 0; i < c->nfacts; i++) {
        char f[CDSR_CASE_NAME_MAX], a[CDSR_CASE_NAME_MAX], b[CDSR_CASE_NAME_MAX];
        const char *q = symbol(c->facts[i].text, f, sizeof f);
        if (q && strcmp(f, "isa") == 0 && (q = symbol(q, a, sizeof a)) && symbol(q, b, sizeof b)) {
            strcpy(tab[nt].e, a);
            strcpy(tab[nt].t, b);
            nt++;
        }
    }
    /* An entity with several types counts under one of them. */
    qsort(tab, (size_t)nt, sizeof *tab, by_entity);
    for (int i = 0; i < c->nfacts; i++) {
        char f[CDSR_CASE_NAME_MAX], a[CDSR_CASE_NAME_MAX], b[CDSR_CASE_NAME_MAX];
        const char *q = symbol(c->facts[i].text, f, sizeof f);
        int k = q ? cdsr_orient_direction_index(f) : -1;
        if (k < 0 || !(q = symbol(q, a, sizeof a)) || !symbol(q, b, sizeof b))
            continue;
        raw_pair_t *r = &raw[nr++];
        memset(r->w, 0, sizeof r->w);
        snprintf(r->ta, sizeof r->ta, "%s", type_of(tab, nt, a));
        snprintf(r->tb, sizeof r->tb, "%s", type_of(tab, nt, b));
        r->w[k] = c->facts[i].has_strength ? c->facts[i].strength : 1.0;
    }
    free(tab);
    qsort(raw, (size_t)nr, sizeof *raw, by_types);
    int n = 0;
    for (int i = 0; i < nr; i++) {
        if (n > 0 && by_types(&raw[n - 1], &raw[i]) == 0) {
            for (int k = 0; k < 8; k++)
                raw[n - 1].w[k] += raw[i].w[k];
        } else
            raw[n++] = raw[i];
    }
    /* A library room's profile is kept as long as it runs: the distinct
     * type pairs (tens, where the room has hundreds of facts). */
    size_t pool = 1, nw = 0;
    for (int i = 0; i < n; i++) {
        pool += strlen(raw[i].ta) + strlen(raw[i].tb) + 2;
        for (int k = 0; k < 8; k++)
            nw += raw[i].w[k] != 0;
    }
    char *names = malloc(pool);
    uint16_t(*off)[2] = malloc(((size_t)n + 1) * sizeof *off);
    size_t len = 0;
    bool fits = names && off;
    for (int i = 0; fits && i < n; i++) {
        long ta = intern(names, &len, raw[i].ta), tb = intern(names, &len, raw[i].tb);
        fits = ta >= 0 && tb >= 0;
        off[i][0] = (uint16_t)ta;
        off[i][1] = (uint16_t)tb;
    }
    cdsr_orient_profile_t *p = fits ? malloc(sizeof *p + nw * sizeof(double) + (size_t)n * sizeof(pair_t) + len + 1) : NULL;
    if (p) {
        double *w = p->block;
        pair_t *pairs = (pair_t *)(w + nw);
        char *pnames = (char *)(pairs + n);
        memcpy(pnames, names, len);
        pnames[len] = '\0';
        size_t w_at = 0;
        for (int i = 0; i < n; i++) {
            pairs[i] = (pair_t){.ta = off[i][0], .tb = off[i][1], .dirs = 0};
            for (int k = 0; k < 8; k++)
                if (raw[i].w[k] != 0) {
                    pairs[i].dirs |= (uint8_t)(1u << k);
                    w[w_at++] = raw[i].w[k];
                }
        }
        p->n = n;
        p->w = w;
        p->pairs = pairs;
        p->names = pnames;
    }
    free(off);
    free(names);
    free(raw);
    return p;
}

void cdsr_orient_profile_free(cdsr_orient_profile_t *p) { free(p); }

double cdsr_orient_profile_mass(const cdsr_orient_profile_t *p)
{
    double m = 0;
    const double *at = p->w;
    for (int i = 0; i < p->n; i++) {
        double w[8];
        at = pair_weights(&p->pairs[i], at, w);
        for (int k = 0; k < 8; k++)
            m += w[k];
    }
    return m;
}

void cdsr_orient_rank(const cdsr_orient_profile_t *base, const cdsr_orient_profile_t *target,
                      double score[CDSR_ORIENT_NVARIANTS], int order[CDSR_ORIENT_NVARIANTS])
{
    for (int v = 0; v < CDSR_ORIENT_NVARIANTS; v++)
        score[v] = 0;
    const double *bw = base->w, *tw = target->w;
    for (int i = 0, j = 0; i < base->n && j < target->n;) {
        const pair_t *b = &base->pairs[i], *t = &target->pairs[j];
        int c = type_pair_order(base->names + b->ta, base->names + b->tb, target->names + t->ta,
                                target->names + t->tb);
        /* each side's weights are read in pair order, whether or not
         * the other side has the pair */
        double wb[8], wt[8];
        if (c <= 0) {
            bw = pair_weights(b, bw, wb);
            i++;
        }
        if (c >= 0) {
            tw = pair_weights(t, tw, wt);
            j++;
        }
        if (c != 0)
            continue;
        for (int v = 0; v < CDSR_ORIENT_NVARIANTS; v++)
            for (int k = 0; k < 8; k++)
                score[v] += wb[k] < wt[turn(v, k)] ? wb[k] : wt[turn(v, k)];
    }
    for (int v = 0; v < CDSR_ORIENT_NVARIANTS; v++)
        order[v] = v;
    for (int a = 1; a < CDSR_ORIENT_NVARIANTS; a++) /* insertion sort: stable, ties to the lower variant */
        for (int b = a; b > 0 && score[order[b]] > score[order[b - 1]]; b--) {
            int t = order[b];
            order[b] = order[b - 1];
            order[b - 1] = t;
        }
}
