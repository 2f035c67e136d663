/* Greedy merge of kernels into global mappings (after Forbus, Ferguson &
 * Gentner 1994), with changes that matter for flat, repetitive cases such
 * as grids of desks: when kernels tie on score, SME v4 takes them in an
 * arbitrary order and can lock in correspondences that leave the rest of
 * the structure unmappable (at 40 desks it maps 135 of 241 target facts).
 *  - The seed is the best kernel by score, then by base structure above
 *    it, then by structural affinity, then by the weight of its island
 *    (sme_rank.c).
 *  - A mapping grows from its seed along shared correspondences: the next
 *    kernel is one that needs only one new MH, chosen for the MH whose
 *    addition completes the most kernel score (a one-step lookahead), and
 *    only kernels joined to the mapping by a specific MH count (not one
 *    shared by nearly everything, like Desk<->Desk). Kernels whose MHs are
 *    all present join for free, unless their root pairs two different
 *    functions: that is a choice, left to rank order.
 *  - When nothing connected remains, the heaviest island still consistent
 *    with the mapping seeds its next part (a few times), then the remaining
 *    consistent kernels join in rank order, as in plain greedy merge.
 *  - Ties are broken by structure, never by names or fact order: growth
 *    takes, among equal gains, the MH whose two items are more alike in
 *    the structure around them (sme_sig.c), then by a structural
 *    fingerprint; the MH id decides only between indistinguishable ones.
 * Each mapping starts from the best kernel that no earlier mapping holds;
 * the best is the best of a fixed number of such starts (see MERGE_WORK),
 * stopping early at an upper bound on any mapping's score (score_bound).
 * Every step is O(log MHs) amortised per MH and kernel membership, so one
 * mapping costs O(MHs log MHs). */
#include <stdlib.h>
#include <string.h>

#include "sme_match.h"

enum { K_FREE = 0, K_ADDED = 1, K_DEAD = 2 };

/* How many unconnected parts of a mapping are seeded by island weight; the
 * rest follow rank order. Each costs O(kernel sizes). */
#define RESEED_BY_ISLAND 4
#define RESEED_MIN_KERNELS 16
/* The search for the best mapping grows one from each of this many seeds,
 * whatever the number of mappings asked for, so the best does not depend
 * on it: up to MERGE_STARTS_MAX on small matches (a room against another
 * room, ~1,000 MHs, where most kernels tie and 8 seeds missed better
 * mappings that the next 8 find), fewer on large ones so
 * that seeds x MHs stays within MERGE_WORK, never fewer than
 * MERGE_STARTS_MIN (the default number of mappings, which the merge has
 * always built). Each costs O(MHs log MHs). */
#define MERGE_STARTS_MAX 16
#define MERGE_STARTS_MIN 3
#define MERGE_WORK 120000L

void cdsr_sme_merge_free(sme_ctx_t *x)
{
    free(x->in_map);
    free(x->kstate);
    free(x->kused);
    free(x->bpart);
    free(x->tpart);
    free(x->kpair);
    free(x->need);
    free(x->freeq);
    free(x->mlist);
    free(x->gain);
    free(x->gained);
    free(x->heap);
    free(x->live);
    free(x->must0);
    free(x->must_k);
    free(x->isl);
    for (int i = 0; i < x->ngmaps; i++) {
        free(x->gmaps[i].mhs);
        free(x->gmaps[i].mh_score);
    }
    free(x->gmaps);
}

/* Growth order: the larger gain (rounded, see cdsr_sme_score_key), then the MH
 * of more structural affinity, then its structural fingerprint; the MH id
 * last, for determinism among the indistinguishable. */
static bool heap_before(const sme_ctx_t *x, uint64_t k1, int m1, uint64_t k2, int m2)
{
    if (k1 != k2)
        return k1 > k2;
    if (x->aff[m1] != x->aff[m2])
        return x->aff[m1] > x->aff[m2];
    if (x->shash[m1] != x->shash[m2])
        return x->shash[m1] > x->shash[m2];
    return m1 < m2;
}

/* Entries keep their gain's key (cdsr_sme_score_key), computed once. */
static int heap_push(sme_ctx_t *x, double g, int m)
{
    if (x->nheap >= x->heap_cap) {
        int cap = x->heap_cap ? x->heap_cap * 2 : 1024;
        void *h = realloc(x->heap, (size_t)cap * sizeof *x->heap);
        if (!h)
            return -1;
        x->heap = h;
        x->heap_cap = cap;
    }
    uint64_t key = cdsr_sme_score_key(g);
    int i = x->nheap++;
    while (i > 0) {
        int p = (i - 1) / 2;
        if (!heap_before(x, key, m, x->heap[p].key, x->heap[p].m))
            break;
        x->heap[i] = x->heap[p];
        i = p;
    }
    x->heap[i].g = g;
    x->heap[i].key = key;
    x->heap[i].m = m;
    return 0;
}

static void heap_pop(sme_ctx_t *x, double *g, int *m)
{
    *g = x->heap[0].g;
    *m = x->heap[0].m;
    --x->nheap;
    double lg = x->heap[x->nheap].g;
    uint64_t lk = x->heap[x->nheap].key;
    int lm = x->heap[x->nheap].m;
    int i = 0;
    for (;;) {
        int c = 2 * i + 1;
        if (c >= x->nheap)
            break;
        if (c + 1 < x->nheap && heap_before(x, x->heap[c + 1].key, x->heap[c + 1].m, x->heap[c].key, x->heap[c].m))
            c++;
        if (!heap_before(x, x->heap[c].key, x->heap[c].m, lk, lm))
            break;
        x->heap[i] = x->heap[c];
        i = c;
    }
    if (x->nheap > 0) {
        x->heap[i].g = lg;
        x->heap[i].key = lk;
        x->heap[i].m = lm;
    }
}

/* Can MH m join the mapping without breaking one-to-one? */
static bool mh_ok(const sme_ctx_t *x, int m)
{
    if (x->in_map[m])
        return true;
    const sme_mh_t *h = &x->mhs[m];
    return x->bpart[h->b] < 0 && x->tpart[h->t] < 0;
}

/* Every MH of kernel k can join: each pairs items that are paired with
 * each other already (an MH is the only one of its two items, so that is
 * the MH itself in the mapping) or with nothing yet. mh_ok's test, read off
 * the kernel's own copy of its item pairs: the scans over every kernel
 * below touch no MH. */
static inline bool kernel_ok(const sme_ctx_t *x, int k)
{
    const sme_kernel_t *K = &x->kernels[k];
    const int *p = x->kpair + 2 * (size_t)K->m0;
    for (int i = 0; i < K->n; i++) {
        int b = p[2 * i], t = p[2 * i + 1], bt = x->bpart[b];
        if (bt != t && (bt >= 0 || x->tpart[t] >= 0))
            return false;
    }
    return true;
}

/* A free kernel still consistent with the mapping; one that is not is
 * marked dead, never checked again. */
static inline bool kernel_live(sme_ctx_t *x, int k)
{
    if (x->kstate[k] != K_FREE)
        return false;
    if (!kernel_ok(x, k)) {
        x->kstate[k] = K_DEAD;
        return false;
    }
    return true;
}

static int add_kernel_to_map(sme_ctx_t *x, int k)
{
    const sme_kernel_t *K = &x->kernels[k];
    x->kstate[k] = K_ADDED;
    for (int i = 0; i < K->n; i++) {
        int m = x->kmhs[K->m0 + i];
        if (x->in_map[m])
            continue;
        x->in_map[m] = 1;
        x->bpart[x->mhs[m].b] = x->mhs[m].t;
        x->tpart[x->mhs[m].t] = x->mhs[m].b;
        x->mlist[x->nmlist++] = m;
        for (int j = x->inv0[m]; j < x->inv0[m + 1]; j++) {
            int k2 = x->inv[j];
            if (x->kstate[k2] != K_FREE)
                continue;
            int left = --x->need[k2];
            if (left == 0) {
                /* complete: it joins at once only when that decides
                 * nothing, i.e. its root pairs identical functors, whose
                 * target item its mapped arguments fix; a pair of
                 * different functions (a lone kernel below an
                 * inconsistent fact MH) would claim both items ahead of
                 * better kernels that still need them, so it waits for
                 * rank order */
                if (x->mhs[x->kernels[k2].root].type != MH_FUNCTION)
                    x->freeq[x->nfreeq++] = k2;
            } else if (left == 1) {
                /* only structure joined to the mapping by a specific
                 * correspondence leads growth; a kernel that touches it
                 * only through a widely shared MH (Desk<->Desk) would
                 * pick its missing MH at random */
                const sme_kernel_t *K2 = &x->kernels[k2];
                int missing = -1;
                bool joined = false;
                for (int q = 0; q < K2->n; q++) {
                    int e = x->kmhs[K2->m0 + q];
                    if (e == K2->root)
                        continue;
                    if (!x->in_map[e])
                        missing = e;
                    else if (!x->hub[e])
                        joined = true;
                }
                if (joined && missing >= 0) {
                    if (x->gain[missing] == 0 && K2->score > 0)
                        x->gained[x->ngained++] = missing;
                    x->gain[missing] += K2->score;
                    if (heap_push(x, x->gain[missing], missing) != 0)
                        return -1;
                }
            }
        }
    }
    return 0;
}

/* Grows the mapping along shared MHs until nothing connected can join. */
static int grow(sme_ctx_t *x)
{
    for (;;) {
        while (x->nfreeq) {
            int k = x->freeq[--x->nfreeq];
            if (!kernel_live(x, k))
                continue;
            if (add_kernel_to_map(x, k) != 0)
                return -1;
        }
        if (!x->nheap)
            return 0;
        double g;
        int e;
        heap_pop(x, &g, &e);
        if (g != x->gain[e] || x->in_map[e] || !mh_ok(x, e))
            continue;
        for (int j = x->inv0[e]; j < x->inv0[e + 1]; j++) {
            int k = x->inv[j];
            if (x->kstate[k] != K_FREE || x->need[k] != 1 || !kernel_live(x, k))
                continue;
            if (add_kernel_to_map(x, k) != 0)
                return -1;
            break;
        }
    }
}

/* Adds the seed, grows, satisfies must-map items where it can, then fills
 * in every remaining consistent kernel. Returns 1 when the mapping meets
 * every constraint, 0 when it does not, -1 on no memory. */
static int build_one(sme_ctx_t *x, int seed)
{
    memset(x->in_map, 0, (size_t)x->nmhs);
    memset(x->kstate, 0, (size_t)x->nkernels);
    /* only the gains the last mapping raised are not zero */
    for (int i = 0; i < x->ngained; i++)
        x->gain[x->gained[i]] = 0;
    x->ngained = 0;
    memset(x->bpart, 0xff, ((size_t)x->base->nitems + 1) * sizeof *x->bpart);
    memset(x->tpart, 0xff, ((size_t)x->target->nitems + 1) * sizeof *x->tpart);
    for (int k = 0; k < x->nkernels; k++)
        x->need[k] = x->kernels[k].n - 1;
    x->nmlist = x->nfreeq = x->nheap = 0;
    if (add_kernel_to_map(x, seed) != 0 || grow(x) != 0)
        return -1;
    for (int i = 0; i < x->nmust; i++) {
        if (x->bpart[x->must[i]] >= 0)
            continue;
        for (int j = x->must0[i]; j < x->must0[i + 1]; j++) {
            int k = x->must_k[j];
            if (!kernel_live(x, k))
                continue;
            if (add_kernel_to_map(x, k) != 0 || grow(x) != 0)
                return -1;
            break;
        }
    }
    /* What is left to join: the live kernels, in rank order. A kernel that
     * is not live never becomes live again, so each pass below only
     * filters the list the last one left. */
    int nlive = 0;
    for (int k = 0; k < x->nkernels; k++)
        if (kernel_live(x, k))
            x->live[nlive++] = k;
    /* Unconnected parts: the first few new seeds come from the heaviest
     * island among the kernels still consistent with the mapping (what is
     * left of a grid after one placement is another placement, not the
     * globally best-ranked leftovers); after that, rank order. */
    for (int round = 0; round < RESEED_BY_ISLAND; round++) {
        int nact = 0;
        for (int i = 0; i < nlive; i++)
            if (kernel_live(x, x->live[i]))
                x->live[nact++] = x->live[i];
        nlive = nact;
        if (nact < RESEED_MIN_KERNELS)
            break; /* too few left for islands to matter */
        if (cdsr_sme_islands(x, x->live, nact, x->isl) != 0)
            return -1;
        int seed = x->live[0];
        for (int i = 1; i < nact; i++)
            if (x->isl[x->live[i]] > x->isl[seed])
                seed = x->live[i];
        if (add_kernel_to_map(x, seed) != 0 || grow(x) != 0)
            return -1;
    }
    for (int i = 0; i < nlive; i++) {
        if (!kernel_live(x, x->live[i]))
            continue;
        if (add_kernel_to_map(x, x->live[i]) != 0 || grow(x) != 0)
            return -1;
    }
    for (int i = 0; i < x->nmust_hard; i++)
        if (x->bpart[x->must[i]] < 0)
            return 0;
    return 1;
}

/* Kernels holding each must-map base item, ascending: must_k[must0[i] ..
 * must0[i + 1]) for must[i]. One pass over the kernels, counting, then one
 * filling. */
static int index_must(sme_ctx_t *x)
{
    x->must0 = calloc((size_t)x->nmust + 2, sizeof *x->must0);
    if (!x->must0)
        return -1;
    if (x->nmust == 0)
        return 0;
    int *slot = malloc(((size_t)x->base->nitems + 1) * sizeof *slot);
    if (!slot)
        return -1;
    for (int b = 0; b < x->base->nitems; b++)
        slot[b] = -1;
    for (int i = x->nmust - 1; i >= 0; i--)
        slot[x->must[i]] = i; /* an item named twice: its first place */
    int *fill = NULL;
    for (int pass = 0; pass < 2; pass++) {
        for (int k = 0; k < x->nkernels; k++) {
            const sme_kernel_t *K = &x->kernels[k];
            for (int q = 0; q < K->n; q++) {
                int i = slot[x->mhs[x->kmhs[K->m0 + q]].b];
                if (i < 0)
                    continue;
                /* a kernel holds an item in one MH at most: one-to-one */
                if (pass)
                    x->must_k[fill[i]++] = k;
                else
                    x->must0[i + 1]++;
            }
        }
        if (pass)
            break;
        for (int i = 0; i < x->nmust; i++)
            x->must0[i + 1] += x->must0[i];
        x->must_k = malloc(((size_t)x->must0[x->nmust] + 1) * sizeof *x->must_k);
        fill = malloc(((size_t)x->nmust + 1) * sizeof *fill);
        if (!x->must_k || !fill) {
            free(fill);
            free(slot);
            return -1;
        }
        memcpy(fill, x->must0, (size_t)x->nmust * sizeof *fill);
    }
    free(fill);
    free(slot);
    return 0;
}

/* Scores the current mapping (trickle-down among its own MHs) and keeps it
 * unless an identical one is already kept. */
static int keep_mapping(sme_ctx_t *x, int seed)
{
    int n = 0;
    for (int m = 0; m < x->nmhs; m++)
        if (x->in_map[m]) {
            x->acc[m] = x->mhs[m].local;
            n++;
        }
    int *mhs = malloc(((size_t)n + 1) * sizeof *mhs);
    double *sc = malloc(((size_t)n + 1) * sizeof *sc);
    if (!mhs || !sc) {
        free(mhs);
        free(sc);
        return -1;
    }
    double total = 0;
    int j = n;
    for (int m = x->nmhs - 1; m >= 0; m--) {
        if (!x->in_map[m])
            continue;
        double s = x->acc[m];
        if (x->opt.max_score > 0 && s > x->opt.max_score)
            s = x->opt.max_score;
        total += s;
        const sme_mh_t *h = &x->mhs[m];
        for (int k = 0; k < h->nkids; k++)
            x->acc[x->kids[h->kid0 + k]] += x->opt.trickle_down * s;
        mhs[--j] = m;
        sc[j] = s;
    }
    for (int i = 0; i < x->ngmaps; i++)
        if (x->gmaps[i].n == n && memcmp(x->gmaps[i].mhs, mhs, (size_t)n * sizeof *mhs) == 0) {
            free(mhs);
            free(sc);
            return 0;
        }
    sme_gmap_t *g = &x->gmaps[x->ngmaps++];
    g->mhs = mhs;
    g->mh_score = sc;
    g->n = n;
    g->score = total;
    g->seed = seed;
    g->attempt = x->ngmaps - 1;
    return 0;
}

/* Mapping order, best first: score (rounded, see cdsr_sme_score_key), then the
 * order their seeds were tried in, which is the kernels' structural rank
 * (a mapping grown from a kernel with more base structure above it first). */
static bool gmap_before(const sme_gmap_t *p, const sme_gmap_t *q)
{
    uint64_t a = cdsr_sme_score_key(p->score), b = cdsr_sme_score_key(q->score);
    if (a != b)
        return a > b;
    return p->attempt < q->attempt;
}

/* The best mapping of the search first, then the rest, each in
 * gmap_before's order. */
static void sort_gmaps(sme_ctx_t *x)
{
    for (int i = 1; i < x->ngmaps; i++) {
        sme_gmap_t g = x->gmaps[i];
        int j = i;
        while (j > 0 && gmap_before(&g, &x->gmaps[j - 1])) {
            x->gmaps[j] = x->gmaps[j - 1];
            j--;
        }
        x->gmaps[j] = g;
    }
    int first = 0;
    while (first < x->ngmaps && !x->gmaps[first].searched)
        first++;
    if (first < x->ngmaps) {
        sme_gmap_t g = x->gmaps[first];
        memmove(x->gmaps + 1, x->gmaps, (size_t)first * sizeof g);
        x->gmaps[0] = g;
    }
}

/* An upper bound on any mapping's score, from one side: every item is in
 * at most one MH of a mapping, whose local score is at most the best of
 * that item's MHs and whose trickle-down comes from MHs of the item's
 * parents, each bounded the same way (items come after their arguments,
 * so one pass from the last item down). */
static double side_bound(const sme_ctx_t *x, const cdsr_sme_case_t *c, bool base)
{
    double *best = malloc(((size_t)c->nitems + 1) * sizeof *best), *acc = calloc((size_t)c->nitems + 1, sizeof *acc);
    uint8_t *has = calloc((size_t)c->nitems + 1, 1);
    double total = -1;
    if (!best || !acc || !has)
        goto out;
    for (int i = 0; i < c->nitems; i++)
        best[i] = 0;
    for (int m = 0; m < x->nmhs; m++) {
        int i = base ? x->mhs[m].b : x->mhs[m].t;
        has[i] = 1;
        if (x->mhs[m].local > best[i])
            best[i] = x->mhs[m].local;
    }
    total = 0;
    for (int i = c->nitems - 1; i >= 0; i--) {
        if (!has[i])
            continue;
        double s = best[i] + acc[i];
        if (x->opt.max_score > 0 && s > x->opt.max_score)
            s = x->opt.max_score;
        total += s;
        const sme_item_t *it = &c->items[i];
        if (it->type == ITEM_EXPR)
            for (int a = 0; a < it->nargs; a++)
                acc[c->args[it->args + a]] += x->opt.trickle_down * s;
    }
out:
    free(best);
    free(acc);
    free(has);
    return total;
}

static double score_bound(const sme_ctx_t *x)
{
    double b = side_bound(x, x->base, true), t = side_bound(x, x->target, false);
    if (b < 0 || t < 0)
        return 1e300; /* no memory for the bound: never stop early */
    return b < t ? b : t;
}

int cdsr_sme_merge(sme_ctx_t *x, cdsr_sme_result_t **out, char *err)
{
    size_t nm = (size_t)x->nmhs + 1, nk = (size_t)x->nkernels + 1;
    long fit = MERGE_WORK / (x->nmhs + 1);
    int starts = fit > MERGE_STARTS_MAX ? MERGE_STARTS_MAX : fit < MERGE_STARTS_MIN ? MERGE_STARTS_MIN : (int)fit;
    int plain = x->opt.max_mappings > starts ? x->opt.max_mappings : starts;
    int attempts = plain * (x->nmust ? 2 : 1);
    x->in_map = malloc(nm);
    x->kstate = malloc(nk);
    x->kused = calloc(nk, 1);
    x->bpart = malloc(((size_t)x->base->nitems + 1) * sizeof *x->bpart);
    x->tpart = malloc(((size_t)x->target->nitems + 1) * sizeof *x->tpart);
    x->need = malloc(nk * sizeof *x->need);
    x->kpair = malloc((2 * (size_t)x->nkmhs + 1) * sizeof *x->kpair);
    for (int i = 0; x->kpair && i < x->nkmhs; i++) {
        x->kpair[2 * i] = x->mhs[x->kmhs[i]].b;
        x->kpair[2 * i + 1] = x->mhs[x->kmhs[i]].t;
    }
    x->freeq = malloc(nk * sizeof *x->freeq);
    x->mlist = malloc(nm * sizeof *x->mlist);
    x->gain = calloc(nm, sizeof *x->gain);
    x->gained = malloc(nm * sizeof *x->gained);
    x->ngained = 0;
    x->gmaps = calloc((size_t)attempts + 1, sizeof *x->gmaps);
    x->live = malloc(nk * sizeof *x->live);
    x->isl = malloc(nk * sizeof *x->isl);
    if (!x->in_map || !x->kstate || !x->kused || !x->bpart || !x->tpart || !x->kpair || !x->need || !x->freeq || !x->mlist ||
        !x->gain || !x->gained || !x->gmaps || !x->live || !x->isl || index_must(x) != 0)
        return cdsr_sme_errf(err, CDSR_SME_ENOMEM, "match: out of memory");
    /* Seeds: the best kernels not yet in an earlier mapping; with must-map
     * items, also the best unused kernels that hold them. The search tries
     * `starts` seeds of each kind, fewer once a mapping reaches the
     * bound (none can score more); the attempts after it only make the
     * further mappings asked for, so the best does not depend on how many
     * are asked for. */
    uint64_t bound = cdsr_sme_score_key(score_bound(x));
    bool reached = false;
    for (int a = 0; a < attempts; a++) {
        bool by_must = a >= plain;
        int idx = by_must ? a - plain : a;
        bool search = idx < starts && !reached;
        if (!search && x->ngmaps >= x->opt.max_mappings) {
            if (by_must)
                break;
            a = plain - 1;
            continue;
        }
        int seed = -1;
        if (by_must) {
            for (int i = 0; i < x->nmust; i++)
                for (int j = x->must0[i]; j < x->must0[i + 1]; j++) {
                    int k = x->must_k[j];
                    if (seed >= 0 && k >= seed)
                        break;
                    if (!x->kused[k]) {
                        seed = k;
                        break;
                    }
                }
        } else {
            for (int k = 0; k < x->nkernels && seed < 0; k++)
                if (!x->kused[k])
                    seed = k;
        }
        if (seed < 0) {
            if (by_must)
                break;
            a = plain - 1; /* no more plain seeds: go on with must-map seeds */
            continue;
        }
        int ok = build_one(x, seed);
        if (ok < 0)
            return cdsr_sme_errf(err, CDSR_SME_ENOMEM, "match: out of memory");
        for (int k = 0; k < x->nkernels; k++)
            if (x->kstate[k] == K_ADDED)
                x->kused[k] = 1;
        int before = x->ngmaps;
        if (ok && keep_mapping(x, seed) != 0)
            return cdsr_sme_errf(err, CDSR_SME_ENOMEM, "match: out of memory");
        if (x->ngmaps > before) {
            x->gmaps[before].searched = search;
            if (cdsr_sme_score_key(x->gmaps[before].score) >= bound)
                reached = true;
        }
    }
    sort_gmaps(x);
    return cdsr_sme_build_result(x, out, err);
}
