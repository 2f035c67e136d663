// The pose graph of graph.h: Gauss-Newton with Eigen's sparse LDLT. Storage
// is reserved once at the bounds given to _new(); only the optimisation
// allocates (the sparse system), and its std::bad_alloc is caught below: no
// C++ exception reaches a C frame.
#include "graph.h"

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <cmath>
#include <cstdio>
#include <new>
#include <vector>

extern "C" {
#include "geom.h"
}

namespace {

double wrap(double a) { return cdsr_angle_wrap(a); }

struct Edge {
    int i, j;
    Eigen::Vector3d z;
    Eigen::Matrix3d info;
    double robust;
};

// The error of edge e at poses xi, xj: xj seen from xi, less the
// measurement, expressed in the measurement's frame; A and B its
// Jacobians with respect to xi and xj.
Eigen::Vector3d edge_error(const Edge &e, const Eigen::Vector3d &xi, const Eigen::Vector3d &xj,
                           Eigen::Matrix3d *A, Eigen::Matrix3d *B)
{
    double ci = std::cos(xi[2]), si = std::sin(xi[2]);
    double cz = std::cos(e.z[2]), sz = std::sin(e.z[2]);
    Eigen::Matrix2d RiT, RzT, dRiT;
    RiT << ci, si, -si, ci;
    RzT << cz, sz, -sz, cz;
    dRiT << -si, ci, -ci, -si;
    Eigen::Vector2d dt = xj.head<2>() - xi.head<2>();
    Eigen::Vector3d err;
    err.head<2>() = RzT * (RiT * dt - e.z.head<2>());
    err[2] = wrap(xj[2] - xi[2] - e.z[2]);
    if (A) {
        A->setZero();
        A->topLeftCorner<2, 2>() = -RzT * RiT;
        A->topRightCorner<2, 1>() = RzT * dRiT * dt;
        (*A)(2, 2) = -1;
    }
    if (B) {
        B->setZero();
        B->topLeftCorner<2, 2>() = RzT * RiT;
        (*B)(2, 2) = 1;
    }
    return err;
}

// IRLS weight of a squared error s under the edge's kernel, and the
// kernel's value.
double kernel_weight(double robust, double s)
{
    return robust > 0 ? 1.0 / (1.0 + s / (robust * robust)) : 1.0;
}

double kernel_cost(double robust, double s)
{
    return robust > 0 ? robust * robust * std::log1p(s / (robust * robust)) : s;
}

} // namespace

struct cdsr_slam_graph {
    int max_nodes, max_edges;
    std::vector<Eigen::Vector3d> x;
    std::vector<Edge> edges;
};

extern "C" {

cdsr_slam_graph_t *cdsr_slam_graph_new(int max_nodes, int max_edges)
{
    if (max_nodes < 1 || max_edges < 1)
        return nullptr;
    try {
        auto *g = new cdsr_slam_graph;
        g->max_nodes = max_nodes;
        g->max_edges = max_edges;
        g->x.reserve((size_t)max_nodes);
        g->edges.reserve((size_t)max_edges);
        return g;
    } catch (const std::bad_alloc &) {
        return nullptr;
    }
}

void cdsr_slam_graph_free(cdsr_slam_graph_t *g) { delete g; }

cdsr_slam_graph_t *cdsr_slam_graph_clone(const cdsr_slam_graph_t *g)
{
    try {
        auto *c = new cdsr_slam_graph;
        c->max_nodes = (int)g->x.size() > 0 ? (int)g->x.size() : 1;
        c->max_edges = (int)g->edges.size() > 0 ? (int)g->edges.size() : 1;
        c->x = g->x; // a copy's capacity is its size
        c->edges = g->edges;
        return c;
    } catch (const std::bad_alloc &) {
        return nullptr;
    }
}

int cdsr_slam_graph_add_node(cdsr_slam_graph_t *g, const double pose[3])
{
    if ((int)g->x.size() >= g->max_nodes || !std::isfinite(pose[0]) || !std::isfinite(pose[1]) ||
        !std::isfinite(pose[2]))
        return -1;
    g->x.emplace_back(pose[0], pose[1], wrap(pose[2]));
    return (int)g->x.size() - 1;
}

int cdsr_slam_graph_add_edge(cdsr_slam_graph_t *g, int i, int j, const double z[3], const double info[9],
                             double robust, char *err, size_t errlen)
{
    int n = (int)g->x.size();
    if (i < 0 || j < 0 || i >= n || j >= n || i == j) {
        std::snprintf(err, errlen, "graph.cpp: edge (%d, %d): node index out of 0..%d or equal", i, j, n - 1);
        return -1;
    }
    if ((int)g->edges.size() >= g->max_edges) {
        std::snprintf(err, errlen, "graph.cpp: edge (%d, %d): graph full (%d edges)", i, j, g->max_edges);
        return -1;
    }
    Edge e;
    e.i = i;
    e.j = j;
    e.z = Eigen::Vector3d(z[0], z[1], wrap(z[2]));
    e.info = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(info);
    e.robust = robust;
    if (!e.z.allFinite() || !e.info.allFinite() || !std::isfinite(robust) || robust < 0) {
        std::snprintf(err, errlen, "graph.cpp: edge (%d, %d): z, info or robust not finite (or robust < 0)", i, j);
        return -1;
    }
    Eigen::LLT<Eigen::Matrix3d> llt(0.5 * (e.info + e.info.transpose()));
    if (llt.info() != Eigen::Success || (e.info - e.info.transpose()).cwiseAbs().maxCoeff() > 1e-9 * e.info.norm()) {
        std::snprintf(err, errlen, "graph.cpp: edge (%d, %d): info not symmetric positive definite", i, j);
        return -1;
    }
    g->edges.push_back(e);
    return (int)g->edges.size() - 1;
}

int cdsr_slam_graph_nnodes(const cdsr_slam_graph_t *g) { return (int)g->x.size(); }
int cdsr_slam_graph_nedges(const cdsr_slam_graph_t *g) { return (int)g->edges.size(); }

void cdsr_slam_graph_node(const cdsr_slam_graph_t *g, int i, double pose[3])
{
    pose[0] = g->x[(size_t)i][0];
    pose[1] = g->x[(size_t)i][1];
    pose[2] = g->x[(size_t)i][2];
}

void cdsr_slam_graph_set_node(cdsr_slam_graph_t *g, int i, const double pose[3])
{
    g->x[(size_t)i] = Eigen::Vector3d(pose[0], pose[1], wrap(pose[2]));
}

double cdsr_slam_graph_edge_chi2(const cdsr_slam_graph_t *g, int k)
{
    const Edge &e = g->edges[(size_t)k];
    Eigen::Vector3d r = edge_error(e, g->x[(size_t)e.i], g->x[(size_t)e.j], nullptr, nullptr);
    return r.dot(e.info * r);
}

static double total_cost(const cdsr_slam_graph_t *g)
{
    double c = 0;
    for (size_t k = 0; k < g->edges.size(); k++)
        c += kernel_cost(g->edges[k].robust, cdsr_slam_graph_edge_chi2(g, (int)k));
    return c;
}

int cdsr_slam_graph_optimize(cdsr_slam_graph_t *g, int max_iter, cdsr_slam_graph_result_t *res, char *err,
                             size_t errlen)
{
    cdsr_slam_graph_result_t r = {0, 0, 0, 0};
    r.chi2_before = r.chi2_after = total_cost(g);
    int n = (int)g->x.size();
    if (n < 2 || g->edges.empty()) {
        r.converged = 1;
        if (res)
            *res = r;
        return 0;
    }
    // Node 0 is fixed: the unknowns are nodes 1..n-1, three each.
    const int dim = 3 * (n - 1);
    try {
        std::vector<Eigen::Triplet<double>> trip;
        trip.reserve(g->edges.size() * 36 + (size_t)dim);
        Eigen::VectorXd b(dim);
        Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver;
        bool analysed = false;
        for (int it = 0; it < max_iter; it++) {
            trip.clear();
            b.setZero();
            for (const Edge &e : g->edges) {
                Eigen::Matrix3d A, B;
                Eigen::Vector3d er = edge_error(e, g->x[(size_t)e.i], g->x[(size_t)e.j], &A, &B);
                double w = kernel_weight(e.robust, er.dot(e.info * er));
                Eigen::Matrix3d W = w * e.info;
                const int bi = 3 * (e.i - 1), bj = 3 * (e.j - 1);
                const Eigen::Matrix3d *J[2] = {&A, &B};
                const int base[2] = {bi, bj};
                for (int p = 0; p < 2; p++) {
                    if (base[p] < 0)
                        continue;
                    b.segment<3>(base[p]) -= J[p]->transpose() * W * er;
                    for (int q = 0; q < 2; q++) {
                        if (base[q] < 0)
                            continue;
                        Eigen::Matrix3d H = J[p]->transpose() * W * *J[q];
                        for (int a = 0; a < 3; a++)
                            for (int c = 0; c < 3; c++)
                                trip.emplace_back(base[p] + a, base[q] + c, H(a, c));
                    }
                }
            }
            // A tiny diagonal keeps a node seen by no edge from making
            // the system singular; it moves a constrained node by nothing
            // measurable.
            for (int a = 0; a < dim; a++)
                trip.emplace_back(a, a, 1e-9);
            Eigen::SparseMatrix<double> H(dim, dim);
            H.setFromTriplets(trip.begin(), trip.end());
            if (!analysed) {
                solver.analyzePattern(H);
                analysed = true;
            }
            solver.factorize(H);
            if (solver.info() != Eigen::Success) {
                std::snprintf(err, errlen, "graph.cpp: the normal equations are singular (step %d)", it);
                return -1;
            }
            Eigen::VectorXd dx = solver.solve(b);
            if (!dx.allFinite()) {
                std::snprintf(err, errlen, "graph.cpp: the step is not finite (step %d)", it);
                return -1;
            }
            double maxd = 0;
            for (int k = 1; k < n; k++) {
                Eigen::Vector3d d = dx.segment<3>(3 * (k - 1));
                g->x[(size_t)k] += d;
                g->x[(size_t)k][2] = wrap(g->x[(size_t)k][2]);
                maxd = std::fmax(maxd, d.cwiseAbs().maxCoeff());
            }
            r.iterations = it + 1;
            if (maxd < 1e-6) {
                r.converged = 1;
                break;
            }
        }
    } catch (const std::bad_alloc &) {
        std::snprintf(err, errlen, "graph.cpp: out of memory for the normal equations (%d nodes)", n);
        return -1;
    }
    r.chi2_after = total_cost(g);
    if (res)
        *res = r;
    return 0;
}

} // extern "C"
