#include "source.h"

#include <stdio.h>
#include <string.h>

#include "services/qsr/qsr.h"

const char *cdsr_eval_source_name(cdsr_eval_source_t s)
{
    return s == CDSR_EVAL_SOURCE_PIPELINE ? "pipeline" : "truth";
}

int cdsr_eval_source_parse(const char *name, cdsr_eval_source_t *out)
{
    if (strcmp(name, "truth") == 0) *out = CDSR_EVAL_SOURCE_TRUTH;
    else if (strcmp(name, "pipeline") == 0) *out = CDSR_EVAL_SOURCE_PIPELINE;
    else return -1;
    return 0;
}

int cdsr_eval_map(const cdsr_world_t *world, cdsr_eval_source_t source, const cdsr_eval_pipeline_options_t *po,
                  cdsr_map_t *map, char *err, size_t errlen)
{
    if (source == CDSR_EVAL_SOURCE_PIPELINE) {
        cdsr_eval_pipeline_options_t def;
        if (!po) {
            cdsr_eval_pipeline_options_default(&def);
            po = &def;
        }
        return cdsr_eval_pipeline_map(world, po, map, NULL, err, errlen);
    }
    memset(map, 0, sizeof *map);
    if (cdsr_map_from_world(map, world) != 0) {
        snprintf(err, errlen, "%s: the world exceeds a map bound (lib/map.h)", world->path);
        return -1;
    }
    return 0;
}

static int extract(const char *path, const cdsr_map_t *map, const cdsr_qsr_options_t *opt, cdsr_case_t *out,
                   char *err, size_t errlen)
{
    cdsr_case_init(out);
    char qerr[CDSR_QSR_ERROR_MAX] = "";
    if (cdsr_qsr_extract(map, opt, out, NULL, qerr) != 0) {
        snprintf(err, errlen, "%s: QSR: %s", path, qerr);
        cdsr_case_clear(out);
        cdsr_case_init(out);
        return -1;
    }
    return 0;
}

int cdsr_eval_case_of_map(const cdsr_world_t *world, const cdsr_map_t *map, cdsr_case_t *out, char *err,
                          size_t errlen)
{
    cdsr_qsr_options_t opt;
    cdsr_qsr_options_from_world(&opt, world);
    return extract(world->path, map, &opt, out, err, errlen);
}

int cdsr_eval_target_case_of_map(const char *path, const cdsr_map_t *map, cdsr_case_t *out, char *err,
                                 size_t errlen)
{
    cdsr_qsr_options_t opt;
    cdsr_qsr_options_default(&opt);
    return extract(path, map, &opt, out, err, errlen);
}
