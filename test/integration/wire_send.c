/* cdsr-wire-send: publishes raw bytes that a receiver must drop as invalid,
 * for the bus test of issue 18 (test/integration/wire.sh). Each message sent
 * is known to fail lib/wire.c's check or the type's validator, so a
 * receiver's invalid counter must grow by exactly the count printed. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include <lcm/lcm.h>

#include "runtime.h"
#include "tools/bus/channels.h"
#include "validate.h"
#include "wire_example.h"

static void usage(FILE *f)
{
    fprintf(f,
            "usage: cdsr-wire-send CHANNEL KIND COUNT [--seed N] [options]\n"
            "Publishes COUNT messages on CHANNEL (of the type README's table gives it) that\n"
            "its receiver must drop, and prints how many it sent. KIND:\n"
            "  huge-count      the first array count 2^31-1, padded to 84 bytes\n"
            "  negative-count  the first array count -1, padded to 84 bytes\n"
            "  huge-string     the first string length 2^31-1, padded to 84 bytes\n"
            "  truncated       a valid message cut short (a different cut each time)\n"
            "  random          random bytes, or a valid message with random bytes changed;\n"
            "                  only those that fail the check or the validator are sent\n"
            "exit codes: 0 sent, 2 bad usage, 3 the type has nothing of that kind, 4 no bus\n%s",
            cdsr_runtime_options_help());
}

/* The validators by type name: each message is decoded only after the check. */
#define VALIDATOR(T, V)                                                                     \
    static int v_##T(const void *m, char *why, size_t n) { return cdsr_validate_##V(m, why, n); }
VALIDATOR(laser_t, laser)
VALIDATOR(pose_t, pose)
VALIDATOR(detections_t, detections)
VALIDATOR(map_msg_t, map)
VALIDATOR(qsr_case_t, qsr_case)
VALIDATOR(region_query_t, region_query)
VALIDATOR(region_teach_t, region_teach)
VALIDATOR(region_result_t, region_result)
VALIDATOR(sim_cmd_t, sim_cmd)
VALIDATOR(sim_status_t, sim_status)
VALIDATOR(sim_truth_t, sim_truth)
VALIDATOR(status_t, status)
VALIDATOR(ping_t, ping)
static const struct {
    const cdsr_wire_type_t *type;
    int (*validate)(const void *, char *, size_t);
} types[] = {
    {&cdsr_wire_cdsr_laser_t, v_laser_t},           {&cdsr_wire_cdsr_pose_t, v_pose_t},
    {&cdsr_wire_cdsr_detections_t, v_detections_t}, {&cdsr_wire_cdsr_map_msg_t, v_map_msg_t},
    {&cdsr_wire_cdsr_qsr_case_t, v_qsr_case_t},     {&cdsr_wire_cdsr_region_query_t, v_region_query_t},
    {&cdsr_wire_cdsr_region_teach_t, v_region_teach_t}, {&cdsr_wire_cdsr_region_result_t, v_region_result_t},
    {&cdsr_wire_cdsr_sim_cmd_t, v_sim_cmd_t},       {&cdsr_wire_cdsr_sim_status_t, v_sim_status_t},
    {&cdsr_wire_cdsr_sim_truth_t, v_sim_truth_t},   {&cdsr_wire_cdsr_status_t, v_status_t},
    {&cdsr_wire_cdsr_ping_t, v_ping_t},
};

/* 1 when a receiver of type k drops these bytes. */
static int dropped(int k, const uint8_t *b, size_t n)
{
    char why[CDSR_WIRE_WHY_MAX];
    const cdsr_wire_type_t *t = types[k].type;
    uint8_t msg[4096];
    if (t->msg_size > sizeof msg || cdsr_wire_decode(t, b, n, msg, why, sizeof why) != 0)
        return 1;
    int bad = types[k].validate(msg, why, sizeof why) != 0;
    cdsr_wire_cleanup(t, msg);
    return bad;
}

int main(int argc, char **argv)
{
    cdsr_runtime_options_t ropt;
    int rc = cdsr_runtime_main_start("cdsr-wire-send", &ropt, &argc, argv, usage);
    if (rc >= 0)
        return rc;
    unsigned seed = (unsigned)time(NULL);
    int nargs = 0;
    const char *args[3];
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--seed") == 0 && i + 1 < argc)
            seed = (unsigned)strtoul(argv[++i], NULL, 10);
        else if (nargs < 3)
            args[nargs++] = argv[i];
        else
            nargs = 4;
    }
    if (nargs != 3) {
        usage(stderr);
        return 2;
    }
    const cdsr_channel_t *ch = cdsr_channel_find(args[0]);
    int k = -1;
    for (size_t i = 0; ch && i < sizeof types / sizeof types[0]; i++) {
        char name[64];
        snprintf(name, sizeof name, "%s", ch->type);
        for (char *p = name; *p; p++)
            if (*p == '.')
                *p = '_';
        if (strcmp(name, types[i].type->name) == 0)
            k = (int)i;
    }
    int count = atoi(args[2]);
    if (k < 0 || count < 0) {
        fprintf(stderr, "cdsr-wire-send: unknown channel '%s' or bad count '%s'\n", args[0], args[2]);
        return 2;
    }
    const cdsr_wire_type_t *t = types[k].type;
    const char *kind = args[1];
    static uint8_t valid[1 << 16], b[1 << 16];
    int nvalid = cdsr_wire_example(t, CDSR_WIRE_VALID, 0, valid, sizeof valid);
    cdsr_wire_example_kind_t crafted = strcmp(kind, "huge-count") == 0       ? CDSR_WIRE_HUGE_COUNT
                                       : strcmp(kind, "negative-count") == 0 ? CDSR_WIRE_NEGATIVE_COUNT
                                       : strcmp(kind, "huge-string") == 0    ? CDSR_WIRE_HUGE_STRING
                                                                             : CDSR_WIRE_VALID;
    if (crafted == CDSR_WIRE_VALID && strcmp(kind, "truncated") != 0 && strcmp(kind, "random") != 0) {
        fprintf(stderr, "cdsr-wire-send: unknown kind '%s'\n", kind);
        return 2;
    }
    if (crafted != CDSR_WIRE_VALID && cdsr_wire_example(t, crafted, 84, b, sizeof b) < 0) {
        fprintf(stderr, "cdsr-wire-send: %s has nothing for %s\n", t->name, kind);
        return 3;
    }
    char url[CDSR_URL_MAX];
    cdsr_runtime_url_resolve(ropt.lcm_url, url, sizeof url);
    lcm_t *lcm = lcm_create(url);
    if (!lcm) {
        fprintf(stderr, "cdsr-wire-send: cannot open the LCM bus %s\n", url);
        return 4;
    }
    srand(seed);
    int sent = 0;
    for (int i = 0, tries = 0; sent < count && tries < 1000 * (count + 1); tries++) {
        int n;
        if (crafted != CDSR_WIRE_VALID) {
            n = cdsr_wire_example(t, crafted, 84, b, sizeof b);
        } else if (strcmp(kind, "truncated") == 0) {
            n = (i++ % (nvalid - 1)) + 1; /* 1..nvalid-1 bytes */
            memcpy(b, valid, (size_t)n);
        } else if (rand() % 2) {
            n = rand() % 200;
            for (int j = 0; j < n; j++)
                b[j] = (uint8_t)rand();
            if (n >= 8 && rand() % 2)
                memcpy(b, valid, 8); /* past the fingerprint */
        } else {
            n = nvalid;
            memcpy(b, valid, (size_t)n);
            for (int j = 1 + rand() % 4; j > 0; j--)
                b[rand() % n] = (uint8_t)rand();
        }
        if (!dropped(k, b, (size_t)n))
            continue;
        if (lcm_publish(lcm, args[0], b, (unsigned)n) != 0) {
            fprintf(stderr, "cdsr-wire-send: publish on %s failed\n", args[0]);
            break;
        }
        sent++;
        /* Paced: a burst must not overflow a receiver's socket buffer, or
         * the count it reports would be short for a reason not ours. */
        usleep(2000);
    }
    lcm_destroy(lcm);
    printf("%d\n", sent);
    return sent == count ? 0 : 1;
}
