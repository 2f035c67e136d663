/* Shared by lib/world_parse.c (the line-by-line reader: tokens, values,
 * statements) and lib/world_resolve.c (the checks after the last line,
 * which resolve names the file may use before it defines them). Not part of
 * the world API: lib/world.h is. */
#ifndef CDSR_WORLD_PARSE_INTERNAL_H
#define CDSR_WORLD_PARSE_INTERNAL_H

#include <stdbool.h>

#include "world_internal.h"

#define MAX_TOKENS 1024
#define MAX_DOORS 64
#define GEOM_EPS 1e-9

/* One parse's state: the caller of cdsr_world_parse_with_types() or
 * cdsr_world_types_parse() allocates it and frees it after the parse; w,
 * local and err belong to that caller, lib is only read. The where_t
 * fields keep where each deferred check's subject was written. */
typedef struct {
    const char *s;
    int len;
    int col;
} token_t;

typedef struct {
    int line, col;
} where_t;

typedef enum { FOOT_TYPE_BOX, FOOT_SIZE, FOOT_POLY } foot_kind_t;

typedef struct {
    foot_kind_t kind;
    double depth, width;   /* FOOT_SIZE */
    int seen;              /* -1: the type says, 0/1: this object says */
    where_t at, type_at;
} object_extra_t;

typedef struct {
    double x, y, width;
    where_t at;
} door_t;

typedef struct {
    const char *name;              /* the file, for messages */
    char *err;
    bool types_only;               /* reading a type library */
    cdsr_world_t *w;
    const cdsr_world_types_t *lib;
    cdsr_world_types_t *local;     /* `type` statements of this text */
    where_t local_at[CDSR_WORLD_MAX_TYPES];

    int line;
    int ntok;
    int end_col;                   /* column just past the last token */
    token_t tok[MAX_TOKENS];

    bool have_room, have_kind, have_entity, have_outline, have_start;
    where_t room_at, kind_at, entity_at, outline_at, start_at;
    int current_region;            /* index of the region `boundary` adds to, -1 */

    object_extra_t obj[CDSR_WORLD_MAX_OBJECTS];
    where_t group_at[CDSR_WORLD_MAX_GROUPS];
    char member_name[CDSR_WORLD_MAX_GROUPS][CDSR_WORLD_MAX_GROUP_MEMBERS][CDSR_NAME_MAX];
    where_t member_at[CDSR_WORLD_MAX_GROUPS][CDSR_WORLD_MAX_GROUP_MEMBERS];
    where_t region_at[CDSR_WORLD_MAX_REGIONS];
    where_t boundary_at[CDSR_WORLD_MAX_REGIONS][CDSR_WORLD_MAX_BOUNDARY][2];
    where_t annotation_at[CDSR_WORLD_MAX_ANNOTATIONS];
    where_t waypoint_at[CDSR_WORLD_MAX_WAYPOINTS];
    int ndoors;
    door_t doors[MAX_DOORS];
    int nextra;
    cdsr_segment_t extra[CDSR_WORLD_MAX_WALLS];
    where_t extra_at[CDSR_WORLD_MAX_WALLS];
} ctx_t;

/* Writes "NAME:LINE:COL: message" into c->err (CDSR_WORLD_ERROR_MAX bytes,
 * the caller's) and returns -1 (world_parse.c). */
__attribute__((format(printf, 4, 5))) int cdsr_world_fail_at(ctx_t *c, int line, int col, const char *fmt, ...);

#define fail(c, col, ...) cdsr_world_fail_at((c), (c)->line, (col), __VA_ARGS__)
#define fail_w(c, where, ...) cdsr_world_fail_at((c), (where).line, (where).col, __VA_ARGS__)

/* Where an entity name is already in use (*at set), or NULL (world_parse.c). */
const char *cdsr_world_entity_kind(const ctx_t *c, const char *name, where_t *at);

/* After the last line of a world (not of a type library): resolves types,
 * group members and anchor entities, cuts the outline into walls at the
 * doors and checks what needs the whole file; 0, or -1 with c->err set
 * (world_resolve.c). */
int cdsr_world_resolve(ctx_t *c);

#endif
