#include "sqe/apps/volume_deformation.h"

#include <memory>

#include "sqe/apps/problems.h"
#include "sqe/apps/surface_deformation.h"
#include "sqe/errors.h"
#include "sqe/smoothing_norm.h"

namespace sqe {

namespace {

/// The registered tet energy of `options`, checked as deform_volume checks it.
EnergyDescription volume_description(const Mesh& tets, const HandleSet& hard, const HandleSet& soft,
                                     const VolumeDeformOptions& options) {
  if (!tets.is_tetrahedral() || tets.dimension() != 3)
    throw MeshError("volume deformation needs a tetrahedral mesh with 3 coordinates per vertex");
  if (!has_positions_of(hard, 3) || !has_positions_of(soft, 3))
    throw InvalidArgument("volume handles need one 3D position per vertex");
  if (!(options.soft_weight > 0.0)) throw InvalidArgument("soft handle weight must be > 0");
  check_norm_options(options.norm);
  EnergyDescription description = find_energy(options.energy, MeshKind::tet);
  if (description.discretisation != Discretisation::per_element)
    throw InvalidArgument("volume deformation needs a per-element energy, not " + options.energy);
  return description;
}

}  // namespace

VolumeProblem::VolumeProblem(const Mesh& tets, const HandleSet& hard, const HandleSet& soft,
                             const VolumeDeformOptions& options)
    : Problem(tets, volume_description(tets, hard, soft, options), hard, soft,
              deformation_problem_options(options.energy_parameters, options.norm, options.solver, options.iteration,
                                          options.soft_weight)),
      init_(options.init) {
  // ASAP's scale: the targets of hard and soft handles may not all coincide.
  check_targets_distinct(all_handles(), energy_->constrained_vertices_needed(), "handles", "volumetric " + description_.name);
  build();
}

Eigen::MatrixXd VolumeProblem::default_start(SolveSummary&, const ProgressCallback&) {
  return deformation_start(mesh_, hard_, soft_, init_);
}

VolumeDeformResult VolumeProblem::solve(const ProgressCallback& progress) {
  VolumeDeformResult out;
  static_cast<SolveSummary&>(out) = solve_summary(progress);
  if (out.result.positions.size() == 0) return out;  // stopped before a result
  out.max_handle_residual = handle_residual(out.result.positions);
  out.quality = volume_quality(mesh_, out.result.positions);
  return out;
}

VolumeDeformResult deform_volume(const Mesh& tets, const HandleSet& hard, const HandleSet& soft,
                                 const VolumeDeformOptions& options) {
  return VolumeProblem(tets, hard, soft, options).solve();
}

}  // namespace sqe
