/* Draws a world the way the paper's Figure 4 does: walls, objects outlined
 * and labelled, regions filled translucent in distinct colours, a legend and
 * a scale bar; plus, optionally, a map (what SLAM saw) and regions read from
 * a file (e.g. transferred ones). C; the pixels go through canvas.h. */
#ifndef CDSR_RENDER_H
#define CDSR_RENDER_H

#include <stdbool.h>

#include "map.h"
#include "overlay.h"
#include "world.h"

#define CDSR_RENDER_ERROR_MAX 512

typedef struct {
    double scale;                         /* pixels a metre; 0: fit about 900 px */
    const char *only_type;                /* draw only this region type (NULL: all) */
    bool taught;                          /* the world's taught regions */
    bool annotations;                     /* the world's annotations */
    bool tour;                            /* start pose and waypoints */
    bool labels;                          /* object ids */
    const cdsr_overlay_regions_t *regions; /* extra regions, or NULL */
    const cdsr_map_t *map;                /* a map to draw over the world, or NULL */
    const char *title;                    /* NULL: "NAME (KIND)" */
} cdsr_render_options_t;

/* Defaults: auto scale, all region types, everything on. */
void cdsr_render_defaults(cdsr_render_options_t *o);
/* Renders into a PNG at path. 0, or -1 with err set. */
int cdsr_render_world(const cdsr_world_t *w, const cdsr_render_options_t *o, const char *path, char *err);

#endif
