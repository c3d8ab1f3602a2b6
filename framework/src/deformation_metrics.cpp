#include "sqe/deformation_metrics.h"

#include "sqe/errors.h"

namespace sqe {

std::vector<Index> flipped_triangles(const Mesh& rest, const Eigen::MatrixXd& positions) {
  if (!rest.is_planar() || positions.cols() != 2 || positions.rows() != rest.vertex_count())
    throw InvalidArgument("flipped_triangles needs a planar mesh and |V| x 2 positions");
  std::vector<Index> flipped;
  for (Index t = 0; t < rest.element_count(); ++t) {
    const Index i = rest.elements(t, 0), j = rest.elements(t, 1), k = rest.elements(t, 2);
    const double before = signed_area(rest.vertices.row(i), rest.vertices.row(j), rest.vertices.row(k));
    const double after = signed_area(positions.row(i), positions.row(j), positions.row(k));
    if ((before > 0 ? after : -after) <= 0.0) flipped.push_back(t);
  }
  return flipped;
}

}  // namespace sqe
