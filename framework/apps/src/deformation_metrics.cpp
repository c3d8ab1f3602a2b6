#include "sqe/apps/deformation_metrics.h"

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <limits>

#include "sqe/errors.h"
#include "sqe/gradient_operator.h"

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

std::vector<Index> surface_flipped_triangles(const Mesh& rest, const Eigen::MatrixXd& positions) {
  if (rest.dimension() != 3 || rest.simplex_size() != 3 || positions.cols() != 3 || positions.rows() != rest.vertex_count())
    throw InvalidArgument("surface_flipped_triangles needs a surface and |V| x 3 positions");
  std::vector<Index> flipped;
  for (Index t = 0; t < rest.element_count(); ++t) {
    auto normal = [&](const Eigen::MatrixXd& p) {
      const Eigen::Vector3d a = p.row(rest.elements(t, 0)), b = p.row(rest.elements(t, 1)), c = p.row(rest.elements(t, 2));
      return Eigen::Vector3d((b - a).cross(c - a));
    };
    if (normal(positions).dot(normal(rest.vertices)) <= 0.0) flipped.push_back(t);
  }
  return flipped;
}

Summary summarize(const Eigen::VectorXd& values, const Eigen::VectorXd& weights) {
  Summary s;
  if (values.size() == 0) return s;
  s.min = values.minCoeff();
  s.max = values.maxCoeff();
  s.mean = values.cwiseProduct(weights).sum() / weights.sum();
  return s;
}

namespace {

/// sigma1 / sigma2 and max(sigma1, 1 / sigma2) of singular values sigma1 >= sigma2 (inf for a
/// degenerate or collapsed image).
double conformal_of(const Eigen::Vector2d& sigma) {
  return sigma(1) > 0 ? sigma(0) / sigma(1) : std::numeric_limits<double>::infinity();
}
double isometric_of(const Eigen::Vector2d& sigma) {
  return sigma(1) > 0 ? std::max(sigma(0), 1.0 / sigma(1)) : std::numeric_limits<double>::infinity();
}

/// The area-weighted summaries of the per-element measures.
void summarize_distortion(const Mesh& rest, PlanarDistortion& d) {
  const Eigen::VectorXd area = element_measures(rest);
  d.conformal = summarize(d.conformal_per_element, area);
  d.isometric = summarize(d.isometric_per_element, area);
}

}  // namespace

PlanarDistortion planar_distortion(const Mesh& rest, const Eigen::MatrixXd& positions) {
  if (!rest.is_planar() || positions.cols() != 2 || positions.rows() != rest.vertex_count())
    throw InvalidArgument("planar_distortion needs a planar mesh and |V| x 2 positions");
  PlanarDistortion d;
  d.conformal_per_element.resize(rest.element_count());
  d.isometric_per_element.resize(rest.element_count());
  for (Index t = 0; t < rest.element_count(); ++t) {
    Eigen::Matrix<double, 3, 2> U;
    for (int j = 0; j < 3; ++j) U.row(j) = positions.row(rest.elements(t, j));
    Eigen::Matrix<double, 3, 4> gradient;
    element_gradient_into(rest, t, gradient);
    const Eigen::Matrix2d F = gradient.topLeftCorner<2, 3>() * U;
    const Eigen::Vector2d sigma = Eigen::JacobiSVD<Eigen::Matrix2d>(F).singularValues();
    d.conformal_per_element(t) = conformal_of(sigma);
    d.isometric_per_element(t) = isometric_of(sigma);
  }
  summarize_distortion(rest, d);
  return d;
}

PlanarDistortion surface_distortion(const Mesh& rest, const Eigen::MatrixXd& positions) {
  if (rest.dimension() != 3 || rest.simplex_size() != 3 || positions.cols() != 3 || positions.rows() != rest.vertex_count())
    throw InvalidArgument("surface_distortion needs a surface and |V| x 3 positions");
  PlanarDistortion d;
  d.conformal_per_element.resize(rest.element_count());
  d.isometric_per_element.resize(rest.element_count());
  for (Index t = 0; t < rest.element_count(); ++t) {
    auto edges = [&](const Eigen::MatrixXd& p) {
      Eigen::Matrix<double, 3, 2> e;
      const Eigen::Vector3d a = p.row(rest.elements(t, 0));
      e.col(0) = Eigen::Vector3d(p.row(rest.elements(t, 1))) - a;
      e.col(1) = Eigen::Vector3d(p.row(rest.elements(t, 2))) - a;
      return e;
    };
    const Eigen::Matrix<double, 3, 2> before = edges(rest.vertices), after = edges(positions);
    // The rest edges in an orthonormal frame of their plane: upper triangular R.
    const double length = before.col(0).norm();
    const Eigen::Vector3d x = before.col(0) / length;
    const Eigen::Vector3d y = (before.col(1) - before.col(1).dot(x) * x).normalized();
    Eigen::Matrix2d R;
    R << length, before.col(1).dot(x), 0.0, before.col(1).dot(y);
    const Eigen::Matrix<double, 3, 2> F = after * R.inverse();
    const Eigen::Vector2d sigma = Eigen::JacobiSVD<Eigen::Matrix<double, 3, 2>>(F).singularValues();
    d.conformal_per_element(t) = conformal_of(sigma);
    d.isometric_per_element(t) = isometric_of(sigma);
  }
  summarize_distortion(rest, d);
  return d;
}

}  // namespace sqe
