#include "transfer.h"

#include <stdarg.h>
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "fact.h"
#include "orient.h"
#include "retrieve.h"
#include "services/sme/engine/sme.h"
#include "transfer_cache.h"
#include "anchor_derived.h"

void cdsr_transfer_options_default(cdsr_transfer_options_t *o)
{
    memset(o, 0, sizeof *o);
    o->choice = CDSR_TRANSFER_CHOOSE_BEST_SCORE;
    o->max_mappings = 3;
    o->use_strengths = true;
    o->type_guard = true;
    o->orientations = true;
    /* Four orientations, the best by pre-score: the content check
     * (orient_content_weight) picks among them better than the pre-score
     * or SME's score alone (truth-map evaluation, chosen base p/r: 1 tried
     * .73/.63, 4 .76/.68, all 8 .77/.70 at twice the time of 4). */
    o->orient_tries = 4;
    o->retrieve_k = CDSR_TRANSFER_RETRIEVE_K;
    o->score_norm = CDSR_TRANSFER_NORM_MAX_FACTS;
    o->consensus_power = 1;
    o->consensus_own = 0;
    o->orient_content_weight = 3;
    o->content_weight = 1;
    o->kinds = NULL;
    /* A substitute of the same kind, or a point carried by a fitted
     * similarity, is a guess where a same-type anchor is an observation:
     * such an answer should lose to a same-type one of comparable score
     * and win only when nothing better exists. */
    o->kind_cost = 0.7;
    o->fallbacks = true;
    o->fallback_cost = 0.5;
}

const char *cdsr_transfer_status_name(int status)
{
    static const char *names[] = {"ok", "no-target-case", "unknown-region-type", "no-taught-room",
                                  "no-mapping", "timed-out", "bad-request", "internal-error"};
    return status >= 0 && status <= CDSR_TRANSFER_INTERNAL_ERROR ? names[status] : "unknown-status";
}

static int64_t now_us(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (int64_t)ts.tv_sec * 1000000 + ts.tv_nsec / 1000;
}

/* Appends to a string of n bytes, keeping it NUL-terminated when full. */
static void vappend(char *buf, size_t n, const char *fmt, va_list ap)
{
    size_t len = strlen(buf);
    if (len + 1 < n)
        vsnprintf(buf + len, n - len, fmt, ap);
}

/* Appends to a result's message. */
static void note(cdsr_transfer_result_t *r, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void note(cdsr_transfer_result_t *r, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vappend(r->message, sizeof r->message, fmt, ap);
    va_end(ap);
}

/* Appends to what a result's answer used (its how). */
static void note_how(cdsr_transfer_result_t *r, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void note_how(cdsr_transfer_result_t *r, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vappend(r->how, sizeof r->how, fmt, ap);
    va_end(ap);
}

static bool is_region_fact(const char *t)
{
    return strncmp(t, "(regionType ", 12) == 0 || strncmp(t, "(boundarySegment ", 17) == 0;
}

static bool mentions(const cdsr_case_t *c, const char *sym)
{
    size_t n = strlen(sym);
    for (int i = 0; i < c->nfacts; i++)
        for (const char *p = strstr(c->facts[i].text, sym); p; p = strstr(p + 1, sym)) {
            char b = p > c->facts[i].text ? p[-1] : ' ', a = p[n];
            if ((b == ' ' || b == '(') && (a == ' ' || a == ')'))
                return true;
        }
    return false;
}

/* The target as SME sees it: its facts without any region facts of its
 * own, plus (regionType <fresh> type). */
int cdsr_transfer_make_target(const cdsr_case_t *target, const char *type, const cdsr_world_types_t *kinds,
                              cdsr_sme_case_t **out, char *err)
{
    cdsr_case_t t;
    cdsr_case_init(&t);
    strcpy(t.room, target->room);
    for (int i = 0; i < target->nfacts; i++)
        if (!is_region_fact(target->facts[i].text) &&
            cdsr_case_add_fact(&t, target->facts[i].text, target->facts[i].has_strength,
                               target->facts[i].strength) != 0) {
            cdsr_case_clear(&t);
            snprintf(err, CDSR_SME_ERROR_MAX, "target: too many facts");
            return CDSR_SME_ELIMIT;
        }
    if (cdsr_transfer_add_kind_facts(kinds, NULL, &t) != 0) {
        cdsr_case_clear(&t);
        snprintf(err, CDSR_SME_ERROR_MAX, "target: too many facts");
        return CDSR_SME_ELIMIT;
    }
    char fresh[64] = "QueryRegion";
    for (int k = 2; mentions(&t, fresh); k++)
        snprintf(fresh, sizeof fresh, "QueryRegion%d", k);
    int rc = cdsr_sme_case_from_case(&t, "target", NULL, out, err);
    cdsr_case_clear(&t);
    if (rc != 0)
        return rc;
    char fact[CDSR_CASE_FACT_MAX];
    snprintf(fact, sizeof fact, "(regionType %s %s)", fresh, type);
    rc = cdsr_sme_case_add_fact(*out, fact, 1.0, "query", 1, err);
    if (rc != 0) {
        cdsr_sme_case_free(*out);
        *out = NULL;
    }
    return rc;
}

/* One mapping's inferences -> the region's segments in the target, or a
 * reason it cannot (why). */
static int segments_of_mapping(const cdsr_sme_mapping_t *m, const cdsr_library_region_t *region,
                               const cdsr_case_t *target, cdsr_transfer_segment_t *segs, char *why, size_t whylen)
{
    bool have[CDSR_TRANSFER_MAX_SEGMENTS] = {false};
    int n = cdsr_sme_mapping_ninferences(m);
    for (int i = 0; i < n; i++) {
        const cdsr_sme_inference_t *inf = cdsr_sme_mapping_inference(m, i);
        cdsr_fact_parts_t bp;
        char err[256];
        if (strncmp(inf->base_text, "(boundarySegment ", 17) != 0)
            continue;
        if (cdsr_fact_split(inf->base_text, &bp, err, sizeof err) != 0 || strcmp(bp.functor, "boundarySegment") != 0 ||
            bp.nargs != 3 || strcmp(bp.args[0], region->entity) != 0)
            continue;
        int seg = -1;
        for (int s = 0; s < region->nsegments && seg < 0; s++)
            if (!have[s] && strcmp(region->from[s], bp.args[1]) == 0 && strcmp(region->to[s], bp.args[2]) == 0)
                seg = s;
        const cdsr_sme_term_t *e = inf->expr;
        if (seg < 0 || !e || e->kind != CDSR_SME_TERM_EXPR || e->nargs != 3)
            continue;
        cdsr_transfer_segment_t *out = &segs[seg];
        for (int k = 0; k < 2; k++) {
            const cdsr_sme_term_t *a = &e->args[1 + k];
            if (a->kind != CDSR_SME_TERM_EXPR || a->nargs != 1) {
                snprintf(why, whylen, "inference %s: argument %d is not an anchor expression", inf->text, k + 2);
                return -1;
            }
            const cdsr_sme_term_t *ent = &a->args[0];
            if (ent->kind == CDSR_SME_TERM_SKOLEM) {
                snprintf(why, whylen, "anchor entity %s is unmapped in %s", ent->base_name ? ent->base_name : "?",
                         inf->text);
                return -1;
            }
            if (ent->kind != CDSR_SME_TERM_ENTITY) {
                snprintf(why, whylen, "inference %s: anchor of a non-entity", inf->text);
                return -1;
            }
            cdsr_vec2_t at;
            if (cdsr_anchor_derived_lookup(target, ent->name, a->name, &at) != 0) {
                snprintf(why, whylen, "the target has no anchor (%s %s)", a->name, ent->name);
                return -1;
            }
            char *expr = k == 0 ? out->from : out->to;
            snprintf(expr, CDSR_TRANSFER_EXPR_MAX, "(%s %s)", a->name, ent->name);
            if (k == 0)
                out->a = at;
            else
                out->b = at;
        }
        have[seg] = true;
    }
    for (int s = 0; s < region->nsegments; s++)
        if (!have[s]) {
            snprintf(why, whylen, "no candidate inference for segment %s %s", region->from[s], region->to[s]);
            return -1;
        }
    return 0;
}

/* Polygon of the segments into r; -1 with why when it has no area. */
static int polygon_of(const cdsr_transfer_segment_t *segs, int n, const cdsr_case_t *target,
                      cdsr_transfer_result_t *r, char *why, size_t whylen)
{
    cdsr_polygon_t p;
    if (cdsr_transfer_chain(segs, n, &p, why, whylen) != 0)
        return -1;
    int how = cdsr_transfer_make_simple(&p);
    if (how < 0) {
        snprintf(why, whylen, "the transferred segments enclose no area (%d distinct points)", p.n);
        return -1;
    }
    r->simple_how = how;
    r->clipped = target->room_polygon.n >= 3;
    r->pieces = 1;
    if (r->clipped) {
        cdsr_polygon_t c;
        r->pieces = cdsr_transfer_clip(&p, &target->room_polygon, &c);
        if (r->pieces < 0) {
            snprintf(why, whylen, "the transferred polygon has no area inside the room");
            return -1;
        }
        p = c;
    }
    r->polygon = p;
    return 0;
}

/* The region's anchor entities, each once. */
static int anchor_entities(const cdsr_library_region_t *region, char names[][CDSR_FACT_ARG_MAX], int max)
{
    int n = 0;
    for (int s = 0; s < region->nsegments; s++)
        for (int k = 0; k < 2; k++) {
            char fn[CDSR_FACT_ARG_MAX], ent[CDSR_FACT_ARG_MAX];
            if (cdsr_fact_anchor(k ? region->to[s] : region->from[s], fn, ent, sizeof fn) != 0)
                continue;
            bool seen = false;
            for (int i = 0; i < n; i++)
                seen |= strcmp(names[i], ent) == 0;
            if (!seen && n < max)
                strcpy(names[n++], ent);
        }
    return n;
}

/* (isa E T) facts of a case, in order: 0 and the pairs malloc'd into *out
 * (count *n), or -1 out of memory. */
typedef struct {
    char e[CDSR_FACT_ARG_MAX], t[CDSR_FACT_ARG_MAX];
} isa_t;

static int isa_facts(const cdsr_case_t *c, isa_t **out, int *n)
{
    *n = 0;
    *out = malloc(((size_t)c->nfacts + 1) * sizeof **out);
    if (!*out)
        return -1;
    for (int i = 0; i < c->nfacts; i++) {
        if (strncmp(c->facts[i].text, "(isa ", 5) != 0)
            continue;
        cdsr_fact_parts_t p;
        char err[64];
        if (cdsr_fact_split(c->facts[i].text, &p, err, sizeof err) != 0 || p.nargs != 2 || p.args[0][0] == '(' ||
            p.args[1][0] == '(')
            continue;
        strcpy((*out)[*n].e, p.args[0]);
        strcpy((*out)[*n].t, p.args[1]);
        (*n)++;
    }
    return 0;
}

/* The type guard's excluded pairs: every typed base entity against every
 * target entity whose type differs, so that SME cannot map the desks of
 * one room onto the rows of another (the types are constants to SME, and
 * swapping Desk and DeskRow is as consistent a mapping as keeping them).
 * Pointers into the isa tables. */
static int type_exclusions(const cdsr_case_t *base, const cdsr_case_t *target, const cdsr_world_types_t *kinds,
                           char (*anchor)[CDSR_FACT_ARG_MAX], int nanchor, isa_t **bi, isa_t **ti,
                           cdsr_sme_pair_t **pairs, int *npairs)
{
    int nb = 0, nt = 0;
    *pairs = NULL;
    *npairs = 0;
    if (isa_facts(base, bi, &nb) != 0 || isa_facts(target, ti, &nt) != 0)
        return -1;
    /* Per target isa: whether it is its entity's first, and whether the
     * entity has more than one type (then checked against each). */
    bool *first = malloc(((size_t)nt + 1) * sizeof *first), *multi = calloc((size_t)nt + 1, sizeof *multi);
    *pairs = malloc(((size_t)nb * (size_t)nt + 1) * sizeof **pairs);
    if (!first || !multi || !*pairs) {
        free(first);
        free(multi);
        return -1;
    }
    for (int j = 0; j < nt; j++) {
        first[j] = true;
        for (int k = j - 1; k >= 0 && first[j]; k--)
            if (strcmp((*ti)[k].e, (*ti)[j].e) == 0)
                first[j] = false, multi[k] = multi[j] = true;
    }
    for (int m = 0; m < nb; m++) {
        bool seen = false;   /* a base entity with several types: its first type guards it */
        for (int k = 0; k < m && !seen; k++)
            seen = strcmp((*bi)[k].e, (*bi)[m].e) == 0;
        if (seen)
            continue;
        const char *type = (*bi)[m].t;
        /* Another type of the same kind may stand in (kind_cost) for an
         * anchor entity whose own type the target lacks: a substitute is
         * for what is missing, not a rival to what is there. */
        bool stand_in = false;
        for (int a = 0; a < nanchor && kinds && !stand_in; a++)
            stand_in = strcmp(anchor[a], (*bi)[m].e) == 0;
        for (int j = 0; j < nt && stand_in; j++)
            stand_in = strcmp((*ti)[j].t, type) != 0;
        for (int j = 0; j < nt; j++) {
            if (!first[j] || strcmp((*ti)[j].t, type) == 0 ||
                (stand_in && cdsr_transfer_same_kind(kinds, type, (*ti)[j].t)))
                continue;
            /* A target entity with several types is excluded only when none is the type. */
            bool same = false;
            for (int k = j + 1; k < nt && multi[j] && !same; k++)
                same = strcmp((*ti)[k].e, (*ti)[j].e) == 0 && strcmp((*ti)[k].t, type) == 0;
            if (!same)
                (*pairs)[(*npairs)++] = (cdsr_sme_pair_t){(*bi)[m].e, (*ti)[j].e};
        }
    }
    free(first);
    free(multi);
    return 0;
}

/* The score bases are compared by (transfer.h, cdsr_transfer_norm_t). */
static double normalised(int norm, double score, const cdsr_sme_case_t *base, const cdsr_sme_case_t *target,
                         int base_kind_facts, int target_kind_facts)
{
    /* The cases' own facts: the kind facts say what may stand in, they
     * are not more of the room (counted, they would pull every base's
     * divisor towards the target's and blur the comparison). */
    double nb = cdsr_sme_case_nfacts(base) - base_kind_facts, nt = cdsr_sme_case_nfacts(target) - target_kind_facts;
    switch (norm) {
    case CDSR_TRANSFER_NORM_SQRT_FACTS: return nb > 0 && nt > 0 ? score / sqrt(nb * nt) : score;
    case CDSR_TRANSFER_NORM_BASE_FACTS: return nb > 0 ? score / nb : score;
    case CDSR_TRANSFER_NORM_TARGET_FACTS: return nt > 0 ? score / nt : score;
    case CDSR_TRANSFER_NORM_MAX_FACTS: return nb > 0 && nt > 0 ? score / fmax(nb, nt) : score;
    default: return score;
    }
}

/* One orientation variant of a base (orient.h): taught is the region as
 * taught, its anchors renamed for the variant here. */
/* The variant's SME case, fetched before any thread starts (the cache is
 * not thread-safe): rc and err are cdsr_transfer_base_case's. */
typedef struct {
    int rc;
    char err[CDSR_SME_ERROR_MAX];
    const cdsr_sme_case_t *c;
    bool owned;
} base_case_t;

static void fetch_base_case(cdsr_transfer_cache_t *cache, long generation, const cdsr_library_entry_t *base,
                            const cdsr_library_region_t *taught, int variant, const cdsr_world_types_t *kinds,
                            base_case_t *b)
{
    b->err[0] = '\0';
    b->c = NULL;
    b->owned = false;
    b->rc = cdsr_transfer_base_case(cache, generation, base, taught, variant, kinds, &b->c, &b->owned, b->err);
}

/* A variant's working storage, ~60 KB: on the heap, not on a matching
 * thread's stack. */
typedef struct {
    const cdsr_library_region_t *taught;
    cdsr_library_region_t turned;
    char names[2 * CDSR_TRANSFER_MAX_SEGMENTS][CDSR_FACT_ARG_MAX];
    const char *must[2 * CDSR_TRANSFER_MAX_SEGMENTS];
    cdsr_transfer_segment_t segs[CDSR_TRANSFER_MAX_SEGMENTS];
} variant_work_t;

static int match_variant(const cdsr_library_entry_t *base, int variant, const cdsr_case_t *target,
                         const cdsr_sme_case_t *starget, const base_case_t *bc, const cdsr_transfer_options_t *opt,
                         variant_work_t *w, cdsr_transfer_result_t *r);

/* Reads only its arguments and writes only r: safe on a thread of its own. */
static int from_variant(const cdsr_library_entry_t *base, const cdsr_library_region_t *taught, int variant,
                        const cdsr_case_t *target, const cdsr_sme_case_t *starget, const base_case_t *bc,
                        const cdsr_transfer_options_t *opt, cdsr_transfer_result_t *r)
{
    variant_work_t *w = malloc(sizeof *w);
    if (!w) {
        note(r, "base %s: out of memory; ", base->name);
        return CDSR_TRANSFER_INTERNAL_ERROR;
    }
    int status = CDSR_TRANSFER_INTERNAL_ERROR;
    w->taught = taught;
    if (cdsr_orient_region(variant, taught, &w->turned) != 0)
        note(r, "base %s: an anchor expression is too long to turn; ", base->name);
    else if (bc->rc != 0)
        note(r, "base %s: SME refused the case: %s; ", base->name, bc->err);
    else
        status = match_variant(base, variant, target, starget, bc, opt, w, r);
    free(w);
    return status;
}

/* A mapping's transfer (its segments in segs, the polygon in r) into r.
 * Its score loses kind_cost for each anchor entity it maps to a
 * substitute of the same kind (transfer_kinds.c), noted. */
static void accept(const cdsr_library_entry_t *base, int variant, const cdsr_sme_mapping_t *m, int rank,
                   const cdsr_library_region_t *region, const cdsr_sme_case_t *sbase,
                   const cdsr_sme_case_t *starget, const cdsr_case_t *target, const cdsr_transfer_options_t *opt,
                   const cdsr_transfer_segment_t *segs, variant_work_t *w, cdsr_transfer_result_t *r)
{
    snprintf(r->base_room, sizeof r->base_room, "%s", base->name);
    r->mapping_rank = rank;
    r->sme_score = cdsr_sme_mapping_score(m);
    r->score = normalised(opt->score_norm, r->sme_score, sbase, starget,
                          cdsr_transfer_count_kind_facts(opt->kinds, w->taught, &base->room),
                          cdsr_transfer_count_kind_facts(opt->kinds, NULL, target));
    r->ncorrespondences = cdsr_sme_mapping_ncorrespondences(m);
    r->ninferences = cdsr_sme_mapping_ninferences(m);
    r->nsegments = region->nsegments;
    r->orientation = variant;
    memcpy(r->segments, segs, (size_t)region->nsegments * sizeof segs[0]);
    r->nascended = 0;
    r->how[0] = '\0';
    char (*names)[CDSR_FACT_ARG_MAX] = w->names; /* the must-map list's storage: the same names */
    int n = anchor_entities(region, names, 2 * CDSR_TRANSFER_MAX_SEGMENTS);
    for (int i = 0; i < n && opt->kinds; i++) {
        const char *te = cdsr_sme_mapping_target_of(m, names[i]);
        char bt[CDSR_FACT_ARG_MAX], tt[CDSR_FACT_ARG_MAX];
        if (!te || cdsr_transfer_case_type(&base->room, names[i], bt, sizeof bt) != 0 ||
            cdsr_transfer_case_type(target, te, tt, sizeof tt) != 0 || !cdsr_transfer_same_kind(opt->kinds, bt, tt))
            continue;
        r->nascended++;
        r->score *= opt->kind_cost;
        note_how(r, "%s%s (%s) stands in for %s (%s), both %s, confidence x %.2g", r->how[0] ? "; " : "", te, tt,
                 names[i], bt, cdsr_world_types_kind(opt->kinds, bt), opt->kind_cost);
    }
}

/* No mapping covered the anchors: the best mapping SME finds without the
 * pragmatic constraint (or res's best, when it had one), its unmapped
 * anchor points carried through the mapped objects around them
 * (transfer_fallback.c), at fallback_cost. */
static int fall_back(const cdsr_library_entry_t *base, int variant, const cdsr_sme_result_t *res,
                     const cdsr_sme_case_t *sbase, const cdsr_sme_case_t *starget, const cdsr_case_t *target,
                     const cdsr_sme_options_t *so, const cdsr_transfer_options_t *opt, variant_work_t *w,
                     cdsr_transfer_result_t *r)
{
    cdsr_sme_result_t *free_res = NULL;
    char err[CDSR_SME_ERROR_MAX] = "";
    if (cdsr_sme_result_nmappings(res) == 0) {
        cdsr_sme_options_t loose = *so;
        loose.must_map = NULL;
        loose.nmust_map = 0;
        loose.max_mappings = 1;
        if (cdsr_sme_match(sbase, starget, &loose, &free_res, err) != 0 || cdsr_sme_result_nmappings(free_res) == 0) {
            cdsr_sme_result_free(free_res);
            note(r, "base %s: no fallback mapping%s%s; ", base->name, err[0] ? ": " : "", err);
            return CDSR_TRANSFER_NO_MAPPING;
        }
        res = free_res;
    }
    const cdsr_sme_mapping_t *m = cdsr_sme_result_mapping(res, 0);
    int carried = 0, fitted = 0, reanchored = 0, status = CDSR_TRANSFER_NO_MAPPING;
    char why[512] = "";
    r->mappings_tried++;
    if (cdsr_transfer_fallback_segments(m, &w->turned, w->taught, &base->room, target, variant, w->segs, &carried,
                                        &fitted, &reanchored, why, sizeof why) == 0 &&
        polygon_of(w->segs, w->turned.nsegments, target, r, why, sizeof why) == 0) {
        accept(base, variant, m, 0, &w->turned, sbase, starget, target, opt, w->segs, w, r);
        r->ncarried = carried;
        r->score *= opt->fallback_cost;
        note_how(r,
                 "%sFALLBACK: %d anchor point%s no mapping places carried through the mapped objects around "
                 "them (%d by a similarity fitted to the %d nearest, %d re-anchored on the nearest one), "
                 "confidence x %.2g",
                 r->how[0] ? "; " : "", carried, carried == 1 ? "" : "s", carried - reanchored, fitted, reanchored,
                 opt->fallback_cost);
        status = CDSR_TRANSFER_OK;
    } else {
        note(r, "base %s fallback: %s; ", base->name, why);
    }
    cdsr_sme_result_free(free_res);
    return status;
}

/* from_variant's matching, the turned region in w. */
static int match_variant(const cdsr_library_entry_t *base, int variant, const cdsr_case_t *target,
                         const cdsr_sme_case_t *starget, const base_case_t *bc, const cdsr_transfer_options_t *opt,
                         variant_work_t *w, cdsr_transfer_result_t *r)
{
    char err[CDSR_SME_ERROR_MAX] = "";
    const cdsr_sme_case_t *sbase = bc->c;
    const cdsr_library_region_t *region = &w->turned;
    int rc;
    char (*names)[CDSR_FACT_ARG_MAX] = w->names;
    const char **must = w->must;
    int nmust = anchor_entities(region, names, 2 * CDSR_TRANSFER_MAX_SEGMENTS);
    for (int i = 0; i < nmust; i++)
        must[i] = names[i];
    cdsr_sme_options_t so;
    cdsr_sme_options_default(&so);
    so.max_mappings = opt->max_mappings;
    so.use_strengths = opt->use_strengths;
    so.must_map = must;
    so.nmust_map = nmust;
    isa_t *bi = NULL, *ti = NULL;
    cdsr_sme_pair_t *excl = NULL;
    int nexcl = 0;
    if (opt->type_guard && type_exclusions(&base->room, target, opt->kinds, names, nmust, &bi, &ti, &excl, &nexcl) != 0) {
        free(bi);
        free(ti);
        free(excl);
        note(r, "base %s: out of memory; ", base->name);
        return CDSR_TRANSFER_INTERNAL_ERROR;
    }
    so.excluded = excl;
    so.nexcluded = nexcl;
    /* One match with every mapping asked for: asking for one first and
     * the rest on failure is twice as fast, but SME's first greedy
     * mapping is not always its best-scoring one (the truth-map
     * evaluation's chosen-base precision fell from .51 to .47). */
    int status = CDSR_TRANSFER_NO_MAPPING;
    so.max_mappings = opt->max_mappings;
    do { /* break: this base is done */
        cdsr_sme_result_t *res = NULL;
        rc = cdsr_sme_match(sbase, starget, &so, &res, err);
        if (rc == CDSR_SME_ECONSTRAINT) {
            /* An anchor entity with no facts in the base cannot be mapped. */
            note(r, "base %s: %s; ", base->name, err);
            break;
        }
        if (rc != 0) {
            note(r, "base %s: SME failed: %s; ", base->name, err);
            status = CDSR_TRANSFER_INTERNAL_ERROR;
            break;
        }
        int nm = cdsr_sme_result_nmappings(res);
        if (nm == 0)
            note(r, "base %s: no mapping maps every anchor entity; ", base->name);
        for (int i = 0; i < nm; i++) {
            const cdsr_sme_mapping_t *m = cdsr_sme_result_mapping(res, i);
            cdsr_transfer_segment_t *segs = w->segs;
            char why[512] = "";
            r->mappings_tried++;
            if (segments_of_mapping(m, region, target, segs, why, sizeof why) == 0 &&
                polygon_of(segs, region->nsegments, target, r, why, sizeof why) == 0) {
                accept(base, variant, m, i, region, sbase, starget, target, opt, segs, w, r);
                status = CDSR_TRANSFER_OK;
                break;
            }
            note(r, "base %s mapping %d: %s; ", base->name, i, why);
        }
        if (status != CDSR_TRANSFER_OK && opt->fallbacks)
            status = fall_back(base, variant, res, sbase, starget, target, &so, opt, w, r);
        cdsr_sme_result_free(res);
    } while (0);
    free(excl);
    free(bi);
    free(ti);
    return status;
}

static void result_init(cdsr_transfer_result_t *r, const char *type);
static double taught_content(const cdsr_library_entry_t *base, const cdsr_library_region_t *region,
                             const cdsr_case_t *target, const cdsr_polygon_t *found, cdsr_transfer_segment_t *segs);

/* The content disagreement of a transferred polygon with the region as
 * taught in its base (0 when the taught polygon cannot be made or out of
 * memory). */
static double content_of(const cdsr_library_entry_t *base, const cdsr_library_region_t *region,
                         const cdsr_case_t *target, const cdsr_polygon_t *found)
{
    /* ~18 KB: on the heap, not on a matching thread's stack */
    cdsr_transfer_segment_t *segs = malloc(CDSR_TRANSFER_MAX_SEGMENTS * sizeof *segs);
    double content = segs ? taught_content(base, region, target, found, segs) : 0;
    free(segs);
    return content;
}

/* The region as taught, in its base (segs: working storage): 0, or -1
 * when its anchors or polygon cannot be made. */
static int taught_polygon(const cdsr_library_entry_t *base, const cdsr_library_region_t *region,
                          cdsr_transfer_segment_t *segs, cdsr_polygon_t *p)
{
    for (int s = 0; s < region->nsegments; s++)
        for (int k = 0; k < 2; k++) {
            const char *x = k ? region->to[s] : region->from[s];
            char fn[CDSR_FACT_ARG_MAX], ent[CDSR_FACT_ARG_MAX];
            cdsr_vec2_t at;
            if (cdsr_fact_anchor(x, fn, ent, sizeof fn) != 0 ||
                cdsr_anchor_derived_lookup(&base->room, ent, fn, &at) != 0)
                return -1;
            snprintf(k ? segs[s].to : segs[s].from, CDSR_TRANSFER_EXPR_MAX, "%s", x);
            if (k)
                segs[s].b = at;
            else
                segs[s].a = at;
        }
    char why[256];
    if (cdsr_transfer_chain(segs, region->nsegments, p, why, sizeof why) != 0 || cdsr_transfer_make_simple(p) < 0)
        return -1;
    return 0;
}

static double taught_content(const cdsr_library_entry_t *base, const cdsr_library_region_t *region,
                             const cdsr_case_t *target, const cdsr_polygon_t *found, cdsr_transfer_segment_t *segs)
{
    cdsr_polygon_t p;
    if (taught_polygon(base, region, segs, &p) != 0)
        return 0;
    return cdsr_transfer_content_disagreement(&base->room, &p, target, found);
}

/* A fallback answer that holds what the taught region does not: refused
 * (cdsr_transfer_foreign_content). 1 refused (noted), 0 kept or unknown. */
static int foreign(const cdsr_library_entry_t *base, const cdsr_library_region_t *region, const cdsr_case_t *target,
                   const cdsr_transfer_options_t *opt, cdsr_transfer_result_t *r)
{
    cdsr_transfer_segment_t *segs = malloc(CDSR_TRANSFER_MAX_SEGMENTS * sizeof *segs);
    cdsr_polygon_t *p = malloc(sizeof *p);
    char why[256] = "";
    int bad = segs && p && taught_polygon(base, region, segs, p) == 0 &&
              cdsr_transfer_foreign_content(&base->room, p, target, &r->polygon, opt->kinds, why, sizeof why);
    free(segs);
    free(p);
    if (bad)
        note(r, "base %s: %s; ", base->name, why);
    return bad;
}

/* A base's orientation variants to match: the plan made before any
 * thread starts (the variants, their SME cases from the cache, which is
 * not thread-safe, and a result for each), the matches run on the
 * threads, each writing only its own result, and the results compared
 * afterwards in pre-score order, so the answer is the one a single thread
 * gives (SME keeps no state outside its cases and results). */
typedef struct {
    const cdsr_library_entry_t *base;
    const cdsr_library_region_t *region;
    int early; /* the base's status when it failed before matching; -1 */
    int ntry;
    int order[CDSR_ORIENT_NVARIANTS];
    base_case_t cases[CDSR_ORIENT_NVARIANTS];
    cdsr_transfer_result_t *trials; /* variants 1..ntry-1 */
    cdsr_transfer_result_t *into[CDSR_ORIENT_NVARIANTS];
    int st[CDSR_ORIENT_NVARIANTS];
    double relevance; /* the best variant's pre-score / the larger profile mass; 0 unknown */
    bool started;     /* run_plans began it */
} plan_t;

/* Only the identity when the options say so (tprof NULL) or the base has
 * no directional facts, else the opt->orient_tries best by pre-score
 * (orient.h). r is the base's result, variant 0's. */
static void plan_base(plan_t *p, const cdsr_library_entry_t *base, const cdsr_library_region_t *region,
                      const cdsr_orient_profile_t *tprof, cdsr_transfer_cache_t *cache, long generation,
                      const cdsr_transfer_options_t *opt, cdsr_transfer_result_t *r)
{
    p->base = base;
    p->region = region;
    p->early = -1;
    p->trials = NULL;
    p->ntry = 1;
    p->order[0] = 0;
    p->relevance = 0;
    p->started = false;
    if (tprof && cdsr_orient_case_has_directions(&base->room)) {
        double pre[CDSR_ORIENT_NVARIANTS];
        int ntry = opt->orient_tries < 1                       ? 1
                   : opt->orient_tries > CDSR_ORIENT_NVARIANTS ? CDSR_ORIENT_NVARIANTS
                                                               : opt->orient_tries;
        cdsr_orient_profile_t *bprof = cdsr_orient_profile_new(&base->room);
        p->trials = malloc((size_t)ntry * sizeof *p->trials);
        if (!p->trials || !bprof) {
            free(p->trials);
            p->trials = NULL;
            cdsr_orient_profile_free(bprof);
            note(r, "base %s: out of memory; ", base->name);
            p->early = CDSR_TRANSFER_INTERNAL_ERROR;
            p->ntry = 0;
            return;
        }
        cdsr_orient_rank(bprof, tprof, pre, p->order);
        double mass = fmax(cdsr_orient_profile_mass(bprof), cdsr_orient_profile_mass(tprof));
        p->relevance = mass > 0 ? pre[p->order[0]] / mass : 0;
        cdsr_orient_profile_free(bprof);
        p->ntry = ntry;
    }
    for (int i = 0; i < p->ntry; i++) {
        fetch_base_case(cache, generation, base, region, p->order[i], opt->kinds, &p->cases[i]);
        p->into[i] = i == 0 ? r : &p->trials[i];
        if (i > 0)
            result_init(&p->trials[i], region->type);
    }
}

static void plan_free(plan_t *p)
{
    for (int i = 0; i < p->ntry; i++)
        if (p->cases[i].owned)
            cdsr_sme_case_free((cdsr_sme_case_t *)p->cases[i].c);
    p->ntry = 0;
    free(p->trials);
    p->trials = NULL;
}

static void run_variant(plan_t *p, int i, const cdsr_case_t *target, const cdsr_sme_case_t *starget,
                        const cdsr_transfer_options_t *opt)
{
    cdsr_transfer_result_t *into = p->into[i];
    int s = from_variant(p->base, p->region, p->order[i], target, starget, &p->cases[i], opt, into);
    if (s == CDSR_TRANSFER_OK && into->ncarried > 0 && foreign(p->base, p->region, target, opt, into)) {
        s = CDSR_TRANSFER_NO_MAPPING;
        into->polygon.n = 0;
    }
    if (s == CDSR_TRANSFER_OK)
        into->content = content_of(p->base, p->region, target, &into->polygon);
    p->st[i] = s;
}

/* The base's status, also in r->status, and its best variant in r
 * (plan_base's): the best SME score discounted by content wins, ties to
 * the better pre-score. Only the first tried variant's failures are noted:
 * a turned base failing is expected. Frees the plan. */
static int plan_finish(plan_t *p, const cdsr_transfer_options_t *opt, cdsr_transfer_result_t *r)
{
    int status = p->early >= 0 ? p->early : CDSR_TRANSFER_NO_MAPPING, mappings = 0;
    bool have = false;
    double best_val = 0;
    for (int i = 0; i < p->ntry; i++) {
        cdsr_transfer_result_t *t = p->into[i];
        int s = p->st[i];
        mappings += t->mappings_tried;
        if (i == 0)
            status = s;
        if (s != CDSR_TRANSFER_OK)
            continue;
        /* A turned base can match as well as the right one while putting the
         * region where the taught one's content is not: the content check
         * (run_variant) discounts its score (orient_content_weight). */
        double val = t->score * exp(-opt->orient_content_weight * t->content);
        if (!have || val > best_val) {
            if (t != r)
                *r = *t;
            have = true;
            best_val = val;
            status = CDSR_TRANSFER_OK;
        }
    }
    if (p->early < 0)
        r->mappings_tried = mappings;
    /* The choice rule reads the trial's status: a failed base is never
     * a candidate (result_init's OK is only a starting value). */
    r->status = status;
    plan_free(p);
    return status;
}

/* The plans' variants, shared by the threads: each claims the next, the
 * plans taken in order[] (most relevant first, so that a budget spends
 * itself on the likeliest bases). A base's first variant is not started
 * once the budget has run out (after the first base); a started plan is
 * marked. */
typedef struct {
    plan_t *plans;
    const int *order;
    int nplans;
    const cdsr_case_t *target;
    const cdsr_sme_case_t *starget;
    const cdsr_transfer_options_t *opt;
    int64_t t0;
    int p, slot;
    bool stopped;
    pthread_mutex_t lock;
} queue_t;

static bool claim(queue_t *q, int *pi, int *slot)
{
    bool got = false;
    pthread_mutex_lock(&q->lock);
    while (!got && !q->stopped && q->p < q->nplans) {
        plan_t *pl = &q->plans[q->order[q->p]];
        if (q->slot == 0 && !pl->started) {
            if (q->opt->budget_us > 0 && q->p > 0 && now_us() - q->t0 >= q->opt->budget_us) {
                q->stopped = true;
                break;
            }
            pl->started = true;
        }
        if (q->slot < pl->ntry) {
            *pi = q->order[q->p];
            *slot = q->slot++;
            got = true;
        }
        if (q->slot >= pl->ntry) {
            q->p++;
            q->slot = 0;
        }
    }
    pthread_mutex_unlock(&q->lock);
    return got;
}

static void *queue_worker(void *arg)
{
    queue_t *q = arg;
    int p, i;
    while (claim(q, &p, &i))
        run_variant(&q->plans[p], i, q->target, q->starget, q->opt);
    return NULL;
}

#define TRANSFER_THREADS 2

/* Runs the plans' variants on TRANSFER_THREADS threads (fewer when one
 * cannot start), the plans in order[] (a permutation of 0..nplans-1);
 * each started one is marked started. *timed_out when the budget stopped
 * the rest. */
static void run_plans(plan_t *plans, const int *order, int nplans, const cdsr_case_t *target,
                      const cdsr_sme_case_t *starget, const cdsr_transfer_options_t *opt, int64_t t0, bool *timed_out)
{
    queue_t q = {.plans = plans, .order = order, .nplans = nplans, .target = target,
                 .starget = starget, .opt = opt, .t0 = t0};
    int ntasks = 0;
    for (int i = 0; i < nplans; i++)
        ntasks += plans[i].ntry;
    pthread_mutex_init(&q.lock, NULL);
    pthread_t th[TRANSFER_THREADS - 1];
    int nth = 0;
    for (int k = 0; k < TRANSFER_THREADS - 1 && k + 1 < ntasks; k++)
        if (pthread_create(&th[nth], NULL, queue_worker, &q) == 0)
            nth++;
    queue_worker(&q);
    for (int k = 0; k < nth; k++)
        pthread_join(th[k], NULL);
    pthread_mutex_destroy(&q.lock);
    *timed_out = q.stopped;
}

/* A base (plan_base, plan_finish): its variants on two threads. tprof: the
 * target's profile (NULL without orientations). */
static int from_base(const cdsr_library_entry_t *base, const cdsr_library_region_t *region,
                     const cdsr_case_t *target, const cdsr_orient_profile_t *tprof, const cdsr_sme_case_t *starget,
                     cdsr_transfer_cache_t *cache, long generation, const cdsr_transfer_options_t *opt,
                     cdsr_transfer_result_t *r)
{
    plan_t p;
    /* Room for every variant's case, so none fetched is dropped by a full
     * cache before it is used. */
    cdsr_transfer_cache_reserve(cache, generation, CDSR_ORIENT_NVARIANTS);
    plan_base(&p, base, region, tprof, cache, generation, opt, r);
    cdsr_transfer_options_t o = *opt;
    o.budget_us = 0;
    bool timed_out;
    const int only[1] = {0};
    run_plans(&p, only, 1, target, starget, &o, 0, &timed_out);
    return plan_finish(&p, opt, r);
}

/* Every field a transfer reads or reports, without clearing the large
 * arrays (polygon, segments): their counts say what is valid. */
static void result_init(cdsr_transfer_result_t *r, const char *type)
{
    r->status = CDSR_TRANSFER_OK;
    r->message[0] = '\0';
    snprintf(r->region_type, sizeof r->region_type, "%s", type ? type : "");
    r->polygon.n = 0;
    r->base_room[0] = '\0';
    r->mapping_rank = -1;
    r->score = r->sme_score = 0;
    r->ncorrespondences = r->ninferences = 0;
    r->simple_how = CDSR_SIMPLE_ALREADY;
    r->clipped = false;
    r->pieces = 0;
    r->nsegments = 0;
    r->orientation = 0;
    r->bases_tried = r->mappings_tried = 0;
    r->elapsed_us = 0;
    r->content = 0;
    r->nascended = r->ncarried = 0;
    r->how[0] = '\0';
}

/* Whether a library entry is a base this query may use. */
static const cdsr_library_region_t *candidate(const cdsr_library_entry_t *e, const char *type, const char *named,
                                              const cdsr_transfer_options_t *opt)
{
    if ((named && strcmp(e->name, named) != 0) || (opt->exclude_base && cdsr_library_same_room(e->name, opt->exclude_base)))
        return NULL;
    return cdsr_library_entry_region(e, type);
}

int cdsr_transfer_from_base(const cdsr_library_entry_t *base, const cdsr_library_region_t *region,
                            const cdsr_case_t *target, const cdsr_transfer_options_t *opt,
                            cdsr_transfer_result_t *out)
{
    int64_t t0 = now_us();
    cdsr_transfer_options_t def;
    if (!opt) {
        cdsr_transfer_options_default(&def);
        opt = &def;
    }
    result_init(out, region->type);
    if (!target) {
        out->status = CDSR_TRANSFER_NO_TARGET_CASE;
        snprintf(out->message, sizeof out->message, "no target case");
        return out->status;
    }
    char err[CDSR_SME_ERROR_MAX] = "";
    cdsr_sme_case_t *st = NULL;
    if (cdsr_transfer_make_target(target, region->type, opt->kinds, &st, err) != 0) {
        out->status = CDSR_TRANSFER_BAD_REQUEST;
        snprintf(out->message, sizeof out->message, "the target case is malformed: %s", err);
        return out->status;
    }
    out->bases_tried = 1;
    cdsr_orient_profile_t *tprof = opt->orientations ? cdsr_orient_profile_new(target) : NULL;
    out->status = from_base(base, region, target, tprof, st, NULL, 0, opt, out);
    cdsr_orient_profile_free(tprof);
    cdsr_sme_case_free(st);
    out->elapsed_us = now_us() - t0;
    return out->status;
}

/* A base's trial (status s) into the query's totals: mappings tried,
 * internal errors, whether any succeeded, and its notes appended to
 * failures (n bytes). */
static void tally(const cdsr_transfer_result_t *trial, int s, int *mappings, int *internal, bool *have,
                  char *failures, size_t n)
{
    *mappings += trial->mappings_tried;
    size_t fl = strlen(failures);
    snprintf(failures + fl, n - fl, "%s", trial->message);
    *internal += s == CDSR_TRANSFER_INTERNAL_ERROR;
    *have |= s == CDSR_TRANSFER_OK;
}

/* The bases a query may use (for its message). */
static int ncandidates(const cdsr_library_t *lib, const char *type, const char *only, const cdsr_transfer_options_t *opt)
{
    int n = 0;
    for (int i = 0; i < lib->nentries; i++)
        n += candidate(lib->entries[i], type, only, opt) != NULL;
    return n;
}

typedef struct {
    const char *type, *only;
    const cdsr_transfer_options_t *opt;
} select_t;

static bool is_candidate(const cdsr_library_entry_t *e, void *user)
{
    const select_t *s = user;
    return candidate(e, s->type, s->only, s->opt) != NULL;
}

static int by_int(const void *a, const void *b) { return (*(const int *)a > *(const int *)b) - (*(const int *)a < *(const int *)b); }

/* The candidate bases SME matches, as indices into lib->entries in library
 * order (sel has room for every entry): all of them, or with
 * opt->retrieve_k > 0 and more candidates than that, the retrieve_k MAC
 * ranks first (retrieve.h; the cache keeps the library's vectors). Returns
 * how many, or -1 out of memory. */
static int select_bases(const cdsr_library_t *lib, const cdsr_case_t *target, const char *type, const char *only,
                        const cdsr_transfer_options_t *opt, int *sel)
{
    select_t s = {type, only, opt};
    int n = 0;
    for (int i = 0; i < lib->nentries; i++)
        if (is_candidate(lib->entries[i], &s))
            sel[n++] = i;
    if (opt->retrieve_k <= 0 || n <= opt->retrieve_k)
        return n;
    cdsr_retrieve_index_t *own = opt->cache ? NULL : cdsr_retrieve_index_new();
    cdsr_retrieve_index_t *x = own ? own : cdsr_transfer_cache_index(opt->cache);
    cdsr_retrieve_vec_t *tv = x ? cdsr_retrieve_vec_new(target) : NULL;
    cdsr_retrieve_hit_t *hits = tv ? malloc((size_t)opt->retrieve_k * sizeof *hits) : NULL;
    int got = hits ? cdsr_retrieve_rank(x, lib, tv, is_candidate, &s, hits, opt->retrieve_k) : -1;
    if (got >= 0) {
        n = got < opt->retrieve_k ? got : opt->retrieve_k;
        for (int i = 0; i < n; i++)
            sel[i] = hits[i].entry;
        qsort(sel, (size_t)n, sizeof *sel, by_int);
    }
    free(hits);
    cdsr_retrieve_vec_free(tv);
    cdsr_retrieve_index_free(own);
    return got >= 0 ? n : -1;
}

int cdsr_transfer_find(const cdsr_library_t *lib, const cdsr_case_t *target, const char *type, const char *base_room,
                       const cdsr_transfer_options_t *opt, cdsr_transfer_result_t *out)
{
    int64_t t0 = now_us();
    cdsr_transfer_options_t def;
    if (!opt) {
        cdsr_transfer_options_default(&def);
        opt = &def;
    }
    result_init(out, type);
    bool named = base_room && base_room[0];
    if (!type || !cdsr_fact_name_ok(type) || (named && !cdsr_fact_name_ok(base_room)) || opt->max_mappings < 1 ||
        opt->max_mappings > CDSR_SME_MAX_MAPPINGS) {
        out->status = CDSR_TRANSFER_BAD_REQUEST;
        snprintf(out->message, sizeof out->message,
                 "bad request: a region type and base room are names ([A-Za-z0-9_.-], 1..63 characters); "
                 "max mappings 1..%d",
                 CDSR_SME_MAX_MAPPINGS);
        return out->status;
    }
    if (!target) {
        out->status = CDSR_TRANSFER_NO_TARGET_CASE;
        snprintf(out->message, sizeof out->message, "no target case: no QSR_CASE received yet and none given");
        return out->status;
    }
    if (lib->nentries == 0) {
        out->status = CDSR_TRANSFER_NO_TAUGHT_ROOM;
        snprintf(out->message, sizeof out->message, "the library (%.900s) has no taught rooms", lib->dir);
        return out->status;
    }
    int ncand = 0;
    for (int i = 0; i < lib->nentries; i++)
        if (cdsr_library_entry_region(lib->entries[i], type))
            ncand++;
    if (ncand == 0) {
        out->status = CDSR_TRANSFER_UNKNOWN_REGION_TYPE;
        snprintf(out->message, sizeof out->message, "no taught room has a %s; known types:", type);
        const char *types[64];
        int nt = cdsr_library_types(lib, types, 64);
        for (int i = 0; i < nt && i < 64; i++)
            note(out, " %s", types[i]);
        return out->status;
    }
    if (named) {
        const cdsr_library_entry_t *e = cdsr_library_find(lib, base_room);
        if (!e || !cdsr_library_entry_region(e, type)) {
            out->status = CDSR_TRANSFER_NO_TAUGHT_ROOM;
            snprintf(out->message, sizeof out->message, "%s %s", base_room,
                     e ? "has no taught region of that type" : "is not in the library");
            return out->status;
        }
    }
    /* The same question about the same room: the answer it had. */
    if (cdsr_transfer_cached_result(opt->cache, lib->generation, opt->target_key, type, named ? base_room : "", opt,
                                    out)) {
        note(out, "; answered from the cache");
        out->elapsed_us = now_us() - t0;
        return out->status;
    }
    char err[CDSR_SME_ERROR_MAX] = "";
    const cdsr_sme_case_t *st = NULL;
    bool st_owned = false;
    if (cdsr_transfer_target_case(opt->cache, opt->target_key, target, type, opt->kinds, &st, &st_owned, err) != 0) {
        out->status = CDSR_TRANSFER_BAD_REQUEST;
        snprintf(out->message, sizeof out->message, "the target case is malformed: %s", err);
        return out->status;
    }
    const char *only = named ? base_room : NULL;
    /* The bases SME will match, in library order: every candidate, or
     * MAC's retrieve_k most similar (select_bases). */
    int *sel = malloc((size_t)lib->nentries * sizeof *sel);
    int nsel = sel ? select_bases(lib, target, type, only, opt, sel) : -1;
    /* Every selected base's result is kept (each is ~25 KB) for the choice
     * rule, which may look at all of them (cdsr_transfer_choose). */
    int cap = nsel > 0 ? nsel : 1;
    cdsr_transfer_result_t *buf = nsel >= 0 ? malloc((size_t)cap * sizeof *buf) : NULL;
    const cdsr_transfer_result_t **all = buf ? calloc((size_t)cap, sizeof *all) : NULL;
    if (!all) {
        free(buf);
        free(sel);
        if (st_owned)
            cdsr_sme_case_free((cdsr_sme_case_t *)st);
        out->status = CDSR_TRANSFER_INTERNAL_ERROR;
        snprintf(out->message, sizeof out->message, "out of memory");
        return out->status;
    }
    /* Out of memory for the profile: the bases as taught only. */
    cdsr_orient_profile_t *tprof = opt->orientations ? cdsr_orient_profile_new(target) : NULL;
    bool have = false, timed_out = false;
    int internal = 0;
    char failures[CDSR_TRANSFER_MESSAGE_MAX] = "";
    int tried = 0, mappings = 0;
    /* Every base's variants at once on two threads (run_plans), the bases
     * then taken in library order as one at a time would be; the first
     * success stops the one-at-a-time loop below, so it keeps it. */
    plan_t *plans = opt->choice != CDSR_TRANSFER_CHOOSE_FIRST &&
                            cdsr_transfer_cache_reserve(opt->cache, lib->generation, cap * CDSR_ORIENT_NVARIANTS)
                        ? malloc((size_t)cap * sizeof *plans)
                        : NULL;
    int *plan_order = plans ? malloc((size_t)cap * sizeof *plan_order) : NULL;
    if (!plan_order) {
        free(plans);
        plans = NULL;
    }
    bool planned = plans != NULL;
    if (planned) {
        int np = 0;
        for (int i = 0; i < nsel && np < cap; i++) {
            const cdsr_library_entry_t *e = lib->entries[sel[i]];
            const cdsr_library_region_t *region = candidate(e, type, only, opt);
            result_init(&buf[np], type);
            plan_base(&plans[np], e, region, tprof, opt->cache, lib->generation, opt, &buf[np]);
            np++;
        }
        /* Tried most relevant first (a stable insertion sort), compared
         * in library order. */
        for (int k = 0; k < np; k++) {
            int j = k;
            for (; j > 0 && plans[plan_order[j - 1]].relevance < plans[k].relevance; j--)
                plan_order[j] = plan_order[j - 1];
            plan_order[j] = k;
        }
        run_plans(plans, plan_order, np, target, st, opt, t0, &timed_out);
        for (int k = 0; k < np; k++) {
            if (!plans[k].started) {
                plan_free(&plans[k]);
                continue;
            }
            /* buf[k] is where plan_base put the base's variant 0. */
            cdsr_transfer_result_t *trial = &buf[k];
            int s = plan_finish(&plans[k], opt, trial);
            all[tried++] = trial;
            tally(trial, s, &mappings, &internal, &have, failures, sizeof failures);
        }
        free(plans);
        free(plan_order);
    }
    for (int i = 0; !planned && i < nsel && tried < cap; i++) {
        const cdsr_library_entry_t *e = lib->entries[sel[i]];
        const cdsr_library_region_t *region = candidate(e, type, only, opt);
        if (opt->budget_us > 0 && now_us() - t0 >= opt->budget_us && tried > 0) {
            timed_out = true;
            break;
        }
        cdsr_transfer_result_t *trial = &buf[tried];
        result_init(trial, type);
        int s = from_base(e, region, target, tprof, st, opt->cache, lib->generation, opt, trial);
        all[tried++] = trial;
        tally(trial, s, &mappings, &internal, &have, failures, sizeof failures);
        if (have && opt->choice == CDSR_TRANSFER_CHOOSE_FIRST)
            break;
    }
    double agreement[CDSR_TRANSFER_CHOOSE_MAX];
    int pick = have ? cdsr_transfer_choose(all, tried, opt, tried <= CDSR_TRANSFER_CHOOSE_MAX ? agreement : NULL) : -1;
    const cdsr_transfer_result_t *best = pick >= 0 ? all[pick] : NULL;
    cdsr_orient_profile_free(tprof);
    if (st_owned)
        cdsr_sme_case_free((cdsr_sme_case_t *)st);
    if (have) {
        *out = *best;
        out->message[0] = '\0';
        note(out, "from %s, mapping %d of its best (score %.4g)", best->base_room, best->mapping_rank, best->score);
        if (best->orientation != 0)
            note(out, ", the base turned %s", cdsr_orient_variant_name(best->orientation));
        if (best->simple_how == CDSR_SIMPLE_UNTANGLED)
            note(out, ", crossing segments uncrossed");
        else if (best->simple_how == CDSR_SIMPLE_HULL)
            note(out, ", the convex hull of its crossing segments");
        if (best->pieces > 1)
            note(out, ", the largest of the %d pieces the room cuts it into", best->pieces);
        if (best->how[0])
            note(out, "; %s", best->how);
        if (tried > 1 && opt->choice == CDSR_TRANSFER_CHOOSE_CONSENSUS && tried <= CDSR_TRANSFER_CHOOSE_MAX &&
            agreement[pick] > 0)
            note(out, "; %d bases tried, chosen by agreement with the others (mean overlap %.2f)", tried,
                 agreement[pick]);
        else if (tried > 1)
            note(out, "; %d bases tried, chosen by %s", tried,
                 opt->choice == CDSR_TRANSFER_CHOOSE_FIRST ? "first success" : "best structural score");
        int nc = ncandidates(lib, type, only, opt);
        if (nsel < nc)
            note(out, "; the %d of %d candidate bases most like the room (MAC/FAC)", nsel, nc);
        if (timed_out)
            note(out, "; TIMED OUT: the %lld ms budget cut the search after %d of %d bases, so this is the "
                      "best of those tried, not the search's answer (raise --budget-ms)",
                 (long long)(opt->budget_us / 1000), tried, ncandidates(lib, type, only, opt));
        if (failures[0])
            note(out, "; fallbacks: %s", failures);
        /* A cut search's answer depends on the machine's speed: its status
         * says so, and it keeps the polygon of the bases it tried. */
        out->status = timed_out ? CDSR_TRANSFER_TIMED_OUT : CDSR_TRANSFER_OK;
    } else if (tried == 0) {
        out->status = CDSR_TRANSFER_NO_TAUGHT_ROOM;
        snprintf(out->message, sizeof out->message, "the only rooms with a %.64s are excluded as bases (%.64s)", type,
                 opt->exclude_base ? opt->exclude_base : "");
    } else {
        out->status = timed_out ? CDSR_TRANSFER_TIMED_OUT
                      : internal == tried ? CDSR_TRANSFER_INTERNAL_ERROR
                                 : CDSR_TRANSFER_NO_MAPPING;
        snprintf(out->message, sizeof out->message, "%s%s",
                 timed_out                 ? "time budget reached before a base succeeded: "
                 : out->status == CDSR_TRANSFER_INTERNAL_ERROR ? "SME refused every base: "
                                           : "no mapping covered the anchors: ",
                 failures);
    }
    free(buf);
    free(all);
    free(sel);
    out->bases_tried = tried;
    out->mappings_tried = mappings;
    out->elapsed_us = now_us() - t0;
    /* A timed-out answer depends on the machine's load, not the question. */
    if (!timed_out && out->status != CDSR_TRANSFER_INTERNAL_ERROR)
        cdsr_transfer_keep_result(opt->cache, lib->generation, opt->target_key, type, named ? base_room : "", opt,
                                  out);
    return out->status;
}
