/* Internal structures of the SME library, shared by its .c files only. */
#ifndef CDSR_SME_INTERNAL_H
#define CDSR_SME_INTERNAL_H

#include <stdatomic.h>
#include <stdint.h>

#include "sme.h"

enum { ITEM_ENTITY = 0, ITEM_NUMBER = 1, ITEM_EXPR = 2 };

/* NUL-separated strings addressed by offset: an item or functor keeps an
 * offset, which stays valid as the pool grows. */
typedef struct {
    char *buf;
    size_t len, cap;
} sme_pool_t;

int cdsr_sme_pool_add(sme_pool_t *p, const char *s, size_t n, int *off);
/* Doubles *cap (from 16) until need fits, reallocating *p (elements of
 * size bytes): 0, or -1 out of memory with *p unchanged (sme_case.c). */
int cdsr_sme_grow(void **p, int *cap, int need, size_t size);

typedef struct {
    char name[CDSR_SME_MAX_NAME];
    int kind;     /* cdsr_sme_kind_t */
    int arity;    /* -1: any */
} sme_decl_t;

struct cdsr_sme_vocab {
    sme_decl_t *decls;
    int n, cap;
    bool required;
};

/* What the cases use of the vocabularies (sme_vocab.c). A case owns the
 * copy of its vocabulary (freed with it). */
/* The declaration of a functor name, or NULL. */
const sme_decl_t *cdsr_sme_vocab_find(const cdsr_sme_vocab_t *v, const char *name);
/* "relation", "function" or "attribute". */
const char *cdsr_sme_kind_name(int k);
/* One declaration line (without the ";@") of file name at lineno into v. */
int cdsr_sme_vocab_declare_line(cdsr_sme_vocab_t *v, const char *line, const char *name, int lineno, char *err);
/* dst := a copy of src (empty when src is NULL): 0, or -1 out of memory. */
int cdsr_sme_vocab_copy(cdsr_sme_vocab_t *dst, const cdsr_sme_vocab_t *src);

typedef struct {
    int name;       /* pool offset */
    int kind;
    int arity;
    int first_line; /* where its arity was fixed, for errors */
} sme_functor_t;

typedef struct {
    uint8_t type;    /* ITEM_* */
    uint8_t height;  /* 0 for atoms, 1 + max of the arguments' for expressions */
    uint16_t nargs;
    int fn;          /* EXPR: functor index */
    int text;        /* pool offset: name, number text, or canonical expression text */
    int args;        /* EXPR: offset into case->args */
    int fact;        /* index of the first fact that is this item, or -1 */
    double strength; /* facts: their strength; else 1 */
    double number;
} sme_item_t;

struct cdsr_sme_case {
    cdsr_sme_vocab_t vocab;   /* the caller's vocabulary, copied, plus the case's declarations */
    sme_pool_t pool;
    sme_functor_t *functors;
    int nfunctors, functors_cap;
    uint32_t *fn_hash; size_t fn_hash_cap;     /* functor index + 1, 0 empty */
    sme_item_t *items;
    int nitems, items_cap;
    int *args;
    int nargs, args_cap;
    uint32_t *item_hash; size_t item_hash_cap; /* item index + 1, 0 empty */
    int *facts;
    int nfacts, facts_cap;
    int nentities;
    /* The colour refinement of the items (sme_sig.c), a function of the
     * case alone: made by the first match the case is the target of, kept
     * for the next (a query is matched against every base), dropped when
     * an item is added. Atomic: two threads may match one case at once. */
    _Atomic(struct sme_sig_case *) sig;
};

static inline const char *sme_text(const cdsr_sme_case_t *c, int item) { return c->pool.buf + c->items[item].text; }
static inline const char *sme_fname(const cdsr_sme_case_t *c, int fn) { return c->pool.buf + c->functors[fn].name; }
typedef struct sme_sig_case sme_sig_case_t;
void cdsr_sme_sig_case_free(sme_sig_case_t *s);

/* The item named by text (an entity name or an expression), or -1. */
int cdsr_sme_case_find_item(const cdsr_sme_case_t *c, const char *text);
/* The functor index of a name, or -1. */
int cdsr_sme_case_find_functor(const cdsr_sme_case_t *c, const char *name);

/* Interning (sme_case.c), what the parser (sme_parse.c) builds a case
 * with; the case owns every item, functor and pool string. */
/* The atom (ITEM_ENTITY or ITEM_NUMBER) of text s (n bytes), or -1. */
int cdsr_sme_case_find_atom(const cdsr_sme_case_t *c, int type, const char *s, size_t n);
/* The expression of functor fn over args, or -1. */
int cdsr_sme_case_find_expr(const cdsr_sme_case_t *c, int fn, const int *args, int nargs);
/* Appends an item (already known not to exist) and indexes it: its
 * index, or -1 when the case is full or out of memory. */
int cdsr_sme_case_new_item(cdsr_sme_case_t *c, const sme_item_t *it);
/* Adds a functor (known not to exist): its index, or -1 out of memory. */
int cdsr_sme_case_add_functor(cdsr_sme_case_t *c, const char *name, int kind, int arity, int line);

uint64_t cdsr_sme_hash_bytes(const void *p, size_t n, uint64_t h);
static inline uint64_t sme_mix64(uint64_t x)
{
    x ^= x >> 33; x *= 0xff51afd7ed558ccdULL;
    x ^= x >> 33; x *= 0xc4ceb9fe1a85ec53ULL;
    x ^= x >> 33;
    return x;
}

int cdsr_sme_errf(char *err, int code, const char *fmt, ...) __attribute__((format(printf, 3, 4)));

/* ---- results ---- */

typedef struct {
    cdsr_sme_corr_t *corrs; int ncorrs;
    int nmapped;                 /* the mapping's MHs, kept as corrs or not (options' entities_only) */
    cdsr_sme_inference_t *infs; int ninfs;
    double score;
    int ntarget_facts;
} sme_mapping_data_t;

struct cdsr_sme_mapping {
    sme_mapping_data_t d;
};

/* A bump allocator: everything a result owns lives in its chunks. */
typedef struct sme_chunk {
    struct sme_chunk *next;
    size_t used, cap;
    max_align_t data[];
} sme_chunk_t;

void *cdsr_sme_arena_alloc(sme_chunk_t **arena, size_t n);
void cdsr_sme_arena_free(sme_chunk_t *arena);

struct cdsr_sme_result {
    sme_chunk_t *arena;
    cdsr_sme_mapping_t *mappings;
    int nmappings;
    cdsr_sme_stats_t stats;
};

#endif
