#!/usr/bin/env python3
"""Writes N varied copies of the dataset's rooms as world files, for
libraries of many taught rooms (issue 19: retrieval at scale).

usage: tools/dataset/gen_library.py --count N --out DIR [--seed S]

Room i is a variant of the i-th (mod their number) world file of data/worlds
(name order), read back from the file, named NAME-vNNNN. Each variant, from
its own seeded random stream:
  - resized: every coordinate scaled by 1 .. 1.25 about the room's corner
    (objects keep their sizes, so rows stay rows and gaps only widen);
  - furniture removed: up to 3 objects that are in no group and that no taught
    region anchors on;
  - furniture added: up to 3 plants, bins or bookshelves where they fit inside
    the room, clear of every other object by 0.1 m;
  - turned by 0, 90, 180 or 270 degrees and mirrored or not (room.py's
    transformed: the taught regions are re-encoded for the new frame);
  - moved: the whole room shifted by up to 20 m (world coordinates).
Taught regions, groups, annotations, the tour: all carried along. A variant's
tour is the original's moved with it, not planned again: cdsr-library (true
geometry) and cdsr-eval --source truth do not drive it.

A variant's name does not say it is a copy of NAME (cdsr_library_same_room
knows only -rotDDD and -mirror), so a library of variants is for scale and
timing; an honest accuracy evaluation against it would have to leave out
NAME-v* when asked about NAME.

Then: build/bin/cdsr-library --quiet --out LIBDIR DIR/*.world
Exit status: 0 written, 2 bad usage.
"""
import argparse
import copy
import os
import random
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

import geom2d as g  # noqa: E402
from room import Room  # noqa: E402

WORLDS = os.path.join(HERE, "..", "..", "data", "worlds")


def floats(ws):
    return [float(w) for w in ws]


def pairs(ws):
    v = floats(ws)
    return [(v[k], v[k + 1]) for k in range(0, len(v), 2)]


def read_world(path):
    """A Room from a world file (data/README.md's format, as Room.write writes it)."""
    r, region = None, None
    name = kind = None
    with open(path) as f:
        for line in f:
            w = line.split("#")[0].split()
            if not w:
                continue
            if w[0] == "room":
                name = w[1]
            elif w[0] == "kind":
                kind = w[1]
            elif w[0] == "outline":
                r = Room(name, kind, pairs(w[1:]))
            elif w[0] == "door":
                r.doors.append(tuple(floats(w[1:4])))
            elif w[0] == "wall":
                v = floats(w[1:5])
                r.walls.append(((v[0], v[1]), (v[2], v[3])))
            elif w[0] == "object":
                size = tuple(floats(w[7:9])) if len(w) >= 9 and w[6] == "size" else None
                r.obj(w[1], w[2], float(w[3]), float(w[4]), float(w[5]), size)
            elif w[0] == "group":
                r.groups.append((w[1], w[2], w[3:]))
            elif w[0] == "start":
                r.start = tuple(floats(w[1:4]))
            elif w[0] == "waypoint":
                r.waypoints.append(tuple(floats(w[1:3])))
            elif w[0] == "region":
                region = (w[1], w[2], [])
                r.regions.append(region)
            elif w[0] == "boundary":
                # "boundary (FN ENT) (FN ENT)": the vertices are the froms, in order
                region[2].append((w[1].lstrip("("), w[2].rstrip(")")))
            elif w[0] == "annotation":
                r.anns.append((w[1], w[2], pairs(w[3:])))
    return r

ADDED_TYPES = ["Plant", "Bin", "Bookshelf"]


def anchored(r):
    """Entities a taught region's boundary names."""
    return {ent for _n, _t, verts in r.regions for _fn, ent in verts}


def scale(r, s):
    r.outline = [(x * s, y * s) for x, y in r.outline]
    r.doors = [(x * s, y * s, w) for x, y, w in r.doors]
    r.walls = [((a[0] * s, a[1] * s), (b[0] * s, b[1] * s)) for a, b in r.walls]
    for o in r.objects:
        o["x"], o["y"] = o["x"] * s, o["y"] * s
    r.start = (r.start[0] * s, r.start[1] * s, r.start[2])
    r.waypoints = [(x * s, y * s) for x, y in r.waypoints]
    r.anns = [(t, w, [(x * s, y * s) for x, y in pts]) for t, w, pts in r.anns]


def move(r, dx, dy):
    r.outline = [(x + dx, y + dy) for x, y in r.outline]
    r.doors = [(x + dx, y + dy, w) for x, y, w in r.doors]
    r.walls = [((a[0] + dx, a[1] + dy), (b[0] + dx, b[1] + dy)) for a, b in r.walls]
    for o in r.objects:
        o["x"], o["y"] = o["x"] + dx, o["y"] + dy
    r.start = (r.start[0] + dx, r.start[1] + dy, r.start[2])
    r.waypoints = [(x + dx, y + dy) for x, y in r.waypoints]
    r.anns = [(t, w, [(x + dx, y + dy) for x, y in pts]) for t, w, pts in r.anns]


def remove_some(r, rng):
    keep = anchored(r) | {i for _n, _t, ids in r.groups for i in ids}
    free = [o for o in r.objects if o["id"] not in keep]
    for o in rng.sample(free, min(len(free), rng.randint(0, 3))):
        r.objects.remove(o)


def clear_of_all(r, foot, margin=0.1):
    for o in r.objects:
        other = r.foot(o)
        if any(g.contains(other, p) for p in foot) or any(g.contains(foot, p) for p in other):
            return False
        if min(g.pt_poly_dist(p, other) for p in foot) < margin:
            return False
    return True


def add_some(r, rng, tag):
    x0, y0, x1, y1 = r.bounds()
    for k in range(rng.randint(0, 3)):
        t = rng.choice(ADDED_TYPES)
        for _try in range(40):
            x, y, h = rng.uniform(x0, x1), rng.uniform(y0, y1), rng.choice([0, 90, 180, 270])
            oid = "Added%s%d" % (tag, k)
            r.obj(oid, t, x, y, h)
            foot = r.foot(oid)
            o = r.objects.pop()
            if r.poly_inside(foot) and clear_of_all(r, foot):
                r.objects.append(o)
                break


def variant(base, i, seed):
    rng = random.Random(seed * 1000003 + i)
    r = copy.deepcopy(base)
    name = r.name
    x0, y0, _x1, _y1 = r.bounds()
    move(r, -x0, -y0)
    scale(r, rng.uniform(1.0, 1.25))
    remove_some(r, rng)
    add_some(r, rng, "V")
    vname = "%s-v%04d" % (name, i)
    r = r.transformed(vname, mirror=rng.random() < 0.5, rot=rng.choice([0, 90, 180, 270]))
    move(r, rng.uniform(0, 20), rng.uniform(0, 20))
    r.name = vname
    r.comments.append("variant %d of %s (tools/dataset/gen_library.py)" % (i, name))
    return r


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--count", type=int, required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--seed", type=int, default=1)
    args = ap.parse_args()
    if not 1 <= args.count <= 1024:
        print("gen_library.py: --count: expected 1..1024 (the library's bound)", file=sys.stderr)
        return 2
    os.makedirs(args.out, exist_ok=True)
    for f in os.listdir(args.out):
        if f.endswith(".world"):
            os.remove(os.path.join(args.out, f))
    files = sorted(f for f in os.listdir(WORLDS) if f.endswith(".world"))
    bases = [read_world(os.path.join(WORLDS, f)) for f in files]
    for i in range(args.count):
        r = variant(bases[i % len(bases)], i, args.seed)
        r.write(os.path.join(args.out, r.name + ".world"),
                ["generated by tools/dataset/gen_library.py --seed %d (a variant for scale, not the dataset)" % args.seed])
    return 0


if __name__ == "__main__":
    sys.exit(main())
