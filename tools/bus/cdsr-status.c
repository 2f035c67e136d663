/* cdsr-status: listens to the CDSR_STATUS heartbeats and prints one line per
 * process heard (by name, host and pid: a bus spans computers), or waits
 * until named processes have all been heard. The launcher uses it for
 * `status` and to know a service is up. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "cdsr_sim_status_t.h"
#include "cdsr_status_t.h"
#include "runtime.h"
#include "validate.h"

#define MAX_SERVICES 32

typedef struct {
    cdsr_runtime_t *rt;
    int nheard;
    cdsr_status_t heard[MAX_SERVICES];
    char names[MAX_SERVICES][64];
    char hosts[MAX_SERVICES][64];
    char errors[MAX_SERVICES][256];
    int tour_done;
    int show_progress;
} status_state_t;

static void on_status(status_state_t *st, const cdsr_status_t *m)
{
    int i = 0;
    while (i < st->nheard && (strcmp(st->names[i], m->name) != 0 || strcmp(st->hosts[i], m->host) != 0 ||
                              st->heard[i].pid != m->pid))
        i++;
    if (i == st->nheard) {
        if (st->nheard == MAX_SERVICES)
            return;
        st->nheard++;
    }
    st->heard[i] = *m;
    snprintf(st->names[i], sizeof st->names[i], "%s", m->name);
    snprintf(st->hosts[i], sizeof st->hosts[i], "%s", m->host);
    snprintf(st->errors[i], sizeof st->errors[i], "%s", m->last_error);
    st->heard[i].name = st->names[i];
    st->heard[i].host = st->hosts[i];
    st->heard[i].last_error = st->errors[i];
}

CDSR_RUNTIME_HANDLER(handle_status, cdsr_status_t, status_state_t, cdsr_validate_status, on_status)

static void on_sim_status(status_state_t *st, const cdsr_sim_status_t *m)
{
    static const char *const states[] = {"waiting", "running", "paused", "done", "teleop"};
    if (st->show_progress)
        fprintf(stderr, "\rtour %5.1f%%  waypoint %d/%d  scans %lld  sim time %.1f s  %-8s", 100.0 * m->progress,
                m->waypoint, m->nwaypoints, (long long)m->scans, m->utime / 1e6, states[m->state]);
    if (m->state == CDSR_SIM_STATUS_T_DONE)
        st->tour_done = 1;
}

CDSR_RUNTIME_HANDLER(handle_sim_status, cdsr_sim_status_t, status_state_t, cdsr_validate_sim_status, on_sim_status)

/* want is NAME (on any host) or NAME@HOST. */
static int heard(const status_state_t *st, const char *want)
{
    const char *at = strchr(want, '@');
    size_t len = at ? (size_t)(at - want) : strlen(want);
    for (int i = 0; i < st->nheard; i++)
        if (strlen(st->names[i]) == len && strncmp(st->names[i], want, len) == 0 &&
            (!at || strcmp(st->hosts[i], at + 1) == 0))
            return 1;
    return 0;
}

static void usage(FILE *f)
{
    fprintf(f,
            "usage: cdsr-status [--seconds S] [--wait NAME[,NAME...] [--timeout S]] [options]\n"
            "Listens to CDSR_STATUS and prints one line per process heard:\n"
            "  NAME pid PID host HOST uptime S rss KB in N out N invalid N dropped N [error: ...]\n"
            "(dropped: messages the process knows were lost on the way, by gaps in a\n"
            "stream's sequence numbers)\n"
            "  --seconds S   how long to listen (default 1.5)\n"
            "  --wait NAMES  stop as soon as every named process has been heard; a name\n"
            "                may be NAME@HOST (that host's, by its heartbeat)\n"
            "  --timeout S   with --wait: give up after S seconds (default 10)\n"
            "  --quiet       print nothing (use the exit code)\n"
            "  --wait-tour   show the simulator's tour progress (SIM_STATUS) on stderr and\n"
            "                stop when the tour is done (or after --timeout, default 10)\n"
            "  --name NAME   the name of its own heartbeat, not listed (default cdsr-status;\n"
            "                another lets one cdsr-status be watched by another)\n"
            "exit codes: 0 heard what was asked for, 1 a --wait name was not heard or\n"
            "            the tour did not finish in time,\n"
            "            2 bad usage, 4 the bus could not be opened\n%s",
            cdsr_runtime_options_help());
}

typedef struct {
    status_state_t *st;
    double deadline_s;
    char *wait[MAX_SERVICES];
    int nwait;
    int wait_tour;
    int64_t start_us;
} tick_state_t;

static int tick(void *user, int64_t now_us)
{
    tick_state_t *t = user;
    if (t->wait_tour && t->st->tour_done)
        return 1;
    if (t->nwait > 0) {
        int all = 1;
        for (int i = 0; i < t->nwait; i++)
            all &= heard(t->st, t->wait[i]);
        if (all)
            return 1;
    }
    return (now_us - t->start_us) / 1e6 >= t->deadline_s;
}

int main(int argc, char **argv)
{
    cdsr_runtime_options_t opt;
    char err[512];
    int rc = cdsr_runtime_main_start("cdsr-status", &opt, &argc, argv, usage);
    if (rc >= 0)
        return rc;
    double seconds = 1.5, timeout = 10.0;
    int quiet = 0, wait_tour = 0;
    char *wait_list = NULL;
    const char *name = "cdsr-status";
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--seconds") == 0 && i + 1 < argc)
            seconds = atof(argv[++i]);
        else if (strcmp(argv[i], "--timeout") == 0 && i + 1 < argc)
            timeout = atof(argv[++i]);
        else if (strcmp(argv[i], "--wait") == 0 && i + 1 < argc)
            wait_list = argv[++i];
        else if (strcmp(argv[i], "--quiet") == 0)
            quiet = 1;
        else if (strcmp(argv[i], "--wait-tour") == 0)
            wait_tour = 1;
        else if (strcmp(argv[i], "--name") == 0 && i + 1 < argc && argv[i + 1][0])
            name = argv[++i];
        else {
            fprintf(stderr, "cdsr-status: unknown argument '%s' (see --help)\n", argv[i]);
            return 2;
        }
    }
    if (!(seconds > 0) || !(timeout > 0)) {
        fprintf(stderr, "cdsr-status: --seconds and --timeout must be positive\n");
        return 2;
    }
    opt.log_level = CDSR_LOG_WARN;
    static status_state_t st;
    st.rt = cdsr_runtime_create(name, &opt, err, sizeof err);
    if (!st.rt) {
        fprintf(stderr, "cdsr-status: %s\n", err);
        return 4;
    }
    tick_state_t t = {.st = &st, .deadline_s = (wait_list || wait_tour) ? timeout : seconds, .wait_tour = wait_tour};
    st.show_progress = wait_tour && !quiet;
    for (char *save = NULL, *w = wait_list ? strtok_r(wait_list, ",", &save) : NULL; w && t.nwait < MAX_SERVICES;
         w = strtok_r(NULL, ",", &save))
        t.wait[t.nwait++] = w;
    cdsr_runtime_subscribe(st.rt, "CDSR_STATUS", handle_status, &st);
    if (wait_tour)
        cdsr_runtime_subscribe(st.rt, "SIM_STATUS", handle_sim_status, &st);
    /* The runtime's own heartbeat is not wanted from a listening tool. */
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    t.start_us = (int64_t)ts.tv_sec * 1000000 + ts.tv_nsec / 1000;
    cdsr_runtime_run(st.rt, tick, &t, 20);
    int missing = wait_tour && !st.tour_done;
    if (st.show_progress)
        fprintf(stderr, "\n");
    if (wait_tour) {
        if (!quiet && !st.tour_done)
            printf("the tour did not finish in %.0f s\n", timeout);
        cdsr_runtime_destroy(st.rt);
        return missing;
    }
    for (int i = 0; i < t.nwait; i++)
        if (!heard(&st, t.wait[i])) {
            missing = 1;
            if (!quiet)
                printf("%s not heard\n", t.wait[i]);
        }
    if (!quiet) {
        for (int i = 0; i < st.nheard; i++) {
            const cdsr_status_t *s = &st.heard[i];
            if (strcmp(s->name, name) == 0)
                continue;
            printf("%-10s pid %d host %s uptime %.1f s rss %lld kB in %lld out %lld invalid %lld dropped %lld%s%s\n",
                   s->name, s->pid, s->host, s->uptime_us / 1e6, (long long)s->rss_kb, (long long)s->msgs_in, (long long)s->msgs_out,
                   (long long)s->invalid, (long long)s->dropped, s->last_error[0] ? " error: " : "", s->last_error);
        }
    }
    cdsr_runtime_destroy(st.rt);
    return missing ? 1 : 0;
}
