/* The renderer's file readers, and a rendered world checked pixel by pixel
 * where the colour follows from the geometry by hand. Run from the
 * repository root. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "tools/render/canvas.h"
#include "tools/render/overlay.h"
#include "tools/render/render.h"

static const char *write_tmp(const char *name, const char *text)
{
    static char path[256];
    snprintf(path, sizeof path, "/tmp/cdsr-test-render-%d-%s", (int)getpid(), name);
    FILE *f = fopen(path, "w");
    fputs(text, f);
    fclose(f);
    return path;
}

static void test_regions_file(void **state)
{
    (void)state;
    char err[CDSR_OVERLAY_ERROR_MAX];
    cdsr_overlay_regions_t *r = malloc(sizeof *r);
    const char *p = write_tmp("r.txt", "# transferred\n"
                                       "region transferred:FrontRegion 0 3 6 3 6 4 0 4\n"
                                       "\n"
                                       "region B 1 1  2 1  2 2   # a comment\n");
    assert_int_equal(cdsr_overlay_read_regions(p, r, err), 0);
    assert_int_equal(r->n, 2);
    assert_string_equal(r->regions[0].label, "transferred:FrontRegion");
    assert_int_equal(r->regions[0].polygon.n, 4);
    assert_float_equal(r->regions[0].polygon.v[2].x, 6, 0);
    assert_int_equal(r->regions[1].polygon.n, 3);
    assert_float_equal(r->regions[1].polygon.v[2].y, 2, 0);

    const char *bad[][2] = {
        {"region A 0 0 1 0 1\n", ":1:19: expected X Y pairs, got an odd number of values (5)"},
        {"region A 0 0 1 0\n", ":1:10: a polygon has 2 vertices, expected at least 3"},
        {"area A 0 0 1 0 1 1\n", ":1:1: unknown statement 'area': expected 'region LABEL X1 Y1 X2 Y2 ...'"},
        {"region A 0 0 nan 0 1 1\n", ":1:14: expected a finite number for X, got 'nan'"},
        {"\nregion A 0 0 1 0 1 x\n", ":2:20: expected a number for Y, got 'x'"},
        {"region A 0 0 1 0 1 5000\n", ":1:20: value out of range: Y is 5000, expected it in [-1000, 1000]"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        p = write_tmp("bad.txt", bad[i][0]);
        assert_int_equal(cdsr_overlay_read_regions(p, r, err), -1);
        char want[600];
        snprintf(want, sizeof want, "%s%s", p, bad[i][1]);
        assert_string_equal(err, want);
    }
    free(r);
}

static void test_map_file(void **state)
{
    (void)state;
    char err[CDSR_OVERLAY_ERROR_MAX];
    cdsr_map_t *m = cdsr_map_new();
    const char *p = write_tmp("m.txt", "segment 0 0 6 0\n"
                                       "segment 6 0 6 4\n"
                                       "object Desk1 Desk 2 2 90 1.4 1.7 2.6 1.7 2.6 2.3 1.4 2.3\n");
    assert_int_equal(cdsr_overlay_read_map(p, m, err), 0);
    assert_int_equal(m->nsegments, 2);
    assert_float_equal(m->segments[1].b.y, 4, 0);
    assert_int_equal(m->nobjects, 1);
    assert_string_equal(m->objects[0].id, "Desk1");
    assert_string_equal(m->objects[0].type, "Desk");
    assert_float_equal(m->objects[0].pose.theta, M_PI / 2, 1e-12);
    assert_int_equal(m->objects[0].footprint.n, 4);
    assert_float_equal(m->objects[0].footprint.v[1].x, 2.6, 0);

    p = write_tmp("m2.txt", "segment 0 0 6\n");
    assert_int_equal(cdsr_overlay_read_map(p, m, err), -1);
    char want[600];
    snprintf(want, sizeof want, "%s:1:14: expected a number for Y1, got the end of the line", p);
    assert_string_equal(err, want);
    p = write_tmp("m3.txt", "line 0 0 6 0\n");
    assert_int_equal(cdsr_overlay_read_map(p, m, err), -1);
    snprintf(want, sizeof want,
             "%s:1:1: unknown statement 'line': expected 'segment X0 Y0 X1 Y1' or 'object ID TYPE X Y HEADING X1 Y1 "
             "...'",
             p);
    assert_string_equal(err, want);
    cdsr_map_free(m);
}

static void assert_rgb(const cdsr_canvas_t *c, int x, int y, int r, int g, int b, int tol)
{
    cdsr_rgb_t p = cdsr_canvas_get(c, x, y);
    if (abs(p.r - r) > tol || abs(p.g - g) > tol || abs(p.b - b) > tol)
        fail_msg("pixel (%d, %d) is (%d, %d, %d), expected (%d, %d, %d)", x, y, p.r, p.g, p.b, r, g, b);
}

/* small.world spans 0..6 x 0..4 m (outline and annotations); at 50 px/m
 * with the image's 40 px margin and 64 px title band, room point (x, y) is
 * pixel (40 + 50 x, 64 + 50 (4 - y)). */
static void test_rendered_pixels(void **state)
{
    (void)state;
    char err[CDSR_WORLD_ERROR_MAX];
    cdsr_world_t *w;
    if (cdsr_world_load("test/world/good/small.world", &w, err) != CDSR_WORLD_OK)
        fail_msg("%s", err);
    cdsr_render_options_t o;
    cdsr_render_defaults(&o);
    o.scale = 50;
    o.labels = false;
    o.tour = false;
    char path[256];
    snprintf(path, sizeof path, "/tmp/cdsr-test-render-%d.png", (int)getpid());
    assert_int_equal(cdsr_render_world(w, &o, path, err), 0);
    cdsr_canvas_t *c = cdsr_canvas_load(path);
    assert_non_null(c);
    /* 64 + 4 m * 50 + 78 below for the scale bar; the legend is shorter. */
    assert_int_equal(cdsr_canvas_height(c), 342);
    /* Bare floor at (1, 1). */
    assert_rgb(c, 90, 214, 246, 244, 238, 1);
    /* (3, 2.6): inside the taught front region only (the annotations start
     * at y 2.8 and 3): the floor blended 28% with its red. */
    assert_rgb(c, 190, 134, 237, 187, 183, 2);
    /* (1, 3.5): in the taught region and both annotations (red, blue, green). */
    double r = 246, g = 244, b = 238;
    const double col[3][3] = {{214, 39, 40}, {31, 119, 180}, {44, 160, 44}};
    for (int k = 0; k < 3; k++) {
        r = r * 0.72 + col[k][0] * 0.28;
        g = g * 0.72 + col[k][1] * 0.28;
        b = b * 0.72 + col[k][2] * 0.28;
    }
    assert_rgb(c, 90, 89, (int)lround(r), (int)lround(g), (int)lround(b), 3);
    /* The west wall at (0, 2), and no wall in the east door's gap at (6, 1). */
    assert_rgb(c, 40, 164, 0, 0, 0, 10);
    cdsr_rgb_t gap = cdsr_canvas_get(c, 340, 214);
    assert_true(gap.r > 200 && gap.g > 200 && gap.b > 200);
    assert_rgb(c, 340, 164, 0, 0, 0, 10); /* east wall above the gap, (6, 2) */
    /* The teacher desk is seen: opaque grey over the region, at (2.6, 3.2). */
    assert_rgb(c, 170, 104, 205, 205, 205, 1);
    cdsr_canvas_free(c);
    remove(path);

    /* A region whose anchors cannot make a polygon is an error, not a picture. */
    w->regions[0].nboundary = 1;
    assert_int_equal(cdsr_render_world(w, &o, path, err), -1);
    assert_string_equal(err, "test/world/good/small.world: region CDSR1 (FrontRegion): its anchor points give no "
                             "polygon");
    cdsr_world_free(w);
}

/* OpenCV refuses a negative radius and a negative thickness by throwing;
 * the C calls say -1 instead of ending the process, and the canvas is
 * still usable: a drawn circle's centre is its colour. */
static void test_refused_drawing_is_an_error(void **state)
{
    (void)state;
    cdsr_rgb_t white = {255, 255, 255}, red = {255, 0, 0};
    cdsr_canvas_t *c = cdsr_canvas_new(40, 40, white);
    assert_non_null(c);
    assert_int_equal(cdsr_canvas_circle(c, 20, 20, -5, red, 1), -1);
    assert_int_equal(cdsr_canvas_line(c, 0, 0, 10, 10, red, -3), -1);
    assert_int_equal(cdsr_canvas_circle(c, 20, 20, 5, red, 1), 0);
    assert_rgb(c, 20, 20, 255, 0, 0, 0);
    cdsr_canvas_free(c);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_regions_file),
        cmocka_unit_test(test_map_file),
        cmocka_unit_test(test_rendered_pixels),
        cmocka_unit_test(test_refused_drawing_is_an_error),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
