// Every broken file of ../shared/data/bad/ gives its own specific error (skipped without the
// folder). The message names the file and the line, element or vertex.
#include "sqe/errors.h"
#include "sqe/io/mesh_io.h"
#include "sqe/mesh_validation.h"
#include "sqe/quadratic_problem.h"
#include "sqe/mesh_generators.h"
#include "test_support.h"

namespace sqe {
namespace {

struct BadFile {
  const char* name;
  const char* expected;  // substring of the message after "bad/NAME"
};

std::string load_error(const std::string& path, const ValidationOptions& options = {}) {
  try {
    const ReadResult r = read_mesh(path);
    validate_mesh(r.mesh, path, options);
  } catch (const Error& e) {
    return e.what();
  }
  return "(accepted)";
}

class BadInput : public ::testing::TestWithParam<BadFile> {};

TEST_P(BadInput, GivesItsSpecificError) {
  const BadFile bad = GetParam();
  SQE_REQUIRE_DATA_FILE(path, std::string("bad/") + bad.name);
  const std::string message = load_error(path);
  EXPECT_EQ(message.rfind(path, 0), 0u) << "message does not start with the file: " << message;
  EXPECT_NE(message.find(bad.expected), std::string::npos) << "got: " << message;
}

INSTANTIATE_TEST_SUITE_P(
    SharedData, BadInput,
    ::testing::Values(
        BadFile{"bad_degenerate_zero_area.obj", ":63: element 33 repeats vertex 3"},
        BadFile{"bad_disconnected_components.obj", "1 unreferenced vertices (first: vertex 25)"},
        BadFile{"bad_inconsistent_orientation.obj", "inconsistent orientation: triangles 3 and 10 both traverse edge 7 -> 6"},
        BadFile{"bad_inverted_tet.mesh", "tetrahedron 1 is inverted"},
        BadFile{"bad_mixed_quads.obj", ":18: face 0 is a polygon with 4 vertices"},
        BadFile{"bad_nan_coordinate.obj", ":9: vertex 7 has a non-finite coordinate"},
        BadFile{"bad_near_degenerate.obj", "triangle 10 is near-degenerate"},
        BadFile{"bad_no_faces.obj", "no faces or elements: the file has 9 vertices only"},
        BadFile{"bad_nonmanifold_edge.obj", "non-manifold edge (6, 12): shared by 3 elements (10, 11, 32)"},
        BadFile{"bad_nonmanifold_edge_spot.obj", "non-manifold edge (0, 1): shared by 3 elements (0, 1, 1654)"},
        BadFile{"bad_nonmanifold_vertex.obj", "non-manifold vertex 0: 2 separate fans"},
        BadFile{"bad_out_of_range_index.obj", ":59: vertex index 26 out of range"},
        BadFile{"bad_out_of_range_index.off", ":21: element 8 has vertex index 99 out of range [0, 9)"},
        BadFile{"bad_real_beetle_nonmanifold.obj", "non-manifold edge (56, 62)"},
        BadFile{"bad_real_cylinder_polygons.obj", ":759: face 0 is a polygon with 4 vertices"},
        BadFile{"bad_real_stanford_bunny_raw.obj", "1113 unreferenced vertices"},
        BadFile{"bad_real_truck_soup.obj", "inconsistent orientation"},
        BadFile{"bad_truncated.mesh", ":12: truncated: 1 of 2 Tetrahedra"},
        BadFile{"bad_truncated.off", "bad face line '3 12 18': 3 indices announced, 2 given"},
        BadFile{"bad_truncated_spot.off", ":810: truncated: vertex line 807 of 829 has 2 of 3 coordinates"}),
    [](const ::testing::TestParamInfo<BadFile>& info) {
      std::string name = info.param.name;
      for (char& c : name)
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
      return name;
    });

/// Valid meshes whose components the handles leave floating: rejected when constraints are set.
TEST(BadInput, FloatingComponentsAreNamedWhenConstrained) {
  SQE_REQUIRE_DATA_FILE(dir, "bad");
  {
    const Mesh m = read_mesh(dir + "/bad_duplicated_vertices.obj").mesh;
    validate_mesh(m, "dup");  // a valid mesh: two grids with a crack between them
    EXPECT_EQ(coincident_vertex_count(m), 10);  // the data README: 5 duplicated positions
    try {
      check_components_constrained(m, {0, 1}, 2);
      FAIL() << "floating component accepted";
    } catch (const InvalidArgument& e) {
      EXPECT_NE(std::string(e.what()).find("1 of 2 connected components is left floating"), std::string::npos) << e.what();
    }
  }
  {
    const Mesh m = read_mesh(dir + "/bad_triangle_soup_spot.obj").mesh;
    validate_mesh(m, "soup");
    EXPECT_GT(coincident_vertex_count(m), 4133);  // the data README: 4133 duplicated positions
    try {
      check_components_constrained(m, {0, 1, 2}, 1);
      FAIL() << "soup accepted";
    } catch (const InvalidArgument& e) {
      EXPECT_NE(std::string(e.what()).find("1653 of 1654 connected components are left floating"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("unwelded triangle soup"), std::string::npos) << e.what();
    }
  }
  {
    ValidationOptions allow;
    allow.allow_unreferenced_vertices = true;
    const std::string path = dir + "/bad_disconnected_components.obj";
    EXPECT_EQ(load_error(path, allow), "(accepted)");
    const Mesh m = read_mesh(path).mesh;
    EXPECT_THROW(check_components_constrained(m, {0, 1}, 1), InvalidArgument);
  }
}

/// An unwelded seam made on purpose: the grid's middle column duplicated for the right half.
TEST(BadInput, CoincidentVerticesAreCountedPerGroup) {
  const Mesh grid = planar_grid(4, 2, 4.0, 2.0);  // 5 x 3 vertices
  EXPECT_EQ(coincident_vertex_count(grid), 0);
  Eigen::MatrixXd vertices(grid.vertex_count() + 3, 2);
  vertices << grid.vertices, grid.vertices.row(2), grid.vertices.row(7), grid.vertices.row(12);
  Eigen::MatrixXi elements = grid.elements;
  for (Index t = 0; t < elements.rows(); ++t) {
    const bool right = (grid.vertices(elements(t, 0), 0) + grid.vertices(elements(t, 1), 0) +
                        grid.vertices(elements(t, 2), 0)) / 3 > 2.0;
    for (int a = 0; a < 3 && right; ++a)
      for (int k = 0; k < 3; ++k)
        if (elements(t, a) == 2 + 5 * k) elements(t, a) = static_cast<int>(grid.vertex_count()) + k;
  }
  Mesh seam;
  seam.vertices = vertices;
  seam.elements = elements;
  EXPECT_NO_THROW(check_components_constrained(grid, {0, 4}, 2));
  EXPECT_THROW(check_components_constrained(seam, {0, 4}, 2), InvalidArgument);  // two pieces now
  EXPECT_EQ(coincident_vertex_count(seam), 6);  // three pairs
}

}  // namespace
}  // namespace sqe
