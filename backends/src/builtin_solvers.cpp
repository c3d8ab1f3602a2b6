#include "sqe/backends/builtin_solvers.h"

#include <mutex>
#include <sstream>
#include <vector>

#include "solvers.h"
#include "sqe/element_partitioner.h"
#include "sqe/errors.h"
#include "petsc_module.h"  // the petsc config keys, in every build
#if defined(SQE_PETSC_MODULE_FILE)
#include "petsc_module_loader.h"
#elif defined(SQE_WITH_PETSC)
#include "sqe/backends/petsc_solver.h"
#endif

namespace sqe {

const std::vector<std::string>& cholmod_orderings() {
  static const std::vector<std::string> names = {"auto", "default", "amd", "metis", "nesdis"};
  return names;
}


bool register_builtin_solvers() {
  static std::once_flag once;
  std::call_once(once, [] {
#ifdef SQE_WITH_CHOLMOD
    register_linear_solver("auto", make_cholmod_solver, {"ordering", "split"});
#else
    register_linear_solver("auto", make_ldlt_solver);
#endif
    register_linear_solver("ldlt", make_ldlt_solver);
#ifdef SQE_WITH_CHOLMOD
    register_linear_solver("cholmod", make_cholmod_solver, {"ordering", "split"});
#else
    register_linear_solver("cholmod", [](const SolverOptions&) -> std::unique_ptr<LinearSolver> {
      throw InvalidArgument("solver 'cholmod' is not available: sqe was built with SQE_WITH_CHOLMOD=OFF");
    });
#endif
    register_linear_solver("cg", make_cg_solver);
#if defined(SQE_PETSC_MODULE_FILE)
    // Loaded when first asked for (petsc_module_loader.h): its partitioner, named by what this
    // PETSc has, is declared then; until then one that loads the module and asks it.
    register_linear_solver("petsc", [](const SolverOptions& options) { return petsc_backend_module().make_solver(options); },
                           petsc_config_keys());
    set_linear_solver_processes("petsc", [] { return petsc_backend_module().processes(); });
    set_element_partitioner("petsc", {"petsc", [](const DualGraph& graph, int parts) {
                                        const ElementPartitioner loaded = petsc_backend_module().partitioner();
                                        if (!loaded.partition) return std::vector<int>();
                                        return loaded.partition(graph, parts);
                                      }});
#elif defined(SQE_WITH_PETSC)
    register_linear_solver("petsc", make_petsc_solver, petsc_option_keys());
    set_linear_solver_processes("petsc", petsc_processes);
    set_element_partitioner("petsc", petsc_element_partitioner());
#else
    register_linear_solver("petsc", [](const SolverOptions&) -> std::unique_ptr<LinearSolver> {
      throw InvalidArgument("solver 'petsc' is not available: sqe was built without PETSc (SQE_WITH_PETSC=OFF or PETSc not found)");
    }, petsc_config_keys());
#endif
  });
  return true;
}

SolverStatus pivot_ratio_status(const std::string& solver, double pivot_ratio, const DirectOptions& options,
                                Eigen::Index n) {
  SolverStatus status;
  const double threshold = singular_pivot_threshold(options, n);
  if (threshold > 0.0 && !(pivot_ratio > threshold)) {
    std::ostringstream msg;
    msg << solver << ": matrix is numerically singular, not positive definite (pivot ratio min D / max D "
        << pivot_ratio << ", at most " << threshold
        << "); an unconstrained component, too few constraints, or a degenerate element?";
    status = SolverStatus::failure(msg.str());
  }
  status.pivot_ratio = pivot_ratio;
  return status;
}

}  // namespace sqe
