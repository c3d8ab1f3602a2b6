#include "sqe/apps/planar_deformation.h"

#include "sqe/apps/per_vertex_deformation.h"

#include <algorithm>
#include <chrono>

#include "sqe/backends.h"
#include "sqe/energies/gradient_field.h"
#include "sqe/energies/linear_planar_deformation.h"
#include "sqe/energies/planar_arap.h"
#include "sqe/energies/tikhonov.h"
#include "sqe/errors.h"
#include "sqe/gradient_operator.h"

namespace sqe {
namespace {

/// Solves one linear energy; throws SolverError naming the stage on failure.
MinimizerResult solve_linear(const EnergyMinimizer& minimizer, const HandleSet& handles, const std::string& stage) {
  if (!minimizer.factorization_status().success)
    throw SolverError(stage + ": " + minimizer.factorization_status().message);
  MinimizerResult r = minimizer.solve(handles.positions);
  if (!r.status.success) throw SolverError(stage + ": " + r.status.message);
  return r;
}

}  // namespace

std::unique_ptr<Energy> make_linear_planar_energy(PlanarEnergy energy, const Mesh& mesh) {
  if (energy == PlanarEnergy::asap) return std::make_unique<AsapEnergy>(mesh);
  if (energy == PlanarEnergy::larap) return std::make_unique<LarapEnergy>(mesh);
  if (energy == PlanarEnergy::poisson) {
    Eigen::MatrixXd identity(2 * mesh.element_count(), 2);
    for (Index t = 0; t < mesh.element_count(); ++t) identity.middleRows(2 * t, 2).setIdentity();
    return std::make_unique<PoissonEnergy>(mesh, identity);
  }
  throw InvalidArgument("energy '" + to_string(energy) + "' is not linear");
}

std::vector<std::string> planar_deformation_energies() { return names<PlanarEnergy>(); }

void check_planar_names(const PlanarDeformOptions& options) { check_beta(options.beta); }

PlanarDeformResult deform_planar(const Mesh& mesh, const HandleSet& handles, const PlanarDeformOptions& options) {
  if (!mesh.is_planar()) throw MeshError("planar deformation needs a planar triangle mesh with 2 coordinates");
  if (handles.positions.cols() != 2 || handles.positions.rows() != static_cast<Index>(handles.vertices.size()))
    throw InvalidArgument("handles need one 2D position per vertex");
  const bool arap = options.energy == PlanarEnergy::arap;
  check_planar_names(options);
  const bool smoothing = options.regularizer == Regularizer::energy_smoothness;
  const bool tikhonov = !smoothing && options.regularizer != Regularizer::none;
  TikhonovRegularizer regularizer;
  if (tikhonov) regularizer = parse_tikhonov(to_string(options.regularizer));
  PlanarDeformResult out;
  auto t0 = std::chrono::steady_clock::now();
  SmoothingNormOptions norm_options;
  norm_options.beta = smoothing ? options.beta : 0.0;
  norm_options.scale_invariant = options.scale_invariant;
  const SmoothingNorm norm(mesh, norm_options);
  out.smoothing_norm_seconds = seconds_since(t0);
  const VertexConstraints constraints = VertexConstraints::of(handles);

  if (options.energy == PlanarEnergy::laplacian) {
    // Per vertex (sec. 4.2): its own norm, W_n of the piecewise-linear setting.
    if (tikhonov) throw InvalidArgument("Tikhonov baselines are for the per-triangle energies, not laplacian");
    LaplacianDeformOptions laplacian;
    laplacian.beta = smoothing ? options.beta : 0.0;
    laplacian.scale_invariant = options.scale_invariant;
    laplacian.solver = options.solver;
    static_cast<SolveSummary&>(out) = deform_laplacian(mesh, handles, HandleSet{}, laplacian);
  } else if (!arap) {
    const auto energy = make_linear_planar_energy(options.energy, mesh);
    check_targets_distinct(handles, energy->constrained_vertices_needed(), "handles", to_string(options.energy));
    const ExtraRows extra = tikhonov ? tikhonov_rows(*energy, regularizer, options.beta) : ExtraRows{};
    const EnergyMinimizer minimizer(*energy, norm, constraints, options.solver, tikhonov ? &extra : nullptr);
    out.result = solve_linear(minimizer, handles, to_string(options.energy));
    out.times += minimizer.setup_times();
    out.times += out.result.times;
    out.energy_history = {out.result.energy};
    record_solver(out, minimizer);
  } else {
    Eigen::MatrixXd start = mesh.vertices;
    if (options.init != ArapStart::rest) {
      const auto initial = make_linear_planar_energy(options.init == ArapStart::asap ? PlanarEnergy::asap : PlanarEnergy::larap, mesh);
      check_targets_distinct(handles, initial->constrained_vertices_needed(), "handles",
                             "the arap start (" + to_string(options.init) + ")");
      const ExtraRows extra = tikhonov ? tikhonov_rows(*initial, regularizer, options.beta) : ExtraRows{};
      const EnergyMinimizer init(*initial, norm, constraints, options.solver, tikhonov ? &extra : nullptr);
      const MinimizerResult r = solve_linear(init, handles, "arap start (" + to_string(options.init) + ")");
      out.times += init.setup_times();
      out.times += r.times;
      start = r.positions;
    } else {
      for (size_t h = 0; h < handles.vertices.size(); ++h) start.row(handles.vertices[h]) = handles.positions.row(static_cast<Index>(h));
    }
    const PlanarArapEnergy energy(mesh);
    const ExtraRows extra = tikhonov ? tikhonov_rows(energy, regularizer, options.beta) : ExtraRows{};
    const EnergyMinimizer minimizer(energy, norm, constraints, options.solver, tikhonov ? &extra : nullptr);
    iterate_into(out, minimizer, start, handles.positions, {}, options.iteration, "arap global step");
  }
  out.flipped = flipped_triangles(mesh, out.result.positions);
  out.distortion = planar_distortion(mesh, out.result.positions);
  out.max_handle_residual = max_handle_residual(out.result.positions, handles);
  return out;
}

}  // namespace sqe
