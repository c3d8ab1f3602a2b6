#include "deform_command.h"

#include <chrono>
#include <cmath>
#include <optional>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "beta_normalization_option.h"
#include "choices.h"
#include "commands.h"
#include "input_mesh.h"
#include "progress.h"
#ifdef SQE_WITH_REFERENCES
#include "reference_gap.h"
#endif
#include "sqe/apps/beta_search.h"
#include "sqe/apps/deformation_metrics.h"
#include "sqe/apps/planar_deformation.h"
#include "sqe/apps/surface_deformation.h"
#include "sqe/apps/volume_deformation.h"
#include "sqe/errors.h"
#include "sqe/io/file_names.h"
#include "sqe/io/handles_io.h"
#include "sqe/io/mesh_io.h"
#include "sqe/mesh_validation.h"
#include "sqe/parallelism.h"
#include "sqe/render/render.h"

namespace sqe::cli {

void bind_deform_options(RunOptions& o, DeformRequest& r) {
  o.add("mesh", r.mesh_path, "rest mesh (.obj .off .ply .mesh .node); planar, a surface in 3D, or tetrahedra", "MESH", true);
  o.add("handles", r.handles_path, "hard handles, lines 'index x y' (planar) or 'index x y z' (surface, tets)", "FILE");
  o.add("out", r.out_path, "deformed mesh (PLY / VTK also get 'energy' and 'flipped' face fields; tets: VTK cell fields)", "OUT");
  o.add("report", r.report_path, "JSON report, with the resolved configuration as \"config\"", "REPORT.json");
  o.add_flag("report-elements", r.report_elements, "per-element arrays in the report (element_energy, all flipped)");
  o.add("energy", r.energy, energy_help(), "NAME[:key=value,...]");
  o.add_number_or_word("beta", r.beta, r.beta_auto, "auto",
                       "smoothness weight in [0, 1), or auto: the smallest beta without flipped triangles (planar, "
                       "surfaces; see --beta-max, --beta-tolerance)");
  o.add("beta-max", r.beta_max, "--beta auto: the largest beta tried");
  o.add("beta-tolerance", r.beta_tolerance, "--beta auto: bisection stops when the flip-free and the flipping beta are this close");
  o.add("regularizer", r.regularizer, "regularisation (surfaces: energy-smoothness|none)", choices<Regularizer>());
  o.add("solver", r.solver, solver_help(), "NAME[:key=value,...]");
  o.add("threads", r.threads, "oneTBB threads, 0: all cores (results are bit-identical for any count)", {0, kMaxCount});
  o.add_flag("scale-invariant", r.scale_invariant, "scale-invariant smoothing norm (= --beta-normalization scale)");
  o.add("beta-normalization", r.beta_normalization, kBetaNormalizationHelp, choices<BetaNormalization>());
  o.add_flag("triangulate", r.triangulate, "fan-split convex polygons");
  o.add("init", r.init, "arap start: planar " + choices<ArapStart>() + " (asap), surface and tets " +
                            choices<SurfaceStart>() + " (rigid-fit)", "NAME");
  o.add("png", r.png_path, "figure of the result coloured by energy density (surfaces and the boundary of tets: shaded, seen from azimuth 30, elevation 20 degrees)", "OUT.png|OUT.svg");
  o.add("soft-handles", r.soft_handles_path, "surfaces and tets: soft handles, lines 'index x y z'", "FILE");
  o.add("soft-weight", r.soft_weight, "surfaces and tets: weight of each soft handle");
  o.add("iterations", r.iterations, "arap: exactly K local/global steps", {0, kMaxCount});
  o.add("tolerance", r.tolerance, "arap: iterate until the relative change of the energy is below T");
  o.add("max-iterations", r.max_iterations, "arap: at most N steps when iterating to the tolerance", {1, kMaxCount});
  o.add("reference", r.reference,
        "arap (planar, surface): add the Ceres optimum of the same smoothed energy and the relative gap of every "
        "step to it to the report",
        "ceres");
  o.add("local-step", r.local_step, kLocalStepHelp, "independent|coupled");
  o.add("sweeps", r.sweeps, kSweepsHelp, {1, 100});
  o.exclusive("iterations", {"tolerance", "max-iterations"});
}

namespace {

using Clock = std::chrono::steady_clock;

LocalGlobalOptions iteration_options(const DeformRequest& r) {
  check_stopping_rule(r.iterations, r.tolerance, r.max_iterations);
  LocalGlobalOptions iteration;
  iteration.iterations = r.iterations;
  iteration.tolerance = r.tolerance;
  iteration.max_iterations = r.max_iterations;
  iteration.on_iteration = iteration_progress("arap", r.iterations >= 0 ? r.iterations : r.max_iterations);
  apply_local_step(iteration, r.local_step, r.sweeps);
  return iteration;
}

/// The keys of a local/global run's start (`default_start` when not given) and stopping rule
/// that take part: steps, or tolerance and cap. A linear energy refuses them all.
void keep_start_and_iteration_keys(RunOptions& o, DeformRequest& r, bool iterates, const std::string& default_start) {
  if (!iterates) {
    for (const char* key : {"init", "iterations", "tolerance", "max-iterations", "local-step", "sweeps"})
      o.refuse(key, "to --energy " + r.energy + " (a linear solve; only local/global energies iterate)");
    return;
  }
  if (r.init.empty()) r.init = default_start;
  if (r.local_step != "coupled") o.refuse("sweeps", "with --local-step " + r.local_step + " (only the coupled step sweeps)");
  if (r.iterations >= 0) {
    o.omit("tolerance");
    o.omit("max-iterations");
  } else {
    o.omit("iterations");
  }
}

/// --soft-weight takes part only with --soft-handles and must be a finite number > 0.
void check_soft_weight(RunOptions& o, const DeformRequest& r) {
  if (r.soft_handles_path.empty()) o.refuse("soft-weight", "without --soft-handles");
  if (!(std::isfinite(r.soft_weight) && r.soft_weight > 0))
    throw InvalidArgument(fmt::format("--soft-weight must be a finite number > 0, got {}", r.soft_weight));
}

/// The registered energy of --energy for a mesh of `kind` (the kind's default when none is
/// given, which r.energy then records) and its options resolved into `parameters`. Throws
/// InvalidArgument "MESH: why" for a name not registered for the kind or bad options.
EnergyDescription deform_energy(DeformRequest& r, MeshKind kind, EnergyParameters& parameters) {
  if (r.energy.empty()) r.energy = default_energy(kind);
  const EnergyChoice choice = parse_energy_choice(r.energy);
  try {
    EnergyDescription description = find_energy(choice.name, kind);
    parameters = resolve_energy_parameters(description, choice.given);
    return description;
  } catch (const InvalidArgument& e) {
    throw InvalidArgument(r.mesh_path + ": " + e.what());
  }
}

/// The report's first keys, the same for every kind of mesh: command, mesh, `kind` (surface,
/// volume; null for planar) = true, energy, beta (as run), beta_normalization (always, as run),
/// scale_invariant (true for the scale normalisation), regularizer.
void add_request_keys(Json& report, const DeformRequest& r, double beta, const char* kind) {
  report["command"] = "deform";
  report["mesh"] = r.mesh_path;
  if (kind) report[kind] = true;
  report["energy"] = r.energy;
  report["beta"] = beta;
  const BetaNormalization normalization = resolve_beta_normalization(r.beta_normalization, r.scale_invariant);
  report["beta_normalization"] = to_string(normalization);
  report["scale_invariant"] = normalization == BetaNormalization::scale;
  report["regularizer"] = r.regularizer;
}

/// W_n's options of the request: `beta` and the normalisation of --beta-normalization /
/// --scale-invariant.
SmoothingNormOptions norm_options(const DeformRequest& r, double beta) {
  SmoothingNormOptions norm;
  norm.beta = beta;
  norm.normalization = resolve_beta_normalization(r.beta_normalization, r.scale_invariant);
  return norm;
}

/// The hard handles of --handles and the soft ones of --soft-handles (none: 0 x 3), surfaces and tets.
std::pair<HandleSet, HandleSet> read_hard_and_soft_handles(const DeformRequest& r, const Mesh& mesh) {
  HandleSet hard = read_handles(r.handles_path, mesh), soft;
  soft.positions.resize(0, 3);
  if (!r.soft_handles_path.empty()) soft = read_handles(r.soft_handles_path, mesh);
  return {std::move(hard), std::move(soft)};
}

/// --reference: empty or "ceres" (in a build with the Ceres references).
void check_reference(const DeformRequest& r) {
  if (r.reference.empty()) return;
  if (r.reference != "ceres") throw InvalidArgument("unknown reference '" + r.reference + "'; known references: ceres");
#ifndef SQE_WITH_REFERENCES
  throw InvalidArgument("--reference ceres needs a build with Ceres Solver (sqe::references)");
#endif
}

/// Refuses --reference for an energy without a Ceres counterpart.
void refuse_reference(RunOptions& o, const DeformRequest& r, bool has_reference) {
  if (!has_reference) o.refuse("reference", "to --energy " + r.energy + " (it has no residual form for Ceres)");
}

/// --beta-max and --beta-tolerance take part only with --beta auto.
void keep_beta_search_keys(RunOptions& o, const DeformRequest& r) {
  if (r.beta_auto) return;
  o.refuse("beta-max", "without --beta auto");
  o.refuse("beta-tolerance", "without --beta auto");
}

/// Fails fast (before the mesh is read) on a malformed --energy or a name registered for no
/// kind of mesh.
void check_energy_name(const std::string& energy) {
  if (energy.empty()) return;
  const std::string name = parse_energy_choice(energy).name;
  if (!is_energy_name(name))
    throw InvalidArgument("unknown energy '" + name + "'; known energies: " + join_names(energy_names()));
}

/// Deformation of a surface in 3D (ARAP, spokes-and-rims ARAP, Laplacian editing): hard handles
/// from --handles, soft ones from --soft-handles, "index x y z" lines.
DeformOutcome run_surface_deform(DeformRequest& r, RunOptions& o, OutputFiles& outputs, const Mesh& mesh,
                                 const SolverOptions& solver, double read_seconds, Clock::time_point start) {
  SurfaceDeformOptions options;
  const EnergyDescription energy = deform_energy(r, MeshKind::surface, options.energy_parameters);
  options.energy = energy.name;
  const bool iterates = energy.solve == EnergySolve::local_global;
  refuse_reference(o, r, static_cast<bool>(energy.reference));
  const Regularizer regularizer = parse_name<Regularizer>(r.regularizer);
  if (regularizer != Regularizer::energy_smoothness && regularizer != Regularizer::none)
    throw InvalidArgument("Tikhonov baselines are planar only");
  check_soft_weight(o, r);
  keep_start_and_iteration_keys(o, r, iterates, to_string(SurfaceStart::rigid_fit));

  auto t = Clock::now();
  const auto [hard, soft] = read_hard_and_soft_handles(r, mesh);
  const double validate_seconds = seconds_since(t);
  options.norm = norm_options(r, regularizer == Regularizer::none ? 0.0 : r.beta);
  options.solver = solver;
  if (iterates) options.iteration = iteration_options(r);
  options.soft_weight = r.soft_weight;
  if (iterates) options.init = parse_name<SurfaceStart>(r.init);
  std::optional<BetaSearchResult> search;
  SurfaceDeformResult result;
  if (r.beta_auto) {
    if (regularizer != Regularizer::energy_smoothness)
      throw InvalidArgument("--beta auto searches the beta of W_n: it does not apply to --regularizer " + r.regularizer);
    SurfaceBetaSearch found = deform_surface_auto_beta(mesh, hard, soft, options, beta_search_options(r.beta_max, r.beta_tolerance));
    search = std::move(found.search);
    result = std::move(found.result);
    options.norm.beta = search->beta;
  } else {
    result = deform_surface(mesh, hard, soft, options);
  }
  end_terminal_progress();
  log_solve(r.energy + " surface", result);
  const std::vector<Index> flipped = surface_flipped_triangles(mesh, result.result.positions);
  Mesh deformed = mesh;
  deformed.vertices = result.result.positions;
  t = Clock::now();
  name_run(outputs, "deform", o);  // after the solve: the options as run
  write_mesh(outputs, r.out_path, deformed,
             {{"energy", result.result.element_energy}, {"flipped", flipped_field(flipped, mesh.element_count())}});
  if (!r.png_path.empty()) {
    RenderPanel panel;
    panel.title = fmt::format("{} surface, beta = {}", r.energy, options.norm.beta);
    panel.mesh = deformed;
    panel.values = result.result.element_energy.cwiseQuotient(element_measures(mesh));
    panel.handles = hard.vertices;
    panel.flipped = flipped;
    render_panels(outputs, r.png_path, {panel});
  }
  const double write_seconds = seconds_since(t);

  DeformOutcome outcome;
  outcome.integral_energy = result.result.integral_energy;
  outcome.variation_energy = result.result.variation_energy;
  outcome.flips = static_cast<long>(flipped.size());
  outcome.total_seconds = seconds_since(start);
  Json& report = outcome.report;
  add_request_keys(report, r, options.norm.beta, "surface");
  add_solve_keys(report, result, mesh, flipped, r.report_elements);
  report["handles"] = hard.vertices.size();
  report["soft_handles"] = soft.vertices.size();
  report["soft_weight"] = r.soft_weight;
  report["max_handle_residual"] = result.max_handle_residual;
  if (iterates) report["init"] = r.init;
  if (search) report["beta_search"] = beta_search_json(*search, beta_search_options(r.beta_max, r.beta_tolerance));
#ifdef SQE_WITH_REFERENCES
  if (!r.reference.empty())
    report["reference"] = reference_gap(energy, options.energy_parameters, mesh, hard, soft, r.soft_weight, options.norm.beta,
                                        options.norm.normalization, result);
#endif
  report["output"] = r.out_path;
  report["timings"] = timings_json(read_seconds, validate_seconds, result.times, write_seconds, outcome.total_seconds);
  report["config"] = o.config();
  outcome.summary = fmt::format("{} surface beta={}: E_P={:g} E_R={:g} flips={}{}{} -> {}{}", r.energy, options.norm.beta,
                                outcome.integral_energy, outcome.variation_energy, outcome.flips,
                                iteration_note(result, options.iteration, iterates),
                                search ? beta_search_note(*search) : "", r.out_path,
                                result_warning(flipped.size(), mesh.element_count(),
                                               std::isfinite(outcome.integral_energy), result.converged));
  if (!r.report_path.empty()) write_report(outputs, r.report_path, report);
  outputs.commit();
  return outcome;
}

/// Volumetric ARAP / ASAP deformation of a tet mesh: hard handles from --handles, soft ones from
/// --soft-handles, "index x y z" lines; VTK output gets the per-tet quality as cell fields.
DeformOutcome run_volume_deform(DeformRequest& r, RunOptions& o, OutputFiles& outputs, const Mesh& mesh,
                                const SolverOptions& solver, double read_seconds, Clock::time_point start) {
  VolumeDeformOptions options;
  const EnergyDescription energy = deform_energy(r, MeshKind::tet, options.energy_parameters);
  options.energy = energy.name;
  const bool iterates = energy.solve == EnergySolve::local_global;
  const std::string format = lowercase_extension(r.out_path);
  if (format != "vtk" && format != "mesh")
    throw InvalidArgument(r.out_path + ": tet meshes are written as .vtk or .mesh (--out)");
  const Regularizer regularizer = parse_name<Regularizer>(r.regularizer);
  if (regularizer != Regularizer::energy_smoothness && regularizer != Regularizer::none)
    throw InvalidArgument("Tikhonov baselines are planar only");
  o.refuse("triangulate", "to a tet mesh (it splits polygons)");
  o.refuse("reference", "to a tet mesh (the Ceres references are planar and surface ARAP)");
  if (r.beta_auto) throw InvalidArgument("--beta auto is for planar and surface deformation, not tet meshes");
  check_soft_weight(o, r);
  keep_start_and_iteration_keys(o, r, iterates, to_string(SurfaceStart::rigid_fit));

  auto t = Clock::now();
  const auto [hard, soft] = read_hard_and_soft_handles(r, mesh);
  const double validate_seconds = seconds_since(t);
  options.norm = norm_options(r, regularizer == Regularizer::none ? 0.0 : r.beta);
  options.solver = solver;
  if (iterates) options.iteration = iteration_options(r);
  options.soft_weight = r.soft_weight;
  if (iterates) options.init = parse_name<SurfaceStart>(r.init);
  const VolumeDeformResult result = deform_volume(mesh, hard, soft, options);
  end_terminal_progress();
  log_solve(r.energy + " volume", result);
  const VolumeQuality& q = result.quality;
  Mesh deformed = mesh;
  deformed.vertices = result.result.positions;
  t = Clock::now();
  name_run(outputs, "deform", o);  // after the solve: the options as run
  write_mesh(outputs, r.out_path, deformed,
             {{"energy_density", result.result.element_energy.cwiseQuotient(element_measures(mesh))},
              {"isometric", q.isometric_per_element},
              {"conformal", q.conformal_per_element},
              {"volume_ratio", q.volume_ratio},
              {"inverted", flipped_field(q.inverted, mesh.element_count())}});
  if (!r.png_path.empty()) {
    // The boundary surface, shaded, each face coloured by its tet's isometric distortion.
    const RenderPanel panel = element_panel(fmt::format("{} volume, beta = {}", r.energy, options.norm.beta), deformed,
                                            q.isometric_per_element, q.inverted, hard.vertices);
    RenderOptions render;
    render.colorbar_label = "isometric distortion";
    render.low = 1.0;
    render_panels(outputs, r.png_path, {panel}, render);
  }
  const double write_seconds = seconds_since(t);

  DeformOutcome outcome;
  outcome.integral_energy = result.result.integral_energy;
  outcome.variation_energy = result.result.variation_energy;
  outcome.flips = static_cast<long>(q.inverted.size());
  outcome.isometric_max = q.isometric.max;
  outcome.total_seconds = seconds_since(start);
  Json& report = outcome.report;
  add_request_keys(report, r, options.norm.beta, "volume");
  add_solve_keys(report, result, mesh, q.inverted, r.report_elements);  // flips, flipped: the inverted tets
  report.erase("triangles");
  report["tetrahedra"] = mesh.element_count();
  report["inverted"] = q.inverted.size();
  report["distortion"] = Json{{"conformal", summary_json(q.conformal)}, {"isometric", summary_json(q.isometric)}};
  report["volume_ratio"] = summary_json(q.volume);
  report["handles"] = hard.vertices.size();
  report["soft_handles"] = soft.vertices.size();
  report["soft_weight"] = r.soft_weight;
  report["max_handle_residual"] = result.max_handle_residual;
  if (iterates) report["init"] = r.init;
  report["output"] = r.out_path;
  report["timings"] = timings_json(read_seconds, validate_seconds, result.times, write_seconds, outcome.total_seconds);
  report["config"] = o.config();
  const bool finite = std::isfinite(q.isometric.max) && std::isfinite(q.conformal.max);
  outcome.summary = fmt::format("{} volume beta={}: E_P={:g} E_R={:g} inverted={} isometric_max={:g}{} -> {}{}", r.energy,
                                options.norm.beta, outcome.integral_energy, outcome.variation_energy, outcome.flips,
                                q.isometric.max, iteration_note(result, options.iteration, iterates), r.out_path,
                                result_warning(q.inverted.size(), mesh.element_count(), finite, result.converged));
  if (!r.report_path.empty()) write_report(outputs, r.report_path, report);
  outputs.commit();
  return outcome;
}

}  // namespace

DeformOutcome run_deform(DeformRequest& r, RunOptions& o) {
  const auto start = Clock::now();
  r.threads = checked_thread_count(r.threads);
  const ThreadLimit limit(r.threads);
  PlanarDeformOptions options;
  check_energy_name(r.energy);
  check_reference(r);
  options.norm = norm_options(r, r.beta_auto ? 0.0 : r.beta);
  options.regularizer = parse_name<Regularizer>(r.regularizer);
  keep_beta_search_keys(o, r);
  if (r.beta_auto) beta_search_options(r.beta_max, r.beta_tolerance);  // checked before any work
  options.solver = parse_registered_solver_config(r.solver);
  r.solver = solver_config_string(options.solver);  // the report records the resolved form
  check_norm_options(options.norm);
  // Every output is checked (and its temporary created) before any work; they are renamed into
  // place together at the end, or not at all. The run file is not an input here: it is read
  // whole first, and `--config report.json` rewriting its own report is how a run is repeated.
  OutputFiles outputs;
  claim_outputs(outputs,
                {{r.mesh_path, "mesh"}, {r.handles_path, "--handles"}, {r.soft_handles_path, "--soft-handles"}},
                r.out_path, r.png_path, r.report_path);

  auto t = Clock::now();
  ReadResult read = read_input_mesh(r.mesh_path, r.triangulate);
  const double read_seconds = seconds_since(t);

  t = Clock::now();
  validate_mesh(read.mesh, r.mesh_path);
  if (read.mesh.is_tetrahedral())
    return run_volume_deform(r, o, outputs, read.mesh, options.solver, read_seconds, start);
  Mesh mesh;
  try {
    mesh = to_planar(read.mesh);
  } catch (const MeshError&) {
    return run_surface_deform(r, o, outputs, read.mesh, options.solver, read_seconds, start);
  }
  const EnergyDescription energy = deform_energy(r, MeshKind::planar, options.energy_parameters);
  options.energy = energy.name;
  o.refuse("soft-handles", "to a planar mesh (soft handles are for surfaces)");
  o.refuse("soft-weight", "to a planar mesh (soft handles are for surfaces)");
  const bool arap = energy.solve == EnergySolve::local_global;
  const bool tikhonov = options.regularizer != Regularizer::energy_smoothness && options.regularizer != Regularizer::none;
  refuse_reference(o, r, energy.reference && !tikhonov);
  keep_start_and_iteration_keys(o, r, arap, to_string(ArapStart::asap));
  if (arap) {
    options.init = parse_name<ArapStart>(r.init);
    options.iteration = iteration_options(r);
  }
  const HandleSet handles = read_handles(r.handles_path, mesh);
  const double validate_seconds = seconds_since(t);

  std::optional<BetaSearchResult> search;
  PlanarDeformResult result;
  if (r.beta_auto) {
    PlanarBetaSearch found = deform_planar_auto_beta(mesh, handles, options, beta_search_options(r.beta_max, r.beta_tolerance));
    search = std::move(found.search);
    result = std::move(found.result);
  } else {
    result = deform_planar(mesh, handles, options);
  }
  const double beta = search ? search->beta : r.beta;  // as run
  end_terminal_progress();
  log_solve(r.energy, result);

  Mesh deformed = mesh;
  deformed.vertices = result.result.positions;
  t = Clock::now();
  name_run(outputs, "deform", o);  // after the solve: the options as run
  write_mesh(outputs, r.out_path, deformed,
             {{"energy", result.result.element_energy}, {"flipped", flipped_field(result.flipped, mesh.element_count())}});
  const double write_seconds = seconds_since(t);

  if (!r.png_path.empty()) {
    RenderPanel panel;
    panel.title = fmt::format("{}, beta = {}", r.energy, beta);
    panel.mesh = deformed;
    panel.values = result.result.element_energy.cwiseQuotient(element_measures(mesh));
    panel.handles = handles.vertices;
    panel.flipped = result.flipped;
    render_panels(outputs, r.png_path, {panel});
  }

  DeformOutcome outcome;
  outcome.integral_energy = result.result.integral_energy;
  outcome.variation_energy = result.result.variation_energy;
  outcome.flips = static_cast<long>(result.flipped.size());
  outcome.isometric_max = result.distortion.isometric.max;
  outcome.total_seconds = seconds_since(start);
  Json timings = timings_json(read_seconds, validate_seconds, result.times, write_seconds, outcome.total_seconds);
  timings["smoothing_norm"] = result.smoothing_norm_seconds;
  Json& report = outcome.report;
  add_request_keys(report, r, beta, nullptr);
  report["E_T"] = result.result.extra_energy;
  add_solve_keys(report, result, mesh, result.flipped, r.report_elements);
  report["distortion"] = Json{{"conformal", summary_json(result.distortion.conformal)},
                              {"isometric", summary_json(result.distortion.isometric)}};
  report["handles"] = handles.vertices.size();
  report["max_handle_residual"] = result.max_handle_residual;
  report["output"] = r.out_path;
  report["timings"] = timings;
  if (arap) report["init"] = r.init;
  if (search) report["beta_search"] = beta_search_json(*search, beta_search_options(r.beta_max, r.beta_tolerance));
#ifdef SQE_WITH_REFERENCES
  if (!r.reference.empty())
    report["reference"] = reference_gap(energy, options.energy_parameters, mesh, handles, HandleSet{}, 1.0,
                                        options.regularizer == Regularizer::none ? 0.0 : beta, options.norm.normalization,
                                        result);
#endif
  report["config"] = o.config();
  const bool finite = std::isfinite(result.distortion.conformal.max) && std::isfinite(result.distortion.isometric.max) &&
                      std::isfinite(result.distortion.conformal.mean) && std::isfinite(result.distortion.isometric.mean);
  outcome.summary = fmt::format("{} beta={}: E_P={:g} E_R={:g} flips={}{}{} -> {}{}", r.energy, beta,
                                outcome.integral_energy, outcome.variation_energy, outcome.flips,
                                iteration_note(result, options.iteration, arap),
                                search ? beta_search_note(*search) : "", r.out_path,
                                result_warning(result.flipped.size(), mesh.element_count(), finite, result.converged));
  if (!r.report_path.empty()) write_report(outputs, r.report_path, report);
  outputs.commit();
  return outcome;
}

namespace {

class DeformCommand : public Command {
 public:
  explicit DeformCommand(CLI::App& program)
      : app_(program.add_subcommand("deform", "deform a planar mesh or a surface with handles")), options_(app_) {
    bind_deform_options(options_, request_);
    app_->allow_extras();  // left-overs are refused by RunOptions::resolve in the program's words
  }
  int run() override {
    options_.resolve();
    if (request_.mesh_path.empty()) throw UsageError("deform needs exactly one MESH argument");
    options_.require("handles");
    options_.require("out");
    const DeformOutcome outcome = run_deform(request_, options_);
    fmt::print("{}\n", outcome.summary);
    return 0;
  }
  const CLI::App& app() const override { return *app_; }

 private:
  CLI::App* app_;
  DeformRequest request_;
  RunOptions options_;
};

}  // namespace

std::unique_ptr<Command> add_deform_command(CLI::App& program) { return std::make_unique<DeformCommand>(program); }

}  // namespace sqe::cli
