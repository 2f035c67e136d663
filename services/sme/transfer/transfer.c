#include "transfer.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fact.h"
#include "orient.h"
#include "orient_skeleton.h"
#include "retrieve.h"
#include "services/sme/engine/sme.h"
#include "transfer_cache.h"
#include "transfer_internal.h"

void cdsr_transfer_options_default(cdsr_transfer_options_t *o)
{
    memset(o, 0, sizeof *o);
    /* The answer the other bases agree with most, not the best score: SME's
     * score says how well two rooms match, not whether the region landed
     * at the right end (transfer_choose.c). Since cases say which way
     * things face, most bases answer each end right where one
     * well-scoring base does not (classroom-rows2-bare's Front: 10 of 14):
     * what cdsr-query answers, pipeline maps, p .807 r .582 -> .835 / .602,
     * truth .807 / .630 -> .815 / .642, taught from drawings .736 / .637 ->
     * .748 / .642 and .752 / .655 -> .757 / .666; the rooms kept out of
     * tuning about the same (pipeline .800 / .635 -> .793 / .637; README,
     * Asking for regions). */
    o->choice = CDSR_TRANSFER_CHOOSE_CONSENSUS;
    o->max_mappings = 3;
    o->use_strengths = true;
    o->type_guard = true;
    o->orientations = true;
    /* Four orientations, the best by pre-score: the content check
     * (orient_content_weight) picks among them better than the pre-score
     * or SME's score alone (truth-map evaluation, chosen base p/r: 1 tried
     * .73/.63, 4 .76/.68, all 8 .77/.70 at twice the time of 4). Ranked on
     * the rooms' skeletons first (orient_skeleton.h; 33 rooms, combined:
     * p .735 r .573 -> .804 / .631), one or two would lose on the rooms
     * kept out of tuning (README, How cdsr-sme answers). */
    o->orient_tries = 4;
    o->orient_skeleton = true;
    /* An orientation whose skeleton matches more than 10% worse than the
     * best one's is not matched whole. The skeleton leaves out the desks
     * and chairs, so it cannot see which way they face (qsr.h, Facing),
     * and within 3% it dropped the orientation their facing makes right:
     * per-base transfers, pipeline maps, p .673 r .496 with 3%, .710 /
     * .520 with 10%, .715 / .521 matching all four (README, How cdsr-sme
     * answers). */
    o->orient_near = 0.10;
    o->retrieve_k = CDSR_TRANSFER_RETRIEVE_K;
    o->score_norm = CDSR_TRANSFER_NORM_MAX_FACTS;
    o->consensus_power = 1;
    o->consensus_own = 0;
    o->orient_content_weight = 3;
    o->content_weight = 1;
    o->kinds = NULL;
    /* A substitute of the same kind, or a point carried by a fitted
     * similarity, is a guess where a same-type anchor is an observation:
     * such an answer should lose to a same-type one of comparable score
     * and win only when nothing better exists. */
    o->kind_cost = 0.7;
    o->fallbacks = true;
    o->fallback_cost = 0.5;
    o->combine = true;
    o->combine_blur_m = CDSR_TRANSFER_COMBINE_BLUR_M;
}

const char *cdsr_transfer_status_name(int status)
{
    static const char *names[] = {"ok", "no-target-case", "unknown-region-type", "no-taught-room",
                                  "no-mapping", "timed-out", "bad-request", "internal-error"};
    return status >= 0 && status <= CDSR_TRANSFER_INTERNAL_ERROR ? names[status] : "unknown-status";
}

/* The target as SME sees it: its facts without any region facts of its
 * own. It says nothing of the region asked for: one match with a base
 * serves every region type the base was taught (transfer_variant.c), and
 * a (regionType <fresh> TYPE) fact would only add the same kernel to
 * every mapping. */
int cdsr_transfer_make_target(const cdsr_case_t *target, const cdsr_world_types_t *kinds, cdsr_sme_case_t **out,
                              char *err)
{
    cdsr_case_t t;
    cdsr_case_init(&t);
    strcpy(t.room, target->room);
    for (int i = 0; i < target->nfacts; i++)
        if (!cdsr_fact_is_region(target->facts[i].text) &&
            cdsr_case_add_fact(&t, target->facts[i].text, target->facts[i].has_strength,
                               target->facts[i].strength) != 0) {
            cdsr_case_clear(&t);
            snprintf(err, CDSR_SME_ERROR_MAX, "target: too many facts");
            return CDSR_SME_ELIMIT;
        }
    if (cdsr_transfer_add_kind_facts(kinds, NULL, 0, &t) != 0) {
        cdsr_case_clear(&t);
        snprintf(err, CDSR_SME_ERROR_MAX, "target: too many facts");
        return CDSR_SME_ELIMIT;
    }
    int rc = cdsr_sme_case_from_case(&t, "target", NULL, out, err);
    cdsr_case_clear(&t);
    return rc;
}

/* One teaching a query tries: of the selected base i, its k-th teaching
 * of the type. */
typedef struct {
    int i, k;
    const cdsr_library_region_t *region;
} teaching_t;

/* Whether a library entry is a base this query may use. */
static const cdsr_library_region_t *candidate(const cdsr_library_entry_t *e, const char *type, const char *named,
                                              const cdsr_transfer_options_t *opt)
{
    if ((named && strcmp(e->name, named) != 0) || (opt->exclude_base && cdsr_library_same_room(e->name, opt->exclude_base)))
        return NULL;
    return cdsr_library_entry_region(e, type);
}

int cdsr_transfer_from_base(const cdsr_library_entry_t *base, const cdsr_library_region_t *region,
                            const cdsr_case_t *target, const cdsr_transfer_options_t *opt,
                            cdsr_transfer_result_t *out)
{
    int64_t t0 = cdsr_transfer_now_us();
    cdsr_transfer_options_t def;
    if (!opt) {
        cdsr_transfer_options_default(&def);
        opt = &def;
    }
    cdsr_transfer_result_init(out, region->type);
    if (!target) {
        out->status = CDSR_TRANSFER_NO_TARGET_CASE;
        snprintf(out->message, sizeof out->message, "no target case");
        return out->status;
    }
    char err[CDSR_SME_ERROR_MAX] = "";
    cdsr_sme_case_t *st = NULL;
    if (cdsr_transfer_make_target(target, opt->kinds, &st, err) != 0) {
        out->status = CDSR_TRANSFER_BAD_REQUEST;
        snprintf(out->message, sizeof out->message, "the target case is malformed: %s", err);
        return out->status;
    }
    out->bases_tried = 1;
    cdsr_orient_profile_t *tprof = opt->orientations ? cdsr_orient_profile_new(target) : NULL;
    cdsr_sme_case_t *tskel = tprof && opt->orient_skeleton ? cdsr_skeleton_sme_case(target) : NULL;
    out->status = cdsr_transfer_base_run(base, region, target, tprof, tskel, st, NULL, 0, opt, out);
    cdsr_sme_case_free(tskel);
    cdsr_orient_profile_free(tprof);
    cdsr_sme_case_free(st);
    out->elapsed_us = cdsr_transfer_now_us() - t0;
    return out->status;
}

/* A base's trial (status s) into the query's totals: mappings tried,
 * internal errors, whether any succeeded, and its notes appended to
 * failures (n bytes). */
static void tally(const cdsr_transfer_result_t *trial, int s, int *mappings, int *internal, bool *have,
                  char *failures, size_t n)
{
    *mappings += trial->mappings_tried;
    size_t fl = strlen(failures);
    snprintf(failures + fl, n - fl, "%s", trial->message);
    *internal += s == CDSR_TRANSFER_INTERNAL_ERROR;
    *have |= s == CDSR_TRANSFER_OK;
}

/* The bases a query may use (for its message). */
static int ncandidates(const cdsr_library_t *lib, const char *type, const char *only, const cdsr_transfer_options_t *opt)
{
    int n = 0;
    for (int i = 0; i < lib->nentries; i++)
        n += candidate(lib->entries[i], type, only, opt) != NULL;
    return n;
}

typedef struct {
    const char *type, *only;
    const cdsr_transfer_options_t *opt;
} select_t;

static bool is_candidate(const cdsr_library_entry_t *e, void *user)
{
    const select_t *s = user;
    return candidate(e, s->type, s->only, s->opt) != NULL;
}

static int by_int(const void *a, const void *b) { return (*(const int *)a > *(const int *)b) - (*(const int *)a < *(const int *)b); }

/* The skeleton scores of the n bases sel[] names into score[]: the cache's
 * for this room, the others computed (on two threads, against the target's
 * skeleton, made only then) and kept. 0, or -1 out of memory. */
static int rank_on_skeletons(const cdsr_library_t *lib, const int *sel, int n, const cdsr_case_t *target,
                             const cdsr_transfer_options_t *opt, double (*score)[CDSR_ORIENT_NVARIANTS])
{
    const cdsr_library_entry_t **todo = malloc(((size_t)n + 1) * sizeof *todo);
    int *at = malloc(((size_t)n + 1) * sizeof *at);
    double(*got)[CDSR_ORIENT_NVARIANTS] = malloc(((size_t)n + 1) * sizeof *got);
    if (!todo || !at || !got) {
        free(todo);
        free(at);
        free(got);
        return -1;
    }
    int m = 0;
    for (int i = 0; i < n; i++) {
        const cdsr_library_entry_t *e = lib->entries[sel[i]];
        if (!cdsr_transfer_cached_skeleton(opt->cache, lib->generation, opt->target_key, e->name, opt->use_strengths,
                                           score[i])) {
            todo[m] = e;
            at[m++] = i;
        }
    }
    cdsr_sme_case_t *tskel = m > 0 ? cdsr_skeleton_sme_case(target) : NULL;
    if (m > 0 && !tskel) {
        free(todo);
        free(at);
        free(got);
        return -1;
    }
    cdsr_transfer_skeleton_scores(todo, m, tskel, opt, got);
    cdsr_sme_case_free(tskel);
    for (int k = 0; k < m; k++) {
        memcpy(score[at[k]], got[k], sizeof got[k]);
        cdsr_transfer_keep_skeleton(opt->cache, lib->generation, opt->target_key, todo[k]->name, opt->use_strengths,
                                    got[k]);
    }
    free(todo);
    free(at);
    free(got);
    return 0;
}

/* The cache keeps the library's vectors. */
int cdsr_transfer_select_bases(const cdsr_library_t *lib, const cdsr_case_t *target, const char *type,
                               const char *only, const cdsr_transfer_options_t *opt, int *sel)
{
    if (only && !only[0])
        only = NULL;
    select_t s = {type, only, opt};
    int n = 0;
    for (int i = 0; i < lib->nentries; i++)
        if (is_candidate(lib->entries[i], &s))
            sel[n++] = i;
    if (opt->retrieve_k <= 0 || n <= opt->retrieve_k)
        return n;
    cdsr_retrieve_index_t *own = opt->cache ? NULL : cdsr_retrieve_index_new();
    cdsr_retrieve_index_t *x = own ? own : cdsr_transfer_cache_index(opt->cache);
    cdsr_retrieve_vec_t *tv = x ? cdsr_retrieve_vec_new(target) : NULL;
    cdsr_retrieve_hit_t *hits = tv ? malloc((size_t)opt->retrieve_k * sizeof *hits) : NULL;
    int got = hits ? cdsr_retrieve_rank(x, lib, tv, is_candidate, &s, hits, opt->retrieve_k) : -1;
    if (got >= 0) {
        n = got < opt->retrieve_k ? got : opt->retrieve_k;
        for (int i = 0; i < n; i++)
            sel[i] = hits[i].entry;
        qsort(sel, (size_t)n, sizeof *sel, by_int);
    }
    free(hits);
    cdsr_retrieve_vec_free(tv);
    cdsr_retrieve_index_free(own);
    return got >= 0 ? n : -1;
}

int cdsr_transfer_find(const cdsr_library_t *lib, const cdsr_case_t *target, const char *type, const char *base_room,
                       const cdsr_transfer_options_t *opt, cdsr_transfer_result_t *out)
{
    int64_t t0 = cdsr_transfer_now_us();
    cdsr_transfer_options_t def;
    if (!opt) {
        cdsr_transfer_options_default(&def);
        opt = &def;
    }
    cdsr_transfer_result_init(out, type);
    bool named = base_room && base_room[0];
    if (!type || !cdsr_fact_name_ok(type) || (named && !cdsr_fact_name_ok(base_room)) || opt->max_mappings < 1 ||
        opt->max_mappings > CDSR_SME_MAX_MAPPINGS) {
        out->status = CDSR_TRANSFER_BAD_REQUEST;
        snprintf(out->message, sizeof out->message,
                 "bad request: a region type and base room are names ([A-Za-z0-9_.-], 1..63 characters); "
                 "max mappings 1..%d",
                 CDSR_SME_MAX_MAPPINGS);
        return out->status;
    }
    if (!target) {
        out->status = CDSR_TRANSFER_NO_TARGET_CASE;
        snprintf(out->message, sizeof out->message, "no target case: no QSR_CASE received yet and none given");
        return out->status;
    }
    if (lib->nentries == 0) {
        out->status = CDSR_TRANSFER_NO_TAUGHT_ROOM;
        snprintf(out->message, sizeof out->message, "the library (%.900s) has no taught rooms", lib->dir);
        return out->status;
    }
    int ncand = 0;
    for (int i = 0; i < lib->nentries; i++)
        if (cdsr_library_entry_region(lib->entries[i], type))
            ncand++;
    if (ncand == 0) {
        out->status = CDSR_TRANSFER_UNKNOWN_REGION_TYPE;
        snprintf(out->message, sizeof out->message, "no taught room has a %s; known types:", type);
        const char *types[64];
        int nt = cdsr_library_types(lib, types, 64);
        for (int i = 0; i < nt && i < 64; i++)
            cdsr_transfer_note(out, " %s", types[i]);
        return out->status;
    }
    if (named) {
        const cdsr_library_entry_t *e = cdsr_library_find(lib, base_room);
        if (!e || !cdsr_library_entry_region(e, type)) {
            out->status = CDSR_TRANSFER_NO_TAUGHT_ROOM;
            snprintf(out->message, sizeof out->message, "%s %s", base_room,
                     e ? "has no taught region of that type" : "is not in the library");
            return out->status;
        }
    }
    /* The same question about the same room: the answer it had. */
    if (cdsr_transfer_cached_result(opt->cache, lib->generation, opt->target_key, type, named ? base_room : "", opt,
                                    out)) {
        cdsr_transfer_note(out, "; answered from the cache");
        out->elapsed_us = cdsr_transfer_now_us() - t0;
        return out->status;
    }
    char err[CDSR_SME_ERROR_MAX] = "";
    const cdsr_sme_case_t *st = NULL;
    bool st_owned = false;
    if (cdsr_transfer_target_case(opt->cache, opt->target_key, target, opt->kinds, &st, &st_owned, err) != 0) {
        out->status = CDSR_TRANSFER_BAD_REQUEST;
        snprintf(out->message, sizeof out->message, "the target case is malformed: %s", err);
        return out->status;
    }
    const char *only = named ? base_room : NULL;
    /* What the cache keeps per library room (MAC's vectors, the bases'
     * orientation profiles) follows the library; a no-op when it already
     * does (cdsr-sme prepares it at load and teach). Out of memory, the
     * plans make their own profiles. */
    if (opt->cache)
        (void)cdsr_transfer_cache_prepare(opt->cache, lib);
    /* The bases SME will match, in library order: every candidate, or
     * MAC's retrieve_k most similar. */
    int *sel = malloc((size_t)lib->nentries * sizeof *sel);
    int nsel = sel ? cdsr_transfer_select_bases(lib, target, type, only, opt, sel) : -1;
    /* Their rooms unpacked (library.h; a no-op unless the library keeps
     * rooms asleep), read until this query returns. */
    for (int i = 0; i < nsel; i++)
        if (cdsr_library_entry_wake(lib->entries[sel[i]]) != 0)
            nsel = -1;
    /* What is tried: each selected base's teachings of the type (a room
     * may teach one type more than once, library.h), in library order and
     * the room's order. Every result is kept (each is ~25 KB) for the
     * choice rule, which may look at all of them (cdsr_transfer_choose). */
    int nteach = 0;
    for (int i = 0; i < nsel; i++)
        nteach += cdsr_library_entry_teachings(lib->entries[sel[i]], type, NULL, 0);
    int cap = nteach > 0 ? nteach : 1;
    cdsr_transfer_result_t *buf = nsel >= 0 ? malloc((size_t)cap * sizeof *buf) : NULL;
    const cdsr_transfer_result_t **all = buf ? calloc((size_t)cap, sizeof *all) : NULL;
    teaching_t *teach = all ? malloc((size_t)cap * sizeof *teach) : NULL;
    if (!teach) {
        free(all);
        free(buf);
        free(sel);
        if (st_owned)
            cdsr_sme_case_free((cdsr_sme_case_t *)st);
        out->status = CDSR_TRANSFER_INTERNAL_ERROR;
        snprintf(out->message, sizeof out->message, "out of memory");
        return out->status;
    }
    int nt = 0, rounds = 0;
    for (int i = 0; i < nsel; i++) {
        const cdsr_library_region_t *r[CDSR_LIBRARY_MAX_REGIONS];
        int n = candidate(lib->entries[sel[i]], type, only, opt)
                    ? cdsr_library_entry_teachings(lib->entries[sel[i]], type, r, CDSR_LIBRARY_MAX_REGIONS)
                    : 0;
        for (int k = 0; k < n && k < CDSR_LIBRARY_MAX_REGIONS; k++)
            teach[nt++] = (teaching_t){i, k, r[k]};
        if (n > rounds)
            rounds = n;
    }
    /* Out of memory for the profile: the bases as taught only. */
    cdsr_orient_profile_t *tprof = opt->orientations ? cdsr_orient_profile_new(target) : NULL;
    /* Ranked on skeletons (orient_skeleton.h) when the options say so; out
     * of memory for them, the pre-score's orientations. */
    bool skeletons = tprof && opt->orient_skeleton;
    bool have = false, timed_out = false;
    int internal = 0;
    char failures[CDSR_TRANSFER_MESSAGE_MAX] = "";
    int tried = 0, mappings = 0, bases_tried = 0;
    /* Every base's variants at once on two threads
     * (cdsr_transfer_plans_run), the bases then taken in library order as
     * one at a time would be; the first success stops the one-at-a-time
     * loop below, so it keeps it. A base's second teaching is planned
     * after its first has run: its variants' matches are the first's,
     * kept by the cache (the match is the room's, whichever of its
     * regions is read off it), so SME runs once a variant. */
    cdsr_transfer_plan_t *plans = opt->choice != CDSR_TRANSFER_CHOOSE_FIRST &&
                                          /* the teachings of a base share its cases */
                                          cdsr_transfer_cache_reserve(opt->cache, lib->generation,
                                                                      (nsel > 0 ? nsel : 1) * CDSR_ORIENT_NVARIANTS)
                                      ? malloc((size_t)cap * sizeof *plans)
                                      : NULL;
    int *plan_order = plans ? malloc((size_t)cap * sizeof *plan_order) : NULL;
    int *of = plan_order ? malloc((size_t)cap * sizeof *of) : NULL;
    bool *started = of ? calloc((size_t)cap, sizeof *started) : NULL;
    if (!started) {
        free(plans);
        free(plan_order);
        free(of);
        plans = NULL;
    }
    bool planned = plans != NULL;
    if (planned) {
        int np = nsel;
        double(*skeleton)[CDSR_ORIENT_NVARIANTS] = skeletons && np > 0 ? malloc((size_t)np * sizeof *skeleton) : NULL;
        if (skeleton && rank_on_skeletons(lib, sel, np, target, opt, skeleton) != 0) {
            free(skeleton);
            skeleton = NULL;
        }
        for (int round = 0; round < rounds && !timed_out; round++) {
            int n = 0;
            for (int c = 0; c < nt; c++) {
                if (teach[c].k != round)
                    continue;
                const cdsr_library_entry_t *e = lib->entries[sel[teach[c].i]];
                cdsr_transfer_result_init(&buf[c], type);
                cdsr_transfer_plan_base(&plans[n], e, teach[c].region, tprof, skeleton ? skeleton[teach[c].i] : NULL,
                                        opt->cache, lib->generation, opt, &buf[c]);
                of[n++] = c;
            }
            /* Tried most relevant first (a stable insertion sort), compared
             * in library order. */
            for (int k = 0; k < n; k++) {
                int j = k;
                for (; j > 0 && plans[plan_order[j - 1]].relevance < plans[k].relevance; j--)
                    plan_order[j] = plan_order[j - 1];
                plan_order[j] = k;
            }
            cdsr_transfer_plans_run(plans, plan_order, n, target, st, opt, t0, &timed_out);
            for (int k = 0; k < n; k++) {
                if (!plans[k].started) {
                    cdsr_transfer_plan_free(&plans[k]);
                    continue;
                }
                /* buf[of[k]] is where cdsr_transfer_plan_base put the base's variant 0. */
                (void)cdsr_transfer_plan_finish(&plans[k], opt, &buf[of[k]]);
                started[of[k]] = true;
            }
        }
        free(skeleton);
        for (int c = 0; c < nt; c++) {
            if (!started[c])
                continue;
            all[tried++] = &buf[c];
            bases_tried += teach[c].k == 0;
            tally(&buf[c], buf[c].status, &mappings, &internal, &have, failures, sizeof failures);
        }
        free(plans);
        free(plan_order);
        free(of);
        free(started);
    }
    cdsr_sme_case_t *tskel = !planned && skeletons ? cdsr_skeleton_sme_case(target) : NULL;
    for (int c = 0; !planned && c < nt; c++) {
        const cdsr_library_entry_t *e = lib->entries[sel[teach[c].i]];
        if (opt->budget_us > 0 && cdsr_transfer_now_us() - t0 >= opt->budget_us && tried > 0) {
            timed_out = true;
            break;
        }
        cdsr_transfer_result_t *trial = &buf[tried];
        cdsr_transfer_result_init(trial, type);
        int s = cdsr_transfer_base_run(e, teach[c].region, target, tprof, tskel, st, opt->cache, lib->generation, opt,
                                       trial);
        all[tried++] = trial;
        bases_tried += teach[c].k == 0;
        tally(trial, s, &mappings, &internal, &have, failures, sizeof failures);
        if (have && opt->choice == CDSR_TRANSFER_CHOOSE_FIRST)
            break;
    }
    double agreement[CDSR_TRANSFER_CHOOSE_MAX];
    int pick = have ? cdsr_transfer_choose(all, tried, opt, tried <= CDSR_TRANSFER_CHOOSE_MAX ? agreement : NULL) : -1;
    const cdsr_transfer_result_t *best = pick >= 0 ? all[pick] : NULL;
    cdsr_polygon_t combined = {0};
    int ncombined = have && opt->combine ? cdsr_transfer_combine(all, tried, pick, opt, &target->room_polygon, &combined) : -1;
    cdsr_orient_profile_free(tprof);
    cdsr_sme_case_free(tskel);
    if (st_owned)
        cdsr_sme_case_free((cdsr_sme_case_t *)st);
    if (have) {
        *out = *best;
        out->message[0] = '\0';
        cdsr_transfer_note(out, "from %s, mapping %d of its best (score %.4g)", best->base_room, best->mapping_rank,
                           best->score);
        if (best->orientation != 0)
            cdsr_transfer_note(out, ", the base turned %s", cdsr_orient_variant_name(best->orientation));
        if (best->simple_how == CDSR_SIMPLE_UNTANGLED)
            cdsr_transfer_note(out, ", crossing segments uncrossed");
        else if (best->simple_how == CDSR_SIMPLE_HULL)
            cdsr_transfer_note(out, ", the convex hull of its crossing segments");
        if (best->pieces > 1)
            cdsr_transfer_note(out, ", the largest of the %d pieces the room cuts it into", best->pieces);
        if (best->how[0])
            cdsr_transfer_note(out, "; %s", best->how);
        if (best->foreign_guess)
            cdsr_transfer_note(out, "; LOW CONFIDENCE: every answer was a guess whose region holds what the taught "
                                    "one does not");
        if (ncombined >= 3) {
            out->polygon = combined;
            out->combined = ncombined;
            cdsr_transfer_note(out, "; the answers of %d %s combined (the area most of them cover, as large as "
                                    "their median answer, of those taught from a drawing, and as drawn in "
                                    "their bases, when there are)",
                               ncombined, tried > bases_tried ? "teachings" : "bases");
        }
        char taught_twice[64] = "";
        if (tried > bases_tried)
            snprintf(taught_twice, sizeof taught_twice, " (%d teachings)", tried);
        if (tried > 1 && opt->choice == CDSR_TRANSFER_CHOOSE_CONSENSUS && tried <= CDSR_TRANSFER_CHOOSE_MAX &&
            agreement[pick] > 0)
            cdsr_transfer_note(out, "; %d bases tried%s, chosen by agreement with the others (mean overlap %.2f)",
                               bases_tried, taught_twice, agreement[pick]);
        else if (tried > 1)
            cdsr_transfer_note(out, "; %d bases tried%s, chosen by %s", bases_tried, taught_twice,
                               opt->choice == CDSR_TRANSFER_CHOOSE_FIRST ? "first success" : "best structural score");
        int nc = ncandidates(lib, type, only, opt);
        if (nsel < nc)
            cdsr_transfer_note(out, "; the %d of %d candidate bases most like the room (MAC/FAC)", nsel, nc);
        if (timed_out)
            cdsr_transfer_note(out,
                               "; TIMED OUT: the %lld ms budget cut the search after %d of %d bases, so this is the "
                               "best of those tried, not the search's answer (raise --budget-ms)",
                               (long long)(opt->budget_us / 1000), bases_tried, ncandidates(lib, type, only, opt));
        if (failures[0])
            cdsr_transfer_note(out, "; fallbacks: %s", failures);
        /* A cut search's answer depends on the machine's speed: its status
         * says so, and it keeps the polygon of the bases it tried. */
        out->status = timed_out ? CDSR_TRANSFER_TIMED_OUT : CDSR_TRANSFER_OK;
    } else if (tried == 0) {
        out->status = CDSR_TRANSFER_NO_TAUGHT_ROOM;
        snprintf(out->message, sizeof out->message, "the only rooms with a %.64s are excluded as bases (%.64s)", type,
                 opt->exclude_base ? opt->exclude_base : "");
    } else {
        out->status = timed_out ? CDSR_TRANSFER_TIMED_OUT
                      : internal == tried ? CDSR_TRANSFER_INTERNAL_ERROR
                                 : CDSR_TRANSFER_NO_MAPPING;
        snprintf(out->message, sizeof out->message, "%s%s",
                 timed_out                 ? "time budget reached before a base succeeded: "
                 : out->status == CDSR_TRANSFER_INTERNAL_ERROR ? "SME refused every base: "
                                           : "no mapping covered the anchors: ",
                 failures);
    }
    free(buf);
    free(all);
    free(teach);
    free(sel);
    out->bases_tried = bases_tried;
    out->mappings_tried = mappings;
    out->elapsed_us = cdsr_transfer_now_us() - t0;
    /* A timed-out answer depends on the machine's load, not the question. */
    if (!timed_out && out->status != CDSR_TRANSFER_INTERNAL_ERROR)
        cdsr_transfer_keep_result(opt->cache, lib->generation, opt->target_key, type, named ? base_room : "", opt,
                                  out);
    return out->status;
}
