// libgomp's entry to a parallel region, GOMP_parallel, defined here so that the regions CHOLMOD
// opens under a FewerOpenMpThreads guard (cholmod_support.h) run as a plain call on the calling
// thread. Every region outside such a guard goes to libgomp.
//
// A region run this way is what a team of one runs: omp_get_num_threads() is 1 and
// omp_get_thread_num() 0 in it, worksharing loops give the calling thread every iteration and
// barriers return at once (orphaned constructs). CHOLMOD's regions hold no nested regions, the
// one thing that could tell the two apart (omp_in_parallel, omp_get_level).
//
// The definition takes effect where the dynamic linker finds it before libgomp's: in the sqe
// program and in processes that load sqe before any other user of libgomp (the Python module).
// Elsewhere libgomp's runs: the same bits, only slower on many small supernodes.
#include <dlfcn.h>

#include "cholmod_support.h"

namespace sqe::detail {
thread_local int openmp_inline_depth = 0;
}  // namespace sqe::detail

namespace {

using ParallelEntry = void (*)(void (*)(void*), void*, unsigned, unsigned);

/// libgomp's GOMP_parallel (the one this definition stands before), null if none is loaded.
ParallelEntry libgomp_parallel() {
  static const ParallelEntry entry = [] {
    void* symbol = dlvsym(RTLD_NEXT, "GOMP_parallel", "GOMP_4.0");
    if (!symbol) symbol = dlsym(RTLD_NEXT, "GOMP_parallel");
    return reinterpret_cast<ParallelEntry>(symbol);
  }();
  return entry;
}

}  // namespace

/// `fn(data)` on `num_threads` threads (0: OpenMP's default), `flags` libgomp's (proc_bind).
extern "C" void GOMP_parallel(void (*fn)(void*), void* data, unsigned num_threads, unsigned flags) {
  const ParallelEntry libgomp = sqe::detail::openmp_inline_depth > 0 ? nullptr : libgomp_parallel();
  if (!libgomp) {
    fn(data);  // a team of one: also the only choice if no OpenMP runtime is loaded
    return;
  }
  libgomp(fn, data, num_threads, flags);
}
