// Tet quality in mesh_validation: the volume-length ratio of known tets, the sliver
// rule of ValidationOptions, and the summary sqe check reports.
#include <cmath>
#include <sstream>
#include <vector>

#include "sqe/errors.h"
#include "sqe/mesh_validation.h"
#include "test_support.h"

namespace sqe {
namespace {

Mesh one_tet(const Eigen::Matrix<double, 4, 3>& corners) {
  Mesh mesh;
  mesh.vertices = corners;
  mesh.elements.resize(1, 4);
  mesh.elements << 0, 1, 2, 3;
  return mesh;
}

TEST(TetQuality, KnownTets) {
  Eigen::Matrix<double, 4, 3> regular;  // alternate corners of a cube: the regular tet
  regular << 0, 0, 0, 1, 1, 0, 1, 0, 1, 0, 1, 1;
  EXPECT_NEAR(element_quality(one_tet(regular))(0), 1.0, 1e-15);
  Eigen::Matrix<double, 4, 3> reference;  // edges 1, 1, 1, sqrt 2 x 3: V = 1/6, l_rms^2 = 9/6
  reference << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1;
  EXPECT_NEAR(element_quality(one_tet(reference))(0), std::sqrt(2.0) / std::pow(1.5, 1.5), 1e-15);
  // A flat sliver over a unit square, diagonals at heights 0 and h: V = h/3, l_rms^2 = (8 + 4 h^2) / 6.
  for (const double h : {0.1, 0.01}) {
    Eigen::Matrix<double, 4, 3> sliver;
    sliver << 0, 0, 0, 1, 1, 0, 0, 1, h, 1, 0, h;
    const double rms2 = (8.0 + 4.0 * h * h) / 6.0;
    EXPECT_NEAR(element_quality(one_tet(sliver))(0), 6.0 * std::sqrt(2.0) * (h / 3.0) / std::pow(rms2, 1.5), 1e-15) << h;
  }
}

TEST(TetQuality, SliverRuleOfValidationAndTheSummary) {
  Mesh box = tet_box(2, 2, 2);
  box.vertices.row(2) << 0.7525, 0.2475, 0.0;  // flattens tet 6 (see test_cli_check.cpp)
  EXPECT_NO_THROW(validate_mesh(box, "box"));    // default: slivers accepted
  ValidationOptions strict;
  strict.sliver_quality = kSliverQuality;
  const double quality = element_quality(box)(6);
  try {
    validate_mesh(box, "box", strict);
    ADD_FAILURE() << "sliver accepted";
  } catch (const MeshError& e) {
    std::ostringstream expected;
    expected << "box: 1 tetrahedron is a sliver (quality below 0.05): 6 (" << quality << "); the worst is 6 (" << quality
             << ")";
    EXPECT_EQ(std::string(e.what()), expected.str());
  }
  const QualitySummary summary = summarize_quality(box, 0.5);
  EXPECT_EQ(summary.worst, 6);
  EXPECT_EQ(summary.minimum, quality);
  EXPECT_NEAR(summary.mean, element_quality(box).mean(), 1e-15);
  // Below 0.5: the sliver and tet 7, the other tet of the moved corner (0.359).
  EXPECT_EQ(summary.below, (std::vector<Index>{6, 7}));
  EXPECT_NEAR(summary.below_quality[1], 0.3590241281224194, 1e-12);
  // Triangles have no sliver rule in validate_mesh; the summary still lists what is below.
  const QualitySummary grid = summarize_quality(planar_grid(3, 3), 0.0);
  EXPECT_TRUE(grid.below.empty());
  EXPECT_EQ(grid.describe_below(), "");
  EXPECT_NEAR(grid.minimum, 4.0 * std::sqrt(3.0) * 0.5 / 4.0, 1e-15);  // right isosceles: A = 1/2, sum l^2 = 4 (unit cells)
}

}  // namespace
}  // namespace sqe
