// deform / parametrize: the program's `sqe deform` and `sqe parametrize` on arrays, with the same
// checks, defaults and pipelines, so the same input gives the same doubles.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <optional>

#include "array_checks.h"
#include "bindings.h"
#include "call_options.h"
#include "mesh_arrays.h"
#include "report_dict.h"
#include "sqe/apps/parametrization.h"
#include "sqe/apps/planar_deformation.h"
#include "sqe/apps/surface_deformation.h"
#include "sqe/energy_registry.h"
#include "sqe/errors.h"
#include "sqe/mesh_validation.h"
#include "sqe/parallelism.h"

namespace sqe::python {

namespace {

py::tuple deform_surface_arrays(const Mesh& mesh, const py::object& handles, const py::object& targets,
                                const std::string& energy, const SmoothingNormOptions& norm, const std::string& regularizer,
                                const SolverOptions& solver, const LocalGlobalOptions& iteration, const std::string& init,
                                const py::object& soft_handles, const py::object& soft_targets, double soft_weight) {
  SurfaceDeformOptions options;
  const EnergyDescription description = chosen_energy(energy, MeshKind::surface, options.energy_parameters);
  options.energy = description.name;
  const bool iterates = description.solve == EnergySolve::local_global;
  const Regularizer reg = parse_name<Regularizer>(regularizer);
  if (reg != Regularizer::energy_smoothness && reg != Regularizer::none)
    throw InvalidArgument("Tikhonov baselines are planar only");
  if (!(std::isfinite(soft_weight) && soft_weight > 0))
    throw InvalidArgument("soft_weight must be a finite number > 0, got " + std::to_string(soft_weight));
  const HandleSet hard = handle_set(handles, targets, "handles", "targets", mesh.vertex_count(), 3);
  HandleSet soft;
  soft.positions.resize(0, 3);
  if (soft_handles.is_none() != soft_targets.is_none())
    throw InvalidArgument("soft_handles and soft_targets go together: give both or neither");
  if (!soft_handles.is_none())
    soft = handle_set(soft_handles, soft_targets, "soft_handles", "soft_targets", mesh.vertex_count(), 3);
  options.norm = norm;
  if (reg == Regularizer::none) options.norm.beta = 0.0;
  options.solver = solver;
  options.iteration = iteration;
  options.soft_weight = soft_weight;
  options.init = parse_name<SurfaceStart>(init.empty() ? to_string(SurfaceStart::rigid_fit) : init);
  SurfaceDeformResult result;
  {
    py::gil_scoped_release unlocked;
    result = deform_surface(mesh, hard, soft, options);
  }
  const std::vector<Index> flipped = surface_flipped_triangles(mesh, result.result.positions);
  py::dict report = solve_report(result, mesh, flipped);
  report["surface"] = true;
  report["energy"] = energy.empty() ? description.name : energy;
  report["beta"] = options.norm.beta;
  report["handles"] = hard.vertices.size();
  report["soft_handles"] = soft.vertices.size();
  report["max_handle_residual"] = result.max_handle_residual;
  if (iterates) report["init"] = to_string(options.init);
  return py::make_tuple(std::move(result.result.positions), report);
}

py::tuple deform_arrays(const py::object& V, const py::object& F, const py::object& handles, const py::object& targets,
                        const std::string& energy, double beta, const std::string& solver_config,
                        const std::optional<int>& iterations, double tolerance, int max_iterations,
                        const std::string& init, bool scale_invariant, const std::string& regularizer,
                        const py::object& soft_handles, const py::object& soft_targets, double soft_weight, int threads,
                        const std::string& local_step, int sweeps) {
  PlanarDeformOptions options;
  if (!energy.empty() && !is_energy_name(parse_energy_choice(energy).name))  // fails before any work
    throw InvalidArgument("unknown energy '" + parse_energy_choice(energy).name + "'; known energies: " +
                          join_names(energy_names()));
  options.norm = norm_of(beta, scale_invariant);
  options.regularizer = parse_name<Regularizer>(regularizer);
  options.solver = parse_registered_solver_config(solver_config);
  check_norm_options(options.norm);
  const LocalGlobalOptions iteration = with_local_step(stopping_rule(iterations, tolerance, max_iterations), local_step, sweeps);
  const ThreadLimit limit(checked_threads(threads));

  const Mesh input = mesh_from_arrays(V, F, {3});
  validate_mesh(input, "mesh");
  Mesh mesh;
  try {
    mesh = to_planar(input);
  } catch (const MeshError&) {
    return deform_surface_arrays(input, handles, targets, energy, options.norm, regularizer, options.solver,
                                 iteration, init, soft_handles, soft_targets, soft_weight);
  }
  if (!soft_handles.is_none()) throw InvalidArgument("soft handles are for surfaces; the mesh is planar");
  const EnergyDescription description = chosen_energy(energy, MeshKind::planar, options.energy_parameters);
  options.energy = description.name;
  const bool arap = description.solve == EnergySolve::local_global;
  if (arap) {
    options.init = parse_name<ArapStart>(init.empty() ? to_string(ArapStart::asap) : init);
    options.iteration = iteration;
  } else if (!init.empty() || iterations) {
    throw InvalidArgument("init and iterations apply to local/global energies such as energy=\"arap\" (energy \"" +
                          options.energy + "\" is a linear solve)");
  }
  const HandleSet hs = handle_set(handles, targets, "handles", "targets", mesh.vertex_count(), 2);
  PlanarDeformResult result;
  {
    py::gil_scoped_release unlocked;
    result = deform_planar(mesh, hs, options);
  }
  py::dict report = solve_report(result, mesh, result.flipped);
  report["surface"] = false;
  report["energy"] = energy.empty() ? description.name : energy;
  report["beta"] = beta;
  report["E_T"] = result.result.extra_energy;
  py::dict distortion;
  distortion["conformal"] = summary_dict(result.distortion.conformal);
  distortion["isometric"] = summary_dict(result.distortion.isometric);
  report["distortion"] = distortion;
  report["handles"] = hs.vertices.size();
  report["max_handle_residual"] = result.max_handle_residual;
  if (arap) report["init"] = to_string(options.init);
  return py::make_tuple(std::move(result.result.positions), report);
}

py::tuple parametrize_arrays(const py::object& V, const py::object& F, const std::string& method, double beta,
                             const py::object& pins, const py::object& pin_uv, const std::string& init,
                             const std::optional<int>& iterations, double tolerance, int max_iterations,
                             bool scale_invariant, const std::string& solver_config, int threads,
                             const std::string& local_step, int sweeps) {
  ParametrizeOptions options;
  options.method = parse_name<ParametrizeMethod>(method);
  options.init = parse_name<ParametrizeStart>(init);
  options.norm = norm_of(beta, scale_invariant);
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
  {
    py::gil_scoped_release unlocked;
    result = parametrize(mesh, pins.is_none() ? nullptr : &pin_set, options);
  }
  py::dict report = solve_report(result, mesh, result.flipped);
  report["method"] = method;
  report["beta"] = beta;
  py::dict distortion;
  distortion["conformal"] = summary_dict(result.distortion.conformal);
  distortion["area"] = summary_dict(result.distortion.area);
  distortion["isometric"] = summary_dict(result.distortion.isometric);
  report["distortion"] = distortion;
  report["pins"] = result.pins.vertices;
  return py::make_tuple(std::move(result.uv), report);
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
        "Deforms a triangle mesh as `sqe deform` does, returning (positions, report).\n"
        "V: N x 2 (or N x 3 with z = 0): planar; N x 3: a surface. energy: a registered energy of the mesh's\n"
        "kind, NAME[:key=value,...] (sqe.energies() lists them; default asap planar, arap surfaces). F: T x 3 integer. handles: H vertex indices, targets: H x 2 (planar) or H x 3.\n"
        "Surfaces also take soft_handles / soft_targets pulled with soft_weight. arap iterates\n"
        "`iterations` steps, or until the relative change is below `tolerance` (None, the default);\n"
        "local_step independent (the paper's) | coupled (descends for beta > 0), sweeps its passes.\n"
        "The defaults are the program's; report has the keys of its JSON report.");
  m.def("parametrize", &parametrize_arrays, py::arg("V"), py::arg("F"), py::arg("method") = "lscm",
        py::arg("beta") = 0.0, py::arg("pins") = py::none(), py::arg("pin_uv") = py::none(), py::arg("init") = "lscm",
        py::arg("iterations") = py::none(), py::arg("tolerance") = 1e-8, py::arg("max_iterations") = 1000,
        py::arg("scale_invariant") = false, py::arg("solver") = "auto", py::arg("threads") = 0,
        py::arg("local_step") = "coupled", py::arg("sweeps") = 1,
        "UV map of a disk-topology surface as `sqe parametrize` computes it: (uv N x 2, report).\n"
        "method lscm | arap (started from init lscm | harmonic) | slim (from a uniform Tutte map;\n"
        "never folds; at most one pin). pins: vertex indices with pin_uv\n"
        "(P x 2); None: two far boundary vertices. arap: local_step coupled (the default: descends for\n"
        "beta > 0) | independent (the paper's), sweeps its passes.");
}

}  // namespace sqe::python
