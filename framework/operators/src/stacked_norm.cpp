#include "sqe/stacked_norm.h"

#include "sqe/errors.h"
#include "sqe/sparse_products.h"

namespace sqe {

StackedNorm::StackedNorm(const Norm& top, Index top_rows, Eigen::VectorXd bottom_weights)
    : Norm(top.mesh_fingerprint()), top_(top), top_rows_(top_rows), bottom_(std::move(bottom_weights)) {
  if ((bottom_.array() < 0.0).any() || !bottom_.allFinite()) throw InvalidArgument("extra row weights must be finite and >= 0");
}

Eigen::MatrixXd StackedNorm::apply(const Eigen::MatrixXd& r) const {
  if (r.rows() != sites()) throw InvalidArgument("stacked residual has the wrong number of rows");
  Eigen::MatrixXd out(r.rows(), r.cols());
  out.topRows(top_rows_) = top_.apply(r.topRows(top_rows_));
  out.bottomRows(bottom_.size()) = bottom_.asDiagonal() * r.bottomRows(bottom_.size());
  return out;
}

double StackedNorm::squared_norm(const Eigen::MatrixXd& r) const {
  if (r.rows() != sites()) throw InvalidArgument("stacked residual has the wrong number of rows");
  return top_.squared_norm(r.topRows(top_rows_)) +
         (bottom_.asDiagonal() * r.bottomRows(bottom_.size())).cwiseProduct(r.bottomRows(bottom_.size())).sum();
}

SparseMatrix StackedNorm::normal_matrix(const RowMatrix& E) const {
  if (E.rows() != sites()) throw InvalidArgument("stacked operator has the wrong number of rows");
  const RowMatrix top = E.topRows(top_rows_);
  const RowMatrix bottom = E.bottomRows(bottom_.size());
  return top_.normal_matrix(top) + weighted_gram({{bottom, bottom_}});
}

SparseMatrix StackedNorm::matrix(int) const { throw InvalidArgument("a stacked norm has no single matrix W_n"); }

}  // namespace sqe
