/* The outline of a region drawn on a grid of square cells, as one simple
 * polygon: for answers that are made on a raster (the vote of several
 * transferred regions, services/sme/transfer/transfer_combine.c).
 *
 * The region kept is the 8-connected component of the marked cells with
 * the most weight, its holes filled and every diagonal pinch (two cells
 * that touch only at a corner) closed by marking a cell, until the set is
 * "well-composed" (Latecki et al.): then its boundary is a single simple
 * closed curve along the cell edges. That staircase is simplified
 * (Douglas-Peucker) with a tolerance that starts at one cell (the
 * staircase of a straight edge at any slope lies within a cell of it) and
 * grows by half until the polygon is simple and has at most
 * CDSR_POLYGON_MAX vertices.
 *
 * Ownership: the caller owns everything; the function allocates scratch
 * and frees it. */
#ifndef CDSR_OUTLINE_H
#define CDSR_OUTLINE_H

#include "geom.h"

typedef struct {
    int nx, ny;            /* cells per row, rows */
    double x0, y0, cell;   /* the corner of cell (0, 0) (its smallest x and y), the side of a cell */
} cdsr_outline_grid_t;

/* The outline of the heaviest 8-connected component of the cells whose
 * weight[j * nx + i] > 0 (cell (i, j) spans x0 + i cell .. x0 + (i + 1)
 * cell, the same in y), into out, counter-clockwise. Returns the number of
 * cells the outline encloses (those of the component, the holes filled and
 * the pinches closed), 0 when no cell is marked, -1 out of memory or when
 * no simplification is simple within CDSR_POLYGON_MAX vertices (out
 * empty). */
int cdsr_outline_trace(const cdsr_outline_grid_t *g, const double *weight, cdsr_polygon_t *out);

#endif
