#include "file.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int cdsr_file_read(const char *path, size_t max_bytes, char **out, size_t *len, char *err, size_t errlen)
{
    *out = NULL;
    *len = 0;
    FILE *f = fopen(path, "rb");
    if (!f) {
        snprintf(err, errlen, "%s: %s", path, strerror(errno));
        return CDSR_FILE_EIO;
    }
    size_t cap = 65536, n = 0;
    char *buf = malloc(cap);
    int rc = buf ? CDSR_FILE_OK : CDSR_FILE_ENOMEM;
    while (rc == CDSR_FILE_OK) {
        n += fread(buf + n, 1, cap - n - 1, f);
        if (n > max_bytes) {
            rc = CDSR_FILE_ETOOBIG;
            break;
        }
        if (n < cap - 1)
            break;
        char *nb = realloc(buf, cap * 2);
        if (!nb) {
            rc = CDSR_FILE_ENOMEM;
            break;
        }
        buf = nb;
        cap *= 2;
    }
    if (rc == CDSR_FILE_OK && ferror(f))
        rc = CDSR_FILE_EIO;
    fclose(f);
    if (rc != CDSR_FILE_OK) {
        free(buf);
        if (rc == CDSR_FILE_ETOOBIG)
            snprintf(err, errlen, "%s: larger than %zu bytes", path, max_bytes);
        else
            snprintf(err, errlen, "%s: %s", path, rc == CDSR_FILE_EIO ? "read error" : "out of memory");
        return rc;
    }
    buf[n] = '\0';
    *out = buf;
    *len = n;
    return CDSR_FILE_OK;
}
