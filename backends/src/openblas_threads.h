#pragma once
// The BLAS that CHOLMOD's supernodal factorisation calls, where it is OpenBLAS (private to the
// cholmod backend). Debian's OpenBLAS comes in three builds: with its own pthreads or OpenMP
// threads, which would compete with sqe's threads for the same cores (a factorisation took
// 3x as long as with one BLAS thread), and a single-threaded one that two threads must not call
// at once (the split's halves factorised at the same time failed as "not positive definite").
// Other BLAS (reference, ATLAS) are left alone.

namespace sqe {

/// What the process's BLAS is, looked up once (the loaded libblas.so.3 or libopenblas.so.0).
struct BlasThreading {
  bool openblas = false;
  /// False for OpenBLAS's single-threaded build: the split's halves factorise one after the other.
  bool concurrent_calls = true;
};
const BlasThreading& blas_threading();

/// While alive, OpenBLAS's threaded builds run every call on the calling thread (one BLAS
/// thread); its thread count is restored when the last guard of the process ends. Nothing for
/// any other BLAS.
class SingleThreadedBlas {
 public:
  SingleThreadedBlas();
  ~SingleThreadedBlas();
  SingleThreadedBlas(const SingleThreadedBlas&) = delete;
  SingleThreadedBlas& operator=(const SingleThreadedBlas&) = delete;
};

}  // namespace sqe
