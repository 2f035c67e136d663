/* The check every received message passes before LCM's generated decoder
 * sees it. That decoder trusts the bytes: it mallocs whatever an array
 * count or string length says (gigabytes, or a negative size that becomes
 * NULL and is written through), trusts a string's last byte to be its NUL,
 * and leaks what it allocated when the bytes run out. cdsr_wire_check()
 * walks the message as the decoder would, allocating nothing, and accepts
 * it only when the decoder can neither fail nor over-allocate:
 *   - the top-level fingerprint (8 bytes, big-endian) is the type's; nested
 *     structs carry none;
 *   - every array count is >= 0, <= the MAX_ bound its count field's comment
 *     names in the lcmtypes/ .lcm files, and fits in the bytes left;
 *   - every string length is 1..CDSR_WIRE_STRING_MAX + 1 (its NUL
 *     included), fits in the bytes left, and its one NUL is its last byte;
 *   - no byte is left after the message.
 * The per-type tables (cdsr_wire_<type>, cdsr_wire_schema.h) are generated
 * from the lcmtypes/ .lcm files at build time by tools/lcm-wire-schema.
 *
 * Ownership: cdsr_wire_decode() fills the caller's message, which the caller
 * releases with cdsr_wire_cleanup() after a success; after a failure there
 * is nothing to release. */
#ifndef CDSR_WIRE_H
#define CDSR_WIRE_H

#include <stddef.h>
#include <stdint.h>

/* Longest string accepted on the wire, in characters (its NUL not counted):
 * the same as lib/validate.h's CDSR_VALIDATE_STRING_MAX. */
#define CDSR_WIRE_STRING_MAX 4096
/* Deepest nesting of structs walked (the types nest 3 deep today). */
#define CDSR_WIRE_DEPTH_MAX 16
#define CDSR_WIRE_DIMS_MAX 4
#define CDSR_WIRE_FIELDS_MAX 64
/* Room a reason needs: the deepest path and its numbers. */
#define CDSR_WIRE_WHY_MAX 256

typedef enum {
    CDSR_WIRE_INT8,  /* also boolean and byte */
    CDSR_WIRE_INT16,
    CDSR_WIRE_INT32,
    CDSR_WIRE_INT64,
    CDSR_WIRE_FLOAT,
    CDSR_WIRE_DOUBLE,
    CDSR_WIRE_STRING,
    CDSR_WIRE_STRUCT,
} cdsr_wire_kind_t;

typedef struct {
    int32_t fixed;        /* the size of a fixed dimension, when count < 0 */
    int8_t count;         /* index of the integer field holding this dimension's size, or -1 */
    int32_t max;          /* that field's bound (the MAX_ const), or -1 */
    const char *max_name; /* e.g. "MAX_FOOTPRINT" */
} cdsr_wire_dim_t;

typedef struct cdsr_wire_type cdsr_wire_type_t;

typedef struct {
    const char *name;
    cdsr_wire_kind_t kind;
    const cdsr_wire_type_t *type; /* CDSR_WIRE_STRUCT */
    int ndims;
    cdsr_wire_dim_t dims[CDSR_WIRE_DIMS_MAX];
} cdsr_wire_field_t;

struct cdsr_wire_type {
    const char *name;           /* e.g. "cdsr_map_msg_t" */
    int64_t (*fingerprint)(void);
    const cdsr_wire_field_t *fields;
    int nfields;
    int min_size;               /* fewest bytes of one nested element */
    size_t msg_size;            /* sizeof the C struct */
    /* The generated functions, behind one signature. */
    int (*decode)(const void *buf, int size, void *msg);
    void (*cleanup)(void *msg);
    int (*encoded_size)(const void *msg);
    int (*encode)(void *buf, int size, const void *msg);
};

/* 0 when the generated decoder of t can decode data[0..size) whole and
 * safely; else -1 with why naming the field, e.g.
 * "objects[3].footprint_x count 2147483647 > MAX_FOOTPRINT 64". */
int cdsr_wire_check(const cdsr_wire_type_t *t, const void *data, size_t size, char *why, size_t n);

/* cdsr_wire_check(), then t's generated decode into msg (a TYPE *). 0 when
 * msg holds the message (release it with cdsr_wire_cleanup); -1 with why
 * set and nothing allocated otherwise. (A decode that failed after the
 * check passed would be a bug of this check, reported as one; what the
 * decoder had allocated then could not be released safely, since it leaves
 * struct arrays uninitialised. The fuzz targets assert it never happens.) */
int cdsr_wire_decode(const cdsr_wire_type_t *t, const void *data, size_t size, void *msg, char *why, size_t n);
void cdsr_wire_cleanup(const cdsr_wire_type_t *t, void *msg);

#endif
