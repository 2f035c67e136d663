#include "protocol.h"

#include <dirent.h>
#include <errno.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "anchor_derived.h"
#include "services/sme/transfer/encode_world.h"
#include <unistd.h>

#include "fact.h"
#include "overlap.h"
#include "services/qsr/qsr.h"
#include "services/sme/transfer/transfer.h"

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + ts.tv_nsec * 1e-9;
}

static int by_path(const void *a, const void *b)
{
    return strcmp(((const cdsr_eval_room_t *)a)->path, ((const cdsr_eval_room_t *)b)->path);
}

int cdsr_eval_rooms_load(cdsr_eval_rooms_t *rooms, const char *dir, char *err, size_t errlen)
{
    memset(rooms, 0, sizeof *rooms);
    DIR *d = opendir(dir);
    if (!d) {
        snprintf(err, errlen, "%s: cannot read the directory", dir);
        return -1;
    }
    int cap = 0;
    struct dirent *de;
    while ((de = readdir(d))) {
        size_t len = strlen(de->d_name);
        if (len < 7 || strcmp(de->d_name + len - 6, ".world") != 0 || de->d_name[0] == '.') continue;
        if (rooms->nrooms == CDSR_EVAL_MAX_ROOMS) {
            snprintf(err, errlen, "%s: more than %d world files", dir, CDSR_EVAL_MAX_ROOMS);
            closedir(d);
            cdsr_eval_rooms_free(rooms);
            return -1;
        }
        if (rooms->nrooms == cap) {
            cap = cap ? 2 * cap : 32;
            cdsr_eval_room_t *grown = realloc(rooms->rooms, (size_t)cap * sizeof *grown);
            if (!grown) {
                snprintf(err, errlen, "out of memory");
                closedir(d);
                cdsr_eval_rooms_free(rooms);
                return -1;
            }
            rooms->rooms = grown;
        }
        cdsr_eval_room_t *r = &rooms->rooms[rooms->nrooms++];
        memset(r, 0, sizeof *r);
        cdsr_case_init(&r->kase);
        cdsr_case_init(&r->target);
        snprintf(r->path, sizeof r->path, "%s/%s", dir, de->d_name);
    }
    closedir(d);
    if (rooms->nrooms > 0) qsort(rooms->rooms, (size_t)rooms->nrooms, sizeof *rooms->rooms, by_path);
    for (int i = 0; i < rooms->nrooms; i++) {
        cdsr_eval_room_t *r = &rooms->rooms[i];
        char werr[CDSR_WORLD_ERROR_MAX] = "";
        if (cdsr_world_load(r->path, &r->world, werr) != CDSR_WORLD_OK) {
            r->world = NULL;
            snprintf(r->error, sizeof r->error, "%s", werr);
        }
    }
    return rooms->nrooms;
}

void cdsr_eval_rooms_free(cdsr_eval_rooms_t *rooms)
{
    for (int i = 0; i < rooms->nrooms; i++) {
        cdsr_world_free(rooms->rooms[i].world);
        cdsr_map_free(rooms->rooms[i].map);
        cdsr_case_clear(&rooms->rooms[i].kase);
        cdsr_case_clear(&rooms->rooms[i].target);
    }
    free(rooms->rooms);
    memset(rooms, 0, sizeof *rooms);
}

typedef struct {
    cdsr_eval_room_progress_fn fn;
    void *user;
    const cdsr_eval_room_t *room;
    int i, n;
} tour_progress_t;

static void on_tour(void *user, double p)
{
    tour_progress_t *t = user;
    /* 1.0 is the caller's: the room is built only when the case is made. */
    t->fn(t->user, t->room, t->i, t->n, p < 0.999 ? p : 0.999);
}

static void build_one(cdsr_eval_room_t *r, cdsr_eval_source_t source, cdsr_eval_pipeline_options_t opt,
                      tour_progress_t *tp)
{
    if (!r->world) return;
    double t0 = now_s();
    if (!r->map) r->map = cdsr_map_new();
    if (!r->map) {
        snprintf(r->error, sizeof r->error, "out of memory");
        return;
    }
    opt.progress = tp ? on_tour : NULL;
    opt.user = tp;
    int rc;
    if (source == CDSR_EVAL_SOURCE_PIPELINE)
        rc = cdsr_eval_pipeline_map(r->world, &opt, r->map, &r->pipeline, r->error, sizeof r->error);
    else
        rc = cdsr_eval_map(r->world, source, &opt, r->map, r->error, sizeof r->error);
    cdsr_case_clear(&r->kase);
    cdsr_case_clear(&r->target);
    if (rc == 0) rc = cdsr_eval_case_of_map(r->world, r->map, &r->kase, r->error, sizeof r->error);
    else cdsr_case_init(&r->kase);
    if (rc == 0) rc = cdsr_eval_target_case_of_map(r->path, r->map, &r->target, r->error, sizeof r->error);
    else cdsr_case_init(&r->target);
    r->ok = rc == 0;
    r->seconds = now_s() - t0;
}

typedef struct {
    cdsr_eval_rooms_t *rooms;
    cdsr_eval_source_t source;
    cdsr_eval_pipeline_options_t opt;
    cdsr_eval_room_progress_fn progress;
    void *user;
    pthread_mutex_t lock;
    int next, finished;
} pool_t;

/* A worker: takes the next unbuilt room until none is left. Rooms share
 * nothing (each has its own simulator, SLAM, map and case), so only the
 * index and the progress callback are under the lock. */
static void *worker(void *arg)
{
    pool_t *pool = arg;
    for (;;) {
        pthread_mutex_lock(&pool->lock);
        int i = pool->next++;
        pthread_mutex_unlock(&pool->lock);
        if (i >= pool->rooms->nrooms) return NULL;
        cdsr_eval_room_t *r = &pool->rooms->rooms[i];
        build_one(r, pool->source, pool->opt, NULL);
        pthread_mutex_lock(&pool->lock);
        int k = pool->finished++;
        if (pool->progress) pool->progress(pool->user, r, k, pool->rooms->nrooms, 1.0);
        pthread_mutex_unlock(&pool->lock);
    }
}

int cdsr_eval_rooms_build(cdsr_eval_rooms_t *rooms, cdsr_eval_source_t source, const cdsr_eval_pipeline_options_t *po,
                          int jobs, cdsr_eval_room_progress_fn progress, void *user)
{
    cdsr_eval_pipeline_options_t opt;
    if (po) opt = *po;
    else cdsr_eval_pipeline_options_default(&opt);
    if (jobs > rooms->nrooms) jobs = rooms->nrooms;
    if (jobs > CDSR_EVAL_MAX_JOBS) jobs = CDSR_EVAL_MAX_JOBS;
    pthread_t threads[CDSR_EVAL_MAX_JOBS];
    int started = 0;
    if (jobs > 1) {
        pool_t pool = {rooms, source, opt, progress, user, PTHREAD_MUTEX_INITIALIZER, 0, 0};
        while (started < jobs && pthread_create(&threads[started], NULL, worker, &pool) == 0) started++;
        /* No thread at all: fall through to building them here. */
        for (int t = 0; t < started; t++) pthread_join(threads[t], NULL);
        pthread_mutex_destroy(&pool.lock);
    }
    if (started == 0) {
        for (int i = 0; i < rooms->nrooms; i++) {
            cdsr_eval_room_t *r = &rooms->rooms[i];
            if (progress) progress(user, r, i, rooms->nrooms, 0.0);
            tour_progress_t tp = {progress, user, r, i, rooms->nrooms};
            build_one(r, source, opt, progress ? &tp : NULL);
            if (progress) progress(user, r, i, rooms->nrooms, 1.0);
        }
    }
    int built = 0;
    for (int i = 0; i < rooms->nrooms; i++) built += rooms->rooms[i].ok;
    return built;
}

static int by_entry_name(const void *a, const void *b)
{
    const cdsr_library_entry_t *const *x = a, *const *y = b;
    return strcmp((*x)->name, (*y)->name);
}

static void note_base(cdsr_eval_room_t *r, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void note_base(cdsr_eval_room_t *r, const char *fmt, ...)
{
    size_t len = strlen(r->base_notes);
    if (len + 3 >= sizeof r->base_notes) return;
    if (len) {
        strcpy(r->base_notes + len, "; ");
        len += 2;
    }
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(r->base_notes + len, sizeof r->base_notes - len, fmt, ap);
    va_end(ap);
}

/* The room as a target perceives it, plus its taught regions restated on
 * that case's entities (cdsr-library's rule, cdsr_qsr_add_perceived_regions),
 * so a base speaks the vocabulary of the targets. */
static int base_case(cdsr_eval_room_t *r, cdsr_case_t *c, bool from_drawings)
{
    const cdsr_case_t *room = &r->target;
    for (int k = 0; k < room->nfacts; k++) {
        const cdsr_case_fact_t *f = &room->facts[k];
        if (cdsr_case_add_fact(c, f->text, f->has_strength, f->strength) != 0) return -1;
    }
    for (int k = 0; k < room->nanchors; k++) {
        const cdsr_case_anchor_t *a = &room->anchors[k];
        if (cdsr_case_add_anchor(c, a->entity, a->function, a->point) != 0) return -1;
    }
    snprintf(c->room, sizeof c->room, "%s", room->room);
    c->room_polygon = room->room_polygon;
    cdsr_qsr_options_t opt;
    cdsr_qsr_options_default(&opt);   /* as the target case was made (source.h) */
    cdsr_qsr_input_t in = cdsr_qsr_input_of_map(r->map);
    char notes[CDSR_EVAL_ERROR_MAX], qerr[CDSR_QSR_ERROR_MAX] = "";
    int nrep = 0;
    int n = from_drawings ? cdsr_encode_world_regions(c, r->world, NULL, NULL, 0, &nrep, notes, sizeof notes)
                          : cdsr_qsr_add_perceived_regions(c, &in, r->world, &opt, notes, sizeof notes, qerr);
    char *save = NULL;
    for (char *line = notes[0] ? strtok_r(notes, "\n", &save) : NULL; line; line = strtok_r(NULL, "\n", &save))
        note_base(r, "left out as a base: %s", line);
    return n;
}

/* Replaces lib by what it reads back from its files: cdsr-sme loads its
 * bases from a library directory, where case text keeps strengths to six
 * digits (lib/case.c), and transfers can turn on such a digit (near-equal
 * mapping scores), so the evaluation's bases go through the same text. */
static int round_trip(cdsr_library_t *lib, char *err, size_t errlen)
{
    char dir[] = "/tmp/cdsr-eval-library.XXXXXX";
    if (!mkdtemp(dir)) {
        snprintf(err, errlen, "cannot make a temporary library directory: %s", strerror(errno));
        return -1;
    }
    snprintf(lib->dir, sizeof lib->dir, "%s", dir);
    char e[CDSR_LIBRARY_ERROR_MAX] = "";
    int rc = 0;
    for (int i = 0; i < lib->nentries && rc == 0; i++)
        if (cdsr_library_write_entry(lib, lib->entries[i], e, sizeof e) != CDSR_LIBRARY_OK) rc = -1;
    cdsr_library_t back;
    cdsr_library_init(&back);
    if (rc == 0 && cdsr_library_load(&back, dir, e, sizeof e) != CDSR_LIBRARY_OK) rc = -1;
    if (rc == 0 && back.nentries != lib->nentries) {
        snprintf(e, sizeof e, "%d rooms written, %d read back", lib->nentries, back.nentries);
        rc = -1;
    }
    for (int i = 0; i < lib->nentries; i++) {
        char path[CDSR_LIBRARY_PATH_MAX + CDSR_LIBRARY_NAME_MAX + 16];
        snprintf(path, sizeof path, "%s/%s.case", dir, lib->entries[i]->name);
        unlink(path);
    }
    rmdir(dir);
    if (rc != 0) {
        snprintf(err, errlen, "the bases through library files (%s): %s", dir, e);
        cdsr_library_free(&back);
        return -1;
    }
    cdsr_library_free(lib);
    *lib = back;
    lib->dir[0] = '\0';
    return 0;
}

int cdsr_eval_library_of_rooms(cdsr_eval_rooms_t *rooms, cdsr_library_t *lib, char *err, size_t errlen)
{
    cdsr_library_init(lib);
    for (int i = 0; i < rooms->nrooms; i++) {
        cdsr_eval_room_t *r = &rooms->rooms[i];
        r->base_notes[0] = '\0';
        if (!r->ok || r->world->nregions == 0) continue;
        if (cdsr_library_find(lib, r->world->name)) {
            snprintf(err, errlen, "%s: room name %s is used by another world too", r->path, r->world->name);
            goto fail;
        }
        if (lib->nentries >= CDSR_LIBRARY_MAX_ENTRIES) {
            snprintf(err, errlen, "more than %d taught rooms", CDSR_LIBRARY_MAX_ENTRIES);
            goto fail;
        }
        cdsr_case_t c;
        cdsr_case_init(&c);
        char e[CDSR_LIBRARY_ERROR_MAX] = "";
        int rc = -1, nregions = base_case(r, &c, rooms->from_drawings);
        if (nregions == 0) {
            cdsr_case_clear(&c);
            continue;
        }
        cdsr_library_entry_t *entry = NULL;
        cdsr_library_entry_t **grown = NULL;
        if (nregions < 0) goto done;
        entry = calloc(1, sizeof *entry);
        grown = realloc(lib->entries, (size_t)(lib->nentries + 1) * sizeof *grown);
        if (grown) lib->entries = grown;
        if (!entry || !grown) {
            free(entry);
            snprintf(e, sizeof e, "out of memory");
            goto done;
        }
        if (cdsr_library_entry_from_case(entry, r->world->name, &c, e, sizeof e) != CDSR_LIBRARY_OK) {
            free(entry);
            goto done;
        }
        lib->entries[lib->nentries++] = entry;
        rc = 0;
    done:
        cdsr_case_clear(&c);
        if (rc != 0) {
            snprintf(err, errlen, "%s: as a base: %s", r->path, e[0] ? e : "a case bound was reached");
            goto fail;
        }
    }
    if (lib->nentries > 0) qsort(lib->entries, (size_t)lib->nentries, sizeof *lib->entries, by_entry_name);
    if (lib->nentries > 0 && round_trip(lib, err, errlen) != 0) goto fail;
    cdsr_library_touch(lib);
    return lib->nentries;
fail:
    cdsr_library_free(lib);
    return -1;
}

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

/* Whether the query path, asked itself, answers the chosen base and polygon. */
static bool query_agrees(const cdsr_library_t *lib, const cdsr_eval_room_t *room, const char *type,
                         const cdsr_transfer_options_t *topt, const cdsr_eval_instance_view_t *view,
                         cdsr_transfer_result_t *t)
{
    cdsr_transfer_find(lib, &room->target, type, NULL, topt, t);
    bool ok = t->status == CDSR_TRANSFER_OK;
    if (ok != view->has_chosen) return false;
    if (!ok) return true;
    if (strcmp(t->base_room, view->base_name) != 0 || t->polygon.n != view->chosen.n) return false;
    for (int i = 0; i < t->polygon.n; i++)
        if (t->polygon.v[i].x != view->chosen.v[i].x || t->polygon.v[i].y != view->chosen.v[i].y) return false;
    return true;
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
    cdsr_transfer_result_t *all = malloc(((size_t)lib->nentries + 1) * sizeof *all);
    const cdsr_transfer_result_t **allp = malloc(((size_t)lib->nentries + 1) * sizeof *allp);
    const char **names = malloc(((size_t)lib->nentries + 1) * sizeof *names);
    cdsr_eval_instance_view_t *view = malloc(sizeof *view);
    cdsr_transfer_cache_t *cache = cdsr_transfer_cache_new();
    int *entry_of = malloc(((size_t)lib->nentries + 1) * sizeof *entry_of);
    double *bp = malloc(((size_t)lib->nentries + 1) * sizeof *bp), *br = malloc(((size_t)lib->nentries + 1) * sizeof *br);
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
            /* transferred: every other taught room with the type. The chosen
             * base is the query path's rule (cdsr_transfer_choose) applied to
             * these same transfers, in library order, which is the order of
             * this loop; cdsr_transfer_find() would run every match a second
             * time. test/eval checks that the two agree. */
            memset(view, 0, sizeof *view);
            view->target = room;
            view->region_type = type;
            int ncand = 0;
            bool have = false;
            char chosen_base[CDSR_NAME_MAX] = "", chosen_status[CDSR_EVAL_STATUS_MAX] = "no-mapping";
            for (int b = 0; b < lib->nentries && rc == 0; b++) {
                const cdsr_library_entry_t *e = lib->entries[b];
                if (cdsr_library_same_room(e->name, w->name)) continue;
                const cdsr_library_region_t *region = cdsr_library_entry_region(e, type);
                if (!region) continue;
                cdsr_transfer_result_t *tb = &all[ncand];
                names[ncand] = e->name;
                entry_of[ncand] = b;
                bp[ncand] = br[ncand] = 0;
                allp[ncand] = tb;
                cdsr_transfer_from_base(e, region, &room->target, &topt, tb);
                transfer_status(tb, st, sizeof st);
                bool ok = tb->status == CDSR_TRANSFER_OK;
                rc = compare(res, w, type, CDSR_EVAL_TRANSFERRED, e->name, ok ? &tb->polygon : NULL, st, tb->message,
                             &bp[ncand], &br[ncand], err, errlen);
                ncand++;
                if (!ok && tb->status == CDSR_TRANSFER_INTERNAL_ERROR) snprintf(chosen_status, sizeof chosen_status, "%s", st);
            }
            int pick = rc ? -1 : cdsr_transfer_choose(allp, ncand, &topt, NULL);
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
