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

int cdsr_file_install_path_of(const char *exe, const char *rel, char *out, size_t n)
{
    char dir[4096];
    int w = snprintf(dir, sizeof dir, "%s", exe);
    if (w < 0 || (size_t)w >= sizeof dir)
        return -1;
    char *slash = strrchr(dir, '/'); /* the program's directory */
    if (!slash)
        return -1;
    *slash = '\0';
    /* PREFIX/build/bin/NAME (the checkout), PREFIX/build/san-address/bin/NAME
     * (a sanitizer build) or PREFIX/bin/NAME (installed): the nearest
     * ancestor of the program's directory that holds rel is PREFIX. Two up
     * when none does, so that the error names the checkout's path. */
    char fallback[4096] = "";
    for (int up = 1; up <= 3; up++) {
        slash = strrchr(dir, '/');
        if (!slash)
            break;
        *slash = '\0';
        w = snprintf(out, n, "%s/%s", dir, rel);
        if (w < 0 || (size_t)w >= n)
            return -1;
        if (up == 2)
            snprintf(fallback, sizeof fallback, "%s", out);
        if (access(out, F_OK) == 0)
            return 0;
    }
    if (!fallback[0])
        return -1;
    w = snprintf(out, n, "%s", fallback);
    return w < 0 || (size_t)w >= n ? -1 : 0;
}

int cdsr_file_install_path(const char *rel, char *out, size_t n)
{
    char exe[4096];
    ssize_t len = readlink("/proc/self/exe", exe, sizeof exe - 1);
    if (len <= 0 || (size_t)len >= sizeof exe - 1)
        return -1;
    exe[len] = '\0';
    return cdsr_file_install_path_of(exe, rel, out, n);
}
