/* JSON for cdsr-query: a result for --json, and the one line a query and
 * its answer make in the query log. */
#ifndef CDSR_QUERY_JSON_H
#define CDSR_QUERY_JSON_H

#include <stdint.h>
#include <stdio.h>

#include "cdsr_region_result_t.h"
#include "json.h"

/* The result as one JSON object (no newline). area is the polygon's area. */
void cdsr_json_result(FILE *f, const cdsr_region_result_t *r, double area);

/* What --json prints when no answer came: one object with "status":null,
 * "status_name":"timeout", the query's id and region type, and message
 * (no newline). */
void cdsr_json_timeout(FILE *f, int64_t query_id, const char *region_type, const char *message);

typedef struct {
    int64_t query_id;
    const char *request;        /* "find", "list", "teach" */
    const char *region_type;
    const char *base_room;      /* "" for any */
    const char *target_case;    /* a file, or NULL for the current room */
    const char *room_name;      /* teach: the library entry */
} cdsr_json_query_t;

/* One log line: {"utime":...,"query":{...},"outcome":...,"roundtrip_us":...,"result":{...}|null}\n.
 * outcome: "answered" or "timeout". */
void cdsr_json_log_line(FILE *f, int64_t utime, const cdsr_json_query_t *q, const char *outcome, int64_t roundtrip_us,
                        const cdsr_region_result_t *r, double area);

#endif
