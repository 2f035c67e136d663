/* Reading a whole file into memory, with a size bound, for the readers of
 * datasets and cases. Ownership: *out is the caller's, freed with free(). */
#ifndef CDSR_FILE_H
#define CDSR_FILE_H

#include <stddef.h>

typedef enum {
    CDSR_FILE_OK = 0,
    CDSR_FILE_EIO = -1,      /* cannot open or read it */
    CDSR_FILE_ETOOBIG = -2,  /* longer than max_bytes */
    CDSR_FILE_ENOMEM = -3,
} cdsr_file_status_t;

/* Reads path into a new NUL-terminated buffer *out of *len bytes (the NUL
 * not counted). On an error *out is NULL and err (errlen bytes) says
 * "path: why". */
int cdsr_file_read(const char *path, size_t max_bytes, char **out, size_t *len, char *err, size_t errlen);

/* The path of rel (e.g. "data/library") in the installation the running
 * program belongs to, so that defaults do not depend on the working
 * directory: in the nearest of the program's directory's three ancestors
 * that has rel (build/bin/../.., build/san-address/bin/../../.., or
 * bin/.. installed), else in its parent's parent. Returns 0, or -1 when
 * /proc/self/exe cannot be read or out (n bytes) is too small. */
int cdsr_file_install_path(const char *rel, char *out, size_t n);
/* The same for the program at path exe. */
int cdsr_file_install_path_of(const char *exe, const char *rel, char *out, size_t n);

#endif
