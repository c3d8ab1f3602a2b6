#pragma once
// The parallel column gather behind weighted_gram (sparse_products.cpp) and
// SmoothedNormalMatrix::build (smoothed_normal_matrix.cpp): internal to sqe::operators.
#include <algorithm>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include "sqe/types.h"

namespace sqe::detail {

/// The c x c matrix whose column j sums the contributions `for_each_contribution(j, visit)`
/// reports as visit(k, value) (row k), rows sorted, entries for every row visited (explicit
/// zeros included). One pass over the contributions, in parallel over fixed chunks of columns:
/// each chunk gathers its columns into arrays of its own, which are then copied to their
/// offsets. Each column is summed in the order visited: the same bits for any number of threads.
template <typename Contributions>
SparseMatrix gather_columns(Index c, const Contributions& for_each_contribution) {
  struct Scratch {
    std::vector<double> accumulator;
    std::vector<int> marker, touched;
    std::vector<int> inner;  // the current chunk's columns, before their exact-size copy
    std::vector<double> values;
  };
  tbb::enumerable_thread_specific<Scratch> scratch([c] {
    Scratch s;
    s.accumulator.assign(c, 0.0);
    s.marker.assign(c, -1);
    return s;
  });
  struct Chunk {
    std::vector<int> inner;
    std::vector<double> values;
  };
  constexpr Index kChunkColumns = 2048;
  const Index chunk_count = (c + kChunkColumns - 1) / kChunkColumns;
  std::vector<Chunk> chunks(static_cast<size_t>(chunk_count));
  std::vector<int> counts(c, 0);
  tbb::parallel_for(tbb::blocked_range<Index>(0, chunk_count, 1), [&](const tbb::blocked_range<Index>& range) {
    Scratch& s = scratch.local();
    for (Index b = range.begin(); b != range.end(); ++b) {
      s.inner.clear();
      s.values.clear();
      for (Index j = b * kChunkColumns; j < std::min(c, (b + 1) * kChunkColumns); ++j) {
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
        counts[j] = static_cast<int>(s.touched.size());
        for (const int k : s.touched) {
          s.inner.push_back(k);
          s.values.push_back(s.accumulator[k]);
        }
      }
      // Exactly sized: the chunks together hold G's entries once, not a growth's spare room.
      chunks[b].inner.assign(s.inner.begin(), s.inner.end());
      chunks[b].values.assign(s.values.begin(), s.values.end());
    }
  });
  SparseMatrix G(c, c);
  int* outer = G.outerIndexPtr();
  outer[0] = 0;
  for (Index j = 0; j < c; ++j) outer[j + 1] = outer[j] + counts[j];
  G.resizeNonZeros(outer[c]);
  tbb::parallel_for(tbb::blocked_range<Index>(0, chunk_count, 1), [&](const tbb::blocked_range<Index>& range) {
    for (Index b = range.begin(); b != range.end(); ++b) {
      Chunk& chunk = chunks[b];
      const int start = G.outerIndexPtr()[b * kChunkColumns];
      std::copy(chunk.inner.begin(), chunk.inner.end(), G.innerIndexPtr() + start);
      std::copy(chunk.values.begin(), chunk.values.end(), G.valuePtr() + start);
      chunk = Chunk();  // given back as soon as it is copied
    }
  });
  return G;
}

}  // namespace sqe::detail
