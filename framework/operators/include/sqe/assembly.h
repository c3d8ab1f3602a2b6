#pragma once
// Parallel assembly (oneTBB) of the global operator E and target c from an Energy (eq. 13).
// Each element writes its own n rows, so the result is bit-identical for any number of threads.
#include <Eigen/Sparse>
#include <vector>

#include "sqe/energy.h"

namespace sqe {

/// E: n|T| x d|V| (coupled) or n|T| x |V| (per-coordinate), CSR with sorted columns; rows
/// n*t .. n*t+n-1 belong to element t. Throws InvalidArgument when a local operator has the
/// wrong shape or a non-finite entry (naming the element).
/// `sites` (|sites| entries, or null: every site): only the rows of the sites marked 1 are
/// written, the others are empty (a process's part of a partitioned mesh, MeshPart::assembled).
RowMatrix assemble_operator(const Energy& energy, const std::vector<char>* sites = nullptr);

/// c: n|T| x 1 (coupled) or n|T| x d (per-coordinate). `state`: current solution (|V| x d) or empty.
/// `sites` as in assemble_operator: the rows of the other sites are zero (their targets not computed).
Eigen::MatrixXd assemble_target(const Energy& energy, const Eigen::MatrixXd& state = Eigen::MatrixXd(),
                                const std::vector<char>* sites = nullptr);

/// assemble_target(energy, state), and in the same pass over the sites the weighted squared
/// residual of `unknowns` against those targets, site by site:
///   site_norms(s) = w_s |E_s u - c_s|^2   (E_s: rows n s .. n s + n - 1 of E),
/// bit for bit weighted_residual_block_norms(E, unknowns, c, weights, n) without reading c back
/// (the energy a local/global iteration's stopping rule needs, from the local step).
/// E: n|sites| x unknown_count(energy), unknowns: unknown_count x target_columns, weights:
/// |sites|. Throws InvalidArgument for other shapes, and as assemble_target.
Eigen::MatrixXd assemble_target_and_residual_norms(const Energy& energy, const Eigen::MatrixXd& state,
                                                   const RowMatrix& E, const Eigen::MatrixXd& unknowns,
                                                   const Eigen::VectorXd& weights, Eigen::VectorXd& site_norms);

}  // namespace sqe
