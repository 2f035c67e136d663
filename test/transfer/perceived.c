#include "perceived.h"

#include <stdio.h>
#include <string.h>

#include "tools/eval/source.h"

int test_library_load(cdsr_library_t *lib)
{
    char err[CDSR_LIBRARY_ERROR_MAX] = "";
    cdsr_library_init(lib);
    if (cdsr_library_load(lib, "data/library", err, sizeof err) != CDSR_LIBRARY_OK) {
        fprintf(stderr, "data/library: %s\n", err);
        return -1;
    }
    return 0;
}

static int drop_object(cdsr_map_t *m, const char *id)
{
    for (int i = 0; i < m->nobjects; i++)
        if (strcmp(m->objects[i].id, id) == 0) {
            m->objects[i] = m->objects[--m->nobjects];
            return 0;
        }
    return -1;
}

int test_perceived_room(const char *world_path, const char *const *drop, int ndrop, cdsr_case_t *out)
{
    char err[CDSR_WORLD_ERROR_MAX] = "";
    cdsr_case_init(out);
    cdsr_world_t *w = NULL;
    if (cdsr_world_load(world_path, &w, err) != CDSR_WORLD_OK) {
        fprintf(stderr, "%s\n", err);
        return -1;
    }
    cdsr_map_t *map = cdsr_map_new();
    int rc = map ? cdsr_eval_map(w, CDSR_EVAL_SOURCE_TRUTH, NULL, map, err, sizeof err) : -1;
    for (int i = 0; rc == 0 && i < ndrop; i++)
        if (drop_object(map, drop[i]) != 0) {
            snprintf(err, sizeof err, "%s: no object %s", world_path, drop[i]);
            rc = -1;
        }
    if (rc == 0)
        rc = cdsr_eval_target_case_of_map(w->path, map, out, err, sizeof err);
    if (rc != 0)
        fprintf(stderr, "%s\n", err);
    cdsr_map_free(map);
    cdsr_world_free(w);
    return rc;
}
