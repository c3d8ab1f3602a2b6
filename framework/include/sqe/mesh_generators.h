#pragma once
// Meshes sqe generates itself: for tests, benchmarks and the built-in demo, so that none of them
// depends on files outside the project.
#include "sqe/mesh.h"

namespace sqe {

/// Planar triangulated rectangle [0, width] x [0, height] with nx x ny cells, two CCW triangles
/// per cell, diagonals alternating in a checkerboard (no preferred direction).
/// Vertex (i, j) has index j * (nx + 1) + i.   |V| = (nx+1)(ny+1), |T| = 2 nx ny.
Mesh planar_grid(int nx, int ny, double width = 1.0, double height = 1.0);

/// Tetrahedral box [0, sx] x [0, sy] x [0, sz] with nx x ny x nz cubes, six positively oriented
/// tets per cube (Kuhn subdivision, conforming across cubes). |T| = 6 nx ny nz.
Mesh tet_box(int nx, int ny, int nz, double sx = 1.0, double sy = 1.0, double sz = 1.0);

}  // namespace sqe
