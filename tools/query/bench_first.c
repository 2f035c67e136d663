/* cdsr-bench-first: the first answer to a query about a newly seen room,
 * through the bus from a query to cdsr-sme's answer (issue 19).
 *
 *   dataset   for every room R of the dataset's library, a cdsr-sme with that
 *             library and --exclude-base R (R and its turned and mirrored
 *             copies are never its own base, as in the evaluation) is sent R's
 *             case (QSR_CASE: the room as perceived from its true geometry,
 *             the library entry without its regions) and asked for every
 *             region type R was taught: each is a first query (its answer
 *             not cached), and the first of them the room's first
 *             (query_room_first_*: none of R's matches made yet; the
 *             others read their regions off the matches it made). Then the
 *             last one again (the cached repeat),
 *             interleaved with bare PING/PONG round trips on the same bus.
 *   1000      one cdsr-sme with the 1,000-room library (make gen-libraries)
 *             asked the same about the first rooms of the dataset; its peak
 *             resident memory (VmHWM), its resident memory then (VmRSS,
 *             the measure of issue 19's "41 MB with 18 after 4,000 queries")
 *             and after 1.6 s without a request (once it gave back the
 *             memory its matches freed: --idle-release-ms).
 *   mac       the MAC ranking alone over the 1,000-room library, in process.
 *
 * Prints `name value unit` lines; a part whose library is missing prints a
 * comment line instead. */
#include <errno.h>
#include <limits.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "bench_bus.h"
#include "cdsr_ping_t.h"
#include "cdsr_qsr_case_t.h"
#include "cdsr_region_query_t.h"
#include "case_msg.h"
#include "runtime.h"
#include "services/sme/library/library.h"
#include "services/sme/transfer/retrieve.h"

#define MAX_SAMPLES 4096
#define ROOMS_1000 6    /* dataset rooms asked of the 1,000-room library */
#define REPEATS 50      /* cached repeats (and PINGs) per room */
#define MAC_ROUNDS 20   /* rankings per dataset room over the 1,000 */

static const char *retrieve; /* cdsr-sme --retrieve, NULL: its default */
static bool each;             /* --each: every first answer's time on stderr */

typedef struct {
    lcm_t *l;
    waiter_t w;
    int64_t id;
    const char *url;
} bus_t;

/* One query about the current room; its round trip in us, or -1 (lost or
 * not ok: status in *status). */
static int64_t ask(bus_t *b, const char *type, int64_t timeout_us, int *status)
{
    cdsr_region_query_t q = {.query_id = b->id, .request = CDSR_REGION_QUERY_T_FIND, .region_type = (char *)type,
                             .base_room = "", .target = {.room = ""}};
    b->w = (waiter_t){.want = b->id++};
    int64_t t0 = cdsr_bench_mono_us();
    cdsr_region_query_t_publish(b->l, "REGION_QUERY", &q);
    int rc = cdsr_bench_wait_for(b->l, &b->w, timeout_us);
    *status = b->w.got ? b->w.status : -1;
    return rc == 0 ? cdsr_bench_mono_us() - t0 : -1;
}

static int64_t ping(bus_t *b)
{
    cdsr_ping_t p = {.utime = cdsr_bench_mono_us(), .seq = b->id};
    b->w = (waiter_t){.want = b->id++};
    int64_t t0 = cdsr_bench_mono_us();
    cdsr_ping_t_publish(b->l, "PING", &p);
    return cdsr_bench_wait_for(b->l, &b->w, 1000000) == 0 ? cdsr_bench_mono_us() - t0 : -1;
}

/* A cdsr-sme on the bus with lib (excluding exclude when not NULL), up
 * when it answers a query: its pid, or -1. */
static pid_t start_sme(bus_t *b, const char *sme, const char *lib, const char *exclude)
{
    char *argv[12] = {(char *)sme, "--library", (char *)lib, "--lcm-url", (char *)b->url, "--log-level", "warn"};
    int n = 7;
    if (exclude) {
        argv[n++] = "--exclude-base";
        argv[n++] = (char *)exclude;
    }
    if (retrieve) {
        argv[n++] = "--retrieve";
        argv[n++] = (char *)retrieve;
    }
    argv[n] = NULL;
    pid_t pid = cdsr_bench_spawn(argv);
    for (int tries = 0; pid > 0 && tries < 1200; tries++) {
        int st;
        if (ask(b, "NoSuchRegion", 100000, &st) >= 0)
            return pid;
        if (waitpid(pid, &st, WNOHANG) == pid)
            return -1;
    }
    return -1;
}

static void stop(pid_t pid)
{
    if (pid > 0) {
        kill(pid, SIGTERM);
        waitpid(pid, NULL, 0);
    }
}

/* Sends room e as the current room and asks each of its region types
 * once, first answers into first[], the room's first one (its first
 * region type: nothing of the room matched yet) also into room[]; 0, or
 * -1 when one failed. */
static int ask_room(bus_t *b, const cdsr_library_entry_t *e, int64_t *first, int *nfirst, int64_t *room, int *nroom)
{
    cdsr_qsr_case_t tm;
    char err[CDSR_CASE_ERROR_MAX];
    if (cdsr_case_to_msg(e->room, cdsr_runtime_now_us(), &tm, err) != 0) {
        fprintf(stderr, "cdsr-bench-first: %s: %s\n", e->name, err);
        return -1;
    }
    /* The bus keeps one publisher's order: the case is handled first. */
    cdsr_qsr_case_t_publish(b->l, "QSR_CASE", &tm);
    cdsr_case_msg_free(&tm);
    for (int k = 0; k < e->nregions && *nfirst < MAX_SAMPLES; k++) {
        /* a type taught twice (library.h's teachings) is one question */
        if (cdsr_library_entry_region(e, e->regions[k].type) != &e->regions[k])
            continue;
        int st;
        int64_t us = ask(b, e->regions[k].type, 600 * 1000000LL, &st);
        if (us < 0 || st != 0) {
            fprintf(stderr, "cdsr-bench-first: %s %s: %s (status %d)\n", e->name, e->regions[k].type,
                    us < 0 ? "no answer" : "not ok", st);
            if (us < 0)
                return -1;
            continue;
        }
        if (each)
            fprintf(stderr, "# %s %s %.1f ms%s\n", e->name, e->regions[k].type, us / 1000.0,
                    k == 0 ? " (room first)" : "");
        if (k == 0 && *nroom < MAX_SAMPLES)
            room[(*nroom)++] = us;
        first[(*nfirst)++] = us;
    }
    return 0;
}

/* A figure of /proc/PID/status in kB ("VmHWM:", the peak resident set,
 * or "VmRSS:", the resident set now), or -1. */
static long status_kb(pid_t pid, const char *field)
{
    char path[64], line[256];
    size_t n = strlen(field);
    snprintf(path, sizeof path, "/proc/%d/status", (int)pid);
    FILE *f = fopen(path, "r");
    long kb = -1;
    while (f && fgets(line, sizeof line, f))
        if (strncmp(line, field, n) == 0)
            kb = strtol(line + n, NULL, 10);
    if (f)
        fclose(f);
    return kb;
}

static bool has_type(const cdsr_library_entry_t *e, void *user) { return cdsr_library_entry_region(e, user) != NULL; }

int main(int argc, char **argv)
{
    const char *data = "data/library", *big = "build/gen/library-1000";
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--help") == 0) {
            printf("usage: cdsr-bench-first [--library DIR] [--library-1000 DIR] [--retrieve all|K] [--each]\n"
                   "Times first answers through the bus (cdsr-query's path) to cdsr-sme (next\n"
                   "to this program): every instance of the dataset's library (default %s),\n"
                   "each room excluded from its own bases; %d of its rooms against the\n"
                   "1,000-room library (default %s, `make gen-libraries`); the cached\n"
                   "repeat against bare PING/PONG; MAC's ranking alone. Prints name value\n"
                   "unit lines. --retrieve goes to cdsr-sme; --each also prints every first\n"
                   "answer's time on stderr (\"# room type ms\").\nExit status: 0 measured; 1 a process did not come up or answer.\n",
                   data, ROOMS_1000, big);
            return 0;
        }
        if (i + 1 < argc && strcmp(argv[i], "--library") == 0)
            data = argv[++i];
        else if (i + 1 < argc && strcmp(argv[i], "--library-1000") == 0)
            big = argv[++i];
        else if (strcmp(argv[i], "--each") == 0)
            each = true;
        else if (i + 1 < argc && strcmp(argv[i], "--retrieve") == 0)
            retrieve = argv[++i];
        else {
            fprintf(stderr, "cdsr-bench-first: unknown option %s (--help)\n", argv[i]);
            return 2;
        }
    }
    cdsr_library_t lib, lib1000;
    cdsr_library_init(&lib);
    cdsr_library_init(&lib1000);
    char err[CDSR_LIBRARY_ERROR_MAX];
    if (cdsr_library_load(&lib, data, err, sizeof err) != CDSR_LIBRARY_OK || lib.nentries == 0) {
        fprintf(stderr, "cdsr-bench-first: %s: %s\n", data, lib.nentries ? err : "no rooms");
        return 1;
    }
    char sme[PATH_MAX], url[CDSR_URL_MAX];
    snprintf(sme, sizeof sme, "%s", argv[0]);
    char *slash = strrchr(sme, '/');
    snprintf(slash ? slash + 1 : sme, sizeof sme - (size_t)(slash ? slash + 1 - sme : 0), "cdsr-sme");
    cdsr_bench_private_url(url, sizeof url);
    bus_t b = {.l = lcm_create(url), .id = 1, .url = url};
    pid_t ponger = fork();
    if (ponger == 0)
        cdsr_bench_pong_loop(url);
    int status = 1;
    if (!b.l || ponger < 0) {
        fprintf(stderr, "cdsr-bench-first: cannot start (bus %s)\n", url);
        goto out;
    }
    lcm_subscribe(b.l, "REGION_RESULT", cdsr_bench_on_result, &b.w);
    lcm_subscribe(b.l, "PONG", cdsr_bench_on_pong, &b.w);
    static int64_t first[MAX_SAMPLES], room[MAX_SAMPLES], rep[MAX_SAMPLES], pings[MAX_SAMPLES];
    int nfirst = 0, nroom = 0, nrep = 0, nping = 0;
    for (int i = 0; i < lib.nentries; i++) {
        const cdsr_library_entry_t *e = lib.entries[i];
        pid_t pid = start_sme(&b, sme, data, e->name);
        if (pid < 0) {
            fprintf(stderr, "cdsr-bench-first: cdsr-sme (%s) did not come up on %s\n", sme, url);
            goto out;
        }
        int rc = ask_room(&b, e, first, &nfirst, room, &nroom);
        for (int k = 0; rc == 0 && e->nregions > 0 && k < REPEATS && nrep < MAX_SAMPLES; k++) {
            int st;
            int64_t p = ping(&b), q = ask(&b, e->regions[e->nregions - 1].type, 1000000, &st);
            if (p >= 0)
                pings[nping++] = p;
            if (q >= 0 && st == 0)
                rep[nrep++] = q;
        }
        stop(pid);
        if (rc != 0)
            goto out;
    }
    if (nfirst > 0) {
        printf("query_first_ms_p50 %.1f ms\n", cdsr_bench_pct(first, nfirst, 0.5) / 1000);
        printf("query_first_ms_p99 %.1f ms\n", cdsr_bench_pct(first, nfirst, 0.99) / 1000);
        printf("query_first_n %d instances\n", nfirst);
        printf("query_room_first_ms_p50 %.1f ms\n", cdsr_bench_pct(room, nroom, 0.5) / 1000);
        printf("query_room_first_ms_p99 %.1f ms\n", cdsr_bench_pct(room, nroom, 0.99) / 1000);
        printf("query_room_first_n %d rooms\n", nroom);
    }
    if (nrep > 0 && nping > 0) {
        double r50 = cdsr_bench_pct(rep, nrep, 0.5), l50 = cdsr_bench_pct(pings, nping, 0.5);
        printf("query_repeat_us_p50 %.1f us\n", r50);
        printf("lcm_roundtrip_us_p50_first %.1f us\n", l50);
        printf("query_repeat_over_lcm_p50 %.2f ratio\n", r50 / l50);
    }

    int64_t t0 = cdsr_bench_mono_us();
    if (cdsr_library_load(&lib1000, big, err, sizeof err) != CDSR_LIBRARY_OK || lib1000.nentries == 0) {
        printf("# cdsr-bench-first: no 1,000-room library at %s (make gen-libraries): %s\n", big,
               lib1000.nentries ? err : "no rooms");
        status = 0;
        goto out;
    }
    double load_ms = (cdsr_bench_mono_us() - t0) / 1000.0;
    /* MAC alone: the index once (as cdsr-sme builds it at its first query), then rankings. */
    cdsr_retrieve_index_t *x = cdsr_retrieve_index_new();
    cdsr_retrieve_hit_t *hits = malloc((size_t)lib1000.nentries * sizeof *hits);
    t0 = cdsr_bench_mono_us();
    if (!x || !hits || cdsr_retrieve_index_sync(x, &lib1000) != 0) {
        fprintf(stderr, "cdsr-bench-first: out of memory\n");
        cdsr_retrieve_index_free(x);
        free(hits);
        goto out;
    }
    double index_ms = (cdsr_bench_mono_us() - t0) / 1000.0;
    static int64_t mac[MAX_SAMPLES];
    int nmac = 0;
    for (int i = 0; i < lib.nentries && nmac + MAC_ROUNDS <= MAX_SAMPLES; i++) {
        const cdsr_library_entry_t *e = lib.entries[i];
        if (e->nregions == 0)
            continue;
        for (int k = 0; k < MAC_ROUNDS; k++) {
            t0 = cdsr_bench_mono_us();
            cdsr_retrieve_vec_t *tv = cdsr_retrieve_vec_new(e->room);
            int n = tv ? cdsr_retrieve_rank(x, &lib1000, tv, has_type, e->regions[0].type, hits, lib1000.nentries)
                       : -1;
            cdsr_retrieve_vec_free(tv);
            if (n >= 0)
                mac[nmac++] = cdsr_bench_mono_us() - t0;
        }
    }
    cdsr_retrieve_index_free(x);
    free(hits);
    printf("library_load_ms_1000 %.0f ms\n", load_ms);
    printf("mac_index_ms_1000 %.1f ms\n", index_ms);
    if (nmac > 0)
        printf("mac_us_1000 %.0f us\n", cdsr_bench_pct(mac, nmac, 0.5));

    pid_t pid = start_sme(&b, sme, big, NULL);
    if (pid < 0) {
        fprintf(stderr, "cdsr-bench-first: cdsr-sme did not come up with %s\n", big);
        goto out;
    }
    static int64_t first1000[MAX_SAMPLES], room1000[MAX_SAMPLES];
    int n1000 = 0, nroom1000 = 0, rc = 0;
    for (int i = 0; i < lib.nentries && i < ROOMS_1000 && rc == 0; i++)
        rc = ask_room(&b, lib.entries[i], first1000, &n1000, room1000, &nroom1000);
    long kb = status_kb(pid, "VmHWM:"), now_kb = status_kb(pid, "VmRSS:");
    /* Quiet for longer than cdsr-sme's --idle-release-ms (1 s): what it
     * holds between bursts of requests. */
    usleep(1600 * 1000);
    long idle_kb = status_kb(pid, "VmRSS:");
    stop(pid);
    if (rc != 0)
        goto out;
    if (n1000 > 0)
        printf("query_first_ms_p50_1000 %.1f ms\n", cdsr_bench_pct(first1000, n1000, 0.5) / 1000);
    if (nroom1000 > 0)
        printf("query_room_first_ms_p50_1000 %.1f ms\n", cdsr_bench_pct(room1000, nroom1000, 0.5) / 1000);
    if (kb > 0)
        printf("sme_peak_rss_mb_1000 %.1f MB\n", kb / 1024.0);
    if (now_kb > 0)
        printf("sme_rss_mb_1000 %.1f MB\n", now_kb / 1024.0);
    if (idle_kb > 0)
        printf("sme_idle_rss_mb_1000 %.1f MB\n", idle_kb / 1024.0);
    status = 0;
out:
    if (ponger > 0) {
        kill(ponger, SIGKILL);
        waitpid(ponger, NULL, 0);
    }
    if (b.l)
        lcm_destroy(b.l);
    cdsr_library_free(&lib);
    cdsr_library_free(&lib1000);
    return status;
}
