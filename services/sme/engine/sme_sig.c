/* Structural signatures: what each correspondence is supported by, computed
 * from the facts' shape alone (functor names, argument positions, numbers),
 * never from entity names or the order of facts, so that the merge's
 * tie-breaks give the same mapping for a renamed or reshuffled case.
 *
 * Each case's items get colours by colour refinement (Weisfeiler-Lehman):
 * round 0 tells entities, numbers and functors apart; each further round
 * folds in, as a multiset, the colours of an item's arguments and of the
 * expressions it is an argument of, with the argument position. An entity's
 * features in round r are the colours (round r - 1) of the expressions
 * around it, each with its position. The affinity of an entity MH b <-> t
 * is the number of features b and t share, summed over the rounds: how much
 * like-shaped structure surrounds both ends, growing as the neighbourhoods
 * agree further out. Desk1 <-> Desk1 of a room and its turned copy shares
 * everything at every round; Desk1 <-> Whiteboard1 shares little beyond the
 * first. An expression MH's affinity is the sum of its arguments'. The hash
 * of an MH is a structural fingerprint of its two items' last colours, the
 * tie-break of last resort before creation order.
 *
 * Cost: O(rounds x (items + argument slots)) per case (a target's once:
 * its colours are kept with it, sme_internal.h), and a merge of two
 * sorted feature lists per pair of entity colours and round, each match. */
#include <stdlib.h>
#include <string.h>

#include "sme_match.h"

#define SIG_ROUNDS 3

/* Odd constants that tag argument positions, up and down. */
#define TAG_DOWN 0x9e3779b97f4a7c15ULL
#define TAG_UP 0xc2b2ae3d27d4eb4fULL

struct sme_sig_case {
    int n;               /* items */
    uint64_t *col;       /* (SIG_ROUNDS + 1) x n colours */
    int *inc0;           /* item -> its incidences (as an argument): inc0[i] .. inc0[i + 1] */
    uint64_t *feat;      /* SIG_ROUNDS x incidences: sorted within each item's range */
    int ninc;
};

static void sig_free(sme_sig_case_t *s)
{
    free(s->col);
    free(s->inc0);
    free(s->feat);
}

void cdsr_sme_sig_case_free(sme_sig_case_t *s)
{
    if (!s)
        return;
    sig_free(s);
    free(s);
}

static int cmp_u64(const void *a, const void *b)
{
    uint64_t x = *(const uint64_t *)a, y = *(const uint64_t *)b;
    return x < y ? -1 : x > y;
}

/* Most items are in a handful of expressions: insertion sort those. */
static void sort_u64(uint64_t *a, int n)
{
    if (n > 24) {
        qsort(a, (size_t)n, sizeof *a, cmp_u64);
        return;
    }
    for (int i = 1; i < n; i++) {
        uint64_t v = a[i];
        int j = i;
        while (j > 0 && a[j - 1] > v) {
            a[j] = a[j - 1];
            j--;
        }
        a[j] = v;
    }
}

static int sig_case(const cdsr_sme_case_t *c, sme_sig_case_t *s)
{
    int n = c->nitems;
    memset(s, 0, sizeof *s);
    s->n = n;
    s->col = malloc((size_t)(SIG_ROUNDS + 1) * ((size_t)n + 1) * sizeof *s->col);
    s->inc0 = calloc((size_t)n + 2, sizeof *s->inc0);
    uint64_t *acc = malloc(((size_t)n + 1) * sizeof *acc);
    int *par = NULL, *role = NULL, *fill = NULL;
    if (!s->col || !s->inc0 || !acc)
        goto fail;
    for (int i = 0; i < n; i++) {
        const sme_item_t *it = &c->items[i];
        if (it->type == ITEM_EXPR)
            for (int a = 0; a < it->nargs; a++)
                s->inc0[c->args[it->args + a] + 1]++;
    }
    for (int i = 0; i < n; i++)
        s->inc0[i + 1] += s->inc0[i];
    s->ninc = s->inc0[n];
    par = malloc(((size_t)s->ninc + 1) * sizeof *par);
    role = malloc(((size_t)s->ninc + 1) * sizeof *role);
    fill = malloc(((size_t)n + 1) * sizeof *fill);
    s->feat = malloc((size_t)SIG_ROUNDS * ((size_t)s->ninc + 1) * sizeof *s->feat);
    if (!par || !role || !fill || !s->feat)
        goto fail;
    memcpy(fill, s->inc0, (size_t)n * sizeof *fill);
    for (int i = 0; i < n; i++) {
        const sme_item_t *it = &c->items[i];
        if (it->type == ITEM_EXPR)
            for (int a = 0; a < it->nargs; a++) {
                int k = fill[c->args[it->args + a]]++;
                par[k] = i;
                role[k] = a + 1;
            }
    }
    uint64_t *c0 = s->col;
    /* a functor's colour, hashed once per arity it is used with: a case
     * has a few functors and hundreds of expressions */
    int *fn_nargs = malloc(((size_t)c->nfunctors + 1) * sizeof *fn_nargs);
    uint64_t *fn_col = malloc(((size_t)c->nfunctors + 1) * sizeof *fn_col);
    if (!fn_nargs || !fn_col) {
        free(fn_nargs);
        free(fn_col);
        goto fail;
    }
    for (int f = 0; f < c->nfunctors; f++)
        fn_nargs[f] = -1;
    for (int i = 0; i < n; i++) {
        const sme_item_t *it = &c->items[i];
        if (it->type == ITEM_ENTITY) {
            c0[i] = sme_mix64(1);
        } else if (it->type == ITEM_NUMBER) {
            double v = it->number + 0.0; /* -0 and 0 alike */
            c0[i] = cdsr_sme_hash_bytes(&v, sizeof v, 2);
        } else {
            if (fn_nargs[it->fn] != it->nargs) {
                const char *f = sme_fname(c, it->fn);
                fn_col[it->fn] = cdsr_sme_hash_bytes(f, strlen(f), 3 + (uint64_t)it->nargs);
                fn_nargs[it->fn] = it->nargs;
            }
            c0[i] = fn_col[it->fn];
        }
    }
    free(fn_nargs);
    free(fn_col);
    for (int r = 1; r <= SIG_ROUNDS; r++) {
        const uint64_t *prev = s->col + (size_t)(r - 1) * n;
        uint64_t *cur = s->col + (size_t)r * n, *feat = s->feat + (size_t)(r - 1) * s->ninc;
        for (int i = 0; i < n; i++)
            acc[i] = sme_mix64(prev[i] + (uint64_t)r);
        for (int i = 0; i < n; i++) {
            const sme_item_t *it = &c->items[i];
            for (int a = 0; it->type == ITEM_EXPR && a < it->nargs; a++)
                acc[i] += sme_mix64(prev[c->args[it->args + a]] + TAG_DOWN * (uint64_t)(a + 1));
        }
        for (int i = 0; i < n; i++)
            for (int k = s->inc0[i]; k < s->inc0[i + 1]; k++) {
                feat[k] = sme_mix64(prev[par[k]] ^ TAG_UP * (uint64_t)role[k]);
                acc[i] += feat[k];
            }
        for (int i = 0; i < n; i++) {
            cur[i] = sme_mix64(acc[i]);
            int lo = s->inc0[i], hi = s->inc0[i + 1];
            sort_u64(feat + lo, hi - lo);
        }
    }
    free(acc);
    free(par);
    free(role);
    free(fill);
    return 0;
fail:
    free(acc);
    free(par);
    free(role);
    free(fill);
    sig_free(s);
    return -1;
}

/* The case's colours: kept with it, else made and kept. The case is
 * logically const here (the cache is a function of its items); of two
 * threads that make it at once, the first to publish wins. NULL: no
 * memory. */
static const sme_sig_case_t *case_signature(const cdsr_sme_case_t *c)
{
    cdsr_sme_case_t *cache = (cdsr_sme_case_t *)c;
    sme_sig_case_t *s = atomic_load_explicit(&cache->sig, memory_order_acquire);
    if (s)
        return s;
    s = malloc(sizeof *s);
    if (!s || sig_case(c, s) != 0) {
        free(s);
        return NULL;
    }
    sme_sig_case_t *first = NULL;
    if (!atomic_compare_exchange_strong_explicit(&cache->sig, &first, s, memory_order_acq_rel, memory_order_acquire)) {
        cdsr_sme_sig_case_free(s);
        return first;
    }
    return s;
}

/* Features two sorted lists share, as multisets. */
static int common(const uint64_t *a, int na, const uint64_t *b, int nb)
{
    int i = 0, j = 0, n = 0;
    while (i < na && j < nb) {
        if (a[i] == b[j]) {
            n++;
            i++;
            j++;
        } else if (a[i] < b[j]) {
            i++;
        } else {
            j++;
        }
    }
    return n;
}

/* common() of two entities in one round depends only on their feature
 * multisets, which their colours after that round stand for (as features
 * stand for the facts around them: by 64-bit hash); entities of one
 * colour abound in regular cases (a grid's interior desks), so each pair
 * of colours is merged once. Open addressing on (round, colours). */
typedef struct {
    uint64_t cb, ct;
    int round; /* + 1; 0: empty */
    int n;
} sig_memo_t;

static int memo_common(sig_memo_t *memo, size_t cap, int r, uint64_t cb, uint64_t ct, const uint64_t *a, int na,
                       const uint64_t *b, int nb)
{
    /* colours are hashes already: one multiply spreads their sum */
    size_t h = (size_t)((cb + ct * 31 + (uint64_t)r) * 0x9e3779b97f4a7c15ULL >> 32) & (cap - 1);
    for (; memo[h].round; h = (h + 1) & (cap - 1))
        if (memo[h].round == r + 1 && memo[h].cb == cb && memo[h].ct == ct)
            return memo[h].n;
    memo[h] = (sig_memo_t){cb, ct, r + 1, common(a, na, b, nb)};
    return memo[h].n;
}

int cdsr_sme_signatures(sme_ctx_t *x)
{
    /* The target's colours are kept (a query is matched against every
     * base in four orientations), a base's made for this match: kept too,
     * a library of 1,000 rooms held 50 MB more of them (cdsr-bench-first)
     * and first answers were no faster. */
    const sme_sig_case_t *pt = case_signature(x->target);
    sme_sig_case_t own;
    bool made = x->base != x->target;
    if (!pt || (made && sig_case(x->base, &own) != 0))
        return -1;
    const sme_sig_case_t B = made ? own : *pt, T = *pt;
    x->aff = malloc(((size_t)x->nmhs + 1) * sizeof *x->aff);
    x->shash = malloc(((size_t)x->nmhs + 1) * sizeof *x->shash);
    sig_memo_t *memo = NULL;
    size_t nent = 0, cap = 16;
    if (!x->aff || !x->shash)
        goto out;
    const uint64_t *bl = B.col + (size_t)SIG_ROUNDS * B.n, *tl = T.col + (size_t)SIG_ROUNDS * T.n;
    for (int m = 0; m < x->nmhs; m++)
        nent += x->mhs[m].type == MH_ENTITY;
    while (cap < 2 * SIG_ROUNDS * nent + 2)
        cap *= 2;
    memo = calloc(cap, sizeof *memo);
    if (!memo)
        goto out;
    /* children before parents: MH ids are a topological order */
    for (int m = 0; m < x->nmhs; m++) {
        const sme_mh_t *h = &x->mhs[m];
        x->shash[m] = sme_mix64(bl[h->b] * 3 + sme_mix64(tl[h->t]));
        double a = 0;
        if (h->type == MH_ENTITY) {
            for (int r = 0; r < SIG_ROUNDS; r++) {
                const uint64_t *fb = B.feat + (size_t)r * B.ninc, *ft = T.feat + (size_t)r * T.ninc;
                a += memo_common(memo, cap, r, B.col[(size_t)(r + 1) * B.n + h->b], T.col[(size_t)(r + 1) * T.n + h->t],
                                 fb + B.inc0[h->b], B.inc0[h->b + 1] - B.inc0[h->b], ft + T.inc0[h->t],
                                 T.inc0[h->t + 1] - T.inc0[h->t]);
            }
        } else {
            for (int i = 0; i < h->nkids; i++)
                a += x->aff[x->kids[h->kid0 + i]];
        }
        x->aff[m] = a;
    }
out:
    free(memo);
    if (made)
        sig_free(&own);
    return memo ? 0 : -1;
}
