/* Running mean and standard deviation (Welford's update, so a long run of
 * nearly equal values loses no digits). The paper reports σ without saying
 * which; cdsr-eval reports the population σ (divide by n) and, in its JSON,
 * the sample σ (divide by n - 1) as well. A plain value type: nothing to free. */
#ifndef CDSR_EVAL_STATS_H
#define CDSR_EVAL_STATS_H

typedef struct {
    long n;
    double mean;
    double m2;     /* sum of squared deviations from the mean */
} cdsr_eval_acc_t;

void cdsr_eval_acc_init(cdsr_eval_acc_t *a);
void cdsr_eval_acc_add(cdsr_eval_acc_t *a, double x);
/* 0 when empty. */
double cdsr_eval_acc_mean(const cdsr_eval_acc_t *a);
/* sqrt(m2 / n); 0 when n < 1. */
double cdsr_eval_acc_sd_population(const cdsr_eval_acc_t *a);
/* sqrt(m2 / (n - 1)); 0 when n < 2. */
double cdsr_eval_acc_sd_sample(const cdsr_eval_acc_t *a);

/* Precision and recall of one comparison (paper, Eqs. 2 and 3). */
typedef struct {
    cdsr_eval_acc_t p, r;
} cdsr_eval_pr_acc_t;

void cdsr_eval_pr_init(cdsr_eval_pr_acc_t *a);
void cdsr_eval_pr_add(cdsr_eval_pr_acc_t *a, double p, double r);

/* p and r from areas: p = inter / found, r = inter / truth; a found region
 * of no area (no polygon) gives p = r = 0, as the protocol says. Values are
 * clamped to [0, 1] against rounding in the last digit. */
void cdsr_eval_pr_from_areas(double inter, double found, double truth, double *p, double *r);

#endif
