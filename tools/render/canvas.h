/* A raster canvas for the renderer: the only part that touches OpenCV
 * (canvas.cpp). Coordinates are pixels as doubles (x right, y down), drawn
 * anti-aliased with sub-pixel precision. No C++ type crosses this header.
 *
 * Ownership: cdsr_canvas_new() returns a canvas the caller frees with
 * cdsr_canvas_free().
 *
 * Every drawing call returns 0, or -1 when OpenCV refuses it (a negative
 * radius, out of memory): no C++ exception leaves this header's functions,
 * and a refused call may have drawn part of its shape. */
#ifndef CDSR_RENDER_CANVAS_H
#define CDSR_RENDER_CANVAS_H

#ifdef __cplusplus
extern "C" {
#endif

typedef struct cdsr_canvas cdsr_canvas_t;
typedef struct {
    unsigned char r, g, b;
} cdsr_rgb_t;

/* NULL when the size is not in 1..16384 or memory runs out. */
cdsr_canvas_t *cdsr_canvas_new(int width, int height, cdsr_rgb_t background);
void cdsr_canvas_free(cdsr_canvas_t *c);

int cdsr_canvas_line(cdsr_canvas_t *c, double x0, double y0, double x1, double y1, cdsr_rgb_t colour,
                     int thickness);
/* xy holds n points (x0 y0 x1 y1 ...). */
int cdsr_canvas_polyline(cdsr_canvas_t *c, const double *xy, int n, int closed, cdsr_rgb_t colour, int thickness);
/* Fills the polygon, blended: alpha 1 is opaque. */
int cdsr_canvas_fill(cdsr_canvas_t *c, const double *xy, int n, cdsr_rgb_t colour, double alpha);
int cdsr_canvas_rect(cdsr_canvas_t *c, double x0, double y0, double x1, double y1, cdsr_rgb_t colour, int filled);
int cdsr_canvas_circle(cdsr_canvas_t *c, double x, double y, double radius, cdsr_rgb_t colour, int filled);
/* Text with its baseline's left end at (x, y); size 1 is about 22 px high. */
int cdsr_canvas_text(cdsr_canvas_t *c, double x, double y, const char *text, double size, cdsr_rgb_t colour,
                     int bold);
/* The width and height (above the baseline) text would take (0 and 0 on
 * -1). */
int cdsr_canvas_text_size(const char *text, double size, int bold, int *width, int *height);
/* 0, or -1 when the file cannot be written. */
int cdsr_canvas_save_png(const cdsr_canvas_t *c, const char *path);

/* Reading back (tests): an image file as a canvas, NULL when unreadable. */
cdsr_canvas_t *cdsr_canvas_load(const char *path);
int cdsr_canvas_width(const cdsr_canvas_t *c);
int cdsr_canvas_height(const cdsr_canvas_t *c);
/* The pixel at (x, y); black outside the image. */
cdsr_rgb_t cdsr_canvas_get(const cdsr_canvas_t *c, int x, int y);

#ifdef __cplusplus
}
#endif

#endif
