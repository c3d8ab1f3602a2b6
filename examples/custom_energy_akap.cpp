// A new energy in a dozen lines with the typed helper sqe::ResidualEnergy: planar AKAP (as-Killing-
// as-possible, sec. 5.4 of the paper; Solomon et al. 2011). The unknown is a velocity field u;
// its Jacobian should be skew-symmetric (an infinitesimal rigid motion), so the residual is the
// symmetric part of F_t = G_t U_t. The local operator follows from the residual by automatic
// differentiation. docs/custom-energy.md quotes the regions between the snippet markers.
#include <cmath>
#include <cstdio>

#include "sqe/backends.h"
#include "sqe/core.h"

// [snippet:akap]
// n = 4 components (vec of a 2 x 2 matrix), k = 3 vertices, d = 2 coordinates, coupled form.
class PlanarAkap final : public sqe::ResidualEnergy<PlanarAkap, 4, 3, 2> {
 public:
  explicit PlanarAkap(sqe::Mesh mesh) : ResidualEnergy(std::move(mesh)), gradients_(mesh_) {}

  template <class T>  // double for the target, a dual number for the operator (or ceres::Jet)
  void residual(sqe::Index t, const Eigen::Matrix<T, 3, 2>& U, const Eigen::MatrixXd& /*state*/,
                Eigen::Matrix<T, 4, 1>& r) const {
    const Eigen::Matrix<T, 2, 2> F = gradients_.fixed<2, 3>(t).cast<T>() * U;  // G_t U_t
    const Eigen::Matrix<T, 2, 2> symmetric = (F + F.transpose()) / T(2.0);
    r = Eigen::Map<const Eigen::Matrix<T, 4, 1>>(symmetric.data());
  }
  // Infinitesimal rigid motions (2 translations, 1 rotation) are the kernel: 2 vertices.
  int constrained_vertices_needed() const override { return 2; }

 private:
  sqe::ElementGradients gradients_;  // G_t of every triangle, computed once
};
// [/snippet:akap]

int main() {
  // [snippet:akap-solve]
  // Two handles move with the rotation field u(x) = omega (-y, x) + (0.1, 0): a Killing field
  // has zero AKAP energy, so the whole velocity field must be that rotation, for any beta.
  const sqe::Mesh mesh = sqe::planar_grid(30, 15, 2.0, 1.0);
  const PlanarAkap akap(mesh);
  const double omega = 0.7;
  auto field = [&](sqe::Index v) {
    return Eigen::RowVector2d(-omega * mesh.vertices(v, 1) + 0.1, omega * mesh.vertices(v, 0));
  };
  const std::vector<sqe::Index> handles{0, mesh.vertex_count() - 1};
  Eigen::MatrixXd velocities(2, 2);
  velocities << field(handles[0]), field(handles[1]);
  for (double beta : {0.0, 0.4}) {
    const sqe::SmoothingNorm norm(mesh, {beta});
    const sqe::EnergyMinimizer minimizer(akap, norm, sqe::VertexConstraints::hard(handles));
    const sqe::MinimizerResult r = minimizer.solve(velocities);
    double error = 0;
    for (sqe::Index v = 0; v < mesh.vertex_count(); ++v) error = std::max(error, (r.positions.row(v) - field(v)).norm());
    std::printf("beta %.1f: max |u - omega x| = %.2e, energy %.2e\n", beta, error, r.energy);
    if (!r.status.success || !(error < 1e-10)) return 1;
  }
  // [/snippet:akap-solve]
  return 0;
}
