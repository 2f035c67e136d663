#include "transfer_msg.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fact.h"

int cdsr_casemsg_fact_text(const cdsr_fact_t *f, char *buf, size_t n)
{
    size_t len = 0;
    int w = snprintf(buf, n, "(%s", f->predicate);
    if (w < 0 || (size_t)w >= n)
        return -1;
    len = (size_t)w;
    for (int i = 0; i < f->nargs; i++) {
        w = snprintf(buf + len, n - len, " %s", f->args[i]);
        if (w < 0 || (size_t)w >= n - len)
            return -1;
        len += (size_t)w;
    }
    if (len + 2 > n)
        return -1;
    buf[len++] = ')';
    buf[len] = '\0';
    return 0;
}

void cdsr_casemsg_fact_free(cdsr_fact_t *f)
{
    free(f->predicate);
    for (int i = 0; i < f->nargs; i++)
        free(f->args[i]);
    free(f->args);
    memset(f, 0, sizeof *f);
}

int cdsr_casemsg_fact_from_text(const char *text, int has_strength, double strength, cdsr_fact_t *out, char *err,
                                size_t errlen)
{
    memset(out, 0, sizeof *out);
    cdsr_fact_parts_t p;
    if (cdsr_fact_split(text, &p, err, errlen) != 0)
        return -1;
    if (p.nargs > CDSR_FACT_T_MAX_ARGS) {
        snprintf(err, errlen, "'%s': more than %d arguments", text, CDSR_FACT_T_MAX_ARGS);
        return -1;
    }
    out->predicate = strdup(p.functor);
    out->args = calloc((size_t)(p.nargs ? p.nargs : 1), sizeof *out->args);
    if (!out->predicate || !out->args) {
        cdsr_casemsg_fact_free(out);
        snprintf(err, errlen, "out of memory");
        return -1;
    }
    for (int i = 0; i < p.nargs; i++) {
        out->args[i] = strdup(p.args[i]);
        out->nargs = i + 1;
        if (!out->args[i]) {
            cdsr_casemsg_fact_free(out);
            snprintf(err, errlen, "out of memory");
            return -1;
        }
    }
    out->has_strength = has_strength ? 1 : 0;
    out->strength = has_strength ? strength : 0.0;
    return 0;
}
