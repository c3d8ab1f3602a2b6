#pragma once
// The two-pass parallel column gather behind weighted_gram (sparse_products.cpp) and
// SmoothedNormalMatrix::build (smoothed_normal_matrix.cpp): internal to sqe::core.
#include <algorithm>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include "sqe/types.h"

namespace sqe::detail {

/// The c x c matrix whose column j sums the contributions `for_each_contribution(j, visit)`
/// reports as visit(k, value) (row k), rows sorted, entries for every row visited (explicit
/// zeros included). Pass 1 counts each column's rows, pass 2 accumulates them; both run in
/// parallel over columns, each column summed in the order visited: the same bits for any
/// number of threads.
template <typename Contributions>
SparseMatrix gather_columns(Index c, const Contributions& for_each_contribution) {
  struct Scratch {
    std::vector<double> accumulator;
    std::vector<int> marker, touched;
  };
  tbb::enumerable_thread_specific<Scratch> scratch([c] {
    Scratch s;
    s.accumulator.assign(c, 0.0);
    s.marker.assign(c, -1);
    return s;
  });
  std::vector<int> counts(c, 0);
  tbb::parallel_for(tbb::blocked_range<Index>(0, c), [&](const tbb::blocked_range<Index>& range) {
    Scratch& s = scratch.local();
    for (Index j = range.begin(); j != range.end(); ++j) {
      int count = 0;
      for_each_contribution(j, [&](Index k, double) {
        if (s.marker[k] != j) {
          s.marker[k] = static_cast<int>(j);
          ++count;
        }
      });
      counts[j] = count;
    }
  });
  SparseMatrix G(c, c);
  std::vector<int> outer(static_cast<size_t>(c) + 1, 0);
  for (Index j = 0; j < c; ++j) outer[j + 1] = outer[j] + counts[j];
  G.resizeNonZeros(outer[c]);
  std::copy(outer.begin(), outer.end(), G.outerIndexPtr());
  for (auto& s : scratch) std::fill(s.marker.begin(), s.marker.end(), -1);
  tbb::parallel_for(tbb::blocked_range<Index>(0, c), [&](const tbb::blocked_range<Index>& range) {
    Scratch& s = scratch.local();
    for (Index j = range.begin(); j != range.end(); ++j) {
      s.touched.clear();
      for_each_contribution(j, [&](Index k, double value) {
        if (s.marker[k] != j) {
          s.marker[k] = static_cast<int>(j);
          s.accumulator[k] = 0.0;
          s.touched.push_back(static_cast<int>(k));
        }
        s.accumulator[k] += value;
      });
      std::sort(s.touched.begin(), s.touched.end());
      int* inner = G.innerIndexPtr() + outer[j];
      double* values = G.valuePtr() + outer[j];
      for (size_t a = 0; a < s.touched.size(); ++a) {
        inner[a] = s.touched[a];
        values[a] = s.accumulator[s.touched[a]];
      }
    }
  });
  return G;
}

}  // namespace sqe::detail
