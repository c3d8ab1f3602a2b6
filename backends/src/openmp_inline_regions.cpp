// libgomp's entry to a parallel region, GOMP_parallel, defined here so that the regions CHOLMOD
// opens under a FewerOpenMpThreads guard (cholmod_support.h) run as a plain call on the calling
// thread. Inlined: a region whose function is CHOLMOD's own code, opened by a thread under the
// guard that is in no OpenMP region already. Everything else goes to libgomp: the BLAS CHOLMOD
// calls (an OpenMP BLAS's regions expect the team they ask for), any region outside the guard,
// and any opened inside a team (a caller in a `#pragma omp parallel`: libgomp's nested team
// of one is what gives CHOLMOD's loops all their iterations there).
//
// A region run this way is what a team of one runs at level 0: omp_get_num_threads() is 1 and
// omp_get_thread_num() 0 in it, worksharing loops give the calling thread every iteration and
// barriers return at once (orphaned constructs). CHOLMOD's regions hold no nested regions.
//
// The definition takes effect where the dynamic linker finds it before libgomp's: in the sqe
// program and in processes that load sqe before any other user of libgomp (the Python module).
// Elsewhere libgomp's runs: the same bits, only slower on many small supernodes.
#include <dlfcn.h>
#include <link.h>
#include <omp.h>

#include <cstdint>

#include "cholmod_support.h"

namespace sqe::detail {
thread_local int openmp_inline_depth = 0;
}  // namespace sqe::detail

namespace {

using ParallelEntry = void (*)(void (*)(void*), void*, unsigned, unsigned);

/// What the entry needs, found when this library is loaded (libgomp and CHOLMOD, among its
/// dependencies, are loaded and relocated before it): no region waits on a lazy lookup.
struct Resolved {
  ParallelEntry libgomp = nullptr;  // the GOMP_parallel this definition stands before
  uintptr_t cholmod_begin = 0;      // CHOLMOD's executable segment: [begin, end)
  uintptr_t cholmod_end = 0;
};
Resolved resolved;

/// dl_iterate_phdr's callback: the executable segment of the loaded object holding `data`'s
/// address (cholmod_start's).
int find_executable_segment(dl_phdr_info* info, size_t, void* data) {
  const auto target = reinterpret_cast<uintptr_t>(data);
  for (int h = 0; h < info->dlpi_phnum; ++h) {
    const ElfW(Phdr)& segment = info->dlpi_phdr[h];
    if (segment.p_type != PT_LOAD || !(segment.p_flags & PF_X)) continue;
    const uintptr_t begin = info->dlpi_addr + segment.p_vaddr, end = begin + segment.p_memsz;
    if (target >= begin && target < end) {
      resolved.cholmod_begin = begin;
      resolved.cholmod_end = end;
      return 1;
    }
  }
  return 0;
}

ParallelEntry find_libgomp_entry() {
  void* symbol = dlvsym(RTLD_NEXT, "GOMP_parallel", "GOMP_4.0");
  if (!symbol) symbol = dlsym(RTLD_NEXT, "GOMP_parallel");
  return reinterpret_cast<ParallelEntry>(symbol);
}

__attribute__((constructor)) void resolve_entries() {
  resolved.libgomp = find_libgomp_entry();
  dl_iterate_phdr(find_executable_segment, reinterpret_cast<void*>(&cholmod_start));
}

}  // namespace

/// `fn(data)` on `num_threads` threads (0: OpenMP's default), `flags` libgomp's (proc_bind).
extern "C" void GOMP_parallel(void (*fn)(void*), void* data, unsigned num_threads, unsigned flags) {
  const auto code = reinterpret_cast<uintptr_t>(fn);
  const bool cholmods = code >= resolved.cholmod_begin && code < resolved.cholmod_end;
  if (sqe::detail::openmp_inline_depth > 0 && cholmods && omp_get_level() == 0) {
    fn(data);
    return;
  }
  // Null only before this library's constructor ran (another library's constructor).
  const ParallelEntry libgomp = resolved.libgomp ? resolved.libgomp : find_libgomp_entry();
  if (!libgomp) {
    fn(data);  // no OpenMP runtime loaded: a team of one is the only choice
    return;
  }
  libgomp(fn, data, num_threads, flags);
}
