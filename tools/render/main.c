/* cdsr-render: a world file (and optionally a map and extra regions) to a PNG. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "overlay.h"
#include "render.h"
#include "world.h"

static const char usage[] =
    "usage: cdsr-render WORLD [--map MAPFILE] [--regions FILE] -o OUT.png [options]\n"
    "Draws WORLD: walls, objects (outlined, labelled, a tick towards the front),\n"
    "its taught regions (anchor points evaluated on the true geometry), people's\n"
    "annotations, the robot's tour, and regions from FILE ('region LABEL X Y X Y ...'),\n"
    "filled translucent with a legend and a scale bar. MAPFILE ('segment X0 Y0 X1 Y1',\n"
    "'object ID TYPE X Y HEADING X1 Y1 ...') is drawn over it in magenta.\n"
    "Formats: tools/render/README.md. Options:\n"
    "  --type T           only region type T (taught, annotations; FILE regions stay)\n"
    "  --split            OUT.png with the taught regions only, and OUT-T.png for every\n"
    "                     region type T in WORLD with its taught region and annotations\n"
    "  --scale PX         pixels a metre (default: about 900 px across)\n"
    "  --no-taught --no-annotations --no-tour --no-labels\n"
    "  --title TEXT       instead of 'NAME (KIND)'\n"
    "Exit status: 0 written, 1 an input file is wrong (the message names file:line:col),\n"
    "2 bad arguments, 3 the image cannot be made or written.\n";

static int render_one(const cdsr_world_t *w, const cdsr_render_options_t *o, const char *out)
{
    char err[CDSR_RENDER_ERROR_MAX];
    if (cdsr_render_world(w, o, out, err) != 0) {
        fprintf(stderr, "cdsr-render: %s\n", err);
        return 3;
    }
    return 0;
}

/* "build/figures/a.png" + "FrontRegion" -> "build/figures/a-FrontRegion.png" */
static void split_name(const char *out, const char *type, char *buf, size_t n)
{
    size_t len = strlen(out);
    if (len > 4 && strcmp(out + len - 4, ".png") == 0)
        len -= 4;
    snprintf(buf, n, "%.*s-%s.png", (int)len, out, type);
}

static int split(const cdsr_world_t *w, cdsr_render_options_t o, const char *out)
{
    cdsr_render_options_t overview = o;
    overview.annotations = false;
    int rc = render_one(w, &overview, out);
    const char *done[CDSR_WORLD_MAX_REGIONS + CDSR_WORLD_MAX_ANNOTATIONS];
    int ndone = 0;
    for (int i = 0; rc == 0 && i < w->nregions + w->nannotations; i++) {
        const char *t = i < w->nregions ? w->regions[i].type : w->annotations[i - w->nregions].region_type;
        bool seen = false;
        for (int k = 0; k < ndone; k++)
            seen = seen || strcmp(done[k], t) == 0;
        if (seen)
            continue;
        done[ndone++] = t;
        char name[1024];
        split_name(out, t, name, sizeof name);
        o.only_type = t;
        rc = render_one(w, &o, name);
    }
    return rc;
}

int main(int argc, char **argv)
{
    const char *world_path = NULL, *map_path = NULL, *regions_path = NULL, *out = NULL;
    bool do_split = false;
    cdsr_render_options_t o;
    cdsr_render_defaults(&o);
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        bool has_value = i + 1 < argc;
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            fputs(usage, stdout);
            return 0;
        } else if (strcmp(a, "-o") == 0 && has_value)
            out = argv[++i];
        else if (strcmp(a, "--map") == 0 && has_value)
            map_path = argv[++i];
        else if (strcmp(a, "--regions") == 0 && has_value)
            regions_path = argv[++i];
        else if (strcmp(a, "--type") == 0 && has_value)
            o.only_type = argv[++i];
        else if (strcmp(a, "--title") == 0 && has_value)
            o.title = argv[++i];
        else if (strcmp(a, "--scale") == 0 && has_value) {
            char *end;
            o.scale = strtod(argv[++i], &end);
            if (*end || !(o.scale >= 5 && o.scale <= 1000)) {
                fprintf(stderr, "cdsr-render: --scale wants pixels a metre in [5, 1000], got '%s'\n", argv[i]);
                return 2;
            }
        } else if (strcmp(a, "--split") == 0)
            do_split = true;
        else if (strcmp(a, "--no-taught") == 0)
            o.taught = false;
        else if (strcmp(a, "--no-annotations") == 0)
            o.annotations = false;
        else if (strcmp(a, "--no-tour") == 0)
            o.tour = false;
        else if (strcmp(a, "--no-labels") == 0)
            o.labels = false;
        else if (a[0] != '-' && !world_path)
            world_path = a;
        else {
            fprintf(stderr, "cdsr-render: unexpected argument '%s'\n%s", a, usage);
            return 2;
        }
    }
    if (!world_path || !out) {
        fprintf(stderr, "cdsr-render: need a WORLD and -o OUT.png\n%s", usage);
        return 2;
    }
    char err[CDSR_WORLD_ERROR_MAX];
    cdsr_world_t *w;
    if (cdsr_world_load(world_path, &w, err) != CDSR_WORLD_OK) {
        fprintf(stderr, "cdsr-render: %s\n", err);
        return 1;
    }
    int rc = 0;
    cdsr_overlay_regions_t *regions = NULL;
    cdsr_map_t *map = NULL;
    if (regions_path) {
        regions = malloc(sizeof *regions);
        if (!regions || cdsr_overlay_read_regions(regions_path, regions, err) != 0) {
            fprintf(stderr, "cdsr-render: %s\n", regions ? err : "out of memory");
            rc = 1;
        }
        o.regions = regions;
    }
    if (rc == 0 && map_path) {
        map = cdsr_map_new();
        if (!map || cdsr_overlay_read_map(map_path, map, err) != 0) {
            fprintf(stderr, "cdsr-render: %s\n", map ? err : "out of memory");
            rc = 1;
        }
        o.map = map;
    }
    if (rc == 0)
        rc = do_split ? split(w, o, out) : render_one(w, &o, out);
    free(regions);
    cdsr_map_free(map);
    cdsr_world_free(w);
    return rc;
}
