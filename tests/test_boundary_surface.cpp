// The boundary surface of a tet mesh: closed, the face count of the box subdivision,
// outward (its divergence-theorem volume is the sum of the tet volumes), each face on its tet;
// and the OBJ / PLY writers, which write it for tet meshes.
#include <Eigen/Geometry>
#include <cmath>
#include <map>
#include <set>

#include "sqe/boundary_surface.h"
#include "sqe/errors.h"
#include "sqe/io/mesh_io.h"
#include "sqe/topology.h"
#include "test_support.h"

namespace sqe {
namespace {

/// Volume enclosed by a closed triangle surface, sum of (1/6) a . (b x c) (divergence theorem):
/// positive for outward faces.
double enclosed_volume(const Mesh& surface) {
  double volume = 0.0;
  for (Index f = 0; f < surface.element_count(); ++f) {
    const Eigen::Vector3d a = surface.vertices.row(surface.elements(f, 0)).transpose();
    const Eigen::Vector3d b = surface.vertices.row(surface.elements(f, 1)).transpose();
    const Eigen::Vector3d c = surface.vertices.row(surface.elements(f, 2)).transpose();
    volume += a.dot(b.cross(c)) / 6.0;
  }
  return volume;
}

/// A tet box bent smoothly (every tet stays positive, no face stays axis-aligned).
Mesh bent_box(int nx, int ny, int nz) {
  Mesh box = tet_box(nx, ny, nz, 2.0, 1.0, 1.5);
  for (Index v = 0; v < box.vertex_count(); ++v) {
    const double x = box.vertices(v, 0), y = box.vertices(v, 1), z = box.vertices(v, 2);
    box.vertices.row(v) << x + 0.1 * std::sin(2 * y + z), y + 0.15 * x * z, z + 0.1 * std::cos(x + y);
  }
  return box;
}

class BoxBoundary : public ::testing::TestWithParam<std::tuple<int, int, int>> {};

TEST_P(BoxBoundary, ClosedWithTheFaceCountOfTheSubdivisionAndOutward) {
  const auto [nx, ny, nz] = GetParam();
  const Mesh box = bent_box(nx, ny, nz);
  const BoundarySurface boundary = boundary_surface(box);
  // Two triangles per boundary square; the vertices of the grid's surface.
  EXPECT_EQ(boundary.face_count(), 4 * (nx * ny + ny * nz + nz * nx));
  EXPECT_EQ(boundary.surface.vertex_count(), (nx + 1) * (ny + 1) * (nz + 1) - (nx - 1) * (ny - 1) * (nz - 1));
  // Closed and consistently oriented: every edge interior (interior_facets throws on an edge run
  // twice the same way), no boundary loop, Euler characteristic 2 (a sphere).
  const InteriorFacets edges = interior_facets(boundary.surface);
  EXPECT_EQ(2 * edges.count(), 3 * boundary.face_count());
  EXPECT_TRUE(boundary_loops(boundary.surface).empty());
  EXPECT_EQ(boundary.surface.vertex_count() - edges.count() + boundary.face_count(), 2);
  // Outward: the enclosed volume is the sum of the tet volumes (not minus it).
  EXPECT_NEAR(enclosed_volume(boundary.surface), element_measures(box).sum(), 1e-12);
  // Each face is a face of its tet, and the tet's fourth vertex lies behind it.
  for (Index f = 0; f < boundary.face_count(); ++f) {
    const Index t = boundary.tet(f);
    std::set<Index> tet_vertices;
    for (int a = 0; a < 4; ++a) tet_vertices.insert(box.elements(t, a));
    Eigen::Vector3d p[3];
    for (int a = 0; a < 3; ++a) {
      const Index v = boundary.vertex(boundary.surface.elements(f, a));
      ASSERT_EQ(tet_vertices.erase(v), 1u) << "face " << f << " is not on tet " << t;
      p[a] = box.vertices.row(v).transpose();
    }
    const Eigen::Vector3d inside = box.vertices.row(*tet_vertices.begin()).transpose();
    EXPECT_LT((inside - p[0]).dot((p[1] - p[0]).cross(p[2] - p[0])), 0.0) << "face " << f;
  }
  // The vertex map: increasing tet-mesh indices, the same positions.
  for (Index v = 0; v < boundary.surface.vertex_count(); ++v) {
    if (v > 0) {
      EXPECT_LT(boundary.vertex(v - 1), boundary.vertex(v));
    }
    EXPECT_EQ(boundary.surface.vertices.row(v), box.vertices.row(boundary.vertex(v)));
  }
}

INSTANTIATE_TEST_SUITE_P(Sizes, BoxBoundary,
                         ::testing::Values(std::make_tuple(1, 1, 1), std::make_tuple(2, 3, 1), std::make_tuple(3, 3, 3)));

TEST(BoundarySurface, PerTetValuesGoToTheirFaces) {
  const Mesh box = tet_box(2, 1, 1);
  const BoundarySurface boundary = boundary_surface(box);
  const Eigen::VectorXd values = Eigen::VectorXd::LinSpaced(box.element_count(), 1.0, 12.0);
  const Eigen::VectorXd faces = per_boundary_face(boundary, values);
  ASSERT_EQ(faces.size(), boundary.face_count());
  for (Index f = 0; f < boundary.face_count(); ++f) EXPECT_EQ(faces(f), values(boundary.tet(f)));
  // Every Kuhn tet of one cube touches the cube's surface: all 12 tets appear.
  EXPECT_EQ(std::set<int>(boundary.tet.data(), boundary.tet.data() + boundary.tet.size()).size(), 12u);
}

TEST(BoundarySurface, RefusesTrianglesAndNonManifoldFaces) {
  EXPECT_THROW(boundary_surface(planar_grid(2, 2)), MeshError);
  Mesh fan;  // three tets on the face (0, 1, 2)
  fan.vertices.resize(6, 3);
  fan.vertices << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, -1, 1, 1, 1;
  fan.elements.resize(3, 4);
  fan.elements << 0, 1, 2, 3, 0, 2, 1, 4, 0, 1, 2, 5;
  try {
    boundary_surface(fan);
    ADD_FAILURE() << "non-manifold face accepted";
  } catch (const MeshError& e) {
    EXPECT_EQ(std::string(e.what()), "non-manifold face (0, 1, 2) is shared by 3 tetrahedra: 0 1 2");
  }
}

TEST(BoundarySurface, TetMeshWrittenToObjOffPlyIsItsBoundary) {
  Mesh box = bent_box(2, 2, 1);
  box.uv = box.vertices.leftCols(2);
  const BoundarySurface boundary = boundary_surface(box);
  for (const std::string format : {"obj", "off", "ply"}) {
    const std::string path = test::temp_path("box_boundary." + format);
    write_mesh(path, box, {{"tet", Eigen::VectorXd::LinSpaced(box.element_count(), 0.0, 1.0)}});
    const Mesh back = read_mesh(path).mesh;
    EXPECT_EQ(back.elements, boundary.surface.elements) << format;
    EXPECT_LT((back.vertices - boundary.surface.vertices).cwiseAbs().maxCoeff(), 1e-5) << format;
    if (format != "off") {
      EXPECT_LT((back.uv - boundary.surface.uv).cwiseAbs().maxCoeff(), 1e-5) << format;
    }
  }
  EXPECT_THROW(write_mesh(test::temp_path("short.ply"), box, {{"tet", Eigen::VectorXd::Zero(3)}}), InvalidArgument);
}

}  // namespace
}  // namespace sqe
