#include "deform_command.h"

#include <chrono>
#include <iostream>

#include "arguments.h"
#include "sqe/atomic_file.h"
#include "sqe/deformation_metrics.h"
#include "sqe/energies/planar_energies.h"
#include "sqe/energy_minimizer.h"
#include "sqe/errors.h"
#include "sqe/handles_io.h"
#include "sqe/mesh_io.h"
#include "sqe/mesh_validation.h"
#include "sqe/parallelism.h"

namespace sqe::cli {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

}  // namespace

DeformOutcome run_deform(const DeformRequest& request) {
  const auto start = Clock::now();
  const ThreadLimit limit(request.threads);
  check_beta(request.beta);
  const SolverOptions solver = parse_solver_config(request.solver);
  make_linear_solver(solver);  // an unknown name fails before any work

  auto t = Clock::now();
  ReadOptions read_options;
  read_options.triangulate_polygons = request.triangulate;
  ReadResult read = read_mesh(request.mesh_path, read_options);
  for (const auto& note : read.notes) std::cerr << request.mesh_path << ": note: " << note << "\n";
  const double read_seconds = since(t);

  t = Clock::now();
  validate_mesh(read.mesh, request.mesh_path);
  if (read.mesh.is_tetrahedral()) throw MeshError(request.mesh_path + ": planar deformation needs a triangle mesh");
  Mesh mesh;
  try {
    mesh = to_planar(read.mesh);
  } catch (const MeshError& e) {
    throw MeshError(request.mesh_path + ": " + e.what() + " (energy '" + request.energy + "' is planar)");
  }
  const HandleSet handles = read_handles(request.handles_path, mesh.vertex_count(), 2);
  const double validate_seconds = since(t);

  t = Clock::now();
  SmoothingNormOptions norm_options;
  norm_options.beta = request.beta;
  norm_options.scale_invariant = request.scale_invariant;
  const SmoothingNorm norm(mesh, norm_options);
  const double norm_seconds = since(t);

  const auto energy = make_planar_energy(request.energy, mesh);
  const EnergyMinimizer minimizer(*energy, norm, VertexConstraints{handles.vertices, {}, {}}, solver);
  if (!minimizer.factorization_status().success)
    throw SolverError(request.mesh_path + ": " + minimizer.factorization_status().message);
  const MinimizerResult result = minimizer.solve(handles.positions);
  if (!result.status.success) throw SolverError(request.mesh_path + ": " + result.status.message);

  const std::vector<Index> flipped = flipped_triangles(mesh, result.positions);
  double handle_residual = 0.0;
  for (size_t h = 0; h < handles.vertices.size(); ++h)
    handle_residual = std::max(handle_residual, (result.positions.row(handles.vertices[h]) -
                                                 handles.positions.row(static_cast<Index>(h))).norm());

  Mesh deformed = mesh;
  deformed.vertices = result.positions;
  t = Clock::now();
  write_mesh(request.out_path, deformed, {{"energy", result.element_energy}});
  const double write_seconds = since(t);

  DeformOutcome outcome;
  outcome.integral_energy = result.integral_energy;
  outcome.variation_energy = result.variation_energy;
  outcome.flips = static_cast<long>(flipped.size());
  outcome.total_seconds = since(start);
  JsonObject timings;
  timings.add("read", read_seconds)
      .add("validate", validate_seconds)
      .add("smoothing_norm", norm_seconds)
      .add("assembly", minimizer.setup_times().assembly + result.times.assembly)
      .add("factorization", minimizer.setup_times().factorization)
      .add("solve", result.times.solve)
      .add("write", write_seconds)
      .add("total", outcome.total_seconds);
  outcome.report.add("command", "deform")
      .add("mesh", request.mesh_path)
      .add("energy", request.energy)
      .add("beta", request.beta)
      .add("scale_invariant", request.scale_invariant)
      .add("E_P", result.integral_energy)
      .add("E_R", result.variation_energy)
      .add("E", result.energy)
      .add("flips", outcome.flips)
      .add_array("flipped", flipped)
      .add("vertices", static_cast<long>(mesh.vertex_count()))
      .add("triangles", static_cast<long>(mesh.element_count()))
      .add("handles", static_cast<long>(handles.vertices.size()))
      .add("max_handle_residual", handle_residual)
      .add("solver", minimizer.problem().solver().name())
      .add("solver_iterations", result.status.iterations)
      .add("threads", active_thread_count())
      .add("output", request.out_path)
      .add("timings", timings);
  if (!request.report_path.empty())
    write_file_atomically(request.report_path, [&](std::ostream& out) { out << outcome.report.str() << "\n"; });
  return outcome;
}

int deform_command(const std::vector<std::string>& args) {
  const Arguments a(args, {"energy", "beta", "handles", "out", "solver", "threads", "report"},
                    {"scale-invariant", "triangulate"});
  if (a.positionals().size() != 1) throw UsageError("deform needs exactly one MESH argument");
  DeformRequest request;
  request.mesh_path = a.positionals()[0];
  request.energy = a.get("energy", "asap");
  request.beta = a.get_double("beta", 0.0);
  request.handles_path = a.required("handles");
  request.out_path = a.required("out");
  request.report_path = a.get("report");
  request.solver = a.get("solver", "auto");
  request.threads = a.get_int("threads", 0);
  if (request.threads < 0) throw UsageError("--threads must be >= 0");
  request.scale_invariant = a.has("scale-invariant");
  request.triangulate = a.has("triangulate");
  const DeformOutcome outcome = run_deform(request);
  std::cout << request.energy << " beta=" << request.beta << ": E_P=" << outcome.integral_energy
            << " E_R=" << outcome.variation_energy << " flips=" << outcome.flips << " -> " << request.out_path << "\n";
  return 0;
}

}  // namespace sqe::cli
