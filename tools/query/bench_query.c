/* cdsr-bench-query: the round trip of a region query over a real LCM bus to
 * a running cdsr-sme with a warm pipeline (its current room already
 * received), against the bare LCM round trip of a PING/PONG between two
 * processes on the same bus, measured interleaved in the same run. The
 * room is paper-size: a base of 8 desks (2 x 4) with its FrontRegion, a
 * target of 6 (2 x 3), as in the paper's worked example.
 *
 * Prints `name value unit` lines; the target is query p50 <= 2 x LCM p50. */
#include <errno.h>
#include <lcm/lcm.h>
#include <limits.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "bench_bus.h"
#include "bench_room.h"
#include "cdsr_ping_t.h"
#include "cdsr_qsr_case_t.h"
#include "cdsr_region_query_t.h"
#include "cdsr_region_result_t.h"
#include "case_msg.h"
#include "runtime.h"
#include "services/sme/library/library.h"
#include "services/sme/transfer_msg.h"

#define ROUNDS 400

int main(int argc, char **argv)
{
    if (argc > 1 && strcmp(argv[1], "--help") == 0) {
        printf("usage: cdsr-bench-query\n"
               "Starts cdsr-sme (next to this program) with a one-room library on a private bus,\n"
               "sends it the current room, then times %d region queries and %d bare PING/PONG\n"
               "round trips between two processes, interleaved. Prints name value unit lines.\n"
               "Exit status: 0 measured; 1 a process did not come up or answer.\n",
               ROUNDS, ROUNDS);
        return 0;
    }
    char dir[] = "/tmp/cdsr-bench-query-XXXXXX";
    if (!mkdtemp(dir)) {
        perror("mkdtemp");
        return 1;
    }
    char err[CDSR_LIBRARY_ERROR_MAX];
    /* two cases and an entry hold ~13 KB of polygons: not on the stack */
    cdsr_case_t *cases = calloc(2, sizeof *cases), *base = cases, *target = cases + 1;
    cdsr_library_entry_t *e = malloc(sizeof *e);
    if (!cases || !e) {
        fprintf(stderr, "cdsr-bench-query: out of memory\n");
        return 1;
    }
    if (cdsr_bench_classroom(base, 2, 4, "Desk", "Room3", "Group1", true) != 0 ||
        cdsr_bench_classroom(target, 2, 3, "TDesk", "Room7", "Group2", false) != 0) {
        fprintf(stderr, "cdsr-bench-query: the bench rooms exceed a bound\n");
        return 1;
    }
    cdsr_library_t lib;
    cdsr_library_init(&lib);
    snprintf(lib.dir, sizeof lib.dir, "%s", dir);
    if (cdsr_library_entry_from_case(e, "paper-top", base, err, sizeof err) != 0 ||
        cdsr_library_write_entry(&lib, e, err, sizeof err) != 0) {
        fprintf(stderr, "cdsr-bench-query: %s\n", err);
        return 1;
    }
    cdsr_library_entry_free(e);
    free(e);

    char url[CDSR_URL_MAX];
    cdsr_bench_private_url(url, sizeof url);
    char sme_path[PATH_MAX];
    snprintf(sme_path, sizeof sme_path, "%s", argv[0]);
    char *slash = strrchr(sme_path, '/');
    snprintf(slash ? slash + 1 : sme_path, sizeof sme_path - (size_t)(slash ? slash + 1 - sme_path : 0), "cdsr-sme");
    char *sme_argv[] = {sme_path, "--library", dir, "--lcm-url", url, "--log-level", "warn", NULL};
    pid_t sme = cdsr_bench_spawn(sme_argv);
    pid_t ponger = fork();
    if (ponger == 0)
        cdsr_bench_pong_loop(url);
    lcm_t *l = lcm_create(url);
    int status = 1;
    if (!l || sme < 0 || ponger < 0) {
        fprintf(stderr, "cdsr-bench-query: cannot start (bus %s)\n", url);
        goto out;
    }
    waiter_t w = {0};
    lcm_subscribe(l, "REGION_RESULT", cdsr_bench_on_result, &w);
    lcm_subscribe(l, "PONG", cdsr_bench_on_pong, &w);

    cdsr_qsr_case_t tm;
    if (cdsr_case_to_msg(target, cdsr_runtime_now_us(), &tm, err) != 0) {
        fprintf(stderr, "cdsr-bench-query: %s\n", err);
        goto out;
    }
    int64_t id = 1;
    /* Warm up: until cdsr-sme answers a FIND with ok, it has the room. */
    int warm = 0;
    for (int tries = 0; tries < 100 && !warm; tries++) {
        cdsr_qsr_case_t_publish(l, "QSR_CASE", &tm);
        cdsr_region_query_t q = {.query_id = id, .request = CDSR_REGION_QUERY_T_FIND, .region_type = "FrontRegion",
                                 .base_room = "", .target = {.room = ""}};
        w = (waiter_t){.want = id++};
        cdsr_region_query_t_publish(l, "REGION_QUERY", &q);
        if (cdsr_bench_wait_for(l, &w, 100000) == 0 && w.status == 0)
            warm = 1;
    }
    cdsr_case_msg_free(&tm);
    if (!warm) {
        fprintf(stderr, "cdsr-bench-query: cdsr-sme (%s) did not answer ok on %s\n", sme_path, url);
        goto out;
    }
    static int64_t q_rtt[ROUNDS], l_rtt[ROUNDS], s_us[ROUNDS];
    for (int i = 0; i < ROUNDS; i++) {
        cdsr_ping_t p = {.utime = cdsr_bench_mono_us(), .seq = id};
        w = (waiter_t){.want = id++};
        int64_t t0 = cdsr_bench_mono_us();
        cdsr_ping_t_publish(l, "PING", &p);
        if (cdsr_bench_wait_for(l, &w, 1000000) != 0) {
            fprintf(stderr, "cdsr-bench-query: PONG %d lost\n", i);
            goto out;
        }
        l_rtt[i] = cdsr_bench_mono_us() - t0;
        cdsr_region_query_t q = {.query_id = id, .request = CDSR_REGION_QUERY_T_FIND, .region_type = "FrontRegion",
                                 .base_room = "", .target = {.room = ""}};
        w = (waiter_t){.want = id++};
        t0 = cdsr_bench_mono_us();
        cdsr_region_query_t_publish(l, "REGION_QUERY", &q);
        if (cdsr_bench_wait_for(l, &w, 2000000) != 0 || w.status != 0) {
            fprintf(stderr, "cdsr-bench-query: query %d %s\n", i, w.got ? "failed" : "lost");
            goto out;
        }
        q_rtt[i] = cdsr_bench_mono_us() - t0;
        s_us[i] = w.sme_us;
    }
    double q50 = cdsr_bench_pct(q_rtt, ROUNDS, 0.5), q99 = cdsr_bench_pct(q_rtt, ROUNDS, 0.99);
    double l50 = cdsr_bench_pct(l_rtt, ROUNDS, 0.5), l99 = cdsr_bench_pct(l_rtt, ROUNDS, 0.99);
    double s50 = cdsr_bench_pct(s_us, ROUNDS, 0.5);
    printf("query_roundtrip_us_p50 %.1f us\n", q50);
    printf("query_roundtrip_us_p99 %.1f us\n", q99);
    printf("lcm_roundtrip_us_p50 %.1f us\n", l50);
    printf("lcm_roundtrip_us_p99 %.1f us\n", l99);
    printf("query_in_sme_us_p50 %.1f us\n", s50);
    printf("query_over_lcm_p50 %.2f ratio\n", q50 / l50);
    status = 0;
out:
    if (sme > 0) {
        kill(sme, SIGTERM);
        waitpid(sme, NULL, 0);
    }
    if (ponger > 0) {
        kill(ponger, SIGKILL);
        waitpid(ponger, NULL, 0);
    }
    if (l)
        lcm_destroy(l);
    char cmd[128];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    if (system(cmd) != 0)
        fprintf(stderr, "cdsr-bench-query: could not remove %s\n", dir);
    cdsr_case_clear(base);
    cdsr_case_clear(target);
    free(cases);
    return status;
}
