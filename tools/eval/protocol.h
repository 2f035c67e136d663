/* The evaluation protocol (DESIGN.md, "Evaluation protocol"; paper,
 * "Evaluation") over rooms read from world files.
 *
 * A problem instance is a target room and a region type the room has
 * annotations for. For each instance and each annotator's polygon:
 *   transferred  one row per library room other than the target that has the
 *                type taught: cdsr_transfer_from_base() from that room;
 *   chosen       cdsr_transfer_find() with the target excluded: the base the
 *                query path picks itself (best structural score);
 *   manual       the target's own taught region, its boundary anchors looked
 *                up in the room's own base case (the room teaching itself:
 *                its taught regions name its world groups), made a polygon by the
 *                transfer's own geometry (chain, make simple, clip to the
 *                room; transfer_poly.h), so it differs from a transfer only
 *                in where the segments come from;
 *   room         the case's room polygon (what the robot takes the room to be).
 * Transfers and the chosen base go to the target case, which is made of the
 * map alone (source.h): nothing of the target's world file reaches it.
 * A comparison without a polygon (a failed transfer, a manual region whose
 * anchors the case lacks) counts p = r = 0 and says why in its status.
 *
 * Bases are the taught rooms: each room's perceived case (the one it has
 * as a target) from the same map source plus its taught regions restated
 * on that case's entities (cdsr_qsr_add_perceived_regions, as cdsr-library
 * builds data/library), named by the world's `room` name, so a pipeline evaluation transfers between maps the robot
 * built, as the paper did. A library read from disk may be used instead.
 *
 * Ownership: rooms_load allocates what rooms_free releases; results are the
 * caller's (results.h). */
#ifndef CDSR_EVAL_PROTOCOL_H
#define CDSR_EVAL_PROTOCOL_H

#include <stdbool.h>
#include <stddef.h>

#include "case.h"
#include "map.h"
#include "macfac.h"
#include "results.h"
#include "services/sme/library/library.h"
#include "source.h"
#include "world.h"

#define CDSR_EVAL_MAX_ROOMS 1024
#define CDSR_EVAL_ERROR_MAX 1024

typedef struct {
    char path[1024];
    cdsr_world_t *world;               /* NULL when it failed to load */
    cdsr_map_t *map;                   /* NULL until built */
    cdsr_case_t kase;                  /* as a base: with the world's names and groups; empty until built */
    cdsr_case_t target;                /* as a target: perception only (source.h); empty until built */
    bool ok;                           /* map and case built */
    char error[CDSR_EVAL_ERROR_MAX];   /* why not */
    double seconds;                    /* wall time to build the map and case */
    cdsr_eval_pipeline_stats_t pipeline; /* when the source is the pipeline */
    char base_notes[CDSR_EVAL_ERROR_MAX]; /* taught regions left out as bases, and why */
} cdsr_eval_room_t;

typedef struct {
    int nrooms;
    cdsr_eval_room_t *rooms;           /* sorted by path */
    /* As bases, regions taught from the annotators' drawings
     * (services/sme/transfer/encode_world.h) instead of the world's hand-written
     * boundaries: `cdsr-eval --taught-from drawing`. */
    bool from_drawings;
    /* Both: each region type taught twice in a base (library.h's
     * teachings), by hand and from the drawings (the region entity plus
     * "Drawn"): `cdsr-eval --taught-from both`. */
    bool with_drawings;
    /* Where the bases' library files are written and kept, to replay an
     * instance with cdsr-sme --library DIR (`cdsr-eval --bases-out DIR`;
     * made when missing, must hold no .case file); NULL: a temporary
     * directory, removed. */
    const char *bases_out;
} cdsr_eval_rooms_t;

/* Every DIR/NAME.world (at most CDSR_EVAL_MAX_ROOMS), parsed. A file that does
 * not parse is kept with its error (the run reports it and goes on).
 * Returns the number of rooms, or -1 with err when DIR cannot be read. */
int cdsr_eval_rooms_load(cdsr_eval_rooms_t *rooms, const char *dir, char *err, size_t errlen);
void cdsr_eval_rooms_free(cdsr_eval_rooms_t *rooms);

/* Called as rooms are built: room i of n, phase progress 0..1. */
typedef void (*cdsr_eval_room_progress_fn)(void *user, const cdsr_eval_room_t *room, int i, int n, double progress);

#define CDSR_EVAL_MAX_JOBS 64

/* Builds every loaded room's map and case from source, with up to jobs
 * threads (1..CDSR_EVAL_MAX_JOBS; each room is independent, so the result
 * does not depend on it). A room that fails keeps ok = false and its
 * error. progress is called under a lock; with one job also during a
 * room's tour. Returns the number built. */
int cdsr_eval_rooms_build(cdsr_eval_rooms_t *rooms, cdsr_eval_source_t source, const cdsr_eval_pipeline_options_t *po,
                          int jobs, cdsr_eval_room_progress_fn progress, void *user);

/* A library of the built rooms that have taught regions (lib is
 * initialised here; the caller frees it with cdsr_library_free). A taught
 * region with an anchor entity the room's case lacks (a world group that
 * QSR does not find as a group, an object SLAM never saw) cannot be a
 * base: it is left out and named in the room's base_notes. The entries
 * are written to a temporary directory (rooms->bases_out when set) and
 * read back, so that they are
 * what cdsr-sme would load from a library built of the same rooms (case
 * text keeps six digits of a strength). Returns the number of entries, or
 * -1 with err. */
int cdsr_eval_library_of_rooms(cdsr_eval_rooms_t *rooms, cdsr_library_t *lib, char *err, size_t errlen);

/* The manual polygon of region in c (see above). 0, or -1 with why. */
int cdsr_eval_manual_polygon(const cdsr_world_region_t *region, const cdsr_case_t *c, cdsr_polygon_t *out,
                             char *why, size_t whylen);

/* What one instance found, for pictures (figure.h). Pointers are valid
 * during the callback only. */
typedef struct {
    const cdsr_eval_room_t *target;
    const char *region_type;
    const char *base_name;             /* the chosen base, "" when none */
    const cdsr_eval_room_t *base;      /* its room when the bases are rooms, else NULL */
    bool has_chosen, has_manual;
    cdsr_polygon_t chosen, manual;
    cdsr_polygon_t combined;           /* the bases' answers combined, or the chosen one when fewer than
                                          three answered (n 0: none) */
    double p, r;                       /* the chosen transfer's means over the annotators */
} cdsr_eval_instance_view_t;

typedef void (*cdsr_eval_instance_fn)(void *user, const cdsr_eval_instance_view_t *view);
typedef void (*cdsr_eval_instance_progress_fn)(void *user, int i, int n, const char *room, const char *type);

typedef struct {
    const cdsr_eval_rooms_t *bases;    /* the rooms the library came from (for pictures), or NULL */
    cdsr_eval_instance_fn on_instance; /* may be NULL */
    cdsr_eval_instance_progress_fn progress; /* may be NULL */
    void *user;
    bool check_chosen;                 /* also ask cdsr_transfer_find() and count disagreements */
    int chosen_disagreements;          /* out: instances where it answered another base or polygon */
    cdsr_eval_macfac_t *macfac;        /* NULL, or filled with the MAC/FAC choices (macfac.h) */
    bool no_kinds;                     /* transfer without the type library's classes */
    bool no_fallbacks;                 /* transfer without the unplaced-anchor fallback */
    int orientations;                  /* of a base's 8 SME matches (skeleton, pre-score order); 0: the default */
    bool no_skeleton;                  /* rank the orientations by pre-score alone */
    double orient_near;                /* the transfer's orient_near; < 0: its default */
    double combine_blur_m;             /* the transfer's combine_blur_m; < 0: its default */
} cdsr_eval_run_options_t;

/* Evaluates every instance of the built target rooms against lib, adding
 * rows to res. Returns the number of instances, or -1 with err (out of
 * memory, a polygon CGAL refuses). */
int cdsr_eval_run(const cdsr_eval_rooms_t *targets, const cdsr_library_t *lib, cdsr_eval_run_options_t *o,
                  cdsr_eval_results_t *res, char *err, size_t errlen);

#endif
