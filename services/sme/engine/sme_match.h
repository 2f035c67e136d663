/* The state of one match, shared by sme_match.c (MHs, consistency, kernels),
 * sme_rank.c (the kernels' order), sme_merge.c (greedy merge) and
 * sme_result.c (mappings, inferences). */
#ifndef CDSR_SME_MATCH_H
#define CDSR_SME_MATCH_H

#include "sme_internal.h"

enum { MH_ENTITY = 0, MH_EXPR = 1, MH_FUNCTION = 2 /* non-identical functions */ };

/* 24 bytes: a large match makes hundreds of thousands. */
typedef struct {
    int b, t;          /* base item, target item */
    int kid0;          /* argument MHs: kids[kid0 .. kid0 + nkids) */
    uint8_t nkids;     /* one per argument: at most CDSR_SME_MAX_ARITY */
    uint8_t type;      /* MH_* */
    uint8_t consistent;
    uint8_t flat;      /* every argument MH is an entity MH */
    double local;      /* local score */
} sme_mh_t;
_Static_assert(CDSR_SME_MAX_ARITY <= UINT8_MAX, "an MH's argument count fits its byte");

/* What the merge reads of a kernel. The ranking's keys (its island,
 * structural evidence, affinity, systematicity and fingerprint: sme_rank.c)
 * are made from these and the MHs when the kernels are sorted, not kept
 * with each: the kernels are the largest array of a large match. */
typedef struct {
    double score;      /* score of the kernel alone */
    int root;
    int m0, n;         /* its MHs, parents first: kmhs[m0 .. m0 + n) */
} sme_kernel_t;

/* One global mapping while it is being built and scored. */
typedef struct {
    int *mhs; int n;   /* its MHs in ascending id order */
    double *mh_score;  /* parallel to mhs */
    double score;
    int seed;          /* the kernel it started from */
    int attempt;       /* which seed, in the order they were tried */
    bool searched;     /* made by the search for the best (not only as an alternative) */
} sme_gmap_t;

typedef struct {
    const cdsr_sme_case_t *base, *target;
    cdsr_sme_options_t opt;
    int *fmap;                         /* base functor -> target functor or -1 */
    uint64_t *map_key; int *map_val; size_t map_cap;
    sme_mh_t *mhs; int nmhs, mhs_cap;
    int *kids; int nkids, kids_cap;
    /* constraints */
    int *req_t_of_b, *req_b_of_t;
    uint64_t *excl; int nexcl; size_t excl_cap; /* a set (sme_match.c) */
    unsigned char *excl_b;             /* base item -> it has an excluded pair */
    uint64_t *bsorts, *tsorts;         /* item -> its sorts (cdsr_sme_sorts_t); NULL: none given */
    int *must; int nmust;              /* base items to map: the first nmust_hard */
    int nmust_hard;                    /* must be (the rest: options' try_map) */
    int infer_fn;                      /* base functor of the inferences asked for; -1 all, -2 none */
    bool constrained;                  /* any required or excluded pair */
    /* scratch for consistency and kernels */
    int *bstamp, *bmark, *tstamp, *tmark, *visit, stamp;
    int *stack, *scratch;
    double *acc;
    sme_kernel_t *kernels; int nkernels, kernels_cap;
    int *kmhs; int nkmhs, kmhs_cap;
    int *inv0, *inv;                   /* MH -> kernels holding it below the root */
    int *base_npar;
    uint8_t *hub;                      /* MHs shared widely and unspecifically (sme_rank.c) */
    /* scratch of cdsr_sme_islands: per kernel asked about (isl_cap of them),
     * per MH, per fact */
    int *isl_list, *isl_parent, *isl_order, *isl_start; int isl_cap;
    double *isl_wt, *isl_wb;
    int *isl_rep;
    double *isl_best;
    unsigned *isl_seen, isl_stamp;
    double *aff;                       /* MH -> structural affinity (sme_sig.c) */
    uint64_t *shash;                   /* MH -> structural fingerprint (sme_sig.c) */
    long nroots;
    /* merge state */
    uint8_t *in_map, *kstate, *kused;
    int *live;                         /* kernels that may still join (build_one) */
    int *must0, *must_k;               /* must[i]'s kernels: must_k[must0[i] .. must0[i + 1]) */
    double *isl;
    int *bpart, *tpart, *need, *freeq, *mlist;
    int *kpair;                        /* parallel to kmhs: each MH's base and target item, two ints,
                                          so that checking a kernel reads one run of memory */
    int nmlist, nfreeq;
    double *gain;
    int *gained; int ngained;          /* the MHs whose gain is not zero */
    struct { double g; uint64_t key; int m; } *heap; int nheap, heap_cap;
    sme_gmap_t *gmaps; int ngmaps;
} sme_ctx_t;

/* A score as an ordering key: rounded to 40 bits of mantissa, so sums of
 * the same terms in another order compare equal; 0 for s <= 0. */
uint64_t cdsr_sme_score_key(double s);
/* Fills x->aff and x->shash for every MH (sme_sig.c); -1 on no memory. */
int cdsr_sme_signatures(sme_ctx_t *x);
/* Ranks the kernels (sme_rank.c): their islands and structural evidence,
 * then x->kernels sorted best first and indexed by MH; -1 on no memory. */
int cdsr_sme_rank_kernels(sme_ctx_t *x);
int cdsr_sme_merge(sme_ctx_t *x, cdsr_sme_result_t **out, char *err);
/* Island weights (sme_rank.c) of the kernels active[0 .. nactive), in
 * ascending order (all when active is NULL), into island[k]; -1 on no
 * memory. */
int cdsr_sme_islands(sme_ctx_t *x, const int *active, int nactive, double *island);
/* Frees cdsr_sme_islands' scratch (x's isl_ fields). */
void cdsr_sme_islands_free(sme_ctx_t *x);
void cdsr_sme_merge_free(sme_ctx_t *x);
/* Builds the result's mappings from x->gmaps (in sme_result.c). */
int cdsr_sme_build_result(sme_ctx_t *x, cdsr_sme_result_t **out, char *err);

#endif
