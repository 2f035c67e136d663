/* cdsr-bench-transfer: query time of region transfer on the shipped
 * library. Each library room in turn is the target (its own case, itself
 * excluded as base) for each of its taught region types, as the
 * leave-one-out evaluation asks; prints `name value unit` lines. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "library.h"
#include "transfer.h"

int main(int argc, char **argv)
{
    const char *dir = "data/library";
    bool fixed = false;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--help") == 0) {
            printf("usage: cdsr-bench-transfer [--as-taught] [LIBRARY_DIR]\n"
                   "Times cdsr_transfer_find for every (library room, taught type), the room\n"
                   "excluded as its own base (default data/library). --as-taught: no\n"
                   "orientation variants. Prints `name value unit`. Exit 0, or 1 when the\n"
                   "library does not load.\n");
            return 0;
        }
        if (strcmp(argv[i], "--as-taught") == 0)
            fixed = true;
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
    cdsr_transfer_result_t *r = malloc(sizeof *r);
    double sum = 0, max = 0;
    int n = 0, ok = 0;
    for (int i = 0; i < lib.nentries; i++) {
        const cdsr_library_entry_t *e = lib.entries[i];
        for (int k = 0; k < e->nregions; k++) {
            o.exclude_base = e->name;
            int s = cdsr_transfer_find(&lib, &e->room, e->regions[k].type, NULL, &o, r);
            double ms = r->elapsed_us / 1000.0;
            sum += ms;
            if (ms > max)
                max = ms;
            n++;
            ok += s == CDSR_TRANSFER_OK;
        }
    }
    printf("transfer_queries %d count\n", n);
    printf("transfer_queries_ok %d count\n", ok);
    printf("transfer_query_mean %.1f ms\n", n ? sum / n : 0);
    printf("transfer_query_max %.1f ms\n", max);
    free(r);
    cdsr_library_free(&lib);
    return 0;
}
