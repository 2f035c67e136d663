#!/usr/bin/env python3
"""A quick look at a world file as the generator sees it (no OpenCV): a PNG
with the outline, footprints, tour, taught regions (outlined) and each
annotator's polygon (thin, coloured). The real renderer is cdsr-render.

usage: tools/dataset/preview.py ROOM_NAME OUT.png  (a name from gen_worlds.ROOMS)
"""
import os
import struct
import sys
import zlib

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import gen_worlds  # noqa: E402

S = 50  # px per metre


def png(path, w, h, px):
    raw = b"".join(b"\x00" + bytes(px[y * w * 3:(y + 1) * w * 3]) for y in range(h))

    def chunk(t, d):
        c = struct.pack(">I", len(d)) + t + d
        return c + struct.pack(">I", zlib.crc32(t + d) & 0xffffffff)

    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0)) +
                chunk(b"IDAT", zlib.compress(raw, 6)) + chunk(b"IEND", b""))


def main():
    name, out = sys.argv[1], sys.argv[2]
    spec = [x for x in gen_worlds.ROOMS if x[0] == name][0]
    r = gen_worlds.make(spec[1], name, spec[2], spec[3])
    x0, y0, x1, y1 = r.bounds()
    w, h = int((x1 - x0 + 1) * S), int((y1 - y0 + 1) * S)
    px = bytearray([255] * (w * h * 3))

    def P(p):
        return ((p[0] - x0 + 0.5) * S, h - (p[1] - y0 + 0.5) * S)

    def line(a, b, col, thick=1):
        (ax, ay), (bx, by) = P(a), P(b)
        n = int(max(abs(bx - ax), abs(by - ay))) + 1
        for i in range(n + 1):
            t = i / n
            x, y = int(ax + t * (bx - ax)), int(ay + t * (by - ay))
            for dx in range(thick):
                for dy in range(thick):
                    if 0 <= x + dx < w and 0 <= y + dy < h:
                        k = ((y + dy) * w + x + dx) * 3
                        px[k:k + 3] = bytes(col)

    def poly(pts, col, thick=1):
        for i in range(len(pts)):
            line(pts[i], pts[(i + 1) % len(pts)], col, thick)

    cols = {"ann1": (230, 120, 0), "ann2": (0, 160, 0), "ann3": (160, 0, 200)}
    rtypes = sorted({t for _n, t, _v in r.regions})
    which = sys.argv[3] if len(sys.argv) > 3 else None
    for t, who, pts in r.anns:
        if which is None or t == which:
            poly(pts, cols.get(who, (100, 100, 100)))
    for _n, t, v in r.regions:
        if which is None or t == which:
            poly(r.region_polygon(v), (255, 0, 0), 2)
    poly(r.outline, (0, 0, 0), 3)
    for a, b in r.walls:
        line(a, b, (0, 0, 0), 3)
    for o in r.objects:
        poly(r.foot(o), (0, 0, 255) if o["type"] in ("Desk", "OfficeDesk") else (60, 60, 60), 1)
    legs = [r.start[:2]] + list(r.waypoints)
    for i in range(len(legs) - 1):
        line(legs[i], legs[i + 1], (0, 200, 255), 1)
    png(out, w, h, px)
    print(out, rtypes)


main()
