#include "case_pack.h"

#include <stdbool.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <zlib.h>

/* The block: this header, then its data deflated (zlib: a room's 9.5 KB
 * of data in 5.7, its anchors' repeated points and symbols taken once).
 * The data: the symbols (NUL-terminated, in number order), the values
 * (raw doubles, each distinct bit pattern once), then the body: the
 * polygon's vertices, the facts and the anchors, numbers as LEB128
 * varints. A fact is its line and column (zigzag; the line as the step
 * from the fact before, mostly 1), a flag byte, the strength's value
 * number, then its tokens ('(' 0, ')' 1, symbol s as s + 2) up to the
 * parenthesis that closes the first, or its raw text. */
struct cdsr_case_pack {
    size_t bytes, zbytes, raw_bytes;  /* the pack's; data's; data's inflated */
    char room[CDSR_CASE_NAME_MAX];
    int nfacts, nanchors, nsyms, nvals, npoly;
    size_t val_off, body_off;         /* where they start in the data inflated (the symbols at 0) */
    unsigned char data[];             /* deflated */
};

enum { FLAG_STRENGTH = 1, FLAG_RAW = 2 };
enum { TOK_OPEN = 0, TOK_CLOSE = 1, TOK_SYMBOL = 2 };

typedef struct {
    unsigned char *b;
    size_t n, cap;
    bool oom;
} bytes_t;

static void put(bytes_t *o, const void *p, size_t n)
{
    if (o->oom)
        return;
    if (o->n + n > o->cap) {
        size_t cap = o->cap ? o->cap : 4096;
        while (cap < o->n + n)
            cap *= 2;
        unsigned char *b = realloc(o->b, cap);
        if (!b) {
            o->oom = true;
            return;
        }
        o->b = b;
        o->cap = cap;
    }
    memcpy(o->b + o->n, p, n);
    o->n += n;
}

static void put_varint(bytes_t *o, uint64_t v)
{
    unsigned char t[10];
    int n = 0;
    do {
        t[n] = v & 0x7f;
        v >>= 7;
        if (v)
            t[n] |= 0x80;
        n++;
    } while (v);
    put(o, t, (size_t)n);
}

static uint64_t zigzag(int v) { return v < 0 ? ((uint64_t)(-(int64_t)v) << 1) - 1 : (uint64_t)v << 1; }
static int unzigzag(uint64_t u) { return u & 1 ? (int)-(int64_t)((u + 1) >> 1) : (int)(u >> 1); }

/* Open-addressing sets of what a pack stores once: symbols by text,
 * values by bit pattern; each slot holds number + 1 (0 empty). */
typedef struct {
    int *slot;
    size_t mask;
    int n;
    const char **sym;     /* the symbols' texts (the case's own strings), by number */
    size_t *symlen;
    uint64_t *val;        /* the values' bits, by number */
    bool strings;
} set_t;

static uint64_t hash_bytes(const char *s, size_t n)
{
    uint64_t h = 1469598103934665603ULL;
    for (size_t i = 0; i < n; i++)
        h = (h ^ (unsigned char)s[i]) * 1099511628211ULL;
    return h;
}

static uint64_t hash_bits(uint64_t v) { return (v ^ (v >> 29)) * 0x9e3779b97f4a7c15ULL; }

static bool set_same(const set_t *s, int k, const char *str, size_t n, uint64_t bits)
{
    return s->strings ? s->symlen[k] == n && memcmp(s->sym[k], str, n) == 0 : s->val[k] == bits;
}

static uint64_t set_hash(const set_t *s, int k)
{
    return s->strings ? hash_bytes(s->sym[k], s->symlen[k]) : hash_bits(s->val[k]);
}

/* Doubles the table when half full; -1 out of memory. */
static int set_grow(set_t *s)
{
    if ((size_t)s->n * 2 < s->mask + 1 && s->slot)
        return 0;
    size_t mask = s->slot ? 2 * s->mask + 1 : 255;
    int *slot = calloc(mask + 1, sizeof *slot);
    size_t cap = (mask + 1) / 2 + 1;
    void *a = realloc(s->strings ? (void *)s->sym : (void *)s->val, cap * (s->strings ? sizeof *s->sym : sizeof *s->val));
    if (a) {
        if (s->strings)
            s->sym = a;
        else
            s->val = a;
    }
    size_t *l = s->strings ? realloc(s->symlen, cap * sizeof *l) : NULL;
    if (l)
        s->symlen = l;
    if (!slot || !a || (s->strings && !l)) {
        free(slot);
        return -1;
    }
    for (int k = 0; k < s->n; k++) {
        size_t i = set_hash(s, k) & mask;
        while (slot[i])
            i = (i + 1) & mask;
        slot[i] = k + 1;
    }
    free(s->slot);
    s->slot = slot;
    s->mask = mask;
    return 0;
}

/* The number of str[0..n) (strings) or bits (values), added when new; -1
 * out of memory. */
static int set_number(set_t *s, const char *str, size_t n, uint64_t bits)
{
    if (set_grow(s) != 0)
        return -1;
    size_t i = (s->strings ? hash_bytes(str, n) : hash_bits(bits)) & s->mask;
    for (; s->slot[i]; i = (i + 1) & s->mask)
        if (set_same(s, s->slot[i] - 1, str, n, bits))
            return s->slot[i] - 1;
    int k = s->n++;
    if (s->strings) {
        s->sym[k] = str;
        s->symlen[k] = n;
    } else {
        s->val[k] = bits;
    }
    s->slot[i] = k + 1;
    return k;
}

static void set_free(set_t *s)
{
    free(s->slot);
    free(s->sym);
    free(s->symlen);
    free(s->val);
}

static int value_number(set_t *vals, double v)
{
    uint64_t bits;
    memcpy(&bits, &v, sizeof bits);
    return set_number(vals, NULL, 0, bits);
}

static bool symbol_char(char c) { return c != '(' && c != ')' && c != ' ' && c != '\0'; }

/* Renders tokens tok[0..n) as the notation spaces them: a space between
 * two tokens unless the first opens or the second closes. Returns the
 * length, or -1 when it would not fit in cap. */
static int render(const int *tok, int n, const char *const *sym, const size_t *symlen, char *out, size_t cap)
{
    size_t at = 0;
    for (int i = 0; i < n; i++) {
        if (i > 0 && tok[i - 1] != TOK_OPEN && tok[i] != TOK_CLOSE) {
            if (at + 1 >= cap)
                return -1;
            out[at++] = ' ';
        }
        const char *s = tok[i] == TOK_OPEN ? "(" : tok[i] == TOK_CLOSE ? ")" : sym[tok[i] - TOK_SYMBOL];
        size_t len = tok[i] >= TOK_SYMBOL ? symlen[tok[i] - TOK_SYMBOL] : 1;
        if (at + len >= cap)
            return -1;
        memcpy(out + at, s, len);
        at += len;
    }
    out[at] = '\0';
    return (int)at;
}

/* Splits text into tokens when it is one balanced expression that renders
 * back to itself: the count, 0 when it must be kept raw, -1 out of memory. */
static int tokenize(const char *text, set_t *syms, int *tok)
{
    int n = 0, depth = 0;
    const char *p = text;
    if (*p != '(')
        return 0;
    while (*p) {
        if (n >= CDSR_CASE_FACT_MAX || (depth == 0 && n > 0))
            return 0;
        if (*p == '(' || *p == ')') {
            depth += *p == '(' ? 1 : -1;
            tok[n++] = *p == '(' ? TOK_OPEN : TOK_CLOSE;
            p++;
        } else if (*p == ' ') {
            p++;
        } else {
            const char *s = p;
            while (symbol_char(*p))
                p++;
            int k = set_number(syms, s, (size_t)(p - s), 0);
            if (k < 0)
                return -1;
            tok[n++] = TOK_SYMBOL + k;
        }
    }
    if (depth != 0)
        return 0;
    char back[CDSR_CASE_FACT_MAX];
    if (render(tok, n, syms->sym, syms->symlen, back, sizeof back) < 0 || strcmp(back, text) != 0)
        return 0;
    return n;
}

static int pack_fact(const cdsr_case_fact_t *f, int prev_line, set_t *syms, set_t *vals, bytes_t *body)
{
    int tok[CDSR_CASE_FACT_MAX];
    int n = tokenize(f->text, syms, tok);
    int strength = f->has_strength ? value_number(vals, f->strength) : 0;
    if (n < 0 || strength < 0)
        return -1;
    put_varint(body, zigzag(f->line - prev_line));
    put_varint(body, zigzag(f->col));
    unsigned char flags = (f->has_strength ? FLAG_STRENGTH : 0) | (n == 0 ? FLAG_RAW : 0);
    put(body, &flags, 1);
    if (f->has_strength)
        put_varint(body, (uint64_t)strength);
    if (n == 0) {
        size_t len = strlen(f->text);
        put_varint(body, len);
        put(body, f->text, len);
    }
    for (int i = 0; i < n; i++)
        put_varint(body, (uint64_t)tok[i]);
    return 0;
}

static int pack_point(cdsr_vec2_t p, set_t *vals, bytes_t *body)
{
    int x = value_number(vals, p.x), y = value_number(vals, p.y);
    if (x < 0 || y < 0)
        return -1;
    put_varint(body, (uint64_t)x);
    put_varint(body, (uint64_t)y);
    return 0;
}

static int pack_body(const cdsr_case_t *c, set_t *syms, set_t *vals, bytes_t *body)
{
    for (int i = 0; i < c->room_polygon.n; i++)
        if (pack_point(c->room_polygon.v[i], vals, body) != 0)
            return -1;
    for (int i = 0; i < c->nfacts; i++)
        if (pack_fact(&c->facts[i], i > 0 ? c->facts[i - 1].line : 0, syms, vals, body) != 0)
            return -1;
    for (int i = 0; i < c->nanchors; i++) {
        const cdsr_case_anchor_t *a = &c->anchors[i];
        int e = set_number(syms, a->entity, strlen(a->entity), 0);
        int f = set_number(syms, a->function, strlen(a->function), 0);
        if (e < 0 || f < 0)
            return -1;
        put_varint(body, (uint64_t)e);
        put_varint(body, (uint64_t)f);
        if (pack_point(a->point, vals, body) != 0)
            return -1;
    }
    return body->oom ? -1 : 0;
}

cdsr_case_pack_t *cdsr_case_pack(const cdsr_case_t *c)
{
    set_t syms = {.strings = true}, vals = {.strings = false};
    bytes_t body = {0}, raw = {0};
    cdsr_case_pack_t *p = NULL;
    if (pack_body(c, &syms, &vals, &body) == 0) {
        for (int k = 0; k < syms.n; k++) {
            put(&raw, syms.sym[k], syms.symlen[k]); /* a symbol is a piece of a fact's text */
            put(&raw, "", 1);
        }
        size_t val_off = raw.n;
        put(&raw, vals.val, (size_t)vals.n * sizeof *vals.val);
        size_t body_off = raw.n;
        put(&raw, body.b, body.n);
        uLongf zbytes = compressBound(raw.n);
        p = raw.oom ? NULL : malloc(sizeof *p + zbytes);
        if (p && compress2(p->data, &zbytes, raw.b, raw.n, Z_DEFAULT_COMPRESSION) == Z_OK) {
            cdsr_case_pack_t *cut = realloc(p, sizeof *p + zbytes);
            p = cut ? cut : p;
            p->bytes = sizeof *p + zbytes;
            p->zbytes = zbytes;
            p->raw_bytes = raw.n;
            memcpy(p->room, c->room, sizeof p->room);
            p->nfacts = c->nfacts;
            p->nanchors = c->nanchors;
            p->nsyms = syms.n;
            p->nvals = vals.n;
            p->npoly = c->room_polygon.n;
            p->val_off = val_off;
            p->body_off = body_off;
        } else {
            free(p);
            p = NULL;
        }
    }
    free(raw.b);
    free(body.b);
    set_free(&syms);
    set_free(&vals);
    return p;
}

/* Reading the body. */
typedef struct {
    const unsigned char *at;
    const cdsr_case_pack_t *p;
    const unsigned char *data;   /* the pack's data inflated */
    const char **sym;
    size_t *symlen;
} reader_t;

static uint64_t get_varint(reader_t *r)
{
    uint64_t v = 0;
    for (int sh = 0;; sh += 7) {
        unsigned char b = *r->at++;
        v |= (uint64_t)(b & 0x7f) << sh;
        if (!(b & 0x80))
            return v;
    }
}

static double get_value(reader_t *r)
{
    double v;
    memcpy(&v, r->data + r->p->val_off + get_varint(r) * sizeof v, sizeof v);
    return v;
}

static cdsr_vec2_t get_point(reader_t *r)
{
    cdsr_vec2_t v;
    v.x = get_value(r);
    v.y = get_value(r);
    return v;
}

static int unpack_fact(reader_t *r, cdsr_case_t *out, int prev_line)
{
    int line = prev_line + unzigzag(get_varint(r)), col = unzigzag(get_varint(r));
    unsigned char flags = *r->at++;
    double strength = flags & FLAG_STRENGTH ? get_value(r) : 0.0;
    char text[CDSR_CASE_FACT_MAX];
    if (flags & FLAG_RAW) {
        size_t len = get_varint(r);
        memcpy(text, r->at, len);
        text[len] = '\0';
        r->at += len;
    } else {
        int tok[CDSR_CASE_FACT_MAX], n = 0, depth = 0;
        do {
            tok[n] = (int)get_varint(r);
            depth += tok[n] == TOK_OPEN ? 1 : tok[n] == TOK_CLOSE ? -1 : 0;
            n++;
        } while (depth > 0);
        if (render(tok, n, r->sym, r->symlen, text, sizeof text) < 0)
            return -1;
    }
    if (cdsr_case_add_fact(out, text, (flags & FLAG_STRENGTH) != 0, strength) != 0)
        return -1;
    out->facts[out->nfacts - 1].line = line;
    out->facts[out->nfacts - 1].col = col;
    return 0;
}

static int unpack_body(reader_t *r, cdsr_case_t *out)
{
    out->room_polygon.n = r->p->npoly;
    for (int i = 0; i < r->p->npoly; i++)
        out->room_polygon.v[i] = get_point(r);
    for (int i = 0; i < r->p->nfacts; i++)
        if (unpack_fact(r, out, i > 0 ? out->facts[i - 1].line : 0) != 0)
            return -1;
    for (int i = 0; i < r->p->nanchors; i++) {
        const char *e = r->sym[get_varint(r)], *f = r->sym[get_varint(r)];
        if (cdsr_case_add_anchor(out, e, f, get_point(r)) != 0)
            return -1;
    }
    return 0;
}

int cdsr_case_unpack(const cdsr_case_pack_t *p, cdsr_case_t *out)
{
    cdsr_case_init(out);
    unsigned char *data = malloc(p->raw_bytes + 1);
    reader_t r = {.p = p, .data = data};
    r.sym = malloc(((size_t)p->nsyms + 1) * sizeof *r.sym);
    r.symlen = malloc(((size_t)p->nsyms + 1) * sizeof *r.symlen);
    uLongf n = p->raw_bytes;
    int rc = -1;
    if (data && r.sym && r.symlen && uncompress(data, &n, p->data, p->zbytes) == Z_OK && n == p->raw_bytes) {
        const char *s = (const char *)data;
        for (int k = 0; k < p->nsyms; k++) {
            r.sym[k] = s;
            r.symlen[k] = strlen(s);
            s += r.symlen[k] + 1;
        }
        memcpy(out->room, p->room, sizeof out->room);
        r.at = data + p->body_off;
        rc = unpack_body(&r, out);
    }
    free(data);
    free(r.sym);
    free(r.symlen);
    if (rc != 0) {
        cdsr_case_clear(out);
        return -1;
    }
    cdsr_case_compact(out);
    return 0;
}

size_t cdsr_case_pack_bytes(const cdsr_case_pack_t *p) { return p->bytes; }

void cdsr_case_pack_free(cdsr_case_pack_t *p) { free(p); }
