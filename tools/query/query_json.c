#include "query_json.h"

static const char *status_name(int s)
{
    static const char *names[] = {"ok", "no-target-case", "unknown-region-type", "no-taught-room",
                                  "no-mapping", "timed-out", "bad-request", "internal-error"};
    return s >= 0 && s <= 7 ? names[s] : "unknown-status";
}

void cdsr_json_result(FILE *f, const cdsr_region_result_t *r, double area)
{
    fprintf(f, "{\"query_id\":%lld,\"status\":%d,\"status_name\":", (long long)r->query_id, r->status);
    cdsr_json_string(f, status_name(r->status));
    fputs(",\"message\":", f);
    cdsr_json_string(f, r->message);
    fputs(",\"region_type\":", f);
    cdsr_json_string(f, r->region_type);
    fputs(",\"polygon\":[", f);
    for (int i = 0; i < r->npoints; i++)
        fprintf(f, "%s[%.6f,%.6f]", i ? "," : "", r->xs[i], r->ys[i]);
    fprintf(f, "],\"area\":%.6f,\"base_room\":", area);
    cdsr_json_string(f, r->base_room);
    fprintf(f, ",\"mapping_rank\":%d,\"score\":%.6g,\"ncorrespondences\":%d,\"ninferences\":%d,\"elapsed_us\":%lld",
            r->mapping_rank, r->score, r->ncorrespondences, r->ninferences, (long long)r->elapsed_us);
    fputs(",\"types\":[", f);
    for (int i = 0; i < r->ntypes; i++) {
        if (i)
            fputc(',', f);
        cdsr_json_string(f, r->types[i]);
    }
    fputs("]}", f);
}

void cdsr_json_timeout(FILE *f, int64_t query_id, const char *region_type, const char *message)
{
    fprintf(f, "{\"query_id\":%lld,\"status\":null,\"status_name\":\"timeout\",\"message\":", (long long)query_id);
    cdsr_json_string(f, message);
    fputs(",\"region_type\":", f);
    cdsr_json_string(f, region_type);
    fputs("}", f);
}

void cdsr_json_log_line(FILE *f, int64_t utime, const cdsr_json_query_t *q, const char *outcome, int64_t roundtrip_us,
                        const cdsr_region_result_t *r, double area)
{
    fprintf(f, "{\"utime\":%lld,\"query\":{\"query_id\":%lld,\"request\":", (long long)utime, (long long)q->query_id);
    cdsr_json_string(f, q->request);
    fputs(",\"region_type\":", f);
    cdsr_json_string(f, q->region_type);
    fputs(",\"base_room\":", f);
    cdsr_json_string(f, q->base_room);
    fputs(",\"target_case\":", f);
    if (q->target_case)
        cdsr_json_string(f, q->target_case);
    else
        fputs("null", f);
    if (q->room_name) {
        fputs(",\"room_name\":", f);
        cdsr_json_string(f, q->room_name);
    }
    fputs("},\"outcome\":", f);
    cdsr_json_string(f, outcome);
    fprintf(f, ",\"roundtrip_us\":%lld,\"result\":", (long long)roundtrip_us);
    if (r)
        cdsr_json_result(f, r, area);
    else
        fputs("null", f);
    fputs("}\n", f);
}
