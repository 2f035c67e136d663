/* cdsr-bench-transfer: query time of region transfer on the shipped
 * library. Each library room in turn is the target (its own case, itself
 * excluded as base) for each of its taught region types, as the
 * leave-one-out evaluation asks; prints `name value unit` lines. With
 * --targets DIR the target is DIR/NAME.case instead when there is one (the
 * perception-only case cdsr-eval --case-out writes, what a user's query
 * meets), the room's types still its taught ones. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "case.h"
#include "services/sme/library/library.h"
#include "heap.h"
#include "transfer.h"

int main(int argc, char **argv)
{
    cdsr_heap_keep(CDSR_HEAP_KEEP_SME); /* matches one after another: heap.h */
    const char *dir = "data/library", *targets = NULL;
    bool fixed = false, no_skeleton = false;
    int tries = 0, nonly = 0;
    const char *only[64];
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--help") == 0) {
            printf("usage: cdsr-bench-transfer [--as-taught] [--orientations N] [--no-skeleton] [--targets DIR]\n"
                   "                           [--room NAME]... [LIBRARY_DIR]\n"
                   "Times cdsr_transfer_find for every (library room, taught type), the room\n"
                   "excluded as its own base (default data/library). --as-taught: no\n"
                   "orientation variants; --orientations N: N of them per base (default\n"
                   "the transfer's, 4); --no-skeleton: orientations by pre-score alone\n"
                   "(orient_skeleton.h); --targets DIR: the target is DIR/ROOM.case when it\n"
                   "exists (cdsr-eval --case-out); --room NAME: ask about that library room\n"
                   "only (repeatable, up to 64: the largest ones, say, for a profile). Each\n"
                   "query is asked twice with a cache, the second timed as a repeat. Prints\n"
                   "`name value unit`. Exit 0, 1 when the library does not load, 2 bad usage.\n");
            return 0;
        }
        if (strcmp(argv[i], "--as-taught") == 0)
            fixed = true;
        else if (strcmp(argv[i], "--no-skeleton") == 0)
            no_skeleton = true;
        else if (strcmp(argv[i], "--orientations") == 0 && i + 1 < argc)
            tries = atoi(argv[++i]);
        else if (strcmp(argv[i], "--targets") == 0 && i + 1 < argc)
            targets = argv[++i];
        else if (strcmp(argv[i], "--room") == 0 && i + 1 < argc && nonly < 64)
            only[nonly++] = argv[++i];
        else if (argv[i][0] == '-') {
            fprintf(stderr, "cdsr-bench-transfer: unknown or incomplete option %s (see --help)\n", argv[i]);
            return 2;
        }
        else
            dir = argv[i];
    }
    cdsr_library_t lib;
    char err[CDSR_LIBRARY_ERROR_MAX];
    cdsr_library_init(&lib);
    if (cdsr_library_load(&lib, dir, err, sizeof err) != 0) {
        fprintf(stderr, "cdsr-bench-transfer: %s\n", err);
        return 1;
    }
    cdsr_transfer_options_t o;
    cdsr_transfer_options_default(&o);
    o.orientations = !fixed;
    o.orient_skeleton = !no_skeleton;
    if (tries >= 1 && tries <= 8)
        o.orient_tries = tries;
    cdsr_transfer_result_t *r = malloc(sizeof *r);
    /* As cdsr-sme asks: one cache kept across queries (parsed cases), each
     * query asked twice, the second a repeated query on an unchanged room
     * (cdsr-sme keys the current room), answered from the cache. */
    cdsr_transfer_cache_t *cache = cdsr_transfer_cache_new();
    double sum = 0, max = 0, csum = 0, cmax = 0;
    int n = 0, ok = 0;
    o.cache = cache;
    int nfiles = 0;
    for (int i = 0; i < lib.nentries && r && cache; i++) {
        const cdsr_library_entry_t *e = lib.entries[i];
        bool asked = nonly == 0;
        for (int k = 0; k < nonly && !asked; k++)
            asked = strcmp(only[k], e->name) == 0;
        if (!asked)
            continue;
        cdsr_case_t file;
        cdsr_case_init(&file);
        const cdsr_case_t *target = e->room;
        if (targets) {
            char path[4096], cerr[512] = "";
            snprintf(path, sizeof path, "%s/%s.case", targets, e->name);
            FILE *f = fopen(path, "r");
            if (f) {
                fclose(f);
                if (cdsr_case_load(&file, path, cerr) != 0) {
                    fprintf(stderr, "cdsr-bench-transfer: %s: %s\n", path, cerr);
                    cdsr_case_clear(&file);
                    cdsr_library_free(&lib);
                    return 1;
                }
                target = &file;
                nfiles++;
            }
        }
        for (int k = 0; k < e->nregions; k++) {
            /* a type taught twice (library.h's teachings) is one question */
            if (cdsr_library_entry_region(e, e->regions[k].type) != &e->regions[k])
                continue;
            for (int pass = 0; pass < 2; pass++) {
                o.exclude_base = e->name;
                o.target_key = i + 1;
                int s = cdsr_transfer_find(&lib, target, e->regions[k].type, NULL, &o, r);
                double ms = r->elapsed_us / 1000.0;
                if (pass == 0) {
                    sum += ms;
                    max = ms > max ? ms : max;
                    n++;
                    ok += s == CDSR_TRANSFER_OK;
                } else {
                    csum += ms;
                    cmax = ms > cmax ? ms : cmax;
                }
            }
        }
        cdsr_case_clear(&file);
    }
    if (targets)
        printf("transfer_target_files %d count\n", nfiles);
    cdsr_transfer_cache_free(cache);
    printf("transfer_queries %d count\n", n);
    printf("transfer_queries_ok %d count\n", ok);
    printf("transfer_query_mean %.1f ms\n", n ? sum / n : 0);
    printf("transfer_query_max %.1f ms\n", max);
    printf("transfer_query_repeat_mean %.3f ms\n", n ? csum / n : 0);
    printf("transfer_query_repeat_max %.3f ms\n", cmax);
    free(r);
    cdsr_library_free(&lib);
    return 0;
}
