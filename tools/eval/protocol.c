/* The evaluation protocol's run (protocol.h): per target room and region
 * type, the transferred, chosen, manual and room rows. The rooms are read
 * and built in rooms.c, the bases made in bases.c. */
#include "protocol.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "anchor_derived.h"
#include "fact.h"
#include "overlap.h"
#include "services/sme/transfer/transfer.h"

/* The segments and the clipped polygon, ~27 KB: on the heap. */
typedef struct {
    cdsr_transfer_segment_t segs[CDSR_TRANSFER_MAX_SEGMENTS];
    cdsr_polygon_t p, clipped;
} manual_work_t;

static int manual_polygon(const cdsr_world_region_t *region, const cdsr_case_t *c, cdsr_polygon_t *out,
                          char *why, size_t whylen, manual_work_t *w)
{
    cdsr_transfer_segment_t *segs = w->segs;
    for (int s = 0; s < region->nboundary; s++) {
        const char *ends[2] = {region->boundary[s].anchor_from, region->boundary[s].anchor_to};
        cdsr_vec2_t *pts[2] = {&segs[s].a, &segs[s].b};
        snprintf(segs[s].from, sizeof segs[s].from, "%s", ends[0]);
        snprintf(segs[s].to, sizeof segs[s].to, "%s", ends[1]);
        for (int k = 0; k < 2; k++) {
            char fn[CDSR_FACT_ARG_MAX], ent[CDSR_FACT_ARG_MAX];
            if (cdsr_fact_anchor(ends[k], fn, ent, sizeof fn) != 0) {
                snprintf(why, whylen, "not an anchor expression: %s", ends[k]);
                return -1;
            }
            if (cdsr_anchor_derived_lookup(c, ent, fn, pts[k]) != 0) {
                snprintf(why, whylen, "anchor %s is not in the case", ends[k]);
                return -1;
            }
        }
    }
    cdsr_polygon_t *p = &w->p;
    if (cdsr_transfer_chain(segs, region->nboundary, p, why, whylen) != 0) return -1;
    if (cdsr_transfer_make_simple(p) < 0) {
        snprintf(why, whylen, "the segments enclose no area");
        return -1;
    }
    if (c->room_polygon.n >= 3) {
        if (cdsr_transfer_clip(p, &c->room_polygon, &w->clipped) < 0) {
            snprintf(why, whylen, "the region lies outside the room");
            return -1;
        }
        p = &w->clipped;
    }
    *out = *p;
    return 0;
}

int cdsr_eval_manual_polygon(const cdsr_world_region_t *region, const cdsr_case_t *c, cdsr_polygon_t *out,
                             char *why, size_t whylen)
{
    out->n = 0;
    if (region->nboundary < 1 || region->nboundary > CDSR_TRANSFER_MAX_SEGMENTS) {
        snprintf(why, whylen, "%d boundary segments", region->nboundary);
        return -1;
    }
    manual_work_t *w = malloc(sizeof *w);
    if (!w) {
        snprintf(why, whylen, "out of memory");
        return -1;
    }
    int rc = manual_polygon(region, c, out, why, whylen, w);
    free(w);
    return rc;
}

/* One row per annotation of type: found (NULL: no polygon, status why)
 * against each. Writes the mean p and r over them into *mp, *mr. */
static int compare(cdsr_eval_results_t *res, const cdsr_world_t *w, const char *type, cdsr_eval_kind_t kind,
                   const char *base, const cdsr_polygon_t *found, const char *status, const char *detail, double *mp,
                   double *mr, char *err, size_t errlen)
{
    double found_area = 0;
    char st[CDSR_EVAL_STATUS_MAX];
    snprintf(st, sizeof st, "%s", found ? "ok" : status);
    if (found) {
        /* A found polygon CGAL refuses is a failed transfer, not a failed run. */
        if (cdsr_overlap_area(found, found, &found_area) != CDSR_OVERLAP_OK || found_area <= 0) {
            snprintf(st, sizeof st, "invalid polygon (%d vertices)", found->n);
            found = NULL;
            found_area = 0;
        }
    }
    double sp = 0, sr = 0;
    int n = 0;
    for (int a = 0; a < w->nannotations; a++) {
        const cdsr_world_annotation_t *ann = &w->annotations[a];
        if (strcmp(ann->region_type, type) != 0) continue;
        /* a person's drawing is scored against the others', not its own */
        if (kind == CDSR_EVAL_PERSON && strcmp(ann->annotator, base) == 0) continue;
        cdsr_eval_row_t row;
        memset(&row, 0, sizeof row);
        snprintf(row.room, sizeof row.room, "%s", w->name);
        snprintf(row.region_type, sizeof row.region_type, "%s", type);
        row.kind = kind;
        snprintf(row.base, sizeof row.base, "%s", base);
        snprintf(row.annotator, sizeof row.annotator, "%s", ann->annotator);
        snprintf(row.status, sizeof row.status, "%s", st);
        snprintf(row.detail, sizeof row.detail, "%s", detail ? detail : "");
        row.truth_area = cdsr_polygon_area(&ann->polygon);
        if (found) {
            if (cdsr_overlap_area(found, &ann->polygon, &row.overlap_area) != CDSR_OVERLAP_OK) {
                snprintf(err, errlen, "%s: annotation %s %s: CGAL refuses the polygon", w->path, type, ann->annotator);
                return -1;
            }
            row.has_polygon = true;
            row.found_area = found_area;
        }
        cdsr_eval_pr_from_areas(row.overlap_area, row.found_area, row.truth_area, &row.p, &row.r);
        if (cdsr_eval_results_add(res, &row) != 0) {
            snprintf(err, errlen, "out of memory for results");
            return -1;
        }
        sp += row.p;
        sr += row.r;
        n++;
    }
    if (mp) *mp = n ? sp / n : 0;
    if (mr) *mr = n ? sr / n : 0;
    return 0;
}

static void transfer_status(const cdsr_transfer_result_t *t, char *buf, size_t n)
{
    snprintf(buf, n, "%s", cdsr_transfer_status_name(t->status));
}

/* The distinct annotated region types of w, in file order. */
static int annotated_types(const cdsr_world_t *w, const char *types[], int max)
{
    int n = 0;
    for (int a = 0; a < w->nannotations; a++) {
        int seen = 0;
        for (int k = 0; k < n && !seen; k++) seen = strcmp(types[k], w->annotations[a].region_type) == 0;
        if (!seen && n < max) types[n++] = w->annotations[a].region_type;
    }
    return n;
}

static const cdsr_eval_room_t *room_named(const cdsr_eval_rooms_t *rooms, const char *name)
{
    if (!rooms) return NULL;
    for (int i = 0; i < rooms->nrooms; i++)
        if (rooms->rooms[i].world && strcmp(rooms->rooms[i].world->name, name) == 0) return &rooms->rooms[i];
    return NULL;
}

/* Whether the query path, asked itself, answers the chosen base and the
 * polygon it answers with: the combined one (topt's combine), or the
 * chosen base's own. */
static bool query_agrees(const cdsr_library_t *lib, const cdsr_eval_room_t *room, const char *type,
                         const cdsr_transfer_options_t *topt, const cdsr_eval_instance_view_t *view,
                         cdsr_transfer_result_t *t)
{
    cdsr_transfer_find(lib, &room->target, type, NULL, topt, t);
    bool ok = t->status == CDSR_TRANSFER_OK;
    if (ok != view->has_chosen) return false;
    if (!ok) return true;
    const cdsr_polygon_t *want = topt->combine ? &view->combined : &view->chosen;
    if (strcmp(t->base_room, view->base_name) != 0 || t->polygon.n != want->n) return false;
    for (int i = 0; i < t->polygon.n; i++)
        if (t->polygon.v[i].x != want->v[i].x || t->polygon.v[i].y != want->v[i].y) return false;
    return true;
}

/* The chosen base as the query path chooses it: the rule over the bases
 * cdsr_transfer_find() matches (every candidate, or MAC's first
 * retrieve_k), as an index into allp, the ncand candidates' transfers in
 * library order (entry_of: their library entries); -1 when none answers,
 * or out of memory (*oom). The same bases' answers combined into combined
 * (cdsr_transfer_combine; n 0 when they cannot be). */
static int choose_as_queried(const cdsr_library_t *lib, const cdsr_case_t *target, const char *type,
                             const cdsr_transfer_options_t *topt, const int *entry_of,
                             const cdsr_transfer_result_t *const *allp, int ncand, cdsr_polygon_t *combined,
                             bool *oom)
{
    combined->n = 0;
    int *sel = malloc(((size_t)lib->nentries + 1) * sizeof *sel), *idx = malloc(((size_t)ncand + 1) * sizeof *idx);
    const cdsr_transfer_result_t **subr = malloc(((size_t)ncand + 1) * sizeof *subr);
    int nsel = sel && idx && subr ? cdsr_transfer_select_bases(lib, target, type, NULL, topt, sel) : -1;
    int n = 0, pick = -1;
    *oom = nsel < 0;
    /* every teaching of each selected base, in the order the query path
     * tries them: library order, then the room's */
    for (int i = 0; i < nsel; i++)
        for (int j = 0; j < ncand; j++)
            if (entry_of[j] == sel[i]) {
                idx[n] = j;
                subr[n++] = allp[j];
            }
    if (!*oom) {
        pick = cdsr_transfer_choose(subr, n, topt, NULL);
        (void)cdsr_transfer_combine(subr, n, pick, topt, &target->room_polygon, combined);
    }
    pick = pick >= 0 ? idx[pick] : -1;
    free(sel);
    free(idx);
    free(subr);
    return pick;
}

/* The kinds of things (the `class` statements of the type library the
 * targets' world files use, data/types.txt), as the query path has them
 * (cdsr-sme reads the one beside its library): malloc'd, NULL when none. */
static cdsr_world_types_t *load_kinds(const cdsr_eval_rooms_t *targets)
{
    char where[1100], e[CDSR_WORLD_ERROR_MAX];
    for (int i = 0; i < targets->nrooms; i++) {
        if (!targets->rooms[i].ok || cdsr_world_types_locate(targets->rooms[i].path, where, sizeof where) != 0)
            continue;
        cdsr_world_types_t *k = malloc(sizeof *k);
        if (k && cdsr_world_types_load(where, k, e) == CDSR_WORLD_OK)
            return k;
        free(k);
        return NULL;
    }
    return NULL;
}

int cdsr_eval_run(const cdsr_eval_rooms_t *targets, const cdsr_library_t *lib, cdsr_eval_run_options_t *o,
                  cdsr_eval_results_t *res, char *err, size_t errlen)
{
    cdsr_world_types_t *kinds = load_kinds(targets);
    int total = 0, done = 0;
    if (o) o->chosen_disagreements = 0;
    for (int i = 0; i < targets->nrooms; i++) {
        const char *types[CDSR_WORLD_MAX_ANNOTATIONS];
        if (targets->rooms[i].ok) total += annotated_types(targets->rooms[i].world, types, CDSR_WORLD_MAX_ANNOTATIONS);
    }
    cdsr_transfer_result_t *t = malloc(sizeof *t);
    /* a transfer per teaching (library.h): at most one per region */
    size_t nteach = 1;
    for (int b = 0; b < lib->nentries; b++)
        nteach += (size_t)lib->entries[b]->nregions;
    cdsr_transfer_result_t *all = malloc(nteach * sizeof *all);
    const cdsr_transfer_result_t **allp = malloc(nteach * sizeof *allp);
    const char **names = malloc(nteach * sizeof *names);
    cdsr_eval_instance_view_t *view = malloc(sizeof *view);
    cdsr_transfer_cache_t *cache = cdsr_transfer_cache_new();
    int *entry_of = malloc(nteach * sizeof *entry_of);
    double *bp = malloc(nteach * sizeof *bp), *br = malloc(nteach * sizeof *br);
    cdsr_retrieve_index_t *index = o && o->macfac ? cdsr_retrieve_index_new() : NULL;
    if (!t || !all || !allp || !names || !view || !cache || !entry_of || !bp || !br || (o && o->macfac && !index)) {
        free(entry_of);
        free(bp);
        free(br);
        cdsr_retrieve_index_free(index);
        free(all);
        free(allp);
        free(names);
        free(t);
        free(view);
        free(kinds);
        cdsr_transfer_cache_free(cache);
        snprintf(err, errlen, "out of memory");
        return -1;
    }
    int rc = 0;
    for (int i = 0; i < targets->nrooms && rc == 0; i++) {
        const cdsr_eval_room_t *room = &targets->rooms[i];
        if (!room->ok) continue;
        const cdsr_world_t *w = room->world;
        const char *types[CDSR_WORLD_MAX_ANNOTATIONS];
        int ntypes = annotated_types(w, types, CDSR_WORLD_MAX_ANNOTATIONS);
        for (int k = 0; k < ntypes && rc == 0; k++) {
            const char *type = types[k];
            if (o && o->progress) o->progress(o->user, done, total, w->name, type);
            char st[CDSR_EVAL_STATUS_MAX];
            cdsr_transfer_options_t topt;
            cdsr_transfer_options_default(&topt);
            topt.exclude_base = w->name;
            topt.cache = cache;
            topt.target_key = i + 1;
            topt.kinds = o && o->no_kinds ? NULL : kinds;
            topt.fallbacks = !(o && o->no_fallbacks);
            if (o && o->orientations > 0)
                topt.orient_tries = o->orientations;
            topt.orient_skeleton = !(o && o->no_skeleton);
            if (o && o->orient_near >= 0)
                topt.orient_near = o->orient_near;
            if (o && o->combine_blur_m >= 0)
                topt.combine_blur_m = o->combine_blur_m;
            /* transferred: every other taught room with the type. The chosen
             * base is the query path's rule (cdsr_transfer_choose) applied to
             * these same transfers of the bases the query path matches (MAC's
             * first retrieve_k, choose_as_queried), in library order, which
             * is the order of this loop; cdsr_transfer_find() would run every
             * match a second time. test/eval checks that the two agree. */
            memset(view, 0, sizeof *view);
            view->target = room;
            view->region_type = type;
            int ncand = 0;
            bool have = false;
            char chosen_base[CDSR_NAME_MAX] = "", chosen_status[CDSR_EVAL_STATUS_MAX] = "no-mapping";
            for (int b = 0; b < lib->nentries && rc == 0; b++) {
                const cdsr_library_entry_t *e = lib->entries[b];
                if (cdsr_library_same_room(e->name, w->name)) continue;
                const cdsr_library_region_t *teach[CDSR_LIBRARY_MAX_REGIONS];
                int nt = cdsr_library_entry_teachings(e, type, teach, CDSR_LIBRARY_MAX_REGIONS);
                for (int k = 0; k < nt && k < CDSR_LIBRARY_MAX_REGIONS && rc == 0; k++) {
                    cdsr_transfer_result_t *tb = &all[ncand];
                    names[ncand] = e->name;
                    entry_of[ncand] = b;
                    bp[ncand] = br[ncand] = 0;
                    allp[ncand] = tb;
                    cdsr_transfer_from_base(e, teach[k], &room->target, &topt, tb);
                    transfer_status(tb, st, sizeof st);
                    bool ok = tb->status == CDSR_TRANSFER_OK;
                    rc = compare(res, w, type, CDSR_EVAL_TRANSFERRED, e->name, ok ? &tb->polygon : NULL, st,
                                 tb->message, &bp[ncand], &br[ncand], err, errlen);
                    ncand++;
                    if (!ok && tb->status == CDSR_TRANSFER_INTERNAL_ERROR)
                        snprintf(chosen_status, sizeof chosen_status, "%s", st);
                }
            }
            bool oom = false;
            int pick = rc ? -1 : choose_as_queried(lib, &room->target, type, &topt, entry_of, allp, ncand,
                                                   &view->combined, &oom);
            if (oom) {
                snprintf(err, errlen, "choosing a base: out of memory");
                rc = -1;
            }
            if (!rc && o && o->macfac) {
                int nann = 0;
                for (int a = 0; a < w->nannotations; a++)
                    nann += strcmp(w->annotations[a].region_type, type) == 0;
                if (cdsr_eval_macfac_instance(o->macfac, index, lib, &room->target, entry_of, allp, ncand, bp, br,
                                              nann, &topt) != 0) {
                    snprintf(err, errlen, "MAC/FAC: out of memory");
                    rc = -1;
                }
            }
            if (pick >= 0) {
                have = true;
                view->chosen = all[pick].polygon;
                snprintf(chosen_base, sizeof chosen_base, "%s", names[pick]);
            }
            if (rc) break;
            if (ncand == 0) snprintf(chosen_status, sizeof chosen_status, "%s", lib->nentries ?
                                     cdsr_transfer_status_name(CDSR_TRANSFER_UNKNOWN_REGION_TYPE) :
                                     cdsr_transfer_status_name(CDSR_TRANSFER_NO_TAUGHT_ROOM));
            view->has_chosen = have;
            view->base_name = chosen_base;
            view->base = have ? room_named(o ? o->bases : NULL, chosen_base) : NULL;
            rc = compare(res, w, type, CDSR_EVAL_CHOSEN, chosen_base, have ? &view->chosen : NULL, chosen_status,
                         NULL, &view->p, &view->r, err, errlen);
            if (rc) break;
            /* fewer than three answers: the chosen one, as the query path answers */
            if (view->combined.n < 3 && have) view->combined = view->chosen;
            rc = compare(res, w, type, CDSR_EVAL_COMBINED, chosen_base, view->combined.n >= 3 ? &view->combined : NULL,
                         chosen_status, NULL, NULL, NULL, err, errlen);
            if (rc) break;
            /* manual: the room's own taught region */
            const cdsr_world_region_t *own = cdsr_world_find_region(w, type);
            if (own) {
                char why[CDSR_EVAL_STATUS_MAX] = "";
                view->has_manual = cdsr_eval_manual_polygon(own, &room->kase, &view->manual, why, sizeof why) == 0;
                rc = compare(res, w, type, CDSR_EVAL_MANUAL, w->name, view->has_manual ? &view->manual : NULL, why,
                             why, NULL, NULL, err, errlen);
                if (rc) break;
            }
            /* room */
            rc = compare(res, w, type, CDSR_EVAL_ROOM, "", room->target.room_polygon.n >= 3 ? &room->target.room_polygon : NULL,
                         "no room polygon", NULL, NULL, NULL, err, errlen);
            if (rc) break;
            /* each annotator's drawing against the others': how well any
             * answer could agree with people who disagree among themselves */
            for (int a = 0; a < w->nannotations && rc == 0; a++)
                if (strcmp(w->annotations[a].region_type, type) == 0)
                    rc = compare(res, w, type, CDSR_EVAL_PERSON, w->annotations[a].annotator,
                                 &w->annotations[a].polygon, "", NULL, NULL, NULL, err, errlen);
            if (rc) break;
            if (o && o->check_chosen && !query_agrees(lib, room, type, &topt, view, t)) {
                o->chosen_disagreements++;
                fprintf(stderr, "cdsr-eval: %s %s: the query path answers %s, the evaluation chose %s\n", w->name,
                        type, t->status == CDSR_TRANSFER_OK ? t->base_room : cdsr_transfer_status_name(t->status),
                        view->has_chosen ? view->base_name : "nothing");
            }
            if (o && o->on_instance) o->on_instance(o->user, view);
            done++;
        }
    }
    if (o && o->progress && rc == 0) o->progress(o->user, done, total, "", "");
    free(t);
    free(all);
    free(allp);
    free(names);
    free(view);
    free(entry_of);
    free(bp);
    free(br);
    cdsr_retrieve_index_free(index);
    free(kinds);
    cdsr_transfer_cache_free(cache);
    return rc ? -1 : done;
}
