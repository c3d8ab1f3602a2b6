// Interior edges / faces, boundary loops, components and manifoldness checks.
#include <cmath>

#include "sqe/errors.h"
#include "sqe/mesh_generators.h"
#include "sqe/mesh_validation.h"
#include "sqe/parallelism.h"
#include "sqe/topology.h"
#include "test_support.h"

namespace sqe {
namespace {

Mesh concatenate(const Mesh& a, const Mesh& b) {
  Mesh m;
  m.vertices.resize(a.vertex_count() + b.vertex_count(), a.dimension());
  m.vertices << a.vertices, b.vertices;
  m.elements.resize(a.element_count() + b.element_count(), a.simplex_size());
  m.elements << a.elements, (b.elements.array() + a.vertex_count()).matrix();
  return m;
}

TEST(MeshFingerprint, EqualForEqualMeshesAndAnyThreadCountChangedByOneBit) {
  // 300 x 300 cells: the vertex and element arrays span several 64 KiB chunks.
  const Mesh mesh = planar_grid(300, 300, 1.0, 1.0);
  const std::uint64_t hash = mesh_fingerprint(mesh);
  EXPECT_EQ(mesh_fingerprint(Mesh(mesh)), hash);
  {
    const ThreadLimit one(1);
    EXPECT_EQ(mesh_fingerprint(mesh), hash);
  }
  Mesh moved = mesh;
  moved.vertices(moved.vertex_count() - 7, 1) = std::nextafter(moved.vertices(moved.vertex_count() - 7, 1), 2.0);
  EXPECT_NE(mesh_fingerprint(moved), hash);
  Mesh renumbered = mesh;
  std::swap(renumbered.elements(12345, 0), renumbered.elements(12345, 1));
  EXPECT_NE(mesh_fingerprint(renumbered), hash);
  Mesh shorter = mesh;
  shorter.elements.conservativeResize(mesh.element_count() - 1, Eigen::NoChange);
  EXPECT_NE(mesh_fingerprint(shorter), hash);
}

TEST(Topology, GridInteriorEdgesWithLeftAndRight) {
  const int nx = 7, ny = 4;
  const Mesh mesh = planar_grid(nx, ny);
  const InteriorFacets facets = interior_facets(mesh);
  const int edges = nx * (ny + 1) + (nx + 1) * ny + nx * ny;
  EXPECT_EQ(facets.count(), edges - 2 * (nx + ny));
  for (Index e = 0; e < facets.count(); ++e) {
    const Index a = facets.vertices(e, 0), b = facets.vertices(e, 1);
    auto runs = [&](Index t, Index from, Index to) {
      for (int k = 0; k < 3; ++k)
        if (mesh.elements(t, k) == from && mesh.elements(t, (k + 1) % 3) == to) return true;
      return false;
    };
    EXPECT_TRUE(runs(facets.left(e), a, b)) << "edge " << e;
    EXPECT_TRUE(runs(facets.right(e), b, a)) << "edge " << e;
  }
}

TEST(Topology, BoundaryLoopsAndComponents) {
  const Mesh one = planar_grid(3, 2);
  const auto loops = boundary_loops(one);
  ASSERT_EQ(loops.size(), 1u);
  EXPECT_EQ(loops[0].size(), 10u);
  const Mesh two = concatenate(one, planar_grid(2, 2));
  EXPECT_EQ(boundary_loops(two).size(), 2u);
  const Components c = connected_components(two);
  EXPECT_EQ(c.count, 2);
  EXPECT_EQ(c.vertex_component(0), 0);
  EXPECT_EQ(c.vertex_component(two.vertex_count() - 1), 1);
  EXPECT_EQ(c.element_component(two.element_count() - 1), 1);
}

TEST(Topology, BoundaryLoopsFromTheInteriorFacetsAreTheSameLoops) {
  // One loop, two components, a hole (two loops), and a vertex where two boundary runs meet
  // (two triangles touching at a corner: two half-edges leave it).
  Mesh holed = planar_grid(4, 4);
  std::vector<int> kept;
  for (Index t = 0; t < holed.element_count(); ++t)
    if (t != 10 && t != 11 && t != 12 && t != 13) kept.push_back(static_cast<int>(t));
  Mesh ring = holed;
  ring.elements.resize(static_cast<Index>(kept.size()), 3);
  for (size_t k = 0; k < kept.size(); ++k) ring.elements.row(static_cast<Index>(k)) = holed.elements.row(kept[k]);
  Mesh corner = planar_grid(1, 1);  // (0,1,3), (0,3,2)
  corner.vertices.conservativeResize(6, 3);
  corner.vertices.row(4) << 2, 1, 0;
  corner.vertices.row(5) << 2, 2, 0;
  corner.elements.conservativeResize(3, 3);
  corner.elements.row(2) << 3, 4, 5;
  const Mesh disk = test::jittered_grid(9, 7, 2);
  for (const Mesh* mesh : std::vector<const Mesh*>{&disk, &ring, &corner}) {
    const auto loops = boundary_loops(*mesh);
    EXPECT_EQ(boundary_loops(*mesh, interior_facets(*mesh)), loops);
  }
  const Mesh two = concatenate(disk, ring);
  EXPECT_EQ(boundary_loops(two, interior_facets(two)), boundary_loops(two));
  EXPECT_EQ(boundary_loops(ring).size(), 2u);
  EXPECT_EQ(boundary_loops(two).size(), 3u);
  InteriorFacets broken = interior_facets(disk);
  broken.left(0) = static_cast<int>(disk.element_count());
  EXPECT_THROW(boundary_loops(disk, broken), InvalidArgument);
}

TEST(Topology, TetBoxFacesAndOrientation) {
  const Mesh box = tet_box(3, 2, 2);
  EXPECT_EQ(box.element_count(), 72);
  const InteriorFacets facets = interior_facets(box);
  const Index boundary = 2 * 2 * (3 * 2 + 2 * 2 + 3 * 2);
  EXPECT_EQ(facets.count(), (4 * box.element_count() - boundary) / 2);
  EXPECT_NO_THROW(validate_mesh(box, "box"));
  EXPECT_EQ(connected_components(box).count, 1);
}

TEST(Topology, NonManifoldEdgeIsNamed) {
  Mesh fin = planar_grid(1, 1);  // triangles (0,1,3), (0,3,2)
  fin.vertices.conservativeResize(5, 3);
  fin.vertices.col(2).setZero();
  fin.vertices.row(4) << 0.5, 0.5, 1.0;
  fin.elements.conservativeResize(3, 3);
  fin.elements.row(2) << 0, 4, 3;
  try {
    interior_facets(fin);
    FAIL() << "fin accepted";
  } catch (const MeshError& e) {
    EXPECT_NE(std::string(e.what()).find("non-manifold edge (0, 3): shared by 3 elements"), std::string::npos) << e.what();
  }
}

TEST(Topology, InconsistentOrientationIsNamed) {
  Mesh mesh = planar_grid(2, 1);
  mesh.elements.row(1) = mesh.elements.row(1).reverse().eval();
  EXPECT_THROW(interior_facets(mesh), MeshError);
  try {
    validate_mesh(mesh, "m.obj");
  } catch (const MeshError& e) {
    EXPECT_NE(std::string(e.what()).find("m.obj: inconsistent orientation: triangles"), std::string::npos) << e.what();
  }
}

TEST(Topology, BowTieVertexHasTwoFans) {
  Mesh bow;
  bow.vertices.resize(5, 2);
  bow.vertices << 0, 0, 1, -1, 1, 1, -1, 1, -1, -1;
  bow.elements.resize(2, 3);
  bow.elements << 0, 1, 2, 0, 3, 4;
  const Eigen::VectorXi fans = vertex_fan_counts(bow, interior_facets(bow));
  EXPECT_EQ(fans(0), 2);
  EXPECT_EQ(fans(1), 1);
  EXPECT_THROW(validate_mesh(bow), MeshError);
}

TEST(Validation, DegenerateAndUnreferencedAreReportedByIndex) {
  Mesh flat = planar_grid(2, 2);
  flat.vertices.row(1) << 0.25, 0.25;  // onto the diagonal (0,0)-(0.5,0.5): triangle (0, 1, 4) is flat
  try {
    validate_mesh(flat, "flat");
    FAIL();
  } catch (const MeshError& e) {
    EXPECT_NE(std::string(e.what()).find("flat: triangle 0 has zero area"), std::string::npos) << e.what();
  }
  Mesh extra = planar_grid(2, 2);
  extra.vertices.conservativeResize(10, 2);
  extra.vertices.row(9) << 5, 5;
  try {
    validate_mesh(extra, "extra");
    FAIL();
  } catch (const MeshError& e) {
    EXPECT_NE(std::string(e.what()).find("1 unreferenced vertices (first: vertex 9)"), std::string::npos) << e.what();
  }
  ValidationOptions allow;
  allow.allow_unreferenced_vertices = true;
  EXPECT_NO_THROW(validate_mesh(extra, "extra", allow));
}

}  // namespace
}  // namespace sqe
