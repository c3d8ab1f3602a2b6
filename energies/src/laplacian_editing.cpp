#include "sqe/energies/laplacian_editing.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <string>

#include "sqe/errors.h"

namespace sqe {
namespace {


}  // namespace

LaplacianEditingEnergy::LaplacianEditingEnergy(Mesh mesh) : mesh_(std::move(mesh)) {
  if (mesh_.simplex_size() != 3 || (mesh_.dimension() != 2 && mesh_.dimension() != 3))
    throw MeshError("Laplacian editing needs a triangle mesh with 2 or 3 coordinates per vertex");
  const Index nv = mesh_.vertex_count();
  neighbours_.assign(static_cast<size_t>(nv), {});
  weights_.assign(static_cast<size_t>(nv), {});
  lumped_mass_ = Eigen::VectorXd::Zero(nv);
  // Half-cotangent of each triangle's corner, added to the edge opposite it.
  std::vector<std::vector<std::pair<Index, double>>> half(static_cast<size_t>(nv));
  for (Index t = 0; t < mesh_.element_count(); ++t) {
    const Eigen::Vector3d p[3] = {point3(mesh_, mesh_.elements(t, 0)), point3(mesh_, mesh_.elements(t, 1)),
                                  point3(mesh_, mesh_.elements(t, 2))};
    const double twice_area = (p[1] - p[0]).cross(p[2] - p[0]).norm();
    if (!(twice_area > 0.0))
      throw MeshError("Laplacian editing: triangle " + std::to_string(t) + " has zero area (no cotangent weights)");
    for (int a = 0; a < 3; ++a) {
      const int b = (a + 1) % 3, c = (a + 2) % 3;
      const double cot = (p[b] - p[a]).dot(p[c] - p[a]) / twice_area;
      const Index i = mesh_.elements(t, b), j = mesh_.elements(t, c);
      half[static_cast<size_t>(i)].emplace_back(j, 0.5 * cot);
      half[static_cast<size_t>(j)].emplace_back(i, 0.5 * cot);
      lumped_mass_(mesh_.elements(t, a)) += twice_area / 6.0;
    }
  }
  for (Index i = 0; i < nv; ++i) {
    auto& entries = half[static_cast<size_t>(i)];
    if (entries.empty()) throw MeshError("Laplacian editing: vertex " + std::to_string(i) + " is in no triangle");
    std::sort(entries.begin(), entries.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
    auto& ring = neighbours_[static_cast<size_t>(i)];
    auto& w = weights_[static_cast<size_t>(i)];
    for (const auto& [j, value] : entries) {
      if (!ring.empty() && ring.back() == j) {
        w.back() += value;  // same order of summation for any thread count: built serially
      } else {
        ring.push_back(j);
        w.push_back(value);
      }
    }
    if (static_cast<int>(ring.size()) + 1 > kMaxLocalColumns)
      throw MeshError("Laplacian editing: vertex " + std::to_string(i) + " has " + std::to_string(ring.size()) +
                      " neighbours; the per-vertex stencil holds at most " + std::to_string(kMaxLocalColumns - 1));
  }
  delta_.resize(nv, mesh_.dimension());
  for (Index i = 0; i < nv; ++i) {
    Eigen::RowVectorXd sum = Eigen::RowVectorXd::Zero(mesh_.dimension());
    const auto& ring = neighbours_[static_cast<size_t>(i)];
    for (size_t k = 0; k < ring.size(); ++k)
      sum += weights_[static_cast<size_t>(i)][k] * (mesh_.vertices.row(ring[k]) - mesh_.vertices.row(i));
    delta_.row(i) = sum / lumped_mass_(i);
  }
}

void LaplacianEditingEnergy::stencil(Index i, Stencil& vertices) const {
  vertices.size = 0;
  vertices.push_back(i);
  for (Index j : neighbours_[static_cast<size_t>(i)]) vertices.push_back(j);
}

void LaplacianEditingEnergy::local_operator(Index i, LocalMatrix& op) const {
  const auto& w = weights_[static_cast<size_t>(i)];
  const int k = static_cast<int>(w.size());
  op.resize(1, k + 1);
  double diagonal = 0.0;
  for (int a = 0; a < k; ++a) {
    op(0, a + 1) = w[static_cast<size_t>(a)] / lumped_mass_(i);
    diagonal += w[static_cast<size_t>(a)];
  }
  op(0, 0) = -diagonal / lumped_mass_(i);
}

void LaplacianEditingEnergy::local_target(Index i, const Eigen::MatrixXd&, LocalMatrix& target) const {
  target = delta_.row(i);
}

}  // namespace sqe
