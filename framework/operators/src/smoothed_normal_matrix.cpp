#include "sqe/smoothed_normal_matrix.h"

#include <algorithm>
#include <string>
#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include "sqe/errors.h"
#include "bucket_sort.h"
#include "column_gather.h"

namespace sqe {

ElementFacets element_facets(const InteriorFacets& facets, Index elements) {
  // The first facet naming an element out of range, found in parallel (count: none).
  const Index count = facets.count();
  const Index bad = tbb::parallel_reduce(
      tbb::blocked_range<Index>(0, count, 16384), count,
      [&](const tbb::blocked_range<Index>& range, Index first) {
        for (Index e = range.begin(); e != range.end() && e < first; ++e)
          if (facets.left(e) < 0 || facets.left(e) >= elements || facets.right(e) < 0 || facets.right(e) >= elements)
            return e;
        return first;
      },
      [](Index a, Index b) { return std::min(a, b); });
  if (bad < count)
    throw InvalidArgument("element_facets: facet " + std::to_string(bad) + " names an element out of range [0, " +
                          std::to_string(elements) + ")");
  // Each facet into the buckets of its two elements; a bucket's facets sorted: facet order.
  detail::Buckets<int> around = detail::bucket_sort<int>(elements, facets.count(), [&](Index e, const auto& put) {
    put(facets.left(e), static_cast<int>(e));
    put(facets.right(e), static_cast<int>(e));
  });
  return {std::move(around.start), std::move(around.values)};
}

ElementCouplings element_couplings(const InteriorFacets& facets, Index elements, const Eigen::VectorXd& facet_couplings) {
  return element_couplings(facets, element_facets(facets, elements), facet_couplings);
}

ElementCouplings element_couplings(const InteriorFacets& facets, const ElementFacets& around,
                                   const Eigen::VectorXd& facet_couplings) {
  if (facet_couplings.size() != facets.count() || around.facet.size() != 2 * static_cast<size_t>(facets.count()))
    throw InvalidArgument("element_couplings: " + std::to_string(facet_couplings.size()) + " couplings and " +
                          std::to_string(around.facet.size()) + " element facets for " + std::to_string(facets.count()) +
                          " interior facets");
  const Index elements = static_cast<Index>(around.outer.size()) - 1;
  ElementCouplings result;
  result.outer = around.outer;
  result.neighbour.resize(around.facet.size());
  result.coupling.resize(around.facet.size());
  tbb::parallel_for(tbb::blocked_range<Index>(0, elements, 8192), [&](const tbb::blocked_range<Index>& range) {
    for (Index t = range.begin(); t != range.end(); ++t)
      for (int q = result.outer[t]; q < result.outer[t + 1]; ++q) {  // in facet order
        const Index e = around.facet[q];
        result.neighbour[q] = facets.left(e) == t ? facets.right(e) : facets.left(e);
        result.coupling[q] = facet_couplings(e);
      }
  });
  return result;
}

SmoothedNormalMatrix::SmoothedNormalMatrix(int n, Eigen::VectorXd diagonal, const ElementCouplings& couplings)
    : n_(n), diagonal_(std::move(diagonal)), couplings_(couplings) {
  if (n < 1) throw InvalidArgument("SmoothedNormalMatrix: n must be >= 1, got " + std::to_string(n));
  if (couplings.outer.size() != static_cast<size_t>(diagonal_.size()) + 1)
    throw InvalidArgument("SmoothedNormalMatrix: " + std::to_string(diagonal_.size()) + " diagonal entries but couplings of " +
                          std::to_string(couplings.outer.size() - 1) + " elements");
}

template <class Visit>
void SmoothedNormalMatrix::for_each_contribution(const RowMatrix& E, Index j, Visit&& visit) const {
  const double* e_values = E.valuePtr();
  const int* e_outer = E.outerIndexPtr();
  const int* e_inner = E.innerIndexPtr();
  auto visit_row = [&](Index row, double scale) {
    for (int q = e_outer[row]; q < e_outer[row + 1]; ++q) visit(e_inner[q], scale * e_values[q]);
  };
  for (int p = csc_outer_[j]; p < csc_outer_[j + 1]; ++p) {
    const Index row = csc_row_[p];
    const double value = e_values[csc_source_[p]];
    const Index t = row / n_, a = row - n_ * t;
    visit_row(row, diagonal_(t) * value);
    for (int q = couplings_.outer[t]; q < couplings_.outer[t + 1]; ++q)
      visit_row(static_cast<Index>(n_) * couplings_.neighbour[q] + a, -couplings_.coupling[q] * value);
  }
}

SparseMatrix SmoothedNormalMatrix::build(const RowMatrix& E) {
  if (E.rows() != n_ * diagonal_.size())
    throw InvalidArgument("SmoothedNormalMatrix: E has " + std::to_string(E.rows()) + " rows, expected " +
                          std::to_string(n_ * diagonal_.size()));
  if (!E.isCompressed()) throw InvalidArgument("SmoothedNormalMatrix: E must be compressed");
  rows_ = E.rows();
  cols_ = E.cols();
  const Index c = cols_;
  const int nnz = static_cast<int>(E.nonZeros());
  e_outer_.assign(E.outerIndexPtr(), E.outerIndexPtr() + rows_ + 1);
  e_inner_.assign(E.innerIndexPtr(), E.innerIndexPtr() + nnz);
  // E's columns: a counting sort of its entries by column, rows increasing within a column.
  csc_outer_.assign(static_cast<size_t>(c) + 1, 0);
  for (int q = 0; q < nnz; ++q) ++csc_outer_[e_inner_[q] + 1];
  for (Index j = 0; j < c; ++j) csc_outer_[j + 1] += csc_outer_[j];
  csc_row_.resize(nnz);
  csc_source_.resize(nnz);
  {
    std::vector<int> next(csc_outer_.begin(), csc_outer_.end() - 1);
    for (Index row = 0; row < rows_; ++row)
      for (int q = e_outer_[row]; q < e_outer_[row + 1]; ++q) {
        const int slot = next[e_inner_[q]]++;
        csc_row_[slot] = static_cast<int>(row);
        csc_source_[slot] = q;
      }
  }
  SparseMatrix normal = detail::gather_columns(
      c, [&](Index j, const auto& visit) { for_each_contribution(E, j, visit); });
  outer_.assign(normal.outerIndexPtr(), normal.outerIndexPtr() + c + 1);
  inner_.assign(normal.innerIndexPtr(), normal.innerIndexPtr() + normal.nonZeros());
  return normal;
}

bool SmoothedNormalMatrix::refill(const RowMatrix& E, SparseMatrix& normal) const {
  if (rows_ < 0 || E.rows() != rows_ || E.cols() != cols_ || !E.isCompressed() ||
      E.nonZeros() != static_cast<Index>(e_inner_.size()))
    return false;
  if (!std::equal(e_outer_.begin(), e_outer_.end(), E.outerIndexPtr()) ||
      !std::equal(e_inner_.begin(), e_inner_.end(), E.innerIndexPtr()))
    return false;
  if (normal.rows() != cols_ || normal.cols() != cols_ || !normal.isCompressed() ||
      normal.nonZeros() != static_cast<Index>(inner_.size()) ||
      !std::equal(outer_.begin(), outer_.end(), normal.outerIndexPtr()) ||
      !std::equal(inner_.begin(), inner_.end(), normal.innerIndexPtr()))
    return false;
  const Index c = cols_;
  // position[k]: where row k of the current column is stored (the pattern holds every k visited).
  tbb::enumerable_thread_specific<std::vector<int>> positions([c] { return std::vector<int>(c, -1); });
  double* values = normal.valuePtr();
  tbb::parallel_for(tbb::blocked_range<Index>(0, c), [&](const tbb::blocked_range<Index>& range) {
    std::vector<int>& position = positions.local();
    for (Index j = range.begin(); j != range.end(); ++j) {
      for (int p = outer_[j]; p < outer_[j + 1]; ++p) {
        position[inner_[p]] = p;
        values[p] = 0.0;
      }
      for_each_contribution(E, j, [&](Index k, double value) { values[position[k]] += value; });
    }
  });
  return true;
}

}  // namespace sqe
