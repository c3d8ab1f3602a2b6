// What the writers produce, read back by an independent reader: meshio (Debian's python3-meshio).
// Skipped, saying why, when python3 or meshio is absent.
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

#include "sqe/boundary_surface.h"
#include "sqe/io/mesh_io.h"
#include "test_support.h"

namespace sqe {
namespace {

/// A python3 that can import meshio, or "" (tries /usr/bin/python3 first: Debian's package lives there).
std::string python_with_meshio() {
  for (const char* python : {"/usr/bin/python3", "python3"})
    if (std::system((std::string(python) + " -c 'import meshio' > /dev/null 2>&1").c_str()) == 0) return python;
  return "";
}

/// meshio's view of a file: sections by header line ("points", "cells triangle", "point_data uv",
/// "cell_data energy"), each with its rows of numbers.
struct MeshioView {
  std::map<std::string, std::vector<std::vector<double>>> sections;
  std::string raw;
};

MeshioView read_with_meshio(const std::string& python, const std::string& path) {
  const std::string command = python + " " + SQE_SOURCE_DIR + "/tests/tools/meshio_summary.py '" + path + "' 2>&1";
  MeshioView view;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return view;
  char buffer[4096];
  while (fgets(buffer, sizeof buffer, pipe)) view.raw += buffer;
  pclose(pipe);
  std::istringstream in(view.raw);
  std::string line, section;
  while (std::getline(in, line)) {
    std::istringstream words(line);
    std::string first;
    words >> first;
    if (first == "points" || first == "cells" || first == "point_data" || first == "cell_data") {
      std::string name;
      words >> name;
      section = first == "points" ? "points" : first + " " + name;
      view.sections[section];
      continue;
    }
    std::istringstream numbers(line);
    std::vector<double> row;
    for (double x; numbers >> x;) row.push_back(x);
    view.sections[section].push_back(row);
  }
  return view;
}

Mesh textured_surface() {
  Mesh mesh = test::jittered_grid(3, 2);
  mesh.uv = 0.25 * mesh.vertices;
  mesh.uv.col(1).array() += 0.125;
  mesh.vertices.conservativeResize(Eigen::NoChange, 3);
  mesh.vertices.col(2).setLinSpaced(-1.0, 1.0);
  return mesh;
}

void expect_rows(const MeshioView& view, const std::string& section, const Eigen::MatrixXd& expected) {
  const auto it = view.sections.find(section);
  ASSERT_NE(it, view.sections.end()) << "meshio reports no '" << section << "':\n" << view.raw;
  ASSERT_EQ(it->second.size(), static_cast<size_t>(expected.rows())) << section;
  for (Index r = 0; r < expected.rows(); ++r) {
    ASSERT_EQ(it->second[r].size(), static_cast<size_t>(expected.cols())) << section << " row " << r;
    for (Index c = 0; c < expected.cols(); ++c) EXPECT_NEAR(it->second[r][c], expected(r, c), 1e-12) << section << " " << r;
  }
}

class MeshIoMeshio : public ::testing::TestWithParam<std::string> {};

TEST_P(MeshIoMeshio, ReadsGeometryUvAndFields) {
  const std::string python = python_with_meshio();
  if (python.empty()) GTEST_SKIP() << "python3 with meshio (Debian: python3-meshio) is absent; skipping";
  const std::string format = GetParam();
  Mesh mesh = textured_surface();
  // meshio 5's legacy VTK reader refuses TEXTURE_COORDINATES (ParaView's texture coordinates),
  // and STL has no UVs: those two are read without them (.vtu carries the UVs for meshio).
  if (format == "vtk" || format == "stl") mesh.uv.resize(0, 0);
  const Eigen::VectorXd energy = Eigen::VectorXd::LinSpaced(mesh.element_count(), 0.5, 2.0);
  const std::string path = test::temp_path("meshio." + format);
  write_mesh(path, mesh, {{"energy", energy}});
  const MeshioView view = read_with_meshio(python, path);
  if (format != "stl") expect_rows(view, "points", mesh.vertices);
  if (format == "stl") return;  // meshio numbers STL's welded vertices its own way: positions per corner below
  expect_rows(view, "cells triangle", mesh.elements.cast<double>());
  if (format == "ply") {  // u and v come as two scalar point arrays
    expect_rows(view, "point_data u", mesh.uv.col(0));
    expect_rows(view, "point_data v", mesh.uv.col(1));
  } else if (format != "vtk") {
    expect_rows(view, format == "obj" ? "point_data obj:vt" : "point_data uv", mesh.uv);
  }
  if (format != "obj") expect_rows(view, "cell_data energy", energy);
}

INSTANTIATE_TEST_SUITE_P(Formats, MeshIoMeshio, ::testing::Values("obj", "ply", "vtk", "vtu", "stl"));

TEST(MeshioStl, EachCornerHasItsPosition) {
  const std::string python = python_with_meshio();
  if (python.empty()) GTEST_SKIP() << "python3 with meshio (Debian: python3-meshio) is absent; skipping";
  Mesh mesh = textured_surface();
  const std::string path = test::temp_path("corners.stl");
  write_mesh(path, mesh);
  const MeshioView view = read_with_meshio(python, path);
  const auto& points = view.sections.at("points");
  const auto& cells = view.sections.at("cells triangle");
  ASSERT_EQ(cells.size(), static_cast<size_t>(mesh.element_count())) << view.raw;
  ASSERT_EQ(points.size(), static_cast<size_t>(mesh.vertex_count())) << view.raw;  // meshio welds too
  for (Index t = 0; t < mesh.element_count(); ++t)
    for (int a = 0; a < 3; ++a)
      for (int c = 0; c < 3; ++c)
        EXPECT_EQ(points[static_cast<size_t>(cells[t][a])][c], mesh.vertices(mesh.elements(t, a), c)) << t;
}

TEST(MeshioVtk, DisplacementVectorsAndTetFieldsOfAVtuAndVtk) {
  const std::string python = python_with_meshio();
  if (python.empty()) GTEST_SKIP() << "python3 with meshio (Debian: python3-meshio) is absent; skipping";
  const Mesh box = tet_box(2, 2, 1);
  Eigen::MatrixXd moved = box.vertices;
  moved.col(0) *= 1.25;
  const PointField displacement = displacement_field(box, moved);
  for (const char* ext : {"vtk", "vtu"}) {
    const std::string path = test::temp_path(std::string("displaced.") + ext);
    write_mesh(path, box, {}, UnstorableUv::drop, {displacement});
    const MeshioView view = read_with_meshio(python, path);
    expect_rows(view, "cells tetra", box.elements.cast<double>());
    expect_rows(view, "point_data displacement", displacement.values);
  }
}

/// A tet box with distinct, non-round coordinates (so no vertex can be matched by accident).
Mesh skewed_box() {
  Mesh box = tet_box(3, 2, 2, 1.5, 1.0, 0.8);
  for (Index v = 0; v < box.vertex_count(); ++v) box.vertices.row(v) += 0.01 * Eigen::RowVector3d(v % 3, v % 5, v % 7) / 7.0;
  return box;
}

TEST(MeshioTets, VtkTetsAndCellFieldsReadBack) {
  const std::string python = python_with_meshio();
  if (python.empty()) GTEST_SKIP() << "python3 with meshio (Debian: python3-meshio) is absent; skipping";
  const Mesh box = skewed_box();
  const Eigen::VectorXd volume = element_measures(box);
  const std::string path = test::temp_path("tets.vtk");
  write_mesh(path, box, {{"volume", volume}});
  const MeshioView view = read_with_meshio(python, path);
  expect_rows(view, "points", box.vertices);
  expect_rows(view, "cells tetra", box.elements.cast<double>());
  expect_rows(view, "cell_data volume", volume);
}

TEST(MeshioTets, PlyOfATetMeshIsItsBoundaryWithFieldsOfEachFacesTet) {
  const std::string python = python_with_meshio();
  if (python.empty()) GTEST_SKIP() << "python3 with meshio (Debian: python3-meshio) is absent; skipping";
  const Mesh box = skewed_box();
  const Eigen::VectorXd index = Eigen::VectorXd::LinSpaced(box.element_count(), 0.0, box.element_count() - 1.0);
  const std::string path = test::temp_path("boundary.ply");
  write_mesh(path, box, {{"tet", index}});
  const MeshioView view = read_with_meshio(python, path);
  const BoundarySurface boundary = boundary_surface(box);
  expect_rows(view, "points", boundary.surface.vertices);
  expect_rows(view, "cells triangle", boundary.surface.elements.cast<double>());
  expect_rows(view, "cell_data tet", boundary.tet.cast<double>());
}

class MeshioGmsh : public ::testing::TestWithParam<std::string> {};

TEST_P(MeshioGmsh, MshWrittenByMeshioReadsAsTheBox) {
  const std::string python = python_with_meshio();
  if (python.empty()) GTEST_SKIP() << "python3 with meshio (Debian: python3-meshio) is absent; skipping";
  const Mesh box = skewed_box();
  const std::string medit = test::temp_path("box.mesh"), msh = test::temp_path("box.msh");
  write_mesh(medit, box);
  const std::string command = python + " " + SQE_SOURCE_DIR + "/tests/tools/meshio_to_gmsh.py '" + medit + "' '" + msh +
                              "' " + GetParam() + " > /dev/null 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  const ReadResult read = read_mesh(msh);
  EXPECT_EQ(read.mesh.elements, box.elements);
  EXPECT_LT((read.mesh.vertices - box.vertices).cwiseAbs().maxCoeff(), 1e-15);
  if (GetParam() == "4.1 binary") EXPECT_EQ(read.mesh.vertices, box.vertices);  // doubles, bit for bit
}

INSTANTIATE_TEST_SUITE_P(Versions, MeshioGmsh, ::testing::Values("2.2", "4.1", "4.1 binary"));

}  // namespace
}  // namespace sqe
