#pragma once
// Thread count control for everything sqe runs in parallel (oneTBB).
#include <memory>

namespace sqe {

/// While alive, limits oneTBB to `threads` worker threads (0: no limit, all cores).
class ThreadLimit {
 public:
  explicit ThreadLimit(int threads);
  ~ThreadLimit();
  ThreadLimit(const ThreadLimit&) = delete;
  ThreadLimit& operator=(const ThreadLimit&) = delete;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Number of hardware threads this process may run on (its CPU affinity), at least 1.
int hardware_thread_count();
/// Number of threads oneTBB would use now.
int active_thread_count();

}  // namespace sqe
