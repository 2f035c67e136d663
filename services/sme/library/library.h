/* The case library: the taught rooms cdsr-sme transfers regions from.
 *
 * On disk a library is a directory (default data/library/) of text files,
 * one a room, DIR/NAME.case, in the case notation of lib/case.h: the
 * room's facts, anchor table (;@anchor) and polygon (;@room), followed by
 * its taught regions as (regionType R T) and (boundarySegment R FROM TO)
 * facts. data/library/README.md documents the format. A file is thus also a
 * valid base case for cdsr-match.
 *
 * Writes are atomic: the new text goes to DIR/.NAME.case.tmp, is fsync'd,
 * renamed over DIR/NAME.case, and the directory is fsync'd; a crash at any
 * moment leaves the old or the new file, never a torn one. Leftover .tmp
 * files (a crash between write and rename) are ignored and removed at load.
 *
 * Bounds: CDSR_LIBRARY_MAX_ENTRIES rooms, CDSR_LIBRARY_MAX_REGIONS region
 * types per room, CDSR_LIBRARY_MAX_SEGMENTS boundary segments per region,
 * the fact and anchor bounds of lib/case.h. Exceeding one is an error.
 *
 * Ownership: cdsr_library_t is the caller's; cdsr_library_init() makes it
 * empty, cdsr_library_free() releases everything it holds. Entry and region
 * pointers stay valid until the next teach or free. */
#ifndef CDSR_LIBRARY_H
#define CDSR_LIBRARY_H

#include <stdbool.h>
#include <stddef.h>

#include "case.h"
#include "case_pack.h"

#define CDSR_LIBRARY_MAX_ENTRIES 1024
#define CDSR_LIBRARY_MAX_REGIONS 64
#define CDSR_LIBRARY_NAME_MAX 64
#define CDSR_LIBRARY_MAX_SEGMENTS 32    /* boundary segments of a taught region: as many as a world
                                           file's region and a drawing's encoding have */
#define CDSR_LIBRARY_EXPR_MAX 128       /* an anchor expression, "(YMaxXFewestFn Room)" */
#define CDSR_LIBRARY_PATH_MAX 1024
#define CDSR_LIBRARY_ERROR_MAX 1024
#define CDSR_LIBRARY_DEFAULT_DIR "data/library"

/* Status codes of the functions below. */
enum {
    CDSR_LIBRARY_OK = 0,
    CDSR_LIBRARY_EBAD = -1,     /* the request or a file is malformed: message says where */
    CDSR_LIBRARY_ENOROOM = -2,  /* teach without a room case for a room not in the library */
    CDSR_LIBRARY_ELIMIT = -3,   /* a bound above would be exceeded */
    CDSR_LIBRARY_EIO = -4,      /* the directory or a file could not be read or written */
};

/* One boundary segment of a taught region: two anchor expressions. */
typedef struct {
    char from[CDSR_LIBRARY_EXPR_MAX];
    char to[CDSR_LIBRARY_EXPR_MAX];
} cdsr_library_segment_t;

/* A taught region. Its segments are not in the struct: a library keeps a
 * thousand rooms of about four regions of about six segments each, and
 * room for CDSR_LIBRARY_MAX_SEGMENTS in every region held 30 MB of them.
 * seg points at nsegments segments: for a library entry's region, into
 * storage the entry owns (exactly what it has); for a region made
 * elsewhere, at storage for CDSR_LIBRARY_MAX_SEGMENTS its maker owns
 * (cdsr_library_region_buf_t). Assigning the struct shares the segments;
 * cdsr_library_region_copy copies them. */
typedef struct {
    char entity[CDSR_LIBRARY_NAME_MAX];   /* the region entity, "CDSR9" */
    char type[CDSR_LIBRARY_NAME_MAX];     /* "FrontRegion" */
    int nsegments;
    cdsr_library_segment_t *seg;
} cdsr_library_region_t;

/* A region with room for every segment it may have, for working copies
 * (on the heap where a stack frame must stay small: it is 8 KB). Not to
 * be copied by assignment: its region points into itself. */
typedef struct {
    cdsr_library_region_t r;
    cdsr_library_segment_t seg[CDSR_LIBRARY_MAX_SEGMENTS];
} cdsr_library_region_buf_t;

/* An empty region over b's storage: &b->r. */
cdsr_library_region_t *cdsr_library_region_buf_init(cdsr_library_region_buf_t *b);
/* dst becomes src: names and segments, into dst's own storage (room for
 * src->nsegments). */
void cdsr_library_region_copy(cdsr_library_region_t *dst, const cdsr_library_region_t *src);

typedef struct cdsr_library_segs_pack cdsr_library_segs_pack_t;

typedef struct {
    char name[CDSR_LIBRARY_NAME_MAX];     /* "classroom-a": the file's name without .case */
    cdsr_case_t *room;                    /* the room's facts without the region facts: owned (made by
                                             cdsr_library_entry_from_case, freed by _entry_free); NULL while
                                             asleep. An entry put together by hand may borrow a case */
    int nregions;
    cdsr_library_region_t *regions;       /* nregions of them (room for regions_cap), allocated */
    int regions_cap;
    cdsr_library_segment_t *segs;         /* every region's segments, the regions' seg point into it:
                                             allocated by cdsr_library_entry_from_case (NULL in an
                                             entry put together by hand, which owns none) */
    long version;                         /* unique to this entry's making (load or teach), so that
                                             what is derived from it (retrieve.h) is derived once */
    /* Kept small (cdsr_library_rest): while asleep, room is NULL and
     * packed holds it (a case struct is 4 KB of room outline alone: 4 MB
     * at a thousand rooms), the regions keep their names and counts (seg
     * NULL, segs NULL), and packed_segs their segments. */
    bool asleep;
    cdsr_case_pack_t *packed;             /* made at the first sleep, kept while awake; owned */
    cdsr_library_segs_pack_t *packed_segs;  /* likewise: the regions' segments (library.c) */
    long woken;                           /* when last woken: the longest asleep goes first */
} cdsr_library_entry_t;

typedef struct {
    char dir[CDSR_LIBRARY_PATH_MAX];
    int nentries;
    cdsr_library_entry_t **entries;       /* sorted by name */
    long generation;                      /* changes at every load and teach (for caches) */
    size_t awake_budget;                  /* bytes of unpacked room cases cdsr_library_rest keeps; 0 (the
                                             default): every room unpacked, never asleep. Kept by load */
} cdsr_library_t;

void cdsr_library_init(cdsr_library_t *lib);
void cdsr_library_free(cdsr_library_t *lib);

/* Loads every DIR/NAME.case (a directory that does not exist is an empty
 * library, made at the first write). Returns a status; on error the library
 * is empty and err names the file, line and what is wrong. */
int cdsr_library_load(cdsr_library_t *lib, const char *dir, char *err, size_t errlen);

const cdsr_library_entry_t *cdsr_library_find(const cdsr_library_t *lib, const char *name);
/* Whether two room names are one room: equal once a copy's suffix is taken
 * off, "-mirror" or "-rot" and digits (how tools/dataset names a room turned
 * or mirrored). A room asked about keeps its copies out of the bases, as it
 * keeps itself out: a copy holds the very facts and regions asked for. */
bool cdsr_library_same_room(const char *a, const char *b);
/* A region type may be taught more than once in a room (teachings: by
 * hand and from a drawing, `cdsr-library --with-annotations`), each its
 * own region entity. The first teaching of type, NULL when the room has
 * none. */
const cdsr_library_region_t *cdsr_library_entry_region(const cdsr_library_entry_t *e, const char *type);
/* A teaching encoded from a person's drawing (encode.h): its region
 * entity ends in CDSR_LIBRARY_DRAWN_SUFFIX, as `cdsr-library
 * --with-annotations` and a teach by drawing name it ("CDSR1Drawn",
 * "CDSROfficeRegionDrawn"). Such a teaching says how far people take the
 * region; one written by hand says which things define it, and people draw
 * more than that (transfer_combine.c). */
#define CDSR_LIBRARY_DRAWN_SUFFIX "Drawn"
bool cdsr_library_region_drawn(const cdsr_library_region_t *r);
/* Every teaching of type, in the room's order (the first is
 * cdsr_library_entry_region's), into out (up to max). Returns how many
 * there are. */
int cdsr_library_entry_teachings(const cdsr_library_entry_t *e, const char *type, const cdsr_library_region_t **out,
                                 int max);
/* The region types the library knows, sorted, each once: up to max names
 * into types (pointers into the library). Returns how many there are. */
int cdsr_library_types(const cdsr_library_t *lib, const char **types, int max);

/* Splits a case read from a library file (or made by QSR plus taught
 * regions) into an entry. Returns a status, err naming the fact. */
int cdsr_library_entry_from_case(cdsr_library_entry_t *e, const char *name, const cdsr_case_t *c, char *err,
                                 size_t errlen);
void cdsr_library_entry_free(cdsr_library_entry_t *e);
/* The room's facts plus one region's (or every region's, region NULL):
 * the base case of a transfer, or what the entry's file holds. out is
 * initialised here; the caller clears it. */
int cdsr_library_entry_case(const cdsr_library_entry_t *e, const cdsr_library_region_t *region, cdsr_case_t *out);

/* Adds or replaces the region of `type` in room `name` and writes that
 * room's file atomically. room: the room's case (without region facts; any
 * there are ignored), or NULL to keep the library's (ENOROOM when there is
 * none). facts: the region's regionType (optional; generated when absent)
 * and boundarySegment facts in the notation. Checks that every anchor
 * expression is (FUNCTION ENTITY) with a lib/anchor.h function and an entity
 * of the room. When a new room case replaces an old one and lacks the
 * anchors of another taught region, the teach is refused (EBAD; msg names
 * the regions) and nothing is written: a region is never dropped. The library
 * in memory changes only when the file was written. Returns a status; msg
 * says what happened or what is wrong. */
int cdsr_library_teach(cdsr_library_t *lib, const char *name, const cdsr_case_t *room, const char *type,
                       const char *const *facts, int nfacts, char *msg, size_t msglen);

/* A large library kept small. A thousand rooms unpacked take about 40 MB,
 * and a query reads the few MAC retrieves. With an awake budget, a room
 * case beyond it sleeps, packed (lib/case_pack.h, a fifth to a ninth of
 * its size), and is unpacked when it is next read. The packing is exact:
 * a woken room is the room that slept.
 *
 * Whoever reads an entry's room in a library with a budget wakes it first
 * (the transfer wakes the bases it selected, the retrieve index each entry
 * it indexes, a teach the room it changes), and calls rest only when no
 * pointer into a room case is held (cdsr-sme: between requests). */

/* e's room ready to read (a no-op when awake); 0, or -1 out of memory,
 * e then still asleep. */
int cdsr_library_entry_wake(cdsr_library_entry_t *e);
/* What e holds unpacked: its room case and segments (0 asleep). */
size_t cdsr_library_entry_bytes(const cdsr_library_entry_t *e);
/* Puts the rooms woken longest ago to sleep until the awake ones fit
 * lib's budget (out of memory to pack one, it stays awake). Invalidates
 * pointers into those rooms' cases. */
void cdsr_library_rest(const cdsr_library_t *lib);

/* Marks the library changed (a new generation), after editing it by hand. */
void cdsr_library_touch(cdsr_library_t *lib);

/* Writes one entry's file atomically into lib->dir (made when missing). */
int cdsr_library_write_entry(const cdsr_library_t *lib, const cdsr_library_entry_t *e, char *err, size_t errlen);

#endif
