#pragma once
// Parallel assembly (oneTBB) of the global operator E and target c from an Energy (eq. 13).
// Each element writes its own n rows, so the result is bit-identical for any number of threads.
#include <Eigen/Sparse>

#include "sqe/energy.h"

namespace sqe {

/// E: n|T| x d|V| (coupled) or n|T| x |V| (per-coordinate), CSR with sorted columns; rows
/// n*t .. n*t+n-1 belong to element t. Throws InvalidArgument when a local operator has the
/// wrong shape or a non-finite entry (naming the element).
RowMatrix assemble_operator(const Energy& energy);

/// c: n|T| x 1 (coupled) or n|T| x d (per-coordinate). `state`: current solution (|V| x d) or empty.
Eigen::MatrixXd assemble_target(const Energy& energy, const Eigen::MatrixXd& state = Eigen::MatrixXd());

}  // namespace sqe
