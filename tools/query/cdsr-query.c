/* cdsr-query: ask cdsr-sme for a region, list the region types it knows, or
 * teach it a region; wait for the REGION_RESULT, print it, log it. */
#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include <lcm/lcm.h>

#include "case.h"
#include "cdsr_region_query_t.h"
#include "cdsr_region_result_t.h"
#include "cdsr_region_teach_t.h"
#include "geom.h"
#include "query_json.h"
#include "case_msg.h"
#include "runtime.h"
#include "fact.h"
#include "services/sme/transfer_msg.h"
#include "validate.h"

enum { EXIT_OK = 0, EXIT_STATUS = 1, EXIT_USAGE = 2, EXIT_TIMEOUT = 3, EXIT_BUS = 4, EXIT_NOT_ENCODABLE = 5 };
#define MAX_SEGMENTS 63
/* Names (region type, room) hold at most 63 characters: lib/validate.c drops longer. */
#define CDSR_QUERY_NAME_MAX 64

static void usage(FILE *f)
{
    fprintf(f,
            "usage: cdsr-query [options] REGION_TYPE        find a region in the current room\n"
            "       cdsr-query [options] --list             the region types the library knows\n"
            "       cdsr-query [options] --teach ROOM REGION_TYPE (--segment 'FROM TO')... | --region-file FILE\n"
            "                                               teach (add or replace) a region of library room ROOM\n"
            "       cdsr-query [options] --teach ROOM REGION_TYPE --polygon 'X1,Y1 X2,Y2 ...'\n"
            "                                               teach it by drawing: cdsr-sme finds the anchor\n"
            "                                               expressions that reproduce the polygon best\n"
            "       cdsr-query [options] --send-case FILE   publish FILE as QSR_CASE (the current room) and exit,\n"
            "                                               for tests and demos without cdsr-qsr\n"
            "\n"
            "Publishes REGION_QUERY (or REGION_TEACH) and waits for cdsr-sme's REGION_RESULT.\n"
            "\n"
            "  --timeout S        seconds to wait for the answer (default 30: a first query on\n"
            "                     the largest dataset room takes a few seconds; cdsr-sme's own\n"
            "                     --budget-ms safety net is longer, so a slow machine may need more)\n"
            "  --json             print the result as one JSON object\n"
            "  --base ROOM        transfer from this library room only\n"
            "  --target-case FILE the target (or, with --teach, the room) as a case file (facts,\n"
            "                     ;@anchor, ;@room: lib/case.h) instead of the current room, the\n"
            "                     latest QSR_CASE cdsr-sme has (--room-case is the same option)\n"
            "  --segment 'F T'    a boundary segment from anchor F to anchor T, e.g.\n"
            "                     '(YMaxXFewestFn Room) (YMinXFewestFn Room)'; in order, at least 2\n"
            "  --region-file FILE the region's regionType/boundarySegment facts in the notation\n"
            "  --polygon 'X,Y ...' the region as drawn, in the room's map frame (3..256 points):\n"
            "                     cdsr-sme encodes it on the room's anchor points, maximising the\n"
            "                     intersection over union with it, teaches that and answers with\n"
            "                     the encoding, its polygon and its IoU (the score); a drawing\n"
            "                     no encoding reproduces (cdsr-sme --min-iou) is refused\n"
            "  --log FILE         append each query and its result as one JSON line to FILE\n"
            "                     (default $CDSR_RUN_DIR/cdsr-queries.jsonl when CDSR_RUN_DIR is set,\n"
            "                     else ./cdsr-queries.jsonl)\n"
            "  --no-log           do not log\n"
            "  --id N             the query id (default: random)\n"
            "%s"
            "\n"
            "Exit status: 0 the answer is ok; 1 cdsr-sme answered with an error status (printed);\n"
            "2 bad usage or an unreadable file; 3 no answer within --timeout (is cdsr-sme running\n"
            "on this bus?); 4 the LCM bus could not be opened; 5 the drawn region was refused: no\n"
            "anchor encoding reproduces it (the best IoU and why are printed).\n",
            cdsr_runtime_options_help());
}

typedef struct {
    int64_t id;
    cdsr_region_result_t *result;   /* a copy, once answered */
    bool warned;                    /* an invalid REGION_RESULT was reported */
} wait_t;

/* Checked before the generated decoder runs: any process on the bus can
 * publish on REGION_RESULT while we wait. */
static void on_result(const lcm_recv_buf_t *rbuf, const char *channel, void *user)
{
    wait_t *w = user;
    cdsr_region_result_t m;
    char why[CDSR_WIRE_WHY_MAX];
    int rc = cdsr_wire_decode(&cdsr_wire_cdsr_region_result_t, rbuf->data, rbuf->data_size, &m, why, sizeof why);
    if (rc == 0 && cdsr_validate_region_result(&m, why, sizeof why) != 0) {
        cdsr_wire_cleanup(&cdsr_wire_cdsr_region_result_t, &m);
        rc = -1;
    }
    if (rc != 0) {
        if (!w->warned)
            fprintf(stderr, "cdsr-query: dropped an invalid %s (further ones are not reported): %s\n", channel, why);
        w->warned = true;
        return;
    }
    if (m.query_id == w->id && !w->result)
        w->result = cdsr_region_result_t_copy(&m);
    cdsr_wire_cleanup(&cdsr_wire_cdsr_region_result_t, &m);
}

static int64_t mono_us(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (int64_t)ts.tv_sec * 1000000 + ts.tv_nsec / 1000;
}

static double result_area(const cdsr_region_result_t *r)
{
    double a = 0;
    for (int i = 0; i < r->npoints; i++) {
        int j = (i + 1) % r->npoints;
        a += r->xs[i] * r->ys[j] - r->xs[j] * r->ys[i];
    }
    return fabs(a) / 2;
}

static const char *status_name(int s)
{
    static const char *names[] = {"ok",        "no-target-case", "unknown-region-type", "no-taught-room", "no-mapping",
                                  "timed-out", "bad-request",    "internal-error",      "not-encodable"};
    return s >= 0 && s <= CDSR_REGION_RESULT_T_NOT_ENCODABLE ? names[s] : "unknown-status";
}

static void print_text(const char *request, const cdsr_region_result_t *r, int64_t rtt_us)
{
    if (strcmp(request, "list") == 0) {
        for (int i = 0; i < r->ntypes; i++)
            printf("%s\n", r->types[i]);
        fprintf(stderr, "%s\n", r->message);
        return;
    }
    if (strcmp(request, "teach") == 0) {
        printf("teach %s in %s: %s: %s\n", r->region_type, r->base_room, status_name(r->status), r->message);
        if (r->npoints > 0) {
            printf("encoding: IoU %.3f with the drawing; polygon: %d points, area %.3f m^2\n", r->score, r->npoints,
                   result_area(r));
            for (int i = 0; i < r->npoints; i++)
                printf("  %.3f %.3f\n", r->xs[i], r->ys[i]);
        }
        return;
    }
    printf("%s: %s", r->region_type, status_name(r->status));
    if (r->status == CDSR_REGION_RESULT_T_OK)
        printf(" (from %s, mapping %d, score %.4g, %d correspondences, %d inferences)", r->base_room,
               r->mapping_rank, r->score, r->ncorrespondences, r->ninferences);
    printf("\n");
    if (r->npoints > 0) {
        printf("polygon: %d points, area %.3f m^2\n", r->npoints, result_area(r));
        for (int i = 0; i < r->npoints; i++)
            printf("  %.3f %.3f\n", r->xs[i], r->ys[i]);
    }
    printf("time: %.3f ms in cdsr-sme, %.3f ms round trip\n", r->elapsed_us / 1000.0, rtt_us / 1000.0);
    if (r->message[0])
        printf("message: %s\n", r->message);
}

/* The region facts for a teach: from --segment or --region-file. */
static int region_facts(const char *type, char **segments, int nseg, const char *file, cdsr_fact_t *facts, int *nfacts)
{
    char err[CDSR_CASE_ERROR_MAX];
    *nfacts = 0;
    if (file) {
        cdsr_case_t c;
        cdsr_case_init(&c);
        if (cdsr_case_load(&c, file, err) != 0) {
            fprintf(stderr, "cdsr-query: %s\n", err);
            return -1;
        }
        if (c.nfacts < 1 || c.nfacts > MAX_SEGMENTS + 1) {
            fprintf(stderr, "cdsr-query: %s: %d facts: expected 1..%d region facts\n", file, c.nfacts, MAX_SEGMENTS + 1);
            cdsr_case_clear(&c);
            return -1;
        }
        for (int i = 0; i < c.nfacts; i++) {
            if (cdsr_casemsg_fact_from_text(c.facts[i].text, c.facts[i].has_strength, c.facts[i].strength,
                                            &facts[i], err, sizeof err) != 0) {
                fprintf(stderr, "cdsr-query: %s: fact %d: %s\n", file, i + 1, err);
                cdsr_case_clear(&c);
                return -1;
            }
            *nfacts = i + 1;
        }
        cdsr_case_clear(&c);
        return 0;
    }
    char entity[96];
    snprintf(entity, sizeof entity, "CDSR%s", type);
    char text[CDSR_CASE_FACT_MAX];
    snprintf(text, sizeof text, "(regionType %s %s)", entity, type);
    if (cdsr_casemsg_fact_from_text(text, 0, 0, &facts[0], err, sizeof err) != 0) {
        fprintf(stderr, "cdsr-query: %s\n", err);
        return -1;
    }
    *nfacts = 1;
    for (int i = 0; i < nseg; i++) {
        int n = snprintf(text, sizeof text, "(boundarySegment %s %s)", entity, segments[i]);
        cdsr_fact_parts_t p;
        if (n < 0 || (size_t)n >= sizeof text || cdsr_fact_split(text, &p, err, sizeof err) != 0 || p.nargs != 3) {
            fprintf(stderr, "cdsr-query: --segment '%s': expected two anchor expressions, e.g. "
                            "'(YMaxXFewestFn Room) (YMinXFewestFn Room)'\n", segments[i]);
            return -1;
        }
        if (cdsr_casemsg_fact_from_text(text, 0, 0, &facts[*nfacts], err, sizeof err) != 0) {
            fprintf(stderr, "cdsr-query: --segment '%s': %s\n", segments[i], err);
            return -1;
        }
        (*nfacts)++;
    }
    return 0;
}

/* --polygon 'X1,Y1 X2,Y2 ...' into xs, ys (at most max points). */
static int parse_polygon(const char *text, double *xs, double *ys, int max, int *n)
{
    *n = 0;
    const char *p = text;
    while (*p) {
        while (*p == ' ' || *p == '\t')
            p++;
        if (!*p)
            break;
        char *end;
        double x = strtod(p, &end);
        if (end == p || *end != ',')
            return -1;
        p = end + 1;
        double y = strtod(p, &end);
        if (end == p || (*end && *end != ' ' && *end != '\t') || !isfinite(x) || !isfinite(y))
            return -1;
        p = end;
        if (*n >= max)
            return -1;
        xs[*n] = x;
        ys[*n] = y;
        (*n)++;
    }
    return *n >= 3 ? 0 : -1;
}

/* --send-case: one QSR_CASE and out. */
static int send_case_file(const cdsr_runtime_options_t *ropt, const char *file)
{
    cdsr_case_t c;
    cdsr_case_init(&c);
    char err[CDSR_CASE_ERROR_MAX + 256];
    cdsr_qsr_case_t m;
    if (cdsr_case_load(&c, file, err) != 0 || cdsr_case_to_msg(&c, cdsr_runtime_now_us(), &m, err) != 0) {
        fprintf(stderr, "cdsr-query: %s\n", err);
        cdsr_case_clear(&c);
        return EXIT_USAGE;
    }
    cdsr_case_clear(&c);
    char url[CDSR_URL_MAX];
    cdsr_runtime_url_resolve(ropt->lcm_url, url, sizeof url);
    lcm_t *lcm = lcm_create(url);
    m.utime = cdsr_runtime_now_us();
    int rc = lcm ? cdsr_qsr_case_t_publish(lcm, "QSR_CASE", &m) : -1;
    cdsr_case_msg_free(&m);
    if (lcm)
        lcm_destroy(lcm);
    if (rc != 0) {
        fprintf(stderr, "cdsr-query: cannot publish on the LCM bus %s\n", url);
        return EXIT_BUS;
    }
    return EXIT_OK;
}

int main(int argc, char **argv)
{
    char err[1024];
    cdsr_runtime_options_t ropt;
    int rc = cdsr_runtime_main_start("cdsr-query", &ropt, &argc, argv, usage);
    if (rc >= 0)
        return rc;
    double timeout = 30.0;
    bool json = false, list = false, teach = false, nolog = false;
    const char *send_case = NULL;
    const char *base = "", *target_file = NULL, *region_file = NULL, *log_path = NULL, *teach_room = NULL;
    char *segments[MAX_SEGMENTS];
    int nseg = 0;
    const char *polygon = NULL;
    static double pxs[CDSR_REGION_TEACH_T_MAX_POLYGON], pys[CDSR_REGION_TEACH_T_MAX_POLYGON];
    int npoly = 0;
    int64_t id = 0;
    static const struct option longopts[] = {
        {"timeout", required_argument, NULL, 't'},     {"json", no_argument, NULL, 'j'},
        {"list", no_argument, NULL, 'L'},              {"teach", required_argument, NULL, 'T'},
        {"base", required_argument, NULL, 'b'},        {"target-case", required_argument, NULL, 'c'},
        {"room-case", required_argument, NULL, 'c'},
        {"segment", required_argument, NULL, 's'},     {"region-file", required_argument, NULL, 'r'},
        {"log", required_argument, NULL, 'g'},         {"no-log", no_argument, NULL, 'n'},
        {"id", required_argument, NULL, 'i'},          {"send-case", required_argument, NULL, 'S'},
        {"polygon", required_argument, NULL, 'P'},
        {NULL, 0, NULL, 0}};
    int o;
    while ((o = getopt_long(argc, argv, "", longopts, NULL)) != -1) {
        char *end = NULL;
        switch (o) {
        case 't':
            timeout = strtod(optarg, &end);
            if (*end || !(timeout > 0) || timeout > 3600) {
                fprintf(stderr, "cdsr-query: --timeout %s: expected seconds in (0, 3600]\n", optarg);
                return EXIT_USAGE;
            }
            break;
        case 'j': json = true; break;
        case 'L': list = true; break;
        case 'T': teach = true; teach_room = optarg; break;
        case 'b': base = optarg; break;
        case 'c': target_file = optarg; break;
        case 's':
            if (nseg >= MAX_SEGMENTS) {
                fprintf(stderr, "cdsr-query: more than %d --segment\n", MAX_SEGMENTS);
                return EXIT_USAGE;
            }
            segments[nseg++] = optarg;
            break;
        case 'r': region_file = optarg; break;
        case 'P':
            polygon = optarg;
            if (parse_polygon(optarg, pxs, pys, CDSR_REGION_TEACH_T_MAX_POLYGON, &npoly) != 0) {
                fprintf(stderr, "cdsr-query: --polygon '%s': expected 3..%d points 'X,Y X,Y ...'\n", optarg,
                        CDSR_REGION_TEACH_T_MAX_POLYGON);
                return EXIT_USAGE;
            }
            break;
        case 'S': send_case = optarg; break;
        case 'g': log_path = optarg; break;
        case 'n': nolog = true; break;
        case 'i':
            id = strtoll(optarg, &end, 10);
            if (*end) {
                fprintf(stderr, "cdsr-query: --id %s: expected an integer\n", optarg);
                return EXIT_USAGE;
            }
            break;
        default:
            usage(stderr);
            return EXIT_USAGE;
        }
    }
    if (send_case)
        return send_case_file(&ropt, send_case);
    const char *type = optind < argc ? argv[optind] : "";
    if ((list && (optind != argc || teach)) || (!list && optind != argc - 1)) {
        fprintf(stderr, "cdsr-query: expected one REGION_TYPE, or --list alone (see --help)\n");
        return EXIT_USAGE;
    }
    /* cdsr-sme drops a name it cannot hold: refuse it here, not by a timeout. */
    const char *names[][2] = {{"REGION_TYPE", type}, {"--base", base}, {"--teach ROOM", teach_room}};
    for (size_t i = 0; i < sizeof names / sizeof names[0]; i++)
        if (names[i][1] && strlen(names[i][1]) >= CDSR_QUERY_NAME_MAX) {
            fprintf(stderr, "cdsr-query: %s '%.20s...' is %zu characters; at most %d\n", names[i][0], names[i][1],
                    strlen(names[i][1]), CDSR_QUERY_NAME_MAX - 1);
            return EXIT_USAGE;
        }
    if (teach && ((nseg > 0) + (region_file != NULL) + (polygon != NULL) != 1 || (nseg > 0 && nseg < 2))) {
        fprintf(stderr, "cdsr-query: --teach needs at least two --segment, one --region-file or one --polygon\n");
        return EXIT_USAGE;
    }
    if (!teach && (nseg > 0 || region_file || polygon)) {
        fprintf(stderr, "cdsr-query: --segment, --region-file and --polygon go with --teach\n");
        return EXIT_USAGE;
    }
    if (id == 0) {
        struct timespec ts;
        clock_gettime(CLOCK_REALTIME, &ts);
        id = (((int64_t)getpid() << 32) ^ ts.tv_nsec ^ ((int64_t)ts.tv_sec << 20)) & INT64_MAX;
    }

    cdsr_case_t tcase;
    cdsr_case_init(&tcase);
    cdsr_qsr_case_t tmsg;
    memset(&tmsg, 0, sizeof tmsg);
    tmsg.room = "";
    bool have_tmsg = false;
    if (target_file) {
        char cerr[CDSR_CASE_ERROR_MAX];
        if (cdsr_case_load(&tcase, target_file, cerr) != 0) {
            fprintf(stderr, "cdsr-query: %s\n", cerr);
            return EXIT_USAGE;
        }
        if (cdsr_case_to_msg(&tcase, cdsr_runtime_now_us(), &tmsg, err) != 0) {
            fprintf(stderr, "cdsr-query: %s: %s\n", target_file, err);
            return EXIT_USAGE;
        }
        have_tmsg = true;
    }
    cdsr_fact_t facts[MAX_SEGMENTS + 1];
    int nfacts = 0;
    if (teach && !polygon && region_facts(type, segments, nseg, region_file, facts, &nfacts) != 0)
        return EXIT_USAGE;

    char url[CDSR_URL_MAX];
    cdsr_runtime_url_resolve(ropt.lcm_url, url, sizeof url);
    lcm_t *lcm = lcm_create(url);
    if (!lcm) {
        fprintf(stderr, "cdsr-query: cannot open the LCM bus %s (for udpm, a multicast route is needed: "
                        "sudo ip route add 224.0.0.0/4 dev lo)\n", url);
        return EXIT_BUS;
    }
    wait_t w = {.id = id, .result = NULL};
    lcm_subscription_t *sub = lcm_subscribe(lcm, "REGION_RESULT", on_result, &w);
    const char *request = teach ? "teach" : list ? "list" : "find";
    int64_t t0 = mono_us();
    if (teach) {
        cdsr_region_teach_t t = {.utime = cdsr_runtime_now_us(),
                                 .request_id = id,
                                 .room_name = (char *)teach_room,
                                 .use_current_room = !have_tmsg,
                                 .room_case = tmsg,
                                 .region_type = (char *)type,
                                 .nregion_facts = nfacts,
                                 .region_facts = facts,
                                 .npolygon = npoly,
                                 .polygon_x = pxs,
                                 .polygon_y = pys};
        rc = cdsr_region_teach_t_publish(lcm, "REGION_TEACH", &t);
    } else {
        cdsr_region_query_t q = {.utime = cdsr_runtime_now_us(),
                                 .query_id = id,
                                 .request = list ? CDSR_REGION_QUERY_T_LIST_TYPES : CDSR_REGION_QUERY_T_FIND,
                                 .region_type = (char *)type,
                                 .base_room = (char *)base,
                                 .has_target = have_tmsg,
                                 .target = tmsg};
        rc = cdsr_region_query_t_publish(lcm, "REGION_QUERY", &q);
    }
    if (rc != 0) {
        fprintf(stderr, "cdsr-query: publish failed on %s\n", url);
        return EXIT_BUS;
    }
    int64_t deadline = t0 + (int64_t)(timeout * 1e6);
    while (!w.result) {
        int64_t left = deadline - mono_us();
        if (left <= 0)
            break;
        lcm_handle_timeout(lcm, (int)((left + 999) / 1000));
    }
    int64_t rtt = mono_us() - t0;

    if (!nolog) {
        char def[4096];
        if (!log_path) {
            const char *run = getenv("CDSR_RUN_DIR");
            snprintf(def, sizeof def, "%s/cdsr-queries.jsonl", run && run[0] ? run : ".");
            log_path = def;
        }
        FILE *lf = fopen(log_path, "a");
        if (!lf) {
            fprintf(stderr, "cdsr-query: warning: cannot append to the query log %s: %s\n", log_path, strerror(errno));
        } else {
            cdsr_json_query_t jq = {.query_id = id, .request = request, .region_type = type, .base_room = base,
                                    .target_case = target_file, .room_name = teach ? teach_room : NULL};
            cdsr_json_log_line(lf, cdsr_runtime_now_us(), &jq, w.result ? "answered" : "timeout", rtt, w.result,
                               w.result ? result_area(w.result) : 0);
            fclose(lf);
        }
    }
    int exit_code;
    if (!w.result) {
        char msg[CDSR_URL_MAX + 96];
        snprintf(msg, sizeof msg, "no answer within %g s: is cdsr-sme running on %s?", timeout, url);
        fprintf(stderr, "cdsr-query: %s\n", msg);
        if (json) {
            cdsr_json_timeout(stdout, id, type, msg);
            printf("\n");
        }
        exit_code = EXIT_TIMEOUT;
    } else {
        if (json) {
            cdsr_json_result(stdout, w.result, result_area(w.result));
            printf("\n");
        } else {
            print_text(request, w.result, rtt);
        }
        exit_code = w.result->status == CDSR_REGION_RESULT_T_OK              ? EXIT_OK
                    : w.result->status == CDSR_REGION_RESULT_T_NOT_ENCODABLE ? EXIT_NOT_ENCODABLE
                                                                             : EXIT_STATUS;
        cdsr_region_result_t_destroy(w.result);
    }
    lcm_unsubscribe(lcm, sub);
    lcm_destroy(lcm);
    for (int i = 0; i < nfacts; i++)
        cdsr_casemsg_fact_free(&facts[i]);
    if (have_tmsg)
        cdsr_case_msg_free(&tmsg);
    cdsr_case_clear(&tcase);
    return exit_code;
}
