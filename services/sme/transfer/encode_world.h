/* A room's taught regions re-made from its annotators' drawings (issue 22,
 * `cdsr-library --from-annotations`, `cdsr-eval --taught-from drawing`):
 * for each region type the world teaches and its annotators drew, every
 * drawing is encoded on the room's perceived case (encode.h), and the
 * encoding that agrees best with all of that type's drawings (the mean
 * IoU of its polygon with each) becomes the taught region, under the world
 * region's entity name (plus opt->entity_suffix). The world's hand-written
 * boundary is not read.
 *
 * Teaching a base from its own annotations is teaching; a room asked about
 * never gets this (the evaluation keeps it and its copies out of the bases).
 * No LCM; nothing allocated for the caller. */
#ifndef CDSR_ENCODE_WORLD_H
#define CDSR_ENCODE_WORLD_H

#include "encode.h"
#include "world.h"

/* One drawing's encoding, for reports. */
typedef struct {
    char type[64], annotator[64];
    int status;          /* CDSR_ENCODE_OK, _EPOOR, ... */
    double iou;          /* of its own encoding with it */
    bool taught;         /* this drawing's encoding became the region */
    double agreement;    /* the encoding's mean IoU with all the type's drawings */
    int nvertices, nroom, nderived;
} cdsr_encode_drawing_t;

#define CDSR_ENCODE_WORLD_MAX_DRAWINGS 256

/* Adds the region facts (regionType and boundarySegment) to c, the room's
 * perceived case. report[0..*nreport) gets every drawing's encoding (up
 * to max). A type none of whose drawings can be encoded above
 * opt->min_iou is left out and named in notes (a line each). Returns the
 * number of regions added, or -1 with notes saying why (a fact over the
 * case's bounds). */
int cdsr_encode_world_regions(cdsr_case_t *c, const cdsr_world_t *w, const cdsr_encode_options_t *opt,
                              cdsr_encode_drawing_t *report, int max, int *nreport, char *notes, size_t noteslen);

/* The drawings' teachings beside c's own regions (a type taught twice,
 * library.h; `cdsr-library --with-annotations`, `cdsr-eval --taught-from
 * both`): encoded on c without its region facts, as cdsr_encode_world_regions
 * encodes on a perceived case, and added to c under the world region's
 * name plus opt->entity_suffix ("Drawn" when opt or its suffix is NULL).
 * Returns the number of teachings added, or -1 as above. */
int cdsr_encode_world_add_teachings(cdsr_case_t *c, const cdsr_world_t *w, const cdsr_encode_options_t *opt,
                                    cdsr_encode_drawing_t *report, int max, int *nreport, char *notes,
                                    size_t noteslen);

#endif
