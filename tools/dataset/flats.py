"""More studios and flats (issue 15): rooms unlike the first four, where
the transfer is weakest. Each lacks something the others have or has more
than they do, two are L-shaped. flat-sofa and flat-ell-bare are held out of
all tuning of the transfer: report them apart.

Annotations as in others.py: for every region the zone I judge a person
would see, looking at the furniture (not at the anchors of the taught
region), and three people's versions of it.

Corners of an axis-aligned box, for the taught regions' anchors:
TR XMaxYMostFn, TL XMinYMostFn, BR XMaxYFewestFn, BL XMinYFewestFn.
"""
from others import at_wall, zones
from room import Room

TR, TL, BR, BL = "XMaxYMostFn", "XMinYMostFn", "XMaxYFewestFn", "XMinYFewestFn"


def studio_nobook(name, seed):
    """7 x 6 m, no bookshelf: the desk's storage is a cupboard. Kitchen top
    left, living top right, bed bottom right, office bottom left."""
    r = Room(name, "studio", [(0, 0), (7, 0), (7, 6), (0, 6)], seed)
    r.doors.append((3.5, 0.0, 0.9))
    at_wall(r, "Fridge1", "Fridge", "top", 0.4)
    at_wall(r, "KitchenCounter1", "KitchenCounter", "top", 1.3, size=(0.6, 1.2))
    at_wall(r, "Stove1", "Stove", "top", 2.25)
    at_wall(r, "Sink1", "Sink", "top", 3.0)
    r.obj("DiningTable1", "DiningTable", 1.8, 4.0, 90)
    r.obj("Chair1", "Chair", 1.4, 3.2, 90)
    r.obj("Chair2", "Chair", 2.2, 3.2, 90)
    at_wall(r, "TV1", "TV", "top", 5.8)
    r.obj("CoffeeTable1", "CoffeeTable", 5.8, 4.8, 90)
    r.obj("Sofa1", "Sofa", 5.8, 3.8, 90)
    r.obj("Armchair1", "Armchair", 4.3, 4.8, 0)
    r.obj("Bed1", "Bed", 5.9, 1.35, 180)
    at_wall(r, "Nightstand1", "Nightstand", "right", 2.35)
    at_wall(r, "Wardrobe1", "Wardrobe", "bottom", 4.6)
    at_wall(r, "OfficeDesk1", "OfficeDesk", "left", 1.5, facing_in=False)
    r.obj("OfficeChair1", "OfficeChair", 1.25, 1.5, 180)
    at_wall(r, "Cupboard1", "Cupboard", "bottom", 2.2)
    r.region("CDSR1", "KitchenRegion", [(TL, "Room"), (TR, "Sink1"), (BR, "DiningTable1"), (BL, "DiningTable1")])
    r.region("CDSR2", "LivingRegion", [(TR, "Room"), (BR, "Sofa1"), (BL, "Sofa1"), (BL, "Armchair1"),
                                       (TL, "Armchair1"), (TL, "TV1")])
    r.region("CDSR3", "SleepingRegion", [(BR, "Room"), (TR, "Nightstand1"), (TL, "Bed1"), (TL, "Wardrobe1"),
                                         (BL, "Wardrobe1")])
    r.region("CDSR4", "OfficeRegion", [(BL, "Room"), (BR, "Cupboard1"), (TR, "Cupboard1"), (TR, "OfficeChair1"),
                                       (TL, "OfficeDesk1")])
    zones(r, {
        "KitchenRegion": ((0.0, 3.0, 3.6, 6.0), [(0.1, 5.9), (3.7, 5.9), (3.2, 3.2), (0.2, 3.0)]),
        "LivingRegion": ((3.7, 3.1, 7.0, 6.0), [(3.6, 4.0), (4.6, 3.1), (6.9, 3.0), (6.9, 5.9), (3.9, 5.9)]),
        "SleepingRegion": ((3.9, 0.0, 7.0, 2.9), [(4.0, 0.1), (6.9, 0.1), (6.9, 2.8), (4.6, 2.6)]),
        "OfficeRegion": ((0.0, 0.0, 3.0, 2.7), [(0.1, 0.1), (2.9, 0.1), (2.7, 1.5), (1.8, 2.8), (0.1, 2.6)]),
    })
    r.plan_tour((3.5, 0.8, 90))
    return r


def studio_noarm(name, seed):
    """8 x 6 m, no armchair (a sofa alone faces the TV); more furniture
    than the others: four dining chairs, a plant, a bin. Kitchen along the
    bottom right, living top right, bed top left, desk bottom left."""
    r = Room(name, "studio", [(0, 0), (8, 0), (8, 6), (0, 6)], seed)
    r.doors.append((0.0, 2.8, 0.9))
    at_wall(r, "Fridge1", "Fridge", "bottom", 7.6)
    at_wall(r, "Sink1", "Sink", "bottom", 6.8)
    at_wall(r, "Stove1", "Stove", "bottom", 6.0)
    at_wall(r, "KitchenCounter1", "KitchenCounter", "bottom", 5.0, size=(0.6, 1.2))
    r.obj("DiningTable1", "DiningTable", 6.2, 2.0, 0)
    r.obj("Chair1", "Chair", 5.3, 1.6, 0)
    r.obj("Chair2", "Chair", 5.3, 2.4, 0)
    r.obj("Chair3", "Chair", 7.1, 1.6, 180)
    r.obj("Chair4", "Chair", 7.1, 2.4, 180)
    at_wall(r, "TV1", "TV", "top", 6.5)
    r.obj("Sofa1", "Sofa", 6.5, 3.9, 90)
    r.obj("CoffeeTable1", "CoffeeTable", 6.5, 4.85, 90)
    r.obj("Plant1", "Plant", 7.7, 5.7, 0)
    r.obj("Bed1", "Bed", 1.0, 4.98, 270)
    at_wall(r, "Nightstand1", "Nightstand", "top", 2.0)
    at_wall(r, "Wardrobe1", "Wardrobe", "top", 3.3)
    at_wall(r, "OfficeDesk1", "OfficeDesk", "bottom", 1.5, facing_in=False)
    r.obj("OfficeChair1", "OfficeChair", 1.5, 1.25, 270)
    at_wall(r, "Bookshelf1", "Bookshelf", "left", 1.3)
    r.obj("Bin1", "Bin", 3.5, 0.2, 90)
    r.region("CDSR1", "KitchenRegion", [(BR, "Room"), (TR, "Fridge1"), (TR, "DiningTable1"), (TL, "DiningTable1"),
                                        (TL, "KitchenCounter1"), (BL, "KitchenCounter1")])
    r.region("CDSR2", "LivingRegion", [(TR, "Room"), (BR, "Sofa1"), (BL, "Sofa1"), (TL, "TV1")])
    r.region("CDSR3", "SleepingRegion", [(TL, "Room"), (TR, "Wardrobe1"), (BR, "Wardrobe1"), (BR, "Bed1"),
                                         (BL, "Bed1")])
    r.region("CDSR4", "OfficeRegion", [(BL, "Room"), (BR, "OfficeDesk1"), (TR, "OfficeChair1"), (TR, "Bookshelf1")])
    zones(r, {
        "KitchenRegion": ((4.2, 0.0, 8.0, 3.1), [(4.3, 0.1), (7.9, 0.1), (7.9, 2.9), (5.2, 3.2), (4.2, 1.4)]),
        "LivingRegion": ((5.0, 3.2, 8.0, 6.0), [(5.2, 3.3), (7.9, 3.2), (7.9, 5.9), (5.3, 5.9), (4.9, 4.5)]),
        "SleepingRegion": ((0.0, 3.6, 4.1, 6.0), [(0.1, 3.7), (2.5, 3.5), (4.0, 4.9), (4.0, 5.9), (0.1, 5.9)]),
        "OfficeRegion": ((0.0, 0.0, 2.8, 2.2), [(0.1, 0.1), (2.9, 0.1), (2.6, 1.9), (0.1, 2.2)]),
    })
    r.plan_tour((0.8, 2.8, 0))
    return r


def flat_ell(name, seed):
    """An L-shaped flat: an 8 x 4 m main room and a 3.5 m wide arm up the
    right side with the bed in it; no bookshelf (a cupboard by the desk).
    Kitchen on the left wall, desk on the bottom wall, sofa facing a TV on
    the right wall."""
    r = Room(name, "studio", [(0, 0), (8, 0), (8, 8), (4.5, 8), (4.5, 4), (0, 4)], seed)
    r.doors.append((2.0, 0.0, 0.9))
    at_wall(r, "Fridge1", "Fridge", "left", 3.5)
    at_wall(r, "KitchenCounter1", "KitchenCounter", "left", 2.5, size=(0.6, 1.2))
    at_wall(r, "Stove1", "Stove", "left", 1.5)
    at_wall(r, "Sink1", "Sink", "left", 0.8)
    r.obj("DiningTable1", "DiningTable", 1.8, 2.6, 0)
    at_wall(r, "OfficeDesk1", "OfficeDesk", "bottom", 4.0, facing_in=False)
    r.obj("OfficeChair1", "OfficeChair", 4.0, 1.25, 270)
    at_wall(r, "Cupboard1", "Cupboard", "bottom", 5.5)
    at_wall(r, "TV1", "TV", "right", 2.0)
    r.obj("Sofa1", "Sofa", 5.9, 2.0, 0)
    r.obj("Armchair1", "Armchair", 6.8, 3.4, 270)
    r.obj("Bed1", "Bed", 6.25, 6.98, 270)
    at_wall(r, "Nightstand1", "Nightstand", "top", 7.3)
    at_wall(r, "Wardrobe1", "Wardrobe", "left", 6.5, at=4.5)
    r.region("CDSR1", "KitchenRegion", [("YMaxXFewestFn", "Room"), (TR, "DiningTable1"), (BR, "DiningTable1"),
                                        (BR, "Sink1"), (BL, "Room")])
    r.region("CDSR2", "OfficeRegion", [(BL, "OfficeDesk1"), (BR, "Cupboard1"), (TR, "Cupboard1"),
                                       (TR, "OfficeChair1"), (TL, "OfficeChair1"), (TL, "OfficeDesk1")])
    r.region("CDSR3", "LivingRegion", [(BR, "TV1"), (TR, "Armchair1"), (TL, "Sofa1"), (BL, "Sofa1")])
    r.region("CDSR4", "SleepingRegion", [(TL, "Room"), (TR, "Room"), (BR, "Bed1"), (BL, "Bed1"),
                                         (BL, "Wardrobe1")])
    zones(r, {
        "KitchenRegion": ((0.0, 0.0, 2.8, 4.0), [(0.1, 0.3), (1.5, 0.1), (2.8, 1.5), (2.8, 3.9), (0.1, 3.9)]),
        "OfficeRegion": ((2.9, 0.0, 5.3, 2.2), [(3.0, 0.1), (6.1, 0.1), (6.0, 0.8), (5.2, 1.0), (4.8, 2.0),
                                                (3.0, 2.2)]),
        "LivingRegion": ((5.3, 0.7, 8.0, 4.3), [(5.2, 0.9), (7.9, 0.6), (7.9, 4.2), (5.1, 4.0)]),
        "SleepingRegion": ((4.5, 4.6, 8.0, 8.0), [(4.6, 5.0), (7.9, 4.6), (7.9, 7.9), (4.6, 7.9)]),
    })
    r.plan_tour((2.0, 0.8, 90))
    return r


def studio_big(name, seed):
    """9 x 7 m with more of everything: stools at the counter, four dining
    chairs, two armchairs, two bookshelves, two plants and a spare table.
    Kitchen top left, living top right, bed bottom right, office bottom
    left."""
    r = Room(name, "studio", [(0, 0), (9, 0), (9, 7), (0, 7)], seed)
    r.doors.append((4.5, 0.0, 0.9))
    at_wall(r, "Fridge1", "Fridge", "top", 0.4)
    at_wall(r, "KitchenCounter1", "KitchenCounter", "top", 1.5, size=(0.6, 1.2))
    at_wall(r, "Stove1", "Stove", "top", 2.5)
    at_wall(r, "Sink1", "Sink", "top", 3.3)
    r.obj("Stool1", "Stool", 1.2, 5.9, 90)
    r.obj("Stool2", "Stool", 2.0, 5.9, 90)
    r.obj("DiningTable1", "DiningTable", 2.0, 4.6, 90)
    r.obj("Chair1", "Chair", 1.6, 3.8, 90)
    r.obj("Chair2", "Chair", 2.4, 3.8, 90)
    at_wall(r, "TV1", "TV", "top", 7.0)
    r.obj("Sofa1", "Sofa", 7.0, 4.6, 90)
    r.obj("CoffeeTable1", "CoffeeTable", 7.0, 5.6, 90)
    r.obj("Armchair1", "Armchair", 5.3, 5.6, 0)
    r.obj("Armchair2", "Armchair", 8.55, 5.6, 180)
    r.obj("Plant1", "Plant", 8.7, 6.7, 0)
    r.obj("Bed1", "Bed", 7.9, 1.5, 180)
    at_wall(r, "Nightstand1", "Nightstand", "right", 2.55)
    at_wall(r, "Wardrobe1", "Wardrobe", "bottom", 6.0)
    at_wall(r, "OfficeDesk1", "OfficeDesk", "left", 1.5, facing_in=False)
    r.obj("OfficeChair1", "OfficeChair", 1.25, 1.5, 180)
    at_wall(r, "Bookshelf1", "Bookshelf", "bottom", 2.0)
    at_wall(r, "Bookshelf2", "Bookshelf", "bottom", 3.0)
    r.obj("Plant2", "Plant", 0.3, 2.8, 0)
    r.obj("Table1", "Table", 3.0, 2.2, 0)
    r.region("CDSR1", "KitchenRegion", [(TL, "Room"), (TR, "Sink1"), (BR, "DiningTable1"), (BL, "DiningTable1")])
    r.region("CDSR2", "LivingRegion", [(TR, "Room"), (BR, "Armchair2"), (BR, "Sofa1"), (BL, "Sofa1"),
                                       (BL, "Armchair1"), (TL, "Armchair1"), (TL, "TV1")])
    r.region("CDSR3", "SleepingRegion", [(BR, "Room"), (TR, "Nightstand1"), (TL, "Bed1"), (TL, "Wardrobe1"),
                                         (BL, "Wardrobe1")])
    r.region("CDSR4", "OfficeRegion", [(BL, "Room"), (BR, "Bookshelf2"), (TR, "Bookshelf2"), (TR, "OfficeChair1"),
                                       (TL, "OfficeDesk1")])
    zones(r, {
        "KitchenRegion": ((0.0, 3.4, 4.2, 7.0), [(0.1, 6.9), (4.0, 6.9), (3.6, 3.6), (0.2, 3.4)]),
        "LivingRegion": ((4.5, 3.8, 9.0, 7.0), [(4.6, 4.8), (5.8, 3.9), (8.9, 3.8), (8.9, 6.9), (4.7, 6.9)]),
        "SleepingRegion": ((5.2, 0.0, 9.0, 3.1), [(5.3, 0.1), (8.9, 0.1), (8.9, 3.0), (6.5, 3.0)]),
        "OfficeRegion": ((0.0, 0.0, 3.6, 3.0), [(0.1, 0.1), (3.5, 0.1), (3.4, 1.3), (1.9, 3.0), (0.1, 3.1)]),
    })
    r.plan_tour((4.5, 0.8, 90))
    return r


def flat_sofa(name, seed):
    """Held out. 7.5 x 6 m, no armchair and no wardrobe (a cupboard by the
    bed). Kitchen bottom left, bed top left, sofa facing a TV on the right
    wall, desk bottom right."""
    r = Room(name, "studio", [(0, 0), (7.5, 0), (7.5, 6), (0, 6)], seed)
    r.doors.append((7.5, 3.0, 0.9))
    at_wall(r, "Fridge1", "Fridge", "bottom", 0.4)
    at_wall(r, "KitchenCounter1", "KitchenCounter", "bottom", 1.4, size=(0.6, 1.2))
    at_wall(r, "Stove1", "Stove", "bottom", 2.4)
    at_wall(r, "Sink1", "Sink", "bottom", 3.15)
    r.obj("DiningTable1", "DiningTable", 1.6, 2.3, 90)
    r.obj("Bed1", "Bed", 1.0, 4.98, 270)
    at_wall(r, "Nightstand1", "Nightstand", "top", 2.0)
    at_wall(r, "Cupboard1", "Cupboard", "top", 3.0)
    at_wall(r, "TV1", "TV", "right", 4.8)
    r.obj("Sofa1", "Sofa", 5.2, 4.8, 0)
    r.obj("CoffeeTable1", "CoffeeTable", 6.25, 4.8, 0)
    at_wall(r, "OfficeDesk1", "OfficeDesk", "bottom", 5.8, facing_in=False)
    r.obj("OfficeChair1", "OfficeChair", 5.8, 1.25, 270)
    at_wall(r, "Bookshelf1", "Bookshelf", "right", 1.2)
    r.region("CDSR1", "KitchenRegion", [(BL, "Room"), (BR, "Sink1"), (TR, "Sink1"), (TR, "DiningTable1"),
                                        (TL, "DiningTable1")])
    r.region("CDSR2", "SleepingRegion", [(TL, "Room"), (TR, "Cupboard1"), (BR, "Cupboard1"), (BR, "Bed1"),
                                         (BL, "Bed1")])
    r.region("CDSR3", "LivingRegion", [(TR, "Room"), (BR, "TV1"), (BR, "Sofa1"), (BL, "Sofa1"), (TL, "Sofa1")])
    r.region("CDSR4", "OfficeRegion", [(BR, "Room"), (TR, "Bookshelf1"), (TR, "OfficeChair1"), (TL, "OfficeChair1"),
                                       (TL, "OfficeDesk1"), (BL, "OfficeDesk1")])
    zones(r, {
        "KitchenRegion": ((0.0, 0.0, 3.8, 3.1), [(0.1, 0.1), (3.7, 0.1), (3.6, 1.2), (2.6, 3.1), (0.1, 3.0)]),
        "SleepingRegion": ((0.0, 3.5, 3.8, 6.0), [(0.1, 3.6), (2.2, 3.4), (3.7, 5.0), (3.7, 5.9), (0.1, 5.9)]),
        "LivingRegion": ((4.4, 3.5, 7.5, 6.0), [(4.5, 3.6), (7.4, 3.7), (7.4, 5.9), (4.4, 5.9)]),
        "OfficeRegion": ((4.6, 0.0, 7.5, 2.3), [(4.7, 0.1), (7.4, 0.1), (7.4, 2.0), (5.4, 2.3)]),
    })
    r.plan_tour((6.7, 3.0, 180))
    return r


def flat_ell_bare(name, seed):
    """Held out. An L-shaped flat (a 4 x 3 m corner cut from a 9 x 7 m
    room), sparsely furnished: no bookshelf, cupboard, wardrobe or
    armchair, a stool at the dining table. Kitchen up the left wall, desk
    bottom left, bed against the bottom wall beside it, sofa and TV in the
    right part."""
    r = Room(name, "studio", [(0, 0), (5, 0), (5, 3), (9, 3), (9, 7), (0, 7)], seed)
    r.doors.append((2.0, 7.0, 0.9))
    at_wall(r, "Fridge1", "Fridge", "left", 6.5)
    at_wall(r, "KitchenCounter1", "KitchenCounter", "left", 5.4, size=(0.6, 1.2))
    at_wall(r, "Stove1", "Stove", "left", 4.4)
    at_wall(r, "Sink1", "Sink", "left", 3.7)
    r.obj("DiningTable1", "DiningTable", 2.2, 4.8, 0)
    r.obj("Stool1", "Stool", 3.0, 4.8, 180)
    at_wall(r, "OfficeDesk1", "OfficeDesk", "bottom", 1.5, facing_in=False)
    r.obj("OfficeChair1", "OfficeChair", 1.5, 1.25, 270)
    r.obj("Plant1", "Plant", 0.3, 2.7, 0)
    r.obj("Bed1", "Bed", 4.0, 1.02, 90)
    at_wall(r, "Nightstand1", "Nightstand", "bottom", 2.9)
    at_wall(r, "TV1", "TV", "right", 5.0)
    r.obj("Sofa1", "Sofa", 6.3, 5.0, 0)
    r.obj("CoffeeTable1", "CoffeeTable", 7.5, 5.0, 0)
    r.region("CDSR1", "KitchenRegion", [(TL, "Room"), (TR, "DiningTable1"), (BR, "DiningTable1"), (BR, "Sink1")])
    r.region("CDSR2", "OfficeRegion", [(BL, "Room"), (BR, "OfficeDesk1"), (TR, "OfficeChair1"), (TL, "OfficeChair1")])
    r.region("CDSR3", "LivingRegion", [(TR, "Room"), (BR, "TV1"), (BR, "Sofa1"), (BL, "Sofa1"), (TL, "Sofa1")])
    r.region("CDSR4", "SleepingRegion", [(BL, "Nightstand1"), (BR, "Room"), (TR, "Bed1"), (TL, "Bed1"),
                                         (TL, "Nightstand1")])
    zones(r, {
        "KitchenRegion": ((0.0, 3.1, 3.3, 7.0), [(0.1, 3.2), (2.0, 3.3), (3.3, 4.5), (3.2, 6.9), (0.1, 6.9)]),
        "OfficeRegion": ((0.0, 0.0, 2.6, 2.6), [(0.1, 0.1), (2.5, 0.1), (2.5, 2.0), (1.0, 2.7), (0.1, 2.5)]),
        "LivingRegion": ((5.2, 3.1, 9.0, 7.0), [(5.4, 3.2), (8.9, 3.1), (8.9, 6.9), (5.5, 6.9), (5.0, 5.0)]),
        "SleepingRegion": ((2.6, 0.0, 5.0, 2.9), [(2.7, 0.1), (4.9, 0.1), (4.9, 2.9), (3.0, 2.6)]),
    })
    r.plan_tour((2.0, 6.2, 270))
    return r
