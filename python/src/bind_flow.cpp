// sqe.flow: the program's `sqe flow` (continuous AKAP deformation, sec. 5.4) on arrays, planar
// triangles or tets, with handles that move to targets (keyframed) or the paths of a
// `--paths` file; a progress callback and Ctrl-C between time steps.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <filesystem>
#include <optional>
#include <set>

#include "array_checks.h"
#include "array_like.h"
#include "arrays_out.h"
#include "bindings.h"
#include "call_options.h"
#include "mesh_arrays.h"
#include "sqe/energy_registry.h"
#include "progress_bridge.h"
#include "report_dict.h"
#include "sqe/apps/continuous_deformation.h"
#include "sqe/errors.h"
#include "sqe/io/handle_paths_io.h"
#include "sqe/mesh_validation.h"
#include "sqe/parallelism.h"

namespace sqe::python {
namespace {

/// A planar triangle mesh or a tet mesh from V, F (the flow refuses surfaces in 3D).
Mesh flow_mesh(const py::object& V, const py::object& F) {
  Mesh mesh = deformable_mesh_from_arrays(V, F);
  if (mesh_kind_of(mesh) == MeshKind::surface)
    throw MeshError("mesh: the flow needs a planar triangle mesh (z = 0) or a tet mesh (F of shape (T, 4)), "
                    "not a surface in 3D");
  return mesh;
}

/// Keyframed paths: handle h is at its rest position at s = 0 and at targets[k, h] at times[k]
/// (linear between, held after the last). targets: (H, d) with times None (one keyframe at
/// s = 1) or (K, H, d) with times (K,) increasing in (0, 1].
HandlePaths keyframed_paths(const Mesh& mesh, const py::object& handles, const py::object& targets,
                            const py::object& times) {
  const int d = mesh.dimension();
  const std::vector<Index> vertices = index_vector(handles, "handles", "(H,)", -1, mesh.vertex_count());
  const auto H = static_cast<Eigen::Index>(vertices.size());
  const std::string dim = std::to_string(d);
  const std::string h = std::to_string(H);
  std::vector<double> key_times;
  py::array_t<double, py::array::c_style> keys;
  if (times.is_none()) {
    key_times = {1.0};
    keys = real_array(targets, "targets", "(H, " + dim + ") with H = len(handles) = " + h + " (or (K, H, " + dim +
                                              ") with times)", {H, d});
  } else {
    const py::array_t<double, py::array::c_style> t = real_array(times, "times", "(K,)", {-1});
    key_times.assign(t.data(), t.data() + t.size());
    if (key_times.empty()) throw InvalidArgument("times must have at least one entry");
    for (size_t k = 0; k < key_times.size(); ++k)
      if (!(key_times[k] > (k ? key_times[k - 1] : 0.0) && key_times[k] <= 1.0))
        throw InvalidArgument("times must increase strictly within (0, 1], got " + std::to_string(key_times[k]) +
                              " at index " + std::to_string(k));
    keys = real_array(targets, "targets",
                      "(K, H, " + dim + ") with K = len(times) = " + std::to_string(key_times.size()) + ", H = " + h,
                      {static_cast<Eigen::Index>(key_times.size()), H, d});
  }
  std::set<Index> seen;
  HandlePaths paths;
  paths.dimension = d;
  const double* p = keys.data();
  for (Eigen::Index i = 0; i < H; ++i) {
    const Index v = vertices[static_cast<size_t>(i)];
    if (!seen.insert(v).second) throw InvalidArgument("handles lists vertex " + std::to_string(v) + " twice");
    KeyframePath path;
    path.vertex = v;
    path.keys.push_back({0.0, mesh.vertices.row(v).transpose()});
    for (size_t k = 0; k < key_times.size(); ++k) {
      Eigen::VectorXd x(d);
      for (int a = 0; a < d; ++a) x(a) = p[(static_cast<Eigen::Index>(k) * H + i) * d + a];
      path.keys.push_back({key_times[k], x});
    }
    paths.keyframed.push_back(std::move(path));
  }
  return paths;
}

py::dict step_dict(const FlowStep& s) {
  py::dict d;
  d["step"] = s.step;
  d["time"] = s.time;
  d["E"] = s.energy;
  d["E_P"] = s.integral_energy;
  d["E_R"] = s.variation_energy;
  d["flips"] = s.flips;
  d["isometric"] = summary_dict(s.isometric);
  d["analyses"] = s.analyses;
  d["factorizations"] = s.factorizations;
  d["seconds"] = s.seconds;
  return d;
}

/// The steps after which `sqe flow --frames K` writes a frame: ceil(j N / K), j = 1..K.
std::set<int> frame_steps(int steps, int frames) {
  std::set<int> chosen;
  for (int j = 1; j <= frames; ++j) chosen.insert(static_cast<int>((static_cast<long long>(j) * steps + frames - 1) / frames));
  return chosen;
}

py::tuple flow_arrays(const ArrayLike& V, const ArrayLike& F, const OptionalArrayLike& handles,
                      const OptionalArrayLike& targets, const OptionalArrayLike& times, const std::optional<std::filesystem::path>& paths_file, int steps,
                      const std::string& integrator, const std::string& energy, double beta,
                      const std::string& beta_normalization, bool scale_invariant, const std::string& solver,
                      int frames, int threads, const ProgressArg& progress) {
  FlowOptions options;
  options.energy = parse_name<FlowEnergy>(energy);
  options.integrator = parse_name<FlowIntegrator>(integrator);
  if (steps < 1) throw InvalidArgument("steps must be >= 1, got " + std::to_string(steps));
  if (frames < 0 || frames > steps)
    throw InvalidArgument("frames must be in [0, steps] (0: none kept), got " + std::to_string(frames));
  options.steps = steps;
  options.norm = norm_of(beta, scale_invariant, beta_normalization);
  check_norm_options(options.norm);
  options.solver = parse_registered_solver_config(solver);
  const ThreadLimit limit(checked_threads(threads));

  const Mesh mesh = flow_mesh(V, F);
  if (paths_file.has_value() == !handles.is_none())
    throw InvalidArgument("give the handles either as handles= and targets= or as paths= (a path file), not both");
  if (!paths_file && targets.is_none()) throw InvalidArgument("handles= needs targets=");
  if (paths_file && !(targets.is_none() && times.is_none()))
    throw InvalidArgument("targets= and times= go with handles=, not with paths=");
  const HandlePaths paths =
      paths_file ? read_handle_paths(paths_file->string(), mesh) : keyframed_paths(mesh, handles, targets, times);

  const std::set<int> frame_at = frame_steps(steps, frames);
  std::vector<std::pair<FlowStep, Eigen::MatrixXd>> kept;
  options.on_step = [&](const FlowStep& s, const Eigen::MatrixXd& x) {
    if (frame_at.count(s.step)) kept.emplace_back(s, x);
  };
  ProgressBridge bridge(progress);
  FlowResult result;
  {
    py::gil_scoped_release unlocked;
    FlowProblem problem(mesh, paths, options);
    result = problem.solve(bridge.callback());
  }
  bridge.rethrow_if_raised();

  py::dict report;
  report["command"] = "flow";
  report["element_type"] = mesh.is_tetrahedral() ? "tetrahedra" : "triangles";
  report["vertices"] = mesh.vertex_count();
  report["elements"] = mesh.element_count();
  report["energy"] = energy;
  report["beta"] = beta;
  report["beta_normalization"] = to_string(options.norm.normalization);
  report["scale_invariant"] = options.norm.normalization == BetaNormalization::scale;
  report["integrator"] = integrator;
  report["steps"] = steps;
  report["handles"] = paths.handle_vertices().size();
  report["solver"] = solver_config_string(options.solver);
  report["analyses"] = result.analyses;
  report["factorizations"] = result.factorizations;
  report["max_handle_error"] = result.max_handle_error;
  report["flips"] = result.quality.flipped.size();
  report["flipped"] = index_vector_out(result.quality.flipped);
  report["isometric"] = summary_dict(result.quality.isometric_summary);
  report["element_isometric"] = real_vector_out(result.quality.isometric);
  py::list per_step;
  for (const FlowStep& s : result.steps) per_step.append(step_dict(s));
  report["per_step"] = per_step;
  py::list frame_list;
  for (auto& [s, x] : kept) {
    py::dict frame;
    frame["step"] = s.step;
    frame["time"] = s.time;
    frame["positions"] = real_array_out(x);
    frame["isometric"] = real_vector_out(shape_quality(mesh, x).isometric);
    frame_list.append(frame);
  }
  report["frames"] = frame_list;
  report["stopped"] = result.stopped;
  report["threads"] = active_thread_count();
  py::dict timings;
  timings["flow"] = result.seconds;
  report["timings"] = timings;
  return py::make_tuple(real_array_out(result.positions), report);
}

}  // namespace

void bind_flow(py::module_& m) {
  m.def("flow", &flow_arrays, py::arg("V"), py::arg("F"), py::arg("handles") = py::none(),
        py::arg("targets") = py::none(), py::arg("times") = py::none(), py::arg("paths") = py::none(),
        py::arg("steps") = 10, py::arg("integrator") = "rk4", py::arg("energy") = "akap", py::arg("beta") = 0.0,
        py::arg("beta_normalization") = "", py::arg("scale_invariant") = false, py::arg("solver") = "auto",
        py::arg("frames") = 0, py::arg("threads") = 0, py::arg("progress") = py::none(),
        "Continuous deformation (AKAP, sec. 5.4) as `sqe flow` runs it: (positions (N, d), report).\n"
        "V: (N, 2) or (N, 3) with z = 0 and F: (T, 3) (planar, d = 2), or V: (N, 3) and F: (T, 4) tets (d = 3).\n"
        "The handles follow paths over s in [0, 1]: handles (H,) with targets (H, d) move linearly from rest\n"
        "to the targets; with times (K,) increasing in (0, 1], targets (K, H, d) are keyframes (linear\n"
        "between, held after the last); or paths: a handle path file (`sqe flow --paths`: keyframe and\n"
        "rigid lines). steps: time steps (step size 1 / steps); integrator rk4 | euler; beta in [0, 1) with\n"
        "beta_normalization paper | scale | gradient (scale_invariant: scale).\n"
        "report: the keys of the program's report.json (per_step: E, E_P, E_R, flips, isometric per step)\n"
        "and frames: dicts (step, time, positions (N, d), isometric (T,): each element's distortion) after the\n"
        "K steps `--frames K` chooses (0: none).\n"
        "progress: called with a dict (stage 'flow', step, steps, objective, seconds) before the first\n"
        "step and after every step but the last; False stops after that step (report['stopped'], the\n"
        "positions at the end of the last step run). Ctrl-C raises KeyboardInterrupt at the next step.");
}

}  // namespace sqe::python
