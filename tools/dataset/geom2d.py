"""Plane geometry for the dataset tools (pure Python, no numpy).

Points are (x, y) tuples, polygons lists of points. The anchor functions
follow data/README.md ("Anchor functions, exactly") so that the generator
can check what a taught region's boundary evaluates to.
"""
import math

BAND = 0.05
ANCHOR_FNS = [
    "XMaxYMostFn", "XMaxYFewestFn", "XMinYMostFn", "XMinYFewestFn",
    "YMaxXMostFn", "YMaxXFewestFn", "YMinXMostFn", "YMinXFewestFn",
    "XMidYMostFn", "XMidYFewestFn", "YMidXMostFn", "YMidXFewestFn",
]


def rot(p, deg):
    c, s = math.cos(math.radians(deg)), math.sin(math.radians(deg))
    return (c * p[0] - s * p[1], s * p[0] + c * p[1])


def box(cx, cy, heading, depth, width):
    """A depth x width box centred at (cx, cy), depth along heading, CCW."""
    hd, hw = depth / 2.0, width / 2.0
    out = []
    for lx, ly in ((-hd, -hw), (hd, -hw), (hd, hw), (-hd, hw)):
        q = rot((lx, ly), heading)
        out.append((cx + q[0], cy + q[1]))
    return out


def signed_area(poly):
    a = 0.0
    for i in range(len(poly)):
        x0, y0 = poly[i]
        x1, y1 = poly[(i + 1) % len(poly)]
        a += x0 * y1 - x1 * y0
    return a / 2.0


def ccw(poly):
    return list(poly) if signed_area(poly) >= 0 else list(reversed(poly))


def contains(poly, q):
    inside = False
    n = len(poly)
    for i in range(n):
        (x0, y0), (x1, y1) = poly[i], poly[(i + 1) % n]
        if (y0 > q[1]) != (y1 > q[1]):
            x = x0 + (q[1] - y0) * (x1 - x0) / (y1 - y0)
            if x > q[0]:
                inside = not inside
    return inside


def pt_seg_dist(q, a, b):
    dx, dy = b[0] - a[0], b[1] - a[1]
    L = dx * dx + dy * dy
    t = 0.0 if L == 0 else max(0.0, min(1.0, ((q[0] - a[0]) * dx + (q[1] - a[1]) * dy) / L))
    px, py = a[0] + t * dx, a[1] + t * dy
    return math.hypot(q[0] - px, q[1] - py)


def _orient(a, b, c):
    return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])


def segs_cross(a, b, c, d):
    """True when closed segments ab and cd share a point."""
    d1, d2 = _orient(c, d, a), _orient(c, d, b)
    d3, d4 = _orient(a, b, c), _orient(a, b, d)
    if ((d1 > 0) != (d2 > 0)) and ((d3 > 0) != (d4 > 0)) and d1 != 0 and d2 != 0 and d3 != 0 and d4 != 0:
        return True
    for p, s0, s1, o in ((a, c, d, d1), (b, c, d, d2), (c, a, b, d3), (d, a, b, d4)):
        if o == 0 and min(s0[0], s1[0]) <= p[0] <= max(s0[0], s1[0]) and min(s0[1], s1[1]) <= p[1] <= max(s0[1], s1[1]):
            return True
    return False


def seg_seg_dist(a, b, c, d):
    if segs_cross(a, b, c, d):
        return 0.0
    return min(pt_seg_dist(a, c, d), pt_seg_dist(b, c, d), pt_seg_dist(c, a, b), pt_seg_dist(d, a, b))


def seg_poly_dist(a, b, poly):
    """Distance from segment ab to the filled polygon (0 when they meet)."""
    if contains(poly, a) or contains(poly, b):
        return 0.0
    n = len(poly)
    return min(seg_seg_dist(a, b, poly[i], poly[(i + 1) % n]) for i in range(n))


def pt_poly_dist(q, poly):
    if contains(poly, q):
        return 0.0
    n = len(poly)
    return min(pt_seg_dist(q, poly[i], poly[(i + 1) % n]) for i in range(n))


def is_simple(poly):
    n = len(poly)
    if n < 3 or abs(signed_area(poly)) < 1e-9:
        return False
    for i in range(n):
        for j in range(i + 1, n):
            if j == i + 1 or (i == 0 and j == n - 1):
                continue
            if segs_cross(poly[i], poly[(i + 1) % n], poly[j], poly[(j + 1) % n]):
                return False
    return True


def clip_halfplane(poly, inside, intersect):
    out = []
    n = len(poly)
    for i in range(n):
        cur, nxt = poly[i], poly[(i + 1) % n]
        ci, ni = inside(cur), inside(nxt)
        if ci:
            out.append(cur)
        if ci != ni:
            out.append(intersect(cur, nxt))
    return out


def clip_convex(poly, clipper, inset=0.0):
    """Sutherland-Hodgman: poly clipped to the convex CCW polygon clipper,
    each of its edges first moved inwards by inset."""
    out = list(poly)
    m = len(clipper)
    for i in range(m):
        a, b = clipper[i], clipper[(i + 1) % m]
        L = math.hypot(b[0] - a[0], b[1] - a[1])
        nx, ny = -(b[1] - a[1]) / L * inset, (b[0] - a[0]) / L * inset
        a, b = (a[0] + nx, a[1] + ny), (b[0] + nx, b[1] + ny)
        if not out:
            break

        def inside(p, a=a, b=b):
            return _orient(a, b, p) >= 0

        def intersect(p, q, a=a, b=b):
            op, oq = _orient(a, b, p), _orient(a, b, q)
            t = op / (op - oq)
            return (p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1]))

        out = clip_halfplane(out, inside, intersect)
    return out


def anchor_eval(polys, fn, band=BAND):
    """The anchor point fn (e.g. "YMaxXFewestFn") of the union of polys."""
    a = 0 if fn[0] == "X" else 1
    b = 1 - a
    pick = fn[1:4]
    most = fn[5:9] == "Most"
    vals = [p[b] for poly in polys for p in poly]
    lo, hi = min(vals), max(vals)
    w = band * (hi - lo)
    thr = hi - w if most else lo + w

    def in_band(v):
        return v >= thr if most else v <= thr

    cands = []
    for poly in polys:
        n = len(poly)
        for i in range(n):
            u, v = poly[i], poly[(i + 1) % n]
            if in_band(u[b]):
                cands.append(u)
            if (u[b] - thr) * (v[b] - thr) < 0:
                t = (thr - u[b]) / (v[b] - u[b])
                q = [u[0] + t * (v[0] - u[0]), u[1] + t * (v[1] - u[1])]
                q[b] = thr
                cands.append(tuple(q))
    if pick == "Mid":
        av = [c[a] for c in cands]
        mid = 0.5 * (min(av) + max(av))
        other = hi if most else lo
        return (mid, other) if a == 0 else (other, mid)
    sign = 1 if pick == "Max" else -1
    bsign = 1 if most else -1
    return max(cands, key=lambda c: (round(sign * c[a], 9), bsign * c[b]))


def raster_overlap(pa, pb, step=0.05):
    """(area(pa & pb), area(pa), area(pb)) by sampling a grid."""
    xs = [p[0] for p in pa + pb]
    ys = [p[1] for p in pa + pb]
    x0, x1, y0, y1 = min(xs), max(xs), min(ys), max(ys)
    both = na = nb = 0
    y = y0 + step / 2
    while y < y1:
        x = x0 + step / 2
        while x < x1:
            ia, ib = contains(pa, (x, y)), contains(pb, (x, y))
            na += ia
            nb += ib
            both += ia and ib
            x += step
        y += step
    s2 = step * step
    return both * s2, na * s2, nb * s2


def convex_hull(pts):
    """Counter-clockwise hull (monotone chain)."""
    P = sorted(set(pts))
    if len(P) < 3:
        return P

    def half(seq):
        out = []
        for p in seq:
            while len(out) >= 2 and _orient(out[-2], out[-1], p) <= 0:
                out.pop()
            out.append(p)
        return out

    lo, hi = half(P), half(reversed(P))
    return lo[:-1] + hi[:-1]
