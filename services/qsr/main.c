/* cdsr-qsr: the QSR process. Subscribes MAP, turns each map into a case of
 * qualitative facts (qsr.h) and publishes it as QSR_CASE. The handler only
 * validates and converts; a 10 ms tick extracts the latest map, so a burst
 * of MAPs (a replayed log at full speed) costs one extraction per tick and
 * a MAP that a newer one replaces before the tick is counted, not turned
 * into a case. With --world FILE
 * --print it does the same once for the world's true geometry and prints
 * the case text, without a bus. This file decodes, validates, calls and
 * encodes; the work is in qsr.h. */
#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cdsr_qsr_case_t.h"
#include "validate.h"

#include "case_msg.h"
#include "map.h"
#include "qsr.h"
#include "map_msg.h"
#include "runtime.h"
#include "world.h"

enum { EXIT_BUS = 1, EXIT_USAGE = 2, EXIT_WORLD = 3, EXIT_EXTRACT = 4 };

typedef struct {
    cdsr_runtime_t *rt;
    cdsr_qsr_options_t opt;
    cdsr_map_t *map;            /* the latest MAP, converted */
    cdsr_map_t *scratch;        /* where the next one is converted */
    bool pending;               /* map not yet extracted */
    int64_t pending_utime;
    cdsr_case_t c;
    int64_t cases, replaced;
    int64_t case_utime;         /* of the last case published, 0 before the first */
    int64_t last_sent_us;       /* tick clock when it was last sent */
} state_t;

/* The last case is sent again this often: a cdsr-sme restarted after the
 * tour (no new MAP comes) learns the current room within this time. */
#define REPUBLISH_US (2 * 1000 * 1000)

static void usage(FILE *f)
{
    fprintf(f,
            "usage: cdsr-qsr [options]\n"
            "       cdsr-qsr --world FILE --print [--with-regions] [options]\n"
            "The QSR service: subscribes MAP, publishes QSR_CASE: the room as a case of\n"
            "qualitative facts (entities, directional relations between Voronoi-adjacent\n"
            "objects with the paper's Eq. 1 strengths, groups), the anchor table and the room.\n"
            "\n"
            "  --world FILE       name the room entity and the groups after FILE's (a computed\n"
            "                     group whose members equal a world group takes its name)\n"
            "  --print            with --world: print the case of FILE's true geometry as text\n"
            "                     (the notation of lib/case.h) and exit; no bus\n"
            "  --with-regions     with --print: append FILE's taught regions (regionType and\n"
            "                     boundarySegment facts)\n"
            "  --floor S          drop relations weaker than S (default 0: keep every s > 0)\n"
            "  --per-pair N       keep the N strongest relations of each ordered pair, 0 = all\n"
            "                     (default 1)\n"
            "  --spacing M        metres between footprint samples for adjacency (default 0.5)\n"
            "  --min-shared M     metres of shared Voronoi boundary for adjacency (default 0.01)\n"
            "  --square-deg D     square objects within D degrees of the room's frame to it\n"
            "                     (default 5, 0 = never; up to 45)\n"
            "  --no-group-relations  groups get members and anchors but no relations\n"
            "  --no-world-groups  with --world: do not add the world groups that equal no\n"
            "                     computed group (by default they are added as given)\n"
            "%s"
            "\n"
            "Exit status: 0 done (or stopped by SIGINT/SIGTERM); 1 the bus failed; 2 bad\n"
            "options; 3 the world file could not be loaded; 4 --print: no case could be made.\n",
            cdsr_runtime_options_help());
}

static int parse_double(const char *s, double lo, double hi, double *out)
{
    char *end = NULL;
    errno = 0;
    double v = strtod(s, &end);
    if (errno || end == s || *end || !isfinite(v) || v < lo || v > hi)
        return -1;
    *out = v;
    return 0;
}

static void publish_case(state_t *s, int64_t utime)
{
    cdsr_qsr_case_t msg;
    char err[CDSR_CASE_ERROR_MAX];
    if (cdsr_case_to_msg(&s->c, utime, &msg, err) != 0) {
        cdsr_runtime_error(s->rt, "QSR_CASE not sent: %s", err);
        return;
    }
    if (cdsr_qsr_case_t_publish(cdsr_runtime_lcm(s->rt), "QSR_CASE", &msg) == 0) {
        cdsr_runtime_count_out(s->rt);
        s->case_utime = utime;
    }
    else
        cdsr_runtime_error(s->rt, "publish QSR_CASE failed");
    cdsr_case_msg_free(&msg);
}

static void handle_map(const lcm_recv_buf_t *rbuf, const char *channel, void *user)
{
    state_t *s = user;
    cdsr_map_msg_t msg;
    char why[CDSR_WIRE_WHY_MAX] = "";
    if (cdsr_wire_decode(&cdsr_wire_cdsr_map_msg_t, rbuf->data, rbuf->data_size, &msg, why, sizeof why) != 0) {
        cdsr_runtime_invalid(s->rt, channel, why);
        return;
    }
    /* Converted into the pending map only when valid: a bad MAP leaves the
     * previous one in place. */
    if (cdsr_validate_map(&msg, why, sizeof why) != 0 || cdsr_map_from_msg(&msg, s->scratch, why, sizeof why) != 0) {
        cdsr_runtime_invalid(s->rt, channel, why);
        cdsr_wire_cleanup(&cdsr_wire_cdsr_map_msg_t, &msg);
        return;
    }
    cdsr_runtime_sequence(s->rt, channel, msg.seq);
    cdsr_map_t *t = s->map;
    s->map = s->scratch;
    s->scratch = t;
    cdsr_runtime_count_in(s->rt);
    if (s->pending)
        s->replaced++;
    s->pending = true;
    s->pending_utime = msg.utime;
    cdsr_wire_cleanup(&cdsr_wire_cdsr_map_msg_t, &msg);
}

static int tick(void *user, int64_t now_us)
{
    state_t *s = user;
    if (!s->pending) {
        if (s->cases > 0 && now_us - s->last_sent_us >= REPUBLISH_US) {
            publish_case(s, s->case_utime);
            s->last_sent_us = now_us;
        }
        return 0;
    }
    s->pending = false;
    char err[CDSR_QSR_ERROR_MAX];
    cdsr_qsr_report_t rep;
    if (cdsr_qsr_extract(s->map, &s->opt, &s->c, &rep, err) != 0) {
        cdsr_runtime_error(s->rt, "MAP at %lld: no case: %s", (long long)s->pending_utime, err);
        return 0;
    }
    s->cases++;
    CDSR_DEBUG("case %lld: %d objects, %d groups, %d pairs, %d facts, d_max %.2f m (%lld MAPs replaced so far)",
               (long long)s->cases, rep.nobjects, rep.ngroups, rep.npairs, s->c.nfacts, rep.d_max,
               (long long)s->replaced);
    publish_case(s, s->pending_utime);
    s->last_sent_us = now_us;
    return 0;
}

/* --world FILE --print: the case of the world's true geometry, as text. */
static int print_world_case(const char *path, const cdsr_world_t *w, const cdsr_qsr_options_t *opt, bool regions)
{
    cdsr_map_t *map = cdsr_map_new();
    if (!map || cdsr_map_from_world(map, w) != 0) {
        fprintf(stderr, "cdsr-qsr: %s: the world exceeds a map bound (%d segments, %d objects)\n", path,
                CDSR_MAP_MAX_SEGMENTS, CDSR_MAP_MAX_OBJECTS);
        cdsr_map_free(map);
        return EXIT_EXTRACT;
    }
    cdsr_case_t c;
    cdsr_case_init(&c);
    cdsr_qsr_report_t rep;
    char err[CDSR_QSR_ERROR_MAX];
    int rc = cdsr_qsr_extract(map, opt, &c, &rep, err);
    if (rc == 0 && regions)
        rc = cdsr_qsr_add_regions(&c, w, err);
    cdsr_map_free(map);
    if (rc != 0) {
        fprintf(stderr, "cdsr-qsr: %s: %s\n", path, err);
        cdsr_case_clear(&c);
        return EXIT_EXTRACT;
    }
    if (rep.nunmatched > 0)
        fprintf(stderr, "cdsr-qsr: %s: warning: %d world group(s), first %s, are not in the case (they equal "
                        "no computed group%s)\n",
                path, rep.nunmatched, rep.unmatched,
                opt->add_world_groups ? " and fewer than 2 members are in the map" : "; see --no-world-groups");
    printf("; cdsr-qsr case of %s (%s): %d facts, %d anchors, %d objects, %d groups (%d named, %d added from "
           "the world), %d adjacent pairs, d_max %.3f m\n",
           w->name, path, c.nfacts, c.nanchors, rep.nobjects, rep.ngroups, rep.nnamed, rep.nadded, rep.npairs,
           rep.d_max);
    rc = cdsr_case_write(&c, stdout) == 0 && fflush(stdout) == 0 ? 0 : EXIT_EXTRACT;
    if (rc != 0)
        fprintf(stderr, "cdsr-qsr: write error on stdout\n");
    cdsr_case_clear(&c);
    return rc;
}

int main(int argc, char **argv)
{
    char err[CDSR_WORLD_ERROR_MAX];
    cdsr_runtime_options_t ropt;
    int rc = cdsr_runtime_main_start("cdsr-qsr", &ropt, &argc, argv, usage);
    if (rc >= 0)
        return rc;

    const char *world_path = NULL;
    bool print = false, regions = false, no_group_rel = false, no_world_groups = false;
    double floor_s = -1, per_pair = -1, spacing = -1, min_shared = -1, square_deg = -1;
    static const struct option longopts[] = {
        {"world", required_argument, NULL, 'w'},      {"print", no_argument, NULL, 'p'},
        {"with-regions", no_argument, NULL, 'r'},     {"floor", required_argument, NULL, 'f'},
        {"per-pair", required_argument, NULL, 'n'},   {"spacing", required_argument, NULL, 's'},
        {"min-shared", required_argument, NULL, 'm'}, {"no-group-relations", no_argument, NULL, 'g'},
        {"no-world-groups", no_argument, NULL, 'G'},  {"square-deg", required_argument, NULL, 'q'},
        {NULL, 0, NULL, 0}};
    int o;
    opterr = 0;
    while ((o = getopt_long(argc, argv, "", longopts, NULL)) != -1) {
        int bad = 0;
        switch (o) {
        case 'w': world_path = optarg; break;
        case 'p': print = true; break;
        case 'r': regions = true; break;
        case 'g': no_group_rel = true; break;
        case 'G': no_world_groups = true; break;
        case 'f': bad = parse_double(optarg, 0, 1, &floor_s); break;
        case 'n': bad = parse_double(optarg, 0, 8, &per_pair) || per_pair != floor(per_pair); break;
        case 's': bad = parse_double(optarg, 0.01, 100, &spacing); break;
        case 'm': bad = parse_double(optarg, 0, 100, &min_shared); break;
        case 'q': bad = parse_double(optarg, 0, 45, &square_deg); break;
        default:
            fprintf(stderr, "cdsr-qsr: unknown option or missing value: %s (try --help)\n", argv[optind - 1]);
            return EXIT_USAGE;
        }
        if (bad) {
            const char *name = "";
            for (const struct option *l = longopts; l->name; l++)
                if (l->val == o)
                    name = l->name;
            fprintf(stderr, "cdsr-qsr: bad value '%s' for --%s (see --help for the range)\n", optarg, name);
            return EXIT_USAGE;
        }
    }
    if (optind < argc) {
        fprintf(stderr, "cdsr-qsr: unexpected argument '%s' (try --help)\n", argv[optind]);
        return EXIT_USAGE;
    }
    if ((print || regions) && !world_path) {
        fprintf(stderr, "cdsr-qsr: --print and --with-regions need --world FILE\n");
        return EXIT_USAGE;
    }

    cdsr_world_t *world = NULL;
    if (world_path && cdsr_world_load(world_path, &world, err) != CDSR_WORLD_OK) {
        fprintf(stderr, "cdsr-qsr: %s\n", err);
        return EXIT_WORLD;
    }
    static state_t st;
    state_t *s = &st;
    if (world)
        cdsr_qsr_options_from_world(&s->opt, world);
    else
        cdsr_qsr_options_default(&s->opt);
    if (floor_s >= 0)
        s->opt.floor = floor_s;
    if (per_pair >= 0)
        s->opt.per_pair = (int)per_pair;
    if (spacing > 0)
        s->opt.sample_spacing = spacing;
    if (min_shared >= 0)
        s->opt.min_shared = min_shared;
    if (square_deg >= 0)
        s->opt.square_objects = square_deg * M_PI / 180.0;
    if (no_group_rel)
        s->opt.group_relations = false;
    if (no_world_groups)
        s->opt.add_world_groups = false;

    if (print) {
        rc = print_world_case(world_path, world, &s->opt, regions);
        cdsr_world_free(world);
        return rc;
    }

    s->map = cdsr_map_new();
    s->scratch = cdsr_map_new();
    cdsr_case_init(&s->c);
    if (!s->map || !s->scratch) {
        fprintf(stderr, "cdsr-qsr: out of memory\n");
        cdsr_map_free(s->map);
        cdsr_map_free(s->scratch);
        cdsr_world_free(world);
        return EXIT_BUS;
    }
    char rerr[512];
    s->rt = cdsr_runtime_create("cdsr-qsr", &ropt, rerr, sizeof rerr);
    if (!s->rt) {
        fprintf(stderr, "cdsr-qsr: %s\n", rerr);
        cdsr_map_free(s->map);
        cdsr_map_free(s->scratch);
        cdsr_world_free(world);
        return EXIT_BUS;
    }
    cdsr_runtime_subscribe(s->rt, "MAP", handle_map, s);
    CDSR_INFO("listening on MAP%s%s", world ? ", names from " : "", world ? world_path : "");
    rc = cdsr_runtime_run(s->rt, tick, s, 10) == 0 ? 0 : EXIT_BUS;
    cdsr_runtime_destroy(s->rt);
    cdsr_case_clear(&s->c);
    cdsr_map_free(s->map);
    cdsr_map_free(s->scratch);
    cdsr_world_free(world);
    return rc;
}
