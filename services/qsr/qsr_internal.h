/* Shared by services/qsr/qsr.c (the extraction: checks, relations,
 * entities, anchors) and services/qsr/qsr_groups.c (the groups it speaks
 * of: connected blocks, rows and halves, declared world groups, their names
 * and memberships). Not part of the API: qsr.h is. */
#ifndef CDSR_QSR_INTERNAL_H
#define CDSR_QSR_INTERNAL_H

#include "qsr.h"

typedef struct {
    char name[CDSR_NAME_MAX];
    const char *type;         /* the members' type */
    int nmembers;
    int first;                /* into members[] */
    cdsr_vec2_t location;     /* mean of the members' centroids */
    bool declared;            /* a world group added as given, not computed */
    bool row;                 /* a row (qsr_rows.c), not a connected block */
    bool half;                /* a half of a set of rows (qsr_rows.c) */
    int sibling;              /* a half's other half (group index), or -1 */
} group_t;

/* One extraction's state, on extract_in_frame()'s stack (qsr.c). map, opt,
 * out, rep and err are the caller's; every array is malloc'd by the pass
 * that fills it (centroid and adjacency in qsr.c, groups, members, group_of
 * and the memberships in qsr_groups.c) and freed by extract_in_frame(). */
typedef struct {
    const cdsr_qsr_input_t *map;
    const cdsr_qsr_options_t *opt;
    cdsr_case_t *out;
    cdsr_qsr_report_t *rep;
    char *err;
    double d_max;
    cdsr_vec2_t *centroid;    /* per object */
    int *adj_start, *adj;     /* adjacency lists, CSR */
    int *group_of;            /* per object: its computed group or -1 */
    int ngroups, ngroups_cap, nmembers_cap;
    group_t *groups;
    int *members;             /* group members, grouped */
    int nmem;                 /* members[] in use */
    int *in_start, *in;       /* per object: the groups it is in, CSR */
} ctx_t;

/* Writes the message into c->err (CDSR_QSR_ERROR_MAX bytes) and returns -1
 * (qsr.c). */
int cdsr_qsr_fail(ctx_t *c, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
#define fail(c, ...) cdsr_qsr_fail((c), __VA_ARGS__)

static inline int cmp_int(const void *a, const void *b)
{
    int x = *(const int *)a, y = *(const int *)b;
    return (x > y) - (x < y);
}

/* The passes of qsr_groups.c, in the order extract_in_frame() runs them
 * (after the adjacency); each 0, or -1 with c->err set. */
/* Same-type objects connected by adjacency into blocks of 2 or more. */
int cdsr_qsr_groups_build(ctx_t *c);
/* The rows and their halves (qsr_rows.c) as groups after the blocks. */
int cdsr_qsr_groups_add_rows(ctx_t *c);
/* World group names given to the groups that equal them (or the group
 * added as declared), GroupN/RowN/HalfN to the rest. */
int cdsr_qsr_groups_name(ctx_t *c);
/* Per object, the groups it is in (c->in_start, c->in). */
int cdsr_qsr_groups_memberships(ctx_t *c);

#endif
