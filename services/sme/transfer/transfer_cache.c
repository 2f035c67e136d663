#include "transfer_cache.h"

#include "orient.h"
#include "retrieve.h"
#include "transfer_internal.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define CACHE_BASES 2048 /* rooms x 8 orientations */
#define CACHE_TARGETS 1 /* the current room's */

typedef struct {
    char entry[CDSR_LIBRARY_NAME_MAX];
    int variant;
    cdsr_sme_case_t *c;
} slot_t;

#define CACHE_RESULTS 256
#define CACHE_MATCHES 256 /* one room's bases x orientations: the k retrieved per type, up to 4 each */

/* A base's match against the target of the cache's match_key and
 * match_generation. */
typedef struct {
    char entry[CDSR_LIBRARY_NAME_MAX];
    int variant;
    bool use_strengths, type_guard;
    int max_mappings;
    const cdsr_world_types_t *kinds;
    cdsr_sme_result_t *res;
} match_t;
#define CACHE_SKELETONS 1024 /* the bases of sixteen queries of a thousand-room library's k */

/* A base's skeleton scores against one target (orient_skeleton.h). */
typedef struct {
    long generation;
    int64_t key;
    char entry[CDSR_LIBRARY_NAME_MAX];
    bool use_strengths;
    double score[CDSR_ORIENT_NVARIANTS];
} skeleton_t;

typedef struct {
    long generation;
    int64_t key;
    char type[CDSR_LIBRARY_NAME_MAX], base[CDSR_LIBRARY_NAME_MAX], exclude[CDSR_LIBRARY_NAME_MAX];
    cdsr_transfer_options_t opt; /* cache, target_key, budget_us and exclude_base cleared */
    void *r;                     /* the answer packed (cdsr_transfer_result_pack): a ring of
                                    whole results held 4 MB once full */
} answer_t;

struct cdsr_transfer_cache {
    int nanswers, next_answer;
    answer_t answers[CACHE_RESULTS];
    int nskeletons, next_skeleton;
    skeleton_t skeletons[CACHE_SKELETONS];
    long generation;
    int nbases;
    size_t base_bytes;   /* kept in all */
    size_t base_budget;
    bool base_refused;   /* a base case did not fit since the last reserve */
    slot_t bases[CACHE_BASES];
    int64_t target_key;
    cdsr_retrieve_index_t *index; /* made at the first ranking */
    int ntargets;
    slot_t targets[CACHE_TARGETS];
    int target_kinds; /* the kept target's kind facts (cdsr_transfer_count_kind_facts) */
    int64_t match_key;    /* the matches kept are of this key and generation */
    long match_generation;
    long matches_made;
    int nmatches;
    match_t matches[CACHE_MATCHES];
};

/* The base cases kept. Every room, type and orientation the dataset's 110
 * instances try came to about 550 cases and 30 MB while each region type
 * had a case of its own (one now serves all of a base's types). With the library of a
 * thousand rooms, keeping every case (which a later query, about another
 * room, seldom asks for again) put cdsr-sme's peak at 273 MB, this budget
 * at 205 MB (cdsr-bench-first, 2026-12-24). Past the budget a case is built for its
 * match and freed after. Since a base's case serves all its region types,
 * 8 MB hold what the dataset's queries reuse: cdsr-bench-transfer
 * --targets build/eval/cases-pipeline took the same CPU with 8 MB as with
 * 24 (4.0-4.5 s, three runs interleaved, 2026-12-25), 3-5% more with 4 MB
 * and 35% more with none; with the 1,000-room library, cdsr-sme held 6 MB
 * less between bursts of requests (sme_idle_rss_mb_1000 58.9 -> 52.4 MB). */
cdsr_transfer_cache_t *cdsr_transfer_cache_new(void)
{
    cdsr_transfer_cache_t *c = calloc(1, sizeof *c);
    if (c)
        c->base_budget = CDSR_TRANSFER_CACHE_BASE_BYTES;
    return c;
}

void cdsr_transfer_cache_set_base_budget(cdsr_transfer_cache_t *c, size_t bytes)
{
    c->base_budget = bytes;
    c->base_refused = true; /* the next reserve makes the kept cases fit */
}

size_t cdsr_transfer_cache_base_bytes(const cdsr_transfer_cache_t *c) { return c->base_bytes; }

static void drop(slot_t *s, int *n)
{
    for (int i = 0; i < *n; i++)
        cdsr_sme_case_free(s[i].c);
    *n = 0;
}

static void drop_matches(cdsr_transfer_cache_t *c)
{
    for (int i = 0; i < c->nmatches; i++)
        cdsr_sme_result_free(c->matches[i].res);
    c->nmatches = 0;
}

static void drop_bases(cdsr_transfer_cache_t *c)
{
    drop(c->bases, &c->nbases);
    c->base_bytes = 0;
    c->base_refused = false;
}

void cdsr_transfer_cache_free(cdsr_transfer_cache_t *c)
{
    if (!c)
        return;
    drop_bases(c);
    drop(c->targets, &c->ntargets);
    drop_matches(c);
    for (int i = 0; i < c->nanswers; i++)
        free(c->answers[i].r);
    cdsr_retrieve_index_free(c->index);
    free(c);
}

static int build_base(const cdsr_library_entry_t *e, int variant, const cdsr_world_types_t *kinds,
                      cdsr_sme_case_t **out, char *err)
{
    cdsr_case_t bc;
    if (cdsr_library_entry_case(e, NULL, &bc) != 0 || cdsr_orient_case(variant, &bc) != 0 ||
        cdsr_transfer_add_kind_facts(kinds, e->regions, e->nregions, &bc) != 0) {
        cdsr_case_clear(&bc);
        snprintf(err, CDSR_SME_ERROR_MAX, "the base exceeds the case bounds");
        return CDSR_SME_ELIMIT;
    }
    int rc = cdsr_sme_case_from_case(&bc, e->name, NULL, out, err);
    cdsr_case_clear(&bc);
    return rc;
}

/* Keeps c in the table when there is room; a full table is emptied first
 * (it only fills with more rooms x orientations than a library has). */
static void keep(slot_t *tab, int *n, int max, const char *entry, int variant, cdsr_sme_case_t *c)
{
    if (*n >= max)
        drop(tab, n);
    snprintf(tab[*n].entry, sizeof tab[*n].entry, "%s", entry);
    tab[*n].variant = variant;
    tab[*n].c = c;
    (*n)++;
}

/* Between a reserve and the use of the cases fetched after it nothing is
 * dropped: a case that does not fit is the caller's (owned). So reserve
 * makes room: when n more slots would not fit, or the budget refused a
 * case since the last reserve, every kept case goes (a simple rule; which
 * bases the next query asks for is not known here). */
bool cdsr_transfer_cache_reserve(cdsr_transfer_cache_t *cache, long generation, int n)
{
    if (!cache)
        return true;
    if (cache->generation != generation) {
        drop_bases(cache);
        cache->generation = generation;
    }
    if (cache->nbases + n > CACHE_BASES || cache->base_refused)
        drop_bases(cache);
    return n <= CACHE_BASES;
}

const cdsr_sme_case_t *cdsr_transfer_cached_base(cdsr_transfer_cache_t *cache, long generation,
                                                 const cdsr_library_entry_t *e, int variant)
{
    if (!cache)
        return NULL;
    if (cache->generation != generation) {
        drop_bases(cache);
        cache->generation = generation;
    }
    for (int i = 0; i < cache->nbases; i++)
        if (strcmp(cache->bases[i].entry, e->name) == 0 && cache->bases[i].variant == variant)
            return cache->bases[i].c;
    return NULL;
}

int cdsr_transfer_make_base(const cdsr_library_entry_t *e, int variant, const cdsr_world_types_t *kinds,
                            cdsr_sme_case_t **out, char *err)
{
    int rc = build_base(e, variant, kinds, out, err);
    if (rc == 0)
        cdsr_sme_case_compact(*out);
    return rc;
}

bool cdsr_transfer_offer_base(cdsr_transfer_cache_t *cache, long generation, const cdsr_library_entry_t *e,
                              int variant, cdsr_sme_case_t *c)
{
    if (!cache || cache->generation != generation)
        return false;
    size_t bytes = cdsr_sme_case_bytes(c);
    if (cache->nbases < CACHE_BASES && cache->base_bytes + bytes <= cache->base_budget) {
        keep(cache->bases, &cache->nbases, CACHE_BASES, e->name, variant, c);
        cache->base_bytes += bytes;
        return true;
    }
    cache->base_refused = true;
    return false;
}

int cdsr_transfer_target_case(cdsr_transfer_cache_t *cache, int64_t key, const cdsr_case_t *target,
                              const cdsr_world_types_t *kinds, const cdsr_sme_case_t **out, bool *owned, char *err)
{
    bool use = cache && key != 0;
    if (use) {
        if (cache->target_key != key) {
            drop(cache->targets, &cache->ntargets);
            cache->target_key = key;
        }
        if (cache->ntargets > 0) {
            *out = cache->targets[0].c;
            *owned = false;
            return 0;
        }
    }
    cdsr_sme_case_t *c = NULL;
    int rc = cdsr_transfer_make_target(target, kinds, &c, err);
    if (rc != 0)
        return rc;
    *out = c;
    *owned = !use;
    if (use) {
        keep(cache->targets, &cache->ntargets, CACHE_TARGETS, "", 0, c);
        cache->target_kinds = cdsr_transfer_count_kind_facts(kinds, NULL, 0, target);
    }
    return 0;
}

int cdsr_transfer_target_kind_facts(const cdsr_transfer_cache_t *cache, int64_t key, const cdsr_case_t *target,
                                    const cdsr_world_types_t *kinds)
{
    if (cache && key != 0 && cache->target_key == key && cache->ntargets > 0)
        return cache->target_kinds;
    return cdsr_transfer_count_kind_facts(kinds, NULL, 0, target);
}

static match_t *find_match(cdsr_transfer_cache_t *c, const char *entry, int variant, const cdsr_transfer_options_t *opt)
{
    for (int i = 0; i < c->nmatches; i++) {
        match_t *m = &c->matches[i];
        if (m->variant == variant && m->use_strengths == opt->use_strengths &&
            m->type_guard == opt->type_guard && m->max_mappings == opt->max_mappings && m->kinds == opt->kinds &&
            strcmp(m->entry, entry) == 0)
            return m;
    }
    return NULL;
}

long cdsr_transfer_cache_matches_made(const cdsr_transfer_cache_t *cache) { return cache->matches_made; }

const cdsr_sme_result_t *cdsr_transfer_cached_match(cdsr_transfer_cache_t *cache, long generation, int64_t key,
                                                    const char *entry, int variant,
                                                    const cdsr_transfer_options_t *opt)
{
    if (!cache || key == 0)
        return NULL;
    if (cache->match_key != key || cache->match_generation != generation) {
        drop_matches(cache);
        cache->match_key = key;
        cache->match_generation = generation;
    }
    const match_t *m = find_match(cache, entry, variant, opt);
    return m ? m->res : NULL;
}

bool cdsr_transfer_keep_match(cdsr_transfer_cache_t *cache, long generation, int64_t key, const char *entry,
                              int variant, const cdsr_transfer_options_t *opt, cdsr_sme_result_t *res)
{
    if (cache)
        cache->matches_made++;
    if (!cache || key == 0 || key != cache->match_key || generation != cache->match_generation ||
        cache->nmatches >= CACHE_MATCHES ||
        strlen(entry) >= CDSR_LIBRARY_NAME_MAX || find_match(cache, entry, variant, opt))
        return false;
    match_t *m = &cache->matches[cache->nmatches++];
    snprintf(m->entry, sizeof m->entry, "%s", entry);
    m->variant = variant;
    m->use_strengths = opt->use_strengths;
    m->type_guard = opt->type_guard;
    m->max_mappings = opt->max_mappings;
    m->kinds = opt->kinds;
    m->res = res;
    return true;
}

/* The options as a cache key: what does not change an answer cleared. */
static void key_options(const cdsr_transfer_options_t *opt, cdsr_transfer_options_t *k)
{
    memset(k, 0, sizeof *k);
    k->choice = opt->choice;
    k->max_mappings = opt->max_mappings;
    k->use_strengths = opt->use_strengths;
    k->type_guard = opt->type_guard;
    k->orientations = opt->orientations;
    k->orient_tries = opt->orient_tries;
    k->orient_skeleton = opt->orient_skeleton;
    k->orient_near = opt->orient_near;
    k->retrieve_k = opt->retrieve_k;
    k->score_norm = opt->score_norm;
    k->consensus_power = opt->consensus_power;
    k->consensus_own = opt->consensus_own;
    k->content_weight = opt->content_weight;
    k->orient_content_weight = opt->orient_content_weight;
    k->kinds = opt->kinds;
    k->kind_cost = opt->kind_cost;
    k->fallbacks = opt->fallbacks;
    k->fallback_cost = opt->fallback_cost;
}

static bool same_options(const cdsr_transfer_options_t *a, const cdsr_transfer_options_t *b)
{
    return a->choice == b->choice && a->max_mappings == b->max_mappings && a->use_strengths == b->use_strengths &&
           a->type_guard == b->type_guard && a->orientations == b->orientations &&
           a->orient_tries == b->orient_tries && a->orient_skeleton == b->orient_skeleton &&
           a->orient_near == b->orient_near && a->score_norm == b->score_norm &&
           a->consensus_power == b->consensus_power && a->consensus_own == b->consensus_own &&
           a->content_weight == b->content_weight && a->orient_content_weight == b->orient_content_weight &&
           a->kinds == b->kinds && a->kind_cost == b->kind_cost && a->fallbacks == b->fallbacks &&
           a->fallback_cost == b->fallback_cost;
}

/* The slot a ring of cap entries gives next (the oldest once full). */
static int ring_next(int *next, int *n, int cap)
{
    int i = *next;
    *next = (*next + 1) % cap;
    if (*n < cap)
        (*n)++;
    return i;
}

static answer_t *find_answer(cdsr_transfer_cache_t *c, long generation, int64_t key, const char *type,
                             const char *base, const cdsr_transfer_options_t *opt)
{
    cdsr_transfer_options_t k;
    key_options(opt, &k);
    const char *ex = opt->exclude_base ? opt->exclude_base : "";
    for (int i = 0; i < c->nanswers; i++) {
        answer_t *a = &c->answers[i];
        if (a->generation == generation && a->key == key && strcmp(a->type, type) == 0 &&
            strcmp(a->base, base ? base : "") == 0 && strcmp(a->exclude, ex) == 0 && same_options(&a->opt, &k))
            return a;
    }
    return NULL;
}

bool cdsr_transfer_cached_result(cdsr_transfer_cache_t *cache, long generation, int64_t key, const char *type,
                                 const char *base_room, const cdsr_transfer_options_t *opt,
                                 cdsr_transfer_result_t *out)
{
    if (!cache || key == 0)
        return false;
    const answer_t *a = find_answer(cache, generation, key, type, base_room, opt);
    if (!a)
        return false;
    cdsr_transfer_result_unpack(a->r, out);
    return true;
}

void cdsr_transfer_keep_result(cdsr_transfer_cache_t *cache, long generation, int64_t key, const char *type,
                               const char *base_room, const cdsr_transfer_options_t *opt,
                               const cdsr_transfer_result_t *r)
{
    if (!cache || key == 0)
        return;
    if (strlen(type) >= CDSR_LIBRARY_NAME_MAX || (base_room && strlen(base_room) >= CDSR_LIBRARY_NAME_MAX) ||
        (opt->exclude_base && strlen(opt->exclude_base) >= CDSR_LIBRARY_NAME_MAX))
        return;
    void *packed = cdsr_transfer_result_pack(r);
    if (!packed)
        return; /* out of memory: not kept */
    answer_t *a = find_answer(cache, generation, key, type, base_room, opt);
    if (!a)
        a = &cache->answers[ring_next(&cache->next_answer, &cache->nanswers, CACHE_RESULTS)];
    free(a->r);
    a->r = packed;
    a->generation = generation;
    a->key = key;
    snprintf(a->type, sizeof a->type, "%s", type);
    snprintf(a->base, sizeof a->base, "%s", base_room ? base_room : "");
    snprintf(a->exclude, sizeof a->exclude, "%s", opt->exclude_base ? opt->exclude_base : "");
    key_options(opt, &a->opt);
}

static skeleton_t *find_skeleton(cdsr_transfer_cache_t *c, long generation, int64_t key, const char *entry,
                                 bool use_strengths)
{
    for (int i = 0; i < c->nskeletons; i++) {
        skeleton_t *s = &c->skeletons[i];
        if (s->generation == generation && s->key == key && s->use_strengths == use_strengths &&
            strcmp(s->entry, entry) == 0)
            return s;
    }
    return NULL;
}

bool cdsr_transfer_cached_skeleton(cdsr_transfer_cache_t *cache, long generation, int64_t key, const char *entry,
                                   bool use_strengths, double score[CDSR_ORIENT_NVARIANTS])
{
    const skeleton_t *s = cache && key != 0 ? find_skeleton(cache, generation, key, entry, use_strengths) : NULL;
    if (s)
        memcpy(score, s->score, sizeof s->score);
    return s != NULL;
}

void cdsr_transfer_keep_skeleton(cdsr_transfer_cache_t *cache, long generation, int64_t key, const char *entry,
                                 bool use_strengths, const double score[CDSR_ORIENT_NVARIANTS])
{
    if (!cache || key == 0 || strlen(entry) >= CDSR_LIBRARY_NAME_MAX)
        return;
    skeleton_t *s = find_skeleton(cache, generation, key, entry, use_strengths);
    if (!s)
        s = &cache->skeletons[ring_next(&cache->next_skeleton, &cache->nskeletons, CACHE_SKELETONS)];
    s->generation = generation;
    s->key = key;
    snprintf(s->entry, sizeof s->entry, "%s", entry);
    s->use_strengths = use_strengths;
    memcpy(s->score, score, sizeof s->score);
}

cdsr_retrieve_index_t *cdsr_transfer_cache_index(cdsr_transfer_cache_t *cache)
{
    if (cache && !cache->index)
        cache->index = cdsr_retrieve_index_new();
    return cache ? cache->index : NULL;
}

int cdsr_transfer_cache_prepare(cdsr_transfer_cache_t *c, const cdsr_library_t *lib)
{
    cdsr_retrieve_index_t *x = cdsr_transfer_cache_index(c);
    return x ? cdsr_retrieve_index_sync(x, lib) : -1;
}
