/* Inside the transfer: the cache of parsed SME cases (transfer.h). */
#ifndef CDSR_TRANSFER_CACHE_H
#define CDSR_TRANSFER_CACHE_H

#include "sme.h"
#include "transfer.h"

/* The SME case of a base (its room facts plus that region's, turned by
 * orientation variant, orient.h; r is the region as taught), from the cache
 * when it holds it for this library generation, else built (and kept when
 * cache is not NULL). *owned says whether the caller must free it. */
int cdsr_transfer_base_case(cdsr_transfer_cache_t *cache, long generation, const cdsr_library_entry_t *e,
                            const cdsr_library_region_t *r, int variant, const cdsr_sme_case_t **out, bool *owned,
                            char *err);
/* Makes room for n more base cases of this library generation (dropping
 * the kept ones when fewer slots are free), so that n cases fetched in a
 * row all stay valid until used; false when n cannot fit. NULL cache:
 * nothing (true). */
bool cdsr_transfer_cache_reserve(cdsr_transfer_cache_t *cache, long generation, int n);
/* The same for the target with (regionType <fresh> type) added; key 0 is
 * never cached. */
int cdsr_transfer_target_case(cdsr_transfer_cache_t *cache, int64_t key, const cdsr_case_t *target, const char *type,
                              const cdsr_sme_case_t **out, bool *owned, char *err);
/* Builds the target's SME case (what the cache keeps). */
int cdsr_transfer_make_target(const cdsr_case_t *target, const char *type, cdsr_sme_case_t **out, char *err);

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

/* The cache's retrieval index (retrieve.h), made at the first call;
 * NULL without a cache or out of memory. Owned by the cache. */
struct cdsr_retrieve_index;
struct cdsr_retrieve_index *cdsr_transfer_cache_index(cdsr_transfer_cache_t *cache);

#endif
