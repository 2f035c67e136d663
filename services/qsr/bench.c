/* cdsr-bench-qsr: case extraction time for rooms of 20, 200, 2000 and 20000
 * objects, and how it grows. Prints `name value unit` lines:
 *   qsr_us_N              median microseconds of one cdsr_qsr_extract_input
 *   qsr_growth_exponent   least-squares slope of log time over log n for
 *                         n = 200..20000 (1 is linear, n log n shows as ~1.1)
 * The rooms are classrooms scaled up: a grid of rows, desks and chairs in
 * alternate rows (so each row is a group), four walls around them.
 * Usage: cdsr-bench-qsr [--help] [--quick]; exit 0, or 1 when an extraction
 * fails. --quick times one run per size. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "qsr.h"

static double now_us(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec * 1e6 + t.tv_nsec / 1e3;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* A room of n objects; segments and objects are malloc'd into *in. */
static void make_room(int n, cdsr_qsr_input_t *in)
{
    int cols = (int)ceil(sqrt((double)n));
    int rows = (n + cols - 1) / cols;
    double pitch_x = 1.8, pitch_y = 1.6;
    double w = cols * pitch_x + 2.0, h = rows * pitch_y + 3.0;
    cdsr_segment_t *seg = malloc(4 * sizeof *seg);
    cdsr_vec2_t c[4] = {{0, 0}, {w, 0}, {w, h}, {0, h}};
    for (int i = 0; i < 4; i++)
        seg[i] = (cdsr_segment_t){c[i], c[(i + 1) % 4]};
    cdsr_map_object_t *obj = calloc((size_t)n, sizeof *obj);
    for (int i = 0; i < n; i++) {
        int r = i / cols, k = i % cols;
        cdsr_map_object_t *o = &obj[i];
        bool desk = r % 2 == 0;
        snprintf(o->type, sizeof o->type, "%s", desk ? "Desk" : "Chair");
        snprintf(o->id, sizeof o->id, "%s%d", o->type, i + 1);
        /* A little jitter, as a real map has, so the grid is not degenerate. */
        double jx = 0.05 * sin(i * 12.9898), jy = 0.05 * cos(i * 78.233);
        o->pose = (cdsr_pose2_t){1.0 + pitch_x * (k + 0.5) + jx, 1.5 + pitch_y * (r + 0.5) + jy, 0.02 * sin(i)};
        cdsr_polygon_box(&o->footprint, o->pose, desk ? 0.6 : 0.25, desk ? 0.3 : 0.25);
        o->observations = 1;
    }
    *in = (cdsr_qsr_input_t){4, seg, n, obj};
}

static double time_extraction(int n, int runs, int *nfacts)
{
    cdsr_qsr_input_t in;
    make_room(n, &in);
    cdsr_qsr_options_t opt;
    cdsr_qsr_options_default(&opt);
    cdsr_case_t c;
    cdsr_case_init(&c);
    char err[CDSR_QSR_ERROR_MAX];
    double *t = malloc((size_t)runs * sizeof *t);
    for (int r = 0; r < runs; r++) {
        double t0 = now_us();
        if (cdsr_qsr_extract_input(&in, &opt, &c, NULL, err) != 0) {
            fprintf(stderr, "cdsr-bench-qsr: %d objects: %s\n", n, err);
            exit(1);
        }
        t[r] = now_us() - t0;
    }
    *nfacts = c.nfacts;
    qsort(t, (size_t)runs, sizeof *t, cmp_double);
    double median = t[runs / 2];
    free(t);
    cdsr_case_clear(&c);
    free((void *)in.segments);
    free((void *)in.objects);
    return median;
}

int main(int argc, char **argv)
{
    bool quick = false;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--help") == 0) {
            printf("usage: cdsr-bench-qsr [--quick]\n"
                   "Times cdsr-qsr case extraction for 20, 200, 2000 and 20000 objects and prints\n"
                   "qsr_us_N (median microseconds) and qsr_growth_exponent (slope of log time over\n"
                   "log n, 200..20000). Exit 0, or 1 when an extraction fails, 2 on a bad option.\n");
            return 0;
        } else if (strcmp(argv[i], "--quick") == 0) {
            quick = true;
        } else {
            fprintf(stderr, "cdsr-bench-qsr: unknown option %s (try --help)\n", argv[i]);
            return 2;
        }
    }
    const int sizes[4] = {20, 200, 2000, 20000};
    const int runs[4] = {401, 101, 21, 5};
    double us[4];
    for (int s = 0; s < 4; s++) {
        int nfacts = 0;
        time_extraction(sizes[s], 1, &nfacts);  /* warm up caches and the allocator */
        us[s] = time_extraction(sizes[s], quick ? 1 : runs[s], &nfacts);
        printf("qsr_us_%d %.1f us\n", sizes[s], us[s]);
        fprintf(stderr, "# %d objects: %d facts\n", sizes[s], nfacts);
        fflush(stdout);
    }
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (int s = 1; s < 4; s++) {
        double x = log((double)sizes[s]), y = log(us[s]);
        sx += x;
        sy += y;
        sxx += x * x;
        sxy += x * y;
    }
    double slope = (3 * sxy - sx * sy) / (3 * sxx - sx * sx);
    printf("qsr_growth_exponent %.3f ratio\n", slope);
    return 0;
}
