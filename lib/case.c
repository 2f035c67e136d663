#include "case.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

struct cdsr_case_block {
    cdsr_case_block_t *next;
    size_t used, cap;
    char buf[];
};

void cdsr_case_init(cdsr_case_t *c) { memset(c, 0, sizeof *c); }

static void free_blocks(cdsr_case_block_t *b)
{
    while (b) {
        cdsr_case_block_t *next = b->next;
        free(b);
        b = next;
    }
}

void cdsr_case_clear(cdsr_case_t *c)
{
    free(c->facts);
    free(c->anchors);
    free_blocks(c->strings);
    cdsr_case_init(c);
}

/* A copy of s in the case's blocks, or NULL out of memory. Blocks double
 * from 1 KB to 64 KB, so a small case wastes little and a large one
 * allocates rarely. */
static const char *keep_string(cdsr_case_t *c, const char *s)
{
    size_t n = strlen(s) + 1;
    cdsr_case_block_t *b = c->strings;
    if (!b || b->cap - b->used < n) {
        size_t cap = b ? 2 * b->cap : 1024;
        if (cap > 65536)
            cap = 65536;
        if (cap < n)
            cap = n;
        cdsr_case_block_t *nb = malloc(sizeof *nb + cap);
        if (!nb)
            return NULL;
        nb->next = b;
        nb->used = 0;
        nb->cap = cap;
        c->strings = b = nb;
    }
    char *p = b->buf + b->used;
    memcpy(p, s, n);
    b->used += n;
    return p;
}

/* The case's copy of an anchor's name: the one a recent anchor has when
 * equal (anchors come entity by entity, each with the same few
 * functions), else a new one. */
static const char *anchor_string(cdsr_case_t *c, const char *s, bool function)
{
    for (int i = c->nanchors - 1; i >= 0 && i >= c->nanchors - 32; i--) {
        const char *t = function ? c->anchors[i].function : c->anchors[i].entity;
        if (strcmp(t, s) == 0)
            return t;
    }
    return keep_string(c, s);
}

/* Doubles *cap until it holds need items; -1 past max or on no memory. */
static int grow(void **items, int *cap, int need, size_t size, int max)
{
    if (need <= *cap)
        return 0;
    if (need > max)
        return -1;
    int ncap = *cap ? *cap : 64;
    while (ncap < need)
        ncap *= 2;
    if (ncap > max)
        ncap = max;
    void *p = realloc(*items, (size_t)ncap * size);
    if (!p)
        return -1;
    *items = p;
    *cap = ncap;
    return 0;
}

int cdsr_case_add_fact(cdsr_case_t *c, const char *text, bool has_strength, double strength)
{
    if (strlen(text) >= CDSR_CASE_FACT_MAX)
        return -1;
    if (grow((void **)&c->facts, &c->facts_cap, c->nfacts + 1, sizeof *c->facts, CDSR_CASE_MAX_FACTS) != 0)
        return -1;
    const char *t = keep_string(c, text);
    if (!t)
        return -1;
    cdsr_case_fact_t *f = &c->facts[c->nfacts++];
    f->text = t;
    f->has_strength = has_strength;
    f->strength = has_strength ? strength : 0.0;
    f->line = f->col = 0;
    return 0;
}

int cdsr_case_set_fact_text(cdsr_case_t *c, int i, const char *text)
{
    if (i < 0 || i >= c->nfacts || strlen(text) >= CDSR_CASE_FACT_MAX)
        return -1;
    const char *t = keep_string(c, text);
    if (!t)
        return -1;
    c->facts[i].text = t;
    return 0;
}

int cdsr_case_add_anchor(cdsr_case_t *c, const char *entity, const char *function, cdsr_vec2_t p)
{
    if (strlen(entity) >= CDSR_CASE_NAME_MAX || strlen(function) >= CDSR_CASE_NAME_MAX)
        return -1;
    if (grow((void **)&c->anchors, &c->anchors_cap, c->nanchors + 1, sizeof *c->anchors, CDSR_CASE_MAX_ANCHORS) != 0)
        return -1;
    const char *e = anchor_string(c, entity, false), *fn = anchor_string(c, function, true);
    if (!e || !fn)
        return -1;
    cdsr_case_anchor_t *a = &c->anchors[c->nanchors++];
    a->entity = e;
    a->function = fn;
    a->point = p;
    return 0;
}

/* compact()'s map from a string's old place to its new one, keyed by the
 * old pointer (anchors share strings: each is moved once). */
typedef struct {
    const char *from;
    char *to;
} moved_t;

static moved_t *moved_slot(moved_t *tab, size_t mask, const char *s)
{
    size_t h = ((uintptr_t)s >> 3) * 0x9e3779b97f4a7c15ULL;
    for (size_t i = h & mask;; i = (i + 1) & mask)
        if (!tab[i].from || tab[i].from == s)
            return &tab[i];
}

static void move_string(const char **s, moved_t *tab, size_t mask, cdsr_case_block_t *nb)
{
    moved_t *m = moved_slot(tab, mask, *s);
    if (!m->to) {
        size_t n = strlen(*s) + 1;
        m->to = nb->buf + nb->used;
        memcpy(m->to, *s, n);
        nb->used += n;
    }
    *s = m->to;
}

void cdsr_case_compact(cdsr_case_t *c)
{
    if (c->nfacts > 0 && c->nfacts < c->facts_cap) {
        cdsr_case_fact_t *f = realloc(c->facts, (size_t)c->nfacts * sizeof *f);
        if (f)
            c->facts = f, c->facts_cap = c->nfacts;
    }
    if (c->nanchors > 0 && c->nanchors < c->anchors_cap) {
        cdsr_case_anchor_t *a = realloc(c->anchors, (size_t)c->nanchors * sizeof *a);
        if (a)
            c->anchors = a, c->anchors_cap = c->nanchors;
    }
    if (!c->strings || !c->strings->next)
        return; /* one block already: at most its slack to gain */
    size_t nrefs = (size_t)c->nfacts + 2 * (size_t)c->nanchors, mask = 15;
    while (mask + 1 < 2 * nrefs)
        mask = 2 * mask + 1;
    moved_t *tab = calloc(mask + 1, sizeof *tab);
    if (!tab)
        return;
    /* First the exact size: each distinct string once. */
    size_t total = 0;
    for (size_t k = 0; k < nrefs; k++) {
        const char *s = k < (size_t)c->nfacts ? c->facts[k].text
                        : (k - c->nfacts) % 2 ? c->anchors[(k - c->nfacts) / 2].function
                                              : c->anchors[(k - c->nfacts) / 2].entity;
        moved_t *m = moved_slot(tab, mask, s);
        if (!m->from) {
            m->from = s;
            total += strlen(s) + 1;
        }
    }
    cdsr_case_block_t *nb = malloc(sizeof *nb + total);
    if (!nb) {
        free(tab);
        return;
    }
    nb->next = NULL;
    nb->used = 0;
    nb->cap = total;
    for (int i = 0; i < c->nfacts; i++)
        move_string(&c->facts[i].text, tab, mask, nb);
    for (int i = 0; i < c->nanchors; i++) {
        move_string(&c->anchors[i].entity, tab, mask, nb);
        move_string(&c->anchors[i].function, tab, mask, nb);
    }
    free(tab);
    free_blocks(c->strings);
    c->strings = nb;
}

size_t cdsr_case_bytes(const cdsr_case_t *c)
{
    size_t n = (size_t)c->facts_cap * sizeof *c->facts + (size_t)c->anchors_cap * sizeof *c->anchors;
    for (const cdsr_case_block_t *b = c->strings; b; b = b->next)
        n += sizeof *b + b->cap;
    return n;
}

const cdsr_case_anchor_t *cdsr_case_find_anchor(const cdsr_case_t *c, const char *entity, const char *function)
{
    /* An entity's rows come together and share its name's storage
     * (anchor_string), so one comparison rules out all of them. */
    const char *other = NULL;
    for (int i = 0; i < c->nanchors; i++) {
        const char *e = c->anchors[i].entity;
        if (e == other)
            continue;
        if (strcmp(e, entity) != 0) {
            other = e;
            continue;
        }
        if (strcmp(c->anchors[i].function, function) == 0)
            return &c->anchors[i];
    }
    return NULL;
}

int cdsr_case_write(const cdsr_case_t *c, FILE *f)
{
    if (c->room[0])
        fprintf(f, ";@roomentity %s\n", c->room);
    if (c->room_polygon.n > 0) {
        fprintf(f, ";@room");
        for (int i = 0; i < c->room_polygon.n; i++)
            fprintf(f, " %.17g %.17g", c->room_polygon.v[i].x, c->room_polygon.v[i].y);
        fprintf(f, "\n");
    }
    for (int i = 0; i < c->nanchors; i++) {
        const cdsr_case_anchor_t *a = &c->anchors[i];
        fprintf(f, ";@anchor %s %s %.17g %.17g\n", a->entity, a->function, a->point.x, a->point.y);
    }
    for (int i = 0; i < c->nfacts; i++) {
        const cdsr_case_fact_t *fa = &c->facts[i];
        if (fa->has_strength)
            fprintf(f, "%s %.17g\n", fa->text, fa->strength); /* as the bus carries it: exact */
        else
            fprintf(f, "%s\n", fa->text);
    }
    return ferror(f) ? -1 : 0;
}

static int fail(char *err, const char *name, int line, int col, const char *what)
{
    snprintf(err, CDSR_CASE_ERROR_MAX, "%s:%d:%d: %s", name, line, col, what);
    return CDSR_CASE_EPARSE;
}

/* A bound reached: as fail(), another status. */
static int limit(char *err, const char *name, int line, int col, const char *what)
{
    fail(err, name, line, col, what);
    return CDSR_CASE_ELIMIT;
}

static int read_directive(cdsr_case_t *c, char *s, const char *name, int line, cdsr_case_directive_fn other,
                          void *ctx, char *err)
{
    char whole[4096];
    snprintf(whole, sizeof whole, "%s", s);
    char *save = NULL;
    char *word = strtok_r(s, " \t\r\n", &save);
    if (!word)
        return 0;
    if (strcmp(word, "roomentity") == 0) {
        char *e = strtok_r(NULL, " \t\r\n", &save);
        if (!e || strlen(e) >= CDSR_CASE_NAME_MAX)
            return fail(err, name, line, 3, "expected a room entity name after ;@roomentity");
        strcpy(c->room, e);
        return 0;
    }
    if (strcmp(word, "anchor") == 0) {
        char *e = strtok_r(NULL, " \t\r\n", &save), *fn = strtok_r(NULL, " \t\r\n", &save);
        char *xs = strtok_r(NULL, " \t\r\n", &save), *ys = strtok_r(NULL, " \t\r\n", &save);
        char *end1 = NULL, *end2 = NULL;
        if (!e || !fn || !xs || !ys)
            return fail(err, name, line, 3, "expected ;@anchor ENTITY FUNCTION X Y");
        double x = strtod(xs, &end1), y = strtod(ys, &end2);
        if (*end1 || *end2 || !isfinite(x) || !isfinite(y))
            return fail(err, name, line, 3, "anchor coordinates must be finite numbers");
        if (cdsr_case_add_anchor(c, e, fn, (cdsr_vec2_t){x, y}) != 0)
            return limit(err, name, line, 3, "anchor names too long or too many anchors");
        return 0;
    }
    if (strcmp(word, "room") == 0) {
        c->room_polygon.n = 0;
        for (;;) {
            char *xs = strtok_r(NULL, " \t\r\n", &save);
            if (!xs)
                break;
            char *ys = strtok_r(NULL, " \t\r\n", &save), *end1 = NULL, *end2 = NULL;
            if (!ys)
                return fail(err, name, line, 3, "room polygon has an odd number of coordinates");
            double x = strtod(xs, &end1), y = strtod(ys, &end2);
            if (*end1 || *end2 || !isfinite(x) || !isfinite(y))
                return fail(err, name, line, 3, "room coordinates must be finite numbers");
            if (c->room_polygon.n >= CDSR_POLYGON_MAX)
                return limit(err, name, line, 3, "room polygon has more than CDSR_POLYGON_MAX vertices");
            c->room_polygon.v[c->room_polygon.n++] = (cdsr_vec2_t){x, y};
        }
        return 0;
    }
    /* an unknown directive is a comment, for forward compatibility */
    return other && other(ctx, whole, name, line, err) != 0 ? CDSR_CASE_EDIRECTIVE : 0;
}

int cdsr_case_read(cdsr_case_t *c, FILE *f, const char *name, char *err)
{
    return cdsr_case_read_with(c, f, name, NULL, NULL, err);
}

int cdsr_case_read_with(cdsr_case_t *c, FILE *f, const char *name, cdsr_case_directive_fn other, void *ctx,
                        char *err)
{
    char buf[4096];
    int line = 0;
    while (fgets(buf, sizeof buf, f)) {
        line++;
        size_t len = strlen(buf);
        if (len == sizeof buf - 1 && buf[len - 1] != '\n')
            return limit(err, name, line, (int)len, "line longer than 4095 characters");
        while (len > 0 && (buf[len - 1] == '\n' || buf[len - 1] == '\r'))
            buf[--len] = '\0';
        char *s = buf;
        while (isspace((unsigned char)*s))
            s++;
        if (*s == '\0')
            continue;
        if (*s == ';') {
            int rc = s[1] == '@' ? read_directive(c, s + 2, name, line, other, ctx, err) : 0;
            if (rc != 0)
                return rc;
            continue;
        }
        if (*s != '(')
            return fail(err, name, line, (int)(s - buf) + 1, "expected '(' to start a fact");
        int depth = 0;
        char *p = s;
        for (; *p; p++) {
            if (*p == '(')
                depth++;
            else if (*p == ')' && --depth == 0)
                break;
            else if (*p == ';')
                break;
        }
        if (depth != 0 || *p != ')')
            return fail(err, name, line, (int)(s - buf) + 1, "unbalanced parentheses: expected ')'");
        size_t flen = (size_t)(p - s) + 1;
        if (flen >= CDSR_CASE_FACT_MAX)
            return limit(err, name, line, (int)(s - buf) + 1, "fact longer than CDSR_CASE_FACT_MAX characters");
        char fact[CDSR_CASE_FACT_MAX];
        memcpy(fact, s, flen);
        fact[flen] = '\0';
        char *rest = p + 1;
        while (isspace((unsigned char)*rest))
            rest++;
        bool has = false;
        double strength = 0.0;
        if (*rest && *rest != ';') {
            char *end = NULL;
            errno = 0;
            strength = strtod(rest, &end);
            while (end && isspace((unsigned char)*end))
                end++;
            if (end == rest || (end && *end && *end != ';') || !isfinite(strength) || strength < 0.0 || strength > 1.0)
                return fail(err, name, line, (int)(rest - buf) + 1, "expected a strength in [0, 1] after the fact");
            has = true;
        }
        if (cdsr_case_add_fact(c, fact, has, strength) != 0)
            return limit(err, name, line, 1, "too many facts");
        c->facts[c->nfacts - 1].line = line;
        c->facts[c->nfacts - 1].col = (int)(s - buf) + 1;
    }
    if (ferror(f))
        return fail(err, name, line, 0, "read error");
    return 0;
}

int cdsr_case_load(cdsr_case_t *c, const char *path, char *err)
{
    FILE *f = fopen(path, "r");
    if (!f) {
        snprintf(err, CDSR_CASE_ERROR_MAX, "%s: %s", path, strerror(errno));
        return -1;
    }
    int rc = cdsr_case_read(c, f, path, err);
    fclose(f);
    return rc;
}

int cdsr_case_copy(cdsr_case_t *dst, const cdsr_case_t *src)
{
    for (int i = 0; i < src->nfacts; i++) {
        const cdsr_case_fact_t *f = &src->facts[i];
        if (cdsr_case_add_fact(dst, f->text, f->has_strength, f->strength) != 0)
            return -1;
    }
    for (int i = 0; i < src->nanchors; i++) {
        const cdsr_case_anchor_t *a = &src->anchors[i];
        if (cdsr_case_add_anchor(dst, a->entity, a->function, a->point) != 0)
            return -1;
    }
    snprintf(dst->room, sizeof dst->room, "%s", src->room);
    dst->room_polygon = src->room_polygon;
    return 0;
}

bool cdsr_case_equal(const cdsr_case_t *a, const cdsr_case_t *b)
{
    if (strcmp(a->room, b->room) != 0 || a->nfacts != b->nfacts || a->nanchors != b->nanchors ||
        a->room_polygon.n != b->room_polygon.n)
        return false;
    for (int i = 0; i < a->room_polygon.n; i++)
        if (a->room_polygon.v[i].x != b->room_polygon.v[i].x || a->room_polygon.v[i].y != b->room_polygon.v[i].y)
            return false;
    for (int i = 0; i < a->nfacts; i++) {
        const cdsr_case_fact_t *f = &a->facts[i], *g = &b->facts[i];
        if (strcmp(f->text, g->text) != 0 || f->has_strength != g->has_strength ||
            (f->has_strength && f->strength != g->strength))
            return false;
    }
    for (int i = 0; i < a->nanchors; i++) {
        const cdsr_case_anchor_t *p = &a->anchors[i], *q = &b->anchors[i];
        if (strcmp(p->entity, q->entity) != 0 || strcmp(p->function, q->function) != 0 || p->point.x != q->point.x ||
            p->point.y != q->point.y)
            return false;
    }
    return true;
}
