/* Fuzz target for one received message type's path, as every receiver runs
 * it: lib/wire.c's check, the generated decode, the type's validator, the
 * cleanup. Built once per type with -DFUZZ_TYPE=cdsr_laser_t
 * -DFUZZ_VALIDATE=cdsr_validate_laser (test/fuzz/module.mk).
 *
 * Beyond "no crash, no leak, no undefined behaviour": a message the check
 * accepts must decode whole, and encode back to the same bytes, so the check
 * neither lets through what the decoder cannot take nor refuses a message
 * the decoder reads differently.
 *
 * An input whose first byte is odd gets the type's fingerprint in front of
 * the rest, so that the fuzzer reaches the fields without having to find
 * 8 magic bytes first; an even first byte leaves the input as it is.
 *
 * Built with -DCDSR_FUZZ_STDIN (and gcc) it is a replay instead: it runs
 * each file named on the command line once, says how many the check
 * accepted, and exits 0 when none broke the target's rules (a broken rule
 * aborts). `make all` builds these
 * replays and test/fuzz/replay.sh runs them, so a target that no longer
 * builds, or that a valid message fails, is seen where clang is not. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cdsr_wire_schema.h"
#include "validate.h"

#define CAT_(a, b) a##b
#define CAT(a, b) CAT_(a, b)
#define WIRE_TYPE CAT(cdsr_wire_, FUZZ_TYPE)
#define STR_(a) #a
#define STR(a) STR_(a)

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static int accepted; /* inputs the check let through (the replay reports it) */

static void run(const uint8_t *msg, size_t size)
{
    const cdsr_wire_type_t *t = &WIRE_TYPE;
    FUZZ_TYPE m;
    char why[CDSR_WIRE_WHY_MAX];
    if (cdsr_wire_check(t, msg, size, why, sizeof why) != 0) {
        if (why[0] == '\0')
            abort(); /* a refusal names its reason */
        return;
    }
    if (cdsr_wire_decode(t, msg, size, &m, why, sizeof why) != 0)
        abort(); /* accepted, but the decoder cannot take it */
    int n = t->encoded_size(&m);
    uint8_t *again = malloc((size_t)n > 0 ? (size_t)n : 1);
    if (n != (int)size || t->encode(again, n, &m) != n || memcmp(again, msg, size) != 0)
        abort(); /* decoded as something else than the bytes say */
    free(again);
    char vwhy[256];
    (void)FUZZ_VALIDATE(&m, vwhy, sizeof vwhy);
    cdsr_wire_cleanup(t, &m);
    accepted++;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size > 0 && (data[0] & 1)) {
        uint8_t *msg = malloc(size + 7);
        uint64_t fp = (uint64_t)WIRE_TYPE.fingerprint();
        for (int i = 0; i < 8; i++)
            msg[i] = (uint8_t)(fp >> (56 - 8 * i));
        memcpy(msg + 8, data + 1, size - 1);
        run(msg, size + 7);
        free(msg);
    } else {
        run(data, size);
    }
    return 0;
}

#ifdef CDSR_FUZZ_STDIN
int main(int argc, char **argv)
{
    if (argc < 2 || strcmp(argv[1], "--help") == 0) {
        fprintf(argc < 2 ? stderr : stdout, "usage: %s FILE... | --type\n"
                "Runs each FILE once through the fuzz target; aborts on a broken rule.\n"
                "--type prints the message type it takes (for cdsr-fuzz-seed).\n", argv[0]);
        return argc < 2 ? 2 : 0;
    }
    if (strcmp(argv[1], "--type") == 0) {
        puts(STR(FUZZ_TYPE));
        return 0;
    }
    static uint8_t buf[1 << 20];
    for (int i = 1; i < argc; i++) {
        FILE *f = fopen(argv[i], "rb");
        if (!f) {
            perror(argv[i]);
            return 2;
        }
        size_t n = fread(buf, 1, sizeof buf, f);
        int failed = ferror(f), whole = n < sizeof buf || fgetc(f) == EOF;
        fclose(f);
        if (failed || !whole) {
            fprintf(stderr, "%s: %s\n", argv[i], failed ? "read error" : "larger than 1 MiB, not replayed");
            return 2;
        }
        LLVMFuzzerTestOneInput(buf, n);
    }
    printf("%d of %d accepted\n", accepted, argc - 1);
    return 0;
}
#endif
