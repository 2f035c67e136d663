/* cdsr-slam-probe: sends cdsr-slam bad messages (a LASER cut short, so its
 * ranges are fewer than declared, an ODOMETRY with a NaN pose, a LASER whose
 * nranges is 0) and then one good scan, and prints whether the good scan
 * was acknowledged on POSE with its utime. Exit 0 when it was, 1 if not in
 * --timeout seconds, 2 usage. */
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <lcm/lcm.h>

#include "cdsr_laser_t.h"
#include "cdsr_pose_t.h"

static int acked;

static void on_pose(const lcm_recv_buf_t *rbuf, const char *channel, const cdsr_pose_t *m, void *user)
{
    (void)rbuf;
    (void)channel;
    (void)user;
    if (m->utime == 777000 && isfinite(m->x))
        acked = 1;
}

int main(int argc, char **argv)
{
    double timeout = 10;
    if (argc == 3 && !strcmp(argv[1], "--timeout"))
        timeout = atof(argv[2]);
    else if (argc != 1) {
        bool help = argc == 2 && (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h"));
        fprintf(help ? stdout : stderr,
                "usage: cdsr-slam-probe [--timeout S]\n"
                "Sends cdsr-slam three bad messages and one good scan; exit 0 when the good\n"
                "scan is acknowledged on POSE, 1 if not in S seconds (default 10), 2 usage.\n");
        return help ? 0 : 2;
    }
    lcm_t *lcm = lcm_create(NULL);
    if (!lcm)
        return 1;
    cdsr_pose_t_subscription_t *sub = cdsr_pose_t_subscribe(lcm, "POSE", on_pose, NULL);
    enum { N = 361 };
    float r[N];
    for (int i = 0; i < N; i++)
        r[i] = 2.0f;
    cdsr_laser_t las = {.utime = 1000, .nranges = N, .ranges = r, .rad0 = -1.5708f, .radstep = 0.0087266f,
                        .range_max = 30.0f};
    /* 1: a LASER cut short: ranges fewer than nranges declares. */
    int len = cdsr_laser_t_encoded_size(&las);
    void *buf = malloc((size_t)len);
    cdsr_laser_t_encode(buf, 0, len, &las);
    lcm_publish(lcm, "LASER", buf, (unsigned)(len / 2));
    free(buf);
    /* 2: ODOMETRY with a NaN pose. */
    cdsr_pose_t odo = {.utime = 1000, .x = NAN};
    cdsr_pose_t_publish(lcm, "ODOMETRY", &odo);
    /* 3: a LASER with no ranges. */
    cdsr_laser_t empty = las;
    empty.nranges = 0;
    cdsr_laser_t_publish(lcm, "LASER", &empty);
    /* Then a good odometry and scan. */
    odo = (cdsr_pose_t){.utime = 777000};
    cdsr_pose_t_publish(lcm, "ODOMETRY", &odo);
    las.utime = 777000;
    cdsr_laser_t_publish(lcm, "LASER", &las);
    struct timespec t0, t;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    int fd = lcm_get_fileno(lcm);
    while (!acked) {
        clock_gettime(CLOCK_MONOTONIC, &t);
        if (t.tv_sec - t0.tv_sec + (t.tv_nsec - t0.tv_nsec) * 1e-9 > timeout)
            break;
        struct timeval tv = {0, 100000};
        fd_set fds;
        FD_ZERO(&fds);
        FD_SET(fd, &fds);
        if (select(fd + 1, &fds, NULL, NULL, &tv) > 0)
            lcm_handle(lcm);
    }
    printf("acked %d\n", acked);
    cdsr_pose_t_unsubscribe(lcm, sub);
    lcm_destroy(lcm);
    return acked ? 0 : 1;
}
