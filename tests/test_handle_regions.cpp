// Handle files with regions: box, sphere and boundary selections checked against the
// vertices known from the generators' layouts, exact quarter-turn rotations, roi, and every error
// with its message.
#include <algorithm>
#include <fstream>
#include <sstream>

#include "sqe/errors.h"
#include "sqe/io/handle_regions.h"
#include "sqe/io/handles_io.h"
#include "sqe/mesh_generators.h"
#include "sqe/topology.h"
#include "test_support.h"

namespace sqe {
namespace {

HandleSet parse(const std::string& text, const Mesh& mesh, int dimension = 0) {
  std::istringstream in(text);
  return parse_handles(in, "h.txt", mesh, dimension ? dimension : mesh.dimension());
}

/// The ParseError message of parsing `text`, or "" when it parses.
std::string error_of(const std::string& text, const Mesh& mesh, int dimension = 0) {
  try {
    parse(text, mesh, dimension);
  } catch (const ParseError& e) {
    return e.what();
  }
  return "";
}

TEST(HandleRegions, BoxOnAGridSelectsTheVerticesInside) {
  const Mesh grid = planar_grid(4, 4);  // vertex (i, j) at (i/4, j/4), index 5 j + i
  const HandleSet h = parse("fixed box 0.2 0.2 0.6 0.8\n", grid);
  EXPECT_EQ(h.vertices, (std::vector<Index>{6, 7, 11, 12, 16, 17}));  // i in {1, 2}, j in {1, 2, 3}
  ASSERT_EQ(h.positions.rows(), 6);
  for (Index k = 0; k < 6; ++k) EXPECT_EQ(h.positions.row(k), grid.vertices.row(h.vertices[k]));
  // Bounds are inclusive: a box edge on a grid line takes that line.
  EXPECT_EQ(parse("fixed box 0 0 0.25 0.25", grid).vertices, (std::vector<Index>{0, 1, 5, 6}));
}

TEST(HandleRegions, SphereOnATetBoxSelectsTheCentreAndItsSixNeighbours) {
  const Mesh box = tet_box(2, 2, 2);  // vertices on the lattice {0, 0.5, 1}^3
  const HandleSet h = parse("fixed sphere 0.5 0.5 0.5 0.5", box);
  ASSERT_EQ(h.vertices.size(), 7u);
  Index centre = 0;
  for (Index k = 0; k < 7; ++k) {
    const Eigen::RowVector3d d = box.vertices.row(h.vertices[k]) - Eigen::RowVector3d(0.5, 0.5, 0.5);
    EXPECT_TRUE(d.squaredNorm() == 0.25 || d.squaredNorm() == 0) << d;
    centre += d.squaredNorm() == 0;
  }
  EXPECT_EQ(centre, 1);
  EXPECT_TRUE(std::is_sorted(h.vertices.begin(), h.vertices.end()));
  // The next lattice shell is at distance sqrt(0.5) > 0.7: the same 7 up to there.
  EXPECT_EQ(parse("fixed sphere 0.5 0.5 0.5 0.7", box).vertices, h.vertices);
  EXPECT_EQ(parse("fixed sphere 0.5 0.5 0.5 0.71", box).vertices.size(), 19u);  // + 12 edge midpoints
}

TEST(HandleRegions, BoundaryOfAGridIsItsFourNBoundaryVertices) {
  for (int n : {2, 5, 8}) {
    const Mesh grid = planar_grid(n, n);
    const HandleSet h = parse("fixed boundary", grid);
    ASSERT_EQ(h.vertices.size(), static_cast<size_t>(4 * n)) << n;
    for (Index v : h.vertices) {
      const Index i = v % (n + 1), j = v / (n + 1);
      EXPECT_TRUE(i == 0 || j == 0 || i == n || j == n) << v;
    }
    EXPECT_EQ(parse("fixed boundary loop 0", grid).vertices, h.vertices);
  }
}

TEST(HandleRegions, BoundaryOfADiskSurfaceIsItsLoop) {
  const Mesh disk = curved_patch(6, 0.4);
  std::vector<Index> loop = boundary_loops(disk).at(0);
  std::sort(loop.begin(), loop.end());
  EXPECT_EQ(loop.size(), 24u);
  const HandleSet h = parse("fixed boundary loop 0", disk);
  EXPECT_EQ(h.vertices, loop);
  EXPECT_EQ(h.positions.cols(), 3);
  EXPECT_EQ(error_of("fixed boundary loop 1", disk),
            "h.txt:1: boundary loop 1 out of range: the mesh has 1 boundary loop(s), numbered from 0");
}

TEST(HandleRegions, BoundaryOfATetBoxIsItsSurface) {
  const Mesh box = tet_box(2, 2, 2);  // 27 lattice points, only the centre is interior
  const HandleSet h = parse("fixed boundary", box);
  ASSERT_EQ(h.vertices.size(), 26u);
  for (Index v : h.vertices) EXPECT_NE(box.vertices.row(v), Eigen::RowVector3d(0.5, 0.5, 0.5));
  EXPECT_EQ(error_of("fixed boundary loop 0", box),
            "h.txt:1: 'boundary loop K' needs a triangle mesh; a tet mesh's boundary is a closed surface: use 'boundary'");
}

TEST(HandleRegions, QuarterTurnsAreExact) {
  const Mesh grid = planar_grid(4, 4);
  // The right column i = 4 turned by 90 degrees about (0.5, 0.5): (1, y) -> (1 - y, 0.5 + 0.5).
  const HandleSet h = parse("moved box 0.9 0 1 1 rotate 90 about 0.5 0.5", grid);
  ASSERT_EQ(h.vertices, (std::vector<Index>{4, 9, 14, 19, 24}));
  for (Index k = 0; k < 5; ++k) {
    const double y = 0.25 * static_cast<double>(k);
    EXPECT_EQ(h.positions(k, 0), 1.0 - y);
    EXPECT_EQ(h.positions(k, 1), 1.0);
  }
  const HandleSet minus = parse("moved box 0.9 0 1 1 rotate -270 about 0.5 0.5", grid);
  EXPECT_EQ(minus.positions, h.positions);
  // 3D: about the z axis by default, about x when asked.
  const Mesh box = tet_box(2, 2, 2);
  const HandleSet z = parse("moved box 0.9 0.9 0.9 1 1 1 rotate 90 about 0 0 0", box);
  ASSERT_EQ(z.vertices.size(), 1u);
  EXPECT_EQ(z.positions.row(0), Eigen::RowVector3d(-1, 1, 1));
  const HandleSet x = parse("moved box 0.9 0.9 0.9 1 1 1 rotate 90 axis 2 0 0 about 0 0 0.5", box);
  EXPECT_EQ(x.positions.row(0), Eigen::RowVector3d(1, -0.5, 1.5));
  // A general angle agrees with cos/sin to rounding.
  const HandleSet g = parse("moved box 0.9 0.9 0.9 1 1 1 rotate 30 about 0 0 0", box);
  const double c = std::cos(M_PI / 6), s = std::sin(M_PI / 6);
  EXPECT_NEAR(g.positions(0, 0), c - s, 1e-15);
  EXPECT_NEAR(g.positions(0, 1), s + c, 1e-15);
  EXPECT_NEAR(g.positions(0, 2), 1.0, 1e-15);
}

TEST(HandleRegions, FixedMovedAndExplicitLinesTogether) {
  const Mesh grid = planar_grid(4, 4);
  const HandleSet h = parse("# the left column stays\nfixed box 0 0 0 1\nmoved box 1 0 1 1 translate 0.5 -1\n12 7 8\n", grid);
  ASSERT_EQ(h.vertices.size(), 11u);
  EXPECT_EQ(h.vertices[0], 0);
  EXPECT_EQ(h.vertices[5], 4);
  EXPECT_EQ(h.vertices[10], 12);
  EXPECT_EQ(h.positions.row(5), Eigen::RowVector2d(1.5, -1));
  EXPECT_EQ(h.positions.row(9), Eigen::RowVector2d(1.5, 0));
  EXPECT_EQ(h.positions.row(10), Eigen::RowVector2d(7, 8));
}

TEST(HandleRegions, RoiFixesEverythingOutside) {
  const Mesh grid = planar_grid(4, 4);
  // Inside the roi: columns 1..3; the moved handle in column 2. Fixed: columns 0 and 4.
  const HandleSet h = parse("roi box 0.2 0 0.8 1\nmoved box 0.5 0.5 0.5 0.5 translate 0 0.1\n", grid);
  ASSERT_EQ(h.vertices.size(), 11u);
  for (size_t k = 0; k < 10; ++k) {
    const Index i = h.vertices[k] % 5;
    EXPECT_TRUE(i == 0 || i == 4);
    EXPECT_EQ(h.positions.row(static_cast<Index>(k)), grid.vertices.row(h.vertices[k]));
  }
  EXPECT_EQ(h.vertices[10], 12);
  EXPECT_EQ(h.positions(10, 1), 0.5 + 0.1);
  EXPECT_EQ(error_of("roi box 0 0 0.8 1\nroi box 0 0 0.8 1", grid), "h.txt:2: only one roi line per file (the first is on line 1)");
  EXPECT_EQ(error_of("roi box -1 -1 2 2", grid), "h.txt:1: roi selects every vertex, so it fixes none");
  EXPECT_EQ(error_of("roi box 0.2 0 0.8 1\nfixed box 0 0 0 0", grid),
            "h.txt:2: conflicting constraints: vertex 0 is already constrained on line 1");
}

TEST(HandleRegions, ErrorsNameTheLine) {
  const Mesh grid = planar_grid(4, 4);
  const Mesh box = tet_box(2, 2, 2);
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"fixed box 0.3 0.3 0.4 0.4", "h.txt:1: region 'box 0.3 0.3 0.4 0.4' selects no vertex"},
      {"fixed box 0 0 0.5 0.5\nmoved box 0.5 0.5 1 1 translate 1 0",
       "h.txt:2: conflicting constraints: vertex 12 is already constrained on line 1"},
      {"3 0 0\nfixed box 0 0 1 0", "h.txt:2: conflicting constraints: vertex 3 is already constrained on line 1"},
      {"fixed box 0 0 1 1", "h.txt:1: region selects all 25 vertices (nothing would be left to deform)"},
      {"fixed box 0 0 x 1", "h.txt:1: malformed box number 'x'"},
      {"fixed sphere 0 0 inf", "h.txt:1: non-finite sphere number 'inf'"},
      {"fixed sphere 0 0 0", "h.txt:1: sphere radius must be > 0, got 0"},
      {"fixed box 0 0 0 1 1 1",
       "h.txt:1: box needs 4 numbers 'x0 y0 x1 y1' on a 2-dimensional mesh, got 6 ('0 0 0 1 1 1')"},
      {"fixed box 1 0 0 1", "h.txt:1: box corner x0 = 1 is greater than x1 = 0"},
      {"fixed sphere 0 0 0 1", "h.txt:1: sphere needs 3 numbers 'cx cy r' on a 2-dimensional mesh, got 4 ('0 0 0 1')"},
      {"fixed boundary loop 1", "h.txt:1: boundary loop 1 out of range: the mesh has 1 boundary loop(s), numbered from 0"},
      {"fixed boundary loop -1", "h.txt:1: boundary loop '-1' is not an integer >= 0"},
      {"fixed boundary 3", "h.txt:1: expected 'boundary' or 'boundary loop K', got 'boundary 3'"},
      {"fixed cube 0 0 1 1", "h.txt:1: unknown region 'cube' (box, sphere or boundary)"},
      {"fixed", "h.txt:1: 'fixed' needs a region: box, sphere or boundary"},
      {"moved boundary", "h.txt:1: expected 'moved REGION translate ...' or 'moved REGION rotate ...'"},
      {"moved boundary translate 1 2 3",
       "h.txt:1: translate needs 2 numbers 'dx dy' on a 2-dimensional mesh, got 3 ('1 2 3')"},
      {"moved boundary rotate 90 axis 0 0 1 about 0 0", "h.txt:1: 'axis' applies to 3D meshes (a 2D rotation turns about a point)"},
      {"moved boundary rotate 90 0 0", "h.txt:1: expected 'about cx cy' after the rotation angle, got '0'"},
      {"moved boundary rotate ninety about 0 0", "h.txt:1: malformed rotation angle 'ninety'"},
      {"\n\nfixed boundary\nmoved box 0.5 0.5 0.5 0.5 translate 0 0\n4 1 1",
       "h.txt:5: conflicting constraints: vertex 4 is already constrained on line 3"},
      {"grab box 0 0 1 1",
       "h.txt:1: expected 'index x y', 'fixed REGION', 'moved REGION translate|rotate ...' or 'roi REGION', got 'grab'"},
      {"7 0 0 0", "h.txt:1: expected 'index x y', got 4 fields"},
      {"25 0 0", "h.txt:1: vertex index 25 out of range [0, 25)"},
      {"# nothing\n", "h.txt: no handles in file"},
  };
  for (const auto& [text, message] : cases) EXPECT_EQ(error_of(text, grid), message) << text;
  EXPECT_EQ(error_of("moved boundary rotate 90 axis 0 0 0 about 0 0 0", box), "h.txt:1: rotation axis must not be zero");
  EXPECT_EQ(error_of("fixed box 0 0 1 1", box),
            "h.txt:1: box needs 6 numbers 'x0 y0 z0 x1 y1 z1' on a 3-dimensional mesh, got 4 ('0 0 1 1')");
  EXPECT_EQ(error_of("fixed sphere 5 5 5 1", box), "h.txt:1: region 'sphere 5 5 5 1' selects no vertex");
}

TEST(HandleRegions, PinsOfASurfaceNeedExplicitLines) {
  // Pins have 2 coordinates (uv): a planar mesh lifted to z = 0 still selects by x y ...
  Mesh lifted = planar_grid(2, 2);
  lifted.vertices.conservativeResize(Eigen::NoChange, 3);
  lifted.vertices.col(2).setZero();
  EXPECT_EQ(parse("fixed box 0 0 0 1", lifted, 2).vertices, (std::vector<Index>{0, 3, 6}));
  // ... a curved surface cannot say what a rest uv would be.
  EXPECT_EQ(error_of("fixed boundary", curved_patch(4, 0.3), 2),
            "h.txt:1: region lines give rest positions, but this file needs 2-dimensional positions for a "
            "3-dimensional mesh (pins of a surface are uv): list them as 'index u v'");
  EXPECT_EQ(parse("0 0.5 0.5\n1 1 1\n", curved_patch(4, 0.3), 2).positions.cols(), 2);
}

TEST(HandleRegions, MeshlessReaderRefusesRegionLines) {
  const std::string path = test::temp_path("regions_meshless.txt");
  std::ofstream(path) << "6 0 0\nfixed boundary\n";
  try {
    read_handles(path, 25, 2);
    FAIL() << "region line accepted without a mesh";
  } catch (const ParseError& e) {
    EXPECT_EQ(std::string(e.what()),
              path + ":2: region line 'fixed ...' needs the mesh: read this file with read_handles(path, rest_mesh)");
  }
  const HandleSet h = read_handles(path, planar_grid(4, 4));
  EXPECT_EQ(h.vertices.size(), 17u);  // interior vertex 6 and the 16 boundary vertices
}

}  // namespace
}  // namespace sqe
