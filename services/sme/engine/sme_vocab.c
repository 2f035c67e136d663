/* Vocabularies: functor declarations (kind and arity), made by calls or
 * read from a vocabulary file, which a case copies when it is made and
 * adds its own ";@" declarations to (sme_case.c). */
#include <ctype.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sme_internal.h"

cdsr_sme_vocab_t *cdsr_sme_vocab_new(void) { return calloc(1, sizeof(cdsr_sme_vocab_t)); }

void cdsr_sme_vocab_free(cdsr_sme_vocab_t *v)
{
    if (!v)
        return;
    free(v->decls);
    free(v);
}

void cdsr_sme_vocab_require_declarations(cdsr_sme_vocab_t *v, bool required) { v->required = required; }

const sme_decl_t *cdsr_sme_vocab_find(const cdsr_sme_vocab_t *v, const char *name)
{
    for (int i = 0; i < v->n; i++)
        if (strcmp(v->decls[i].name, name) == 0)
            return &v->decls[i];
    return NULL;
}

const char *cdsr_sme_kind_name(int k)
{
    return k == CDSR_SME_FUNCTION ? "function" : k == CDSR_SME_ATTRIBUTE ? "attribute" : "relation";
}

int cdsr_sme_vocab_declare(cdsr_sme_vocab_t *v, const char *functor, cdsr_sme_kind_t kind, int arity, char *err)
{
    if (!v || !functor || !*functor)
        return cdsr_sme_errf(err, CDSR_SME_EARG, "declare: no functor name");
    if (strlen(functor) >= CDSR_SME_MAX_NAME)
        return cdsr_sme_errf(err, CDSR_SME_ELIMIT, "declare: functor name longer than %d characters",
                             CDSR_SME_MAX_NAME - 1);
    if (kind != CDSR_SME_RELATION && kind != CDSR_SME_FUNCTION && kind != CDSR_SME_ATTRIBUTE)
        return cdsr_sme_errf(err, CDSR_SME_EARG, "declare %s: unknown kind %d", functor, (int)kind);
    if (kind == CDSR_SME_ATTRIBUTE) {
        if (arity != -1 && arity != 1)
            return cdsr_sme_errf(err, CDSR_SME_EVOCAB, "declare %s: an attribute takes one argument, not %d", functor,
                                 arity);
        arity = 1;
    }
    if (arity < -1 || arity > CDSR_SME_MAX_ARITY)
        return cdsr_sme_errf(err, CDSR_SME_ELIMIT, "declare %s: arity %d outside -1..%d", functor, arity,
                             CDSR_SME_MAX_ARITY);
    const sme_decl_t *d = cdsr_sme_vocab_find(v, functor);
    if (d) {
        if (d->kind != (int)kind || d->arity != arity)
            return cdsr_sme_errf(err, CDSR_SME_EVOCAB, "declare %s: already declared as %s of arity %d", functor,
                                 cdsr_sme_kind_name(d->kind), d->arity);
        return 0;
    }
    if (v->n >= CDSR_SME_MAX_ITEMS)
        return cdsr_sme_errf(err, CDSR_SME_ELIMIT, "declare: more than %d declarations", CDSR_SME_MAX_ITEMS);
    if (cdsr_sme_grow((void **)&v->decls, &v->cap, v->n + 1, sizeof *v->decls) != 0)
        return cdsr_sme_errf(err, CDSR_SME_ENOMEM, "declare: out of memory");
    sme_decl_t *nd = &v->decls[v->n++];
    strcpy(nd->name, functor);
    nd->kind = (int)kind;
    nd->arity = arity;
    return 0;
}

/* One declaration line "relation NAME ARITY" | "function NAME ARITY" |
 * "attribute NAME" | "declarations-required". */
int cdsr_sme_vocab_declare_line(cdsr_sme_vocab_t *v, const char *line, const char *name, int lineno, char *err)
{
    char kind[32], fn[CDSR_SME_MAX_NAME + 1], extra[8];
    int arity = -1;
    char msg[CDSR_SME_ERROR_MAX];
    int n = sscanf(line, "%31s %128s %d %7s", kind, fn, &arity, extra);
    if (n >= 1 && strcmp(kind, "declarations-required") == 0 && n == 1) {
        v->required = true;
        return 0;
    }
    int k = strcmp(kind, "relation") == 0 ? CDSR_SME_RELATION
            : strcmp(kind, "function") == 0 ? CDSR_SME_FUNCTION
            : strcmp(kind, "attribute") == 0 ? CDSR_SME_ATTRIBUTE : -1;
    if (n < 1 || k < 0)
        return cdsr_sme_errf(err, CDSR_SME_EVOCAB,
                             "%s:%d:1: expected relation, function, attribute or declarations-required",
                             name, lineno);
    if (n < 2 || (k != CDSR_SME_ATTRIBUTE && n < 3) || n > 3 || (k == CDSR_SME_ATTRIBUTE && n > 2))
        return cdsr_sme_errf(err, CDSR_SME_EVOCAB, "%s:%d:1: expected '%s NAME%s'", name, lineno, kind,
                             k == CDSR_SME_ATTRIBUTE ? "" : " ARITY");
    int rc = cdsr_sme_vocab_declare(v, fn, (cdsr_sme_kind_t)k, k == CDSR_SME_ATTRIBUTE ? 1 : arity, msg);
    if (rc != 0)
        return cdsr_sme_errf(err, rc, "%s:%d:1: %s", name, lineno, msg);
    return 0;
}

int cdsr_sme_vocab_load(cdsr_sme_vocab_t *v, const char *path, char *err)
{
    FILE *f = fopen(path, "r");
    if (!f)
        return cdsr_sme_errf(err, CDSR_SME_EIO, "%s: %s", path, strerror(errno));
    char buf[1024];
    int line = 0, rc = 0;
    while (rc == 0 && fgets(buf, sizeof buf, f)) {
        line++;
        char *s = buf;
        while (isspace((unsigned char)*s))
            s++;
        char *c = strpbrk(s, "#;");
        if (c)
            *c = '\0';
        if (*s)
            rc = cdsr_sme_vocab_declare_line(v, s, path, line, err);
    }
    fclose(f);
    return rc;
}

int cdsr_sme_vocab_copy(cdsr_sme_vocab_t *dst, const cdsr_sme_vocab_t *src)
{
    memset(dst, 0, sizeof *dst);
    if (!src)
        return 0;
    dst->required = src->required;
    if (src->n) {
        dst->decls = malloc((size_t)src->n * sizeof *dst->decls);
        if (!dst->decls)
            return -1;
        memcpy(dst->decls, src->decls, (size_t)src->n * sizeof *dst->decls);
        dst->n = dst->cap = src->n;
    }
    return 0;
}
