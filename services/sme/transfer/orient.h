/* A taught room turned any way: the 8 orientations of the dihedral group of
 * the square (4 rotations by 90 degrees, each with or without a mirror),
 * applied to a case by relabelling its directional vocabulary, no geometry.
 *
 * Why: the paper's directions are absolute (its Conclusion: "a reliance on
 * the initial orientation of a room in a global coordinate frame"), so a
 * base whose front is at its left wall transfers "left wall" to a target
 * whose front is at the top. Turning the base's frame by 90 degrees or
 * mirroring it permutes the 8 directional predicates exactly (Eq. 1 measures
 * the angle to the canonical vector, which turns with the frame, so the
 * strengths are unchanged) and permutes the 12 anchor functions of
 * lib/anchor.h exactly (a function is a band direction and a pick direction
 * or Mid; both turn with the frame, and anchor.h's 5% band and tie rule are
 * symmetric). So the variant's facts are the facts cdsr-qsr would extract
 * from the turned room, and its boundarySegment anchors name the same
 * points of the turned room. The facing attributes (xMinusYZeroFacing E,
 * qsr.h) turn as their direction does.
 *
 * Variant v (0..7): mirror x -> -x when v >= 4, then rotate counter-
 * clockwise by (v & 3) x 90 degrees. Variant 0 is the identity.
 *
 * No allocation except where a function says; nothing to free. */
#ifndef CDSR_ORIENT_H
#define CDSR_ORIENT_H

#include <stdbool.h>
#include <stddef.h>

#include "case.h"
#include "geom.h"
#include "services/sme/library/library.h"

#define CDSR_ORIENT_NVARIANTS 8

/* The variant's name: "identity", "rot90", "rot180", "rot270", "mirror",
 * "mirror-rot90", ...; NULL out of range. */
const char *cdsr_orient_variant_name(int v);
/* p turned by variant v (the geometry the relabelling stands for). */
cdsr_vec2_t cdsr_orient_point(int v, cdsr_vec2_t p);
/* The 8 directional predicates, by the angle of their canonical vector:
 * index k is 45k degrees (0 xPlusYZero, 1 xPlusYPlus, 2 xZeroYPlus, ...,
 * 7 xPlusYMinus). The name of index k, NULL out of range; the index of a
 * name, -1 when it is not one. */
const char *cdsr_orient_direction_name(int k);
int cdsr_orient_direction_index(const char *name);
/* A directional predicate's, facing attribute's or anchor function's name
 * under variant v, or NULL when name is none of these (so it does not
 * turn). */
const char *cdsr_orient_name(int v, const char *name);
/* in with every directional token (a maximal run of [A-Za-z0-9_.-])
 * renamed: 0, or -1 when out (outlen bytes) is too short. */
int cdsr_orient_text(int v, const char *in, char *out, size_t outlen);
/* Every fact of c renamed in place (anchors and room polygon untouched:
 * SME sees facts only). 0, or -1 when a renamed fact would not fit (it
 * cannot: names map to names of equal-or-near length; checked anyway). */
int cdsr_orient_case(int v, cdsr_case_t *c);
/* The region with its boundary anchors renamed, into out's own segment
 * storage (room for in's; out may be in); 0 or -1 (too long). */
int cdsr_orient_region(int v, const cdsr_library_region_t *in, cdsr_library_region_t *out);
/* Whether any fact of c is directional (no variant but 0 can differ
 * otherwise). */
bool cdsr_orient_case_has_directions(const cdsr_case_t *c);

/* A cheap structural pre-score of the variants, to spare SME the ones
 * that cannot win: a case's profile is, per pair of entity types (from its
 * (isa E T) facts; "" for an untyped entity), the summed strengths of its
 * directional facts in each of the 8 directions. A variant's pre-score is
 * the histogram intersection of the turned base profile with the target
 * profile: sum over type pairs and directions k of
 * min(base[k], target[turn(k)]). Typed pairs make it tell a turn from its
 * opposite (desks below the whiteboard, not above it), which SME's
 * mapping of the same facts would reward. Allocated; free with
 * cdsr_orient_profile_free. */
typedef struct cdsr_orient_profile cdsr_orient_profile_t;
/* The profile of c's facts, or NULL out of memory (or past 64 KB of
 * distinct type names, which no room comes near). */
cdsr_orient_profile_t *cdsr_orient_profile_new(const cdsr_case_t *c);
void cdsr_orient_profile_free(cdsr_orient_profile_t *p);
/* The summed strengths of the profile: a pre-score is at most the smaller
 * of the two cases' masses, so pre-score / the larger mass compares bases
 * of different sizes (1: the same directional structure). */
double cdsr_orient_profile_mass(const cdsr_orient_profile_t *p);
/* The pre-score of every variant, and the variants best first (ties to
 * the lower variant) in order. */
void cdsr_orient_rank(const cdsr_orient_profile_t *base, const cdsr_orient_profile_t *target,
                      double score[CDSR_ORIENT_NVARIANTS], int order[CDSR_ORIENT_NVARIANTS]);

#endif
