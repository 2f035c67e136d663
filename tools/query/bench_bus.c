#include "bench_bus.h"

#include <stdio.h>
#include <stdlib.h>
#include <time.h>
#include <unistd.h>

#include "cdsr_ping_t.h"
#include "cdsr_region_result_t.h"
#include "runtime.h"

int64_t cdsr_bench_mono_us(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (int64_t)ts.tv_sec * 1000000 + ts.tv_nsec / 1000;
}


/* Every receive is checked before LCM's generated decoder runs (lib/wire.h);
 * a message that fails is not ours and is ignored. */
void cdsr_bench_on_result(const lcm_recv_buf_t *rb, const char *ch, void *u)
{
    (void)ch;
    waiter_t *w = u;
    cdsr_region_result_t m;
    char why[CDSR_WIRE_WHY_MAX];
    if (cdsr_wire_decode(&cdsr_wire_cdsr_region_result_t, rb->data, rb->data_size, &m, why, sizeof why) != 0)
        return;
    if (m.query_id == w->want) {
        w->got = 1;
        w->status = m.status;
        w->sme_us = m.elapsed_us;
    }
    cdsr_wire_cleanup(&cdsr_wire_cdsr_region_result_t, &m);
}

void cdsr_bench_on_pong(const lcm_recv_buf_t *rb, const char *ch, void *u)
{
    (void)ch;
    waiter_t *w = u;
    cdsr_ping_t m;
    char why[CDSR_WIRE_WHY_MAX];
    if (cdsr_wire_decode(&cdsr_wire_cdsr_ping_t, rb->data, rb->data_size, &m, why, sizeof why) != 0)
        return;
    if (m.seq == w->want)
        w->got = 1;
}

static void on_ping(const lcm_recv_buf_t *rb, const char *ch, void *u)
{
    (void)ch;
    cdsr_ping_t m;
    char why[CDSR_WIRE_WHY_MAX];
    if (cdsr_wire_decode(&cdsr_wire_cdsr_ping_t, rb->data, rb->data_size, &m, why, sizeof why) == 0)
        cdsr_ping_t_publish((lcm_t *)u, "PONG", &m);
}

/* The ponger: echoes every PING as a PONG until killed. */
void cdsr_bench_pong_loop(const char *url)
{
    lcm_t *l = lcm_create(url);
    if (!l)
        _exit(1);
    lcm_subscribe(l, "PING", on_ping, l);
    for (;;)
        lcm_handle(l);
}

int cdsr_bench_wait_for(lcm_t *l, waiter_t *w, int64_t timeout_us)
{
    int64_t end = cdsr_bench_mono_us() + timeout_us;
    while (!w->got) {
        int64_t left = end - cdsr_bench_mono_us();
        if (left <= 0)
            return -1;
        lcm_handle_timeout(l, (int)(left / 1000) + 1);
    }
    return 0;
}

static int cmp64(const void *a, const void *b)
{
    int64_t x = *(const int64_t *)a, y = *(const int64_t *)b;
    return (x > y) - (x < y);
}

double cdsr_bench_pct(int64_t *v, int n, double p)
{
    qsort(v, (size_t)n, sizeof *v, cmp64);
    int i = (int)(p * (n - 1) + 0.5);
    return (double)v[i];
}

pid_t cdsr_bench_spawn(char *const argv[])
{
    pid_t pid = fork();
    if (pid == 0) {
        execv(argv[0], argv);
        _exit(127);
    }
    return pid;
}

void cdsr_bench_private_url(char *url, size_t n)
{
    srand((unsigned)(getpid() ^ time(NULL)));
    snprintf(url, n, "udpm://239.255.76.67:%d?ttl=0&recv_buf_size=4194304", 20000 + rand() % 20000);
}
