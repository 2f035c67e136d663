// The EKF of ekf.h. Storage is allocated once at the state's full size and
// the live state is its top-left corner, so P is never reallocated; predict
// and add allocate nothing, the updates and merge allocate temporaries
// (Eigen throws std::bad_alloc), which each C entry below catches: no C++
// exception reaches a C frame.
#include "ekf.h"

#include <Eigen/Dense>
#include <cmath>
#include <new>
#include <utility>
#include <vector>

using Eigen::MatrixXd;
using Eigen::VectorXd;

namespace {

double wrap(double a)
{
    a = std::fmod(a, 2.0 * M_PI);
    if (a <= -M_PI)
        a += 2.0 * M_PI;
    else if (a > M_PI)
        a -= 2.0 * M_PI;
    return a;
}

// One measurement row of H: at most five non-zero entries.
struct Row {
    int idx[5];
    double val[5];
    int nnz;
};

} // namespace

struct cdsr_slam_ekf {
    int max_landmarks;
    int n; // live state size
    VectorXd X;
    MatrixXd P;
    // Scratch for updates, sized for the largest batch seen so far.
    MatrixXd PHt, W;
};

namespace {

// The robot-frame observation of landmark i and its two rows of H.
void observe(const cdsr_slam_ekf *e, int i, double zhat[2], Row rows[2])
{
    int l = 3 + 2 * i;
    double x = e->X(0), y = e->X(1), th = e->X(2);
    double rho = e->X(l), al = e->X(l + 1);
    double c = std::cos(al), s = std::sin(al);
    double rr = rho - (x * c + y * s);
    double ar = al - th;
    double sg = 1.0;
    if (rr < 0) {
        rr = -rr;
        ar += M_PI;
        sg = -1.0;
    }
    zhat[0] = rr;
    zhat[1] = wrap(ar);
    rows[0] = Row{{0, 1, 2, l, l + 1}, {-sg * c, -sg * s, 0.0, sg, sg * (x * s - y * c)}, 5};
    rows[1] = Row{{2, l + 1, 0, 0, 0}, {-1.0, 1.0, 0, 0, 0}, 2};
}

// Sparse rows: PHt = P H^T (n x m), S = H P H^T + R.
void project(cdsr_slam_ekf *e, int m, const Row *rows, MatrixXd &PHt, MatrixXd &S)
{
    int n = e->n;
    PHt.resize(n, m);
    for (int j = 0; j < m; j++) {
        PHt.col(j).setZero();
        for (int q = 0; q < rows[j].nnz; q++)
            PHt.col(j) += rows[j].val[q] * e->P.col(rows[j].idx[q]).head(n);
    }
    for (int j = 0; j < m; j++)
        for (int k = 0; k < m; k++) {
            double v = 0;
            for (int q = 0; q < rows[j].nnz; q++)
                v += rows[j].val[q] * PHt(rows[j].idx[q], k);
            S(j, k) += v;
        }
}

int update_rows(cdsr_slam_ekf *e, int m, const Row *rows, const VectorXd &nu, MatrixXd S)
{
    int n = e->n;
    project(e, m, rows, e->PHt, S);
    Eigen::LLT<MatrixXd> llt(S);
    if (llt.info() != Eigen::Success)
        return -1;
    // With S = L L^T, K nu = W (L^-1 nu) and K S K^T = W W^T, W = PHt L^-T.
    e->W = llt.matrixL().solve(e->PHt.transpose()).transpose();
    VectorXd v = llt.matrixL().solve(nu);
    e->X.head(n).noalias() += e->W * v;
    auto Pn = e->P.topLeftCorner(n, n);
    Pn.selfadjointView<Eigen::Lower>().rankUpdate(e->W, -1.0);
    Pn.triangularView<Eigen::StrictlyUpper>() = Pn.transpose();
    e->X(2) = wrap(e->X(2));
    for (int l = 4; l < n; l += 2)
        e->X(l) = wrap(e->X(l));
    return 0;
}

} // namespace

extern "C" {

cdsr_slam_ekf_t *cdsr_slam_ekf_new(int max_landmarks, const double pose[3], const double cov[9])
{
    cdsr_slam_ekf *e = new (std::nothrow) cdsr_slam_ekf;
    if (!e)
        return nullptr;
    try {
        int N = 3 + 2 * max_landmarks;
        e->max_landmarks = max_landmarks;
        e->n = 3;
        e->X = VectorXd::Zero(N);
        e->P = MatrixXd::Zero(N, N);
    } catch (...) {
        delete e;
        return nullptr;
    }
    for (int i = 0; i < 3; i++) {
        e->X(i) = pose[i];
        for (int j = 0; j < 3; j++)
            e->P(i, j) = cov[3 * i + j];
    }
    return e;
}

void cdsr_slam_ekf_free(cdsr_slam_ekf_t *e) { delete e; }

int cdsr_slam_ekf_nlandmarks(const cdsr_slam_ekf_t *e) { return (e->n - 3) / 2; }

void cdsr_slam_ekf_pose(const cdsr_slam_ekf_t *e, double pose[3], double cov[9])
{
    for (int i = 0; i < 3; i++) {
        pose[i] = e->X(i);
        for (int j = 0; j < 3; j++)
            cov[3 * i + j] = e->P(i, j);
    }
}

void cdsr_slam_ekf_landmark(const cdsr_slam_ekf_t *e, int i, double z[2], double cov[4])
{
    int l = 3 + 2 * i;
    z[0] = e->X(l);
    z[1] = e->X(l + 1);
    cov[0] = e->P(l, l);
    cov[1] = e->P(l, l + 1);
    cov[2] = e->P(l + 1, l);
    cov[3] = e->P(l + 1, l + 1);
}

void cdsr_slam_ekf_predict(cdsr_slam_ekf_t *e, const double u[3], const double Q[9])
{
    int n = e->n;
    double th = e->X(2), c = std::cos(th), s = std::sin(th);
    Eigen::Matrix3d F = Eigen::Matrix3d::Identity(), G = Eigen::Matrix3d::Identity();
    F(0, 2) = -s * u[0] - c * u[1];
    F(1, 2) = c * u[0] - s * u[1];
    G(0, 0) = c;
    G(0, 1) = -s;
    G(1, 0) = s;
    G(1, 1) = c;
    Eigen::Matrix3d Qm;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            Qm(i, j) = Q[3 * i + j];
    e->X(0) += c * u[0] - s * u[1];
    e->X(1) += s * u[0] + c * u[1];
    e->X(2) = wrap(th + u[2]);
    Eigen::Matrix3d Prr = e->P.topLeftCorner<3, 3>();
    e->P.topLeftCorner<3, 3>() = F * Prr * F.transpose() + G * Qm * G.transpose();
    // The robot-landmark blocks, a column at a time (no temporary matrix).
    for (int j = 3; j < n; j++) {
        Eigen::Vector3d col = F * e->P.block<3, 1>(0, j);
        e->P.block<3, 1>(0, j) = col;
        e->P.block<1, 3>(j, 0) = col.transpose();
    }
}

void cdsr_slam_ekf_predict_all(const cdsr_slam_ekf_t *e, double *zhat)
{
    double x = e->X(0), y = e->X(1), th = e->X(2);
    for (int l = 3, i = 0; l < e->n; l += 2, i++) {
        double rho = e->X(l), al = e->X(l + 1);
        double rr = rho - (x * std::cos(al) + y * std::sin(al)), ar = al - th;
        if (rr < 0) {
            rr = -rr;
            ar += M_PI;
        }
        zhat[2 * i] = rr;
        zhat[2 * i + 1] = wrap(ar);
    }
}

double cdsr_slam_ekf_gate(const cdsr_slam_ekf_t *e, int i, const double z[2], const double R[4],
                          double innov[2])
{
    double zhat[2];
    Row rows[2];
    observe(e, i, zhat, rows);
    double S[2][2] = {{R[0], R[1]}, {R[2], R[3]}};
    for (int a = 0; a < 2; a++)
        for (int b = 0; b < 2; b++)
            for (int p = 0; p < rows[a].nnz; p++)
                for (int q = 0; q < rows[b].nnz; q++)
                    S[a][b] += rows[a].val[p] * e->P(rows[a].idx[p], rows[b].idx[q]) * rows[b].val[q];
    innov[0] = z[0] - zhat[0];
    innov[1] = wrap(z[1] - zhat[1]);
    double det = S[0][0] * S[1][1] - S[0][1] * S[1][0];
    if (!(det > 0))
        return INFINITY;
    return (S[1][1] * innov[0] * innov[0] - (S[0][1] + S[1][0]) * innov[0] * innov[1] +
            S[0][0] * innov[1] * innov[1]) / det;
}

int cdsr_slam_ekf_update(cdsr_slam_ekf_t *e, int k, const int *lm, const double *z, const double *R)
{
    if (k <= 0)
        return 0;
    int m = 2 * k;
    try {
        std::vector<Row> rows(m);
        VectorXd nu(m);
        MatrixXd S = MatrixXd::Zero(m, m);
        for (int j = 0; j < k; j++) {
            double zhat[2];
            observe(e, lm[j], zhat, &rows[2 * j]);
            nu(2 * j) = z[2 * j] - zhat[0];
            nu(2 * j + 1) = wrap(z[2 * j + 1] - zhat[1]);
            for (int a = 0; a < 2; a++)
                for (int b = 0; b < 2; b++)
                    S(2 * j + a, 2 * j + b) = R[4 * j + 2 * a + b];
        }
        return update_rows(e, m, rows.data(), nu, std::move(S));
    } catch (...) {
        return -1;
    }
}

int cdsr_slam_ekf_update_pose(cdsr_slam_ekf_t *e, const double z[3], const double R[9], double max_d2, double *d2)
{
    Row rows[3] = {Row{{0, 0, 0, 0, 0}, {1, 0, 0, 0, 0}, 1}, Row{{1, 0, 0, 0, 0}, {1, 0, 0, 0, 0}, 1},
                   Row{{2, 0, 0, 0, 0}, {1, 0, 0, 0, 0}, 1}};
    try {
        VectorXd nu(3);
        nu << z[0] - e->X(0), z[1] - e->X(1), wrap(z[2] - e->X(2));
        MatrixXd S(3, 3);
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++)
                S(i, j) = R[3 * i + j] + e->P(i, j);
        Eigen::LLT<MatrixXd> llt(S);
        if (llt.info() != Eigen::Success)
            return -1;
        *d2 = nu.dot(llt.solve(nu));
        if (!(*d2 < max_d2))
            return 0;
        MatrixXd Rm(3, 3);
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++)
                Rm(i, j) = R[3 * i + j];
        return update_rows(e, 3, rows, nu, std::move(Rm)) == 0 ? 1 : -1;
    } catch (...) {
        return -1;
    }
}

int cdsr_slam_ekf_add(cdsr_slam_ekf_t *e, const double z[2], const double R[4])
{
    if ((e->n - 3) / 2 >= e->max_landmarks)
        return -1;
    int n = e->n, l = n;
    double x = e->X(0), y = e->X(1), th = e->X(2);
    double al = wrap(z[1] + th);
    double c = std::cos(al), s = std::sin(al);
    double t = -x * s + y * c;
    double rho = z[0] + x * c + y * s;
    Eigen::Matrix<double, 2, 3> Gx;
    Eigen::Matrix2d Gz, Rm;
    Gx << c, s, t, 0, 0, 1;
    Gz << 1, t, 0, 1;
    Rm << R[0], R[1], R[2], R[3];
    if (rho < 0) {
        rho = -rho;
        al = wrap(al + M_PI);
        Gx.row(0) *= -1.0;
        Gz.row(0) *= -1.0;
    }
    e->X(l) = rho;
    e->X(l + 1) = al;
    // The new rows, a column at a time (no temporary matrix).
    for (int j = 0; j < n; j++) {
        Eigen::Vector2d col = Gx * e->P.block<3, 1>(0, j);
        e->P.block<2, 1>(l, j) = col;
        e->P.block<1, 2>(j, l) = col.transpose();
    }
    e->P.block<2, 2>(l, l) =
        Gx * e->P.topLeftCorner<3, 3>() * Gx.transpose() + Gz * Rm * Gz.transpose();
    e->n = n + 2;
    return (l - 3) / 2;
}

int cdsr_slam_ekf_move(cdsr_slam_ekf_t *e, const double pose_move[3], const double *landmark_move)
{
    int n = e->n;
    double c = std::cos(pose_move[2]), s = std::sin(pose_move[2]);
    Eigen::Matrix3d J0;
    J0 << c, -s, 0, s, c, 0, 0, 0, 1;
    // A line's rho' = rho + cos(alpha') tx + sin(alpha') ty, alpha' = alpha +
    // dtheta: its Jacobian's one off-diagonal term, at the moved alpha.
    auto line_jacobian = [&](int i, double moved_alpha) {
        const double *m = &landmark_move[3 * i];
        Eigen::Matrix2d J;
        J << 1, -std::sin(moved_alpha) * m[0] + std::cos(moved_alpha) * m[1], 0, 1;
        return J;
    };
    try {
        // P' = J P J^T with J block-diagonal: blocks of rows, then of columns.
        e->P.block(0, 0, 3, n) = J0 * e->P.block(0, 0, 3, n);
        for (int l = 3, i = 0; l < n; l += 2, i++)
            e->P.block(l, 0, 2, n) = line_jacobian(i, e->X(l + 1) + landmark_move[3 * i + 2]) * e->P.block(l, 0, 2, n);
        e->P.block(0, 0, n, 3) = e->P.block(0, 0, n, 3) * J0.transpose();
        for (int l = 3, i = 0; l < n; l += 2, i++)
            e->P.block(0, l, n, 2) =
                e->P.block(0, l, n, 2) * line_jacobian(i, e->X(l + 1) + landmark_move[3 * i + 2]).transpose();
    } catch (...) {
        return -1;
    }
    double x = e->X(0), y = e->X(1);
    e->X(0) = c * x - s * y + pose_move[0];
    e->X(1) = s * x + c * y + pose_move[1];
    e->X(2) = wrap(e->X(2) + pose_move[2]);
    for (int l = 3, i = 0; l < n; l += 2, i++) {
        const double *m = &landmark_move[3 * i];
        double a = wrap(e->X(l + 1) + m[2]);
        e->X(l) += std::cos(a) * m[0] + std::sin(a) * m[1];
        e->X(l + 1) = a;
    }
    return 0;
}

static void difference(const cdsr_slam_ekf *e, int i, int j, int flip, double d[2], Row rows[2])
{
    int a = 3 + 2 * i, b = 3 + 2 * j;
    double sr = flip ? 1.0 : -1.0;
    d[0] = e->X(a) + sr * e->X(b);
    d[1] = wrap(e->X(a + 1) - e->X(b + 1) - (flip ? M_PI : 0.0));
    rows[0] = Row{{a, b, 0, 0, 0}, {1.0, sr, 0, 0, 0}, 2};
    rows[1] = Row{{a + 1, b + 1, 0, 0, 0}, {1.0, -1.0, 0, 0, 0}, 2};
}

double cdsr_slam_ekf_landmark_chi2(const cdsr_slam_ekf_t *e, int i, int j, int *flip)
{
    double da = wrap(e->X(3 + 2 * i + 1) - e->X(3 + 2 * j + 1));
    *flip = std::fabs(da) > M_PI / 2;
    double d[2];
    Row rows[2];
    difference(e, i, j, *flip, d, rows);
    double S[2][2] = {{0, 0}, {0, 0}};
    for (int p = 0; p < 2; p++)
        for (int q = 0; q < 2; q++)
            for (int u = 0; u < rows[p].nnz; u++)
                for (int v = 0; v < rows[q].nnz; v++)
                    S[p][q] += rows[p].val[u] * e->P(rows[p].idx[u], rows[q].idx[v]) * rows[q].val[v];
    double det = S[0][0] * S[1][1] - S[0][1] * S[1][0];
    if (!(det > 0))
        return INFINITY;
    return (S[1][1] * d[0] * d[0] - 2 * S[0][1] * d[0] * d[1] + S[0][0] * d[1] * d[1]) / det;
}

int cdsr_slam_ekf_merge(cdsr_slam_ekf_t *e, int i, int j)
{
    int flip;
    cdsr_slam_ekf_landmark_chi2(e, i, j, &flip);
    double d[2];
    Row rows[2];
    difference(e, i, j, flip, d, rows);
    try {
        VectorXd nu(2);
        nu << -d[0], -d[1];
        // A tiny measurement noise keeps S positive definite when the two
        // landmarks are already fully correlated.
        MatrixXd S = MatrixXd::Identity(2, 2) * 1e-10;
        if (update_rows(e, 2, rows, nu, std::move(S)) < 0)
            return -1;
    } catch (...) {
        return -1;
    }
    // Landmark j's two rows and columns removed, in place: each element
    // moves up or left by two, read before it is overwritten.
    int n = e->n, b = 3 + 2 * j;
    for (int r = b; r + 2 < n; r++)
        e->X(r) = e->X(r + 2);
    for (int c = 0; c < n; c++)
        for (int r = b; r + 2 < n; r++)
            e->P(r, c) = e->P(r + 2, c);
    for (int c = b; c + 2 < n; c++)
        for (int r = 0; r < n; r++)
            e->P(r, c) = e->P(r, c + 2);
    e->n = n - 2;
    return 0;
}

} // extern "C"
