/* cdsr-qsr as a library (no LCM): from a metric map (lib/map.h) to a case of
 * qualitative facts (lib/case.h), following the paper's "Qualitative Spatial
 * Representation Extraction" and "Representing CDSRs".
 *
 * What a case holds, in order:
 *   (isa ROOM Room)                    the room entity (options.room_entity)
 *   (isa ID TYPE)                      every map object; its entity name is its map id
 *   (isa GROUP TYPEGroup)              every group, e.g. (isa Group1 DeskGroup)
 *   (groupMember GROUP ID)             its members
 *   (DIRFacing E)                      which way every object faces, and every group
 *                                      whose members all face one way (below)
 *   (REL LANDMARK NEIGHBOUR) S         directional relations with strength S
 * plus the anchor table (all 12 functions of lib/anchor.h for the room, every
 * object and every group) and the room polygon.
 *
 * The room is the convex hull of the map's segment endpoints, as in the
 * paper, and of its objects' footprints (furniture stands inside the room,
 * also where the tour never saw the wall behind it). Where the walls seen
 * end short of a corner (a bed or a wardrobe against it) and the hull cuts
 * it with a chord, the two walls are extended to meet there, unless one
 * turns where it ends (an L-shaped room's notch): qsr_room.c. On the
 * dataset's pipeline maps this put back the part of people's drawings
 * that the outline cut off in six of the nine rooms where it did; truth
 * maps, whose walls are whole, are unchanged;
 * d_max is its diameter.
 *
 * Adjacency: two objects are adjacent when their cells in a Voronoi diagram
 * share a boundary. The sites are footprint samples, not centroids: points
 * along every footprint edge (at most sample_spacing apart), each labelled by
 * its object, so an object's cell is the union of its samples' cells and
 * approximates the Voronoi cell of the whole footprint. With centroids a long
 * object (a whiteboard, a row of cupboards, a long table) has one site in its
 * middle, and a desk near its end gets separated from it by any object nearer
 * that middle; with samples the whiteboard is adjacent to what is in front of
 * every part of it. The room's outline, sampled room_spacing apart, bounds the
 * diagram: without it objects on the outside of the layout would be adjacent
 * through unbounded cells that lie outside the room. Cells that share less
 * than min_shared metres of boundary (corner contacts, e.g. diagonal desks
 * of a perfect grid whose cells meet in one point) do not count: they appear
 * or vanish with a millimetre of noise.
 *
 * Directional relations (paper, Eq. 1): for a landmark L and an adjacent
 * neighbour N, with d the distance between their centroids and theta the
 * angle between the relation's canonical vector and N - L,
 *     s = (1 - theta / 90) * (1 - d / d_max)   when theta <= 90, else 0.
 * Facts with s = 0 are never emitted; options drop those under `floor` and
 * keep only the `per_pair` strongest of each ordered (L, N) pair.
 *
 * Groups: adjacent objects of the same type form a group (connected
 * components of the same-type adjacency graph with two or more members).
 * A group takes part in relations like an object: its location is the mean
 * of its members' centroids, and it is related both ways (as landmark and as
 * neighbour) to every non-member object adjacent to one of its members and
 * to every other group with a member adjacent to one of its members.
 * Members are not related to their own group. A group's points, for its
 * anchors, are its members' footprints.
 *
 * Rows (qsr_rows.c): what a teacher points at in "the front rows" is a
 * line of desks, which adjacency alone does not give (the desks of a
 * classroom are one connected block). A row is CDSR_QSR_ROW_MIN or more
 * objects of one type whose centroids lie on a line along one of the
 * room's axes, in its canonical frame, each within row_tolerance across
 * the line of the one before, with no other object's footprint in the
 * strip between neighbours (centroid to centroid, as wide as the narrower
 * of the two: a desk, its chair, then the next desk is no row of desks,
 * even when the line between the desks passes between two chairs: a row
 * is objects side by side), and none more than
 * CDSR_QSR_ROW_SPACING_RATIO times the line's closest spacing from the
 * next (an aisle one place wide is still the row; a chair four places
 * down the wall is not: in data/worlds the rows' spacings differ by at
 * most 2.0 times, across the aisles of islands24 and hall40, and the
 * nearest aligned object that is no part of a row, OfficeChair9 of
 * lab-computers, is 4.1 times the spacing away). The bound sits at
 * islands24's aisle, so mapped desks a few centimetres off break its rows
 * on pipeline maps (none of its six desk rows there); 3.0 was tried
 * (2026-12-25) and found them, but joined rows across classroom-u12's
 * open side, and its Front Rows answer fell from .48 / .37 to .28 / .19
 * (pipeline; all rooms the same within .004). Two objects always
 * make a line, so a row needs three. The tolerance, 0.05 m, is measured:
 * in the axis-aligned rooms of data/worlds, same-type objects meant as a
 * line share a coordinate exactly, and the nearest ones not meant as one
 * are 0.10 m off (chairs of pairs30, 0.13 m in islands24); cdsr-slam puts
 * an object within 0.016 m of the truth (cdsr-slam-eval over all rooms),
 * so two mapped objects of a line differ by at most 0.032 m. A row equal
 * to a connected group is not repeated. A row is a group entity,
 * (isa RowN TYPERow) with its groupMember facts and anchors; it is related
 * both ways to every adjacent object that is in no row and, one way a
 * pair, to every other row with a member adjacent to one of its own that
 * shares none of its members. So the row nearest the whiteboard is the
 * one related to the whiteboard, and the rows form a chain across the
 * room. Blocks (connected groups) are related to blocks and objects, not
 * to rows.
 *
 * Halves (qsr_rows.c, cdsr_qsr_row_halves): "the front rows" of a room are
 * as many of its rows as its back rows are, whatever their number, which
 * a chain of rows cannot say (SME maps a 4-row room's second row onto a
 * 2-row room's last). A set of rows (one type and axis, each behind the
 * next: their spans along the axis overlap by at least half the longer)
 * of n rows has a near half and a far half, the
 * floor(n / 2) rows at each end across the axis (a set of one row has one
 * half, that row), each a group entity (isa HalfN TYPERows) with its rows'
 * members. A half is related like a row (to the adjacent objects in no
 * row, and to adjacent halves) and always to its other half, so the
 * half nearest the whiteboard is the one related to it, and the far half
 * is the other end of the same rows. In data/worlds the taught front and
 * back rows are these halves in every rowed classroom.
 *
 * Facing: an object's heading (the way its user looks, or its front faces:
 * data/types.txt's conventions), in the room's canonical frame, as the
 * axis direction nearest it, named like the directional relation of that
 * canonical vector: (xMinusYZeroFacing Desk1) for a desk whose user looks
 * towards -x. A group faces that way when all its members do. The front of
 * a classroom whose whiteboard the robot never had in view is told by how
 * its desks face; a turned or mirrored base renames these with the
 * directions (services/sme/transfer/orient.h).
 *
 * Group names: when options.names is a world, a computed group whose members
 * are exactly a world `group` statement's members takes that group's name
 * (the world's taught regions refer to it); every other computed group gets
 * a fresh name Group1, Group2, ... that no object, world group or the room
 * uses. A world group that equals no computed group (the front rows of a
 * block of desks: a part of a connected set) is added as given, with the
 * members the map has, when add_world_groups is set and at least two are
 * there, so the regions taught on it keep their anchors. Such a group may
 * share members with a computed one; groups that share a member are not
 * related to each other (neither is in a direction from the other), and an
 * object is related to every group it is not a member of.
 *
 * Defaults (cdsr_qsr_options_default) keep the strongest relation of each
 * ordered pair: an 8-desk 2 x 4 classroom then gives a case of the paper's
 * size (44 facts with its 6 region facts, 20 entities; the paper has 50).
 * per_pair = 0 keeps every s > 0 (up to 3 a pair).
 *
 * Ownership: nothing is kept between calls and there is no global state, so
 * calls on different cases may run in parallel; extract fills a case the
 * caller owns (cdsr_case_clear frees it). */
#ifndef CDSR_QSR_H
#define CDSR_QSR_H

#include <stdbool.h>

#include "case.h"
#include "geom.h"
#include "map.h"
#include "qsr_cgal.h"
#include "world.h"

#define CDSR_QSR_NRELATIONS 8
#define CDSR_QSR_ERROR_MAX 512
/* One extraction accepts more than a map holds (CDSR_MAP_MAX_*): merged
 * maps and the benchmark's 20000 objects go through cdsr_qsr_input_t. */
#define CDSR_QSR_MAX_OBJECTS 100000
#define CDSR_QSR_MAX_SEGMENTS 1000000

/* What an extraction reads: a map's segments and objects, borrowed. */
typedef struct {
    int nsegments;
    const cdsr_segment_t *segments;
    int nobjects;
    const cdsr_map_object_t *objects;
} cdsr_qsr_input_t;

/* The input that borrows map's arrays. */
cdsr_qsr_input_t cdsr_qsr_input_of_map(const cdsr_map_t *map);

typedef cdsr_qsr_cgal_pair_t cdsr_qsr_pair_t;

typedef struct {
    double floor;             /* drop relations with s < floor; default 0 (keep every s > 0) */
    int per_pair;             /* the strongest this many of each ordered pair; 0 = all; default 1 */
    double sample_spacing;    /* metres between footprint samples, > 0; default 0.5 */
    double room_spacing;      /* metres between the room outline's samples, > 0; default 1.0
                               * (they only bound the diagram; fewer is faster) */
    double min_shared;        /* metres of shared Voronoi boundary for adjacency; default 0.01 */
    double band;              /* anchor band fraction; default CDSR_ANCHOR_BAND (5%) */
    bool group_relations;     /* relate groups as above; default true */
    bool add_world_groups;    /* with names: add world groups no computed group equals; default true */
    bool rows;                /* perceive rows (above); default true */
    bool facing;              /* which way objects and groups face (above); default true
                                 (false: the paper's facts) */
    double row_tolerance;     /* metres across a row's line; default CDSR_QSR_ROW_TOLERANCE */
    char room_entity[CDSR_NAME_MAX]; /* default "Room" */
    const cdsr_world_t *names; /* optional (NULL): groups named after this world's */
    bool canonical_frame;     /* relations and anchor functions in the room's own frame (below);
                                 default true */
    double square_objects;    /* radians: an object whose heading in that frame is within this of
                                 a multiple of 90 degrees is turned onto it about its position
                                 (below); default 5 degrees, 0 = never */
} cdsr_qsr_options_t;

typedef struct {
    double d_max;             /* metres */
    int nobjects, ngroups;
    int npairs;               /* adjacent object pairs */
    int nrelations;           /* directional facts emitted */
    int nrows;                /* rows among the groups */
    int nnamed;               /* computed groups that took a world group's name */
    int nadded;               /* world groups added as given (add_world_groups) */
    int nunmatched;           /* world groups neither equal to a computed one nor added */
    char unmatched[CDSR_NAME_MAX]; /* the first of them */
    double frame_angle;       /* radians: the room's dominant wall direction, which the extraction
                                 turned to the x axis (0 for an axis-aligned room) */
} cdsr_qsr_report_t;

#define CDSR_QSR_ROW_MIN 3
#define CDSR_QSR_ROW_SPACING_RATIO 2.0
#define CDSR_QSR_ROW_TOLERANCE 0.05

void cdsr_qsr_options_default(cdsr_qsr_options_t *opt);
/* The defaults, with the world's room entity name and its groups' names. */
void cdsr_qsr_options_from_world(cdsr_qsr_options_t *opt, const cdsr_world_t *world);

/* "xZeroYPlus", "xPlusYPlus", ... in the paper's order (canonical vectors
 * <0,1>, <1,1>, <1,0>, <1,-1>, <0,-1>, <-1,-1>, <-1,0>, <-1,1>); NULL when
 * r is out of range. */
const char *cdsr_qsr_relation_name(int r);
/* Eq. 1 for relation r of a neighbour at offset from the landmark's centroid;
 * 0 when the offset is zero or d >= d_max. */
double cdsr_qsr_strength(int r, cdsr_vec2_t offset, double d_max);
/* All eight at once, s[r] for relation r. */
void cdsr_qsr_strengths(cdsr_vec2_t offset, double d_max, double s[CDSR_QSR_NRELATIONS]);

/* The room polygon (CCW hull, see above). Returns 0, or -1 with err when the
 * hull has fewer than 3 or more than CDSR_POLYGON_MAX vertices. */
int cdsr_qsr_room(const cdsr_qsr_input_t *in, cdsr_polygon_t *room, char *err);
/* Voronoi adjacency of the objects (labels = object indices) inside room
 * (NULL: unbounded), footprints sampled sample_spacing and the room
 * room_spacing apart. Returns the number of pairs with *pairs malloc'd
 * (caller frees), or -1 with err. */
int cdsr_qsr_adjacency(const cdsr_qsr_input_t *in, const cdsr_polygon_t *room, double sample_spacing,
                       double room_spacing, double min_shared, cdsr_qsr_pair_t **pairs, char *err);

/* The room's canonical frame (canonical_frame): a room built at an angle
 * to the map's axes is described as it stands, not diagonally. The angle
 * is the length-weighted circular mean of the segments' directions folded
 * mod 90 degrees (of the objects' sides when there is no segment), in
 * [-45, 45] degrees; below 2 degrees it is 0 (a few diagonal pieces of
 * furniture tilt an axis-aligned room's mean slightly). The extraction turns the map
 * by -angle, computes everything there, and turns the anchor points and
 * the room polygon back by +angle, so they are map points as always; the
 * relations and the anchor functions' names are those of the turned room.
 * The angle of in: */
double cdsr_qsr_frame_angle(const cdsr_qsr_input_t *in);
/* in turned by angle (CCW, about the origin) into out, over arrays malloc'd
 * into *segs and *objs (caller frees): 0, or -1 out of memory. */
int cdsr_qsr_frame_turn(const cdsr_qsr_input_t *in, double angle, cdsr_qsr_input_t *out, cdsr_segment_t **segs,
                        cdsr_map_object_t **objs);
/* A case's anchor points and room polygon turned by angle. */
void cdsr_qsr_frame_turn_case(cdsr_case_t *kase, double angle);
/* Squaring (square_objects): furniture stands square to the walls, but a
 * mapped object's heading is an average of noisy detections, a few tenths
 * of a degree off; turned that little, a desk's footprint samples change
 * which Voronoi cells touch, and so which relations its neighbours have,
 * and a pipeline room's case differs from the same room's true one more
 * than the map does. Each of objs[0..n-1] whose heading is within
 * tolerance of a multiple of 90 degrees is turned about its position onto
 * it (footprint and heading). */
void cdsr_qsr_frame_square_objects(cdsr_map_object_t *objs, int n, double tolerance);

/* A row of objects: members[first .. first + nmembers - 1], in index order,
 * run along axis (0 = x, 1 = y). */
typedef struct {
    int axis, first, nmembers;
} cdsr_qsr_row_t;
/* The rows of in's objects (above), whose centroids are centroid[]: up
 * to 2 n / CDSR_QSR_ROW_MIN rows, by axis, type and place. Returns their
 * number with *rows and *members malloc'd (caller frees; NULL when none),
 * or -1 out of memory. */
int cdsr_qsr_rows(const cdsr_qsr_input_t *in, const cdsr_vec2_t *centroid, double tolerance, cdsr_qsr_row_t **rows,
                  int **members);

/* The halves of the rows' sets: a set is the rows of one type and axis
 * whose spans along the axis overlap (within tolerance) by at least half
 * the longer, transitively;
 * its n rows, ordered across the axis, have a near half and a far half,
 * the floor(n / 2) rows from each end (at least one; a set of one row has
 * one half, that row). members[first .. first + nmembers - 1], in index
 * order, are the half's rows' members; sibling is the other half's index
 * (-1 for none). Up to 2 nrows halves. Returns their number with *halves
 * and *hmembers malloc'd (caller frees; NULL when none), or -1 out of
 * memory. */
typedef struct {
    int axis, first, nmembers;
    int nrows, set_size, sibling;
} cdsr_qsr_half_t;
int cdsr_qsr_row_halves(const cdsr_qsr_input_t *in, const cdsr_vec2_t *centroid, const cdsr_qsr_row_t *rows,
                        const int *members, int nrows, double tolerance, cdsr_qsr_half_t **halves, int **hmembers);

/* The whole case of map into out (which is cleared first). report may be
 * NULL. Returns 0, or -1 with err naming the bad object or bound; out is
 * then empty. Object ids must be unique names [A-Za-z0-9_-]+ and types
 * likewise; footprints need >= 1 finite vertex. */
int cdsr_qsr_extract(const cdsr_map_t *map, const cdsr_qsr_options_t *opt, cdsr_case_t *out,
                     cdsr_qsr_report_t *report, char *err);
/* The same on borrowed arrays, up to CDSR_QSR_MAX_OBJECTS / _SEGMENTS. */
int cdsr_qsr_extract_input(const cdsr_qsr_input_t *in, const cdsr_qsr_options_t *opt, cdsr_case_t *out,
                           cdsr_qsr_report_t *report, char *err);

/* Teaching through perception: the world's taught regions appended to c,
 * the perceived case of in (extracted with opt, which names no world),
 * restated on the entities c has, so a base's regions speak the
 * vocabulary a target's case has. An anchor (FN E) on the room or an
 * object is kept when c has it. One on a world group G, which no room's
 * perception has, becomes (FN P) for a perceived group P (a row or a
 * block) inside G: G's members must be exactly the union of such groups
 * ("the front rows" are the rows they are made of), and P is the one whose
 * own FN anchor lies nearest G's FN anchor (G's as the extraction with
 * the world's groups added computes it), within CDSR_QSR_TEACH_TOLERANCE
 * (the union's extreme point lies on one of its parts; the parts' own
 * bands can move it by the row tolerance); equally near, the larger part.
 * When G is no such union (the front islands of a room of islands), P is
 * the member object with the nearest FN anchor, within the tolerance.
 * A region with an anchor that cannot be restated is left out and named,
 * with why, on a line of notes. Returns the number of regions added, or
 * -1 with err (the extraction failed, a bound). */
#define CDSR_QSR_TEACH_TOLERANCE CDSR_QSR_ROW_TOLERANCE
int cdsr_qsr_add_perceived_regions(cdsr_case_t *c, const cdsr_qsr_input_t *in, const cdsr_world_t *world,
                                   const cdsr_qsr_options_t *opt, char *notes, size_t noteslen, char *err);

/* Appends the world's taught regions as facts: (regionType NAME TYPE) and
 * (boundarySegment NAME FROM TO) for each boundary. Returns 0 or -1 with err. */
int cdsr_qsr_add_regions(cdsr_case_t *c, const cdsr_world_t *world, char *err);

#endif
