/* cdsr-eval: the paper's evaluation (Tables 1 and 2) on our dataset. */
#include <dirent.h>
#include <errno.h>
#include <getopt.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "figure.h"
#include "heap.h"
#include "protocol.h"
#include "report.h"
#include "results.h"
#include "source.h"

static const char USAGE[] =
    "usage: cdsr-eval [options]\n"
    "\n"
    "Runs the evaluation of the paper (section \"Evaluation\"; DESIGN.md, \"Evaluation\n"
    "protocol\"): every (room, region type) with annotations is a problem instance;\n"
    "its region is transferred from every other room where the type is taught, and\n"
    "from the base the query path chooses itself (chosen base), and the answers of\n"
    "the bases it matches combined (combined bases: what cdsr-query answers, the\n"
    "chosen base's when fewer than three answer); the room's own taught region and\n"
    "the whole room are the paper's comparisons, and each annotator's drawing scored\n"
    "against the others' (another person: how far people agree, the ceiling of any\n"
    "answer). Precision and recall against each\n"
    "annotator's polygon use exact intersection areas (CGAL). Prints Table 1 and\n"
    "Table 2 with the paper's numbers beside ours.\n"
    "\n"
    "  --source truth|pipeline  where the maps come from: the world's true geometry,\n"
    "                      or sim -> SLAM -> QSR on each room's tour (default truth)\n"
    "  --worlds DIR        the dataset (default data/worlds)\n"
    "  --targets DIR       evaluate the rooms in DIR as targets, with the taught rooms\n"
    "                      of the library as bases (targets need no taught regions)\n"
    "  --library DIR       the bases in --targets mode: a directory of world files\n"
    "                      (built with the same source) or of .case files (a case\n"
    "                      library, as cdsr-sme loads); default data/worlds\n"
    "  --json FILE         the summary as JSON\n"
    "  --csv FILE          one row per (instance, base, annotator)\n"
    "  --markdown FILE     the tables as Markdown (for README.md)\n"
    "  --figures DIR       one PNG per instance, like the paper's Figure 4\n"
    "  --sample-sd         tables show the sample sigma (n - 1); default population\n"
    "  --worst N           list the N worst instances (default 5)\n"
    "  --seed N            the simulator's seed for --source pipeline (default 1)\n"
    "  --tour-until-us T   --source pipeline: stop each tour after the frame at sim time\n"
    "                      T us (to compare with a map a cdsr-slam process published)\n"
    "  --jobs N            build the rooms' maps with N threads (default 1; the\n"
    "                      results do not depend on it)\n"
    "  --no-kinds          transfer without the type library's classes (an anchor maps\n"
    "                      only to its own type), for comparison\n"
    "  --no-fallbacks      transfer without the fallback for anchors a mapping leaves\n"
    "                      unplaced (such a base answers no-mapping), for comparison\n"
    "  --orientations N    SME matches N of a base's 8 orientations, the best by\n"
    "                      skeleton score, then pre-score (1-8; default cdsr-sme's, 4),\n"
    "                      for comparison\n"
    "  --no-skeleton       rank a base's orientations by pre-score alone, not by SME on\n"
    "                      the rooms' skeletons (orient_skeleton.h), for comparison\n"
    "  --orient-near F     SME matches whole only the orientations whose skeleton scores\n"
    "                      within F of the best one's (0..1; default cdsr-sme's, 0.10;\n"
    "                      1: always --orientations of them), for comparison\n"
    "  --blur M            the combined answer's votes blurred by a Gaussian of M metres\n"
    "                      (default cdsr-sme's, 0.2; 0: not blurred), for comparison\n"
    "  --taught-from both|hand|drawing  the bases' regions: each type taught twice,\n"
    "                      by the world's hand-written boundary and from the annotators'\n"
    "                      drawings, each teaching answering (default; as make library\n"
    "                      ships data/library: cdsr-library --with-annotations,\n"
    "                      services/sme/library/library.h), or the hand-written ones only,\n"
    "                      or the drawings' only (cdsr-library --from-annotations;\n"
    "                      services/sme/transfer/encode_world.h). The manually encoded\n"
    "                      column stays by hand\n"
    "  --bases-out DIR     keep the bases as the case library cdsr-sme would load, in DIR\n"
    "                      (made when missing; must hold no .case file), to replay an\n"
    "                      instance: cdsr-sme --library DIR --exclude-base ROOM, and\n"
    "                      cdsr-query --target-case (with --case-out)\n"
    "  --check-chosen      also ask the query path (cdsr_transfer_find) for every\n"
    "                      instance and fail when it answers another base than the\n"
    "                      chosen column (which applies its rule to the per-base runs)\n"
    "                      or another polygon than the combined column\n"
    "  --macfac            also print MAC/FAC's table: for k = 1 .. 24 and all, how\n"
    "                      often the rule over MAC's first k candidates (cdsr-sme\n"
    "                      --retrieve K) chooses the chosen column's base, and its\n"
    "                      precision and recall\n"
    "  --case-out DIR      write each room's target case (the QSR of its map alone, as\n"
    "                      cdsr-qsr publishes it; lib/case.h text) to DIR/NAME.case\n"
    "  --quiet             no progress line on stderr\n"
    "  --help              this text\n"
    "\n"
    "Exit status: 0 done (rooms that failed to load or map are listed and left out);\n"
    "1 an output could not be written or the run failed; 2 bad usage.\n";

typedef struct {
    bool tty, quiet;
    const char *phase;
    double t0;
} progress_t;

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + ts.tv_nsec * 1e-9;
}

static void progress_line(progress_t *pg, bool final, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static void progress_line(progress_t *pg, bool final, const char *fmt, ...)
{
    if (pg->quiet) return;
    char buf[400];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    if (pg->tty) fprintf(stderr, "\r\033[K[%5.1f s] %s: %s%s", now_s() - pg->t0, pg->phase, buf, final ? "\n" : "");
    else if (final) fprintf(stderr, "[%5.1f s] %s: %s\n", now_s() - pg->t0, pg->phase, buf);
}

static void on_room(void *user, const cdsr_eval_room_t *room, int i, int n, double p)
{
    progress_t *pg = user;
    const char *name = room->world ? room->world->name : room->path;
    if (p >= 1.0 && !room->ok)
        progress_line(pg, true, "room %d/%d %s FAILED: %s", i + 1, n, name, room->error);
    else if (p >= 1.0)
        progress_line(pg, !pg->tty || i + 1 == n, "room %d/%d %s mapped (%.1f s)", i + 1, n, name, room->seconds);
    else
        progress_line(pg, false, "room %d/%d %s %3.0f%%", i + 1, n, name, 100 * p);
}

static void on_instance_progress(void *user, int i, int n, const char *room, const char *type)
{
    progress_t *pg = user;
    if (i == n) progress_line(pg, true, "%d instances evaluated", n);
    else if (pg->tty) progress_line(pg, false, "instance %d/%d %s %s", i + 1, n, room, type);
}

typedef struct {
    progress_t *pg;
    const char *dir;
    cdsr_eval_source_t source;
    int written, failed;
} figures_t;

static void on_instance(void *user, const cdsr_eval_instance_view_t *v)
{
    figures_t *f = user;
    if (!f->dir) return;
    char path[2048], err[1024] = "";
    if (cdsr_eval_figure(v, f->source, f->dir, path, sizeof path, err, sizeof err) == 0) f->written++;
    else {
        f->failed++;
        fprintf(stderr, "cdsr-eval: figure: %s\n", err);
    }
}

typedef struct {
    progress_t *pg;
    figures_t *fig;
} run_user_t;

static void run_progress(void *user, int i, int n, const char *room, const char *type)
{
    on_instance_progress(((run_user_t *)user)->pg, i, n, room, type);
}

static void run_instance(void *user, const cdsr_eval_instance_view_t *v)
{
    on_instance(((run_user_t *)user)->fig, v);
}

static int has_suffix_files(const char *dir, const char *suffix)
{
    DIR *d = opendir(dir);
    if (!d) return -1;
    int n = 0;
    struct dirent *de;
    size_t sl = strlen(suffix);
    while ((de = readdir(d))) {
        size_t len = strlen(de->d_name);
        if (len > sl && strcmp(de->d_name + len - sl, suffix) == 0 && de->d_name[0] != '.') n++;
    }
    closedir(d);
    return n;
}

static int write_file(const char *path, int (*fn)(const cdsr_eval_results_t *, const cdsr_eval_report_options_t *, FILE *),
                      const cdsr_eval_results_t *res, const cdsr_eval_report_options_t *ro)
{
    FILE *f = fopen(path, "w");
    if (!f) {
        fprintf(stderr, "cdsr-eval: %s: %s\n", path, strerror(errno));
        return -1;
    }
    int rc = fn ? fn(res, ro, f) : cdsr_eval_report_csv(res, f);
    if (fclose(f) != 0) rc = -1;
    if (rc) fprintf(stderr, "cdsr-eval: %s: write error\n", path);
    return rc;
}

/* Each built room's case into DIR/NAME.case; -1 when one cannot be written. */
static int write_cases(const cdsr_eval_rooms_t *rooms, const char *dir)
{
    if (mkdir(dir, 0777) != 0 && errno != EEXIST) {
        fprintf(stderr, "cdsr-eval: --case-out %s: %s\n", dir, strerror(errno));
        return -1;
    }
    for (int i = 0; i < rooms->nrooms; i++) {
        const cdsr_eval_room_t *r = &rooms->rooms[i];
        if (!r->ok) continue;
        char path[2048];
        snprintf(path, sizeof path, "%s/%s.case", dir, r->world->name);
        FILE *f = fopen(path, "w");
        int rc = f ? cdsr_case_write(&r->target, f) : -1;
        if (f && fclose(f) != 0) rc = -1;
        if (rc) {
            fprintf(stderr, "cdsr-eval: %s: cannot write\n", path);
            return -1;
        }
    }
    return 0;
}

static void list_failures(const cdsr_eval_rooms_t *rooms, const char *what, FILE *f)
{
    for (int i = 0; i < rooms->nrooms; i++) {
        const cdsr_eval_room_t *r = &rooms->rooms[i];
        if (!r->ok) fprintf(f, "left out (%s): %s: %s\n", what, r->path, r->error);
        else if (r->base_notes[0]) fprintf(f, "note: %s: %s\n", r->world->name, r->base_notes);
    }
}

int main(int argc, char **argv)
{
    cdsr_heap_keep(CDSR_HEAP_KEEP_SME); /* matches one after another: heap.h */
    enum { O_SOURCE = 1, O_WORLDS, O_TARGETS, O_LIBRARY, O_JSON, O_CSV, O_MD, O_FIGURES, O_SAMPLE, O_WORST, O_SEED,
           O_QUIET, O_HELP, O_CHECK, O_JOBS, O_CASE_OUT, O_UNTIL, O_MACFAC, O_NO_KINDS, O_NO_FALLBACKS, O_TAUGHT, O_BASES_OUT, O_ORIENT, O_NO_SKELETON, O_NEAR, O_BLUR };
    static const struct option longopts[] = {
        {"source", required_argument, 0, O_SOURCE},   {"worlds", required_argument, 0, O_WORLDS},
        {"targets", required_argument, 0, O_TARGETS}, {"library", required_argument, 0, O_LIBRARY},
        {"json", required_argument, 0, O_JSON},       {"csv", required_argument, 0, O_CSV},
        {"markdown", required_argument, 0, O_MD},     {"figures", required_argument, 0, O_FIGURES},
        {"sample-sd", no_argument, 0, O_SAMPLE},      {"worst", required_argument, 0, O_WORST},
        {"seed", required_argument, 0, O_SEED},       {"quiet", no_argument, 0, O_QUIET},
        {"help", no_argument, 0, O_HELP},             {"check-chosen", no_argument, 0, O_CHECK},
        {"jobs", required_argument, 0, O_JOBS},       {"case-out", required_argument, 0, O_CASE_OUT},
        {"tour-until-us", required_argument, 0, O_UNTIL}, {"macfac", no_argument, 0, O_MACFAC},
        {"no-kinds", no_argument, 0, O_NO_KINDS},         {"no-fallbacks", no_argument, 0, O_NO_FALLBACKS},
        {"orientations", required_argument, 0, O_ORIENT}, {"no-skeleton", no_argument, 0, O_NO_SKELETON},
        {"orient-near", required_argument, 0, O_NEAR},
        {"blur", required_argument, 0, O_BLUR},
        {"taught-from", required_argument, 0, O_TAUGHT},  {"bases-out", required_argument, 0, O_BASES_OUT},
        {0, 0, 0, 0}};
    const char *worlds = "data/worlds", *targets_dir = NULL, *library_dir = NULL, *json = NULL, *csv = NULL,
               *md = NULL, *figures = NULL;
    cdsr_eval_source_t source = CDSR_EVAL_SOURCE_TRUTH;
    cdsr_eval_report_options_t ro;
    cdsr_eval_report_options_default(&ro);
    cdsr_eval_pipeline_options_t po;
    cdsr_eval_pipeline_options_default(&po);
    progress_t pg = {isatty(2), false, "eval", now_s()};
    bool check_chosen = false, macfac = false, no_kinds = false, no_fallbacks = false, from_drawings = false,
         with_drawings = true;
    int orientations = 0; /* the transfer's default */
    bool no_skeleton = false;
    double orient_near = -1; /* the transfer's default */
    double blur = -1;        /* the transfer's default */
    int jobs = 1;
    const char *case_out = NULL, *bases_out = NULL;
    int c;
    char *end;
    while ((c = getopt_long(argc, argv, "", longopts, NULL)) != -1) {
        switch (c) {
        case O_SOURCE:
            if (cdsr_eval_source_parse(optarg, &source) != 0) {
                fprintf(stderr, "cdsr-eval: --source: expected truth or pipeline, got '%s'\n", optarg);
                return 2;
            }
            break;
        case O_WORLDS: worlds = optarg; break;
        case O_TARGETS: targets_dir = optarg; break;
        case O_LIBRARY: library_dir = optarg; break;
        case O_JSON: json = optarg; break;
        case O_CSV: csv = optarg; break;
        case O_MD: md = optarg; break;
        case O_FIGURES: figures = optarg; break;
        case O_SAMPLE: ro.sample_sd = true; break;
        case O_WORST:
            ro.worst = (int)strtol(optarg, &end, 10);
            if (*end || ro.worst < 0 || ro.worst > 1000) {
                fprintf(stderr, "cdsr-eval: --worst: expected 0..1000, got '%s'\n", optarg);
                return 2;
            }
            break;
        case O_SEED:
            errno = 0;
            po.seed = strtoull(optarg, &end, 10);
            if (*end || errno || optarg[0] == '-') {
                fprintf(stderr, "cdsr-eval: --seed: expected a number, got '%s'\n", optarg);
                return 2;
            }
            break;
        case O_QUIET: pg.quiet = true; break;
        case O_CHECK: check_chosen = true; break;
        case O_MACFAC: macfac = true; break;
        case O_NO_KINDS: no_kinds = true; break;
        case O_NO_FALLBACKS: no_fallbacks = true; break;
        case O_NO_SKELETON:
            no_skeleton = true;
            break;
        case O_NEAR:
            orient_near = strtod(optarg, &end);
            if (*end || !(orient_near >= 0 && orient_near <= 1)) {
                fprintf(stderr, "cdsr-eval: --orient-near: expected 0 to 1, got '%s'\n", optarg);
                return 2;
            }
            break;
        case O_BLUR:
            blur = strtod(optarg, &end);
            if (*end || !(blur >= 0 && blur <= 10)) {
                fprintf(stderr, "cdsr-eval: --blur: expected 0 to 10 (m), got '%s'\n", optarg);
                return 2;
            }
            break;
        case O_ORIENT: {
            char *end;
            orientations = (int)strtol(optarg, &end, 10);
            if (*end || orientations < 1 || orientations > 8) {
                fprintf(stderr, "cdsr-eval: --orientations: expected 1 to 8, got '%s'\n", optarg);
                return 2;
            }
            break;
        }
        case O_TAUGHT:
            if (strcmp(optarg, "hand") != 0 && strcmp(optarg, "drawing") != 0 && strcmp(optarg, "both") != 0) {
                fprintf(stderr, "cdsr-eval: --taught-from: expected hand, drawing or both, got '%s'\n", optarg);
                return 2;
            }
            from_drawings = strcmp(optarg, "drawing") == 0;
            with_drawings = strcmp(optarg, "both") == 0;
            break;
        case O_CASE_OUT: case_out = optarg; break;
        case O_BASES_OUT:
            if (has_suffix_files(optarg, ".case") > 0) {
                fprintf(stderr, "cdsr-eval: --bases-out %s: the directory holds .case files; give a new or empty one\n",
                        optarg);
                return 2;
            }
            bases_out = optarg;
            break;
        case O_UNTIL:
            errno = 0;
            po.until_us = strtoll(optarg, &end, 10);
            if (*end || errno || po.until_us <= 0) {
                fprintf(stderr, "cdsr-eval: --tour-until-us: expected a positive number, got '%s'\n", optarg);
                return 2;
            }
            break;
        case O_JOBS:
            jobs = (int)strtol(optarg, &end, 10);
            if (*end || jobs < 1 || jobs > CDSR_EVAL_MAX_JOBS) {
                fprintf(stderr, "cdsr-eval: --jobs: expected 1..%d, got '%s'\n", CDSR_EVAL_MAX_JOBS, optarg);
                return 2;
            }
            break;
        case O_HELP: fputs(USAGE, stdout); return 0;
        default: fputs(USAGE, stderr); return 2;
        }
    }
    if (optind < argc) {
        fprintf(stderr, "cdsr-eval: unexpected argument '%s'\n", argv[optind]);
        return 2;
    }
    if (library_dir && !targets_dir) {
        fprintf(stderr, "cdsr-eval: --library goes with --targets\n");
        return 2;
    }
    if (figures && mkdir(figures, 0777) != 0 && errno != EEXIST) {
        fprintf(stderr, "cdsr-eval: --figures %s: %s\n", figures, strerror(errno));
        return 1;
    }
    char err[CDSR_EVAL_ERROR_MAX] = "";
    const char *sname = cdsr_eval_source_name(source);
    char phase[64];
    snprintf(phase, sizeof phase, "eval %s", sname);
    pg.phase = phase;

    /* The bases, and the targets (the same rooms unless --targets). */
    cdsr_eval_rooms_t bases, targets;
    memset(&bases, 0, sizeof bases);
    memset(&targets, 0, sizeof targets);
    cdsr_library_t lib;
    cdsr_library_init(&lib);
    bool bases_are_cases = false;
    const char *bdir = targets_dir ? (library_dir ? library_dir : "data/worlds") : worlds;
    int rc = 1;
    if (targets_dir && has_suffix_files(bdir, ".world") <= 0 && has_suffix_files(bdir, ".case") > 0)
        bases_are_cases = true;
    if (bases_are_cases) {
        if (cdsr_library_load(&lib, bdir, err, sizeof err) != CDSR_LIBRARY_OK) {
            fprintf(stderr, "cdsr-eval: library %s: %s\n", bdir, err);
            goto out;
        }
    } else {
        if (cdsr_eval_rooms_load(&bases, bdir, err, sizeof err) < 0) {
            fprintf(stderr, "cdsr-eval: %s\n", err);
            goto out;
        }
        cdsr_eval_rooms_build(&bases, source, &po, jobs, on_room, &pg);
        bases.from_drawings = from_drawings;
        bases.with_drawings = with_drawings;
        bases.bases_out = bases_out;
        if (cdsr_eval_library_of_rooms(&bases, &lib, err, sizeof err) < 0) {
            fprintf(stderr, "cdsr-eval: %s\n", err);
            goto out;
        }
    }
    const cdsr_eval_rooms_t *tgt = &bases;
    if (targets_dir) {
        if (cdsr_eval_rooms_load(&targets, targets_dir, err, sizeof err) < 0) {
            fprintf(stderr, "cdsr-eval: %s\n", err);
            goto out;
        }
        cdsr_eval_rooms_build(&targets, source, &po, jobs, on_room, &pg);
        tgt = &targets;
    }
    if (lib.nentries == 0) {
        fprintf(stderr, "cdsr-eval: no taught room to transfer from in %s\n", bdir);
        goto out;
    }

    cdsr_eval_results_t res;
    cdsr_eval_results_init(&res, sname);
    figures_t fig = {&pg, figures, source, 0, 0};
    run_user_t ru = {&pg, &fig};
    cdsr_eval_macfac_t mf;
    cdsr_eval_macfac_init(&mf);
    cdsr_eval_run_options_t opt = {bases_are_cases ? NULL : &bases, run_instance, run_progress, &ru, check_chosen, 0,
                                   macfac ? &mf : NULL, no_kinds, no_fallbacks, orientations, no_skeleton, orient_near,
                                   blur};
    int ninst = cdsr_eval_run(tgt, &lib, &opt, &res, err, sizeof err);
    if (ninst < 0) {
        fprintf(stderr, "cdsr-eval: %s\n", err);
        cdsr_eval_results_clear(&res);
        goto out;
    }
    char title[1024];
    const char *taught = bases_are_cases ? "as their library files teach them"
                         : with_drawings ? "taught by hand and from drawings"
                         : from_drawings ? "taught from drawings"
                                         : "taught by hand";
    snprintf(title, sizeof title, "cdsr-eval: targets %s, bases %s (%d taught rooms, %s)",
             targets_dir ? targets_dir : worlds, bdir, lib.nentries, taught);
    ro.title = title;
    rc = 0;
    if (cdsr_eval_report_text(&res, &ro, stdout) != 0) rc = 1;
    if (!bases_are_cases) list_failures(&bases, "base", stdout);
    if (targets_dir) list_failures(&targets, "target", stdout);
    if (case_out && write_cases(tgt, case_out)) rc = 1;
    if (json && write_file(json, cdsr_eval_report_json, &res, &ro)) rc = 1;
    if (csv && write_file(csv, NULL, &res, &ro)) rc = 1;
    if (md && write_file(md, cdsr_eval_report_markdown, &res, &ro)) rc = 1;
    if (figures) {
        progress_line(&pg, true, "%d figures in %s%s", fig.written, figures, fig.failed ? " (some failed)" : "");
        if (fig.failed) rc = 1;
    }
    if (macfac)
        cdsr_eval_macfac_print(&mf, stdout);
    if (check_chosen) {
        printf("check: the query path agrees with the chosen and combined columns on %d of %d instances\n",
               ninst - opt.chosen_disagreements, ninst);
        if (opt.chosen_disagreements) rc = 1;
    }
    progress_line(&pg, true, "done");
    cdsr_eval_results_clear(&res);
out:
    cdsr_library_free(&lib);
    cdsr_eval_rooms_free(&bases);
    cdsr_eval_rooms_free(&targets);
    return rc;
}
