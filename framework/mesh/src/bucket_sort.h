#pragma once
// The parallel bucket sort behind half_facets (topology.cpp) and element_facets
// (smoothed_normal_matrix.cpp): internal to sqe::mesh and sqe::operators.
#include <algorithm>
#include <atomic>
#include <memory>
#include <new>
#include <type_traits>
#include <utility>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "sqe/types.h"

namespace sqe::detail {

/// An allocator that leaves the elements of a resized vector default-initialised (trivial
/// ones: untouched), for arrays a parallel pass writes in full: no serial zeroing first, and
/// the pages are first touched by the threads that fill them.
template <typename T>
struct UninitializedAllocator : std::allocator<T> {
  template <typename U>
  struct rebind {
    using other = UninitializedAllocator<U>;
  };
  UninitializedAllocator() = default;
  template <typename U>
  UninitializedAllocator(const UninitializedAllocator<U>&) noexcept {}
  template <typename U>
  void construct(U* p) noexcept(std::is_nothrow_default_constructible_v<U>) {
    ::new (static_cast<void*>(p)) U;
  }
  template <typename U, typename... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
};

/// Values grouped by bucket: bucket b holds values[start[b] .. start[b + 1]), sorted.
template <typename Value, typename Allocator = std::allocator<Value>>
struct Buckets {
  std::vector<Value, Allocator> values;
  std::vector<Index> start;  // buckets + 1
};

/// Every value that `emit(item, put)` reports as put(bucket, value) for items 0 .. items - 1
/// (bucket in [0, buckets)), grouped by bucket and sorted within each by `<`. Counted and
/// scattered with atomic slots in parallel, then every bucket sorted in parallel: with a total
/// order on the values the result does not depend on the threads. `emit` is called twice per
/// item and must report the same values both times.
template <typename Value, typename Allocator = std::allocator<Value>, typename Emit>
Buckets<Value, Allocator> bucket_sort(Index buckets, Index items, const Emit& emit) {
  std::vector<std::atomic<Index>> slot(static_cast<size_t>(buckets));
  for (auto& s : slot) s.store(0, std::memory_order_relaxed);
  tbb::parallel_for(tbb::blocked_range<Index>(0, items, 4096), [&](const tbb::blocked_range<Index>& range) {
    for (Index item = range.begin(); item != range.end(); ++item)
      emit(item, [&](Index bucket, const Value&) { slot[bucket].fetch_add(1, std::memory_order_relaxed); });
  });
  Buckets<Value, Allocator> out;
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
