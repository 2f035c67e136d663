#include "results.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *const kind_names[CDSR_EVAL_NKINDS] = {"transferred", "chosen", "combined", "manual", "room",
                                                                 "person"};

const char *cdsr_eval_kind_name(cdsr_eval_kind_t k)
{
    return (int)k >= 0 && k < CDSR_EVAL_NKINDS ? kind_names[k] : NULL;
}

void cdsr_eval_results_init(cdsr_eval_results_t *res, const char *source)
{
    memset(res, 0, sizeof *res);
    snprintf(res->source, sizeof res->source, "%s", source);
}

void cdsr_eval_results_clear(cdsr_eval_results_t *res)
{
    free(res->rows);
    res->rows = NULL;
    res->nrows = res->cap = 0;
}

int cdsr_eval_results_add(cdsr_eval_results_t *res, const cdsr_eval_row_t *row)
{
    if (res->nrows >= CDSR_EVAL_MAX_ROWS) return -1;
    if (res->nrows == res->cap) {
        int cap = res->cap ? 2 * res->cap : 256;
        cdsr_eval_row_t *rows = realloc(res->rows, (size_t)cap * sizeof *rows);
        if (!rows) return -1;
        res->rows = rows;
        res->cap = cap;
    }
    res->rows[res->nrows++] = *row;
    return 0;
}

static void cell_init(cdsr_eval_cell_t *c)
{
    for (int k = 0; k < CDSR_EVAL_NKINDS; k++) cdsr_eval_pr_init(&c->kind[k]);
}

static int same_instance(const cdsr_eval_row_t *a, const cdsr_eval_row_t *b)
{
    return strcmp(a->room, b->room) == 0 && strcmp(a->region_type, b->region_type) == 0;
}

int cdsr_eval_summarise(const cdsr_eval_results_t *res, cdsr_eval_summary_t *out)
{
    memset(out, 0, sizeof *out);
    cell_init(&out->overall);
    for (int i = 0; i < res->nrows; i++) {
        const cdsr_eval_row_t *row = &res->rows[i];
        int t = 0;
        while (t < out->ntypes && strcmp(out->types[t], row->region_type) != 0) t++;
        if (t == out->ntypes) {
            if (t == CDSR_EVAL_MAX_TYPES) return -1;
            snprintf(out->types[t], CDSR_NAME_MAX, "%s", row->region_type);
            cell_init(&out->by_type[t]);
            out->ntypes++;
        }
        cdsr_eval_pr_add(&out->overall.kind[row->kind], row->p, row->r);
        cdsr_eval_pr_add(&out->by_type[t].kind[row->kind], row->p, row->r);
        int seen = 0;
        for (int j = 0; j < i && !seen; j++) seen = same_instance(&res->rows[j], row);
        if (!seen) out->ninstances++;
    }
    return 0;
}

static int by_score(const void *pa, const void *pb)
{
    const cdsr_eval_instance_score_t *a = pa, *b = pb;
    if (a->score != b->score) return a->score < b->score ? -1 : 1;
    int c = strcmp(a->room, b->room);
    return c ? c : strcmp(a->region_type, b->region_type);
}

int cdsr_eval_rank_instances(const cdsr_eval_results_t *res, cdsr_eval_instance_score_t *out, int max)
{
    int n = 0, cap = 0;
    cdsr_eval_instance_score_t *all = NULL;
    for (int i = 0; i < res->nrows; i++) {
        const cdsr_eval_row_t *row = &res->rows[i];
        if (row->kind != CDSR_EVAL_TRANSFERRED) continue;
        int k = 0;
        while (k < n && !(strcmp(all[k].room, row->room) == 0 && strcmp(all[k].region_type, row->region_type) == 0)) k++;
        if (k == n) {
            if (n == cap) {
                cap = cap ? 2 * cap : 64;
                cdsr_eval_instance_score_t *grown = realloc(all, (size_t)cap * sizeof *grown);
                if (!grown) { free(all); return -1; }
                all = grown;
            }
            memset(&all[n], 0, sizeof all[n]);
            snprintf(all[n].room, CDSR_NAME_MAX, "%s", row->room);
            snprintf(all[n].region_type, CDSR_NAME_MAX, "%s", row->region_type);
            n++;
        }
        all[k].p += row->p;
        all[k].r += row->r;
        all[k].n++;
    }
    for (int k = 0; k < n; k++) {
        all[k].p /= all[k].n;
        all[k].r /= all[k].n;
        all[k].score = (all[k].p + all[k].r) / 2;
    }
    if (n > 0) qsort(all, (size_t)n, sizeof *all, by_score);
    for (int k = 0; k < n && k < max; k++) out[k] = all[k];
    free(all);
    return n;
}
