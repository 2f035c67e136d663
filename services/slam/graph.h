/* A 2D pose graph over keyframes (graph.cpp, Eigen), behind a C interface
 * so no C++ type leaks out. Nodes are keyframe poses in the map frame;
 * an edge (i, j, z, info) says "node j seen from node i is at z" with the
 * 3x3 information matrix info (inverse covariance, order x, y, theta).
 * Odometry between consecutive keyframes and loop closures (a keyframe's
 * scan matched against points laid down long before) are both edges; a
 * loop edge may be robust (Cauchy), so that a closure that disagrees with
 * the rest of the graph by many standard deviations counts for little.
 *
 * The optimisation is Gauss-Newton on the sum of squared Mahalanobis
 * errors, node 0 held fixed (it is the map frame's origin). Why Eigen's
 * sparse Cholesky (SimplicialLDLT) and not Ceres: the problem is one
 * fixed, tiny cost (3-dof poses, 3-dof relative-pose errors) whose
 * Jacobians are four lines each by hand; a graph here has hundreds to a
 * few thousand keyframes, so each normal-equation system is a banded
 * sparse matrix with a few loop fill-ins that a simplicial factorisation
 * solves in a few milliseconds; Eigen is already the EKF's dependency and
 * header-only, so nothing new is linked, and the solver's behaviour is a
 * pure function of its inputs (no thread pool, no solver options to
 * keep in step). Ceres would bring automatic differentiation, manifolds
 * and trust-region strategies this problem does not need.
 *
 * Bounds: at most max_nodes nodes and max_edges edges, both fixed at
 * creation (an add beyond them returns -1).
 * Ownership: cdsr_slam_graph_new() allocates, cdsr_slam_graph_free()
 * releases; every other function writes into caller-owned memory. No C++
 * exception leaves these functions. */
#ifndef CDSR_SLAM_GRAPH_H
#define CDSR_SLAM_GRAPH_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct cdsr_slam_graph cdsr_slam_graph_t;

/* What one optimisation did. */
typedef struct cdsr_slam_graph_result {
    int iterations;      /* Gauss-Newton steps taken */
    double chi2_before;  /* sum of (robustified) squared Mahalanobis errors */
    double chi2_after;
    int converged;       /* 1 when the last step was below the tolerance */
} cdsr_slam_graph_result_t;

/* NULL when a bound is < 1 or memory runs out. */
cdsr_slam_graph_t *cdsr_slam_graph_new(int max_nodes, int max_edges);
void cdsr_slam_graph_free(cdsr_slam_graph_t *g);
/* A copy holding exactly g's nodes and edges (nothing more can be added to
 * it), for an optimisation on another thread while g grows; NULL when
 * memory runs out. */
cdsr_slam_graph_t *cdsr_slam_graph_clone(const cdsr_slam_graph_t *g);

/* Adds a node at pose (x, y, theta); returns its index, or -1 when the
 * graph is full or the pose is not finite. */
int cdsr_slam_graph_add_node(cdsr_slam_graph_t *g, const double pose[3]);

/* Adds the edge i -> j with measurement z (j in i's frame) and information
 * info (symmetric positive definite, row-major). robust > 0: the edge's
 * squared error e is weighted by Cauchy's rho(e) = robust^2 log(1 + e /
 * robust^2) (robust in standard deviations); 0: plain least squares.
 * Returns the edge's index, or -1 with a message in err (an index out of
 * range, i == j, a matrix not positive definite, a non-finite value, the
 * graph full). */
int cdsr_slam_graph_add_edge(cdsr_slam_graph_t *g, int i, int j, const double z[3], const double info[9],
                             double robust, char *err, size_t errlen);

int cdsr_slam_graph_nnodes(const cdsr_slam_graph_t *g);
int cdsr_slam_graph_nedges(const cdsr_slam_graph_t *g);
void cdsr_slam_graph_node(const cdsr_slam_graph_t *g, int i, double pose[3]);
/* Replaces node i's pose (0 < i < nnodes; a new initial guess). */
void cdsr_slam_graph_set_node(cdsr_slam_graph_t *g, int i, const double pose[3]);

/* Edge k's current squared Mahalanobis error (not robustified). */
double cdsr_slam_graph_edge_chi2(const cdsr_slam_graph_t *g, int k);

/* At most max_iter Gauss-Newton steps, stopping when no pose moves more
 * than 1e-6 m / 1e-6 rad. Returns 0, or -1 with a message in err (the
 * normal equations singular, memory ran out); the nodes are then as they
 * were before the failed step. */
int cdsr_slam_graph_optimize(cdsr_slam_graph_t *g, int max_iter, cdsr_slam_graph_result_t *res, char *err,
                             size_t errlen);

#ifdef __cplusplus
}
#endif

#endif
