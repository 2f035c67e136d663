#include "wire.h"

#include <inttypes.h>
#include <limits.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "validate.h"

_Static_assert(CDSR_WIRE_STRING_MAX == CDSR_VALIDATE_STRING_MAX, "the wire and validation agree on strings");

/* Where the walk is, kept on the stack and formatted only when a message is
 * refused: "objects[3].footprint_x". */
typedef struct path {
    const struct path *up;
    const char *field;
    int64_t index; /* -1: the field itself, not one of its elements */
} path_t;

typedef struct {
    const uint8_t *p;
    size_t size, pos;
    char *why;
    size_t n;
} cursor_t;

static size_t format_path(const path_t *at, char *out, size_t n)
{
    size_t len = 0;
    if (at == NULL || n == 0)
        return 0;
    if (at->up)
        len = format_path(at->up, out, n);
    int w = snprintf(out + len, n - len, "%s%s", at->up && at->up->field ? "." : "", at->field ? at->field : "");
    if (w > 0)
        len = len + (size_t)w < n ? len + (size_t)w : n - 1;
    if (at->index >= 0) {
        w = snprintf(out + len, n - len, "[%" PRId64 "]", at->index);
        if (w > 0)
            len = len + (size_t)w < n ? len + (size_t)w : n - 1;
    }
    return len;
}

static int refuse(cursor_t *c, const path_t *at, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static int refuse(cursor_t *c, const path_t *at, const char *fmt, ...)
{
    if (c->n == 0)
        return -1;
    size_t len = format_path(at, c->why, c->n);
    if (len > 0 && len + 1 < c->n)
        c->why[len++] = ' ';
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(c->why + len, c->n - len, fmt, ap);
    va_end(ap);
    return -1;
}

static size_t left(const cursor_t *c) { return c->size - c->pos; }

static int need(cursor_t *c, const path_t *at, uint64_t bytes)
{
    if (bytes > left(c))
        return refuse(c, at, "needs %" PRIu64 " bytes at byte %zu, %zu left", bytes, c->pos, left(c));
    return 0;
}

static int64_t read_be(const uint8_t *p, int width)
{
    uint64_t v = 0;
    for (int i = 0; i < width; i++)
        v = v << 8 | p[i];
    /* Sign-extend from the field's width. */
    int shift = 64 - 8 * width;
    return shift ? (int64_t)(v << shift) >> shift : (int64_t)v;
}

static int width_of(cdsr_wire_kind_t k)
{
    switch (k) {
    case CDSR_WIRE_INT8: return 1;
    case CDSR_WIRE_INT16: return 2;
    case CDSR_WIRE_INT32:
    case CDSR_WIRE_FLOAT: return 4;
    case CDSR_WIRE_INT64:
    case CDSR_WIRE_DOUBLE: return 8;
    default: return 0;
    }
}

static int check_string(cursor_t *c, const path_t *at)
{
    if (need(c, at, 4) != 0)
        return -1;
    int64_t len = read_be(c->p + c->pos, 4);
    c->pos += 4;
    if (len < 1)
        return refuse(c, at, "string length %" PRId64 " < 1 (its NUL)", len);
    if (len > CDSR_WIRE_STRING_MAX + 1)
        return refuse(c, at, "string length %" PRId64 " > %d (CDSR_WIRE_STRING_MAX and its NUL)", len,
                      CDSR_WIRE_STRING_MAX + 1);
    if ((uint64_t)len > left(c))
        return refuse(c, at, "string length %" PRId64 " > %zu bytes left", len, left(c));
    const uint8_t *s = c->p + c->pos;
    if (s[len - 1] != 0)
        return refuse(c, at, "string of length %" PRId64 " does not end in NUL", len);
    const uint8_t *nul = memchr(s, 0, (size_t)len);
    if (nul != s + len - 1)
        return refuse(c, at, "string has a NUL at %td of its length %" PRId64, nul - s, len);
    c->pos += (size_t)len;
    return 0;
}

static int check_struct(cursor_t *c, const cdsr_wire_type_t *t, const path_t *up, int depth);

/* One field: its dimensions against their counts and bounds, then its
 * elements. Integer scalars are recorded in value, for later counts (which
 * ints[] holds by field index). */
static int check_field(cursor_t *c, const cdsr_wire_field_t *f, const int64_t *ints, int64_t *value, const path_t *up,
                       int depth)
{
    path_t at = {up, f->name, -1};
    uint64_t elements = 1;
    for (int d = 0; d < f->ndims; d++) {
        const cdsr_wire_dim_t *dim = &f->dims[d];
        int64_t count = dim->count >= 0 ? ints[dim->count] : dim->fixed;
        if (count < 0)
            return refuse(c, &at, "count %" PRId64 " < 0", count);
        if (dim->max >= 0 && count > dim->max)
            return refuse(c, &at, "count %" PRId64 " > %s %" PRId32, count, dim->max_name, dim->max);
        elements *= (uint64_t)count;
        /* Every element takes at least a byte: this also keeps the product
         * of several dimensions from overflowing. */
        if (elements > left(c))
            return refuse(c, &at, "count %" PRId64 " > %zu bytes left", count, left(c));
    }
    int width = width_of(f->kind);
    if (width > 0) {
        if (need(c, &at, elements * (uint64_t)width) != 0)
            return -1;
        if (f->ndims == 0 && f->kind <= CDSR_WIRE_INT64)
            *value = read_be(c->p + c->pos, width);
        c->pos += (size_t)(elements * (uint64_t)width);
        return 0;
    }
    if (f->kind == CDSR_WIRE_STRUCT && f->type->min_size > 0 && elements > left(c) / (uint64_t)f->type->min_size)
        return refuse(c, &at, "count %" PRIu64 " of %d bytes or more each > %zu bytes left", elements,
                      f->type->min_size, left(c));
    for (uint64_t k = 0; k < elements; k++) {
        at.index = f->ndims > 0 ? (int64_t)k : -1;
        int rc = f->kind == CDSR_WIRE_STRING ? check_string(c, &at) : check_struct(c, f->type, &at, depth + 1);
        if (rc != 0)
            return -1;
    }
    return 0;
}

static int check_struct(cursor_t *c, const cdsr_wire_type_t *t, const path_t *up, int depth)
{
    if (depth > CDSR_WIRE_DEPTH_MAX)
        return refuse(c, up, "nested deeper than %d", CDSR_WIRE_DEPTH_MAX);
    if (t->nfields > CDSR_WIRE_FIELDS_MAX)
        return refuse(c, up, "%s has more than %d fields", t->name, CDSR_WIRE_FIELDS_MAX);
    int64_t ints[CDSR_WIRE_FIELDS_MAX] = {0};
    for (int i = 0; i < t->nfields; i++)
        if (check_field(c, &t->fields[i], ints, &ints[i], up, depth) != 0)
            return -1;
    return 0;
}

int cdsr_wire_check(const cdsr_wire_type_t *t, const void *data, size_t size, char *why, size_t n)
{
    cursor_t c = {data, size, 0, why, n};
    if (n > 0)
        why[0] = '\0';
    if (size > INT_MAX)
        return refuse(&c, NULL, "%zu bytes: more than a decoder takes", size);
    if (size < 8)
        return refuse(&c, NULL, "%zu bytes: shorter than a fingerprint", size);
    uint64_t got = (uint64_t)read_be(c.p, 8), want = (uint64_t)t->fingerprint();
    if (got != want)
        return refuse(&c, NULL, "fingerprint 0x%016" PRIx64 " is not %s's 0x%016" PRIx64, got, t->name, want);
    c.pos = 8;
    if (check_struct(&c, t, NULL, 0) != 0)
        return -1;
    if (c.pos != size)
        return refuse(&c, NULL, "%zu bytes after the %zu of a whole %s", size - c.pos, c.pos, t->name);
    return 0;
}

int cdsr_wire_decode(const cdsr_wire_type_t *t, const void *data, size_t size, void *msg, char *why, size_t n)
{
    if (cdsr_wire_check(t, data, size, why, n) != 0)
        return -1;
    memset(msg, 0, t->msg_size);
    int rc = t->decode(data, (int)size, msg);
    if (rc != (int)size) {
        snprintf(why, n, "passed the wire check but %s's decoder returned %d of %zu bytes (a bug of lib/wire.c)",
                 t->name, rc, size);
        return -1;
    }
    return 0;
}

void cdsr_wire_cleanup(const cdsr_wire_type_t *t, void *msg) { t->cleanup(msg); }
