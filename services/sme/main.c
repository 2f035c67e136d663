/* cdsr-sme: the region-transfer process. Keeps the latest QSR_CASE as the
 * current room, answers REGION_QUERY (find a region type by analogy with
 * the case library, or list the types) and REGION_TEACH (add or replace a
 * taught region, written to the library atomically) with REGION_RESULT.
 * The work is in transfer.h and library.h; this file decodes, validates,
 * calls and encodes. */
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cdsr_qsr_case_t.h"
#include "cdsr_region_query_t.h"
#include "cdsr_region_result_t.h"
#include "cdsr_region_teach_t.h"
#include "services/sme/library/library.h"
#include "case_msg.h"
#include "file.h"
#include "heap.h"
#include "runtime.h"
#include "services/sme/transfer/encode.h"
#include "services/sme/transfer/transfer.h"
#include "transfer_msg.h"
#include "validate.h"

_Static_assert(CDSR_TRANSFER_OK == CDSR_REGION_RESULT_T_OK && CDSR_TRANSFER_NO_TARGET_CASE == CDSR_REGION_RESULT_T_NO_TARGET_CASE &&
                   CDSR_TRANSFER_UNKNOWN_REGION_TYPE == CDSR_REGION_RESULT_T_UNKNOWN_REGION_TYPE &&
                   CDSR_TRANSFER_NO_TAUGHT_ROOM == CDSR_REGION_RESULT_T_NO_TAUGHT_ROOM &&
                   CDSR_TRANSFER_NO_MAPPING == CDSR_REGION_RESULT_T_NO_MAPPING &&
                   CDSR_TRANSFER_TIMED_OUT == CDSR_REGION_RESULT_T_TIMED_OUT &&
                   CDSR_TRANSFER_BAD_REQUEST == CDSR_REGION_RESULT_T_BAD_REQUEST &&
                   CDSR_TRANSFER_INTERNAL_ERROR == CDSR_REGION_RESULT_T_INTERNAL_ERROR,
               "transfer statuses are region_result_t's");

typedef struct {
    cdsr_runtime_t *rt;
    cdsr_library_t lib;
    cdsr_case_t current;        /* the latest QSR_CASE */
    bool have_current;
    cdsr_transfer_options_t topt;
    int64_t case_key;           /* names the current room for the transfer cache */
    int64_t queries, teaches;
    double min_iou;             /* a drawn region encoded worse is refused */
    int64_t idle_release_us;    /* quiet this long after a request: the kept heap goes back (0: never) */
    int64_t quiet_since_us;     /* the first tick after the last request (the tick's clock); 0: a
                                   request since the last tick, -1: released, nothing since */
} state_t;

/* A robot asks about a room in a burst (each region type, one after the
 * other); a second without a request ends it. */
#define IDLE_RELEASE_MS 1000

/* The library's rooms kept unpacked: the dataset's (about 1 MB) all,
 * of a thousand (about 40 MB unpacked) a hundred or so, the bases of the
 * last few rooms asked about (a query reads its 16 retrieved bases). */
#define AWAKE_MB 4

static void usage(FILE *f)
{
    fprintf(f,
            "usage: cdsr-sme [options]\n"
            "The region-transfer service: subscribes QSR_CASE (the current room), REGION_QUERY\n"
            "and REGION_TEACH; publishes REGION_RESULT.\n"
            "\n"
            "  --library DIR      the case library (default %s of the installation,\n"
            "                     two directories above this program; made at the first teach)\n"
            "  --choose RULE      among several bases: consensus (the transfer the other bases'\n"
            "                     overlap most, default), best (the best structural score less\n"
            "                     the region's content disagreement) or first (the first\n"
            "                     base, in name order, that transfers)\n"
            "  --min-iou X        a drawn region (REGION_TEACH with a polygon) whose best anchor\n"
            "                     encoding has an IoU with it below X is refused (default %.2f)\n"
            "  --orientations N   orientation variants SME matches per base, 1..8 (default 4;\n"
            "                     fewer is faster, 1 = the best by skeleton score only)\n"
            "  --no-skeleton      rank a base's orientations by pre-score alone, not by SME on\n"
            "                     the rooms' skeletons (services/sme/transfer/orient_skeleton.h)\n"
            "  --orient-near F    match whole only the orientations whose skeleton scores\n"
            "                     within F of the best one's, 0..1 (default 0.10; 1: always\n"
            "                     --orientations of them)\n"
            "  --mappings N       SME mappings tried per base, 1..64 (default 3)\n"
            "  --retrieve all|K   MAC/FAC: SME matches only the K candidate bases most like the\n"
            "                     room by content vector and orientation pre-score\n"
            "                     (services/sme/retrieve.h; default %d), or every one (all)\n"
            "  --budget-ms MS     a safety net: stop trying further bases after MS ms (default\n"
            "                     1800000, 30 min; 0 = none); a query it cuts answers TIMED_OUT, with the\n"
            "                     best polygon of the bases tried and a message saying so. No\n"
            "                     query of the dataset's library comes near it (README)\n"
            "  --no-strengths     SME ignores fact strengths\n"
            "  --no-type-guard    let an anchor entity map to a target entity of another type\n"
            "                     (the paper's setting; the guard is on by default)\n"
            "  --types FILE       the type library whose classes (kinds of things) let an\n"
            "                     anchor the room lacks map to another type of its kind, at a\n"
            "                     cost (default: types.txt beside the library directory,\n"
            "                     data/types.txt for data/library; none found: no classes)\n"
            "  --no-fallbacks     a base whose mappings leave an anchor unplaced fails, rather\n"
            "                     than answering with the anchor carried through the mapped\n"
            "                     objects around it (at lower confidence, said in the message)\n"
            "  --no-combine       answer the chosen base's own polygon; by default, when three\n"
            "                     or more bases' answers overlap the chosen one, the answer is\n"
            "                     theirs combined: the area most of them cover (each vote\n"
            "                     blurred by 0.2 m, how far people's outlines differ), as\n"
            "                     large as their median answer (of those taught from drawings,\n"
            "                     when any are, with the area drawn in their bases scaled to\n"
            "                     this room; the message says so; README, Asking for regions)\n"
            "  --blur M           the combination's votes blurred by a Gaussian of M metres\n"
            "                     (default %g: how far people's outlines of a region differ;\n"
            "                     0: not blurred)\n"
            "  --awake-mb MB      library rooms kept unpacked, in MB of their cases (default %d;\n"
            "                     0: every room); the others are kept packed, a fifth to a ninth\n"
            "                     of the size, and unpacked when a query retrieves them\n"
            "                     (services/sme/library/library.h)\n"
            "  --idle-release-ms MS  after MS ms without a request, give the memory the\n"
            "                     matches freed back to the system (default %d; 0: keep it for\n"
            "                     the next match, lib/heap.h)\n"
            "  --exclude-base ROOM never use library room ROOM, nor its turned or mirrored\n"
            "                     copies (ROOM-rotDDD, ROOM-mirror), as a base (e.g. the\n"
            "                     room being shown, so its own taught regions do not answer)\n"
            "%s"
            "\n"
            "Exit status: 0 stopped by SIGINT/SIGTERM; 1 the bus failed; 2 bad options;\n"
            "3 the library could not be loaded (the message names file and line).\n",
            CDSR_LIBRARY_DEFAULT_DIR, CDSR_ENCODE_MIN_IOU, CDSR_TRANSFER_RETRIEVE_K, CDSR_TRANSFER_COMBINE_BLUR_M,
            AWAKE_MB, IDLE_RELEASE_MS,
            cdsr_runtime_options_help());
}

static void publish(state_t *s, cdsr_region_result_t *r)
{
    r->utime = cdsr_runtime_now_us();
    if (cdsr_region_result_t_publish(cdsr_runtime_lcm(s->rt), "REGION_RESULT", r) == 0)
        cdsr_runtime_count_out(s->rt);
    else
        cdsr_runtime_error(s->rt, "publish REGION_RESULT failed");
}

static void answer_find(state_t *s, const cdsr_region_query_t *q)
{
    cdsr_case_t given;
    const cdsr_case_t *target = s->have_current ? &s->current : NULL;
    char err[512];
    cdsr_transfer_result_t *tr = calloc(1, sizeof *tr);
    cdsr_region_result_t r = {.query_id = q->query_id, .region_type = (char *)q->region_type, .base_room = ""};
    if (!tr) {
        r.status = CDSR_TRANSFER_INTERNAL_ERROR;
        r.message = "out of memory";
        publish(s, &r);
        return;
    }
    cdsr_case_init(&given);
    if (q->has_target) {
        if (cdsr_case_from_msg(&q->target, &given, err) != 0) {
            r.status = CDSR_TRANSFER_BAD_REQUEST;
            r.message = err;
            publish(s, &r);
            free(tr);
            return;
        }
        target = &given;
    }
    /* The current room's parsed SME case is cached; a case given in the
     * query is used once. */
    cdsr_transfer_options_t topt = s->topt;
    topt.target_key = q->has_target ? 0 : s->case_key;
    cdsr_transfer_find(&s->lib, target, q->region_type, q->base_room, &topt, tr);
    static double xs[CDSR_POLYGON_MAX], ys[CDSR_POLYGON_MAX];
    /* A search the budget cut (TIMED_OUT) still carries the best polygon it found. */
    bool polygon = tr->status == CDSR_TRANSFER_OK || tr->status == CDSR_TRANSFER_TIMED_OUT;
    if (polygon)
        for (int i = 0; i < tr->polygon.n; i++) {
            xs[i] = tr->polygon.v[i].x;
            ys[i] = tr->polygon.v[i].y;
        }
    r.status = tr->status;
    r.message = tr->message;
    r.npoints = polygon ? tr->polygon.n : 0;
    r.xs = xs;
    r.ys = ys;
    r.base_room = tr->base_room;
    r.mapping_rank = tr->mapping_rank;
    r.score = tr->score;
    r.ncorrespondences = tr->ncorrespondences;
    r.ninferences = tr->ninferences;
    r.elapsed_us = tr->elapsed_us;
    publish(s, &r);
    if (tr->status == CDSR_TRANSFER_OK)
        CDSR_DEBUG("query %lld %s: %s", (long long)q->query_id, q->region_type, tr->message);
    else
        CDSR_INFO("query %lld %s: %s: %s", (long long)q->query_id, q->region_type,
                  cdsr_transfer_status_name(tr->status), tr->message);
    cdsr_case_clear(&given);
    free(tr);
}

static void answer_list(state_t *s, const cdsr_region_query_t *q)
{
    const char *types[CDSR_REGION_RESULT_T_MAX_TYPES];
    int n = cdsr_library_types(&s->lib, types, CDSR_REGION_RESULT_T_MAX_TYPES);
    char msg[128];
    snprintf(msg, sizeof msg, "%d region types in %d taught rooms%s", n, s->lib.nentries,
             n > CDSR_REGION_RESULT_T_MAX_TYPES ? " (list truncated to MAX_TYPES)" : "");
    cdsr_region_result_t r = {.query_id = q->query_id,
                              .status = CDSR_TRANSFER_OK,
                              .message = msg,
                              .region_type = "",
                              .base_room = "",
                              .mapping_rank = -1,
                              .ntypes = n < CDSR_REGION_RESULT_T_MAX_TYPES ? n : CDSR_REGION_RESULT_T_MAX_TYPES,
                              .types = (char **)types};
    publish(s, &r);
}

static void on_query(state_t *s, const cdsr_region_query_t *q)
{
    s->queries++;
    if (q->request == CDSR_REGION_QUERY_T_LIST_TYPES)
        answer_list(s, q);
    else
        answer_find(s, q);
    cdsr_library_rest(&s->lib); /* between requests: nothing holds a room */
    s->quiet_since_us = 0;
}

/* The matches' scratch is kept while requests come (lib/heap.h: faulting
 * it in again cost a third of a match) and given back once they stop. */
static int release_when_idle(void *user, int64_t now_us)
{
    state_t *s = user;
    if (s->quiet_since_us == 0)
        s->quiet_since_us = now_us;
    else if (s->quiet_since_us > 0 && s->idle_release_us > 0 && now_us - s->quiet_since_us >= s->idle_release_us) {
        s->quiet_since_us = -1;
        if (cdsr_heap_release() > 0)
            CDSR_DEBUG("idle: freed heap given back to the system");
    }
    return 0;
}

/* A taught region given as a drawing: its best anchor encoding on room is
 * what the library stores (encode.h); the answer carries the encoding's
 * polygon, its IoU with the drawing as the score and the anchor
 * expressions in the message. */
static void teach_drawing(state_t *s, const cdsr_region_teach_t *t, const cdsr_case_t *room, cdsr_region_result_t *r,
                          char *msg, size_t msglen)
{
    cdsr_polygon_t d = {.n = t->npolygon};
    for (int i = 0; i < t->npolygon; i++)
        d.v[i] = (cdsr_vec2_t){t->polygon_x[i], t->polygon_y[i]};
    cdsr_encode_options_t eo;
    cdsr_encode_defaults(&eo);
    eo.min_iou = s->min_iou;
    /* Static: one handler at a time (the runtime's thread), and a frame holds 16 KB. */
    static cdsr_encode_result_t enc;
    char emsg[CDSR_ENCODE_MSG_MAX], lmsg[CDSR_LIBRARY_ERROR_MAX] = "";
    int est = cdsr_encode_polygon(room, &d, &eo, &enc, emsg, sizeof emsg);
    static double xs[CDSR_POLYGON_MAX], ys[CDSR_POLYGON_MAX];
    for (int i = 0; i < enc.polygon.n; i++) {
        xs[i] = enc.polygon.v[i].x;
        ys[i] = enc.polygon.v[i].y;
    }
    r->score = enc.iou;
    r->npoints = est == CDSR_ENCODE_OK || est == CDSR_ENCODE_EPOOR ? enc.polygon.n : 0;
    r->xs = xs;
    r->ys = ys;
    if (est == CDSR_ENCODE_OK) {
        static char facts[CDSR_ENCODE_MAX_VERTICES + 1][CDSR_CASE_FACT_MAX];
        const char *fp[CDSR_ENCODE_MAX_VERTICES + 1];
        char entity[96];
        /* named as a drawing's teaching (library.h): the combination sizes its answers by such */
        snprintf(entity, sizeof entity, "CDSR%s%s", t->region_type, CDSR_LIBRARY_DRAWN_SUFFIX);
        snprintf(facts[0], sizeof facts[0], "(regionType %s %s)", entity, t->region_type);
        /* the entity is a name of the library's (at most CDSR_LIBRARY_NAME_MAX - 1) */
        bool named = strlen(entity) < CDSR_LIBRARY_NAME_MAX;
        int n = named ? cdsr_encode_facts(&enc, entity, facts + 1) : 0;
        for (int i = 0; i <= n; i++)
            fp[i] = facts[i];
        int rc = n > 0 ? cdsr_library_teach(&s->lib, t->room_name, room, t->region_type, fp, n + 1, lmsg,
                                            sizeof lmsg)
                       : CDSR_LIBRARY_EBAD;
        if (!named)
            snprintf(lmsg, sizeof lmsg,
                     "region_type '%s' is %zu characters: a drawn teaching is named CDSR<type>%s, at most %d "
                     "characters, so the type may have %zu",
                     t->region_type, strlen(t->region_type), CDSR_LIBRARY_DRAWN_SUFFIX, CDSR_LIBRARY_NAME_MAX - 1,
                     CDSR_LIBRARY_NAME_MAX - 1 - strlen("CDSR" CDSR_LIBRARY_DRAWN_SUFFIX));
        else if (n <= 0)
            snprintf(lmsg, sizeof lmsg, "an encoded boundary segment is over %d characters", CDSR_CASE_FACT_MAX - 1);
        r->status = rc == CDSR_LIBRARY_OK ? CDSR_TRANSFER_OK
                    : rc == CDSR_LIBRARY_EIO  ? CDSR_TRANSFER_INTERNAL_ERROR
                                              : CDSR_TRANSFER_BAD_REQUEST;
    } else {
        r->status = est == CDSR_ENCODE_EPOOR ? CDSR_REGION_RESULT_T_NOT_ENCODABLE : CDSR_TRANSFER_BAD_REQUEST;
    }
    size_t len = (size_t)snprintf(msg, msglen, "%s%s%s", lmsg, lmsg[0] ? "; " : "", emsg);
    for (int i = 0; i < enc.n && len < msglen && est != CDSR_ENCODE_EBAD; i++)
        len += (size_t)snprintf(msg + len, msglen - len, "%s%s", i ? " " : ": ", enc.expr[i]);
    publish(s, r);
    if (r->status == CDSR_TRANSFER_OK)
        CDSR_INFO("teach %lld (drawn): %s", (long long)t->request_id, msg);
    else
        cdsr_runtime_error(s->rt, "teach %lld (drawn) refused: %s", (long long)t->request_id, msg);
}

static void on_teach(state_t *s, const cdsr_region_teach_t *t)
{
    s->teaches++;
    char msg[CDSR_LIBRARY_ERROR_MAX] = "";
    cdsr_region_result_t r = {.query_id = t->request_id, .region_type = t->region_type, .base_room = t->room_name,
                              .mapping_rank = -1, .message = msg};
    cdsr_case_t given;
    cdsr_case_init(&given);
    const cdsr_case_t *room = NULL;
    if (t->use_current_room) {
        if (!s->have_current) {
            r.status = CDSR_TRANSFER_NO_TARGET_CASE;
            snprintf(msg, sizeof msg, "teach with the current room, but no QSR_CASE has been received yet");
            publish(s, &r);
            return;
        }
        room = &s->current;
    } else {
        if (cdsr_case_from_msg(&t->room_case, &given, msg) != 0) {
            r.status = CDSR_TRANSFER_BAD_REQUEST;
            publish(s, &r);
            return;
        }
        room = &given;
    }
    if (t->npolygon > 0) {
        teach_drawing(s, t, room, &r, msg, sizeof msg);
        cdsr_case_clear(&given);
        return;
    }
    char (*texts)[CDSR_CASE_FACT_MAX] = calloc((size_t)t->nregion_facts, sizeof *texts);
    const char **facts = calloc((size_t)t->nregion_facts, sizeof *facts);
    int rc = texts && facts ? 0 : -1;
    for (int i = 0; i < t->nregion_facts && rc == 0; i++) {
        if (cdsr_casemsg_fact_text(&t->region_facts[i], texts[i], sizeof texts[i]) != 0) {
            snprintf(msg, sizeof msg, "region_facts[%d] longer than %d characters", i, CDSR_CASE_FACT_MAX - 1);
            rc = CDSR_LIBRARY_EBAD;
        }
        facts[i] = texts[i];
    }
    if (rc == 0)
        rc = cdsr_library_teach(&s->lib, t->room_name, room, t->region_type, facts, t->nregion_facts, msg,
                                sizeof msg);
    else if (rc == -1)
        snprintf(msg, sizeof msg, "out of memory");
    r.status = rc == CDSR_LIBRARY_OK      ? CDSR_TRANSFER_OK
               : rc == CDSR_LIBRARY_EBAD || rc == CDSR_LIBRARY_ELIMIT || rc == CDSR_LIBRARY_ENOROOM
                   ? CDSR_TRANSFER_BAD_REQUEST
                   : CDSR_TRANSFER_INTERNAL_ERROR;
    publish(s, &r);
    /* The taught room's content vector now, not at the next query. */
    if (r.status == CDSR_TRANSFER_OK && cdsr_transfer_cache_prepare(s->topt.cache, &s->lib) != 0)
        cdsr_runtime_error(s->rt, "teach %lld: out of memory for the retrieval index", (long long)t->request_id);
    if (r.status == CDSR_TRANSFER_OK)
        CDSR_INFO("teach %lld: %s", (long long)t->request_id, msg);
    else
        cdsr_runtime_error(s->rt, "teach %lld refused: %s", (long long)t->request_id, msg);
    free(texts);
    free(facts);
    cdsr_case_clear(&given);
}

static void on_case(state_t *s, const cdsr_qsr_case_t *m)
{
    cdsr_case_t c;
    char err[512];
    cdsr_case_init(&c);
    if (cdsr_case_from_msg(m, &c, err) != 0) {
        cdsr_runtime_invalid(s->rt, "QSR_CASE", err);
        return;
    }
    /* cdsr-qsr sends its last case again now and then (for a restarted
     * cdsr-sme): the same case keeps the transfer cache. */
    if (s->have_current && cdsr_case_equal(&c, &s->current)) {
        cdsr_case_clear(&c);
        return;
    }
    cdsr_case_clear(&s->current);
    s->current = c;
    s->have_current = true;
    s->case_key++;
}

CDSR_RUNTIME_HANDLER(handle_case, cdsr_qsr_case_t, state_t, cdsr_validate_qsr_case, on_case)
CDSR_RUNTIME_HANDLER(handle_query, cdsr_region_query_t, state_t, cdsr_validate_region_query, on_query)
static void on_teach_then_rest(state_t *s, const cdsr_region_teach_t *t)
{
    on_teach(s, t);
    cdsr_library_rest(&s->lib);
    s->quiet_since_us = 0;
}
CDSR_RUNTIME_HANDLER(handle_teach, cdsr_region_teach_t, state_t, cdsr_validate_region_teach, on_teach_then_rest)

int main(int argc, char **argv)
{
    char err[CDSR_LIBRARY_ERROR_MAX];
    cdsr_runtime_options_t ropt;
    int rc = cdsr_runtime_main_start("cdsr-sme", &ropt, &argc, argv, usage);
    if (rc >= 0)
        return rc;
    static state_t st;
    state_t *s = &st;
    cdsr_transfer_options_default(&s->topt);
    s->min_iou = CDSR_ENCODE_MIN_IOU;
    /* A safety net, not a pacing: an answer must not depend on the
     * machine's speed, so no dataset query may reach it, under ASan and
     * load too (README, Benchmarks). */
    s->topt.budget_us = (int64_t)1800000 * 1000;
    /* The default library is the installation's, not the working
     * directory's: launched from elsewhere it must still know its rooms. */
    static char installed[4096];
    const char *libdir = cdsr_file_install_path(CDSR_LIBRARY_DEFAULT_DIR, installed, sizeof installed) == 0
                             ? installed
                             : CDSR_LIBRARY_DEFAULT_DIR;
    static const struct option longopts[] = {
        {"library", required_argument, NULL, 'l'},   {"choose", required_argument, NULL, 'c'},
        {"mappings", required_argument, NULL, 'm'},  {"budget-ms", required_argument, NULL, 'b'},
        {"no-strengths", no_argument, NULL, 's'},    {"exclude-base", required_argument, NULL, 'x'},
        {"no-type-guard", no_argument, NULL, 'g'},   {"orientations", required_argument, NULL, 'o'},
        {"retrieve", required_argument, NULL, 'r'},  {"types", required_argument, NULL, 't'},
        {"no-fallbacks", no_argument, NULL, 'f'},    {"min-iou", required_argument, NULL, 'i'},
        {"no-combine", no_argument, NULL, 'C'},      {"no-skeleton", no_argument, NULL, 'S'},
        {"orient-near", required_argument, NULL, 'N'}, {"awake-mb", required_argument, NULL, 'A'},
        {"idle-release-ms", required_argument, NULL, 'I'}, {"blur", required_argument, NULL, 'B'},
        {NULL, 0, NULL, 0}};
    s->idle_release_us = (int64_t)IDLE_RELEASE_MS * 1000;
    double awake_mb = AWAKE_MB;
    const char *types_path = NULL;
    int o;
    while ((o = getopt_long(argc, argv, "", longopts, NULL)) != -1) {
        char *end = NULL;
        switch (o) {
        case 'l':
            libdir = optarg;
            break;
        case 'c':
            if (strcmp(optarg, "best") == 0)
                s->topt.choice = CDSR_TRANSFER_CHOOSE_BEST_SCORE;
            else if (strcmp(optarg, "first") == 0)
                s->topt.choice = CDSR_TRANSFER_CHOOSE_FIRST;
            else if (strcmp(optarg, "consensus") == 0)
                s->topt.choice = CDSR_TRANSFER_CHOOSE_CONSENSUS;
            else {
                fprintf(stderr, "cdsr-sme: --choose %s: expected best, consensus or first\n", optarg);
                return 2;
            }
            break;
        case 'm':
            s->topt.max_mappings = (int)strtol(optarg, &end, 10);
            if (*end || s->topt.max_mappings < 1 || s->topt.max_mappings > 64) {
                fprintf(stderr, "cdsr-sme: --mappings %s: expected 1..64\n", optarg);
                return 2;
            }
            break;
        case 'b': {
            double ms = strtod(optarg, &end);
            if (*end || !(ms >= 0) || ms > 3.6e6) {
                fprintf(stderr, "cdsr-sme: --budget-ms %s: expected 0..3600000\n", optarg);
                return 2;
            }
            s->topt.budget_us = (int64_t)(ms * 1000);
            break;
        }
        case 'S':
            s->topt.orient_skeleton = false;
            break;
        case 'B':
            s->topt.combine_blur_m = strtod(optarg, &end);
            if (*end || !(s->topt.combine_blur_m >= 0 && s->topt.combine_blur_m <= 10)) {
                fprintf(stderr, "cdsr-sme: --blur %s: expected 0..10 (m)\n", optarg);
                return 2;
            }
            break;
        case 'N':
            s->topt.orient_near = strtod(optarg, &end);
            if (*end || !(s->topt.orient_near >= 0 && s->topt.orient_near <= 1)) {
                fprintf(stderr, "cdsr-sme: --orient-near %s: expected 0..1\n", optarg);
                return 2;
            }
            break;
        case 'o':
            s->topt.orient_tries = (int)strtol(optarg, &end, 10);
            if (*end || s->topt.orient_tries < 1 || s->topt.orient_tries > 8) {
                fprintf(stderr, "cdsr-sme: --orientations %s: expected 1..8\n", optarg);
                return 2;
            }
            break;
        case 'r':
            if (strcmp(optarg, "all") == 0)
                s->topt.retrieve_k = 0;
            else {
                s->topt.retrieve_k = (int)strtol(optarg, &end, 10);
                if (*end || s->topt.retrieve_k < 1 || s->topt.retrieve_k > CDSR_LIBRARY_MAX_ENTRIES) {
                    fprintf(stderr, "cdsr-sme: --retrieve %s: expected all or 1..%d\n", optarg,
                            CDSR_LIBRARY_MAX_ENTRIES);
                    return 2;
                }
            }
            break;
        case 's':
            s->topt.use_strengths = false;
            break;
        case 'x':
            s->topt.exclude_base = optarg;
            break;
        case 'g':
            s->topt.type_guard = false;
            break;
        case 't':
            types_path = optarg;
            break;
        case 'f':
            s->topt.fallbacks = false;
            break;
        case 'C':
            s->topt.combine = false;
            break;
        case 'I': {
            double ms = strtod(optarg, &end);
            if (*end || !(ms >= 0 && ms <= 3.6e6)) {
                fprintf(stderr, "cdsr-sme: --idle-release-ms %s: expected 0..3600000\n", optarg);
                return 2;
            }
            s->idle_release_us = (int64_t)(ms * 1000);
            break;
        }
        case 'A':
            awake_mb = strtod(optarg, &end);
            if (*end || !(awake_mb >= 0 && awake_mb <= 1e6)) {
                fprintf(stderr, "cdsr-sme: --awake-mb %s: expected 0..1000000\n", optarg);
                return 2;
            }
            break;
        case 'i':
            s->min_iou = strtod(optarg, &end);
            if (*end || !(s->min_iou >= 0 && s->min_iou <= 1)) {
                fprintf(stderr, "cdsr-sme: --min-iou %s: expected a number in [0, 1]\n", optarg);
                return 2;
            }
            break;
        default:
            usage(stderr);
            return 2;
        }
    }
    if (optind < argc) {
        fprintf(stderr, "cdsr-sme: unexpected argument %s (see --help)\n", argv[optind]);
        return 2;
    }
    cdsr_library_init(&s->lib);
    /* At least a byte: 0 in the library means no budget at all. */
    s->lib.awake_budget = awake_mb > 0 ? (size_t)(awake_mb * 1048576) + 1 : 0;
    if (cdsr_library_load(&s->lib, libdir, err, sizeof err) != 0) {
        CDSR_ERROR("library: %s", err);
        return 3;
    }
    if (s->lib.nentries == 0)
        CDSR_WARN("library %s has no taught room: every query will answer no-taught-room "
                  "(pass --library DIR, or teach one)",
                  libdir);
    /* The classes of the type library the library's rooms were written
     * with: libdir/x locates it as a world file there would (data/library
     * -> data/types.txt). */
    static cdsr_world_types_t kinds;
    char probe[4200], where[4400];
    snprintf(probe, sizeof probe, "%s/x", libdir);
    if (types_path || cdsr_world_types_locate(probe, where, sizeof where) == 0) {
        char werr[CDSR_WORLD_ERROR_MAX];
        if (cdsr_world_types_load(types_path ? types_path : where, &kinds, werr) != CDSR_WORLD_OK) {
            CDSR_ERROR("type library: %s", werr);
            return 3;
        }
        s->topt.kinds = &kinds;
    } else {
        CDSR_WARN("no type library beside %s: no kinds of things, an anchor maps only to its own type", libdir);
    }
    cdsr_case_init(&s->current);
    s->topt.cache = cdsr_transfer_cache_new();
    if (!s->topt.cache || cdsr_transfer_cache_prepare(s->topt.cache, &s->lib) != 0) {
        CDSR_ERROR("out of memory");
        return 1;
    }
    /* From here on it matches one query after another (heap.h); not
     * before: the library's loading, kept on the heap too, left 130 MB of
     * holes there with the 1,000-room library. */
    cdsr_heap_keep(CDSR_HEAP_KEEP_SME);
    s->rt = cdsr_runtime_create("cdsr-sme", &ropt, err, sizeof err);
    if (!s->rt) {
        CDSR_ERROR("%s", err);
        return 1;
    }
    cdsr_runtime_subscribe(s->rt, "QSR_CASE", handle_case, s);
    cdsr_runtime_subscribe(s->rt, "REGION_QUERY", handle_query, s);
    cdsr_runtime_subscribe(s->rt, "REGION_TEACH", handle_teach, s);
    const char *types[8];
    int nt = cdsr_library_types(&s->lib, types, 8);
    CDSR_INFO("ready: library %s, %d taught rooms, %d region types; kinds from %s; choose %s%s, budget %lld ms",
              libdir, s->lib.nentries, nt, s->topt.kinds ? s->topt.kinds->path : "nowhere",
              s->topt.choice == CDSR_TRANSFER_CHOOSE_FIRST       ? "first"
              : s->topt.choice == CDSR_TRANSFER_CHOOSE_CONSENSUS ? "consensus"
                                                                 : "best",
              s->topt.combine ? " and combine" : "", (long long)(s->topt.budget_us / 1000));
    rc = cdsr_runtime_run(s->rt, release_when_idle, s, 100);
    cdsr_runtime_destroy(s->rt);
    cdsr_transfer_cache_free(s->topt.cache);
    cdsr_library_free(&s->lib);
    cdsr_case_clear(&s->current);
    return rc == 0 ? 0 : 1;
}
