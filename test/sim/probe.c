/* cdsr-sim-probe: listens to a running cdsr-sim for the bus tests, and can
 * play the consumer that acknowledges scans (POSE with each LASER's utime,
 * optionally after a delay, as a slow SLAM would). Ends when SIM_STATUS says
 * DONE, or after --timeout seconds, and prints `key value` lines.
 *
 * usage: cdsr-sim-probe [--ack] [--ack-delay-ms D] [--start] [--timeout S] [--lcm-url URL]
 * --start: send SIM_CMD START on the first WAITING status.
 * Exit: 0 DONE seen, 1 timed out, 2 bad usage or LCM failed. */
#include <math.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <lcm/lcm.h>

#include "cdsr_detections_t.h"
#include "cdsr_laser_t.h"
#include "cdsr_pose_t.h"
#include "cdsr_sim_cmd_t.h"
#include "cdsr_sim_status_t.h"
#include "cdsr_sim_truth_t.h"

typedef struct {
    lcm_t *lcm;
    bool ack;
    int ack_delay_ms;
    long laser, odom, truth, dets_msgs, dets, status, bad_step, odom_missing, truth_missing, dets_unmatched;
    int64_t first_utime, last_laser_utime, last_odom_utime, last_truth_utime, step;
    double rmin, rmax, rsum;
    long nreturns, nmax;
    int nranges;
    int state;
    double progress;
    bool done, send_start, started;
    int64_t status_scans;
    uint64_t digest;        /* FNV-1a over every LASER's ranges and ODOMETRY pose */
    double first_wall, last_wall;
} probe_t;

static double wall_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + ts.tv_nsec * 1e-9;
}

static void fnv(probe_t *p, const void *data, size_t n)
{
    const unsigned char *b = data;
    for (size_t i = 0; i < n; i++)
        p->digest = (p->digest ^ b[i]) * 0x100000001b3ULL;
}

static void on_laser(const lcm_recv_buf_t *rb, const char *ch, const cdsr_laser_t *m, void *u)
{
    (void)rb; (void)ch;
    probe_t *p = u;
    if (p->laser == 0) {
        p->first_utime = m->utime;
        p->first_wall = wall_s();
    } else {
        int64_t d = m->utime - p->last_laser_utime;
        if (p->step == 0)
            p->step = d;
        if (d != p->step)
            p->bad_step++;
    }
    if (p->last_odom_utime != m->utime)
        p->odom_missing++;
    p->last_wall = wall_s();
    p->nranges = m->nranges;
    for (int i = 0; i < m->nranges; i++) {
        if (m->ranges[i] >= m->range_max) {
            p->nmax++;
            continue;
        }
        p->rmin = fmin(p->rmin, m->ranges[i]);
        p->rmax = fmax(p->rmax, m->ranges[i]);
        p->rsum += m->ranges[i];
        p->nreturns++;
    }
    p->last_laser_utime = m->utime;
    p->laser++;
    fnv(p, &m->utime, sizeof m->utime);
    fnv(p, m->ranges, sizeof(float) * m->nranges);
    if (p->ack) {
        if (p->ack_delay_ms > 0) {
            struct timespec ts = {0, p->ack_delay_ms * 1000000L};
            nanosleep(&ts, NULL);
        }
        cdsr_pose_t pose = {.utime = m->utime};
        cdsr_pose_t_publish(p->lcm, "POSE", &pose);
    }
}

static void on_odom(const lcm_recv_buf_t *rb, const char *ch, const cdsr_pose_t *m, void *u)
{
    (void)rb; (void)ch;
    probe_t *p = u;
    p->odom++;
    p->last_odom_utime = m->utime;
    double v[3] = {m->x, m->y, m->theta};
    fnv(p, v, sizeof v);
}

static void on_truth(const lcm_recv_buf_t *rb, const char *ch, const cdsr_sim_truth_t *m, void *u)
{
    (void)rb; (void)ch;
    probe_t *p = u;
    p->truth++;
    if (m->utime != p->last_laser_utime)
        p->truth_missing++;
}

static void on_dets(const lcm_recv_buf_t *rb, const char *ch, const cdsr_detections_t *m, void *u)
{
    (void)rb; (void)ch;
    probe_t *p = u;
    p->dets_msgs++;
    p->dets += m->ndetections;
    if (m->utime != p->last_laser_utime)
        p->dets_unmatched++;
}

static void on_status(const lcm_recv_buf_t *rb, const char *ch, const cdsr_sim_status_t *m, void *u)
{
    (void)rb; (void)ch;
    probe_t *p = u;
    p->status++;
    p->state = m->state;
    p->progress = m->progress;
    p->status_scans = m->scans;
    if (p->send_start && !p->started && m->state == CDSR_SIM_STATUS_T_WAITING) {
        cdsr_sim_cmd_t cmd = {.command = CDSR_SIM_CMD_T_START};
        cdsr_sim_cmd_t_publish(p->lcm, "SIM_CMD", &cmd);
        p->started = true;
    }
    if (m->state == CDSR_SIM_STATUS_T_DONE)
        p->done = true;
}

int main(int argc, char **argv)
{
    static probe_t p;
    p.rmin = INFINITY;
    p.rmax = -INFINITY;
    p.state = -1;
    p.digest = 0xcbf29ce484222325ULL;
    double timeout = 60;
    const char *url = NULL;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--ack") == 0)
            p.ack = true;
        else if (strcmp(argv[i], "--start") == 0)
            p.send_start = true;
        else if (strcmp(argv[i], "--ack-delay-ms") == 0 && i + 1 < argc)
            p.ack_delay_ms = atoi(argv[++i]);
        else if (strcmp(argv[i], "--timeout") == 0 && i + 1 < argc)
            timeout = atof(argv[++i]);
        else if (strcmp(argv[i], "--lcm-url") == 0 && i + 1 < argc)
            url = argv[++i];
        else {
            bool help = strcmp(argv[i], "--help") == 0;
            fprintf(help ? stdout : stderr,
                    "usage: %s [--ack] [--ack-delay-ms D] [--start] [--timeout S] [--lcm-url URL]\n", argv[0]);
            return help ? 0 : 2;
        }
    }
    p.lcm = lcm_create(url);
    if (!p.lcm)
        return 2;
    cdsr_laser_t_subscription_t *sub_laser = cdsr_laser_t_subscribe(p.lcm, "LASER", on_laser, &p);
    cdsr_pose_t_subscription_t *sub_odom = cdsr_pose_t_subscribe(p.lcm, "ODOMETRY", on_odom, &p);
    cdsr_sim_truth_t_subscription_t *sub_truth = cdsr_sim_truth_t_subscribe(p.lcm, "SIM_TRUTH", on_truth, &p);
    cdsr_detections_t_subscription_t *sub_dets = cdsr_detections_t_subscribe(p.lcm, "DETECTIONS", on_dets, &p);
    cdsr_sim_status_t_subscription_t *sub_status = cdsr_sim_status_t_subscribe(p.lcm, "SIM_STATUS", on_status, &p);
    double end = wall_s() + timeout;
    while (!p.done && wall_s() < end)
        lcm_handle_timeout(p.lcm, 50);
    /* The last frame's messages may still be in flight behind DONE. */
    double drain = wall_s() + 0.2;
    while (wall_s() < drain)
        lcm_handle_timeout(p.lcm, 20);
    double sim_s = p.laser > 1 ? (p.last_laser_utime - p.first_utime) * 1e-6 : 0;
    printf("laser %ld\nodometry %ld\ntruth %ld\ndetections_msgs %ld\ndetections %ld\nstatus %ld\n", p.laser,
           p.odom, p.truth, p.dets_msgs, p.dets, p.status);
    printf("nranges %d\nstep_us %lld\nbad_steps %ld\n", p.nranges, (long long)p.step, p.bad_step);
    printf("odom_missing %ld\ntruth_missing %ld\ndetections_unmatched %ld\n", p.odom_missing, p.truth_missing,
           p.dets_unmatched);
    printf("sim_rate_hz %.3f\nwall_s %.3f\nsim_s %.3f\n", p.laser > 1 ? (p.laser - 1) / sim_s : 0,
           p.last_wall - p.first_wall, sim_s);
    printf("range_min %.3f\nrange_max %.3f\nrange_mean %.3f\nmax_returns %ld\nreturns %ld\n", p.rmin, p.rmax,
           p.nreturns ? p.rsum / p.nreturns : 0, p.nmax, p.nreturns);
    printf("state %d\nprogress %.3f\nstatus_scans %lld\n", p.state, p.progress,
           (long long)p.status_scans);
    printf("started %d\ndigest %016llx\n", p.started, (unsigned long long)p.digest);
    cdsr_laser_t_unsubscribe(p.lcm, sub_laser);
    cdsr_pose_t_unsubscribe(p.lcm, sub_odom);
    cdsr_sim_truth_t_unsubscribe(p.lcm, sub_truth);
    cdsr_detections_t_unsubscribe(p.lcm, sub_dets);
    cdsr_sim_status_t_unsubscribe(p.lcm, sub_status);
    lcm_destroy(p.lcm);
    return p.done ? 0 : 1;
}
