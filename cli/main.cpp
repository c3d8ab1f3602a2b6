// The sqe program. Exit codes: 0 success, 1 bad input or failed solve, 2 usage error.
#include "sqe/cli.h"

int main(int argc, char** argv) {
  sqe::cli::rerun_with_huge_page_allocator(argc, argv);
  return sqe::cli::run(argc, argv);
}
