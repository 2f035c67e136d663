/* The evaluation's outputs from its results (results.h): the paper's two
 * tables as text (stdout) and as Markdown (the README's results section),
 * JSON (the shape issue 9 gives, plus the paper's numbers, the sample σ and
 * the worst instances) and CSV (one row per comparison). Each writes to a
 * FILE the caller opened and returns 0, or -1 on a write error. */
#ifndef CDSR_EVAL_REPORT_H
#define CDSR_EVAL_REPORT_H

#include <stdbool.h>
#include <stdio.h>

#include "results.h"

typedef struct {
    bool sample_sd;       /* tables show the sample σ (n - 1) instead of the population σ */
    int worst;            /* how many worst instances to list; default 5 */
    const char *title;    /* a line above the tables, e.g. the dataset; may be NULL */
} cdsr_eval_report_options_t;

void cdsr_eval_report_options_default(cdsr_eval_report_options_t *o);

/* The label of a region type in the tables: the paper's ("Front Rows") or
 * the type without its "Region" suffix. Returns a static string or writes buf. */
const char *cdsr_eval_type_label(const char *region_type, char *buf, size_t n);

int cdsr_eval_report_text(const cdsr_eval_results_t *res, const cdsr_eval_report_options_t *o, FILE *f);
int cdsr_eval_report_markdown(const cdsr_eval_results_t *res, const cdsr_eval_report_options_t *o, FILE *f);
int cdsr_eval_report_json(const cdsr_eval_results_t *res, const cdsr_eval_report_options_t *o, FILE *f);
int cdsr_eval_report_csv(const cdsr_eval_results_t *res, FILE *f);

/* ".47" for 0.47, "1.00" for 1: the paper's style, two digits. */
void cdsr_eval_format_unit(double x, char *buf, size_t n);

#endif
