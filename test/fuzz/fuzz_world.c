/* Fuzz target for the world-file and type-library readers (lib/world*.c):
 * any input must give either a world or a message, never a crash, a leak or
 * undefined behaviour; a parsed world's taught regions are also evaluated.
 *
 * libFuzzer (clang):  make fuzz-world [FUZZ_SECONDS=60]
 * AFL or a replay:    built with -DCDSR_FUZZ_STDIN it reads one input from
 *                     stdin (or each file named on the command line). */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "world.h"

static cdsr_world_types_t types;

static void init_types(void)
{
    char err[CDSR_WORLD_ERROR_MAX];
    if (cdsr_world_types_load("data/types.txt", &types, err) != CDSR_WORLD_OK) {
        /* Run from elsewhere: a few types still let objects parse. */
        cdsr_world_types_parse("type Desk 0.6 1.2 unseen\ntype Chair 0.45 0.45 unseen\ntype Bin 0.35 0.35 seen\n",
                               "builtin", &types, err);
    }
}

int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc;
    (void)argv;
    init_types();
    return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char *text = malloc(size + 1);
    if (!text)
        return 0;
    memcpy(text, data, size);
    text[size] = '\0';
    char err[CDSR_WORLD_ERROR_MAX];
    cdsr_world_t *w = NULL;
    if (cdsr_world_parse_with_types(text, "fuzz", &types, &w, err) == CDSR_WORLD_OK) {
        for (int r = 0; r < w->nregions; r++) {
            cdsr_polygon_t p;
            cdsr_world_region_polygon(w, &w->regions[r], &p);
        }
        cdsr_world_free(w);
    } else if (w != NULL || strlen(err) == 0 || strncmp(err, "fuzz:", 5) != 0) {
        abort(); /* a failure must come with a located message and no world */
    }
    cdsr_world_types_t t;
    cdsr_world_types_parse(text, "fuzz", &t, err);
    free(text);
    return 0;
}

#ifdef CDSR_FUZZ_STDIN
/* 0 replayed, 2 unreadable or over the buffer (a cut input is another input). */
static int run_file(FILE *f, const char *name)
{
    static uint8_t buf[1 << 20];
    size_t n = fread(buf, 1, sizeof buf, f);
    if (ferror(f) || (n == sizeof buf && fgetc(f) != EOF)) {
        fprintf(stderr, "%s: %s\n", name, ferror(f) ? "read error" : "larger than 1 MiB, not replayed");
        return 2;
    }
    return LLVMFuzzerTestOneInput(buf, n);
}

int main(int argc, char **argv)
{
    init_types();
    if (argc < 2)
        return run_file(stdin, "stdin");
    for (int i = 1; i < argc; i++) {
        FILE *f = fopen(argv[i], "rb");
        if (!f) {
            perror(argv[i]);
            return 2;
        }
        int rc = run_file(f, argv[i]);
        fclose(f);
        if (rc != 0)
            return rc;
    }
    return 0;
}
#endif
