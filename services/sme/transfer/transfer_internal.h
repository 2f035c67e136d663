/* Inside the transfer: what its pieces share (transfer.h is the public
 * header; transfer_cache.h the cache's, the kinds' and the fallback's).
 *   transfer.c          the search over bases: the target, the candidate
 *                       bases (MAC/FAC), the choice among their answers
 *   transfer_plan.c     one base: its orientation variants planned (ranked
 *                       on skeletons, orient_skeleton.h), run on threads off
 *                       a shared queue, the best one kept
 *   transfer_variant.c  one variant of a base: SME's match under the
 *                       anchor and type constraints, a mapping's polygon
 *   transfer_result.c   a result's notes and starting state, the clock
 *   transfer_choose.c   which answers the choice and the combination
 *                       compare, and their votes
 * Ownership: a result is its caller's; every function here writes only
 * the result it is given. A plan owns its trials and the cases the cache
 * did not keep (cdsr_transfer_plan_free frees them). */
#ifndef CDSR_TRANSFER_INTERNAL_H
#define CDSR_TRANSFER_INTERNAL_H

#include <stdbool.h>
#include <stdint.h>

#include "orient.h"
#include "services/sme/engine/sme.h"
#include "transfer.h"

/* ---- transfer_result.c ---- */

/* The monotonic clock, in microseconds (elapsed_us, the budget). */
int64_t cdsr_transfer_now_us(void);
/* Appends to a result's message. */
void cdsr_transfer_note(cdsr_transfer_result_t *r, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/* Appends to what a result's answer used (its how). */
void cdsr_transfer_note_how(cdsr_transfer_result_t *r, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/* Every field a transfer reads or reports, without clearing the large
 * arrays (polygon, segments): their counts say what is valid. */
void cdsr_transfer_result_init(cdsr_transfer_result_t *r, const char *type);
/* A result packed for keeping, without the unused tails of its polygon and
 * segments (an answer kept by the cache: about 3 KB of the struct's 15);
 * malloc'd, freed by the caller; NULL out of memory. Unpacked, it is the
 * same result, the tails zero. */
void *cdsr_transfer_result_pack(const cdsr_transfer_result_t *r);
void cdsr_transfer_result_unpack(const void *packed, cdsr_transfer_result_t *out);

/* ---- transfer_variant.c ---- */

/* One orientation variant of a base (orient.h): taught is the region as
 * taught, its anchors renamed for the variant here. */
/* The variant's SME case and, when the cache has them, its match against
 * the room (made by another region type's query), fetched before any
 * thread starts (the cache is not thread-safe). A case the cache lacks
 * the run makes (owned; rc and err are cdsr_transfer_make_base's), and a
 * match it makes is left in made, for the plan to offer to the cache or
 * free once the threads are done. */
typedef struct {
    int rc;
    char err[CDSR_SME_ERROR_MAX];
    const cdsr_sme_case_t *c;
    bool owned;
    const cdsr_sme_result_t *match;
    cdsr_sme_result_t *made;
} cdsr_transfer_variant_case_t;

/* Fetches into b the SME case of base's variant when the cache holds it
 * (else b->c is NULL, for the run to make), and the variant's match
 * against the room of opt->target_key when the cache holds one. Not
 * thread-safe: called before the threads start. */
void cdsr_transfer_variant_case_fetch(cdsr_transfer_cache_t *cache, long generation,
                                      const cdsr_library_entry_t *base, int variant,
                                      const cdsr_transfer_options_t *opt, cdsr_transfer_variant_case_t *b);
/* One variant's transfer into r (its status returned, its failures
 * noted), from bc's match, or from one it makes into bc->made: reads only
 * its arguments and writes only r and bc, so it is safe on a thread of its
 * own. */
int cdsr_transfer_variant_run(const cdsr_library_entry_t *base, const cdsr_library_region_t *taught, int variant,
                              const cdsr_case_t *target, const cdsr_sme_case_t *starget,
                              cdsr_transfer_variant_case_t *bc, const cdsr_transfer_options_t *opt,
                              cdsr_transfer_result_t *r);

/* ---- transfer_plan.c ---- */

/* A base's orientation variants to match: the plan made before any
 * thread starts (the variants, their SME cases from the cache, which is
 * not thread-safe, and a result for each), the matches run on the
 * threads, each writing only its own result, and the results compared
 * afterwards in the planned order, so the answer is the one a single thread
 * gives (SME keeps no state outside its cases and results). */
typedef struct {
    const cdsr_library_entry_t *base;
    const cdsr_library_region_t *region;
    int early; /* the base's status when it failed before matching; -1 */
    int ntry;
    int order[CDSR_ORIENT_NVARIANTS];
    cdsr_transfer_variant_case_t cases[CDSR_ORIENT_NVARIANTS];
    cdsr_transfer_result_t *trials; /* variants 1..ntry-1 */
    cdsr_transfer_result_t *into[CDSR_ORIENT_NVARIANTS];
    int st[CDSR_ORIENT_NVARIANTS];
    double relevance; /* the best variant's pre-score / the larger profile mass; 0 unknown */
    bool started;     /* cdsr_transfer_plans_run began it */
    cdsr_transfer_cache_t *cache; /* where the matches made are kept (plan_finish) */
    long generation;
    /* The region as taught in its base (taught_ok: it could be made) and
     * the base's objects, read once for every variant's content check. */
    cdsr_polygon_t taught;
    bool taught_ok;
    double taught_share; /* a drawn teaching's area, clipped to its room, over the room's; 0: not
                            drawn or unknown */
    cdsr_transfer_content_t *content; /* owned; NULL out of memory (no check) */
} cdsr_transfer_plan_t;

/* Plans base's variants into p (r: the base's result, variant 0's): only
 * the identity when tprof is NULL or the base has no directional facts,
 * else opt->orient_tries of them, the best by skeleton score (skeleton:
 * the 8 variants' cdsr_skeleton_scores, or NULL; then only those within
 * opt->orient_near of the best) and then by pre-score.
 * Their cases are fetched here, before any thread starts. */
void cdsr_transfer_plan_base(cdsr_transfer_plan_t *p, const cdsr_library_entry_t *base,
                             const cdsr_library_region_t *region, const cdsr_orient_profile_t *tprof,
                             const double *skeleton, cdsr_transfer_cache_t *cache, long generation,
                             const cdsr_transfer_options_t *opt, cdsr_transfer_result_t *r);
/* The skeleton scores (orient_skeleton.h) of the n bases against the
 * target's skeleton, into score[i][0..7], on two threads (each base's
 * scores are its own, so the threads share nothing but the target's
 * skeleton, read only). */
void cdsr_transfer_skeleton_scores(const cdsr_library_entry_t *const *bases, int n,
                                   const cdsr_sme_case_t *target_skeleton, const cdsr_transfer_options_t *opt,
                                   double (*score)[CDSR_ORIENT_NVARIANTS]);
/* Frees what a plan owns (a plan never started is freed with this). */
void cdsr_transfer_plan_free(cdsr_transfer_plan_t *p);
/* The base's status, also in r->status, and its best variant in r;
 * frees the plan. */
int cdsr_transfer_plan_finish(cdsr_transfer_plan_t *p, const cdsr_transfer_options_t *opt, cdsr_transfer_result_t *r);
/* Runs the plans' variants on two threads, the plans in order[] (a
 * permutation of 0..nplans-1), each one begun marked started;
 * *timed_out when opt->budget_us, counted from t0, stopped the rest. */
void cdsr_transfer_plans_run(cdsr_transfer_plan_t *plans, const int *order, int nplans, const cdsr_case_t *target,
                             const cdsr_sme_case_t *starget, const cdsr_transfer_options_t *opt, int64_t t0,
                             bool *timed_out);
/* One base, planned, run and finished, with no budget: its status, its
 * best variant in r. tprof: the target's profile (NULL without
 * orientations); tskel: the target's skeleton (NULL: pre-score only). */
int cdsr_transfer_base_run(const cdsr_library_entry_t *base, const cdsr_library_region_t *region,
                           const cdsr_case_t *target, const cdsr_orient_profile_t *tprof,
                           const cdsr_sme_case_t *tskel,
                           const cdsr_sme_case_t *starget, cdsr_transfer_cache_t *cache, long generation,
                           const cdsr_transfer_options_t *opt, cdsr_transfer_result_t *r);

/* ---- transfer_choose.c ---- */

/* Whether any of r[0..n-1] succeeded with an answer that is not a foreign
 * guess (transfer.h, foreign_guess). */
bool cdsr_transfer_any_plain(const cdsr_transfer_result_t *const *r, int n);
/* Whether r[i] is compared (cdsr_transfer_choose, cdsr_transfer_combine): a
 * success, and no foreign guess when plain_exists. */
bool cdsr_transfer_is_candidate(const cdsr_transfer_result_t *const *r, int i, bool plain_exists);
/* An answer's vote among the candidates: (score / smax)^consensus_power,
 * 1 when smax is not positive. */
double cdsr_transfer_vote(double score, double smax, const cdsr_transfer_options_t *opt);

#endif
