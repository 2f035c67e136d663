/* Shared by lib/world*.c only: reading a whole file within the bound. */
#ifndef CDSR_WORLD_INTERNAL_H
#define CDSR_WORLD_INTERNAL_H

#include "world.h"

#define CDSR_WORLD_FILE_MAX (4 << 20)   /* bytes of one world or type file */

/* The file's text, NUL-terminated, for the caller to free(); NULL with err
 * set when it cannot be read or exceeds CDSR_WORLD_FILE_MAX. */
char *cdsr_world_read_file(const char *path, char *err, cdsr_world_status_t *status);

#endif
