/* The query benchmarks' bus side: waiting for a REGION_RESULT or a PONG by
 * id, a PING echo process, percentiles, starting a program. LCM only; no
 * allocation. */
#ifndef CDSR_BENCH_BUS_H
#define CDSR_BENCH_BUS_H

#include <lcm/lcm.h>
#include <stdint.h>
#include <sys/types.h>

typedef struct {
    int64_t want;
    int got;
    int status;
    int64_t sme_us;
} waiter_t;

int64_t cdsr_bench_mono_us(void);
/* LCM handlers: user is a waiter_t; a message that fails its check
 * (lib/wire.h) is not ours and is ignored. */
void cdsr_bench_on_result(const lcm_recv_buf_t *rb, const char *ch, void *u);
void cdsr_bench_on_pong(const lcm_recv_buf_t *rb, const char *ch, void *u);
/* Answers every PING on url with a PONG, forever (a child process's body). */
void cdsr_bench_pong_loop(const char *url);
/* Handles messages until w->got or timeout; 0 when it came. */
int cdsr_bench_wait_for(lcm_t *l, waiter_t *w, int64_t timeout_us);
/* The p-th quantile (0..1) of v[0..n-1], sorting v. */
double cdsr_bench_pct(int64_t *v, int n, double p);
/* argv[0] started as a child; its pid, or -1. */
pid_t cdsr_bench_spawn(char *const argv[]);
/* A private bus for one benchmark run. */
void cdsr_bench_private_url(char *url, size_t n);

#endif
