/* The datasets' scans file reader: an empty or comments-only file is an
 * error naming the file (issue 18: cdsr-slam-replay exited 0 with "cannot
 * make a -2147483647x-2147483647 picture"); one scan line reads back. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <cmocka.h>

#include "services/slam/scans_file.h"

static int read_text(const char *text, cdsr_slam_scans_t *sc, char *err, size_t errlen)
{
    char path[] = "/tmp/cdsr-test-scans-XXXXXX";
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    FILE *f = fdopen(fd, "w");
    fputs(text, f);
    fclose(f);
    int rc = cdsr_slam_scans_read(path, sc, err, errlen);
    unlink(path);
    return rc;
}

static void test_no_scans_is_an_error(void **state)
{
    (void)state;
    cdsr_slam_scans_t sc;
    char err[512];
    assert_int_equal(read_text("", &sc, err, sizeof err), -1);
    assert_non_null(strstr(err, "no scans"));
    assert_non_null(strstr(err, "/tmp/cdsr-test-scans-"));
    assert_int_equal(read_text("# a comment\n#SENSOR_POSE 0 0\n\n", &sc, err, sizeof err), -1);
    assert_non_null(strstr(err, "no scans"));
}

static void test_one_scan_reads(void **state)
{
    (void)state;
    cdsr_slam_scans_t sc;
    char err[512];
    assert_int_equal(read_text("# utime x y th n a0 step max ranges\n5 1 2 0.5 3 -1 0.5 30 1.5 2.5 3.5\n", &sc, err,
                               sizeof err),
                     0);
    assert_int_equal(sc.n, 1);
    assert_int_equal(sc.scans[0].utime, 5);
    assert_int_equal(sc.scans[0].scan.nranges, 3);
    assert_float_equal(sc.scans[0].scan.ranges[2], 3.5, 1e-6);
    assert_float_equal(sc.scans[0].odom.theta, 0.5, 1e-12);
    cdsr_slam_scans_free(&sc);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_no_scans_is_an_error),
        cmocka_unit_test(test_one_scan_reads),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
