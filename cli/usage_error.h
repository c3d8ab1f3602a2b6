#pragma once
// The one error type of the program itself (everything else is the library's sqe::Error).
#include <stdexcept>

namespace sqe::cli {

/// A usage error: unknown option or key, missing or malformed value (exit code 2).
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace sqe::cli
