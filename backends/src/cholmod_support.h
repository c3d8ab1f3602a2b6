#pragma once
// What the two CHOLMOD factorisations of the cholmod backend share (private to the backend):
// OpenMP's team size while CHOLMOD factorises, and the simplicial form for repeated solves.
#include <cholmod.h>
#ifdef SQE_CHOLMOD_OPENMP_API
#include <omp.h>
#endif

namespace sqe {

namespace detail {
/// FewerOpenMpThreads guards alive on this thread (openmp_inline_regions.cpp reads it).
extern thread_local int openmp_inline_depth;
}  // namespace detail

/// While alive, the OpenMP parallel regions CHOLMOD's own code opens on this thread run as a
/// plain call on it (openmp_inline_regions.cpp: not inside an OpenMP team, not the BLAS's)
/// instead of through libgomp. CHOLMOD's factorisation opens up to three per supernode, each a
/// loop over one supernode's entries (zero it, map its rows, copy the matrix in), asking for CHOLMOD_OMP_NUM_THREADS (4 in Debian's build) threads when
/// the supernode is large and one otherwise; libgomp ends every region, even a team of one,
/// with a futex wake (a system call), and a larger team with threads woken and waited for.
/// The loops write disjoint entries: the factor has the same bits either way.
///
/// Where libgomp's entry is found before sqe's (a process that loaded another OpenMP user
/// first), the guard instead lets OpenMP give those regions no more threads than the idle
/// cores (dynamic adjustment); the thread's setting is restored afterwards.
class FewerOpenMpThreads {
 public:
#ifdef SQE_CHOLMOD_OPENMP_API
  FewerOpenMpThreads() : was_dynamic_(omp_get_dynamic()) {
    omp_set_dynamic(1);
    ++detail::openmp_inline_depth;
  }
  ~FewerOpenMpThreads() {
    --detail::openmp_inline_depth;
    omp_set_dynamic(was_dynamic_);
  }
#else
  FewerOpenMpThreads() = default;
#endif
  FewerOpenMpThreads(const FewerOpenMpThreads&) = delete;
  FewerOpenMpThreads& operator=(const FewerOpenMpThreads&) = delete;

 private:
#ifdef SQE_CHOLMOD_OPENMP_API
  int was_dynamic_;
#endif
};

/// The values a numeric factor stores: a supernodal one's dense blocks (xsize), a simplicial
/// one's entries (nzmax); 0 for none.
inline long long factor_values(const cholmod_factor* L) {
  if (!L) return 0;
  return static_cast<long long>(L->is_super ? L->xsize : L->nzmax);
}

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
