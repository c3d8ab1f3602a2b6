#include "version.h"

#include "sqe/version.h"

namespace sqe::cli {

std::string version() { return SQE_VERSION_STRING; }

std::string version_line() {
  std::string line = "sqe " + version();
  const std::string revision = sqe_revision();
  if (!revision.empty()) line += " (git " + revision + ")";
  return line;
}

}  // namespace sqe::cli
