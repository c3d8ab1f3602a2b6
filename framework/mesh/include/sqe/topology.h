#pragma once
// Combinatorics of simplicial meshes: interior facets with their two elements (interior edges of
// triangle meshes, interior triangles of tet meshes), boundary loops, connected components.
#include <Eigen/Core>
#include <vector>

#include "sqe/mesh.h"

namespace sqe {

/// Facets shared by exactly two elements: interior edges (triangles) or interior faces (tets).
///   vertices  |Ei| x (k-1)  facet vertices; for triangles (a, b) in the CCW order of `left`
///   left      |Ei|          l(e): the element in which the edge runs a -> b
///   right     |Ei|          r(e): the element in which it runs b -> a
/// Facets are sorted by their sorted vertex indices, so the order depends on the connectivity only.
struct InteriorFacets {
  Eigen::MatrixXi vertices;
  Eigen::VectorXi left;
  Eigen::VectorXi right;
  Index count() const { return static_cast<Index>(left.size()); }
};

/// Interior facets of a triangle or tet mesh. Throws MeshError when a facet is shared by more than
/// two elements (non-manifold; the message names the facet and its elements) or, for triangles,
/// when two triangles traverse their shared edge in the same direction (inconsistent orientation).
InteriorFacets interior_facets(const Mesh& mesh);

/// Rest-pose measure of each interior facet: edge length (triangles) or face area (tets).  |Ei|
Eigen::VectorXd facet_measures(const Mesh& mesh, const InteriorFacets& facets);

/// Boundary loops of a triangle mesh as vertex cycles, following the triangles' orientation.
std::vector<std::vector<Index>> boundary_loops(const Mesh& mesh);
/// The same loops from interior_facets(mesh), computed already: no sort of all edges. `facets`
/// must be this mesh's. Throws InvalidArgument for a mesh that is not of triangles or a facet
/// naming an element out of range.
std::vector<std::vector<Index>> boundary_loops(const Mesh& mesh, const InteriorFacets& facets);

/// Connected components (elements sharing a vertex are connected; an unreferenced vertex is a
/// component of its own). Components are numbered in the order of their smallest vertex.
struct Components {
  Index count = 0;
  Eigen::VectorXi vertex_component;   // |V|
  Eigen::VectorXi element_component;  // |T|
};
Components connected_components(const Mesh& mesh);

/// Number of separate fans of triangles around each vertex (1 on a manifold mesh, 0 for an
/// unreferenced vertex, > 1 at a bow-tie). Needs a mesh whose edges are manifold.   |V|
Eigen::VectorXi vertex_fan_counts(const Mesh& mesh, const InteriorFacets& facets);

}  // namespace sqe
