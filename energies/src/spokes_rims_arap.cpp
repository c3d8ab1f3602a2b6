#include "sqe/energies/spokes_rims_arap.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <tuple>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "sqe/energies/rotation_fit.h"
#include "sqe/energies/surface_geometry.h"
#include "sqe/errors.h"

namespace sqe {

SpokesAndRimsArapEnergy::SpokesAndRimsArapEnergy(Mesh surface) : GradientFieldEnergy(std::move(surface), 3) {
  require_surface(mesh_, "spokes-and-rims ARAP surface deformation");
  const Index nt = mesh_.element_count(), nv = mesh_.vertex_count();
  projections_.resize(static_cast<size_t>(nt));
  areas_.resize(nt);
  // Every triangle adds its three edges to each of its vertices' cells. An edge (a, b) enters
  // S_i as c_tab (x_a - x_b)(u_a - u_b)^T, the same for (b, a): the cell keeps each edge once,
  // a < b, with the weights of its triangles summed (a spoke lies in two triangles at i).
  struct Entry {
    Index vertex, a, b;
    double weight;
  };
  std::vector<Entry> entries;
  entries.reserve(9 * static_cast<size_t>(nt));
  for (Index t = 0; t < nt; ++t) {
    Eigen::Vector3d p[3];
    for (int a = 0; a < 3; ++a) p[a] = mesh_.vertices.row(mesh_.elements(t, a)).transpose();
    const double twice_area = (p[1] - p[0]).cross(p[2] - p[0]).norm();
    if (!(twice_area > 0.0))
      throw MeshError("spokes-and-rims ARAP: triangle " + std::to_string(t) + " has zero area");
    areas_(t) = twice_area / 2.0;
    const Eigen::Vector3d n = triangle_normal(mesh_, t);
    projections_[static_cast<size_t>(t)] = Eigen::Matrix3d::Identity() - n * n.transpose();
    for (int o = 0; o < 3; ++o) {  // the edge opposite corner o
      const int a = (o + 1) % 3, b = (o + 2) % 3;
      const double weight = 0.5 * (p[a] - p[o]).dot(p[b] - p[o]) / twice_area;
      const Index va = mesh_.elements(t, a), vb = mesh_.elements(t, b);
      for (int v = 0; v < 3; ++v) entries.push_back({mesh_.elements(t, v), std::min(va, vb), std::max(va, vb), weight});
    }
  }
  std::stable_sort(entries.begin(), entries.end(), [](const Entry& x, const Entry& y) {
    return std::tie(x.vertex, x.a, x.b) < std::tie(y.vertex, y.a, y.b);
  });
  cell_start_.assign(static_cast<size_t>(nv) + 1, 0);
  for (size_t k = 0; k < entries.size(); ++k) {
    const Entry& e = entries[k];
    if (k > 0 && e.vertex == entries[k - 1].vertex && e.a == entries[k - 1].a && e.b == entries[k - 1].b) {
      cell_edges_.back().weight += e.weight;
      continue;
    }
    const Eigen::Vector3d rest = (mesh_.vertices.row(e.a) - mesh_.vertices.row(e.b)).transpose();
    cell_edges_.push_back({e.a, e.b, rest, e.weight});
    ++cell_start_[static_cast<size_t>(e.vertex) + 1];
  }
  for (Index i = 0; i < nv; ++i) cell_start_[static_cast<size_t>(i) + 1] += cell_start_[static_cast<size_t>(i)];
  for (CellEdge& e : cell_edges_) e.rest *= e.weight;  // c_ab (x_a - x_b): one product less per use
}

Eigen::Matrix3d SpokesAndRimsArapEnergy::vertex_rotation(Index i, const Eigen::MatrixXd& state) const {
  Eigen::Matrix3d S = Eigen::Matrix3d::Zero();
  for (Index k = cell_start_[static_cast<size_t>(i)]; k < cell_start_[static_cast<size_t>(i) + 1]; ++k) {
    const CellEdge& e = cell_edges_[static_cast<size_t>(k)];
    const Eigen::Vector3d deformed(state(e.a, 0) - state(e.b, 0), state(e.a, 1) - state(e.b, 1), state(e.a, 2) - state(e.b, 2));
    S.noalias() += e.rest * deformed.transpose();
  }
  // S = U Sigma V^T gives R = V D U^T: the closest rotation to S^T.
  return closest_rotation_3d(S.transpose());
}

std::vector<Eigen::Matrix3d> SpokesAndRimsArapEnergy::vertex_rotations(const Eigen::MatrixXd& state) const {
  std::vector<Eigen::Matrix3d> out(static_cast<size_t>(mesh_.vertex_count()));
  for (Index i = 0; i < mesh_.vertex_count(); ++i) out[static_cast<size_t>(i)] = vertex_rotation(i, state);
  return out;
}

void SpokesAndRimsArapEnergy::local_target(Index t, const Eigen::MatrixXd& state, LocalMatrix& target) const {
  const Eigen::Matrix3d& P = projections_[static_cast<size_t>(t)];
  if (state.size() == 0) {
    target = P;
    return;
  }
  Eigen::Matrix3d mean = Eigen::Matrix3d::Zero();
  for (int v = 0; v < 3; ++v) mean += vertex_rotation(mesh_.elements(t, v), state);
  target = P * (mean / 3.0).transpose();
}

namespace {

struct VertexRotations final : TargetCache {
  std::vector<Eigen::Matrix3d> rotations;  // R_i, one per vertex
};

}  // namespace

std::unique_ptr<const TargetCache> SpokesAndRimsArapEnergy::target_cache(const Eigen::MatrixXd& state) const {
  auto cache = std::make_unique<VertexRotations>();
  cache->rotations.resize(static_cast<size_t>(mesh_.vertex_count()));
  // Each vertex writes its own slot: the same rotations for any thread count.
  tbb::parallel_for(tbb::blocked_range<Index>(0, mesh_.vertex_count()), [&](const tbb::blocked_range<Index>& range) {
    for (Index i = range.begin(); i != range.end(); ++i) cache->rotations[static_cast<size_t>(i)] = vertex_rotation(i, state);
  });
  return cache;
}

void SpokesAndRimsArapEnergy::cached_local_target(Index t, const Eigen::MatrixXd&, const TargetCache& cache,
                                                  LocalMatrix& target) const {
  const std::vector<Eigen::Matrix3d>& rotations = static_cast<const VertexRotations&>(cache).rotations;
  // The sum of local_target, in the same order.
  Eigen::Matrix3d mean = Eigen::Matrix3d::Zero();
  for (int v = 0; v < 3; ++v) mean += rotations[static_cast<size_t>(mesh_.elements(t, v))];
  target = projections_[static_cast<size_t>(t)] * (mean / 3.0).transpose();
}

double SpokesAndRimsArapEnergy::rotation_spread(const std::vector<Eigen::Matrix3d>& rotations) const {
  if (static_cast<Index>(rotations.size()) != mesh_.vertex_count())
    throw InvalidArgument("rotation_spread needs one rotation per vertex");
  double sum = 0.0;
  for (Index t = 0; t < mesh_.element_count(); ++t) {
    const Eigen::Matrix3d& P = projections_[static_cast<size_t>(t)];
    Eigen::Matrix3d mean = Eigen::Matrix3d::Zero();
    for (int v = 0; v < 3; ++v) mean += rotations[static_cast<size_t>(mesh_.elements(t, v))];
    mean /= 3.0;
    for (int v = 0; v < 3; ++v)
      sum += areas_(t) * (P * (rotations[static_cast<size_t>(mesh_.elements(t, v))] - mean).transpose()).squaredNorm();
  }
  return sum;
}

}  // namespace sqe
