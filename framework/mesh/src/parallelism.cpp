#include "sqe/parallelism.h"

#include <algorithm>

#include <tbb/global_control.h>
#include <tbb/info.h>

namespace sqe {

struct ThreadLimit::Impl {
  std::unique_ptr<tbb::global_control> control;
};

ThreadLimit::ThreadLimit(int threads) : impl_(std::make_unique<Impl>()) {
  if (threads > 0)
    impl_->control = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                           static_cast<size_t>(threads));
}

ThreadLimit::~ThreadLimit() = default;

int hardware_thread_count() { return std::max(1, tbb::info::default_concurrency()); }

int active_thread_count() {
  return static_cast<int>(tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism));
}

}  // namespace sqe
