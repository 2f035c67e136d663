/* The runtime's option parsing, its lost count and heartbeat, and the
 * message validators. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <cmocka.h>

#include "cdsr_status_t.h"

#include "runtime.h"
#include "validate.h"

static void test_common_options_are_taken_out(void **state)
{
    (void)state;
    unsetenv("LCM_DEFAULT_URL");
    char *argv[] = {"cdsr-x", "--world", "a.world", "--lcm-url", "udpm://239.1.2.3:7000?ttl=0", "--log-level=warn", "-v", NULL};
    int argc = 7;
    cdsr_runtime_options_t o;
    char err[256] = "";
    assert_int_equal(cdsr_runtime_parse_options(&o, &argc, argv, err, sizeof err), 0);
    assert_int_equal(argc, 4);
    assert_string_equal(argv[1], "--world");
    assert_string_equal(argv[2], "a.world");
    assert_string_equal(argv[3], "-v");
    assert_null(argv[4]);
    assert_string_equal(o.lcm_url, "udpm://239.1.2.3:7000?ttl=0&recv_buf_size=4194304");
    assert_int_equal(o.log_level, CDSR_LOG_WARN);
}

static void test_url_from_environment_then_default(void **state)
{
    (void)state;
    cdsr_runtime_options_t o;
    char err[256];
    char *argv1[] = {"x", NULL};
    int argc = 1;
    setenv("LCM_DEFAULT_URL", "udpm://239.9.9.9:7667?ttl=1&recv_buf_size=1000", 1);
    assert_int_equal(cdsr_runtime_parse_options(&o, &argc, argv1, err, sizeof err), 0);
    assert_string_equal(o.lcm_url, "udpm://239.9.9.9:7667?ttl=1&recv_buf_size=1000");
    unsetenv("LCM_DEFAULT_URL");
    argc = 1;
    assert_int_equal(cdsr_runtime_parse_options(&o, &argc, argv1, err, sizeof err), 0);
    assert_string_equal(o.lcm_url, "udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304");
    char out[128];
    cdsr_runtime_url_resolve("udpm://239.1.1.1:1", out, sizeof out);
    assert_string_equal(out, "udpm://239.1.1.1:1?recv_buf_size=4194304");
    cdsr_runtime_url_resolve("file:///tmp/x.log?mode=w", out, sizeof out);
    assert_string_equal(out, "file:///tmp/x.log?mode=w");
}

static void test_help_version_and_errors(void **state)
{
    (void)state;
    cdsr_runtime_options_t o;
    char err[256] = "";
    char *a1[] = {"x", "--version", NULL};
    int argc = 2;
    assert_int_equal(cdsr_runtime_parse_options(&o, &argc, a1, err, sizeof err), CDSR_RUNTIME_VERSION);
    char *a2[] = {"x", "--version", "--help", NULL};
    argc = 3;
    assert_int_equal(cdsr_runtime_parse_options(&o, &argc, a2, err, sizeof err), CDSR_RUNTIME_HELP);
    char *a3[] = {"x", "--log-level", "loud", NULL};
    argc = 3;
    assert_int_equal(cdsr_runtime_parse_options(&o, &argc, a3, err, sizeof err), -1);
    assert_string_equal(err, "--log-level takes debug, info, warn or error, not 'loud'");
    char *a4[] = {"x", "--lcm-url", NULL};
    argc = 2;
    assert_int_equal(cdsr_runtime_parse_options(&o, &argc, a4, err, sizeof err), -1);
    assert_string_equal(err, "--lcm-url needs a URL");
}

static int usage_calls;
static void count_usage(FILE *f)
{
    (void)f;
    usage_calls++;
}

static void test_main_start_exit_codes(void **state)
{
    (void)state;
    cdsr_runtime_options_t o;
    char *go[] = {"x", "--world", "w", NULL};
    int argc = 3;
    assert_int_equal(cdsr_runtime_main_start("x", &o, &argc, go, count_usage), -1);
    assert_int_equal(argc, 3);
    char *help[] = {"x", "--help", NULL};
    argc = 2;
    usage_calls = 0;
    assert_int_equal(cdsr_runtime_main_start("x", &o, &argc, help, count_usage), 0);
    assert_int_equal(usage_calls, 1);
    char *bad[] = {"x", "--log-level", "loud", NULL};
    argc = 3;
    assert_int_equal(cdsr_runtime_main_start("x", &o, &argc, bad, count_usage), 2);
    assert_int_equal(usage_calls, 1);
}

static void test_laser_validation(void **state)
{
    (void)state;
    float ranges[3] = {1.0f, 2.0f, 3.0f};
    cdsr_laser_t m = {.utime = 1, .nranges = 3, .ranges = ranges, .rad0 = -0.1f, .radstep = 0.1f, .range_max = 30};
    char why[256];
    assert_int_equal(cdsr_validate_laser(&m, why, sizeof why), 0);
    ranges[1] = NAN;
    assert_int_equal(cdsr_validate_laser(&m, why, sizeof why), -1);
    assert_string_equal(why, "ranges[1] is nan");
    ranges[1] = 2.0f;
    m.nranges = 0;
    assert_int_equal(cdsr_validate_laser(&m, why, sizeof why), -1);
    assert_string_equal(why, "nranges 0 not in 1..4096");
    m.nranges = 3;
    m.radstep = 0;
    assert_int_equal(cdsr_validate_laser(&m, why, sizeof why), -1);
}

static void test_pose_and_map_validation(void **state)
{
    (void)state;
    cdsr_pose_t p = {.utime = 1, .x = 1, .y = 2, .theta = 0.5, .cov = {0.1, 0, 0, 0, 0.1, 0, 0, 0, 0.01}};
    char why[256];
    assert_int_equal(cdsr_validate_pose(&p, why, sizeof why), 0);
    p.theta = INFINITY;
    assert_int_equal(cdsr_validate_pose(&p, why, sizeof why), -1);
    p.theta = 0;
    p.cov[4] = -1;
    assert_int_equal(cdsr_validate_pose(&p, why, sizeof why), -1);
    assert_string_equal(why, "cov[4] (a variance) is negative");

    double fx[3] = {0, 1, 0}, fy[3] = {0, 0, 1};
    cdsr_map_object_msg_t o = {.object_id = "Desk1", .type = "Desk", .nfootprint = 3, .footprint_x = fx, .footprint_y = fy};
    cdsr_map_msg_t m = {.nsegments = 0, .nobjects = 1, .objects = &o};
    assert_int_equal(cdsr_validate_map(&m, why, sizeof why), 0);
    o.nfootprint = 2;
    assert_int_equal(cdsr_validate_map(&m, why, sizeof why), -1);
    assert_string_equal(why, "objects[0]: footprint needs 3..64 finite vertices");
    o.nfootprint = 3;
    fx[2] = NAN;
    assert_int_equal(cdsr_validate_map(&m, why, sizeof why), -1);
}

/* REGION_TEACH: facts, or a drawn polygon of 3.. finite points and no facts. */
static void test_teach_validation(void **state)
{
    (void)state;
    char why[256];
    char *args[3] = {"CDSR1", "(XMaxYMostFn Desk1)", "(XMinYMostFn Desk1)"};
    cdsr_fact_t f = {.predicate = "boundarySegment", .nargs = 3, .args = args};
    double xs[3] = {0, 1, 0}, ys[3] = {0, 0, 1};
    cdsr_region_teach_t t = {.room_name = "office", .use_current_room = 1, .region_type = "OfficeRegion",
                             .nregion_facts = 1, .region_facts = &f};
    assert_int_equal(cdsr_validate_region_teach(&t, why, sizeof why), 0);
    t.nregion_facts = 0;
    assert_int_equal(cdsr_validate_region_teach(&t, why, sizeof why), -1);
    t.npolygon = 3;
    t.polygon_x = xs;
    t.polygon_y = ys;
    assert_int_equal(cdsr_validate_region_teach(&t, why, sizeof why), 0);
    t.nregion_facts = 1;
    assert_int_equal(cdsr_validate_region_teach(&t, why, sizeof why), -1);
    assert_string_equal(why, "nregion_facts 1 with a polygon: expected 0");
    t.nregion_facts = 0;
    t.npolygon = 2;
    assert_int_equal(cdsr_validate_region_teach(&t, why, sizeof why), -1);
    t.npolygon = 3;
    xs[1] = NAN;
    assert_int_equal(cdsr_validate_region_teach(&t, why, sizeof why), -1);
    assert_string_equal(why, "polygon point 1 not finite and within range");
}

static void test_query_and_case_validation(void **state)
{
    (void)state;
    char why[256];
    cdsr_region_query_t q = {.query_id = 7, .request = CDSR_REGION_QUERY_T_FIND, .region_type = "FrontRegion", .base_room = ""};
    assert_int_equal(cdsr_validate_region_query(&q, why, sizeof why), 0);
    q.region_type = "";
    assert_int_equal(cdsr_validate_region_query(&q, why, sizeof why), -1);
    assert_string_equal(why, "region_type is empty");
    q.region_type = "FrontRegion";
    q.request = 9;
    assert_int_equal(cdsr_validate_region_query(&q, why, sizeof why), -1);

    char *args[2] = {"Desk1", "Desk2"};
    cdsr_fact_t f = {.predicate = "xPlusYZero", .nargs = 2, .args = args, .has_strength = 1, .strength = 1.5};
    cdsr_qsr_case_t c = {.room = "Room", .nfacts = 1, .facts = &f};
    assert_int_equal(cdsr_validate_qsr_case(&c, why, sizeof why), -1);
    assert_string_equal(why, "facts[0]: strength 1.5 not in [0, 1]");
    f.strength = 0.5;
    assert_int_equal(cdsr_validate_qsr_case(&c, why, sizeof why), 0);
    c.nroom = 2;
    assert_int_equal(cdsr_validate_qsr_case(&c, why, sizeof why), -1);
    /* A room outline must be simple: the square is, the bow tie of the same
     * corners is not, in a case and in a query's target case. */
    double sx[4] = {0, 4, 4, 0}, sy[4] = {0, 0, 4, 4}, bx[4] = {0, 4, 0, 4}, by[4] = {0, 0, 4, 4};
    c.nroom = 4;
    c.room_x = sx;
    c.room_y = sy;
    assert_int_equal(cdsr_validate_qsr_case(&c, why, sizeof why), 0);
    c.room_x = bx;
    c.room_y = by;
    assert_int_equal(cdsr_validate_qsr_case(&c, why, sizeof why), -1);
    assert_string_equal(why, "the room outline is not simple (two of its edges touch or cross)");
    q.request = CDSR_REGION_QUERY_T_FIND;
    q.has_target = 1;
    q.target = c;
    assert_int_equal(cdsr_validate_region_query(&q, why, sizeof why), -1);
    q.target.room_x = sx;
    q.target.room_y = sy;
    assert_int_equal(cdsr_validate_region_query(&q, why, sizeof why), 0);
}

static cdsr_runtime_t *memq_runtime(void)
{
    cdsr_runtime_options_t opt = {.lcm_url = "memq://", .log_level = CDSR_LOG_ERROR};
    char err[256];
    cdsr_runtime_t *rt = cdsr_runtime_create("cdsr-test", &opt, err, sizeof err);
    assert_non_null(rt);
    return rt;
}

static void test_sequence_gaps_count_as_dropped(void **state)
{
    (void)state;
    cdsr_runtime_t *rt = memq_runtime();
    cdsr_runtime_sequence(rt, "MAP", 1);
    cdsr_runtime_sequence(rt, "MAP", 2);
    assert_int_equal(cdsr_runtime_counters(rt).dropped, 0);
    cdsr_runtime_sequence(rt, "MAP", 5); /* 3 and 4 lost */
    assert_int_equal(cdsr_runtime_counters(rt).dropped, 2);
    cdsr_runtime_sequence(rt, "OTHER", 40); /* a channel's first number is no gap */
    assert_int_equal(cdsr_runtime_counters(rt).dropped, 2);
    cdsr_runtime_sequence(rt, "MAP", 1); /* the publisher restarted */
    cdsr_runtime_sequence(rt, "MAP", 2);
    assert_int_equal(cdsr_runtime_counters(rt).dropped, 2);
    cdsr_runtime_sequence(rt, "OTHER", 42);
    assert_int_equal(cdsr_runtime_counters(rt).dropped, 3);
    cdsr_runtime_destroy(rt);
}

/* Numbers no publisher sends (a crafted or corrupted message) neither count
 * as losses nor wrap the counter negative, which would make every
 * heartbeat invalid to its receivers. */
static void test_sequence_garbage_numbers(void **state)
{
    (void)state;
    cdsr_runtime_t *rt = memq_runtime();
    cdsr_runtime_sequence(rt, "MAP", 1);
    cdsr_runtime_sequence(rt, "MAP", INT64_MAX); /* a jump past CDSR_RUNTIME_GAP_MAX: a new stream */
    cdsr_runtime_sequence(rt, "MAP", -5);        /* ignored */
    cdsr_runtime_sequence(rt, "MAP", 1);
    cdsr_runtime_sequence(rt, "MAP", INT64_MIN);
    cdsr_runtime_sequence(rt, "MAP", 2);
    assert_int_equal(cdsr_runtime_counters(rt).dropped, 0);
    cdsr_runtime_sequence(rt, "MAP", 2 + 1 + CDSR_RUNTIME_GAP_MAX); /* the largest gap still counted */
    assert_int_equal(cdsr_runtime_counters(rt).dropped, CDSR_RUNTIME_GAP_MAX);
    for (int64_t k = 0; k < 5; k++) { /* restart at 1, then jump: five more full gaps */
        cdsr_runtime_sequence(rt, "MAP", 1);
        cdsr_runtime_sequence(rt, "MAP", 2 + CDSR_RUNTIME_GAP_MAX);
    }
    assert_int_equal(cdsr_runtime_counters(rt).dropped, 6 * (int64_t)CDSR_RUNTIME_GAP_MAX);
    cdsr_runtime_destroy(rt);
}

static void on_heartbeat(const lcm_recv_buf_t *rb, const char *ch, const cdsr_status_t *m, void *user)
{
    (void)rb;
    (void)ch;
    cdsr_status_t *out = user;
    out->pid = m->pid;
    out->dropped = m->dropped;
    snprintf(out->host, 64, "%s", m->host);
}

static int stop_on_second_tick(void *user, int64_t now)
{
    (void)now;
    return ++*(int *)user >= 2;
}

static void test_heartbeat_names_the_host(void **state)
{
    (void)state;
    cdsr_runtime_t *rt = memq_runtime();
    char host[64] = "", want[64] = "";
    cdsr_status_t got = {.host = host, .pid = -1};
    cdsr_status_t_subscription_t *sub =
        cdsr_status_t_subscribe(cdsr_runtime_lcm(rt), "CDSR_STATUS", on_heartbeat, &got);
    cdsr_runtime_sequence(rt, "MAP", 1);
    cdsr_runtime_sequence(rt, "MAP", 3);
    int ticks = 0;
    assert_int_equal(cdsr_runtime_run(rt, stop_on_second_tick, &ticks, 1), 0);
    assert_int_equal(got.pid, getpid());
    assert_int_equal(got.dropped, 1);
    assert_int_equal(gethostname(want, sizeof want - 1), 0);
    assert_string_equal(host, want);
    cdsr_status_t_unsubscribe(cdsr_runtime_lcm(rt), sub); /* the typed wrapper is the subscriber's */
    cdsr_runtime_destroy(rt);
}

/* cdsr_runtime_heartbeat() outside the loop: one heartbeat when due, none
 * when called again within the second. */
static void count_heartbeat(const lcm_recv_buf_t *rb, const char *ch, const cdsr_status_t *m, void *user)
{
    (void)rb;
    (void)ch;
    (void)m;
    ++*(int *)user;
}

static void test_heartbeat_outside_the_loop(void **state)
{
    (void)state;
    cdsr_runtime_t *rt = memq_runtime();
    int heard = 0;
    cdsr_status_t_subscription_t *sub =
        cdsr_status_t_subscribe(cdsr_runtime_lcm(rt), "CDSR_STATUS", count_heartbeat, &heard);
    cdsr_runtime_heartbeat(rt);
    cdsr_runtime_heartbeat(rt);
    while (lcm_handle_timeout(cdsr_runtime_lcm(rt), 0) > 0)
        ;
    assert_int_equal(heard, 1);
    cdsr_status_t_unsubscribe(cdsr_runtime_lcm(rt), sub);
    cdsr_runtime_destroy(rt);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_common_options_are_taken_out),
        cmocka_unit_test(test_url_from_environment_then_default),
        cmocka_unit_test(test_help_version_and_errors),
        cmocka_unit_test(test_main_start_exit_codes),
        cmocka_unit_test(test_laser_validation),
        cmocka_unit_test(test_pose_and_map_validation),
        cmocka_unit_test(test_query_and_case_validation),
        cmocka_unit_test(test_teach_validation),
        cmocka_unit_test(test_sequence_gaps_count_as_dropped),
        cmocka_unit_test(test_sequence_garbage_numbers),
        cmocka_unit_test(test_heartbeat_names_the_host),
        cmocka_unit_test(test_heartbeat_outside_the_loop),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
