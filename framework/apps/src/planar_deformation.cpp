#include "sqe/apps/planar_deformation.h"

#include "sqe/apps/per_vertex_deformation.h"
#include "sqe/apps/problems.h"

#include <algorithm>
#include <chrono>

#include "sqe/backends.h"
#include "sqe/energies/tikhonov.h"
#include "sqe/errors.h"
#include "sqe/gradient_operator.h"

namespace sqe {

std::unique_ptr<Energy> make_linear_planar_energy(const std::string& energy, const Mesh& mesh,
                                                  const EnergyParameters& parameters) {
  const EnergyDescription description = find_energy(energy, MeshKind::planar);
  if (description.solve != EnergySolve::linear || description.discretisation != Discretisation::per_element)
    throw InvalidArgument("energy '" + energy + "' is not a linear per-element energy");
  return make_energy(description, mesh, parameters);
}

std::vector<std::string> planar_deformation_energies() { return energy_names(MeshKind::planar); }

void check_planar_names(const PlanarDeformOptions& options) {
  check_norm_options(options.norm);
  resolve_energy_parameters(find_energy(options.energy, MeshKind::planar), options.energy_parameters);
}

namespace {

/// The registered planar energy of `options`, checked as deform_planar checks it.
EnergyDescription planar_description(const Mesh& mesh, const HandleSet& handles, const PlanarDeformOptions& options) {
  if (!mesh.is_planar()) throw MeshError("planar deformation needs a planar triangle mesh with 2 coordinates");
  if (handles.positions.cols() != 2 || handles.positions.rows() != static_cast<Index>(handles.vertices.size()))
    throw InvalidArgument("handles need one 2D position per vertex");
  check_planar_names(options);
  return find_energy(options.energy, MeshKind::planar);
}


}  // namespace

PlanarProblem::PlanarProblem(const Mesh& mesh, const HandleSet& handles, const PlanarDeformOptions& options,
                             const EditOptions& edit)
    : Problem(mesh, planar_description(mesh, handles, options), handles, HandleSet{},
              deformation_problem_options(options.energy_parameters, options.norm, options.solver, options.iteration,
                                          ProblemOptions().soft_weight, edit)),
      planar_(options) {
  const bool smoothing = options.regularizer == Regularizer::energy_smoothness;
  if (!smoothing && options.regularizer != Regularizer::none) tikhonov_ = parse_tikhonov(to_string(options.regularizer));
  if (description_.discretisation == Discretisation::per_vertex && tikhonov_)
    throw InvalidArgument("Tikhonov baselines are for the per-triangle energies, not " + options.energy);
  if (description_.discretisation == Discretisation::per_element && !iterates())
    check_targets_distinct(hard_, energy_->constrained_vertices_needed(), "handles", stage());
  if (iterates() && options.init != ArapStart::rest)
    build_norm();  // the energy's system after the start's (solve_summary): one factorisation at a time
  else
    build();
}

PlanarProblem::~PlanarProblem() = default;

SmoothingNormOptions PlanarProblem::norm_options_for_build() const {
  SmoothingNormOptions norm = options_.norm;
  if (planar_.regularizer != Regularizer::energy_smoothness) norm.beta = 0.0;  // none and Tikhonov: A_n
  return norm;
}

std::unique_ptr<ExtraRows> PlanarProblem::extra_rows(const Energy& energy) const {
  if (!tikhonov_) return nullptr;
  return std::make_unique<ExtraRows>(tikhonov_rows(energy, *tikhonov_, options_.norm.beta));
}

Eigen::MatrixXd PlanarProblem::default_start(SolveSummary& out, const ProgressCallback& progress) {
  if (planar_.init == ArapStart::rest) return rest_with_hard_targets();
  const std::string start_stage = stage() + " start (" + to_string(planar_.init) + ")";
  if (!begin_stage(progress, start_stage, 0)) return {};
  if (!start_energy_) start_energy_ = make_linear_planar_energy(to_string(planar_.init), mesh_);
  check_targets_distinct(hard_, start_energy_->constrained_vertices_needed(), "handles", "the " + start_stage);
  const std::unique_ptr<ExtraRows> extra = extra_rows(*start_energy_);
  std::unique_ptr<EnergyMinimizer> start;
  count(nullptr, [&]() -> const EnergyMinimizer& {
    start = std::make_unique<EnergyMinimizer>(*start_energy_, norm(), VertexConstraints::of(hard_), options_.solver,
                                              extra.get());
    return *start;
  });
  SolveSummary solved;
  solve_linear_into(solved, *start, hard_.positions, {}, start_stage);
  out.times += solved.times;
  return solved.result.positions;
}

PlanarDeformResult PlanarProblem::solve(const ProgressCallback& progress) {
  PlanarDeformResult out;
  static_cast<SolveSummary&>(out) = solve_summary(progress);
  out.smoothing_norm_seconds = norm_seconds();
  if (out.result.positions.size() == 0) return out;  // stopped before a result
  if (description_.discretisation == Discretisation::per_vertex)
    out.result.element_energy = vertex_shares_to_elements(mesh_, out.result.element_energy);
  out.flipped = flipped_triangles(mesh_, out.result.positions);
  out.distortion = planar_distortion(mesh_, out.result.positions);
  out.max_handle_residual = max_handle_residual(out.result.positions, hard_);
  return out;
}

PlanarDeformResult deform_planar(const Mesh& mesh, const HandleSet& handles, const PlanarDeformOptions& options) {
  return PlanarProblem(mesh, handles, options).solve();
}

}  // namespace sqe
