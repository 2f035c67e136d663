/* A result's bookkeeping (transfer_internal.h): its notes, its starting
 * state, and the clock its elapsed time and the budget are measured by. */
#include "transfer_internal.h"

#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

int64_t cdsr_transfer_now_us(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (int64_t)ts.tv_sec * 1000000 + ts.tv_nsec / 1000;
}

/* Appends to a string of n bytes, keeping it NUL-terminated when full. */
static void vappend(char *buf, size_t n, const char *fmt, va_list ap)
{
    size_t len = strlen(buf);
    if (len + 1 < n)
        vsnprintf(buf + len, n - len, fmt, ap);
}

/* Appends to a result's message. */
void cdsr_transfer_note(cdsr_transfer_result_t *r, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vappend(r->message, sizeof r->message, fmt, ap);
    va_end(ap);
}

/* Appends to what a result's answer used (its how). */
void cdsr_transfer_note_how(cdsr_transfer_result_t *r, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vappend(r->how, sizeof r->how, fmt, ap);
    va_end(ap);
}

/* Every field a transfer reads or reports, without clearing the large
 * arrays (polygon, segments): their counts say what is valid. */
void cdsr_transfer_result_init(cdsr_transfer_result_t *r, const char *type)
{
    r->status = CDSR_TRANSFER_OK;
    r->message[0] = '\0';
    snprintf(r->region_type, sizeof r->region_type, "%s", type ? type : "");
    r->polygon.n = 0;
    r->base_room[0] = '\0';
    r->mapping_rank = -1;
    r->score = r->sme_score = 0;
    r->ncorrespondences = r->ninferences = 0;
    r->simple_how = CDSR_SIMPLE_ALREADY;
    r->clipped = false;
    r->pieces = 0;
    r->nsegments = 0;
    r->orientation = 0;
    r->bases_tried = r->mappings_tried = 0;
    r->elapsed_us = 0;
    r->content = 0;
    r->nascended = r->ncarried = 0;
    r->foreign_guess = false;
    r->drawn = false;
    r->drawn_area = 0;
    r->how[0] = '\0';
    r->combined = 0;
}

/* The packed form: the struct's bytes in order, of its polygon's vertices
 * and its segments only the n and nsegments that are valid. */
typedef struct {
    size_t at, len;
} span_t;

_Static_assert(offsetof(cdsr_transfer_result_t, polygon.n) < offsetof(cdsr_transfer_result_t, polygon.v) &&
                   offsetof(cdsr_transfer_result_t, nsegments) > offsetof(cdsr_transfer_result_t, polygon.v) &&
                   offsetof(cdsr_transfer_result_t, nsegments) < offsetof(cdsr_transfer_result_t, segments),
               "a packed result reads each count before the array it counts");

static int spans(const cdsr_transfer_result_t *r, span_t out[5])
{
    int n = r->polygon.n < 0 ? 0 : r->polygon.n > CDSR_POLYGON_MAX ? CDSR_POLYGON_MAX : r->polygon.n;
    int ns = r->nsegments < 0                           ? 0
             : r->nsegments > CDSR_TRANSFER_MAX_SEGMENTS ? CDSR_TRANSFER_MAX_SEGMENTS
                                                         : r->nsegments;
    size_t v = offsetof(cdsr_transfer_result_t, polygon.v), v_end = v + sizeof r->polygon.v;
    size_t g = offsetof(cdsr_transfer_result_t, segments), g_end = g + sizeof r->segments;
    out[0] = (span_t){0, v};
    out[1] = (span_t){v, (size_t)n * sizeof r->polygon.v[0]};
    out[2] = (span_t){v_end, g - v_end};
    out[3] = (span_t){g, (size_t)ns * sizeof r->segments[0]};
    out[4] = (span_t){g_end, sizeof *r - g_end};
    return 5;
}

void *cdsr_transfer_result_pack(const cdsr_transfer_result_t *r)
{
    span_t sp[5];
    int k = spans(r, sp);
    size_t bytes = 0;
    for (int i = 0; i < k; i++)
        bytes += sp[i].len;
    unsigned char *p = malloc(bytes), *at = p;
    for (int i = 0; p && i < k; i++) {
        memcpy(at, (const unsigned char *)r + sp[i].at, sp[i].len);
        at += sp[i].len;
    }
    return p;
}

void cdsr_transfer_result_unpack(const void *packed, cdsr_transfer_result_t *out)
{
    memset(out, 0, sizeof *out);
    const unsigned char *at = packed;
    span_t sp[5];
    /* A span's length is known once the spans before it are read: the
     * polygon's count lies in the first, the segments' in the third. */
    for (int i = 0; i < 5; i++) {
        spans(out, sp);
        memcpy((unsigned char *)out + sp[i].at, at, sp[i].len);
        at += sp[i].len;
    }
}
