/* cdsr-slam-noise: derives a degraded log from a dataset's scans file
 * (noise.h), so that cdsr_slam can be measured on noisier inputs than were
 * recorded. The scan times are kept, so the source's ground truth file
 * still fits the derived log. */
#include "noise.h"
#include "scans_file.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void usage(FILE *f)
{
    fprintf(f,
            "usage: cdsr-slam-noise IN.scans.txt OUT.scans.txt [--level 1|3|10] [--seed N]\n"
            "                       [--range-sigma M] [--bearing-sigma-deg D] [--drop P] [--spurious P]\n"
            "                       [--odo-scale F] [--odo-turn-scale F] [--odo-drift-deg-per-m D]\n"
            "                       [--odo-sigma-deg D]\n"
            "Writes IN with range noise, bearing noise (the beam really went D deg off, std. dev.),\n"
            "dropped beams (probability P), spurious short returns (probability P, uniform between\n"
            "0.1 m and the true range), and odometry re-integrated from increments scaled by 1+F\n"
            "(translation) and 1+F (rotation), with a heading bias per metre and a random heading\n"
            "error per step. --level sets all of them at once (range sigma 0.01, 0.03, 0.10 m;\n"
            "services/slam/noise.c); the options after it change single ones. Same settings and\n"
            "seed, same file. The scan times are kept, so IN's ground truth fits OUT.\n"
            "Exit: 0 ok, 1 error, 2 usage.\n");
}

int main(int argc, char **argv)
{
    const char *in = NULL, *out = NULL;
    cdsr_slam_noise_t n = {0};
    n.range_min = 0.1;
    int level = 0;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        double *field = NULL, deg = 1.0;
        if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
            usage(stdout);
            return 0;
        }
        if (a[0] != '-') {
            if (!in)
                in = a;
            else if (!out)
                out = a;
            else {
                usage(stderr);
                return 2;
            }
            continue;
        }
        if (i + 1 >= argc) {
            usage(stderr);
            return 2;
        }
        char *end;
        double v = strtod(argv[i + 1], &end);
        if (*end || end == argv[i + 1]) {
            fprintf(stderr, "cdsr-slam-noise: %s wants a number, not '%s'\n", a, argv[i + 1]);
            return 2;
        }
        i++;
        if (!strcmp(a, "--level")) {
            level = (int)v;
            if (v != level || cdsr_slam_noise_preset(level, &n) < 0) {
                fprintf(stderr, "cdsr-slam-noise: --level is 1, 3 or 10\n");
                return 2;
            }
            continue;
        }
        if (!strcmp(a, "--seed")) {
            if (v < 0 || v != (double)(uint64_t)v) {
                fprintf(stderr, "cdsr-slam-noise: --seed wants an integer >= 0\n");
                return 2;
            }
            n.seed = (uint64_t)v;
            continue;
        }
        if (!strcmp(a, "--range-sigma")) field = &n.range_sigma;
        else if (!strcmp(a, "--bearing-sigma-deg")) field = &n.bearing_sigma, deg = M_PI / 180;
        else if (!strcmp(a, "--drop")) field = &n.drop;
        else if (!strcmp(a, "--spurious")) field = &n.spurious;
        else if (!strcmp(a, "--odo-scale")) field = &n.odo_scale;
        else if (!strcmp(a, "--odo-turn-scale")) field = &n.odo_turn_scale;
        else if (!strcmp(a, "--odo-drift-deg-per-m")) field = &n.odo_drift_per_m, deg = M_PI / 180;
        else if (!strcmp(a, "--odo-sigma-deg")) field = &n.odo_sigma_th, deg = M_PI / 180;
        if (!field) {
            usage(stderr);
            return 2;
        }
        *field = v * deg;
    }
    if (!in || !out) {
        usage(stderr);
        return 2;
    }
    char err[512];
    cdsr_slam_scans_t sc;
    if (cdsr_slam_scans_read(in, &sc, err, sizeof err) < 0) {
        fprintf(stderr, "cdsr-slam-noise: %s\n", err);
        return 1;
    }
    if (cdsr_slam_noise_apply(&n, &sc) < 0) {
        fprintf(stderr, "cdsr-slam-noise: a setting is negative, not finite, or a probability above 1\n");
        cdsr_slam_scans_free(&sc);
        return 2;
    }
    char header[1024];
    snprintf(header, sizeof header,
             "# Derived by cdsr-slam-noise from %s (level %d, seed %llu):\n"
             "#   range_sigma %.4f m, bearing_sigma %.3f deg, drop %.3f, spurious %.3f,\n"
             "#   odo_scale %.3f, odo_turn_scale %.3f, odo_drift %.3f deg/m, odo_sigma %.3f deg/step\n",
             in, level, (unsigned long long)n.seed, n.range_sigma, n.bearing_sigma * 180 / M_PI, n.drop,
             n.spurious, n.odo_scale, n.odo_turn_scale, n.odo_drift_per_m * 180 / M_PI, n.odo_sigma_th * 180 / M_PI);
    int rc = cdsr_slam_scans_write(out, &sc, header, err, sizeof err) < 0 ? 1 : 0;
    if (rc)
        fprintf(stderr, "cdsr-slam-noise: %s\n", err);
    cdsr_slam_scans_free(&sc);
    return rc;
}
