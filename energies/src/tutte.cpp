#include "sqe/energies/tutte.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "sqe/errors.h"

namespace sqe {

TutteEnergy::TutteEnergy(Mesh mesh, TutteWeights weights, int coordinates)
    : mesh_(std::move(mesh)), weights_(weights), coordinates_(coordinates) {
  if (mesh_.simplex_size() != 3) throw MeshError("a Tutte map needs a triangle mesh");
  if (coordinates < 1) throw InvalidArgument("a Tutte map needs at least one coordinate");
  areas_ = element_measures(mesh_);
  for (Index t = 0; t < areas_.size(); ++t)
    if (!(areas_(t) > 0.0)) throw MeshError("a Tutte map needs non-degenerate triangles; triangle " + std::to_string(t) + " has zero area");
}

double TutteEnergy::edge_weight(Index t, int e) const {
  if (weights_ == TutteWeights::uniform) return 1.0;
  const Eigen::VectorXd p = mesh_.vertices.row(mesh_.elements(t, e));
  const Eigen::VectorXd a = mesh_.vertices.row(mesh_.elements(t, (e + 1) % 3)).transpose() - p;
  const Eigen::VectorXd b = mesh_.vertices.row(mesh_.elements(t, (e + 2) % 3)).transpose() - p;
  // cot = a.b / |a x b| = a.b / (2 A_t).
  const double cot = a.dot(b) / (2.0 * areas_(t));
  return std::max(cot, 0.01) / 2.0;
}

void TutteEnergy::local_operator(Index t, LocalMatrix& op) const {
  op.setZero(3, 3);
  for (int e = 0; e < 3; ++e) {
    const double s = std::sqrt(edge_weight(t, e) / areas_(t));
    op(e, (e + 2) % 3) = s;
    op(e, (e + 1) % 3) = -s;
  }
}

void TutteEnergy::local_target(Index, const Eigen::MatrixXd&, LocalMatrix& target) const {
  target.setZero(3, coordinates_);
}

}  // namespace sqe
