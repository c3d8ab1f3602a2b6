#pragma once
// Factories of the concrete backends and what the direct ones share (private to the library).
#include <string>

#include "sqe/linear_solver.h"

namespace sqe {

/// Success carrying `pivot_ratio` (min D / max D, see SolverStatus::pivot_ratio) of an n x n
/// factorisation, or the "numerically singular" failure carrying it when it is at most
/// singular_pivot_threshold(options, n).
SolverStatus pivot_ratio_status(const std::string& solver, double pivot_ratio, const DirectOptions& options,
                                Eigen::Index n);

std::unique_ptr<LinearSolver> make_ldlt_solver(const SolverOptions& options);
std::unique_ptr<LinearSolver> make_cholmod_solver(const SolverOptions& options);
std::unique_ptr<LinearSolver> make_cg_solver(const SolverOptions& options);
}  // namespace sqe
