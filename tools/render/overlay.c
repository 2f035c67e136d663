#include "overlay.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define LINE_MAX_CHARS 65536
#define MAX_WORDS 1024
#define COORD_MAX 1000.0

typedef struct {
    const char *path;
    int line;
    char *err;
    int n;
    char *word[MAX_WORDS];
    int col[MAX_WORDS];
    int end_col;
} reader_t;

__attribute__((format(printf, 3, 4))) static int fail(reader_t *r, int col, const char *fmt, ...)
{
    int k = snprintf(r->err, CDSR_OVERLAY_ERROR_MAX, "%s:%d:%d: ", r->path, r->line, col);
    va_list ap;
    va_start(ap, fmt);
    if (k >= 0 && k < CDSR_OVERLAY_ERROR_MAX)
        vsnprintf(r->err + k, CDSR_OVERLAY_ERROR_MAX - k, fmt, ap);
    va_end(ap);
    return -1;
}

static int split(reader_t *r, char *line)
{
    char *hash = strchr(line, '#');
    if (hash)
        *hash = '\0';
    r->n = 0;
    r->end_col = 1;
    char *p = line;
    for (;;) {
        while (*p && isspace((unsigned char)*p))
            p++;
        if (!*p)
            break;
        if (r->n >= MAX_WORDS)
            return fail(r, (int)(p - line) + 1, "too many values on one line (at most %d)", MAX_WORDS);
        r->word[r->n] = p;
        r->col[r->n] = (int)(p - line) + 1;
        while (*p && !isspace((unsigned char)*p))
            p++;
        r->end_col = (int)(p - line) + 1;
        r->n++;
        if (*p)
            *p++ = '\0';
    }
    return 0;
}

static int number(reader_t *r, int i, const char *what, double *out)
{
    if (i >= r->n)
        return fail(r, r->end_col, "expected a number for %s, got the end of the line", what);
    char *end;
    errno = 0;
    double v = strtod(r->word[i], &end);
    if (end == r->word[i] || *end)
        return fail(r, r->col[i], "expected a number for %s, got '%.40s'", what, r->word[i]);
    if (!isfinite(v))
        return fail(r, r->col[i], "expected a finite number for %s, got '%.40s'", what, r->word[i]);
    if (fabs(v) > COORD_MAX)
        return fail(r, r->col[i], "value out of range: %s is %g, expected it in [-%g, %g]", what, v, COORD_MAX,
                    COORD_MAX);
    *out = v;
    return 0;
}

static int label(reader_t *r, int i, const char *what, char *out)
{
    if (i >= r->n)
        return fail(r, r->end_col, "expected %s, got the end of the line", what);
    if (strlen(r->word[i]) >= CDSR_OVERLAY_LABEL_MAX)
        return fail(r, r->col[i], "%s is longer than %d characters", what, CDSR_OVERLAY_LABEL_MAX - 1);
    strcpy(out, r->word[i]);
    return 0;
}

static int polygon(reader_t *r, int first, int max, cdsr_polygon_t *out)
{
    int count = r->n - first;
    if (count % 2)
        return fail(r, r->end_col, "expected X Y pairs, got an odd number of values (%d)", count);
    if (count / 2 < 3)
        return fail(r, first < r->n ? r->col[first] : r->end_col, "a polygon has %d vertices, expected at least 3",
                    count / 2);
    if (count / 2 > max)
        return fail(r, r->col[first], "a polygon has %d vertices, expected at most %d", count / 2, max);
    out->n = 0;
    for (int i = first; i < r->n; i += 2) {
        cdsr_vec2_t v;
        if (number(r, i, "X", &v.x) || number(r, i + 1, "Y", &v.y))
            return -1;
        out->v[out->n++] = v;
    }
    return 0;
}

/* Calls fn on each non-empty line of path. */
static int each_line(const char *path, char *err, int (*fn)(reader_t *, void *), void *arg)
{
    FILE *f = fopen(path, "r");
    if (!f) {
        snprintf(err, CDSR_OVERLAY_ERROR_MAX, "%s: cannot open: %s", path, strerror(errno));
        return -1;
    }
    char *buf = malloc(LINE_MAX_CHARS + 2);
    reader_t *r = malloc(sizeof *r);
    int rc = buf && r ? 0 : -1;
    if (rc)
        snprintf(err, CDSR_OVERLAY_ERROR_MAX, "%s: out of memory", path);
    else {
        r->path = path;
        r->err = err;
        r->line = 0;
    }
    while (rc == 0 && fgets(buf, LINE_MAX_CHARS + 2, f)) {
        r->line++;
        size_t len = strlen(buf);
        if (len > LINE_MAX_CHARS) {
            rc = fail(r, LINE_MAX_CHARS + 1, "line is longer than %d characters", LINE_MAX_CHARS);
            break;
        }
        if (split(r, buf) != 0)
            rc = -1;
        else if (r->n > 0)
            rc = fn(r, arg);
    }
    free(buf);
    free(r);
    fclose(f);
    return rc;
}

static int region_line(reader_t *r, void *arg)
{
    cdsr_overlay_regions_t *out = arg;
    if (strcmp(r->word[0], "region") != 0)
        return fail(r, r->col[0], "unknown statement '%.40s': expected 'region LABEL X1 Y1 X2 Y2 ...'", r->word[0]);
    if (out->n >= CDSR_OVERLAY_MAX_REGIONS)
        return fail(r, r->col[0], "too many regions (at most %d)", CDSR_OVERLAY_MAX_REGIONS);
    cdsr_overlay_region_t *g = &out->regions[out->n];
    if (label(r, 1, "a LABEL", g->label) || polygon(r, 2, CDSR_POLYGON_MAX, &g->polygon))
        return -1;
    out->n++;
    return 0;
}

int cdsr_overlay_read_regions(const char *path, cdsr_overlay_regions_t *out, char *err)
{
    out->n = 0;
    return each_line(path, err, region_line, out);
}

static int map_line(reader_t *r, void *arg)
{
    cdsr_map_t *map = arg;
    if (strcmp(r->word[0], "segment") == 0) {
        cdsr_segment_t s;
        if (number(r, 1, "X0", &s.a.x) || number(r, 2, "Y0", &s.a.y) || number(r, 3, "X1", &s.b.x) ||
            number(r, 4, "Y1", &s.b.y))
            return -1;
        if (r->n > 5)
            return fail(r, r->col[5], "unexpected '%.40s': expected 'segment X0 Y0 X1 Y1'", r->word[5]);
        if (map->nsegments >= CDSR_MAP_MAX_SEGMENTS)
            return fail(r, r->col[0], "too many segments (at most %d)", CDSR_MAP_MAX_SEGMENTS);
        map->segments[map->nsegments++] = s;
        return 0;
    }
    if (strcmp(r->word[0], "object") == 0) {
        if (map->nobjects >= CDSR_MAP_MAX_OBJECTS)
            return fail(r, r->col[0], "too many objects (at most %d)", CDSR_MAP_MAX_OBJECTS);
        cdsr_map_object_t *o = &map->objects[map->nobjects];
        memset(o, 0, sizeof *o);
        double deg;
        if (label(r, 1, "an object ID", o->id) || label(r, 2, "a TYPE", o->type) ||
            number(r, 3, "X", &o->pose.x) || number(r, 4, "Y", &o->pose.y) || number(r, 5, "HEADING", &deg) ||
            polygon(r, 6, CDSR_MAP_FOOTPRINT_MAX, &o->footprint))
            return -1;
        o->pose.theta = deg * M_PI / 180.0;
        o->observations = 1;
        map->nobjects++;
        return 0;
    }
    return fail(r, r->col[0],
                "unknown statement '%.40s': expected 'segment X0 Y0 X1 Y1' or 'object ID TYPE X Y HEADING X1 Y1 ...'",
                r->word[0]);
}

int cdsr_overlay_read_map(const char *path, cdsr_map_t *map, char *err)
{
    map->nsegments = 0;
    map->nobjects = 0;
    return each_line(path, err, map_line, map);
}
