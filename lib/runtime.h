/* The service runtime every cdsr process uses: common options, the LCM bus,
 * the 1 Hz CDSR_STATUS heartbeat (with the host's name), message counters, a main loop that ends
 * cleanly on SIGINT/SIGTERM, and subscriptions that decode and validate
 * before a handler sees a message.
 *
 * Typical main():
 *     cdsr_runtime_options_t opt;
 *     int rc = cdsr_runtime_parse_options(&opt, &argc, argv, err, sizeof err);
 *     ... (rc: 0 go on, CDSR_RUNTIME_HELP / _VERSION print and exit 0, -1 error)
 *     ... parse the service's own options from the argv that is left ...
 *     cdsr_runtime_t *rt = cdsr_runtime_create("cdsr-slam", &opt, err, sizeof err);
 *     cdsr_runtime_subscribe(rt, "LASER", on_laser, &state);
 *     cdsr_runtime_run(rt, tick, &state, 10);
 *     cdsr_runtime_destroy(rt);
 *
 * Ownership: cdsr_runtime_create() returns a runtime the caller destroys. */
#ifndef CDSR_RUNTIME_H
#define CDSR_RUNTIME_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include <lcm/lcm.h>

#include "cdsr_wire_schema.h"
#include "log.h"

#define CDSR_VERSION "0.1.0"
#define CDSR_DEFAULT_LCM_URL "udpm://239.255.76.67:7667?ttl=0"
/* Appended to a udpm URL that does not set it: the system default socket
 * buffer loses most of a burst of small messages here. */
#define CDSR_RECV_BUF_SIZE 4194304
#define CDSR_URL_MAX 512

enum { CDSR_RUNTIME_HELP = 1, CDSR_RUNTIME_VERSION = 2 };

typedef struct {
    char lcm_url[CDSR_URL_MAX];  /* resolved: --lcm-url, LCM_DEFAULT_URL, default */
    cdsr_log_level_t log_level;
} cdsr_runtime_options_t;

/* Takes --lcm-url URL, --log-level LEVEL, --help, --version (also as
 * --opt=value) out of argv, leaving the program name and every other
 * argument in order in argv[0..*argc-1]. Returns 0, CDSR_RUNTIME_HELP,
 * CDSR_RUNTIME_VERSION, or -1 with err naming the bad option. */
int cdsr_runtime_parse_options(cdsr_runtime_options_t *opt, int *argc, char **argv, char *err, size_t errlen);
/* The common start of a program's main(): cdsr_runtime_parse_options(),
 * then on --help usage(stdout), on --version "NAME VERSION", on a bad
 * option "NAME: why" on stderr; names the process's log either way.
 * Returns -1 when main should go on, else the exit code to return now
 * (0 after --help or --version, 2 for a bad option). */
int cdsr_runtime_main_start(const char *name, cdsr_runtime_options_t *opt, int *argc, char **argv,
                            void (*usage)(FILE *out));

/* The help text of the common options, for a program's --help. */
const char *cdsr_runtime_options_help(void);
/* The URL with recv_buf_size added when it is udpm and lacks it. */
void cdsr_runtime_url_resolve(const char *url, char *out, size_t outlen);

typedef struct cdsr_runtime cdsr_runtime_t;

/* Creates LCM; on failure returns NULL and err says why and, for udpm,
 * names the multicast route fix. Installs SIGINT/SIGTERM handlers. */
cdsr_runtime_t *cdsr_runtime_create(const char *name, const cdsr_runtime_options_t *opt, char *err, size_t errlen);
void cdsr_runtime_destroy(cdsr_runtime_t *rt);
lcm_t *cdsr_runtime_lcm(cdsr_runtime_t *rt);

/* Subscribes with an unbounded queue (a burst is never dropped by LCM). */
lcm_subscription_t *cdsr_runtime_subscribe(cdsr_runtime_t *rt, const char *channel, lcm_msg_handler_t handler, void *user);

void cdsr_runtime_count_in(cdsr_runtime_t *rt);
void cdsr_runtime_count_out(cdsr_runtime_t *rt);
/* A valid message numbered seq arrived on channel: a jump past the number
 * after the last one counts the numbers skipped as lost (the heartbeat's
 * dropped); a number not above the last starts the stream anew (its
 * publisher restarted), as does the first, and so does a jump of more than
 * CDSR_RUNTIME_GAP_MAX (no publisher of ours sends that many; the number is
 * another stream's, or garbage). A negative number is ignored. Tracks at
 * most 16 channels; further ones are not counted. Call it only once the
 * message is known valid: an invalid one's number says nothing of losses. */
#define CDSR_RUNTIME_GAP_MAX ((int64_t)INT32_MAX)
void cdsr_runtime_sequence(cdsr_runtime_t *rt, const char *channel, int64_t seq);
/* A message was dropped as invalid: counted, logged once per channel. */
void cdsr_runtime_invalid(cdsr_runtime_t *rt, const char *channel, const char *why);
/* Records the last error for the heartbeat and logs it. */
void cdsr_runtime_error(cdsr_runtime_t *rt, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

typedef struct {
    int64_t msgs_in, msgs_out, dropped, invalid;
} cdsr_runtime_counters_t;
cdsr_runtime_counters_t cdsr_runtime_counters(const cdsr_runtime_t *rt);

/* Handles messages until SIGINT/SIGTERM or cdsr_runtime_stop(); calls tick
 * (may be NULL) at least every tick_ms and publishes the heartbeat at 1 Hz.
 * A tick returning non-zero stops the loop. Returns 0, or -1 when LCM
 * failed. */
typedef int (*cdsr_runtime_tick_fn)(void *user, int64_t now_us);
int cdsr_runtime_run(cdsr_runtime_t *rt, cdsr_runtime_tick_fn tick, void *user, int tick_ms);
void cdsr_runtime_stop(cdsr_runtime_t *rt);
/* Publishes the heartbeat when one is due (1 Hz, as cdsr_runtime_run does),
 * handling no message: for long work before cdsr_runtime_run(), such as
 * cdsr-slam's checkpoint replay, so that the process is not taken for dead.
 * Cheap (a clock read) when none is due: call it as often as convenient. */
void cdsr_runtime_heartbeat(cdsr_runtime_t *rt);
bool cdsr_runtime_stopping(const cdsr_runtime_t *rt);

/* Wall clock in microseconds since the epoch (heartbeats, timing only:
 * pipeline data carries sim time). */
int64_t cdsr_runtime_now_us(void);

/* Defines `static void FN(const lcm_recv_buf_t *, const char *, void *)` that
 * checks and decodes TYPE (e.g. cdsr_laser_t) with cdsr_wire_decode(), drops
 * and counts a message that fails that or VALIDATE (int VALIDATE(const TYPE
 * *, char *why, size_t)), and otherwise calls HANDLE(STATE *state, const
 * TYPE *msg). STATE must have a member `cdsr_runtime_t *rt`. */
#define CDSR_RUNTIME_HANDLER(FN, TYPE, STATE, VALIDATE, HANDLE)                              \
    static void FN(const lcm_recv_buf_t *rbuf, const char *channel, void *user)              \
    {                                                                                        \
        STATE *state_ = user;                                                                \
        TYPE msg_;                                                                           \
        char why_[CDSR_WIRE_WHY_MAX] = "";                                                   \
        if (cdsr_wire_decode(&cdsr_wire_##TYPE, rbuf->data, rbuf->data_size, &msg_, why_,  \
                             sizeof why_) != 0) {                                            \
            cdsr_runtime_invalid(state_->rt, channel, why_);                                 \
            return;                                                                          \
        }                                                                                    \
        if (VALIDATE(&msg_, why_, sizeof why_) != 0) {                                       \
            cdsr_runtime_invalid(state_->rt, channel, why_);                                 \
        } else {                                                                             \
            cdsr_runtime_count_in(state_->rt);                                               \
            HANDLE(state_, &msg_);                                                           \
        }                                                                                    \
        cdsr_wire_cleanup(&cdsr_wire_##TYPE, &msg_);                                         \
    }

#endif
