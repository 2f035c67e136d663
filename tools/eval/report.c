#include "report.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "json.h"
#include "paper.h"

#define CELL_MAX 96

static const char *const kind_titles[CDSR_EVAL_NKINDS] = {"Transferred", "Chosen base", "Combined bases",
                                                          "Manually encoded", "Entire room",
                                                          "Another person"};

void cdsr_eval_report_options_default(cdsr_eval_report_options_t *o)
{
    o->sample_sd = false;
    o->worst = 5;
    o->title = NULL;
}

void cdsr_eval_format_unit(double x, char *buf, size_t n)
{
    char tmp[32];
    snprintf(tmp, sizeof tmp, "%.2f", x);
    if (strcmp(tmp, "-0.00") == 0) snprintf(tmp, sizeof tmp, "0.00");
    const char *s = tmp;
    if (s[0] == '0' && s[1] == '.') s++;
    snprintf(buf, n, "%s", s);
}

const char *cdsr_eval_type_label(const char *region_type, char *buf, size_t n)
{
    const cdsr_eval_paper_row_t *row = cdsr_eval_paper_type(region_type);
    if (row) return row->label;
    size_t len = strlen(region_type);
    if (len > 6 && strcmp(region_type + len - 6, "Region") == 0) len -= 6;
    snprintf(buf, n, "%.*s", (int)len, region_type);
    return buf;
}

static double sd_of(const cdsr_eval_acc_t *a, bool sample)
{
    return sample ? cdsr_eval_acc_sd_sample(a) : cdsr_eval_acc_sd_population(a);
}

/* "p=.47 σ=.37, r=.46 σ=.38" (sigma is "σ" or "sd"). */
static void cell_text(double p, double psd, double r, double rsd, const char *sigma, char *buf, size_t n)
{
    char a[16], b[16], c[16], d[16];
    cdsr_eval_format_unit(p, a, sizeof a);
    cdsr_eval_format_unit(psd, b, sizeof b);
    cdsr_eval_format_unit(r, c, sizeof c);
    cdsr_eval_format_unit(rsd, d, sizeof d);
    snprintf(buf, n, "p=%s %s=%s, r=%s %s=%s", a, sigma, b, c, sigma, d);
}

static void ours_cell(const cdsr_eval_pr_acc_t *a, bool sample, const char *sigma, char *buf, size_t n)
{
    if (a->p.n == 0) {
        snprintf(buf, n, "-");
        return;
    }
    cell_text(cdsr_eval_acc_mean(&a->p), sd_of(&a->p, sample), cdsr_eval_acc_mean(&a->r), sd_of(&a->r, sample),
              sigma, buf, n);
}

static void paper_cell(const cdsr_eval_paper_row_t *row, cdsr_eval_kind_t k, const char *sigma, char *buf, size_t n)
{
    const cdsr_eval_paper_pr_t *pp = row ? cdsr_eval_paper_kind(row, k) : NULL;
    if (!pp) {
        snprintf(buf, n, "-");
        return;
    }
    cell_text(pp->p, pp->p_sd, pp->r, pp->r_sd, sigma, buf, n);
}

/* Table 2's row order: the paper's types we have, in its order, then ours
 * in order of first appearance. */
static int type_order(const cdsr_eval_summary_t *s, int *order)
{
    const cdsr_eval_paper_row_t *rows;
    int nrows = cdsr_eval_paper_types(&rows), n = 0;
    for (int i = 0; i < nrows; i++)
        for (int t = 0; t < s->ntypes; t++)
            if (strcmp(s->types[t], rows[i].region_type) == 0) order[n++] = t;
    for (int t = 0; t < s->ntypes; t++)
        if (!cdsr_eval_paper_type(s->types[t])) order[n++] = t;
    return n;
}

static const char *sd_name(const cdsr_eval_report_options_t *o)
{
    return o->sample_sd ? "sample standard deviation (divides by n - 1)"
                        : "population standard deviation (divides by n)";
}

/* Pads s to width display columns (σ is two bytes, one column). */
static int put_padded(FILE *f, const char *s, int width)
{
    int cols = 0;
    for (const unsigned char *p = (const unsigned char *)s; *p; p++)
        if ((*p & 0xC0) != 0x80) cols++;
    if (fputs(s, f) < 0) return -1;
    if (width > 0 && cols >= width) return fputc(' ', f) == EOF ? -1 : 0;
    for (; cols < width; cols++)
        if (fputc(' ', f) == EOF) return -1;
    return 0;
}

static int text_row(FILE *f, const char *label, const char *who, char cells[CDSR_EVAL_NKINDS][CELL_MAX])
{
    if (put_padded(f, label, 14) || put_padded(f, who, 7)) return -1;
    for (int k = 0; k < CDSR_EVAL_NKINDS; k++)
        if (put_padded(f, cells[k], k + 1 < CDSR_EVAL_NKINDS ? 28 : 0)) return -1;
    return fputc('\n', f) == EOF ? -1 : 0;
}

static void fill_ours(const cdsr_eval_cell_t *c, bool sample, const char *sigma, char cells[CDSR_EVAL_NKINDS][CELL_MAX])
{
    for (int k = 0; k < CDSR_EVAL_NKINDS; k++) ours_cell(&c->kind[k], sample, sigma, cells[k], CELL_MAX);
}

static void fill_paper(const cdsr_eval_paper_row_t *row, const char *sigma, char cells[CDSR_EVAL_NKINDS][CELL_MAX])
{
    for (int k = 0; k < CDSR_EVAL_NKINDS; k++) paper_cell(row, (cdsr_eval_kind_t)k, sigma, cells[k], CELL_MAX);
}

static void fill_n(const cdsr_eval_cell_t *c, char cells[CDSR_EVAL_NKINDS][CELL_MAX])
{
    for (int k = 0; k < CDSR_EVAL_NKINDS; k++) snprintf(cells[k], CELL_MAX, "n=%ld", c->kind[k].p.n);
}

int cdsr_eval_report_text(const cdsr_eval_results_t *res, const cdsr_eval_report_options_t *o, FILE *f)
{
    cdsr_eval_summary_t *s = malloc(sizeof *s);
    if (!s || cdsr_eval_summarise(res, s)) {
        free(s);
        return -1;
    }
    char cells[CDSR_EVAL_NKINDS][CELL_MAX], label[CDSR_NAME_MAX];
    int rc = 0;
    if (o->title) rc |= fprintf(f, "%s\n", o->title) < 0;
    rc |= fprintf(f, "map source: %s; %d problem instances; σ is the %s; n counts comparisons "
                     "(instance x base x annotator)\n\n", res->source, s->ninstances, sd_name(o)) < 0;
    rc |= fprintf(f, "Table 1: overall performance against the annotators' regions\n") < 0;
    const char *head[CDSR_EVAL_NKINDS];
    for (int k = 0; k < CDSR_EVAL_NKINDS; k++) head[k] = kind_titles[k];
    for (int k = 0; k < CDSR_EVAL_NKINDS; k++) snprintf(cells[k], CELL_MAX, "%s", head[k]);
    rc |= text_row(f, "", "", cells);
    fill_ours(&s->overall, o->sample_sd, "σ", cells);
    rc |= text_row(f, "All", "ours", cells);
    fill_paper(cdsr_eval_paper_overall(), "σ", cells);
    rc |= text_row(f, "", "paper", cells);
    fill_n(&s->overall, cells);
    rc |= text_row(f, "", "", cells);

    rc |= fprintf(f, "\nTable 2: performance by region type\n") < 0;
    for (int k = 0; k < CDSR_EVAL_NKINDS; k++) snprintf(cells[k], CELL_MAX, "%s", head[k]);
    rc |= text_row(f, "Region", "", cells);
    int order[CDSR_EVAL_MAX_TYPES];
    int n = type_order(s, order);
    for (int i = 0; i < n; i++) {
        int t = order[i];
        const cdsr_eval_paper_row_t *row = cdsr_eval_paper_type(s->types[t]);
        fill_ours(&s->by_type[t], o->sample_sd, "σ", cells);
        rc |= text_row(f, cdsr_eval_type_label(s->types[t], label, sizeof label), "ours", cells);
        if (row) {
            fill_paper(row, "σ", cells);
            rc |= text_row(f, "", "paper", cells);
        }
        fill_n(&s->by_type[t], cells);
        rc |= text_row(f, "", "", cells);
    }
    if (o->worst > 0) {
        cdsr_eval_instance_score_t *w = calloc((size_t)o->worst, sizeof *w);
        int nw = w ? cdsr_eval_rank_instances(res, w, o->worst) : -1;
        if (nw > 0) {
            rc |= fprintf(f, "\nWorst instances (mean of (p + r) / 2 over transferred comparisons):\n") < 0;
            for (int i = 0; i < nw && i < o->worst; i++) {
                char p[16], r[16];
                cdsr_eval_format_unit(w[i].p, p, sizeof p);
                cdsr_eval_format_unit(w[i].r, r, sizeof r);
                rc |= fprintf(f, "  %-28s %-18s p=%s r=%s (n=%d)\n", w[i].room, w[i].region_type, p, r, w[i].n) < 0;
            }
        }
        free(w);
    }
    free(s);
    return rc ? -1 : 0;
}

static int md_row(FILE *f, const char *label, char cells[CDSR_EVAL_NKINDS][CELL_MAX])
{
    int rc = fprintf(f, "| %s |", label) < 0;
    for (int k = 0; k < CDSR_EVAL_NKINDS; k++) rc |= fprintf(f, " %s |", cells[k]) < 0;
    rc |= fputc('\n', f) == EOF;
    return rc ? -1 : 0;
}

/* A Markdown table's head: first, then a column per kind. */
static int md_head(FILE *f, const char *first)
{
    int rc = fprintf(f, "| %s%s|", first, first[0] ? " " : "") < 0;
    for (int k = 0; k < CDSR_EVAL_NKINDS; k++) rc |= fprintf(f, " %s |", kind_titles[k]) < 0;
    rc |= fputs("\n|---|", f) == EOF;
    for (int k = 0; k < CDSR_EVAL_NKINDS; k++) rc |= fputs("---|", f) == EOF;
    rc |= fputc('\n', f) == EOF;
    return rc ? -1 : 0;
}

static void fill_ours_n(const cdsr_eval_cell_t *c, bool sample, char cells[CDSR_EVAL_NKINDS][CELL_MAX])
{
    fill_ours(c, sample, "σ", cells);
    for (int k = 0; k < CDSR_EVAL_NKINDS; k++) {
        size_t len = strlen(cells[k]);
        if (c->kind[k].p.n > 0) snprintf(cells[k] + len, CELL_MAX - len, " (n=%ld)", c->kind[k].p.n);
    }
}

int cdsr_eval_report_markdown(const cdsr_eval_results_t *res, const cdsr_eval_report_options_t *o, FILE *f)
{
    cdsr_eval_summary_t *s = malloc(sizeof *s);
    if (!s || cdsr_eval_summarise(res, s)) {
        free(s);
        return -1;
    }
    char cells[CDSR_EVAL_NKINDS][CELL_MAX], label[CDSR_NAME_MAX + 16];
    int rc = 0;
    rc |= fprintf(f, "Map source **%s**: %d problem instances; σ is the %s; n counts comparisons "
                     "(instance × base × annotator).\n\n", res->source, s->ninstances, sd_name(o)) < 0;
    rc |= fprintf(f, "Table 1 (%s): overall performance against the annotators' regions\n\n", res->source) < 0;
    rc |= md_head(f, "");
    fill_ours_n(&s->overall, o->sample_sd, cells);
    rc |= md_row(f, "ours", cells);
    fill_paper(cdsr_eval_paper_overall(), "σ", cells);
    rc |= md_row(f, "paper", cells);

    rc |= fprintf(f, "\nTable 2 (%s): performance by region type\n\n", res->source) < 0;
    rc |= md_head(f, "Region");
    int order[CDSR_EVAL_MAX_TYPES];
    int n = type_order(s, order);
    for (int i = 0; i < n; i++) {
        int t = order[i];
        const cdsr_eval_paper_row_t *row = cdsr_eval_paper_type(s->types[t]);
        fill_ours_n(&s->by_type[t], o->sample_sd, cells);
        char name[CDSR_NAME_MAX];
        snprintf(label, sizeof label, "%s", cdsr_eval_type_label(s->types[t], name, sizeof name));
        rc |= md_row(f, label, cells);
        if (row) {
            fill_paper(row, "σ", cells);
            snprintf(label, sizeof label, "%s (paper)", row->label);
            rc |= md_row(f, label, cells);
        }
    }
    if (o->worst > 0) {
        cdsr_eval_instance_score_t *w = calloc((size_t)o->worst, sizeof *w);
        int nw = w ? cdsr_eval_rank_instances(res, w, o->worst) : -1;
        if (nw > 0) {
            rc |= fprintf(f, "\nWorst instances (%s), by the mean of (p + r) / 2 over their transfers: ", res->source) < 0;
            for (int i = 0; i < nw && i < o->worst; i++) {
                char p[16], r[16];
                cdsr_eval_format_unit(w[i].p, p, sizeof p);
                cdsr_eval_format_unit(w[i].r, r, sizeof r);
                rc |= fprintf(f, "%s%s %s (p=%s r=%s)", i ? ", " : "", w[i].room, w[i].region_type, p, r) < 0;
            }
            rc |= fprintf(f, ".\n") < 0;
        }
        free(w);
    }
    free(s);
    return rc ? -1 : 0;
}

static int json_pr(FILE *f, const cdsr_eval_pr_acc_t *a, const cdsr_eval_paper_pr_t *paper)
{
    int rc = fprintf(f, "{\"p\": %.6f, \"p_sd\": %.6f, \"r\": %.6f, \"r_sd\": %.6f, \"n\": %ld, "
                        "\"p_sd_sample\": %.6f, \"r_sd_sample\": %.6f",
                     cdsr_eval_acc_mean(&a->p), cdsr_eval_acc_sd_population(&a->p), cdsr_eval_acc_mean(&a->r),
                     cdsr_eval_acc_sd_population(&a->r), a->p.n, cdsr_eval_acc_sd_sample(&a->p),
                     cdsr_eval_acc_sd_sample(&a->r)) < 0;
    if (paper)
        rc |= fprintf(f, ", \"paper\": {\"p\": %.2f, \"p_sd\": %.2f, \"r\": %.2f, \"r_sd\": %.2f}", paper->p,
                      paper->p_sd, paper->r, paper->r_sd) < 0;
    rc |= fputc('}', f) == EOF;
    return rc ? -1 : 0;
}

static int json_cell(FILE *f, const cdsr_eval_cell_t *c, const cdsr_eval_paper_row_t *row, const char *indent)
{
    int rc = 0;
    for (int k = 0; k < CDSR_EVAL_NKINDS; k++) {
        rc |= fprintf(f, "%s\"%s\": ", indent, cdsr_eval_kind_name((cdsr_eval_kind_t)k)) < 0;
        rc |= json_pr(f, &c->kind[k], row ? cdsr_eval_paper_kind(row, (cdsr_eval_kind_t)k) : NULL);
        rc |= fputs(k + 1 < CDSR_EVAL_NKINDS ? ",\n" : "", f) < 0;
    }
    return rc ? -1 : 0;
}

int cdsr_eval_report_json(const cdsr_eval_results_t *res, const cdsr_eval_report_options_t *o, FILE *f)
{
    cdsr_eval_summary_t *s = malloc(sizeof *s);
    if (!s || cdsr_eval_summarise(res, s)) {
        free(s);
        return -1;
    }
    int rc = fprintf(f, "{\n  \"source\": ") < 0;
    rc |= cdsr_json_string(f, res->source);
    rc |= fprintf(f, ",\n  \"sd\": \"%s\",\n  \"instances\": %d,\n", o->sample_sd ? "sample" : "population",
                  s->ninstances) < 0;
    rc |= json_cell(f, &s->overall, cdsr_eval_paper_overall(), "  ");
    rc |= fprintf(f, ",\n  \"by_type\": {") < 0;
    int order[CDSR_EVAL_MAX_TYPES];
    int n = type_order(s, order);
    for (int i = 0; i < n; i++) {
        int t = order[i];
        rc |= fprintf(f, "%s\n    ", i ? "," : "") < 0;
        rc |= cdsr_json_string(f, s->types[t]);
        rc |= fprintf(f, ": {\n") < 0;
        rc |= json_cell(f, &s->by_type[t], cdsr_eval_paper_type(s->types[t]), "      ");
        rc |= fprintf(f, "\n    }") < 0;
    }
    rc |= fprintf(f, "\n  },\n  \"worst\": [") < 0;
    int cap = o->worst > 0 ? o->worst : 0;
    cdsr_eval_instance_score_t *w = cap ? calloc((size_t)cap, sizeof *w) : NULL;
    int nw = w ? cdsr_eval_rank_instances(res, w, cap) : 0;
    for (int i = 0; i < nw && i < cap; i++) {
        rc |= fprintf(f, "%s\n    {\"room\": ", i ? "," : "") < 0;
        rc |= cdsr_json_string(f, w[i].room);
        rc |= fprintf(f, ", \"region_type\": ") < 0;
        rc |= cdsr_json_string(f, w[i].region_type);
        rc |= fprintf(f, ", \"p\": %.6f, \"r\": %.6f, \"n\": %d}", w[i].p, w[i].r, w[i].n) < 0;
    }
    free(w);
    rc |= fprintf(f, "%s]\n}\n", nw > 0 ? "\n  " : "") < 0;
    free(s);
    return rc ? -1 : 0;
}

static int csv_field(FILE *f, const char *s)
{
    if (!strpbrk(s, ",\"\n\r")) return fputs(s, f) < 0 ? -1 : 0;
    int rc = fputc('"', f) == EOF;
    for (const char *p = s; *p; p++) {
        if (*p == '"') rc |= fputc('"', f) == EOF;
        rc |= fputc(*p, f) == EOF;
    }
    rc |= fputc('"', f) == EOF;
    return rc ? -1 : 0;
}

int cdsr_eval_report_csv(const cdsr_eval_results_t *res, FILE *f)
{
    int rc = fputs("source,room,region_type,kind,base,annotator,status,p,r,found_area,truth_area,overlap_area,detail\n", f) < 0;
    for (int i = 0; i < res->nrows; i++) {
        const cdsr_eval_row_t *row = &res->rows[i];
        const char *fields[] = {res->source, row->room, row->region_type, cdsr_eval_kind_name(row->kind),
                                row->base, row->annotator, row->status};
        for (size_t k = 0; k < sizeof fields / sizeof fields[0]; k++) {
            rc |= csv_field(f, fields[k]);
            rc |= fputc(',', f) == EOF;
        }
        rc |= fprintf(f, "%.6f,%.6f,%.6f,%.6f,%.6f,", row->p, row->r, row->found_area, row->truth_area,
                      row->overlap_area) < 0;
        rc |= csv_field(f, row->detail);
        rc |= fputc('\n', f) == EOF;
    }
    return rc ? -1 : 0;
}
