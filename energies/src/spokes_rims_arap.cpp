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
  // a < b, with the weights of its triangles summed in triangle order (a spoke lies in two
  // triangles at i). Entries are bucketed by vertex (in triangle order), then every cell is
  // sorted and merged on its own, in parallel.
  struct Entry {
    Index a, b;
    double weight;
  };
  std::vector<Index> bucket_start(static_cast<size_t>(nv) + 1, 0);
  for (Index t = 0; t < nt; ++t)
    for (int v = 0; v < 3; ++v) bucket_start[static_cast<size_t>(mesh_.elements(t, v)) + 1] += 3;
  for (Index i = 0; i < nv; ++i) bucket_start[static_cast<size_t>(i) + 1] += bucket_start[static_cast<size_t>(i)];
  std::vector<Entry> entries(static_cast<size_t>(bucket_start.back()));
  std::vector<Index> next(bucket_start.begin(), bucket_start.end() - 1);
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
      for (int v = 0; v < 3; ++v)
        entries[static_cast<size_t>(next[static_cast<size_t>(mesh_.elements(t, v))]++)] = {std::min(va, vb), std::max(va, vb), weight};
    }
  }
  // Each cell sorted, then merged in place: its first distinct[i + 1] entries are its edges.
  std::vector<Index> distinct(static_cast<size_t>(nv) + 1, 0);
  tbb::parallel_for(tbb::blocked_range<Index>(0, nv), [&](const tbb::blocked_range<Index>& range) {
    for (Index i = range.begin(); i != range.end(); ++i) {
      const auto first = entries.begin() + bucket_start[static_cast<size_t>(i)];
      const auto last = entries.begin() + bucket_start[static_cast<size_t>(i) + 1];
      std::stable_sort(first, last, [](const Entry& x, const Entry& y) { return std::tie(x.a, x.b) < std::tie(y.a, y.b); });
      auto kept = first;
      for (auto e = first; e != last; ++e) {
        if (e != first && e->a == kept->a && e->b == kept->b) kept->weight += e->weight;
        else if (e != first) *++kept = *e;
      }
      distinct[static_cast<size_t>(i) + 1] = first == last ? 0 : kept - first + 1;
    }
  });
  for (Index i = 0; i < nv; ++i) distinct[static_cast<size_t>(i) + 1] += distinct[static_cast<size_t>(i)];
  cell_start_ = std::move(distinct);
  cell_edges_.resize(static_cast<size_t>(cell_start_.back()));
  tbb::parallel_for(tbb::blocked_range<Index>(0, nv), [&](const tbb::blocked_range<Index>& range) {
    for (Index i = range.begin(); i != range.end(); ++i)
      for (Index k = cell_start_[static_cast<size_t>(i)]; k < cell_start_[static_cast<size_t>(i) + 1]; ++k) {
        const Entry& e = entries[static_cast<size_t>(bucket_start[static_cast<size_t>(i)] + k - cell_start_[static_cast<size_t>(i)])];
        Eigen::Vector3d rest = (mesh_.vertices.row(e.a) - mesh_.vertices.row(e.b)).transpose();
        rest *= e.weight;  // c_ab (x_a - x_b): one product less per use
        cell_edges_[static_cast<size_t>(k)] = {e.a, e.b, rest};
      }
  });
}

Eigen::Matrix3d SpokesAndRimsArapEnergy::vertex_covariance_transposed(Index i, const Eigen::MatrixXd& state) const {
  Eigen::Matrix3d S = Eigen::Matrix3d::Zero();
  for (Index k = cell_start_[static_cast<size_t>(i)]; k < cell_start_[static_cast<size_t>(i) + 1]; ++k) {
    const CellEdge& e = cell_edges_[static_cast<size_t>(k)];
    const Eigen::Vector3d deformed(state(e.a, 0) - state(e.b, 0), state(e.a, 1) - state(e.b, 1), state(e.a, 2) - state(e.b, 2));
    S.noalias() += e.rest * deformed.transpose();
  }
  return S.transpose();
}

Eigen::Matrix3d SpokesAndRimsArapEnergy::vertex_rotation(Index i, const Eigen::MatrixXd& state) const {
  // S = U Sigma V^T gives R = V D U^T: the closest rotation to S^T (the target cache's path).
  const Eigen::Matrix3d covariance = vertex_covariance_transposed(i, state);
  Eigen::Matrix3d R;
  closest_rotations_3d(&covariance, &R, 1);
  return R;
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
  // Each vertex writes its own slot, the covariances of a batch fitted together
  // (closest_rotations_3d: the bits of vertex_rotation, wherever a batch starts): the same
  // rotations for any thread count.
  tbb::parallel_for(tbb::blocked_range<Index>(0, mesh_.vertex_count()), [&](const tbb::blocked_range<Index>& range) {
    constexpr Index batch = 16;
    Eigen::Matrix3d covariances[batch];
    for (Index start = range.begin(); start < range.end(); start += batch) {
      const Index count = std::min(batch, range.end() - start);
      for (Index k = 0; k < count; ++k) covariances[k] = vertex_covariance_transposed(start + k, state);
      closest_rotations_3d(covariances, &cache->rotations[static_cast<size_t>(start)], count);
    }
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
