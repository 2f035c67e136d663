/* cdsr-bench-eval: figures of the evaluation, one a line (`name value unit`):
 *   eval_overlap_us        one exact intersection area (CGAL), a 16-gon and a box
 *   eval_truth_s           the whole truth evaluation of data/worlds (maps, cases,
 *                          every transfer, no figures)
 *   eval_instance_ms       the same per problem instance
 *   eval_pipeline_speedup  simulated tour seconds per wall second of sim -> SLAM
 *                          in process, on the first room of data/worlds
 * Usage: cdsr-bench-eval [--worlds DIR]. Reports; exit 0 unless nothing ran. */
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "heap.h"
#include "overlap.h"
#include "protocol.h"

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + ts.tv_nsec * 1e-9;
}

int main(int argc, char **argv)
{
    cdsr_heap_keep(CDSR_HEAP_KEEP_SME); /* matches one after another: heap.h */
    const char *worlds = "data/worlds";
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--worlds") == 0 && i + 1 < argc) worlds = argv[++i];
        else {
            bool help = strcmp(argv[i], "--help") == 0;
            fprintf(help ? stdout : stderr, "usage: cdsr-bench-eval [--worlds DIR]\n");
            return help ? 0 : 2;
        }
    }
    cdsr_polygon_t a = {.n = 16}, b = {4, {{0.3, -2}, {3, -2}, {3, 2}, {0.3, 2}}};
    for (int i = 0; i < 16; i++) a.v[i] = (cdsr_vec2_t){2 * cos(i * M_PI / 8), 2 * sin(i * M_PI / 8)};
    const int reps = 2000;
    double area = 0, sink = 0, t0 = now_s();
    for (int i = 0; i < reps; i++) {
        cdsr_overlap_area(&a, &b, &area);
        sink += area;
    }
    printf("eval_overlap_us %.1f us\n", (now_s() - t0) / reps * 1e6);
    if (sink < 0) return 1;

    cdsr_eval_rooms_t rooms;
    cdsr_library_t lib;
    char err[CDSR_EVAL_ERROR_MAX] = "";
    t0 = now_s();
    if (cdsr_eval_rooms_load(&rooms, worlds, err, sizeof err) <= 0) {
        printf("# %s: no rooms (%s)\n", worlds, err);
        return 0;
    }
    cdsr_eval_rooms_build(&rooms, CDSR_EVAL_SOURCE_TRUTH, NULL, 1, NULL, NULL);
    if (cdsr_eval_library_of_rooms(&rooms, &lib, err, sizeof err) >= 0) {
        cdsr_eval_results_t res;
        cdsr_eval_results_init(&res, "truth");
        int n = cdsr_eval_run(&rooms, &lib, NULL, &res, err, sizeof err);
        double dt = now_s() - t0;
        if (n > 0) {
            printf("eval_truth_s %.2f s\n", dt);
            printf("eval_instance_ms %.1f ms\n", dt / n * 1e3);
        }
        cdsr_eval_results_clear(&res);
        cdsr_library_free(&lib);
    }
    const cdsr_eval_room_t *r = &rooms.rooms[0];
    if (r->world) {
        cdsr_map_t *map = cdsr_map_new();
        cdsr_eval_pipeline_options_t po;
        cdsr_eval_pipeline_options_default(&po);
        cdsr_eval_pipeline_stats_t st;
        t0 = now_s();
        if (map && cdsr_eval_pipeline_map(r->world, &po, map, &st, err, sizeof err) == 0)
            printf("eval_pipeline_speedup %.1f x\n", st.sim_seconds / (now_s() - t0));
        else
            printf("# pipeline on %s: %s\n", r->path, err);
        cdsr_map_free(map);
    }
    cdsr_eval_rooms_free(&rooms);
    return 0;
}
