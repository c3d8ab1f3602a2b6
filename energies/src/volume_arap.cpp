#include "sqe/energies/volume_arap.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <Eigen/LU>
#include <algorithm>
#include <vector>

#include "sqe/errors.h"

namespace sqe {
namespace {

void require_tets(const Mesh& mesh, const char* what) {
  if (!mesh.is_tetrahedral() || mesh.dimension() != 3)
    throw MeshError(std::string(what) + " needs a tetrahedral mesh with 3 coordinates per vertex");
}

/// The closest rotation to F through closest_rotations_3d: the bits of the batched fit of
/// TetTargets, wherever its batch starts.
Eigen::Matrix3d fitted_rotation(const Eigen::Matrix3d& F) {
  Eigen::Matrix3d R;
  closest_rotations_3d(&F, &R, 1);
  return R;
}

/// s R of closest_similarity(F) for its rotation R.
Eigen::Matrix3d similarity_target(const Eigen::Matrix3d& F, const Eigen::Matrix3d& R) {
  return std::max(0.0, R.cwiseProduct(F).sum() / 3.0) * R;
}

/// Every tet's target of a state, fitted once per local step: 3 x 3 per tet.
struct TetTargets final : TargetCache {
  std::vector<Eigen::Matrix3d> targets;
};

/// TetTargets of `state` (|V| x 3): the rotations of batches of tets fitted together
/// (closest_rotations_3d), then `target(F, R)` per tet. Every tet writes its own slot, and a
/// rotation depends on its own F alone: the same targets for any thread count.
template <class Target>
std::unique_ptr<const TargetCache> tet_targets(const Mesh& tets, const ElementGradients& gradients,
                                               const Eigen::MatrixXd& state, const Target& target) {
  auto cache = std::make_unique<TetTargets>();
  cache->targets.resize(static_cast<size_t>(tets.element_count()));
  tbb::parallel_for(tbb::blocked_range<Index>(0, tets.element_count()), [&](const tbb::blocked_range<Index>& range) {
    constexpr Index batch = 16;
    Eigen::Matrix3d F[batch], R[batch];
    for (Index start = range.begin(); start < range.end(); start += batch) {
      const Index count = std::min(batch, range.end() - start);
      for (Index k = 0; k < count; ++k) F[k] = tet_deformation_gradient(tets, gradients, start + k, state);
      closest_rotations_3d(F, R, count);
      for (Index k = 0; k < count; ++k) cache->targets[static_cast<size_t>(start + k)] = target(F[k], R[k]);
    }
  });
  return cache;
}

const Eigen::Matrix3d& cached_tet_target(const TargetCache& cache, Index t) {
  return static_cast<const TetTargets&>(cache).targets[static_cast<size_t>(t)];
}

}  // namespace

Similarity closest_similarity(const Eigen::Matrix3d& F) {
  Similarity s;
  s.rotation = fitted_rotation(F);
  s.scale = std::max(0.0, s.rotation.cwiseProduct(F).sum() / 3.0);  // tr(R^T F) / 3
  return s;
}

Eigen::Matrix3d tet_deformation_gradient(const Mesh& tets, const ElementGradients& gradients, Index t,
                                         const Eigen::MatrixXd& positions) {
  Eigen::Matrix<double, 4, 3> U;
  for (int j = 0; j < 4; ++j) U.row(j) = positions.row(tets.elements(t, j));
  return gradients.fixed<3, 4>(t) * U;
}

VolumeArapEnergy::VolumeArapEnergy(Mesh tets) : GradientFieldEnergy(std::move(tets), 3) {
  require_tets(mesh_, "volumetric ARAP");
}

// [snippet:volume-arap-local-step]
void VolumeArapEnergy::local_target(Index t, const Eigen::MatrixXd& state, LocalMatrix& target) const {
  if (state.size() == 0) {
    target = Eigen::Matrix3d::Identity();
    return;
  }
  target = fitted_rotation(tet_deformation_gradient(mesh_, gradients_, t, state));
}
// [/snippet:volume-arap-local-step]

std::unique_ptr<const TargetCache> VolumeArapEnergy::target_cache(const Eigen::MatrixXd& state) const {
  return tet_targets(mesh_, gradients_, state, [](const Eigen::Matrix3d&, const Eigen::Matrix3d& R) { return R; });
}

void VolumeArapEnergy::cached_local_target(Index t, const Eigen::MatrixXd&, const TargetCache& cache,
                                           LocalMatrix& target) const {
  target = cached_tet_target(cache, t);
}

void VolumeArapEnergy::project_target(Index, const LocalMatrix& value, const Eigen::MatrixXd&,
                                      LocalMatrix& target) const {
  target = fitted_rotation(Eigen::Matrix3d(value));
}

VolumeAsapEnergy::VolumeAsapEnergy(Mesh tets) : GradientFieldEnergy(std::move(tets), 3) {
  require_tets(mesh_, "volumetric ASAP");
}

void VolumeAsapEnergy::local_target(Index t, const Eigen::MatrixXd& state, LocalMatrix& target) const {
  if (state.size() == 0) {
    target = Eigen::Matrix3d::Identity();
    return;
  }
  const Eigen::Matrix3d F = tet_deformation_gradient(mesh_, gradients_, t, state);
  target = similarity_target(F, fitted_rotation(F));
}

std::unique_ptr<const TargetCache> VolumeAsapEnergy::target_cache(const Eigen::MatrixXd& state) const {
  return tet_targets(mesh_, gradients_, state, similarity_target);
}

void VolumeAsapEnergy::cached_local_target(Index t, const Eigen::MatrixXd&, const TargetCache& cache,
                                           LocalMatrix& target) const {
  target = cached_tet_target(cache, t);
}

void VolumeAsapEnergy::project_target(Index, const LocalMatrix& value, const Eigen::MatrixXd&,
                                      LocalMatrix& target) const {
  const Eigen::Matrix3d F = value;
  target = similarity_target(F, fitted_rotation(F));
}

}  // namespace sqe
