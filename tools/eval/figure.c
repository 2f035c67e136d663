#include "figure.h"

#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "report.h"
#include "tools/render/canvas.h"
#include "tools/render/render.h"

static const cdsr_rgb_t WHITE = {255, 255, 255};

/* Copies src onto dst at row y0, a run of equal pixels at a time (the
 * canvas has no blit; most of a picture is long runs of background). */
static void paste(cdsr_canvas_t *dst, const cdsr_canvas_t *src, int y0)
{
    int w = cdsr_canvas_width(src), h = cdsr_canvas_height(src);
    for (int y = 0; y < h; y++) {
        int x = 0;
        while (x < w) {
            cdsr_rgb_t c = cdsr_canvas_get(src, x, y);
            int x1 = x + 1;
            while (x1 < w) {
                cdsr_rgb_t d = cdsr_canvas_get(src, x1, y);
                if (d.r != c.r || d.g != c.g || d.b != c.b) break;
                x1++;
            }
            if (c.r != WHITE.r || c.g != WHITE.g || c.b != WHITE.b)
                cdsr_canvas_rect(dst, x, y0 + y, x1 - 1, y0 + y, c, 1);
            x = x1;
        }
    }
}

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

    char btitle[512];
    snprintf(btitle, sizeof btitle, "base %s: %s as taught", v->base->world->name, v->region_type);
    cdsr_render_defaults(&o);
    o.only_type = v->region_type;
    o.annotations = false;
    o.tour = false;
    o.title = btitle;
    int rc = -1;
    cdsr_canvas_t *top = NULL, *bottom = NULL, *both = NULL;
    if (cdsr_render_world(v->base->world, &o, top_path, rerr) != 0) {
        snprintf(err, errlen, "%s: %s", path, rerr);
        goto done;
    }
    top = cdsr_canvas_load(top_path);
    bottom = cdsr_canvas_load(bottom_path);
    if (!top || !bottom) {
        snprintf(err, errlen, "%s: cannot read back the panels", path);
        goto done;
    }
    int wt = cdsr_canvas_width(top), wb = cdsr_canvas_width(bottom);
    int ht = cdsr_canvas_height(top), hb = cdsr_canvas_height(bottom);
    both = cdsr_canvas_new(wt > wb ? wt : wb, ht + hb + 8, WHITE);
    if (!both) {
        snprintf(err, errlen, "%s: picture too large", path);
        goto done;
    }
    paste(both, top, 0);
    cdsr_canvas_line(both, 0, ht + 4, (wt > wb ? wt : wb) - 1, ht + 4, (cdsr_rgb_t){120, 120, 120}, 1);
    paste(both, bottom, ht + 8);
    if (cdsr_canvas_save_png(both, path) != 0) {
        snprintf(err, errlen, "%s: cannot write", path);
        goto done;
    }
    rc = 0;
done:
    cdsr_canvas_free(top);
    cdsr_canvas_free(bottom);
    cdsr_canvas_free(both);
    unlink(top_path);
    unlink(bottom_path);
    return rc;
}
