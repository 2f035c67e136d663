/* MAC/FAC retrieval's MAC stage (Forbus, Gentner & Law 1995; the paper's
 * missing "mechanism to retrieve relevant rooms from memory"): a cheap,
 * non-structural content vector per case, so that a query runs SME (FAC)
 * on the few library rooms most like the target instead of on all.
 *
 * A case's content vector counts, from its facts (region facts excluded):
 *   - each entity type, (isa E T) -> "isa T";
 *   - each relational fact by its functor and its arguments' types,
 *     (F A B) -> "F type(A) type(B)", weighted by its strength (1 without).
 * A directional predicate (orient.h) counts as one functor "dir", so a
 * room turned or mirrored has the same vector: the orientation is the
 * orientation pre-score's job. The vector is scaled to unit length; the
 * similarity of two cases is
 *     (cosine of the vectors + the best orientation pre-score / the larger
 *      profile mass) / 2,
 * both parts in [0, 1], so 1 for a case against itself or its turned copy.
 *
 * A retrieval index keeps each library entry's vector and orientation
 * profile, computed once per entry (an entry is new at every load and
 * teach: cdsr_library_entry_t's version), and ranks the entries that have
 * a region type by similarity to a target.
 *
 * Ownership: vectors and indexes are allocated here and freed by their
 * _free; an index holds no pointer into a library between calls except to
 * compare entries. Not thread-safe. No LCM, no SME. */
#ifndef CDSR_RETRIEVE_H
#define CDSR_RETRIEVE_H

#include <stdbool.h>

#include "case.h"
#include "services/sme/library/library.h"

typedef struct cdsr_retrieve_vec cdsr_retrieve_vec_t;

/* The content vector and orientation profile of c's facts, or NULL out of
 * memory. */
cdsr_retrieve_vec_t *cdsr_retrieve_vec_new(const cdsr_case_t *c);
void cdsr_retrieve_vec_free(cdsr_retrieve_vec_t *v);
/* Distinct features of the vector (for tests). */
int cdsr_retrieve_vec_nfeatures(const cdsr_retrieve_vec_t *v);
/* The cosine part alone, in [0, 1]. */
double cdsr_retrieve_cosine(const cdsr_retrieve_vec_t *a, const cdsr_retrieve_vec_t *b);
/* The similarity above, in [0, 1]. */
double cdsr_retrieve_similarity(const cdsr_retrieve_vec_t *base, const cdsr_retrieve_vec_t *target);

typedef struct cdsr_retrieve_index cdsr_retrieve_index_t;
cdsr_retrieve_index_t *cdsr_retrieve_index_new(void);
void cdsr_retrieve_index_free(cdsr_retrieve_index_t *x);

/* Brings the index up to lib: a vector for every entry it has not seen
 * (by entry and version), the others kept. 0, or -1 out of memory (the
 * index is then empty). Cheap when lib's generation is unchanged. */
int cdsr_retrieve_index_sync(cdsr_retrieve_index_t *x, const cdsr_library_t *lib);

/* The orientation profile (orient.h) the index keeps for library entry e
 * (that entry, that version), or NULL when it has none (the caller makes
 * its own). Owned by the index, valid until its next sync. */
struct cdsr_orient_profile;
const struct cdsr_orient_profile *cdsr_retrieve_index_profile(const cdsr_retrieve_index_t *x,
                                                              const cdsr_library_entry_t *e);

/* One ranked entry. */
typedef struct {
    int entry;          /* index into lib->entries */
    double similarity;  /* cdsr_retrieve_similarity(entry's room, target) */
} cdsr_retrieve_hit_t;

/* Whether lib->entries[i] may be ranked (the query's candidate rule). */
typedef bool (*cdsr_retrieve_filter_fn)(const cdsr_library_entry_t *e, void *user);

/* The entries of lib (synced first) that pass filter (NULL: all), ranked
 * by similarity to target, best first, ties to library order: up to max
 * hits into hits. Returns how many entries passed (may exceed max), or -1
 * out of memory. */
int cdsr_retrieve_rank(cdsr_retrieve_index_t *x, const cdsr_library_t *lib, const cdsr_retrieve_vec_t *target,
                       cdsr_retrieve_filter_fn filter, void *user, cdsr_retrieve_hit_t *hits, int max);

#endif
