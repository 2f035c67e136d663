/* The kernels' order: their structural evidence, their islands (with the
 * hub MHs that would join everything), and the sort by those and their
 * scores that the merge seeds and grows mappings in (sme_merge.c). Every
 * key is a function of the facts' shape, not of names or fact order. */
#include <limits.h>
#include <stdlib.h>
#include <string.h>

#include "sme_match.h"

/* Kernel order, best first: score, then systematicity above the root, then
 * structural affinity (sme_sig.c), then island weight, then structural
 * evidence, then the root's structural fingerprint, and only then creation
 * order: every key but the last comes from the facts' shape, so renaming
 * entities or reordering facts leaves the order of unlike kernels alone.
 * Scores are compared rounded to 40 bits of mantissa, so that sums taken
 * in another order (a shuffled case) compare equal. A stable LSD radix
 * sort, least significant digit first, skipping the digits in which all
 * kernels agree (most of the score's: in a grid nearly every kernel has the
 * same): O(varying digits x kernels); a merge sort on small sets. */
typedef struct {
    uint64_t w[3]; /* least significant first: the root's fingerprint (folded, 32 bits);
                      ties: affinity (16 bits), island, evidence (24 each); score | above */
} kkey_t;

/* Below this many kernels they are sorted by comparisons (a match of the
 * 8-desk grid, 225 kernels, 9% faster than by radix), above it by radix
 * (the 20-desk grid's 1,743 kernels 13% slower by comparisons): sme-ab,
 * 2026-12-24. */
#define KKEY_SORT_SMALL 1024

/* Whether kernel key a goes before b: each word, most significant first,
 * larger first. */
static inline bool kkey_before(const kkey_t *a, const kkey_t *b)
{
    if (a->w[2] != b->w[2])
        return a->w[2] > b->w[2];
    if (a->w[1] != b->w[1])
        return a->w[1] > b->w[1];
    return a->w[0] > b->w[0];
}

/* The order kkey_sort gives, by comparisons: on a few hundred kernels a
 * radix sort's 11 passes over 256 counts cost more. Insertion sorts of 8,
 * then merges, stable. */
static int *kkey_sort_small(const kkey_t *key, int *ord, int *tmp, int n)
{
    enum { RUN = 8 };
    for (int lo = 0; lo < n; lo += RUN) {
        int hi = lo + RUN < n ? lo + RUN : n;
        for (int i = lo + 1; i < hi; i++) {
            int k = ord[i], j = i;
            for (; j > lo && kkey_before(&key[k], &key[ord[j - 1]]); j--)
                ord[j] = ord[j - 1];
            ord[j] = k;
        }
    }
    for (int width = RUN; width < n; width *= 2) {
        for (int lo = 0; lo < n; lo += 2 * width) {
            int mid = lo + width < n ? lo + width : n, hi = lo + 2 * width < n ? lo + 2 * width : n;
            int i = lo, j = mid, o = lo;
            while (i < mid && j < hi) /* the left one on equal keys: stable */
                tmp[o++] = kkey_before(&key[ord[j]], &key[ord[i]]) ? ord[j++] : ord[i++];
            while (i < mid)
                tmp[o++] = ord[i++];
            while (j < hi)
                tmp[o++] = ord[j++];
        }
        int *t = ord;
        ord = tmp;
        tmp = t;
    }
    return ord;
}

/* Orders 0..n-1 by their keys, best first (each word, most significant
 * first, descending), stably: ord and tmp hold n each, ord starts as the
 * identity; returns the one that holds the order, NULL on no memory. */
static int *kkey_sort(const kkey_t *key, int *ord, int *tmp, int n)
{
    if (n < KKEY_SORT_SMALL)
        return kkey_sort_small(key, ord, tmp, n);
    uint64_t vary[3];
    for (int w = 0; w < 3; w++) {
        uint64_t o = 0, an = ~(uint64_t)0;
        for (int i = 0; i < n; i++) {
            o |= key[i].w[w];
            an &= key[i].w[w];
        }
        vary[w] = o ^ an;
    }
    /* digits of 8 bits on small sets, 12 on large: the fewest instructions
     * on the 60-desk grid (a count array of 4096 against 6 or 11 passes) */
    const int bits = n < 8192 ? 8 : 12;
    const uint64_t mask = ((uint64_t)1 << bits) - 1;
    int *count = malloc(((size_t)mask + 2) * sizeof *count);
    if (!count)
        return NULL;
    for (int w = 0; w < 3; w++)
        for (int sh = 0; sh < 64; sh += bits) {
            if (((vary[w] >> sh) & mask) == 0)
                continue;
            memset(count, 0, ((size_t)mask + 2) * sizeof *count);
            for (int i = 0; i < n; i++)
                count[mask + 1 - ((key[i].w[w] >> sh) & mask)]++; /* mask - digit, shifted by one */
            for (uint64_t v = 1; v <= mask + 1; v++)
                count[v] += count[v - 1];
            for (int i = 0; i < n; i++) {
                int k = ord[i];
                tmp[count[mask - ((key[k].w[w] >> sh) & mask)]++] = k;
            }
            int *t = ord;
            ord = tmp;
            tmp = t;
        }
    free(count);
    return ord;
}

uint64_t cdsr_sme_score_key(double s)
{
    uint64_t bits;
    if (!(s > 0))
        return 0;
    memcpy(&bits, &s, sizeof bits); /* non-negative doubles order like their bits */
    return (bits + 0x800) & ~(uint64_t)0xfff;
}

static uint64_t quantise(double v, double top, int bits)
{
    if (!(top > 0) || !(v > 0))
        return 0;
    double q = v / top * (double)((1u << bits) - 1);
    return q >= (double)((1u << bits) - 1) ? (1u << bits) - 1 : (uint64_t)q;
}

/* A kernel's affinity: of its entity MHs (sme_sig.c). A flat root with
 * distinct arguments holds exactly its argument MHs, whose affinities its
 * own already sums (whole numbers: exact). */
static double kernel_affinity(const sme_ctx_t *x, const sme_kernel_t *K)
{
    const sme_mh_t *root = &x->mhs[K->root];
    if (root->flat && K->n - 1 == root->nkids)
        return x->aff[K->root];
    double a = 0;
    for (int i = 0; i < K->n; i++)
        if (x->mhs[x->kmhs[K->m0 + i]].type == MH_ENTITY)
            a += x->aff[x->kmhs[K->m0 + i]];
    return a;
}

/* island and evidence: each kernel's (find_islands, kernel_evidence), in
 * creation order, read for the keys. */
static int sort_kernels(sme_ctx_t *x, const double *island, const double *evidence)
{
    int n = x->nkernels;
    /* The kernels are the largest array of a large match (150,000 of them
     * for the dataset's two largest classrooms, cut to their number once
     * found: sme_match.c), so they are reordered in place, not copied. */
    kkey_t *a = malloc(((size_t)n + 1) * sizeof *a);
    int *ord = malloc(((size_t)n + 1) * sizeof *ord), *tmp = malloc(((size_t)n + 1) * sizeof *tmp);
    if (!a || !ord || !tmp) {
        free(a);
        free(ord);
        free(tmp);
        return -1;
    }
    double top_island = 0, top_ev = 0;
    for (int i = 0; i < n; i++) {
        if (island[i] > top_island)
            top_island = island[i];
        if (evidence[i] > top_ev)
            top_ev = evidence[i];
    }
    for (int i = 0; i < n; i++) {
        const sme_kernel_t *K = &x->kernels[i];
        /* base ancestors of the root: systematicity beyond the mapping, so
         * that among equal scores kernels that sanction inferences go first */
        int up = x->base_npar[x->mhs[K->root].b];
        uint64_t above = up > 255 ? 255 : (uint64_t)up;
        double ka = kernel_affinity(x, K);
        uint64_t aff = ka > 65535 ? 65535 : (uint64_t)ka;
        uint64_t shash = x->shash[K->root]; /* the root's structural fingerprint */
        a[i] = (kkey_t){{(uint32_t)(shash ^ shash >> 32),
                         aff << 48 | quantise(island[i], top_island, 24) << 24 | quantise(evidence[i], top_ev, 24),
                         cdsr_sme_score_key(K->score) | above}}; /* above sits in the rounded-off bits */
        ord[i] = i;
    }
    int *r = kkey_sort(a, ord, tmp, n);
    if (!r) {
        free(a);
        free(ord);
        free(tmp);
        return -1;
    }
    /* Position i takes kernel r[i]: each cycle of the permutation walked
     * once, r[j] = j marking a position done. */
    sme_kernel_t *K = x->kernels;
    for (int i = 0; i < n; i++) {
        if (r[i] == i)
            continue;
        sme_kernel_t first = K[i];
        for (int j = i;;) {
            int k = r[j];
            r[j] = j;
            if (k == i) {
                K[j] = first;
                break;
            }
            K[j] = K[k];
            j = k;
        }
    }
    free(a);
    free(ord);
    free(tmp);
    return 0;
}

/* Inverted index: for every MH, the kernels that hold it below their root,
 * in kernel order. A kernel's root comes first in its MHs (parents first),
 * so "below the root" is from its second on. How many kernels hold each MH
 * does not depend on their order: a second call (after sorting) only
 * refills. */
static int index_kernels(sme_ctx_t *x)
{
    if (!x->inv0) {
        x->inv0 = calloc((size_t)x->nmhs + 1, sizeof *x->inv0);
        if (!x->inv0)
            return -1;
        for (int k = 0; k < x->nkernels; k++)
            for (int i = 1; i < x->kernels[k].n; i++)
                x->inv0[x->kmhs[x->kernels[k].m0 + i] + 1]++;
        for (int m = 0; m < x->nmhs; m++)
            x->inv0[m + 1] += x->inv0[m];
    }
    if (!x->inv)
        x->inv = malloc(((size_t)x->inv0[x->nmhs] + 1) * sizeof *x->inv);
    int *fill = malloc(((size_t)x->nmhs + 1) * sizeof *fill);
    if (!x->inv || !fill) {
        free(fill);
        return -1;
    }
    memcpy(fill, x->inv0, (size_t)x->nmhs * sizeof *fill);
    for (int k = 0; k < x->nkernels; k++)
        for (int i = 1; i < x->kernels[k].n; i++)
            x->inv[fill[x->kmhs[x->kernels[k].m0 + i]]++] = k;
    free(fill);
    return 0;
}

/* Structural evidence, the last tie-breaker before creation order. Kernels
 * that share MHs support each other: a kernel's evidence is its score times
 * the evidence of its MHs, an MH's the sum over the kernels holding it,
 * iterated (a power iteration on the kernel-MH graph, normalised each
 * round, with widely shared MHs damped). After r rounds an MH's evidence
 * counts weighted walks of length r through connected, identically related
 * structure, so among kernels of one island it prefers those deep inside
 * it. O(rounds x kernel sizes). */
#define EVIDENCE_ROUNDS 4

static int kernel_evidence(sme_ctx_t *x, double **evidence)
{
    double *ev = malloc(((size_t)x->nmhs + 1) * sizeof *ev);
    double *kev = malloc(((size_t)x->nkernels + 1) * sizeof *kev);
    if (!ev || !kev) {
        free(ev);
        free(kev);
        return -1;
    }
    /* An MH shared by far more kernels than most (Desk<->Desk under every
     * isa) joins everything to everything; left at full weight it would
     * swamp the local structure in a few rounds, so its weight is brought
     * down to that of an MH of average sharing. */
    double *w = malloc(((size_t)x->nmhs + 1) * sizeof *w);
    if (!w) {
        free(ev);
        free(kev);
        return -1;
    }
    long total = 0, shared = 0;
    for (int m = 0; m < x->nmhs; m++) {
        int d = x->inv0[m + 1] - x->inv0[m];
        total += d;
        shared += d > 0;
    }
    double mean = shared ? (double)total / (double)shared : 1.0;
    for (int m = 0; m < x->nmhs; m++) {
        int d = x->inv0[m + 1] - x->inv0[m];
        w[m] = d > mean ? mean / d : 1.0;
        ev[m] = w[m];
    }
    for (int round = 0; round < EVIDENCE_ROUNDS; round++) {
        for (int k = 0; k < x->nkernels; k++) {
            const sme_kernel_t *K = &x->kernels[k];
            const int *km = x->kmhs + K->m0;
            double s = 0;
            for (int i = 1; i < K->n; i++) /* below the root (km[0]) */
                s += ev[km[i]];
            kev[k] = K->score * s;
        }
        if (round == EVIDENCE_ROUNDS - 1)
            break; /* the kernels' evidence is made; the MHs' would feed no further round */
        double top = 0;
        for (int m = 0; m < x->nmhs; m++) {
            double s = 0;
            for (int j = x->inv0[m]; j < x->inv0[m + 1]; j++)
                s += kev[x->inv[j]];
            ev[m] = s;
            if (s > top)
                top = s;
        }
        if (top <= 0)
            break;
        double scale = 1.0 / top;
        for (int m = 0; m < x->nmhs; m++)
            ev[m] *= scale * w[m];
    }
    free(w);
    free(ev);
    *evidence = kev;
    return 0;
}

/* Islands: kernels joined through the MHs they share, leaving out hubs
 * (Desk<->Desk under every isa), which would join everything. An island is
 * a region of mutually supporting local matches, such as one placement of
 * a grid of desks on another; a kernel in the heaviest island is the best
 * seed among equals, since growing from it can reach that whole region.
 * Union-find, O(kernel sizes). */
/* A hub is an MH held by more than 4x the mean number of kernels (over MHs
 * held by any) through which each fact it touches, on both sides, meets
 * more than HUB_CHOICES facts of the other side: it says nothing about
 * which fact goes with which. The identity pair of an object in a room and
 * its copy is held as widely (every relation of the object), but each fact
 * finds its one counterpart through it, and growth must follow it. */
#define HUB_CHOICES 2

static double hub_limit(const sme_ctx_t *x)
{
    long total = 0, shared = 0;
    for (int m = 0; m < x->nmhs; m++) {
        int d = x->inv0[m + 1] - x->inv0[m];
        total += d;
        shared += d > 0;
    }
    return shared ? 4.0 * (double)total / (double)shared : 0;
}

static int uf_find(int *parent, int r)
{
    while (parent[r] != r)
        r = parent[r] = parent[parent[r]];
    return r;
}

/* The per-kernel scratch of cdsr_sme_islands (below) given back: made for
 * every kernel by the ranking, it would be most of the merge's memory. */
static void islands_shrink(sme_ctx_t *x)
{
    free(x->isl_list);
    free(x->isl_parent);
    free(x->isl_order);
    free(x->isl_start);
    free(x->isl_wt);
    free(x->isl_wb);
    x->isl_list = x->isl_parent = x->isl_order = x->isl_start = NULL;
    x->isl_wt = x->isl_wb = NULL;
    x->isl_cap = 0;
}

/* Scratch for cdsr_sme_islands, kept in the context across calls (the merge
 * calls it several times a mapping). Per kernel asked about, by its
 * position in the list: the islands' union-find, their kernels in runs and
 * their weights; per MH, the first kernel seen to hold it (then per
 * island); per fact (either side's items), the island that last saw it and
 * its best kernel's score there. The ranking asks about every kernel, the
 * merge about the few still consistent with a mapping (a few thousand of a
 * large match's 170,000), so the per-kernel part is sized to the largest
 * list asked about since islands_shrink. */
static int islands_scratch(sme_ctx_t *x, int nact)
{
    if (!x->isl_rep) {
        size_t nf = (size_t)(x->base->nitems > x->target->nitems ? x->base->nitems : x->target->nitems) + 1;
        x->isl_rep = malloc(((size_t)x->nmhs + 1) * sizeof *x->isl_rep);
        x->isl_seen = calloc(nf, sizeof *x->isl_seen);
        x->isl_best = malloc(nf * sizeof *x->isl_best);
        x->isl_stamp = 0;
        if (!x->isl_rep || !x->isl_seen || !x->isl_best)
            return -1;
    }
    if (nact <= x->isl_cap && x->isl_list)
        return 0;
    islands_shrink(x);
    size_t n = (size_t)nact + 1;
    x->isl_list = malloc(n * sizeof *x->isl_list);
    x->isl_parent = malloc(n * sizeof *x->isl_parent);
    x->isl_order = malloc(n * sizeof *x->isl_order);
    x->isl_start = malloc((n + 1) * sizeof *x->isl_start);
    x->isl_wt = malloc(n * sizeof *x->isl_wt);
    x->isl_wb = malloc(n * sizeof *x->isl_wb);
    x->isl_cap = nact;
    if (!x->isl_list || !x->isl_parent || !x->isl_order || !x->isl_start || !x->isl_wt || !x->isl_wb) {
        x->isl_cap = 0;
        return -1;
    }
    return 0;
}

void cdsr_sme_islands_free(sme_ctx_t *x)
{
    islands_shrink(x);
    free(x->isl_rep);
    free(x->isl_seen);
    free(x->isl_best);
    x->isl_rep = NULL;
    x->isl_seen = NULL;
    x->isl_best = NULL;
}

/* A fresh mark for isl_seen; the marks restart (all cleared) before they
 * would wrap. */
static unsigned islands_mark(sme_ctx_t *x)
{
    if (x->isl_stamp == UINT_MAX) {
        size_t nf = (size_t)(x->base->nitems > x->target->nitems ? x->base->nitems : x->target->nitems) + 1;
        memset(x->isl_seen, 0, nf * sizeof *x->isl_seen);
        x->isl_stamp = 0;
    }
    return ++x->isl_stamp;
}

/* Kernels are named by their position i in the list (list[i] is the
 * kernel): the list is in ascending kernel order, so joining the later
 * root under the earlier one is the same by position as by kernel. */
int cdsr_sme_islands(sme_ctx_t *x, const int *active, int nactive, double *island)
{
    int nact = active ? nactive : x->nkernels;
    if (islands_scratch(x, nact) != 0)
        return -1;
    int *list = x->isl_list, *parent = x->isl_parent, *rep = x->isl_rep;
    double *wt = x->isl_wt, *wb = x->isl_wb, *best = x->isl_best;
    for (int i = 0; i < nact; i++) {
        list[i] = active ? active[i] : i;
        parent[i] = i;
    }
    /* kernels that share a non-hub MH below their roots join; rep[m] is
     * the first such kernel seen for MH m */
    for (int i = 0; i < nact; i++) {
        const sme_kernel_t *K = &x->kernels[list[i]];
        for (int q = 1; q < K->n; q++) /* below the root, kmhs[m0] */
            rep[x->kmhs[K->m0 + q]] = -1;
    }
    for (int i = 0; i < nact; i++) {
        const sme_kernel_t *K = &x->kernels[list[i]];
        for (int q = 1; q < K->n; q++) {
            int m = x->kmhs[K->m0 + q];
            if (x->hub[m])
                continue;
            if (rep[m] < 0) {
                rep[m] = i;
                continue;
            }
            int a = uf_find(parent, i), b = uf_find(parent, rep[m]);
            if (a != b) {
                if (a < b)
                    parent[b] = a;
                else
                    parent[a] = b;
            }
        }
    }
    /* Each island's kernels in a run of order[], in the order given (a
     * stable counting sort; rep, whose MHs are done with, numbers the
     * islands by their root): O(nact), as the merge asks about a few
     * kernels at a time. */
    int nisl = 0, *order = x->isl_order, *start = x->isl_start;
    for (int i = 0; i < nact; i++) {
        int r = parent[i] = uf_find(parent, i);
        wt[r] = wb[r] = 0;
        rep[r] = -1;
    }
    for (int i = 0; i < nact; i++) {
        int r = parent[i];
        if (rep[r] < 0) {
            rep[r] = nisl;
            start[nisl++] = 0;
        }
        start[rep[r]]++;
    }
    for (int s = 0, at = 0; s <= nisl; s++) {
        int c = s < nisl ? start[s] : 0;
        start[s] = at;
        at += c;
    }
    for (int i = 0; i < nact; i++)
        order[start[rep[parent[i]]]++] = i;
    for (int s = nisl; s > 0; s--) /* back to each run's first */
        start[s] = start[s - 1];
    start[0] = 0;
    /* An island's weight bounds what one consistent mapping can take from
     * it: each base fact and each target fact counts once (its best
     * kernel), and the smaller side is the bound. Kernels that all pair
     * different base facts with one target fact weigh one fact, not many. */
    for (int side = 0; side < 2; side++) {
        double *acc = side ? wb : wt;
        for (int s = 0; s < nisl; s++) {
            unsigned mark = islands_mark(x);
            int r = parent[order[start[s]]];
            for (int j = start[s]; j < start[s + 1]; j++) {
                int k = list[order[j]];
                const sme_mh_t *h = &x->mhs[x->kernels[k].root];
                int f = side ? h->b : h->t;
                double sc = x->kernels[k].score;
                if (x->isl_seen[f] != mark) {
                    x->isl_seen[f] = mark;
                    best[f] = sc;
                    acc[r] += sc;
                } else if (sc > best[f]) {
                    acc[r] += sc - best[f];
                    best[f] = sc;
                }
            }
        }
    }
    for (int i = 0; i < nact; i++) {
        int r = parent[i];
        island[list[i]] = wt[r] < wb[r] ? wt[r] : wb[r];
    }
    return 0;
}

static int find_islands(sme_ctx_t *x, double **island)
{
    double *w = malloc(((size_t)x->nkernels + 1) * sizeof *w);
    x->hub = calloc((size_t)x->nmhs + 1, 1);
    if (!w || !x->hub) {
        free(w);
        return -1;
    }
    double limit = hub_limit(x);
    int *bseen = calloc((size_t)x->base->nitems + 1, sizeof *bseen);
    int *tseen = calloc((size_t)x->target->nitems + 1, sizeof *tseen);
    if (!bseen || !tseen) {
        free(w);
        free(bseen);
        free(tseen);
        return -1;
    }
    for (int m = 0; m < x->nmhs; m++) {
        int d = x->inv0[m + 1] - x->inv0[m];
        if (d <= limit)
            continue;
        /* widely shared and unspecific: each fact it touches, on either
         * side, meets more than HUB_CHOICES facts of the other through it
         * (Desk <-> Desk under every isa); an entity pair of a room and its
         * copy is shared as widely, but each fact finds its one
         * counterpart through it */
        int nb = 0, nt = 0;
        for (int j = x->inv0[m]; j < x->inv0[m + 1]; j++) {
            const sme_mh_t *r = &x->mhs[x->kernels[x->inv[j]].root];
            if (bseen[r->b] != m + 1) {
                bseen[r->b] = m + 1;
                nb++;
            }
            if (tseen[r->t] != m + 1) {
                tseen[r->t] = m + 1;
                nt++;
            }
        }
        x->hub[m] = d > HUB_CHOICES * nb && d > HUB_CHOICES * nt;
    }
    free(bseen);
    free(tseen);
    if (cdsr_sme_islands(x, NULL, 0, w) != 0) {
        free(w);
        return -1;
    }
    islands_shrink(x);
    *island = w;
    return 0;
}

int cdsr_sme_rank_kernels(sme_ctx_t *x)
{
    /* each kernel's island weight and evidence, for the sort's keys alone */
    double *island = NULL, *evidence = NULL;
    bool ok = index_kernels(x) == 0 && find_islands(x, &island) == 0 && kernel_evidence(x, &evidence) == 0 &&
              sort_kernels(x, island, evidence) == 0;
    free(island);
    free(evidence);
    return ok ? index_kernels(x) : -1;
}
