/* cdsr-slam-ate: the ATE of any trajectory file against ground truth, as
 * cdsr-slam-replay measures its own (cdsr_slam_ate), so that another SLAM's
 * output (MRPT icp-slam's, tools/mrpt) is scored the same way. */
#include "scans_file.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

int main(int argc, char **argv)
{
    if (argc == 2 && (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h"))) {
        printf("usage: cdsr-slam-ate EST.txt GT.txt\n"
               "Both: one pose a line, 'utime_us x y theta' ('#' lines are comments), the same\n"
               "number of lines. Prints 'ate_m V m' and 'ate_deg V deg': the RMSE of the\n"
               "positions after the best rigid 2D fit of EST onto GT, and of the headings.\n"
               "Exit: 0 ok, 1 the files cannot be read or do not match, 2 usage.\n");
        return 0;
    }
    if (argc != 3) {
        fprintf(stderr, "usage: cdsr-slam-ate EST.txt GT.txt (--help)\n");
        return 2;
    }
    char err[512];
    cdsr_slam_traj_t e, g;
    if (cdsr_slam_traj_read(argv[1], &e, err, sizeof err) < 0 || cdsr_slam_traj_read(argv[2], &g, err, sizeof err) < 0) {
        fprintf(stderr, "cdsr-slam-ate: %s\n", err);
        return 1;
    }
    int rc = 0;
    double m, a;
    if (e.n != g.n || e.n < 1) {
        fprintf(stderr, "cdsr-slam-ate: %d poses in %s, %d in %s\n", e.n, argv[1], g.n, argv[2]);
        rc = 1;
    } else {
        cdsr_slam_ate(e.pose, g.pose, e.n, &m, &a);
        printf("ate_m %.4f m\nate_deg %.3f deg\n", m, a * 180 / M_PI);
    }
    cdsr_slam_traj_free(&e);
    cdsr_slam_traj_free(&g);
    return rc;
}
