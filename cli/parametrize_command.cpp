// `sqe parametrize MESH --method lscm|arap|slim --beta B [--pins FILE] --out OUT.obj ...`: a UV map of
// a disk-topology surface; OBJ output carries the 3D positions and the UVs as vt.
#include <cmath>
#include <optional>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "beta_normalization_option.h"
#include "choices.h"
#include "command_run.h"
#include "input_mesh.h"
#include "iteration_options.h"
#include "sqe/apps/beta_search.h"
#include "sqe/apps/parametrization.h"
#include "sqe/errors.h"
#include "sqe/io/handles_io.h"
#include "sqe/io/file_names.h"
#include "sqe/io/mesh_io.h"
#include "sqe/mesh_validation.h"
#include "sqe/parallelism.h"
#include "sqe/render/render.h"

namespace sqe::cli {
namespace {

struct ParametrizeRequest {
  std::string mesh_path, out_path, report_path, pins_path, png_path;
  bool report_elements = false;
  std::string method = "lscm";
  std::string init = "lscm";
  std::string tutte = "uniform";
  double beta = 0.0;
  bool beta_auto = false;  // --beta auto
  double beta_max = 0.9;
  double beta_tolerance = 0.01;
  bool scale_invariant = false;  // alias of beta_normalization = "scale"
  std::string beta_normalization;  // empty: paper (scale with scale_invariant)
  bool triangulate = false;
  std::string solver = "auto";
  int threads = 0;
  int iterations = -1;
  double tolerance = 1e-8;
  int max_iterations = 1000;
  std::string local_step = "coupled";  // the paper's step rises on disks for beta > 0 (docs/local-global.md)
  int sweeps = 1;
  // The subcommand and its line of --help (DeclaredCommand).
  static constexpr const char* command = "parametrize";
  static constexpr const char* summary = "UV map of a disk-topology surface (LSCM, ARAP or SLIM)";
};

void bind_parametrize_options(RunOptions& o, ParametrizeRequest& r) {
  o.add("mesh", r.mesh_path, "disk-topology triangle mesh (a planar mesh is a surface in z = 0)", "MESH", true);
  o.add("out", r.out_path, "textured mesh: OBJ (vt), PLY / VTK (also 'energy' and 'conformal' face fields)", "OUT");
  o.add_report(r.report_path);
  o.add_flag("report-elements", r.report_elements, "per-element arrays in the report (element_energy, all flipped)");
  o.add("method", r.method, "parametrisation method", choices<ParametrizeMethod>());
  o.add("init", r.init, "arap: start", choices<ParametrizeStart>());
  o.add("tutte", r.tutte, "slim: edge weights of the Tutte start", choices<TutteWeights>());
  o.add_number_or_word("beta", r.beta, r.beta_auto, "auto",
                       "smoothness weight in [0, 1), or auto: the smallest beta without flipped triangles (see "
                       "--beta-max, --beta-tolerance)");
  o.add("beta-max", r.beta_max, "--beta auto: the largest beta tried");
  o.add("beta-tolerance", r.beta_tolerance,
        "--beta auto: bisection stops when the flip-free and the flipping beta are this close");
  o.add("pins", r.pins_path, "pinned vertices, lines 'index u v' (default: two far boundary vertices)", "FILE");
  o.add_flag("scale-invariant", r.scale_invariant, "scale-invariant smoothing norm (= --beta-normalization scale)");
  o.add("beta-normalization", r.beta_normalization, kBetaNormalizationHelp, choices<BetaNormalization>());
  o.add_flag("triangulate", r.triangulate, "fan-split convex polygons");
  o.add("solver", r.solver, solver_help(), "NAME[:key=value,...]");
  o.add("threads", r.threads, "oneTBB threads, 0: all cores", {0, kMaxCount});
  o.add("png", r.png_path, "figure of the UV layout coloured by conformal distortion", "OUT.png|OUT.svg");
  o.add("iterations", r.iterations, "arap, slim: exactly K local/global steps", {0, kMaxCount});
  o.add("tolerance", r.tolerance, "arap, slim: iterate until the relative change of the energy is below T");
  o.add("max-iterations", r.max_iterations, "arap, slim: at most N steps when iterating to the tolerance", {1, kMaxCount});
  o.add("local-step", r.local_step, std::string("arap: ") + kLocalStepHelp, "independent|coupled");
  o.add("sweeps", r.sweeps, kSweepsHelp, {1, 100});
  o.exclusive("iterations", {"tolerance", "max-iterations"});
}

/// The solve: what the library computes, nothing of the run around it.
Solved<ParametrizeResult> solve_parametrization(const Mesh& mesh, const HandleSet* pins, const ParametrizeOptions& options,
                                                const ParametrizeRequest& r) {
  if (r.beta_auto) return searched(parametrize_auto_beta(mesh, pins, options, beta_search_options(r.beta_max, r.beta_tolerance)));
  return {parametrize(mesh, pins, options), std::nullopt};
}

void parametrize_mesh(ParametrizeRequest& r, RunOptions& o) {
  if (r.mesh_path.empty()) throw UsageError("parametrize needs exactly one MESH argument");
  o.require("out");
  CommandRun run("parametrize", o);
  run.limit_threads(r.threads);
  ParametrizeOptions options;
  options.method = parse_name<ParametrizeMethod>(r.method);
  options.norm = CommandRun::norm_options(r.beta, r.beta_normalization, r.scale_invariant);
  options.solver = run.solver(r.solver);
  options.iteration = local_global_options(r.method, r.iterations, r.tolerance, r.max_iterations, r.local_step, r.sweeps);
  const bool arap = options.method == ParametrizeMethod::arap;
  const bool slim = options.method == ParametrizeMethod::slim;
  const bool iterative = arap || slim;
  if (arap) {
    options.init = parse_name<ParametrizeStart>(r.init);
    o.refuse("tutte", "to --method arap (its start is --init)");
  } else if (slim) {
    options.tutte = parse_name<TutteWeights>(r.tutte);
    o.refuse("init", "to --method slim (it starts from a Tutte map: --tutte)");
  }
  if (iterative) {
    if (!arap) o.refuse("local-step", "to --method slim (its local step is its own)");
    keep_stopping_keys(o, r.iterations, r.local_step);
  } else {
    for (const char* key : {"init", "tutte", "iterations", "tolerance", "max-iterations", "local-step", "sweeps"})
      o.refuse(key, "to --method lscm (a linear solve; only arap and slim iterate)");
  }
  check_norm_options(options.norm);
  if (r.beta_auto) {
    if (slim) throw InvalidArgument("--beta auto does not apply to --method slim: it never flips (beta only smooths its proxy)");
    beta_search_options(r.beta_max, r.beta_tolerance);  // checked before any work
  } else {
    o.refuse("beta-max", "without --beta auto");
    o.refuse("beta-tolerance", "without --beta auto");
  }
  if (iterative) check_stopping_rule(r.iterations, r.tolerance, r.max_iterations);
  // Every output is checked (and its temporary created) before any work; they are renamed
  // into place together at the end, or not at all (the run file may be rewritten: it is read
  // whole first, and `--config report.json` repeating a run rewrites its report).
  run.claim({{r.mesh_path, "mesh"}, {r.pins_path, "--pins"}}, r.out_path, r.png_path, r.report_path);
  // The texture coordinates are the result: a format without them would write the input back.
  const std::string out_format = lowercase_extension(r.out_path);
  if (out_format == "off" || out_format == "mesh" || out_format == "stl")
    throw InvalidArgument(r.out_path + " (--out): ." + out_format +
                          " cannot store texture coordinates, the result of parametrize (write .obj, .ply, .vtk or .vtu)");

  Mesh mesh = run.read_mesh(r.mesh_path, r.triangulate);
  if (mesh.is_tetrahedral()) throw MeshError(r.mesh_path + ": parametrisation needs a triangle mesh, got tetrahedra");
  mesh = disk_surface(std::move(mesh), r.mesh_path);
  HandleSet pins;
  if (!r.pins_path.empty()) pins = read_handles(r.pins_path, mesh, 2);
  run.validated();
  options.norm.part = run.mesh_part(mesh);
  if (options.norm.part && (slim || r.beta_auto))
    throw InvalidArgument(std::string(slim ? "--method slim" : "--beta auto") + " is not supported on several processes");

  const Solved<ParametrizeResult> solved = solve_parametrization(mesh, r.pins_path.empty() ? nullptr : &pins, options, r);
  const ParametrizeResult& result = solved.result;
  const double beta = solved.search ? solved.search->beta : r.beta;  // as run
  log_solve(r.method, result);

  Mesh textured = mesh;
  textured.uv = result.uv;
  run.begin_writing();  // after the solve: the options as run
  write_mesh(run.outputs(), r.out_path, textured,
             {{"energy", result.result.element_energy},
              {"conformal", result.distortion.conformal_per_element},
              {"flipped", flipped_field(result.flipped, mesh.element_count())}},
             UnstorableUv::refuse);
  run.end_writing();
  if (!r.png_path.empty()) {
    RenderPanel panel;
    panel.title = fmt::format("{}, beta = {}", r.method, beta);
    panel.mesh = mesh;
    panel.mesh.vertices = result.uv;
    panel.values = result.distortion.conformal_per_element;
    panel.handles = result.pins.vertices;
    panel.flipped = result.flipped;
    RenderOptions render;
    render.colorbar_label = "conformal distortion";
    render.low = 1.0;
    render_panels(run.outputs(), r.png_path, {panel}, render);
  }
  Json report;
  report["command"] = "parametrize";
  report["mesh"] = r.mesh_path;
  report["method"] = r.method;
  report["beta"] = beta;
  report["beta_normalization"] = to_string(options.norm.normalization);
  report["scale_invariant"] = options.norm.normalization == BetaNormalization::scale;
  add_solve_keys(report, result, mesh, result.flipped, r.report_elements);
  report["distortion"] = Json{{"conformal", summary_json(result.distortion.conformal)},
                              {"area", summary_json(result.distortion.area)},
                              {"isometric", summary_json(result.distortion.isometric)}};
  report["pins"] = result.pins.vertices;
  report["output"] = r.out_path;
  report["timings"] = run.timings(result.times);
  if (arap) report["init"] = r.init;
  if (slim) {
    report["tutte"] = r.tutte;
    report["stop_reason"] = result.stop_reason;
  }
  if (solved.search) report["beta_search"] = beta_search_json(*solved.search, beta_search_options(r.beta_max, r.beta_tolerance));
  report["config"] = run.config();
  run.commit(r.report_path, report);
  const auto& d = result.distortion;
  const bool finite = std::isfinite(d.conformal.mean) && std::isfinite(d.conformal.max) && std::isfinite(d.area.mean) &&
                      std::isfinite(d.area.max) && std::isfinite(d.isometric.mean) && std::isfinite(d.isometric.max);
  if (prints_summary()) {
    fmt::print("{} beta={}: flips={} conformal mean={:g} max={:g}{}{} -> {}{}\n", r.method, beta, result.flipped.size(),
               result.distortion.conformal.mean, result.distortion.conformal.max,
               iteration_note(result, options.iteration, iterative),
               solved.search ? beta_search_note(*solved.search) : "", r.out_path,
               result_warning(result.flipped.size(), mesh.element_count(), finite, result.converged));
  }
}

}  // namespace

std::unique_ptr<Command> add_parametrize_command(CLI::App& program) { return declared_command(program, bind_parametrize_options, parametrize_mesh); }

}  // namespace sqe::cli
