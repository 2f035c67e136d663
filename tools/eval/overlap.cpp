// CGAL adapter behind overlap.h: exact intersection area of two simple
// polygons. Kept to one translation unit because CGAL is slow to compile.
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
