#pragma once
// Factories of the concrete backends (private to the library).
#include "sqe/backends/linear_solver.h"

namespace sqe {
std::unique_ptr<LinearSolver> make_ldlt_solver();
std::unique_ptr<LinearSolver> make_cholmod_solver();
std::unique_ptr<LinearSolver> make_cg_solver(const SolverOptions& options);
}  // namespace sqe
