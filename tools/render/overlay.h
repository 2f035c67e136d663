/* What the renderer draws over a world, read from simple text files (both
 * formats are in tools/render/README.md; `#` starts a comment):
 *   regions file:  region LABEL X1 Y1 X2 Y2 ...         (3..256 vertices)
 *   map file:      segment X0 Y0 X1 Y1
 *                  object ID TYPE X Y HEADING X1 Y1 ...  (footprint, map frame)
 * Errors are "file:line:col: what was expected" in err (512 bytes).
 * Plain values; the caller owns them (a map from cdsr_map_new()). */
#ifndef CDSR_RENDER_OVERLAY_H
#define CDSR_RENDER_OVERLAY_H

#include "geom.h"
#include "map.h"

#define CDSR_OVERLAY_MAX_REGIONS 64
#define CDSR_OVERLAY_LABEL_MAX 64
#define CDSR_OVERLAY_ERROR_MAX 512

typedef struct {
    char label[CDSR_OVERLAY_LABEL_MAX];
    cdsr_polygon_t polygon;
} cdsr_overlay_region_t;

typedef struct {
    int n;
    cdsr_overlay_region_t regions[CDSR_OVERLAY_MAX_REGIONS];
} cdsr_overlay_regions_t;

/* 0, or -1 with err set. */
int cdsr_overlay_read_regions(const char *path, cdsr_overlay_regions_t *out, char *err);
int cdsr_overlay_read_map(const char *path, cdsr_map_t *map, char *err);

#endif
