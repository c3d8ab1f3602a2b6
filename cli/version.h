#pragma once
// The program's version: `sqe --version` and the "version" key of every report.
#include <string>

/// `git describe --always --dirty` of the sources the program was built from, "" when they
/// were not a git checkout (generated at build time by cmake/write_revision.cmake).
const char* sqe_revision();

namespace sqe::cli {

/// "MAJOR.MINOR.PATCH" of the sources (SQE_VERSION_STRING).
std::string version();

/// What `sqe --version` prints: "sqe 0.1.0", plus " (git REVISION)" when the revision is known.
std::string version_line();

}  // namespace sqe::cli
