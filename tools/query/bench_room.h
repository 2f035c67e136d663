/* A paper-size classroom for the query benchmark: a grid of desks, their
 * group and the room, the directional relations between grid neighbours
 * with Eq. 1 strengths, the anchor table (lib/anchor.h) and, for a base,
 * the taught FrontRegion of the SME benchmark cases (five segments from the
 * room's left wall to the desk group's left side). The paper's top room
 * has 8 desks (2 x 4); its target, 6 (2 x 3). */
#ifndef CDSR_BENCH_ROOM_H
#define CDSR_BENCH_ROOM_H

#include <stdbool.h>

#include "case.h"

/* Fills c (initialised here). Returns 0, or -1 when a case bound is hit. */
int cdsr_bench_classroom(cdsr_case_t *c, int rows, int cols, const char *desk_prefix, const char *room,
                         const char *group, bool with_region);

#endif
