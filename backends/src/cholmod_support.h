#pragma once
// What the two CHOLMOD factorisations of the cholmod backend share (private to the backend):
// OpenMP's team size while CHOLMOD factorises, and the simplicial form for repeated solves.
#include <cholmod.h>
#ifdef SQE_CHOLMOD_OPENMP_API
#include <omp.h>
#endif

namespace sqe {

namespace detail {
/// Guards alive on this thread that run OpenMP's one-thread regions inline (openmp_inline_regions.cpp).
extern thread_local int openmp_inline_depth;
/// Of those, guards that run every region inline (the calling thread is the whole team).
extern thread_local int openmp_calling_thread_only_depth;
}  // namespace detail

/// While alive, lets OpenMP give the calling thread's parallel regions fewer threads than they
/// ask for (dynamic adjustment: no more than the idle cores). CHOLMOD's factorisation asks for
/// CHOLMOD_OMP_NUM_THREADS (4 in Debian's build) in its gather and scatter loops whatever the
/// machine; on few cores beside oneTBB's workers the surplus threads spin and wait. Those loops
/// write disjoint entries, so the factor has the same bits for any team size. The thread's
/// setting is restored afterwards; the setting is per thread, so every thread that factorises
/// makes its own.
///
/// Also, while alive, the regions that would get one thread (CHOLMOD's small supernodes, whose
/// `if` clause is false; every region when `calling_thread_only`) run as a plain call on this
/// thread instead of through libgomp's team of one, which ends each region in a futex wake
/// (a system call; CHOLMOD opens up to three regions per supernode).
class FewerOpenMpThreads {
 public:
#ifdef SQE_CHOLMOD_OPENMP_API
  explicit FewerOpenMpThreads(bool calling_thread_only)
      : was_dynamic_(omp_get_dynamic()), calling_thread_only_(calling_thread_only) {
    omp_set_dynamic(1);
    ++detail::openmp_inline_depth;
    detail::openmp_calling_thread_only_depth += calling_thread_only_;
  }
  ~FewerOpenMpThreads() {
    detail::openmp_calling_thread_only_depth -= calling_thread_only_;
    --detail::openmp_inline_depth;
    omp_set_dynamic(was_dynamic_);
  }
#else
  explicit FewerOpenMpThreads(bool /*calling_thread_only*/) {}
#endif
  FewerOpenMpThreads(const FewerOpenMpThreads&) = delete;
  FewerOpenMpThreads& operator=(const FewerOpenMpThreads&) = delete;

 private:
#ifdef SQE_CHOLMOD_OPENMP_API
  int was_dynamic_;
  int calling_thread_only_;
#endif
};

/// Turns the numeric supernodal LL^T factor `L` into a simplicial LL^T one (the same numbers)
/// without the entries that the relaxed supernodes store as exact zeros. CHOLMOD's simplicial
/// solve with 1-3 columns runs about twice as fast as its supernodal one (BLAS calls on small
/// blocks). Does nothing to a factor that is not supernodal and real, or when CHOLMOD runs out
/// of memory (the factor stays as it was).
void make_simplicial_without_zeros(cholmod_factor* L, cholmod_common* common);

/// Before a factorisation: a `factor` that make_simplicial_without_zeros turned simplicial
/// becomes a copy of the kept supernodal analysis `symbolic` again (a supernodal one, or no
/// `symbolic`, is left as it is). False when CHOLMOD runs out of memory (`factor` is then null).
bool restore_supernodal_analysis(cholmod_factor*& factor, cholmod_factor* symbolic, cholmod_common* common);

}  // namespace sqe
