/* The CGAL work of cdsr-qsr behind a C interface: the adjacency of
 * labelled point sites through the Delaunay
 * triangulation, whose dual is their Voronoi diagram. The only C++ in the
 * module is qsr_cgal.cpp; no C++ type crosses this header.
 *
 * Nothing returned here is owned by CGAL: results are written into caller
 * memory, or into one malloc'd array the caller frees with free(). */
#ifndef CDSR_QSR_CGAL_H
#define CDSR_QSR_CGAL_H

#include "geom.h"

#ifdef __cplusplus
extern "C" {
#endif

/* One pair of labels whose Voronoi cells share a boundary. */
typedef struct {
    int a, b;            /* labels, a < b */
    double shared;       /* length of the shared Voronoi boundary, metres
                          * (HUGE_VAL when it runs to infinity) */
} cdsr_qsr_cgal_pair_t;

/* Voronoi adjacency of labelled sites. labels[i] >= 0 names the object site
 * i belongs to; a negative label marks a site that only bounds the diagram
 * (the room's outline) and is never reported. Of sites with equal
 * coordinates only the first object site's label counts (input order),
 * and a bounding site never replaces an object's: an object whose every
 * site is another's has no region. The union of a label's cells is that
 * object's region; two labels are reported once when the total length of the
 * boundary between their regions is at least min_shared.
 * Returns the number of pairs, with *pairs a malloc'd array (NULL when 0)
 * sorted by (a, b), or -1 on failure (out of memory, CGAL failure). */
int cdsr_qsr_cgal_adjacency(const cdsr_vec2_t *sites, const int *labels, int n, double min_shared,
                            cdsr_qsr_cgal_pair_t **pairs);

#ifdef __cplusplus
}
#endif

#endif
