/* A result's bookkeeping (transfer_internal.h): its notes, its starting
 * state, and the clock its elapsed time and the budget are measured by. */
#include "transfer_internal.h"

#include <stdarg.h>
#include <stdio.h>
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
