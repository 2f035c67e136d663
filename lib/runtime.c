#include "runtime.h"

#include <errno.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/time.h>
#include <time.h>
#include <unistd.h>

#include "cdsr_status_t.h"

#define LOGGED_CHANNELS_MAX 32
#define SEQ_CHANNELS_MAX 16

struct cdsr_runtime {
    char name[64];
    char host[64];
    lcm_t *lcm;
    int64_t start_us;
    int64_t next_heartbeat_us;
    cdsr_runtime_counters_t counters;
    char last_error[256];
    /* Channels whose invalid messages were already logged: a bad publisher
     * must not flood stderr, but its first bad message must be seen. */
    char logged[LOGGED_CHANNELS_MAX][64];
    int nlogged;
    /* The last sequence number heard per channel, for the lost count. */
    struct {
        char channel[64];
        int64_t last;
    } seq[SEQ_CHANNELS_MAX];
    int nseq;
};

static volatile sig_atomic_t stop_requested;

static void on_signal(int sig)
{
    (void)sig;
    stop_requested = 1;
}

int64_t cdsr_runtime_now_us(void)
{
    struct timeval tv;
    gettimeofday(&tv, NULL);
    return (int64_t)tv.tv_sec * 1000000 + tv.tv_usec;
}

static int64_t monotonic_us(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (int64_t)ts.tv_sec * 1000000 + ts.tv_nsec / 1000;
}

const char *cdsr_runtime_options_help(void)
{
    return "common options:\n"
           "  --lcm-url URL      LCM bus (default: $LCM_DEFAULT_URL, else " CDSR_DEFAULT_LCM_URL ")\n"
           "  --log-level LEVEL  debug, info, warn or error (default info)\n"
           "  --help             this text\n"
           "  --version          the version\n";
}

void cdsr_runtime_url_resolve(const char *url, char *out, size_t outlen)
{
    if (strncmp(url, "udpm://", 7) != 0 || strstr(url, "recv_buf_size=")) {
        snprintf(out, outlen, "%s", url);
        return;
    }
    snprintf(out, outlen, "%s%crecv_buf_size=%d", url, strchr(url, '?') ? '&' : '?', CDSR_RECV_BUF_SIZE);
}

/* Matches "--name VALUE" and "--name=VALUE"; advances *i past what it took. */
static int take_value(const char *name, int argc, char **argv, int *i, const char **value)
{
    size_t n = strlen(name);
    const char *a = argv[*i];
    if (strncmp(a, name, n) != 0)
        return 0;
    if (a[n] == '=') {
        *value = a + n + 1;
        return 1;
    }
    if (a[n] != '\0')
        return 0;
    if (*i + 1 >= argc) {
        *value = NULL;
        return 1;
    }
    *value = argv[++*i];
    return 1;
}

int cdsr_runtime_parse_options(cdsr_runtime_options_t *opt, int *argc, char **argv, char *err, size_t errlen)
{
    memset(opt, 0, sizeof *opt);
    opt->log_level = CDSR_LOG_INFO;
    const char *env = getenv("LCM_DEFAULT_URL");
    const char *url = env && *env ? env : CDSR_DEFAULT_LCM_URL;
    int result = 0, out = 1;
    for (int i = 1; i < *argc; i++) {
        const char *value = NULL;
        if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
            result = CDSR_RUNTIME_HELP;
        } else if (strcmp(argv[i], "--version") == 0) {
            if (result == 0)
                result = CDSR_RUNTIME_VERSION;
        } else if (take_value("--lcm-url", *argc, argv, &i, &value)) {
            if (!value || !*value) {
                snprintf(err, errlen, "--lcm-url needs a URL");
                return -1;
            }
            url = value;
        } else if (take_value("--log-level", *argc, argv, &i, &value)) {
            int level = value ? cdsr_log_level_parse(value) : -1;
            if (level < 0) {
                snprintf(err, errlen, "--log-level takes debug, info, warn or error, not '%s'", value ? value : "");
                return -1;
            }
            opt->log_level = (cdsr_log_level_t)level;
        } else {
            argv[out++] = argv[i];
        }
    }
    *argc = out;
    argv[out] = NULL;
    if (strlen(url) >= CDSR_URL_MAX - 40) {
        snprintf(err, errlen, "--lcm-url is longer than %d characters", CDSR_URL_MAX - 40);
        return -1;
    }
    cdsr_runtime_url_resolve(url, opt->lcm_url, sizeof opt->lcm_url);
    return result;
}

int cdsr_runtime_main_start(const char *name, cdsr_runtime_options_t *opt, int *argc, char **argv,
                            void (*usage)(FILE *out))
{
    char err[256];
    int rc = cdsr_runtime_parse_options(opt, argc, argv, err, sizeof err);
    if (rc == CDSR_RUNTIME_HELP) {
        usage(stdout);
        return 0;
    }
    if (rc == CDSR_RUNTIME_VERSION) {
        printf("%s %s\n", name, CDSR_VERSION);
        return 0;
    }
    if (rc != 0) {
        fprintf(stderr, "%s: %s (see --help)\n", name, err);
        return 2;
    }
    cdsr_log_init(name, opt->log_level);
    return -1;
}

cdsr_runtime_t *cdsr_runtime_create(const char *name, const cdsr_runtime_options_t *opt, char *err, size_t errlen)
{
    cdsr_log_init(name, opt->log_level);
    cdsr_runtime_t *rt = calloc(1, sizeof *rt);
    if (!rt) {
        snprintf(err, errlen, "out of memory");
        return NULL;
    }
    snprintf(rt->name, sizeof rt->name, "%s", name);
    /* The heartbeat says which computer a service runs on; a name longer
     * than the field's bound is cut, not refused. */
    if (gethostname(rt->host, sizeof rt->host) != 0)
        snprintf(rt->host, sizeof rt->host, "unknown");
    rt->host[sizeof rt->host - 1] = '\0';
    rt->lcm = lcm_create(opt->lcm_url);
    if (!rt->lcm) {
        if (strncmp(opt->lcm_url, "udpm://", 7) == 0)
            snprintf(err, errlen,
                     "cannot create LCM on %s: multicast does not work on this host; "
                     "as root, add a route for it: ip route add 224.0.0.0/4 dev lo",
                     opt->lcm_url);
        else
            snprintf(err, errlen, "cannot create LCM on %s", opt->lcm_url);
        free(rt);
        return NULL;
    }
    rt->start_us = monotonic_us();
    rt->next_heartbeat_us = rt->start_us;
    stop_requested = 0;
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    signal(SIGPIPE, SIG_IGN);
    return rt;
}

void cdsr_runtime_destroy(cdsr_runtime_t *rt)
{
    if (!rt)
        return;
    lcm_destroy(rt->lcm);
    free(rt);
}

lcm_t *cdsr_runtime_lcm(cdsr_runtime_t *rt) { return rt->lcm; }

lcm_subscription_t *cdsr_runtime_subscribe(cdsr_runtime_t *rt, const char *channel, lcm_msg_handler_t handler, void *user)
{
    lcm_subscription_t *sub = lcm_subscribe(rt->lcm, channel, handler, user);
    if (sub)
        lcm_subscription_set_queue_capacity(sub, 0);
    return sub;
}

void cdsr_runtime_count_in(cdsr_runtime_t *rt) { rt->counters.msgs_in++; }
void cdsr_runtime_count_out(cdsr_runtime_t *rt) { rt->counters.msgs_out++; }

void cdsr_runtime_sequence(cdsr_runtime_t *rt, const char *channel, int64_t seq)
{
    if (seq < 0)
        return; /* not a number any publisher of ours sends */
    int i = 0;
    while (i < rt->nseq && strcmp(rt->seq[i].channel, channel) != 0)
        i++;
    if (i == rt->nseq) {
        if (rt->nseq == SEQ_CHANNELS_MAX)
            return;
        snprintf(rt->seq[i].channel, sizeof rt->seq[i].channel, "%s", channel);
        rt->nseq++;
    } else {
        /* Both numbers are non-negative, so the difference cannot overflow.
         * The bound keeps garbage from wrapping the counter negative, which
         * would make every heartbeat invalid to its receivers. */
        int64_t skipped = seq - rt->seq[i].last - 1;
        if (skipped > 0 && skipped <= CDSR_RUNTIME_GAP_MAX)
            rt->counters.dropped += skipped;
    }
    rt->seq[i].last = seq;
}

void cdsr_runtime_invalid(cdsr_runtime_t *rt, const char *channel, const char *why)
{
    rt->counters.invalid++;
    snprintf(rt->last_error, sizeof rt->last_error, "invalid message on %s: %s", channel, why);
    for (int i = 0; i < rt->nlogged; i++)
        if (strcmp(rt->logged[i], channel) == 0)
            return;
    if (rt->nlogged < LOGGED_CHANNELS_MAX)
        snprintf(rt->logged[rt->nlogged++], sizeof rt->logged[0], "%s", channel);
    CDSR_WARN("dropped an invalid message on %s: %s (further ones on this channel are counted, not logged)",
              channel, why);
}

void cdsr_runtime_error(cdsr_runtime_t *rt, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(rt->last_error, sizeof rt->last_error, fmt, ap);
    va_end(ap);
    CDSR_ERROR("%s", rt->last_error);
}

cdsr_runtime_counters_t cdsr_runtime_counters(const cdsr_runtime_t *rt) { return rt->counters; }

static int64_t resident_kb(void)
{
    FILE *f = fopen("/proc/self/statm", "r");
    long pages_total = 0, pages_resident = 0;
    if (!f)
        return 0;
    if (fscanf(f, "%ld %ld", &pages_total, &pages_resident) != 2)
        pages_resident = 0;
    fclose(f);
    return (int64_t)pages_resident * (sysconf(_SC_PAGESIZE) / 1024);
}

static void publish_heartbeat(cdsr_runtime_t *rt, int64_t now)
{
    cdsr_status_t s = {
        .utime = cdsr_runtime_now_us(),
        .name = rt->name,
        .host = rt->host,
        .pid = (int32_t)getpid(),
        .uptime_us = now - rt->start_us,
        .rss_kb = resident_kb(),
        .msgs_in = rt->counters.msgs_in,
        .msgs_out = rt->counters.msgs_out,
        .dropped = rt->counters.dropped,
        .invalid = rt->counters.invalid,
        .last_error = rt->last_error,
    };
    cdsr_status_t_publish(rt->lcm, "CDSR_STATUS", &s);
}

/* Publishes the heartbeat when one is due; returns the monotonic time. */
static int64_t heartbeat_if_due(cdsr_runtime_t *rt)
{
    int64_t now = monotonic_us();
    if (now >= rt->next_heartbeat_us) {
        publish_heartbeat(rt, now);
        rt->next_heartbeat_us += 1000000;
        if (rt->next_heartbeat_us < now)
            rt->next_heartbeat_us = now + 1000000;
    }
    return now;
}

void cdsr_runtime_heartbeat(cdsr_runtime_t *rt) { (void)heartbeat_if_due(rt); }

void cdsr_runtime_stop(cdsr_runtime_t *rt)
{
    (void)rt;
    stop_requested = 1;
}

bool cdsr_runtime_stopping(const cdsr_runtime_t *rt)
{
    (void)rt;
    return stop_requested != 0;
}

int cdsr_runtime_run(cdsr_runtime_t *rt, cdsr_runtime_tick_fn tick, void *user, int tick_ms)
{
    if (tick_ms <= 0)
        tick_ms = 100;
    int64_t next_tick = monotonic_us();
    CDSR_INFO("up (pid %d)", (int)getpid());
    while (!stop_requested) {
        int64_t now = heartbeat_if_due(rt);
        if (tick && now >= next_tick) {
            if (tick(user, now) != 0)
                break;
            next_tick = now + (int64_t)tick_ms * 1000;
        }
        int64_t wake = rt->next_heartbeat_us;
        if (tick && next_tick < wake)
            wake = next_tick;
        int wait_ms = (int)((wake - monotonic_us()) / 1000);
        if (wait_ms < 0)
            wait_ms = 0;
        if (wait_ms > 100)
            wait_ms = 100; /* notice a signal promptly */
        if (lcm_handle_timeout(rt->lcm, wait_ms) < 0 && errno != EINTR) {
            cdsr_runtime_error(rt, "LCM failed while handling messages");
            return -1;
        }
    }
    CDSR_INFO("stopping (in %lld, out %lld, invalid %lld)", (long long)rt->counters.msgs_in,
              (long long)rt->counters.msgs_out, (long long)rt->counters.invalid);
    return 0;
}
