// OpenBLAS's thread controls, found at run time: sqe does not link OpenBLAS (CHOLMOD links the
// system's libblas.so.3, whichever that is).
#include "openblas_threads.h"

#include <cholmod.h>
#include <dlfcn.h>

#include <mutex>

namespace sqe {
namespace {

struct OpenBlasApi {
  int (*get_parallel)() = nullptr;  // 0: single-threaded build, 1: pthreads, 2: OpenMP
  int (*get_num_threads)() = nullptr;
  void (*set_num_threads)(int) = nullptr;
};

/// The symbol as CHOLMOD's own dependencies have it (its libblas.so.3, and the libopenblas.so.0
/// that one needs): not an OpenBLAS some other part of the process loaded.
void* find_in_cholmods_blas(const char* name) {
  Dl_info info{};
  if (!dladdr(reinterpret_cast<void*>(&cholmod_start), &info) || !info.dli_fname) return nullptr;
  void* cholmod = dlopen(info.dli_fname, RTLD_LAZY | RTLD_NOLOAD);
  if (!cholmod) return nullptr;
  void* symbol = dlsym(cholmod, name);  // the library, then its dependencies, breadth first
  dlclose(cholmod);
  return symbol;
}

const OpenBlasApi& openblas() {
  static const OpenBlasApi api = [] {
    OpenBlasApi a;
    a.get_parallel = reinterpret_cast<int (*)()>(find_in_cholmods_blas("openblas_get_parallel"));
    a.get_num_threads = reinterpret_cast<int (*)()>(find_in_cholmods_blas("openblas_get_num_threads"));
    a.set_num_threads = reinterpret_cast<void (*)(int)>(find_in_cholmods_blas("openblas_set_num_threads"));
    if (!a.get_parallel || !a.get_num_threads || !a.set_num_threads) a = OpenBlasApi{};
    return a;
  }();
  return api;
}

std::mutex count_mutex;  // guards the two below
int guards = 0;
int saved_threads = 1;
std::mutex serial_blas;  // held by a guard under the single-threaded build

}  // namespace

bool blas_takes_concurrent_calls() {
  static const bool concurrent = !openblas().get_parallel || openblas().get_parallel() != 0;
  return concurrent;
}

SingleThreadedBlas::SingleThreadedBlas() {
  const OpenBlasApi& api = openblas();
  if (!api.get_parallel) return;
  build_ = api.get_parallel();
  if (build_ == 0) {
    serial_blas.lock();
  } else if (build_ == 1) {
    std::lock_guard<std::mutex> lock(count_mutex);
    if (guards++ == 0) {
      saved_threads = api.get_num_threads();
      if (saved_threads != 1) api.set_num_threads(1);
    }
  }
}

SingleThreadedBlas::~SingleThreadedBlas() {
  const OpenBlasApi& api = openblas();
  if (build_ == 0) {
    serial_blas.unlock();
  } else if (build_ == 1) {
    std::lock_guard<std::mutex> lock(count_mutex);
    if (--guards == 0 && saved_threads != 1) api.set_num_threads(saved_threads);
  }
}

}  // namespace sqe
