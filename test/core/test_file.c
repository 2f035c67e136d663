/* Where a program finds its installation's files (lib/file.h,
 * cdsr_file_install_path_of): from a checkout's build/bin, from a
 * sanitizer build's build/san-address/bin, from an installed bin/, and
 * what it answers when none has the file. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#include <cmocka.h>

#include "file.h"

static char root[64];

static void make_dirs(const char *rel)
{
    char path[256], *p;
    snprintf(path, sizeof path, "%s/%s", root, rel);
    for (p = path + strlen(root) + 1; (p = strchr(p, '/')); p++) {
        *p = '\0';
        mkdir(path, 0755);
        *p = '/';
    }
    assert_true(mkdir(path, 0755) == 0 || access(path, F_OK) == 0);
}

static void expect(const char *exe_rel, const char *want_rel)
{
    char exe[256], out[256], want[256];
    snprintf(exe, sizeof exe, "%s/%s", root, exe_rel);
    snprintf(want, sizeof want, "%s/%s", root, want_rel);
    assert_int_equal(cdsr_file_install_path_of(exe, "data/library", out, sizeof out), 0);
    assert_string_equal(out, want);
}

static int setup(void **state)
{
    (void)state;
    snprintf(root, sizeof root, "/tmp/cdsr-test-file.XXXXXX");
    return mkdtemp(root) ? 0 : -1;
}

static int teardown(void **state)
{
    (void)state;
    char cmd[128];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", root);
    return system(cmd) == 0 ? 0 : -1;
}

static void test_checkout_and_sanitizer_builds(void **state)
{
    (void)state;
    make_dirs("co/data/library");
    make_dirs("co/build/bin");
    make_dirs("co/build/san-address/bin");
    expect("co/build/bin/cdsr-sme", "co/data/library");
    /* one level deeper: two up would be co/build/data/library, which is not there */
    expect("co/build/san-address/bin/cdsr-sme", "co/data/library");
}

static void test_installed(void **state)
{
    (void)state;
    make_dirs("usr/data/library");
    make_dirs("usr/bin");
    expect("usr/bin/cdsr-sme", "usr/data/library");
}

static void test_nearest_ancestor_wins(void **state)
{
    (void)state;
    /* A sanitizer build tree with its own data/library keeps to it. */
    make_dirs("near/data/library");
    make_dirs("near/build/data/library");
    make_dirs("near/build/san-undefined/bin");
    expect("near/build/san-undefined/bin/cdsr-sme", "near/build/data/library");
}

static void test_none_has_it_names_two_up(void **state)
{
    (void)state;
    make_dirs("empty/build/bin");
    expect("empty/build/bin/cdsr-sme", "empty/data/library");
}

static void test_bad_paths(void **state)
{
    (void)state;
    char out[8];
    assert_int_equal(cdsr_file_install_path_of("cdsr-sme", "data/library", out, sizeof out), -1); /* no directory */
    assert_int_equal(cdsr_file_install_path_of("/a/b/c/cdsr-sme", "data/library", out, sizeof out), -1); /* too small */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_checkout_and_sanitizer_builds),
        cmocka_unit_test(test_installed),
        cmocka_unit_test(test_nearest_ancestor_wins),
        cmocka_unit_test(test_none_has_it_names_two_up),
        cmocka_unit_test(test_bad_paths),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
