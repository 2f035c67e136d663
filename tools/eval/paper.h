/* The paper's Tables 1 and 2 ("Towards a Cognitive System that Can
 * Recognize Spatial Regions Based on Context", section "Results"), so every
 * report prints them beside ours. The paper has no "chosen base" column: each transfer there names its
 * base. */
#ifndef CDSR_EVAL_PAPER_H
#define CDSR_EVAL_PAPER_H

#include <stdbool.h>

#include "results.h"

typedef struct {
    double p, p_sd, r, r_sd;
} cdsr_eval_paper_pr_t;

typedef struct {
    const char *region_type;   /* our type name, e.g. "FrontRegion" */
    const char *label;         /* the paper's row label, e.g. "Front" */
    cdsr_eval_paper_pr_t transferred, manual, room;
} cdsr_eval_paper_row_t;

/* Table 1 (region_type and label "All"). */
const cdsr_eval_paper_row_t *cdsr_eval_paper_overall(void);
/* Table 2's row for one of our region types, or NULL when the paper had none. */
const cdsr_eval_paper_row_t *cdsr_eval_paper_type(const char *region_type);
/* Its rows in the paper's order; returns the count. */
int cdsr_eval_paper_types(const cdsr_eval_paper_row_t **rows);
/* The paper's numbers for one kind, or NULL (the chosen base has none). */
const cdsr_eval_paper_pr_t *cdsr_eval_paper_kind(const cdsr_eval_paper_row_t *row, cdsr_eval_kind_t kind);

#endif
