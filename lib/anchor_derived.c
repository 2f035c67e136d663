#include "anchor_derived.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { XMID_YMOST = 8, XMID_YFEWEST = 9, YMID_XMOST = 10, YMID_XFEWEST = 11 };

int cdsr_anchor_derived_parse(const char *name, cdsr_anchor_derived_t *out)
{
    cdsr_anchor_derived_t d = {CDSR_ANCHOR_PLAIN, -1, 0};
    if (strcmp(name, "CentreFn") == 0) {
        d.kind = CDSR_ANCHOR_CENTRE;
    } else if ((d.base = cdsr_anchor_parse(name, NULL)) < 0) {
        /* FOut<N>CmFn: the plain name's first 10 or 11 characters, "Out". */
        const char *out_at = strstr(name, "Out");
        if (!out_at || out_at == name)
            return -1;
        char plain[32];
        size_t len = (size_t)(out_at - name);
        if (len + 3 > sizeof plain)
            return -1;
        memcpy(plain, name, len);
        strcpy(plain + len, "Fn");
        if ((d.base = cdsr_anchor_parse(plain, NULL)) < 0)
            return -1;
        const char *num = out_at + 3;
        char *end;
        if (*num < '1' || *num > '9')
            return -1;
        long n = strtol(num, &end, 10);
        if (n < 1 || n > CDSR_ANCHOR_DERIVED_MAX_AMOUNT)
            return -1;
        if (strcmp(end, "CmFn") == 0)
            d.kind = CDSR_ANCHOR_OUT_CM;
        else if (strcmp(end, "PcFn") == 0)
            d.kind = CDSR_ANCHOR_OUT_PC;
        else
            return -1;
        d.amount = (int)n;
    }
    if (out)
        *out = d;
    return 0;
}

int cdsr_anchor_derived_format(const cdsr_anchor_derived_t *d, char *buf, size_t n)
{
    int w;
    if (d->kind == CDSR_ANCHOR_CENTRE) {
        w = snprintf(buf, n, "CentreFn");
    } else {
        const char *plain = cdsr_anchor_name(d->base);
        if (!plain)
            return -1;
        if (d->kind == CDSR_ANCHOR_PLAIN) {
            w = snprintf(buf, n, "%s", plain);
        } else {
            if (d->amount < 1 || d->amount > CDSR_ANCHOR_DERIVED_MAX_AMOUNT)
                return -1;
            w = snprintf(buf, n, "%.*sOut%d%sFn", (int)strlen(plain) - 2, plain, d->amount,
                         d->kind == CDSR_ANCHOR_OUT_CM ? "Cm" : "Pc");
        }
    }
    return w >= 0 && (size_t)w < n ? 0 : -1;
}

void cdsr_anchor_derived_signs(int i, int *sx, int *sy)
{
    cdsr_anchor_fn_t fn;
    *sx = *sy = 0;
    if (cdsr_anchor_function(i, &fn) != 0)
        return;
    int pick = fn.pick == CDSR_ANCHOR_MAX ? 1 : fn.pick == CDSR_ANCHOR_MIN ? -1 : 0;
    int band = fn.most ? 1 : -1;
    if (fn.axis == 0) {
        *sx = pick;
        *sy = band;
    } else {
        *sy = pick;
        *sx = band;
    }
}

/* Below this (metres) an extent is flat. */
#define FLAT 1e-6

int cdsr_anchor_derived_eval(const cdsr_vec2_t plain[CDSR_ANCHOR_NFUNCTIONS], const cdsr_anchor_derived_t *d,
                             cdsr_vec2_t *out)
{
    cdsr_vec2_t ex = cdsr_vec2_sub(plain[YMID_XMOST], plain[YMID_XFEWEST]);
    cdsr_vec2_t ey = cdsr_vec2_sub(plain[XMID_YMOST], plain[XMID_YFEWEST]);
    if (d->kind == CDSR_ANCHOR_CENTRE) {
        out->x = 0.25 * (plain[8].x + plain[9].x + plain[10].x + plain[11].x);
        out->y = 0.25 * (plain[8].y + plain[9].y + plain[10].y + plain[11].y);
        return 0;
    }
    if (d->base < 0 || d->base >= CDSR_ANCHOR_NFUNCTIONS)
        return -1;
    if (d->kind == CDSR_ANCHOR_PLAIN) {
        *out = plain[d->base];
        return 0;
    }
    double w = hypot(ex.x, ex.y), h = hypot(ey.x, ey.y);
    cdsr_vec2_t ux, uy;
    if (w > FLAT && h > FLAT) {
        ux = (cdsr_vec2_t){ex.x / w, ex.y / w};
        uy = (cdsr_vec2_t){ey.x / h, ey.y / h};
    } else if (w > FLAT) {
        ux = (cdsr_vec2_t){ex.x / w, ex.y / w};
        uy = (cdsr_vec2_t){-ux.y, ux.x};
    } else if (h > FLAT) {
        uy = (cdsr_vec2_t){ey.x / h, ey.y / h};
        ux = (cdsr_vec2_t){uy.y, -uy.x};
    } else {
        return -1;
    }
    int sx, sy;
    cdsr_anchor_derived_signs(d->base, &sx, &sy);
    double ox = d->kind == CDSR_ANCHOR_OUT_CM ? d->amount / 100.0 : d->amount / 100.0 * w;
    double oy = d->kind == CDSR_ANCHOR_OUT_CM ? d->amount / 100.0 : d->amount / 100.0 * h;
    cdsr_vec2_t p = plain[d->base];
    out->x = p.x + sx * ox * ux.x + sy * oy * uy.x;
    out->y = p.y + sx * ox * ux.y + sy * oy * uy.y;
    return 0;
}

int cdsr_anchor_derived_lookup(const cdsr_case_t *c, const char *entity, const char *function, cdsr_vec2_t *out)
{
    const cdsr_case_anchor_t *row = cdsr_case_find_anchor(c, entity, function);
    if (row) {
        *out = row->point;
        return 0;
    }
    cdsr_anchor_derived_t d;
    if (cdsr_anchor_derived_parse(function, &d) != 0 || d.kind == CDSR_ANCHOR_PLAIN)
        return -1;
    cdsr_vec2_t plain[CDSR_ANCHOR_NFUNCTIONS];
    bool have[CDSR_ANCHOR_NFUNCTIONS] = {false};
    int nhave = 0;
    /* An entity's rows share its name's storage (lib/case.h): one
     * comparison settles each run of another entity's rows, and the
     * entity's own are known by their pointer once one matched. */
    const char *other = NULL, *mine = NULL;
    for (int i = 0; i < c->nanchors && nhave < CDSR_ANCHOR_NFUNCTIONS; i++) {
        const char *e = c->anchors[i].entity;
        if (e == other)
            continue;
        if (e != mine) {
            if (strcmp(e, entity) != 0) {
                other = e;
                continue;
            }
            mine = e;
        }
        int k = cdsr_anchor_parse(c->anchors[i].function, NULL);
        if (k >= 0 && !have[k]) {
            plain[k] = c->anchors[i].point;
            have[k] = true;
            nhave++;
        }
    }
    if (nhave < CDSR_ANCHOR_NFUNCTIONS)
        return -1;
    return cdsr_anchor_derived_eval(plain, &d, out);
}
