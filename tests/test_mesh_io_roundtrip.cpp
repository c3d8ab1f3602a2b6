// What the writers write, the readers read back with the same bits: positions, elements,
// texture coordinates and fields, for .vtk, .vtu and .stl; and the same files written in binary
// by meshio (an independent writer) read back to the same mesh. Hostile files of the new readers
// are refused with the file and the line or byte.
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>

#include "sqe/boundary_surface.h"
#include "sqe/io/mesh_io.h"
#include "sqe/mesh_generators.h"
#include "test_io_support.h"
#include "test_support.h"

namespace sqe {
namespace {

using test::read_error;
using test::write_temp;

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

/// A surface with values that need all 17 digits, UVs and no two equal vertices.
Mesh textured_surface() {
  Mesh mesh = test::jittered_grid(4, 3);
  mesh.uv = mesh.vertices / 3.0;
  mesh.uv.col(1).array() += 1.0 / 7.0;
  mesh.vertices.conservativeResize(Eigen::NoChange, 3);
  for (Index v = 0; v < mesh.vertex_count(); ++v) mesh.vertices(v, 2) = std::sin(1.0 + v) / 3.0;
  return mesh;
}

Mesh skewed_box() {
  Mesh box = tet_box(3, 2, 2, 1.5, 1.0, 0.8);
  for (Index v = 0; v < box.vertex_count(); ++v) box.vertices.row(v) += Eigen::RowVector3d(v % 3, v % 5, v % 7) / 700.0;
  return box;
}

std::vector<PointField> point_fields_of(const Mesh& mesh) {
  PointField vectors{"displacement", Eigen::MatrixXd(mesh.vertex_count(), 3)};
  PointField scalars{"height", Eigen::MatrixXd(mesh.vertex_count(), 1)};
  PointField pairs{"pair", Eigen::MatrixXd(mesh.vertex_count(), 2)};
  for (Index v = 0; v < mesh.vertex_count(); ++v) {
    vectors.values.row(v) << std::cos(v / 3.0), -1.0 / (v + 3.0), 1e-300 * v;
    scalars.values(v) = std::exp(v / 7.0);
    pairs.values.row(v) << v, -0.1 * v;
  }
  return {vectors, scalars, pairs};
}

std::vector<ElementField> element_fields_of(const Mesh& mesh) {
  Eigen::VectorXd energy(mesh.element_count()), flipped = Eigen::VectorXd::Zero(mesh.element_count());
  for (Index t = 0; t < mesh.element_count(); ++t) energy(t) = 1.0 / (t + 3.0);
  flipped(0) = 1.0;
  return {{"energy", energy}, {"flipped", flipped}};
}

/// The positions as the files hold them: three columns, z = 0 for planar meshes.
Eigen::MatrixXd as_3d(const Mesh& mesh) {
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(mesh.vertex_count(), 3);
  out.leftCols(mesh.dimension()) = mesh.vertices;
  return out;
}

void expect_same_bits(const Mesh& mesh, const std::vector<ElementField>& elements, const std::vector<PointField>& points,
                      const ReadResult& read) {
  EXPECT_EQ(read.mesh.vertices, as_3d(mesh));
  EXPECT_EQ(read.mesh.elements, mesh.elements);
  EXPECT_EQ(read.mesh.uv, mesh.uv);
  ASSERT_EQ(read.element_fields.size(), elements.size());
  for (size_t i = 0; i < elements.size(); ++i) {
    EXPECT_EQ(read.element_fields[i].name, elements[i].name);
    EXPECT_EQ(read.element_fields[i].values, elements[i].values) << elements[i].name;
  }
  ASSERT_EQ(read.point_fields.size(), points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    EXPECT_EQ(read.point_fields[i].name, points[i].name);
    EXPECT_EQ(read.point_fields[i].values, points[i].values) << points[i].name;
  }
}

class VtkRoundTrip : public ::testing::TestWithParam<std::string> {};

TEST_P(VtkRoundTrip, SurfaceWithUvAndFieldsReadsBackBitForBit) {
  const Mesh mesh = textured_surface();
  const auto elements = element_fields_of(mesh);
  const auto points = point_fields_of(mesh);
  const std::string path = test::temp_path("surface." + GetParam());
  write_mesh(path, mesh, elements, UnstorableUv::refuse, points);
  expect_same_bits(mesh, elements, points, read_mesh(path));
}

TEST_P(VtkRoundTrip, PlanarAndTetMeshesReadBackBitForBit) {
  for (const Mesh& mesh : {test::jittered_grid(3, 3), skewed_box()}) {
    const auto elements = element_fields_of(mesh);
    const auto points = point_fields_of(mesh);
    const std::string path = test::temp_path((mesh.is_tetrahedral() ? "tets." : "planar.") + GetParam());
    write_mesh(path, mesh, elements, UnstorableUv::refuse, points);
    const ReadResult read = read_mesh(path);
    EXPECT_EQ(read.mesh.is_tetrahedral(), mesh.is_tetrahedral());
    expect_same_bits(mesh, elements, points, read);
  }
}

INSTANTIATE_TEST_SUITE_P(Formats, VtkRoundTrip, ::testing::Values("vtk", "vtu"));

TEST(VtkWriters, UvAreTextureCoordinatesAndDisplacementIsVectors) {
  const Mesh mesh = textured_surface();
  const auto points = point_fields_of(mesh);
  const std::string legacy = test::temp_path("tcoords.vtk"), xml = test::temp_path("tcoords.vtu");
  write_mesh(legacy, mesh, {}, UnstorableUv::refuse, points);
  write_mesh(xml, mesh, {}, UnstorableUv::refuse, points);
  const std::string legacy_text = read_file(legacy), xml_text = read_file(xml);
  EXPECT_NE(legacy_text.find("\nTEXTURE_COORDINATES uv 2 double\n"), std::string::npos);
  EXPECT_NE(legacy_text.find("\nVECTORS displacement double\n"), std::string::npos);
  EXPECT_NE(legacy_text.find("\nFIELD FieldData 1\npair 2 "), std::string::npos);
  EXPECT_NE(xml_text.find("<PointData TCoords=\"uv\" Vectors=\"displacement\">"), std::string::npos);
}

TEST(VtkReaders, OldSqeVtkWithAFieldArrayUvStillGivesUv) {
  const std::string path = write_temp(
      "old.vtk",
      "# vtk DataFile Version 3.0\nwritten by sqe\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 3 double\n0 0 0\n1 0 0\n0 1 0\n"
      "CELLS 1 4\n3 0 1 2\nCELL_TYPES 1\n5\nPOINT_DATA 3\nFIELD FieldData 1\nuv 2 3 double\n0 0\n1 0\n0 0.5\n");
  const ReadResult read = read_mesh(path);
  ASSERT_EQ(read.mesh.uv.rows(), 3);
  EXPECT_EQ(read.mesh.uv(2, 1), 0.5);
  EXPECT_TRUE(read.point_fields.empty());
}

TEST(VtkReaders, PolydataAndVersion51LayoutsAndIgnoredCells) {
  const std::string poly = write_temp(
      "poly.vtk",
      "# vtk DataFile Version 4.2\nt\nASCII\nDATASET POLYDATA\nPOINTS 4 float\n0 0 0 1 0 0 0 1 0\n1 1 0\n"
      "LINES 1 3\n2 0 1\nPOLYGONS 2 8\n3 0 1 2\n3 1 3 2\nCELL_DATA 3\nSCALARS id int\nLOOKUP_TABLE default\n7 8 9\n");
  const ReadResult p = read_mesh(poly);
  EXPECT_EQ(p.mesh.element_count(), 2);
  ASSERT_EQ(p.element_fields.size(), 1u);
  EXPECT_EQ(p.element_fields[0].values, Eigen::Vector2d(8, 9));  // the line's value is dropped with the line
  ASSERT_EQ(p.notes.size(), 1u);
  EXPECT_EQ(p.notes[0], "ignored cells: 1 line (type 3); the mesh is the faces");
  const std::string modern = write_temp(
      "v51.vtk",
      "# vtk DataFile Version 5.1\nt\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 4 double\n0 0 0 1 0 0 0 1 0 0 0 1\n"
      "METADATA\nINFORMATION 0\n\nCELLS 2 4\nOFFSETS vtktypeint64\n0 4\nCONNECTIVITY vtktypeint64\n0 1 2 3\n"
      "CELL_TYPES 1\n10\n");
  const ReadResult m = read_mesh(modern);
  EXPECT_TRUE(m.mesh.is_tetrahedral());
  EXPECT_EQ(m.mesh.elements, (Eigen::Matrix<Index, 1, 4>() << 0, 1, 2, 3).finished());
}

TEST(VtuReader, AppendedRawDataReads) {
  // 3 points (Float64) and one triangle (Int32 connectivity and offsets, UInt8 type), raw appended.
  auto block = [](const void* data, std::uint32_t bytes) {
    std::string out(reinterpret_cast<const char*>(&bytes), 4);
    out.append(reinterpret_cast<const char*>(data), bytes);
    return out;
  };
  const double points[9] = {0, 0, 0, 1, 0, 0, 0.1, 1.0 / 3.0, 0};
  const std::int32_t connectivity[3] = {0, 1, 2}, offsets[1] = {3};
  const std::uint8_t types[1] = {5};
  const double field[1] = {2.5};
  std::vector<std::string> blocks = {block(points, 72), block(connectivity, 12), block(offsets, 4), block(types, 1),
                                     block(field, 8)};
  std::vector<size_t> at{0};
  for (const auto& b : blocks) at.push_back(at.back() + b.size());
  std::string text = "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt32\">\n"
                     "<UnstructuredGrid><Piece NumberOfPoints=\"3\" NumberOfCells=\"1\">\n"
                     "<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"appended\" offset=\"" + std::to_string(at[0]) + "\"/></Points>\n"
                     "<Cells><DataArray type=\"Int32\" Name=\"connectivity\" format=\"appended\" offset=\"" + std::to_string(at[1]) + "\"/>\n"
                     "<DataArray type=\"Int32\" Name=\"offsets\" format=\"appended\" offset=\"" + std::to_string(at[2]) + "\"/>\n"
                     "<DataArray type=\"UInt8\" Name=\"types\" format=\"appended\" offset=\"" + std::to_string(at[3]) + "\"/></Cells>\n"
                     "<CellData><DataArray type=\"Float64\" Name=\"e\" format=\"appended\" offset=\"" + std::to_string(at[4]) + "\"/></CellData>\n"
                     "</Piece></UnstructuredGrid>\n<AppendedData encoding=\"raw\">\n_";
  for (const auto& b : blocks) text += b;
  text += "\n</AppendedData>\n</VTKFile>\n";
  const ReadResult read = read_mesh(write_temp("appended.vtu", text));
  EXPECT_EQ(read.mesh.vertices(2, 1), 1.0 / 3.0);
  EXPECT_EQ(read.mesh.elements.row(0), (Eigen::Matrix<Index, 1, 3>() << 0, 1, 2).finished());
  ASSERT_EQ(read.element_fields.size(), 1u);
  EXPECT_EQ(read.element_fields[0].values(0), 2.5);
}

TEST(StlRoundTrip, CornersWeldToTheSameVerticesWithTheSameBits) {
  for (const Mesh& mesh : {textured_surface(), skewed_box()}) {
    const std::string path = test::temp_path(mesh.is_tetrahedral() ? "box.stl" : "surface.stl");
    write_mesh(path, mesh);  // the default drops the uv STL cannot hold
    const Mesh written = mesh.is_tetrahedral() ? boundary_surface(mesh).surface : mesh;
    const ReadResult read = read_mesh(path);
    ASSERT_EQ(read.mesh.vertex_count(), written.vertex_count());
    ASSERT_EQ(read.mesh.element_count(), written.element_count());
    for (Index t = 0; t < written.element_count(); ++t)
      for (int a = 0; a < 3; ++a)
        ASSERT_EQ(read.mesh.vertices.row(read.mesh.elements(t, a)), as_3d(written).row(written.elements(t, a))) << t;
    ASSERT_EQ(read.notes.size(), 1u);
    EXPECT_EQ(read.notes[0], "welded " + std::to_string(3 * written.element_count()) + " triangle corners into " +
                                 std::to_string(written.vertex_count()) + " vertices (equal coordinates)");
  }
  EXPECT_THROW(write_stl(test::temp_path("uv.stl"), textured_surface()), InvalidArgument);
}

TEST(StlReader, BinaryStlAndItsSizeCheck) {
  std::string bytes(80, ' ');
  bytes.replace(0, 5, "solid");  // binary files may start with "solid": the size decides
  const std::uint32_t n = 1;
  bytes.append(reinterpret_cast<const char*>(&n), 4);
  const float record[12] = {0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 0.5f, 0};
  bytes.append(reinterpret_cast<const char*>(record), 48);
  bytes.append(2, '\0');
  const ReadResult read = read_mesh(write_temp("binary.stl", bytes));
  EXPECT_EQ(read.mesh.vertex_count(), 3);
  EXPECT_EQ(read.mesh.vertices(2, 1), 0.5);
  const std::string cut = write_temp("cut.stl", bytes.substr(0, bytes.size() - 1) + std::string(3, '\0'));
  EXPECT_EQ(read_error(cut), cut + ": byte 0: binary STL announces 1 triangles (134 bytes), the file has 136 bytes");
}

TEST(NewReadersHostile, RefusalsNameTheFileAndTheLineOrByte) {
  const std::string head = "# vtk DataFile Version 3.0\nt\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 3 double\n0 0 0\n1 0 0\n0 1 0\n";
  const std::string index = write_temp("index.vtk", head + "CELLS 1 4\n3 0 1 7\nCELL_TYPES 1\n5\n");
  EXPECT_EQ(read_error(index), index + ":10: CELLS point index 7.000000 is not an integer in [0, 2]");
  const std::string cut = write_temp("cut.vtk", head + "CELLS 1 4\n3 0 1\n");
  EXPECT_EQ(read_error(cut), cut + ":10: truncated: 3 of 4 values of CELLS");
  const std::string huge = write_temp("huge.vtk", "# vtk DataFile Version 3.0\nt\nBINARY\nDATASET POLYDATA\nPOINTS 1000000000 float\n");
  EXPECT_EQ(read_error(huge), huge + ": byte 77: truncated binary data: POINTS needs 3000000000 values of 4 bytes, 0 bytes are left");
  const std::string field = write_temp("field.vtk", head + "CELLS 1 4\n3 0 1 2\nCELL_TYPES 1\n5\nPOINT_DATA 4\n");
  EXPECT_EQ(read_error(field), field + ":13: POINT_DATA 4 does not match the 3 points");
  const std::string vtu_head = "<VTKFile type=\"UnstructuredGrid\" compressor=\"vtkZLibDataCompressor\">\n";
  const std::string zlib = write_temp("zlib.vtu", vtu_head + "</VTKFile>\n");
  EXPECT_EQ(read_error(zlib), zlib + ":1: compressed VTK XML (vtkZLibDataCompressor) is not read: save it uncompressed "
                                     "(ParaView: Compressor Type None; meshio: compression=None)");
  const std::string open = write_temp("open.vtu", "<VTKFile type=\"UnstructuredGrid\">\n<UnstructuredGrid>\n");
  EXPECT_EQ(read_error(open), open + ":3: truncated: <UnstructuredGrid> is not closed");
  const std::string type = write_temp(
      "type.vtu", "<VTKFile type=\"UnstructuredGrid\">\n<UnstructuredGrid><Piece NumberOfPoints=\"3\" NumberOfCells=\"1\">\n"
                  "<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">0 0 0 1 0 0 0 1 0</DataArray></Points>\n"
                  "<Cells><DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\">0 1 2</DataArray>\n"
                  "<DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">3</DataArray>\n"
                  "<DataArray type=\"Float64\" Name=\"types\" format=\"ascii\">2.5</DataArray></Cells>\n"
                  "</Piece></UnstructuredGrid>\n</VTKFile>\n");
  EXPECT_EQ(read_error(type), type + ":6: cell 0 has type 2.5, not a VTK cell type");
  std::ifstream type_file(type);
  std::string huge_type((std::istreambuf_iterator<char>(type_file)), std::istreambuf_iterator<char>());
  huge_type.replace(huge_type.find(">2.5<"), 5, ">1e9<");
  const std::string huge_path = write_temp("huge_type.vtu", huge_type);
  EXPECT_EQ(read_error(huge_path), huge_path + ":6: cell 0 has type 1e+09, not a VTK cell type");
  const std::string stl = write_temp("bad.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 nan\n");
  EXPECT_EQ(read_error(stl), stl + ":5: non-finite coordinate 'nan'");
}

/// A python3 that can import meshio, or "".
std::string python_with_meshio() {
  for (const char* python : {"/usr/bin/python3", "python3"})
    if (std::system((std::string(python) + " -c 'import meshio' > /dev/null 2>&1").c_str()) == 0) return python;
  return "";
}

class MeshioBinary : public ::testing::TestWithParam<std::string> {};

TEST_P(MeshioBinary, WhatMeshioWritesInBinaryReadsAsTheMesh) {
  const std::string python = python_with_meshio();
  if (python.empty()) GTEST_SKIP() << "python3 with meshio (Debian: python3-meshio) is absent; skipping";
  const std::string format = GetParam();
  const bool stl = format == "stl";
  for (const Mesh& input : {textured_surface(), skewed_box()}) {
    if (stl && input.is_tetrahedral()) continue;
    Mesh mesh = input;
    mesh.uv.resize(0, 0);
    const auto elements = element_fields_of(mesh);
    const std::string ours = test::temp_path("ours." + format), theirs = test::temp_path("meshio_binary." + format);
    write_mesh(ours, mesh, elements);
    const std::string command =
        python + " " + SQE_SOURCE_DIR + "/tests/tools/meshio_rewrite.py '" + ours + "' '" + theirs + "' binary > /dev/null 2>&1";
    ASSERT_EQ(std::system(command.c_str()), 0) << command;
    const ReadResult read = read_mesh(theirs);
    ASSERT_EQ(read.mesh.vertex_count(), mesh.vertex_count());
    if (stl) {  // binary STL holds float32 corners; meshio numbers the welded vertices its own way
      for (Index t = 0; t < mesh.element_count(); ++t)
        for (int a = 0; a < 3; ++a)
          EXPECT_LE((read.mesh.vertices.row(read.mesh.elements(t, a)) - mesh.vertices.row(mesh.elements(t, a))).norm(), 1e-6);
      continue;
    }
    EXPECT_EQ(read.mesh.vertices, as_3d(mesh));
    EXPECT_EQ(read.mesh.elements, mesh.elements);
    ASSERT_EQ(read.element_fields.size(), elements.size());
    for (size_t i = 0; i < elements.size(); ++i) EXPECT_EQ(read.element_fields[i].values, elements[i].values);
  }
}

INSTANTIATE_TEST_SUITE_P(Formats, MeshioBinary, ::testing::Values("vtk", "vtu", "stl"));

}  // namespace
}  // namespace sqe
