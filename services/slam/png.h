/* A small RGB canvas with line drawing, saved as PNG (zlib), for pictures
 * of maps. Ownership: cdsr_slam_img_new() allocates, _free() frees. */
#ifndef CDSR_SLAM_PNG_H
#define CDSR_SLAM_PNG_H

#include <stddef.h>
#include <stdint.h>

typedef struct {
    int w, h;
    uint8_t *rgb;
} cdsr_slam_img_t;

/* A white canvas of w x h pixels (1..8192 each); NULL when out of memory. */
cdsr_slam_img_t *cdsr_slam_img_new(int w, int h);
void cdsr_slam_img_free(cdsr_slam_img_t *img);
/* A line between pixel centres, clipped to the canvas. */
void cdsr_slam_img_line(cdsr_slam_img_t *img, double x0, double y0, double x1, double y1, uint32_t rgb);
/* Returns 0, or -1 with a message. */
int cdsr_slam_img_write_png(const cdsr_slam_img_t *img, const char *path, char *err, size_t errlen);

#endif
