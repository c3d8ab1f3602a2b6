#pragma once
// The simplicial meshes sqe works on: triangle meshes (planar or surfaces) and tetrahedral meshes.
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "sqe/types.h"

namespace sqe {

/// A triangle mesh or a tetrahedral mesh.
///   vertices  |V| x dim   rest positions, dim = 2 (planar) or 3 (surface or volume)
///   elements  |T| x k     vertex indices, k = 3 (triangles, CCW) or k = 4 (tets, positive volume)
///   uv        |V| x 2     optional texture coordinates (empty when absent)
struct Mesh {
  Eigen::MatrixXd vertices;
  Eigen::MatrixXi elements;
  Eigen::MatrixXd uv;

  Index vertex_count() const { return static_cast<Index>(vertices.rows()); }
  Index element_count() const { return static_cast<Index>(elements.rows()); }
  int dimension() const { return static_cast<int>(vertices.cols()); }
  int simplex_size() const { return static_cast<int>(elements.cols()); }
  bool is_tetrahedral() const { return elements.cols() == 4; }
  bool is_planar() const { return elements.cols() == 3 && vertices.cols() == 2; }
};

/// Default tolerance of to_planar: |z| <= tolerance * bounding-box diagonal counts as z = 0.
inline constexpr double kPlanarTolerance = 1e-6;

/// A planar copy of a triangle mesh: 2D input is returned as is; 3D input whose |z| stays within
/// `relative_tolerance` times the bounding-box diagonal has z dropped.
/// Throws MeshError when the mesh is tetrahedral or when some |z| exceeds the tolerance
/// (the message names the vertex and its z).
Mesh to_planar(const Mesh& mesh, double relative_tolerance = kPlanarTolerance);

/// How the program and the Python module take a triangle mesh: planar (to_planar) when it lies in
/// z = 0 within `relative_tolerance`, else `mesh` as it is (a surface in 3D; a tet mesh too).
Mesh planar_if_flat(Mesh mesh, double relative_tolerance = kPlanarTolerance);

/// Length of the bounding-box diagonal of the vertices (0 for an empty mesh).
double bounding_box_diagonal(const Eigen::MatrixXd& vertices);

/// Signed area of a planar triangle (positive when a, b, c are counter-clockwise).
double signed_area(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c);

/// Area (triangles, any dimension) or volume (tets, unsigned) of every element.   |T|
Eigen::VectorXd element_measures(const Mesh& mesh);

/// Signed volume (b-a).((c-a)x(d-a))/6 of a tetrahedron.
double signed_volume(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                     const Eigen::Vector3d& d);

/// A 64-bit hash of the vertex positions and elements (bit patterns; FNV-1a of 64 KiB chunks in
/// parallel, then of the chunk hashes): equal meshes give equal fingerprints, so objects built on
/// a mesh can check that they were built on the same one. In memory only: not a stored format.
std::uint64_t mesh_fingerprint(const Mesh& mesh);

/// Vertex v as a 3D point: planar meshes get z = 0.
Eigen::Vector3d point3(const Mesh& mesh, Index v);

/// Mean length of the edges of all elements (each element edge counted once per element).
double mean_edge_length(const Mesh& mesh);

}  // namespace sqe
