#pragma once
// Handle (and pin) files: one line per constrained vertex, "index x y" or "index x y z",
// 0-based indices, '#' comments.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "sqe/handles.h"
#include "sqe/io/handle_regions.h"  // read_handles(path, rest mesh): region lines too
#include "sqe/mesh.h"

namespace sqe {

/// Reads a handle file for a mesh of `vertex_count` vertices whose handles have `dimension`
/// coordinates. Throws ParseError "FILE:LINE: ..." for malformed lines, a wrong number of
/// coordinates, NaN/Inf, an index out of range, or a vertex listed twice (conflicting
/// constraints; the message names both lines). An empty file is an error.
HandleSet read_handles(const std::string& path, Index vertex_count, int dimension);

/// Writes a handle file atomically.
void write_handles(const std::string& path, const HandleSet& handles);

}  // namespace sqe
