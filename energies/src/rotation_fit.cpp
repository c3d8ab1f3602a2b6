#include "sqe/energies/rotation_fit.h"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>

namespace sqe {

namespace {

double squared(double x) { return x * x; }

/// |(a, b)|: sqrt(a^2 + b^2) is as accurate as hypot (1 ulp) and several times cheaper, unless
/// the squares overflow or underflow: outside that range hypot takes over.
double length(double a, double b) {
  const double r = std::sqrt(a * a + b * b);
  return r > 1e-150 && r < 1e150 ? r : std::hypot(a, b);
}

}  // namespace

Eigen::Vector2d singular_values(const Eigen::Matrix2d& F) {
  if (!F.allFinite()) return Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());
  const double largest = F.cwiseAbs().maxCoeff();
  if (largest == 0.0) return Eigen::Vector2d::Zero();
  // Scaled by a power of two (exact) to entries of about 1: det F neither underflows nor overflows.
  const double scale = std::ldexp(1.0, std::ilogb(largest));
  const Eigen::Matrix2d G = F / scale;
  const double sum = std::sqrt(squared(G(0, 0) + G(1, 1)) + squared(G(1, 0) - G(0, 1)));
  const double difference = std::sqrt(squared(G(0, 0) - G(1, 1)) + squared(G(1, 0) + G(0, 1)));
  const double s0 = 0.5 * (sum + difference);
  const double s1 = std::min(s0, std::abs(G(0, 0) * G(1, 1) - G(0, 1) * G(1, 0)) / s0);
  return {scale * s0, scale * s1};
}

Eigen::Matrix2d closest_rotation(const Eigen::Matrix2d& F) {
  const double a = F(0, 0) + F(1, 1), b = F(1, 0) - F(0, 1);
  const double r = length(a, b);
  if (r > 0.0 && std::isfinite(r)) {
    Eigen::Matrix2d R;
    R << a / r, -b / r, b / r, a / r;
    return R;
  }
  const Eigen::JacobiSVD<Eigen::Matrix2d> svd(F, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix2d U = svd.matrixU();
  const Eigen::Matrix2d V = svd.matrixV();
  if ((U * V.transpose()).determinant() < 0.0) U.col(1) *= -1.0;  // smallest singular value last
  return U * V.transpose();
}

Eigen::Matrix3d closest_rotation_3d_svd(const Eigen::Matrix3d& F) {
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(F, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d S = svd.matrixU();
  const Eigen::Matrix3d T = svd.matrixV();
  if ((S * T.transpose()).determinant() < 0.0) S.col(2) *= -1.0;  // singular values decrease
  return S * T.transpose();
}

namespace {

/// The cofactor matrix C of X (X^-T = C / det X); returns det X.
double cofactor(const Eigen::Matrix3d& X, Eigen::Matrix3d& C) {
  C.col(0) = X.col(1).cross(X.col(2));
  C.col(1) = X.col(2).cross(X.col(0));
  C.col(2) = X.col(0).cross(X.col(1));
  // The rows of X^-1 are these cross products over det X.
  return X.col(0).dot(C.col(0));
}

}  // namespace

bool try_polar_rotation_3d(const Eigen::Matrix3d& F, Eigen::Matrix3d& R) {
  const double size = F.norm();
  if (!(size > 0.0) || !std::isfinite(size)) return false;
  Eigen::Matrix3d X = F * (1.0 / size);  // |X|_F = 1: det X <= 3^-1.5
  Eigen::Matrix3d C;
  double det = cofactor(X, C);
  if (!(det > 1e-6)) return false;
  for (int step = 0; step < 30; ++step) {
    // X <- (g X + X^-T / g) / 2 with X^-T = C / det: one cofactor matrix per step, no divisions
    // of matrices. The scaling g = (|X^-T|_F / |X|_F)^(1/2) speeds up the first steps; near the
    // polar factor it is ~1, and unscaled steps finish with full accuracy.
    const double g = step < 4 ? std::sqrt(std::sqrt(C.squaredNorm() / (det * det * X.squaredNorm()))) : 1.0;
    const Eigen::Matrix3d next = (0.5 * g) * X + (0.5 / (g * det)) * C;
    const double change = (next - X).squaredNorm();
    X = next;
    det = cofactor(X, C);
    if (!(det > 0.0)) return false;
    // Near the polar factor Q, X = Q (I + H) and the step halves H^2: after a change below
    // 1e-5 the error is ~1e-11, and one more step reaches round-off.
    if (change < 1e-10) {
      R = 0.5 * X + (0.5 / det) * C;
      return true;
    }
  }
  return false;
}

bool try_completed_polar_rotation_3d(const Eigen::Matrix3d& F, Eigen::Matrix3d& R) {
  const double size = F.norm();
  if (!(size > 0.0) || !std::isfinite(size)) return false;
  // F = U S V^T, s = det(U V^T): cof(F) = s U diag(s2 s3, s1 s3, s1 s2) V^T, so F + cof(F)/|F|
  // has F's singular vectors and the values s1 + s s2 s3/|F|, s2 + s s1 s3/|F|, s3 + s s1 s2/|F|.
  // The first two stay >= 0 (|F| >= s1); the third is far from 0 for a flat F (s3 ~ 0) and
  // negative where s = -1 and s3 is small. Where the sum has det > 0, its polar factor is
  // U diag(1, 1, s) V^T: F's closest rotation.
  Eigen::Matrix3d C;
  cofactor(F, C);
  return try_polar_rotation_3d(F + C * (1.0 / size), R);
}

Eigen::Matrix3d closest_rotation_3d_by_polar_or_svd(const Eigen::Matrix3d& F) {
  Eigen::Matrix3d R;
  if (try_polar_rotation_3d(F, R) || try_completed_polar_rotation_3d(F, R)) return R;
  return closest_rotation_3d_svd(F);
}

Eigen::Matrix3d closest_rotation_3d(const Eigen::Matrix3d& F) {
  Eigen::Matrix3d R;
  if (try_polar_rotation_3d(F, R) || try_quaternion_rotation_3d(F, R) || try_completed_polar_rotation_3d(F, R)) return R;
  return closest_rotation_3d_svd(F);
}

}  // namespace sqe
