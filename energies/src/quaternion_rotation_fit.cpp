// The closest rotation of 3 x 3 matrices from the largest eigenvector of Horn's 4 x 4 matrix,
// in lanes: the same arithmetic for every lane, no branch that depends on the data until the
// acceptance check, so several matrices share the vector registers and no lane's bits depend on
// its neighbours.
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>

#include "sqe/energies/rotation_fit.h"

namespace sqe {

namespace {

double det3(double a, double b, double c, double d, double e, double f, double g, double h, double i) {
  return a * (e * i - f * h) - b * (d * i - f * g) + c * (d * h - e * g);
}

/// Horn's matrix N (symmetric, traceless) of G: q^T N q = tr(R(q)^T G) for unit quaternions q =
/// (w, x, y, z), so the maximiser is N's eigenvector of the largest eigenvalue s1 + s2 + sign(det
/// G) s3 (G's singular values), separated from the next by 2 (s2 + sign(det G) s3): the closest
/// rotation's own sensitivity.
struct HornMatrix {
  double n00, n11, n22, n33, n01, n02, n03, n12, n13, n23;
};

HornMatrix horn_matrix(const Eigen::Matrix3d& G) {
  const double xx = G(0, 0), yy = G(1, 1), zz = G(2, 2);
  const double xy = G(1, 0), yx = G(0, 1), xz = G(2, 0), zx = G(0, 2), yz = G(2, 1), zy = G(1, 2);
  return {xx + yy + zz, xx - yy - zz, -xx + yy - zz, -xx - yy + zz, yz - zy, zx - xz, xy - yx, xy + yx, zx + xz, yz + zy};
}

/// det N by the Laplace expansion over the rows (0, 1) and (2, 3).
double horn_determinant(const HornMatrix& n) {
  const double a01 = n.n00 * n.n11 - n.n01 * n.n01, a02 = n.n00 * n.n12 - n.n02 * n.n01,
               a03 = n.n00 * n.n13 - n.n03 * n.n01, a12 = n.n01 * n.n12 - n.n02 * n.n11,
               a13 = n.n01 * n.n13 - n.n03 * n.n11, a23 = n.n02 * n.n13 - n.n03 * n.n12;
  const double b01 = n.n02 * n.n13 - n.n12 * n.n03, b02 = n.n02 * n.n23 - n.n22 * n.n03,
               b03 = n.n02 * n.n33 - n.n23 * n.n03, b12 = n.n12 * n.n23 - n.n22 * n.n13,
               b13 = n.n12 * n.n33 - n.n23 * n.n13, b23 = n.n22 * n.n33 - n.n23 * n.n23;
  return a01 * b23 - a02 * b13 + a03 * b12 + a12 * b03 - a13 * b02 + a23 * b01;
}

/// The row of adj(N - l I) (symmetric, rank 1 at an eigenvalue: a multiple of the eigenvector)
/// with the largest diagonal entry, unnormalised.
Eigen::Vector4d eigenvector(const HornMatrix& n, double l) {
  double a[4][4] = {{n.n00 - l, n.n01, n.n02, n.n03},
                    {n.n01, n.n11 - l, n.n12, n.n13},
                    {n.n02, n.n12, n.n22 - l, n.n23},
                    {n.n03, n.n13, n.n23, n.n33 - l}};
  const double d0 = det3(a[1][1], a[1][2], a[1][3], a[2][1], a[2][2], a[2][3], a[3][1], a[3][2], a[3][3]);
  const double d1 = det3(a[0][0], a[0][2], a[0][3], a[2][0], a[2][2], a[2][3], a[3][0], a[3][2], a[3][3]);
  const double d2 = det3(a[0][0], a[0][1], a[0][3], a[1][0], a[1][1], a[1][3], a[3][0], a[3][1], a[3][3]);
  const double d3 = det3(a[0][0], a[0][1], a[0][2], a[1][0], a[1][1], a[1][2], a[2][0], a[2][1], a[2][2]);
  int k = 0;
  double largest = std::abs(d0);
  if (std::abs(d1) > largest) largest = std::abs(d1), k = 1;
  if (std::abs(d2) > largest) largest = std::abs(d2), k = 2;
  if (std::abs(d3) > largest) k = 3;
  // Row k of the adjugate: the generalised cross product of the other three rows.
  int r[3], m = 0;
  for (int i = 0; i < 4; ++i)
    if (i != k) r[m++] = i;
  const double *p = a[r[0]], *q = a[r[1]], *s = a[r[2]];
  const double sign = k % 2 ? -1.0 : 1.0;
  return sign * Eigen::Vector4d(det3(p[1], p[2], p[3], q[1], q[2], q[3], s[1], s[2], s[3]),
                                -det3(p[0], p[2], p[3], q[0], q[2], q[3], s[0], s[2], s[3]),
                                det3(p[0], p[1], p[3], q[0], q[1], q[3], s[0], s[1], s[3]),
                                -det3(p[0], p[1], p[2], q[0], q[1], q[2], s[0], s[1], s[2]));
}

/// Newton steps on the rotations for max tr(R^T G) from R0 = R(q): with M = R0^T G, R =
/// R0 exp([w]_x), the gradient is the axial vector of M - M^T and the Hessian tr(M) I - sym(M)
/// (eigenvalues s2 + s3, s1 + s3, s1 + s2 at the optimum). True and q updated when that Hessian
/// is well conditioned and, within three steps, a step is so small that the one after it would
/// be below round-off (the first, nearly always).
bool newton_rotation_steps(const Eigen::Matrix3d& G, Eigen::Quaterniond& q) {
  for (int step = 0; step < 3; ++step) {
    const Eigen::Matrix3d M = q.toRotationMatrix().transpose() * G;
    const Eigen::Vector3d gradient(M(2, 1) - M(1, 2), M(0, 2) - M(2, 0), M(1, 0) - M(0, 1));
    Eigen::Matrix3d H = -0.5 * (M + M.transpose());
    H.diagonal().array() += M.trace();
    Eigen::Matrix3d C;  // cof(H) = det H H^-1 (symmetric)
    C.col(0) = H.col(1).cross(H.col(2));
    C.col(1) = H.col(2).cross(H.col(0));
    C.col(2) = H.col(0).cross(H.col(1));
    const double det = H.col(0).dot(C.col(0));
    // Positive definite (Sylvester) and not nearly singular (|G|_F = 1: det H <= (2/sqrt 3)^3).
    if (!(H(0, 0) > 0.0) || !(H(0, 0) * H(1, 1) - H(0, 1) * H(1, 0) > 0.0) || !(det > 1e-6)) return false;
    const Eigen::Vector3d w = C * gradient * (0.5 / det);  // H^-1 gradient / 2: the quaternion's half angle
    q = q * Eigen::Quaterniond(1.0, w(0), w(1), w(2));
    q.normalize();
    // The next step would be ~ |H^-1| |w|^2: done where that is below 1e-16.
    if (w.squaredNorm() * std::sqrt(C.squaredNorm()) < 1e-16 * det) return true;
  }
  return false;
}

constexpr int kLanes = 4;
/// Halley steps on the characteristic polynomial from sqrt 3 (above every eigenvalue: |G|_F = 1):
/// cubic convergence, 4 reach round-off on the flat, inverted and well-conditioned matrices of the
/// tests; the Newton check catches the rest.
constexpr int kHalleySteps = 4;

/// closest rotations of `Lanes` matrices; ok[k] false where the fit is not accepted. Every lane
/// takes the same operations (this file is compiled without contracting a * b + c into fused
/// multiply-adds, which a vectorised and a scalar loop could do differently), so one lane and
/// four give the same bits.
template <int Lanes>
void quaternion_rotations(const Eigen::Matrix3d* F, Eigen::Matrix3d* R, bool* ok) {
  std::array<Eigen::Matrix3d, Lanes> G;
  std::array<HornMatrix, Lanes> n;
  std::array<double, Lanes> c0, c1, l;
  for (int b = 0; b < Lanes; ++b) {
    const double size = F[b].squaredNorm();
    ok[b] = size > 0.0 && std::isfinite(size);
    G[b] = F[b] * (ok[b] ? 1.0 / std::sqrt(size) : 0.0);
    n[b] = horn_matrix(G[b]);
    // det(N - l I) = l^4 - 2 l^2 + c1 l + c0 (|G|_F = 1), c1 = -8 det G.
    c0[b] = horn_determinant(n[b]);
    c1[b] = -8.0 * G[b].determinant();
    l[b] = 1.7320508075688772;
  }
  for (int step = 0; step < kHalleySteps; ++step)
    for (int b = 0; b < Lanes; ++b) {
      const double x = l[b], x2 = x * x;
      const double p = (x2 - 2.0) * x2 + c1[b] * x + c0[b];
      const double dp = (4.0 * x2 - 4.0) * x + c1[b];
      const double ddp = 12.0 * x2 - 4.0;
      l[b] = x - 2.0 * p * dp / (2.0 * dp * dp - p * ddp);
    }
  for (int b = 0; b < Lanes; ++b) {
    if (!ok[b]) continue;
    const Eigen::Vector4d v = eigenvector(n[b], l[b]);
    const double size = v.squaredNorm();
    Eigen::Quaterniond q(v(0), v(1), v(2), v(3));
    ok[b] = size > 0.0 && std::isfinite(size);
    if (ok[b]) q.coeffs() /= std::sqrt(size);
    ok[b] = ok[b] && newton_rotation_steps(G[b], q);
    if (ok[b]) R[b] = q.toRotationMatrix();
  }
}

}  // namespace

bool try_quaternion_rotation_3d(const Eigen::Matrix3d& F, Eigen::Matrix3d& R) {
  bool ok;
  Eigen::Matrix3d out;
  quaternion_rotations<1>(&F, &out, &ok);
  if (ok) R = out;
  return ok;
}

void closest_rotations_3d(const Eigen::Matrix3d* F, Eigen::Matrix3d* R, Index count) {
  Index start = 0;
  for (; start + kLanes <= count; start += kLanes) {
    bool ok[kLanes];
    quaternion_rotations<kLanes>(F + start, R + start, ok);
    for (int b = 0; b < kLanes; ++b)
      if (!ok[b]) R[start + b] = closest_rotation_3d_by_polar_or_svd(F[start + b]);
  }
  for (; start < count; ++start) {  // the same path, one lane
    bool ok;
    quaternion_rotations<1>(F + start, R + start, &ok);
    if (!ok) R[start] = closest_rotation_3d_by_polar_or_svd(F[start]);
  }
}

}  // namespace sqe
