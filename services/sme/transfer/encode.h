/* Teaching by drawing (issue 22): the anchor expressions whose polygon
 * best reproduces a region someone drew on a room's perceived case.
 *
 * The candidates are the case's anchor table (every entity's 12 plain
 * anchors) and, on objects and groups, the derived anchors of
 * lib/anchor_derived.h (pushed out by a margin, the centre). An encoding
 * is a cycle of candidates; its polygon is what the library and the
 * transfer make of the boundary segments between consecutive ones (chain,
 * made simple, clipped to the room: transfer_poly.h), and its quality the
 * intersection over union of that polygon with the drawing clipped to the
 * room. The search starts from each drawn vertex's nearest candidate and
 * climbs (replace, remove and insert a vertex) while the objective rises:
 * the IoU less small penalties, so that among encodings about as good it
 * keeps anchors on the objects the region holds or touches over room
 * corners and far objects, plain anchors over derived ones, and fewer
 * vertices.
 *
 * No LCM. Nothing is allocated for the caller: the result is a value. */
#ifndef CDSR_ENCODE_H
#define CDSR_ENCODE_H

#include <stdbool.h>
#include <stddef.h>

#include "case.h"
#include "transfer_poly.h"

#define CDSR_ENCODE_MAX_VERTICES 32      /* of an encoding (boundary segments: as many) */
#define CDSR_ENCODE_MAX_CANDIDATES 16384 /* anchor points considered; more is an error */
#define CDSR_ENCODE_MIN_IOU 0.6          /* below: the drawing is refused */
#define CDSR_ENCODE_MSG_MAX 1024

/* Status codes. */
enum {
    CDSR_ENCODE_OK = 0,
    CDSR_ENCODE_EBAD = -1,       /* the drawing or the case is unusable: msg says why */
    CDSR_ENCODE_EPOOR = -2,      /* the best encoding's IoU is below min_iou: result holds it */
    CDSR_ENCODE_ELIMIT = -3,     /* a bound above */
};

typedef struct {
    double min_iou;              /* refuse below this (CDSR_ENCODE_MIN_IOU) */
    bool derived;                /* consider derived anchors (default true) */
    int margins_cm[8];           /* the Out<N>Cm margins tried, 0-terminated */
    const char *entity_suffix;   /* cdsr_encode_world_regions: appended to the world region's name,
                                    so the drawings' teaching can sit beside the hand-written one
                                    (NULL: none) */
} cdsr_encode_options_t;

/* The defaults: CDSR_ENCODE_MIN_IOU, derived anchors, margins 10..150 cm. */
void cdsr_encode_defaults(cdsr_encode_options_t *opt);

typedef struct {
    int n;                                               /* vertices, 3..CDSR_ENCODE_MAX_VERTICES */
    char expr[CDSR_ENCODE_MAX_VERTICES][CDSR_TRANSFER_EXPR_MAX]; /* "(XMaxYMostOut50CmFn Desk1)" */
    cdsr_polygon_t polygon;      /* the encoding's region (simple, CCW, clipped to the room) */
    double iou;                  /* with the drawing clipped to the room */
    int nroom, nderived;         /* vertices on the room, on derived anchors */
    int evaluations;             /* polygons scored (the search's cost) */
} cdsr_encode_result_t;

/* Encodes drawing (a simple polygon, either winding, in the case's map
 * frame) on case c. Returns CDSR_ENCODE_OK with *out the encoding;
 * CDSR_ENCODE_EPOOR with *out the best one found and msg saying its IoU
 * and what is missing; EBAD (a drawing that is not simple, has no area or
 * lies outside the room; a case without anchors) or ELIMIT with msg. */
int cdsr_encode_polygon(const cdsr_case_t *c, const cdsr_polygon_t *drawing, const cdsr_encode_options_t *opt,
                        cdsr_encode_result_t *out, char *msg, size_t msglen);

/* The encoding as region facts: n (boundarySegment ENTITY e_i e_i+1)
 * texts into facts[i] (CDSR_CASE_FACT_MAX each). Returns n, or -1 when a
 * fact would be too long. */
int cdsr_encode_facts(const cdsr_encode_result_t *r, const char *entity, char facts[][CDSR_CASE_FACT_MAX]);

#endif
