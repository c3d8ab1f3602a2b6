#include "sqe/apps/volume_metrics.h"

#include <Eigen/LU>
#include <Eigen/SVD>
#include <limits>

#include "sqe/errors.h"
#include "sqe/gradient_operator.h"

namespace sqe {
namespace {

void check_shapes(const Mesh& rest, const Eigen::MatrixXd& positions, const char* what) {
  if (!rest.is_tetrahedral() || rest.dimension() != 3 || positions.cols() != 3 || positions.rows() != rest.vertex_count())
    throw InvalidArgument(std::string(what) + " needs a tetrahedral mesh and |V| x 3 positions");
}

double signed_volume_of(const Mesh& rest, const Eigen::MatrixXd& p, Index t) {
  return signed_volume(p.row(rest.elements(t, 0)).transpose(), p.row(rest.elements(t, 1)).transpose(),
                       p.row(rest.elements(t, 2)).transpose(), p.row(rest.elements(t, 3)).transpose());
}

}  // namespace

std::vector<Index> inverted_tets(const Mesh& rest, const Eigen::MatrixXd& positions) {
  check_shapes(rest, positions, "inverted_tets");
  std::vector<Index> inverted;
  for (Index t = 0; t < rest.element_count(); ++t) {
    const double before = signed_volume_of(rest, rest.vertices, t), after = signed_volume_of(rest, positions, t);
    if ((before > 0 ? after : -after) <= 0.0) inverted.push_back(t);
  }
  return inverted;
}

VolumeQuality volume_quality(const Mesh& rest, const Eigen::MatrixXd& positions) {
  check_shapes(rest, positions, "volume_quality");
  const ElementGradients gradients(rest);
  const Index n = rest.element_count();
  VolumeQuality q;
  q.inverted = inverted_tets(rest, positions);
  q.isometric_per_element.resize(n);
  q.conformal_per_element.resize(n);
  q.volume_ratio.resize(n);
  const double inf = std::numeric_limits<double>::infinity();
  for (Index t = 0; t < n; ++t) {
    Eigen::Matrix<double, 4, 3> U;
    for (int j = 0; j < 4; ++j) U.row(j) = positions.row(rest.elements(t, j));
    const Eigen::Matrix3d F = gradients.fixed<3, 4>(t) * U;
    const Eigen::Vector3d sigma = Eigen::JacobiSVD<Eigen::Matrix3d>(F).singularValues();
    q.isometric_per_element(t) = sigma(2) > 0 ? std::max(sigma(0), 1.0 / sigma(2)) : inf;
    q.conformal_per_element(t) = sigma(2) > 0 ? sigma(0) / sigma(2) : inf;
    q.volume_ratio(t) = F.determinant();  // G_t maps the rest tet to the unit one: det F = V'/V
  }
  const Eigen::VectorXd volume = element_measures(rest).cwiseAbs();
  q.isometric = summarize(q.isometric_per_element, volume);
  q.conformal = summarize(q.conformal_per_element, volume);
  q.volume = summarize(q.volume_ratio, volume);
  return q;
}

}  // namespace sqe
