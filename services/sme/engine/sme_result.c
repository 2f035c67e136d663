/* Results: the mappings a match keeps, their correspondences and candidate
 * inferences, accessors, and the text and JSON reports. */
#include <stdlib.h>
#include <string.h>

#include "json.h"
#include "sme_match.h"

void *cdsr_sme_arena_alloc(sme_chunk_t **arena, size_t n)
{
    n = (n + sizeof(max_align_t) - 1) / sizeof(max_align_t) * sizeof(max_align_t);
    sme_chunk_t *c = *arena;
    if (!c || c->used + n > c->cap) {
        size_t cap = n > 65536 ? n : 65536;
        c = malloc(sizeof *c + cap);
        if (!c)
            return NULL;
        c->next = *arena;
        c->used = 0;
        c->cap = cap;
        *arena = c;
    }
    void *p = (char *)c->data + c->used;
    c->used += n;
    return p;
}

void cdsr_sme_arena_free(sme_chunk_t *arena)
{
    while (arena) {
        sme_chunk_t *n = arena->next;
        free(arena);
        arena = n;
    }
}

void cdsr_sme_result_free(cdsr_sme_result_t *r)
{
    if (!r)
        return;
    cdsr_sme_arena_free(r->arena);
    free(r);
}

void cdsr_sme_result_stats(const cdsr_sme_result_t *r, cdsr_sme_stats_t *s) { *s = r->stats; }
int cdsr_sme_result_nmappings(const cdsr_sme_result_t *r) { return r->nmappings; }

const cdsr_sme_mapping_t *cdsr_sme_result_mapping(const cdsr_sme_result_t *r, int i)
{
    return i >= 0 && i < r->nmappings ? &r->mappings[i] : NULL;
}

double cdsr_sme_mapping_score(const cdsr_sme_mapping_t *m) { return m->d.score; }
int cdsr_sme_mapping_ncorrespondences(const cdsr_sme_mapping_t *m) { return m->d.ncorrs; }
int cdsr_sme_mapping_nmapped(const cdsr_sme_mapping_t *m) { return m->d.nmapped; }
int cdsr_sme_mapping_ntarget_facts(const cdsr_sme_mapping_t *m) { return m->d.ntarget_facts; }
int cdsr_sme_mapping_ninferences(const cdsr_sme_mapping_t *m) { return m->d.ninfs; }

const cdsr_sme_corr_t *cdsr_sme_mapping_correspondence(const cdsr_sme_mapping_t *m, int i)
{
    return i >= 0 && i < m->d.ncorrs ? &m->d.corrs[i] : NULL;
}

const cdsr_sme_inference_t *cdsr_sme_mapping_inference(const cdsr_sme_mapping_t *m, int i)
{
    return i >= 0 && i < m->d.ninfs ? &m->d.infs[i] : NULL;
}

const char *cdsr_sme_mapping_target_of(const cdsr_sme_mapping_t *m, const char *base_item)
{
    for (int i = 0; i < m->d.ncorrs; i++)
        if (strcmp(m->d.corrs[i].base, base_item) == 0)
            return m->d.corrs[i].target;
    return NULL;
}

const char *cdsr_sme_mapping_base_of(const cdsr_sme_mapping_t *m, const char *target_item)
{
    for (int i = 0; i < m->d.ncorrs; i++)
        if (strcmp(m->d.corrs[i].target, target_item) == 0)
            return m->d.corrs[i].base;
    return NULL;
}

int cdsr_sme_term_format(const cdsr_sme_term_t *t, char *buf, size_t n)
{
    size_t len = 0;
#define PUT(s)                                                                                                         \
    do {                                                                                                               \
        const char *s_ = (s);                                                                                          \
        size_t l_ = strlen(s_);                                                                                        \
        if (buf && len < n)                                                                                            \
            memcpy(buf + len, s_, len + l_ < n ? l_ : n - len);                                                        \
        len += l_;                                                                                                     \
    } while (0)
    if (t->kind != CDSR_SME_TERM_EXPR) {
        PUT(t->name);
    } else {
        PUT("(");
        PUT(t->name);
        for (int i = 0; i < t->nargs; i++) {
            PUT(" ");
            int l = cdsr_sme_term_format(&t->args[i], buf && len < n ? buf + len : NULL, buf && len < n ? n - len : 0);
            len += (size_t)l;
        }
        PUT(")");
    }
#undef PUT
    if (buf && n)
        buf[len < n ? len : n - 1] = '\0';
    return (int)len;
}

/* ---- building ---- */

/* The result owns copies of the strings it names, each copied once, when
 * first named: a result the transfer keeps names a few hundred of a large
 * room's thousands of items, and whole copies of both cases' pools were a
 * third of the results kept while a room's first query runs. */
typedef struct {
    sme_ctx_t *x;
    cdsr_sme_result_t *r;
    const char **btext, **ttext;  /* per item of each case: its text's copy, or NULL */
    const char **bfn, **tfn;      /* per functor: its name's copy, or NULL */
} builder_t;

static const char *copy_text(builder_t *B, const char **memo, const sme_pool_t *pool, int off)
{
    if (*memo)
        return *memo;
    const char *s = pool->buf + off;
    size_t n = strlen(s) + 1;
    char *c = cdsr_sme_arena_alloc(&B->r->arena, n);
    if (c)
        memcpy(c, s, n);
    return *memo = c;
}

static const char *base_text(builder_t *B, int b)
{
    return copy_text(B, &B->btext[b], &B->x->base->pool, B->x->base->items[b].text);
}

static const char *target_text(builder_t *B, int t)
{
    return copy_text(B, &B->ttext[t], &B->x->target->pool, B->x->target->items[t].text);
}

static int fill_target(builder_t *B, cdsr_sme_term_t *out, int t)
{
    const cdsr_sme_case_t *T = B->x->target;
    const sme_item_t *it = &T->items[t];
    memset(out, 0, sizeof *out);
    if (it->type != ITEM_EXPR) {
        out->kind = it->type == ITEM_NUMBER ? CDSR_SME_TERM_NUMBER : CDSR_SME_TERM_ENTITY;
        out->name = target_text(B, t);
        out->number = it->number;
        return out->name ? 0 : -1;
    }
    out->kind = CDSR_SME_TERM_EXPR;
    out->name = copy_text(B, &B->tfn[it->fn], &T->pool, T->functors[it->fn].name);
    if (!out->name)
        return -1;
    out->nargs = it->nargs;
    cdsr_sme_term_t *args = cdsr_sme_arena_alloc(&B->r->arena, (size_t)it->nargs * sizeof *args);
    if (!args)
        return -1;
    for (int i = 0; i < it->nargs; i++)
        if (fill_target(B, &args[i], T->args[it->args + i]) != 0)
            return -1;
    out->args = args;
    return 0;
}

static int fill_inference(builder_t *B, cdsr_sme_term_t *out, int b, int *nsk)
{
    const sme_ctx_t *x = B->x;
    if (x->bpart[b] >= 0)
        return fill_target(B, out, x->bpart[b]);
    const cdsr_sme_case_t *C = x->base;
    const sme_item_t *it = &C->items[b];
    memset(out, 0, sizeof *out);
    if (it->type == ITEM_ENTITY) {
        const char *name = base_text(B, b);
        if (!name)
            return -1;
        static const char pre[] = "(:skolem ";
        size_t l = strlen(name), p = sizeof pre - 1;
        char *s = cdsr_sme_arena_alloc(&B->r->arena, p + l + 2);
        if (!s)
            return -1;
        memcpy(s, pre, p);
        memcpy(s + p, name, l);
        memcpy(s + p + l, ")", 2);
        out->kind = CDSR_SME_TERM_SKOLEM;
        out->name = s;
        out->base_name = name;
        (*nsk)++;
        return 0;
    }
    if (it->type == ITEM_NUMBER) {
        out->kind = CDSR_SME_TERM_NUMBER;
        out->name = base_text(B, b);
        out->number = it->number;
        return out->name ? 0 : -1;
    }
    out->kind = CDSR_SME_TERM_EXPR;
    out->name = copy_text(B, &B->bfn[it->fn], &C->pool, C->functors[it->fn].name);
    if (!out->name)
        return -1;
    out->nargs = it->nargs;
    cdsr_sme_term_t *args = cdsr_sme_arena_alloc(&B->r->arena, (size_t)it->nargs * sizeof *args);
    if (!args)
        return -1;
    for (int i = 0; i < it->nargs; i++)
        if (fill_inference(B, &args[i], C->args[it->args + i], nsk) != 0)
            return -1;
    out->args = args;
    return 0;
}

/* Does some argument or sub-expression of base item b take part in the mapping? */
static bool grounded(const sme_ctx_t *x, int b)
{
    const sme_item_t *it = &x->base->items[b];
    for (int i = 0; i < it->nargs; i++) {
        int a = x->base->args[it->args + i];
        if (x->bpart[a] >= 0)
            return true;
        if (x->base->items[a].type == ITEM_EXPR && grounded(x, a))
            return true;
    }
    return false;
}

/* Is base fact item b a candidate inference of the mapping in x->bpart
 * (and of the functor asked for)? */
static bool inferred(const sme_ctx_t *x, int b)
{
    if (x->base_npar[b] != 0 || x->bpart[b] >= 0)
        return false;
    if (x->infer_fn != -1 && (x->base->items[b].type != ITEM_EXPR || x->base->items[b].fn != x->infer_fn))
        return false;
    return grounded(x, b);
}

static int build_mapping(builder_t *B, const sme_gmap_t *g, cdsr_sme_mapping_t *out)
{
    sme_ctx_t *x = B->x;
    sme_mapping_data_t *d = &out->d;
    memset(d, 0, sizeof *d);
    d->score = g->score;
    /* one-to-one: each base item is in at most one MH of the mapping, so
     * base order needs no sort */
    int nb = x->base->nitems;
    int *bmh = x->bpart; /* reused below as base item -> target item */
    memset(bmh, 0xff, ((size_t)nb + 1) * sizeof *bmh);
    for (int i = 0; i < g->n; i++) {
        const sme_mh_t *h = &x->mhs[g->mhs[i]];
        bmh[h->b] = i;
        if (h->type != MH_ENTITY && x->target->items[h->t].fact >= 0)
            d->ntarget_facts++;
    }
    d->nmapped = g->n;
    int nkept = 0;
    for (int i = 0; i < g->n; i++)
        nkept += !x->opt.entities_only || x->mhs[g->mhs[i]].type == MH_ENTITY;
    d->corrs = cdsr_sme_arena_alloc(&B->r->arena, ((size_t)nkept + 1) * sizeof *d->corrs);
    if (!d->corrs)
        return -1;
    for (int pass = x->opt.entities_only ? 1 : 0; pass < 2; pass++)
        for (int b = 0; b < nb; b++) {
            if (bmh[b] < 0 || (x->base->items[b].type == ITEM_EXPR) != (pass == 0))
                continue;
            const sme_mh_t *h = &x->mhs[g->mhs[bmh[b]]];
            cdsr_sme_corr_t *c = &d->corrs[d->ncorrs++];
            c->base = base_text(B, h->b);
            c->target = target_text(B, h->t);
            if (!c->base || !c->target)
                return -1;
            c->is_entity = h->type == MH_ENTITY;
            c->score = g->mh_score[bmh[b]];
        }
    for (int b = 0; b < nb; b++)
        bmh[b] = bmh[b] >= 0 ? x->mhs[g->mhs[bmh[b]]].t : -1;
    /* candidate inferences: base facts outside the mapping that no other
     * base expression contains, grounded in the mapping */
    const cdsr_sme_case_t *C = x->base;
    int n = 0;
    for (int f = 0; f < C->nfacts; f++) {
        int b = C->facts[f];
        if (inferred(x, b))
            n++;
    }
    d->infs = cdsr_sme_arena_alloc(&B->r->arena, ((size_t)n + 1) * sizeof *d->infs);
    cdsr_sme_term_t *terms = cdsr_sme_arena_alloc(&B->r->arena, ((size_t)n + 1) * sizeof *terms);
    if (!d->infs || !terms)
        return -1;
    for (int f = 0; f < C->nfacts; f++) {
        int b = C->facts[f];
        if (!inferred(x, b))
            continue;
        cdsr_sme_inference_t *inf = &d->infs[d->ninfs];
        cdsr_sme_term_t *t = &terms[d->ninfs];
        int nsk = 0;
        if (fill_inference(B, t, b, &nsk) != 0)
            return -1;
        /* printed once where it fits the line buffer, as nearly all do */
        char line[512];
        int len = cdsr_sme_term_format(t, line, sizeof line);
        char *s = cdsr_sme_arena_alloc(&B->r->arena, (size_t)len + 1);
        if (!s)
            return -1;
        if ((size_t)len < sizeof line)
            memcpy(s, line, (size_t)len + 1);
        else
            cdsr_sme_term_format(t, s, (size_t)len + 1);
        inf->expr = t;
        inf->text = s;
        inf->base_text = base_text(B, b);
        if (!inf->base_text)
            return -1;
        inf->strength = C->items[b].strength;
        inf->nskolems = nsk;
        d->ninfs++;
    }
    return 0;
}

int cdsr_sme_build_result(sme_ctx_t *x, cdsr_sme_result_t **out, char *err)
{
    cdsr_sme_result_t *r = calloc(1, sizeof *r);
    if (!r)
        return cdsr_sme_errf(err, CDSR_SME_ENOMEM, "match: out of memory");
    r->stats.mhs = x->nmhs;
    r->stats.kernels = x->nkernels;
    r->stats.root_mhs = x->nroots;
    /* cdsr_sme_merge leaves x->gmaps in the order to report (best first) */
    int order[2 * CDSR_SME_MAX_MAPPINGS + 1];
    int n = 0;
    for (int i = 0; i < x->ngmaps; i++)
        order[n++] = i;
    int keep = 0;
    while (keep < n && keep < x->opt.max_mappings && x->gmaps[order[keep]].score >= x->opt.cutoff * x->gmaps[order[0]].score)
        keep++;
    builder_t B = {.x = x, .r = r};
    B.btext = calloc((size_t)x->base->nitems + 1, sizeof *B.btext);
    B.ttext = calloc((size_t)x->target->nitems + 1, sizeof *B.ttext);
    B.bfn = calloc((size_t)x->base->nfunctors + 1, sizeof *B.bfn);
    B.tfn = calloc((size_t)x->target->nfunctors + 1, sizeof *B.tfn);
    r->mappings = cdsr_sme_arena_alloc(&r->arena, ((size_t)keep + 1) * sizeof *r->mappings);
    bool ok = B.btext && B.ttext && B.bfn && B.tfn && r->mappings;
    for (int i = 0; ok && i < keep; i++) {
        ok = build_mapping(&B, &x->gmaps[order[i]], &r->mappings[i]) == 0;
        r->nmappings += ok;
    }
    free(B.btext);
    free(B.ttext);
    free(B.bfn);
    free(B.tfn);
    if (!ok) {
        cdsr_sme_result_free(r);
        return cdsr_sme_errf(err, CDSR_SME_ENOMEM, "match: out of memory");
    }
    *out = r;
    return 0;
}

/* ---- reports ---- */

int cdsr_sme_result_print(const cdsr_sme_result_t *r, FILE *f)
{
    fprintf(f, "%d mapping%s (%ld match hypotheses, %ld kernels)\n", r->nmappings, r->nmappings == 1 ? "" : "s",
            r->stats.mhs, r->stats.kernels);
    for (int i = 0; i < r->nmappings; i++) {
        const sme_mapping_data_t *d = &r->mappings[i].d;
        fprintf(f, "\nmapping %d: score %.6g, %d correspondences, %d target facts mapped, %d candidate inferences\n",
                i + 1, d->score, d->ncorrs, d->ntarget_facts, d->ninfs);
        for (int c = 0; c < d->ncorrs; c++)
            fprintf(f, "  %s <-> %s  %.6g\n", d->corrs[c].base, d->corrs[c].target, d->corrs[c].score);
        if (d->ninfs)
            fprintf(f, " candidate inferences:\n");
        for (int c = 0; c < d->ninfs; c++)
            fprintf(f, "  %s  from %s\n", d->infs[c].text, d->infs[c].base_text);
    }
    return ferror(f) ? CDSR_SME_EIO : 0;
}

int cdsr_sme_result_print_json(const cdsr_sme_result_t *r, FILE *f)
{
    fprintf(f, "{\"match_hypotheses\":%ld,\"kernels\":%ld,\"mappings\":[", r->stats.mhs, r->stats.kernels);
    for (int i = 0; i < r->nmappings; i++) {
        const sme_mapping_data_t *d = &r->mappings[i].d;
        fprintf(f, "%s{\"score\":%.17g,\"target_facts\":%d,\"correspondences\":[", i ? "," : "", d->score,
                d->ntarget_facts);
        for (int c = 0; c < d->ncorrs; c++) {
            fprintf(f, "%s{\"base\":", c ? "," : "");
            cdsr_json_string(f, d->corrs[c].base);
            fprintf(f, ",\"target\":");
            cdsr_json_string(f, d->corrs[c].target);
            fprintf(f, ",\"entity\":%s,\"score\":%.17g}", d->corrs[c].is_entity ? "true" : "false", d->corrs[c].score);
        }
        fprintf(f, "],\"inferences\":[");
        for (int c = 0; c < d->ninfs; c++) {
            fprintf(f, "%s{\"inference\":", c ? "," : "");
            cdsr_json_string(f, d->infs[c].text);
            fprintf(f, ",\"from\":");
            cdsr_json_string(f, d->infs[c].base_text);
            fprintf(f, ",\"skolems\":%d,\"strength\":%.17g}", d->infs[c].nskolems, d->infs[c].strength);
        }
        fprintf(f, "]}");
    }
    fprintf(f, "]}\n");
    return ferror(f) ? CDSR_SME_EIO : 0;
}
