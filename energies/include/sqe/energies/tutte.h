#pragma once
// Tutte's embedding energy (Tutte 1963, Floater 1997): a weighted graph Laplacian on the edges,
//   E(U) = sum_t sum_{edges e of t} w_t(e) |U_b - U_a|^2,
// whose minimiser with the boundary fixed on a convex polygon is flip-free for positive weights.
#include <Eigen/Core>

#include "sqe/energy.h"

namespace sqe {

/// Edge weights of a Tutte embedding. Both are positive on every edge, so that the map is an
/// embedding (Floater's theorem).
enum class TutteWeights {
  /// w_t(e) = 1 per triangle: every interior edge weighs 2, the uniform (barycentric) Tutte map.
  uniform,
  /// w_t(e) = max(cot theta_t(e), 0.01) / 2, theta_t(e) the angle of t opposite e: the cotan
  /// weights of the harmonic map with every half-edge's share clamped positive (obtuse triangles
  /// would make them negative and let the map fold).
  cotan,
};

/// Per-coordinate, n = 3 (rows: the edges opposite the element's vertices 0, 1, 2), d columns.
/// Row e of the operator is sqrt(w_t(e) / A_t) (U_b - U_a), so that A_t |row|^2 (the A_n
/// integration of the residual) is w_t(e) |U_b - U_a|^2. Target 0. Kernel: translations.
class TutteEnergy final : public Energy {
 public:
  /// Throws MeshError for a non-triangle mesh or a triangle of zero area.
  TutteEnergy(Mesh mesh, TutteWeights weights, int coordinates = 2);
  const Mesh& mesh() const override { return mesh_; }
  int components() const override { return 3; }
  int coordinates() const override { return coordinates_; }
  EnergyForm form() const override { return EnergyForm::per_coordinate; }
  void local_operator(Index t, LocalMatrix& op) const override;
  void local_target(Index t, const Eigen::MatrixXd& state, LocalMatrix& target) const override;

  /// w_t(e) of element t's edge opposite its vertex e (0, 1, 2).
  double edge_weight(Index t, int e) const;

 private:
  Mesh mesh_;
  TutteWeights weights_;
  int coordinates_;
  Eigen::VectorXd areas_;
};

}  // namespace sqe
