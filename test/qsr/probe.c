/* cdsr-qsr-probe: drives a running cdsr-qsr over the bus for the bus test.
 * Once cdsr-qsr's heartbeat is heard (it subscribes before its first one),
 * publishes the MAP of a world's true geometry (each after an invalid MAP
 * with --bad-first) every 300 ms until a QSR_CASE comes back, then compares that
 * case with the one the library makes directly, and prints `key value`
 * lines: received, utime, facts, anchors, entities, room_points, same,
 * invalid (cdsr-qsr's heartbeat count of dropped messages).
 * Usage: cdsr-qsr-probe --world FILE [--bad-first] [--timeout S]
 * Exit 0 when a case arrived, 1 on timeout, 2 on bad usage or world. */
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/select.h>
#include <time.h>

#include <lcm/lcm.h>

#include "cdsr_map_msg_t.h"
#include "cdsr_qsr_case_t.h"
#include "cdsr_status_t.h"
#include "validate.h"

#include "case_msg.h"
#include "map.h"
#include "services/qsr/qsr.h"
#include "world.h"

typedef struct {
    bool heard;                 /* a cdsr-qsr heartbeat: it has subscribed */
    bool received;
    int64_t utime;
    cdsr_case_t got;
    int nentities;
    bool valid;
    long long invalid;
} probe_t;

static double now_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + t.tv_nsec / 1e9;
}

static void on_case(const lcm_recv_buf_t *rbuf, const char *channel, const cdsr_qsr_case_t *m, void *user)
{
    (void)rbuf;
    (void)channel;
    probe_t *p = user;
    char why[256], err[CDSR_CASE_ERROR_MAX];
    p->valid = cdsr_validate_qsr_case(m, why, sizeof why) == 0;
    if (!p->valid)
        fprintf(stderr, "cdsr-qsr-probe: invalid QSR_CASE: %s\n", why);
    if (cdsr_case_from_msg(m, &p->got, err) != 0)
        fprintf(stderr, "cdsr-qsr-probe: %s\n", err);
    p->utime = m->utime;
    p->nentities = m->nentities;
    p->received = true;
}

static void on_status(const lcm_recv_buf_t *rbuf, const char *channel, const cdsr_status_t *m, void *user)
{
    (void)rbuf;
    (void)channel;
    probe_t *p = user;
    if (strcmp(m->name, "cdsr-qsr") == 0) {
        p->heard = true;
        p->invalid = m->invalid;
    }
}

/* lib/map.h map -> MAP message; arrays point into the storage given. */
static void map_to_msg(const cdsr_map_t *map, cdsr_map_msg_t *msg, cdsr_map_segment_t *segs,
                       cdsr_map_object_msg_t *objs, double (*fx)[CDSR_MAP_FOOTPRINT_MAX],
                       double (*fy)[CDSR_MAP_FOOTPRINT_MAX])
{
    memset(msg, 0, sizeof *msg);
    msg->nsegments = map->nsegments;
    msg->segments = segs;
    for (int i = 0; i < map->nsegments; i++) {
        const cdsr_segment_t *s = &map->segments[i];
        double dx = s->b.x - s->a.x, dy = s->b.y - s->a.y;
        double alpha = atan2(dx, -dy), rho = s->a.x * cos(alpha) + s->a.y * sin(alpha);
        if (rho < 0) {
            rho = -rho;
            alpha += M_PI;
        }
        segs[i] = (cdsr_map_segment_t){s->a.x, s->a.y, s->b.x, s->b.y, rho, alpha, {1e-4, 0, 0, 1e-4}, 1};
    }
    msg->nobjects = map->nobjects;
    msg->objects = objs;
    for (int i = 0; i < map->nobjects; i++) {
        const cdsr_map_object_t *o = &map->objects[i];
        for (int k = 0; k < o->footprint.n; k++) {
            fx[i][k] = o->footprint.v[k].x;
            fy[i][k] = o->footprint.v[k].y;
        }
        objs[i] = (cdsr_map_object_msg_t){.id = i,
                                          .object_id = (char *)o->id,
                                          .type = (char *)o->type,
                                          .x = o->pose.x,
                                          .y = o->pose.y,
                                          .theta = o->pose.theta,
                                          .nfootprint = o->footprint.n,
                                          .footprint_x = fx[i],
                                          .footprint_y = fy[i],
                                          .observations = 1};
    }
}

static bool same_case(const cdsr_case_t *a, const cdsr_case_t *b)
{
    if (a->nfacts != b->nfacts || a->nanchors != b->nanchors || strcmp(a->room, b->room) != 0 ||
        a->room_polygon.n != b->room_polygon.n)
        return false;
    for (int i = 0; i < a->nfacts; i++)
        if (strcmp(a->facts[i].text, b->facts[i].text) != 0 || a->facts[i].has_strength != b->facts[i].has_strength ||
            a->facts[i].strength != b->facts[i].strength)
            return false;
    for (int i = 0; i < a->nanchors; i++)
        if (strcmp(a->anchors[i].entity, b->anchors[i].entity) != 0 ||
            strcmp(a->anchors[i].function, b->anchors[i].function) != 0 ||
            a->anchors[i].point.x != b->anchors[i].point.x || a->anchors[i].point.y != b->anchors[i].point.y)
            return false;
    for (int i = 0; i < a->room_polygon.n; i++)
        if (a->room_polygon.v[i].x != b->room_polygon.v[i].x || a->room_polygon.v[i].y != b->room_polygon.v[i].y)
            return false;
    return true;
}

int main(int argc, char **argv)
{
    const char *path = NULL;
    bool bad_first = false;
    double timeout = 20;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--world") == 0 && i + 1 < argc)
            path = argv[++i];
        else if (strcmp(argv[i], "--bad-first") == 0)
            bad_first = true;
        else if (strcmp(argv[i], "--timeout") == 0 && i + 1 < argc)
            timeout = atof(argv[++i]);
        else {
            bool help = strcmp(argv[i], "--help") == 0;
            fprintf(help ? stdout : stderr, "usage: cdsr-qsr-probe --world FILE [--bad-first] [--timeout S]\n");
            return help ? 0 : 2;
        }
    }
    if (!path) {
        fprintf(stderr, "cdsr-qsr-probe: --world FILE is required\n");
        return 2;
    }
    char err[CDSR_WORLD_ERROR_MAX];
    cdsr_world_t *w = NULL;
    if (cdsr_world_load(path, &w, err) != CDSR_WORLD_OK) {
        fprintf(stderr, "cdsr-qsr-probe: %s\n", err);
        return 2;
    }
    cdsr_map_t *map = cdsr_map_new();
    if (cdsr_map_from_world(map, w) != 0) {
        fprintf(stderr, "cdsr-qsr-probe: %s exceeds a map bound\n", path);
        return 2;
    }
    static cdsr_map_segment_t segs[CDSR_MAP_MAX_SEGMENTS];
    static cdsr_map_object_msg_t objs[CDSR_MAP_MAX_OBJECTS];
    static double fx[CDSR_MAP_MAX_OBJECTS][CDSR_MAP_FOOTPRINT_MAX], fy[CDSR_MAP_MAX_OBJECTS][CDSR_MAP_FOOTPRINT_MAX];
    cdsr_map_msg_t msg;
    map_to_msg(map, &msg, segs, objs, fx, fy);
    msg.utime = 4242;

    probe_t p = {.invalid = -1};
    cdsr_case_init(&p.got);
    lcm_t *lcm = lcm_create(NULL);
    if (!lcm) {
        fprintf(stderr, "cdsr-qsr-probe: no LCM\n");
        return 2;
    }
    cdsr_qsr_case_t_subscription_t *sub_case = cdsr_qsr_case_t_subscribe(lcm, "QSR_CASE", on_case, &p);
    cdsr_status_t_subscription_t *sub_status = cdsr_status_t_subscribe(lcm, "CDSR_STATUS", on_status, &p);
    double start = now_s(), next = start, received_at = 0;
    while (now_s() - start < timeout) {
        if (p.heard && !p.received && now_s() >= next) {
            /* Before every good one: the first may go out before cdsr-qsr
             * has subscribed, and then so does its good MAP. */
            if (bad_first) {
                double keep = objs[0].x;
                objs[0].x = NAN;
                cdsr_map_msg_t_publish(lcm, "MAP", &msg);
                objs[0].x = keep;
            }
            cdsr_map_msg_t_publish(lcm, "MAP", &msg);
            next = now_s() + 0.3;
        }
        if (p.received && received_at == 0)
            received_at = now_s();
        /* After the case, wait for a heartbeat that counts the bad MAP. */
        if (p.received && (!bad_first || p.invalid >= 1 || now_s() - received_at > 3))
            break;
        int fd = lcm_get_fileno(lcm);
        fd_set fds;
        FD_ZERO(&fds);
        FD_SET(fd, &fds);
        struct timeval tv = {0, 50000};
        if (select(fd + 1, &fds, NULL, NULL, &tv) > 0)
            lcm_handle(lcm);
    }
    cdsr_qsr_options_t opt;
    cdsr_qsr_options_from_world(&opt, w);
    cdsr_case_t want;
    cdsr_case_init(&want);
    char qerr[CDSR_QSR_ERROR_MAX];
    if (cdsr_qsr_extract(map, &opt, &want, NULL, qerr) != 0)
        fprintf(stderr, "cdsr-qsr-probe: library: %s\n", qerr);
    printf("received %d\n", p.received);
    printf("valid %d\n", p.valid);
    printf("utime %lld\n", (long long)p.utime);
    printf("facts %d\n", p.got.nfacts);
    printf("anchors %d\n", p.got.nanchors);
    printf("entities %d\n", p.nentities);
    printf("room_points %d\n", p.got.room_polygon.n);
    printf("want_facts %d\n", want.nfacts);
    bool same = p.received && same_case(&p.got, &want);
    printf("same %d\n", same);
    /* For a failing test: both cases as text, to diff. */
    const char *dump = getenv("CDSR_PROBE_DUMP");
    if (!same && dump) {
        char name[512];
        snprintf(name, sizeof name, "%s.got", dump);
        FILE *f = fopen(name, "w");
        if (f) {
            cdsr_case_write(&p.got, f);
            fclose(f);
        }
        snprintf(name, sizeof name, "%s.want", dump);
        if ((f = fopen(name, "w"))) {
            cdsr_case_write(&want, f);
            fclose(f);
        }
    }
    printf("invalid %lld\n", p.invalid);
    cdsr_qsr_case_t_unsubscribe(lcm, sub_case);
    cdsr_status_t_unsubscribe(lcm, sub_status);
    lcm_destroy(lcm);
    cdsr_case_clear(&p.got);
    cdsr_case_clear(&want);
    cdsr_map_free(map);
    cdsr_world_free(w);
    return p.received ? 0 : 1;
}
