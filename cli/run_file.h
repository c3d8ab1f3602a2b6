#pragma once
// Reading a run file (`--config FILE`): the bytes, checked for size, nesting and repeated keys
// before they become a JSON value, so a hostile file is refused in words, never by a crash, a
// hang or memory without bound.
#include <cstddef>
#include <string>

#include <nlohmann/json.hpp>

namespace sqe::cli {

/// What a run file may be: at most this many bytes, nested at most this deep.
constexpr size_t kMaxRunFileBytes = 16u << 20;
constexpr int kMaxRunFileDepth = 32;

/// The object of the run file at `path` (a report's "config" object when the file is a report).
/// Throws InvalidArgument naming `path` when it is not a regular file, is larger than
/// kMaxRunFileBytes, nests deeper than kMaxRunFileDepth, repeats a key in one object, is not
/// JSON (quoting a short excerpt of the parser's message) or not one object. The value is a
/// plain (sorted) object: the ordered one inserts by linear search, and keys need no order here.
nlohmann::json read_run_file(const std::string& path);

/// What a message quotes of a run file's value: a scalar (cut to 40 characters), the kind and
/// size of an array or object, never the whole of a large or deeply nested value.
std::string value_excerpt(const nlohmann::json& value);

}  // namespace sqe::cli
