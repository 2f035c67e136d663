#include "render.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "canvas.h"

#define MARGIN 40
#define TOP 64
#define BOTTOM 78
#define MAX_ITEMS (CDSR_WORLD_MAX_REGIONS + CDSR_WORLD_MAX_ANNOTATIONS + CDSR_OVERLAY_MAX_REGIONS)
#define FILL_ALPHA 0.28

static const cdsr_rgb_t BLACK = {0, 0, 0}, WHITE = {255, 255, 255}, FLOOR = {246, 244, 238},
                        SEEN_FILL = {205, 205, 205}, OBJ_LINE = {60, 60, 60}, UNSEEN_LINE = {110, 110, 110},
                        LABEL = {35, 35, 35}, TOUR = {90, 90, 90}, MAP = {200, 0, 160};

/* Distinct colours, the first three as in the paper's Figure 4 (red: the
 * encoded region, blue: a person's, green: transferred). */
static const cdsr_rgb_t PALETTE[] = {
    {214, 39, 40},  {31, 119, 180}, {44, 160, 44},  {255, 127, 14}, {148, 103, 189}, {140, 86, 75},
    {227, 119, 194}, {23, 190, 207}, {188, 189, 34}, {0, 0, 128},    {127, 127, 127}, {0, 128, 128},
};
#define NPALETTE ((int)(sizeof PALETTE / sizeof PALETTE[0]))

typedef enum { ITEM_TAUGHT, ITEM_ANNOTATION, ITEM_FILE } item_kind_t;

typedef struct {
    item_kind_t kind;
    char label[160];
    cdsr_polygon_t poly;
    cdsr_rgb_t colour;
} item_t;

typedef struct {
    cdsr_canvas_t *c;
    double minx, maxy, s;
    int ox, oy; /* pixel origin of (minx, maxy) */
} view_t;

static void px(const view_t *v, cdsr_vec2_t p, double *x, double *y)
{
    *x = v->ox + (p.x - v->minx) * v->s;
    *y = v->oy + (v->maxy - p.y) * v->s;
}

/* A polygon's pixel coordinates, into xy (2 * CDSR_POLYGON_MAX). */
static int poly_px(const view_t *v, const cdsr_polygon_t *p, double *xy)
{
    for (int i = 0; i < p->n; i++)
        px(v, p->v[i], &xy[2 * i], &xy[2 * i + 1]);
    return p->n;
}

static void dashed(cdsr_canvas_t *c, double x0, double y0, double x1, double y1, cdsr_rgb_t col, int thick,
                   double on, double off)
{
    double len = hypot(x1 - x0, y1 - y0);
    if (len < 1e-9)
        return;
    double ux = (x1 - x0) / len, uy = (y1 - y0) / len;
    for (double t = 0; t < len; t += on + off) {
        double e = fmin(t + on, len);
        cdsr_canvas_line(c, x0 + ux * t, y0 + uy * t, x0 + ux * e, y0 + uy * e, col, thick);
    }
}

static void dashed_poly(const view_t *v, const cdsr_polygon_t *p, cdsr_rgb_t col, int thick)
{
    for (int i = 0; i < p->n; i++) {
        double x0, y0, x1, y1;
        px(v, p->v[i], &x0, &y0);
        px(v, p->v[(i + 1) % p->n], &x1, &y1);
        dashed(v->c, x0, y0, x1, y1, col, thick, 9, 6);
    }
}

static void extend(double *b, cdsr_vec2_t p)
{
    b[0] = fmin(b[0], p.x);
    b[1] = fmin(b[1], p.y);
    b[2] = fmax(b[2], p.x);
    b[3] = fmax(b[3], p.y);
}

static bool wanted(const cdsr_render_options_t *o, const char *type)
{
    return !o->only_type || strcmp(o->only_type, type) == 0;
}

static int collect_items(const cdsr_world_t *w, const cdsr_render_options_t *o, item_t *items, char *err)
{
    int n = 0, colour = 0;
    if (o->taught)
        for (int i = 0; i < w->nregions; i++) {
            const cdsr_world_region_t *r = &w->regions[i];
            if (!wanted(o, r->type))
                continue;
            item_t *it = &items[n];
            if (cdsr_world_region_polygon(w, r, &it->poly) != 0) {
                snprintf(err, CDSR_RENDER_ERROR_MAX, "%s: region %s (%s): its anchor points give no polygon",
                         w->path, r->name, r->type);
                return -1;
            }
            it->kind = ITEM_TAUGHT;
            snprintf(it->label, sizeof it->label, "%s (encoded, %s)", r->type, r->name);
            it->colour = PALETTE[colour++ % NPALETTE];
            n++;
        }
    if (o->annotations)
        for (int i = 0; i < w->nannotations; i++) {
            const cdsr_world_annotation_t *a = &w->annotations[i];
            if (!wanted(o, a->region_type))
                continue;
            item_t *it = &items[n++];
            it->kind = ITEM_ANNOTATION;
            it->poly = a->polygon;
            snprintf(it->label, sizeof it->label, "%s (drawn by %s)", a->region_type, a->annotator);
            it->colour = PALETTE[colour++ % NPALETTE];
        }
    if (o->regions)
        for (int i = 0; i < o->regions->n; i++) {
            item_t *it = &items[n++];
            it->kind = ITEM_FILE;
            it->poly = o->regions->regions[i].polygon;
            snprintf(it->label, sizeof it->label, "%s", o->regions->regions[i].label);
            it->colour = PALETTE[colour++ % NPALETTE];
        }
    return n;
}

static void draw_object(const view_t *v, const cdsr_polygon_t *fp, cdsr_pose2_t pose, bool seen)
{
    double xy[2 * CDSR_POLYGON_MAX];
    int n = poly_px(v, fp, xy);
    if (seen)
        cdsr_canvas_fill(v->c, xy, n, SEEN_FILL, 1.0);
    cdsr_canvas_polyline(v->c, xy, n, 1, seen ? OBJ_LINE : UNSEEN_LINE, seen ? 2 : 1);
    /* A tick from the centre to the front edge shows which way it faces. */
    double c = cos(pose.theta), s = sin(pose.theta), reach = 0.0;
    for (int i = 0; i < fp->n; i++)
        reach = fmax(reach, (fp->v[i].x - pose.x) * c + (fp->v[i].y - pose.y) * s);
    double x0, y0, x1, y1;
    px(v, (cdsr_vec2_t){pose.x, pose.y}, &x0, &y0);
    px(v, (cdsr_vec2_t){pose.x + c * reach, pose.y + s * reach}, &x1, &y1);
    cdsr_canvas_line(v->c, x0 + 0.55 * (x1 - x0), y0 + 0.55 * (y1 - y0), x1, y1, OBJ_LINE, 1);
}

/* An object's id at its centre, shrunk (down to a legible minimum) to fit
 * the footprint's width, so rows of chairs stay readable. */
static void label_object(const view_t *v, const cdsr_polygon_t *fp, const char *text, double size)
{
    double lo = INFINITY, hi = -INFINITY;
    for (int i = 0; i < fp->n; i++) {
        lo = fmin(lo, fp->v[i].x);
        hi = fmax(hi, fp->v[i].x);
    }
    double room = (hi - lo) * v->s * 0.95;
    int tw, th;
    cdsr_canvas_text_size(text, size, 0, &tw, &th);
    if (tw > room && tw > 0)
        size = fmax(size * room / tw, 0.26);
    cdsr_vec2_t p = cdsr_polygon_centroid(fp);
    cdsr_canvas_text_size(text, size, 0, &tw, &th);
    double x, y;
    px(v, p, &x, &y);
    cdsr_canvas_text(v->c, x - tw / 2.0, y + th / 2.0, text, size, LABEL, 0);
}

static void draw_tour(const view_t *v, const cdsr_world_t *w)
{
    if (w->nwaypoints == 0)
        return;
    double x, y, px0, py0;
    px(v, (cdsr_vec2_t){w->tour_start.x, w->tour_start.y}, &x, &y);
    px0 = x;
    py0 = y;
    for (int i = 0; i < w->nwaypoints; i++) {
        double x1, y1;
        px(v, w->waypoints[i], &x1, &y1);
        dashed(v->c, px0, py0, x1, y1, TOUR, 1, 4, 4);
        cdsr_canvas_circle(v->c, x1, y1, 2.5, TOUR, 1);
        px0 = x1;
        py0 = y1;
    }
    double r = 7;
    cdsr_canvas_circle(v->c, x, y, r, TOUR, 0);
    cdsr_canvas_line(v->c, x, y, x + 1.8 * r * cos(w->tour_start.theta), y - 1.8 * r * sin(w->tour_start.theta),
                     TOUR, 2);
}

static void draw_scale_bar(const view_t *v, double x, double y)
{
    static const double nice[] = {0.5, 1, 2, 5, 10, 20};
    double len = nice[0];
    for (size_t i = 0; i < sizeof nice / sizeof nice[0]; i++) {
        len = nice[i];
        if (len * v->s >= 90)
            break;
    }
    double w = len * v->s;
    /* Alternating black and white halves, like a surveyor's bar. */
    cdsr_canvas_rect(v->c, x, y, x + w / 2, y + 8, BLACK, 1);
    cdsr_canvas_rect(v->c, x + w / 2, y, x + w, y + 8, WHITE, 1);
    cdsr_canvas_rect(v->c, x, y, x + w, y + 8, BLACK, 0);
    char text[32];
    snprintf(text, sizeof text, len < 1 ? "%.1f m" : "%.0f m", len);
    cdsr_canvas_text(v->c, x, y + 28, "0", 0.55, BLACK, 0);
    int tw, th;
    cdsr_canvas_text_size(text, 0.55, 0, &tw, &th);
    cdsr_canvas_text(v->c, x + w - tw / 2.0, y + 28, text, 0.55, BLACK, 0);
    /* The frame's axes: x to the right, y up. */
    double ax = x + w + 50, ay = y + 30, k = 22;
    cdsr_canvas_line(v->c, ax, ay, ax + k, ay, BLACK, 1);
    cdsr_canvas_line(v->c, ax + k, ay, ax + k - 6, ay - 4, BLACK, 1);
    cdsr_canvas_line(v->c, ax + k, ay, ax + k - 6, ay + 4, BLACK, 1);
    cdsr_canvas_line(v->c, ax, ay, ax, ay - k, BLACK, 1);
    cdsr_canvas_line(v->c, ax, ay - k, ax - 4, ay - k + 6, BLACK, 1);
    cdsr_canvas_line(v->c, ax, ay - k, ax + 4, ay - k + 6, BLACK, 1);
    cdsr_canvas_text(v->c, ax + k + 4, ay + 5, "x", 0.5, BLACK, 0);
    cdsr_canvas_text(v->c, ax + 8, ay - k + 4, "y", 0.5, BLACK, 0);
}

typedef struct {
    int nentries;
    int width;
} legend_size_t;

#define LEGEND_ROW 24
#define LEGEND_TEXT 0.5

static int legend_width(const item_t *items, int n)
{
    int wmax = 0;
    const char *fixed[] = {"object the laser sees", "object above the scan plane", "map: segments, objects",
                           "tour: start, waypoints", "wall (door gaps open)"};
    for (int i = 0; i < n; i++) {
        int tw, th;
        cdsr_canvas_text_size(items[i].label, LEGEND_TEXT, 0, &tw, &th);
        wmax = tw > wmax ? tw : wmax;
    }
    for (size_t i = 0; i < sizeof fixed / sizeof fixed[0]; i++) {
        int tw, th;
        cdsr_canvas_text_size(fixed[i], LEGEND_TEXT, 0, &tw, &th);
        wmax = tw > wmax ? tw : wmax;
    }
    return wmax + 70;
}

static void legend_row(cdsr_canvas_t *c, int x, int *y, const char *text)
{
    cdsr_canvas_text(c, x + 44, *y + 5, text, LEGEND_TEXT, BLACK, 0);
    *y += LEGEND_ROW;
}

static void draw_legend(cdsr_canvas_t *c, int x, int y, const item_t *items, int n, const cdsr_render_options_t *o,
                        const cdsr_world_t *w)
{
    cdsr_canvas_text(c, x, y, "Legend", 0.6, BLACK, 1);
    y += 26;
    for (int i = 0; i < n; i++) {
        double sq[8] = {x, y - 8, x + 34, y - 8, x + 34, y + 8, x, y + 8};
        cdsr_canvas_fill(c, sq, 4, items[i].colour, FILL_ALPHA * 1.6);
        if (items[i].kind == ITEM_ANNOTATION) {
            for (int k = 0; k < 4; k++)
                dashed(c, sq[2 * k], sq[2 * k + 1], sq[(2 * k + 2) % 8], sq[(2 * k + 3) % 8], items[i].colour, 2, 6,
                       4);
        } else
            cdsr_canvas_polyline(c, sq, 4, 1, items[i].colour, 2);
        legend_row(c, x, &y, items[i].label);
    }
    y += 6;
    cdsr_canvas_line(c, x, y, x + 34, y, BLACK, 3);
    legend_row(c, x, &y, "wall (door gaps open)");
    double sq[8] = {x + 4, y - 7, x + 30, y - 7, x + 30, y + 7, x + 4, y + 7};
    cdsr_canvas_fill(c, sq, 4, SEEN_FILL, 1.0);
    cdsr_canvas_polyline(c, sq, 4, 1, OBJ_LINE, 2);
    legend_row(c, x, &y, "object the laser sees");
    double sq2[8] = {x + 4, y - 7, x + 30, y - 7, x + 30, y + 7, x + 4, y + 7};
    cdsr_canvas_polyline(c, sq2, 4, 1, UNSEEN_LINE, 1);
    legend_row(c, x, &y, "object above the scan plane");
    if (o->tour && w->nwaypoints > 0) {
        cdsr_canvas_circle(c, x + 8, y, 6, TOUR, 0);
        dashed(c, x + 14, y, x + 34, y, TOUR, 1, 4, 4);
        legend_row(c, x, &y, "tour: start, waypoints");
    }
    if (o->map) {
        cdsr_canvas_line(c, x, y, x + 34, y, MAP, 2);
        legend_row(c, x, &y, "map: segments, objects");
    }
}

void cdsr_render_defaults(cdsr_render_options_t *o)
{
    memset(o, 0, sizeof *o);
    o->taught = o->annotations = o->tour = o->labels = true;
}

static void draw(const view_t *v, const cdsr_world_t *w, const cdsr_render_options_t *o, const item_t *items,
                 int nitems)
{
    double xy[2 * CDSR_POLYGON_MAX];
    cdsr_canvas_fill(v->c, xy, poly_px(v, &w->outline, xy), FLOOR, 1.0);
    for (int i = 0; i < nitems; i++)
        cdsr_canvas_fill(v->c, xy, poly_px(v, &items[i].poly, xy), items[i].colour, FILL_ALPHA);
    for (int i = 0; i < w->nobjects; i++)
        draw_object(v, &w->objects[i].footprint, w->objects[i].pose, w->objects[i].laser_visible);
    for (int i = 0; i < nitems; i++) {
        if (items[i].kind == ITEM_ANNOTATION)
            dashed_poly(v, &items[i].poly, items[i].colour, 2);
        else
            cdsr_canvas_polyline(v->c, xy, poly_px(v, &items[i].poly, xy), 1, items[i].colour, 2);
    }
    /* Walls over the regions' outlines: a region along a wall must not hide it. */
    for (int i = 0; i < w->nwalls; i++) {
        double x0, y0, x1, y1;
        px(v, w->walls[i].a, &x0, &y0);
        px(v, w->walls[i].b, &x1, &y1);
        cdsr_canvas_line(v->c, x0, y0, x1, y1, BLACK, v->s > 40 ? 3 : 2);
    }
    /* The map over the world, to see where SLAM went wrong. */
    if (o->map) {
        for (int i = 0; i < o->map->nsegments; i++) {
            double x0, y0, x1, y1;
            px(v, o->map->segments[i].a, &x0, &y0);
            px(v, o->map->segments[i].b, &x1, &y1);
            cdsr_canvas_line(v->c, x0, y0, x1, y1, MAP, 2);
        }
        for (int i = 0; i < o->map->nobjects; i++)
            dashed_poly(v, &o->map->objects[i].footprint, MAP, 1);
    }
    for (int i = 0; i < nitems; i++) {
        if (items[i].kind == ITEM_TAUGHT)
            for (int k = 0; k < items[i].poly.n; k++) {
                double x, y;
                px(v, items[i].poly.v[k], &x, &y);
                cdsr_canvas_circle(v->c, x, y, 4, items[i].colour, 1);
            }
    }
    if (o->labels) {
        double size = v->s >= 70 ? 0.45 : v->s >= 50 ? 0.38 : 0.32;
        for (int i = 0; i < w->nobjects; i++)
            label_object(v, &w->objects[i].footprint, w->objects[i].id, size);
    }
    if (o->tour)
        draw_tour(v, w);
}

int cdsr_render_world(const cdsr_world_t *w, const cdsr_render_options_t *o, const char *path, char *err)
{
    item_t *items = malloc(MAX_ITEMS * sizeof *items);
    if (!items) {
        snprintf(err, CDSR_RENDER_ERROR_MAX, "out of memory");
        return -1;
    }
    int nitems = collect_items(w, o, items, err);
    if (nitems < 0) {
        free(items);
        return -1;
    }
    double b[4] = {INFINITY, INFINITY, -INFINITY, -INFINITY};
    for (int i = 0; i < w->outline.n; i++)
        extend(b, w->outline.v[i]);
    for (int i = 0; i < w->nwalls; i++) {
        extend(b, w->walls[i].a);
        extend(b, w->walls[i].b);
    }
    for (int i = 0; i < nitems; i++)
        for (int k = 0; k < items[i].poly.n; k++)
            extend(b, items[i].poly.v[k]);
    if (o->map) {
        for (int i = 0; i < o->map->nsegments; i++) {
            extend(b, o->map->segments[i].a);
            extend(b, o->map->segments[i].b);
        }
        for (int i = 0; i < o->map->nobjects; i++)
            for (int k = 0; k < o->map->objects[i].footprint.n; k++)
                extend(b, o->map->objects[i].footprint.v[k]);
    }
    double bw = fmax(b[2] - b[0], 0.5), bh = fmax(b[3] - b[1], 0.5);
    double s = o->scale > 0 ? o->scale : fmin(fmax(900.0 / fmax(bw, bh), 20.0), 200.0);
    int map_w = (int)ceil(bw * s), map_h = (int)ceil(bh * s);
    int lw = legend_width(items, nitems);
    int legend_h = 40 + LEGEND_ROW * (nitems + 5);
    int width = MARGIN + map_w + MARGIN + lw;
    int height = TOP + map_h + BOTTOM;
    if (height < legend_h + TOP)
        height = legend_h + TOP;
    cdsr_canvas_t *c = cdsr_canvas_new(width, height, WHITE);
    if (!c) {
        snprintf(err, CDSR_RENDER_ERROR_MAX, "cannot make a %d x %d image (scale %g px/m)", width, height, s);
        free(items);
        return -1;
    }
    view_t v = {c, b[0], b[3], s, MARGIN, TOP};
    draw(&v, w, o, items, nitems);

    char title[256];
    if (o->title)
        snprintf(title, sizeof title, "%s", o->title);
    else if (o->only_type)
        snprintf(title, sizeof title, "%s (%s): %s", w->name, w->kind, o->only_type);
    else
        snprintf(title, sizeof title, "%s (%s)", w->name, w->kind);
    cdsr_canvas_text(c, MARGIN, 36, title, 0.85, BLACK, 1);
    char dims[96];
    snprintf(dims, sizeof dims, "%.1f m x %.1f m, %d objects", b[2] - b[0], b[3] - b[1], w->nobjects);
    int tw, th;
    cdsr_canvas_text_size(title, 0.85, 1, &tw, &th);
    cdsr_canvas_text(c, MARGIN + tw + 16, 36, dims, 0.5, TOUR, 0);
    draw_scale_bar(&v, MARGIN, TOP + map_h + 24);
    draw_legend(c, MARGIN + map_w + MARGIN, TOP + 10, items, nitems, o, w);

    int rc = cdsr_canvas_save_png(c, path);
    if (rc != 0)
        snprintf(err, CDSR_RENDER_ERROR_MAX, "%s: cannot write the PNG", path);
    cdsr_canvas_free(c);
    free(items);
    return rc;
}
