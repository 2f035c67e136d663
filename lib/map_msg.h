/* MAP message (lcmtypes/map_msg_t.lcm, cdsr_map_msg_t) -> lib/map.h map. */
#ifndef CDSR_MAP_MSG_H
#define CDSR_MAP_MSG_H

#include <stddef.h>

#include "cdsr_map_msg_t.h"
#include "map.h"

/* Fills map from a MAP message (which should have passed
 * cdsr_validate_map). Returns 0, or -1 with why naming the field when a
 * count exceeds the map's bounds or a name does not fit. */
int cdsr_map_from_msg(const cdsr_map_msg_t *msg, cdsr_map_t *map, char *why, size_t n);

#endif
