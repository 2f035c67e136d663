#include "checkpoint.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <zlib.h>

#include "file.h"

/* Record: magic, kind, payload bytes, CRC-32 of the payload; then the
 * payload. The first record (kind LAYOUT) names the struct sizes, so a
 * journal of another build is refused rather than misread. */
enum { MAGIC = 0x31504b43u /* "CKP1" */, KIND_LAYOUT = 0, KIND_SCAN = 1, KIND_DETECTIONS = 2 };
enum { HEAD = 16 };
#define JOURNAL_MAX_BYTES ((size_t)1 << 30) /* a journal longer than 1 GiB is refused */

typedef struct {
    int64_t utime;
    int32_t nranges, pad;
    double angle_min, angle_step, range_max, odom[3];
} scan_head_t;

struct cdsr_slam_checkpoint {
    int fd;
    char path[1024];
    int failed;
};

static uint32_t get32(const unsigned char *p)
{
    uint32_t v;
    memcpy(&v, p, 4);
    return v;
}

static int append(cdsr_slam_checkpoint_t *c, uint32_t kind, const void *a, size_t na, const void *b, size_t nb,
                  char *err, size_t errlen)
{
    if (c->failed) {
        snprintf(err, errlen, "%s: the journal stopped after an earlier write error", c->path);
        return -1;
    }
    size_t n = HEAD + na + nb;
    unsigned char *buf = malloc(n);
    if (!buf) {
        snprintf(err, errlen, "%s: out of memory", c->path);
        return -1;
    }
    memcpy(buf + HEAD, a, na);
    if (nb)
        memcpy(buf + HEAD + na, b, nb);
    uint32_t h[4] = {MAGIC, kind, (uint32_t)(na + nb), (uint32_t)crc32(0L, buf + HEAD, (uInt)(na + nb))};
    memcpy(buf, h, HEAD);
    /* One write() per record: what a kill leaves is a prefix of whole
     * records, at worst with a torn last one that the CRC finds. */
    ssize_t w = write(c->fd, buf, n);
    free(buf);
    if (w != (ssize_t)n) {
        snprintf(err, errlen, "%s: write: %s", c->path, w < 0 ? strerror(errno) : "short write");
        c->failed = 1;
        return -1;
    }
    return 0;
}

static int layout(uint32_t out[4])
{
    out[0] = 1; /* format version */
    out[1] = (uint32_t)sizeof(scan_head_t);
    out[2] = (uint32_t)sizeof(cdsr_slam_detection_t);
    out[3] = CDSR_SLAM_MAX_DETECTIONS;
    return 0;
}

/* Replays the records of text[0..len) into slam; *valid is the length of
 * the whole records. Returns 0, or -1 with err for a journal that is not
 * ours or is damaged before its last record. */
typedef struct {
    cdsr_slam_checkpoint_progress_fn fn;
    void *user;
} progress_t;

static int replay(const unsigned char *text, size_t len, cdsr_slam_t *slam, cdsr_slam_checkpoint_stats_t *st,
                  progress_t progress, size_t *valid, const char *path, char *err, size_t errlen)
{
    size_t at = 0;
    uint32_t want[4];
    layout(want);
    float *ranges = malloc(sizeof *ranges * CDSR_SLAM_MAX_BEAMS);
    cdsr_slam_detection_t *dets = malloc(sizeof *dets * CDSR_SLAM_MAX_DETECTIONS);
    int rc = ranges && dets ? 0 : -1;
    if (rc)
        snprintf(err, errlen, "%s: out of memory", path);
    for (int k = 0; rc == 0 && at < len; k++) {
        if (len - at < HEAD)
            break; /* torn header */
        const unsigned char *h = text + at;
        uint32_t kind = get32(h + 4), n = get32(h + 8);
        if (get32(h) != MAGIC) {
            snprintf(err, errlen, "%s: byte %zu: not a checkpoint record", path, at);
            rc = -1;
            break;
        }
        if (n > len - at - HEAD)
            break; /* torn payload */
        const unsigned char *p = h + HEAD;
        if ((uint32_t)crc32(0L, p, n) != get32(h + 12)) {
            if (at + HEAD + n == len)
                break; /* the torn last record */
            snprintf(err, errlen, "%s: byte %zu: record %d fails its CRC", path, at, k);
            rc = -1;
            break;
        }
        char why[256];
        if (k == 0) {
            if (kind != KIND_LAYOUT || n != sizeof want || memcmp(p, want, sizeof want) != 0) {
                snprintf(err, errlen, "%s: written by another build (record layout differs); remove it", path);
                rc = -1;
            }
        } else if (kind == KIND_SCAN && n >= sizeof(scan_head_t)) {
            scan_head_t sh;
            memcpy(&sh, p, sizeof sh);
            if (sh.nranges < 1 || sh.nranges > CDSR_SLAM_MAX_BEAMS ||
                n != sizeof sh + (size_t)sh.nranges * sizeof(float)) {
                snprintf(err, errlen, "%s: byte %zu: a scan record of %d ranges in %u bytes", path, at, sh.nranges,
                         n);
                rc = -1;
                break;
            }
            memcpy(ranges, p + sizeof sh, (size_t)sh.nranges * sizeof(float));
            cdsr_slam_scan_t scan = {sh.utime, sh.nranges, ranges, sh.angle_min, sh.angle_step, sh.range_max};
            (void)cdsr_slam_process(slam, &scan, (cdsr_pose2_t){sh.odom[0], sh.odom[1], sh.odom[2]}, why,
                                    sizeof why);
            st->scans++;
            st->last_utime = sh.utime;
        } else if (kind == KIND_DETECTIONS && n >= sizeof(int32_t)) {
            int32_t nd;
            memcpy(&nd, p, sizeof nd);
            if (nd < 0 || nd > CDSR_SLAM_MAX_DETECTIONS || n != sizeof nd + (size_t)nd * sizeof *dets) {
                snprintf(err, errlen, "%s: byte %zu: a detections record of %d in %u bytes", path, at, nd, n);
                rc = -1;
                break;
            }
            memcpy(dets, p + sizeof nd, (size_t)nd * sizeof *dets);
            (void)cdsr_slam_detections(slam, dets, nd, why, sizeof why);
            st->detection_frames++;
        } else {
            snprintf(err, errlen, "%s: byte %zu: record %d of unknown kind %u", path, at, k, kind);
            rc = -1;
        }
        at += HEAD + n;
        if (rc == 0 && progress.fn && progress.fn(progress.user, st) != 0) {
            snprintf(err, errlen, "%s: the replay was stopped at byte %zu", path, at);
            rc = -1;
        }
    }
    free(ranges);
    free(dets);
    *valid = at;
    return rc;
}

cdsr_slam_checkpoint_t *cdsr_slam_checkpoint_open(const char *path, cdsr_slam_t *slam,
                                                  cdsr_slam_checkpoint_stats_t *stats,
                                                  cdsr_slam_checkpoint_progress_fn progress, void *user, char *err,
                                                  size_t errlen)
{
    cdsr_slam_checkpoint_stats_t local;
    cdsr_slam_checkpoint_stats_t *st = stats ? stats : &local;
    memset(st, 0, sizeof *st);
    cdsr_slam_checkpoint_t *c = calloc(1, sizeof *c);
    if (!c) {
        snprintf(err, errlen, "%s: out of memory", path);
        return NULL;
    }
    snprintf(c->path, sizeof c->path, "%s", path);
    char *text = NULL;
    size_t len = 0, valid = 0;
    char ferr[1100];
    if (access(path, F_OK) == 0 && cdsr_file_read(path, JOURNAL_MAX_BYTES, &text, &len, ferr, sizeof ferr) != 0) {
        snprintf(err, errlen, "%s", ferr);
        free(c);
        return NULL;
    }
    if (text && replay((const unsigned char *)text, len, slam, st, (progress_t){progress, user}, &valid, path, err,
                       errlen) != 0) {
        free(text);
        free(c);
        return NULL;
    }
    free(text);
    st->torn_bytes = (int64_t)(len - valid);
    c->fd = open(path, O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    if (c->fd < 0 || (len != valid && ftruncate(c->fd, (off_t)valid) != 0)) {
        snprintf(err, errlen, "%s: %s", path, strerror(errno));
        if (c->fd >= 0)
            close(c->fd);
        free(c);
        return NULL;
    }
    if (valid == 0) {
        uint32_t l[4];
        layout(l);
        if (append(c, KIND_LAYOUT, l, sizeof l, NULL, 0, err, errlen) != 0) {
            cdsr_slam_checkpoint_close(c);
            return NULL;
        }
    }
    return c;
}

int cdsr_slam_checkpoint_scan(cdsr_slam_checkpoint_t *c, const cdsr_slam_scan_t *scan, cdsr_pose2_t odom,
                              char *err, size_t errlen)
{
    if (scan->nranges < 1 || scan->nranges > CDSR_SLAM_MAX_BEAMS) {
        snprintf(err, errlen, "%s: a scan of %d ranges is not journalled", c->path, scan->nranges);
        return -1;
    }
    scan_head_t h = {.utime = scan->utime,
                     .nranges = scan->nranges,
                     .angle_min = scan->angle_min,
                     .angle_step = scan->angle_step,
                     .range_max = scan->range_max,
                     .odom = {odom.x, odom.y, odom.theta}};
    return append(c, KIND_SCAN, &h, sizeof h, scan->ranges, (size_t)scan->nranges * sizeof(float), err, errlen);
}

int cdsr_slam_checkpoint_detections(cdsr_slam_checkpoint_t *c, const cdsr_slam_detection_t *d, int n,
                                    char *err, size_t errlen)
{
    if (n < 0 || n > CDSR_SLAM_MAX_DETECTIONS) {
        snprintf(err, errlen, "%s: a frame of %d detections is not journalled", c->path, n);
        return -1;
    }
    size_t bytes = sizeof(int32_t) + (size_t)n * sizeof *d;
    unsigned char *buf = malloc(bytes);
    if (!buf) {
        snprintf(err, errlen, "%s: out of memory", c->path);
        return -1;
    }
    int32_t n32 = n;
    memcpy(buf, &n32, sizeof n32);
    if (n)
        memcpy(buf + sizeof n32, d, (size_t)n * sizeof *d);
    int rc = append(c, KIND_DETECTIONS, buf, bytes, NULL, 0, err, errlen);
    free(buf);
    return rc;
}

void cdsr_slam_checkpoint_close(cdsr_slam_checkpoint_t *c)
{
    if (!c)
        return;
    if (c->fd >= 0)
        close(c->fd);
    free(c);
}
