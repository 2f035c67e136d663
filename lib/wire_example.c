#include "wire_example.h"

#include <string.h>

typedef struct {
    uint8_t *b;
    size_t n, cap;
    int overflow;
    cdsr_wire_example_kind_t kind;
    int crafted; /* the crafted field was written: the rest is padding */
} out_t;

static void put(out_t *o, uint64_t v, int width)
{
    if (o->n + (size_t)width > o->cap) {
        o->overflow = 1;
        return;
    }
    for (int i = width - 1; i >= 0; i--)
        o->b[o->n++] = (uint8_t)(v >> (8 * i));
}

static const int widths[] = {[CDSR_WIRE_INT8] = 1, [CDSR_WIRE_INT16] = 2, [CDSR_WIRE_INT32] = 4,
                             [CDSR_WIRE_INT64] = 8, [CDSR_WIRE_FLOAT] = 4, [CDSR_WIRE_DOUBLE] = 8};

/* The value a count field i of t takes in a valid example, or -1 when i is
 * no count. */
static int count_value(const cdsr_wire_type_t *t, int i)
{
    for (int j = i + 1; j < t->nfields; j++)
        for (int d = 0; d < t->fields[j].ndims; d++)
            if (t->fields[j].dims[d].count == i)
                return t->fields[j].dims[d].max < 2 ? t->fields[j].dims[d].max : 2;
    return -1;
}

static void write_struct(out_t *o, const cdsr_wire_type_t *t)
{
    int64_t ints[CDSR_WIRE_FIELDS_MAX] = {0};
    for (int i = 0; i < t->nfields && !o->crafted && !o->overflow; i++) {
        const cdsr_wire_field_t *f = &t->fields[i];
        int64_t elements = 1;
        for (int d = 0; d < f->ndims; d++)
            elements *= f->dims[d].count >= 0 ? ints[f->dims[d].count] : f->dims[d].fixed;
        int count = f->ndims == 0 ? count_value(t, i) : -1;
        for (int64_t k = 0; k < elements && !o->crafted && !o->overflow; k++) {
            if (f->kind == CDSR_WIRE_STRUCT) {
                write_struct(o, f->type);
            } else if (f->kind == CDSR_WIRE_STRING) {
                if (o->kind == CDSR_WIRE_HUGE_STRING) {
                    put(o, INT32_MAX, 4);
                    o->crafted = 1;
                } else {
                    put(o, 3, 4);
                    put(o, 0x733100, 3); /* "s1" */
                }
            } else if (count >= 0 && (o->kind == CDSR_WIRE_HUGE_COUNT || o->kind == CDSR_WIRE_NEGATIVE_COUNT)) {
                put(o, o->kind == CDSR_WIRE_HUGE_COUNT ? (uint64_t)INT32_MAX : UINT64_MAX, widths[f->kind]);
                o->crafted = 1;
            } else if (count >= 0) {
                put(o, (uint64_t)(ints[i] = count), widths[f->kind]);
            } else {
                /* 0.5 as a float or double, 0x3f or 0x3f00... as an integer. */
                put(o, 0x3f00000000000000ull >> (8 * (8 - widths[f->kind])), widths[f->kind]);
            }
        }
    }
}

int cdsr_wire_example(const cdsr_wire_type_t *t, cdsr_wire_example_kind_t kind, size_t pad, uint8_t *buf,
                      size_t cap)
{
    out_t o = {buf, 0, cap, 0, kind, 0};
    put(&o, (uint64_t)t->fingerprint(), 8);
    write_struct(&o, t);
    if (kind != CDSR_WIRE_VALID) {
        if (!o.crafted)
            return -1;
        while (o.n < pad && !o.overflow)
            put(&o, 0, 1);
    }
    return o.overflow ? -1 : (int)o.n;
}
