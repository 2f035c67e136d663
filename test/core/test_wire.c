/* lib/wire.c: the check before LCM's generated decoder. Messages are built
 * byte by byte here (big-endian, as lcm_coretypes.h writes them), once by
 * hand for the attacks of issue 18, and for every type from its generated
 * schema (lib/wire_example.c); the latter are also decoded by the generated
 * decoder, which must take exactly their bytes and encode them back, so
 * schema and decoder agree. */
#include <malloc.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "cdsr_laser_t.h"
#include "cdsr_map_msg_t.h"
#include "cdsr_wire_schema.h"
#include "wire.h"
#include "wire_example.h"

/* The hand-built messages are a few dozen bytes; the schema's examples
 * (up to EXAMPLE_MAX) go to the heap. */
typedef struct {
    uint8_t b[1 << 10];
    size_t n;
} buf_t;
#define EXAMPLE_MAX (1 << 16)

static void put(buf_t *b, uint64_t v, int width)
{
    assert_true(b->n + (size_t)width <= sizeof b->b);
    for (int i = width - 1; i >= 0; i--)
        b->b[b->n++] = (uint8_t)(v >> (8 * i));
}
static void put_i32(buf_t *b, int32_t v) { put(b, (uint32_t)v, 4); }
static void put_i64(buf_t *b, int64_t v) { put(b, (uint64_t)v, 8); }
static void put_f64(buf_t *b, double d)
{
    uint64_t v;
    memcpy(&v, &d, 8);
    put(b, v, 8);
}
static void put_str(buf_t *b, const char *s)
{
    int32_t len = (int32_t)strlen(s) + 1;
    put_i32(b, len);
    assert_true(b->n + (size_t)len <= sizeof b->b);
    memcpy(b->b + b->n, s, (size_t)len);
    b->n += (size_t)len;
}
static void put_fingerprint(buf_t *b, const cdsr_wire_type_t *t) { put(b, (uint64_t)t->fingerprint(), 8); }

static int check(const cdsr_wire_type_t *t, const buf_t *b, char *why)
{
    return cdsr_wire_check(t, b->b, b->n, why, CDSR_WIRE_WHY_MAX);
}

static void assert_refused(const cdsr_wire_type_t *t, const buf_t *b, const char *want)
{
    char why[CDSR_WIRE_WHY_MAX];
    assert_int_equal(check(t, b, why), -1);
    assert_string_equal(why, want);
}

/* --- the attacks of issue 18, each with the reason it must give --- */

/* A MAP whose one object claims 2^31-1 footprint vertices: the generated
 * decoder mallocs 16 GB for it. */
static void map_with_footprint_count(buf_t *b, int32_t nfootprint)
{
    put_fingerprint(b, &cdsr_wire_cdsr_map_msg_t);
    put_i64(b, 1000);     /* utime */
    put_i64(b, 1);        /* seq */
    put_i32(b, 0);        /* nsegments */
    put_i32(b, 1);        /* nobjects */
    put_i32(b, 7);        /* objects[0].id */
    put_str(b, "Desk3");  /* object_id */
    put_str(b, "Desk");   /* type */
    put_f64(b, 1.0);
    put_f64(b, 2.0);
    put_f64(b, 0.5);
    put_i32(b, nfootprint);
}

static void test_huge_count_names_the_field_and_bound(void **state)
{
    (void)state;
    buf_t b = {0};
    map_with_footprint_count(&b, INT32_MAX);
    put_i32(&b, 3); /* observations: whatever follows never matters */
    assert_refused(&cdsr_wire_cdsr_map_msg_t, &b, "objects[0].footprint_x count 2147483647 > MAX_FOOTPRINT 64");
}

static void test_negative_count_refused(void **state)
{
    (void)state;
    buf_t b = {0};
    map_with_footprint_count(&b, -1);
    put_i32(&b, 3);
    assert_refused(&cdsr_wire_cdsr_map_msg_t, &b, "objects[0].footprint_x count -1 < 0");

    buf_t l = {0};
    put_fingerprint(&l, &cdsr_wire_cdsr_laser_t);
    put_i64(&l, 5);
    put_i32(&l, INT32_MIN);
    for (int i = 0; i < 3; i++)
        put(&l, 0, 4);
    assert_refused(&cdsr_wire_cdsr_laser_t, &l, "ranges count -2147483648 < 0");
}

/* Within MAX_ but not within the bytes: nothing may be allocated for it. */
static void test_count_against_bytes_left(void **state)
{
    (void)state;
    buf_t l = {0};
    put_fingerprint(&l, &cdsr_wire_cdsr_laser_t);
    put_i64(&l, 5);
    put_i32(&l, 4096); /* MAX_RANGES, but 16 bytes follow, not 16396 */
    put(&l, 0, 8);
    put(&l, 0, 8);
    assert_refused(&cdsr_wire_cdsr_laser_t, &l, "ranges count 4096 > 16 bytes left");
    l.b[18] = 0;
    l.b[19] = 10; /* 10 floats: fewer than the bytes, not fewer than 4 each */
    assert_refused(&cdsr_wire_cdsr_laser_t, &l, "ranges needs 40 bytes at byte 20, 16 left");

    buf_t d = {0};
    put_fingerprint(&d, &cdsr_wire_cdsr_detections_t);
    put_i64(&d, 5);
    put_i32(&d, 5); /* 5 detections of at least 42 bytes each, in 40 */
    for (int i = 0; i < 5; i++)
        put(&d, 0, 8);
    assert_refused(&cdsr_wire_cdsr_detections_t, &d, "detections count 5 of 42 bytes or more each > 40 bytes left");
}

static void status_with_name_length(buf_t *b, int32_t len)
{
    put_fingerprint(b, &cdsr_wire_cdsr_status_t);
    put_i64(b, 1);
    put_i32(b, len);
}

static void test_string_lengths_refused(void **state)
{
    (void)state;
    const struct {
        int32_t len;
        const char *why;
    } cases[] = {
        {INT32_MAX, "name string length 2147483647 > 4097 (CDSR_WIRE_STRING_MAX and its NUL)"},
        {4098, "name string length 4098 > 4097 (CDSR_WIRE_STRING_MAX and its NUL)"},
        {-5, "name string length -5 < 1 (its NUL)"},
        {0, "name string length 0 < 1 (its NUL)"},
        {100, "name string length 100 > 4 bytes left"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        buf_t b = {0};
        status_with_name_length(&b, cases[i].len);
        put(&b, 0x61626300, 4); /* "abc\0" */
        assert_refused(&cdsr_wire_cdsr_status_t, &b, cases[i].why);
    }
}

static void test_string_needs_its_nul_last(void **state)
{
    (void)state;
    buf_t b = {0};
    status_with_name_length(&b, 4);
    put(&b, 0x61626364, 4); /* "abcd": the decoder would hand on an unterminated string */
    put(&b, 0, 8);
    assert_refused(&cdsr_wire_cdsr_status_t, &b, "name string of length 4 does not end in NUL");

    buf_t e = {0};
    status_with_name_length(&e, 4);
    put(&e, 0x61006300, 4); /* "a\0c\0": the C string would lose its tail */
    assert_refused(&cdsr_wire_cdsr_status_t, &e, "name string has a NUL at 1 of its length 4");
}

static void test_fingerprint_and_trailing_bytes(void **state)
{
    (void)state;
    char why[CDSR_WIRE_WHY_MAX];
    buf_t p = {0};
    put_fingerprint(&p, &cdsr_wire_cdsr_ping_t);
    put_i64(&p, 1);
    put_i64(&p, 2);
    assert_int_equal(check(&cdsr_wire_cdsr_ping_t, &p, why), 0);
    assert_int_equal(check(&cdsr_wire_cdsr_pose_t, &p, why), -1);
    assert_non_null(strstr(why, "is not cdsr_pose_t's"));
    p.b[p.n++] = 0;
    assert_refused(&cdsr_wire_cdsr_ping_t, &p, "1 bytes after the 24 of a whole cdsr_ping_t");
    assert_int_equal(cdsr_wire_check(&cdsr_wire_cdsr_ping_t, p.b, 7, why, sizeof why), -1);
    assert_string_equal(why, "7 bytes: shorter than a fingerprint");
}

/* The hand-built encoding is LCM's: a laser scan built here equals the
 * generated encoder's bytes for the same scan. */
static void test_hand_built_equals_generated_encoding(void **state)
{
    (void)state;
    float ranges[3] = {1.5f, 2.5f, 3.5f};
    cdsr_laser_t m = {.utime = 77, .nranges = 3, .ranges = ranges, .rad0 = -1.0f, .radstep = 0.5f, .range_max = 8.0f};
    uint8_t enc[256];
    int n = cdsr_laser_t_encode(enc, 0, sizeof enc, &m);
    buf_t b = {0};
    put_fingerprint(&b, &cdsr_wire_cdsr_laser_t);
    put_i64(&b, 77);
    put_i32(&b, 3);
    const float fs[6] = {1.5f, 2.5f, 3.5f, -1.0f, 0.5f, 8.0f};
    for (int i = 0; i < 6; i++) {
        uint32_t v;
        memcpy(&v, &fs[i], 4);
        put(&b, v, 4);
    }
    assert_int_equal(n, (int)b.n);
    assert_memory_equal(enc, b.b, b.n);
    char why[CDSR_WIRE_WHY_MAX];
    assert_int_equal(check(&cdsr_wire_cdsr_laser_t, &b, why), 0);
}

/* --- every type, from its schema (lib/wire_example.c) --- */

static void test_every_type_accepted_decoded_and_truncations_refused(void **state)
{
    (void)state;
    char why[CDSR_WIRE_WHY_MAX];
    assert_true(cdsr_wire_ntypes >= 18);
    for (int i = 0; i < cdsr_wire_ntypes; i++) {
        const cdsr_wire_type_t *t = cdsr_wire_types[i];
        uint8_t *bytes = malloc(EXAMPLE_MAX);
        assert_non_null(bytes);
        int size0 = cdsr_wire_example(t, CDSR_WIRE_VALID, 0, bytes, EXAMPLE_MAX);
        assert_true(size0 > 8);
        size_t nb = (size_t)size0;
        if (cdsr_wire_check(t, bytes, nb, why, sizeof why) != 0)
            fail_msg("%s: %s", t->name, why);
        void *msg = malloc(t->msg_size);
        assert_int_equal(cdsr_wire_decode(t, bytes, nb, msg, why, sizeof why), 0);
        /* Re-encoded, it is the same bytes. */
        int size = t->encoded_size(msg);
        assert_int_equal(size, (int)nb);
        uint8_t *again = malloc((size_t)size);
        assert_int_equal(t->encode(again, size, msg), size);
        assert_memory_equal(again, bytes, nb);
        free(again);
        cdsr_wire_cleanup(t, msg);
        free(msg);
        for (size_t cut = 0; cut < nb; cut++)
            if (cdsr_wire_check(t, bytes, cut, why, sizeof why) == 0)
                fail_msg("%s cut to %zu of %zu bytes was accepted", t->name, cut, nb);
        free(bytes);
    }
}

/* The crafted kinds, for every type that has a count or a string. */
static void test_every_type_refuses_the_crafted_kinds(void **state)
{
    (void)state;
    char why[CDSR_WIRE_WHY_MAX];
    uint8_t b[1024];
    const cdsr_wire_example_kind_t kinds[] = {CDSR_WIRE_HUGE_COUNT, CDSR_WIRE_NEGATIVE_COUNT, CDSR_WIRE_HUGE_STRING};
    int crafted = 0;
    for (int i = 0; i < cdsr_wire_ntypes; i++)
        for (size_t k = 0; k < 3; k++) {
            int n = cdsr_wire_example(cdsr_wire_types[i], kinds[k], 84, b, sizeof b);
            if (n < 0)
                continue;
            crafted++;
            if (cdsr_wire_check(cdsr_wire_types[i], b, (size_t)n, why, sizeof why) == 0)
                fail_msg("%s: crafted kind %d accepted", cdsr_wire_types[i]->name, (int)kinds[k]);
        }
    /* today 12 types have strings, 10 array counts */
    assert_true(crafted >= 10 * 2 + 12);
}

/* Issue 23 item 10: truncated MAPs leaked what the generated decoder had
 * allocated. Through cdsr_wire_decode nothing is allocated for them. */
static size_t heap_in_use(void) { return mallinfo2().uordblks; }

static void test_truncated_maps_do_not_leak(void **state)
{
    (void)state;
    /* A MAP with 3 segments and 3 objects, as cdsr-slam sends one. */
    cdsr_map_segment_t seg[3] = {{0}};
    double fx[4] = {0, 1, 1, 0}, fy[4] = {0, 0, 1, 1};
    cdsr_map_object_msg_t obj[3];
    for (int i = 0; i < 3; i++)
        obj[i] = (cdsr_map_object_msg_t){.id = i, .object_id = "Desk1", .type = "Desk", .nfootprint = 4,
                                         .footprint_x = fx, .footprint_y = fy};
    cdsr_map_msg_t m = {.utime = 1, .nsegments = 3, .segments = seg, .nobjects = 3, .objects = obj};
    int n = cdsr_map_msg_t_encoded_size(&m);
    uint8_t *wire = malloc((size_t)n);
    assert_int_equal(cdsr_map_msg_t_encode(wire, 0, n, &m), n);
    char why[CDSR_WIRE_WHY_MAX];
    size_t before = heap_in_use();
    for (int i = 0; i < 1000; i++) {
        cdsr_map_msg_t got;
        int cut = n - 1 - i % (n - 30); /* past the segments, into the objects */
        assert_int_equal(cdsr_wire_decode(&cdsr_wire_cdsr_map_msg_t, wire, (size_t)cut, &got, why, sizeof why), -1);
    }
    assert_int_equal(heap_in_use(), before);
#ifndef __SANITIZE_ADDRESS__
    /* The measure sees the leak of the generated decoder alone (it would
     * fail the sanitizer's leak check, so not under SAN=address). */
    cdsr_map_msg_t raw;
    before = heap_in_use();
    assert_true(cdsr_map_msg_t_decode(wire, 0, n - 1, &raw) < 0);
    assert_true(heap_in_use() > before);
#endif
    free(wire);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_huge_count_names_the_field_and_bound),
        cmocka_unit_test(test_negative_count_refused),
        cmocka_unit_test(test_count_against_bytes_left),
        cmocka_unit_test(test_string_lengths_refused),
        cmocka_unit_test(test_string_needs_its_nul_last),
        cmocka_unit_test(test_fingerprint_and_trailing_bytes),
        cmocka_unit_test(test_hand_built_equals_generated_encoding),
        cmocka_unit_test(test_every_type_accepted_decoded_and_truncations_refused),
        cmocka_unit_test(test_every_type_refuses_the_crafted_kinds),
        cmocka_unit_test(test_truncated_maps_do_not_leak),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
