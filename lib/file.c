#include "file.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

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

int cdsr_file_install_path(const char *rel, char *out, size_t n)
{
    char exe[4096];
    ssize_t len = readlink("/proc/self/exe", exe, sizeof exe - 1);
    if (len <= 0 || (size_t)len >= sizeof exe - 1)
        return -1;
    exe[len] = '\0';
    /* exe is PREFIX/build/bin/NAME (or PREFIX/bin/NAME installed): PREFIX is
     * two directories up from the program's directory. */
    for (int up = 0; up < 3; up++) {
        char *slash = strrchr(exe, '/');
        if (!slash)
            return -1;
        *slash = '\0';
    }
    int w = snprintf(out, n, "%s/%s", exe[0] ? exe : "", rel);
    return w < 0 || (size_t)w >= n ? -1 : 0;
}
