// The sqe program's executable in a shared build: chooses the process's allocator first
// (rerun_with_huge_page_allocator: at most one exec of itself), then loads the program, every
// command with the libraries they link (libsqe_program, program.cpp), and runs it. Loading
// those ~60 shared libraries only after the exec keeps them out of the first process, which
// would otherwise load them only to replace itself. Exit codes: those of sqe::cli::run; 1 when
// the program cannot be loaded.
#include <dlfcn.h>

#include <cstdio>

#include "sqe/cli.h"

int main(int argc, char** argv) {
  sqe::cli::rerun_with_huge_page_allocator(argc, argv);
  // Found through this executable's run path (the build folder, or the installed library folder).
  void* program = dlopen(SQE_PROGRAM_LIBRARY, RTLD_LAZY | RTLD_LOCAL);
  if (!program) {
    std::fprintf(stderr, "sqe: cannot load the program's library: %s\n", dlerror());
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
