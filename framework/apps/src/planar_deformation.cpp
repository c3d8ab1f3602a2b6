#include "sqe/apps/planar_deformation.h"

#include "sqe/apps/per_vertex_deformation.h"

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

PlanarDeformResult deform_planar(const Mesh& mesh, const HandleSet& handles, const PlanarDeformOptions& options) {
  if (!mesh.is_planar()) throw MeshError("planar deformation needs a planar triangle mesh with 2 coordinates");
  if (handles.positions.cols() != 2 || handles.positions.rows() != static_cast<Index>(handles.vertices.size()))
    throw InvalidArgument("handles need one 2D position per vertex");
  check_planar_names(options);
  const EnergyDescription description = find_energy(options.energy, MeshKind::planar);
  const bool smoothing = options.regularizer == Regularizer::energy_smoothness;
  const bool tikhonov = !smoothing && options.regularizer != Regularizer::none;
  TikhonovRegularizer regularizer;
  if (tikhonov) regularizer = parse_tikhonov(to_string(options.regularizer));
  PlanarDeformResult out;
  auto t0 = std::chrono::steady_clock::now();
  SmoothingNormOptions norm_options = options.norm;
  if (!smoothing) norm_options.beta = 0.0;  // none and Tikhonov: A_n, beta weighs the baseline
  const SmoothingNorm norm(mesh, norm_options);
  out.smoothing_norm_seconds = seconds_since(t0);
  const VertexConstraints constraints = VertexConstraints::of(handles);

  const bool per_vertex = description.discretisation == Discretisation::per_vertex;
  if (per_vertex && tikhonov)
    throw InvalidArgument("Tikhonov baselines are for the per-triangle energies, not " + options.energy);
  const auto energy = make_energy(description, mesh, options.energy_parameters);
  const std::string& stage = options.energy;
  if (per_vertex) {
    // Per vertex (sec. 4.2): its own norm, W_n of the piecewise-linear setting.
    LaplacianDeformOptions laplacian;
    laplacian.norm = norm_options;
    laplacian.solver = options.solver;
    static_cast<SolveSummary&>(out) = deform_per_vertex(*energy, handles, HandleSet{}, laplacian, stage);
  } else if (description.solve == EnergySolve::linear) {
    check_targets_distinct(handles, energy->constrained_vertices_needed(), "handles", stage);
    const ExtraRows extra = tikhonov ? tikhonov_rows(*energy, regularizer, options.norm.beta) : ExtraRows{};
    const EnergyMinimizer minimizer(*energy, norm, constraints, options.solver, tikhonov ? &extra : nullptr);
    solve_linear_into(out, minimizer, handles.positions, {}, stage);
  } else {
    Eigen::MatrixXd start = mesh.vertices;
    if (options.init != ArapStart::rest) {
      const std::string start_stage = stage + " start (" + to_string(options.init) + ")";
      const auto initial = make_linear_planar_energy(to_string(options.init), mesh);
      check_targets_distinct(handles, initial->constrained_vertices_needed(), "handles", "the " + start_stage);
      const ExtraRows extra = tikhonov ? tikhonov_rows(*initial, regularizer, options.norm.beta) : ExtraRows{};
      const EnergyMinimizer init(*initial, norm, constraints, options.solver, tikhonov ? &extra : nullptr);
      SolveSummary solved;
      solve_linear_into(solved, init, handles.positions, {}, start_stage);
      out.times += solved.times;
      start = solved.result.positions;
    } else {
      for (size_t h = 0; h < handles.vertices.size(); ++h) start.row(handles.vertices[h]) = handles.positions.row(static_cast<Index>(h));
    }
    const ExtraRows extra = tikhonov ? tikhonov_rows(*energy, regularizer, options.norm.beta) : ExtraRows{};
    const EnergyMinimizer minimizer(*energy, norm, constraints, options.solver, tikhonov ? &extra : nullptr);
    iterate_into(out, minimizer, start, handles.positions, {}, options.iteration, stage + " global step");
  }
  out.flipped = flipped_triangles(mesh, out.result.positions);
  out.distortion = planar_distortion(mesh, out.result.positions);
  out.max_handle_residual = max_handle_residual(out.result.positions, handles);
  return out;
}

}  // namespace sqe
