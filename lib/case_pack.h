/* A case packed for keeping: the same facts, anchors and room polygon in
 * a fifth to a ninth of the memory, for a library of a thousand rooms of which
 * a query reads a few (cdsr-sme keeps the others packed: library.h).
 *
 * The packing is exact: unpacking gives a case equal to the packed one
 * (cdsr_case_equal) with the same fact lines and columns, or packing
 * refuses. Symbols (functors, entities, anchor functions) are stored once
 * a case and facts as their token numbers, in the spacing DESIGN.md's
 * notation writes ("(f a (g b))"); a fact written otherwise is kept as its
 * text. Coordinates and strengths are stored once each value. The whole
 * is then deflated (zlib): the anchors' points and symbols repeat.
 *
 * Ownership: cdsr_case_pack returns a block the caller frees with
 * cdsr_case_pack_free; it holds no pointer into the case it came from. */
#ifndef CDSR_CASE_PACK_H
#define CDSR_CASE_PACK_H

#include <stddef.h>

#include "case.h"

typedef struct cdsr_case_pack cdsr_case_pack_t;

/* c packed, or NULL out of memory. */
cdsr_case_pack_t *cdsr_case_pack(const cdsr_case_t *c);
/* out (initialised here) becomes the packed case, compacted
 * (cdsr_case_compact). 0, or -1 out of memory (out then empty). */
int cdsr_case_unpack(const cdsr_case_pack_t *p, cdsr_case_t *out);
/* The bytes the pack holds. */
size_t cdsr_case_pack_bytes(const cdsr_case_pack_t *p);
void cdsr_case_pack_free(cdsr_case_pack_t *p);

#endif
