"""Classroom designs. Design frame: the front (whiteboard) wall is x = 0,
students face -x (desk heading 180), the room spans x in [0, L], y in [0, W].
Other fronts, mirror images and odd angles come from Room.transformed().
"""
from room import Room

CHAIR_BACK = 0.58   # desk centre to its chair's centre, towards the back


def rect(L, W):
    return [(0, 0), (L, 0), (L, W), (0, W)]


def desk_rows(r, xs, ys, chairs):
    """Rows of desks facing the front; chairs = 0, 1 or 2 per desk."""
    rows, chairs_of = [], r.meta.setdefault("chairs_of", {})
    n = len([o for o in r.objects if o["type"] == "Desk"])
    c = len([o for o in r.objects if o["type"] == "Chair"])
    for x in xs:
        row = []
        for y in ys:
            n += 1
            d = r.obj("Desk%d" % n, "Desk", x, y, 180)
            row.append(d)
            offs = {0: [], 1: [0.0], 2: [-0.3, 0.3]}[chairs]
            chairs_of[d] = []
            for dy in offs:
                c += 1
                chairs_of[d].append(r.obj("Chair%d" % c, "Chair", x + CHAIR_BACK, y + dy, 180))
        rows.append(row)
    return rows


def front_furniture(r, board_y, teacher_xy, board="Whiteboard", extra=()):
    r.obj("Whiteboard1" if board == "Whiteboard" else "Screen1", board, 0.03 if board == "Whiteboard" else 0.07,
          board_y, 0)
    tx, ty = teacher_xy
    r.obj("TeacherDesk1", "TeacherDesk", tx, ty, 0)
    r.obj("TeacherChair", "Chair", tx - 0.72, ty, 0)
    r.meta["board"] = "Whiteboard1" if board == "Whiteboard" else "Screen1"
    r.meta["teacher"] = "TeacherDesk1"


def with_chairs(r, ids):
    out = list(ids)
    for d in ids:
        out += r.meta["chairs_of"].get(d, [])
    return out


def chair_group(r, name="Group4"):
    """The students' chairs: where the last row's chairs end is where a
    person would start the back of the room."""
    chairs = [c for d in sorted(r.meta["chairs_of"], key=lambda d: int(d[4:])) for c in r.meta["chairs_of"][d]]
    return r.group(name, "Chair", chairs)


def encode(r, all_g, front_g, back_g, back_edge_g=None):
    """The paper's encodings: the front between the board wall and the desks'
    front edge, the back between the last desks (or their chairs) and the
    back wall, and the front / back rows as their groups' extents."""
    b = back_edge_g or all_g
    r.region("CDSR1", "FrontRegion", [("YMaxXFewestFn", "Room"), ("YMinXFewestFn", "Room"),
                                      ("YMinXFewestFn", all_g), ("YMaxXFewestFn", all_g)])
    r.region("CDSR2", "BackRegion", [("YMaxXMostFn", "Room"), ("YMaxXMostFn", b),
                                     ("YMinXMostFn", b), ("YMinXMostFn", "Room")])
    r.region("CDSR3", "FrontRowsRegion", [("YMaxXFewestFn", front_g), ("YMinXFewestFn", front_g),
                                          ("YMinXMostFn", front_g), ("YMaxXMostFn", front_g)])
    r.region("CDSR4", "BackRowsRegion", [("YMaxXFewestFn", back_g), ("YMinXFewestFn", back_g),
                                         ("YMinXMostFn", back_g), ("YMaxXMostFn", back_g)])


def annotate(r, fr, br, back_row_x):
    """Three people's drawings. fr / br: per annotator, the desks that person
    counts as the front / back rows (people disagree about how many rows).
    back_row_x: the last row's x (one person counts it as the back)."""
    desks = [o["id"] for o in r.objects if o["type"] == "Desk"]
    x0, y0, x1, y1 = r.bounds()
    fe = r.bbox(desks)[0]                         # desks' front edge
    be = r.bbox(with_chairs(r, desks))[2]         # last chairs' back edge
    bx = r.bbox([r.meta["board"], r.meta["teacher"]])
    # the front: between the board and the first desks
    r.draw("FrontRegion", "ann1", [(0.12, 0.2), (fe - 0.3, 0.2), (fe - 0.3, y1 - 0.2), (0.12, y1 - 0.2)])
    r.draw("FrontRegion", "ann2", [(0.05, max(0.1, bx[1] - 0.9)), (min(fe - 0.12, bx[2] + 0.7), max(0.1, bx[1] - 0.9)),
                                   (min(fe - 0.12, bx[2] + 0.7), min(y1 - 0.1, bx[3] + 0.9)),
                                   (0.05, min(y1 - 0.1, bx[3] + 0.9))])
    W = y1 - y0
    r.draw("FrontRegion", "ann3", [(0.2, 0.5), (fe - 0.55, 0.75), (fe - 0.05, 0.5 * W), (fe - 0.4, W - 0.6),
                                   (0.15, W - 0.4), (0.06, 0.5 * W)], wobble=0.1)
    # the back: behind the last chairs (one person includes the last row)
    bstart = min(be + 0.25, x1 - 0.7)
    r.draw("BackRegion", "ann1", [(bstart, 0.15), (x1 - 0.1, 0.15), (x1 - 0.1, y1 - 0.15), (bstart, y1 - 0.15)])
    r.draw("BackRegion", "ann2", [(back_row_x, 0.3), (x1 - 0.05, 0.3), (x1 - 0.05, y1 - 0.3), (back_row_x, y1 - 0.3)])
    r.draw("BackRegion", "ann3", [(min(be + 0.05, x1 - 0.5), 0.8), (x1 - 0.25, 0.4), (x1 - 0.2, y1 - 0.3),
                                  (min(be + 0.15, x1 - 0.45), y1 - 0.5)], wobble=0.1)
    for rtype, sets in (("FrontRowsRegion", fr), ("BackRowsRegion", br)):
        b1 = r.bbox(with_chairs(r, sets[0]), 0.15)
        b2 = r.bbox(with_chairs(r, sets[1]), 0.3)
        b3 = r.bbox(sets[2], 0.05)
        r.draw(rtype, "ann1", [(b1[0], b1[1]), (b1[2], b1[1]), (b1[2], b1[3]), (b1[0], b1[3])])
        r.draw(rtype, "ann2", [(b2[0], b2[1]), (b2[2], b2[1]), (b2[2], b2[3]), (b2[0], b2[3])])
        r.draw(rtype, "ann3", [(b3[0] + 0.1, b3[1]), (b3[2], b3[1] + 0.15), (b3[2] - 0.1, b3[3]),
                               (b3[0], b3[3] - 0.2)], wobble=0.1)


def clutter(r, items):
    for oid, otype, x, y, h in items:
        r.obj(oid, otype, x, y, h)


# --- the designs -----------------------------------------------------------

def design_rows16(name, seed):
    """16 single desks in 4 rows of 4 with aisles: the paper's kind of room."""
    L, W = 10.5, 9.5
    r = Room(name, "classroom", rect(L, W), seed)
    r.doors.append((9.0, 0.0, 1.0))
    rows = desk_rows(r, [3.0, 4.6, 6.2, 7.8], [1.6, 3.7, 5.8, 7.9], chairs=1)
    front_furniture(r, 4.75, (1.3, 6.6))
    clutter(r, [("Bin1", "Bin", 0.3, 9.2, 0), ("Cupboard1", "Cupboard", 10.24, 2.0, 180),
                ("Cupboard2", "Cupboard", 10.24, 3.05, 180), ("Bookshelf1", "Bookshelf", 10.3, 7.5, 180),
                ("Bin2", "Bin", 10.3, 9.2, 0)])
    all_d = [d for row in rows for d in row]
    r.group("Group1", "Desk", all_d)
    r.group("Group2", "Desk", rows[0] + rows[1])
    r.group("Group3", "Desk", rows[2] + rows[3])
    encode(r, "Group1", "Group2", "Group3", chair_group(r))
    annotate(r, [rows[0] + rows[1], rows[0], rows[0] + rows[1]], [rows[2] + rows[3], rows[3], rows[2] + rows[3]],
             7.8)
    r.plan_tour((9.0, 0.8, 90))
    return r


def design_pairs30(name, seed):
    """30 desks pushed together in pairs, 3 blocks x 5 rows, two chairs each."""
    L, W = 11.5, 11.2
    r = Room(name, "classroom", rect(L, W), seed)
    r.doors += [(1.0, W, 1.0), (10.4, W, 1.0)]
    rows = desk_rows(r, [3.0, 4.6, 6.2, 7.8, 9.4], [1.6, 2.8, 5.0, 6.2, 8.4, 9.6], chairs=2)
    front_furniture(r, 5.6, (1.4, 2.6))
    clutter(r, [("Bin1", "Bin", 0.3, 0.35, 0), ("Cupboard1", "Cupboard", 11.24, 1.5, 180),
                ("Cupboard2", "Cupboard", 11.24, 2.55, 180), ("Bookshelf1", "Bookshelf", 11.3, 8.5, 180),
                ("Bin2", "Bin", 11.25, 10.9, 0)])
    r.group("Group1", "Desk", [d for row in rows for d in row])
    r.group("Group2", "Desk", rows[0] + rows[1])
    r.group("Group3", "Desk", rows[3] + rows[4])
    encode(r, "Group1", "Group2", "Group3", chair_group(r))
    annotate(r, [rows[0] + rows[1], rows[0] + rows[1] + rows[2], rows[0] + rows[1]],
             [rows[3] + rows[4], rows[2] + rows[3] + rows[4], rows[4]], 9.4)
    r.plan_tour((1.0, 10.5, 270))
    return r


def design_u12(name, seed):
    """12 desks in a U open towards the board: two arms of 4 facing each
    other, a base of 4 facing the front."""
    L, W = 9.2, 8.0
    r = Room(name, "classroom", rect(L, W), seed)
    r.doors.append((8.3, W, 0.9))
    chairs_of = r.meta.setdefault("chairs_of", {})
    arms = ([], [])
    n = c = 0
    for k, (y, h, cy) in enumerate(((1.9, 90, 1.9 - 0.58), (6.1, 270, 6.1 + 0.58))):
        for x in (2.6, 3.8, 5.0, 6.2):
            n += 1
            c += 1
            d = r.obj("Desk%d" % n, "Desk", x, y, h)
            chairs_of[d] = [r.obj("Chair%d" % c, "Chair", x, cy, h)]
            arms[k].append(d)
    base = []
    for y in (2.2, 3.4, 4.6, 5.8):
        n += 1
        c += 1
        d = r.obj("Desk%d" % n, "Desk", 7.3, y, 180)
        chairs_of[d] = [r.obj("Chair%d" % c, "Chair", 7.3 + 0.58, y, 180)]
        base.append(d)
    front_furniture(r, 4.0, (1.2, 4.0))
    clutter(r, [("Cupboard1", "Cupboard", 8.94, 0.8, 180), ("Bookshelf1", "Bookshelf", 1.0, 7.8, 270),
                ("Bin1", "Bin", 0.3, 0.3, 0), ("Bin2", "Bin", 8.95, 7.1, 0)])
    r.group("Group1", "Desk", arms[0] + arms[1] + base)
    front = arms[0][:2] + arms[1][:2]
    r.group("Group2", "Desk", front)
    r.group("Group3", "Desk", base)
    encode(r, "Group1", "Group2", "Group3", chair_group(r))
    annotate(r, [front, arms[0][:3] + arms[1][:3], [arms[0][0], arms[1][0]]],
             [base, base + [arms[0][3], arms[1][3]], base], 7.3)
    r.plan_tour((8.3, 7.3, 270))
    return r


def design_seminar6(name, seed):
    """A small seminar room: 6 desks in 2 rows of 3 pushed together."""
    L, W = 7.0, 6.0
    r = Room(name, "classroom", rect(L, W), seed)
    r.doors.append((6.0, 0.0, 0.9))
    rows = desk_rows(r, [2.8, 4.4], [1.8, 3.0, 4.2], chairs=2)
    front_furniture(r, 3.0, (1.3, 4.9))
    clutter(r, [("Bin1", "Bin", 0.3, 0.3, 0), ("Cupboard1", "Cupboard", 6.74, 1.6, 180),
                ("Bookshelf1", "Bookshelf", 6.8, 5.0, 180)])
    r.group("Group1", "Desk", rows[0] + rows[1])
    r.group("Group2", "Desk", rows[0])
    r.group("Group3", "Desk", rows[1])
    encode(r, "Group1", "Group2", "Group3", chair_group(r))
    annotate(r, [rows[0], rows[0], rows[0]], [rows[1], rows[1], rows[1]], 4.4)
    r.plan_tour((6.0, 0.7, 90))
    return r


def design_hall40(name, seed):
    """40 desks in 7 tight rows of pairs; a pillar juts from the side wall
    and the back corner is cut off, so the outline is not a rectangle."""
    L, W = 12.0, 11.4
    outline = [(0, 0), (6.0, 0), (6.0, 0.45), (6.5, 0.45), (6.5, 0), (L, 0), (L, 10.0), (10.6, W), (0, W)]
    r = Room(name, "classroom", outline, seed)
    r.doors += [(0.0, 10.7, 0.9), (9.0, W, 1.0)]
    xs = [2.6 + 1.25 * k for k in range(7)]
    rows = desk_rows(r, xs[:6], [1.65, 2.85, 5.1, 6.3, 8.55, 9.75], chairs=2)
    rows += desk_rows(r, xs[6:], [1.65, 2.85, 5.1, 6.3], chairs=2)
    front_furniture(r, 5.7, (1.3, 2.4))
    clutter(r, [("Bin1", "Bin", 0.3, 0.3, 0), ("Cupboard1", "Cupboard", 11.74, 0.65, 180),
                ("Cupboard2", "Cupboard", 11.74, 1.7, 180), ("Bookshelf1", "Bookshelf", 0.2, 8.5, 0),
                ("Bin2", "Bin", 11.75, 8.9, 0)])
    r.group("Group1", "Desk", [d for row in rows for d in row])
    r.group("Group2", "Desk", rows[0] + rows[1] + rows[2])
    r.group("Group3", "Desk", rows[4] + rows[5] + rows[6])
    encode(r, "Group1", "Group2", "Group3", chair_group(r))
    annotate(r, [rows[0] + rows[1] + rows[2], rows[0] + rows[1], rows[0] + rows[1] + rows[2]],
             [rows[4] + rows[5] + rows[6], rows[5] + rows[6], rows[3] + rows[4] + rows[5] + rows[6]], xs[6])
    r.plan_tour((0.8, 10.3, 0))
    return r


def design_islands24(name, seed):
    """24 desks in 6 islands of 4: students face each other, sideways to the
    board, so no desk points at the front."""
    L, W = 11.0, 10.3
    r = Room(name, "classroom", rect(L, W), seed)
    r.doors.append((9.8, W, 0.9))
    chairs_of = r.meta.setdefault("chairs_of", {})
    islands = {}
    n = c = 0
    for xc in (4.0, 7.6):
        for yc in (1.95, 5.15, 8.35):
            isl = []
            for side, h in ((-1, 90), (1, 270)):
                for dx in (-0.6, 0.6):
                    n += 1
                    c += 1
                    d = r.obj("Desk%d" % n, "Desk", xc + dx, yc + side * 0.3, h)
                    chairs_of[d] = [r.obj("Chair%d" % c, "Chair", xc + dx, yc + side * 0.88, h)]
                    isl.append(d)
            islands[(xc, yc)] = isl
    front_furniture(r, 5.15, (1.4, 7.6))
    clutter(r, [("Cupboard1", "Cupboard", 10.74, 1.5, 180), ("Cupboard2", "Cupboard", 10.74, 2.55, 180),
                ("Bookshelf1", "Bookshelf", 10.8, 8.3, 180), ("Bin1", "Bin", 0.3, 0.3, 0),
                ("Bin2", "Bin", 10.75, 9.3, 0)])
    front = [d for k in sorted(islands) if k[0] == 4.0 for d in islands[k]]
    back = [d for k in sorted(islands) if k[0] == 7.6 for d in islands[k]]
    r.group("Group1", "Desk", front + back)
    r.group("Group2", "Desk", front)
    r.group("Group3", "Desk", back)
    encode(r, "Group1", "Group2", "Group3")
    annotate(r, [front, front, front], [back, back, back], 7.6)
    r.plan_tour((9.8, 9.6, 270))
    return r


# --- rooms for perceiving rows (issue 14): one to six rows, rows of
# different lengths, desks with and without chairs, two blocks ------------

def rows_of(r, spec):
    """spec: per row (x, [y...], chairs): rows of different lengths."""
    return [desk_rows(r, [x], ys, chairs)[0] for x, ys, chairs in spec]


def taught_rows(r, rows, nfront, nback, fr, br):
    """Groups and encodings as the other rooms: front rows = the first
    nfront rows, back rows = the last nback; fr / br the annotators' sets."""
    r.group("Group1", "Desk", [d for row in rows for d in row])
    r.group("Group2", "Desk", [d for row in rows[:nfront] for d in row])
    r.group("Group3", "Desk", [d for row in rows[len(rows) - nback:] for d in row])
    chairs = chair_group(r) if r.meta["chairs_of"] and any(r.meta["chairs_of"].values()) else None
    encode(r, "Group1", "Group2", "Group3", chairs)
    annotate(r, fr, br, max(o["x"] for o in r.objects if o["type"] == "Desk"))


def design_row5(name, seed):
    """One row of 5 desks with chairs: the front rows and the back rows are
    the same row."""
    L, W = 6.5, 8.0
    r = Room(name, "classroom", rect(L, W), seed)
    r.doors.append((5.6, 0.0, 0.9))
    rows = rows_of(r, [(3.0, [1.4, 2.7, 4.0, 5.3, 6.6], 1)])
    front_furniture(r, 4.0, (1.3, 6.7))
    clutter(r, [("Bin1", "Bin", 0.3, 0.3, 0), ("Cupboard1", "Cupboard", 6.24, 3.0, 180)])
    taught_rows(r, rows, 1, 1, [rows[0]] * 3, [rows[0]] * 3)
    r.plan_tour((5.6, 0.7, 90))
    return r


def design_rows2_bare(name, seed):
    """Two rows of 4 desks and no chairs (cleared for an exam)."""
    L, W = 7.5, 7.2
    r = Room(name, "classroom", rect(L, W), seed)
    r.doors.append((6.6, 0.0, 0.9))
    rows = rows_of(r, [(2.8, [1.5, 2.9, 4.3, 5.7], 0), (4.6, [1.5, 2.9, 4.3, 5.7], 0)])
    front_furniture(r, 3.6, (1.2, 6.3))
    clutter(r, [("Bin1", "Bin", 7.2, 6.9, 0), ("Bookshelf1", "Bookshelf", 7.3, 2.0, 180)])
    taught_rows(r, rows, 1, 1, [rows[0]] * 3, [rows[1]] * 3)
    r.plan_tour((6.6, 0.7, 90))
    return r


def design_rows3_uneven(name, seed):
    """Three rows of 5, 4 and 3 desks; the last row has no chairs."""
    L, W = 8.6, 8.6
    r = Room(name, "classroom", rect(L, W), seed)
    r.doors.append((7.7, 0.0, 0.9))
    rows = rows_of(r, [(3.0, [1.5, 2.9, 4.3, 5.7, 7.1], 1), (4.6, [2.2, 3.6, 5.0, 6.4], 1),
                       (6.2, [2.9, 4.3, 5.7], 0)])
    front_furniture(r, 4.3, (1.3, 7.6))
    clutter(r, [("Bin1", "Bin", 0.3, 0.3, 0), ("Cupboard1", "Cupboard", 8.34, 5.0, 180),
                ("Cupboard2", "Cupboard", 8.34, 6.05, 180)])
    taught_rows(r, rows, 1, 1, [rows[0], rows[0] + rows[1], rows[0]], [rows[2], rows[2], rows[1] + rows[2]])
    r.plan_tour((7.7, 0.7, 90))
    return r


def design_rows6(name, seed):
    """A deep room: six rows of 3 desks with chairs."""
    L, W = 13.0, 6.6
    r = Room(name, "classroom", rect(L, W), seed)
    r.doors.append((12.0, 0.0, 1.0))
    xs = [2.8 + 1.6 * k for k in range(6)]
    rows = desk_rows(r, xs, [1.6, 3.3, 5.0], chairs=1)
    front_furniture(r, 3.3, (1.3, 5.6))
    clutter(r, [("Bin1", "Bin", 0.3, 0.3, 0), ("Bookshelf1", "Bookshelf", 12.8, 4.6, 180),
                ("Bin2", "Bin", 12.75, 6.3, 0)])
    taught_rows(r, rows, 3, 3, [rows[0] + rows[1] + rows[2], rows[0] + rows[1], rows[0] + rows[1] + rows[2]],
                [rows[3] + rows[4] + rows[5], rows[4] + rows[5], rows[3] + rows[4] + rows[5]])
    r.plan_tour((12.0, 0.8, 90))
    return r


def design_blocks2(name, seed):
    """Two blocks of desks either side of a central aisle, 3 rows each; the
    right block's rows are one desk shorter."""
    L, W = 9.0, 11.0
    r = Room(name, "classroom", rect(L, W), seed)
    r.doors.append((8.0, 0.0, 1.0))
    rows = rows_of(r, [(3.0 + 1.6 * k, [1.4, 2.7, 4.0] + [6.4, 7.7], 1) for k in range(3)])
    front_furniture(r, 5.2, (1.3, 9.4))
    clutter(r, [("Bin1", "Bin", 0.3, 0.3, 0), ("Cupboard1", "Cupboard", 8.74, 2.0, 180),
                ("Bookshelf1", "Bookshelf", 8.8, 9.0, 180)])
    taught_rows(r, rows, 1, 1, [rows[0], rows[0], rows[0] + rows[1]], [rows[2], rows[1] + rows[2], rows[2]])
    r.plan_tour((8.0, 0.8, 90))
    return r
