#pragma once
// Factories of the concrete backends and what the direct ones share (private to the library).
#include <string>

#include "sqe/linear_solver.h"

namespace sqe {

/// The failure status of a factorisation whose pivot ratio (min D / max D, see
/// SolverStatus::pivot_ratio) is at most the threshold, carrying the ratio.
SolverStatus singular_status(const std::string& solver, double pivot_ratio, double threshold);

/// Success carrying `pivot_ratio`, or singular_status when it is at most `threshold` (> 0).
SolverStatus pivot_ratio_status(const std::string& solver, double pivot_ratio, double threshold);

std::unique_ptr<LinearSolver> make_ldlt_solver(const SolverOptions& options);
std::unique_ptr<LinearSolver> make_cholmod_solver(const SolverOptions& options);
std::unique_ptr<LinearSolver> make_cg_solver(const SolverOptions& options);
}  // namespace sqe
