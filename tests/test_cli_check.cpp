// `sqe check` on tet meshes: the quality summary in the report, slivers refused unless
// --allow-slivers, inverted tets always refused; .msh input.
#include <Eigen/Geometry>
#include <cmath>
#include <fstream>
#include <sstream>

#include "sqe/io/mesh_io.h"
#include "sqe/mesh_validation.h"
#include "test_cli_support.h"
#include "test_support.h"

namespace sqe {
namespace {

/// The volume-length ratio 6 sqrt(2) V / l_rms^3, computed here from scratch.
double volume_length_ratio(const Mesh& mesh, Index t) {
  Eigen::Vector3d p[4];
  for (int a = 0; a < 4; ++a) p[a] = mesh.vertices.row(mesh.elements(t, a)).transpose();
  const double volume = (p[1] - p[0]).dot((p[2] - p[0]).cross(p[3] - p[0])) / 6.0;
  double squared = 0.0;
  for (int a = 0; a < 4; ++a)
    for (int b = a + 1; b < 4; ++b) squared += (p[a] - p[b]).squaredNorm();
  return 6.0 * std::sqrt(2.0) * volume / std::pow(squared / 6.0, 1.5);
}

/// A quality as the messages print it (ostream defaults: 6 significant digits).
std::string fmt_quality(double quality) {
  std::ostringstream out;
  out << quality;
  return out.str();
}

/// tet_box(2, 2, 2) with its corner vertex 2, (1, 0, 0), moved to `corner`: the Kuhn tet 6
/// (1, 2, 5, 14) of the cube at (0.5, 0, 0) gets flat as `corner` nears the plane x - 0.5 = y.
Mesh box_with_corner(const Eigen::RowVector3d& corner) {
  Mesh box = tet_box(2, 2, 2);
  box.vertices.row(2) = corner;
  return box;
}

class CliCheckTets : public ::testing::Test {
 protected:
  void SetUp() override {
    report_ = test::temp_path("check.json");
    std::remove(report_.c_str());
  }
  std::string report_;
};

TEST_F(CliCheckTets, GoodBoxReportsQualityAndNoSlivers) {
  const std::string path = test::temp_path("box.mesh");
  write_mesh(path, tet_box(2, 2, 2));
  const CliRun run = run_cli("check " + path + " --report " + report_);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const Json report = read_json(report_);
  // Every Kuhn tet of a cube has edges 1, 1, 1, sqrt 2, sqrt 2, sqrt 3 (times h): 6 sqrt(2) / 6 / (10/6)^1.5.
  const double kuhn = std::sqrt(2.0) / std::pow(10.0 / 6.0, 1.5);
  EXPECT_NEAR(report["minimum_quality"].get<double>(), kuhn, 1e-12);
  EXPECT_NEAR(report["mean_quality"].get<double>(), kuhn, 1e-12);
  EXPECT_EQ(report["slivers"], 0);
  EXPECT_EQ(report["sliver_quality"], kSliverQuality);
  EXPECT_EQ(report["boundary_faces"], 4 * 3 * 4);
  EXPECT_NE(run.output.find("0 sliver(s): ok"), std::string::npos) << run.output;
}

TEST_F(CliCheckTets, SliverIsRefusedWithItsQualityUnlessAllowed) {
  const Mesh box = box_with_corner({0.7525, 0.2475, 0.0});
  const double quality = volume_length_ratio(box, 6);
  ASSERT_LT(quality, kSliverQuality);
  ASSERT_GT(quality, 1e-6);  // not near-degenerate: only the sliver rule refuses it
  for (Index t = 0; t < box.element_count(); ++t)
    if (t != 6) {
      ASSERT_GE(volume_length_ratio(box, t), kSliverQuality) << t;
    }
  const std::string path = test::temp_path("sliver.mesh");
  write_mesh(path, box);
  const CliRun refused = run_cli("check " + path + " --report " + report_);
  EXPECT_EQ(refused.exit_code, 1) << refused.output;
  EXPECT_NE(refused.output.find(path + ": 1 tetrahedron is a sliver (quality below 0.05): 6 (" +
                                fmt_quality(quality) + "); the worst is 6 (" + fmt_quality(quality) +
                                "); --allow-slivers accepts them"),
            std::string::npos)
      << refused.output;
  EXPECT_FALSE(std::ifstream(report_).good());

  const CliRun allowed = run_cli("check " + path + " --allow-slivers --report " + report_);
  ASSERT_EQ(allowed.exit_code, 0) << allowed.output;
  const Json report = read_json(report_);
  EXPECT_EQ(report["slivers"], 1);
  EXPECT_EQ(report["sliver_elements"], Json::array({6}));
  EXPECT_EQ(report["worst_element"], 6);
  EXPECT_NEAR(report["minimum_quality"].get<double>(), quality, 1e-12);
  double mean = 0.0;
  for (Index t = 0; t < box.element_count(); ++t) mean += volume_length_ratio(box, t) / box.element_count();
  EXPECT_NEAR(report["mean_quality"].get<double>(), mean, 1e-12);
  EXPECT_NE(allowed.output.find("1 sliver(s): ok"), std::string::npos) << allowed.output;
}

TEST_F(CliCheckTets, InvertedTetIsRefusedEvenWithAllowSlivers) {
  const Mesh box = box_with_corner({0.7475, 0.2525, 0.0});  // across the plane: tet 6 inverted
  ASSERT_LT(volume_length_ratio(box, 6), 0.0);
  const std::string path = test::temp_path("inverted.mesh");
  write_mesh(path, box);
  const CliRun run = run_cli("check " + path + " --allow-slivers");
  EXPECT_EQ(run.exit_code, 1) << run.output;
  EXPECT_NE(run.output.find(path + ": tetrahedron 6 is inverted (signed volume -0.000208333 < 0)"), std::string::npos)
      << run.output;
}

TEST_F(CliCheckTets, GmshInputWithItsNote) {
  const std::string path = test::temp_path("two.msh");
  std::ofstream(path) << "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n5\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n5 1 1 1\n"
                         "$EndNodes\n$Elements\n3\n1 2 0 1 2 3\n2 4 0 1 2 3 4\n3 4 0 2 3 4 5\n$EndElements\n";
  const CliRun run = run_cli("check " + path + " --report " + report_);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("note: ignored 1 triangle: the mesh is the 2 tetrahedra"), std::string::npos) << run.output;
  const Json report = read_json(report_);
  EXPECT_EQ(report["elements"], 2);
  EXPECT_EQ(report["boundary_faces"], 6);
  EXPECT_EQ(report["interior_faces"], 1);
}

}  // namespace
}  // namespace sqe
