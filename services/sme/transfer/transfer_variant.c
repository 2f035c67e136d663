#include "transfer_internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "anchor_derived.h"
#include "fact.h"
#include "orient.h"
#include "services/sme/engine/sme.h"
#include "transfer_cache.h"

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
            if (!have[s] && strcmp(region->seg[s].from, bp.args[1]) == 0 && strcmp(region->seg[s].to, bp.args[2]) == 0)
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
            /* SME infers a fact only when something in it is mapped: say
             * which anchor entity the mapping left out */
            const char *unmapped = NULL;
            char fn[CDSR_FACT_ARG_MAX], ent[2][CDSR_FACT_ARG_MAX];
            for (int k = 0; k < 2 && !unmapped; k++)
                if (cdsr_fact_anchor(k ? region->seg[s].to : region->seg[s].from, fn, ent[k], sizeof fn) == 0 &&
                    !cdsr_sme_mapping_target_of(m, ent[k]))
                    unmapped = ent[k];
            snprintf(why, whylen, "no candidate inference for segment %s %s", region->seg[s].from, region->seg[s].to);
            size_t len = strlen(why);
            if (unmapped && len + 1 < whylen)
                snprintf(why + len, whylen - len, " (anchor entity %.64s unmapped)", unmapped);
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

/* The anchor entities of the nregions regions, each once. */
static int anchor_entities(const cdsr_library_region_t *regions, int nregions, char names[][CDSR_FACT_ARG_MAX],
                           int max)
{
    int n = 0;
    for (int r = 0; r < nregions; r++)
        for (int s = 0; s < regions[r].nsegments; s++)
            for (int k = 0; k < 2; k++) {
                char fn[CDSR_FACT_ARG_MAX], ent[CDSR_FACT_ARG_MAX];
                if (cdsr_fact_anchor(k ? regions[r].seg[s].to : regions[r].seg[s].from, fn, ent, sizeof fn) != 0)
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

static bool is_isa(const cdsr_case_fact_t *f) { return strncmp(f->text, "(isa ", 5) == 0; }

static int isa_facts(const cdsr_case_t *c, isa_t **out, int *n)
{
    /* room for the isa facts alone: an entry is two names, 1.6 MB at a
     * large classroom's peak when made for every fact of both cases on
     * both matching threads */
    int nisa = 0;
    for (int i = 0; i < c->nfacts; i++)
        nisa += is_isa(&c->facts[i]);
    *n = 0;
    *out = malloc(((size_t)nisa + 1) * sizeof **out);
    if (!*out)
        return -1;
    for (int i = 0; i < c->nfacts; i++) {
        if (!is_isa(&c->facts[i]))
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

/* Whether isa fact m of the table is its entity's first: a base entity
 * with several types is guarded by its first. */
static bool first_type_of(const isa_t *tab, int m)
{
    for (int k = 0; k < m; k++)
        if (strcmp(tab[k].e, tab[m].e) == 0)
            return false;
    return true;
}

/* The type guard as SME's entity sorts (sme.h): the rule of
 * type_exclusions below without a list of every excluded pair (thousands
 * between two classrooms; looking them up was a tenth of a room's first
 * query). A bit for each type the target has, and one (the top) for "may
 * map to an untyped entity". A target entity has the bits of all its
 * types (so one of several types may stand in by any of them, not only
 * its first); a typed base entity its first type's bit, the untyped bit
 * and, when it is an anchor whose type the target lacks, the bits of the
 * target's types of the same kind. Returns 0 with the two lists (into the
 * isa tables), 1 when the target has more types than bits (the caller
 * then excludes pairs), -1 out of memory. */
#define SORT_UNTYPED ((uint64_t)1 << 63)
static int type_sorts(const cdsr_case_t *base, const cdsr_case_t *target, const cdsr_world_types_t *kinds,
                      char (*anchor)[CDSR_FACT_ARG_MAX], int nanchor, isa_t **bi, isa_t **ti,
                      cdsr_sme_sorts_t **bs, int *nbs, cdsr_sme_sorts_t **ts, int *nts)
{
    int nb = 0, nt = 0;
    *bs = *ts = NULL;
    *nbs = *nts = 0;
    if (isa_facts(base, bi, &nb) != 0 || isa_facts(target, ti, &nt) != 0)
        return -1;
    const char *types[63];
    int ntypes = 0;
    *bs = malloc(((size_t)nb + 1) * sizeof **bs);
    *ts = malloc(((size_t)nt + 1) * sizeof **ts);
    if (!*bs || !*ts)
        return -1;
    /* the target's entities, each once, with the bits of all its types */
    for (int j = 0; j < nt; j++) {
        int k = 0;
        while (k < ntypes && strcmp(types[k], (*ti)[j].t) != 0)
            k++;
        if (k == ntypes) {
            if (ntypes == 63)
                return 1;
            types[ntypes++] = (*ti)[j].t;
        }
        int e = 0;
        while (e < *nts && strcmp((*ts)[e].entity, (*ti)[j].e) != 0)
            e++;
        if (e == *nts)
            (*ts)[(*nts)++] = (cdsr_sme_sorts_t){(*ti)[j].e, 0};
        (*ts)[e].sorts |= (uint64_t)1 << k;
    }
    for (int m = 0; m < nb; m++) {
        if (!first_type_of(*bi, m))
            continue;
        const char *type = (*bi)[m].t;
        uint64_t sorts = SORT_UNTYPED;
        bool lacked = true;
        for (int k = 0; k < ntypes; k++)
            if (strcmp(types[k], type) == 0) {
                sorts |= (uint64_t)1 << k;
                lacked = false;
            }
        /* Another type of the same kind may stand in (kind_cost) for an
         * anchor entity whose own type the target lacks: a substitute is
         * for what is missing, not a rival to what is there. */
        bool is_anchor = false;
        for (int a = 0; a < nanchor && kinds && lacked && !is_anchor; a++)
            is_anchor = strcmp(anchor[a], (*bi)[m].e) == 0;
        for (int k = 0; k < ntypes && is_anchor; k++)
            if (cdsr_transfer_same_kind(kinds, type, types[k]))
                sorts |= (uint64_t)1 << k;
        (*bs)[(*nbs)++] = (cdsr_sme_sorts_t){(*bi)[m].e, sorts};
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
        if (!first_type_of(*bi, m))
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
                         int base_other_facts, int target_kind_facts)
{
    /* The rooms' own facts: the kind facts say what may stand in and the
     * base's region facts what was taught there; neither is more of the
     * room (counted, kind facts would pull every base's divisor towards
     * the target's, and a base taught more regions would score lower). */
    double nb = cdsr_sme_case_nfacts(base) - base_other_facts, nt = cdsr_sme_case_nfacts(target) - target_kind_facts;
    switch (norm) {
    case CDSR_TRANSFER_NORM_SQRT_FACTS: return nb > 0 && nt > 0 ? score / sqrt(nb * nt) : score;
    case CDSR_TRANSFER_NORM_BASE_FACTS: return nb > 0 ? score / nb : score;
    case CDSR_TRANSFER_NORM_TARGET_FACTS: return nt > 0 ? score / nt : score;
    case CDSR_TRANSFER_NORM_MAX_FACTS: return nb > 0 && nt > 0 ? score / fmax(nb, nt) : score;
    default: return score;
    }
}

void cdsr_transfer_variant_case_fetch(cdsr_transfer_cache_t *cache, long generation,
                                      const cdsr_library_entry_t *base, int variant,
                                      const cdsr_transfer_options_t *opt, cdsr_transfer_variant_case_t *b)
{
    b->err[0] = '\0';
    b->rc = 0;
    b->owned = false;
    b->made = NULL;
    b->c = cdsr_transfer_cached_base(cache, generation, base, variant); /* else the run makes it */
    b->match = cdsr_transfer_cached_match(cache, generation, opt->target_key, base->name, variant, opt);
}

/* A variant's working storage, ~26 KB: on the heap, not on a matching
 * thread's stack. */
typedef struct {
    const cdsr_library_region_t *taught;
    cdsr_library_region_buf_t turned; /* the taught region as the variant names it: turned.r */
    char names[2 * CDSR_TRANSFER_MAX_SEGMENTS][CDSR_FACT_ARG_MAX];
    cdsr_transfer_segment_t segs[CDSR_TRANSFER_MAX_SEGMENTS];
} variant_work_t;

static int match_variant(const cdsr_library_entry_t *base, int variant, const cdsr_case_t *target,
                         const cdsr_sme_case_t *starget, cdsr_transfer_variant_case_t *bc,
                         const cdsr_transfer_options_t *opt, variant_work_t *w, cdsr_transfer_result_t *r);

/* Reads only its arguments and writes only r and bc (its own variant's):
 * safe on a thread of its own. */
int cdsr_transfer_variant_run(const cdsr_library_entry_t *base, const cdsr_library_region_t *taught, int variant,
                              const cdsr_case_t *target, const cdsr_sme_case_t *starget,
                              cdsr_transfer_variant_case_t *bc, const cdsr_transfer_options_t *opt,
                              cdsr_transfer_result_t *r)
{
    variant_work_t *w = malloc(sizeof *w);
    if (!w) {
        cdsr_transfer_note(r, "base %s: out of memory; ", base->name);
        return CDSR_TRANSFER_INTERNAL_ERROR;
    }
    int status = CDSR_TRANSFER_INTERNAL_ERROR;
    w->taught = taught;
    if (!bc->c) {
        cdsr_sme_case_t *made = NULL;
        bc->rc = cdsr_transfer_make_base(base, variant, opt->kinds, &made, bc->err);
        bc->c = made;
        bc->owned = made != NULL;
    }
    if (cdsr_orient_region(variant, taught, cdsr_library_region_buf_init(&w->turned)) != 0)
        cdsr_transfer_note(r, "base %s: an anchor expression is too long to turn; ", base->name);
    else if (bc->rc != 0)
        cdsr_transfer_note(r, "base %s: SME refused the case: %s; ", base->name, bc->err);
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
    r->drawn = cdsr_library_region_drawn(region);
    r->sme_score = cdsr_sme_mapping_score(m);
    int region_facts = 0; /* each region's regionType and boundarySegment facts */
    for (int k = 0; k < base->nregions; k++)
        region_facts += 1 + base->regions[k].nsegments;
    int base_kinds = cdsr_transfer_count_kind_facts(opt->kinds, base->regions, base->nregions, base->room);
    /* counted once per room asked about: each answer scored re-read its isa facts */
    int target_kinds = cdsr_transfer_target_kind_facts(opt->cache, opt->target_key, target, opt->kinds);
    r->score = normalised(opt->score_norm, r->sme_score, sbase, starget, (base_kinds > 0 ? base_kinds : 0) + region_facts,
                          target_kinds > 0 ? target_kinds : 0);
    r->ncorrespondences = cdsr_sme_mapping_nmapped(m);
    r->ninferences = cdsr_sme_mapping_ninferences(m);
    r->nsegments = region->nsegments;
    r->orientation = variant;
    memcpy(r->segments, segs, (size_t)region->nsegments * sizeof segs[0]);
    r->nascended = 0;
    r->how[0] = '\0';
    char (*names)[CDSR_FACT_ARG_MAX] = w->names;
    int n = anchor_entities(region, 1, names, 2 * CDSR_TRANSFER_MAX_SEGMENTS);
    for (int i = 0; i < n && opt->kinds; i++) {
        const char *te = cdsr_sme_mapping_target_of(m, names[i]);
        char bt[CDSR_FACT_ARG_MAX], tt[CDSR_FACT_ARG_MAX];
        if (!te || cdsr_transfer_case_type(base->room, names[i], bt, sizeof bt) != 0 ||
            cdsr_transfer_case_type(target, te, tt, sizeof tt) != 0 || !cdsr_transfer_same_kind(opt->kinds, bt, tt))
            continue;
        r->nascended++;
        r->score *= opt->kind_cost;
        cdsr_transfer_note_how(r, "%s%s (%s) stands in for %s (%s), both %s, confidence x %.2g", r->how[0] ? "; " : "",
                               te, tt, names[i], bt, cdsr_world_types_kind(opt->kinds, bt), opt->kind_cost);
    }
}

/* No mapping places the region's anchors: res's best mapping, its unmapped
 * anchor points carried through the mapped objects around them
 * (transfer_fallback.c), at fallback_cost. */
static int fall_back(const cdsr_library_entry_t *base, int variant, const cdsr_sme_result_t *res,
                     const cdsr_sme_case_t *sbase, const cdsr_sme_case_t *starget, const cdsr_case_t *target,
                     const cdsr_transfer_options_t *opt, variant_work_t *w, cdsr_transfer_result_t *r)
{
    if (cdsr_sme_result_nmappings(res) == 0) {
        cdsr_transfer_note(r, "base %s: no fallback mapping; ", base->name);
        return CDSR_TRANSFER_NO_MAPPING;
    }
    const cdsr_sme_mapping_t *m = cdsr_sme_result_mapping(res, 0);
    int carried = 0, fitted = 0, reanchored = 0, status = CDSR_TRANSFER_NO_MAPPING;
    char why[512] = "";
    r->mappings_tried++;
    if (cdsr_transfer_fallback_segments(m, &w->turned.r, w->taught, base->room, target, variant, w->segs, &carried,
                                        &fitted, &reanchored, why, sizeof why) == 0 &&
        polygon_of(w->segs, w->turned.r.nsegments, target, r, why, sizeof why) == 0) {
        accept(base, variant, m, 0, &w->turned.r, sbase, starget, target, opt, w->segs, w, r);
        r->ncarried = carried;
        r->score *= opt->fallback_cost;
        cdsr_transfer_note_how(r,
                               "%sFALLBACK: %d anchor point%s no mapping places carried through the mapped objects "
                               "around them (%d by a similarity fitted to the %d nearest, %d re-anchored on the "
                               "nearest one), confidence x %.2g",
                               r->how[0] ? "; " : "", carried, carried == 1 ? "" : "s", carried - reanchored, fitted,
                               reanchored, opt->fallback_cost);
        status = CDSR_TRANSFER_OK;
    } else {
        cdsr_transfer_note(r, "base %s fallback: %s; ", base->name, why);
    }
    return status;
}

/* SME on the base's case and the room's, each entity mapped only to one of
 * its own type (the type guard), the anchor entities of the nregions
 * regions tried (try_map: seeds and fills, without rejecting a mapping
 * that leaves one out) or, with require, required (must_map: the paper's
 * pragmatic constraint), and only the boundarySegment inferences the
 * regions are read from made. 0, or an SME status with err. */
static int match_anchored(const cdsr_library_entry_t *base, const cdsr_case_t *target, const cdsr_sme_case_t *sbase,
                          const cdsr_sme_case_t *starget, const cdsr_transfer_options_t *opt,
                          const cdsr_library_region_t *regions, int nregions, bool require, cdsr_sme_result_t **out,
                          char *err)
{
    int max = 2 * CDSR_TRANSFER_MAX_SEGMENTS * (nregions > 0 ? nregions : 1);
    char(*names)[CDSR_FACT_ARG_MAX] = malloc((size_t)max * sizeof *names);
    const char **anchors = malloc((size_t)max * sizeof *anchors);
    isa_t *bi = NULL, *ti = NULL;
    cdsr_sme_pair_t *excl = NULL;
    cdsr_sme_sorts_t *bs = NULL, *ts = NULL;
    int nexcl = 0, nbs = 0, nts = 0, rc = CDSR_SME_ENOMEM, guard = 0;
    int n = names && anchors ? anchor_entities(regions, nregions, names, max) : 0;
    if (names && anchors && opt->type_guard) {
        guard = type_sorts(base->room, target, opt->kinds, names, n, &bi, &ti, &bs, &nbs, &ts, &nts);
        if (guard == 1) { /* more types than bits */
            free(bi);
            free(ti);
            free(bs);
            free(ts);
            bi = ti = NULL;
            bs = ts = NULL;
            nbs = nts = 0;
            guard = type_exclusions(base->room, target, opt->kinds, names, n, &bi, &ti, &excl, &nexcl);
        }
    }
    if (!names || !anchors || guard != 0) {
        snprintf(err, CDSR_SME_ERROR_MAX, "out of memory");
    } else {
        for (int i = 0; i < n; i++)
            anchors[i] = names[i];
        cdsr_sme_options_t so;
        cdsr_sme_options_default(&so);
        /* One match with every mapping asked for: asking for one first and
         * the rest on failure is twice as fast, but SME's first greedy
         * mapping is not always its best-scoring one (the truth-map
         * evaluation's chosen-base precision fell from .51 to .47). */
        so.max_mappings = opt->max_mappings;
        so.use_strengths = opt->use_strengths;
        if (require) {
            so.must_map = anchors;
            so.nmust_map = n;
        } else {
            so.try_map = anchors;
            so.ntry_map = n;
        }
        so.excluded = excl;
        so.nexcluded = nexcl;
        so.base_sorts = bs;
        so.nbase_sorts = nbs;
        so.target_sorts = ts;
        so.ntarget_sorts = nts;
        so.infer_only = "boundarySegment";
        so.entities_only = true; /* the anchors' entities are all a transfer reads */
        rc = cdsr_sme_match(sbase, starget, &so, out, err);
    }
    free(excl);
    free(bs);
    free(ts);
    free(bi);
    free(ti);
    free(anchors);
    free(names);
    return rc;
}

/* The first of res's mappings (best first) that places every anchor of
 * the region, into r: true, else false with each mapping's failure noted. */
static bool place(const cdsr_library_entry_t *base, int variant, const cdsr_sme_result_t *res,
                  const cdsr_sme_case_t *sbase, const cdsr_sme_case_t *starget, const cdsr_case_t *target,
                  const cdsr_transfer_options_t *opt, variant_work_t *w, cdsr_transfer_result_t *r)
{
    const cdsr_library_region_t *region = &w->turned.r;
    for (int i = 0; i < cdsr_sme_result_nmappings(res); i++) {
        const cdsr_sme_mapping_t *m = cdsr_sme_result_mapping(res, i);
        char why[512] = "";
        r->mappings_tried++;
        if (segments_of_mapping(m, region, target, w->segs, why, sizeof why) == 0 &&
            polygon_of(w->segs, region->nsegments, target, r, why, sizeof why) == 0) {
            accept(base, variant, m, i, region, sbase, starget, target, opt, w->segs, w, r);
            return true;
        }
        cdsr_transfer_note(r, "base %s mapping %d: %s; ", base->name, i, why);
    }
    return false;
}

/* Whether the type guard leaves each anchor entity of the region a target
 * entity to map to: one of its own type, or (with kinds) of its kind. A
 * match that requires the anchors cannot succeed otherwise. */
static bool anchors_placeable(const cdsr_library_entry_t *base, const cdsr_case_t *target,
                              const cdsr_transfer_options_t *opt, variant_work_t *w)
{
    if (!opt->type_guard)
        return true;
    int n = anchor_entities(&w->turned.r, 1, w->names, 2 * CDSR_TRANSFER_MAX_SEGMENTS);
    for (int i = 0; i < n; i++) {
        char bt[CDSR_FACT_ARG_MAX];
        if (cdsr_transfer_case_type(base->room, w->names[i], bt, sizeof bt) != 0)
            continue; /* untyped: the guard does not restrict it */
        bool some = false;
        for (int f = 0; f < target->nfacts && !some; f++) {
            cdsr_fact_parts_t p;
            char err[64];
            if (strncmp(target->facts[f].text, "(isa ", 5) != 0 ||
                cdsr_fact_split(target->facts[f].text, &p, err, sizeof err) != 0 || p.nargs != 2)
                continue;
            some = strcmp(p.args[1], bt) == 0 || (opt->kinds && cdsr_transfer_same_kind(opt->kinds, bt, p.args[1]));
        }
        if (!some)
            return false;
    }
    return true;
}

/* cdsr_transfer_variant_run's transfer, the turned region in w. First the
 * base's match against the room, one for every region type the base was
 * taught (how two rooms correspond does not depend on which region is
 * asked about), with the anchor entities of all its regions tried: its
 * first mapping that places the region. Its best mappings may leave this
 * region's anchors out where the room's structure is poor in what they
 * stand on (a one-row room asked for the back rows: the base's back-row
 * group maps nowhere in the best mappings); then a match that requires
 * them, as the paper's must-map does, for this region alone; then the
 * fallback. */
static int match_variant(const cdsr_library_entry_t *base, int variant, const cdsr_case_t *target,
                         const cdsr_sme_case_t *starget, cdsr_transfer_variant_case_t *bc,
                         const cdsr_transfer_options_t *opt, variant_work_t *w, cdsr_transfer_result_t *r)
{
    const cdsr_sme_case_t *sbase = bc->c;
    const cdsr_sme_result_t *res = bc->match;
    char err[CDSR_SME_ERROR_MAX] = "";
    if (!res) {
        if (match_anchored(base, target, sbase, starget, opt, base->regions, base->nregions, false, &bc->made, err) !=
            0) {
            cdsr_transfer_note(r, "base %s: SME failed: %s; ", base->name, err);
            return CDSR_TRANSFER_INTERNAL_ERROR;
        }
        res = bc->made;
    }
    if (cdsr_sme_result_nmappings(res) == 0)
        cdsr_transfer_note(r, "base %s: no mapping; ", base->name);
    if (place(base, variant, res, sbase, starget, target, opt, w, r))
        return CDSR_TRANSFER_OK;
    /* A type's second teaching (library.h) answers from the room's shared
     * matches only: the first already has the must-map match, an SME run
     * of its own, and a first query that paid for it twice took 3-7 times
     * as long for the room's later types. Where the shared mappings leave
     * its anchors unplaced it falls back on their best one (no SME run):
     * most drawn teachings that answer at all answer so. */
    const cdsr_library_region_t *first = cdsr_library_entry_region(base, w->taught->type);
    if (first && strcmp(first->entity, w->taught->entity) != 0) {
        cdsr_transfer_note(r, "base %s: its mappings leave the %s teaching %s unplaced; ", base->name,
                           w->taught->type, w->taught->entity);
        return opt->fallbacks ? fall_back(base, variant, res, sbase, starget, target, opt, w, r)
                              : CDSR_TRANSFER_NO_MAPPING;
    }
    cdsr_sme_result_t *own = NULL;
    int rc = 0;
    if (!anchors_placeable(base, target, opt, w))
        cdsr_transfer_note(r, "base %s: an anchor entity's type is not in the room; ", base->name);
    else
        rc = match_anchored(base, target, sbase, starget, opt, &w->turned.r, 1, true, &own, err);
    if (!own && rc == 0) {
        /* not matched: straight to the fallback */
    } else if (rc == CDSR_SME_ECONSTRAINT) {
        cdsr_transfer_note(r, "base %s: %s; ", base->name, err); /* an anchor entity with no facts */
    } else if (rc != 0) {
        cdsr_transfer_note(r, "base %s: SME failed: %s; ", base->name, err);
        return CDSR_TRANSFER_INTERNAL_ERROR;
    } else if (cdsr_sme_result_nmappings(own) == 0) {
        cdsr_transfer_note(r, "base %s: no mapping maps every anchor entity; ", base->name);
    } else if (place(base, variant, own, sbase, starget, target, opt, w, r)) {
        cdsr_sme_result_free(own);
        return CDSR_TRANSFER_OK;
    }
    /* the fallback carries the anchors through the best mapping there is */
    const cdsr_sme_result_t *carry = own && cdsr_sme_result_nmappings(own) > 0 ? own : res;
    int status = opt->fallbacks ? fall_back(base, variant, carry, sbase, starget, target, opt, w, r)
                                : CDSR_TRANSFER_NO_MAPPING;
    cdsr_sme_result_free(own);
    return status;
}
