#include "sqe/references/ceres_minimizer.h"

#include <set>
#include <sstream>

#include "sqe/errors.h"

namespace sqe {

std::string CeresOptions::validate() const {
  std::ostringstream out;
  if (threads < 1)
    out << "threads must be >= 1, got " << threads;
  else if (max_iterations < 1)
    out << "max_iterations must be >= 1, got " << max_iterations;
  else if (!(function_tolerance >= 0 && function_tolerance < 1))
    out << "function_tolerance must be in [0, 1), got " << function_tolerance;
  else if (!(gradient_tolerance >= 0 && std::isfinite(gradient_tolerance)))
    out << "gradient_tolerance must be finite and >= 0, got " << gradient_tolerance;
  else if (!(parameter_tolerance >= 0 && std::isfinite(parameter_tolerance)))
    out << "parameter_tolerance must be finite and >= 0, got " << parameter_tolerance;
  else {
    ceres::LinearSolverType type;
    if (!ceres::StringToLinearSolverType(linear_solver, &type))
      out << "linear_solver '" << linear_solver
          << "' is not a Ceres linear solver (SPARSE_NORMAL_CHOLESKY, DENSE_QR, DENSE_NORMAL_CHOLESKY, CGNR, "
             "SPARSE_SCHUR, ITERATIVE_SCHUR)";
  }
  return out.str();
}

bool CeresOptions::is_valid(std::string* error) const {
  const std::string message = validate();
  if (error) *error = message;
  return message.empty();
}

namespace detail {

namespace {
void check_finite(const Eigen::MatrixXd& m, const char* what) {
  if (!m.allFinite()) throw InvalidArgument(std::string(what) + " has a NaN or infinite entry");
}
void check_shape(const Eigen::MatrixXd& m, Index rows, Index cols, const char* what) {
  if (m.rows() != rows || m.cols() != cols)
    throw InvalidArgument(std::string(what) + " must be " + std::to_string(rows) + " x " + std::to_string(cols) +
                          ", got " + std::to_string(m.rows()) + " x " + std::to_string(m.cols()));
}
}  // namespace

void check_reference_inputs(const Mesh& mesh, int coordinates, const SmoothingNorm& norm,
                            const VertexConstraints& constraints, const Eigen::MatrixXd& hard_positions,
                            const Eigen::MatrixXd& soft_positions, const Eigen::MatrixXd& start,
                            const CeresOptions& options) {
  const std::string error = options.validate();
  if (!error.empty()) throw InvalidArgument("CeresOptions: " + error);
  if (norm.element_weights().size() != mesh.element_count())
    throw InvalidArgument("the smoothing norm has " + std::to_string(norm.element_weights().size()) +
                          " elements, the energy's mesh " + std::to_string(mesh.element_count()));
  const Index n = mesh.vertex_count();
  const Index hard = static_cast<Index>(constraints.hard_vertices.size());
  const Index soft = static_cast<Index>(constraints.soft_vertices.size());
  check_shape(start, n, coordinates, "start");
  check_shape(hard_positions, hard, hard == 0 ? hard_positions.cols() : coordinates, "hard_positions");
  if (soft > 0 || soft_positions.size() > 0) check_shape(soft_positions, soft, coordinates, "soft_positions");
  if (constraints.soft_weights.size() != constraints.soft_vertices.size())
    throw InvalidArgument("constraints have " + std::to_string(soft) + " soft vertices and " +
                          std::to_string(constraints.soft_weights.size()) + " soft weights");
  check_finite(start, "start");
  check_finite(hard_positions, "hard_positions");
  check_finite(soft_positions, "soft_positions");
  std::set<Index> seen;
  for (const auto* list : {&constraints.hard_vertices, &constraints.soft_vertices})
    for (const Index v : *list) {
      if (v < 0 || v >= n)
        throw InvalidArgument("constrained vertex " + std::to_string(v) + " is out of range [0, " + std::to_string(n) +
                              ")");
      if (!seen.insert(v).second)
        throw InvalidArgument("vertex " + std::to_string(v) + " is constrained twice (hard or soft)");
    }
  for (const double w : constraints.soft_weights)
    if (!(w > 0 && std::isfinite(w))) throw InvalidArgument("soft weights must be finite and > 0, got " + std::to_string(w));
}

ceres::Solver::Options solver_options(const CeresOptions& options) {
  ceres::Solver::Options out;
  out.num_threads = options.threads;
  out.max_num_iterations = options.max_iterations;
  out.function_tolerance = options.function_tolerance;
  out.gradient_tolerance = options.gradient_tolerance;
  out.parameter_tolerance = options.parameter_tolerance;
  ceres::StringToLinearSolverType(options.linear_solver, &out.linear_solver_type);
  out.minimizer_progress_to_stdout = options.verbose;
  out.logging_type = options.verbose ? ceres::PER_MINIMIZER_ITERATION : ceres::SILENT;
  return out;
}

ReferenceResult solve_reference(ceres::Problem& problem, const CeresOptions& options,
                                const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>& parameters) {
  const ceres::Solver::Options solver = solver_options(options);
  std::string error;
  if (!solver.IsValid(&error)) throw InvalidArgument("Ceres refuses the options: " + error);
  ceres::Solver::Summary summary;
  ceres::Solve(solver, &problem, &summary);
  ReferenceResult result;
  result.converged = summary.termination_type == ceres::CONVERGENCE;
  result.positions = parameters;
  result.cost = summary.final_cost;
  result.energy = 2 * summary.final_cost;
  result.initial_cost = summary.initial_cost;
  result.iterations = static_cast<int>(summary.iterations.size()) - 1;  // iteration 0 is the start
  result.seconds = summary.total_time_in_seconds;
  result.message = summary.message;
  result.brief_report = summary.BriefReport();
  result.full_report = summary.FullReport();
  return result;
}

}  // namespace detail
}  // namespace sqe
