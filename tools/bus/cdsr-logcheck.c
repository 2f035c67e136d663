/* cdsr-logcheck: reads an lcm-logger log and decodes every event with the
 * generated C code of its channel's type; prints a count per channel and
 * says what is missing or undecodable. The integration tests use it. */
#include <lcm/eventlog.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cdsr_status_t.h"
#include "cdsr_wire_schema.h"
#include "channels.h"

#define MAX_SEEN 64

typedef struct {
    char channel[64];
    long count, undecodable;
} seen_t;

static void usage(FILE *f)
{
    fprintf(f, "usage: cdsr-logcheck LOG [--require CH,CH...] [--require-status NAME,NAME...]\n"
               "Decodes every event of an lcm-logger log by its channel's cdsr type and\n"
               "prints: CHANNEL TYPE COUNT [UNDECODABLE]. A channel that is not cdsr's is\n"
               "undecodable, except LCM's own LCM_SELF_TEST.\n"
               "exit codes: 0 all decoded and everything required present, 1 otherwise,\n"
               "            2 bad usage or unreadable log\n");
}


int main(int argc, char **argv)
{
    const char *path = NULL, *require = NULL, *require_status = NULL;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--help") == 0) {
            usage(stdout);
            return 0;
        } else if (strcmp(argv[i], "--require") == 0 && i + 1 < argc)
            require = argv[++i];
        else if (strcmp(argv[i], "--require-status") == 0 && i + 1 < argc)
            require_status = argv[++i];
        else if (!path && argv[i][0] != '-')
            path = argv[i];
        else {
            fprintf(stderr, "cdsr-logcheck: unknown argument '%s'\n", argv[i]);
            usage(stderr);
            return 2;
        }
    }
    if (!path) {
        usage(stderr);
        return 2;
    }
    lcm_eventlog_t *log = lcm_eventlog_create(path, "r");
    if (!log) {
        fprintf(stderr, "cdsr-logcheck: cannot open log %s\n", path);
        return 2;
    }
    static seen_t seen[MAX_SEEN];
    int nseen = 0, failed = 0;
    char status_names[16][64];
    int nstatus = 0;
    lcm_eventlog_event_t *ev;
    while ((ev = lcm_eventlog_read_next_event(log)) != NULL) {
        int i = 0;
        while (i < nseen && strcmp(seen[i].channel, ev->channel) != 0)
            i++;
        if (i == nseen && nseen < MAX_SEEN)
            snprintf(seen[nseen++].channel, sizeof seen[0].channel, "%s", ev->channel);
        if (i < nseen) {
            seen[i].count++;
            const cdsr_channel_t *c = cdsr_channel_find(ev->channel);
            /* LCM_SELF_TEST is LCM's own start-up probe (every udpm
             * lcm_create sends one): not a cdsr message. */
            if ((!c && strcmp(ev->channel, "LCM_SELF_TEST") != 0) || (c && c->decode_check(ev->data, (int)ev->datalen) < 0))
                seen[i].undecodable++;
        }
        if (strcmp(ev->channel, "CDSR_STATUS") == 0) {
            cdsr_status_t s;
            char why[CDSR_WIRE_WHY_MAX];
            if (cdsr_wire_decode(&cdsr_wire_cdsr_status_t, ev->data, (size_t)ev->datalen, &s, why, sizeof why) == 0) {
                int k = 0;
                while (k < nstatus && strcmp(status_names[k], s.name) != 0)
                    k++;
                if (k == nstatus && nstatus < 16)
                    snprintf(status_names[nstatus++], 64, "%s", s.name);
                cdsr_wire_cleanup(&cdsr_wire_cdsr_status_t, &s);
            }
        }
        lcm_eventlog_free_event(ev);
    }
    lcm_eventlog_destroy(log);
    for (int i = 0; i < nseen; i++) {
        const cdsr_channel_t *c = cdsr_channel_find(seen[i].channel);
        printf("%-14s %-22s %6ld", seen[i].channel, c ? c->type : "(unknown)", seen[i].count);
        if (seen[i].undecodable) {
            printf("  %ld undecodable", seen[i].undecodable);
            failed = 1;
        }
        printf("\n");
    }
    for (const char *p = require; p && *p;) {
        const char *comma = strchr(p, ',');
        char ch[64];
        snprintf(ch, sizeof ch, "%.*s", comma ? (int)(comma - p) : (int)strlen(p), p);
        int found = 0;
        for (int i = 0; i < nseen; i++)
            found |= strcmp(seen[i].channel, ch) == 0;
        if (!found) {
            printf("missing channel %s\n", ch);
            failed = 1;
        }
        p = comma ? comma + 1 : NULL;
    }
    for (const char *p = require_status; p && *p;) {
        const char *comma = strchr(p, ',');
        char name[64];
        snprintf(name, sizeof name, "%.*s", comma ? (int)(comma - p) : (int)strlen(p), p);
        int found = 0;
        for (int k = 0; k < nstatus; k++)
            found |= strcmp(status_names[k], name) == 0;
        if (!found) {
            printf("no heartbeat from %s\n", name);
            failed = 1;
        }
        p = comma ? comma + 1 : NULL;
    }
    return failed;
}
