// sqe.QuadraticProblem (eq. 10: factorise once, solve for any targets), sqe.ArrayEnergy (a user's
// energy by arrays) and sqe.Minimizer (an energy, a norm and vertex constraints).
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <memory>

#include "array_checks.h"
#include "array_like.h"
#include "array_energy.h"
#include "bindings.h"
#include "mesh_arrays.h"
#include "python_norm.h"
#include "sqe/editable_quadratic_problem.h"
#include "sqe/energy_minimizer.h"
#include "sqe/errors.h"
#include "sqe/mesh_validation.h"

namespace sqe::python {

namespace {

/// E and the norm outlive the C++ problem, which keeps references to both.
struct PythonProblem {
  RowMatrix E;
  std::shared_ptr<PythonNorm> norm;
  std::unique_ptr<QuadraticProblem> problem;
};

/// The same for an EditableQuadraticProblem.
struct PythonEditableProblem {
  RowMatrix E;
  std::shared_ptr<PythonNorm> norm;
  std::unique_ptr<EditableQuadraticProblem> problem;
};

struct PythonMinimizer {
  std::shared_ptr<ArrayEnergy> energy;
  std::shared_ptr<PythonNorm> norm;
  std::unique_ptr<EnergyMinimizer> minimizer;
};

void throw_on_failure(const SolverStatus& status, const std::string& stage) {
  if (!status.success) throw SolverError(stage + ": " + status.message);
}

/// A 1D array as one column, a 2D one as it is: (matrix, was_1d).
std::pair<Eigen::MatrixXd, bool> columns(const py::object& obj, const std::string& name, Eigen::Index rows) {
  const py::array a = as_array(obj);
  const bool flat = a.ndim() == 1;
  const std::string expected = "(" + std::to_string(rows) + ",) or (" + std::to_string(rows) + ", m)";
  if (flat) return {real_matrix(py::module_::import("numpy").attr("reshape")(a, py::make_tuple(-1, 1)), name, expected, rows, {1}), true};
  const Eigen::Index m = a.ndim() == 2 ? a.shape(1) : 1;
  return {real_matrix(a, name, expected, rows, {m}), false};
}

/// Constraints from the Python arguments hard, soft and soft_weights (E: for the index range).
Constraints constraints_of(const RowMatrix& E, const py::object& hard, const py::object& soft,
                           const py::object& soft_weights) {
  Constraints constraints;
  constraints.hard = index_vector(hard, "hard", "(H,)", -1, E.cols());
  if (soft.is_none() != soft_weights.is_none())
    throw InvalidArgument("soft and soft_weights go together: give both or neither");
  if (!soft.is_none()) {
    constraints.soft = index_vector(soft, "soft", "(S,)", -1, E.cols());
    const Eigen::MatrixXd w = columns(soft_weights, "soft_weights", static_cast<Eigen::Index>(constraints.soft.size())).first;
    constraints.soft_weights.assign(w.data(), w.data() + w.size());
  }
  return constraints;
}

/// solve() of a QuadraticProblem or EditableQuadraticProblem with arrays from Python: a flat c
/// gives a flat solution. The row counts are checked by the problem's solve.
template <class Problem>
py::object solve_in_python(const Problem& problem, Eigen::Index rows, const py::object& c, const py::object& hard_values,
                           const py::object& soft_targets) {
  auto [C, flat] = columns(c, "c", rows);
  const py::array hv = as_array(hard_values);
  const Eigen::MatrixXd H = columns(hv, "hard_values", hv.ndim() ? hv.shape(0) : 0).first;
  Eigen::MatrixXd S;
  if (!soft_targets.is_none()) {
    const py::array st = as_array(soft_targets);
    S = columns(st, "soft_targets", st.ndim() ? st.shape(0) : 0).first;
  }
  SolveResult result;
  {
    py::gil_scoped_release unlocked;
    result = problem.solve(C, H, S);
  }
  throw_on_failure(result.status, "solve");
  if (flat) return py::cast(Eigen::VectorXd(result.solution.col(0)));
  return py::cast(std::move(result.solution));
}

py::dict energies(const MinimizerResult& r) {
  py::dict d;
  d["E"] = r.energy;
  d["E_P"] = r.integral_energy;
  d["E_R"] = r.variation_energy;
  d["element_energy"] = r.element_energy;
  d["residual"] = r.residual;
  return d;
}

std::shared_ptr<ArrayEnergy> make_array_energy(const ArrayLike& V, const ArrayLike& F, const ArrayLike& operators,
                                               const ArrayLike& targets, int needed) {
  Mesh mesh = mesh_from_arrays(V, F, {3, 4});
  validate_mesh(mesh, "mesh");
  const Eigen::Index T = mesh.element_count();
  const int k = mesh.simplex_size();
  const py::array target_array = as_array(targets);
  const bool coupled = target_array.ndim() == 2;
  if (!coupled && target_array.ndim() != 3)
    throw InvalidArgument("targets must be a real array of shape (T, n) (coupled) or (T, n, d) (per-coordinate), got " +
                          shape_string(target_array));
  const Eigen::Index n = target_array.shape(1);
  const auto c = real_array(target_array, "targets", coupled ? "(T, n)" : "(T, n, d)",
                            coupled ? std::vector<Eigen::Index>{T, -1} : std::vector<Eigen::Index>{T, -1, -1});
  const py::array op_array = as_array(operators);
  int d = 0;
  if (coupled) {
    const std::string expected = "(T, n, k*d) = (" + std::to_string(T) + ", " + std::to_string(n) + ", " +
                                 std::to_string(k) + "*d) for coupled targets (T, n)";
    if (op_array.ndim() != 3 || op_array.shape(2) % k != 0 || op_array.shape(2) == 0)
      throw InvalidArgument("operators must be a real array of shape " + expected + ", got " + shape_string(op_array));
    d = static_cast<int>(op_array.shape(2) / k);
    real_array(op_array, "operators", expected, {T, n, -1});
  } else {
    d = static_cast<int>(target_array.shape(2));
    real_array(op_array, "operators",
               "(T, n, k) = (" + std::to_string(T) + ", " + std::to_string(n) + ", " + std::to_string(k) +
                   ") for per-coordinate targets (T, n, d)",
               {T, n, k});
  }
  const auto op = real_array(op_array, "operators", "", {-1, -1, -1});
  return std::make_shared<ArrayEnergy>(std::move(mesh), coupled ? EnergyForm::coupled : EnergyForm::per_coordinate,
                                       static_cast<int>(n), d, std::vector<double>(op.data(), op.data() + op.size()),
                                       std::vector<double>(c.data(), c.data() + c.size()), needed);
}

}  // namespace

void bind_minimizers(py::module_& m) {
  py::class_<PythonProblem>(m, "QuadraticProblem",
      "minimise ||E u - c||^2_W + sum_s w_s (u_s - t_s)^2 subject to u_h = value_h (eq. 10).\n"
      "E^T W E is formed and its free block factorised once, here; solve() is back-substitution.")
      .def(py::init([](const RowMatrix& E, std::shared_ptr<PythonNorm> norm, const ArrayLike& hard,
                       const OptionalArrayLike& soft, const OptionalArrayLike& soft_weights, const std::string& solver) {
             if (!norm) throw InvalidArgument("norm must be an sqe.SmoothingNorm");
             auto p = std::make_unique<PythonProblem>();
             p->E = E;
             p->norm = std::move(norm);
             const Constraints constraints = constraints_of(E, hard, soft, soft_weights);
             const SolverOptions options = parse_solver_config(solver);
             {
               py::gil_scoped_release unlocked;
               p->problem = std::make_unique<QuadraticProblem>(p->E, p->norm->norm, constraints, options);
             }
             throw_on_failure(p->problem->factorization_status(), "factorisation");
             return p;
           }),
           py::arg("E"), py::arg("norm"), py::arg("hard"), py::arg("soft") = py::none(),
           py::arg("soft_weights") = py::none(), py::arg("solver") = "auto",
           "E: n T x N (scipy.sparse or dense), norm: SmoothingNorm of the mesh, hard: indices of fixed\n"
           "unknowns, soft: indices pulled with soft_weights (> 0).")
      .def("solve", [](const PythonProblem& p, const ArrayLike& c, const ArrayLike& hard_values,
                       const OptionalArrayLike& soft_targets) -> py::object {
             return solve_in_python(*p.problem, p.E.rows(), c, hard_values, soft_targets);
           },
           py::arg("c"), py::arg("hard_values"), py::arg("soft_targets") = py::none(),
           "u for targets c (n T x m, or n T), hard values (|hard| x m) and soft targets (|soft| x m);\n"
           "no refactorisation.")
      .def_property_readonly("factorization_count", [](const PythonProblem& p) { return p.problem->factorization_count(); })
      .def_property_readonly("unknowns", [](const PythonProblem& p) { return p.problem->unknowns(); })
      .def_property_readonly("normal_matrix", [](const PythonProblem& p) { return p.problem->normal_matrix(); },
                             "E^T W E (N x N, before elimination)")
      .def_property_readonly("solver", [](const PythonProblem& p) { return p.problem->solver().name(); });

  py::class_<PythonEditableProblem>(m, "EditableQuadraticProblem",
      "QuadraticProblem whose hard constraints can be edited (add_hard, remove_hard) on the kept\n"
      "factorisation (a Schur complement of the bordered system; docs/handles.md).")
      .def(py::init([](const RowMatrix& E, std::shared_ptr<PythonNorm> norm, const ArrayLike& hard,
                       const OptionalArrayLike& soft, const OptionalArrayLike& soft_weights, const std::string& solver,
                       Eigen::Index max_extra_unknowns) {
             if (!norm) throw InvalidArgument("norm must be an sqe.SmoothingNorm");
             auto p = std::make_unique<PythonEditableProblem>();
             p->E = E;
             p->norm = std::move(norm);
             const Constraints constraints = constraints_of(E, hard, soft, soft_weights);
             const SolverOptions options = parse_solver_config(solver);
             EditOptions edit;
             edit.max_extra_unknowns = max_extra_unknowns;
             {
               py::gil_scoped_release unlocked;
               p->problem = std::make_unique<EditableQuadraticProblem>(p->E, p->norm->norm, constraints, options, edit);
             }
             throw_on_failure(p->problem->factorization_status(), "factorisation");
             return p;
           }),
           py::arg("E"), py::arg("norm"), py::arg("hard"), py::arg("soft") = py::none(),
           py::arg("soft_weights") = py::none(), py::arg("solver") = "auto", py::arg("max_extra_unknowns") = 64,
           "As QuadraticProblem; beyond max_extra_unknowns added + removed hard unknowns an edit refactorises.")
      .def("add_hard", [](PythonEditableProblem& p, const ArrayLike& unknowns) {
             const std::vector<Index> u = index_vector(unknowns, "unknowns", "(K,)", -1, p.E.cols());
             py::gil_scoped_release unlocked;
             p.problem->add_hard(u);
           }, py::arg("unknowns"), "makes these unknowns hard; they go to the end of hard")
      .def("remove_hard", [](PythonEditableProblem& p, const ArrayLike& unknowns) {
             const std::vector<Index> u = index_vector(unknowns, "unknowns", "(K,)", -1, p.E.cols());
             py::gil_scoped_release unlocked;
             p.problem->remove_hard(u);
           }, py::arg("unknowns"), "frees these hard unknowns")
      .def("solve", [](const PythonEditableProblem& p, const ArrayLike& c, const ArrayLike& hard_values,
                       const OptionalArrayLike& soft_targets) {
             return solve_in_python(*p.problem, p.E.rows(), c, hard_values, soft_targets);
           },
           py::arg("c"), py::arg("hard_values"), py::arg("soft_targets") = py::none(),
           "as QuadraticProblem.solve, hard_values in the order of hard")
      .def_property_readonly("hard", [](const PythonEditableProblem& p) { return p.problem->hard(); })
      .def_property_readonly("extra_unknowns", [](const PythonEditableProblem& p) { return p.problem->extra_unknowns(); })
      .def_property_readonly("factorization_count",
                             [](const PythonEditableProblem& p) { return p.problem->factorization_count(); })
      .def_property_readonly("unknowns", [](const PythonEditableProblem& p) { return p.problem->unknowns(); });

  py::class_<ArrayEnergy, std::shared_ptr<ArrayEnergy>>(m, "ArrayEnergy",
      "A quadratic energy given per element by its local operator E_t and target c_t (sec. 4.1:\n"
      "sum_t ||E_t u_t - c_t||^2 integrated with the smoothing norm), assembled in parallel in C++.\n"
      "  coupled:        operators (T, n, k*d), targets (T, n); columns (u_i, u_j, u_k) coordinates interleaved\n"
      "  per-coordinate: operators (T, n, k),   targets (T, n, d); every coordinate shares the operator\n"
      "k: vertices per element (3 or 4), in the order of F's columns.")
      .def(py::init(&make_array_energy), py::arg("V"), py::arg("F"), py::arg("operators"), py::arg("targets"),
           py::arg("constrained_vertices_needed") = 1)
      .def_property_readonly("components", &ArrayEnergy::components)
      .def_property_readonly("coordinates", &ArrayEnergy::coordinates)
      .def_property_readonly("coupled", [](const ArrayEnergy& e) { return e.form() == EnergyForm::coupled; });

  py::class_<PythonMinimizer>(m, "Minimizer",
      "An energy, its smoothing norm and hard / soft vertex constraints, factorised once;\n"
      "solve() for new handle positions or new targets is back-substitution only.")
      .def(py::init([](std::shared_ptr<ArrayEnergy> energy, std::shared_ptr<PythonNorm> norm, const ArrayLike& hard,
                       const OptionalArrayLike& soft, double soft_weight, const std::string& solver) {
             if (!energy || !norm) throw InvalidArgument("Minimizer needs an sqe.ArrayEnergy and an sqe.SmoothingNorm");
             auto p = std::make_unique<PythonMinimizer>();
             p->energy = std::move(energy);
             p->norm = std::move(norm);
             const Index V = p->energy->mesh().vertex_count();
             VertexConstraints constraints = VertexConstraints::hard(index_vector(hard, "hard", "(H,)", -1, V));
             if (!soft.is_none()) constraints.add_soft(index_vector(soft, "soft", "(S,)", -1, V), soft_weight);
             const SolverOptions options = parse_solver_config(solver);
             {
               py::gil_scoped_release unlocked;
               p->minimizer = std::make_unique<EnergyMinimizer>(*p->energy, p->norm->norm, constraints, options);
             }
             throw_on_failure(p->minimizer->factorization_status(), "factorisation");
             return p;
           }),
           py::arg("energy"), py::arg("norm"), py::arg("hard"), py::arg("soft") = py::none(),
           py::arg("soft_weight") = 1.0, py::arg("solver") = "auto")
      .def("solve", [](const PythonMinimizer& p, const ArrayLike& hard_positions, const OptionalArrayLike& soft_positions,
                       const OptionalArrayLike& targets) {
             const int d = p.energy->coordinates();
             const auto& c = p.minimizer->constraints();
             const Eigen::MatrixXd H = real_matrix(hard_positions, "hard_positions",
                                                   "(H, " + std::to_string(d) + ")", static_cast<Eigen::Index>(c.hard_vertices.size()), {d});
             Eigen::MatrixXd S(0, d);
             if (!soft_positions.is_none())
               S = real_matrix(soft_positions, "soft_positions", "(S, " + std::to_string(d) + ")",
                               static_cast<Eigen::Index>(c.soft_vertices.size()), {d});
             Eigen::MatrixXd C;
             if (!targets.is_none()) {
               const Eigen::Index T = p.energy->mesh().element_count();
               const int n = p.energy->components();
               const bool coupled = p.energy->form() == EnergyForm::coupled;
               const std::string expected = "(" + std::to_string(T) + ", " + std::to_string(n) +
                                            (coupled ? ")" : ", " + std::to_string(d) + ")");
               const auto t = real_array(targets, "targets", expected,
                                         coupled ? std::vector<Eigen::Index>{T, n} : std::vector<Eigen::Index>{T, n, d});
               C = p.energy->assembled_targets(std::vector<double>(t.data(), t.data() + t.size()));
             }
             MinimizerResult result;
             {
               py::gil_scoped_release unlocked;
               result = targets.is_none() ? p.minimizer->solve(H, S) : p.minimizer->solve_with_targets(C, H, S);
             }
             throw_on_failure(result.status, "solve");
             py::dict report = energies(result);
             return py::make_tuple(std::move(result.positions), report);
           },
           py::arg("hard_positions"), py::arg("soft_positions") = py::none(), py::arg("targets") = py::none(),
           "(positions |V| x d, {E, E_P, E_R, element_energy, residual}) for hard positions (H x d), soft\n"
           "positions (S x d) and optionally new per-element targets (the energy's shape).")
      .def("prepare_repeated_solves",
           [](const PythonMinimizer& p) {
             py::gil_scoped_release unlocked;
             p.minimizer->prepare_repeated_solves();
           },
           "Before many solves with new targets (a local/global loop of your own): cholmod keeps a\n"
           "simplicial copy of its factor, beta 0 the right-hand-side operator. Results equal the\n"
           "ones before to rounding.")
      .def_property_readonly("factorization_count", [](const PythonMinimizer& p) { return p.minimizer->problem().factorization_count(); })
      .def_property_readonly("energy_operator", [](const PythonMinimizer& p) { return p.minimizer->energy_operator(); },
                             "the assembled E: n T x unknowns (scipy.sparse csr)");
}

}  // namespace sqe::python
