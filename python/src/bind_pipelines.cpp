// deform / parametrize: the program's `sqe deform` and `sqe parametrize` on arrays, with the same
// checks, defaults and pipelines, so the same input gives the same doubles.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <optional>
#include <variant>

#include "array_checks.h"
#include "array_like.h"
#include "arrays_out.h"
#include "bindings.h"
#include "call_options.h"
#include "mesh_arrays.h"
#include "report_dict.h"
#include "sqe/apps/parametrization.h"
#include "sqe/apps/planar_deformation.h"
#include "sqe/apps/surface_deformation.h"
#include "sqe/apps/volume_deformation.h"
#include "sqe/energy_registry.h"
#include "sqe/errors.h"
#include "sqe/mesh_validation.h"
#include "sqe/parallelism.h"

namespace sqe::python {

namespace {

/// What deform() was asked, checked, shared by its planar, surface and tet branches.
struct DeformCall {
  std::string energy;  // as given (empty: the kind's default)
  BetaChoice beta;
  std::optional<BetaSearchOptions> search;
  SmoothingNormOptions norm;
  Regularizer regularizer = Regularizer::energy_smoothness;
  SolverOptions solver;
  LocalGlobalOptions iteration;
  bool iterations_given = false;
  std::string init;
  py::object handles, targets, soft_handles, soft_targets;
  double soft_weight = 1e3;
};

/// The report keys every kind shares after solve_report: energy, beta (the chosen one under
/// "auto"), beta_normalization, scale_invariant, regularizer, beta_search.
void add_request_keys(py::dict& report, const DeformCall& call, const EnergyDescription& description, double beta,
                      const std::optional<BetaSearchResult>& searched) {
  report["energy"] = call.energy.empty() ? description.name : call.energy;
  report["beta"] = beta;
  report["beta_normalization"] = to_string(effective_normalization(call.norm.scale_invariant, call.norm.normalization));
  report["scale_invariant"] = report["beta_normalization"].cast<std::string>() == "scale";
  report["regularizer"] = to_string(call.regularizer);
  if (searched) report["beta_search"] = beta_search_dict(*searched, *call.search);
}

/// The soft handles of a surface or tet call (none: 0 x 3) and the checks both kinds share.
HandleSet soft_handle_set(const DeformCall& call, const Mesh& mesh) {
  if (call.regularizer != Regularizer::energy_smoothness && call.regularizer != Regularizer::none)
    throw InvalidArgument("Tikhonov baselines are planar only");
  if (!(std::isfinite(call.soft_weight) && call.soft_weight > 0))
    throw InvalidArgument("soft_weight must be a finite number > 0, got " + std::to_string(call.soft_weight));
  if (call.soft_handles.is_none() != call.soft_targets.is_none())
    throw InvalidArgument("soft_handles and soft_targets go together: give both or neither");
  HandleSet soft;
  soft.positions.resize(0, 3);
  if (!call.soft_handles.is_none())
    soft = handle_set(call.soft_handles, call.soft_targets, "soft_handles", "soft_targets", mesh.vertex_count(), 3);
  return soft;
}

template <typename Options>
void fill_soft_handle_options(Options& options, const DeformCall& call, const EnergyDescription& description) {
  options.energy = description.name;
  options.norm = call.norm;
  if (call.regularizer == Regularizer::none) options.norm.beta = 0.0;
  options.solver = call.solver;
  options.iteration = call.iteration;
  options.soft_weight = call.soft_weight;
  options.init = parse_name<SurfaceStart>(call.init.empty() ? to_string(SurfaceStart::rigid_fit) : call.init);
}

py::tuple deform_surface_arrays(const Mesh& mesh, const DeformCall& call) {
  SurfaceDeformOptions options;
  const EnergyDescription description = chosen_energy(call.energy, MeshKind::surface, options.energy_parameters);
  const bool iterates = description.solve == EnergySolve::local_global;
  const HandleSet hard = handle_set(call.handles, call.targets, "handles", "targets", mesh.vertex_count(), 3);
  const HandleSet soft = soft_handle_set(call, mesh);
  fill_soft_handle_options(options, call, description);
  SurfaceDeformResult result;
  std::optional<BetaSearchResult> searched;
  {
    py::gil_scoped_release unlocked;
    if (call.search) {
      SurfaceBetaSearch found = deform_surface_auto_beta(mesh, hard, soft, options, *call.search);
      result = std::move(found.result);
      searched = std::move(found.search);
    } else {
      result = deform_surface(mesh, hard, soft, options);
    }
  }
  const std::vector<Index> flipped = surface_flipped_triangles(mesh, result.result.positions);
  py::dict report = solve_report(result, mesh, flipped);
  report["surface"] = true;
  add_request_keys(report, call, description, searched ? searched->beta : options.norm.beta, searched);
  report["handles"] = hard.vertices.size();
  report["soft_handles"] = soft.vertices.size();
  report["soft_weight"] = call.soft_weight;
  report["max_handle_residual"] = result.max_handle_residual;
  if (iterates) report["init"] = to_string(options.init);
  return py::make_tuple(real_array_out(result.result.positions), report);
}

py::tuple deform_volume_arrays(const Mesh& mesh, const DeformCall& call) {
  if (call.search) throw InvalidArgument("beta=\"auto\" is for planar and surface deformation, not tet meshes");
  VolumeDeformOptions options;
  const EnergyDescription description = chosen_energy(call.energy, MeshKind::tet, options.energy_parameters);
  const bool iterates = description.solve == EnergySolve::local_global;
  const HandleSet hard = handle_set(call.handles, call.targets, "handles", "targets", mesh.vertex_count(), 3);
  const HandleSet soft = soft_handle_set(call, mesh);
  fill_soft_handle_options(options, call, description);
  VolumeDeformResult result;
  {
    py::gil_scoped_release unlocked;
    result = deform_volume(mesh, hard, soft, options);
  }
  const VolumeQuality& q = result.quality;
  py::dict report = solve_report(result, mesh, q.inverted);  // flips, flipped: the inverted tets
  report.attr("pop")("triangles");
  report["tetrahedra"] = mesh.element_count();
  report["volume"] = true;
  add_request_keys(report, call, description, options.norm.beta, std::nullopt);
  report["inverted"] = q.inverted.size();
  py::dict distortion;
  distortion["conformal"] = summary_dict(q.conformal);
  distortion["isometric"] = summary_dict(q.isometric);
  report["distortion"] = distortion;
  report["volume_ratio"] = summary_dict(q.volume);
  report["element_isometric"] = real_vector_out(q.isometric_per_element);
  report["element_volume_ratio"] = real_vector_out(q.volume_ratio);
  report["handles"] = hard.vertices.size();
  report["soft_handles"] = soft.vertices.size();
  report["soft_weight"] = call.soft_weight;
  report["max_handle_residual"] = result.max_handle_residual;
  if (iterates) report["init"] = to_string(options.init);
  return py::make_tuple(real_array_out(result.result.positions), report);
}

py::tuple deform_planar_arrays(const Mesh& mesh, const DeformCall& call) {
  if (!call.soft_handles.is_none()) throw InvalidArgument("soft handles are for surfaces and tets; the mesh is planar");
  PlanarDeformOptions options;
  options.norm = call.norm;
  options.regularizer = call.regularizer;
  options.solver = call.solver;
  const EnergyDescription description = chosen_energy(call.energy, MeshKind::planar, options.energy_parameters);
  options.energy = description.name;
  const bool arap = description.solve == EnergySolve::local_global;
  if (arap) {
    options.init = parse_name<ArapStart>(call.init.empty() ? to_string(ArapStart::asap) : call.init);
    options.iteration = call.iteration;
  } else if (!call.init.empty() || call.iterations_given) {
    throw InvalidArgument("init and iterations apply to local/global energies such as energy=\"arap\" (energy \"" +
                          options.energy + "\" is a linear solve)");
  }
  if (call.search && options.regularizer != Regularizer::energy_smoothness)
    throw InvalidArgument("beta=\"auto\" searches the energy-smoothness beta; regularizer=\"" +
                          to_string(options.regularizer) + "\" has none");
  const HandleSet hs = handle_set(call.handles, call.targets, "handles", "targets", mesh.vertex_count(), 2);
  PlanarDeformResult result;
  std::optional<BetaSearchResult> searched;
  {
    py::gil_scoped_release unlocked;
    if (call.search) {
      PlanarBetaSearch found = deform_planar_auto_beta(mesh, hs, options, *call.search);
      result = std::move(found.result);
      searched = std::move(found.search);
    } else {
      result = deform_planar(mesh, hs, options);
    }
  }
  py::dict report = solve_report(result, mesh, result.flipped);
  report["surface"] = false;
  add_request_keys(report, call, description, searched ? searched->beta : options.norm.beta, searched);
  report["E_T"] = result.result.extra_energy;
  py::dict distortion;
  distortion["conformal"] = summary_dict(result.distortion.conformal);
  distortion["isometric"] = summary_dict(result.distortion.isometric);
  report["distortion"] = distortion;
  report["handles"] = hs.vertices.size();
  report["max_handle_residual"] = result.max_handle_residual;
  if (arap) report["init"] = to_string(options.init);
  return py::make_tuple(real_array_out(result.result.positions), report);
}

py::tuple deform_arrays(const ArrayLike& V, const ArrayLike& F, const ArrayLike& handles, const ArrayLike& targets,
                        const std::string& energy, const std::variant<double, std::string>& beta,
                        const std::string& solver_config, const std::optional<int>& iterations, double tolerance,
                        int max_iterations, const std::string& init, bool scale_invariant, const std::string& regularizer,
                        const OptionalArrayLike& soft_handles, const OptionalArrayLike& soft_targets, double soft_weight, int threads,
                        const std::string& local_step, int sweeps, const std::string& beta_normalization,
                        const std::optional<double>& beta_max, const std::optional<double>& beta_tolerance) {
  if (!energy.empty() && !is_energy_name(parse_energy_choice(energy).name))  // fails before any work
    throw InvalidArgument("unknown energy '" + parse_energy_choice(energy).name + "'; known energies: " +
                          join_names(energy_names()));
  DeformCall call;
  call.energy = energy;
  call.beta = beta_choice(beta);
  call.search = beta_search_of(call.beta, beta_max, beta_tolerance);
  call.norm = norm_of(call.beta.value, scale_invariant, beta_normalization);
  check_norm_options(call.norm);
  call.regularizer = parse_name<Regularizer>(regularizer);
  call.solver = parse_registered_solver_config(solver_config);
  call.iteration = with_local_step(stopping_rule(iterations, tolerance, max_iterations), local_step, sweeps);
  call.iterations_given = iterations.has_value();
  call.init = init;
  call.handles = handles;
  call.targets = targets;
  call.soft_handles = soft_handles;
  call.soft_targets = soft_targets;
  call.soft_weight = soft_weight;
  const ThreadLimit limit(checked_threads(threads));

  const Mesh mesh = deformable_mesh_from_arrays(V, F);
  switch (mesh_kind_of(mesh)) {
    case MeshKind::tet: return deform_volume_arrays(mesh, call);
    case MeshKind::surface: return deform_surface_arrays(mesh, call);
    case MeshKind::planar: break;
  }
  return deform_planar_arrays(mesh, call);
}

py::tuple parametrize_arrays(const ArrayLike& V, const ArrayLike& F, const std::string& method,
                             const std::variant<double, std::string>& beta, const OptionalArrayLike& pins,
                             const OptionalArrayLike& pin_uv, const std::string& init, const std::optional<int>& iterations,
                             double tolerance, int max_iterations, bool scale_invariant, const std::string& solver_config,
                             int threads, const std::string& local_step, int sweeps, const std::string& beta_normalization,
                             const std::string& tutte, const std::optional<double>& beta_max,
                             const std::optional<double>& beta_tolerance) {
  ParametrizeOptions options;
  options.method = parse_name<ParametrizeMethod>(method);
  options.init = parse_name<ParametrizeStart>(init);
  options.tutte = parse_name<TutteWeights>(tutte);
  const BetaChoice chosen = beta_choice(beta);
  const std::optional<BetaSearchOptions> search = beta_search_of(chosen, beta_max, beta_tolerance);
  if (search && options.method == ParametrizeMethod::slim)
    throw InvalidArgument("beta=\"auto\" does not apply to method=\"slim\": it never flips (beta only smooths its proxy)");
  options.norm = norm_of(chosen.value, scale_invariant, beta_normalization);
  check_norm_options(options.norm);
  options.solver = parse_registered_solver_config(solver_config);
  options.iteration = with_local_step(stopping_rule(iterations, tolerance, max_iterations), local_step, sweeps);
  const ThreadLimit limit(checked_threads(threads));

  Mesh mesh = mesh_from_arrays(V, F, {3});
  validate_mesh(mesh, "mesh");
  if (mesh.dimension() == 2) {  // a planar mesh is a surface in z = 0
    mesh.vertices.conservativeResize(Eigen::NoChange, 3);
    mesh.vertices.col(2).setZero();
  }
  check_disk_topology(mesh, "mesh");
  if (pins.is_none() != pin_uv.is_none()) throw InvalidArgument("pins and pin_uv go together: give both or neither");
  HandleSet pin_set;
  if (!pins.is_none()) pin_set = handle_set(pins, pin_uv, "pins", "pin_uv", mesh.vertex_count(), 2);
  ParametrizeResult result;
  std::optional<BetaSearchResult> searched;
  {
    py::gil_scoped_release unlocked;
    const HandleSet* given = pins.is_none() ? nullptr : &pin_set;
    if (search) {
      ParametrizeBetaSearch found = parametrize_auto_beta(mesh, given, options, *search);
      result = std::move(found.result);
      searched = std::move(found.search);
    } else {
      result = parametrize(mesh, given, options);
    }
  }
  py::dict report = solve_report(result, mesh, result.flipped);
  report["method"] = method;
  report["beta"] = searched ? searched->beta : chosen.value;
  report["beta_normalization"] = to_string(effective_normalization(options.norm.scale_invariant, options.norm.normalization));
  if (searched) report["beta_search"] = beta_search_dict(*searched, *search);
  if (options.method == ParametrizeMethod::slim) report["tutte"] = tutte;
  py::dict distortion;
  distortion["conformal"] = summary_dict(result.distortion.conformal);
  distortion["area"] = summary_dict(result.distortion.area);
  distortion["isometric"] = summary_dict(result.distortion.isometric);
  report["distortion"] = distortion;
  report["pins"] = index_vector_out(result.pins.vertices);
  return py::make_tuple(real_array_out(result.uv), report);
}

/// The registry as Python sees it: one dict per (name, mesh kind).
py::list registered_energy_list() {
  py::list out;
  for (const EnergyDescription& e : registered_energies()) {
    py::dict d;
    d["name"] = e.name;
    d["mesh"] = to_string(e.mesh_kind);
    d["discretisation"] = to_string(e.discretisation);
    d["solve"] = to_string(e.solve);
    d["summary"] = e.summary;
    py::list options;
    for (const EnergyOption& option : e.options) {
      py::dict o;
      o["key"] = option.key;
      o["help"] = option.help;
      o["default"] = option.default_value;
      o["min"] = option.min;
      o["max"] = option.max;
      o["integer"] = option.integer;
      options.append(o);
    }
    d["options"] = options;
    d["reference"] = static_cast<bool>(e.reference);
    out.append(d);
  }
  return out;
}

}  // namespace

void bind_pipelines(py::module_& m) {
  m.def("energies", &registered_energy_list,
        "The registered energies, one dict per name and mesh kind: name, mesh (planar | surface | tet),\n"
        "discretisation, solve (linear | local-global), summary, options (key, help, default, min, max,\n"
        "integer), reference (whether a Ceres reference exists). deform(energy=...) takes every name of\n"
        "the mesh's kind.");
  m.def("deform", &deform_arrays, py::arg("V"), py::arg("F"), py::arg("handles"), py::arg("targets"),
        py::arg("energy") = "", py::arg("beta") = 0.0, py::arg("solver") = "auto",
        py::arg("iterations") = py::none(), py::arg("tolerance") = 1e-8, py::arg("max_iterations") = 1000,
        py::arg("init") = "", py::arg("scale_invariant") = false, py::arg("regularizer") = "energy-smoothness",
        py::arg("soft_handles") = py::none(), py::arg("soft_targets") = py::none(), py::arg("soft_weight") = 1e3,
        py::arg("threads") = 0, py::arg("local_step") = "independent", py::arg("sweeps") = 1,
        py::arg("beta_normalization") = "", py::arg("beta_max") = py::none(), py::arg("beta_tolerance") = py::none(),
        "Deforms a mesh as `sqe deform` does, returning (positions (N, d) float64, report).\n"
        "V: (N, 2) or (N, 3) with z = 0 and F: (T, 3): planar (d = 2); V (N, 3), F (T, 3): a surface;\n"
        "F (T, 4): tets (d = 3). F integer (int64 or int32). handles: (H,) vertex indices, targets: (H, d).\n"
        "energy: a registered energy of the mesh's kind, NAME[:key=value,...] (sqe.energies() lists them;\n"
        "default asap planar, arap surfaces and tets). beta: W_n's weight in [0, 1), or \"auto\": the smallest\n"
        "flip-free beta (planar and surfaces; beta_max, beta_tolerance: the search's, default 0.9, 0.01;\n"
        "report['beta_search'] lists the trials). beta_normalization paper | scale | gradient\n"
        "(scale_invariant: scale). Surfaces and tets also take soft_handles (S,) / soft_targets (S, 3)\n"
        "pulled with soft_weight. Local/global energies iterate `iterations` steps, or until the relative\n"
        "change is below `tolerance` (None, the default); local_step independent (the paper's) | coupled\n"
        "(descends for beta > 0), sweeps its passes. The defaults are the program's; report has the keys\n"
        "of its JSON report.");
  m.def("parametrize", &parametrize_arrays, py::arg("V"), py::arg("F"), py::arg("method") = "lscm",
        py::arg("beta") = 0.0, py::arg("pins") = py::none(), py::arg("pin_uv") = py::none(), py::arg("init") = "lscm",
        py::arg("iterations") = py::none(), py::arg("tolerance") = 1e-8, py::arg("max_iterations") = 1000,
        py::arg("scale_invariant") = false, py::arg("solver") = "auto", py::arg("threads") = 0,
        py::arg("local_step") = "coupled", py::arg("sweeps") = 1, py::arg("beta_normalization") = "",
        py::arg("tutte") = "uniform", py::arg("beta_max") = py::none(), py::arg("beta_tolerance") = py::none(),
        "UV map of a disk-topology surface as `sqe parametrize` computes it: (uv (N, 2) float64, report).\n"
        "V: (N, 3) (or (N, 2): z = 0), F: (T, 3). beta: a number in [0, 1) or \"auto\" (lscm, arap: the smallest\n"
        "flip-free beta; beta_max, beta_tolerance as in deform), beta_normalization paper | scale | gradient.\n"
        "tutte: slim's start, uniform | cotan edge weights of the Tutte map.\n"
        "method lscm | arap (started from init lscm | harmonic) | slim (from a uniform Tutte map;\n"
        "never folds; at most one pin). pins: vertex indices with pin_uv\n"
        "(P x 2); None: two far boundary vertices. arap: local_step coupled (the default: descends for\n"
        "beta > 0) | independent (the paper's), sweeps its passes.");
}

}  // namespace sqe::python
