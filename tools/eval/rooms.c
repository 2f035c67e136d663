/* The evaluation's rooms (protocol.h): the world files of a directory,
 * and each room's map and cases built from a map source, on worker
 * threads when asked. The bases are made in bases.c, the protocol run in
 * protocol.c. */
#include "protocol.h"

#include <dirent.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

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
