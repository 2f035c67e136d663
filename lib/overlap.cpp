// CGAL adapter behind overlap.h: the exact intersection of two simple
// polygons, its area and its largest piece. Kept to one translation unit
// because CGAL is slow to compile.
#include "overlap.h"

#include <CGAL/Boolean_set_operations_2.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Polygon_2.h>
#include <CGAL/Polygon_with_holes_2.h>

#include <cmath>
#include <iterator>
#include <vector>

namespace {

typedef CGAL::Exact_predicates_exact_constructions_kernel K;
typedef K::Point_2 Point;
typedef CGAL::Polygon_2<K> Polygon;
typedef CGAL::Polygon_with_holes_2<K> Polygon_holes;

// Converts, dropping repeated consecutive vertices (a closing vertex equal
// to the first included); false when what remains is not a simple polygon
// with area, which the boolean operations would reject with an exception.
bool to_cgal(const cdsr_polygon_t *in, Polygon *out) {
    if (in == nullptr || in->n < 3 || in->n > CDSR_POLYGON_MAX) return false;
    for (int i = 0; i < in->n; i++) {
        const cdsr_vec2_t v = in->v[i];
        if (!std::isfinite(v.x) || !std::isfinite(v.y)) return false;
        Point p(v.x, v.y);
        if (out->size() > 0 && *(out->vertices_end() - 1) == p) continue;
        out->push_back(p);
    }
    while (out->size() > 1 && *(out->vertices_end() - 1) == *out->vertices_begin()) out->erase(out->vertices_end() - 1);
    if (out->size() < 3) return false;
    if (!out->is_simple()) return false;
    const CGAL::Orientation o = out->orientation();
    if (o == CGAL::COLLINEAR) return false;
    if (o == CGAL::CLOCKWISE) out->reverse_orientation();
    return true;
}

}  // namespace

extern "C" int cdsr_overlap_area(const cdsr_polygon_t *a, const cdsr_polygon_t *b, double *area) {
    *area = 0.0;
    try {
        Polygon pa, pb;
        if (!to_cgal(a, &pa) || !to_cgal(b, &pb)) return CDSR_OVERLAP_EINVALID;
        std::vector<Polygon_holes> parts;
        CGAL::intersection(pa, pb, std::back_inserter(parts));
        K::FT sum = 0;
        for (const Polygon_holes &part : parts) {
            sum += part.outer_boundary().area();
            for (auto h = part.holes_begin(); h != part.holes_end(); ++h) sum += h->area();  // holes are clockwise
        }
        *area = CGAL::to_double(sum);
        return CDSR_OVERLAP_OK;
    } catch (...) {
        *area = 0.0;
        return CDSR_OVERLAP_EFAIL;
    }
}

extern "C" int cdsr_overlap_intersection(const cdsr_polygon_t *a, const cdsr_polygon_t *b, cdsr_polygon_t *out,
                                         int *npieces) {
    out->n = 0;
    *npieces = 0;
    try {
        Polygon pa, pb;
        if (!to_cgal(a, &pa) || !to_cgal(b, &pb)) return CDSR_OVERLAP_EINVALID;
        std::vector<Polygon_holes> parts;
        CGAL::intersection(pa, pb, std::back_inserter(parts));
        const Polygon *largest = nullptr;
        K::FT largest_area = 0;
        for (const Polygon_holes &part : parts) {
            if (part.number_of_holes() != 0) return CDSR_OVERLAP_EFAIL;  // cannot be (overlap.h); not one polygon
            const K::FT area = part.outer_boundary().area();
            if (largest == nullptr || area > largest_area) {
                largest = &part.outer_boundary();
                largest_area = area;
            }
        }
        if (largest == nullptr) return CDSR_OVERLAP_OK;
        if (largest->size() > CDSR_POLYGON_MAX) return CDSR_OVERLAP_EFAIL;
        for (auto v = largest->vertices_begin(); v != largest->vertices_end(); ++v)
            out->v[out->n++] = cdsr_vec2_t{CGAL::to_double(v->x()), CGAL::to_double(v->y())};
        *npieces = static_cast<int>(parts.size());
        return CDSR_OVERLAP_OK;
    } catch (...) {
        out->n = 0;
        *npieces = 0;
        return CDSR_OVERLAP_EFAIL;
    }
}
