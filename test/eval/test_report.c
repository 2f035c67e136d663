/* Statistics, summaries and the report formats of tools/eval, on rows whose
 * means and deviations are worked out by hand. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "tools/eval/paper.h"
#include "tools/eval/report.h"
#include "tools/eval/results.h"
#include "tools/eval/stats.h"

static void test_mean_and_both_sigmas(void **state)
{
    (void)state;
    cdsr_eval_acc_t a;
    cdsr_eval_acc_init(&a);
    assert_float_equal(cdsr_eval_acc_mean(&a), 0, 0);
    assert_float_equal(cdsr_eval_acc_sd_sample(&a), 0, 0);
    /* 2 4 4 4 5 5 7 9: mean 5, population sigma 2, sample sqrt(32/7). */
    const double xs[] = {2, 4, 4, 4, 5, 5, 7, 9};
    for (int i = 0; i < 8; i++) cdsr_eval_acc_add(&a, xs[i]);
    assert_int_equal(a.n, 8);
    assert_float_equal(cdsr_eval_acc_mean(&a), 5.0, 1e-12);
    assert_float_equal(cdsr_eval_acc_sd_population(&a), 2.0, 1e-12);
    assert_float_equal(cdsr_eval_acc_sd_sample(&a), sqrt(32.0 / 7.0), 1e-12);
    /* One value: population sigma 0, sample undefined -> 0. */
    cdsr_eval_acc_init(&a);
    cdsr_eval_acc_add(&a, 0.3);
    assert_float_equal(cdsr_eval_acc_sd_population(&a), 0, 0);
    assert_float_equal(cdsr_eval_acc_sd_sample(&a), 0, 0);
}

static void test_pr_from_areas(void **state)
{
    (void)state;
    double p, r;
    cdsr_eval_pr_from_areas(1.0, 4.0, 2.0, &p, &r);
    assert_float_equal(p, 0.25, 1e-15);
    assert_float_equal(r, 0.5, 1e-15);
    cdsr_eval_pr_from_areas(0.0, 0.0, 2.0, &p, &r);   /* no polygon */
    assert_float_equal(p, 0, 0);
    assert_float_equal(r, 0, 0);
    cdsr_eval_pr_from_areas(2.0000000001, 2.0, 2.0, &p, &r);  /* rounding past 1 */
    assert_float_equal(p, 1, 0);
    assert_float_equal(r, 1, 0);
}

static void test_format_unit(void **state)
{
    (void)state;
    char b[16];
    cdsr_eval_format_unit(0.467, b, sizeof b);
    assert_string_equal(b, ".47");
    cdsr_eval_format_unit(1.0, b, sizeof b);
    assert_string_equal(b, "1.00");
    cdsr_eval_format_unit(0.0, b, sizeof b);
    assert_string_equal(b, ".00");
    cdsr_eval_format_unit(-0.0001, b, sizeof b);
    assert_string_equal(b, ".00");
}

static void add(cdsr_eval_results_t *res, const char *room, const char *type, cdsr_eval_kind_t kind,
                const char *base, const char *annotator, double p, double r)
{
    cdsr_eval_row_t row;
    memset(&row, 0, sizeof row);
    snprintf(row.room, sizeof row.room, "%s", room);
    snprintf(row.region_type, sizeof row.region_type, "%s", type);
    row.kind = kind;
    snprintf(row.base, sizeof row.base, "%s", base);
    snprintf(row.annotator, sizeof row.annotator, "%s", annotator);
    snprintf(row.status, sizeof row.status, "%s", p > 0 ? "ok" : "no mapping, covers anchors");
    row.has_polygon = p > 0;
    row.p = p;
    row.r = r;
    assert_int_equal(cdsr_eval_results_add(res, &row), 0);
}

/* Two rooms A and B, FrontRegion taught in both, two annotators each:
 * transferred A<-B p {1, .5} r {.5, .5}; B<-A p {0, 0} (no polygon).
 * Overall transferred p: {1, .5, 0, 0} mean .375, population sigma
 * sqrt(((.625)² + (.125)² + 2 (.375)²)/4) = sqrt(.171875). */
static void fill(cdsr_eval_results_t *res)
{
    cdsr_eval_results_init(res, "truth");
    add(res, "A", "FrontRegion", CDSR_EVAL_TRANSFERRED, "B", "u1", 1.0, 0.5);
    add(res, "A", "FrontRegion", CDSR_EVAL_TRANSFERRED, "B", "u2", 0.5, 0.5);
    add(res, "B", "FrontRegion", CDSR_EVAL_TRANSFERRED, "A", "u1", 0, 0);
    add(res, "B", "FrontRegion", CDSR_EVAL_TRANSFERRED, "A", "u2", 0, 0);
    add(res, "A", "FrontRegion", CDSR_EVAL_MANUAL, "A", "u1", 0.8, 0.6);
    add(res, "A", "FrontRegion", CDSR_EVAL_ROOM, "", "u1", 0.2, 1.0);
    add(res, "A", "MeetingRegion", CDSR_EVAL_ROOM, "", "u1", 0.4, 1.0);
}

static void test_summary(void **state)
{
    (void)state;
    cdsr_eval_results_t res;
    fill(&res);
    cdsr_eval_summary_t s;
    assert_int_equal(cdsr_eval_summarise(&res, &s), 0);
    assert_int_equal(s.ninstances, 3);
    assert_int_equal(s.ntypes, 2);
    const cdsr_eval_pr_acc_t *t = &s.overall.kind[CDSR_EVAL_TRANSFERRED];
    assert_int_equal(t->p.n, 4);
    assert_float_equal(cdsr_eval_acc_mean(&t->p), 0.375, 1e-12);
    assert_float_equal(cdsr_eval_acc_sd_population(&t->p), sqrt(0.171875), 1e-12);
    assert_float_equal(cdsr_eval_acc_mean(&t->r), 0.25, 1e-12);
    assert_float_equal(cdsr_eval_acc_sd_population(&t->r), 0.25, 1e-12);
    const cdsr_eval_pr_acc_t *room = &s.overall.kind[CDSR_EVAL_ROOM];
    assert_float_equal(cdsr_eval_acc_mean(&room->p), 0.3, 1e-12);
    assert_float_equal(cdsr_eval_acc_mean(&s.by_type[1].kind[CDSR_EVAL_ROOM].p), 0.4, 1e-12);
    assert_int_equal(s.by_type[1].kind[CDSR_EVAL_TRANSFERRED].p.n, 0);

    cdsr_eval_instance_score_t w[4];
    assert_int_equal(cdsr_eval_rank_instances(&res, w, 4), 2);
    assert_string_equal(w[0].room, "B");          /* (0 + 0)/2 */
    assert_float_equal(w[0].score, 0.0, 0);
    assert_string_equal(w[1].room, "A");          /* p .75, r .5 */
    assert_float_equal(w[1].score, 0.625, 1e-12);
    cdsr_eval_results_clear(&res);
}

static char *render(int (*fn)(const cdsr_eval_results_t *, const cdsr_eval_report_options_t *, FILE *),
                    const cdsr_eval_results_t *res)
{
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    cdsr_eval_report_options_t o;
    cdsr_eval_report_options_default(&o);
    assert_int_equal(fn(res, &o, f), 0);
    fclose(f);
    return buf;
}

static void test_text_tables(void **state)
{
    (void)state;
    cdsr_eval_results_t res;
    fill(&res);
    char *s = render(cdsr_eval_report_text, &res);
    /* ours: p .375 -> ".38" (%.2f rounds half to even on the binary value .375 -> .38 under glibc) */
    assert_non_null(strstr(s, "Table 1"));
    assert_non_null(strstr(s, "p=.38 σ=.41, r=.25 σ=.25"));
    assert_non_null(strstr(s, "p=.47 σ=.37, r=.46 σ=.38"));   /* the paper's row */
    assert_non_null(strstr(s, "p=.32 σ=.33, r=.49 σ=.41"));   /* paper, Front */
    assert_non_null(strstr(s, "Meeting"));                    /* a type the paper lacks */
    assert_non_null(strstr(s, "population"));
    free(s);
    cdsr_eval_results_clear(&res);
}

/* Every Markdown line of a table has the head's number of cells: a
 * column per kind (six) and the label. */
static void test_markdown_columns(void **state)
{
    (void)state;
    cdsr_eval_results_t res;
    fill(&res);
    add(&res, "A", "FrontRegion", CDSR_EVAL_COMBINED, "B", "u1", 0.9, 0.7);
    char *s = render(cdsr_eval_report_markdown, &res);
    assert_non_null(strstr(s, "| | Transferred | Chosen base | Combined bases | Manually encoded | Entire room | "
                              "Another person |\n"
                              "|---|---|---|---|---|---|---|\n"));
    assert_non_null(strstr(s, "| Region | Transferred | Chosen base | Combined bases |"));
    int lines = 0;
    for (char *line = strtok(s, "\n"); line; line = strtok(NULL, "\n")) {
        if (line[0] != '|')
            continue;
        int bars = 0;
        for (char *c = line; *c; c++)
            bars += *c == '|';
        assert_int_equal(bars, 8);
        lines++;
    }
    assert_true(lines >= 8); /* two heads, two rules, ours and the paper's rows */
    free(s);
    cdsr_eval_results_clear(&res);
}

static void test_json_shape(void **state)
{
    (void)state;
    cdsr_eval_results_t res;
    fill(&res);
    char *s = render(cdsr_eval_report_json, &res);
    assert_non_null(strstr(s, "\"source\": \"truth\""));
    assert_non_null(strstr(s, "\"transferred\": {\"p\": 0.375000, \"p_sd\": 0.414578, \"r\": 0.250000, "
                              "\"r_sd\": 0.250000, \"n\": 4"));
    assert_non_null(strstr(s, "\"chosen\": {\"p\": 0.000000"));
    assert_non_null(strstr(s, "\"by_type\": {\n    \"FrontRegion\": {\n      \"transferred\""));
    assert_non_null(strstr(s, "\"MeetingRegion\""));
    assert_non_null(strstr(s, "\"worst\": [\n    {\"room\": \"B\""));
    free(s);
    cdsr_eval_results_clear(&res);
}

static void test_csv_rows(void **state)
{
    (void)state;
    cdsr_eval_results_t res;
    fill(&res);
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    assert_int_equal(cdsr_eval_report_csv(&res, f), 0);
    fclose(f);
    int lines = 0;
    for (char *p = buf; *p; p++) lines += *p == '\n';
    assert_int_equal(lines, 1 + 7);
    assert_non_null(strstr(buf, "truth,B,FrontRegion,transferred,A,u1,\"no mapping, covers anchors\",0.000000,"));
    assert_non_null(strstr(buf, "truth,A,FrontRegion,room,,u1,ok,0.200000,1.000000,"));
    free(buf);
    cdsr_eval_results_clear(&res);
}

static void test_paper_numbers(void **state)
{
    (void)state;
    const cdsr_eval_paper_row_t *all = cdsr_eval_paper_overall();
    assert_float_equal(all->manual.r, .67, 0);
    const cdsr_eval_paper_row_t *office = cdsr_eval_paper_type("OfficeRegion");
    assert_non_null(office);
    assert_float_equal(office->transferred.p, 0, 0);
    assert_float_equal(office->room.r_sd, .06, 0);
    assert_null(cdsr_eval_paper_type("SleepingRegion"));
    assert_null(cdsr_eval_paper_kind(all, CDSR_EVAL_CHOSEN));
    char b[32];
    assert_string_equal(cdsr_eval_type_label("LivingRegion", b, sizeof b), "Living Room");
    assert_string_equal(cdsr_eval_type_label("SleepingRegion", b, sizeof b), "Sleeping");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_mean_and_both_sigmas),
        cmocka_unit_test(test_pr_from_areas),
        cmocka_unit_test(test_format_unit),
        cmocka_unit_test(test_summary),
        cmocka_unit_test(test_text_tables),
        cmocka_unit_test(test_markdown_columns),
        cmocka_unit_test(test_json_shape),
        cmocka_unit_test(test_csv_rows),
        cmocka_unit_test(test_paper_numbers),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
