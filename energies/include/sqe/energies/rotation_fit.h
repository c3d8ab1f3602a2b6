#pragma once
// The local step of every ARAP energy: the rotation closest to a 2 x 2 or 3 x 3 matrix. Closed
// form in 2D; in 3D the scaled Newton iteration for the polar factor (well-conditioned
// matrices, of a completed matrix for nearly flat or inverted ones) and the largest eigenvector
// of Horn's quaternion matrix (a fixed number of Halley steps on its characteristic polynomial,
// several matrices at once, polished by a Newton step on the rotations: flat and inverted ones),
// with the SVD as the last fallback (strong reflections, rank < 2, zero).
#include <Eigen/Core>

#include "sqe/types.h"

namespace sqe {

/// The rotation closest to F in the Frobenius norm with det = +1: the maximiser of tr(R^T F)
/// over rotations, R = [a -b; b a] / |(a, b)| with a = F00 + F11, b = F10 - F01 (tr(R^T F) =
/// a cos t + b sin t). Equal to the SVD's U D V^T (D = diag(1, sign det(U V^T))), so inverted
/// triangles get a rotation, never a reflection. F = s R' with a reflection R' (a = b = 0: every
/// rotation is as close) gives the SVD's choice.
Eigen::Matrix2d closest_rotation(const Eigen::Matrix2d& F);

/// The singular values s0 >= s1 >= 0 of F without an SVD: F = [a b; c d] splits into a
/// similarity and a reflected similarity, s0 + s1 = |(a + d, c - b)|, s0 - s1 = |(a - d, c + b)|,
/// and s1 = |det F| / s0 (no cancellation when s1 << s0). The SVD's to ~1e-14 relative (s0)
/// and ~eps s0 absolute (s1; relative to ~1e-13 where the SVD's own s1 is that accurate). NaN
/// for a non-finite F.
Eigen::Vector2d singular_values(const Eigen::Matrix2d& F);

/// The rotation closest to F (3 x 3) in the Frobenius norm with det = +1: in the SVD
/// F = S Sigma T^T, R = S D T^T with D = diag(1, 1, sign det(S T^T)) — for an inverted F
/// (det < 0) the column of the smallest singular value is negated, so the result is a rotation,
/// never a reflection. Tried in turn: try_polar_rotation_3d (det F > 1e-6 |F|_F^3: the polar
/// factor, a few Newton steps where F is well conditioned), try_quaternion_rotation_3d (flat and
/// inverted F), try_completed_polar_rotation_3d, the SVD. Equal to the SVD's to round-off (not
/// bit for bit). No heap allocation. (Not an overload of the planar closest_rotation: an Eigen
/// expression argument would make the call ambiguous.)
Eigen::Matrix3d closest_rotation_3d(const Eigen::Matrix3d& F);

/// The closest rotations of `count` matrices, R[k] for F[k], quaternion path first (four matrices
/// in the lanes of one computation), closest_rotation_3d_by_polar_or_svd where it declines: for
/// flat matrices (the covariances of nearly planar one-rings) about half the time of
/// closest_rotation_3d. R[k] depends on F[k] alone, bit for bit (not on count or on where a
/// batch starts: one lane and four take the same operations). Equal to closest_rotation_3d to
/// round-off. F and R must not overlap.
void closest_rotations_3d(const Eigen::Matrix3d* F, Eigen::Matrix3d* R, Index count);

/// The quaternion path of closest_rotations_3d (and closest_rotation_3d's second): R(q) for the eigenvector q of the largest
/// eigenvalue of Horn's matrix N(F) (q^T N q = tr(R(q)^T F)), from the adjugate of N - l I at
/// l from four Halley steps, then Newton steps on the rotations (one, nearly always; at most
/// three). True and R set where the Newton steps' Hessian tr(M) I - sym(M) (M = R^T F / |F|_F)
/// is positive definite with det > 1e-6 (its eigenvalues s2 + s3, s1 + s3, s1 + s2 over |F|_F,
/// s3 < 0 for det F < 0) and the last step is small enough that the next would be below
/// round-off; false, R untouched, otherwise (rank < 2, strong reflections, zero, non-finite, or
/// Halley not converged).
bool try_quaternion_rotation_3d(const Eigen::Matrix3d& F, Eigen::Matrix3d& R);

/// The fallback of closest_rotations_3d: try_polar_rotation_3d, then
/// try_completed_polar_rotation_3d, then the SVD.
Eigen::Matrix3d closest_rotation_3d_by_polar_or_svd(const Eigen::Matrix3d& F);

/// The polar path of closest_rotation_3d: true and R = the orthogonal polar factor of F when
/// det F > 1e-6 |F|_F^3 and the Newton iteration converged (then R is the closest rotation);
/// false, R untouched, otherwise.
bool try_polar_rotation_3d(const Eigen::Matrix3d& F, Eigen::Matrix3d& R);

/// Its second path, for flat (det F ~ 0, as the covariance of a nearly
/// planar one-ring) and inverted F: the polar factor of F + cof(F) / |F|_F, which has F's
/// singular vectors and, unless F is a strong reflection or of rank < 2, is well conditioned
/// with det > 0; its polar factor is then F's closest rotation. True and R set when that
/// iteration succeeded; false, R untouched, otherwise.
bool try_completed_polar_rotation_3d(const Eigen::Matrix3d& F, Eigen::Matrix3d& R);

/// closest_rotation_3d by the SVD alone: the reference the fast path is tested against.
Eigen::Matrix3d closest_rotation_3d_svd(const Eigen::Matrix3d& F);

}  // namespace sqe
