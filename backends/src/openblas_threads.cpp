// OpenBLAS's thread controls, found at run time: sqe does not link OpenBLAS (CHOLMOD links the
// system's libblas.so.3, whichever that is).
#include "openblas_threads.h"

#include <dlfcn.h>

#include <mutex>

namespace sqe {
namespace {

struct OpenBlasApi {
  int (*get_parallel)() = nullptr;  // 0: single-threaded build, 1: pthreads, 2: OpenMP
  int (*get_num_threads)() = nullptr;
  void (*set_num_threads)(int) = nullptr;
};

/// The symbol in this library's scope (where CHOLMOD's BLAS is), else in the loaded BLAS.
void* find(const char* name) {
  if (void* symbol = dlsym(RTLD_DEFAULT, name)) return symbol;
  for (const char* file : {"libblas.so.3", "libopenblas.so.0"})
    if (void* handle = dlopen(file, RTLD_LAZY | RTLD_NOLOAD)) {
      void* symbol = dlsym(handle, name);
      dlclose(handle);
      if (symbol) return symbol;
    }
  return nullptr;
}

const OpenBlasApi& openblas() {
  static const OpenBlasApi api = [] {
    OpenBlasApi a;
    a.get_parallel = reinterpret_cast<int (*)()>(find("openblas_get_parallel"));
    a.get_num_threads = reinterpret_cast<int (*)()>(find("openblas_get_num_threads"));
    a.set_num_threads = reinterpret_cast<void (*)(int)>(find("openblas_set_num_threads"));
    if (!a.get_parallel || !a.get_num_threads || !a.set_num_threads) a = OpenBlasApi{};
    return a;
  }();
  return api;
}

std::mutex guard_mutex;
int guards = 0;
int saved_threads = 1;

}  // namespace

const BlasThreading& blas_threading() {
  static const BlasThreading threading = [] {
    BlasThreading t;
    const OpenBlasApi& api = openblas();
    t.openblas = api.get_parallel != nullptr;
    t.concurrent_calls = !t.openblas || api.get_parallel() != 0;
    return t;
  }();
  return threading;
}

SingleThreadedBlas::SingleThreadedBlas() {
  const OpenBlasApi& api = openblas();
  if (!api.get_parallel || api.get_parallel() == 0) return;
  std::lock_guard<std::mutex> lock(guard_mutex);
  if (guards++ == 0) {
    saved_threads = api.get_num_threads();
    if (saved_threads != 1) api.set_num_threads(1);
  }
}

SingleThreadedBlas::~SingleThreadedBlas() {
  const OpenBlasApi& api = openblas();
  if (!api.get_parallel || api.get_parallel() == 0) return;
  std::lock_guard<std::mutex> lock(guard_mutex);
  if (--guards == 0 && saved_threads != 1) api.set_num_threads(saved_threads);
}

}  // namespace sqe
