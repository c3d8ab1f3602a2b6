#include "sqe/energies/tikhonov.h"

#include "sqe/errors.h"
#include "sqe/gradient_operator.h"
#include "sqe/smoothing_norm.h"
#include "sqe/sparse_products.h"

namespace sqe {

std::vector<std::string> regularizer_names() {
  return {"energy-smoothness", "none", "tikhonov-u1", "tikhonov-u2", "tikhonov-d1", "tikhonov-d2", "tikhonov-identity"};
}

TikhonovRegularizer parse_tikhonov(const std::string& name) {
  if (name == "tikhonov-u1") return {TikhonovOperator::gradient, false};
  if (name == "tikhonov-u2") return {TikhonovOperator::laplacian, false};
  if (name == "tikhonov-d1") return {TikhonovOperator::gradient, true};
  if (name == "tikhonov-d2") return {TikhonovOperator::laplacian, true};
  if (name == "tikhonov-identity") return {TikhonovOperator::identity, false};
  throw InvalidArgument("unknown regularizer '" + name + "'; known regularizers: " + join_names(regularizer_names()));
}

namespace {

Eigen::VectorXd lumped_vertex_areas(const Mesh& mesh) {
  const Eigen::VectorXd measure = element_measures(mesh);
  Eigen::VectorXd area = Eigen::VectorXd::Zero(mesh.vertex_count());
  for (Index t = 0; t < mesh.element_count(); ++t)
    for (int a = 0; a < mesh.simplex_size(); ++a) area(mesh.elements(t, a)) += measure(t) / mesh.simplex_size();
  return area;
}

}  // namespace

ExtraRows tikhonov_rows(const Energy& energy, const TikhonovRegularizer& regularizer, double beta) {
  check_beta(beta);
  const Mesh& mesh = energy.mesh();
  const int d = energy.coordinates();
  RowMatrix gamma;  // per-coordinate operator: rows x |V|
  Eigen::VectorXd weights;
  switch (regularizer.op) {
    case TikhonovOperator::identity: {
      gamma.resize(mesh.vertex_count(), mesh.vertex_count());
      gamma.setIdentity();
      weights = lumped_vertex_areas(mesh);
      break;
    }
    case TikhonovOperator::gradient: {
      gamma = gradient_operator(mesh);
      const Eigen::VectorXd area = element_measures(mesh);
      const int m = mesh.dimension();
      weights.resize(gamma.rows());
      for (Index r = 0; r < gamma.rows(); ++r) weights(r) = area(r / m);
      break;
    }
    case TikhonovOperator::laplacian: {
      const RowMatrix G = gradient_operator(mesh);
      const Eigen::VectorXd area = element_measures(mesh);
      const int m = mesh.dimension();
      Eigen::VectorXd row_area(G.rows());
      for (Index r = 0; r < G.rows(); ++r) row_area(r) = area(r / m);
      const RowMatrix stiffness = RowMatrix(G.transpose() * (row_area.asDiagonal() * G));  // cotan L
      weights = lumped_vertex_areas(mesh);
      gamma = weights.cwiseInverse().asDiagonal() * stiffness;  // M^-1 L
      break;
    }
  }
  ExtraRows extra;
  extra.scale = beta / (1.0 - beta);
  const Eigen::MatrixXd rest = mesh.vertices.leftCols(d);  // x, for the displacement variants
  if (energy.form() == EnergyForm::coupled) {
    extra.rows = RowMatrix(kron_identity(SparseMatrix(gamma), d));  // unknown d*i + c, rows d*r + c
    extra.weights.resize(d * weights.size());
    for (Index r = 0; r < weights.size(); ++r) extra.weights.segment(d * r, d).setConstant(weights(r));
    extra.target = Eigen::MatrixXd::Zero(extra.rows.rows(), 1);
    if (regularizer.on_displacement) {
      Eigen::VectorXd x(d * mesh.vertex_count());
      for (Index v = 0; v < mesh.vertex_count(); ++v)
        for (int c = 0; c < d; ++c) x(d * v + c) = rest(v, c);
      extra.target.col(0) = extra.rows * x;
    }
  } else {
    extra.rows = gamma;
    extra.weights = weights;
    extra.target = regularizer.on_displacement ? Eigen::MatrixXd(gamma * rest) : Eigen::MatrixXd::Zero(gamma.rows(), d);
  }
  return extra;
}

}  // namespace sqe
