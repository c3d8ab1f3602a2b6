// The program's entry in libsqe_program, the library the `sqe` executable (launcher.cpp) loads
// in a shared build.
#include "sqe/cli.h"

extern "C" __attribute__((visibility("default"))) int sqe_program_main(int argc, char** argv) {
  return sqe::cli::run(argc, argv);
}
