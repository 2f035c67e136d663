/* Region transfer (paper, "Analogical Transfer of Spatial Regions"): find a
 * region type in a target room by analogy with the library's taught rooms.
 *
 * For each base room that has a region of the type (every one, or the one
 * named), SME matches the base (its facts plus every taught region's
 * regionType and boundarySegment facts) with the target (its facts), trying
 * to map the entities of all the regions' anchor points (and, with the type
 * guard, mapping entities only to entities of their own type). One match
 * serves every region type of the base: how two rooms correspond does not
 * depend on the region asked about, and with a cache and a target key the
 * room's other region types are read off the same matches. The candidate
 * inferences from the region's boundarySegment facts are about target
 * entities; their anchor expressions are looked up in the target's anchor
 * table, the segments chained into a polygon, made simple and clipped to
 * the target room (transfer_poly.h). When a mapping leaves an anchor entity
 * of the region unmapped (a skolem), lacks an inference or the target lacks
 * the anchor, or the polygon has no area, the next mapping is tried, then
 * the fallback, then the next base; the result's message says which
 * fallbacks happened.
 *
 * Checking content (beyond the paper, its future work): a transfer's region
 * is compared with the taught one by what it holds and where it lies
 * relative to each kind of object (cdsr_transfer_content_disagreement);
 * a base's orientation variants compete by score discounted by it, and
 * bases by relative score minus it.
 *
 * Choosing among bases (cdsr_transfer_choose): every candidate base is
 * tried, and by default (CDSR_TRANSFER_CHOOSE_CONSENSUS) the successful
 * transfer the others overlap most wins; CDSR_TRANSFER_CHOOSE_BEST_SCORE
 * takes the one with the best normalised structural score relative to the
 * best, minus content_weight x its content disagreement, ties going to the
 * first in library order (names sorted); CDSR_TRANSFER_CHOOSE_FIRST stops
 * at the first base that succeeds.
 *
 * With a cache and a target key, a whole answer is kept per (library
 * generation, target key, type, base room, options), so a repeated query
 * on an unchanged room is answered at once.
 *
 * The SME matches of a query (every base's orientation variants) run on
 * two threads; bases are still compared in library order and variants in
 * their planned order (skeleton score, then pre-score), so the answer is
 * the one a single thread gives.
 *
 * A library with no LCM in it; the evaluation calls it directly. Nothing
 * is allocated that outlives a call but what a cache keeps (the caller's,
 * cdsr_transfer_cache_new/_free); a result is a plain value (~24 KB: keep
 * it off small stacks). */
#ifndef CDSR_TRANSFER_H
#define CDSR_TRANSFER_H

#include <stdint.h>

#include "case.h"
#include "services/sme/library/library.h"
#include "transfer_poly.h"
#include "world.h"

/* Statuses: the same values as lcmtypes/region_result_t.lcm. */
enum {
    CDSR_TRANSFER_OK = 0,
    CDSR_TRANSFER_NO_TARGET_CASE = 1,      /* target NULL: no QSR_CASE yet and none given */
    CDSR_TRANSFER_UNKNOWN_REGION_TYPE = 2, /* no library room has the type (the library is not empty) */
    CDSR_TRANSFER_NO_TAUGHT_ROOM = 3,      /* the library is empty, or the named base room is absent or lacks the type */
    CDSR_TRANSFER_NO_MAPPING = 4,          /* every base and mapping failed: the message says how */
    CDSR_TRANSFER_TIMED_OUT = 5,           /* the time budget cut the search: the polygon, when
                                              a base tried succeeded, is the best of those */
    CDSR_TRANSFER_BAD_REQUEST = 6,         /* malformed region type, base room name or target case */
    CDSR_TRANSFER_INTERNAL_ERROR = 7,      /* SME refused every base case (limits, arity clashes) */
};

typedef enum {
    CDSR_TRANSFER_CHOOSE_BEST_SCORE = 0,
    CDSR_TRANSFER_CHOOSE_FIRST = 1,
    CDSR_TRANSFER_CHOOSE_CONSENSUS = 2, /* the transfer the other bases' transfers overlap most
                                           (cdsr_transfer_choose) */
} cdsr_transfer_choice_t;

/* MAC/FAC's default k: the smallest k at which the choice from MAC's first
 * k has the chosen precision and recall of the exhaustive one, or better,
 * on both map sources and with the bases taught by hand and from drawings
 * (`cdsr-eval --source truth|pipeline [--taught-from drawing] --macfac`,
 * the dataset's library, each room and its copies excluded). 2026-12-22,
 * 110 instances: taught by hand, k = 8 would do (truth 99.1% of the
 * choices, p .714 r .537 against .713 / .537; pipeline 99.1%, p .719 r .502,
 * the exhaustive ones), and halve a first answer's median (cdsr-bench-first,
 * idle: p50 98 -> 54-70 ms); taught from drawings, truth k = 8 chooses as
 * all do on 97.3% but at p .641 r .549 against .659 / .554, k = 10 at
 * p .654 (pipeline: 94.5% at 8, p .633 against .636), and only k = 12
 * keeps them (100%, both sources). On 86 instances, by hand, it
 * was 12 too. Other scores measured worse at small k (k = 4: cosine alone
 * 66%, pre-score alone 93%). Since the choice is the answer the other
 * bases agree with most (2026-12-25), it depends on every base's answer,
 * not on the best one's alone: k = 12 chose as all do on 95.8% (truth) and
 * 92.4% (pipeline) of 119 instances, k = 16 on 100% of both; a classroom
 * has 13 or 14 classroom bases. */
#define CDSR_TRANSFER_RETRIEVE_K 16

/* Bases compared by cdsr_transfer_choose(); more are compared by score alone. */
#define CDSR_TRANSFER_CHOOSE_MAX 256

/* What a base's mapping score is divided by before bases are compared
 * (SME's raw score grows with the base, so the biggest room would win):
 * nothing, sqrt(base facts x target facts) (a stand-in for the geometric
 * mean of the two cases' self-match scores), the base's facts, the
 * target's facts, or the larger of the two. Facts of the rooms only: not
 * the base's taught regions nor the kind facts. */
typedef enum {
    CDSR_TRANSFER_NORM_RAW = 0,
    CDSR_TRANSFER_NORM_SQRT_FACTS = 1,
    CDSR_TRANSFER_NORM_BASE_FACTS = 2,
    CDSR_TRANSFER_NORM_TARGET_FACTS = 3,
    CDSR_TRANSFER_NORM_MAX_FACTS = 4,
} cdsr_transfer_norm_t;

#define CDSR_TRANSFER_MESSAGE_MAX 1024

/* Parsed SME cases kept between queries: a base's per (library
 * generation, room, region type), the target's per (target_key, type). A
 * long-running caller (cdsr-sme) keeps one; NULL caches nothing. Not
 * thread-safe. */
typedef struct cdsr_transfer_cache cdsr_transfer_cache_t;
cdsr_transfer_cache_t *cdsr_transfer_cache_new(void);
void cdsr_transfer_cache_free(cdsr_transfer_cache_t *c);
/* The bases' SME cases it keeps are held within a budget (default
 * CDSR_TRANSFER_CACHE_BASE_BYTES; past it a base case is built for its
 * match and freed after); what they hold now. */
#define CDSR_TRANSFER_CACHE_BASE_BYTES ((size_t)8 << 20)
void cdsr_transfer_cache_set_base_budget(cdsr_transfer_cache_t *c, size_t bytes);
size_t cdsr_transfer_cache_base_bytes(const cdsr_transfer_cache_t *c);
/* Derives now what the cache keeps per library room (MAC's content
 * vectors, retrieve.h) rather than at the next query: after a load or a
 * teach (only new or changed rooms are computed). 0, or -1 out of memory
 * (the next query tries again). */
int cdsr_transfer_cache_prepare(cdsr_transfer_cache_t *c, const cdsr_library_t *lib);

typedef struct {
    cdsr_transfer_cache_t *cache;     /* NULL */
    int64_t target_key;               /* with a cache: names the target case; a new key for a new
                                         case, 0 = do not cache this target; 0 */
    cdsr_transfer_choice_t choice;    /* CDSR_TRANSFER_CHOOSE_CONSENSUS */
    int max_mappings;                 /* SME mappings per base, 1..64; 3 */
    bool use_strengths;               /* SME's strength factor; true */
    bool type_guard;                  /* an entity with (isa E T) may only map to a target
                                         entity of type T (or of none): excluded correspondences
                                         against every other typed one; true (beyond the paper,
                                         where (isa Group2 DeskGroup) could pair a group with a
                                         desk through the type symbols) */
    int64_t budget_us;                /* stop trying bases after this long; 0 = no limit */
    const char *exclude_base;         /* a library room never used as base, nor its turned or mirrored
                                         copies (cdsr_library_same_room): the target itself; NULL */
    bool orientations;                /* also try each base turned by 90, 180, 270 degrees and mirrored
                                         (orient.h), its best-scoring orientation standing for it; true
                                         (beyond the paper, whose directions are absolute) */
    int orient_tries;                 /* how many of a base's 8 orientations SME matches, those with the
                                         best skeleton score, then pre-score, first (orient.h), 1..8; 4 */
    bool orient_skeleton;             /* rank the orientations by SME on the rooms' skeletons, the
                                         pre-score breaking ties (orient_skeleton.h); true */
    double orient_near;               /* with orient_skeleton: match whole only the orientations whose
                                         skeleton score is within this fraction of the best one's (at
                                         most orient_tries); 1 = orient_tries always; 0.10 */
    int retrieve_k;                   /* MAC/FAC (retrieve.h): SME matches only the retrieve_k candidate
                                         bases most similar to the target by content vector and
                                         orientation pre-score (ranked by MAC, then compared in library
                                         order as ever); 0 = every candidate (exhaustive); a named base
                                         is always tried; CDSR_TRANSFER_RETRIEVE_K */
    cdsr_transfer_norm_t score_norm;  /* how base scores are compared; CDSR_TRANSFER_NORM_MAX_FACTS */
    double consensus_power;           /* consensus: another base's vote is (its score / the best)^this; 1 */
    double consensus_own;             /* consensus: plus this x (own score / the best); 0 */
    double orient_content_weight;     /* a base's orientation variants compete by score x
                                         exp(-this x content disagreement); 3 */
    double content_weight;            /* both rules: minus this x the transfer's content disagreement
                                         (cdsr_transfer_content_disagreement); 1 */
    const cdsr_world_types_t *kinds;  /* the type library's classes (`class` statements; read, not
                                         kept): each case gets (isaKind E KIND) for its (isa E T), and
                                         the type guard lets an entity map to one of another type of
                                         its kind; the same for a cache's whole life; NULL = none */
    double kind_cost;                 /* a mapping's score x this for each anchor entity it maps to
                                         another type of its kind; 0.7 */
    bool fallbacks;                   /* when no mapping covers the anchors: the best mapping without
                                         the pragmatic constraint, its unmapped anchors carried through a
                                         similarity fitted to the mapped objects around them
                                         (transfer_fallback.c); true */
    double fallback_cost;             /* such an answer's score x this; 0.5 */
    bool combine;                     /* cdsr_transfer_find answers the bases' answers combined
                                         (cdsr_transfer_combine) when three or more answered, the
                                         chosen base's otherwise; true (beyond the paper: the
                                         evaluation's combined column against its chosen one) */
    double combine_blur_m;            /* the combination's votes are blurred by a Gaussian of this
                                         standard deviation (m) before its level is taken: how far
                                         people's boundaries of one region differ
                                         (transfer_combine.c); 0 = none; CDSR_TRANSFER_COMBINE_BLUR_M */
} cdsr_transfer_options_t;

void cdsr_transfer_options_default(cdsr_transfer_options_t *o);

typedef struct {
    int status;
    char message[CDSR_TRANSFER_MESSAGE_MAX];
    char region_type[CDSR_LIBRARY_NAME_MAX];
    cdsr_polygon_t polygon;           /* CCW, simple, clipped to the room (status OK, or TIMED_OUT
                                         with n > 0): where the room cuts the transferred polygon
                                         apart, the largest piece */
    char base_room[CDSR_LIBRARY_NAME_MAX];
    int mapping_rank;                 /* 0 = the base's best mapping */
    double score;                     /* the score bases are compared by: sme_score normalised
                                         (options' score_norm) */
    double sme_score;                 /* the mapping's structural score, as SME gives it */
    int ncorrespondences;
    int ninferences;                  /* the mapping's boundarySegment inferences (every region of
                                         the base's); SME makes no others for a transfer */
    int simple_how;                   /* cdsr_simple_how_t of the polygon */
    int orientation;                  /* the base's orientation variant (orient.h), 0 = as taught */
    bool clipped;                     /* the target had a room polygon to clip to */
    int pieces;                       /* the pieces clipping left, the largest kept (status OK: 1
                                         when whole or unclipped) */
    int nsegments;                    /* the transferred segments, target anchor expressions */
    cdsr_transfer_segment_t segments[CDSR_TRANSFER_MAX_SEGMENTS];
    int bases_tried, mappings_tried;
    int64_t elapsed_us;
    double content;                   /* the region's content disagreement with the base's (status OK) */
    int nascended;                    /* anchor entities mapped to another type of their kind */
    int ncarried;                     /* anchor points carried by the fallback's similarity (0: none) */
    bool foreign_guess;               /* a guess (ncarried or nascended > 0) whose region holds a type
                                         the taught one does not (cdsr_transfer_foreign_content): the
                                         choice takes it only when every answer is one */
    bool drawn;                       /* the teaching was encoded from a drawing
                                         (cdsr_library_region_drawn): the combination is as
                                         large as such answers */
    double drawn_area;                /* a drawn teaching's area in its base (clipped to that room)
                                         times this room's area over the base's, m2; 0 unknown or
                                         not drawn: the combination's second guess at the size */
    char how[512];                    /* which substitutes and fallback the answer used ("" for none);
                                         cdsr_transfer_find's message ends with it */
    int combined;                     /* cdsr_transfer_find: how many bases' answers the polygon combines
                                         (options' combine), 0 when it is the chosen base's own; every
                                         other field is the chosen base's (its segments describe its
                                         own polygon) */
} cdsr_transfer_result_t;

/* The bases cdsr_transfer_find() matches for type in target (base_room
 * NULL or "" for every room that has it), as indices into lib->entries in
 * library order, into sel (room for lib->nentries): every candidate, or
 * with opt->retrieve_k > 0 and more candidates than that, the retrieve_k
 * MAC ranks first (retrieve.h). Returns how many, or -1 out of memory. The
 * evaluation chooses among the same ones. */
int cdsr_transfer_select_bases(const cdsr_library_t *lib, const cdsr_case_t *target, const char *type,
                               const char *base_room, const cdsr_transfer_options_t *opt, int *sel);

/* Finds type in target by analogy with the library (base_room NULL or ""
 * for every room that has it). Returns out->status. */
int cdsr_transfer_find(const cdsr_library_t *lib, const cdsr_case_t *target, const char *type, const char *base_room,
                       const cdsr_transfer_options_t *opt, cdsr_transfer_result_t *out);

/* One base: the entry's region transferred into target, trying its
 * mappings in order. Returns out->status (OK, NO_MAPPING or
 * INTERNAL_ERROR). */
int cdsr_transfer_from_base(const cdsr_library_entry_t *base, const cdsr_library_region_t *region,
                            const cdsr_case_t *target, const cdsr_transfer_options_t *opt,
                            cdsr_transfer_result_t *out);

/* The choice rule among per-base transfers (opt->choice; the query path's
 * and the evaluation's): r[0..n-1] in library order, NULL or a failed one
 * skipped, and a foreign guess (foreign_guess) while any other succeeded. Best score: the highest score / the best score - content_weight
 * x content, ties to the first. Consensus:
 * each successful transfer's agreement is the mean intersection-over-union
 * of its polygon with every other successful one's, weighted by their
 * scores (consensus_power); the highest agreement (plus consensus_own x its
 * own relative score, minus content_weight x content) wins, ties to the first; with fewer than three
 * successes, the best score. agreement (n values, or NULL) receives each
 * one's agreement (0 for failures and under the best-score rule). Returns
 * the chosen index, or -1 when none succeeded. */
int cdsr_transfer_choose(const cdsr_transfer_result_t *const *r, int n, const cdsr_transfer_options_t *opt,
                         double *agreement);

/* The bases' answers combined (beyond the paper; issue 15): of the
 * candidates cdsr_transfer_choose() compares, those whose polygon overlaps
 * r[chosen]'s (the index it returned; every candidate when chosen < 0),
 * each weighted as its vote is there ((score / the best)^consensus_power);
 * the answer is the points covered by the most weight, as many as the
 * weighted median answer covers (a Vorob'ev expectation of a random set,
 * with a robust size; of the drawn answers and their drawn_area when any
 * answer is drawn; transfer_combine.c says why). Made on a raster of
 * CDSR_TRANSFER_COMBINE_GRID cells along the longer side of the voters'
 * bounding box (padded for the votes blurred by opt->combine_blur_m),
 * outlined as one simple polygon (lib/outline.h: the
 * heaviest connected piece, holes filled), then clipped to room as every
 * answer is (NULL or fewer than 3 vertices: not clipped). Returns how many
 * answers were combined (into out, counter-clockwise), or -1 with out
 * empty when fewer than three vote (two that disagree have no majority),
 * the clip leaves nothing, or out of memory. */
#define CDSR_TRANSFER_COMBINE_GRID 128
#define CDSR_TRANSFER_COMBINE_BLUR_M 0.2
int cdsr_transfer_combine(const cdsr_transfer_result_t *const *r, int n, int chosen,
                          const cdsr_transfer_options_t *opt, const cdsr_polygon_t *room, cdsr_polygon_t *out);

/* How much a transferred region's content differs from the taught one's:
 * for each object type (isa) both rooms have, the difference in the share
 * of its objects (anchor centroids) inside the region plus the difference
 * in the distance from the region's centroid to the nearest one over the
 * room's diagonal, averaged over the types; 0 = alike. 0 when either
 * polygon is degenerate or out of memory. */
double cdsr_transfer_content_disagreement(const cdsr_case_t *base, const cdsr_polygon_t *base_region,
                                          const cdsr_case_t *target, const cdsr_polygon_t *found);
/* The same with each room's objects (their centroids and types) read once:
 * a query compares every answer with its taught region, and reading both
 * rooms for each answer took 5.5% of cdsr-bench-transfer's CPU (perf; 1.2%
 * read once). A profile is made from a case (NULL out of memory) and owned
 * by the caller; cdsr_transfer_content_compare gives 0 when either is NULL. */
typedef struct cdsr_transfer_content cdsr_transfer_content_t;
cdsr_transfer_content_t *cdsr_transfer_content_new(const cdsr_case_t *c);
void cdsr_transfer_content_free(cdsr_transfer_content_t *p);
double cdsr_transfer_content_compare(const cdsr_transfer_content_t *base, const cdsr_polygon_t *base_region,
                                     const cdsr_transfer_content_t *target, const cdsr_polygon_t *found);

/* The status's name, "ok", "no-target-case", ... */
const char *cdsr_transfer_status_name(int status);

#endif
