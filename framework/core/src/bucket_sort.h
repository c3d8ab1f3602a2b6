#pragma once
// The parallel bucket sort behind half_facets (topology.cpp) and element_facets
// (smoothed_normal_matrix.cpp): internal to sqe::core.
#include <algorithm>
#include <atomic>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "sqe/types.h"

namespace sqe::detail {

/// Values grouped by bucket: bucket b holds values[start[b] .. start[b + 1]), sorted.
template <typename Value>
struct Buckets {
  std::vector<Value> values;
  std::vector<Index> start;  // buckets + 1
};

/// Every value that `emit(item, put)` reports as put(bucket, value) for items 0 .. items - 1
/// (bucket in [0, buckets)), grouped by bucket and sorted within each by `<`. Counted and
/// scattered with atomic slots in parallel, then every bucket sorted in parallel: with a total
/// order on the values the result does not depend on the threads. `emit` is called twice per
/// item and must report the same values both times.
template <typename Value, typename Emit>
Buckets<Value> bucket_sort(Index buckets, Index items, const Emit& emit) {
  std::vector<std::atomic<Index>> slot(static_cast<size_t>(buckets));
  for (auto& s : slot) s.store(0, std::memory_order_relaxed);
  tbb::parallel_for(tbb::blocked_range<Index>(0, items, 4096), [&](const tbb::blocked_range<Index>& range) {
    for (Index item = range.begin(); item != range.end(); ++item)
      emit(item, [&](Index bucket, const Value&) { slot[bucket].fetch_add(1, std::memory_order_relaxed); });
  });
  Buckets<Value> out;
  out.start.assign(static_cast<size_t>(buckets) + 1, 0);
  for (Index b = 0; b < buckets; ++b) {
    out.start[b + 1] = out.start[b] + slot[b].load(std::memory_order_relaxed);
    slot[b].store(out.start[b], std::memory_order_relaxed);  // from now on: the next free slot
  }
  out.values.resize(static_cast<size_t>(out.start[buckets]));
  tbb::parallel_for(tbb::blocked_range<Index>(0, items, 4096), [&](const tbb::blocked_range<Index>& range) {
    for (Index item = range.begin(); item != range.end(); ++item)
      emit(item, [&](Index bucket, const Value& value) {
        out.values[slot[bucket].fetch_add(1, std::memory_order_relaxed)] = value;
      });
  });
  tbb::parallel_for(tbb::blocked_range<Index>(0, buckets), [&](const tbb::blocked_range<Index>& range) {
    for (Index b = range.begin(); b != range.end(); ++b)
      std::sort(out.values.begin() + out.start[b], out.values.begin() + out.start[b + 1]);
  });
  return out;
}

}  // namespace sqe::detail
