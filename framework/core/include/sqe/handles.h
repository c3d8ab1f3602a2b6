#pragma once
// Handles (and pins): vertices whose positions are prescribed, in the order a handle file lists them.
#include <Eigen/Core>
#include <vector>

#include "sqe/types.h"

namespace sqe {

struct HandleSet {
  std::vector<Index> vertices;  // in file order, no repeats
  Eigen::MatrixXd positions;    // |handles| x dimension
};

}  // namespace sqe
