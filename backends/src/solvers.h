#pragma once
// Factories of the concrete backends and what the direct ones share (private to the library).
#include <string>
#include <vector>

#include "sqe/linear_solver.h"

namespace sqe {

/// Success carrying `pivot_ratio` (min D / max D, see SolverStatus::pivot_ratio) of an n x n
/// factorisation, or the "numerically singular" failure carrying it when it is at most
/// singular_pivot_threshold(options, n).
SolverStatus pivot_ratio_status(const std::string& solver, double pivot_ratio, const DirectOptions& options,
                                Eigen::Index n);

std::unique_ptr<LinearSolver> make_ldlt_solver(const SolverOptions& options);
/// The cholmod backend's option `ordering`: "auto" (the default: AMD, and nested dissection
/// instead when AMD's fill is high by CHOLMOD's own test, fl >= 500 nnz(L) and nnz(L) >= 5
/// nnz(tril A)), "default" (CHOLMOD's own choice: AMD, then METIS too under that test, the better
/// kept), "amd", "metis", "nesdis" (CHOLMOD's nested dissection on METIS's graph partitioner).
/// Throws InvalidArgument for another name.
std::unique_ptr<LinearSolver> make_cholmod_solver(const SolverOptions& options);
/// The names `ordering` accepts, and the one used when it is not given.
const std::vector<std::string>& cholmod_orderings();
extern const char* const default_cholmod_ordering;
std::unique_ptr<LinearSolver> make_cg_solver(const SolverOptions& options);
}  // namespace sqe
