/* The transfer tests' rooms: data/library as cdsr-sme loads it, and a
 * dataset room as the robot perceives it (tools/eval/source.h: the
 * world's true map, QSR of the map alone, so nothing of the world file
 * reaches its case). Each returns 0, or -1 with a message on stderr. */
#ifndef CDSR_TEST_PERCEIVED_H
#define CDSR_TEST_PERCEIVED_H

#include "case.h"
#include "services/sme/library/library.h"

int test_library_load(cdsr_library_t *lib);
/* out (initialised here) is the room of world_path as perceived, the
 * objects drop[0..ndrop-1] left off its map first, as by a tour that never
 * has them in view. */
int test_perceived_room(const char *world_path, const char *const *drop, int ndrop, cdsr_case_t *out);

#endif
