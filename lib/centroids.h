/* The centroids of a case's entities: the mean of each one's anchor
 * points, looked up by name.
 *
 * Why a table: the transfer asks for an entity's place once per
 * correspondence, per fact, per base and orientation; scanning every anchor
 * of the case for each question made its checks quadratic in the room's
 * size (a 40-desk room has about 2,000 anchors), and they were a tenth of a
 * room's first query. Made once, in O(anchors log anchors); each lookup
 * O(log entities). Each mean adds an entity's points in the case's order,
 * as a scan does, so the values are the same to the bit. */
#ifndef CDSR_CENTROIDS_H
#define CDSR_CENTROIDS_H

#include <stdbool.h>

#include "case.h"

typedef struct {
    const char *entity; /* the case's own string: valid while the case is */
    cdsr_vec2_t point;
    int nanchors;       /* how many anchor points the mean is of */
} cdsr_centroid_t;

typedef struct {
    int n;
    cdsr_centroid_t *v; /* sorted by entity name; owned */
} cdsr_centroids_t;

/* out becomes c's table: 0, or -1 out of memory (out is then empty). */
int cdsr_centroids_make(const cdsr_case_t *c, cdsr_centroids_t *out);
void cdsr_centroids_free(cdsr_centroids_t *t);
/* The entity's entry, or NULL when it has no anchor. */
const cdsr_centroid_t *cdsr_centroids_find(const cdsr_centroids_t *t, const char *entity);

#endif
