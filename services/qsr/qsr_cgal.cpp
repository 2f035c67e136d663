// CGAL adapter for cdsr-qsr (see qsr_cgal.h). Inexact constructions are
// enough: the hull only feeds geometry we measure in metres, and the
// circumcentres only measure how long a shared Voronoi edge is.
#include "qsr_cgal.h"

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <CGAL/convex_hull_2.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iterator>
#include <utility>
#include <vector>

namespace {

typedef CGAL::Exact_predicates_inexact_constructions_kernel K;
typedef K::Point_2 Point;
typedef CGAL::Triangulation_vertex_base_with_info_2<int, K> Vb;
typedef CGAL::Triangulation_data_structure_2<Vb> Tds;
typedef CGAL::Delaunay_triangulation_2<K, Tds> Delaunay;

struct Piece {
    int a, b;
    double len;
    bool operator<(const Piece &o) const { return a != o.a ? a < o.a : b < o.b; }
};

double dual_length(const Delaunay &dt, Delaunay::Face_handle f, int i)
{
    if (dt.dimension() < 2)
        return HUGE_VAL;
    Delaunay::Face_handle g = f->neighbor(i);
    if (dt.is_infinite(f) || dt.is_infinite(g))
        return HUGE_VAL;
    Point cf = CGAL::circumcenter(f->vertex(0)->point(), f->vertex(1)->point(), f->vertex(2)->point());
    Point cg = CGAL::circumcenter(g->vertex(0)->point(), g->vertex(1)->point(), g->vertex(2)->point());
    return std::sqrt(CGAL::to_double(CGAL::squared_distance(cf, cg)));
}

} // namespace

extern "C" int cdsr_qsr_cgal_hull(const cdsr_vec2_t *pts, int n, cdsr_vec2_t *out)
{
    try {
        std::vector<Point> in;
        in.reserve(n > 0 ? n : 0);
        for (int i = 0; i < n; i++)
            in.emplace_back(pts[i].x, pts[i].y);
        std::vector<Point> hull;
        CGAL::convex_hull_2(in.begin(), in.end(), std::back_inserter(hull));
        for (size_t i = 0; i < hull.size(); i++)
            out[i] = cdsr_vec2_t{hull[i].x(), hull[i].y()};
        return (int)hull.size();
    } catch (...) {
        return -1;
    }
}

extern "C" int cdsr_qsr_cgal_adjacency(const cdsr_vec2_t *sites, const int *labels, int n, double min_shared,
                                       cdsr_qsr_cgal_pair_t **pairs)
{
    *pairs = nullptr;
    try {
        // Object sites first, the bounding sites after: a bounding site at an
        // object's vertex is then the duplicate that is dropped.
        std::vector<std::pair<Point, int>> objects, bounds;
        for (int i = 0; i < n; i++)
            (labels[i] >= 0 ? objects : bounds).emplace_back(Point(sites[i].x, sites[i].y), labels[i]);
        Delaunay dt;
        dt.insert(objects.begin(), objects.end());
        dt.insert(bounds.begin(), bounds.end());

        std::vector<Piece> pieces;
        for (auto e = dt.finite_edges_begin(); e != dt.finite_edges_end(); ++e) {
            Delaunay::Face_handle f = e->first;
            int i = e->second;
            int la = f->vertex(Delaunay::cw(i))->info(), lb = f->vertex(Delaunay::ccw(i))->info();
            if (la < 0 || lb < 0 || la == lb)
                continue;
            if (la > lb)
                std::swap(la, lb);
            pieces.push_back(Piece{la, lb, dual_length(dt, f, i)});
        }
        std::sort(pieces.begin(), pieces.end());
        std::vector<cdsr_qsr_cgal_pair_t> outv;
        for (size_t k = 0; k < pieces.size();) {
            size_t j = k;
            double sum = 0.0;
            while (j < pieces.size() && pieces[j].a == pieces[k].a && pieces[j].b == pieces[k].b)
                sum += pieces[j++].len;
            if (sum >= min_shared)
                outv.push_back(cdsr_qsr_cgal_pair_t{pieces[k].a, pieces[k].b, sum});
            k = j;
        }
        if (outv.empty())
            return 0;
        auto *p = static_cast<cdsr_qsr_cgal_pair_t *>(std::malloc(outv.size() * sizeof(cdsr_qsr_cgal_pair_t)));
        if (!p)
            return -1;
        std::copy(outv.begin(), outv.end(), p);
        *pairs = p;
        return (int)outv.size();
    } catch (...) {
        return -1;
    }
}
