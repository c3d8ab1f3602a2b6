#pragma once
// Handles (and pins): vertices whose positions are prescribed, in the order a handle file lists them.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "sqe/types.h"

namespace sqe {

struct HandleSet {
  std::vector<Index> vertices;  // in file order, no repeats
  Eigen::MatrixXd positions;    // |handles| x dimension
};

/// True when `handles` has one position of `dimension` coordinates per vertex (|handles| x
/// dimension; an empty set may have any width).
bool has_positions_of(const HandleSet& handles, int dimension);

/// The largest distance |positions_i - target_i| over the handles (0 without handles): how well a
/// result meets them.   positions: |V| x d, handles.positions: |handles| x d
double max_handle_residual(const Eigen::MatrixXd& positions, const HandleSet& handles);

/// Throws InvalidArgument when an energy whose kernel needs `needed` >= 2 constrained vertices
/// (similarities: ASAP, LSCM) is given targets that all coincide (to 1e-12 of their magnitude):
/// its minimiser would collapse the mesh onto that point. `what` names the constraints
/// ("handles", "pins") and `energy` the energy in the message. Does nothing for `needed` < 2 or
/// fewer than two handles (check_constraints_fix_kernel refuses too few).
void check_targets_distinct(const HandleSet& handles, int needed, const std::string& what, const std::string& energy);

}  // namespace sqe
