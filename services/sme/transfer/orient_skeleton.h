/* A room's skeleton, and a base's orientations ranked by SME on skeletons.
 *
 * Why: which of a base's 8 orientations is matched decides at which end of
 * the target its region lands. The pre-score (orient.h) sums every
 * directional fact, and in a classroom most of them are among desks and
 * chairs, whose grid looks alike from either end: the front of
 * classroom-islands24 and classroom-u12 was answered at their back (truth
 * maps, Front p .05 and .03). What tells the ends apart are the things a
 * room has one or two of (the whiteboard, the teacher's desk, a cupboard,
 * a door-side bin) and the groups the repeated furniture forms (its rows
 * and blocks). The skeleton keeps just those: every fact of the case but
 * the region facts and those naming an entity of a type the case has
 * CDSR_SKELETON_REPEATS or more of. SME matches the base's skeleton,
 * turned each way, against the target's, and the orientations whose
 * skeletons match best are the ones matched whole.
 *
 * Three, not two: a room's pairs (two cupboards, two bins) are landmarks
 * as often as not, and dropping them too lost what they told (truth maps,
 * one orientation matched whole: p .78 r .62 with 3, .70 / .55 with 2).
 * Nor "every member of a group": a perceived group of two cupboards then
 * hides both (.70 / .57). */
#ifndef CDSR_ORIENT_SKELETON_H
#define CDSR_ORIENT_SKELETON_H

#include <stdbool.h>

#include "case.h"
#include "orient.h"
#include "services/sme/engine/sme.h"

#define CDSR_SKELETON_REPEATS 3

/* c's skeleton into out (initialised here; the caller clears it): 0, or -1
 * out of memory (out is then empty). Facts keep their strengths. */
int cdsr_skeleton_make(const cdsr_case_t *c, cdsr_case_t *out);
/* The same as an SME case (variant 0), or NULL out of memory or when SME
 * refuses it. Free with cdsr_sme_case_free. */
cdsr_sme_case_t *cdsr_skeleton_sme_case(const cdsr_case_t *c);
/* score[v]: the best mapping's score (SME, one mapping, use_strengths as
 * the transfer's) of base's skeleton turned by variant v against
 * target_skeleton (cdsr_skeleton_sme_case of the target); 0 where SME
 * finds none. 0; 1, every score 0, when the skeleton keeps more than half
 * of base's facts; -1, every score 0, when it cannot be made.
 *
 * Why half: a skeleton that keeps most of the case (a studio's, where
 * little repeats: 61 of 83 facts to 160 of 185 here) is no other view of
 * the room than the whole case, and SME on it costs about what the whole
 * match does, eight times over; the classrooms', labs' and meeting rooms'
 * keep 2 to 44%. (Truth maps: p .803 r .629 ranking every base, .804 /
 * .631 so; the studios' answers as with the pre-score.) */
int cdsr_skeleton_scores(const cdsr_case_t *base, const cdsr_sme_case_t *target_skeleton, bool use_strengths,
                         double score[CDSR_ORIENT_NVARIANTS]);
/* order[] (the 8 variants, the pre-score's best first) sorted by score,
 * best first; equal scores keep their order. */
void cdsr_skeleton_order(const double score[CDSR_ORIENT_NVARIANTS], int order[CDSR_ORIENT_NVARIANTS]);
/* How many of the first max (1..8) of order[] (sorted by
 * cdsr_skeleton_order) score at least (1 - near) x the first's: at least
 * 1, and max when the first scores 0 (nothing was ranked).
 *
 * Why: the whole match of an orientation costs about eight skeleton
 * matches, and one whose skeleton matches clearly worse than the best
 * rarely wins it. The scores of the runners-up fall off with no gap
 * (second / best over 529 classroom, lab and meeting pairs here: median
 * .98, a tenth below .89), so where to stop is a choice: within 3%,
 * truth maps p .804 r .631 -> .795 / .628 and the first answer twice as
 * fast; within 10%, .794 / .629 and a quarter faster; the rooms kept out
 * of tuning the same all three ways (.81 / .65). The default, 10% since
 * cases say which way things face, is transfer.c's orient_near. */
int cdsr_skeleton_near(const double score[CDSR_ORIENT_NVARIANTS], const int order[CDSR_ORIENT_NVARIANTS], int max,
                       double near);

#endif
