/* Dataset reader and trajectory error; see scans_file.h. */
#include "scans_file.h"

#include "file.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Datasets are text logs of at most this size (the largest shipped is
 * about 16 MB). */
#define SCANS_FILE_MAX_BYTES ((size_t)1 << 30)

static char *slurp(const char *path, char *err, size_t errlen)
{
    char *buf = NULL;
    size_t len = 0;
    cdsr_file_read(path, SCANS_FILE_MAX_BYTES, &buf, &len, err, errlen);
    return buf;
}

int cdsr_slam_scans_read(const char *path, cdsr_slam_scans_t *out, char *err, size_t errlen)
{
    memset(out, 0, sizeof *out);
    char *buf = slurp(path, err, errlen);
    if (!buf)
        return -1;
    size_t cap = 1024, rcap = 1 << 18, rn = 0;
    out->scans = malloc(cap * sizeof *out->scans);
    out->ranges = malloc(rcap * sizeof *out->ranges);
    size_t *roff = malloc(cap * sizeof *roff);
    int lineno = 0, rc = -1;
    char *save = NULL;
    if (!out->scans || !out->ranges || !roff) {
        snprintf(err, errlen, "%s: out of memory", path);
        goto done;
    }
    for (char *line = strtok_r(buf, "\n", &save); line; line = strtok_r(NULL, "\n", &save)) {
        lineno++;
        if (line[0] == '#') {
            double x, y;
            if (sscanf(line, "#SENSOR_POSE %lf %lf", &x, &y) == 2)
                out->sensor = (cdsr_pose2_t){x, y, 0.0};
            continue;
        }
        char *p = line, *end;
        while (*p == ' ' || *p == '\t' || *p == '\r')
            p++;
        if (!*p)
            continue;
        if ((size_t)out->n >= cap) {
            if (cap >= CDSR_SLAM_FILE_MAX_SCANS) {
                snprintf(err, errlen, "%s:%d: more than %d scans", path, lineno, CDSR_SLAM_FILE_MAX_SCANS);
                goto done;
            }
            cap *= 2;
            void *a = realloc(out->scans, cap * sizeof *out->scans), *b = realloc(roff, cap * sizeof *roff);
            if (a)
                out->scans = a;
            if (b)
                roff = b;
            if (!a || !b) {
                snprintf(err, errlen, "%s: out of memory", path);
                goto done;
            }
        }
        cdsr_slam_file_scan_t *s = &out->scans[out->n];
        double v[7];
        s->utime = strtoll(p, &end, 10);
        if (end == p)
            goto bad;
        p = end;
        for (int k = 0; k < 7; k++) {
            v[k] = strtod(p, &end);
            if (end == p)
                goto bad;
            p = end;
        }
        int nr = (int)v[3];
        if (v[3] != nr || nr < 1 || nr > CDSR_SLAM_MAX_BEAMS) {
            snprintf(err, errlen, "%s:%d: n = %g outside 1..%d", path, lineno, v[3], CDSR_SLAM_MAX_BEAMS);
            goto done;
        }
        if (rn + (size_t)nr > rcap) {
            while (rn + (size_t)nr > rcap)
                rcap *= 2;
            float *nrg = realloc(out->ranges, rcap * sizeof *nrg);
            if (!nrg) {
                snprintf(err, errlen, "%s: out of memory", path);
                goto done;
            }
            out->ranges = nrg;
        }
        for (int k = 0; k < nr; k++) {
            double r = strtod(p, &end);
            if (end == p) {
                snprintf(err, errlen, "%s:%d: %d ranges declared, %d given", path, lineno, nr, k);
                goto done;
            }
            p = end;
            out->ranges[rn + k] = (float)r;
        }
        s->odom = (cdsr_pose2_t){v[0], v[1], v[2]};
        s->scan = (cdsr_slam_scan_t){s->utime, nr, NULL, v[4], v[5], v[6]};
        roff[out->n] = rn;
        rn += nr;
        out->n++;
        continue;
    bad:
        snprintf(err, errlen, "%s:%d: expected utime odom_x odom_y odom_theta n angle_min angle_step max_range",
                 path, lineno);
        goto done;
    }
    if (out->n == 0) {
        /* Nothing to replay: an error, not an empty map and picture. */
        snprintf(err, errlen, "%s: no scans (an empty or comments-only file)", path);
        goto done;
    }
    for (int i = 0; i < out->n; i++)
        out->scans[i].scan.ranges = out->ranges + roff[i];
    rc = 0;
done:
    free(roff);
    free(buf);
    if (rc < 0)
        cdsr_slam_scans_free(out);
    return rc;
}

void cdsr_slam_scans_free(cdsr_slam_scans_t *s)
{
    free(s->scans);
    free(s->ranges);
    memset(s, 0, sizeof *s);
}

void cdsr_slam_scans_write_header(FILE *f, cdsr_pose2_t sensor)
{
    fprintf(f, "# FORMAT: utime_us odom_x odom_y odom_theta n angle_min angle_step max_range r_1 ... r_n (0: no return)\n");
    fprintf(f, "#SENSOR_POSE %.6f %.6f 0 0 0 0\n", sensor.x, sensor.y);
}

void cdsr_slam_scans_write_scan(FILE *f, int64_t utime, cdsr_pose2_t odom, const cdsr_slam_scan_t *scan)
{
    fprintf(f, "%lld %.6f %.6f %.6f %d %.9f %.9f %.3f", (long long)utime, odom.x, odom.y, odom.theta, scan->nranges,
            scan->angle_min, scan->angle_step, scan->range_max);
    for (int k = 0; k < scan->nranges; k++)
        fprintf(f, " %.3f", isfinite(scan->ranges[k]) ? scan->ranges[k] : 0.0f);
    fputc('\n', f);
}

int cdsr_slam_scans_write(const char *path, const cdsr_slam_scans_t *s, const char *header, char *err,
                          size_t errlen)
{
    FILE *f = fopen(path, "w");
    if (!f) {
        snprintf(err, errlen, "%s: %s", path, strerror(errno));
        return -1;
    }
    if (header)
        fputs(header, f);
    cdsr_slam_scans_write_header(f, s->sensor);
    for (int i = 0; i < s->n; i++)
        cdsr_slam_scans_write_scan(f, s->scans[i].utime, s->scans[i].odom, &s->scans[i].scan);
    if (ferror(f) | (fclose(f) != 0)) {
        snprintf(err, errlen, "%s: write failed", path);
        return -1;
    }
    return 0;
}

int cdsr_slam_traj_read(const char *path, cdsr_slam_traj_t *out, char *err, size_t errlen)
{
    memset(out, 0, sizeof *out);
    char *buf = slurp(path, err, errlen);
    if (!buf)
        return -1;
    int cap = 0, lineno = 0;
    char *save = NULL;
    for (char *line = strtok_r(buf, "\n", &save); line; line = strtok_r(NULL, "\n", &save)) {
        lineno++;
        if (line[0] == '#' || strspn(line, " \t\r") == strlen(line))
            continue;
        if (out->n >= cap) {
            cap = cap ? 2 * cap : 1024;
            void *a = realloc(out->utime, (size_t)cap * sizeof *out->utime);
            if (a)
                out->utime = a;
            void *b = realloc(out->pose, (size_t)cap * sizeof *out->pose);
            if (b)
                out->pose = b;
            if (!a || !b || cap > CDSR_SLAM_FILE_MAX_SCANS) {
                snprintf(err, errlen, "%s:%d: out of memory or more than %d poses", path, lineno,
                         CDSR_SLAM_FILE_MAX_SCANS);
                goto fail;
            }
        }
        long long t;
        cdsr_pose2_t *q = &out->pose[out->n];
        if (sscanf(line, "%lld %lf %lf %lf", &t, &q->x, &q->y, &q->theta) != 4) {
            snprintf(err, errlen, "%s:%d: expected utime x y theta", path, lineno);
            goto fail;
        }
        out->utime[out->n++] = t;
    }
    free(buf);
    return 0;
fail:
    free(buf);
    cdsr_slam_traj_free(out);
    return -1;
}

void cdsr_slam_traj_free(cdsr_slam_traj_t *t)
{
    free(t->utime);
    free(t->pose);
    memset(t, 0, sizeof *t);
}

int cdsr_slam_align(const cdsr_pose2_t *est, const cdsr_pose2_t *gt, int n, cdsr_pose2_t *T)
{
    if (n < 1)
        return -1;
    /* Closed-form 2D rigid fit of the positions (Horn/Umeyama, no scale). */
    double ex = 0, ey = 0, gx = 0, gy = 0;
    for (int i = 0; i < n; i++) {
        ex += est[i].x;
        ey += est[i].y;
        gx += gt[i].x;
        gy += gt[i].y;
    }
    ex /= n;
    ey /= n;
    gx /= n;
    gy /= n;
    double sc = 0, ss = 0;
    for (int i = 0; i < n; i++) {
        double ax = est[i].x - ex, ay = est[i].y - ey, bx = gt[i].x - gx, by = gt[i].y - gy;
        sc += ax * bx + ay * by;
        ss += ax * by - ay * bx;
    }
    double th = atan2(ss, sc), c = cos(th), s = sin(th);
    /* gt = R est + t, t = g - R e. */
    *T = (cdsr_pose2_t){gx - (c * ex - s * ey), gy - (s * ex + c * ey), th};
    return 0;
}

int cdsr_slam_ate(const cdsr_pose2_t *est, const cdsr_pose2_t *gt, int n, double *rmse_m, double *rmse_rad)
{
    cdsr_pose2_t T;
    if (cdsr_slam_align(est, gt, n, &T) < 0)
        return -1;
    double e2 = 0, a2 = 0;
    for (int i = 0; i < n; i++) {
        cdsr_vec2_t p = cdsr_pose2_to_world(T, (cdsr_vec2_t){est[i].x, est[i].y});
        e2 += (p.x - gt[i].x) * (p.x - gt[i].x) + (p.y - gt[i].y) * (p.y - gt[i].y);
        double da = cdsr_angle_wrap(est[i].theta + T.theta - gt[i].theta);
        a2 += da * da;
    }
    *rmse_m = sqrt(e2 / n);
    *rmse_rad = sqrt(a2 / n);
    return 0;
}
