// `sqe parametrize MESH --method lscm|arap --beta B [--pins FILE] --out OUT.obj ...`: a UV map of
// a disk-topology surface; OBJ output carries the 3D positions and the UVs as vt.
#include <chrono>
#include <iostream>

#include "arguments.h"
#include "commands.h"
#include "deform_command.h"
#include "sqe/io/atomic_file.h"
#include "sqe/apps/parametrization.h"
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

int parametrize_command(const std::vector<std::string>& args) {
  const auto start = Clock::now();
  const Arguments a(args,
                    {"method", "beta", "pins", "out", "report", "iterations", "tolerance", "max-iterations", "solver",
                     "png", "threads", "init"},
                    {"scale-invariant", "triangulate"});
  if (a.positionals().size() != 1) throw UsageError("parametrize needs exactly one MESH argument");
  const std::string path = a.positionals()[0], out = a.required("out");
  const ThreadLimit limit(a.get_int("threads", 0));
  ParametrizeOptions options;
  options.method = a.get("method", "lscm");
  options.init = a.get("init", "lscm");
  options.beta = a.get_double("beta", 0.0);
  options.scale_invariant = a.has("scale-invariant");
  options.solver = parse_solver_config(a.get("solver", "auto"));
  options.iteration.iterations = a.get_int("iterations", -1);
  options.iteration.tolerance = a.get_double("tolerance", 1e-8);
  options.iteration.max_iterations = a.get_int("max-iterations", 1000);
  check_beta(options.beta);
  make_linear_solver(options.solver);
  if (options.method != "lscm" && options.method != "arap")
    throw InvalidArgument("unknown method '" + options.method + "'; known methods: lscm, arap");

  auto t = Clock::now();
  ReadOptions read_options;
  read_options.triangulate_polygons = a.has("triangulate");
  ReadResult read = read_mesh(path, read_options);
  for (const auto& note : read.notes) std::cerr << path << ": note: " << note << "\n";
  const double read_seconds = seconds_since(t);
  t = Clock::now();
  validate_mesh(read.mesh, path);
  Mesh mesh = read.mesh;
  if (mesh.is_tetrahedral()) throw MeshError(path + ": parametrisation needs a triangle mesh, got tetrahedra");
  if (mesh.dimension() == 2) {  // a planar mesh is a surface in z = 0
    mesh.vertices.conservativeResize(Eigen::NoChange, 3);
    mesh.vertices.col(2).setZero();
  }
  check_disk_topology(mesh, path);
  HandleSet pins;
  if (a.has("pins")) pins = read_handles(a.get("pins"), mesh.vertex_count(), 2);
  const double validate_seconds = seconds_since(t);

  const ParametrizeResult result = parametrize(mesh, a.has("pins") ? &pins : nullptr, options);

  Mesh textured = mesh;
  textured.uv = result.uv;
  t = Clock::now();
  write_mesh(out, textured, {{"energy", result.result.element_energy}, {"conformal", result.distortion.conformal_per_element}});
  const double write_seconds = seconds_since(t);
  if (a.has("png")) {
    RenderPanel panel;
    panel.title = options.method + ", beta = " + format_number(options.beta);
    panel.mesh = mesh;
    panel.mesh.vertices = result.uv;
    panel.values = result.distortion.conformal_per_element;
    panel.handles = result.pins.vertices;
    panel.flipped = result.flipped;
    RenderOptions render;
    render.colorbar_label = "conformal distortion";
    render.low = 1.0;
    render_panels(a.get("png"), {panel}, render);
  }
  JsonObject distortion;
  distortion.add("conformal", summary_json(result.distortion.conformal))
      .add("area", summary_json(result.distortion.area))
      .add("isometric", summary_json(result.distortion.isometric));
  const JsonObject timings = timings_json(read_seconds, validate_seconds, result.times, write_seconds, seconds_since(start));
  JsonObject report;
  report.add("command", "parametrize")
      .add("mesh", path)
      .add("method", options.method)
      .add("beta", options.beta)
      .add("scale_invariant", options.scale_invariant);
  add_solve_keys(report, result, mesh, result.flipped);
  report.add("distortion", distortion)
      .add_array("pins", result.pins.vertices)
      .add("output", out)
      .add("timings", timings);
  if (a.has("report")) write_file_atomically(a.get("report"), [&](std::ostream& o) { o << report.str() << "\n"; });
  std::cout << options.method << " beta=" << options.beta << ": flips=" << result.flipped.size()
            << " conformal mean=" << result.distortion.conformal.mean << " max=" << result.distortion.conformal.max
            << " -> " << out << "\n";
  return 0;
}

}  // namespace sqe::cli
