#include "deform_command.h"

#include <chrono>
#include <iostream>
#include <sstream>

#include "arguments.h"
#include "sqe/io/atomic_file.h"
#include "sqe/apps/deformation_metrics.h"
#include "sqe/apps/planar_deformation.h"
#include "sqe/apps/surface_deformation.h"
#include "sqe/errors.h"
#include "sqe/io/handles_io.h"
#include "sqe/io/mesh_io.h"
#include "sqe/mesh_validation.h"
#include "sqe/parallelism.h"
#include "sqe/render/render.h"

namespace sqe::cli {
namespace {

using Clock = std::chrono::steady_clock;

}  // namespace

std::string format_number(double value) {
  std::ostringstream s;
  s << value;
  return s.str();
}

JsonObject summary_json(const Summary& s) {
  JsonObject o;
  o.add("min", s.min).add("mean", s.mean).add("max", s.max);
  return o;
}

std::vector<double> to_vector(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

void add_solve_keys(JsonObject& report, const SolveSummary& solved, const Mesh& mesh, const std::vector<Index>& flipped) {
  report.add("E_P", solved.result.integral_energy)
      .add("E_R", solved.result.variation_energy)
      .add("E", solved.result.energy)
      .add("flips", static_cast<long>(flipped.size()))
      .add_array("flipped", flipped)
      .add_array("element_energy", to_vector(solved.result.element_energy))
      .add("vertices", static_cast<long>(mesh.vertex_count()))
      .add("triangles", static_cast<long>(mesh.element_count()))
      .add("iterations", solved.iterations)
      .add("converged", solved.converged)
      .add_array("energy_history", solved.energy_history)
      .add("solver", solved.solver)
      .add("factorizations", solved.factorizations)
      .add("threads", active_thread_count());
}

JsonObject timings_json(double read, double validate, const StageTimes& stages, double write, double total) {
  JsonObject timings;
  timings.add("read", read)
      .add("validate", validate)
      .add("assembly", stages.assembly)
      .add("factorization", stages.factorization)
      .add("solve", stages.solve)
      .add("write", write)
      .add("total", total);
  return timings;
}

namespace {

/// ARAP deformation of a surface in 3D: hard handles from --handles, soft ones from
/// --soft-handles, "index x y z" lines.
DeformOutcome run_surface_deform(const DeformRequest& request, const Mesh& mesh, const SolverOptions& solver,
                                 double read_seconds, Clock::time_point start) {
  if (request.energy != "arap")
    throw InvalidArgument(request.mesh_path + ": energy '" + request.energy +
                          "' is planar and the mesh is a surface in 3D; surfaces are deformed with --energy arap");
  if (request.regularizer != "energy-smoothness" && request.regularizer != "none")
    throw InvalidArgument("Tikhonov baselines are planar only");
  auto t = Clock::now();
  const HandleSet hard = read_handles(request.handles_path, mesh.vertex_count(), 3);
  HandleSet soft;
  soft.positions.resize(0, 3);
  if (!request.soft_handles_path.empty()) soft = read_handles(request.soft_handles_path, mesh.vertex_count(), 3);
  const double validate_seconds = seconds_since(t);
  SurfaceDeformOptions options;
  options.beta = request.regularizer == "none" ? 0.0 : request.beta;
  options.scale_invariant = request.scale_invariant;
  options.solver = solver;
  options.iteration.iterations = request.iterations;
  options.iteration.tolerance = request.tolerance;
  options.iteration.max_iterations = request.max_iterations;
  options.soft_weight = request.soft_weight;
  if (request.init != "asap") options.init = request.init;  // asap is the planar default
  const SurfaceDeformResult result = deform_surface(mesh, hard, soft, options);
  const std::vector<Index> flipped = surface_flipped_triangles(mesh, result.result.positions);
  Mesh deformed = mesh;
  deformed.vertices = result.result.positions;
  t = Clock::now();
  write_mesh(request.out_path, deformed, {{"energy", result.result.element_energy}});
  const double write_seconds = seconds_since(t);
  DeformOutcome outcome;
  outcome.integral_energy = result.result.integral_energy;
  outcome.variation_energy = result.result.variation_energy;
  outcome.flips = static_cast<long>(flipped.size());
  outcome.total_seconds = seconds_since(start);
  JsonObject timings = timings_json(read_seconds, validate_seconds, result.times, write_seconds, outcome.total_seconds);
  outcome.report.add("command", "deform")
      .add("mesh", request.mesh_path)
      .add("surface", true)
      .add("energy", request.energy)
      .add("beta", options.beta)
      .add("scale_invariant", request.scale_invariant)
      .add("regularizer", request.regularizer);
  add_solve_keys(outcome.report, result, mesh, flipped);
  outcome.report.add("handles", static_cast<long>(hard.vertices.size()))
      .add("soft_handles", static_cast<long>(soft.vertices.size()))
      .add("soft_weight", request.soft_weight)
      .add("max_handle_residual", result.max_handle_residual)
      .add("init", options.init)
      .add("output", request.out_path)
      .add("timings", timings);
  if (!request.report_path.empty())
    write_file_atomically(request.report_path, [&](std::ostream& out) { out << outcome.report.str() << "\n"; });
  return outcome;
}

}  // namespace

DeformOutcome run_deform(const DeformRequest& request) {
  const auto start = Clock::now();
  const ThreadLimit limit(request.threads);
  PlanarDeformOptions options;
  options.energy = request.energy;
  options.beta = request.beta;
  options.scale_invariant = request.scale_invariant;
  options.solver = parse_solver_config(request.solver);
  options.init = request.init;
  options.regularizer = request.regularizer;
  options.iteration.iterations = request.iterations;
  options.iteration.tolerance = request.tolerance;
  options.iteration.max_iterations = request.max_iterations;
  make_linear_solver(options.solver);  // unknown names fail before any work
  check_planar_names(options);

  auto t = Clock::now();
  ReadOptions read_options;
  read_options.triangulate_polygons = request.triangulate;
  ReadResult read = read_mesh(request.mesh_path, read_options);
  for (const auto& note : read.notes) std::cerr << request.mesh_path << ": note: " << note << "\n";
  const double read_seconds = seconds_since(t);

  t = Clock::now();
  validate_mesh(read.mesh, request.mesh_path);
  if (read.mesh.is_tetrahedral()) throw MeshError(request.mesh_path + ": planar deformation needs a triangle mesh");
  Mesh mesh;
  try {
    mesh = to_planar(read.mesh);
  } catch (const MeshError&) {
    return run_surface_deform(request, read.mesh, options.solver, read_seconds, start);
  }
  const HandleSet handles = read_handles(request.handles_path, mesh.vertex_count(), 2);
  const double validate_seconds = seconds_since(t);

  const PlanarDeformResult result = deform_planar(mesh, handles, options);

  Mesh deformed = mesh;
  deformed.vertices = result.result.positions;
  t = Clock::now();
  write_mesh(request.out_path, deformed, {{"energy", result.result.element_energy}});
  const double write_seconds = seconds_since(t);

  if (!request.png_path.empty()) {
    RenderPanel panel;
    panel.title = request.energy + ", beta = " + format_number(request.beta);
    panel.mesh = deformed;
    panel.values = result.result.element_energy.cwiseQuotient(element_measures(mesh));
    panel.handles = handles.vertices;
    panel.flipped = result.flipped;
    render_panels(request.png_path, {panel});
  }

  DeformOutcome outcome;
  outcome.integral_energy = result.result.integral_energy;
  outcome.variation_energy = result.result.variation_energy;
  outcome.flips = static_cast<long>(result.flipped.size());
  outcome.isometric_max = result.distortion.isometric.max;
  outcome.total_seconds = seconds_since(start);
  JsonObject distortion;
  distortion.add("conformal", summary_json(result.distortion.conformal))
      .add("isometric", summary_json(result.distortion.isometric));
  JsonObject timings = timings_json(read_seconds, validate_seconds, result.times, write_seconds, outcome.total_seconds);
  timings.add("smoothing_norm", result.smoothing_norm_seconds);
  outcome.report.add("command", "deform")
      .add("mesh", request.mesh_path)
      .add("energy", request.energy)
      .add("beta", request.beta)
      .add("scale_invariant", request.scale_invariant)
      .add("regularizer", request.regularizer)
      .add("E_T", result.result.extra_energy);
  add_solve_keys(outcome.report, result, mesh, result.flipped);
  outcome.report.add("distortion", distortion)
      .add("handles", static_cast<long>(handles.vertices.size()))
      .add("max_handle_residual", result.max_handle_residual)
      .add("output", request.out_path)
      .add("timings", timings);
  if (request.energy == "arap") outcome.report.add("init", request.init);
  if (!request.report_path.empty())
    write_file_atomically(request.report_path, [&](std::ostream& out) { out << outcome.report.str() << "\n"; });
  return outcome;
}

int deform_command(const std::vector<std::string>& args) {
  const Arguments a(args,
                    {"energy", "beta", "handles", "out", "solver", "threads", "report", "iterations", "tolerance",
                     "max-iterations", "init", "regularizer", "png", "soft-handles", "soft-weight"},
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
  request.iterations = a.get_int("iterations", -1);
  if (a.has("iterations") && request.iterations < 0) throw UsageError("--iterations must be >= 0");
  request.tolerance = a.get_double("tolerance", request.tolerance);
  request.max_iterations = a.get_int("max-iterations", request.max_iterations);
  request.init = a.get("init", "asap");
  request.regularizer = a.get("regularizer", "energy-smoothness");
  request.png_path = a.get("png");
  request.soft_handles_path = a.get("soft-handles");
  request.soft_weight = a.get_double("soft-weight", request.soft_weight);
  request.triangulate = a.has("triangulate");
  const DeformOutcome outcome = run_deform(request);
  std::cout << request.energy << " beta=" << request.beta << ": E_P=" << outcome.integral_energy
            << " E_R=" << outcome.variation_energy << " flips=" << outcome.flips << " -> " << request.out_path << "\n";
  return 0;
}

}  // namespace sqe::cli
