#pragma once
// Atomic output: write to a temporary file beside the target, then rename over it, so a failure
// never leaves a half-written file behind.
#include <functional>
#include <ostream>
#include <string>

namespace sqe {

/// Calls `write(stream)` on a temporary file in the directory of `path` and renames it to `path`
/// when `write` returns and the stream is good. On any failure the temporary file is removed,
/// `path` is left untouched and an Error naming `path` is thrown (exceptions of `write` propagate
/// after the cleanup).
void write_file_atomically(const std::string& path, const std::function<void(std::ostream&)>& write);

}  // namespace sqe
