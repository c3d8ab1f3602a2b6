// Why: on the machines sqe runs on, a run's first touch of each 4 KiB page is a page fault, and
// a run touches every page it allocates about once (it builds E, W_n, the normal matrix and a
// factor, each once). glibc's malloc returns large blocks to the kernel when they are freed
// and takes fresh pages for the next, so a run faults in its working set several times over.
// glibc reads its malloc tunables only when a process starts, hence the exec.
#include <sys/auxv.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <string>

#include "allocator_policy.h"
#include "sqe/cli.h"

namespace sqe::cli {
namespace {

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
constexpr bool kSanitized = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || __has_feature(memory_sanitizer)
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif
#else
constexpr bool kSanitized = false;
#endif

/// hugetlb=1: madvise(MADV_HUGEPAGE) the heap and mmap'd blocks (THP in "madvise" mode);
/// mmap_threshold at glibc's maximum (32 MiB) so that blocks below it come from the heap and
/// are reused; trim_threshold and top_pad so that the heap is neither returned nor grown in
/// small steps.
constexpr const char* kTunables =
    "glibc.malloc.hugetlb=1:glibc.malloc.mmap_threshold=33554432:glibc.malloc.trim_threshold=1073741824:"
    "glibc.malloc.top_pad=67108864";

}  // namespace

void rerun_with_huge_page_allocator(int argc, char** argv) {
  if (kSanitized || argc < 2 || !argv || !argv[1] || argv[1][0] == '-') return;
  // Started as `ld.so sqe ...` (no interpreter base): /proc/self/exe is the loader, not sqe.
  if (getauxval(AT_BASE) == 0) return;
  // Set by the first run for the second (and any sqe it starts): never more than one exec, even
  // where the loader drops GLIBC_TUNABLES.
  if (std::getenv("SQE_ALLOCATOR")) return;
  const char* current = std::getenv("GLIBC_TUNABLES");
  const std::string before = current ? current : "";
  if (before.find("glibc.malloc.hugetlb") != std::string::npos) return;  // set: by us, or the user's choice
  // Ours first: glibc applies the entries in order, so the user's own malloc tunables win.
  const std::string tunables = before.empty() ? kTunables : std::string(kTunables) + ":" + before;
  if (setenv("GLIBC_TUNABLES", tunables.c_str(), 1) == 0 && setenv("SQE_ALLOCATOR", "huge-pages", 1) == 0)
    execv("/proc/self/exe", argv);
  // Not re-run (no /proc, say): go on with the default allocator and the environment as it was.
  unsetenv("SQE_ALLOCATOR");
  if (current)
    setenv("GLIBC_TUNABLES", before.c_str(), 1);
  else
    unsetenv("GLIBC_TUNABLES");
}

std::string allocator_policy_note() {
  const char* tunables = std::getenv("GLIBC_TUNABLES");
  const std::string current = tunables ? tunables : "";
  if (current.find(kTunables) != std::string::npos)
    return "malloc on transparent huge pages, freed memory kept (GLIBC_TUNABLES=" + current +
           "; SQE_ALLOCATOR=default runs with glibc's defaults)";
  if (kSanitized) return "the sanitizer's";
  const char* policy = std::getenv("SQE_ALLOCATOR");
  if (policy && std::strcmp(policy, "default") == 0) return "glibc's defaults (SQE_ALLOCATOR=default)";
  if (policy) return std::string("glibc's defaults (SQE_ALLOCATOR=") + policy + " and GLIBC_TUNABLES without the policy's)";
  if (!current.empty()) return "glibc's, as GLIBC_TUNABLES=" + current + " sets it";
  return "glibc's defaults";
}

}  // namespace sqe::cli
