#pragma once
// Handle path files (continuous deformation, `sqe flow --paths`): one item per line, '#' comments.
//
//   TIME INDEX X Y [Z]
//       keyframe: vertex INDEX (0-based) is at (X, Y[, Z]) at TIME in [0, 1]. Linear between a
//       vertex's keyframes (any line order), held still after its last one. Every path starts
//       at the rest position at time 0 (an implicit keyframe; an explicit one at time 0 must be
//       the rest position).
//   rigid VERTICES [angle DEGREES] [axis AX AY AZ] [about CX CY [CZ]] [translate DX DY [DZ]]
//       the vertices (indices and inclusive ranges separated by commas, e.g. 0-9,15) move
//       rigidly: p(s) = c + R(s DEGREES) (x0 - c) + s (DX, DY[, DZ]), R the rotation about the
//       axis (3D; default +z; planar meshes rotate counter-clockwise and take no axis) through
//       the centre c (default: the group's rest centroid). angle and translate default to 0.
//
// A vertex has one path: keyframes, or one rigid group.
#include <string>

#include "sqe/handle_paths.h"
#include "sqe/mesh.h"

namespace sqe {

/// Reads a handle path file for `rest` (its vertex count, dimension and rest positions).
/// Throws ParseError "FILE:LINE: ..." for a malformed line (field count, numbers, NaN/Inf), a time
/// outside [0, 1], an index out of range, two keyframes of a vertex at one time, a keyframe at
/// time 0 away from the rest position, a vertex in two paths (naming the other line), a bad
/// rigid clause (unknown or repeated keyword, missing values, an axis in the plane or of zero
/// length, an empty or malformed vertex list); "FILE: ..." for a file that cannot be opened, a
/// folder, or a file without paths.
HandlePaths read_handle_paths(const std::string& path, const Mesh& rest);

}  // namespace sqe
