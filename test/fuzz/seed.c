/* cdsr-fuzz-seed TYPE FILE: writes a valid example of TYPE (e.g.
 * cdsr_map_msg_t, lib/wire_example.c) as a seed for fuzz_msg.c: an odd
 * first byte, then the message after its fingerprint, which the target
 * puts back. Without seeds the fuzzer takes minutes to build a whole
 * nested message. Exit 0, 2 bad usage or unknown type, 1 write failed. */
#include <stdio.h>
#include <string.h>

#include "cdsr_wire_schema.h"
#include "wire_example.h"

int main(int argc, char **argv)
{
    if (argc != 3) {
        fprintf(argc == 2 && strcmp(argv[1], "--help") == 0 ? stdout : stderr, "usage: cdsr-fuzz-seed TYPE FILE\n");
        return argc == 2 && strcmp(argv[1], "--help") == 0 ? 0 : 2;
    }
    for (int i = 0; i < cdsr_wire_ntypes; i++) {
        if (strcmp(cdsr_wire_types[i]->name, argv[1]) != 0)
            continue;
        static uint8_t b[1 << 16];
        int n = cdsr_wire_example(cdsr_wire_types[i], CDSR_WIRE_VALID, 0, b, sizeof b);
        FILE *f = fopen(argv[2], "wb");
        if (n < 8 || !f)
            return 1;
        b[7] = 1;
        int ok = fwrite(b + 7, 1, (size_t)n - 7, f) == (size_t)n - 7;
        return fclose(f) == 0 && ok ? 0 : 1;
    }
    fprintf(stderr, "cdsr-fuzz-seed: unknown type %s\n", argv[1]);
    return 2;
}
