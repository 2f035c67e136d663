#include "macfac.h"

#include <stdlib.h>
#include <string.h>
#include <time.h>

void cdsr_eval_macfac_init(cdsr_eval_macfac_t *m)
{
    static const int ks[] = {1, 2, 3, 4, 5, 6, 8, 10, 12, 16, 24, 0};
    memset(m, 0, sizeof *m);
    m->nk = (int)(sizeof ks / sizeof ks[0]);
    memcpy(m->k, ks, sizeof ks);
}

typedef struct {
    const cdsr_library_t *lib;
    const char *in;    /* in[e]: entry e is a candidate */
} only_t;

static bool only(const cdsr_library_entry_t *e, void *user)
{
    const only_t *o = user;
    for (int i = 0; i < o->lib->nentries; i++)
        if (o->lib->entries[i] == e)
            return o->in[i];
    return false;
}


static double now_us(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec * 1e6 + ts.tv_nsec / 1e3;
}

int cdsr_eval_macfac_instance(cdsr_eval_macfac_t *m, cdsr_retrieve_index_t *x, const cdsr_library_t *lib,
                              const cdsr_case_t *target, const int *entry, const cdsr_transfer_result_t *const *r,
                              int ncand, const double *p, const double *rec, int annotators,
                              const cdsr_transfer_options_t *opt)
{
    if (ncand == 0)
        return 0;
    /* in[e]: entry e is a candidate; later, among MAC's first k. A room
     * that teaches the type more than once is one candidate entry with
     * several transfers (library.h's teachings), retrieved together. */
    char *in = calloc((size_t)lib->nentries + 1, 1);
    int *sub = malloc((size_t)ncand * sizeof *sub);
    const cdsr_transfer_result_t **subr = malloc((size_t)ncand * sizeof *subr);
    cdsr_retrieve_hit_t *hits = malloc((size_t)ncand * sizeof *hits);
    double t0 = now_us();
    cdsr_retrieve_vec_t *tv = cdsr_retrieve_vec_new(target);
    int rc = -1;
    if (!in || !sub || !subr || !hits || !tv)
        goto out;
    int nent = 0;
    for (int i = 0; i < ncand; i++) {
        nent += !in[entry[i]];
        in[entry[i]] = 1;
    }
    only_t o = {lib, in};
    int nh = cdsr_retrieve_rank(x, lib, tv, only, &o, hits, nent);
    m->retrieve_us += now_us() - t0;
    if (nh != nent)
        goto out;
    int exh = cdsr_transfer_choose(r, ncand, opt, NULL);
    m->instances++;
    m->weight += annotators;
    for (int j = 0; j < m->nk; j++) {
        int ke = m->k[j] <= 0 || m->k[j] > nent ? nent : m->k[j];
        for (int i = 0; i < ncand; i++)
            in[entry[i]] = 1;
        for (int i = ke; i < nent; i++)
            in[hits[i].entry] = 2; /* past MAC's first k */
        int k = 0;
        for (int i = 0; i < ncand; i++) /* the transfers in library order, as the query path has them */
            if (in[entry[i]] == 1)
                sub[k++] = i;
        bool hit = false;
        for (int i = 0; i < k; i++) {
            subr[i] = r[sub[i]];
            hit |= sub[i] == exh;
        }
        int pick = cdsr_transfer_choose(subr, k, opt, NULL);
        int chosen = pick >= 0 ? sub[pick] : -1;
        m->agree[j] += chosen == exh;
        m->hit[j] += hit || exh < 0;
        if (chosen >= 0) {
            m->p[j] += p[chosen] * annotators;
            m->r[j] += rec[chosen] * annotators;
        }
    }
    rc = 0;
out:
    cdsr_retrieve_vec_free(tv);
    free(in);
    free(sub);
    free(subr);
    free(hits);
    return rc;
}

void cdsr_eval_macfac_print(const cdsr_eval_macfac_t *m, FILE *f)
{
    fprintf(f, "MAC/FAC: the chosen base from MAC's first k candidates vs from all (%d instances; ranking %.0f us "
               "an instance)\n",
            m->instances, m->instances ? m->retrieve_us / m->instances : 0);
    fprintf(f, "%6s %10s %10s %8s %8s\n", "k", "same", "in-top-k", "p", "r");
    for (int j = 0; j < m->nk; j++) {
        char k[16];
        snprintf(k, sizeof k, m->k[j] > 0 ? "%d" : "all", m->k[j]);
        fprintf(f, "%6s %9.1f%% %9.1f%% %8.3f %8.3f\n", k, m->instances ? 100.0 * m->agree[j] / m->instances : 0,
                m->instances ? 100.0 * m->hit[j] / m->instances : 0, m->weight > 0 ? m->p[j] / m->weight : 0,
                m->weight > 0 ? m->r[j] / m->weight : 0);
    }
}
