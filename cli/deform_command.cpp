#include "deform_command.h"

#include <cmath>
#include <optional>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "beta_normalization_option.h"
#include "choices.h"
#include "command_run.h"
#include "iteration_options.h"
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
  o.add("mesh", r.mesh_path, "rest mesh (.obj .off .ply .mesh .node/.ele .msh): planar, a surface in 3D, or tetrahedra (.mesh .node/.ele .msh)", "MESH", true);
  o.add("handles", r.handles_path, "hard handles, lines 'index x y' (planar) or 'index x y z' (surface, tets)", "FILE");
  o.add("out", r.out_path, "deformed mesh (PLY / VTK also get 'energy' and 'flipped' face fields; tets: VTK cell fields)", "OUT");
  o.add_report(r.report_path);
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
  bind_mesh_quality_options(o, r.quality);
  o.add("init", r.init, "arap start: planar " + choices<ArapStart>() + " (asap), surface and tets " +
                            choices<SurfaceStart>() + " (rigid-fit)", "NAME");
  o.add("png", r.png_path,
        "figure of the result coloured by energy density (tets: isometric distortion; surfaces and the boundary of "
        "tets: shaded, seen from --view); handle regions tinted and outlined",
        "OUT.png|OUT.svg");
  bind_figure_options(o, r.figure, "--png");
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

/// The iteration of a local/global deformation, its stopping rule checked first.
LocalGlobalOptions iteration_options(const DeformRequest& r) {
  check_stopping_rule(r.iterations, r.tolerance, r.max_iterations);
  return local_global_options("arap", r.iterations, r.tolerance, r.max_iterations, r.local_step, r.sweeps);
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
  keep_stopping_keys(o, r.iterations, r.local_step);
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

/// deform_energy for a mesh of `kind`, its name and options set in the pipeline's `options`.
template <typename Options>
EnergyDescription set_energy(DeformRequest& r, MeshKind kind, Options& options) {
  EnergyDescription energy = deform_energy(r, kind, options.energy_parameters);
  options.energy = energy.name;
  return energy;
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

/// The beta search of --beta auto, checked (InvalidArgument).
BetaSearchOptions search_options(const DeformRequest& r) { return beta_search_options(r.beta_max, r.beta_tolerance); }

/// The report's "beta_search" of a run that searched its beta.
void add_search_key(Json& report, const std::optional<BetaSearchResult>& search, const DeformRequest& r) {
  if (search) report["beta_search"] = beta_search_json(*search, search_options(r));
}

/// Fails fast (before the mesh is read) on a malformed --energy or a name registered for no
/// kind of mesh.
void check_energy_name(const std::string& energy) {
  if (energy.empty()) return;
  const std::string name = parse_energy_choice(energy).name;
  if (!is_energy_name(name))
    throw InvalidArgument("unknown energy '" + name + "'; known energies: " + join_names(energy_names()));
}

/// The regularisation of a surface or tet run: energy-smoothness or none (Tikhonov is planar).
Regularizer soft_handle_regularizer(const DeformRequest& r) {
  const Regularizer regularizer = parse_name<Regularizer>(r.regularizer);
  if (regularizer != Regularizer::energy_smoothness && regularizer != Regularizer::none)
    throw InvalidArgument("Tikhonov baselines are planar only");
  return regularizer;
}

/// The hard handles of --handles and the soft ones of --soft-handles (none: 0 x 3) of a surface or
/// tet run, read against `mesh` (the end of its validation), and the options the two kinds share:
/// W_n (beta 0 under --regularizer none), the solver, the local/global iteration and start, the
/// soft weight. --soft-weight and the start and stopping keys are checked first.
template <typename Options>
std::pair<HandleSet, HandleSet> soft_handle_run(CommandRun& run, RunOptions& o, DeformRequest& r, const Mesh& mesh,
                                                Regularizer regularizer, const SolverOptions& solver, bool iterates,
                                                Options& options) {
  check_soft_weight(o, r);
  keep_start_and_iteration_keys(o, r, iterates, to_string(SurfaceStart::rigid_fit));
  HandleSet hard = read_handles(r.handles_path, mesh), soft;
  soft.positions.resize(0, 3);
  if (!r.soft_handles_path.empty()) soft = read_handles(r.soft_handles_path, mesh);
  run.validated();
  options.norm = CommandRun::norm_options(regularizer == Regularizer::none ? 0.0 : r.beta, r.beta_normalization,
                                          r.scale_invariant);
  options.norm.part = run.mesh_part(mesh);
  if (options.norm.part && r.beta_auto) throw InvalidArgument("--beta auto is not supported on several processes");
  options.solver = solver;
  if (iterates) options.iteration = iteration_options(r);
  options.soft_weight = r.soft_weight;
  if (iterates) options.init = parse_name<SurfaceStart>(r.init);
  return {std::move(hard), std::move(soft)};
}

/// The report's handle keys of a surface or tet run: handles, soft_handles, soft_weight,
/// max_handle_residual, and init when it iterates.
void add_soft_handle_keys(Json& report, const DeformRequest& r, const HandleSet& hard, const HandleSet& soft,
                          double max_handle_residual, bool iterates) {
  report["handles"] = hard.vertices.size();
  report["soft_handles"] = soft.vertices.size();
  report["soft_weight"] = r.soft_weight;
  report["max_handle_residual"] = max_handle_residual;
  if (iterates) report["init"] = r.init;
}

/// `mesh` with its vertices at `positions`.
Mesh moved_to(const Mesh& mesh, const Eigen::MatrixXd& positions) {
  Mesh moved = mesh;
  moved.vertices = positions;
  return moved;
}

/// The figure's panel of a planar or surface result: `deformed` coloured by the energy density of
/// `solved` on the rest `mesh`, handles marked, flips outlined.
RenderPanel energy_panel(const std::string& title, const Mesh& deformed, const Mesh& mesh, const SolveSummary& solved,
                         const std::vector<Index>& handles, const std::vector<Index>& flipped) {
  RenderPanel panel;
  panel.title = title;
  panel.mesh = deformed;
  panel.values = solved.result.element_energy.cwiseQuotient(element_measures(mesh));
  panel.handles = handles;
  panel.flipped = flipped;
  return panel;
}

/// The outcome's numbers every kind of mesh shares.
DeformOutcome deform_outcome(const SolveSummary& solved, size_t flips, const CommandRun& run) {
  DeformOutcome outcome;
  outcome.integral_energy = solved.result.integral_energy;
  outcome.variation_energy = solved.result.variation_energy;
  outcome.flips = static_cast<long>(flips);
  outcome.total_seconds = run.elapsed();
  return outcome;
}

// The solves: what the library computes for each kind of mesh, nothing of the run around it.

Solved<PlanarDeformResult> solve_planar(const Mesh& mesh, const HandleSet& handles, const PlanarDeformOptions& options,
                                        const DeformRequest& r) {
  if (r.beta_auto) return searched(deform_planar_auto_beta(mesh, handles, options, search_options(r)));
  return {deform_planar(mesh, handles, options), std::nullopt};
}

Solved<SurfaceDeformResult> solve_surface(const Mesh& mesh, const HandleSet& hard, const HandleSet& soft,
                                          const SurfaceDeformOptions& options, const DeformRequest& r) {
  if (r.beta_auto) return searched(deform_surface_auto_beta(mesh, hard, soft, options, search_options(r)));
  return {deform_surface(mesh, hard, soft, options), std::nullopt};
}

VolumeDeformResult solve_volume(const Mesh& mesh, const HandleSet& hard, const HandleSet& soft,
                                const VolumeDeformOptions& options) {
  return deform_volume(mesh, hard, soft, options);
}

/// Deformation of a surface in 3D (ARAP, spokes-and-rims ARAP, Laplacian editing): hard handles
/// from --handles, soft ones from --soft-handles, "index x y z" lines.
DeformOutcome run_surface_deform(CommandRun& run, DeformRequest& r, RunOptions& o, const Mesh& mesh,
                                 const SolverOptions& solver) {
  SurfaceDeformOptions options;
  const EnergyDescription energy = set_energy(r, MeshKind::surface, options);
  const bool iterates = energy.solve == EnergySolve::local_global;
  o.refuse("rest-outline", "to a surface (the outline is for planar figures)");
  refuse_reference(o, r, static_cast<bool>(energy.reference));
  const Regularizer regularizer = soft_handle_regularizer(r);
  const auto [hard, soft] = soft_handle_run(run, o, r, mesh, regularizer, solver, iterates, options);
  if (r.beta_auto && regularizer != Regularizer::energy_smoothness)
    throw InvalidArgument("--beta auto searches the beta of W_n: it does not apply to --regularizer " + r.regularizer);

  const Solved<SurfaceDeformResult> solved = solve_surface(mesh, hard, soft, options, r);
  const SurfaceDeformResult& result = solved.result;
  if (solved.search) options.norm.beta = solved.search->beta;
  log_solve(r.energy + " surface", result);
  const std::vector<Index> flipped = surface_flipped_triangles(mesh, result.result.positions);
  const Mesh deformed = moved_to(mesh, result.result.positions);
  run.begin_writing();  // after the solve: the options as run
  write_mesh(run.outputs(), r.out_path, deformed,
             {{"energy", result.result.element_energy}, {"flipped", flipped_field(flipped, mesh.element_count())}});
  if (!r.png_path.empty())
    render_panels(run.outputs(), r.png_path,
                  {energy_panel(fmt::format("{} surface, beta = {}", r.energy, options.norm.beta), deformed, mesh, result,
                                hard.vertices, flipped)},
                  render_options(r.figure));
  run.end_writing();

  DeformOutcome outcome = deform_outcome(result, flipped.size(), run);
  Json& report = outcome.report;
  add_request_keys(report, r, options.norm.beta, "surface");
  add_solve_keys(report, result, mesh, flipped, r.report_elements);
  add_soft_handle_keys(report, r, hard, soft, result.max_handle_residual, iterates);
  add_search_key(report, solved.search, r);
  const PlanarDistortion distortion = surface_distortion(mesh, result.result.positions);
  report["distortion"] = Json{{"conformal", summary_json(distortion.conformal)}, {"isometric", summary_json(distortion.isometric)}};
#ifdef SQE_WITH_REFERENCES
  if (!r.reference.empty())
    report["reference"] = reference_gap(energy, options.energy_parameters, mesh, hard, soft, r.soft_weight, options.norm.beta,
                                        options.norm.normalization, result);
#endif
  report["output"] = r.out_path;
  report["timings"] = run.timings(result.times);
  report["config"] = run.config();
  outcome.summary = fmt::format("{} surface beta={}: E_P={:g} E_R={:g} flips={}{}{} -> {}{}", r.energy, options.norm.beta,
                                outcome.integral_energy, outcome.variation_energy, outcome.flips,
                                iteration_note(result, options.iteration, iterates),
                                solved.search ? beta_search_note(*solved.search) : "", r.out_path,
                                result_warning(flipped.size(), mesh.element_count(),
                                               std::isfinite(outcome.integral_energy), result.converged));
  run.commit(r.report_path, report);
  return outcome;
}

/// Volumetric ARAP / ASAP deformation of a tet mesh: hard handles from --handles, soft ones from
/// --soft-handles, "index x y z" lines; VTK output gets the per-tet quality as cell fields.
DeformOutcome run_volume_deform(CommandRun& run, DeformRequest& r, RunOptions& o, const Mesh& mesh,
                                const SolverOptions& solver) {
  VolumeDeformOptions options;
  const EnergyDescription energy = set_energy(r, MeshKind::tet, options);
  const bool iterates = energy.solve == EnergySolve::local_global;
  const std::string format = lowercase_extension(r.out_path);
  // OBJ, OFF, PLY and STL hold the boundary surface (PLY: the fields per boundary face), as write_mesh writes tets.
  if (format != "vtk" && format != "vtu" && format != "mesh" && format != "obj" && format != "off" && format != "ply" &&
      format != "stl")
    throw InvalidArgument(r.out_path + ": tet meshes are written as .vtk, .vtu or .mesh, or their boundary as .obj, .off, "
                          ".ply or .stl (--out)");
  const Regularizer regularizer = soft_handle_regularizer(r);
  o.refuse("triangulate", "to a tet mesh (it splits polygons)");
  o.refuse("reference", "to a tet mesh (the Ceres references are planar and surface ARAP)");
  if (r.beta_auto) throw InvalidArgument("--beta auto is for planar and surface deformation, not tet meshes");
  o.refuse("rest-outline", "to a tet mesh (the outline is for planar figures)");
  const auto [hard, soft] = soft_handle_run(run, o, r, mesh, regularizer, solver, iterates, options);

  const VolumeDeformResult result = solve_volume(mesh, hard, soft, options);
  log_solve(r.energy + " volume", result);
  const VolumeQuality& q = result.quality;
  const Mesh deformed = moved_to(mesh, result.result.positions);
  run.begin_writing();  // after the solve: the options as run
  write_mesh(run.outputs(), r.out_path, deformed,
             {{"energy_density", result.result.element_energy.cwiseQuotient(element_measures(mesh))},
              {"isometric", q.isometric_per_element},
              {"conformal", q.conformal_per_element},
              {"volume_ratio", q.volume_ratio},
              {"inverted", flipped_field(q.inverted, mesh.element_count())}});
  if (!r.png_path.empty()) {
    // The boundary surface, shaded, each face coloured by its tet's isometric distortion.
    const RenderPanel panel = element_panel(fmt::format("{} volume, beta = {}", r.energy, options.norm.beta), deformed,
                                            q.isometric_per_element, q.inverted, hard.vertices);
    RenderOptions render = render_options(r.figure);
    render.colorbar_label = "isometric distortion";
    render.low = 1.0;
    render_panels(run.outputs(), r.png_path, {panel}, render);
  }
  run.end_writing();

  DeformOutcome outcome = deform_outcome(result, q.inverted.size(), run);
  outcome.isometric_max = q.isometric.max;
  Json& report = outcome.report;
  add_request_keys(report, r, options.norm.beta, "volume");
  add_solve_keys(report, result, mesh, q.inverted, r.report_elements);  // flips, flipped: the inverted tets
  report.erase("triangles");
  report["tetrahedra"] = mesh.element_count();
  report["inverted"] = q.inverted.size();
  report["distortion"] = Json{{"conformal", summary_json(q.conformal)}, {"isometric", summary_json(q.isometric)}};
  report["volume_ratio"] = summary_json(q.volume);
  add_soft_handle_keys(report, r, hard, soft, result.max_handle_residual, iterates);
  report["output"] = r.out_path;
  report["timings"] = run.timings(result.times);
  report["config"] = run.config();
  const bool finite = std::isfinite(q.isometric.max) && std::isfinite(q.conformal.max);
  outcome.summary = fmt::format("{} volume beta={}: E_P={:g} E_R={:g} inverted={} isometric_max={:g}{} -> {}{}", r.energy,
                                options.norm.beta, outcome.integral_energy, outcome.variation_energy, outcome.flips,
                                q.isometric.max, iteration_note(result, options.iteration, iterates), r.out_path,
                                result_warning(q.inverted.size(), mesh.element_count(), finite, result.converged));
  run.commit(r.report_path, report);
  return outcome;
}

/// Deformation of a planar mesh: hard handles from --handles, "index x y" lines; `options` holds
/// what run_deform resolved before the mesh was read (W_n, regularizer, solver).
DeformOutcome run_planar_deform(CommandRun& run, DeformRequest& r, RunOptions& o, const Mesh& mesh,
                                PlanarDeformOptions& options) {
  const EnergyDescription energy = set_energy(r, MeshKind::planar, options);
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
  run.validated();
  options.norm.part = run.mesh_part(mesh);
  if (options.norm.part && r.beta_auto) throw InvalidArgument("--beta auto is not supported on several processes");

  const Solved<PlanarDeformResult> solved = solve_planar(mesh, handles, options, r);
  const PlanarDeformResult& result = solved.result;
  const double beta = solved.search ? solved.search->beta : r.beta;  // as run
  log_solve(r.energy, result);

  const Mesh deformed = moved_to(mesh, result.result.positions);
  run.begin_writing();  // after the solve: the options as run
  write_mesh(run.outputs(), r.out_path, deformed,
             {{"energy", result.result.element_energy}, {"flipped", flipped_field(result.flipped, mesh.element_count())}});
  run.end_writing();
  if (!r.png_path.empty()) {
    RenderPanel panel = energy_panel(fmt::format("{}, beta = {}", r.energy, beta), deformed, mesh, result,
                                     handles.vertices, result.flipped);
    if (r.figure.rest_outline) panel.rest_outline = mesh.vertices;
    render_panels(run.outputs(), r.png_path, {panel}, render_options(r.figure));
  }

  DeformOutcome outcome = deform_outcome(result, result.flipped.size(), run);
  outcome.isometric_max = result.distortion.isometric.max;
  Json& report = outcome.report;
  add_request_keys(report, r, beta, nullptr);
  report["E_T"] = result.result.extra_energy;
  add_solve_keys(report, result, mesh, result.flipped, r.report_elements);
  report["distortion"] = Json{{"conformal", summary_json(result.distortion.conformal)},
                              {"isometric", summary_json(result.distortion.isometric)}};
  report["handles"] = handles.vertices.size();
  report["max_handle_residual"] = result.max_handle_residual;
  report["output"] = r.out_path;
  report["timings"] = run.timings(result.times);
  report["timings"]["smoothing_norm"] = result.smoothing_norm_seconds;
  if (arap) report["init"] = r.init;
  add_search_key(report, solved.search, r);
#ifdef SQE_WITH_REFERENCES
  if (!r.reference.empty())
    report["reference"] = reference_gap(energy, options.energy_parameters, mesh, handles, HandleSet{}, 1.0,
                                        options.regularizer == Regularizer::none ? 0.0 : beta, options.norm.normalization,
                                        result);
#endif
  report["config"] = run.config();
  const bool finite = std::isfinite(result.distortion.conformal.max) && std::isfinite(result.distortion.isometric.max) &&
                      std::isfinite(result.distortion.conformal.mean) && std::isfinite(result.distortion.isometric.mean);
  outcome.summary = fmt::format("{} beta={}: E_P={:g} E_R={:g} flips={}{}{} -> {}{}", r.energy, beta,
                                outcome.integral_energy, outcome.variation_energy, outcome.flips,
                                iteration_note(result, options.iteration, arap),
                                solved.search ? beta_search_note(*solved.search) : "", r.out_path,
                                result_warning(result.flipped.size(), mesh.element_count(), finite, result.converged));
  run.commit(r.report_path, report);
  return outcome;
}

}  // namespace

DeformOutcome run_deform(DeformRequest& r, RunOptions& o) {
  CommandRun run("deform", o);
  run.limit_threads(r.threads);
  check_energy_name(r.energy);
  check_reference(r);
  PlanarDeformOptions options;
  options.norm = CommandRun::norm_options(r.beta_auto ? 0.0 : r.beta, r.beta_normalization, r.scale_invariant);
  options.regularizer = parse_name<Regularizer>(r.regularizer);
  keep_beta_search_keys(o, r);
  if (r.beta_auto) search_options(r);  // checked before any work
  options.solver = run.solver(r.solver);  // the report records the resolved form
  check_norm_options(options.norm);
  // Every output is checked (and its temporary created) before any work; they are renamed into
  // place together at the end, or not at all. The run file is not an input here: it is read
  // whole first, and `--config report.json` rewriting its own report is how a run is repeated.
  if (r.png_path.empty()) refuse_figure_options(o, "without --png");
  else check_figure_size(r.png_path, 1, render_options(r.figure));  // before any work
  run.claim({{r.mesh_path, "mesh"}, {r.handles_path, "--handles"}, {r.soft_handles_path, "--soft-handles"}},
            r.out_path, r.png_path, r.report_path);

  const Mesh read = run.read_mesh(r.mesh_path, r.triangulate, validation_options(r.quality));
  if (read.is_tetrahedral()) {
    sliver_rule(read, r.mesh_path, r.quality);  // as sqe check: refused unless --allow-slivers
    return run_volume_deform(run, r, o, read, options.solver);
  }
  o.refuse("allow-slivers", "to triangle meshes (slivers are tetrahedra)");
  const Mesh mesh = planar_if_flat(read);
  if (!mesh.is_planar()) return run_surface_deform(run, r, o, read, options.solver);
  return run_planar_deform(run, r, o, mesh, options);
}

namespace {

/// `sqe deform`: the run file's or command line's request, run.
void deform(DeformRequest& r, RunOptions& o) {
  if (r.mesh_path.empty()) throw UsageError("deform needs exactly one MESH argument");
  o.require("handles");
  o.require("out");
  const std::string summary = run_deform(r, o).summary;
  if (prints_summary()) fmt::print("{}\n", summary);
}

}  // namespace

std::unique_ptr<Command> add_deform_command(CLI::App& program) { return declared_command(program, bind_deform_options, deform); }

}  // namespace sqe::cli
