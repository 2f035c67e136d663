#include "stats.h"

#include <math.h>

void cdsr_eval_acc_init(cdsr_eval_acc_t *a)
{
    a->n = 0;
    a->mean = 0;
    a->m2 = 0;
}

void cdsr_eval_acc_add(cdsr_eval_acc_t *a, double x)
{
    a->n++;
    double d = x - a->mean;
    a->mean += d / (double)a->n;
    a->m2 += d * (x - a->mean);
}

double cdsr_eval_acc_mean(const cdsr_eval_acc_t *a)
{
    return a->n > 0 ? a->mean : 0.0;
}

double cdsr_eval_acc_sd_population(const cdsr_eval_acc_t *a)
{
    return a->n > 0 ? sqrt(fmax(a->m2, 0.0) / (double)a->n) : 0.0;
}

double cdsr_eval_acc_sd_sample(const cdsr_eval_acc_t *a)
{
    return a->n > 1 ? sqrt(fmax(a->m2, 0.0) / (double)(a->n - 1)) : 0.0;
}

void cdsr_eval_pr_init(cdsr_eval_pr_acc_t *a)
{
    cdsr_eval_acc_init(&a->p);
    cdsr_eval_acc_init(&a->r);
}

void cdsr_eval_pr_add(cdsr_eval_pr_acc_t *a, double p, double r)
{
    cdsr_eval_acc_add(&a->p, p);
    cdsr_eval_acc_add(&a->r, r);
}

static double unit(double x)
{
    return x < 0 ? 0 : x > 1 ? 1 : x;
}

void cdsr_eval_pr_from_areas(double inter, double found, double truth, double *p, double *r)
{
    *p = found > 0 ? unit(inter / found) : 0.0;
    *r = (found > 0 && truth > 0) ? unit(inter / truth) : 0.0;
}
