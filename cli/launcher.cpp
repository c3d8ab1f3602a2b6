// The sqe program's executable in a shared build: chooses the process's allocator first
// (rerun_with_huge_page_allocator: at most one exec of itself), then loads the program, every
// command with the libraries they link (libsqe_program, program.cpp), and runs it. Loading
// those ~60 shared libraries only after the exec keeps them out of the first process, which
// would otherwise load them only to replace itself. Exit codes: those of sqe::cli::run; 1 when
// the program cannot be loaded.
#include <dlfcn.h>
#include <unistd.h>

#include <climits>
#include <cstdio>
#include <string>

#include "sqe/cli.h"

namespace {

/// The folder of this executable, with a trailing '/' ("" when /proc cannot say).
std::string own_folder() {
  char path[PATH_MAX];
  const ssize_t length = readlink("/proc/self/exe", path, sizeof path - 1);
  if (length <= 0) return "";
  const std::string exe(path, static_cast<size_t>(length));
  const size_t slash = exe.rfind('/');
  return slash == std::string::npos ? "" : exe.substr(0, slash + 1);
}

/// The program's library: beside this executable (the build tree), in the installed library
/// folder relative to it, or wherever the loader finds it. Absolute paths first: a sanitizer's
/// dlopen interceptor would search with its own run path, not this executable's.
void* load_program(std::string& why) {
  const std::string folder = own_folder();
  for (const std::string& path : {folder + SQE_PROGRAM_LIBRARY, folder + SQE_BIN_TO_LIB + SQE_PROGRAM_LIBRARY,
                                  std::string(SQE_PROGRAM_LIBRARY)}) {
    if (path.front() == '/' && access(path.c_str(), R_OK) != 0) continue;
    if (void* handle = dlopen(path.c_str(), RTLD_LAZY | RTLD_LOCAL)) return handle;
    const char* reason = dlerror();
    why = reason ? reason : path + " did not load";
    if (path.front() == '/') return nullptr;  // found but did not load: that is the error
  }
  return nullptr;
}

}  // namespace

int main(int argc, char** argv) {
  sqe::cli::rerun_with_huge_page_allocator(argc, argv);
  std::string why;
  void* program = load_program(why);
  if (!program) {
    std::fprintf(stderr, "sqe: cannot load the program's library: %s\n", why.c_str());
    return 1;
  }
  using Entry = int (*)(int, char**);
  const auto run = reinterpret_cast<Entry>(dlsym(program, "sqe_program_main"));
  if (!run) {
    std::fprintf(stderr, "sqe: %s has no sqe_program_main: %s\n", SQE_PROGRAM_LIBRARY, dlerror());
    return 1;
  }
  return run(argc, argv);
}
