/* cdsr-bench-world: how long reading a world file takes, and its anchors.
 * Prints `name value unit` lines (make bench). Run from the repository
 * root; uses the .world files in data/worlds, else those in test/world/good. */
#include <glob.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "world.h"
#include "world_internal.h"

static double now_us(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec * 1e6 + t.tv_nsec / 1e3;
}

int main(int argc, char **argv)
{
    if (argc > 1 && strcmp(argv[1], "--help") == 0) {
        puts("usage: cdsr-bench-world\nPrints world_parse_us (mean over every room, text in memory, type\n"
             "library loaded once), world_region_polygon_us, world_files. Exit 1 when a file fails.");
        return 0;
    }
    glob_t g;
    if (glob("data/worlds/*.world", 0, NULL, &g) != 0 && glob("test/world/good/*.world", 0, NULL, &g) != 0) {
        fprintf(stderr, "cdsr-bench-world: no world files\n");
        return 1;
    }
    char err[CDSR_WORLD_ERROR_MAX];
    cdsr_world_types_t types;
    char where[1024];
    if (cdsr_world_types_locate(g.gl_pathv[0], where, sizeof where) != 0 ||
        cdsr_world_types_load(where, &types, err) != CDSR_WORLD_OK) {
        fprintf(stderr, "cdsr-bench-world: no type library\n");
        return 1;
    }
    double parse_us = 0, region_us = 0;
    long nparse = 0, nregion = 0;
    for (size_t i = 0; i < g.gl_pathc; i++) {
        cdsr_world_status_t st;
        char *text = cdsr_world_read_file(g.gl_pathv[i], err, &st);
        if (!text) {
            fprintf(stderr, "cdsr-bench-world: %s\n", err);
            return 1;
        }
        enum { REPS = 50 };
        for (int r = 0; r < REPS; r++) {
            cdsr_world_t *w;
            double t0 = now_us();
            if (cdsr_world_parse_with_types(text, g.gl_pathv[i], &types, &w, err) != CDSR_WORLD_OK) {
                fprintf(stderr, "cdsr-bench-world: %s\n", err);
                free(text);
                return 1;
            }
            parse_us += now_us() - t0;
            nparse++;
            for (int k = 0; k < w->nregions; k++) {
                cdsr_polygon_t p;
                t0 = now_us();
                cdsr_world_region_polygon(w, &w->regions[k], &p);
                region_us += now_us() - t0;
                nregion++;
            }
            cdsr_world_free(w);
        }
        free(text);
    }
    printf("world_files %zu files\n", g.gl_pathc);
    printf("world_parse_us %.1f us\n", parse_us / nparse);
    if (nregion)
        printf("world_region_polygon_us %.2f us\n", region_us / nregion);
    globfree(&g);
    return 0;
}
