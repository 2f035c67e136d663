"""Studio apartments, meeting rooms and labs: each laid out by hand.

Annotations: for every region a zone as I judge a person would see it, and
three people's versions of it (ann1 a little inside it, ann2 a little
beyond it, ann3 their own shape), drawn with an unsteady hand.
"""
from room import Room, TYPES


def at_wall(r, oid, otype, wall, along, facing_in=True, size=None, at=None, gap=0.02):
    """An object against a wall, its back to it (facing_in) or its user
    facing the wall (a desk: facing_in=False)."""
    d = size[0] if size else TYPES[otype][0]
    x0, y0, x1, y1 = r.bounds()
    if wall == "bottom":
        c, h = (along, (y0 if at is None else at) + gap + d / 2), 90
    elif wall == "top":
        c, h = (along, (y1 if at is None else at) - gap - d / 2), 270
    elif wall == "left":
        c, h = ((x0 if at is None else at) + gap + d / 2, along), 0
    else:
        c, h = ((x1 if at is None else at) - gap - d / 2, along), 180
    if not facing_in:
        h = (h + 180) % 360
    return r.obj(oid, otype, c[0], c[1], h, size)


def zones(r, spec):
    """spec: region type -> (rect x0 y0 x1 y1, ann3 polygon[, ann2 polygon
    when that person reads the region differently])."""
    X0, Y0, X1, Y1 = r.bounds()
    for rtype, (rect, alt, *other) in spec.items():
        x0, y0, x1, y1 = rect
        r.draw(rtype, "ann1", [(x0 + 0.1, y0 + 0.1), (x1 - 0.1, y0 + 0.1), (x1 - 0.1, y1 - 0.1), (x0 + 0.1, y1 - 0.1)])
        # a person who draws generously: 0.2 m beyond the zone, but not
        # through a wall
        gx0, gy0, gx1, gy1 = x0, y0, x1, y1
        for side in range(4):
            t = [gx0, gy0, gx1, gy1]
            t[side] += -0.2 if side < 2 else 0.2
            t = [max(X0 + 0.05, t[0]), max(Y0 + 0.05, t[1]), min(X1 - 0.05, t[2]), min(Y1 - 0.05, t[3])]
            if r.poly_inside([(t[0], t[1]), (t[2], t[1]), (t[2], t[3]), (t[0], t[3])]):
                gx0, gy0, gx1, gy1 = t
        g = [(gx0, gy0), (gx1, gy0), (gx1, gy1), (gx0, gy1)]
        r.draw(rtype, "ann2", other[0] if other else g)
        r.draw(rtype, "ann3", alt, wobble=0.1)


def studio_corners(name, seed):
    """8 x 6 m: kitchen along the top-left wall with a dining table, living
    top right, bed bottom right, desk in the bottom-left corner."""
    r = Room(name, "studio", [(0, 0), (8, 0), (8, 6), (0, 6)], seed)
    r.doors.append((3.0, 0.0, 0.9))
    at_wall(r, "Fridge1", "Fridge", "top", 0.4)
    at_wall(r, "KitchenCounter1", "KitchenCounter", "top", 1.3, size=(0.6, 1.2))
    at_wall(r, "Sink1", "Sink", "top", 2.3)
    at_wall(r, "Stove1", "Stove", "top", 3.0)
    at_wall(r, "KitchenCounter2", "KitchenCounter", "top", 3.9, size=(0.6, 1.2))
    r.obj("DiningTable1", "DiningTable", 2.4, 3.9, 90)
    r.obj("Chair1", "Chair", 2.0, 3.0, 90)
    r.obj("Chair2", "Chair", 2.8, 3.0, 90)
    at_wall(r, "TV1", "TV", "top", 6.6)
    r.obj("CoffeeTable1", "CoffeeTable", 6.6, 4.45, 270)
    r.obj("Sofa1", "Sofa", 6.6, 3.3, 90)
    r.obj("Armchair1", "Armchair", 5.0, 4.45, 0)
    r.obj("Bin1", "Bin", 5.0, 5.78, 0)
    r.obj("Bed1", "Bed", 6.98, 1.1, 180)
    at_wall(r, "Nightstand1", "Nightstand", "right", 2.05)
    at_wall(r, "Wardrobe1", "Wardrobe", "bottom", 4.6)
    at_wall(r, "OfficeDesk1", "OfficeDesk", "left", 1.6, facing_in=False)
    r.obj("OfficeChair1", "OfficeChair", 1.25, 1.6, 180)
    at_wall(r, "Bookshelf1", "Bookshelf", "bottom", 1.5)
    r.region("CDSR1", "KitchenRegion", [("XMinYMostFn", "Room"), ("XMaxYMostFn", "KitchenCounter2"),
                                        ("XMaxYFewestFn", "KitchenCounter2"), ("XMaxYFewestFn", "DiningTable1"),
                                        ("XMinYFewestFn", "DiningTable1"), ("YMaxXFewestFn", "OfficeDesk1")])
    r.region("CDSR2", "LivingRegion", [("XMaxYMostFn", "Room"), ("XMaxYMostFn", "Nightstand1"),
                                       ("XMinYFewestFn", "Sofa1"), ("XMinYFewestFn", "Armchair1"),
                                       ("XMinYMostFn", "Armchair1"), ("XMaxYMostFn", "Bin1")])
    r.region("CDSR3", "SleepingRegion", [("XMaxYFewestFn", "Room"), ("XMaxYMostFn", "Nightstand1"),
                                         ("XMinYMostFn", "Nightstand1"), ("XMinYMostFn", "Bed1"),
                                         ("XMinYMostFn", "Wardrobe1"), ("XMinYFewestFn", "Wardrobe1")])
    r.region("CDSR4", "OfficeRegion", [("XMinYFewestFn", "Room"), ("XMaxYFewestFn", "Bookshelf1"),
                                       ("XMaxYMostFn", "Bookshelf1"), ("XMaxYMostFn", "OfficeChair1"),
                                       ("XMinYMostFn", "OfficeDesk1")])
    zones(r, {
        # ann2: the kitchen is the counters, the dining table is not in it
        "KitchenRegion": ((0.0, 3.0, 4.7, 6.0), [(0.1, 5.9), (4.7, 5.9), (4.6, 4.9), (3.6, 3.0), (0.3, 2.9)],
                          [(0.05, 4.6), (4.7, 4.6), (4.7, 5.95), (0.05, 5.95)]),
        "LivingRegion": ((4.6, 2.5, 8.0, 6.0), [(4.3, 3.9), (5.5, 2.7), (7.9, 2.5), (7.9, 5.9), (4.4, 5.3)]),
        # ann2: the wardrobe belongs to the bedroom
        "SleepingRegion": ((5.5, 0.0, 8.0, 2.5), [(5.3, 0.1), (7.9, 0.1), (7.9, 2.2), (5.5, 2.4)],
                           [(3.9, 0.05), (7.95, 0.05), (7.95, 2.5), (3.9, 1.2)]),
        "OfficeRegion": ((0.0, 0.0, 2.3, 2.8), [(0.1, 0.1), (2.1, 0.1), (2.3, 1.8), (1.2, 2.9), (0.1, 2.8)]),
    })
    r.plan_tour((3.0, 0.8, 90))
    return r


def studio_ell(name, seed):
    """An L-shaped studio: the bed in the arm of the L, the kitchen along the
    left wall, sofa and TV in the middle, the desk against the bottom wall."""
    r = Room(name, "studio", [(0, 0), (9, 0), (9, 4.5), (6, 4.5), (6, 7), (0, 7)], seed)
    r.doors.append((1.2, 0.0, 0.9))
    at_wall(r, "Fridge1", "Fridge", "left", 6.6)
    at_wall(r, "KitchenCounter1", "KitchenCounter", "left", 5.4)
    at_wall(r, "Stove1", "Stove", "left", 4.2)
    at_wall(r, "Sink1", "Sink", "left", 3.5)
    at_wall(r, "KitchenCounter2", "KitchenCounter", "left", 2.5, size=(0.6, 1.2))
    r.obj("DiningTable1", "DiningTable", 2.2, 4.6, 0)
    at_wall(r, "TV1", "TV", "top", 4.0)
    r.obj("CoffeeTable1", "CoffeeTable", 4.0, 5.55, 270)
    r.obj("Sofa1", "Sofa", 4.0, 4.4, 90)
    r.obj("Armchair1", "Armchair", 5.45, 5.6, 180)
    at_wall(r, "OfficeDesk1", "OfficeDesk", "bottom", 4.0, facing_in=False)
    r.obj("OfficeChair1", "OfficeChair", 4.0, 1.25, 270)
    at_wall(r, "Bookshelf1", "Bookshelf", "bottom", 2.5)
    r.obj("Bed1", "Bed", 7.98, 1.9, 180)
    at_wall(r, "Wardrobe1", "Wardrobe", "top", 8.2, at=4.5)
    at_wall(r, "Nightstand1", "Nightstand", "right", 0.9)
    r.obj("Bin1", "Bin", 6.4, 0.2, 90)
    r.region("CDSR1", "SleepingRegion", [("YMinXMostFn", "Room"), ("YMaxXMostFn", "Room"),
                                         ("XMinYMostFn", "Wardrobe1"), ("XMinYMostFn", "Bed1"),
                                         ("XMinYFewestFn", "Bed1"), ("XMinYFewestFn", "Bin1")])
    r.region("CDSR2", "KitchenRegion", [("YMaxXFewestFn", "Room"), ("XMinYMostFn", "TV1"),
                                        ("XMaxYMostFn", "DiningTable1"), ("XMaxYFewestFn", "DiningTable1"),
                                        ("XMaxYFewestFn", "KitchenCounter2"), ("XMinYFewestFn", "KitchenCounter2")])
    r.region("CDSR3", "LivingRegion", [("XMaxYMostFn", "Room"), ("XMaxYFewestFn", "Armchair1"),
                                       ("XMaxYFewestFn", "Sofa1"), ("XMinYFewestFn", "Sofa1"),
                                       ("XMaxYMostFn", "DiningTable1"), ("XMinYMostFn", "TV1")])
    r.region("CDSR4", "OfficeRegion", [("XMinYFewestFn", "Bookshelf1"), ("XMaxYFewestFn", "OfficeDesk1"),
                                       ("XMaxYMostFn", "OfficeDesk1"), ("XMaxYMostFn", "OfficeChair1"),
                                       ("XMinYMostFn", "OfficeChair1"), ("XMinYMostFn", "Bookshelf1")])
    zones(r, {
        "KitchenRegion": ((0.0, 1.8, 3.0, 7.0), [(0.1, 1.7), (1.6, 1.8), (3.0, 3.6), (3.0, 5.8), (2.0, 6.9), (0.1, 6.9)],
                          [(0.05, 1.8), (1.5, 1.8), (1.5, 6.95), (0.05, 6.95)]),
        "LivingRegion": ((2.9, 3.6, 5.95, 7.0), [(2.8, 4.0), (5.5, 3.5), (5.9, 4.4), (5.9, 6.9), (3.1, 6.9)]),
        "SleepingRegion": ((6.2, 0.0, 9.0, 4.45), [(6.1, 0.3), (8.9, 0.1), (8.9, 4.35), (7.0, 4.35), (6.3, 3.0)]),
        "OfficeRegion": ((1.9, 0.0, 5.2, 2.0), [(2.0, 0.1), (5.3, 0.1), (5.1, 1.8), (3.0, 2.2)]),
    })
    r.plan_tour((1.2, 0.8, 90))
    return r


def studio_long(name, seed):
    """A long narrow studio, 11 x 5.5 m: kitchen at one end, bed at the
    other, an armchair at an angle, the desk under the window."""
    r = Room(name, "studio", [(0, 0), (11, 0), (11, 5.5), (0, 5.5)], seed)
    r.doors.append((3.6, 0.0, 0.9))
    at_wall(r, "Fridge1", "Fridge", "left", 4.9)
    at_wall(r, "KitchenCounter1", "KitchenCounter", "left", 4.0, size=(0.6, 1.2))
    at_wall(r, "Sink1", "Sink", "left", 3.0)
    at_wall(r, "Stove1", "Stove", "left", 2.3)
    at_wall(r, "KitchenCounter2", "KitchenCounter", "left", 1.4, size=(0.6, 1.2))
    r.obj("DiningTable1", "DiningTable", 2.2, 2.9, 0)
    r.obj("Chair1", "Chair", 1.3, 2.9, 0)
    r.obj("Chair2", "Chair", 3.1, 2.9, 180)
    r.obj("Bin1", "Bin", 0.9, 0.2, 90)
    r.obj("Sofa1", "Sofa", 5.6, 0.95, 90)
    at_wall(r, "TV1", "TV", "top", 5.6)
    r.obj("CoffeeTable1", "CoffeeTable", 5.6, 2.4, 90)
    r.obj("Armchair1", "Armchair", 4.3, 4.3, -30)
    at_wall(r, "OfficeDesk1", "OfficeDesk", "top", 7.6, facing_in=False)
    r.obj("OfficeChair1", "OfficeChair", 7.6, 4.15, 90)
    at_wall(r, "Bookshelf1", "Bookshelf", "top", 8.95)
    r.obj("Bed1", "Bed", 9.98, 1.5, 180)
    at_wall(r, "Wardrobe1", "Wardrobe", "right", 4.3)
    at_wall(r, "Nightstand1", "Nightstand", "right", 2.5)
    r.region("CDSR1", "KitchenRegion", [("YMaxXFewestFn", "Room"), ("XMaxYMostFn", "Chair2"),
                                        ("XMaxYFewestFn", "Chair2"), ("XMaxYFewestFn", "DiningTable1"),
                                        ("XMaxYFewestFn", "KitchenCounter2"), ("XMinYFewestFn", "KitchenCounter2")])
    r.region("CDSR2", "LivingRegion", [("XMinYMostFn", "TV1"), ("XMaxYMostFn", "TV1"),
                                       ("XMinYFewestFn", "OfficeChair1"), ("XMaxYFewestFn", "Sofa1"),
                                       ("XMinYFewestFn", "Sofa1"), ("XMinYFewestFn", "Armchair1"),
                                       ("XMinYMostFn", "Armchair1")])
    r.region("CDSR3", "OfficeRegion", [("XMinYMostFn", "OfficeDesk1"), ("XMaxYMostFn", "Bookshelf1"),
                                       ("XMaxYFewestFn", "Bookshelf1"), ("XMaxYFewestFn", "OfficeChair1"),
                                       ("XMinYFewestFn", "OfficeChair1"), ("XMinYFewestFn", "OfficeDesk1")])
    r.region("CDSR4", "SleepingRegion", [("XMaxYFewestFn", "Room"), ("XMaxYMostFn", "Wardrobe1"),
                                         ("XMinYMostFn", "Wardrobe1"), ("XMinYMostFn", "Bed1"),
                                         ("XMinYFewestFn", "Bed1")])
    zones(r, {
        "KitchenRegion": ((0.0, 0.5, 3.8, 5.5), [(0.1, 0.4), (2.2, 0.5), (3.8, 2.0), (3.7, 4.2), (2.5, 5.4), (0.1, 5.4)],
                          [(0.05, 0.6), (1.0, 0.6), (1.0, 5.45), (0.05, 5.45)]),
        "LivingRegion": ((3.8, 0.2, 6.8, 5.5), [(3.6, 2.5), (4.4, 0.3), (6.7, 0.3), (6.6, 3.5), (6.3, 5.4), (4.6, 5.4)]),
        "OfficeRegion": ((6.6, 3.4, 9.6, 5.5), [(6.5, 5.4), (9.6, 5.4), (9.0, 4.2), (7.7, 3.4), (6.6, 3.9)]),
        # ann2: the bed and what is round it, not the wardrobe
        "SleepingRegion": ((8.6, 0.0, 11.0, 5.0), [(8.8, 0.3), (10.9, 0.1), (10.9, 5.3), (9.9, 5.0), (8.7, 2.8)],
                           [(8.5, 0.05), (10.95, 0.05), (10.95, 3.0), (8.5, 3.0)]),
    })
    r.plan_tour((3.6, 0.8, 90))
    return r


def studio_partition(name, seed):
    """A square studio with a partial wall hiding the bed; kitchen in an L
    in one corner, the living area facing a TV on the opposite wall."""
    r = Room(name, "studio", [(0, 0), (7.5, 0), (7.5, 7.5), (0, 7.5)], seed)
    r.doors.append((0.0, 3.2, 0.9))
    r.walls.append(((4.5, 7.5), (4.5, 5.0)))
    r.obj("Bed1", "Bed", 6.0, 6.48, 270)
    at_wall(r, "Nightstand1", "Nightstand", "top", 7.1)
    at_wall(r, "Wardrobe1", "Wardrobe", "right", 4.3)
    at_wall(r, "Fridge1", "Fridge", "bottom", 0.4)
    at_wall(r, "KitchenCounter1", "KitchenCounter", "bottom", 1.3, size=(0.6, 1.2))
    at_wall(r, "Stove1", "Stove", "bottom", 2.2)
    at_wall(r, "Sink1", "Sink", "bottom", 2.9)
    at_wall(r, "KitchenCounter2", "KitchenCounter", "left", 1.4, size=(0.6, 1.2))
    r.obj("DiningTable1", "DiningTable", 2.4, 2.3, 90)
    at_wall(r, "TV1", "TV", "bottom", 5.6)
    r.obj("CoffeeTable1", "CoffeeTable", 5.6, 1.5, 90)
    r.obj("Sofa1", "Sofa", 5.6, 2.75, 270)
    r.obj("Armchair1", "Armchair", 7.0, 1.5, 180)
    at_wall(r, "OfficeDesk1", "OfficeDesk", "left", 5.6, facing_in=False)
    r.obj("OfficeChair1", "OfficeChair", 1.25, 5.6, 180)
    at_wall(r, "Bookshelf1", "Bookshelf", "top", 2.0)
    r.obj("Bin1", "Bin", 4.2, 7.28, 0)
    r.region("CDSR1", "SleepingRegion", [("YMaxXMostFn", "Room"), ("XMaxYFewestFn", "Wardrobe1"),
                                         ("XMinYFewestFn", "Wardrobe1"), ("XMinYFewestFn", "Bed1"),
                                         ("XMinYMostFn", "Bed1")])
    r.region("CDSR2", "KitchenRegion", [("XMinYFewestFn", "Room"), ("XMaxYFewestFn", "Sink1"),
                                        ("XMaxYMostFn", "Sink1"), ("XMaxYMostFn", "DiningTable1"),
                                        ("XMinYMostFn", "DiningTable1"), ("XMinYMostFn", "KitchenCounter2")])
    r.region("CDSR3", "LivingRegion", [("XMaxYFewestFn", "Room"), ("XMaxYMostFn", "Armchair1"),
                                       ("XMaxYMostFn", "Sofa1"), ("XMinYMostFn", "Sofa1"),
                                       ("XMinYFewestFn", "Sofa1"), ("XMinYFewestFn", "TV1")])
    r.region("CDSR4", "OfficeRegion", [("YMaxXFewestFn", "Room"), ("XMaxYMostFn", "Bookshelf1"),
                                       ("XMaxYFewestFn", "Bookshelf1"), ("XMaxYFewestFn", "OfficeChair1"),
                                       ("XMinYFewestFn", "OfficeDesk1")])
    zones(r, {
        "SleepingRegion": ((4.6, 4.0, 7.5, 7.5), [(4.6, 5.0), (6.7, 3.6), (7.4, 3.6), (7.4, 7.4), (4.6, 7.4)]),
        "KitchenRegion": ((0.0, 0.0, 3.6, 3.1), [(0.1, 0.1), (3.8, 0.1), (3.5, 3.0), (1.0, 3.3), (0.1, 2.4)],
                          [(0.05, 0.05), (3.5, 0.05), (3.5, 1.3), (1.0, 1.3), (1.0, 2.3), (0.05, 2.3)]),
        "LivingRegion": ((4.2, 0.0, 7.5, 3.5), [(4.0, 0.2), (7.4, 0.1), (7.4, 3.2), (6.0, 3.6), (4.2, 3.4)]),
        "OfficeRegion": ((0.0, 4.3, 2.8, 7.5), [(0.1, 4.1), (1.9, 4.3), (2.8, 6.3), (2.6, 7.4), (0.1, 7.4)]),
    })
    r.plan_tour((0.8, 3.2, 0))
    return r


def chairs_around(r, start, xs, y_low, y_high):
    ids = []
    n = start
    for y, h in ((y_low, 90), (y_high, 270)):
        for x in xs:
            n += 1
            ids.append(r.obj("OfficeChair%d" % n, "OfficeChair", x, y, h))
    return ids


def meeting_board(name, seed):
    """A boardroom: one table with seven chairs, a projector screen on the
    end wall and a lectern beside it."""
    r = Room(name, "meeting", [(0, 0), (8, 0), (8, 6), (0, 6)], seed)
    r.doors.append((7.0, 0.0, 0.9))
    r.obj("Screen1", "ProjectorScreen", 0.07, 3.0, 0)
    r.obj("Lectern1", "Lectern", 0.8, 4.8, 0)
    r.obj("MeetingTable1", "MeetingTable", 4.6, 3.0, 90)
    chairs = chairs_around(r, 0, (3.7, 4.6, 5.5), 2.0, 4.0)
    chairs.append(r.obj("OfficeChair7", "OfficeChair", 6.5, 3.0, 180))
    at_wall(r, "Whiteboard1", "Whiteboard", "top", 2.0)
    at_wall(r, "Cupboard1", "Cupboard", "right", 4.8)
    r.obj("Plant1", "Plant", 0.3, 5.7, 0)
    r.obj("Bin1", "Bin", 7.75, 0.6, 0)
    r.group("Group1", "OfficeChair", chairs)
    r.region("CDSR1", "PresentationRegion", [("YMaxXFewestFn", "Room"), ("YMinXFewestFn", "Room"),
                                             ("YMinXFewestFn", "Group1"), ("YMaxXFewestFn", "Group1")])
    r.region("CDSR2", "MeetingRegion", [("YMinXFewestFn", "Group1"), ("XMaxYFewestFn", "Group1"),
                                        ("YMinXMostFn", "Group1"), ("YMaxXMostFn", "Group1"),
                                        ("XMaxYMostFn", "Group1"), ("YMaxXFewestFn", "Group1")])
    zones(r, {
        # ann2: where the speaker stands, by the screen
        "PresentationRegion": ((0.0, 0.7, 2.7, 5.3), [(0.1, 0.5), (2.9, 1.5), (2.9, 4.5), (0.1, 5.6)],
                               [(0.05, 1.5), (2.2, 1.5), (2.2, 4.5), (0.05, 4.5)]),
        "MeetingRegion": ((3.0, 1.4, 7.1, 4.6), [(3.3, 1.6), (6.2, 1.6), (7.0, 2.6), (7.0, 3.4), (6.2, 4.4), (3.3, 4.4)]),
    })
    r.plan_tour((7.0, 0.8, 90))
    return r


def meeting_long(name, seed):
    """A long meeting table of two, twelve chairs, the screen at the far end
    and a sofa corner that is neither region."""
    r = Room(name, "meeting", [(0, 0), (10, 0), (10, 7), (0, 7)], seed)
    r.doors += [(8.5, 7.0, 1.0), (6.0, 0.0, 0.9)]
    r.obj("MeetingTable1", "MeetingTable", 3.6, 3.5, 90)
    r.obj("MeetingTable2", "MeetingTable", 6.6, 3.5, 90)
    chairs = chairs_around(r, 0, (2.6, 3.6, 4.6, 5.6, 6.6, 7.6), 2.5, 4.5)
    at_wall(r, "Screen1", "ProjectorScreen", "right", 3.5)
    r.obj("Lectern1", "Lectern", 9.1, 1.6, 180)
    at_wall(r, "Whiteboard1", "Whiteboard", "left", 3.5)
    at_wall(r, "Sofa1", "Sofa", "bottom", 1.6)
    r.obj("CoffeeTable1", "CoffeeTable", 1.6, 1.4, 90)
    at_wall(r, "Cupboard1", "Cupboard", "top", 5.0)
    at_wall(r, "Cupboard2", "Cupboard", "top", 6.05)
    r.obj("Plant1", "Plant", 9.7, 6.7, 0)
    r.obj("Bin1", "Bin", 0.3, 6.7, 0)
    r.group("Group1", "OfficeChair", chairs)
    r.group("Group2", "MeetingTable", ["MeetingTable1", "MeetingTable2"])
    r.region("CDSR1", "PresentationRegion", [("YMaxXMostFn", "Room"), ("YMaxXMostFn", "Group1"),
                                             ("YMinXMostFn", "Group1"), ("YMinXMostFn", "Room")])
    r.region("CDSR2", "MeetingRegion", [("YMaxXFewestFn", "Group2"), ("XMinYMostFn", "Group1"),
                                        ("XMaxYMostFn", "Group1"), ("YMaxXMostFn", "Group2"),
                                        ("YMinXMostFn", "Group2"), ("XMaxYFewestFn", "Group1"),
                                        ("XMinYFewestFn", "Group1"), ("YMinXFewestFn", "Group2")])
    zones(r, {
        "PresentationRegion": ((8.2, 0.9, 10.0, 6.1), [(8.4, 2.0), (9.95, 0.8), (9.95, 6.2), (8.4, 5.0)]),
        "MeetingRegion": ((1.8, 1.8, 8.4, 5.2), [(1.8, 2.5), (2.6, 1.9), (7.8, 1.9), (8.4, 3.5), (7.8, 5.1),
                                                 (2.4, 5.1), (1.8, 4.4)]),
    })
    r.plan_tour((6.0, 0.8, 90))
    return r


def lab_computers(name, seed):
    """A computer lab: workstations along two walls in an L, a meeting table
    in the middle, a whiteboard on the free wall."""
    r = Room(name, "lab", [(0, 0), (10, 0), (10, 8), (0, 8)], seed)
    r.doors.append((1.6, 0.0, 1.0))
    desks, top_chairs, right_chairs = [], [], []
    n = 0
    for i, x in enumerate((1.0, 2.6, 4.2, 5.8, 7.4, 9.0)):
        desks.append(at_wall(r, "OfficeDesk%d" % (i + 1), "OfficeDesk", "top", x, facing_in=False))
        n += 1
        top_chairs.append(r.obj("OfficeChair%d" % n, "OfficeChair", x, 6.6, 90))
    for i, y in enumerate((1.2, 2.8, 4.4)):
        desks.append(at_wall(r, "OfficeDesk%d" % (i + 7), "OfficeDesk", "right", y, facing_in=False))
        n += 1
        right_chairs.append(r.obj("OfficeChair%d" % n, "OfficeChair", 8.6, y, 0))
    r.obj("MeetingTable1", "MeetingTable", 4.0, 3.4, 90)
    meet = chairs_around(r, n, (3.1, 4.0, 4.9), 2.4, 4.4)
    at_wall(r, "Whiteboard1", "Whiteboard", "left", 3.4)
    at_wall(r, "Cupboard1", "Cupboard", "bottom", 6.5)
    at_wall(r, "Bookshelf1", "Bookshelf", "bottom", 7.6)
    r.obj("Bin1", "Bin", 0.3, 0.3, 0)
    r.obj("Plant1", "Plant", 0.3, 6.0, 0)
    r.group("Group1", "OfficeDesk", desks)
    r.group("Group3", "OfficeChair", meet)
    r.group("Group4", "OfficeChair", top_chairs)
    r.group("Group5", "OfficeChair", right_chairs)
    r.region("CDSR1", "WorkstationRegion", [("YMaxXFewestFn", "Room"), ("XMaxYMostFn", "Room"),
                                            ("XMaxYFewestFn", "Group1"), ("XMinYFewestFn", "Group5"),
                                            ("XMinYMostFn", "Group5"), ("XMaxYFewestFn", "Group4"),
                                            ("XMinYFewestFn", "Group4"), ("YMinXFewestFn", "Group1")])
    r.region("CDSR2", "MeetingRegion", [("YMinXFewestFn", "MeetingTable1"), ("XMinYFewestFn", "Group3"),
                                        ("XMaxYFewestFn", "Group3"), ("YMinXMostFn", "MeetingTable1"),
                                        ("YMaxXMostFn", "MeetingTable1"), ("XMaxYMostFn", "Group3"),
                                        ("XMinYMostFn", "Group3"), ("YMaxXFewestFn", "MeetingTable1")])
    r.region("CDSR3", "PresentationRegion", [("XMinYMostFn", "Whiteboard1"), ("XMinYFewestFn", "Whiteboard1"),
                                             ("YMinXFewestFn", "MeetingTable1"), ("YMaxXFewestFn", "MeetingTable1")])
    r.draw("WorkstationRegion", "ann1", [(0.05, 6.1), (8.1, 6.1), (8.1, 0.2), (9.95, 0.2), (9.95, 7.95), (0.05, 7.95)])
    r.draw("WorkstationRegion", "ann2", [(0.1, 6.3), (7.9, 6.2), (8.0, 0.5), (9.9, 0.5), (9.9, 7.9), (0.1, 7.9)])
    r.draw("WorkstationRegion", "ann3", [(0.2, 6.0), (8.4, 5.7), (8.0, 0.1), (9.95, 0.1), (9.95, 7.95), (0.1, 7.95)],
           wobble=0.1)
    zones(r, {
        "MeetingRegion": ((2.2, 1.8, 5.8, 5.0), [(2.1, 3.4), (2.8, 1.9), (5.4, 1.9), (5.9, 3.4), (5.3, 4.9), (2.7, 4.9)]),
        "PresentationRegion": ((0.0, 1.5, 2.1, 5.3), [(0.1, 1.8), (2.3, 2.4), (2.3, 4.4), (0.1, 5.0)]),
    })
    r.plan_tour((1.6, 0.8, 90))
    return r


def lab_teaching(name, seed):
    """A teaching lab: two rows of workstations facing a projector screen,
    a group table with six chairs in the back corner, a lab bench."""
    r = Room(name, "lab", [(0, 0), (11, 0), (11, 9), (0, 9)], seed)
    r.doors += [(6.5, 0.0, 1.0), (9.0, 9.0, 0.9)]
    r.obj("Screen1", "ProjectorScreen", 0.07, 4.5, 0)
    r.obj("Lectern1", "Lectern", 0.9, 6.6, 0)
    desks, chairs = [], []
    n = 0
    for x in (3.2, 5.6):
        for y in (2.1, 3.7, 5.3, 6.9):
            n += 1
            desks.append(r.obj("OfficeDesk%d" % n, "OfficeDesk", x, y, 180))
            chairs.append(r.obj("OfficeChair%d" % n, "OfficeChair", x + 0.8, y, 180))
    r.obj("MeetingTable1", "MeetingTable", 9.2, 2.2, 0)
    meet = []
    for y in (1.4, 2.2, 3.0):
        n += 1
        meet.append(r.obj("OfficeChair%d" % n, "OfficeChair", 8.2, y, 0))
        n += 1
        meet.append(r.obj("OfficeChair%d" % n, "OfficeChair", 10.2, y, 180))
    at_wall(r, "LabBench1", "LabBench", "right", 6.6)
    r.obj("Bin1", "Bin", 0.3, 0.3, 0)
    at_wall(r, "Bookshelf1", "Bookshelf", "left", 8.3)
    r.group("Group1", "OfficeDesk", desks)
    r.group("Group2", "OfficeChair", chairs)
    r.group("Group3", "OfficeChair", meet)
    r.region("CDSR1", "PresentationRegion", [("YMaxXFewestFn", "Room"), ("YMinXFewestFn", "Room"),
                                             ("YMinXFewestFn", "Group1"), ("YMaxXFewestFn", "Group1")])
    r.region("CDSR2", "WorkstationRegion", [("YMaxXFewestFn", "Group1"), ("YMinXFewestFn", "Group1"),
                                            ("YMinXMostFn", "Group2"), ("YMaxXMostFn", "Group2")])
    r.region("CDSR3", "MeetingRegion", [("YMinXFewestFn", "Group3"), ("XMinYFewestFn", "MeetingTable1"),
                                        ("XMaxYFewestFn", "MeetingTable1"), ("YMinXMostFn", "Group3"),
                                        ("YMaxXMostFn", "Group3"), ("XMaxYMostFn", "MeetingTable1"),
                                        ("XMinYMostFn", "MeetingTable1"), ("YMaxXFewestFn", "Group3")])
    zones(r, {
        "PresentationRegion": ((0.0, 0.4, 2.6, 8.6), [(0.1, 1.0), (2.6, 1.4), (2.7, 7.5), (0.1, 8.2)],
                               [(0.05, 2.5), (2.0, 2.5), (2.0, 7.3), (0.05, 7.3)]),
        "WorkstationRegion": ((2.5, 1.0, 7.0, 8.0), [(2.5, 1.5), (6.6, 1.0), (7.0, 7.6), (2.6, 7.9)]),
        "MeetingRegion": ((7.6, 0.2, 11.0, 4.1), [(7.5, 2.2), (8.4, 0.3), (10.9, 0.3), (10.9, 4.2), (8.2, 4.0)]),
    })
    r.plan_tour((6.5, 0.8, 90))
    return r


# More meeting rooms and labs (issue 15: "the labs and meeting rooms get
# more examples"). meeting-u and lab-open are held out of any tuning of the
# transfer (tools/eval/kept-out).

def meeting_huddle(name, seed):
    """A small meeting room: one table pointing at a screen on the short
    wall, six chairs along its sides, a lectern by the screen."""
    r = Room(name, "meeting", [(0, 0), (6, 0), (6, 4.5), (0, 4.5)], seed)
    r.doors.append((1.0, 0.0, 0.9))
    r.obj("MeetingTable1", "MeetingTable", 2.6, 2.25, 90)
    chairs = chairs_around(r, 0, (1.8, 2.6, 3.4), 1.25, 3.25)
    at_wall(r, "Screen1", "ProjectorScreen", "right", 2.25)
    r.obj("Lectern1", "Lectern", 5.4, 0.8, 180)
    at_wall(r, "Cupboard1", "Cupboard", "left", 2.25)
    r.obj("Plant1", "Plant", 0.3, 4.2, 0)
    r.group("Group1", "OfficeChair", chairs)
    r.region("CDSR1", "PresentationRegion", [("YMaxXMostFn", "Room"), ("YMaxXMostFn", "MeetingTable1"),
                                             ("YMinXMostFn", "MeetingTable1"), ("YMinXMostFn", "Room")])
    r.region("CDSR2", "MeetingRegion", [("YMinXFewestFn", "Group1"), ("YMinXMostFn", "Group1"),
                                        ("YMaxXMostFn", "Group1"), ("YMaxXFewestFn", "Group1")])
    zones(r, {
        "PresentationRegion": ((4.4, 0.4, 6.0, 4.1), [(4.3, 0.6), (5.95, 0.3), (5.95, 4.2), (4.5, 3.9)]),
        "MeetingRegion": ((1.2, 0.9, 4.3, 3.6), [(1.1, 1.2), (3.9, 0.9), (4.4, 2.2), (3.9, 3.6), (1.2, 3.4)]),
    })
    r.plan_tour((1.0, 0.6, 90))
    return r


def meeting_u(name, seed):
    """Held out: three tables in a U open toward a screen on the long wall,
    the chairs outside the U, a lectern beside the screen."""
    r = Room(name, "meeting", [(0, 0), (10, 0), (10, 7), (0, 7)], seed)
    r.doors.append((10.0, 1.2, 0.9))
    r.obj("MeetingTable1", "MeetingTable", 2.7, 3.2, 0)
    r.obj("MeetingTable2", "MeetingTable", 5.0, 1.6, 90)
    r.obj("MeetingTable3", "MeetingTable", 7.3, 3.2, 0)
    chairs, n = [], 0
    for y in (2.2, 3.2, 4.2):
        n += 1
        chairs.append(r.obj("OfficeChair%d" % n, "OfficeChair", 1.6, y, 0))
        n += 1
        chairs.append(r.obj("OfficeChair%d" % n, "OfficeChair", 8.4, y, 180))
    for x in (4.1, 5.0, 5.9):
        n += 1
        chairs.append(r.obj("OfficeChair%d" % n, "OfficeChair", x, 0.7, 90))
    at_wall(r, "Screen1", "ProjectorScreen", "top", 5.0)
    r.obj("Lectern1", "Lectern", 7.4, 6.3, 270)
    at_wall(r, "Whiteboard1", "Whiteboard", "right", 5.0)
    at_wall(r, "Cupboard1", "Cupboard", "left", 5.8)
    r.obj("Plant1", "Plant", 0.3, 0.3, 0)
    r.group("Group1", "OfficeChair", chairs)
    r.group("Group2", "MeetingTable", ["MeetingTable1", "MeetingTable2", "MeetingTable3"])
    r.region("CDSR1", "PresentationRegion", [("XMaxYMostFn", "MeetingTable1"), ("XMinYMostFn", "MeetingTable3"),
                                             ("XMaxYFewestFn", "Screen1"), ("XMinYFewestFn", "Screen1")])
    r.region("CDSR2", "MeetingRegion", [("YMinXFewestFn", "Group1"), ("XMinYFewestFn", "Group1"),
                                        ("XMaxYFewestFn", "Group1"), ("YMinXMostFn", "Group1"),
                                        ("YMaxXMostFn", "Group1"), ("YMaxXFewestFn", "Group1")])
    zones(r, {
        "PresentationRegion": ((3.0, 5.2, 7.0, 7.0), [(2.8, 5.4), (7.2, 5.0), (7.6, 6.95), (2.6, 6.95)],
                               [(3.6, 5.6), (6.4, 5.6), (6.4, 6.95), (3.6, 6.95)]),
        "MeetingRegion": ((1.2, 0.3, 8.8, 4.9), [(1.1, 1.6), (3.4, 0.2), (6.6, 0.2), (8.9, 1.6), (8.9, 4.9),
                                                 (1.1, 4.9)]),
    })
    r.plan_tour((9.2, 1.2, 180))
    return r


def lab_benches(name, seed):
    """A science lab: three rows of lab benches with stools, all facing a
    whiteboard and the teacher's desk on the left wall."""
    r = Room(name, "lab", [(0, 0), (10, 0), (10, 8), (0, 8)], seed)
    r.doors.append((8.5, 0.0, 1.0))
    at_wall(r, "Whiteboard1", "Whiteboard", "left", 4.0)
    r.obj("TeacherDesk1", "TeacherDesk", 1.8, 4.0, 0)
    benches, stools = [], []
    for x in (3.8, 6.2, 8.6):
        for y in (2.6, 5.4):
            benches.append(r.obj("LabBench%d" % (len(benches) + 1), "LabBench", x, y, 180))
            for dy in (-0.45, 0.45):
                stools.append(r.obj("Stool%d" % (len(stools) + 1), "Stool", x + 0.7, y + dy, 180))
    at_wall(r, "Cupboard1", "Cupboard", "top", 2.0)
    at_wall(r, "Cupboard2", "Cupboard", "top", 3.05)
    at_wall(r, "Sink1", "Sink", "bottom", 5.0)
    r.obj("Bin1", "Bin", 0.3, 0.3, 0)
    r.group("Group1", "LabBench", benches)
    r.group("Group2", "Stool", stools)
    r.region("CDSR1", "PresentationRegion", [("YMaxXFewestFn", "Room"), ("YMinXFewestFn", "Room"),
                                             ("YMinXFewestFn", "Group1"), ("YMaxXFewestFn", "Group1")])
    r.region("CDSR2", "WorkstationRegion", [("YMaxXFewestFn", "Group1"), ("YMinXFewestFn", "Group1"),
                                            ("YMinXMostFn", "Group2"), ("YMaxXMostFn", "Group2")])
    zones(r, {
        "PresentationRegion": ((0.0, 1.0, 3.2, 7.0), [(0.1, 1.4), (3.0, 0.9), (3.3, 7.0), (0.1, 6.6)],
                               [(0.05, 2.2), (2.6, 2.2), (2.6, 5.8), (0.05, 5.8)]),
        "WorkstationRegion": ((3.3, 1.3, 9.6, 6.7), [(3.2, 1.6), (9.5, 1.2), (9.7, 6.6), (3.4, 6.9)]),
    })
    r.plan_tour((8.5, 0.8, 90))
    return r


def lab_open(name, seed):
    """Held out: an open-plan lab, two islands of four desks, a meeting
    table at one end, a projector screen and lectern on the long wall."""
    r = Room(name, "lab", [(0, 0), (12, 0), (12, 8), (0, 8)], seed)
    r.doors.append((1.2, 0.0, 1.0))
    desks, chairs = [], []
    for cx in (2.6, 6.2):
        for dx in (-0.8, 0.8):
            for dy, cy, h in ((-0.4, 1.5, 90), (0.4, 4.5, 270)):
                desks.append(r.obj("OfficeDesk%d" % (len(desks) + 1), "OfficeDesk", cx + dx, 3.0 + dy, h))
                chairs.append(r.obj("OfficeChair%d" % (len(chairs) + 1), "OfficeChair", cx + dx, cy, h))
    r.obj("MeetingTable1", "MeetingTable", 10.2, 3.0, 0)
    meet = []
    for x, h in ((9.2, 0), (11.2, 180)):
        for y in (2.2, 3.8):
            meet.append(r.obj("OfficeChair%d" % (len(chairs) + len(meet) + 1), "OfficeChair", x, y, h))
    at_wall(r, "Screen1", "ProjectorScreen", "top", 4.4)
    r.obj("Lectern1", "Lectern", 6.2, 7.3, 270)
    at_wall(r, "Cupboard1", "Cupboard", "left", 6.0)
    at_wall(r, "Bookshelf1", "Bookshelf", "top", 10.5)
    r.obj("Plant1", "Plant", 11.7, 0.3, 0)
    r.group("Group1", "OfficeDesk", desks)
    r.group("Group2", "OfficeChair", chairs)
    r.group("Group3", "OfficeChair", meet)
    r.region("CDSR1", "WorkstationRegion", [("YMinXFewestFn", "Group2"), ("YMinXMostFn", "Group2"),
                                            ("YMaxXMostFn", "Group2"), ("YMaxXFewestFn", "Group2")])
    r.region("CDSR2", "MeetingRegion", [("YMinXFewestFn", "Group3"), ("XMinYFewestFn", "MeetingTable1"),
                                        ("XMaxYFewestFn", "MeetingTable1"), ("YMinXMostFn", "Group3"),
                                        ("YMaxXMostFn", "Group3"), ("XMaxYMostFn", "MeetingTable1"),
                                        ("XMinYMostFn", "MeetingTable1"), ("YMaxXFewestFn", "Group3")])
    r.region("CDSR3", "PresentationRegion", [("XMinYMostFn", "Group2"), ("XMaxYMostFn", "Group2"),
                                             ("XMaxYFewestFn", "Screen1"), ("XMinYFewestFn", "Screen1")])
    zones(r, {
        "WorkstationRegion": ((0.8, 1.0, 8.0, 5.0), [(0.7, 1.3), (7.8, 0.9), (8.1, 4.9), (0.9, 5.1)]),
        "MeetingRegion": ((8.7, 1.0, 11.8, 5.0), [(8.6, 1.4), (11.9, 1.0), (11.9, 5.0), (8.8, 4.8)]),
        "PresentationRegion": ((2.2, 5.6, 6.8, 8.0), [(1.9, 5.8), (7.0, 5.4), (7.2, 7.95), (2.0, 7.95)],
                               [(2.8, 6.0), (6.0, 6.0), (6.0, 7.95), (2.8, 7.95)]),
    })
    r.plan_tour((1.2, 0.8, 90))
    return r
