#include "paper.h"

#include <string.h>

static const cdsr_eval_paper_row_t overall = {
    "All", "All", {.47, .37, .46, .38}, {.71, .30, .67, .25}, {.17, .11, .98, .05}};

static const cdsr_eval_paper_row_t types[] = {
    {"FrontRegion", "Front", {.32, .33, .49, .41}, {.60, .29, .83, .19}, {.16, .10, 1, 0}},
    {"BackRegion", "Back", {.44, .37, .56, .41}, {.66, .25, .84, .17}, {.11, .06, .99, .03}},
    {"FrontRowsRegion", "Front Rows", {.76, .27, .28, .21}, {.83, .31, .50, .11}, {.22, .08, 1, 0}},
    {"BackRowsRegion", "Back Rows", {.72, .30, .42, .26}, {.80, .29, .43, .26}, {.19, .06, 1, 0}},
    {"KitchenRegion", "Kitchen", {.60, .05, .59, .34}, {.78, .20, .71, .13}, {.16, .02, .92, .13}},
    {"OfficeRegion", "Office", {0, 0, 0, 0}, {.78, .29, .55, .20}, {.08, .03, .94, .06}},
    {"LivingRegion", "Living Room", {.40, .39, .01, .01}, {.63, .34, .54, .13}, {.35, .22, .96, .06}},
};

const cdsr_eval_paper_row_t *cdsr_eval_paper_overall(void)
{
    return &overall;
}

const cdsr_eval_paper_row_t *cdsr_eval_paper_type(const char *region_type)
{
    for (size_t i = 0; i < sizeof types / sizeof types[0]; i++)
        if (strcmp(types[i].region_type, region_type) == 0) return &types[i];
    return NULL;
}

int cdsr_eval_paper_types(const cdsr_eval_paper_row_t **rows)
{
    *rows = types;
    return (int)(sizeof types / sizeof types[0]);
}

const cdsr_eval_paper_pr_t *cdsr_eval_paper_kind(const cdsr_eval_paper_row_t *row, cdsr_eval_kind_t kind)
{
    switch (kind) {
    case CDSR_EVAL_TRANSFERRED: return &row->transferred;
    case CDSR_EVAL_MANUAL: return &row->manual;
    case CDSR_EVAL_ROOM: return &row->room;
    default: return NULL;
    }
}
