#include "sqe/backends/linear_solver.h"

#include <cstdlib>
#include <sstream>

#include "solvers.h"
#include "sqe/errors.h"

namespace sqe {

std::vector<std::string> linear_solver_names() {
#ifdef SQE_WITH_CHOLMOD
  return {"auto", "ldlt", "cholmod", "cg"};
#else
  return {"auto", "ldlt", "cg"};
#endif
}

std::string singular_message(const std::string& solver, double pivot_ratio) {
  std::ostringstream msg;
  msg << solver << ": matrix is numerically singular, not positive definite (Cholesky pivot ratio " << pivot_ratio
      << "); an unconstrained component, too few constraints, or a degenerate element?";
  return msg.str();
}

bool all_finite(const Eigen::MatrixXd& m) { return m.allFinite(); }

std::unique_ptr<LinearSolver> make_linear_solver(const SolverOptions& options) {
  if (!(options.singular_pivot_ratio >= 0.0 && options.singular_pivot_ratio < 1.0))
    throw InvalidArgument("singular_pivot_ratio must be in [0, 1)");
  if (options.name == "ldlt") return make_ldlt_solver(options);
#ifdef SQE_WITH_CHOLMOD
  if (options.name == "cholmod" || options.name == "auto") return make_cholmod_solver(options);
#else
  if (options.name == "auto") return make_ldlt_solver(options);
  if (options.name == "cholmod")
    throw InvalidArgument("solver 'cholmod' is not available: sqe was built with SQE_WITH_CHOLMOD=OFF");
#endif
  if (options.name == "cg") return make_cg_solver(options);
  throw InvalidArgument("unknown solver '" + options.name + "'; known solvers: " + join_names(linear_solver_names()));
}

SolverOptions parse_solver_config(const std::string& config) {
  SolverOptions options;
  const auto colon = config.find(':');
  options.name = config.substr(0, colon);
  if (colon == std::string::npos) return options;
  std::stringstream rest(config.substr(colon + 1));
  std::string item;
  while (std::getline(rest, item, ',')) {
    const auto eq = item.find('=');
    if (eq == std::string::npos) throw InvalidArgument("solver config: expected key=value, got '" + item + "'");
    const std::string key = item.substr(0, eq), value = item.substr(eq + 1);
    char* end = nullptr;
    if (key == "tolerance") {
      options.tolerance = std::strtod(value.c_str(), &end);
      if (*end || !(options.tolerance > 0)) throw InvalidArgument("solver config: bad tolerance '" + value + "'");
    } else if (key == "max_iterations") {
      options.max_iterations = static_cast<int>(std::strtol(value.c_str(), &end, 10));
      if (*end || options.max_iterations < 0) throw InvalidArgument("solver config: bad max_iterations '" + value + "'");
    } else if (key == "singular_pivot_ratio") {
      options.singular_pivot_ratio = std::strtod(value.c_str(), &end);
      if (*end) throw InvalidArgument("solver config: bad singular_pivot_ratio '" + value + "'");
    } else if (key == "preconditioner") {
      options.preconditioner = value;
    } else if (key == "warm_start") {
      if (value != "true" && value != "false") throw InvalidArgument("solver config: warm_start must be true or false");
      options.warm_start = value == "true";
    } else {
      throw InvalidArgument("solver config: unknown key '" + key +
                            "' (known: tolerance, max_iterations, preconditioner, warm_start, singular_pivot_ratio)");
    }
  }
  return options;
}

}  // namespace sqe
