/* Unit tests of lib/heap.c: after cdsr_heap_keep(), a block of a few
 * megabytes comes from the heap and stays there once freed, where glibc's
 * defaults map it anew each time (what made every SME match fault its
 * scratch in again); cdsr_heap_release() gives it back. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>
#include <malloc.h>
#include <pthread.h>

#include "heap.h"

/* Under AddressSanitizer malloc is its own, not glibc's: nothing to test. */
#if defined(__SANITIZE_ADDRESS__)
#define SKIP_UNDER_ASAN() skip()
#else
#define SKIP_UNDER_ASAN() ((void)0)
#endif

/* glibc's defaults: 4 MB is mapped on its own (over the 128 KB mmap
 * threshold) and unmapped when freed. Runs first, before any setting. */
static void test_defaults_map_large_blocks(void **state)
{
    (void)state;
    SKIP_UNDER_ASAN();
    size_t mapped = mallinfo2().hblkhd;
    char *p = malloc((size_t)4 << 20);
    assert_non_null(p);
    memset(p, 1, (size_t)4 << 20);
    assert_true(mallinfo2().hblkhd >= mapped + ((size_t)4 << 20));
    free(p);
    assert_int_equal(mallinfo2().hblkhd, mapped);
}

static void test_keep_serves_from_heap_and_keeps(void **state)
{
    (void)state;
    SKIP_UNDER_ASAN();
    assert_int_equal(cdsr_heap_keep(CDSR_HEAP_KEEP_SME), 0);
    size_t mapped = mallinfo2().hblkhd;
    char *p = malloc((size_t)4 << 20);
    assert_non_null(p);
    memset(p, 1, (size_t)4 << 20);
    assert_int_equal(mallinfo2().hblkhd, mapped); /* from the heap */
    free(p);
    /* freed at the top of the heap and not given back: releasable */
    assert_true(mallinfo2().keepcost >= ((size_t)4 << 20));
}

static long resident_kb(void)
{
    FILE *f = fopen("/proc/self/status", "r");
    char line[256];
    long kb = -1;
    while (f && fgets(line, sizeof line, f))
        if (strncmp(line, "VmRSS:", 6) == 0)
            kb = strtol(line + 6, NULL, 10);
    if (f)
        fclose(f);
    return kb;
}

/* What keep kept, release gives back: the top of the heap, and a freed
 * block below a live one (in the middle, where only malloc_trim reaches). */
static void test_release_gives_back(void **state)
{
    (void)state;
    SKIP_UNDER_ASAN();
    assert_int_equal(cdsr_heap_keep(CDSR_HEAP_KEEP_SME), 0);
    char *low = malloc((size_t)4 << 20), *high = malloc(1024);
    assert_non_null(low);
    assert_non_null(high);
    memset(low, 1, (size_t)4 << 20);
    free(low);
    assert_true(mallinfo2().fordblks >= ((size_t)4 << 20));
    long before = resident_kb();
    assert_int_equal(cdsr_heap_release(), 1);
    /* Still the heap's (fordblks counts it), no longer resident. */
    assert_true(mallinfo2().fordblks >= ((size_t)4 << 20));
    assert_true(before - resident_kb() >= 3 * 1024);
    free(high);
}

/* The heaps malloc_info lists while this thread holds a block of its own. */
static void *count_heaps_in_thread(void *arg)
{
    int *heaps = arg;
    char *p = malloc((size_t)256 << 10);
    char *xml = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&xml, &len);
    if (p && f) {
        memset(p, 1, (size_t)256 << 10);
        malloc_info(0, f);
    }
    if (f)
        fclose(f);
    for (const char *q = xml; q && (q = strstr(q, "<heap nr=")); q++)
        (*heaps)++;
    free(xml);
    free(p);
    return NULL;
}

/* After keep, a thread allocates from the main arena: malloc_info lists
 * one heap, where glibc's default gives the thread an arena of its own
 * (whose top cdsr_heap_release could not give back). */
static void test_threads_share_one_arena(void **state)
{
    (void)state;
    SKIP_UNDER_ASAN();
    assert_int_equal(cdsr_heap_keep(CDSR_HEAP_KEEP_SME), 0);
    int heaps = 0;
    pthread_t th;
    assert_int_equal(pthread_create(&th, NULL, count_heaps_in_thread, &heaps), 0);
    pthread_join(th, NULL);
    assert_int_equal(heaps, 1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_defaults_map_large_blocks),
        cmocka_unit_test(test_keep_serves_from_heap_and_keeps),
        cmocka_unit_test(test_release_gives_back),
        cmocka_unit_test(test_threads_share_one_arena),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
