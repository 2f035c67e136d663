/* Entity centroids of a case (centroids.h). */
#include "centroids.h"

#include <stdlib.h>
#include <string.h>

/* A run of consecutive anchors of one entity: a case lists an entity's
 * anchors together, so there are about as many runs as entities, and
 * sorting runs, not anchors, costs O(entities log entities). */
typedef struct {
    const char *entity;
    int first, n; /* anchors[first .. first + n) */
} run_t;

static int by_entity_then_first(const void *a, const void *b)
{
    const run_t *x = a, *y = b;
    int c = strcmp(x->entity, y->entity);
    return c ? c : (x->first > y->first) - (x->first < y->first);
}

int cdsr_centroids_make(const cdsr_case_t *c, cdsr_centroids_t *out)
{
    out->n = 0;
    out->v = NULL;
    run_t *runs = malloc(((size_t)c->nanchors + 1) * sizeof *runs);
    cdsr_centroid_t *v = malloc(((size_t)c->nanchors + 1) * sizeof *v);
    if (!runs || !v) {
        free(runs);
        free(v);
        return -1;
    }
    int nruns = 0;
    for (int i = 0; i < c->nanchors; i++) {
        const char *e = c->anchors[i].entity;
        if (nruns > 0 && (runs[nruns - 1].entity == e || strcmp(runs[nruns - 1].entity, e) == 0))
            runs[nruns - 1].n++;
        else
            runs[nruns++] = (run_t){e, i, 1};
    }
    qsort(runs, (size_t)nruns, sizeof *runs, by_entity_then_first);
    /* An entity's runs, now adjacent and in the case's order, summed point
     * by point as a scan of the case would. */
    int n = 0;
    for (int r = 0; r < nruns;) {
        double x = 0, y = 0;
        int k = 0, q = r;
        for (; q < nruns && strcmp(runs[q].entity, runs[r].entity) == 0; q++)
            for (int i = runs[q].first; i < runs[q].first + runs[q].n; i++, k++) {
                x += c->anchors[i].point.x;
                y += c->anchors[i].point.y;
            }
        v[n++] = (cdsr_centroid_t){runs[r].entity, {x / k, y / k}, k};
        r = q;
    }
    free(runs);
    out->n = n;
    out->v = v;
    return 0;
}

void cdsr_centroids_free(cdsr_centroids_t *t)
{
    free(t->v);
    t->v = NULL;
    t->n = 0;
}

const cdsr_centroid_t *cdsr_centroids_find(const cdsr_centroids_t *t, const char *entity)
{
    int lo = 0, hi = t->n - 1;
    while (lo <= hi) {
        int mid = lo + (hi - lo) / 2, c = strcmp(t->v[mid].entity, entity);
        if (c == 0)
            return &t->v[mid];
        if (c < 0)
            lo = mid + 1;
        else
            hi = mid - 1;
    }
    return NULL;
}
