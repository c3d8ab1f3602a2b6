// sqe.Problem: a deformation problem that lives between calls (sqe/apps/problems.h) on arrays:
// planar, surface or tet meshes, new targets without refactorising, beta changed keeping the
// analysis, handles added and removed, a progress callback, and Ctrl-C between iterations.
#include <pybind11/eigen.h>
#include <pybind11/functional.h>
#include <pybind11/stl.h>

#include <optional>

#include "array_checks.h"
#include "array_like.h"
#include "arrays_out.h"
#include "bindings.h"
#include "call_options.h"
#include "mesh_arrays.h"
#include "sqe/energy_registry.h"
#include "progress_bridge.h"
#include "report_dict.h"
#include "sqe/apps/problems.h"
#include "sqe/errors.h"
#include "sqe/mesh_validation.h"
#include "sqe/parallelism.h"

namespace sqe::python {
namespace {

/// One of the deformation kinds, chosen by the mesh: tets (F of shape (T, 4)), planar (z = 0 or
/// two coordinates) or a surface.
class PythonProblem {
 public:
  PythonProblem(const ArrayLike& V, const ArrayLike& F, const ArrayLike& handles, const ArrayLike& targets,
                const std::string& energy, double beta, const std::string& solver, const std::optional<int>& iterations,
                double tolerance, int max_iterations, const std::string& init, bool scale_invariant,
                const OptionalArrayLike& soft_handles, const OptionalArrayLike& soft_targets, double soft_weight,
                const std::string& local_step, int sweeps, int threads, const std::string& beta_normalization)
      : threads_(checked_threads(threads)) {
    const LocalGlobalOptions iteration =
        with_local_step(stopping_rule(iterations, tolerance, max_iterations), local_step, sweeps);
    const SmoothingNormOptions norm = norm_of(beta, scale_invariant, beta_normalization);
    check_norm_options(norm);
    const SolverOptions solver_options = parse_registered_solver_config(solver);
    if (soft_handles.is_none() != soft_targets.is_none())
      throw InvalidArgument("soft_handles and soft_targets go together: give both or neither");
    const ThreadLimit limit(threads_);

    Mesh mesh = deformable_mesh_from_arrays(V, F);
    const MeshKind kind = mesh_kind_of(mesh);
    const int d = kind == MeshKind::planar ? 2 : 3;
    const HandleSet hard = handle_set(handles, targets, "handles", "targets", mesh.vertex_count(), d);
    HandleSet soft;
    soft.positions.resize(0, d);
    if (!soft_handles.is_none()) {
      if (kind == MeshKind::planar) throw InvalidArgument("soft handles are for surfaces and tets; the mesh is planar");
      soft = handle_set(soft_handles, soft_targets, "soft_handles", "soft_targets", mesh.vertex_count(), d);
    }
    EnergyParameters parameters;
    const std::string name = chosen_energy(energy, kind, parameters).name;
    // The fields every kind's options share.
    auto common = [&](auto options) {
      options.energy = name;
      options.energy_parameters = parameters;
      options.norm = norm;
      options.solver = solver_options;
      options.iteration = iteration;
      return options;
    };
    py::gil_scoped_release unlocked;
    if (kind == MeshKind::planar) {
      auto o = common(PlanarDeformOptions{});
      if (!init.empty()) o.init = parse_name<ArapStart>(init);
      auto p = std::make_unique<PlanarProblem>(mesh, hard, o);
      solve_ = [q = p.get(), this](const ProgressCallback& progress) {
        PlanarDeformResult r = q->solve(progress);
        return finish(r, r.flipped, r.max_handle_residual);
      };
      problem_ = std::move(p);
    } else if (kind == MeshKind::surface) {
      auto o = common(SurfaceDeformOptions{});
      o.soft_weight = soft_weight;
      if (!init.empty()) o.init = parse_name<SurfaceStart>(init);
      auto p = std::make_unique<SurfaceProblem>(mesh, hard, soft, o);
      solve_ = [q = p.get(), this](const ProgressCallback& progress) {
        SurfaceDeformResult r = q->solve(progress);
        const std::vector<Index> flipped =
            r.result.positions.size() ? surface_flipped_triangles(q->mesh(), r.result.positions) : std::vector<Index>{};
        return finish(r, flipped, r.max_handle_residual);
      };
      problem_ = std::move(p);
    } else {
      auto o = common(VolumeDeformOptions{});
      o.soft_weight = soft_weight;
      if (!init.empty()) o.init = parse_name<SurfaceStart>(init);
      auto p = std::make_unique<VolumeProblem>(mesh, hard, soft, o);
      solve_ = [q = p.get(), this](const ProgressCallback& progress) {
        VolumeDeformResult r = q->solve(progress);
        return finish(r, r.quality.inverted, r.max_handle_residual);
      };
      problem_ = std::move(p);
    }
  }

  /// (positions, report); `progress(dict)` after every stage start and step, False stops.
  py::tuple solve(const ProgressArg& progress) {
    const ThreadLimit limit(threads_);
    ProgressBridge bridge(progress);
    const ProgressCallback callback = bridge.callback();
    Solved solved;
    {
      py::gil_scoped_release unlocked;
      solved = solve_(callback);
    }
    bridge.rethrow_if_raised();
    py::dict report = solve_report(solved.summary, problem_->mesh(), solved.flipped);
    report["stopped"] = solved.summary.stopped;
    report["energy"] = problem_->description().name;
    report["mesh_kind"] = to_string(problem_->kind());
    report["beta"] = problem_->options().norm.beta;
    report["handles"] = problem_->hard().vertices.size();
    report["soft_handles"] = problem_->soft().vertices.size();
    report["max_handle_residual"] = solved.max_handle_residual;
    report["analyses"] = problem_->analysis_count();
    report["problem_factorizations"] = problem_->factorization_count();
    if (!solved.summary.result.status.success) report["status"] = solved.summary.result.status.message;
    return py::make_tuple(real_array_out(solved.summary.result.positions), report);
  }

  void set_targets(const ArrayLike& targets) {
    problem_->set_hard_targets(real_matrix(targets, "targets", shape(problem_->hard().vertices.size()),
                                           static_cast<Eigen::Index>(problem_->hard().vertices.size()), {dimension()}));
  }
  void set_soft_targets(const ArrayLike& targets) {
    problem_->set_soft_targets(real_matrix(targets, "soft_targets", shape(problem_->soft().vertices.size()),
                                           static_cast<Eigen::Index>(problem_->soft().vertices.size()), {dimension()}));
  }
  void set_beta(double beta) {
    const ThreadLimit limit(threads_);
    py::gil_scoped_release unlocked;
    problem_->set_beta(beta);
  }
  void add_handles(const ArrayLike& vertices, const ArrayLike& targets) {
    const ThreadLimit limit(threads_);
    const HandleSet more = handle_set(vertices, targets, "vertices", "targets", problem_->mesh().vertex_count(), dimension());
    py::gil_scoped_release unlocked;
    problem_->add_hard_handles(more);
  }
  void remove_handles(const ArrayLike& vertices) {
    const ThreadLimit limit(threads_);
    const std::vector<Index> list = index_vector(vertices, "vertices", "(K,)", -1, problem_->mesh().vertex_count());
    py::gil_scoped_release unlocked;
    problem_->remove_hard_handles(list);
  }
  void set_start(const OptionalArrayLike& start) {
    if (start.is_none()) return problem_->set_start(Eigen::MatrixXd());
    problem_->set_start(real_matrix(start, "start", "(N, " + std::to_string(dimension()) + ")",
                                    problem_->mesh().vertex_count(), {dimension()}));
  }

  const Problem& problem() const { return *problem_; }
  int dimension() const { return problem_->mesh().dimension(); }

 private:
  struct Solved {
    SolveSummary summary;
    std::vector<Index> flipped;
    double max_handle_residual = 0;
  };
  int threads_;
  std::unique_ptr<Problem> problem_;
  std::function<Solved(const ProgressCallback&)> solve_;

  std::string shape(size_t rows) const { return "(" + std::to_string(rows) + ", " + std::to_string(dimension()) + ")"; }
  Solved finish(SolveSummary& r, std::vector<Index> flipped, double residual) const {
    return Solved{std::move(r), std::move(flipped), residual};
  }
};

}  // namespace

void bind_problems(py::module_& m) {
  py::class_<PythonProblem>(m, "Problem",
                            "A deformation problem kept between calls: the mesh, a registered energy, W_n, the handles\n"
                            "and the factorisation. solve() as often as needed; set_targets() moves the handles without\n"
                            "refactorising, set_beta() refactorises keeping the analysis, add_handles()/remove_handles()\n"
                            "edit the handle set on the kept factorisation. V: (N, 2) or (N, 3); F: (T, 3) triangles\n"
                            "(planar when z = 0, else a surface) or (T, 4) tets. The other arguments are deform()'s.")
      .def(py::init<const ArrayLike&, const ArrayLike&, const ArrayLike&, const ArrayLike&, const std::string&, double,
                    const std::string&, const std::optional<int>&, double, int, const std::string&, bool,
                    const OptionalArrayLike&, const OptionalArrayLike&, double, const std::string&, int, int, const std::string&>(),
           py::arg("V"), py::arg("F"), py::arg("handles"), py::arg("targets"), py::arg("energy") = "",
           py::arg("beta") = 0.0, py::arg("solver") = "auto", py::arg("iterations") = py::none(),
           py::arg("tolerance") = 1e-8, py::arg("max_iterations") = 1000, py::arg("init") = "",
           py::arg("scale_invariant") = false, py::arg("soft_handles") = py::none(), py::arg("soft_targets") = py::none(),
           py::arg("soft_weight") = 1e3, py::arg("local_step") = "independent", py::arg("sweeps") = 1,
           py::arg("threads") = 0, py::arg("beta_normalization") = "")
      .def("solve", &PythonProblem::solve, py::arg("progress") = py::none(),
           "(positions (N, d), report). progress: called with a dict (stage, step, steps, objective, seconds)\n"
           "when a stage begins and after every local/global step but the last; returning False stops the\n"
           "solve after that step (report['stopped'] is True, positions the best state so far). Ctrl-C raises\n"
           "KeyboardInterrupt at the next step; exceptions raised by progress propagate the same way.")
      .def("set_targets", &PythonProblem::set_targets, py::arg("targets"),
           "New positions of the handles, (H, d) in the order of handles: no refactorisation.")
      .def("set_soft_targets", &PythonProblem::set_soft_targets, py::arg("soft_targets"))
      .def("set_beta", &PythonProblem::set_beta, py::arg("beta"), "W_n with another beta in [0, 1), analysis kept.")
      .def("add_handles", &PythonProblem::add_handles, py::arg("vertices"), py::arg("targets"),
           "New hard handles (K,) with targets (K, d), appended to handles: no refactorisation.")
      .def("remove_handles", &PythonProblem::remove_handles, py::arg("vertices"),
           "The vertices stop being handles (the others keep their order).")
      .def("set_start", &PythonProblem::set_start, py::arg("start"),
           "Start of later local/global solves, (N, d) (e.g. the previous result); None: the energy's own start.")
      .def_property_readonly("handles", [](const PythonProblem& p) { return index_vector_out(p.problem().hard().vertices); })
      .def_property_readonly("targets", [](const PythonProblem& p) { return real_array_out(p.problem().hard().positions); })
      .def_property_readonly("beta", [](const PythonProblem& p) { return p.problem().options().norm.beta; })
      .def_property_readonly("energy", [](const PythonProblem& p) { return p.problem().description().name; })
      .def_property_readonly("mesh_kind", [](const PythonProblem& p) { return to_string(p.problem().kind()); })
      .def_property_readonly("analyses", [](const PythonProblem& p) { return p.problem().analysis_count(); })
      .def_property_readonly("factorizations", [](const PythonProblem& p) { return p.problem().factorization_count(); });
}

}  // namespace sqe::python
