/* The SLAM checkpoint (services/slam/checkpoint.h): a SLAM killed mid-tour
 * and resumed from its journal ends with the very map, pose and covariance
 * of an uninterrupted run; a torn last record is cut off; a damaged or
 * foreign journal is refused. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#include <cmocka.h>

#include "services/slam/checkpoint.h"
#include "services/slam/slam.h"
#include "services/slam/slam_objects.h"

enum { N = 360, STEPS = 60, KILL_AT = 35, DETS_AT = 30 };
static char dir[64];

/* Range from (x, y) along angle a to the walls of the box [-3,5] x [-2,3]:
 * the nearer of the vertical and the horizontal wall it meets. */
static float box_range(double x, double y, double a)
{
    double c = cos(a), s = sin(a), best = 80;
    if (fabs(c) > 1e-12)
        best = fmin(best, ((c > 0 ? 5.0 : -3.0) - x) / c);
    if (fabs(s) > 1e-12)
        best = fmin(best, ((s > 0 ? 3.0 : -2.0) - y) / s);
    return (float)best;
}

/* Scan i of a tour along the box, and odometry that drifts from the truth. */
static void step(int i, float *r, cdsr_slam_scan_t *scan, cdsr_pose2_t *odom)
{
    cdsr_pose2_t truth = {0.05 * i, 0.02 * i, 0.01 * i};
    for (int k = 0; k < N; k++)
        r[k] = box_range(truth.x, truth.y, truth.theta - M_PI + k * (2 * M_PI / N));
    *scan = (cdsr_slam_scan_t){100000 * (i + 1), N, r, -M_PI, 2 * M_PI / N, 80.0};
    *odom = (cdsr_pose2_t){truth.x * 1.03, truth.y * 0.98, truth.theta * 1.05};
}

static cdsr_slam_detection_t desk(void)
{
    cdsr_slam_detection_t d;
    memset(&d, 0, sizeof d);
    d.id = 3;
    strcpy(d.object_id, "Desk1");
    strcpy(d.type, "Desk");
    d.pose = (cdsr_pose2_t){2.0, 0.5, 0.1};
    cdsr_polygon_box(&d.footprint, (cdsr_pose2_t){0, 0, 0}, 0.6, 0.3);
    return d;
}

/* Feeds steps [from, to) into s, journalled into c. */
static void feed(cdsr_slam_t *s, cdsr_slam_checkpoint_t *c, int from, int to)
{
    float r[N];
    char err[256];
    for (int i = from; i < to; i++) {
        cdsr_slam_scan_t scan;
        cdsr_pose2_t odom;
        step(i, r, &scan, &odom);
        assert_int_equal(cdsr_slam_checkpoint_scan(c, &scan, odom, err, sizeof err), 0);
        assert_int_equal(cdsr_slam_process(s, &scan, odom, err, sizeof err), 0);
        if (i == DETS_AT) {
            cdsr_slam_detection_t d = desk();
            assert_int_equal(cdsr_slam_checkpoint_detections(c, &d, 1, err, sizeof err), 0);
            assert_int_equal(cdsr_slam_detections(s, &d, 1, err, sizeof err), 0);
        }
    }
}

static cdsr_slam_t *new_slam(void)
{
    char err[256];
    cdsr_slam_t *s = cdsr_slam_new(NULL, (cdsr_pose2_t){0, 0, 0}, err, sizeof err);
    assert_non_null(s);
    return s;
}

static void assert_same_state(const cdsr_slam_t *a, const cdsr_slam_t *b)
{
    cdsr_pose2_t pa = cdsr_slam_pose(a), pb = cdsr_slam_pose(b);
    assert_memory_equal(&pa, &pb, sizeof pa);
    double ca[9], cb[9];
    cdsr_slam_pose_cov(a, ca);
    cdsr_slam_pose_cov(b, cb);
    assert_memory_equal(ca, cb, sizeof ca);
    static cdsr_slam_segment_t sa[256], sb[256];
    int na = cdsr_slam_segments(a, sa, 256), nb = cdsr_slam_segments(b, sb, 256);
    assert_int_equal(na, nb);
    assert_true(na >= 4); /* the box's walls */
    assert_memory_equal(sa, sb, sizeof sa[0] * (size_t)na);
    assert_int_equal(cdsr_slam_objects(a)->n, cdsr_slam_objects(b)->n);
    assert_int_equal(cdsr_slam_objects(a)->n, 1);
    cdsr_pose2_t oa = cdsr_slam_object_pose(&cdsr_slam_objects(a)->o[0]);
    cdsr_pose2_t ob = cdsr_slam_object_pose(&cdsr_slam_objects(b)->o[0]);
    assert_memory_equal(&oa, &ob, sizeof oa);
}

static void test_resume_equals_uninterrupted(void **state)
{
    (void)state;
    char pa[128], pb[128], err[1200];
    snprintf(pa, sizeof pa, "%s/a.ckpt", dir);
    snprintf(pb, sizeof pb, "%s/b.ckpt", dir);
    cdsr_slam_checkpoint_stats_t st;
    cdsr_slam_t *whole = new_slam();
    cdsr_slam_checkpoint_t *ca = cdsr_slam_checkpoint_open(pa, whole, &st, NULL, NULL, err, sizeof err);
    assert_non_null(ca);
    assert_int_equal(st.scans, 0);
    feed(whole, ca, 0, STEPS);

    cdsr_slam_t *killed = new_slam();
    cdsr_slam_checkpoint_t *cb = cdsr_slam_checkpoint_open(pb, killed, NULL, NULL, NULL, err, sizeof err);
    feed(killed, cb, 0, KILL_AT);
    cdsr_slam_checkpoint_close(cb); /* what a kill -9 leaves: the records written */
    cdsr_slam_free(killed);

    cdsr_slam_t *resumed = new_slam();
    cb = cdsr_slam_checkpoint_open(pb, resumed, &st, NULL, NULL, err, sizeof err);
    assert_non_null(cb);
    assert_int_equal(st.scans, KILL_AT);
    assert_int_equal(st.detection_frames, 1);
    assert_int_equal(st.torn_bytes, 0);
    assert_int_equal(st.last_utime, 100000 * KILL_AT);
    feed(resumed, cb, KILL_AT, STEPS);
    assert_same_state(whole, resumed);
    cdsr_slam_checkpoint_close(cb);
    cdsr_slam_free(resumed);

    /* A torn last record (a kill inside its write): cut off, the rest
     * replays, and the journal grows from there. */
    struct stat sb;
    assert_int_equal(stat(pb, &sb), 0);
    assert_int_equal(truncate(pb, sb.st_size - 7), 0);
    cdsr_slam_t *torn = new_slam();
    cb = cdsr_slam_checkpoint_open(pb, torn, &st, NULL, NULL, err, sizeof err);
    assert_non_null(cb);
    assert_int_equal(st.scans, STEPS - 1);
    assert_true(st.torn_bytes > 0);
    feed(torn, cb, STEPS - 1, STEPS);
    assert_same_state(whole, torn);
    cdsr_slam_checkpoint_close(cb);
    cdsr_slam_free(torn);

    /* A byte changed in the middle: refused, named. */
    FILE *f = fopen(pb, "r+b");
    assert_non_null(f);
    fseek(f, sb.st_size / 2, SEEK_SET);
    int ch = fgetc(f);
    fseek(f, sb.st_size / 2, SEEK_SET);
    fputc(ch ^ 0x55, f);
    fclose(f);
    cdsr_slam_t *bad = new_slam();
    assert_null(cdsr_slam_checkpoint_open(pb, bad, NULL, NULL, NULL, err, sizeof err));
    assert_non_null(strstr(err, pb));
    assert_true(strstr(err, "CRC") || strstr(err, "not a checkpoint record") || strstr(err, "record"));
    cdsr_slam_free(bad);

    cdsr_slam_checkpoint_close(ca);
    cdsr_slam_free(whole);
}

static void test_foreign_file_refused(void **state)
{
    (void)state;
    char p[128], err[1200];
    snprintf(p, sizeof p, "%s/foreign", dir);
    FILE *f = fopen(p, "w");
    fputs("this is a text file, not a journal\n", f);
    fclose(f);
    cdsr_slam_t *s = new_slam();
    assert_null(cdsr_slam_checkpoint_open(p, s, NULL, NULL, NULL, err, sizeof err));
    assert_non_null(strstr(err, "not a checkpoint record"));
    cdsr_slam_free(s);
}

/* Counts its calls; asks to stop once stop_at scans are replayed (0: never). */
typedef struct {
    int calls, stop_at;
} progress_seen_t;

static int count_progress(void *user, const cdsr_slam_checkpoint_stats_t *so_far)
{
    progress_seen_t *p = user;
    p->calls++;
    return p->stop_at > 0 && so_far->scans >= p->stop_at;
}

/* The replay reports every record (cdsr-slam heartbeats from it), and the
 * caller can stop it, the journal untouched. */
static void test_replay_reports_progress_and_stops(void **state)
{
    (void)state;
    char p[128], err[1200];
    snprintf(p, sizeof p, "%s/progress.ckpt", dir);
    cdsr_slam_t *s = new_slam();
    cdsr_slam_checkpoint_t *c = cdsr_slam_checkpoint_open(p, s, NULL, NULL, NULL, err, sizeof err);
    assert_non_null(c);
    feed(s, c, 0, KILL_AT);
    cdsr_slam_checkpoint_close(c);
    cdsr_slam_free(s);
    struct stat before, after;
    assert_int_equal(stat(p, &before), 0);

    progress_seen_t seen = {0, 0};
    s = new_slam();
    c = cdsr_slam_checkpoint_open(p, s, NULL, count_progress, &seen, err, sizeof err);
    assert_non_null(c);
    assert_int_equal(seen.calls, 1 + KILL_AT + 1); /* the layout record, the scans, one detections frame */
    cdsr_slam_checkpoint_close(c);
    cdsr_slam_free(s);

    seen = (progress_seen_t){0, 5};
    s = new_slam();
    assert_null(cdsr_slam_checkpoint_open(p, s, NULL, count_progress, &seen, err, sizeof err));
    assert_int_equal(seen.calls, 1 + 5);
    assert_non_null(strstr(err, "stopped"));
    assert_int_equal(stat(p, &after), 0);
    assert_int_equal(after.st_size, before.st_size);
    cdsr_slam_free(s);
}

int main(void)
{
    snprintf(dir, sizeof dir, "/tmp/cdsr-test-ckpt-XXXXXX");
    if (!mkdtemp(dir))
        return 1;
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_resume_equals_uninterrupted),
        cmocka_unit_test(test_foreign_file_refused),
        cmocka_unit_test(test_replay_reports_progress_and_stops),
    };
    int rc = cmocka_run_group_tests(tests, NULL, NULL);
    char cmd[128];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    if (system(cmd) != 0)
        return 1;
    return rc;
}
