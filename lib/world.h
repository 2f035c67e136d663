/* A room as a world file describes it (data/README.md gives the format):
 * walls, objects, groups, the robot's tour, taught regions and people's
 * annotations. cdsr_world_load() parses a file into these plain structs.
 *
 * Ownership: cdsr_world_load() returns a world the caller frees with
 * cdsr_world_free(). Every array has a fixed bound below; a file that
 * exceeds one is rejected with an error naming file, line and column. */
#ifndef CDSR_WORLD_H
#define CDSR_WORLD_H

#include <stdbool.h>

#include "geom.h"

#define CDSR_NAME_MAX 64          /* ids, types, names, with the NUL */
#define CDSR_EXPR_MAX 128         /* an anchor expression, "(YMaxXFewestFn Room)" */
#define CDSR_WORLD_MAX_WALLS 512
#define CDSR_WORLD_MAX_OBJECTS 512
#define CDSR_WORLD_MAX_GROUPS 32
#define CDSR_WORLD_MAX_GROUP_MEMBERS 128
#define CDSR_WORLD_MAX_WAYPOINTS 256
#define CDSR_WORLD_MAX_REGIONS 16
#define CDSR_WORLD_MAX_BOUNDARY 32  /* boundary segments of one region */
#define CDSR_WORLD_MAX_ANNOTATIONS 128
#define CDSR_WORLD_ERROR_MAX 512

typedef struct {
    char id[CDSR_NAME_MAX];       /* entity name, e.g. "Desk3" */
    char type[CDSR_NAME_MAX];     /* semantic type, e.g. "Desk" */
    cdsr_pose2_t pose;            /* centre and heading in the room frame */
    cdsr_polygon_t footprint;     /* room frame (already placed at pose) */
    bool laser_visible;           /* a static obstacle the laser sees */
} cdsr_world_object_t;

/* A group the taught regions refer to, by the objects it collects. */
typedef struct {
    char name[CDSR_NAME_MAX];     /* e.g. "Group1" */
    char type[CDSR_NAME_MAX];     /* member type, e.g. "Desk" */
    int nmembers;
    int members[CDSR_WORLD_MAX_GROUP_MEMBERS]; /* indices into objects[] */
} cdsr_world_group_t;

typedef struct {
    char anchor_from[CDSR_EXPR_MAX]; /* "(YMaxXFewestFn Room)" */
    char anchor_to[CDSR_EXPR_MAX];
} cdsr_world_boundary_t;

/* A manually encoded CDSR: region type plus its boundary segments. */
typedef struct {
    char name[CDSR_NAME_MAX];     /* the region entity, e.g. "CDSR9" */
    char type[CDSR_NAME_MAX];     /* e.g. "FrontRegion" */
    int nboundary;
    cdsr_world_boundary_t boundary[CDSR_WORLD_MAX_BOUNDARY];
} cdsr_world_region_t;

/* One person's drawing of a region type. */
typedef struct {
    char region_type[CDSR_NAME_MAX];
    char annotator[CDSR_NAME_MAX];
    cdsr_polygon_t polygon;
} cdsr_world_annotation_t;

typedef struct {
    char path[256];               /* the file it came from */
    char name[CDSR_NAME_MAX];     /* e.g. "classroom-a" */
    char kind[CDSR_NAME_MAX];     /* "classroom", "studio", "meeting", ... */
    char room_entity[CDSR_NAME_MAX]; /* the room's entity name, e.g. "Room" */
    cdsr_polygon_t outline;       /* the room's floor outline (walls run along it) */
    int nwalls;
    cdsr_segment_t walls[CDSR_WORLD_MAX_WALLS]; /* door gaps already cut */
    int nobjects;
    cdsr_world_object_t objects[CDSR_WORLD_MAX_OBJECTS];
    int ngroups;
    cdsr_world_group_t groups[CDSR_WORLD_MAX_GROUPS];
    cdsr_pose2_t tour_start;
    int nwaypoints;
    cdsr_vec2_t waypoints[CDSR_WORLD_MAX_WAYPOINTS];
    int nregions;
    cdsr_world_region_t regions[CDSR_WORLD_MAX_REGIONS];
    int nannotations;
    cdsr_world_annotation_t annotations[CDSR_WORLD_MAX_ANNOTATIONS];
} cdsr_world_t;

typedef enum {
    CDSR_WORLD_OK = 0,
    CDSR_WORLD_ERR_IO,            /* cannot open or read the file */
    CDSR_WORLD_ERR_SYNTAX,        /* anything else: the message says what */
} cdsr_world_status_t;

/* Parses path. On success *out is a new world; on failure *out is NULL and
 * err (CDSR_WORLD_ERROR_MAX bytes) holds "file:line:col: what was expected". */
cdsr_world_status_t cdsr_world_load(const char *path, cdsr_world_t **out, char *err);
/* The same from text in memory; name stands for the file in messages. */
cdsr_world_status_t cdsr_world_parse(const char *text, const char *name, cdsr_world_t **out, char *err);
void cdsr_world_free(cdsr_world_t *world);

/* Lookups; NULL / -1 when absent. */
int cdsr_world_find_object(const cdsr_world_t *world, const char *id);
const cdsr_world_region_t *cdsr_world_find_region(const cdsr_world_t *world, const char *type);
int cdsr_world_find_group(const cdsr_world_t *world, const char *name);

/* --- The type library (data/types.txt; data/README.md says how it is
 * found). Units as in the files: metres; poses in the structs above are
 * metres and radians (the files say degrees). Polygons above are stored
 * counter-clockwise. */
#define CDSR_WORLD_MAX_TYPES 128

typedef struct {
    char name[CDSR_NAME_MAX];     /* "Desk" */
    double depth, width;          /* along the heading, across it */
    bool laser_visible;
    char kind[CDSR_NAME_MAX];     /* its class ("Seating"; `class` statement), "" for none */
} cdsr_world_type_t;

/* A plain value: the caller owns it, nothing to free. */
typedef struct {
    char path[256];               /* where it was read from, "" when built in memory */
    int ntypes;
    cdsr_world_type_t types[CDSR_WORLD_MAX_TYPES];
} cdsr_world_types_t;

/* Reads a library of `type` statements into *out (err as for worlds). */
cdsr_world_status_t cdsr_world_types_load(const char *path, cdsr_world_types_t *out, char *err);
cdsr_world_status_t cdsr_world_types_parse(const char *text, const char *name, cdsr_world_types_t *out, char *err);
const cdsr_world_type_t *cdsr_world_types_find(const cdsr_world_types_t *types, const char *name);
/* The class of a type (`class KIND TYPE ...` in the library: kinds of
 * things a substitute may stand in for, e.g. a Sofa for an Armchair), or
 * NULL when the type is unknown or has none. types may be NULL. */
const char *cdsr_world_types_kind(const cdsr_world_types_t *types, const char *name);
/* The library cdsr_world_load(world_path) would use, into out (size n):
 * 0 when one was found, -1 when none exists. */
int cdsr_world_types_locate(const char *world_path, char *out, size_t n);

/* Parses text with the given library (NULL: only types defined in the text). */
cdsr_world_status_t cdsr_world_parse_with_types(const char *text, const char *name, const cdsr_world_types_t *types,
                                                cdsr_world_t **out, char *err);

/* --- Anchor points on the world's true geometry (lib/anchor.h). */
/* The areas of an entity: the room entity's outline, an object's
 * footprint, a group's members' footprints. Fills polys (up to max) and
 * returns their count, or -1 when entity names none of these. */
int cdsr_world_entity_polygons(const cdsr_world_t *world, const char *entity, const cdsr_polygon_t **polys, int max);
/* The point of "(XMaxYMostFn Desk1)": 0, or -1 when malformed or unknown. */
int cdsr_world_anchor_point(const cdsr_world_t *world, const char *expr, cdsr_vec2_t *out);
/* A taught region's polygon: its segments' endpoints in order, a point
 * equal to the one before (or, last, to the first) dropped. 0, or -1 when
 * an anchor cannot be evaluated or fewer than 3 points remain. */
int cdsr_world_region_polygon(const cdsr_world_t *world, const cdsr_world_region_t *region, cdsr_polygon_t *out);

#endif
