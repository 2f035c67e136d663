/* Loading world files and the type library, freeing, lookups. The parsing
 * itself is in world_parse.c (the lines) and world_resolve.c (the checks
 * after the last line); anchor points on worlds in world_anchor.c. */
#include "world_internal.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

char *cdsr_world_read_file(const char *path, char *err, cdsr_world_status_t *status)
{
    *status = CDSR_WORLD_ERR_IO;
    FILE *f = fopen(path, "rb");
    if (!f) {
        snprintf(err, CDSR_WORLD_ERROR_MAX, "%s: cannot open: %s", path, strerror(errno));
        return NULL;
    }
    char *buf = malloc(CDSR_WORLD_FILE_MAX + 1);
    if (!buf) {
        fclose(f);
        snprintf(err, CDSR_WORLD_ERROR_MAX, "%s: out of memory", path);
        return NULL;
    }
    size_t n = fread(buf, 1, CDSR_WORLD_FILE_MAX + 1, f);
    bool bad = ferror(f);
    fclose(f);
    if (bad) {
        free(buf);
        snprintf(err, CDSR_WORLD_ERROR_MAX, "%s: cannot read", path);
        return NULL;
    }
    if (n > CDSR_WORLD_FILE_MAX) {
        free(buf);
        *status = CDSR_WORLD_ERR_SYNTAX;
        snprintf(err, CDSR_WORLD_ERROR_MAX, "%s:1:1: the file is larger than %d bytes", path, CDSR_WORLD_FILE_MAX);
        return NULL;
    }
    /* A NUL inside would silently end the text early. */
    if (memchr(buf, '\0', n)) {
        size_t at = (size_t)((char *)memchr(buf, '\0', n) - buf);
        int line = 1, col = 1;
        for (size_t i = 0; i < at; i++) {
            if (buf[i] == '\n') {
                line++;
                col = 1;
            } else
                col++;
        }
        free(buf);
        *status = CDSR_WORLD_ERR_SYNTAX;
        snprintf(err, CDSR_WORLD_ERROR_MAX, "%s:%d:%d: a NUL byte, expected text", path, line, col);
        return NULL;
    }
    buf[n] = '\0';
    *status = CDSR_WORLD_OK;
    return buf;
}

static bool readable(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return false;
    fclose(f);
    return true;
}

int cdsr_world_types_locate(const char *world_path, char *out, size_t n)
{
    const char *env = getenv("CDSR_TYPES");
    if (env && env[0]) {
        snprintf(out, n, "%s", env);
        return 0;
    }
    char dir[1024];
    const char *slash = world_path ? strrchr(world_path, '/') : NULL;
    if (slash)
        snprintf(dir, sizeof dir, "%.*s", (int)(slash - world_path), world_path);
    else
        snprintf(dir, sizeof dir, ".");
    char cand[3][1100];
    snprintf(cand[0], sizeof cand[0], "%s/../types.txt", dir);
    snprintf(cand[1], sizeof cand[1], "%s/types.txt", dir);
    snprintf(cand[2], sizeof cand[2], "data/types.txt");
    for (int i = 0; i < 3; i++)
        if (readable(cand[i])) {
            snprintf(out, n, "%s", cand[i]);
            return 0;
        }
    return -1;
}

cdsr_world_status_t cdsr_world_types_load(const char *path, cdsr_world_types_t *out, char *err)
{
    cdsr_world_status_t st;
    memset(out, 0, sizeof *out);
    char *text = cdsr_world_read_file(path, err, &st);
    if (!text)
        return st;
    st = cdsr_world_types_parse(text, path, out, err);
    free(text);
    if (st == CDSR_WORLD_OK)
        snprintf(out->path, sizeof out->path, "%s", path);
    return st;
}

const cdsr_world_type_t *cdsr_world_types_find(const cdsr_world_types_t *types, const char *name)
{
    for (int i = 0; i < types->ntypes; i++)
        if (strcmp(types->types[i].name, name) == 0)
            return &types->types[i];
    return NULL;
}

const char *cdsr_world_types_kind(const cdsr_world_types_t *types, const char *name)
{
    const cdsr_world_type_t *t = types ? cdsr_world_types_find(types, name) : NULL;
    return t && t->kind[0] ? t->kind : NULL;
}

/* The library for a world named path; *lib NULL when none exists. */
static cdsr_world_status_t default_types(const char *path, cdsr_world_types_t **lib, char *err)
{
    *lib = NULL;
    char where[1100];
    if (cdsr_world_types_locate(path, where, sizeof where) != 0)
        return CDSR_WORLD_OK;
    cdsr_world_types_t *t = malloc(sizeof *t);
    if (!t) {
        snprintf(err, CDSR_WORLD_ERROR_MAX, "%s: out of memory", path);
        return CDSR_WORLD_ERR_IO;
    }
    cdsr_world_status_t st = cdsr_world_types_load(where, t, err);
    if (st != CDSR_WORLD_OK) {
        free(t);
        return st;
    }
    *lib = t;
    return CDSR_WORLD_OK;
}

cdsr_world_status_t cdsr_world_parse(const char *text, const char *name, cdsr_world_t **out, char *err)
{
    *out = NULL;
    cdsr_world_types_t *lib;
    cdsr_world_status_t st = default_types(name, &lib, err);
    if (st != CDSR_WORLD_OK)
        return st;
    st = cdsr_world_parse_with_types(text, name, lib, out, err);
    free(lib);
    return st;
}

cdsr_world_status_t cdsr_world_load(const char *path, cdsr_world_t **out, char *err)
{
    *out = NULL;
    cdsr_world_status_t st;
    char *text = cdsr_world_read_file(path, err, &st);
    if (!text)
        return st;
    st = cdsr_world_parse(text, path, out, err);
    free(text);
    return st;
}

void cdsr_world_free(cdsr_world_t *world) { free(world); }

int cdsr_world_find_object(const cdsr_world_t *world, const char *id)
{
    for (int i = 0; i < world->nobjects; i++)
        if (strcmp(world->objects[i].id, id) == 0)
            return i;
    return -1;
}

int cdsr_world_find_group(const cdsr_world_t *world, const char *name)
{
    for (int i = 0; i < world->ngroups; i++)
        if (strcmp(world->groups[i].name, name) == 0)
            return i;
    return -1;
}

const cdsr_world_region_t *cdsr_world_find_region(const cdsr_world_t *world, const char *type)
{
    for (int i = 0; i < world->nregions; i++)
        if (strcmp(world->regions[i].type, type) == 0)
            return &world->regions[i];
    return NULL;
}
