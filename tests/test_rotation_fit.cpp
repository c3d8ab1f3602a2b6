// The closed-form / Newton rotation fits of the local steps against the SVD they replace.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "sqe/energies/rotation_fit.h"
#include "sqe/energies/surface_geometry.h"

namespace sqe {
namespace {

Eigen::Matrix3d random_rotation(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized().toRotationMatrix();
}

/// R diag(s) Q with singular values s.
Eigen::Matrix3d with_singular_values(std::mt19937& rng, const Eigen::Vector3d& s) {
  return random_rotation(rng) * s.asDiagonal() * random_rotation(rng);
}

Eigen::Matrix2d closest_rotation_2d_svd(const Eigen::Matrix2d& F) {
  const Eigen::JacobiSVD<Eigen::Matrix2d> svd(F, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix2d U = svd.matrixU();
  if ((U * svd.matrixV().transpose()).determinant() < 0.0) U.col(1) *= -1.0;
  return U * svd.matrixV().transpose();
}

TEST(RotationFit, PlanarClosedFormEqualsTheSvd) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  int inverted = 0;
  for (int k = 0; k < 20000; ++k) {
    Eigen::Matrix2d F;
    F << u(rng), u(rng), u(rng), u(rng);
    inverted += F.determinant() < 0.0;
    const Eigen::Matrix2d R = closest_rotation(F);
    EXPECT_NEAR(R.determinant(), 1.0, 1e-15);
    // The maximiser of tr(R^T F) = a cos t + b sin t is unique unless a = b = 0; its sensitivity
    // is 1 / |(a, b)|.
    const double r = std::hypot(F(0, 0) + F(1, 1), F(1, 0) - F(0, 1));
    ASSERT_LT((R - closest_rotation_2d_svd(F)).norm() * r, 1e-14 * (1.0 + F.norm())) << F;
  }
  EXPECT_GT(inverted, 5000);
  EXPECT_EQ(closest_rotation(Eigen::Matrix2d::Zero()), closest_rotation_2d_svd(Eigen::Matrix2d::Zero()));
}

TEST(RotationFit, PlanarSingularValuesEqualTheSvd) {
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (int k = 0; k < 20000; ++k) {
    Eigen::Matrix2d F;
    F << u(rng), u(rng), u(rng), u(rng);
    if (k % 4 == 1) F.col(1) = 0.3 * F.col(0);  // rank one
    if (k % 4 == 2) F *= 1e-200;                // squares underflow
    if (k % 4 == 3) F(1, 1) = F(0, 1) * F(1, 0) / F(0, 0) * (1.0 + 1e-9);  // det F ~ 1e-9 F01 F10
    const Eigen::Vector2d s = singular_values(F), svd = Eigen::JacobiSVD<Eigen::Matrix2d>(F).singularValues();
    ASSERT_LE(std::abs(s(0) - svd(0)), 1e-14 * svd(0)) << F;
    // The smaller one to the SVD's absolute accuracy (~eps s0), relatively wherever it is
    // well above that; through det F its relative accuracy holds also where the SVD's does not.
    ASSERT_LE(std::abs(s(1) - svd(1)), 4e-16 * svd(0) + 1e-13 * svd(1)) << F;
    ASSERT_LE(s(1), s(0));
  }
  EXPECT_EQ(singular_values(Eigen::Matrix2d::Zero()), Eigen::Vector2d::Zero());
  Eigen::Matrix2d nan = Eigen::Matrix2d::Zero();
  nan(0, 0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(singular_values(nan).array().isNaN().all());
  Eigen::Matrix2d similarity;
  similarity << 3.0, -4.0, 4.0, 3.0;
  EXPECT_NEAR(singular_values(similarity)(1), 5.0, 1e-15 * 5.0);
  EXPECT_EQ(singular_values(similarity)(0), 5.0);
}

TEST(RotationFit, CompletedIterationEqualsTheSvdOnFlatAndInvertedMatrices) {
  // Nearly planar covariances (s3 from 1e-12 to 1e-2 of s1) and inverted ones (s3 < 0 up to
  // -0.3 s1), at scales 1e-6 .. 1e6: the completed iteration takes nearly all of them and agrees
  // with the SVD to its round-off, relative to the closest rotation's sensitivity 1 / (s2 - |s3|).
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int completed = 0;
  double worst = 0.0;
  for (int k = 0; k < 20000; ++k) {
    const double scale = std::pow(10.0, 12.0 * unit(rng) - 6.0);
    const double s2 = 0.2 + 0.8 * unit(rng);
    const double s3 = k % 2 ? std::pow(10.0, -12.0 + 10.0 * unit(rng)) : -0.3 * s2 * unit(rng);
    const Eigen::Matrix3d F = scale * with_singular_values(rng, {1.0, s2, s3});
    Eigen::Matrix3d R;
    if (try_polar_rotation_3d(F, R)) continue;
    if (!try_completed_polar_rotation_3d(F, R)) continue;
    ++completed;
    EXPECT_EQ(closest_rotation_3d_by_polar_or_svd(F), R);
    worst = std::max(worst, (R - closest_rotation_3d_svd(F)).norm() * (s2 - std::abs(s3)));
    EXPECT_NEAR(R.determinant(), 1.0, 1e-14);
  }
  EXPECT_GT(completed, 15000);
  EXPECT_LT(worst, 5e-15);  // measured 2.4e-15, as the SVD's own round-off
}

TEST(RotationFit, NewtonPolarFactorEqualsTheSvdToRoundOff) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> log_spread(-5.0, 0.0);
  double worst = 0.0;
  int fast = 0;
  for (int k = 0; k < 20000; ++k) {
    // Condition numbers up to 1e5, scales from 1e-8 to 1e8.
    const double scale = std::pow(10.0, 16.0 * (k % 17) / 16.0 - 8.0);
    const Eigen::Vector3d s(1.0, std::pow(10.0, log_spread(rng) / 2), std::pow(10.0, log_spread(rng)));
    const Eigen::Matrix3d F = scale * with_singular_values(rng, s);
    Eigen::Matrix3d R;
    const bool took_fast_path = try_polar_rotation_3d(F, R);
    fast += took_fast_path;
    const Eigen::Matrix3d reference = closest_rotation_3d_svd(F);
    const Eigen::Matrix3d result = closest_rotation_3d_by_polar_or_svd(F);
    Eigen::Matrix3d completed;
    if (took_fast_path) {
      EXPECT_EQ(result, R);
    } else if (try_completed_polar_rotation_3d(F, completed)) {
      EXPECT_EQ(result, completed);
    } else {
      EXPECT_EQ(result, reference);
    }
    // The polar factor's sensitivity is 1 / (s_2 + s_3) (relative to |F|).
    const double error = (result - reference).norm() * (s(1) + s(2));
    worst = std::max(worst, error);
    EXPECT_NEAR(result.determinant(), 1.0, 1e-14);
    EXPECT_LT((result * result.transpose() - Eigen::Matrix3d::Identity()).norm(), 1e-14);
  }
  EXPECT_LT(worst, 5e-15);  // measured 2.5e-15: the SVD's own round-off
  EXPECT_GT(fast, 15000);  // the fast path is the common one
}

TEST(RotationFit, FlatAndInvertedMatricesTakeTheCompletedIterationTheRestTheSvd) {
  std::mt19937 rng(3);
  const Eigen::Matrix3d inverted = with_singular_values(rng, {2.0, 1.0, -0.5});
  const Eigen::Matrix3d flat = with_singular_values(rng, {2.0, 1.0, 0.0});
  const Eigen::Matrix3d thin = with_singular_values(rng, {1.0, 1e-4, 1e-4});
  const Eigen::Matrix3d reflection = with_singular_values(rng, {1.0, 1.0, -1.0});
  for (const Eigen::Matrix3d& F : {inverted, flat, thin, reflection, Eigen::Matrix3d::Zero().eval()}) {
    Eigen::Matrix3d R = Eigen::Matrix3d::Constant(7.0);
    EXPECT_FALSE(try_polar_rotation_3d(F, R));
    EXPECT_EQ(R, Eigen::Matrix3d::Constant(7.0));  // untouched
  }
  // Flat and mildly inverted: F + cof(F)/|F| is well conditioned with det > 0.
  for (const Eigen::Matrix3d& F : {inverted, flat}) {
    Eigen::Matrix3d R;
    ASSERT_TRUE(try_completed_polar_rotation_3d(F, R));
    EXPECT_EQ(closest_rotation_3d_by_polar_or_svd(F), R);
    EXPECT_LT((R - closest_rotation_3d_svd(F)).norm(), 1e-14);
  }
  // Rank < 2, a strong reflection (det F + cof(F)/|F| < 0) and zero: the SVD, bit for bit.
  for (const Eigen::Matrix3d& F : {thin, reflection, Eigen::Matrix3d::Zero().eval()}) {
    Eigen::Matrix3d R = Eigen::Matrix3d::Constant(7.0);
    EXPECT_FALSE(try_completed_polar_rotation_3d(F, R));
    EXPECT_EQ(R, Eigen::Matrix3d::Constant(7.0));
    EXPECT_EQ(closest_rotation_3d_by_polar_or_svd(F), closest_rotation_3d_svd(F));
  }
  // det < 0: the closest rotation flips the smallest singular direction (tr(R^T F) = 2 + 1 - 0.5).
  EXPECT_NEAR(closest_rotation_3d(inverted).cwiseProduct(inverted).sum(), 2.5, 1e-14);
  Eigen::Matrix3d R;
  EXPECT_FALSE(try_polar_rotation_3d(Eigen::Matrix3d::Constant(std::nan("")), R));
}

/// A matrix of every kind the local steps see: well conditioned, flat (the covariance of a nearly
/// planar one-ring), inverted (det < 0), nearly of rank 1, exactly of rank 2 or 1, a reflection;
/// at scales 1e-8 .. 1e8. The singular values (s3 signed: < 0 for det < 0) in `s`.
Eigen::Matrix3d matrix_of_kind(std::mt19937& rng, int kind, Eigen::Vector3d& s) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double scale = std::pow(10.0, 16.0 * unit(rng) - 8.0);
  const double s2 = 0.05 + 0.95 * unit(rng);
  switch (kind % 7) {
    case 0: s = {1.0, s2, s2 * unit(rng)}; break;                                    // well conditioned
    case 1: s = {1.0, s2, std::pow(10.0, -12.0 + 10.0 * unit(rng))}; break;          // flat
    case 2: s = {1.0, s2, -0.9 * s2 * unit(rng)}; break;                             // inverted
    case 3: s = {1.0, std::pow(10.0, -8.0 * unit(rng)), 0.0}; s(2) = s(1) * unit(rng); break;  // nearly rank 1
    case 4: s = {1.0, s2, 0.0}; break;                                               // rank 2
    case 5: s = {1.0, 0.0, 0.0}; break;                                              // rank 1
    default: s = {1.0, s2, -s2}; break;                                              // a reflection
  }
  s *= scale;
  return random_rotation(rng) * s.asDiagonal() * random_rotation(rng);
}

TEST(RotationFit, QuaternionFitEqualsTheSvdOnEveryKindOfMatrix) {
  std::mt19937 rng(23);
  double worst_weighted = 0.0, worst_separated = 0.0;
  int quaternion[7] = {0}, total[7] = {0};
  for (int k = 0; k < 70000; ++k) {
    Eigen::Vector3d s;
    const Eigen::Matrix3d F = matrix_of_kind(rng, k, s);
    Eigen::Matrix3d R = Eigen::Matrix3d::Constant(7.0);
    const bool taken = try_quaternion_rotation_3d(F, R);
    quaternion[k % 7] += taken;
    ++total[k % 7];
    Eigen::Matrix3d result;
    closest_rotations_3d(&F, &result, 1);
    if (taken) EXPECT_EQ(result, R);
    else EXPECT_EQ(R, Eigen::Matrix3d::Constant(7.0));  // untouched
    const Eigen::Matrix3d single = closest_rotation_3d(F);
    if (s(1) + s(2) > 1e-3 * s(0)) EXPECT_LT((single - result).norm(), 1e-12);
    EXPECT_NEAR(result.determinant(), 1.0, 1e-14);
    EXPECT_LT((result * result.transpose() - Eigen::Matrix3d::Identity()).norm(), 1e-14);
    // The closest rotation's sensitivity is s1 / (s2 + s3) (s3 signed); where it is unique
    // (s2 + s3 > 0) the fit agrees with the SVD to that times round-off.
    const double gap = (s(1) + s(2)) / s(0);
    if (gap > 1e-12) {
      const double error = (result - closest_rotation_3d_svd(F)).norm();
      worst_weighted = std::max(worst_weighted, error * gap);
      if (gap > 1e-3) worst_separated = std::max(worst_separated, error);
    }
    // The maximum of tr(R^T F) over rotations is s1 + s2 + s3 (signed): the result attains it.
    EXPECT_NEAR(result.cwiseProduct(F).sum(), s.sum(), 1e-14 * s(0));
  }
  EXPECT_LT(worst_weighted, 5e-15);
  EXPECT_LT(worst_separated, 1e-12);
  // Well conditioned, flat and rank 2 take the quaternion path, inverted ones nearly all (measured
  // 99.75 %: the rest are close to reflections, s2 + s3 << s2); rank 1 and reflections (s2 + s3
  // = 0: no unique closest rotation) never do.
  for (int kind : {0, 1, 4}) EXPECT_EQ(quaternion[kind], total[kind]) << "kind " << kind;
  EXPECT_GT(quaternion[2], 0.99 * total[2]);
  EXPECT_EQ(quaternion[5], 0);
  EXPECT_EQ(quaternion[6], 0);
  Eigen::Matrix3d R;
  EXPECT_FALSE(try_quaternion_rotation_3d(Eigen::Matrix3d::Zero(), R));
  EXPECT_FALSE(try_quaternion_rotation_3d(Eigen::Matrix3d::Constant(std::nan("")), R));
  EXPECT_FALSE(try_quaternion_rotation_3d(Eigen::Matrix3d::Constant(1e300) * 1e10, R));
  // A proper rotation is its own closest rotation; a reflected one gets a rotation.
  const Eigen::Matrix3d Q = random_rotation(rng);
  EXPECT_LT((closest_rotation_3d(Q) - Q).norm(), 1e-15);
  const Eigen::Matrix3d inverted = Q * Eigen::Vector3d(3.0, 2.0, -1.0).asDiagonal();
  EXPECT_NEAR(closest_rotation_3d(inverted).cwiseProduct(inverted).sum(), 4.0, 1e-14);
}

TEST(RotationFit, BatchedFitDependsOnEachMatrixAloneBitForBit) {
  std::mt19937 rng(29);
  std::vector<Eigen::Matrix3d> F(1003), R(F.size());
  Eigen::Vector3d s;
  for (size_t k = 0; k < F.size(); ++k) F[k] = matrix_of_kind(rng, static_cast<int>(k * 5 % 7), s);
  F[17] = Eigen::Matrix3d::Zero();
  std::vector<Eigen::Matrix3d> one(F.size());
  for (size_t k = 0; k < F.size(); ++k) closest_rotations_3d(&F[k], &one[k], 1);
  for (Index count : {Index(3), Index(4), Index(1003)}) {
    closest_rotations_3d(F.data(), R.data(), count);
    for (Index k = 0; k < count; ++k) ASSERT_EQ(R[static_cast<size_t>(k)], one[static_cast<size_t>(k)]) << k;
  }
  // Batches starting anywhere (a thread's chunk): the same bits.
  std::vector<Eigen::Matrix3d> shifted(F.size());
  closest_rotations_3d(F.data() + 1, shifted.data() + 1, 1002);
  for (size_t k = 1; k < F.size(); ++k) ASSERT_EQ(shifted[k], R[k]) << k;
}

/// The SVD construction of closest_surface_rotation (the paper's), written out.
Eigen::Matrix3d surface_rotation_by_svd(const Eigen::Matrix3d& F, const Eigen::Vector3d& n, const Eigen::Vector3d& m) {
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(F, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d S = svd.matrixU(), T = svd.matrixV();
  S.col(2) = n;
  T.col(2) = m;
  if ((S * T.transpose()).determinant() < 0.0) S.col(1) *= -1.0;
  return S * T.transpose();
}

TEST(RotationFit, SurfaceRotationEqualsTheSvdConstruction) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.05, 3.0);
  double worst = 0.0;
  for (int k = 0; k < 5000; ++k) {
    // A rank-2 gradient: rest tangent plane (normal n) onto the deformed one (normal m), columns
    // of F in the rest plane (F^T n = 0), F m = 0.
    const Eigen::Matrix3d P = random_rotation(rng), Q = random_rotation(rng);
    const Eigen::Vector3d n = P.col(2), m = Q.col(2);
    const double flip = k % 5 == 0 ? -1.0 : 1.0;  // every fifth one inverted in its plane
    const Eigen::Matrix3d F = u(rng) * P.col(0) * Q.col(0).transpose() + flip * u(rng) * P.col(1) * Q.col(1).transpose() +
                              0.3 * u(rng) * P.col(0) * Q.col(1).transpose();
    const Eigen::Matrix3d R = closest_surface_rotation(F, n, m);
    const Eigen::Matrix3d reference = surface_rotation_by_svd(F, n, m);
    worst = std::max(worst, (R - reference).norm());
    EXPECT_LT((R * m - n).norm(), 1e-13);  // the deformed normal goes to the rest normal
  }
  EXPECT_LT(worst, 1e-12);
}

}  // namespace
}  // namespace sqe
