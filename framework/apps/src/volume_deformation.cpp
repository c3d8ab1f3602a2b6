#include "sqe/apps/volume_deformation.h"

#include <memory>

#include "sqe/apps/surface_deformation.h"
#include "sqe/errors.h"
#include "sqe/smoothing_norm.h"

namespace sqe {

VolumeDeformResult deform_volume(const Mesh& tets, const HandleSet& hard, const HandleSet& soft,
                                 const VolumeDeformOptions& options) {
  if (!tets.is_tetrahedral() || tets.dimension() != 3)
    throw MeshError("volume deformation needs a tetrahedral mesh with 3 coordinates per vertex");
  if (!has_positions_of(hard, 3) || !has_positions_of(soft, 3))
    throw InvalidArgument("volume handles need one 3D position per vertex");
  if (!(options.soft_weight > 0.0)) throw InvalidArgument("soft handle weight must be > 0");
  check_norm_options(options.norm);
  const SmoothingNorm norm(tets, options.norm);  // interior faces, B = face areas, A = volumes
  const EnergyDescription description = find_energy(options.energy, MeshKind::tet);
  if (description.discretisation != Discretisation::per_element)
    throw InvalidArgument("volume deformation needs a per-element energy, not " + options.energy);
  const auto energy = make_energy(description, tets, options.energy_parameters);
  const std::string& name = options.energy;
  HandleSet all = hard;  // ASAP's scale: the targets of hard and soft handles may not all coincide
  all.vertices.insert(all.vertices.end(), soft.vertices.begin(), soft.vertices.end());
  all.positions.resize(hard.positions.rows() + soft.positions.rows(), 3);
  if (hard.positions.size()) all.positions.topRows(hard.positions.rows()) = hard.positions;
  if (soft.positions.size()) all.positions.bottomRows(soft.positions.rows()) = soft.positions;
  check_targets_distinct(all, energy->constrained_vertices_needed(), "handles", "volumetric " + name);
  const VertexConstraints constraints = VertexConstraints::of(hard, soft, options.soft_weight);
  const EnergyMinimizer minimizer(*energy, norm, constraints, options.solver);
  const Eigen::MatrixXd start = deformation_start(tets, hard, soft, options.init);
  VolumeDeformResult out;
  minimize_into(out, description.solve, minimizer, start, hard.positions, soft.positions, options.iteration,
                name + " volume");
  out.max_handle_residual =
      std::max(max_handle_residual(out.result.positions, hard), max_handle_residual(out.result.positions, soft));
  out.quality = volume_quality(tets, out.result.positions);
  return out;
}

}  // namespace sqe
