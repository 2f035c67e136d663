/* The s-expression parser: a case's facts read from text (lib/case.h's
 * form, with SME's ";@" declarations), a file or a lib/case.h case, each
 * term interned into the case (sme_case.c) as it is parsed, errors
 * reported by file, line and column. */
#include <ctype.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "file.h"
#include "sme_internal.h"

typedef struct {
    cdsr_sme_case_t *c;
    const char *s;       /* the fact's text */
    size_t pos;
    const char *name;    /* file, for errors */
    int line, col0;      /* where s starts: line, and column of s[0] */
    int lines_in_s;      /* s may span lines: track them */
    char *err;
    char tmp[CDSR_SME_MAX_FACT_TEXT]; /* canonical text of the expression being built */
} parser_t;

static void where(const parser_t *p, size_t pos, int *line, int *col)
{
    int l = p->line, c = p->col0;
    for (size_t i = 0; i < pos && p->s[i]; i++) {
        if (p->s[i] == '\n') {
            l++;
            c = 1;
        } else {
            c++;
        }
    }
    *line = l;
    *col = c;
}

static int perr(parser_t *p, size_t pos, int code, const char *fmt, ...) __attribute__((format(printf, 4, 5)));
static int perr(parser_t *p, size_t pos, int code, const char *fmt, ...)
{
    char msg[CDSR_SME_ERROR_MAX];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    int line, col;
    where(p, pos, &line, &col);
    if (line < 0) /* a fact of a lib/case.h case: line is -(fact number) */
        return cdsr_sme_errf(p->err, code, "%s: fact %d, col %d: %s", p->name, -line, col, msg);
    return cdsr_sme_errf(p->err, code, "%s:%d:%d: %s", p->name, line, col, msg);
}

static void skip_space(parser_t *p)
{
    while (p->s[p->pos] && isspace((unsigned char)p->s[p->pos]))
        p->pos++;
}

static bool atom_char(char ch) { return ch && !isspace((unsigned char)ch) && ch != '(' && ch != ')' && ch != ';' && ch != '"'; }

/* Resolves (or creates) the functor of an expression at pos. */
static int functor_for(parser_t *p, const char *name, int nargs, size_t pos, int *out)
{
    cdsr_sme_case_t *c = p->c;
    int line, col;
    where(p, pos, &line, &col);
    int fn = cdsr_sme_case_find_functor(c, name);
    if (fn >= 0) {
        sme_functor_t *f = &c->functors[fn];
        if (f->arity < 0) {
            f->arity = nargs;
            f->first_line = line;
        } else if (f->arity != nargs) {
            return perr(p, pos, CDSR_SME_EVOCAB, "arity mismatch: %s takes %d argument%s (%s %d), here %d", name,
                        f->arity, f->arity == 1 ? "" : "s", f->first_line < 0 ? "fact" : "line",
                        f->first_line < 0 ? -f->first_line : f->first_line, nargs);
        }
        *out = fn;
        return 0;
    }
    const sme_decl_t *d = cdsr_sme_vocab_find(&c->vocab, name);
    int kind, arity;
    if (d) {
        kind = d->kind;
        arity = d->arity;
        if (arity >= 0 && arity != nargs)
            return perr(p, pos, CDSR_SME_EVOCAB, "arity mismatch: %s is declared with %d argument%s, here %d", name,
                        arity, arity == 1 ? "" : "s", nargs);
    } else {
        if (c->vocab.required)
            return perr(p, pos, CDSR_SME_EVOCAB, "undeclared functor %s (declarations are required)", name);
        size_t n = strlen(name);
        kind = n > 2 && strcmp(name + n - 2, "Fn") == 0 ? CDSR_SME_FUNCTION : CDSR_SME_RELATION;
    }
    fn = cdsr_sme_case_add_functor(c, name, kind, nargs, line);
    if (fn < 0)
        return perr(p, pos, CDSR_SME_ENOMEM, "out of memory");
    *out = fn;
    return 0;
}

/* Parses one term at p->pos; appends its canonical text to tmp at *tlen;
 * returns its item in *out. */
static int parse_term(parser_t *p, int depth, size_t *tlen, int *out)
{
    cdsr_sme_case_t *c = p->c;
    skip_space(p);
    size_t start = p->pos;
    char ch = p->s[p->pos];
    if (ch == '\0')
        return perr(p, start, CDSR_SME_EPARSE, "unbalanced parentheses: expected ')' before the end");
    if (ch == ')')
        return perr(p, start, CDSR_SME_EPARSE, "unexpected ')'");
    if (ch == '"')
        return perr(p, start, CDSR_SME_EPARSE, "strings are not supported");
    if (ch != '(') {
        size_t e = p->pos;
        while (atom_char(p->s[e]))
            e++;
        size_t n = e - p->pos;
        if (n >= CDSR_SME_MAX_NAME)
            return perr(p, start, CDSR_SME_ELIMIT, "symbol longer than %d characters", CDSR_SME_MAX_NAME - 1);
        char buf[CDSR_SME_MAX_NAME];
        memcpy(buf, p->s + p->pos, n);
        buf[n] = '\0';
        char *end = NULL;
        double v = strtod(buf, &end);
        int type = (end && *end == '\0' && n > 0 && (isdigit((unsigned char)buf[0]) || buf[0] == '-' || buf[0] == '+' || buf[0] == '.'))
                       ? ITEM_NUMBER : ITEM_ENTITY;
        if (type == ITEM_NUMBER && !isfinite(v))
            return perr(p, start, CDSR_SME_EPARSE, "number %s is not finite", buf);
        int it = cdsr_sme_case_find_atom(c, type, buf, n);
        if (it < 0) {
            sme_item_t ni = {.type = (uint8_t)type, .fact = -1, .strength = 1.0, .number = type == ITEM_NUMBER ? v : 0};
            if (cdsr_sme_pool_add(&c->pool, buf, n, &ni.text) != 0 || (it = cdsr_sme_case_new_item(c, &ni)) < 0)
                return perr(p, start, CDSR_SME_ELIMIT, "more than %d items in the case, or out of memory", CDSR_SME_MAX_ITEMS);
            if (type == ITEM_ENTITY)
                c->nentities++;
        }
        if (*tlen + n + 2 >= sizeof p->tmp)
            return perr(p, start, CDSR_SME_ELIMIT, "expression longer than %zu characters", sizeof p->tmp - 2);
        memcpy(p->tmp + *tlen, buf, n);
        *tlen += n;
        p->tmp[*tlen] = '\0';
        p->pos = e;
        *out = it;
        return 0;
    }
    if (depth >= CDSR_SME_MAX_DEPTH)
        return perr(p, start, CDSR_SME_ELIMIT, "expressions nested deeper than %d", CDSR_SME_MAX_DEPTH);
    p->pos++;
    skip_space(p);
    size_t fpos = p->pos;
    if (p->s[fpos] == ')')
        return perr(p, fpos, CDSR_SME_EPARSE, "empty expression ()");
    if (p->s[fpos] == '(')
        return perr(p, fpos, CDSR_SME_EPARSE, "expected a functor symbol, found an expression");
    if (!atom_char(p->s[fpos]))
        return perr(p, fpos, p->s[fpos] ? CDSR_SME_EPARSE : CDSR_SME_EPARSE,
                    p->s[fpos] ? "expected a functor symbol" : "unbalanced parentheses: expected ')' before the end");
    size_t fe = fpos;
    while (atom_char(p->s[fe]))
        fe++;
    size_t fn_len = fe - fpos;
    if (fn_len >= CDSR_SME_MAX_NAME)
        return perr(p, fpos, CDSR_SME_ELIMIT, "functor longer than %d characters", CDSR_SME_MAX_NAME - 1);
    char fname[CDSR_SME_MAX_NAME];
    memcpy(fname, p->s + fpos, fn_len);
    fname[fn_len] = '\0';
    if (isdigit((unsigned char)fname[0]) || ((fname[0] == '-' || fname[0] == '+') && isdigit((unsigned char)fname[1])))
        return perr(p, fpos, CDSR_SME_EPARSE, "a number cannot be a functor");
    p->pos = fe;
    size_t tstart = *tlen;
    if (*tlen + fn_len + 3 >= sizeof p->tmp)
        return perr(p, start, CDSR_SME_ELIMIT, "expression longer than %zu characters", sizeof p->tmp - 2);
    p->tmp[(*tlen)++] = '(';
    memcpy(p->tmp + *tlen, fname, fn_len);
    *tlen += fn_len;
    int args[CDSR_SME_MAX_ARITY];
    int nargs = 0, height = 0;
    for (;;) {
        skip_space(p);
        char a = p->s[p->pos];
        if (a == ')') {
            p->pos++;
            break;
        }
        if (a == '\0')
            return perr(p, start, CDSR_SME_EPARSE, "unbalanced parentheses: this '(' is never closed");
        if (nargs >= CDSR_SME_MAX_ARITY)
            return perr(p, p->pos, CDSR_SME_ELIMIT, "more than %d arguments", CDSR_SME_MAX_ARITY);
        if (*tlen + 2 >= sizeof p->tmp)
            return perr(p, start, CDSR_SME_ELIMIT, "expression too long");
        p->tmp[(*tlen)++] = ' ';
        int rc = parse_term(p, depth + 1, tlen, &args[nargs]);
        if (rc != 0)
            return rc;
        int h = c->items[args[nargs]].height;
        if (h > height)
            height = h;
        nargs++;
    }
    if (nargs == 0)
        return perr(p, fpos, CDSR_SME_EVOCAB, "%s has no arguments", fname);
    int fn = -1;
    int rc = functor_for(p, fname, nargs, fpos, &fn);
    if (rc != 0)
        return rc;
    if (c->functors[fn].kind == CDSR_SME_ATTRIBUTE && nargs != 1)
        return perr(p, fpos, CDSR_SME_EVOCAB, "arity mismatch: attribute %s takes 1 argument, here %d", fname, nargs);
    p->tmp[(*tlen)++] = ')';
    p->tmp[*tlen] = '\0';
    int it = cdsr_sme_case_find_expr(c, fn, args, nargs);
    if (it < 0) {
        if (cdsr_sme_grow((void **)&c->args, &c->args_cap, c->nargs + nargs, sizeof *c->args) != 0)
            return perr(p, start, CDSR_SME_ENOMEM, "out of memory");
        sme_item_t ni = {.type = ITEM_EXPR, .height = (uint8_t)(height + 1), .nargs = (uint16_t)nargs, .fn = fn,
                         .args = c->nargs, .fact = -1, .strength = 1.0};
        memcpy(c->args + c->nargs, args, (size_t)nargs * sizeof *args);
        c->nargs += nargs;
        if (cdsr_sme_pool_add(&c->pool, p->tmp + tstart, *tlen - tstart, &ni.text) != 0 ||
            (it = cdsr_sme_case_new_item(c, &ni)) < 0) {
            c->nargs -= nargs;
            return perr(p, start, CDSR_SME_ELIMIT, "more than %d items in the case, or out of memory", CDSR_SME_MAX_ITEMS);
        }
    }
    *out = it;
    return 0;
}

/* Parses one fact; line < 0 means "fact -line" of a lib/case.h case. */
static int add_fact_at(cdsr_sme_case_t *c, const char *text, double strength, const char *name, int line, int col,
                       char *err)
{
    parser_t *p = malloc(sizeof *p);
    if (!p)
        return cdsr_sme_errf(err, CDSR_SME_ENOMEM, "out of memory");
    *p = (parser_t){.c = c, .s = text, .name = name ? name : "fact", .line = line, .col0 = col, .err = err};
    int rc;
    if (!(strength >= 0.0 && strength <= 1.0)) {
        rc = perr(p, 0, CDSR_SME_EARG, "strength %g outside [0, 1]", strength);
        goto out;
    }
    skip_space(p);
    if (p->s[p->pos] != '(') {
        rc = perr(p, p->pos, CDSR_SME_EPARSE, p->s[p->pos] ? "expected '(' to start a fact" : "empty fact");
        goto out;
    }
    size_t tlen = 0;
    size_t start = p->pos;
    /* Undo on error so a failed fact leaves no half-interned state visible
     * as facts (interned atoms stay; they are harmless). */
    int it;
    rc = parse_term(p, 0, &tlen, &it);
    if (rc != 0)
        goto out;
    skip_space(p);
    if (p->s[p->pos] == ')') {
        rc = perr(p, p->pos, CDSR_SME_EPARSE, "unbalanced parentheses: unexpected ')'");
        goto out;
    }
    if (p->s[p->pos] && p->s[p->pos] != ';') {
        rc = perr(p, p->pos, CDSR_SME_EPARSE, "unexpected text after the fact");
        goto out;
    }
    sme_item_t *ii = &c->items[it];
    if (c->functors[ii->fn].kind == CDSR_SME_FUNCTION) {
        rc = perr(p, start, CDSR_SME_EVOCAB, "a fact cannot be a function term (%s)", sme_fname(c, ii->fn));
        goto out;
    }
    if (ii->fact >= 0) { /* a repeated fact adds nothing */
        rc = 0;
        goto out;
    }
    if (c->nfacts >= CDSR_SME_MAX_ITEMS ||
        cdsr_sme_grow((void **)&c->facts, &c->facts_cap, c->nfacts + 1, sizeof *c->facts) != 0) {
        rc = perr(p, start, CDSR_SME_ELIMIT, "too many facts");
        goto out;
    }
    ii->fact = c->nfacts;
    ii->strength = strength;
    c->facts[c->nfacts++] = it;
    rc = 0;
out:
    free(p);
    return rc;
}

int cdsr_sme_case_add_fact(cdsr_sme_case_t *c, const char *text, double strength, const char *name, int line, char *err)
{
    if (!c || !text)
        return cdsr_sme_errf(err, CDSR_SME_EARG, "add_fact: no case or text");
    return add_fact_at(c, text, strength, name, line > 0 ? line : 1, 1, err);
}

/* A ";@" line lib/case.h leaves to its caller: SME's declarations. */
typedef struct {
    cdsr_sme_case_t *c;
    int rc;
} declare_ctx_t;

static int declare_directive(void *ctx, const char *d, const char *name, int line, char *err)
{
    declare_ctx_t *x = ctx;
    char kw[32] = "";
    sscanf(d, "%31s", kw);
    if (strcmp(kw, "relation") == 0 || strcmp(kw, "function") == 0 || strcmp(kw, "attribute") == 0 ||
        strcmp(kw, "declarations-required") == 0)
        x->rc = cdsr_sme_vocab_declare_line(&x->c->vocab, d, name, line, err);
    return x->rc;
}

/* The text form is lib/case.h's (cdsr_case_read_with, the one reader):
 * its facts are then parsed here where the reader found them. */
static int parse_text(cdsr_sme_case_t *c, const char *text, const char *name, char *err)
{
    if (!*text)
        return 0;
    FILE *f = fmemopen((void *)text, strlen(text), "r");
    if (!f)
        return cdsr_sme_errf(err, CDSR_SME_ENOMEM, "out of memory");
    cdsr_case_t t;
    cdsr_case_init(&t);
    declare_ctx_t x = {.c = c, .rc = 0};
    int rc = cdsr_case_read_with(&t, f, name, declare_directive, &x, err);
    fclose(f);
    if (rc == CDSR_CASE_EDIRECTIVE)
        rc = x.rc;
    else if (rc != 0)
        rc = rc == CDSR_CASE_ELIMIT ? CDSR_SME_ELIMIT : CDSR_SME_EPARSE;
    for (int i = 0; i < t.nfacts && rc == 0; i++) {
        const cdsr_case_fact_t *fa = &t.facts[i];
        rc = add_fact_at(c, fa->text, fa->has_strength ? fa->strength : 1.0, name, fa->line, fa->col, err);
    }
    cdsr_case_clear(&t);
    return rc;
}

int cdsr_sme_case_parse(const char *text, const char *name, const cdsr_sme_vocab_t *vocab, cdsr_sme_case_t **out,
                        char *err)
{
    *out = NULL;
    if (!text)
        return cdsr_sme_errf(err, CDSR_SME_EARG, "parse: no text");
    cdsr_sme_case_t *c = cdsr_sme_case_new(vocab);
    if (!c)
        return cdsr_sme_errf(err, CDSR_SME_ENOMEM, "out of memory");
    int rc = parse_text(c, text, name ? name : "case", err);
    if (rc != 0) {
        cdsr_sme_case_free(c);
        return rc;
    }
    *out = c;
    return 0;
}

int cdsr_sme_case_load(const char *path, const cdsr_sme_vocab_t *vocab, cdsr_sme_case_t **out, char *err)
{
    *out = NULL;
    char *buf = NULL;
    size_t n = 0;
    int rc = cdsr_file_read(path, (size_t)1 << 30, &buf, &n, err, CDSR_SME_ERROR_MAX);
    if (rc != CDSR_FILE_OK)
        return rc == CDSR_FILE_ETOOBIG ? CDSR_SME_ELIMIT : rc == CDSR_FILE_ENOMEM ? CDSR_SME_ENOMEM : CDSR_SME_EIO;
    if (memchr(buf, '\0', n))
        rc = cdsr_sme_errf(err, CDSR_SME_EPARSE, "%s: contains a NUL byte", path);
    else
        rc = cdsr_sme_case_parse(buf, path, vocab, out, err);
    free(buf);
    return rc;
}

int cdsr_sme_case_from_case(const cdsr_case_t *src, const char *name, const cdsr_sme_vocab_t *vocab,
                            cdsr_sme_case_t **out, char *err)
{
    *out = NULL;
    cdsr_sme_case_t *c = cdsr_sme_case_new(vocab);
    if (!c)
        return cdsr_sme_errf(err, CDSR_SME_ENOMEM, "out of memory");
    for (int i = 0; i < src->nfacts; i++) {
        const cdsr_case_fact_t *f = &src->facts[i];
        int rc = add_fact_at(c, f->text, f->has_strength ? f->strength : 1.0, name ? name : "case", -(i + 1), 1, err);
        if (rc != 0) {
            cdsr_sme_case_free(c);
            return rc;
        }
    }
    *out = c;
    return 0;
}
