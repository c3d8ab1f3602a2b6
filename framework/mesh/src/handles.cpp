#include "sqe/handles.h"

#include <algorithm>
#include <sstream>

#include "sqe/errors.h"

namespace sqe {

bool has_positions_of(const HandleSet& handles, int dimension) {
  return handles.positions.rows() == static_cast<Index>(handles.vertices.size()) &&
         (handles.positions.size() == 0 || handles.positions.cols() == dimension);
}

double max_handle_residual(const Eigen::MatrixXd& positions, const HandleSet& handles) {
  double largest = 0.0;
  for (size_t h = 0; h < handles.vertices.size(); ++h)
    largest = std::max(largest, (positions.row(handles.vertices[h]) - handles.positions.row(static_cast<Index>(h))).norm());
  return largest;
}

void check_targets_distinct(const HandleSet& handles, int needed, const std::string& what, const std::string& energy) {
  if (needed < 2 || handles.positions.rows() < 2) return;  // too few: check_constraints_fix_kernel says so
  const Eigen::RowVectorXd first = handles.positions.row(0);
  double spread = 0.0, magnitude = first.norm();
  for (Index i = 1; i < handles.positions.rows(); ++i) {
    spread = std::max(spread, (handles.positions.row(i) - first).norm());
    magnitude = std::max(magnitude, handles.positions.row(i).norm());
  }
  if (spread > 1e-12 * magnitude) return;
  std::ostringstream msg;
  msg << "the " << handles.positions.rows() << " " << what << " all have the same target (";
  for (Index c = 0; c < first.size(); ++c) msg << (c ? ", " : "") << first(c);
  msg << "): " << energy << " needs " << needed << " distinct targets (with coincident ones it collapses the mesh to a point)";
  throw InvalidArgument(msg.str());
}

}  // namespace sqe
