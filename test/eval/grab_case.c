/* cdsr-eval-grab-case: for the test that the LCM pipeline gives the case
 * cdsr-eval computes in process. Listens to QSR_CASE and SIM_STATUS, sends
 * SIM_CMD START once the simulator's status is heard (start it with
 * --no-autostart so no scan is missed), and when the tour is DONE, a
 * QSR_CASE of the tour's last scan has come (cdsr-slam flushes its last map
 * with that utime; on a loaded machine cdsr-qsr may be seconds behind) and
 * no new one for --settle seconds writes the last case (lib/case.h text)
 * to --out. --no-start only listens: the launcher's own start (the
 * simulator waits for the consumers' heartbeats) is what is tested.
 * Usage: cdsr-eval-grab-case --out FILE [--timeout S] [--settle S] [--no-start]
 * Exit 0 written, 1 timed out or no case, 2 bad usage. */
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <lcm/lcm.h>

#include "case.h"
#include "case_msg.h"
#include "cdsr_qsr_case_t.h"
#include "cdsr_sim_cmd_t.h"
#include "cdsr_sim_status_t.h"

typedef struct {
    cdsr_case_t kase;
    bool have_case, heard_sim, done;
    int64_t case_utime, done_utime;
    double last_case_s;
    long ncases;
} grab_t;

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + ts.tv_nsec * 1e-9;
}

static void on_case(const lcm_recv_buf_t *rbuf, const char *channel, const cdsr_qsr_case_t *m, void *user)
{
    (void)rbuf;
    (void)channel;
    grab_t *g = user;
    char err[512] = "";
    cdsr_case_t c;
    cdsr_case_init(&c);
    if (cdsr_case_from_msg(m, &c, err) != 0) {
        fprintf(stderr, "cdsr-eval-grab-case: bad QSR_CASE: %s\n", err);
        cdsr_case_clear(&c);
        cdsr_case_clear(&g->kase);
        g->have_case = false;
        return;
    }
    /* cdsr-qsr sends its last case again every 2 s (the same utime): that
     * is not a new one. A new map's case is, even with the same facts. */
    if (g->have_case && m->utime == g->case_utime && cdsr_case_equal(&c, &g->kase)) {
        cdsr_case_clear(&c);
        return;
    }
    cdsr_case_clear(&g->kase);
    g->kase = c;
    g->have_case = true;
    g->case_utime = m->utime;
    g->last_case_s = now_s();
    g->ncases++;
}

static void on_status(const lcm_recv_buf_t *rbuf, const char *channel, const cdsr_sim_status_t *m, void *user)
{
    (void)rbuf;
    (void)channel;
    grab_t *g = user;
    g->heard_sim = true;
    if (m->state == CDSR_SIM_STATUS_T_DONE) {
        g->done = true;
        g->done_utime = m->utime;
    }
}

int main(int argc, char **argv)
{
    const char *out = NULL;
    double timeout = 120, settle = 3;
    bool no_start = false;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--out") == 0 && i + 1 < argc) out = argv[++i];
        else if (strcmp(argv[i], "--timeout") == 0 && i + 1 < argc) timeout = atof(argv[++i]);
        else if (strcmp(argv[i], "--settle") == 0 && i + 1 < argc) settle = atof(argv[++i]);
        else if (strcmp(argv[i], "--no-start") == 0) no_start = true;
        else {
            bool help = !strcmp(argv[i], "--help") || !strcmp(argv[i], "-h");
            fprintf(help ? stdout : stderr,
                    "usage: cdsr-eval-grab-case --out FILE [--timeout S] [--settle S] [--no-start]\n"
                    "Starts the tour (unless --no-start: only listens), and when it is done and no new\n"
                    "QSR_CASE has come for S seconds writes the last case to FILE. Exit 0 written,\n"
                    "1 timed out or no case, 2 usage.\n");
            return help ? 0 : 2;
        }
    }
    if (!out) {
        fprintf(stderr, "usage: cdsr-eval-grab-case --out FILE [--timeout S] [--settle S] [--no-start]\n");
        return 2;
    }
    lcm_t *lcm = lcm_create(NULL);
    if (!lcm) {
        fprintf(stderr, "cdsr-eval-grab-case: lcm_create failed\n");
        return 1;
    }
    grab_t g;
    memset(&g, 0, sizeof g);
    cdsr_case_init(&g.kase);
    cdsr_qsr_case_t_subscription_t *sub_case = cdsr_qsr_case_t_subscribe(lcm, "QSR_CASE", on_case, &g);
    cdsr_sim_status_t_subscription_t *sub_status = cdsr_sim_status_t_subscribe(lcm, "SIM_STATUS", on_status, &g);
    double t0 = now_s(), last_start = 0;
    int rc = 1;
    bool started = no_start;
    while (now_s() - t0 < timeout) {
        lcm_handle_timeout(lcm, 100);
        /* START until the simulator is seen running (a command may be lost). */
        if (g.heard_sim && !started && now_s() - last_start > 0.5) {
            cdsr_sim_cmd_t cmd = {0, CDSR_SIM_CMD_T_START, 0, 0};
            cdsr_sim_cmd_t_publish(lcm, "SIM_CMD", &cmd);
            last_start = now_s();
        }
        if (g.ncases > 0 || g.done) started = true;
        /* The last scan is at most a laser period before the DONE status's time. */
        bool last = g.case_utime + 100000 >= g.done_utime;
        if (g.done && g.have_case && last && now_s() - g.last_case_s >= settle) {
            FILE *f = fopen(out, "w");
            if (f && cdsr_case_write(&g.kase, f) == 0 && fclose(f) == 0) {
                printf("cases %ld\nutime %lld\nfacts %d\nanchors %d\n", g.ncases, (long long)g.case_utime,
                       g.kase.nfacts, g.kase.nanchors);
                rc = 0;
            } else {
                fprintf(stderr, "cdsr-eval-grab-case: %s: cannot write\n", out);
            }
            break;
        }
    }
    if (rc) fprintf(stderr, "cdsr-eval-grab-case: no final case within %g s (sim heard %d, done %d, cases %ld)\n",
                    timeout, g.heard_sim, g.done, g.ncases);
    cdsr_case_clear(&g.kase);
    cdsr_qsr_case_t_unsubscribe(lcm, sub_case);
    cdsr_sim_status_t_unsubscribe(lcm, sub_status);
    lcm_destroy(lcm);
    return rc;
}
