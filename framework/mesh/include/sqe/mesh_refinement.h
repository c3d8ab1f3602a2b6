#pragma once
// Other tessellations of a given triangle mesh's shape: uniform 1-to-4 refinement and a jittered
// copy, for studies of how results depend on the tessellation (bench_beta_normalization).
#include <vector>

#include "sqe/mesh.h"

namespace sqe {

/// 1-to-4 midpoint subdivision of a triangle mesh (planar or surface): every triangle (a, b, c)
/// becomes four, with the edge midpoints as new vertices. The original vertices keep their indices
/// 0..|V|-1, midpoints follow; each triangle t becomes rows 4t..4t+3 (corners a, b, c, then the
/// middle one), orientation kept.                       |V'| = |V| + |edges|, |T'| = 4 |T|.
/// Throws InvalidArgument for tet meshes.
Mesh subdivide_triangles(const Mesh& mesh);

/// Conforming red-green refinement of a triangle mesh: the triangles marked (|T| flags), and every
/// triangle with two or more marked neighbours (repeated until none is left), are split 1-to-4 as
/// in subdivide_triangles; a triangle with one split neighbour is bisected from the opposite
/// corner to the midpoint of the shared edge. Original vertices keep their indices, midpoints
/// follow; orientation kept. Throws InvalidArgument for tet meshes or a wrong number of flags.
Mesh refine_triangles(const Mesh& mesh, const std::vector<bool>& marked);

/// A planar triangle mesh with every interior vertex moved by a uniform random offset in the disk
/// of radius amplitude * (its shortest incident edge); an offset that would flip or collapse an
/// incident triangle is halved, up to 4 times, then dropped. Boundary vertices stay, so the shape
/// is the same. Deterministic: std::mt19937(seed), vertices in index order.
/// Throws InvalidArgument when the mesh is not planar or amplitude is not in [0, 0.5).
Mesh jitter_interior_vertices(const Mesh& mesh, double amplitude, unsigned seed);

}  // namespace sqe
