#pragma once
// Factories of the concrete backends (private to the library).
#include "sqe/linear_solver.h"

#include <string>

namespace sqe {

std::string singular_message(const std::string& solver, double pivot_ratio);
std::unique_ptr<LinearSolver> make_ldlt_solver(const SolverOptions& options);
std::unique_ptr<LinearSolver> make_cholmod_solver(const SolverOptions& options);
std::unique_ptr<LinearSolver> make_cg_solver(const SolverOptions& options);
}  // namespace sqe
