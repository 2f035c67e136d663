#include "transfer_internal.h"

#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "anchor_derived.h"
#include "fact.h"
#include "orient.h"
#include "orient_skeleton.h"
#include "retrieve.h"
#include "services/sme/engine/sme.h"
#include "transfer_cache.h"

/* The region as taught, in its base (segs: working storage): 0, or -1
 * when its anchors or polygon cannot be made. */
static int taught_polygon(const cdsr_library_entry_t *base, const cdsr_library_region_t *region,
                          cdsr_transfer_segment_t *segs, cdsr_polygon_t *p)
{
    for (int s = 0; s < region->nsegments; s++)
        for (int k = 0; k < 2; k++) {
            const char *x = k ? region->seg[s].to : region->seg[s].from;
            char fn[CDSR_FACT_ARG_MAX], ent[CDSR_FACT_ARG_MAX];
            cdsr_vec2_t at;
            if (cdsr_fact_anchor(x, fn, ent, sizeof fn) != 0 ||
                cdsr_anchor_derived_lookup(base->room, ent, fn, &at) != 0)
                return -1;
            snprintf(k ? segs[s].to : segs[s].from, CDSR_TRANSFER_EXPR_MAX, "%s", x);
            if (k)
                segs[s].b = at;
            else
                segs[s].a = at;
        }
    char why[256];
    if (cdsr_transfer_chain(segs, region->nsegments, p, why, sizeof why) != 0 || cdsr_transfer_make_simple(p) < 0)
        return -1;
    return 0;
}

/* Whether a guessed answer (a fallback's carried points, or an anchor on
 * a stand-in of the same kind) holds what the taught region does not
 * (cdsr_transfer_foreign_content): 1 (noted), 0 not or unknown. */
static int foreign(const cdsr_transfer_plan_t *p, const cdsr_case_t *target, const cdsr_transfer_options_t *opt,
                   cdsr_transfer_result_t *r)
{
    char why[256] = "";
    int bad = p->taught_ok && cdsr_transfer_foreign_content(p->base->room, &p->taught, target, &r->polygon,
                                                            opt->kinds, why, sizeof why);
    if (bad)
        cdsr_transfer_note(r, "base %s: %s; ", p->base->name, why);
    return bad;
}

/* Only the identity when the options say so (tprof NULL) or the base has
 * no directional facts, else the opt->orient_tries best by skeleton score
 * (orient_skeleton.h; when skeleton is not NULL, only those near the best
 * one's) and then by pre-score (orient.h). r is the base's result,
 * variant 0's. */
void cdsr_transfer_plan_base(cdsr_transfer_plan_t *p, const cdsr_library_entry_t *base,
                             const cdsr_library_region_t *region, const cdsr_orient_profile_t *tprof,
                             const double *skeleton, cdsr_transfer_cache_t *cache, long generation,
                             const cdsr_transfer_options_t *opt, cdsr_transfer_result_t *r)
{
    p->base = base;
    p->region = region;
    p->early = -1;
    p->trials = NULL;
    p->ntry = 1;
    p->order[0] = 0;
    p->relevance = 0;
    p->started = false;
    p->cache = cache;
    p->generation = generation;
    /* ~18 KB of segments: on the heap, not on a matching thread's stack */
    cdsr_transfer_segment_t *segs = malloc(CDSR_TRANSFER_MAX_SEGMENTS * sizeof *segs);
    p->taught_ok = segs && taught_polygon(base, region, segs, &p->taught) == 0;
    free(segs);
    p->content = p->taught_ok ? cdsr_transfer_content_new(base->room) : NULL;
    p->taught_share = 0;
    cdsr_polygon_t clipped;
    double room_area = cdsr_polygon_area(&base->room->room_polygon);
    if (p->taught_ok && cdsr_library_region_drawn(region) && base->room->room_polygon.n >= 3 && room_area > 0 &&
        cdsr_transfer_clip(&p->taught, &base->room->room_polygon, &clipped) >= 1)
        p->taught_share = cdsr_polygon_area(&clipped) / room_area;
    if (tprof && cdsr_orient_case_has_directions(base->room)) {
        double pre[CDSR_ORIENT_NVARIANTS];
        int ntry = opt->orient_tries < 1                       ? 1
                   : opt->orient_tries > CDSR_ORIENT_NVARIANTS ? CDSR_ORIENT_NVARIANTS
                                                               : opt->orient_tries;
        /* The base's profile as MAC's index keeps it (retrieve.h), made
         * once per library entry; else one of its own. */
        const cdsr_orient_profile_t *bprof =
            cache ? cdsr_retrieve_index_profile(cdsr_transfer_cache_index(cache), base) : NULL;
        cdsr_orient_profile_t *own = bprof ? NULL : cdsr_orient_profile_new(base->room);
        if (own)
            bprof = own;
        p->trials = malloc((size_t)ntry * sizeof *p->trials);
        if (!p->trials || !bprof) {
            free(p->trials);
            p->trials = NULL;
            cdsr_orient_profile_free(own);
            cdsr_transfer_note(r, "base %s: out of memory; ", base->name);
            p->early = CDSR_TRANSFER_INTERNAL_ERROR;
            p->ntry = 0;
            return;
        }
        cdsr_orient_rank(bprof, tprof, pre, p->order);
        if (skeleton) {
            cdsr_skeleton_order(skeleton, p->order);
            ntry = cdsr_skeleton_near(skeleton, p->order, ntry, opt->orient_near);
        }
        double mass = fmax(cdsr_orient_profile_mass(bprof), cdsr_orient_profile_mass(tprof));
        p->relevance = mass > 0 ? pre[p->order[0]] / mass : 0;
        cdsr_orient_profile_free(own);
        p->ntry = ntry;
    }
    for (int i = 0; i < p->ntry; i++) {
        cdsr_transfer_variant_case_fetch(cache, generation, base, p->order[i], opt, &p->cases[i]);
        p->into[i] = i == 0 ? r : &p->trials[i];
        if (i > 0)
            cdsr_transfer_result_init(&p->trials[i], region->type);
    }
}

void cdsr_transfer_plan_free(cdsr_transfer_plan_t *p)
{
    for (int i = 0; i < p->ntry; i++) {
        if (p->cases[i].owned)
            cdsr_sme_case_free((cdsr_sme_case_t *)p->cases[i].c);
        cdsr_sme_result_free(p->cases[i].made);
        p->cases[i].made = NULL;
    }
    p->ntry = 0;
    free(p->trials);
    p->trials = NULL;
    cdsr_transfer_content_free(p->content);
    p->content = NULL;
}

static void run_variant(cdsr_transfer_plan_t *p, int i, const cdsr_case_t *target, const cdsr_sme_case_t *starget,
                        const cdsr_transfer_content_t *tcontent, const cdsr_transfer_options_t *opt)
{
    cdsr_transfer_result_t *into = p->into[i];
    int s = cdsr_transfer_variant_run(p->base, p->region, p->order[i], target, starget, &p->cases[i], opt, into);
    /* A guess is trusted as far as what it covers agrees with what was
     * taught: one that drags the region over foreign things (flat-ell's
     * wardrobe standing in for a bookshelf, the Office stretched across
     * the bedroom) loses to every answer that is not such a guess, and
     * still answers when nothing else does. */
    if (s == CDSR_TRANSFER_OK && (into->ncarried > 0 || into->nascended > 0))
        into->foreign_guess = foreign(p, target, opt, into);
    /* how far what it holds differs from the region as taught (0 when that
     * cannot be made or out of memory) */
    if (s == CDSR_TRANSFER_OK)
        into->content = cdsr_transfer_content_compare(p->content, &p->taught, tcontent, &into->polygon);
    /* How large people drew it in the base, scaled by how much larger this
     * room is: a guess at the size that a wrong correspondence, which
     * stretches or squeezes the carried polygon, does not distort. */
    if (s == CDSR_TRANSFER_OK && into->drawn && p->taught_share > 0)
        into->drawn_area = p->taught_share * cdsr_polygon_area(&target->room_polygon);
    p->st[i] = s;
}

/* The base's status, also in r->status, and its best variant in r
 * (cdsr_transfer_plan_base's): the best SME score discounted by content
 * wins, ties to the one planned first, and a variant that is not a foreign
 * guess beats every one that is. Only the first tried variant's failures are noted:
 * a turned base failing is expected. Frees the plan. */
int cdsr_transfer_plan_finish(cdsr_transfer_plan_t *p, const cdsr_transfer_options_t *opt, cdsr_transfer_result_t *r)
{
    int status = p->early >= 0 ? p->early : CDSR_TRANSFER_NO_MAPPING, mappings = 0;
    bool have = false;
    double best_val = 0;
    for (int i = 0; i < p->ntry; i++) {
        cdsr_transfer_result_t *t = p->into[i];
        int s = p->st[i];
        mappings += t->mappings_tried;
        if (i == 0)
            status = s;
        if (s != CDSR_TRANSFER_OK)
            continue;
        /* A turned base can match as well as the right one while putting the
         * region where the taught one's content is not: the content check
         * (run_variant) discounts its score (orient_content_weight). */
        double val = t->score * exp(-opt->orient_content_weight * t->content);
        bool better = !have || (r->foreign_guess && !t->foreign_guess) ||
                      (r->foreign_guess == t->foreign_guess && val > best_val);
        if (better) {
            if (t != r)
                *r = *t;
            have = true;
            best_val = val;
            status = CDSR_TRANSFER_OK;
        }
    }
    if (p->early < 0)
        r->mappings_tried = mappings;
    /* The choice rule reads the trial's status: a failed base is never a
     * candidate (cdsr_transfer_result_init's OK is only a starting value). */
    r->status = status;
    /* The matches made: the room's other region types read theirs off them;
     * and the cases made, which every later query about this base reads. */
    for (int i = 0; i < p->ntry; i++) {
        if (p->cases[i].made && cdsr_transfer_keep_match(p->cache, p->generation, opt->target_key, p->base->name,
                                                         p->order[i], opt, p->cases[i].made))
            p->cases[i].made = NULL;
        if (p->cases[i].owned && cdsr_transfer_offer_base(p->cache, p->generation, p->base, p->order[i],
                                                          (cdsr_sme_case_t *)p->cases[i].c))
            p->cases[i].owned = false;
    }
    cdsr_transfer_plan_free(p);
    return status;
}

/* The plans' variants, shared by the threads: each claims the next, the
 * plans taken in order[] (most relevant first, so that a budget spends
 * itself on the likeliest bases). A base's first variant is not started
 * once the budget has run out (after the first base); a started plan is
 * marked. */
typedef struct {
    cdsr_transfer_plan_t *plans;
    const int *order;
    int nplans;
    const cdsr_case_t *target;
    const cdsr_sme_case_t *starget;
    const cdsr_transfer_content_t *tcontent; /* the target's objects, read once */
    const cdsr_transfer_options_t *opt;
    int64_t t0;
    int p, slot;
    bool stopped;
    pthread_mutex_t lock;
} queue_t;

static bool claim(queue_t *q, int *pi, int *slot)
{
    bool got = false;
    pthread_mutex_lock(&q->lock);
    while (!got && !q->stopped && q->p < q->nplans) {
        cdsr_transfer_plan_t *pl = &q->plans[q->order[q->p]];
        if (q->slot == 0 && !pl->started) {
            if (q->opt->budget_us > 0 && q->p > 0 && cdsr_transfer_now_us() - q->t0 >= q->opt->budget_us) {
                q->stopped = true;
                break;
            }
            pl->started = true;
        }
        if (q->slot < pl->ntry) {
            *pi = q->order[q->p];
            *slot = q->slot++;
            got = true;
        }
        if (q->slot >= pl->ntry) {
            q->p++;
            q->slot = 0;
        }
    }
    pthread_mutex_unlock(&q->lock);
    return got;
}

static void *queue_worker(void *arg)
{
    queue_t *q = arg;
    int p, i;
    while (claim(q, &p, &i))
        run_variant(&q->plans[p], i, q->target, q->starget, q->tcontent, q->opt);
    return NULL;
}

#define TRANSFER_THREADS 2

/* Runs the plans' variants on TRANSFER_THREADS threads (fewer when one
 * cannot start), the plans in order[] (a permutation of 0..nplans-1);
 * each started one is marked started. *timed_out when the budget stopped
 * the rest. */
void cdsr_transfer_plans_run(cdsr_transfer_plan_t *plans, const int *order, int nplans, const cdsr_case_t *target,
                             const cdsr_sme_case_t *starget, const cdsr_transfer_options_t *opt, int64_t t0,
                             bool *timed_out)
{
    cdsr_transfer_content_t *tcontent = cdsr_transfer_content_new(target);
    queue_t q = {.plans = plans, .order = order, .nplans = nplans, .target = target,
                 .starget = starget, .tcontent = tcontent, .opt = opt, .t0 = t0};
    int ntasks = 0;
    for (int i = 0; i < nplans; i++)
        ntasks += plans[i].ntry;
    pthread_mutex_init(&q.lock, NULL);
    pthread_t th[TRANSFER_THREADS - 1];
    int nth = 0;
    for (int k = 0; k < TRANSFER_THREADS - 1 && k + 1 < ntasks; k++)
        if (pthread_create(&th[nth], NULL, queue_worker, &q) == 0)
            nth++;
    queue_worker(&q);
    for (int k = 0; k < nth; k++)
        pthread_join(th[k], NULL);
    pthread_mutex_destroy(&q.lock);
    cdsr_transfer_content_free(tcontent);
    *timed_out = q.stopped;
}

/* The bases' skeleton scores, shared by the threads: each claims the
 * next base. */
typedef struct {
    const cdsr_library_entry_t *const *bases;
    int n, next;
    const cdsr_sme_case_t *tskel;
    bool use_strengths;
    double (*score)[CDSR_ORIENT_NVARIANTS];
    pthread_mutex_t lock;
} skeleton_queue_t;

static void *skeleton_worker(void *arg)
{
    skeleton_queue_t *q = arg;
    for (;;) {
        pthread_mutex_lock(&q->lock);
        int i = q->next < q->n ? q->next++ : -1;
        pthread_mutex_unlock(&q->lock);
        if (i < 0)
            return NULL;
        /* out of memory: all 0, and the pre-score's order stands */
        cdsr_skeleton_scores(q->bases[i]->room, q->tskel, q->use_strengths, q->score[i]);
    }
}

void cdsr_transfer_skeleton_scores(const cdsr_library_entry_t *const *bases, int n,
                                   const cdsr_sme_case_t *target_skeleton, const cdsr_transfer_options_t *opt,
                                   double (*score)[CDSR_ORIENT_NVARIANTS])
{
    skeleton_queue_t q = {.bases = bases, .n = n, .tskel = target_skeleton, .use_strengths = opt->use_strengths,
                          .score = score};
    pthread_mutex_init(&q.lock, NULL);
    pthread_t th;
    bool two = n > 1 && pthread_create(&th, NULL, skeleton_worker, &q) == 0;
    skeleton_worker(&q);
    if (two)
        pthread_join(th, NULL);
    pthread_mutex_destroy(&q.lock);
}

/* A base (cdsr_transfer_plan_base, cdsr_transfer_plan_finish): its
 * variants on two threads. tprof: the target's profile (NULL without
 * orientations); tskel: the target's skeleton (NULL: pre-score only). */
int cdsr_transfer_base_run(const cdsr_library_entry_t *base, const cdsr_library_region_t *region,
                           const cdsr_case_t *target, const cdsr_orient_profile_t *tprof,
                           const cdsr_sme_case_t *tskel, const cdsr_sme_case_t *starget, cdsr_transfer_cache_t *cache, long generation,
                           const cdsr_transfer_options_t *opt, cdsr_transfer_result_t *r)
{
    cdsr_transfer_plan_t p;
    /* Room for every variant's case, so none fetched is dropped by a full
     * cache before it is used. */
    cdsr_transfer_cache_reserve(cache, generation, CDSR_ORIENT_NVARIANTS);
    double skeleton[CDSR_ORIENT_NVARIANTS];
    if (tprof && tskel)
        cdsr_skeleton_scores(base->room, tskel, opt->use_strengths, skeleton);
    cdsr_transfer_plan_base(&p, base, region, tprof, tprof && tskel ? skeleton : NULL, cache, generation, opt, r);
    cdsr_transfer_options_t o = *opt;
    o.budget_us = 0;
    bool timed_out;
    const int only[1] = {0};
    cdsr_transfer_plans_run(&p, only, 1, target, starget, &o, 0, &timed_out);
    return cdsr_transfer_plan_finish(&p, opt, r);
}
