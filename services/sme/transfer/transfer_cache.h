/* Inside the transfer: the cache of parsed SME cases (transfer.h). */
#ifndef CDSR_TRANSFER_CACHE_H
#define CDSR_TRANSFER_CACHE_H

#include "orient.h"
#include "services/sme/engine/sme.h"
#include "transfer.h"

/* The SME case of a base, the same for each of its region types: its room
 * facts and every taught region's, turned by orientation variant
 * (orient.h), with the kind facts of every region's anchor entities. The
 * cache's for this library generation, or NULL (cache NULL too). */
const cdsr_sme_case_t *cdsr_transfer_cached_base(cdsr_transfer_cache_t *cache, long generation,
                                                 const cdsr_library_entry_t *e, int variant);
/* The same case built (and compacted) into *out, the caller's: 0, or an
 * SME error code with err. Reads only its arguments, so a matching thread
 * may build the case it matches (building them one after another before
 * the threads started was an eighth of a large room's first query). */
int cdsr_transfer_make_base(const cdsr_library_entry_t *e, int variant, const cdsr_world_types_t *kinds,
                            cdsr_sme_case_t **out, char *err);
/* Offers a case made by cdsr_transfer_make_base to the cache: true when
 * kept (the cache then owns it), false when the budget refuses it (the
 * next reserve then makes room) or cache is NULL. Not thread-safe. */
bool cdsr_transfer_offer_base(cdsr_transfer_cache_t *cache, long generation, const cdsr_library_entry_t *e,
                              int variant, cdsr_sme_case_t *c);
/* Makes room for n more base cases of this library generation (dropping
 * the kept ones when fewer slots are free), so that n cases fetched in a
 * row all stay valid until used; false when n cannot fit. NULL cache:
 * nothing (true). */
bool cdsr_transfer_cache_reserve(cdsr_transfer_cache_t *cache, long generation, int n);
/* The same for the target: its facts without any region facts of its
 * own, with its kind facts; key 0 is never cached. */
int cdsr_transfer_target_case(cdsr_transfer_cache_t *cache, int64_t key, const cdsr_case_t *target,
                              const cdsr_world_types_t *kinds, const cdsr_sme_case_t **out, bool *owned, char *err);
/* How many kind facts the target's SME case has
 * (cdsr_transfer_count_kind_facts): counted when the cache made the case
 * of key, else counted now. Only reads the cache, so the plans' threads may
 * call it (nothing writes the cache while they run). */
int cdsr_transfer_target_kind_facts(const cdsr_transfer_cache_t *cache, int64_t key, const cdsr_case_t *target,
                                    const cdsr_world_types_t *kinds);
/* Builds the target's SME case (what the cache keeps). */
int cdsr_transfer_make_target(const cdsr_case_t *target, const cdsr_world_types_t *kinds, cdsr_sme_case_t **out,
                              char *err);

/* A base's match, in one orientation, against the target of key
 * (transfer_variant.c): the other region types of the room read their
 * regions off the same mappings. Kept per (library generation, target key,
 * base, variant, and the options that change a match), for the latest key
 * and library generation only: a new one drops the others, and nothing else
 * is dropped, so a match looked up stays valid until a query about another
 * room or library. Lookup returns
 * NULL on a miss; keep takes res when it returns true, else res stays the
 * caller's (key 0, or the table full). Not thread-safe: the plans look up
 * before their threads start and keep after they end. */
const cdsr_sme_result_t *cdsr_transfer_cached_match(cdsr_transfer_cache_t *cache, long generation, int64_t key,
                                                    const char *entry, int variant,
                                                    const cdsr_transfer_options_t *opt);
bool cdsr_transfer_keep_match(cdsr_transfer_cache_t *cache, long generation, int64_t key, const char *entry,
                              int variant, const cdsr_transfer_options_t *opt, cdsr_sme_result_t *res);
/* How many matches were offered to cdsr_transfer_keep_match, kept or not
 * (each one SME ran). */
long cdsr_transfer_cache_matches_made(const cdsr_transfer_cache_t *cache);

/* Kinds of things (transfer_kinds.c). (isaKind E KIND) added to c for each
 * of its (isa E T) whose T has a kind, E an anchor entity of one of the
 * nonly regions only when only is not NULL (a base: only an anchor may be
 * stood in for): 0, or -1 when c is full. */
int cdsr_transfer_add_kind_facts(const cdsr_world_types_t *kinds, const cdsr_library_region_t *only, int nonly,
                                 cdsr_case_t *c);
/* How many facts cdsr_transfer_add_kind_facts adds to c (c unchanged), or
 * -1 out of memory. */
int cdsr_transfer_count_kind_facts(const cdsr_world_types_t *kinds, const cdsr_library_region_t *only, int nonly,
                                   const cdsr_case_t *c);
/* Whether types a and b differ but share a kind. */
bool cdsr_transfer_same_kind(const cdsr_world_types_t *kinds, const char *a, const char *b);
/* An entity's first (isa E T) type in c into out (n bytes): 0, or -1 when
 * it has none. */
int cdsr_transfer_case_type(const cdsr_case_t *c, const char *entity, char *out, size_t n);

/* The fallback (transfer_fallback.c): the segments of turned (the region
 * as orientation variant `variant` names it; taught, as taught) under
 * mapping m, each endpoint the mapped entity's anchor in target where it
 * has one, else the taught point in base carried through a similarity
 * (mirrored when the variant is) fitted to the mapped objects nearest it,
 * or, where they fit none, moved with the nearest one. 0 with *carried
 * distinct points carried (*reanchored of them moved with the nearest
 * object) and *fitted the most pairs a fit used, or -1 with why. */
int cdsr_transfer_fallback_segments(const cdsr_sme_mapping_t *m, const cdsr_library_region_t *turned,
                                    const cdsr_library_region_t *taught, const cdsr_case_t *base,
                                    const cdsr_case_t *target, int variant, cdsr_transfer_segment_t *segs,
                                    int *carried, int *fitted, int *reanchored, char *why, size_t whylen);
/* The fallback's content check: 1 (why says which) when found holds (by
 * centroid) an object of a type the base room has but its taught region
 * holds none of, nor of that type's kind (kinds may be NULL); else 0.
 * Groups (entities with groupMember facts) are left to their members. A
 * region carried through a loose fit must not reach over objects that do
 * not define it (the kitchen's wedge across the living room). Out of
 * memory it is 1 too: a check not made is not passed. */
int cdsr_transfer_foreign_content(const cdsr_case_t *base, const cdsr_polygon_t *taught, const cdsr_case_t *target,
                                  const cdsr_polygon_t *found, const cdsr_world_types_t *kinds, char *why,
                                  size_t whylen);

/* Whole answers of cdsr_transfer_find, per (library generation, target
 * key, region type, base room, every option that changes the answer), so a
 * query repeated on an unchanged room is answered at once. Key 0 is never
 * cached. Lookup copies into out and returns true on a hit. */
bool cdsr_transfer_cached_result(cdsr_transfer_cache_t *cache, long generation, int64_t key, const char *type,
                                 const char *base_room, const cdsr_transfer_options_t *opt,
                                 cdsr_transfer_result_t *out);
void cdsr_transfer_keep_result(cdsr_transfer_cache_t *cache, long generation, int64_t key, const char *type,
                               const char *base_room, const cdsr_transfer_options_t *opt,
                               const cdsr_transfer_result_t *r);

/* A base's skeleton scores (orient_skeleton.h) against the target of key,
 * per (library generation, target key, base, use_strengths): the other
 * region types of a room rank the same bases' orientations the same way.
 * Key 0 is never cached. Lookup copies into score and returns true on a
 * hit. */
bool cdsr_transfer_cached_skeleton(cdsr_transfer_cache_t *cache, long generation, int64_t key, const char *entry,
                                   bool use_strengths, double score[CDSR_ORIENT_NVARIANTS]);
void cdsr_transfer_keep_skeleton(cdsr_transfer_cache_t *cache, long generation, int64_t key, const char *entry,
                                 bool use_strengths, const double score[CDSR_ORIENT_NVARIANTS]);

/* The cache's retrieval index (retrieve.h), made at the first call;
 * NULL without a cache or out of memory. Owned by the cache. */
struct cdsr_retrieve_index;
struct cdsr_retrieve_index *cdsr_transfer_cache_index(cdsr_transfer_cache_t *cache);

#endif
