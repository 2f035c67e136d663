#include "figure.h"

#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "png_stack.h"
#include "report.h"
#include "tools/render/render.h"

int cdsr_eval_figure(const cdsr_eval_instance_view_t *v, cdsr_eval_source_t source, const char *dir, char *path,
                     size_t pathlen, char *err, size_t errlen)
{
    const cdsr_world_t *tw = v->target->world;
    snprintf(path, pathlen, "%s/%s-%s.png", dir, tw->name, v->region_type);
    char top_path[1100], bottom_path[1100], rerr[CDSR_RENDER_ERROR_MAX] = "";
    snprintf(top_path, sizeof top_path, "%s/.%s-%s.base.png", dir, tw->name, v->region_type);
    snprintf(bottom_path, sizeof bottom_path, "%s/.%s-%s.target.png", dir, tw->name, v->region_type);

    static cdsr_overlay_regions_t regions;
    memset(&regions, 0, sizeof regions);
    if (v->has_manual) {
        snprintf(regions.regions[regions.n].label, CDSR_OVERLAY_LABEL_MAX, "manually encoded (%s case)",
                 cdsr_eval_source_name(source));
        regions.regions[regions.n++].polygon = v->manual;
    }
    if (v->has_chosen) {
        snprintf(regions.regions[regions.n].label, CDSR_OVERLAY_LABEL_MAX, "transferred from %s", v->base_name);
        regions.regions[regions.n++].polygon = v->chosen;
    }
    /* what cdsr-query answers, when it is not the chosen base's own */
    bool combined = v->combined.n >= 3 && !(v->has_chosen && v->combined.n == v->chosen.n &&
                                            memcmp(v->combined.v, v->chosen.v, sizeof *v->chosen.v * v->chosen.n) == 0);
    if (combined && regions.n < CDSR_OVERLAY_MAX_REGIONS) {
        snprintf(regions.regions[regions.n].label, CDSR_OVERLAY_LABEL_MAX, "the bases' answers combined");
        regions.regions[regions.n++].polygon = v->combined;
    }
    char title[512], p[16], r[16];
    cdsr_eval_format_unit(v->p, p, sizeof p);
    cdsr_eval_format_unit(v->r, r, sizeof r);
    if (v->has_chosen)
        snprintf(title, sizeof title, "target %s: %s from %s (%s map), p=%s r=%s", tw->name, v->region_type,
                 v->base_name, cdsr_eval_source_name(source), p, r);
    else
        snprintf(title, sizeof title, "target %s: %s (%s map), no transfer", tw->name, v->region_type,
                 cdsr_eval_source_name(source));
    cdsr_render_options_t o;
    cdsr_render_defaults(&o);
    o.only_type = v->region_type;
    o.taught = false;
    o.tour = false;
    o.regions = &regions;
    o.map = source == CDSR_EVAL_SOURCE_PIPELINE ? v->target->map : NULL;
    o.title = title;
    if (cdsr_render_world(tw, &o, v->base ? bottom_path : path, rerr) != 0) {
        snprintf(err, errlen, "%s: %s", path, rerr);
        return -1;
    }
    if (!v->base) return 0;

    /* The base as the transfer saw it: its taught region's anchors in its
     * own case (on the pipeline source, of the map the robot built there,
     * drawn too). */
    char btitle[512];
    snprintf(btitle, sizeof btitle, "base %s: %s as taught (%s map)", v->base->world->name, v->region_type,
             cdsr_eval_source_name(source));
    memset(&regions, 0, sizeof regions);
    const cdsr_world_region_t *taught = cdsr_world_find_region(v->base->world, v->region_type);
    char why[256];
    if (taught && cdsr_eval_manual_polygon(taught, &v->base->kase, &regions.regions[0].polygon, why, sizeof why) == 0) {
        snprintf(regions.regions[0].label, CDSR_OVERLAY_LABEL_MAX, "taught region on the base's %s case",
                 cdsr_eval_source_name(source));
        regions.n = 1;
    }
    cdsr_render_defaults(&o);
    o.only_type = v->region_type;
    o.annotations = false;
    o.tour = false;
    o.regions = &regions;
    o.map = source == CDSR_EVAL_SOURCE_PIPELINE ? v->base->map : NULL;
    o.title = btitle;
    int rc = -1;
    if (cdsr_render_world(v->base->world, &o, top_path, rerr) != 0) {
        snprintf(err, errlen, "%s: %s", path, rerr);
        goto done;
    }
    if (cdsr_eval_png_stack(top_path, bottom_path, path) != 0) {
        snprintf(err, errlen, "%s: cannot stack the panels into it", path);
        goto done;
    }
    rc = 0;
done:
    unlink(top_path);
    unlink(bottom_path);
    return rc;
}
