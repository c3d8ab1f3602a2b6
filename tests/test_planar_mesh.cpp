// to_planar and planar_if_flat: which triangle meshes the program takes as planar.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "sqe/errors.h"
#include "sqe/mesh.h"

namespace sqe {
namespace {

/// Two triangles of the unit square at height z for vertex 2, uv on every vertex.
Mesh square(double z) {
  Mesh mesh;
  mesh.vertices.resize(4, 3);
  mesh.vertices << 0, 0, 0, 1, 0, 0, 1, 1, z, 0, 1, 0;
  mesh.elements.resize(2, 3);
  mesh.elements << 0, 1, 2, 0, 2, 3;
  mesh.uv = mesh.vertices.leftCols(2);
  return mesh;
}

TEST(PlanarMesh, FlatWithinToleranceDropsZAndKeepsTheRest) {
  const double diagonal = std::sqrt(2.0);
  const Mesh mesh = square(0.5e-6 * diagonal);  // inside 1e-6 x the bounding-box diagonal
  const Mesh planar = planar_if_flat(mesh);
  ASSERT_TRUE(planar.is_planar());
  EXPECT_EQ(planar.vertices, mesh.vertices.leftCols(2));
  EXPECT_EQ(planar.elements, mesh.elements);
  EXPECT_EQ(planar.uv, mesh.uv);
  EXPECT_EQ(to_planar(mesh).vertices, planar.vertices);
}

TEST(PlanarMesh, OutOfPlaneStaysASurfaceAndToPlanarNamesTheVertex) {
  const Mesh mesh = square(0.1);
  const Mesh kept = planar_if_flat(mesh);
  EXPECT_EQ(kept.dimension(), 3);
  EXPECT_EQ(kept.vertices, mesh.vertices);
  try {
    to_planar(mesh);
    FAIL() << "to_planar accepted a mesh with |z| = 0.1";
  } catch (const MeshError& e) {
    EXPECT_NE(std::string(e.what()).find("vertex 2 has |z| = 0.1"), std::string::npos) << e.what();
  }
  // A looser tolerance takes the same mesh as planar.
  EXPECT_TRUE(planar_if_flat(mesh, 0.1).is_planar());
}

TEST(PlanarMesh, TetsAndTwoDimensionalMeshesAsTheyAre) {
  Mesh tet;
  tet.vertices = Eigen::MatrixXd::Identity(4, 3);
  tet.elements.resize(1, 4);
  tet.elements << 0, 1, 2, 3;
  EXPECT_TRUE(planar_if_flat(tet).is_tetrahedral());
  EXPECT_THROW(to_planar(tet), MeshError);
  Mesh flat = square(0);
  flat.vertices = flat.vertices.leftCols(2).eval();
  EXPECT_EQ(planar_if_flat(flat).vertices, flat.vertices);
}

}  // namespace
}  // namespace sqe
