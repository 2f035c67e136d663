"""A room under construction: objects, groups, taught regions, annotations,
a planned tour, and the whole-room transforms (mirror, rotation) that turn
one design into another room of the dataset. Writes the world-file format
of data/README.md.
"""
import heapq
import math
import os
import random

import geom2d as g

HERE = os.path.dirname(os.path.abspath(__file__))
TYPES_TXT = os.path.join(HERE, "..", "..", "data", "types.txt")

GRID = 0.05         # tour planning grid (m)
GRID_CLEAR = 0.46   # a cell centre this far from every obstacle is free
LOS_CLEAR = 0.44    # a straight tour leg keeps this far from every obstacle
MIN_CLEAR = 0.40    # what the dataset promises (robot 0.5 m across)


def load_types(path=TYPES_TXT):
    types = {}
    with open(path) as f:
        for line in f:
            w = line.split("#")[0].split()
            if len(w) >= 5 and w[0] == "type":
                types[w[1]] = (float(w[2]), float(w[3]), w[4] == "seen")
    return types


TYPES = load_types()


def fmt(v):
    s = "%.3f" % v
    s = s.rstrip("0").rstrip(".")
    return "0" if s in ("-0", "") else s


class Room:
    def __init__(self, name, kind, outline, seed=0):
        self.name, self.kind = name, kind
        self.outline = g.ccw(outline)
        self.doors = []        # (x, y, width)
        self.walls = []        # ((x0, y0), (x1, y1))
        self.objects = []      # dicts: id type x y h size
        self.groups = []       # (name, type, [ids])
        self.regions = []      # (name, type, [(fn, entity)])
        self.anns = []         # (type, annotator, [pts])
        self.start = None      # (x, y, heading)
        self.waypoints = []
        self.comments = []
        self.meta = {}
        self.rng = random.Random(seed)
        self.anchor_report = []

    # -- building ---------------------------------------------------------
    def obj(self, oid, otype, x, y, h, size=None):
        assert otype in TYPES, otype
        assert all(o["id"] != oid for o in self.objects), oid
        d, w = size if size else TYPES[otype][:2]
        self.objects.append(dict(id=oid, type=otype, x=x, y=y, h=h % 360.0, d=d, w=w))
        return oid

    def get(self, oid):
        for o in self.objects:
            if o["id"] == oid:
                return o
        raise KeyError(oid)

    def foot(self, o):
        if isinstance(o, str):
            o = self.get(o)
        return g.box(o["x"], o["y"], o["h"], o["d"], o["w"])

    def group(self, name, otype, ids):
        for i in ids:
            assert self.get(i)["type"] == otype, (name, i)
        self.groups.append((name, otype, list(ids)))
        return name

    def region(self, name, rtype, verts):
        self.regions.append((name, rtype, list(verts)))

    def entity_polys(self, ent):
        if ent == "Room":
            return [self.outline]
        for name, _t, ids in self.groups:
            if name == ent:
                return [self.foot(i) for i in ids]
        return [self.foot(ent)]

    def eval_anchor(self, fn, ent):
        return g.anchor_eval(self.entity_polys(ent), fn)

    def region_polygon(self, verts):
        pts = []
        for fn, ent in verts:
            p = self.eval_anchor(fn, ent)
            if not pts or g.pt_seg_dist(p, pts[-1], pts[-1]) > 1e-9:
                pts.append(p)
        if len(pts) > 1 and math.hypot(pts[0][0] - pts[-1][0], pts[0][1] - pts[-1][1]) < 1e-9:
            pts.pop()
        return pts

    def bbox(self, ids, margin=0.0):
        pts = [p for i in ids for p in self.foot(i)]
        xs, ys = [p[0] for p in pts], [p[1] for p in pts]
        return (min(xs) - margin, min(ys) - margin, max(xs) + margin, max(ys) + margin)

    def bounds(self):
        xs, ys = [p[0] for p in self.outline], [p[1] for p in self.outline]
        return min(xs), min(ys), max(xs), max(ys)

    # -- annotations: a person's hand on the map ----------------------------
    def draw(self, rtype, who, pts, wobble=0.06, clip=True):
        """One annotator's polygon: pts as the person meant it, then the
        unsteadiness of a hand (extra vertices on long edges, a few cm of
        wobble), kept inside the room."""
        rng = self.rng
        for _attempt in range(20):
            out = []
            n = len(pts)
            for i in range(n):
                a, b = pts[i], pts[(i + 1) % n]
                L = math.hypot(b[0] - a[0], b[1] - a[1])
                k = max(1, int(L / rng.uniform(1.4, 2.6)))
                for j in range(k):
                    t = j / k
                    q = (a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]))
                    out.append((q[0] + rng.uniform(-wobble, wobble), q[1] + rng.uniform(-wobble, wobble)))
            if clip:
                out = g.clip_convex(out, self.clip_poly(), 0.03)
            out = [(round(x, 2), round(y, 2)) for x, y in out]
            dedup = []
            for p in out:
                if not dedup or p != dedup[-1]:
                    dedup.append(p)
            if len(dedup) > 1 and dedup[0] == dedup[-1]:
                dedup.pop()
            if len(dedup) >= 3 and g.is_simple(dedup) and self.poly_inside(dedup):
                self.anns.append((rtype, who, dedup))
                return
            wobble *= 0.6
        raise RuntimeError("%s: cannot draw %s for %s" % (self.name, rtype, who))

    def clip_poly(self):
        """The convex polygon annotations are clipped to: the outline's convex
        hull (a drawing over a notch is retried, see poly_inside)."""
        return g.convex_hull(self.outline)

    def poly_inside(self, pts):
        o = self.outline
        if not all(self.inside(p, 0.0) for p in pts):
            return False
        segs = [(o[j], o[(j + 1) % len(o)]) for j in range(len(o))] + list(self.walls)
        for i in range(len(pts)):
            a, b = pts[i], pts[(i + 1) % len(pts)]
            for c, d in segs:
                if g.segs_cross(a, b, c, d):
                    return False
        return True

    def inside(self, p, margin):
        if not g.contains(self.outline, p):
            return False
        n = len(self.outline)
        return all(g.pt_seg_dist(p, self.outline[i], self.outline[(i + 1) % n]) >= margin for i in range(n))

    # -- the tour ------------------------------------------------------------
    def obstacles(self):
        segs = [(self.outline[i], self.outline[(i + 1) % len(self.outline)]) for i in range(len(self.outline))]
        segs += list(self.walls)
        return segs, [self.foot(o) for o in self.objects]

    def leg_clearance(self, a, b):
        segs, polys = self.obstacles()
        d = min(g.seg_seg_dist(a, b, s0, s1) for s0, s1 in segs)
        for p in polys:
            d = min(d, g.seg_poly_dist(a, b, p))
        return d

    def plan_tour(self, start, spacing=1.7):
        """A path from start through a lattice of points covering the free
        floor, legs kept clear of every footprint and wall."""
        x0, y0, x1, y1 = self.bounds()
        nx, ny = int((x1 - x0) / GRID) + 1, int((y1 - y0) / GRID) + 1
        segs, polys = self.obstacles()
        free = [[False] * ny for _ in range(nx)]

        def cell_pt(i, j):
            return (x0 + (i + 0.5) * GRID, y0 + (j + 0.5) * GRID)

        for i in range(nx):
            for j in range(ny):
                p = cell_pt(i, j)
                if g.contains(self.outline, p) and all(g.pt_seg_dist(p, s0, s1) >= GRID_CLEAR for s0, s1 in segs):
                    free[i][j] = True
        for poly in polys:
            xs, ys = [p[0] for p in poly], [p[1] for p in poly]
            i0 = max(0, int((min(xs) - GRID_CLEAR - x0) / GRID) - 1)
            i1 = min(nx - 1, int((max(xs) + GRID_CLEAR - x0) / GRID) + 1)
            j0 = max(0, int((min(ys) - GRID_CLEAR - y0) / GRID) - 1)
            j1 = min(ny - 1, int((max(ys) + GRID_CLEAR - y0) / GRID) + 1)
            for i in range(i0, i1 + 1):
                for j in range(j0, j1 + 1):
                    if free[i][j] and g.pt_poly_dist(cell_pt(i, j), poly) < GRID_CLEAR:
                        free[i][j] = False

        def cell_of(p):
            return (int((p[0] - x0) / GRID), int((p[1] - y0) / GRID))

        def nearest_free(p, radius):
            ci, cj = cell_of(p)
            best, bd = None, 1e9
            r = int(radius / GRID) + 1
            for i in range(max(0, ci - r), min(nx, ci + r + 1)):
                for j in range(max(0, cj - r), min(ny, cj + r + 1)):
                    if free[i][j]:
                        q = cell_pt(i, j)
                        d = math.hypot(q[0] - p[0], q[1] - p[1])
                        if d < bd and d <= radius:
                            best, bd = (i, j), d
            return best

        s = nearest_free(start[:2], 0.3)
        assert s, "%s: start %s not free" % (self.name, start)
        # the component reachable from the start
        reach = {s}
        stack = [s]
        while stack:
            i, j = stack.pop()
            for di, dj in ((1, 0), (-1, 0), (0, 1), (0, -1)):
                q = (i + di, j + dj)
                if 0 <= q[0] < nx and 0 <= q[1] < ny and free[q[0]][q[1]] and q not in reach:
                    reach.add(q)
                    stack.append(q)
        rows = []
        y = y0 + spacing / 2
        while y < y1:
            row = []
            x = x0 + spacing / 2
            while x < x1:
                c = nearest_free((x, y), 1.2)
                if c and c in reach:
                    row.append(c)
                x += spacing
            if len(rows) % 2:
                row.reverse()
            rows.append(row)
            y += spacing
        goals = [c for row in rows for c in row]
        # visit goals nearest-first; each leg is simplified on its own so
        # that no goal is cut away
        cur = s
        todo = list(dict.fromkeys(goals))
        legs = []
        while todo:
            todo.sort(key=lambda c: (c[0] - cur[0]) ** 2 + (c[1] - cur[1]) ** 2)
            nxt = todo.pop(0)
            if nxt == cur:
                continue
            leg = self._astar(free, nx, ny, cur, nxt)
            legs.append([cell_pt(i, j) for i, j in leg])
            cur = nxt
            on = set(leg)
            todo = [c for c in todo if c not in on]
        if legs:
            legs[0][0] = start[:2]
        wps = [start[:2]]
        for pts in legs:
            i = 0
            while i < len(pts) - 1:
                j = i + 1
                while j + 1 < len(pts) and self.leg_clearance(pts[i], pts[j + 1]) >= LOS_CLEAR:
                    j += 1
                wps.append(pts[j])
                i = j
        self.start = start
        self.waypoints = [(round(x, 2), round(y, 2)) for x, y in wps[1:]]
        assert len(self.waypoints) <= 256

    @staticmethod
    def _astar(free, nx, ny, a, b):
        openq = [(0.0, a)]
        came = {a: None}
        cost = {a: 0.0}
        while openq:
            _f, c = heapq.heappop(openq)
            if c == b:
                break
            for di in (-1, 0, 1):
                for dj in (-1, 0, 1):
                    if di == dj == 0:
                        continue
                    q = (c[0] + di, c[1] + dj)
                    if not (0 <= q[0] < nx and 0 <= q[1] < ny and free[q[0]][q[1]]):
                        continue
                    if di and dj and not (free[c[0] + di][c[1]] and free[c[0]][c[1] + dj]):
                        continue
                    nc = cost[c] + (1.4142 if di and dj else 1.0)
                    if nc < cost.get(q, 1e18):
                        cost[q] = nc
                        came[q] = c
                        heapq.heappush(openq, (nc + math.hypot(q[0] - b[0], q[1] - b[1]), q))
        assert b in came, "unreachable goal"
        out = [b]
        while came[out[-1]] is not None:
            out.append(came[out[-1]])
        return out[::-1]

    # -- whole-room transforms ---------------------------------------------
    def transformed(self, name, mirror=False, rot=0.0):
        """A copy of this room mirrored (y -> -y in the design frame) and then
        rotated by rot degrees; everything moves, and the taught regions are
        re-encoded with the anchors that name the same points in the new frame."""
        def tp(p):
            q = (p[0], -p[1]) if mirror else p
            return g.rot(q, rot)

        def th(h):
            return ((-h if mirror else h) + rot) % 360.0

        out = Room(name, self.kind, [tp(p) for p in self.outline])
        xs, ys = [p[0] for p in out.outline], [p[1] for p in out.outline]
        off = (-min(xs), -min(ys))

        def T(p):
            q = tp(p)
            return (q[0] + off[0], q[1] + off[1])

        out.outline = g.ccw([T(p) for p in self.outline])
        out.doors = [(T((x, y))[0], T((x, y))[1], w) for x, y, w in self.doors]
        out.walls = [(T(a), T(b)) for a, b in self.walls]
        for o in self.objects:
            p = T((o["x"], o["y"]))
            out.objects.append(dict(o, x=p[0], y=p[1], h=th(o["h"])))
        out.groups = [(n, t, list(ids)) for n, t, ids in self.groups]
        out.start = (T(self.start[:2])[0], T(self.start[:2])[1], th(self.start[2]))
        out.waypoints = [T(p) for p in self.waypoints]
        out.anns = [(t, w, g.ccw([T(p) for p in pts])) for t, w, pts in self.anns]
        out.meta = dict(self.meta)
        out.comments = list(self.comments)
        right_angle = abs(rot / 90.0 - round(rot / 90.0)) < 1e-9
        for rname, rtype, verts in self.regions:
            nverts = []
            for fn, ent in verts:
                want = T(self.eval_anchor(fn, ent))
                if right_angle:
                    cand = [rename(fn, mirror, rot)]
                else:
                    # the paper's eight: each names a point of the entity
                    # (a Mid function's point can lie outside it)
                    cand = [f for f in g.ANCHOR_FNS if "Mid" not in f]
                best = min(cand, key=lambda f: dist(out.eval_anchor(f, ent), want))
                err = dist(out.eval_anchor(best, ent), want)
                if right_angle:
                    assert err < 1e-6, (name, fn, ent, best, err)
                out.anchor_report.append((rtype, fn, ent, best, err))
                nverts.append((best, ent))
            out.regions.append((rname, rtype, nverts))
        return out

    # -- output ---------------------------------------------------------------
    def write(self, path, header):
        L = ["# %s" % line for line in header]
        L.append("room %s" % self.name)
        L.append("kind %s" % self.kind)
        for c in self.comments:
            L.append("# " + c)
        L.append("outline " + " ".join("%s %s" % (fmt(x), fmt(y)) for x, y in self.outline))
        for x, y, w in self.doors:
            L.append("door %s %s %s" % (fmt(x), fmt(y), fmt(w)))
        for a, b in self.walls:
            L.append("wall %s %s %s %s" % (fmt(a[0]), fmt(a[1]), fmt(b[0]), fmt(b[1])))
        L.append("")
        for o in self.objects:
            d0, w0, _seen = TYPES[o["type"]]
            s = "object %s %s %s %s %s" % (o["id"], o["type"], fmt(o["x"]), fmt(o["y"]), fmt(o["h"]))
            if abs(d0 - o["d"]) > 1e-9 or abs(w0 - o["w"]) > 1e-9:
                s += " size %s %s" % (fmt(o["d"]), fmt(o["w"]))
            L.append(s)
        L.append("")
        for n, t, ids in self.groups:
            L.append("group %s %s %s" % (n, t, " ".join(ids)))
        L.append("")
        L.append("start %s %s %s" % (fmt(self.start[0]), fmt(self.start[1]), fmt(self.start[2])))
        for x, y in self.waypoints:
            L.append("waypoint %s %s" % (fmt(x), fmt(y)))
        for rname, rtype, verts in self.regions:
            L.append("")
            L.append("region %s %s" % (rname, rtype))
            n = len(verts)
            for i in range(n):
                a, b = verts[i], verts[(i + 1) % n]
                L.append("boundary (%s %s) (%s %s)" % (a[0], a[1], b[0], b[1]))
        L.append("")
        for t, w, pts in self.anns:
            L.append("annotation %s %s %s" % (t, w, " ".join("%s %s" % (fmt(x), fmt(y)) for x, y in pts)))
        with open(path, "w") as f:
            f.write("\n".join(L) + "\n")


def dist(p, q):
    return math.hypot(p[0] - q[0], p[1] - q[1])


def rename(fn, mirror, rot):
    """The anchor function naming the same point after mirror (y -> -y) and a
    rotation by a multiple of 90 degrees."""
    a1, pick, a2, band = fn[0], fn[1:4], fn[4], fn[5:-2]
    e1 = {"X": (1, 0), "Y": (0, 1)}[a1]
    e2 = {"X": (1, 0), "Y": (0, 1)}[a2]
    s1 = -1 if pick == "Min" else 1
    s2 = 1 if band == "Most" else -1

    def tv(v):
        q = (v[0], -v[1]) if mirror else v
        q = g.rot(q, rot)
        return (round(q[0]), round(q[1]))

    d1 = tv((e1[0] * s1, e1[1] * s1))
    d2 = tv((e2[0] * s2, e2[1] * s2))
    n1 = "X" if d1[0] else "Y"
    n2 = "X" if d2[0] else "Y"
    if pick == "Mid":
        p1 = "Mid"
    else:
        p1 = "Max" if (d1[0] + d1[1]) > 0 else "Min"
    b2 = "Most" if (d2[0] + d2[1]) > 0 else "Fewest"
    return "%s%s%s%sFn" % (n1, p1, n2, b2)
