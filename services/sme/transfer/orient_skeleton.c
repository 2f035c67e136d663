#include "orient_skeleton.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fact.h"

typedef struct {
    char entity[CDSR_CASE_NAME_MAX], type[CDSR_CASE_NAME_MAX];
} typed_t;

static int by_type(const void *a, const void *b) { return strcmp(((const typed_t *)a)->type, ((const typed_t *)b)->type); }
static int by_name(const void *a, const void *b) { return strcmp((const char *)a, (const char *)b); }

/* The entities of the types c has CDSR_SKELETON_REPEATS or more of, sorted
 * (malloc'd into *out, count *n): 0, or -1 out of memory. */
static int repeated_entities(const cdsr_case_t *c, char (**out)[CDSR_CASE_NAME_MAX], int *n)
{
    typed_t *t = malloc(((size_t)c->nfacts + 1) * sizeof *t);
    *out = malloc(((size_t)c->nfacts + 1) * sizeof **out);
    *n = 0;
    if (!t || !*out) {
        free(t);
        free(*out);
        *out = NULL;
        return -1;
    }
    int nt = 0;
    for (int i = 0; i < c->nfacts; i++) {
        const char *f = c->facts[i].text;
        if (strncmp(f, "(isa ", 5) != 0 || f[5] == '(')
            continue;
        if (sscanf(f, "(isa %63[^ ()] %63[^ ()])", t[nt].entity, t[nt].type) == 2)
            nt++;
    }
    qsort(t, (size_t)nt, sizeof *t, by_type);
    for (int i = 0, j; i < nt; i = j) {
        for (j = i; j < nt && strcmp(t[j].type, t[i].type) == 0; j++)
            ;
        for (int k = i; j - i >= CDSR_SKELETON_REPEATS && k < j; k++)
            strcpy((*out)[(*n)++], t[k].entity);
    }
    qsort(*out, (size_t)*n, sizeof **out, by_name);
    free(t);
    return 0;
}

/* Whether fact f names one of the n sorted names (its functor aside). */
static bool names_any(const char *f, char (*names)[CDSR_CASE_NAME_MAX], int n)
{
    const char *p = f;
    while (*p == '(')
        p++;
    while (cdsr_fact_name_char(*p)) /* the functor */
        p++;
    while (*p) {
        if (!cdsr_fact_name_char(*p)) {
            p++;
            continue;
        }
        const char *s = p;
        while (cdsr_fact_name_char(*p))
            p++;
        char tok[CDSR_CASE_NAME_MAX];
        size_t len = (size_t)(p - s);
        if (len >= sizeof tok)
            continue;
        memcpy(tok, s, len);
        tok[len] = '\0';
        if (bsearch(tok, names, (size_t)n, sizeof *names, by_name))
            return true;
    }
    return false;
}

int cdsr_skeleton_make(const cdsr_case_t *c, cdsr_case_t *out)
{
    cdsr_case_init(out);
    snprintf(out->room, sizeof out->room, "%s", c->room);
    char(*rep)[CDSR_CASE_NAME_MAX];
    int nrep;
    if (repeated_entities(c, &rep, &nrep) != 0)
        return -1;
    int rc = 0;
    for (int i = 0; i < c->nfacts && rc == 0; i++) {
        const cdsr_case_fact_t *f = &c->facts[i];
        if (!cdsr_fact_is_region(f->text) && !names_any(f->text, rep, nrep))
            rc = cdsr_case_add_fact(out, f->text, f->has_strength, f->strength);
    }
    free(rep);
    if (rc != 0) {
        cdsr_case_clear(out);
        cdsr_case_init(out);
        return -1;
    }
    return 0;
}

/* The skeleton turned by variant v, as an SME case; NULL on failure. */
static cdsr_sme_case_t *turned_case(const cdsr_case_t *skel, int v)
{
    cdsr_sme_case_t *sc = cdsr_sme_case_new(NULL);
    char err[CDSR_SME_ERROR_MAX], text[CDSR_CASE_FACT_MAX];
    for (int i = 0; sc && i < skel->nfacts; i++) {
        const cdsr_case_fact_t *f = &skel->facts[i];
        if (cdsr_orient_text(v, f->text, text, sizeof text) != 0 ||
            cdsr_sme_case_add_fact(sc, text, f->has_strength ? f->strength : 1.0, "skeleton", i + 1, err) != 0) {
            cdsr_sme_case_free(sc);
            sc = NULL;
        }
    }
    return sc;
}

cdsr_sme_case_t *cdsr_skeleton_sme_case(const cdsr_case_t *c)
{
    cdsr_case_t skel;
    if (cdsr_skeleton_make(c, &skel) != 0)
        return NULL;
    cdsr_sme_case_t *sc = turned_case(&skel, 0);
    cdsr_case_clear(&skel);
    return sc;
}

int cdsr_skeleton_scores(const cdsr_case_t *base, const cdsr_sme_case_t *target_skeleton, bool use_strengths,
                         double score[CDSR_ORIENT_NVARIANTS])
{
    for (int v = 0; v < CDSR_ORIENT_NVARIANTS; v++)
        score[v] = 0;
    cdsr_case_t skel;
    if (cdsr_skeleton_make(base, &skel) != 0)
        return -1;
    if (2 * skel.nfacts > base->nfacts) {
        cdsr_case_clear(&skel);
        return 1;
    }
    cdsr_sme_options_t so;
    cdsr_sme_options_default(&so);
    so.max_mappings = 1;
    so.use_strengths = use_strengths;
    so.entities_only = true; /* only the score is read */
    for (int v = 0; v < CDSR_ORIENT_NVARIANTS; v++) {
        cdsr_sme_case_t *b = turned_case(&skel, v);
        cdsr_sme_result_t *res = NULL;
        char err[CDSR_SME_ERROR_MAX];
        if (b && cdsr_sme_match(b, target_skeleton, &so, &res, err) == 0 && cdsr_sme_result_nmappings(res) > 0)
            score[v] = cdsr_sme_mapping_score(cdsr_sme_result_mapping(res, 0));
        cdsr_sme_result_free(res);
        cdsr_sme_case_free(b);
    }
    cdsr_case_clear(&skel);
    return 0;
}

void cdsr_skeleton_order(const double score[CDSR_ORIENT_NVARIANTS], int order[CDSR_ORIENT_NVARIANTS])
{
    for (int i = 1; i < CDSR_ORIENT_NVARIANTS; i++) {
        int v = order[i], j = i;
        for (; j > 0 && score[order[j - 1]] < score[v]; j--)
            order[j] = order[j - 1];
        order[j] = v;
    }
}

int cdsr_skeleton_near(const double score[CDSR_ORIENT_NVARIANTS], const int order[CDSR_ORIENT_NVARIANTS], int max,
                       double near)
{
    if (max > CDSR_ORIENT_NVARIANTS)
        max = CDSR_ORIENT_NVARIANTS;
    if (max < 1)
        return 1;
    double best = score[order[0]];
    if (!(best > 0))
        return max;
    int n = 1;
    while (n < max && score[order[n]] >= (1 - near) * best)
        n++;
    return n;
}
