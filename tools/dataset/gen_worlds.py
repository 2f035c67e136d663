#!/usr/bin/env python3
"""Writes the dataset, data/worlds/*.world (format: data/README.md).

usage: tools/dataset/gen_worlds.py [--out DIR] [--report]

Each room is laid out by hand in tools/dataset/{classrooms,others}.py in a
design frame; some rooms of the set are other designs turned to another
wall, mirrored, or rotated by an odd angle (everything turns: outline,
objects, tour, annotations). Taught regions are re-encoded for the turned
room with the anchors that name the same points there; for odd angles no
anchor names exactly the same point, and --report shows how far off the
nearest one is. Annotations are drawn per room (people's judgement of the
region, with an unsteady hand), never from the anchor encoding.
Exit status: 0 written, 1 a room failed its checks.
"""
import argparse
import os
import sys
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

import classrooms as C  # noqa: E402
import geom2d as g  # noqa: E402
import flats as F  # noqa: E402
import others as O  # noqa: E402
from room import MIN_CLEAR  # noqa: E402


def seed(name):
    return zlib.crc32(name.encode())


def make(design, name, mirror=False, rot=0.0, note=""):
    r = design(name, seed(name))
    if mirror or rot:
        r = r.transformed(name, mirror=mirror, rot=rot)
    r.name = name
    if note:
        r.comments.append(note)
    return r


ROOMS = [
    # name, design, mirror, rotation (deg), note
    ("classroom-rows16", C.design_rows16, False, 0, "16 desks in 4 rows; front on the left wall"),
    ("classroom-pairs30", C.design_pairs30, False, 90, "30 desks in pairs; front on the bottom wall"),
    ("classroom-u12", C.design_u12, False, 180, "12 desks in a U; front on the right wall"),
    ("classroom-seminar6", C.design_seminar6, False, 270, "6 desks; front on the top wall"),
    ("classroom-hall40", C.design_hall40, False, 0, "40 desks, pillar, cut corner; front on the left wall"),
    ("classroom-islands24", C.design_islands24, False, 180, "24 desks in islands of 4; front on the right wall"),
    ("classroom-pairs30-mirror", C.design_pairs30, True, 90,
     "the mirror image of classroom-pairs30; front on the bottom wall"),
    ("classroom-islands24-mirror", C.design_islands24, True, 0,
     "the mirror image of classroom-islands24, front on the left wall"),
    ("classroom-rows16-rot23", C.design_rows16, False, 23, "classroom-rows16 rotated by 23 degrees"),
    ("classroom-u12-rot325", C.design_u12, False, -35, "classroom-u12's design rotated by -35 degrees"),
    # rooms for perceiving rows (issue 14); rows6 and blocks2 are held out of
    # any tuning of the row perception
    ("classroom-row5", C.design_row5, False, 90, "one row of 5 desks; front on the bottom wall"),
    ("classroom-rows2-bare", C.design_rows2_bare, True, 0, "2 rows of 4 desks, no chairs; front on the right wall"),
    ("classroom-rows3-uneven", C.design_rows3_uneven, False, 270,
     "rows of 5, 4 and 3 desks, the last without chairs; front on the top wall"),
    ("classroom-rows6", C.design_rows6, False, 180, "6 rows of 3 desks in a deep room; front on the right wall"),
    ("classroom-blocks2", C.design_blocks2, False, 0, "two blocks of 3 rows either side of an aisle; front on the left wall"),
    ("studio-corners", O.studio_corners, False, 0, "kitchen, living, sleeping, office in the four corners"),
    ("studio-ell", O.studio_ell, False, 0, "L-shaped studio, bed in the arm of the L"),
    ("studio-long", O.studio_long, False, 90, "long narrow studio, 5.5 x 11 m"),
    ("studio-partition", O.studio_partition, True, 0, "square studio, a partial wall screens the bed"),
    ("meeting-board", O.meeting_board, False, 0, "boardroom, one table, screen on the end wall"),
    ("meeting-long", O.meeting_long, False, 180, "long table of two, screen on the far wall, sofa corner"),
    ("lab-computers", O.lab_computers, False, 0, "computer lab, workstations in an L, meeting table"),
    ("lab-teaching", O.lab_teaching, False, 90, "teaching lab, workstation rows facing a screen"),
    # studios and flats unlike the first four (issue 15); flat-sofa and
    # flat-ell-bare are held out of any tuning of the transfer
    ("studio-nobook", F.studio_nobook, False, 0, "no bookshelf: a cupboard by the desk"),
    ("studio-noarm", F.studio_noarm, False, 0, "no armchair; extra chairs, a plant"),
    ("flat-ell", F.flat_ell, False, 0, "L-shaped, the bed in the arm; no bookshelf"),
    ("studio-big", F.studio_big, False, 180, "more of everything: stools, two armchairs, two bookshelves"),
    ("flat-sofa", F.flat_sofa, False, 0, "held out: no armchair, no wardrobe"),
    ("flat-ell-bare", F.flat_ell_bare, True, 0, "held out: L-shaped, no bookshelf, cupboard, wardrobe or armchair"),
    # more meeting rooms and labs (issue 15); meeting-u and lab-open are held
    # out of any tuning of the transfer
    ("meeting-huddle", O.meeting_huddle, False, 90, "small room, the table pointing at a screen on the short wall"),
    ("meeting-u", O.meeting_u, False, 0, "held out: tables in a U open toward the screen"),
    ("lab-benches", O.lab_benches, True, 0, "science lab, bench rows facing a whiteboard (mirrored top to bottom)"),
    ("lab-open", O.lab_open, False, 270, "held out: two islands of desks, a meeting table, a screen"),
]

REGION_TYPES = {
    "classroom": ["FrontRegion", "BackRegion", "FrontRowsRegion", "BackRowsRegion"],
    "studio": ["KitchenRegion", "LivingRegion", "SleepingRegion", "OfficeRegion"],
}


def check(r):
    """The promises the dataset makes; returns a list of problems."""
    bad = []
    legs = [r.start[:2]] + list(r.waypoints)
    if not r.inside(r.start[:2], 0.0):
        bad.append("start outside")
    clear = min(r.leg_clearance(legs[i], legs[i + 1]) for i in range(len(legs) - 1))
    if clear < MIN_CLEAR:
        bad.append("tour clearance %.3f" % clear)
    for p in legs:
        if not r.inside(p, MIN_CLEAR):
            bad.append("waypoint %s too near a wall" % (p,))
    for o in r.objects:
        if not r.poly_inside(r.foot(o)):
            bad.append("object %s outside the room" % o["id"])
    types = {t for _n, t, _v in r.regions}
    for t in REGION_TYPES.get(r.kind, types):
        if t not in types:
            bad.append("no taught %s" % t)
    for t in types:
        who = {w for at, w, _p in r.anns if at == t}
        if len(who) < 2:
            bad.append("%s has %d annotators" % (t, len(who)))
    for _n, t, verts in r.regions:
        poly = r.region_polygon(verts)
        if len(poly) < 3 or not g.is_simple(poly):
            bad.append("taught %s is not a simple polygon: %s" % (t, poly))
    return bad, clear


def report(r, clear):
    legs = [r.start[:2]] + list(r.waypoints)
    length = sum(g.pt_seg_dist(legs[i], legs[i + 1], legs[i + 1]) for i in range(len(legs) - 1))
    x0, y0, x1, y1 = r.bounds()
    print("%-28s %-9s %5.1f x %4.1f m  objects %3d  waypoints %3d  tour %5.1f m  clearance %.3f m" %
          (r.name, r.kind, x1 - x0, y1 - y0, len(r.objects), len(r.waypoints), length, clear))
    for _n, t, verts in r.regions:
        poly = r.region_polygon(verts)
        ps, rs = [], []
        for at, _w, pts in r.anns:
            if at == t:
                inter, a_taught, a_ann = g.raster_overlap(poly, pts)
                ps.append(inter / a_taught if a_taught else 0)
                rs.append(inter / a_ann if a_ann else 0)
        print("    %-20s taught vs annotators: p %.2f r %.2f" % (t, sum(ps) / len(ps), sum(rs) / len(rs)))
    worst = [x for x in r.anchor_report if x[4] > 1e-6]
    for t, fn, ent, best, err in worst:
        print("    re-encoded %-18s (%s %s) -> (%s %s), %.2f m off" % (t, fn, ent, best, ent, err))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", default=os.path.join(HERE, "..", "..", "data", "worlds"))
    ap.add_argument("--report", action="store_true", help="print per-room figures")
    ap.add_argument("--only", help="write only this room")
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    failed = False
    for name, design, mirror, rot, note in ROOMS:
        if args.only and name != args.only:
            continue
        r = make(design, name, mirror, rot, note)
        bad, clear = check(r)
        if bad:
            failed = True
            print("%s: %s" % (name, "; ".join(bad)), file=sys.stderr)
        if args.report:
            report(r, clear)
        r.write(os.path.join(args.out, name + ".world"),
                ["generated by tools/dataset/gen_worlds.py (edit the generator, not this file)"])
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
