// `sqe check` on tet meshes: the quality summary in the report, slivers refused unless
// --allow-slivers (by deform too), inverted tets always refused; .msh input; a tet file's own
// triangles compared with its boundary; the bounding box and scale; --min-quality.
#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <fstream>
#include <sstream>

#include "sqe/boundary_surface.h"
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
  // Its triangle (1 2 3) is a face of the first tet only: part of the boundary, which agrees.
  EXPECT_EQ(report["file_triangles"]["count"], 1);
  EXPECT_EQ(report["file_triangles"]["on_boundary"], 1);
  EXPECT_EQ(report["file_triangles"]["boundary_faces_not_in_file"], 5);
  EXPECT_EQ(report["file_triangles"]["agrees"], true);
  EXPECT_EQ(run.output.find("not the boundary"), std::string::npos) << run.output;
}

/// A Medit file of `tets` whose Triangles section lists `triangles` (0-based; written 1-based).
void write_medit_with_triangles(const std::string& path, const Mesh& tets, const std::vector<std::array<Index, 3>>& triangles) {
  std::ofstream out(path);
  out << "MeshVersionFormatted 1\nDimension 3\nVertices\n" << tets.vertex_count() << "\n";
  for (Index v = 0; v < tets.vertex_count(); ++v)
    out << tets.vertices(v, 0) << " " << tets.vertices(v, 1) << " " << tets.vertices(v, 2) << " 0\n";
  out << "Triangles\n" << triangles.size() << "\n";
  for (const auto& t : triangles) out << t[0] + 1 << " " << t[1] + 1 << " " << t[2] + 1 << " 0\n";
  out << "Tetrahedra\n" << tets.element_count() << "\n";
  for (Index t = 0; t < tets.element_count(); ++t)
    out << tets.elements(t, 0) + 1 << " " << tets.elements(t, 1) + 1 << " " << tets.elements(t, 2) + 1 << " "
        << tets.elements(t, 3) + 1 << " 0\n";
  out << "End\n";
}

/// How many tets of `mesh` have the three vertices of `face` (1: a boundary face), by brute force.
int tets_with_face(const Mesh& mesh, const std::array<Index, 3>& face) {
  int count = 0;
  for (Index t = 0; t < mesh.element_count(); ++t) {
    int shared = 0;
    for (Index v : face)
      for (int a = 0; a < 4; ++a) shared += mesh.elements(t, a) == v;
    count += shared == 3;
  }
  return count;
}

TEST_F(CliCheckTets, FileTrianglesThatAreTheBoundaryAgree) {
  const Mesh box = tet_box(2, 2, 2);
  const BoundarySurface boundary = boundary_surface(box);
  std::vector<std::array<Index, 3>> faces;
  for (Index f = 0; f < boundary.face_count(); ++f)
    faces.push_back({boundary.vertex(boundary.surface.elements(f, 0)), boundary.vertex(boundary.surface.elements(f, 1)),
                     boundary.vertex(boundary.surface.elements(f, 2))});
  const std::string path = test::temp_path("box_with_boundary.mesh");
  write_medit_with_triangles(path, box, faces);
  const CliRun run = run_cli("check " + path + " --report " + report_);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_EQ(run.output.find("not the boundary"), std::string::npos) << run.output;
  const Json report = read_json(report_);
  EXPECT_EQ(report["file_triangles"]["count"], 48);
  EXPECT_EQ(report["file_triangles"]["on_boundary"], 48);
  EXPECT_EQ(report["file_triangles"]["boundary_faces_not_in_file"], 0);
  EXPECT_EQ(report["file_triangles"]["agrees"], true);
}

TEST_F(CliCheckTets, FileTrianglesInsideTheTetsAreToldWithTheCounts) {
  // The four faces of tet 0 and one triangle that is no face at all: the counts are checked
  // against a brute-force count of the tets sharing each face.
  const Mesh box = tet_box(2, 2, 2);
  std::vector<std::array<Index, 3>> triangles;
  int on_boundary = 0;
  for (int skip = 0; skip < 4; ++skip) {
    std::array<Index, 3> face{};
    for (int a = 0, k = 0; a < 4; ++a)
      if (a != skip) face[k++] = box.elements(0, a);
    triangles.push_back(face);
    on_boundary += tets_with_face(box, face) == 1;
  }
  triangles.push_back({0, 13, 26});  // a diagonal of the box, no face
  ASSERT_EQ(tets_with_face(box, triangles.back()), 0);
  ASSERT_GT(on_boundary, 0);
  ASSERT_LT(on_boundary, 4);
  const std::string path = test::temp_path("box_with_hull.mesh");
  write_medit_with_triangles(path, box, triangles);
  const CliRun run = run_cli("check " + path + " --report " + report_);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find(path + ": the file's 5 triangles are not the boundary of its tetrahedra: " +
                            std::to_string(on_boundary) + " of them are boundary faces, " +
                            std::to_string(48 - on_boundary) + " of the 48 boundary faces are not among them"),
            std::string::npos)
      << run.output;
  const Json report = read_json(report_);
  EXPECT_EQ(report["file_triangles"]["count"], 5);
  EXPECT_EQ(report["file_triangles"]["on_boundary"], on_boundary);
  EXPECT_EQ(report["file_triangles"]["boundary_faces_not_in_file"], 48 - on_boundary);
  EXPECT_EQ(report["file_triangles"]["agrees"], false);
}

TEST_F(CliCheckTets, BoundingBoxAndMeanEdgeLength) {
  // Edges 4, 3 and 5: mean 4; the box (-1, 2, 0) to (3, 5, 0) has diagonal 5.
  const std::string path = test::temp_path("check_box.obj");
  std::ofstream(path) << "v -1 2 0\nv 3 2 0\nv -1 5 0\nf 1 2 3\n";
  const CliRun run = run_cli("check " + path + " --report " + report_);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find(path + ": bounding box (-1 2 0) to (3 5 0), diagonal 5, mean edge length 4"),
            std::string::npos)
      << run.output;
  const Json report = read_json(report_);
  EXPECT_EQ(report["bounding_box"]["min"], Json::array({-1.0, 2.0, 0.0}));
  EXPECT_EQ(report["bounding_box"]["max"], Json::array({3.0, 5.0, 0.0}));
  EXPECT_DOUBLE_EQ(report["bounding_box"]["diagonal"].get<double>(), 5.0);
  EXPECT_DOUBLE_EQ(report["mean_edge_length"].get<double>(), 4.0);
}

TEST_F(CliCheckTets, MinQualityIsTheNearDegenerateThreshold) {
  // (0, 0), (1, 0), (0.5, 0.01): quality 4 sqrt(3) A / (1 + 2 * 0.2501) = 0.0231.
  const double quality = 4.0 * std::sqrt(3.0) * 0.005 / (1.0 + 2.0 * 0.2501);
  const std::string path = test::temp_path("check_thin.obj");
  std::ofstream(path) << "v 0 0 0\nv 1 0 0\nv 0.5 0.01 0\nf 1 2 3\n";
  EXPECT_EQ(run_cli("check " + path).exit_code, 0);
  EXPECT_EQ(run_cli("check " + path + " --min-quality " + std::to_string(quality * 0.99)).exit_code, 0);
  const CliRun refused = run_cli("check " + path + " --min-quality " + std::to_string(quality * 1.01));
  EXPECT_EQ(refused.exit_code, 1) << refused.output;
  EXPECT_NE(refused.output.find("near-degenerate"), std::string::npos) << refused.output;
  EXPECT_EQ(run_cli("check " + path + " --min-quality 1").exit_code, 1);
}

TEST_F(CliCheckTets, DeformAppliesTheSliverRuleOfCheck) {
  const Mesh box = box_with_corner({0.7525, 0.2475, 0.0});
  const std::string path = test::temp_path("sliver_deform.mesh"), handles = test::temp_path("sliver_handles.txt"),
                    out = test::temp_path("sliver_deformed.vtk");
  write_mesh(path, box);
  std::ofstream(handles) << "fixed box -1 -1 -1 0.01 2 2\n";
  std::remove(out.c_str());
  const CliRun check = run_cli("check " + path);
  const CliRun refused = run_cli("deform " + path + " --handles " + handles + " --out " + out);
  EXPECT_EQ(refused.exit_code, 1) << refused.output;
  const std::string message = "1 tetrahedron is a sliver (quality below 0.05): 6 (";
  EXPECT_NE(check.output.find(message), std::string::npos) << check.output;
  EXPECT_NE(refused.output.find(message), std::string::npos) << refused.output;
  EXPECT_NE(refused.output.find("--allow-slivers accepts them"), std::string::npos) << refused.output;
  EXPECT_FALSE(std::ifstream(out).good());
  const CliRun allowed = run_cli("deform " + path + " --handles " + handles + " --out " + out + " --allow-slivers");
  EXPECT_EQ(allowed.exit_code, 0) << allowed.output;
  EXPECT_NE(allowed.output.find("(accepted: --allow-slivers)"), std::string::npos) << allowed.output;
  // Triangle meshes have no slivers: the option is refused there rather than ignored.
  const std::string planar = test::temp_path("sliver_planar.obj");
  write_mesh(planar, planar_grid(2, 2));
  std::ofstream(handles) << "0 0 0\n8 1 1\n";
  EXPECT_EQ(run_cli("deform " + planar + " --handles " + handles + " --out " + out + ".obj --allow-slivers").exit_code, 1);
}

}  // namespace
}  // namespace sqe
