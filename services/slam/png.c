/* PNG: signature, IHDR, one IDAT (filter 0 on every row, zlib), IEND. */
#include "png.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <zlib.h>

cdsr_slam_img_t *cdsr_slam_img_new(int w, int h)
{
    if (w < 1 || h < 1 || w > 8192 || h > 8192)
        return NULL;
    cdsr_slam_img_t *img = malloc(sizeof *img);
    if (!img)
        return NULL;
    img->w = w;
    img->h = h;
    img->rgb = malloc((size_t)w * h * 3);
    if (!img->rgb) {
        free(img);
        return NULL;
    }
    memset(img->rgb, 255, (size_t)w * h * 3);
    return img;
}

void cdsr_slam_img_free(cdsr_slam_img_t *img)
{
    if (img) {
        free(img->rgb);
        free(img);
    }
}

void cdsr_slam_img_line(cdsr_slam_img_t *img, double x0, double y0, double x1, double y1, uint32_t rgb)
{
    double len = hypot(x1 - x0, y1 - y0);
    if (!isfinite(len))
        return;
    int steps = (int)ceil(len * 2) + 1;
    if (steps > 4 * (img->w + img->h))
        steps = 4 * (img->w + img->h);
    for (int i = 0; i <= steps; i++) {
        double t = (double)i / steps;
        int x = (int)lround(x0 + t * (x1 - x0)), y = (int)lround(y0 + t * (y1 - y0));
        if (x < 0 || y < 0 || x >= img->w || y >= img->h)
            continue;
        uint8_t *p = &img->rgb[((size_t)y * img->w + x) * 3];
        p[0] = (uint8_t)(rgb >> 16);
        p[1] = (uint8_t)(rgb >> 8);
        p[2] = (uint8_t)rgb;
    }
}

static void put32(uint8_t *p, uint32_t v)
{
    p[0] = (uint8_t)(v >> 24);
    p[1] = (uint8_t)(v >> 16);
    p[2] = (uint8_t)(v >> 8);
    p[3] = (uint8_t)v;
}

static int chunk(FILE *f, const char *type, const uint8_t *data, uint32_t len)
{
    uint8_t hdr[8];
    put32(hdr, len);
    memcpy(hdr + 4, type, 4);
    uLong crc = crc32(0L, (const Bytef *)type, 4);
    if (len)
        crc = crc32(crc, data, len);
    uint8_t tail[4];
    put32(tail, (uint32_t)crc);
    return fwrite(hdr, 1, 8, f) == 8 && (len == 0 || fwrite(data, 1, len, f) == len) &&
                   fwrite(tail, 1, 4, f) == 4
               ? 0
               : -1;
}

int cdsr_slam_img_write_png(const cdsr_slam_img_t *img, const char *path, char *err, size_t errlen)
{
    size_t row = (size_t)img->w * 3 + 1, raw_len = row * img->h;
    uint8_t *raw = malloc(raw_len);
    uLongf zlen = compressBound(raw_len);
    uint8_t *z = malloc(zlen);
    int rc = -1;
    FILE *f = NULL;
    if (!raw || !z) {
        snprintf(err, errlen, "%s: out of memory", path);
        goto done;
    }
    for (int y = 0; y < img->h; y++) {
        raw[y * row] = 0;
        memcpy(&raw[y * row + 1], &img->rgb[(size_t)y * img->w * 3], (size_t)img->w * 3);
    }
    if (compress2(z, &zlen, raw, raw_len, 6) != Z_OK) {
        snprintf(err, errlen, "%s: zlib failed", path);
        goto done;
    }
    f = fopen(path, "wb");
    if (!f) {
        snprintf(err, errlen, "%s: %s", path, strerror(errno));
        goto done;
    }
    static const uint8_t sig[8] = {137, 80, 78, 71, 13, 10, 26, 10};
    uint8_t ihdr[13];
    put32(ihdr, (uint32_t)img->w);
    put32(ihdr + 4, (uint32_t)img->h);
    ihdr[8] = 8;  /* bit depth */
    ihdr[9] = 2;  /* RGB */
    ihdr[10] = ihdr[11] = ihdr[12] = 0;
    if (fwrite(sig, 1, 8, f) != 8 || chunk(f, "IHDR", ihdr, 13) < 0 || chunk(f, "IDAT", z, (uint32_t)zlen) < 0 ||
        chunk(f, "IEND", NULL, 0) < 0) {
        snprintf(err, errlen, "%s: write failed", path);
        goto done;
    }
    rc = 0;
done:
    if (f && fclose(f) != 0 && rc == 0) {
        snprintf(err, errlen, "%s: write failed", path);
        rc = -1;
    }
    free(raw);
    free(z);
    return rc;
}
