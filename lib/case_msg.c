#include "case_msg.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int cdsr_case_fact_split(const char *text, char *buf, size_t bufsize, const char **pred, const char **args,
                         int max_args)
{
    size_t len = strlen(text);
    if (len < 3 || text[0] != '(' || text[len - 1] != ')' || len + 1 > bufsize)
        return -1;
    memcpy(buf, text + 1, len - 2);
    buf[len - 2] = '\0';
    char *s = buf;
    int n = -1;                       /* the predicate, then arguments */
    while (*s) {
        while (*s == ' ' || *s == '\t')
            *s++ = '\0';
        if (!*s)
            break;
        char *start = s;
        int depth = 0;
        for (; *s && (depth > 0 || (*s != ' ' && *s != '\t')); s++) {
            if (*s == '(')
                depth++;
            else if (*s == ')' && --depth < 0)
                return -1;
        }
        if (depth != 0)
            return -1;
        if (n < 0) {
            if (*start == '(')
                return -1;            /* a predicate is a name */
            *pred = start;
        } else {
            if (n >= max_args)
                return -1;
            args[n] = start;
        }
        n++;
    }
    return n < 0 ? -1 : n;
}

/* ---- a set of entity names, for the message's entity list ---- */

typedef struct {
    const char **keys;
    size_t mask;
} nameset_t;

static size_t slot(const nameset_t *s, const char *key)
{
    size_t h = 1469598103934665603ull;
    for (const char *p = key; *p; p++)
        h = (h ^ (unsigned char)*p) * 1099511628211ull;
    size_t i = h & s->mask;
    while (s->keys[i] && strcmp(s->keys[i], key) != 0)
        i = (i + 1) & s->mask;
    return i;
}

/* true when key was not yet in the set (and now is). */
static bool set_add(nameset_t *s, const char *key)
{
    size_t i = slot(s, key);
    if (s->keys[i])
        return false;
    s->keys[i] = key;
    return true;
}

static char *dup(const char *s)
{
    size_t n = strlen(s) + 1;
    char *d = malloc(n);
    if (d)
        memcpy(d, s, n);
    return d;
}

void cdsr_case_msg_free(cdsr_qsr_case_t *msg)
{
    free(msg->room);
    for (int i = 0; i < msg->nentities; i++)
        free(msg->entities[i]);
    free(msg->entities);
    for (int i = 0; i < msg->nfacts; i++) {
        cdsr_fact_t *f = &msg->facts[i];
        free(f->predicate);
        for (int k = 0; k < f->nargs; k++)
            free(f->args[k]);
        free(f->args);
    }
    free(msg->facts);
    for (int i = 0; i < msg->nanchors; i++) {
        free(msg->anchors[i].entity);
        free(msg->anchors[i].function);
    }
    free(msg->anchors);
    free(msg->room_x);
    free(msg->room_y);
    memset(msg, 0, sizeof *msg);
}

static int to_msg_fail(cdsr_qsr_case_t *msg, char *err, const char *what, int i)
{
    snprintf(err, CDSR_CASE_ERROR_MAX, what, i);
    cdsr_case_msg_free(msg);
    return -1;
}

static int add_entities(const cdsr_case_t *c, cdsr_qsr_case_t *msg, char *err)
{
    size_t cap = 16;
    while (cap < 2 * ((size_t)c->nfacts + (size_t)c->nanchors + 1))
        cap *= 2;
    nameset_t set = {calloc(cap, sizeof(char *)), cap - 1};
    /* Every fact could name a new entity; the message holds at most MAX. */
    msg->entities = calloc(CDSR_QSR_CASE_T_MAX_ENTITIES, sizeof *msg->entities);
    if (!set.keys || !msg->entities) {
        free(set.keys);
        return to_msg_fail(msg, err, "case: out of memory listing entities%.0d", 0);
    }
    char buf[CDSR_CASE_FACT_MAX];
    /* Keys point at strings that live as long as the set: the case's. */
    const char *room = c->room;
    int total = c->nfacts + c->nanchors + 1;
    for (int k = 0; k < total; k++) {
        const char *name = NULL;
        char *own = NULL;
        if (k == 0) {
            name = room[0] ? room : NULL;
        } else if (k <= c->nfacts) {
            const char *pred, *args[2];
            if (strncmp(c->facts[k - 1].text, "(isa ", 5) != 0 ||
                cdsr_case_fact_split(c->facts[k - 1].text, buf, sizeof buf, &pred, args, 2) != 2)
                continue;
            /* args point into buf, which the next fact reuses. */
            own = dup(args[0]);
            name = own;
        } else {
            name = c->anchors[k - 1 - c->nfacts].entity;
        }
        if (!name)
            continue;
        if (set_add(&set, name)) {
            if (msg->nentities >= CDSR_QSR_CASE_T_MAX_ENTITIES) {
                free(own);
                free(set.keys);
                return to_msg_fail(msg, err, "case: more than %d entities for a QSR_CASE message",
                                   CDSR_QSR_CASE_T_MAX_ENTITIES);
            }
            char *d = own ? own : dup(name);
            if (!d) {
                free(set.keys);
                return to_msg_fail(msg, err, "case: out of memory listing entities%.0d", 0);
            }
            msg->entities[msg->nentities++] = d;
            /* The set now points at the message's copy, which stays. */
            set.keys[slot(&set, name)] = d;
        } else {
            free(own);
        }
    }
    free(set.keys);
    return 0;
}

int cdsr_case_to_msg(const cdsr_case_t *c, int64_t utime, cdsr_qsr_case_t *msg, char *err)
{
    memset(msg, 0, sizeof *msg);
    msg->utime = utime;
    if (c->nfacts > CDSR_QSR_CASE_T_MAX_FACTS)
        return to_msg_fail(msg, err, "case: %d facts exceed a QSR_CASE message's bound", c->nfacts);
    if (c->nanchors > CDSR_QSR_CASE_T_MAX_ANCHORS)
        return to_msg_fail(msg, err, "case: %d anchors exceed a QSR_CASE message's bound", c->nanchors);
    if (c->room_polygon.n > CDSR_QSR_CASE_T_MAX_ROOM_POINTS)
        return to_msg_fail(msg, err, "case: a room of %d points exceeds a QSR_CASE message's bound",
                           c->room_polygon.n);
    msg->room = dup(c->room);
    msg->facts = calloc((size_t)c->nfacts + 1, sizeof *msg->facts);
    msg->anchors = calloc((size_t)c->nanchors + 1, sizeof *msg->anchors);
    msg->room_x = malloc(((size_t)c->room_polygon.n + 1) * sizeof(double));
    msg->room_y = malloc(((size_t)c->room_polygon.n + 1) * sizeof(double));
    if (!msg->room || !msg->facts || !msg->anchors || !msg->room_x || !msg->room_y)
        return to_msg_fail(msg, err, "case: out of memory for a message%.0d", 0);
    if (add_entities(c, msg, err) != 0)
        return -1;
    char buf[CDSR_CASE_FACT_MAX];
    for (int i = 0; i < c->nfacts; i++) {
        const cdsr_case_fact_t *f = &c->facts[i];
        const char *pred, *args[CDSR_FACT_T_MAX_ARGS];
        int na = cdsr_case_fact_split(f->text, buf, sizeof buf, &pred, args, CDSR_FACT_T_MAX_ARGS);
        if (na < 0)
            return to_msg_fail(msg, err, "case: fact %d is not (predicate args...) with at most 8 arguments", i + 1);
        cdsr_fact_t *m = &msg->facts[msg->nfacts++];
        m->predicate = dup(pred);
        m->args = calloc((size_t)na + 1, sizeof *m->args);
        if (!m->predicate || !m->args)
            return to_msg_fail(msg, err, "case: out of memory at fact %d", i + 1);
        for (int k = 0; k < na; k++) {
            if (!(m->args[k] = dup(args[k])))
                return to_msg_fail(msg, err, "case: out of memory at fact %d", i + 1);
            m->nargs++;
        }
        m->has_strength = f->has_strength;
        m->strength = f->has_strength ? f->strength : 0.0;
    }
    for (int i = 0; i < c->nanchors; i++) {
        cdsr_anchor_t *a = &msg->anchors[msg->nanchors++];
        a->entity = dup(c->anchors[i].entity);
        a->function = dup(c->anchors[i].function);
        if (!a->entity || !a->function)
            return to_msg_fail(msg, err, "case: out of memory at anchor %d", i + 1);
        a->x = c->anchors[i].point.x;
        a->y = c->anchors[i].point.y;
    }
    msg->nroom = c->room_polygon.n;
    for (int i = 0; i < c->room_polygon.n; i++) {
        msg->room_x[i] = c->room_polygon.v[i].x;
        msg->room_y[i] = c->room_polygon.v[i].y;
    }
    return 0;
}

static int from_msg_fail(cdsr_case_t *out, char *err, const char *what, int i)
{
    snprintf(err, CDSR_CASE_ERROR_MAX, what, i);
    cdsr_case_clear(out);
    return -1;
}

int cdsr_case_from_msg(const cdsr_qsr_case_t *msg, cdsr_case_t *out, char *err)
{
    cdsr_case_clear(out);
    if (msg->room && strlen(msg->room) >= sizeof out->room)
        return from_msg_fail(out, err, "QSR_CASE: the room name is longer than %d characters",
                             (int)sizeof out->room - 1);
    snprintf(out->room, sizeof out->room, "%s", msg->room ? msg->room : "");
    if (msg->nroom > CDSR_POLYGON_MAX)
        return from_msg_fail(out, err, "QSR_CASE: a room of %d points exceeds CDSR_POLYGON_MAX", msg->nroom);
    out->room_polygon.n = msg->nroom;
    for (int i = 0; i < msg->nroom; i++)
        out->room_polygon.v[i] = (cdsr_vec2_t){msg->room_x[i], msg->room_y[i]};
    char text[CDSR_CASE_FACT_MAX];
    for (int i = 0; i < msg->nfacts; i++) {
        const cdsr_fact_t *f = &msg->facts[i];
        size_t len = 0;
        int w = snprintf(text, sizeof text, "(%s", f->predicate);
        len = w > 0 ? (size_t)w : sizeof text;
        for (int k = 0; k < f->nargs && len < sizeof text; k++) {
            w = snprintf(text + len, sizeof text - len, " %s", f->args[k]);
            len += w > 0 ? (size_t)w : sizeof text;
        }
        if (len < sizeof text) {
            w = snprintf(text + len, sizeof text - len, ")");
            len += w > 0 ? (size_t)w : sizeof text;
        }
        if (len >= sizeof text)
            return from_msg_fail(out, err, "QSR_CASE: facts[%d] is longer than a case fact", i);
        if (cdsr_case_add_fact(out, text, f->has_strength, f->strength) != 0)
            return from_msg_fail(out, err, "QSR_CASE: cannot add facts[%d] (bound or memory)", i);
    }
    for (int i = 0; i < msg->nanchors; i++) {
        const cdsr_anchor_t *a = &msg->anchors[i];
        if (cdsr_case_add_anchor(out, a->entity, a->function, (cdsr_vec2_t){a->x, a->y}) != 0)
            return from_msg_fail(out, err, "QSR_CASE: cannot add anchors[%d] (name too long, bound or memory)", i);
    }
    return 0;
}
