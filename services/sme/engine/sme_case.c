/* Cases: interning of entities, functors and expressions, lookup and
 * printing; the s-expression parser that fills them is sme_parse.c's, the
 * functor declarations they use sme_vocab.c's. */
#include <ctype.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

#include "sme_internal.h"

int cdsr_sme_errf(char *err, int code, const char *fmt, ...)
{
    if (err) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(err, CDSR_SME_ERROR_MAX, fmt, ap);
        va_end(ap);
    }
    return code;
}

uint64_t cdsr_sme_hash_bytes(const void *p, size_t n, uint64_t h)
{
    const unsigned char *s = p;
    h ^= 0xcbf29ce484222325ULL;
    for (size_t i = 0; i < n; i++)
        h = (h ^ s[i]) * 0x100000001b3ULL;
    return sme_mix64(h);
}

/* Doubles *cap until need fits. */
int cdsr_sme_grow(void **p, int *cap, int need, size_t size)
{
    if (need <= *cap)
        return 0;
    int n = *cap ? *cap : 16;
    while (n < need)
        n *= 2;
    void *q = realloc(*p, (size_t)n * size);
    if (!q)
        return -1;
    *p = q;
    *cap = n;
    return 0;
}

int cdsr_sme_pool_add(sme_pool_t *p, const char *s, size_t n, int *off)
{
    if (p->len + n + 1 > (size_t)INT32_MAX)
        return -1;
    if (p->len + n + 1 > p->cap) {
        size_t c = p->cap ? p->cap : 1024;
        while (c < p->len + n + 1)
            c *= 2;
        char *b = realloc(p->buf, c);
        if (!b)
            return -1;
        p->buf = b;
        p->cap = c;
    }
    memcpy(p->buf + p->len, s, n);
    p->buf[p->len + n] = '\0';
    *off = (int)p->len;
    p->len += n + 1;
    return 0;
}

/* ---- case construction ---- */

cdsr_sme_case_t *cdsr_sme_case_new(const cdsr_sme_vocab_t *vocab)
{
    cdsr_sme_case_t *c = calloc(1, sizeof *c);
    if (!c)
        return NULL;
    if (cdsr_sme_vocab_copy(&c->vocab, vocab) != 0) {
        free(c);
        return NULL;
    }
    return c;
}

void cdsr_sme_case_free(cdsr_sme_case_t *c)
{
    if (!c)
        return;
    free(c->vocab.decls);
    free(c->pool.buf);
    free(c->functors);
    free(c->fn_hash);
    free(c->items);
    free(c->args);
    free(c->item_hash);
    free(c->facts);
    cdsr_sme_sig_case_free(atomic_load(&c->sig));
    free(c);
}

int cdsr_sme_case_nfacts(const cdsr_sme_case_t *c) { return c->nfacts; }

size_t cdsr_sme_case_bytes(const cdsr_sme_case_t *c)
{
    return sizeof *c + (size_t)c->vocab.cap * sizeof *c->vocab.decls + c->pool.cap +
           (size_t)c->functors_cap * sizeof *c->functors + c->fn_hash_cap * sizeof *c->fn_hash +
           (size_t)c->items_cap * sizeof *c->items + (size_t)c->args_cap * sizeof *c->args +
           c->item_hash_cap * sizeof *c->item_hash + (size_t)c->facts_cap * sizeof *c->facts;
}

/* Reallocates *p (cap elements of size bytes) to n >= 1 elements. */
static void cut(void **p, int *cap, int n, size_t size)
{
    if (n < 1 || n >= *cap)
        return;
    void *q = realloc(*p, (size_t)n * size);
    if (q)
        *p = q, *cap = n;
}

void cdsr_sme_case_compact(cdsr_sme_case_t *c)
{
    cut((void **)&c->vocab.decls, &c->vocab.cap, c->vocab.n, sizeof *c->vocab.decls);
    cut((void **)&c->functors, &c->functors_cap, c->nfunctors, sizeof *c->functors);
    cut((void **)&c->items, &c->items_cap, c->nitems, sizeof *c->items);
    cut((void **)&c->args, &c->args_cap, c->nargs, sizeof *c->args);
    cut((void **)&c->facts, &c->facts_cap, c->nfacts, sizeof *c->facts);
    if (c->pool.len > 0 && c->pool.len < c->pool.cap) {
        char *q = realloc(c->pool.buf, c->pool.len);
        if (q)
            c->pool.buf = q, c->pool.cap = c->pool.len;
    }
}
int cdsr_sme_case_nentities(const cdsr_sme_case_t *c) { return c->nentities; }

static uint64_t atom_hash(int type, const char *s, size_t n) { return cdsr_sme_hash_bytes(s, n, (uint64_t)type + 1); }

static uint64_t expr_hash(int fn, const int *args, int nargs)
{
    uint64_t h = sme_mix64((uint64_t)fn * 0x9e3779b97f4a7c15ULL + 77);
    for (int i = 0; i < nargs; i++)
        h = sme_mix64(h ^ ((uint64_t)(uint32_t)args[i] + 0x632be59bd9b4e019ULL * (uint64_t)(i + 1)));
    return h;
}

static uint64_t item_hash_of(const cdsr_sme_case_t *c, int i)
{
    const sme_item_t *it = &c->items[i];
    if (it->type == ITEM_EXPR)
        return expr_hash(it->fn, c->args + it->args, it->nargs);
    const char *s = c->pool.buf + it->text;
    return atom_hash(it->type, s, strlen(s));
}

static int rehash_items(cdsr_sme_case_t *c, size_t cap)
{
    uint32_t *t = calloc(cap, sizeof *t);
    if (!t)
        return -1;
    for (int i = 0; i < c->nitems; i++) {
        size_t h = (size_t)item_hash_of(c, i) & (cap - 1);
        while (t[h])
            h = (h + 1) & (cap - 1);
        t[h] = (uint32_t)i + 1;
    }
    free(c->item_hash);
    c->item_hash = t;
    c->item_hash_cap = cap;
    return 0;
}

/* Looks an atom up; returns its index or -1. */
int cdsr_sme_case_find_atom(const cdsr_sme_case_t *c, int type, const char *s, size_t n)
{
    if (!c->item_hash_cap)
        return -1;
    size_t m = c->item_hash_cap - 1, h = (size_t)atom_hash(type, s, n) & m;
    for (; c->item_hash[h]; h = (h + 1) & m) {
        const sme_item_t *it = &c->items[c->item_hash[h] - 1];
        const char *t = c->pool.buf + it->text;
        if (it->type == type && strncmp(t, s, n) == 0 && t[n] == '\0')
            return (int)c->item_hash[h] - 1;
    }
    return -1;
}

int cdsr_sme_case_find_expr(const cdsr_sme_case_t *c, int fn, const int *args, int nargs)
{
    if (!c->item_hash_cap)
        return -1;
    size_t m = c->item_hash_cap - 1, h = (size_t)expr_hash(fn, args, nargs) & m;
    for (; c->item_hash[h]; h = (h + 1) & m) {
        const sme_item_t *it = &c->items[c->item_hash[h] - 1];
        if (it->type == ITEM_EXPR && it->fn == fn && it->nargs == nargs &&
            memcmp(c->args + it->args, args, (size_t)nargs * sizeof *args) == 0)
            return (int)c->item_hash[h] - 1;
    }
    return -1;
}

/* Appends an item (already known not to exist) and indexes it. */
int cdsr_sme_case_new_item(cdsr_sme_case_t *c, const sme_item_t *it)
{
    if (c->nitems >= CDSR_SME_MAX_ITEMS)
        return -1;
    if (cdsr_sme_grow((void **)&c->items, &c->items_cap, c->nitems + 1, sizeof *c->items) != 0)
        return -1;
    c->items[c->nitems] = *it;
    int idx = c->nitems++;
    cdsr_sme_sig_case_free(atomic_exchange(&c->sig, NULL)); /* no longer this case's */
    if ((size_t)c->nitems * 2 > c->item_hash_cap) {
        if (rehash_items(c, c->item_hash_cap ? c->item_hash_cap * 2 : 256) != 0) {
            c->nitems--;
            return -1;
        }
    } else {
        size_t m = c->item_hash_cap - 1, h = (size_t)item_hash_of(c, idx) & m;
        while (c->item_hash[h])
            h = (h + 1) & m;
        c->item_hash[h] = (uint32_t)idx + 1;
    }
    return idx;
}

int cdsr_sme_case_find_functor(const cdsr_sme_case_t *c, const char *name)
{
    if (!c->fn_hash_cap)
        return -1;
    size_t m = c->fn_hash_cap - 1, h = (size_t)cdsr_sme_hash_bytes(name, strlen(name), 9) & m;
    for (; c->fn_hash[h]; h = (h + 1) & m)
        if (strcmp(sme_fname(c, (int)c->fn_hash[h] - 1), name) == 0)
            return (int)c->fn_hash[h] - 1;
    return -1;
}

int cdsr_sme_case_add_functor(cdsr_sme_case_t *c, const char *name, int kind, int arity, int line)
{
    if (cdsr_sme_grow((void **)&c->functors, &c->functors_cap, c->nfunctors + 1, sizeof *c->functors) != 0)
        return -1;
    sme_functor_t *f = &c->functors[c->nfunctors];
    if (cdsr_sme_pool_add(&c->pool, name, strlen(name), &f->name) != 0)
        return -1;
    f->kind = kind;
    f->arity = arity;
    f->first_line = line;
    int idx = c->nfunctors++;
    if ((size_t)c->nfunctors * 2 > c->fn_hash_cap) {
        size_t cap = c->fn_hash_cap ? c->fn_hash_cap * 2 : 64;
        uint32_t *t = calloc(cap, sizeof *t);
        if (!t)
            return -1;
        for (int i = 0; i < c->nfunctors; i++) {
            const char *s = sme_fname(c, i);
            size_t h = (size_t)cdsr_sme_hash_bytes(s, strlen(s), 9) & (cap - 1);
            while (t[h])
                h = (h + 1) & (cap - 1);
            t[h] = (uint32_t)i + 1;
        }
        free(c->fn_hash);
        c->fn_hash = t;
        c->fn_hash_cap = cap;
    } else {
        size_t m = c->fn_hash_cap - 1, h = (size_t)cdsr_sme_hash_bytes(name, strlen(name), 9) & m;
        while (c->fn_hash[h])
            h = (h + 1) & m;
        c->fn_hash[h] = (uint32_t)idx + 1;
    }
    return idx;
}

int cdsr_sme_case_find_item(const cdsr_sme_case_t *c, const char *text)
{
    while (isspace((unsigned char)*text))
        text++;
    if (*text != '(') {
        size_t n = strlen(text);
        while (n && isspace((unsigned char)text[n - 1]))
            n--;
        int it = cdsr_sme_case_find_atom(c, ITEM_ENTITY, text, n);
        return it >= 0 ? it : cdsr_sme_case_find_atom(c, ITEM_NUMBER, text, n);
    }
    /* An expression: parse it against a scratch copy would intern; instead
     * compare with canonical texts after normalising the whitespace. */
    char norm[CDSR_SME_MAX_FACT_TEXT];
    size_t n = 0;
    bool space = false;
    for (const char *s = text; *s && n + 2 < sizeof norm; s++) {
        if (isspace((unsigned char)*s)) {
            space = true;
            continue;
        }
        if (space && n > 0 && norm[n - 1] != '(' && *s != ')')
            norm[n++] = ' ';
        space = false;
        norm[n++] = *s;
    }
    norm[n] = '\0';
    for (int i = 0; i < c->nitems; i++)
        if (c->items[i].type == ITEM_EXPR && strcmp(sme_text(c, i), norm) == 0)
            return i;
    return -1;
}

int cdsr_sme_case_write(const cdsr_sme_case_t *c, FILE *f)
{
    for (int i = 0; i < c->vocab.n; i++) {
        const sme_decl_t *d = &c->vocab.decls[i];
        if (d->kind == CDSR_SME_ATTRIBUTE)
            fprintf(f, ";@attribute %s\n", d->name);
        else
            fprintf(f, ";@%s %s %d\n", cdsr_sme_kind_name(d->kind), d->name, d->arity);
    }
    if (c->vocab.required)
        fprintf(f, ";@declarations-required\n");
    for (int i = 0; i < c->nfacts; i++) {
        const sme_item_t *it = &c->items[c->facts[i]];
        if (it->strength != 1.0)
            fprintf(f, "%s %.6g\n", sme_text(c, c->facts[i]), it->strength);
        else
            fprintf(f, "%s\n", sme_text(c, c->facts[i]));
    }
    return ferror(f) ? CDSR_SME_EIO : 0;
}
