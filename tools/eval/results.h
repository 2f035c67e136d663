/* The evaluation's raw results: one row per comparison of a found region
 * with one annotator's polygon, and their summaries in the paper's layout
 * (Table 1 overall, Table 2 by region type).
 *
 * Every row weighs the same in a mean: the paper averages "across all
 * problem instances against user-defined target regions from three
 * different users", so a transferred mean runs over (instance, base,
 * annotator) and a manual or room mean over (instance, annotator).
 *
 * Ownership: cdsr_eval_results_init() makes an empty set that grows with
 * _add; cdsr_eval_results_clear() frees it. Summaries are plain values. */
#ifndef CDSR_EVAL_RESULTS_H
#define CDSR_EVAL_RESULTS_H

#include <stdbool.h>

#include "stats.h"
#include "world.h"

typedef enum {
    CDSR_EVAL_TRANSFERRED = 0,  /* from one named other room */
    CDSR_EVAL_CHOSEN,           /* the base the query path picks itself */
    CDSR_EVAL_COMBINED,         /* the answers of the bases it matches, combined (cdsr_transfer_combine) */
    CDSR_EVAL_MANUAL,           /* the room's own taught region */
    CDSR_EVAL_ROOM,             /* the room polygon */
    CDSR_EVAL_PERSON,           /* another annotator's polygon (base: whose): how far people agree,
                                   the ceiling of any answer scored against them */
    CDSR_EVAL_NKINDS
} cdsr_eval_kind_t;

/* "transferred", "chosen", "combined", "manual", "room", "person"; NULL out of range. */
const char *cdsr_eval_kind_name(cdsr_eval_kind_t k);

#define CDSR_EVAL_STATUS_MAX 96
#define CDSR_EVAL_DETAIL_MAX 256
#define CDSR_EVAL_MAX_ROWS 1000000
#define CDSR_EVAL_MAX_TYPES 64

typedef struct {
    char room[CDSR_NAME_MAX];          /* the target room (the instance's) */
    char region_type[CDSR_NAME_MAX];
    cdsr_eval_kind_t kind;
    char base[CDSR_NAME_MAX];          /* base room; the room itself for manual; "" for room */
    char annotator[CDSR_NAME_MAX];
    char status[CDSR_EVAL_STATUS_MAX]; /* "ok", or why there is no polygon */
    char detail[CDSR_EVAL_DETAIL_MAX]; /* the transfer's message (which mapping, fallbacks), maybe cut */
    bool has_polygon;
    double found_area, truth_area, overlap_area;   /* m² */
    double p, r;
} cdsr_eval_row_t;

typedef struct {
    char source[16];                   /* "truth" or "pipeline" */
    int nrows, cap;
    cdsr_eval_row_t *rows;
} cdsr_eval_results_t;

void cdsr_eval_results_init(cdsr_eval_results_t *res, const char *source);
void cdsr_eval_results_clear(cdsr_eval_results_t *res);
/* Copies row in. Returns 0, or -1 out of memory or past CDSR_EVAL_MAX_ROWS. */
int cdsr_eval_results_add(cdsr_eval_results_t *res, const cdsr_eval_row_t *row);

typedef struct {
    cdsr_eval_pr_acc_t kind[CDSR_EVAL_NKINDS];
} cdsr_eval_cell_t;

typedef struct {
    cdsr_eval_cell_t overall;
    int ntypes;                        /* in order of first appearance */
    char types[CDSR_EVAL_MAX_TYPES][CDSR_NAME_MAX];
    cdsr_eval_cell_t by_type[CDSR_EVAL_MAX_TYPES];
    int ninstances;                    /* distinct (room, region type) */
} cdsr_eval_summary_t;

/* Returns 0, or -1 when there are more than CDSR_EVAL_MAX_TYPES types. */
int cdsr_eval_summarise(const cdsr_eval_results_t *res, cdsr_eval_summary_t *out);

/* One instance's standing: the mean of (p + r) / 2 over its transferred
 * rows (what "worst instance" means in the report); -1 when it has none. */
typedef struct {
    char room[CDSR_NAME_MAX], region_type[CDSR_NAME_MAX];
    double score;
    double p, r;
    int n;
} cdsr_eval_instance_score_t;

/* The instances, worst first (ties by room, then type). Fills up to max;
 * returns the number of instances with transferred rows. */
int cdsr_eval_rank_instances(const cdsr_eval_results_t *res, cdsr_eval_instance_score_t *out, int max);

#endif
