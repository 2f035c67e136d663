/* The EKF over the robot pose and line landmarks (ekf.cpp, Eigen), behind a
 * C interface so no C++ type leaks out. State: (x, y, theta, rho_1,
 * alpha_1, ..., rho_n, alpha_n), landmarks in the map frame; a landmark's
 * rho may go negative ((-rho, alpha) is the same line as (rho, alpha + pi)).
 * Observations are lines in the robot frame with rho >= 0.
 *
 * Ownership: cdsr_slam_ekf_new() allocates, cdsr_slam_ekf_free() releases.
 * Predict and add allocate nothing; the updates and merge allocate
 * temporaries and return -1 when memory runs out (then the filter may be
 * part-updated: drop it). No C++ exception leaves these functions. */
#ifndef CDSR_SLAM_EKF_H
#define CDSR_SLAM_EKF_H

#ifdef __cplusplus
extern "C" {
#endif

typedef struct cdsr_slam_ekf cdsr_slam_ekf_t;

cdsr_slam_ekf_t *cdsr_slam_ekf_new(int max_landmarks, const double pose[3], const double cov[9]);
void cdsr_slam_ekf_free(cdsr_slam_ekf_t *e);

int cdsr_slam_ekf_nlandmarks(const cdsr_slam_ekf_t *e);
void cdsr_slam_ekf_pose(const cdsr_slam_ekf_t *e, double pose[3], double cov[9]);
void cdsr_slam_ekf_landmark(const cdsr_slam_ekf_t *e, int i, double z[2], double cov[4]);

/* Moves the robot by u (robot frame) with the increment's covariance Q. */
void cdsr_slam_ekf_predict(cdsr_slam_ekf_t *e, const double u[3], const double Q[9]);

/* Predicted observation of landmark i (robot frame, rho >= 0), the
 * innovation z - zhat (angle wrapped) and its squared Mahalanobis distance
 * given the measurement covariance R. */
double cdsr_slam_ekf_gate(const cdsr_slam_ekf_t *e, int i, const double z[2], const double R[4],
                          double innov[2]);

/* Every landmark's predicted observation, zhat[2i..2i+1] (rho >= 0). */
void cdsr_slam_ekf_predict_all(const cdsr_slam_ekf_t *e, double *zhat);

/* One batch update with k observations z[2j..] of landmarks lm[j].
 * Returns 0, or -1 when the innovation covariance is not positive definite
 * (the state is then unchanged) or memory runs out. */
int cdsr_slam_ekf_update(cdsr_slam_ekf_t *e, int k, const int *lm, const double *z, const double *R);

/* Updates with a direct measurement z of the robot pose (covariance R);
 * writes its squared Mahalanobis distance to *d2 and applies it only when
 * below max_d2. Returns 1 applied, 0 gated out, -1 numerical failure or out
 * of memory. */
int cdsr_slam_ekf_update_pose(cdsr_slam_ekf_t *e, const double z[3], const double R[9], double max_d2, double *d2);

/* Adds the observed line z (robot frame) as a landmark; returns its index,
 * or -1 when the state is full. */
int cdsr_slam_ekf_add(cdsr_slam_ekf_t *e, const double z[2], const double R[4]);

/* Squared Mahalanobis distance between landmarks i and j as lines (either
 * sign convention); *flip says j matches i as (-rho, alpha + pi). */
double cdsr_slam_ekf_landmark_chi2(const cdsr_slam_ekf_t *e, int i, int j, int *flip);

/* Fuses landmark j into i (an exact constraint update), then removes j; the
 * landmarks after j move down by one. Returns 0, or -1 (not positive
 * definite, or out of memory). */
int cdsr_slam_ekf_merge(cdsr_slam_ekf_t *e, int i, int j);

/* Moves the map by a rigid motion of the plane per part, (tx, ty, dtheta):
 * a point p goes to R(dtheta) p + t. The pose by pose_move, landmark i by
 * landmark_move[3i..3i+2] (as a pose graph re-anchors each on its
 * keyframe); the covariance goes through the motion's Jacobian, the
 * motion itself taken as exact. Returns 0, or -1 when memory for the
 * products' temporaries ran out (as for the updates: drop the filter). */
int cdsr_slam_ekf_move(cdsr_slam_ekf_t *e, const double pose_move[3], const double *landmark_move);

#ifdef __cplusplus
}
#endif

#endif
