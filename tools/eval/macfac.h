/* How MAC/FAC retrieval (services/sme/transfer/retrieve.h) would change the chosen
 * base: per instance, the choice rule applied to the transfers of only the
 * k candidate bases MAC ranks first, against the rule over all of them
 * (the chosen column), for several k. The transfers are the evaluation's
 * own (every base is matched anyway for the transferred column), so one
 * run measures every k.
 *
 * Plain values; nothing allocated outlives a call. */
#ifndef CDSR_EVAL_MACFAC_H
#define CDSR_EVAL_MACFAC_H

#include <stdio.h>

#include "services/sme/library/library.h"
#include "services/sme/transfer/retrieve.h"
#include "services/sme/transfer/transfer.h"

#define CDSR_EVAL_MACFAC_NK 12

typedef struct {
    int nk;
    int k[CDSR_EVAL_MACFAC_NK];      /* 0 = every candidate (the chosen column itself) */
    int instances;                   /* with at least one candidate base */
    int agree[CDSR_EVAL_MACFAC_NK];  /* instances whose choice is the exhaustive one's */
    int hit[CDSR_EVAL_MACFAC_NK];    /* instances whose exhaustive choice is among MAC's first k */
    double weight;                   /* summed annotator rows */
    double p[CDSR_EVAL_MACFAC_NK], r[CDSR_EVAL_MACFAC_NK]; /* summed over annotator rows */
    double retrieve_us;              /* summed ranking time */
} cdsr_eval_macfac_t;

/* k = 1, 2, 3, 4, 5, 6, 8, 10, 12, 16, 24 and 0 (all). */
void cdsr_eval_macfac_init(cdsr_eval_macfac_t *m);

/* One instance: its ncand candidate bases are lib->entries[entry[i]] in
 * library order, their transfers r[i] (failed ones included), each one's
 * mean precision and recall over the instance's annotators p[i], r[i];
 * annotators is how many there are (the rows a chosen base weighs).
 * x indexes lib. 0, or -1 out of memory. */
int cdsr_eval_macfac_instance(cdsr_eval_macfac_t *m, cdsr_retrieve_index_t *x, const cdsr_library_t *lib,
                              const cdsr_case_t *target, const int *entry, const cdsr_transfer_result_t *const *r,
                              int ncand, const double *p, const double *rec, int annotators,
                              const cdsr_transfer_options_t *opt);

/* The table, one line per k. */
void cdsr_eval_macfac_print(const cdsr_eval_macfac_t *m, FILE *f);

#endif
