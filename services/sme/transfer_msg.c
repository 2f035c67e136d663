#include "transfer_msg.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "library_fact.h"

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

int cdsr_casemsg_to_case(const cdsr_qsr_case_t *m, cdsr_case_t *out, char *err, size_t errlen)
{
    cdsr_case_init(out);
    if (strlen(m->room) >= CDSR_CASE_NAME_MAX) {
        snprintf(err, errlen, "room name over %d characters", CDSR_CASE_NAME_MAX - 1);
        return -1;
    }
    strcpy(out->room, m->room);
    if (m->nroom > CDSR_POLYGON_MAX) {
        snprintf(err, errlen, "room polygon of %d points: at most %d", m->nroom, CDSR_POLYGON_MAX);
        return -1;
    }
    out->room_polygon.n = m->nroom;
    for (int i = 0; i < m->nroom; i++)
        out->room_polygon.v[i] = (cdsr_vec2_t){m->room_x[i], m->room_y[i]};
    for (int i = 0; i < m->nfacts; i++) {
        char text[CDSR_CASE_FACT_MAX];
        if (cdsr_casemsg_fact_text(&m->facts[i], text, sizeof text) != 0 ||
            cdsr_case_add_fact(out, text, m->facts[i].has_strength, m->facts[i].strength) != 0) {
            snprintf(err, errlen, "facts[%d]: longer than %d characters or too many facts", i, CDSR_CASE_FACT_MAX - 1);
            cdsr_case_clear(out);
            return -1;
        }
    }
    for (int i = 0; i < m->nanchors; i++) {
        const cdsr_anchor_t *a = &m->anchors[i];
        if (cdsr_case_add_anchor(out, a->entity, a->function, (cdsr_vec2_t){a->x, a->y}) != 0) {
            snprintf(err, errlen, "anchors[%d]: names too long or too many anchors", i);
            cdsr_case_clear(out);
            return -1;
        }
    }
    return 0;
}

void cdsr_casemsg_free(cdsr_qsr_case_t *m)
{
    free(m->room);
    for (int i = 0; i < m->nentities; i++)
        free(m->entities[i]);
    free(m->entities);
    for (int i = 0; i < m->nfacts; i++)
        cdsr_casemsg_fact_free(&m->facts[i]);
    free(m->facts);
    for (int i = 0; i < m->nanchors; i++) {
        free(m->anchors[i].entity);
        free(m->anchors[i].function);
    }
    free(m->anchors);
    free(m->room_x);
    free(m->room_y);
    memset(m, 0, sizeof *m);
}

static int add_entity(cdsr_qsr_case_t *m, int *cap, const char *name)
{
    if (name[0] == '(')
        return 0;
    for (int i = 0; i < m->nentities; i++)
        if (strcmp(m->entities[i], name) == 0)
            return 0;
    if (m->nentities >= CDSR_QSR_CASE_T_MAX_ENTITIES)
        return -1;
    if (m->nentities == *cap) {
        *cap = *cap ? 2 * *cap : 64;
        char **p = realloc(m->entities, (size_t)*cap * sizeof *p);
        if (!p)
            return -1;
        m->entities = p;
    }
    m->entities[m->nentities] = strdup(name);
    return m->entities[m->nentities++] ? 0 : -1;
}

int cdsr_casemsg_from_case(const cdsr_case_t *c, cdsr_qsr_case_t *m, char *err, size_t errlen)
{
    memset(m, 0, sizeof *m);
    if (c->nfacts > CDSR_QSR_CASE_T_MAX_FACTS || c->nanchors > CDSR_QSR_CASE_T_MAX_ANCHORS) {
        snprintf(err, errlen, "%d facts, %d anchors: at most %d and %d in a message", c->nfacts, c->nanchors,
                 CDSR_QSR_CASE_T_MAX_FACTS, CDSR_QSR_CASE_T_MAX_ANCHORS);
        return -1;
    }
    m->room = strdup(c->room);
    m->facts = calloc((size_t)c->nfacts + 1, sizeof *m->facts);
    m->anchors = calloc((size_t)c->nanchors + 1, sizeof *m->anchors);
    m->room_x = calloc((size_t)c->room_polygon.n + 1, sizeof *m->room_x);
    m->room_y = calloc((size_t)c->room_polygon.n + 1, sizeof *m->room_y);
    int cap = 0;
    if (!m->room || !m->facts || !m->anchors || !m->room_x || !m->room_y)
        goto nomem;
    for (int i = 0; i < c->nfacts; i++) {
        if (cdsr_casemsg_fact_from_text(c->facts[i].text, c->facts[i].has_strength, c->facts[i].strength,
                                        &m->facts[i], err, errlen) != 0) {
            cdsr_casemsg_free(m);
            return -1;
        }
        m->nfacts = i + 1;
        for (int k = 0; k < m->facts[i].nargs; k++)
            if (add_entity(m, &cap, m->facts[i].args[k]) != 0)
                goto nomem;
    }
    for (int i = 0; i < c->nanchors; i++) {
        m->anchors[i].entity = strdup(c->anchors[i].entity);
        m->anchors[i].function = strdup(c->anchors[i].function);
        m->anchors[i].x = c->anchors[i].point.x;
        m->anchors[i].y = c->anchors[i].point.y;
        m->nanchors = i + 1;
        if (!m->anchors[i].entity || !m->anchors[i].function || add_entity(m, &cap, c->anchors[i].entity) != 0)
            goto nomem;
    }
    m->nroom = c->room_polygon.n;
    for (int i = 0; i < c->room_polygon.n; i++) {
        m->room_x[i] = c->room_polygon.v[i].x;
        m->room_y[i] = c->room_polygon.v[i].y;
    }
    return 0;
nomem:
    cdsr_casemsg_free(m);
    snprintf(err, errlen, "out of memory or more than %d entities", CDSR_QSR_CASE_T_MAX_ENTITIES);
    return -1;
}
