#pragma once
// Quality measures of planar deformations.
#include <vector>

#include "sqe/mesh.h"

namespace sqe {

/// Triangles whose deformed signed area is non-positive relative to the orientation of the rest
/// triangle (sign(rest area) * deformed area <= 0). `positions`: |V| x 2.
std::vector<Index> flipped_triangles(const Mesh& rest, const Eigen::MatrixXd& positions);

}  // namespace sqe
