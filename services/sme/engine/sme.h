/* The Structure-Mapping Engine (Falkenhainer, Forbus & Gentner 1989; greedy
 * merge after Forbus, Ferguson & Gentner 1994): aligns a base case with a
 * target case and proposes candidate inferences about the target. No LCM.
 *
 * Cases. A case is a list of facts in the notation of DESIGN.md, each an
 * s-expression "(functor arg ...)" whose arguments are entities (symbols),
 * numbers, or nested expressions, with an optional strength in [0, 1] (a fact
 * without one has strength 1). A functor whose name ends in "Fn" is a
 * function, any other a relation, unless a vocabulary or a declaration in
 * the case says otherwise. Declarations in case text (comment lines, so
 * lib/case.c reads such a file as plain facts):
 *     ;@relation NAME ARITY     ;@function NAME ARITY     ;@attribute NAME
 *     ;@declarations-required   (an undeclared functor is then an error)
 * A functor used with two arities in one case, or with an arity other than
 * its declaration, is an error. Errors name "file:line:col".
 *
 * Ownership. Every cdsr_sme_*_t that a _new/_parse/_load/_match function
 * returns belongs to the caller, who releases it with the matching _free.
 * Pointers read out of a result (mappings, terms, strings) stay valid until
 * that result is freed; a result does not refer to its cases, which may be
 * freed first.
 *
 * Memory and limits. A case holds O(characters of its text) memory and at
 * most CDSR_SME_MAX_ITEMS items (entities + expressions, nested ones
 * included). A match holds O(MHs + items) memory, where MHs (match
 * hypotheses) are bounded by the sum over shared functors of base uses x
 * target uses x (1 + arity); a match whose bound exceeds CDSR_SME_MAX_MHS
 * is refused with CDSR_SME_ELIMIT before anything is allocated for it.
 * A match takes about 220 bytes per MH (measured: 1.6 M MHs, 356 MB; the
 * 100-desk benchmark, 65 k MHs, 18 MB) and time about O(MHs log MHs).
 *
 * Determinism. The same cases and options give the same mappings, in the
 * same order, with the same correspondences and inferences in the same order.
 * Renaming entities or reordering facts gives the same mappings up to the
 * renaming (their scores equal), but where two items are alike in every
 * structural respect the match tells them apart by creation order.
 * cdsr_sme_match only reads its cases and keeps no global state, so
 * matches may run in parallel threads.
 *
 * Mappings. Kernels (maximal consistent structures under root MHs) are
 * merged greedily as in Forbus, Ferguson & Gentner 1994, best kernel first;
 * among kernels of equal score, one whose root sits under more base
 * structure, then one whose entity pairs are more alike in the structure
 * around them (colour refinement of each case, sme_sig.c), then one in a
 * heavier island of connected kernels, is taken first, and a mapping grows
 * along shared correspondences before it takes an unconnected kernel
 * (sme_merge.c says why). The best mapping is the best of mappings grown
 * from several seeds (up to 16, fewer on large matches, at least 3), a
 * number that does not depend on max_mappings, and the search stops early
 * when a mapping reaches an upper bound on any mapping's score; so the best
 * mapping is the same whatever max_mappings asks for. The mappings after
 * it follow in descending score; when more are asked for than seeds are
 * searched, one grown for the extra ones may score above the first and is
 * still listed after it. For the benchmark
 * grids this finds the complete mapping at every size where one exists,
 * and the identity for a room against its own facts or its turned copy,
 * and for every library room, taught regions included, against itself.
 */
#ifndef CDSR_SME_H
#define CDSR_SME_H

#include <stdbool.h>
#include <stdint.h>
#include <stddef.h>
#include <stdio.h>

#include "case.h"

#define CDSR_SME_ERROR_MAX 512
#define CDSR_SME_MAX_ITEMS 1000000     /* entities + expressions in one case */
#define CDSR_SME_MAX_ARITY 16          /* arguments of one expression */
#define CDSR_SME_MAX_DEPTH 32          /* nesting of expressions */
#define CDSR_SME_MAX_NAME 128          /* characters of a symbol, with the NUL */
#define CDSR_SME_MAX_FACT_TEXT 4096    /* characters of one fact, printed canonically, with the NUL */
#define CDSR_SME_MAX_MHS 4000000       /* match hypotheses in one match (~900 MB) */
#define CDSR_SME_MAX_MAPPINGS 64       /* the most mappings a match may ask for */

/* Status codes: 0 is success, every error is negative. */
enum {
    CDSR_SME_OK = 0,
    CDSR_SME_EPARSE = -1,      /* malformed text: message has file:line:col */
    CDSR_SME_EVOCAB = -2,      /* arity mismatch, undeclared functor, bad declaration */
    CDSR_SME_ELIMIT = -3,      /* a documented limit would be exceeded */
    CDSR_SME_ECONSTRAINT = -4, /* a constraint names an item missing from its case */
    CDSR_SME_EARG = -5,        /* invalid argument or option */
    CDSR_SME_ENOMEM = -6,
    CDSR_SME_EIO = -7
};

typedef enum {
    CDSR_SME_RELATION = 0,
    CDSR_SME_FUNCTION = 1,
    CDSR_SME_ATTRIBUTE = 2   /* a unary relation of a property, e.g. (red X) */
} cdsr_sme_kind_t;

/* ---- vocabulary: functor declarations shared by cases ----------------- */

typedef struct cdsr_sme_vocab cdsr_sme_vocab_t;

cdsr_sme_vocab_t *cdsr_sme_vocab_new(void);
void cdsr_sme_vocab_free(cdsr_sme_vocab_t *v);
/* arity -1: any arity (an attribute is always 1). Redeclaring a functor
 * differently is CDSR_SME_EVOCAB. */
int cdsr_sme_vocab_declare(cdsr_sme_vocab_t *v, const char *functor, cdsr_sme_kind_t kind, int arity, char *err);
/* When set, a case parsed with this vocabulary rejects undeclared functors. */
void cdsr_sme_vocab_require_declarations(cdsr_sme_vocab_t *v, bool required);
/* A vocabulary file: the declaration lines above, without the ";@", e.g.
 * "relation boundarySegment 3", "function YMaxXFewestFn 1", "attribute red";
 * '#' or ';' starts a comment. */
int cdsr_sme_vocab_load(cdsr_sme_vocab_t *v, const char *path, char *err);

/* ---- cases ------------------------------------------------------------- */

typedef struct cdsr_sme_case cdsr_sme_case_t;

/* vocab may be NULL (the Fn convention alone); it is copied, not kept. */
cdsr_sme_case_t *cdsr_sme_case_new(const cdsr_sme_vocab_t *vocab);
void cdsr_sme_case_free(cdsr_sme_case_t *c);
/* Adds one fact; name/line locate it in errors (name may be NULL).
 * A fact identical to one already in the case is ignored. */
int cdsr_sme_case_add_fact(cdsr_sme_case_t *c, const char *text, double strength,
                           const char *name, int line, char *err);
/* Parses case text: lib/case.h's text form (cdsr_case_read, one fact a
 * line, facts up to CDSR_CASE_FACT_MAX characters), whose ";@relation",
 * ";@function", ";@attribute" and ";@declarations-required" lines are
 * declarations here. name stands for the file in errors. */
int cdsr_sme_case_parse(const char *text, const char *name, const cdsr_sme_vocab_t *vocab,
                        cdsr_sme_case_t **out, char *err);
int cdsr_sme_case_load(const char *path, const cdsr_sme_vocab_t *vocab, cdsr_sme_case_t **out, char *err);
/* From a lib/case.h case (as cdsr-qsr makes it); errors say "name:fact N:col". */
int cdsr_sme_case_from_case(const cdsr_case_t *src, const char *name, const cdsr_sme_vocab_t *vocab,
                            cdsr_sme_case_t **out, char *err);
int cdsr_sme_case_nfacts(const cdsr_sme_case_t *c);
int cdsr_sme_case_nentities(const cdsr_sme_case_t *c);
/* The heap memory the case holds (its arrays at their capacities, not its
 * colour refinement), for caches that keep cases within a budget. */
size_t cdsr_sme_case_bytes(const cdsr_sme_case_t *c);
/* Cuts the item, argument, fact, functor and text arrays to their lengths
 * (they grow by doubling), for a case kept a long time. Adding a fact after
 * grows them again. Out of memory: an array stays as it was. */
void cdsr_sme_case_compact(cdsr_sme_case_t *c);
/* Writes the facts back in the text notation (with strengths other than 1). */
int cdsr_sme_case_write(const cdsr_sme_case_t *c, FILE *f);

/* ---- matching ---------------------------------------------------------- */

/* A correspondence named by its items' text: an entity name ("Desk1") or
 * an expression of the case ("(xPlusYZero Desk1 Desk2)"). */
typedef struct {
    const char *base;
    const char *target;
} cdsr_sme_pair_t;

/* An entity's sorts, as bits: an entity of the base and one of the target
 * may correspond only when their sorts share a bit (a desk only with a
 * desk, or with a kin type standing in). An entity not listed has every
 * bit. */
typedef struct {
    const char *entity;
    uint64_t sorts;
} cdsr_sme_sorts_t;

typedef struct {
    int max_mappings;        /* at most this many mappings (1..CDSR_SME_MAX_MAPPINGS); 3 */
    double cutoff;           /* keep mappings scoring >= cutoff x best; 0.8 */
    double trickle_down;     /* child score += this x parent score; 8 */
    double same_functor;     /* local score of an MH of identical functors; 0.0005 */
    double same_function;    /* local score of an MH of non-identical functions; 0.0002 */
    double max_score;        /* cap on one MH's score, 0 for none; 0 (SME v4's default) */
    bool use_strengths;      /* local score x (1 - |s_base - s_target|) for fact MHs; true */
    bool match_functions;    /* allow non-identical functions to match under matched parents; true */
    bool match_attributes;   /* let identical attributes match (literal similarity); false
                                is SME's analogy rules, where attributes never match; true */
    /* Pragmatic constraints. Each named item must exist in its case, else
     * cdsr_sme_match fails with CDSR_SME_ECONSTRAINT. A mapping that breaks
     * one is not returned. Arrays are the caller's, read during the call. */
    const cdsr_sme_pair_t *required;  int nrequired;
    const cdsr_sme_pair_t *excluded;  int nexcluded;
    const char *const *must_map;      int nmust_map;   /* base entities that must correspond */
    /* The entities' sorts (above), a cheaper excluded list for whole
     * classes of pairs: the type guard's every typed entity against every
     * other-typed one. */
    const cdsr_sme_sorts_t *base_sorts;   int nbase_sorts;
    const cdsr_sme_sorts_t *target_sorts; int ntarget_sorts;
    /* Base entities the merge tries to map as it does must_map's (seeds
     * and fills), without rejecting a mapping that leaves one out; names
     * not in the base case are ignored. One match then serves several
     * askers, each wanting some of them (transfer_shared.c). */
    const char *const *try_map;       int ntry_map;
    /* Candidate inferences only of base facts with this functor; NULL:
     * of every fact. A caller that reads one kind of inference need not
     * have the others made and kept. */
    const char *infer_only;
    /* Results keep only the entity correspondences (what a transfer reads:
     * anchors are functions of entities); cdsr_sme_mapping_nmapped still
     * counts every one. The results kept while a large room's first query
     * runs then take two fifths of the memory. */
    bool entities_only;
} cdsr_sme_options_t;

void cdsr_sme_options_default(cdsr_sme_options_t *o);

typedef struct cdsr_sme_result cdsr_sme_result_t;
typedef struct cdsr_sme_mapping cdsr_sme_mapping_t;

/* Matches base against target. On success *out holds the mappings (maybe
 * none), best first. */
int cdsr_sme_match(const cdsr_sme_case_t *base, const cdsr_sme_case_t *target,
                   const cdsr_sme_options_t *opt, cdsr_sme_result_t **out, char *err);
void cdsr_sme_result_free(cdsr_sme_result_t *r);

typedef struct {
    long mhs;            /* match hypotheses made (entities and expressions) */
    long kernels;
    long root_mhs;
} cdsr_sme_stats_t;
void cdsr_sme_result_stats(const cdsr_sme_result_t *r, cdsr_sme_stats_t *s);

int cdsr_sme_result_nmappings(const cdsr_sme_result_t *r);
const cdsr_sme_mapping_t *cdsr_sme_result_mapping(const cdsr_sme_result_t *r, int i);

double cdsr_sme_mapping_score(const cdsr_sme_mapping_t *m);

typedef struct {
    const char *base;     /* entity name or expression text */
    const char *target;
    bool is_entity;
    double score;         /* this MH's score within the mapping */
} cdsr_sme_corr_t;

/* Correspondences: expressions first, then entities, each in the order
 * they first appear in the base (the entities alone under the options'
 * entities_only). */
int cdsr_sme_mapping_ncorrespondences(const cdsr_sme_mapping_t *m);
/* Every correspondence of the mapping, kept or not: its MHs. */
int cdsr_sme_mapping_nmapped(const cdsr_sme_mapping_t *m);
const cdsr_sme_corr_t *cdsr_sme_mapping_correspondence(const cdsr_sme_mapping_t *m, int i);
/* The target item a base item (entity name or expression text) maps to, or
 * NULL. Linear in the correspondences. */
const char *cdsr_sme_mapping_target_of(const cdsr_sme_mapping_t *m, const char *base_item);
/* The base item a target item maps from, or NULL. */
const char *cdsr_sme_mapping_base_of(const cdsr_sme_mapping_t *m, const char *target_item);
/* Number of target facts (top-level expressions) in the mapping. */
int cdsr_sme_mapping_ntarget_facts(const cdsr_sme_mapping_t *m);

/* ---- candidate inferences ---------------------------------------------- */

typedef enum {
    CDSR_SME_TERM_ENTITY = 0,  /* a target entity: name */
    CDSR_SME_TERM_SKOLEM = 1,  /* an unmapped base entity: name is "(:skolem B)", base_name is B */
    CDSR_SME_TERM_NUMBER = 2,  /* name is its text, number its value */
    CDSR_SME_TERM_EXPR = 3     /* name is the functor, args the arguments */
} cdsr_sme_term_kind_t;

typedef struct cdsr_sme_term {
    cdsr_sme_term_kind_t kind;
    const char *name;
    const char *base_name;              /* SKOLEM: the base entity; else NULL */
    double number;
    int nargs;
    const struct cdsr_sme_term *args;   /* EXPR: nargs terms */
} cdsr_sme_term_t;

typedef struct {
    const cdsr_sme_term_t *expr;  /* the inference about the target (an EXPR) */
    const char *text;             /* the same, printed: "(boundarySegment CDSR2 (YMaxXFewestFn Room7) ...)" */
    const char *base_text;        /* the base fact it comes from */
    double strength;              /* the base fact's strength */
    int nskolems;                 /* unmapped base entities in it */
} cdsr_sme_inference_t;

/* Candidate inferences, in base fact order: each base fact not in the
 * mapping some of whose entities or sub-expressions are in it. */
int cdsr_sme_mapping_ninferences(const cdsr_sme_mapping_t *m);
const cdsr_sme_inference_t *cdsr_sme_mapping_inference(const cdsr_sme_mapping_t *m, int i);

/* Prints a term in the text notation into buf (always NUL-terminated);
 * returns the length it needed, like snprintf. */
int cdsr_sme_term_format(const cdsr_sme_term_t *t, char *buf, size_t n);

/* Human-readable and JSON reports of a result (what cdsr-match prints). */
int cdsr_sme_result_print(const cdsr_sme_result_t *r, FILE *f);
int cdsr_sme_result_print_json(const cdsr_sme_result_t *r, FILE *f);

#endif
