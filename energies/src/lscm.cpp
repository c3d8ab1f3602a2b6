#include "sqe/energies/lscm.h"

#include <algorithm>
#include <cstdint>
#include <vector>

#include <tbb/parallel_sort.h>

#include "sqe/energies/surface_geometry.h"
#include "sqe/gradient_operator.h"

namespace sqe {
namespace {

/// Unknowns 2 i + c (c = 0: u, 1: v). A u-v pair cancels unless its vertices are the two ends of
/// an edge that the triangles do not run equally often in both directions.
class LscmCancellingCouplings final : public CancellingCouplings {
 public:
  explicit LscmCancellingCouplings(const Mesh& mesh) : on_uneven_edge_(static_cast<size_t>(mesh.vertex_count()), 0) {
    // (smaller vertex, larger vertex) -> number of traversals smaller -> larger minus larger -> smaller.
    std::vector<std::pair<std::uint64_t, int>> directed;
    directed.reserve(3 * static_cast<size_t>(mesh.element_count()));
    for (Index t = 0; t < mesh.element_count(); ++t)
      for (int k = 0; k < 3; ++k) {
        const Index a = mesh.elements(t, k), b = mesh.elements(t, (k + 1) % 3);
        directed.emplace_back(key(a, b), a < b ? 1 : -1);
      }
    tbb::parallel_sort(directed.begin(), directed.end());  // a total order: one result
    for (size_t p = 0; p < directed.size();) {
      int balance = 0;
      size_t q = p;
      for (; q < directed.size() && directed[q].first == directed[p].first; ++q) balance += directed[q].second;
      if (balance != 0) {
        uneven_.push_back(directed[p].first);
        on_uneven_edge_[directed[p].first >> 32] = 1;
        on_uneven_edge_[directed[p].first & 0xffffffffu] = 1;
      }
      p = q;
    }
  }

  bool cancels(Index row, Index col) const override {
    if (((row ^ col) & 1) == 0) return false;  // u-u or v-v: the Laplacian
    const Index i = row / 2, j = col / 2;
    if (i == j) return true;  // g_i . (n x g_i) = 0 in every triangle
    if (!on_uneven_edge_[i] || !on_uneven_edge_[j]) return true;
    return !std::binary_search(uneven_.begin(), uneven_.end(), key(i, j));
  }

 private:
  static std::uint64_t key(Index a, Index b) {
    return (static_cast<std::uint64_t>(std::min(a, b)) << 32) | static_cast<std::uint64_t>(std::max(a, b));
  }
  std::vector<std::uint64_t> uneven_;  // sorted keys of the edges whose couplings stay
  std::vector<char> on_uneven_edge_;   // per vertex: an end of such an edge
};

}  // namespace

LscmEnergy::LscmEnergy(Mesh surface) : mesh_(std::move(surface)) { require_surface(mesh_, "LSCM"); }

void LscmEnergy::local_operator(Index t, LocalMatrix& op) const {
  Eigen::Matrix<double, 3, 4> gradient;
  element_gradient_into(mesh_, t, gradient);
  const Eigen::Matrix3d G = gradient.leftCols<3>();
  const Eigen::Matrix3d rotated = cross_matrix(triangle_normal(mesh_, t)) * G;
  op.resize(3, 6);
  for (int j = 0; j < 3; ++j) {
    op.col(2 * j) = G.col(j);            // u_j
    op.col(2 * j + 1) = rotated.col(j);  // v_j: n x grad v
  }
}

void LscmEnergy::local_target(Index, const Eigen::MatrixXd&, LocalMatrix& target) const { target.setZero(3, 1); }

std::shared_ptr<const CancellingCouplings> LscmEnergy::cancelling_couplings() const {
  return std::make_shared<LscmCancellingCouplings>(mesh_);
}

}  // namespace sqe
