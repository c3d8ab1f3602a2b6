#include "sqe/boundary_surface.h"

#include <algorithm>
#include <array>
#include <string>
#include <tuple>
#include <vector>

#include "sqe/errors.h"

namespace sqe {
namespace {

/// The face opposite each vertex of a tet (a, b, c, d), ordered so that its normal points away
/// from that vertex when the tet has positive volume: (b, c, d), (a, d, c), (a, b, d), (a, c, b).
constexpr int kOppositeFace[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};

struct TetFace {
  std::array<int, 3> key;  // sorted vertex indices
  int tet;
  int local;  // 0..3: the face opposite this vertex of the tet
  bool operator<(const TetFace& other) const {
    return std::tie(key, tet, local) < std::tie(other.key, other.tet, other.local);
  }
};

}  // namespace

BoundarySurface boundary_surface(const Mesh& tets) {
  if (!tets.is_tetrahedral()) throw MeshError("boundary_surface needs a tetrahedral mesh (4 vertices per element)");
  if (tets.dimension() != 3) throw MeshError("boundary_surface: tetrahedra need 3D vertices");
  const Index count = tets.element_count();
  std::vector<TetFace> faces;
  faces.reserve(static_cast<size_t>(count) * 4);
  for (Index t = 0; t < count; ++t)
    for (int local = 0; local < 4; ++local) {
      std::array<int, 3> key;
      for (int a = 0; a < 3; ++a) key[a] = tets.elements(t, kOppositeFace[local][a]);
      std::sort(key.begin(), key.end());
      faces.push_back({key, static_cast<int>(t), local});
    }
  std::sort(faces.begin(), faces.end());

  std::vector<const TetFace*> kept;
  for (size_t first = 0; first < faces.size();) {
    size_t last = first + 1;
    while (last < faces.size() && faces[last].key == faces[first].key) ++last;
    if (last - first > 2) {
      std::string message = "non-manifold face (" + std::to_string(faces[first].key[0]) + ", " +
                            std::to_string(faces[first].key[1]) + ", " + std::to_string(faces[first].key[2]) +
                            ") is shared by " + std::to_string(last - first) + " tetrahedra:";
      for (size_t i = first; i < last; ++i) message += " " + std::to_string(faces[i].tet);
      throw MeshError(message);
    }
    if (last - first == 1) kept.push_back(&faces[first]);
    first = last;
  }

  BoundarySurface boundary;
  std::vector<int> surface_index(static_cast<size_t>(tets.vertex_count()), -1);
  for (const TetFace* face : kept)
    for (int v : face->key) surface_index[static_cast<size_t>(v)] = 0;
  std::vector<int> used;
  for (size_t v = 0; v < surface_index.size(); ++v)
    if (surface_index[v] == 0) {
      surface_index[v] = static_cast<int>(used.size());
      used.push_back(static_cast<int>(v));
    }
  const Index vertex_count = static_cast<Index>(used.size());
  const bool with_uv = tets.uv.rows() == tets.vertex_count() && tets.uv.cols() == 2 && tets.uv.rows() > 0;
  boundary.vertex.resize(vertex_count);
  boundary.surface.vertices.resize(vertex_count, 3);
  if (with_uv) boundary.surface.uv.resize(vertex_count, 2);
  for (Index v = 0; v < vertex_count; ++v) {
    boundary.vertex(v) = used[static_cast<size_t>(v)];
    boundary.surface.vertices.row(v) = tets.vertices.row(used[static_cast<size_t>(v)]);
    if (with_uv) boundary.surface.uv.row(v) = tets.uv.row(used[static_cast<size_t>(v)]);
  }
  const Index face_count = static_cast<Index>(kept.size());
  boundary.surface.elements.resize(face_count, 3);
  boundary.tet.resize(face_count);
  for (Index f = 0; f < face_count; ++f) {
    const TetFace& face = *kept[static_cast<size_t>(f)];
    for (int a = 0; a < 3; ++a)
      boundary.surface.elements(f, a) = surface_index[static_cast<size_t>(tets.elements(face.tet, kOppositeFace[face.local][a]))];
    boundary.tet(f) = face.tet;
  }
  return boundary;
}

Eigen::VectorXd per_boundary_face(const BoundarySurface& boundary, const Eigen::VectorXd& values) {
  Eigen::VectorXd per_face(boundary.face_count());
  for (Index f = 0; f < boundary.face_count(); ++f) {
    const Index t = boundary.tet(f);
    if (t >= values.size())
      throw InvalidArgument("per_boundary_face: " + std::to_string(values.size()) + " values for a mesh with tet " +
                            std::to_string(t));
    per_face(f) = values(t);
  }
  return per_face;
}

}  // namespace sqe
