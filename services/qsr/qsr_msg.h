/* MAP message (lcmtypes map_t.lcm, C type cdsr_map_t in cdsr_map_t.h) ->
 * lib/map.h map. The message types and lib/map.h share the names cdsr_map_t
 * and cdsr_map_object_t, so this header names the message by its struct tag
 * and no file includes both headers plainly: qsr_msg.c includes the message
 * header under macro aliases. */
#ifndef CDSR_QSR_MSG_H
#define CDSR_QSR_MSG_H

#include <stddef.h>

#include "map.h"

struct _cdsr_map_t;

/* Fills map from a MAP message (which should have passed
 * cdsr_validate_map). Returns 0, or -1 with why naming the field when a
 * count exceeds the map's bounds or a name does not fit. */
int cdsr_qsr_map_from_msg(const struct _cdsr_map_t *msg, cdsr_map_t *map, char *why, size_t n);

#endif
