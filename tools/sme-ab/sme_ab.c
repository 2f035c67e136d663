/* cdsr-sme-ab's timer: two builds of the SME engine (shared objects) in one
 * process, matching the same case pair in turn, the one that goes first
 * alternating. On a shared machine the speed of the whole process drifts by
 * tens of percent between runs, so two benchmark runs, one after the other,
 * cannot tell 5% apart; the ratio of two matches made a microsecond apart
 * can. Prints each build's p10 and p50 and the median (quartiles) of the
 * per-pair ratio B/A.
 *
 * Both builds see glibc's heap as cdsr-sme does (cdsr_heap_keep's
 * settings), whatever their revision did: otherwise a build that predates
 * them pays for page faults the service no longer has. */
#include <dlfcn.h>
#include <malloc.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

/* The engine's calls, by the signatures every revision has had. */
typedef int (*case_load_fn)(const char *path, const void *vocab, void **out, char *err);
typedef void (*options_default_fn)(void *opt);
typedef int (*match_fn)(const void *base, const void *target, const void *opt, void **out, char *err);
typedef void (*result_free_fn)(void *r);
typedef void (*case_free_fn)(void *c);

enum { OPTIONS_MAX = 4096, ERROR_MAX = 4096, WARMUP = 20 };

typedef struct {
    const char *path;
    void *dl;
    case_load_fn case_load;
    options_default_fn options_default;
    match_fn match;
    result_free_fn result_free;
    case_free_fn case_free;
    void *base, *target;
    _Alignas(16) unsigned char options[OPTIONS_MAX]; /* larger than any revision's options struct */
} engine_t;

static double now_us(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec * 1e6 + (double)ts.tv_nsec / 1e3;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

static int engine_open(engine_t *e, const char *so, const char *base, const char *target, char *err)
{
    memset(e, 0, sizeof *e);
    e->path = so;
    e->dl = dlopen(so, RTLD_NOW | RTLD_LOCAL);
    if (!e->dl) {
        snprintf(err, ERROR_MAX, "%s", dlerror());
        return -1;
    }
    e->case_load = (case_load_fn)dlsym(e->dl, "cdsr_sme_case_load");
    e->options_default = (options_default_fn)dlsym(e->dl, "cdsr_sme_options_default");
    e->match = (match_fn)dlsym(e->dl, "cdsr_sme_match");
    e->result_free = (result_free_fn)dlsym(e->dl, "cdsr_sme_result_free");
    e->case_free = (case_free_fn)dlsym(e->dl, "cdsr_sme_case_free");
    if (!e->case_load || !e->options_default || !e->match || !e->result_free || !e->case_free) {
        snprintf(err, ERROR_MAX, "%s: not an SME engine (a cdsr_sme_* call is missing)", so);
        return -1;
    }
    e->options_default(e->options);
    if (e->case_load(base, NULL, &e->base, err) != 0 || e->case_load(target, NULL, &e->target, err) != 0)
        return -1;
    return 0;
}

static int engine_time(engine_t *e, double *us, char *err)
{
    void *r = NULL;
    double t0 = now_us();
    if (e->match(e->base, e->target, e->options, &r, err) != 0)
        return -1;
    *us = now_us() - t0;
    e->result_free(r);
    return 0;
}

int main(int argc, char **argv)
{
    if (argc < 5 || strcmp(argv[1], "--help") == 0) {
        printf("usage: sme-ab-timer A.so B.so BASE.case TARGET.case [PAIRS]\n"
               "Matches BASE against TARGET with engines A and B in turn, PAIRS times (default 2000,\n"
               "after %d to warm up), and prints the p10 and p50 of each and the median of B/A.\n"
               "Exit status: 0 measured; 1 an engine or a case did not load, or a match failed.\n",
               WARMUP);
        return argc < 5 && !(argc > 1 && strcmp(argv[1], "--help") == 0);
    }
    int pairs = argc > 5 ? atoi(argv[5]) : 2000;
    if (pairs < 1) {
        fprintf(stderr, "sme-ab-timer: PAIRS must be at least 1, not %s\n", argv[5]);
        return 1;
    }
    mallopt(M_TRIM_THRESHOLD, 32 << 20); /* as cdsr_heap_keep(CDSR_HEAP_KEEP_SME) */
    mallopt(M_MMAP_THRESHOLD, 32 << 20);
    static engine_t e[2];
    char err[ERROR_MAX] = "";
    for (int i = 0; i < 2; i++)
        if (engine_open(&e[i], argv[1 + i], argv[3], argv[4], err) != 0) {
            fprintf(stderr, "sme-ab-timer: %s\n", err);
            return 1;
        }
    double *ta = malloc((size_t)pairs * sizeof *ta), *tb = malloc((size_t)pairs * sizeof *tb);
    double *ratio = malloc((size_t)pairs * sizeof *ratio);
    if (!ta || !tb || !ratio) {
        fprintf(stderr, "sme-ab-timer: out of memory\n");
        return 1;
    }
    for (int k = 0; k < pairs + WARMUP; k++) {
        double t[2];
        for (int j = 0; j < 2; j++) {
            int i = (k & 1) ? 1 - j : j;
            if (engine_time(&e[i], &t[i], err) != 0) {
                fprintf(stderr, "sme-ab-timer: %s: %s\n", e[i].path, err);
                return 1;
            }
        }
        if (k >= WARMUP) {
            ta[k - WARMUP] = t[0];
            tb[k - WARMUP] = t[1];
            ratio[k - WARMUP] = t[1] / t[0];
        }
    }
    qsort(ta, (size_t)pairs, sizeof *ta, cmp_double);
    qsort(tb, (size_t)pairs, sizeof *tb, cmp_double);
    qsort(ratio, (size_t)pairs, sizeof *ratio, cmp_double);
    printf("A p10 %.1f p50 %.1f us  B p10 %.1f p50 %.1f us  B/A %.3f (quartiles %.3f %.3f)\n", ta[pairs / 10],
           ta[pairs / 2], tb[pairs / 10], tb[pairs / 2], ratio[pairs / 2], ratio[pairs / 4], ratio[3 * pairs / 4]);
    for (int i = 0; i < 2; i++) {
        e[i].case_free(e[i].base);
        e[i].case_free(e[i].target);
    }
    free(ta);
    free(tb);
    free(ratio);
    return 0;
}
