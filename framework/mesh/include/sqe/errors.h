#pragma once
// Typed exceptions of sqe. Misuse and bad input throw; numerical outcomes of solvers are values
// (see sqe::SolverStatus). Every message says what is wrong and where (file, line, element).
#include <stdexcept>
#include <string>
#include <vector>

namespace sqe {

/// Base of every exception sqe throws.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A file that cannot be read or parsed: missing, truncated, malformed, NaN coordinates,
/// out-of-range indices. The message starts with "FILE:LINE:" where the line is known.
class ParseError : public Error {
 public:
  using Error::Error;
};

/// A mesh that parses but that sqe cannot work on: degenerate, non-manifold, inconsistently
/// oriented, polygons, unreferenced vertices, not planar where planarity is needed.
class MeshError : public Error {
 public:
  using Error::Error;
};

/// A bad argument: beta outside [0, 1), out-of-range constraint index, conflicting constraints,
/// mismatched matrix shapes, an unknown solver name, a component left floating.
class InvalidArgument : public Error {
 public:
  using Error::Error;
};

/// A linear solve that failed when the caller asked sqe to treat failure as an error.
class SolverError : public Error {
 public:
  using Error::Error;
};

/// "a, b, c": the known names an error message lists.
std::string join_names(const std::vector<std::string>& names);

/// "where: what" with `where` omitted when empty.
std::string located(const std::string& where, const std::string& what);

}  // namespace sqe
