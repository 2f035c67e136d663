// CGAL adapter for cdsr-qsr (see qsr_cgal.h). Inexact constructions are
// enough: the circumcentres only measure how long a shared Voronoi edge is.
#include "qsr_cgal.h"

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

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

extern "C" int cdsr_qsr_cgal_adjacency(const cdsr_vec2_t *sites, const int *labels, int n, double min_shared,
                                       cdsr_qsr_cgal_pair_t **pairs)
{
    *pairs = nullptr;
    try {
        // Object sites first, the bounding sites after, and of the sites at
        // one point only the first: inserting a point that is already a
        // vertex overwrites the vertex's label, so duplicates are dropped
        // here, before CGAL sees them.
        std::vector<std::pair<Point, int>> all;
        all.reserve(n > 0 ? n : 0);
        for (int pass = 0; pass < 2; pass++)
            for (int i = 0; i < n; i++)
                if ((labels[i] >= 0) == (pass == 0))
                    all.emplace_back(Point(sites[i].x, sites[i].y), labels[i]);
        std::vector<size_t> order(all.size());
        for (size_t i = 0; i < order.size(); i++)
            order[i] = i;
        std::stable_sort(order.begin(), order.end(), [&](size_t x, size_t y) { return all[x].first < all[y].first; });
        std::vector<bool> keep(all.size(), true);
        for (size_t k = 1; k < order.size(); k++)
            if (all[order[k]].first == all[order[k - 1]].first)
                keep[order[k]] = false;
        std::vector<std::pair<Point, int>> distinct;
        for (size_t i = 0; i < all.size(); i++)
            if (keep[i])
                distinct.push_back(all[i]);
        Delaunay dt;
        dt.insert(distinct.begin(), distinct.end());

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
