#pragma once
// Meshes sqe generates itself: for tests, benchmarks and the built-in demo, so that none of them
// depends on files outside the project.
#include "sqe/mesh.h"

namespace sqe {

/// Planar triangulated rectangle [0, width] x [0, height] with nx x ny cells, two CCW triangles
/// per cell, diagonals alternating in a checkerboard (no preferred direction).
/// Vertex (i, j) has index j * (nx + 1) + i.   |V| = (nx+1)(ny+1), |T| = 2 nx ny.
Mesh planar_grid(int nx, int ny, double width = 1.0, double height = 1.0);

/// planar_grid with every interior vertex moved by a uniform random offset of up to
/// `amplitude` cells in x and in y (std::mt19937(seed), x then y, rows j = 1..ny-1, columns
/// i = 1..nx-1): an irregular tessellation of the same rectangle (Fig. 7's "irregular" with nx 36,
/// ny 5, amplitude 0.3, seed 7). Throws InvalidArgument when amplitude is not in [0, 0.5).
Mesh jittered_planar_grid(int nx, int ny, double width, double height, double amplitude, unsigned seed);

/// planar_grid with columns spaced geometrically: column i at x = width (r^i - 1) / (r^nx - 1),
/// so cells grow by the factor r from x = 0 to x = width (Fig. 7's "graded" with nx 34, ny 6,
/// r 1.12). Throws InvalidArgument when r <= 0.
Mesh graded_planar_grid(int nx, int ny, double width, double height, double ratio);

/// Tetrahedral box [0, sx] x [0, sy] x [0, sz] with nx x ny x nz cubes, six positively oriented
/// tets per cube (Kuhn subdivision, conforming across cubes). |T| = 6 nx ny nz.
Mesh tet_box(int nx, int ny, int nz, double sx = 1.0, double sy = 1.0, double sz = 1.0);

/// Closed torus (genus 1) with nu x nv quads split into CCW triangles (outward normals):
/// major radius R around the z axis, minor radius r.
Mesh torus(int nu, int nv, double R = 1.0, double r = 0.4);

/// Closed UV sphere (genus 0) of radius `radius`, `rings` latitude bands and `segments`
/// longitudes, with single pole vertices; outward normals.
Mesh uv_sphere(int rings, int segments, double radius = 1.0);

/// A disk surface: the planar grid [-1, 1]^2 (n x n cells) lifted onto z = curvature (x^2 + y^2)
/// (a paraboloid cap; curvature 0 gives a planar mesh with z = 0).
Mesh curved_patch(int n, double curvature);

}  // namespace sqe
