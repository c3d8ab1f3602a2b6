#include "sqe/sparse_products.h"

#include <algorithm>
#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include "sqe/errors.h"
#include "column_gather.h"
#include "residual_blocks.h"

namespace sqe {
namespace {

/// Exclusive prefix sum of counts into an outer index array (size n + 1).
void prefix_sum(const std::vector<int>& counts, int* outer) {
  outer[0] = 0;
  for (size_t i = 0; i < counts.size(); ++i) outer[i + 1] = outer[i] + counts[i];
}

using detail::kFusedColumns;
using detail::row_product;
using detail::row_products;

/// finish(i, c, (X U)(i, c)) for every entry of X U: every row by one task, its products summed
/// in storage order (Eigen's serial order).
template <class Finish>
Eigen::MatrixXd rows_times(const RowMatrix& X, const Eigen::MatrixXd& U, Finish&& finish) {
  Eigen::MatrixXd out(X.rows(), U.cols());
  const Index columns = U.cols();
  tbb::parallel_for(tbb::blocked_range<Index>(0, X.rows(), 2048), [&](const tbb::blocked_range<Index>& rows) {
    if (columns <= kFusedColumns) {  // the coordinates: X read once, not once per column
      double sum[kFusedColumns];
      for (Index i = rows.begin(); i != rows.end(); ++i) {
        row_products(X, U, i, sum);
        for (Index c = 0; c < columns; ++c) out(i, c) = finish(i, c, sum[c]);
      }
      return;
    }
    for (Index c = 0; c < columns; ++c)
      for (Index i = rows.begin(); i != rows.end(); ++i) out(i, c) = finish(i, c, row_product(X, U, i, c));
  });
  return out;
}

}  // namespace

double ordered_sum(const Eigen::VectorXd& terms) {
  double sum = 0.0;
  for (Index i = 0; i < terms.size(); ++i) sum += terms(i);
  return sum;
}

SparseMatrix weighted_gram(const std::vector<GramTerm>& terms) {
  if (terms.empty()) throw InvalidArgument("weighted_gram: no terms");
  const Index c = terms[0].rows.cols();
  std::vector<SparseMatrix> columns;  // CSC of each X: for column j, the rows that touch it
  columns.reserve(terms.size());
  for (const GramTerm& term : terms) {
    if (term.rows.cols() != c) throw InvalidArgument("weighted_gram: terms have different column counts");
    if (term.weights.size() != term.rows.rows()) throw InvalidArgument("weighted_gram: one weight per row needed");
    columns.emplace_back(term.rows);
  }
  // Visits (k, w_r x_rj x_rk) for every contribution to column j, in a fixed order.
  auto for_each_contribution = [&](Index j, auto&& visit) {
    for (size_t t = 0; t < terms.size(); ++t)
      for (SparseMatrix::InnerIterator rj(columns[t], j); rj; ++rj) {
        const double scale = terms[t].weights(rj.row()) * rj.value();
        for (RowMatrix::InnerIterator k(terms[t].rows, rj.row()); k; ++k) visit(k.col(), scale * k.value());
      }
  };
  return detail::gather_columns(c, for_each_contribution);
}

RowMatrix facet_differences(const InteriorFacets& facets, const RowMatrix& X, int n) {
  const Index rows = static_cast<Index>(n) * facets.count();
  // Merge of two sorted rows: count, then fill.
  auto merge = [&](Index r, bool fill, int* inner, double* values) {
    const Index e = r / n, a = r % n;
    RowMatrix::InnerIterator p(X, n * facets.left(e) + a), q(X, n * facets.right(e) + a);
    int count = 0;
    while (p || q) {
      Index col;
      double v;
      if (q && (!p || q.col() < p.col())) {
        col = q.col();
        v = -q.value();
        ++q;
      } else if (p && (!q || p.col() < q.col())) {
        col = p.col();
        v = p.value();
        ++p;
      } else {
        col = p.col();
        v = p.value() - q.value();
        ++p;
        ++q;
      }
      if (fill) {
        inner[count] = static_cast<int>(col);
        values[count] = v;
      }
      ++count;
    }
    return count;
  };
  std::vector<int> counts(rows);
  tbb::parallel_for(tbb::blocked_range<Index>(0, rows), [&](const tbb::blocked_range<Index>& range) {
    for (Index r = range.begin(); r != range.end(); ++r) counts[r] = merge(r, false, nullptr, nullptr);
  });
  RowMatrix result(rows, X.cols());
  std::vector<int> outer(rows + 1);
  prefix_sum(counts, outer.data());
  result.resizeNonZeros(outer[rows]);
  std::copy(outer.begin(), outer.end(), result.outerIndexPtr());
  tbb::parallel_for(tbb::blocked_range<Index>(0, rows), [&](const tbb::blocked_range<Index>& range) {
    for (Index r = range.begin(); r != range.end(); ++r)
      merge(r, true, result.innerIndexPtr() + outer[r], result.valuePtr() + outer[r]);
  });
  return result;
}

SparseMatrix kron_identity(const SparseMatrix& m, int n) {
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(static_cast<size_t>(m.nonZeros()) * n);
  for (Index col = 0; col < m.outerSize(); ++col)
    for (SparseMatrix::InnerIterator it(m, col); it; ++it)
      for (int a = 0; a < n; ++a) entries.emplace_back(n * it.row() + a, n * it.col() + a, it.value());
  SparseMatrix result(n * m.rows(), n * m.cols());
  result.setFromTriplets(entries.begin(), entries.end());
  return result;
}

RowMatrix stack_rows(const RowMatrix& top, const RowMatrix& bottom) {
  if (top.cols() != bottom.cols()) throw InvalidArgument("stack_rows: column counts differ");
  RowMatrix result(top.rows() + bottom.rows(), top.cols());
  result.resizeNonZeros(top.nonZeros() + bottom.nonZeros());
  std::copy(top.innerIndexPtr(), top.innerIndexPtr() + top.nonZeros(), result.innerIndexPtr());
  std::copy(top.valuePtr(), top.valuePtr() + top.nonZeros(), result.valuePtr());
  std::copy(bottom.innerIndexPtr(), bottom.innerIndexPtr() + bottom.nonZeros(), result.innerIndexPtr() + top.nonZeros());
  std::copy(bottom.valuePtr(), bottom.valuePtr() + bottom.nonZeros(), result.valuePtr() + top.nonZeros());
  int* outer = result.outerIndexPtr();
  for (Index r = 0; r <= top.rows(); ++r) outer[r] = top.outerIndexPtr()[r];
  for (Index r = 1; r <= bottom.rows(); ++r)
    outer[top.rows() + r] = static_cast<int>(top.nonZeros()) + bottom.outerIndexPtr()[r];
  return result;
}

Eigen::MatrixXd product_minus(const RowMatrix& X, const Eigen::MatrixXd& U, const Eigen::MatrixXd& C) {
  if (U.rows() != X.cols() || C.rows() != X.rows() || C.cols() != U.cols())
    throw InvalidArgument("product_minus: X is " + std::to_string(X.rows()) + " x " + std::to_string(X.cols()) + ", U " +
                          std::to_string(U.rows()) + " x " + std::to_string(U.cols()) + ", C " + std::to_string(C.rows()) +
                          " x " + std::to_string(C.cols()));
  return rows_times(X, U, [&](Index i, Index c, double sum) { return sum - C(i, c); });
}

Eigen::VectorXd weighted_residual_block_norms(const RowMatrix& X, const Eigen::MatrixXd& U, const Eigen::MatrixXd& C,
                                              const Eigen::VectorXd& w, int n) {
  if (n < 1 || U.rows() != X.cols() || C.rows() != X.rows() || C.cols() != U.cols() || X.rows() != n * w.size())
    throw InvalidArgument("weighted_residual_block_norms: X is " + std::to_string(X.rows()) + " x " +
                          std::to_string(X.cols()) + ", U " + std::to_string(U.rows()) + " x " + std::to_string(U.cols()) +
                          ", C " + std::to_string(C.rows()) + " x " + std::to_string(C.cols()) + ", " +
                          std::to_string(w.size()) + " blocks of " + std::to_string(n) + " rows");
  Eigen::VectorXd out(w.size());
  tbb::parallel_for(tbb::blocked_range<Index>(0, w.size(), 2048), [&](const tbb::blocked_range<Index>& blocks) {
    for (Index b = blocks.begin(); b != blocks.end(); ++b)
      out(b) = detail::weighted_block_residual(X, U, b, n, w(b), [&](int a, Index c) { return C(n * b + a, c); });
  });
  return out;
}

Eigen::MatrixXd times(const RowMatrix& X, const Eigen::MatrixXd& U) {
  if (U.rows() != X.cols())
    throw InvalidArgument("times: X is " + std::to_string(X.rows()) + " x " + std::to_string(X.cols()) + ", U " +
                          std::to_string(U.rows()) + " x " + std::to_string(U.cols()));
  return rows_times(X, U, [](Index, Index, double sum) { return sum; });
}

Eigen::MatrixXd transpose_times(const RowMatrix& X, const Eigen::MatrixXd& Y) {
  if (Y.rows() != X.rows())
    throw InvalidArgument("transpose_times: X has " + std::to_string(X.rows()) + " rows, Y " + std::to_string(Y.rows()));
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(X.cols(), Y.cols());
  const int* outer = X.outerIndexPtr();
  const int* inner = X.innerIndexPtr();
  const double* value = X.valuePtr();
  tbb::parallel_for(tbb::blocked_range<Index>(0, Y.cols(), 1), [&](const tbb::blocked_range<Index>& columns) {
    for (Index c = columns.begin(); c != columns.end(); ++c) {
      double* column = out.col(c).data();
      for (Index j = 0; j < X.rows(); ++j) {
        const double y = Y(j, c);
        for (int q = outer[j]; q < outer[j + 1]; ++q) column[inner[q]] += value[q] * y;
      }
    }
  });
  return out;
}

}  // namespace sqe
