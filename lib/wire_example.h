/* Example messages of any type, written from its wire schema (lib/wire.h):
 * a valid one, or one crafted the way issue 18's attacks were. For tests,
 * fuzz seeds and the bus test's sender; no receiver uses it. */
#ifndef CDSR_WIRE_EXAMPLE_H
#define CDSR_WIRE_EXAMPLE_H

#include <stddef.h>
#include <stdint.h>

#include "wire.h"

typedef enum {
    CDSR_WIRE_VALID,          /* every count 2 (or its bound when smaller), strings "s1" */
    CDSR_WIRE_HUGE_COUNT,     /* the first array count INT32_MAX, then zeros */
    CDSR_WIRE_NEGATIVE_COUNT, /* the first array count -1, then zeros */
    CDSR_WIRE_HUGE_STRING,    /* the first string's length INT32_MAX, then zeros */
} cdsr_wire_example_kind_t;

/* Writes a top-level message of t (its fingerprint first) into buf; the
 * crafted kinds are padded with zeros to pad bytes at least. Returns its
 * size, or -1 when it does not fit in cap or t has nothing of that kind
 * (no array count, no string). */
int cdsr_wire_example(const cdsr_wire_type_t *t, cdsr_wire_example_kind_t kind, size_t pad, uint8_t *buf,
                      size_t cap);

#endif
