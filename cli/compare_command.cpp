// `sqe compare MESH --handles FILE --methods asap:beta=0,arap:beta=0.2,ceres-arap,ceres-injective`
// (planar deformation) or `sqe compare DISK --parametrize [--pins FILE] --methods lscm,arap,...`:
// every method on the same input, one table row each (the paper's Fig. 6 comparison): the
// method's own E_P / E_R, the nonlinear ARAP energy they approximate, flips, distortion, the
// distance to the Ceres optimum and the time.
#include <chrono>
#include <filesystem>
#include <map>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "command_run.h"
#include "input_mesh.h"
#include "iteration_options.h"
#include "method_spec.h"
#include "progress.h"
#include "usage_error.h"
#include <Eigen/Geometry>

#include "sqe/apps/deformation_metrics.h"
#include "sqe/apps/parametrization.h"
#include "sqe/apps/planar_deformation.h"
#include "sqe/backends.h"
#include "sqe/energies/arap_parametrization.h"
#include "sqe/energies/planar_arap.h"
#include "sqe/energy_minimizer.h"
#include "sqe/errors.h"
#include "sqe/io/file_names.h"
#include "sqe/io/handles_io.h"
#include "sqe/mesh_validation.h"
#include "sqe/parallelism.h"
#include "sqe/references/ceres_minimizer.h"
#include "sqe/references/injective_deformation.h"
#include "sqe/references/planar_arap_reference.h"
#include "sqe/references/surface_arap_reference.h"
#include "figure_options.h"
#include "sqe/render/render.h"

namespace sqe::cli {
namespace {

/// The result file of a method in --out-dir: its spec without ':' and '=' ("arap_beta0.2.obj").
std::string result_file_name(const MethodSpec& spec) { return file_name_part(spec.text) + ".obj"; }

using Clock = std::chrono::steady_clock;

struct CompareRequest {
  std::string mesh_path, handles_path, pins_path, out_dir, report_path;
  bool parametrize = false;
  std::string methods;  // empty: the default list of the mode
  std::string solver = "auto";
  int threads = 0;
  int ceres_threads = 1;
  int ceres_iterations = 200;
  std::string ceres_linear_solver = "SPARSE_NORMAL_CHOLESKY";
  bool triangulate = false;
  FigureRequest figure = FigureRequest::seen_from("30,20");  // DIR/compare.png: size, font, clipping, camera
  // The subcommand and its line of --help (DeclaredCommand).
  static constexpr const char* command = "compare";
  static constexpr const char* summary = "run several methods on one deformation or parametrisation, tabulated";
};

/// One method's result and its measures.
struct Row {
  MethodSpec spec;
  Eigen::MatrixXd positions;  // |V| x 2
  double own_integral = NAN, own_variation = NAN;  // the method's E_P, E_R (NaN: not a W_n energy)
  double arap_energy = 0;                           // ||F - R(F)||^2_{A}: the nonlinear reference energy
  Eigen::VectorXd arap_per_element;                 // its share per element (|T|): the figure's colour
  double symmetric_dirichlet = 0;                   // E_SD (inf when a triangle is flipped)
  std::vector<Index> flipped;
  PlanarDistortion distortion;
  double distance = NAN;  // max |u - u_ceres| / bbox diagonal
  double seconds = 0;
  int iterations = 0;
  bool converged = true;
  // Parametrisations: the UV quality (distortion above holds its conformal / isometric parts).
};

/// A method's local/global iteration: its own step count, if it has one, and progress with the
/// --time-limit.
void set_method_iteration(LocalGlobalOptions& iteration, const MethodSpec& spec) {
  if (spec.iterations > 0) iteration.iterations = spec.iterations;
  set_progress(iteration, spec.text);
}

CeresOptions ceres_options(const MethodSpec& spec, const CompareRequest& r) {
  CeresOptions options;
  options.threads = r.ceres_threads;
  options.max_iterations = spec.iterations > 0 ? spec.iterations : r.ceres_iterations;
  options.linear_solver = r.ceres_linear_solver;
  return options;
}

/// A pipeline's solve as the row's result (its positions: the deformed shape or the UVs).
void take_summary(Row& row, const SolveSummary& solved) {
  row.positions = solved.result.positions;
  row.own_integral = solved.result.integral_energy;
  row.own_variation = solved.result.variation_energy;
  row.iterations = solved.iterations;
  row.converged = solved.converged;
}

/// A Ceres optimum as the row's result, with its E_P / E_R in the W_n it was minimised in.
void take_reference(Row& row, const ReferenceResult& result, const Energy& energy, const SmoothingNorm& norm) {
  row.positions = result.positions;
  row.iterations = result.iterations;
  row.converged = result.converged;
  const MinimizerResult own = evaluate_energy(energy, norm, row.positions, row.positions);
  row.own_integral = own.integral_energy;
  row.own_variation = own.variation_energy;
}

/// The ARAP energy (beta 0: the energy itself, not its smoothed norm) of the row's result, total
/// and per element, evaluated once for the table and the figure.
void measure_arap(Row& row, const Energy& arap, const Mesh& mesh) {
  const MinimizerResult energy = evaluate_energy(arap, SmoothingNorm(mesh), row.positions, row.positions);
  row.arap_energy = energy.integral_energy;
  row.arap_per_element = energy.element_energy;
}

/// The measures of a row every method gets: its time since `start`, its ARAP energy
/// (measure_arap) and its symmetric Dirichlet energy.
void measure_row(Row& row, Clock::time_point start, const Energy& arap, const Mesh& mesh) {
  row.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  measure_arap(row, arap, mesh);
  row.symmetric_dirichlet = symmetric_dirichlet_energy(mesh, row.positions);
}

SmoothingNorm norm_with(const Mesh& mesh, double beta) {
  SmoothingNormOptions options;
  options.beta = beta;
  return SmoothingNorm(mesh, options);
}

Row run_deformation(const MethodSpec& spec, const Mesh& mesh, const HandleSet& handles, const CompareRequest& r,
                    const SolverOptions& solver) {
  Row row;
  row.spec = spec;
  const auto start = Clock::now();
  if (spec.name == "ceres-injective") {
    InjectiveOptions options;
    if (spec.iterations > 0) options.final_iterations = spec.iterations;
    const InjectiveResult result = injective_planar_deformation(mesh, handles, options);
    row.positions = result.positions;
    row.iterations = result.iterations;
    row.converged = result.converged;
  } else if (spec.name == "ceres-arap") {
    // Started from ASAP of the same beta and handles, as local/global ARAP is.
    PlanarDeformOptions asap;
    asap.norm.beta = spec.beta;
    asap.solver = solver;
    const PlanarDeformResult start_pose = deform_planar(mesh, handles, asap);
    const SmoothingNorm norm = norm_with(mesh, spec.beta);
    take_reference(row,
                   minimize_with_ceres(PlanarArapResidual(mesh), norm, VertexConstraints::hard(handles.vertices),
                                       handles.positions, Eigen::MatrixXd(), start_pose.result.positions,
                                       ceres_options(spec, r)),
                   PlanarArapEnergy(mesh), norm);
  } else {
    PlanarDeformOptions options;
    options.energy = spec.name;
    options.energy_parameters = spec.parameters;
    options.norm.beta = spec.beta;
    options.solver = solver;
    set_method_iteration(options.iteration, spec);
    take_summary(row, deform_planar(mesh, handles, options));
  }
  measure_row(row, start, PlanarArapEnergy(mesh), mesh);
  row.flipped = flipped_triangles(mesh, row.positions);
  row.distortion = planar_distortion(mesh, row.positions);
  return row;
}

Row run_parametrization(const MethodSpec& spec, const Mesh& disk, const HandleSet* pins, const CompareRequest& r,
                        const SolverOptions& solver) {
  Row row;
  row.spec = spec;
  const auto start = Clock::now();
  ParametrizeOptions options;
  options.norm.beta = spec.beta;
  options.solver = solver;
  if (spec.name == "ceres-injective") {
    if (pins) spdlog::info("note: ceres-injective parametrises without pins (its energy fixes no rigid motion to pin)");
    InjectiveOptions injective;
    if (spec.iterations > 0) injective.final_iterations = spec.iterations;
    const InjectiveResult result = injective_parametrization(disk, injective);
    row.positions = result.positions;
    row.iterations = result.iterations;
    row.converged = result.converged;
  } else if (spec.name == "ceres-arap") {
    // The start and pins of ARAP parametrisation: LSCM of the same beta, its pins (with the
    // default pins, ARAP keeps the first only: ARAP fixes the scale itself).
    options.method = ParametrizeMethod::arap;
    options.iteration.iterations = 0;
    const ParametrizeResult start_map = parametrize(disk, pins, options);
    const SmoothingNorm norm = norm_with(disk, spec.beta);
    take_reference(row,
                   minimize_with_ceres(ArapParametrizationResidual(disk), norm,
                                       VertexConstraints::hard(start_map.pins.vertices), start_map.pins.positions,
                                       Eigen::MatrixXd(), start_map.uv, ceres_options(spec, r)),
                   ArapParametrizationEnergy(disk), norm);
  } else {
    options.method = parse_name<ParametrizeMethod>(spec.name);
    set_method_iteration(options.iteration, spec);
    take_summary(row, parametrize(disk, pins, options));
  }
  measure_row(row, start, ArapParametrizationEnergy(disk), disk);
  row.flipped = uv_flipped_triangles(disk, row.positions);
  const UvDistortion uv = uv_distortion(disk, row.positions);
  row.distortion.conformal = uv.conformal;
  row.distortion.isometric = uv.isometric;
  return row;
}

/// max |a - b| over vertices after the rigid motion (no scaling, no mirror) that best maps a onto
/// b: UV maps are defined up to one.   a, b: |V| x 2
double rigidly_aligned_distance(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  const Eigen::Matrix3d T = Eigen::umeyama(a.transpose(), b.transpose(), /*with_scaling=*/false);
  const Eigen::MatrixXd moved = (a * T.topLeftCorner<2, 2>().transpose()).rowwise() + T.topRightCorner<2, 1>().transpose();
  return (moved - b).cwiseAbs().maxCoeff();
}

/// The Ceres optimum a row is measured against: ceres-arap of the same beta, else the first one.
const Row* reference_for(const Row& row, const std::vector<Row>& rows) {
  const Row* first = nullptr;
  for (const Row& other : rows) {
    if (other.spec.name != "ceres-arap") continue;
    if (other.spec.beta == row.spec.beta) return &other;
    if (!first) first = &other;
  }
  return first;
}

std::string cell(double x) { return std::isnan(x) ? "-" : fmt::format("{:.4g}", x); }

Json number_or_null(double x) { return std::isfinite(x) ? Json(x) : Json(nullptr); }

void bind_compare_options(RunOptions& o, CompareRequest& r) {
  std::string names;
  for (const auto& n : compare_method_names()) names += (names.empty() ? "" : "|") + n;
  o.add("mesh", r.mesh_path, "rest mesh (planar; with --parametrize a disk surface)", "MESH", true);
  o.add("handles", r.handles_path, "hard handles, lines 'index x y'", "FILE");
  o.add_flag("parametrize", r.parametrize, "compare parametrisations of a disk (methods lscm, arap, slim, ceres-*)");
  o.add("pins", r.pins_path, "--parametrize: pins 'index u v' (default: lscm's two, arap's first)", "FILE");
  o.add("methods", r.methods,
        "comma-separated methods NAME[:beta=B][:iterations=K][:key=value], NAME one of " + names +
            " (default: asap,asap:beta=0.4,arap,arap:beta=0.2,ceres-arap,ceres-injective; with --parametrize "
            "lscm,lscm:beta=0.2,arap,arap:beta=0.2,ceres-arap,ceres-injective)",
        "LIST");
  o.add("out-dir", r.out_dir, "write DIR/<method>.obj, DIR/compare.json and DIR/compare.png", "DIR");
  o.add_report(r.report_path, "the table as JSON", "R.json");
  o.add("solver", r.solver, "linear backend of the sqe methods", "NAME[:key=value,...]");
  o.add("threads", r.threads, "threads of the sqe methods (0: all cores)", {0, kMaxCount});
  o.add("ceres-threads", r.ceres_threads, "Ceres threads (results are deterministic for a fixed count)", {1, kMaxCount});
  o.add("ceres-iterations", r.ceres_iterations, "Ceres trust-region iteration cap (ceres-arap)", {1, kMaxCount});
  o.add("ceres-linear-solver", r.ceres_linear_solver, "Ceres linear solver (ceres-arap)", "SPARSE_NORMAL_CHOLESKY|...");
  o.add_flag("triangulate", r.triangulate, "fan-triangulate convex polygons");
  bind_figure_options(o, r.figure, "--out-dir");
}

void run_compare(CompareRequest& r, RunOptions& o) {
  if (r.mesh_path.empty()) throw UsageError("compare needs exactly one MESH argument");
  CommandRun run("compare", o);
  run.limit_threads(r.threads);
  if (r.methods.empty())
    r.methods = r.parametrize ? "lscm,lscm:beta=0.2,arap,arap:beta=0.2,ceres-arap,ceres-injective"
                              : "asap,asap:beta=0.4,arap,arap:beta=0.2,ceres-arap,ceres-injective";
  const std::vector<MethodSpec> specs = parse_method_specs(r.methods);
  for (const MethodSpec& spec : specs) {
    const bool deformation_only = is_planar_energy_method(spec.name) && spec.name != "arap";
    if (r.parametrize && deformation_only)
      throw InvalidArgument("method '" + spec.text + "' is a deformation; with --parametrize the methods are lscm, arap, "
                            "slim, ceres-arap, ceres-injective");
    if (!r.parametrize && (spec.name == "lscm" || spec.name == "slim"))
      throw InvalidArgument("method '" + spec.text + "' is a parametrisation: give --parametrize");
  }
  if (r.parametrize) {
    o.refuse("handles", "with --parametrize (pins: --pins)");
  } else {
    o.refuse("pins", "without --parametrize (deformations take --handles)");
    o.require("handles");
  }
  const SolverOptions solver = run.solver(r.solver);
  if (r.ceres_threads < 1) throw InvalidArgument(fmt::format("--ceres-threads must be >= 1, got {}", r.ceres_threads));
  if (r.ceres_iterations < 1)
    throw InvalidArgument(fmt::format("--ceres-iterations must be >= 1, got {}", r.ceres_iterations));
  CeresOptions ceres_check;
  ceres_check.linear_solver = r.ceres_linear_solver;
  if (const std::string error = ceres_check.validate(); !error.empty()) throw InvalidArgument("--ceres-linear-solver: " + error);

  // Every output is claimed before any work and written together at the end.
  OutputFiles& outputs = run.outputs();
  outputs.add_input(r.mesh_path, "mesh");
  outputs.add_input(r.handles_path, "--handles");
  outputs.add_input(r.pins_path, "--pins");
  run.name();
  auto file_of = [&](const std::string& name) { return (std::filesystem::path(r.out_dir) / name).string(); };
  if (!r.out_dir.empty()) {
    outputs.add_folder(r.out_dir, "--out-dir");
    std::map<std::string, std::string> method_of_file;  // two specs may not share a file
    for (const MethodSpec& spec : specs) {
      const std::string name = result_file_name(spec);
      const auto [it, inserted] = method_of_file.emplace(name, spec.text);
      if (!inserted)
        throw UsageError("--methods: '" + it->second + "' and '" + spec.text + "' would both write " + name);
      outputs.add_output(file_of(name), "--out-dir result");
    }
    outputs.add_output(file_of("compare.json"), "--out-dir table");
    outputs.add_output(file_of("compare.png"), "--out-dir figure");
    check_figure_size(file_of("compare.png"), static_cast<long long>(specs.size()), render_options(r.figure));
    if (r.parametrize) o.refuse("rest-outline", "with --parametrize (the panels are UV layouts)");
  } else {
    refuse_figure_options(o, "without --out-dir (no figure is drawn)");
  }
  if (!r.report_path.empty()) outputs.add_output(r.report_path, "--report");

  Mesh mesh = run.read_mesh(r.mesh_path, r.triangulate);
  if (mesh.is_tetrahedral()) throw MeshError(r.mesh_path + ": compare needs a triangle mesh");
  HandleSet handles;
  if (r.parametrize) {
    mesh = disk_surface(std::move(mesh), r.mesh_path);
    if (!r.pins_path.empty()) handles = read_handles(r.pins_path, mesh, 2);
  } else {
    mesh = to_planar(mesh);
    handles = read_handles(r.handles_path, mesh);
  }

  std::vector<Row> rows;
  for (const MethodSpec& spec : specs) {
    check_time_limit("compare before " + spec.text);  // the Ceres references have no callback
    spdlog::info("compare: {}", spec.text);
    rows.push_back(r.parametrize ? run_parametrization(spec, mesh, r.pins_path.empty() ? nullptr : &handles, r, solver)
                                 : run_deformation(spec, mesh, handles, r, solver));
  }
  const double diagonal = bounding_box_diagonal(mesh.vertices);
  for (Row& row : rows)
    if (const Row* reference = reference_for(row, rows))
      row.distance = (r.parametrize ? rigidly_aligned_distance(row.positions, reference->positions)
                                    : (row.positions - reference->positions).cwiseAbs().maxCoeff()) /
                     diagonal;

  fmt::print("{:<28} {:>11} {:>11} {:>11} {:>6} {:>10} {:>10} {:>10} {:>10} {:>10} {:>8}\n", "method", "E_P", "E_R",
             "E_arap", "flips", "iso max", "iso mean", "conf max", "conf mean", "to ceres", "seconds");
  Json table = Json::array();
  for (const Row& row : rows) {
    fmt::print("{:<28} {:>11} {:>11} {:>11} {:>6} {:>10} {:>10} {:>10} {:>10} {:>10} {:>8.3f}\n", row.spec.text,
               cell(row.own_integral), cell(row.own_variation), cell(row.arap_energy), row.flipped.size(),
               cell(row.distortion.isometric.max), cell(row.distortion.isometric.mean), cell(row.distortion.conformal.max),
               cell(row.distortion.conformal.mean), cell(row.distance), row.seconds);
    table.push_back(Json{{"method", row.spec.text},
                         {"name", row.spec.name},
                         {"beta", row.spec.beta},
                         {"E_P", number_or_null(row.own_integral)},
                         {"E_R", number_or_null(row.own_variation)},
                         {"E_arap", row.arap_energy},
                         {"E_symmetric_dirichlet", number_or_null(row.symmetric_dirichlet)},
                         {"flips", row.flipped.size()},
                         {"isometric", summary_json(row.distortion.isometric)},
                         {"conformal", summary_json(row.distortion.conformal)},
                         {"distance_to_ceres", number_or_null(row.distance)},
                         {"iterations", row.iterations},
                         {"converged", row.converged},
                         {"seconds", row.seconds},
                         {"file", r.out_dir.empty() ? Json() : Json(result_file_name(row.spec))}});
  }
  Json report{{"command", "compare"}, {"mesh", r.mesh_path}, {"parametrize", r.parametrize},
              {r.parametrize ? "pins" : "handles", r.parametrize ? r.pins_path : r.handles_path}, {"methods", table},
              {"total_seconds", run.elapsed()}, {"config", run.config()}};
  if (!r.out_dir.empty()) {
    std::vector<RenderPanel> panels;
    const Eigen::VectorXd area = element_measures(mesh);
    for (const Row& row : rows) {
      Mesh result = mesh;
      if (r.parametrize) result.uv = row.positions;  // the surface with its UVs as vt
      else result.vertices = row.positions;
      write_mesh(outputs, file_of(result_file_name(row.spec)), result);
      RenderPanel panel;
      panel.title = row.spec.text;
      panel.mesh.vertices = row.positions;  // the deformed shape or the UV layout
      panel.mesh.elements = mesh.elements;
      panel.values = row.arap_per_element.cwiseQuotient(area);
      panel.flipped = row.flipped;
      if (!r.parametrize || !r.pins_path.empty()) panel.handles = handles.vertices;
      if (r.figure.rest_outline) panel.rest_outline = mesh.vertices;
      panels.push_back(std::move(panel));
    }
    RenderOptions render = render_options(r.figure);
    render.colorbar_label = "arap density";
    render.same_scale = !r.parametrize;  // UV layouts have no common scale
    render_panels(outputs, file_of("compare.png"), panels, render);
    write_report(outputs, file_of("compare.json"), report);
  }
  run.commit(r.report_path, report);
}

}  // namespace

std::unique_ptr<Command> add_compare_command(CLI::App& program) { return declared_command(program, bind_compare_options, run_compare); }

}  // namespace sqe::cli
