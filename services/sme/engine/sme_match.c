/* Matching: match hypotheses (MHs), structural consistency, kernels and
 * their scores; the kernels are then ranked (sme_rank.c) and merged into
 * global mappings (sme_merge.c).
 *
 * Every MH is created after the MHs of its arguments, so MH ids are a
 * topological order (children < parents); scoring walks them downwards,
 * consistency upwards, with no explicit sort. Items of a case are likewise
 * created after their arguments. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "sme_match.h"

void cdsr_sme_options_default(cdsr_sme_options_t *o)
{
    memset(o, 0, sizeof *o);
    o->max_mappings = 3;
    o->cutoff = 0.8;
    o->trickle_down = 8.0;
    o->same_functor = 0.0005;
    o->same_function = 0.0002;
    o->max_score = 0; /* none, as SME v4 */
    o->use_strengths = true;
    o->match_functions = true;
    o->match_attributes = true;
}

/* ---- the (base item, target item) -> MH map ---- */

static uint64_t pair_key(int b, int t) { return ((uint64_t)(uint32_t)b << 32) | (uint32_t)t; }

static int map_find(const sme_ctx_t *x, int b, int t)
{
    uint64_t k = pair_key(b, t);
    size_t m = x->map_cap - 1, h = (size_t)sme_mix64(k) & m;
    for (; x->map_val[h] >= 0; h = (h + 1) & m)
        if (x->map_key[h] == k)
            return x->map_val[h];
    return -1;
}

static int map_grow(sme_ctx_t *x)
{
    size_t cap = x->map_cap ? x->map_cap * 2 : 1024;
    uint64_t *keys = malloc(cap * sizeof *keys);
    int *vals = malloc(cap * sizeof *vals);
    if (!keys || !vals) {
        free(keys);
        free(vals);
        return -1;
    }
    memset(vals, 0xff, cap * sizeof *vals);
    for (size_t i = 0; i < x->map_cap; i++) {
        if (x->map_val[i] < 0)
            continue;
        size_t h = (size_t)sme_mix64(x->map_key[i]) & (cap - 1);
        while (vals[h] >= 0)
            h = (h + 1) & (cap - 1);
        keys[h] = x->map_key[i];
        vals[h] = x->map_val[i];
    }
    free(x->map_key);
    free(x->map_val);
    x->map_key = keys;
    x->map_val = vals;
    x->map_cap = cap;
    return 0;
}

static int map_put(sme_ctx_t *x, int b, int t, int v)
{
    if ((size_t)(x->nmhs + 1) * 2 > x->map_cap && map_grow(x) != 0)
        return -1;
    uint64_t k = pair_key(b, t);
    size_t m = x->map_cap - 1, h = (size_t)sme_mix64(k) & m;
    while (x->map_val[h] >= 0)
        h = (h + 1) & m;
    x->map_key[h] = k;
    x->map_val[h] = v;
    return 0;
}

/* ---- constraints ---- */

/* The excluded pairs: a set open-addressed on the pair key, asked for
 * every candidate pair (a bsearch there took a tenth of a query's time
 * with the type guard's thousands of exclusions). */
#define EXCL_EMPTY UINT64_MAX /* no pair: item indices are below 2^31 */

static size_t excl_slot(const sme_ctx_t *x, uint64_t k)
{
    size_t h = (size_t)sme_mix64(k) & (x->excl_cap - 1);
    while (x->excl[h] != EXCL_EMPTY && x->excl[h] != k)
        h = (h + 1) & (x->excl_cap - 1);
    return h;
}

static bool pair_allowed(const sme_ctx_t *x, int b, int t)
{
    if (!x->constrained)
        return true;
    if (x->req_t_of_b[b] >= 0 && x->req_t_of_b[b] != t)
        return false;
    if (x->req_b_of_t[t] >= 0 && x->req_b_of_t[t] != b)
        return false;
    if (x->bsorts && !(x->bsorts[b] & x->tsorts[t]))
        return false;
    if (x->excl_b[b]) {
        uint64_t k = pair_key(b, t);
        if (x->excl[excl_slot(x, k)] == k)
            return false;
    }
    return true;
}

/* ---- MH creation ---- */

static bool is_function(const cdsr_sme_case_t *c, int item)
{
    return c->items[item].type == ITEM_EXPR && c->functors[c->items[item].fn].kind == CDSR_SME_FUNCTION;
}

/* Whether (b, t), an argument pair of a candidate MH, can be matched. */
static bool args_match(const sme_ctx_t *x, int b, int t, int depth);

static bool pair_match(const sme_ctx_t *x, int b, int t, int depth)
{
    const sme_item_t *bi = &x->base->items[b], *ti = &x->target->items[t];
    if (bi->type != ti->type || !pair_allowed(x, b, t))
        return false;
    switch (bi->type) {
    case ITEM_ENTITY:
        return true;
    case ITEM_NUMBER:
        return bi->number == ti->number;
    default:
        if (map_find(x, b, t) >= 0)
            return true;
        /* identical functors would already have their MH: it failed */
        if (!x->opt.match_functions || !is_function(x->base, b) || !is_function(x->target, t) ||
            bi->nargs != ti->nargs || x->fmap[bi->fn] == ti->fn || depth > CDSR_SME_MAX_DEPTH)
            return false;
        return args_match(x, b, t, depth + 1);
    }
}

static bool args_match(const sme_ctx_t *x, int b, int t, int depth)
{
    const sme_item_t *bi = &x->base->items[b], *ti = &x->target->items[t];
    const int *ba = x->base->args + bi->args, *ta = x->target->args + ti->args;
    for (int i = 0; i < bi->nargs; i++)
        if (!pair_match(x, ba[i], ta[i], depth))
            return false;
    return true;
}

static int new_mh(sme_ctx_t *x, int b, int t, int type, const int *kids, int nkids, double local)
{
    if (x->nmhs >= CDSR_SME_MAX_MHS)
        return -2;
    if (x->nmhs >= x->mhs_cap) {
        int cap = x->mhs_cap ? x->mhs_cap * 2 : 1024;
        sme_mh_t *m = realloc(x->mhs, (size_t)cap * sizeof *m);
        if (!m)
            return -1;
        x->mhs = m;
        x->mhs_cap = cap;
    }
    if (x->nkids + nkids > x->kids_cap) {
        int cap = x->kids_cap ? x->kids_cap : 1024;
        while (cap < x->nkids + nkids)
            cap *= 2;
        int *k = realloc(x->kids, (size_t)cap * sizeof *k);
        if (!k)
            return -1;
        x->kids = k;
        x->kids_cap = cap;
    }
    int id = x->nmhs;
    /* only what can be an argument is ever looked up: entities and
     * expressions that occur inside other base expressions */
    if ((type == MH_ENTITY || x->base_npar[b] > 0) && map_put(x, b, t, id) != 0)
        return -1;
    sme_mh_t *m = &x->mhs[x->nmhs++];
    m->b = b;
    m->t = t;
    m->type = (uint8_t)type;
    m->consistent = 1;
    m->flat = 1;
    for (int i = 0; i < nkids; i++)
        if (x->mhs[kids[i]].type != MH_ENTITY)
            m->flat = 0;
    m->kid0 = x->nkids;
    m->nkids = nkids;
    m->local = local;
    if (nkids)
        memcpy(x->kids + x->nkids, kids, (size_t)nkids * sizeof *kids);
    x->nkids += nkids;
    return id;
}

/* Makes the MH of (b, t), whose arguments are known to match; returns its id
 * or a negative status. */
static int make_mh(sme_ctx_t *x, int b, int t, int type)
{
    const sme_item_t *bi = &x->base->items[b], *ti = &x->target->items[t];
    const int *ba = x->base->args + bi->args, *ta = x->target->args + ti->args;
    int kids[CDSR_SME_MAX_ARITY];
    for (int i = 0; i < bi->nargs; i++) {
        int k = map_find(x, ba[i], ta[i]);
        if (k < 0) {
            int ktype = x->base->items[ba[i]].type == ITEM_EXPR ? MH_FUNCTION : MH_ENTITY;
            k = ktype == MH_ENTITY ? new_mh(x, ba[i], ta[i], MH_ENTITY, NULL, 0, 0.0) : make_mh(x, ba[i], ta[i], ktype);
            if (k < 0)
                return k;
        }
        kids[i] = k;
    }
    double local = type == MH_FUNCTION ? x->opt.same_function : x->opt.same_functor;
    if (x->opt.use_strengths && bi->fact >= 0 && ti->fact >= 0)
        local *= 1.0 - fabs(bi->strength - ti->strength);
    return new_mh(x, b, t, type, kids, bi->nargs, local);
}

static int build_mhs(sme_ctx_t *x, char *err)
{
    const cdsr_sme_case_t *B = x->base, *T = x->target;
    /* target expressions grouped by functor */
    int nf = T->nfunctors;
    int *start = calloc((size_t)nf + 1, sizeof *start);
    int *list = malloc(((size_t)T->nitems + 1) * sizeof *list);
    x->fmap = malloc(((size_t)B->nfunctors + 1) * sizeof *x->fmap);
    if (!start || !list || !x->fmap) {
        free(start);
        free(list);
        return cdsr_sme_errf(err, CDSR_SME_ENOMEM, "match: out of memory");
    }
    for (int i = 0; i < T->nitems; i++)
        if (T->items[i].type == ITEM_EXPR)
            start[T->items[i].fn + 1]++;
    for (int f = 0; f < nf; f++)
        start[f + 1] += start[f];
    int *fill = malloc(((size_t)nf + 1) * sizeof *fill);
    if (!fill) {
        free(start);
        free(list);
        return cdsr_sme_errf(err, CDSR_SME_ENOMEM, "match: out of memory");
    }
    memcpy(fill, start, (size_t)nf * sizeof *fill);
    for (int i = 0; i < T->nitems; i++)
        if (T->items[i].type == ITEM_EXPR)
            list[fill[T->items[i].fn]++] = i;
    free(fill);
    /* base functor -> the target functor of the same name, kind and arity */
    double estimate = 0;
    for (int f = 0; f < B->nfunctors; f++) {
        int g = cdsr_sme_case_find_functor(T, sme_fname(B, f));
        if (g >= 0 && (T->functors[g].kind != B->functors[f].kind || T->functors[g].arity != B->functors[f].arity))
            g = -1;
        if (g >= 0 && B->functors[f].kind == CDSR_SME_ATTRIBUTE && !x->opt.match_attributes)
            g = -1;
        x->fmap[f] = g;
    }
    for (int i = 0; i < B->nitems; i++)
        if (B->items[i].type == ITEM_EXPR && x->fmap[B->items[i].fn] >= 0) {
            int g = x->fmap[B->items[i].fn];
            estimate += (double)(start[g + 1] - start[g]) * (1 + B->items[i].nargs);
        }
    if (estimate > CDSR_SME_MAX_MHS) {
        free(start);
        free(list);
        return cdsr_sme_errf(err, CDSR_SME_ELIMIT,
                        "match: these cases could make up to %.0f match hypotheses, above the limit of %d", estimate,
                        CDSR_SME_MAX_MHS);
    }
    /* Size the MH map once for the likely count, so that it rarely
     * rehashes; but not under constraints: the estimate counts every pair
     * of facts of one functor, and where sorts or exclusions refuse most
     * of them (the type guard between two classrooms: 48,000 MHs of an
     * estimated 594,000) a map of its size is a million slots, 12 MB a
     * match, nearly all empty. It grows as the MHs come. */
    while (!x->constrained && (double)x->map_cap < estimate && x->map_cap < ((size_t)1 << 22))
        if (map_grow(x) != 0) {
            free(start);
            free(list);
            return cdsr_sme_errf(err, CDSR_SME_ENOMEM, "match: out of memory");
        }
    int rc = 0;
    for (int b = 0; b < B->nitems && rc == 0; b++) {
        const sme_item_t *bi = &B->items[b];
        if (bi->type != ITEM_EXPR || x->fmap[bi->fn] < 0)
            continue;
        int g = x->fmap[bi->fn];
        for (int k = start[g]; k < start[g + 1]; k++) {
            int t = list[k];
            if (!pair_allowed(x, b, t) || !args_match(x, b, t, 0))
                continue;
            int id = make_mh(x, b, t, MH_EXPR);
            if (id == -2)
                rc = cdsr_sme_errf(err, CDSR_SME_ELIMIT, "match: more than %d match hypotheses", CDSR_SME_MAX_MHS);
            else if (id < 0)
                rc = cdsr_sme_errf(err, CDSR_SME_ENOMEM, "match: out of memory");
            if (rc)
                break;
        }
    }
    free(start);
    free(list);
    return rc;
}

/* ---- structural consistency ---- */

/* Collects the MHs under root (itself included) into x->scratch; returns
 * their number. Uses x->visit stamps. */
static int collect(sme_ctx_t *x, int root)
{
    int n = 0, top = 0;
    x->stamp++;
    x->stack[top++] = root;
    x->visit[root] = x->stamp;
    while (top) {
        int m = x->stack[--top];
        x->scratch[n++] = m;
        const sme_mh_t *h = &x->mhs[m];
        for (int i = 0; i < h->nkids; i++) {
            int k = x->kids[h->kid0 + i];
            if (x->visit[k] != x->stamp) {
                x->visit[k] = x->stamp;
                x->stack[top++] = k;
            }
        }
    }
    return n;
}

static void check_consistency(sme_ctx_t *x)
{
    for (int m = 0; m < x->nmhs; m++) {
        sme_mh_t *h = &x->mhs[m];
        if (h->type == MH_ENTITY)
            continue;
        bool ok = true;
        if (h->flat) { /* the common case: pairwise, no walk */
            const int *k = x->kids + h->kid0;
            for (int i = 0; i < h->nkids && ok; i++)
                for (int j = i + 1; j < h->nkids && ok; j++) {
                    const sme_mh_t *p = &x->mhs[k[i]], *q = &x->mhs[k[j]];
                    ok = (p->b == q->b) == (p->t == q->t);
                }
            h->consistent = ok;
            continue;
        }
        for (int i = 0; i < h->nkids && ok; i++)
            ok = x->mhs[x->kids[h->kid0 + i]].consistent;
        if (ok) {
            int n = collect(x, m);
            for (int i = 0; i < n && ok; i++) {
                const sme_mh_t *d = &x->mhs[x->scratch[i]];
                if (x->bstamp[d->b] == x->stamp && x->bmark[d->b] != d->t)
                    ok = false;
                if (x->tstamp[d->t] == x->stamp && x->tmark[d->t] != d->b)
                    ok = false;
                x->bstamp[d->b] = x->stamp;
                x->bmark[d->b] = d->t;
                x->tstamp[d->t] = x->stamp;
                x->tmark[d->t] = d->b;
            }
        }
        h->consistent = ok;
    }
}

/* ---- kernels ---- */

static int add_kernel(sme_ctx_t *x, int root)
{
    if (x->nkernels >= x->kernels_cap) {
        int cap = x->kernels_cap ? x->kernels_cap * 2 : 256;
        sme_kernel_t *k = realloc(x->kernels, (size_t)cap * sizeof *k);
        if (!k)
            return -1;
        x->kernels = k;
        x->kernels_cap = cap;
    }
    int n;
    if (x->mhs[root].flat) { /* root and its distinct argument MHs */
        const sme_mh_t *h = &x->mhs[root];
        x->scratch[0] = root;
        n = 1;
        for (int i = 0; i < h->nkids; i++) {
            int k = x->kids[h->kid0 + i], j = 1;
            while (j < n && x->scratch[j] != k)
                j++;
            if (j == n)
                x->scratch[n++] = k;
        }
    } else {
        n = collect(x, root);
    }
    if (x->nkmhs + n > x->kmhs_cap) {
        int cap = x->kmhs_cap ? x->kmhs_cap : 1024;
        while (cap < x->nkmhs + n)
            cap *= 2;
        int *p = realloc(x->kmhs, (size_t)cap * sizeof *p);
        if (!p)
            return -1;
        x->kmhs = p;
        x->kmhs_cap = cap;
    }
    /* parents first (descending id), for trickle-down */
    int *dst = x->kmhs + x->nkmhs;
    for (int i = 0; i < n; i++) {
        int v = x->scratch[i], j = i;
        while (j > 0 && dst[j - 1] < v) {
            dst[j] = dst[j - 1];
            j--;
        }
        dst[j] = v;
    }
    /* score within the kernel */
    double score = 0;
    for (int i = 0; i < n; i++)
        x->acc[dst[i]] = x->mhs[dst[i]].local;
    for (int i = 0; i < n; i++) {
        const sme_mh_t *h = &x->mhs[dst[i]];
        double s = x->acc[dst[i]];
        if (x->opt.max_score > 0 && s > x->opt.max_score)
            s = x->opt.max_score;
        score += s;
        for (int k = 0; k < h->nkids; k++)
            x->acc[x->kids[h->kid0 + k]] += x->opt.trickle_down * s;
    }
    sme_kernel_t *k = &x->kernels[x->nkernels++];
    k->root = root;
    k->m0 = x->nkmhs;
    k->n = n;
    k->score = score;
    x->nkmhs += n;
    return 0;
}

/* Kernels: consistent root MHs; below an inconsistent one, its topmost
 * consistent expression descendants. */
static int find_kernels(sme_ctx_t *x)
{
    int *npar = calloc((size_t)x->nmhs + 1, sizeof *npar);
    uint8_t *seen = calloc((size_t)x->nmhs + 1, 1);
    int *stack = malloc(((size_t)x->nmhs + 1) * sizeof *stack);
    if (!npar || !seen || !stack) {
        free(npar);
        free(seen);
        free(stack);
        return -1;
    }
    for (int m = 0; m < x->nmhs; m++)
        for (int i = 0; i < x->mhs[m].nkids; i++)
            npar[x->kids[x->mhs[m].kid0 + i]]++;
    int rc = 0;
    for (int r = 0; r < x->nmhs && rc == 0; r++) {
        if (x->mhs[r].type == MH_ENTITY || npar[r] || seen[r])
            continue;
        x->nroots++;
        int top = 0;
        stack[top++] = r;
        seen[r] = 1;
        while (top && rc == 0) {
            int m = stack[--top];
            if (x->mhs[m].consistent) {
                rc = add_kernel(x, m);
                continue;
            }
            for (int i = 0; i < x->mhs[m].nkids; i++) {
                int k = x->kids[x->mhs[m].kid0 + i];
                if (x->mhs[k].type != MH_ENTITY && !seen[k]) {
                    seen[k] = 1;
                    stack[top++] = k;
                }
            }
        }
    }
    free(npar);
    free(seen);
    free(stack);
    return rc;
}

/* ---- setup and teardown ---- */

/* The walks over the MHs (consistency, kernels) are done once the
 * kernels are found: their stamps and stacks are freed before the
 * ranking and the merge take their memory. */
static void free_walks(sme_ctx_t *x)
{
    free(x->bstamp);
    free(x->bmark);
    free(x->tstamp);
    free(x->tmark);
    free(x->visit);
    free(x->stack);
    free(x->scratch);
    x->bstamp = x->bmark = x->tstamp = x->tmark = NULL;
    x->visit = NULL;
    x->stack = x->scratch = NULL;
}

void cdsr_sme_ctx_free(sme_ctx_t *x)
{
    free(x->fmap);
    free(x->map_key);
    free(x->map_val);
    free(x->mhs);
    free(x->kids);
    free(x->req_t_of_b);
    free(x->req_b_of_t);
    free(x->excl);
    free(x->excl_b);
    free(x->bsorts);
    free(x->tsorts);
    free(x->must);
    free_walks(x);
    free(x->acc);
    free(x->kernels);
    free(x->kmhs);
    free(x->inv0);
    free(x->inv);
    free(x->base_npar);
    free(x->hub);
    free(x->aff);
    free(x->shash);
    cdsr_sme_islands_free(x);
    cdsr_sme_merge_free(x);
    memset(x, 0, sizeof *x);
}

static int resolve_item(const cdsr_sme_case_t *c, const char *text, const char *what, const char *side, char *err)
{
    if (!text)
        return cdsr_sme_errf(err, CDSR_SME_EARG, "%s: no %s item given", what, side);
    int it = cdsr_sme_case_find_item(c, text);
    if (it < 0)
        return cdsr_sme_errf(err, CDSR_SME_ECONSTRAINT, "%s: %s item %s is not in the %s case", what, side, text, side);
    return it;
}

static int setup_constraints(sme_ctx_t *x, char *err)
{
    const cdsr_sme_options_t *o = &x->opt;
    x->req_t_of_b = malloc(((size_t)x->base->nitems + 1) * sizeof(int));
    x->req_b_of_t = malloc(((size_t)x->target->nitems + 1) * sizeof(int));
    if (!x->req_t_of_b || !x->req_b_of_t)
        return cdsr_sme_errf(err, CDSR_SME_ENOMEM, "match: out of memory");
    memset(x->req_t_of_b, 0xff, ((size_t)x->base->nitems + 1) * sizeof(int));
    memset(x->req_b_of_t, 0xff, ((size_t)x->target->nitems + 1) * sizeof(int));
    x->must = malloc(((size_t)o->nmust_map + o->nrequired + o->ntry_map + 1) * sizeof *x->must);
    x->excl_cap = 16;
    while (x->excl_cap < 2 * (size_t)o->nexcluded + 2)
        x->excl_cap *= 2;
    x->excl = malloc(x->excl_cap * sizeof *x->excl);
    x->excl_b = calloc((size_t)x->base->nitems + 1, 1);
    if (!x->must || !x->excl || !x->excl_b)
        return cdsr_sme_errf(err, CDSR_SME_ENOMEM, "match: out of memory");
    for (size_t i = 0; i < x->excl_cap; i++)
        x->excl[i] = EXCL_EMPTY;
    for (int i = 0; i < o->nrequired; i++) {
        int b = resolve_item(x->base, o->required[i].base, "required correspondence", "base", err);
        if (b < 0)
            return b;
        int t = resolve_item(x->target, o->required[i].target, "required correspondence", "target", err);
        if (t < 0)
            return t;
        if ((x->req_t_of_b[b] >= 0 && x->req_t_of_b[b] != t) || (x->req_b_of_t[t] >= 0 && x->req_b_of_t[t] != b))
            return cdsr_sme_errf(err, CDSR_SME_ECONSTRAINT, "required correspondences %s <-> %s and another are not one-to-one",
                            o->required[i].base, o->required[i].target);
        x->req_t_of_b[b] = t;
        x->req_b_of_t[t] = b;
        x->must[x->nmust++] = b;
    }
    for (int i = 0; i < o->nexcluded; i++) {
        int b = resolve_item(x->base, o->excluded[i].base, "excluded correspondence", "base", err);
        if (b < 0)
            return b;
        int t = resolve_item(x->target, o->excluded[i].target, "excluded correspondence", "target", err);
        if (t < 0)
            return t;
        size_t h = excl_slot(x, pair_key(b, t));
        x->nexcl += x->excl[h] == EXCL_EMPTY;
        x->excl[h] = pair_key(b, t);
        x->excl_b[b] = 1;
    }
    if (o->nbase_sorts > 0 || o->ntarget_sorts > 0) {
        x->bsorts = malloc(((size_t)x->base->nitems + 1) * sizeof *x->bsorts);
        x->tsorts = malloc(((size_t)x->target->nitems + 1) * sizeof *x->tsorts);
        if (!x->bsorts || !x->tsorts)
            return cdsr_sme_errf(err, CDSR_SME_ENOMEM, "match: out of memory");
        memset(x->bsorts, 0xff, ((size_t)x->base->nitems + 1) * sizeof *x->bsorts);
        memset(x->tsorts, 0xff, ((size_t)x->target->nitems + 1) * sizeof *x->tsorts);
        for (int side = 0; side < 2; side++) {
            const cdsr_sme_sorts_t *list = side ? o->target_sorts : o->base_sorts;
            int n = side ? o->ntarget_sorts : o->nbase_sorts;
            for (int i = 0; i < n; i++) {
                int it = resolve_item(side ? x->target : x->base, list[i].entity, "sorts", side ? "target" : "base",
                                      err);
                if (it < 0)
                    return it;
                (side ? x->tsorts : x->bsorts)[it] = list[i].sorts;
            }
        }
    }
    x->constrained = o->nrequired > 0 || x->nexcl > 0 || x->bsorts;
    for (int i = 0; i < o->nmust_map; i++) {
        int b = resolve_item(x->base, o->must_map[i], "must-map entity", "base", err);
        if (b < 0)
            return b;
        x->must[x->nmust++] = b;
    }
    x->nmust_hard = x->nmust;
    x->infer_fn = -1;
    if (o->infer_only) {
        int f = cdsr_sme_case_find_functor(x->base, o->infer_only);
        x->infer_fn = f >= 0 ? f : -2; /* a functor the base lacks: no inference */
    }
    for (int i = 0; i < o->ntry_map; i++) {
        int b = o->try_map[i] ? cdsr_sme_case_find_item(x->base, o->try_map[i]) : -1;
        if (b >= 0)
            x->must[x->nmust++] = b;
    }
    return 0;
}

static int check_options(const cdsr_sme_options_t *o, char *err)
{
    if (o->max_mappings < 1 || o->max_mappings > CDSR_SME_MAX_MAPPINGS)
        return cdsr_sme_errf(err, CDSR_SME_EARG, "max_mappings %d outside 1..%d", o->max_mappings, CDSR_SME_MAX_MAPPINGS);
    if (!(o->cutoff >= 0 && o->cutoff <= 1))
        return cdsr_sme_errf(err, CDSR_SME_EARG, "cutoff %g outside [0, 1]", o->cutoff);
    if (!(o->trickle_down >= 0 && isfinite(o->trickle_down)))
        return cdsr_sme_errf(err, CDSR_SME_EARG, "trickle_down %g must be finite and >= 0", o->trickle_down);
    if (!(o->same_functor >= 0 && isfinite(o->same_functor)) || !(o->same_function >= 0 && isfinite(o->same_function)))
        return cdsr_sme_errf(err, CDSR_SME_EARG, "local scores must be finite and >= 0");
    if (!(o->max_score >= 0 && isfinite(o->max_score)))
        return cdsr_sme_errf(err, CDSR_SME_EARG, "max_score %g must be finite and >= 0", o->max_score);
    if (o->nrequired < 0 || o->nexcluded < 0 || o->nmust_map < 0 || o->ntry_map < 0 || o->nbase_sorts < 0 ||
        o->ntarget_sorts < 0 || (o->nrequired && !o->required) || (o->nexcluded && !o->excluded) ||
        (o->nmust_map && !o->must_map) || (o->ntry_map && !o->try_map) || (o->nbase_sorts && !o->base_sorts) ||
        (o->ntarget_sorts && !o->target_sorts))
        return cdsr_sme_errf(err, CDSR_SME_EARG, "constraint arrays and counts disagree");
    if (o->nrequired > CDSR_SME_MAX_ITEMS || o->nexcluded > CDSR_SME_MAX_ITEMS || o->nmust_map > CDSR_SME_MAX_ITEMS || o->ntry_map > CDSR_SME_MAX_ITEMS)
        return cdsr_sme_errf(err, CDSR_SME_ELIMIT, "more than %d constraints", CDSR_SME_MAX_ITEMS);
    return 0;
}

/* An array grown by doubling, cut to its n items when that frees more
 * than 64 KB (the MHs of two large classrooms: 8 MB of room for 5 MB of
 * them; the kernels and their MH lists of the transfer's large matches,
 * 0.5-1 MB of room each, two matches at once at cdsr-sme's peak), for the
 * kernels, the ranking and the merge to use. */
static void cut_to_length(void **items, int *cap, int n, size_t size)
{
    if (n > 0 && (size_t)(*cap - n) * size > ((size_t)64 << 10)) {
        void *p = realloc(*items, (size_t)n * size);
        if (p) {
            *items = p;
            *cap = n;
        }
    }
}

int cdsr_sme_match(const cdsr_sme_case_t *base, const cdsr_sme_case_t *target, const cdsr_sme_options_t *opt,
                   cdsr_sme_result_t **out, char *err)
{
    if (!out)
        return cdsr_sme_errf(err, CDSR_SME_EARG, "match: no result pointer");
    *out = NULL;
    if (!base || !target)
        return cdsr_sme_errf(err, CDSR_SME_EARG, "match: no base or target case");
    cdsr_sme_options_t defaults;
    if (!opt) {
        cdsr_sme_options_default(&defaults);
        opt = &defaults;
    }
    int rc = check_options(opt, err);
    if (rc)
        return rc;
    sme_ctx_t x;
    memset(&x, 0, sizeof x);
    x.base = base;
    x.target = target;
    x.opt = *opt;
    rc = setup_constraints(&x, err);
    size_t nb = (size_t)base->nitems + 1, nt = (size_t)target->nitems + 1;
    if (rc == 0) {
        x.base_npar = calloc(nb, sizeof *x.base_npar);
        if (!x.base_npar)
            rc = cdsr_sme_errf(err, CDSR_SME_ENOMEM, "match: out of memory");
        else
            for (int i = 0; i < base->nitems; i++)
                if (base->items[i].type == ITEM_EXPR)
                    for (int a = 0; a < base->items[i].nargs; a++)
                        x.base_npar[base->args[base->items[i].args + a]]++;
    }
    if (rc == 0 && map_grow(&x) != 0)
        rc = cdsr_sme_errf(err, CDSR_SME_ENOMEM, "match: out of memory");
    if (rc == 0)
        rc = build_mhs(&x, err);
    /* The (base, target) -> MH map serves building the MHs only: freed
     * before the kernels, islands and merge take their memory (6 MB of a
     * 63 MB peak between the dataset's two largest classrooms). */
    free(x.map_key);
    free(x.map_val);
    x.map_key = NULL;
    x.map_val = NULL;
    x.map_cap = 0;
    cut_to_length((void **)&x.mhs, &x.mhs_cap, x.nmhs, sizeof *x.mhs);
    cut_to_length((void **)&x.kids, &x.kids_cap, x.nkids, sizeof *x.kids);
    if (rc == 0) {
        size_t n = (size_t)x.nmhs + 1;
        x.bstamp = calloc(nb, sizeof *x.bstamp);
        x.bmark = calloc(nb, sizeof *x.bmark);
        x.tstamp = calloc(nt, sizeof *x.tstamp);
        x.tmark = calloc(nt, sizeof *x.tmark);
        x.visit = calloc(n, sizeof *x.visit);
        x.stack = malloc(n * sizeof *x.stack);
        x.scratch = malloc(n * sizeof *x.scratch);
        x.acc = malloc(n * sizeof *x.acc);
        if (!x.bstamp || !x.bmark || !x.tstamp || !x.tmark || !x.visit || !x.stack || !x.scratch || !x.acc)
            rc = cdsr_sme_errf(err, CDSR_SME_ENOMEM, "match: out of memory");
    }
    if (rc == 0) {
        check_consistency(&x);
        if (cdsr_sme_signatures(&x) != 0 || find_kernels(&x) != 0)
            rc = cdsr_sme_errf(err, CDSR_SME_ENOMEM, "match: out of memory");
        free_walks(&x);
        cut_to_length((void **)&x.kernels, &x.kernels_cap, x.nkernels, sizeof *x.kernels);
        cut_to_length((void **)&x.kmhs, &x.kmhs_cap, x.nkmhs, sizeof *x.kmhs);
        if (rc == 0 && cdsr_sme_rank_kernels(&x) != 0)
            rc = cdsr_sme_errf(err, CDSR_SME_ENOMEM, "match: out of memory");
    }
    if (rc == 0)
        rc = cdsr_sme_merge(&x, out, err);
    cdsr_sme_ctx_free(&x);
    return rc;
}
