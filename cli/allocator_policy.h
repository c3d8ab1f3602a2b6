#pragma once
// What rerun_with_huge_page_allocator (sqe/cli.h) did for this process, for the --verbose notes.
#include <string>

namespace sqe::cli {

/// "malloc on transparent huge pages, ..." when this process runs with the policy's tunables, else which
/// allocator settings it has and why (SQE_ALLOCATOR, the user's own GLIBC_TUNABLES).
std::string allocator_policy_note();

}  // namespace sqe::cli
