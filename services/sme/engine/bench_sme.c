/* cdsr-bench-sme: match time (CPU time of the matching thread) of the
 * classroom benchmark cases (../shared/bench-cases) and of the project's
 * room pairs (../shared/bench-cases/real), median of many runs, inferences
 * included; checks
 * the boundarySegment inferences and the README's scores. Reports, never
 * fails on a slow figure. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "heap.h"
#include "sme.h"

/* CPU time of this thread (a match is single-threaded): on a shared
 * machine, waiting for a core does not count; on an idle one it is the
 * wall time. */
static double now_us(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return ts.tv_sec * 1e6 + ts.tv_nsec / 1e3;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* The five boundarySegment inferences must be about CDSR2, with anchor
 * points on Room7 and Group2 only (no skolems). */
static int check_inferences(const cdsr_sme_mapping_t *m, char *why, size_t n)
{
    int found = 0;
    for (int i = 0; i < cdsr_sme_mapping_ninferences(m); i++) {
        const cdsr_sme_inference_t *inf = cdsr_sme_mapping_inference(m, i);
        const cdsr_sme_term_t *e = inf->expr;
        if (strcmp(e->name, "boundarySegment") != 0)
            continue;
        found++;
        bool ok = e->nargs == 3 && e->args[0].kind == CDSR_SME_TERM_ENTITY && strcmp(e->args[0].name, "CDSR2") == 0;
        for (int a = 1; ok && a < 3; a++) {
            const cdsr_sme_term_t *p = &e->args[a];
            ok = p->kind == CDSR_SME_TERM_EXPR && p->nargs == 1 && p->args[0].kind == CDSR_SME_TERM_ENTITY &&
                 (strcmp(p->args[0].name, "Room7") == 0 || strcmp(p->args[0].name, "Group2") == 0);
        }
        if (!ok) {
            snprintf(why, n, "inference %s is not about CDSR2, Room7 and Group2", inf->text);
            return -1;
        }
    }
    if (found != 5) {
        snprintf(why, n, "%d boundarySegment inferences, not 5", found);
        return -1;
    }
    return 0;
}

/* Median wall time of a match, enough runs for ~0.3 s (at least 5) or runs. */
static double median_us(const cdsr_sme_case_t *base, const cdsr_sme_case_t *target, const cdsr_sme_options_t *o,
                        int runs)
{
    char err[CDSR_SME_ERROR_MAX];
    cdsr_sme_result_t *r = NULL;
    double t0 = now_us();
    cdsr_sme_match(base, target, o, &r, err);
    cdsr_sme_result_free(r);
    double one = now_us() - t0;
    int nruns = runs > 0 ? runs : (int)fmin(2000, fmax(5, 300000.0 / fmax(one, 1)));
    double *t = malloc((size_t)nruns * sizeof *t), med = NAN;
    for (int i = 0; i < nruns && t; i++) {
        double a = now_us();
        cdsr_sme_match(base, target, o, &r, err);
        cdsr_sme_result_free(r);
        t[i] = now_us() - a;
    }
    if (t) {
        qsort(t, (size_t)nruns, sizeof *t, cmp_double);
        med = t[nruns / 2];
    }
    free(t);
    return med;
}

/* The project's own room pairs (DIR/real, README there): time, best score
 * and target facts, without strengths (as SME v4 ran them) and with. The
 * check: without strengths the best mapping scores at least SME v4's. */
static void bench_real(const char *dir, int runs)
{
    static const struct {
        const char *name, *file;
        double sme_v4;
    } pairs[] = {{"rows16", "rows16-rot23-to-rows16-front", 3.5320}, {"studio", "studio-long-to-studio-ell-kitchen", 0.3655}};
    for (size_t p = 0; p < sizeof pairs / sizeof *pairs; p++) {
        char bp[4096], tp[4096], err[CDSR_SME_ERROR_MAX];
        snprintf(bp, sizeof bp, "%s/real/%s-base.case", dir, pairs[p].file);
        snprintf(tp, sizeof tp, "%s/real/%s-target.case", dir, pairs[p].file);
        cdsr_sme_case_t *base = NULL, *target = NULL;
        if (cdsr_sme_case_load(bp, NULL, &base, err) != 0 || cdsr_sme_case_load(tp, NULL, &target, err) != 0) {
            printf("# sme_check_real_%s: %s\nsme_check_real_%s 0 fail\n", pairs[p].name, err, pairs[p].name);
            cdsr_sme_case_free(base);
            continue;
        }
        int bad = 0;
        for (int strengths = 0; strengths < 2; strengths++) {
            cdsr_sme_options_t o;
            cdsr_sme_options_default(&o);
            o.use_strengths = strengths;
            const char *suffix = strengths ? "_strengths" : "";
            cdsr_sme_result_t *r = NULL;
            if (cdsr_sme_match(base, target, &o, &r, err) != 0) {
                printf("# sme_check_real_%s: %s\n", pairs[p].name, err);
                bad = 1;
                continue;
            }
            const cdsr_sme_mapping_t *best = cdsr_sme_result_mapping(r, 0);
            double score = best ? cdsr_sme_mapping_score(best) : 0;
            int tfacts = best ? cdsr_sme_mapping_ntarget_facts(best) : 0;
            cdsr_sme_result_free(r);
            if (!strengths && score < pairs[p].sme_v4 - 5e-5) {
                printf("# sme_check_real_%s: best score %.4f below SME v4's %.4f\n", pairs[p].name, score,
                       pairs[p].sme_v4);
                bad = 1;
            }
            printf("sme_us_real_%s%s %.1f us\n", pairs[p].name, suffix, median_us(base, target, &o, runs));
            printf("sme_score_real_%s%s %.4f score\n", pairs[p].name, suffix, score);
            printf("sme_target_facts_real_%s%s %d of_%d\n", pairs[p].name, suffix, tfacts,
                   cdsr_sme_case_nfacts(target));
        }
        printf("sme_check_real_%s %d %s\n", pairs[p].name, !bad, bad ? "fail" : "pass");
        fflush(stdout);
        cdsr_sme_case_free(base);
        cdsr_sme_case_free(target);
    }
}

int main(int argc, char **argv)
{
    cdsr_heap_keep(CDSR_HEAP_KEEP_SME); /* matches one after another: heap.h */
    const char *dir = "../shared/bench-cases";
    int runs = 0;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
            printf("usage: cdsr-bench-sme [--cases DIR] [--runs N]\n"
                   "Times cdsr_sme_match (default options, inferences included) on DIR/classroom-N-{base,target}.case\n"
                   "for N = 8, 20, 40, 60, 100 (default DIR ../shared/bench-cases) and prints\n"
                   "  sme_us_N MEDIAN us   (also sme_mhs_N, sme_score_N, sme_target_facts_N)\n"
                   "then the room pairs of DIR/real: sme_us_real_rows16 and sme_us_real_studio without\n"
                   "strengths, sme_us_real_rows16_strengths and sme_us_real_studio_strengths with them\n"
                   "(also sme_score_real_*, sme_target_facts_real_*), checking that the best score\n"
                   "without strengths reaches SME v4's (sme_check_real_rows16, sme_check_real_studio).\n"
                   "It checks the five boundarySegment inferences (about CDSR2, Room7, Group2) at every\n"
                   "size and the README's best scores at 8 and 20 desks, printing 'sme_check_N 1 pass' or\n"
                   "'sme_check_N 0 fail' after a '# reason' line.\n"
                   "Exit status: 0 (it reports, it does not fail), 2 bad usage.\n");
            return 0;
        } else if (strcmp(argv[i], "--cases") == 0 && i + 1 < argc) {
            dir = argv[++i];
        } else if (strcmp(argv[i], "--runs") == 0 && i + 1 < argc) {
            runs = atoi(argv[++i]);
        } else {
            fprintf(stderr, "cdsr-bench-sme: unknown argument %s (try --help)\n", argv[i]);
            return 2;
        }
    }
    static const int sizes[] = {8, 20, 40, 60, 100};
    /* README: best score at 8 and 20 desks (SME v4's, complete there) */
    static const double expect[] = {0.3145, 0.9265, NAN, NAN, NAN};
    for (size_t s = 0; s < sizeof sizes / sizeof *sizes; s++) {
        int n = sizes[s];
        char bp[4096], tp[4096], err[CDSR_SME_ERROR_MAX];
        snprintf(bp, sizeof bp, "%s/classroom-%d-base.case", dir, n);
        snprintf(tp, sizeof tp, "%s/classroom-%d-target.case", dir, n);
        cdsr_sme_case_t *base = NULL, *target = NULL;
        if (cdsr_sme_case_load(bp, NULL, &base, err) != 0 || cdsr_sme_case_load(tp, NULL, &target, err) != 0) {
            printf("# sme_check_%d: %s\nsme_check_%d 0 fail\n", n, err, n);
            cdsr_sme_case_free(base);
            continue;
        }
        cdsr_sme_options_t o;
        cdsr_sme_options_default(&o);
        cdsr_sme_result_t *r = NULL;
        if (cdsr_sme_match(base, target, &o, &r, err) != 0) {
            printf("# sme_check_%d: %s\nsme_check_%d 0 fail\n", n, err, n);
            cdsr_sme_case_free(base);
            cdsr_sme_case_free(target);
            continue;
        }
        /* checks on the first result */
        char why[512] = "";
        int bad = 0;
        const cdsr_sme_mapping_t *best = cdsr_sme_result_mapping(r, 0);
        double score = best ? cdsr_sme_mapping_score(best) : 0;
        if (!best) {
            snprintf(why, sizeof why, "no mapping");
            bad = 1;
        } else if (check_inferences(best, why, sizeof why) != 0) {
            bad = 1;
        } else if (!isnan(expect[s]) && fabs(score - expect[s]) > 5e-5) {
            snprintf(why, sizeof why, "best score %.6g, README says %.4f", score, expect[s]);
            bad = 1;
        }
        cdsr_sme_stats_t st;
        cdsr_sme_result_stats(r, &st);
        int tfacts = best ? cdsr_sme_mapping_ntarget_facts(best) : 0;
        cdsr_sme_result_free(r);
        printf("sme_us_%d %.1f us\n", n, median_us(base, target, &o, runs));
        printf("sme_mhs_%d %ld count\n", n, st.mhs);
        printf("sme_score_%d %.4f score\n", n, score);
        printf("sme_target_facts_%d %d of_%d\n", n, tfacts, cdsr_sme_case_nfacts(target));
        if (bad)
            printf("# sme_check_%d: %s\n", n, why);
        printf("sme_check_%d %d %s\n", n, !bad, bad ? "fail" : "pass");
        fflush(stdout);
        cdsr_sme_case_free(base);
        cdsr_sme_case_free(target);
    }
    bench_real(dir, runs);
    return 0;
}
