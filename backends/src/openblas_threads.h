#pragma once
// The BLAS that CHOLMOD's supernodal factorisation calls, where it is OpenBLAS (private to the
// cholmod backend). Debian's OpenBLAS comes in three builds: with its own pthreads or OpenMP
// threads, which compete with sqe's threads for the same cores (a factorisation took 3x as
// long as with one BLAS thread), and a single-threaded one that two threads must not call at
// once (the split's halves factorised at the same time failed as "not positive definite").
// Other BLAS (reference, ATLAS) are left alone, and so is the OpenMP build: its thread count
// is per OpenMP thread and changing it frees buffers a concurrent call may be using.

namespace sqe {

/// False when CHOLMOD's BLAS (looked up once among CHOLMOD's own dependencies) is OpenBLAS's
/// single-threaded build: the split's halves factorise one after the other.
bool blas_takes_concurrent_calls();

/// Around a factorisation's BLAS calls. Under OpenBLAS's pthreads build, while any guard is
/// alive every BLAS call of the process runs on its calling thread (one BLAS thread), and the
/// thread count found when the first guard began is set again when the last one ends (a count
/// set in between by someone else is overwritten). Under the single-threaded build the guards
/// exclude each other: one factorisation calls the BLAS at a time. Nothing otherwise.
class SingleThreadedBlas {
 public:
  SingleThreadedBlas();
  ~SingleThreadedBlas();
  SingleThreadedBlas(const SingleThreadedBlas&) = delete;
  SingleThreadedBlas& operator=(const SingleThreadedBlas&) = delete;

 private:
  int build_ = -1;  // openblas_get_parallel() when the guard began; -1: not OpenBLAS
};

}  // namespace sqe
