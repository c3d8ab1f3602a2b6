// The Gmsh .msh reader: ASCII 2.2 and 4.1 give the same mesh as the same tets written
// as Medit; node tags need not be contiguous; lower-dimensional elements are ignored with a note;
// hostile files are refused with the file and the line.
#include <algorithm>
#include <fstream>
#include <sstream>
#include <tuple>
#include <vector>

#include "sqe/errors.h"
#include "sqe/io/mesh_io.h"
#include "sqe/mesh_validation.h"
#include "test_io_support.h"
#include "test_support.h"

namespace sqe {
namespace {

using test::read_error;
using test::write_temp;

// Two positively oriented tets sharing the face (1, 2, 3): the reference tet and its mirror
// across that face, towards (1, 1, 1).
const std::string kMedit =
    "MeshVersionFormatted 2\nDimension 3\nVertices\n5\n0 0 0 0\n1 0 0 0\n0 1 0 0\n0 0 1 0\n1 1 1 0\n"
    "Tetrahedra\n2\n1 2 3 4 0\n2 3 4 5 0\nEnd\n";

// MSH 2.2 with physical names (one with '#', which is no comment in gmsh), a point, a line and a
// boundary triangle besides the tets, and element tags (physical, elementary) of two and three.
const std::string kMsh22 =
    "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n"
    "$PhysicalNames\n2\n2 1 \"boundary # not a comment\"\n3 2 \"volume\"\n$EndPhysicalNames\n"
    "$Nodes\n5\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n5 1 1 1\n$EndNodes\n"
    "$Elements\n5\n"
    "1 15 2 0 1 1\n"
    "2 1 2 0 1 1 2\n"
    "3 2 2 1 1 1 2 3\n"
    "4 4 2 2 1 1 2 3 4\n"
    "5 4 3 2 1 0 2 3 4 5\n"
    "$EndElements\n";

// MSH 4.1: entities, non-contiguous node tags in two blocks (the second parametric on a curve, so
// its coordinate lines carry u), element blocks of points, lines and tets, a $NodeData after.
const std::string kMsh41 =
    "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n"
    "$PhysicalNames\n1\n3 1 \"volume\"\n$EndPhysicalNames\n"
    "$Entities\n1 1 0 1\n1 0 0 0 0\n1 0 0 0 1 1 1 0 2 1 -1\n1 0 0 0 1 1 1 1 1 0\n$EndEntities\n"
    "$Nodes\n2 5 7 1000\n"
    "3 1 0 3\n10\n20\n30\n0 0 0\n1 0 0\n0 1 0\n"
    "1 1 1 2\n7\n1000\n0 0 1 0.25\n1 1 1 0.5\n"
    "$EndNodes\n"
    "$Elements\n3 4 1 40\n"
    "0 1 15 1\n1 10\n"
    "1 1 1 1\n5 10 20\n"
    "3 1 4 2\n39 10 20 30 7\n40 20 30 7 1000\n"
    "$EndElements\n"
    "$NodeData\n1\n\"temperature\"\n1\n0.0\n3\n0\n1\n2\n10 1.5\n20 2.5\n$EndNodeData\n";

TEST(GmshReader, Formats22And41GiveTheMeshOfTheSameTetsInMedit) {
  const ReadResult medit = read_mesh(write_temp("two.mesh", kMedit));
  ASSERT_TRUE(medit.mesh.is_tetrahedral());
  const std::vector<std::tuple<std::string, std::string, std::string>> files = {
      {"two22.msh", kMsh22, "ignored 1 line, 1 triangle, 1 point: the mesh is the 2 tetrahedra"},
      {"two41.msh", kMsh41, "ignored 1 line, 1 point: the mesh is the 2 tetrahedra"}};
  for (const auto& [name, text, note] : files) {
    const ReadResult read = read_mesh(write_temp(name, text));
    EXPECT_TRUE(read.mesh.is_tetrahedral()) << name;
    EXPECT_EQ(read.mesh.vertices, medit.mesh.vertices) << name;
    EXPECT_EQ(read.mesh.elements, medit.mesh.elements) << name;
    ASSERT_EQ(read.notes.size(), 1u) << name;
    EXPECT_EQ(read.notes[0], note);
    EXPECT_NO_THROW(validate_mesh(read.mesh, name));
    // Volumes: 1/6 for the reference tet, 1/3 for the other (positive: the file's order is kept).
    const Eigen::VectorXd volume = element_measures(read.mesh);
    EXPECT_NEAR(volume(0), 1.0 / 6.0, 1e-15);
    EXPECT_NEAR(volume(1), 1.0 / 3.0, 1e-15);
  }
}

TEST(GmshReader, GeneratedBoxInBothFormatsMatchesTheMeshTagsShuffled) {
  // tet_box written as 4.1 with node tags 3 i + 11 (non-contiguous, in one block per 5 nodes)
  // and as 2.2 with tags 1000 - i: both read back as the box, vertex for vertex.
  const Mesh box = tet_box(2, 1, 2, 1.0, 0.5, 2.0);
  const Index nv = box.vertex_count(), nt = box.element_count();
  std::ostringstream v41, v22;
  v41 << "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\n" << (nv + 4) / 5 << " " << nv << " 11 " << 3 * (nv - 1) + 11
      << "\n";
  for (Index first = 0; first < nv; first += 5) {
    const Index count = std::min<Index>(5, nv - first);
    v41 << "3 1 0 " << count << "\n";
    for (Index i = first; i < first + count; ++i) v41 << 3 * i + 11 << "\n";
    for (Index i = first; i < first + count; ++i) v41 << box.vertices(i, 0) << " " << box.vertices(i, 1) << " " << box.vertices(i, 2) << "\n";
  }
  v41 << "$EndNodes\n$Elements\n1 " << nt << " 1 " << nt << "\n3 1 4 " << nt << "\n";
  for (Index t = 0; t < nt; ++t) {
    v41 << t + 1;
    for (int a = 0; a < 4; ++a) v41 << " " << 3 * box.elements(t, a) + 11;
    v41 << "\n";
  }
  v41 << "$EndElements\n";
  v22 << "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n" << nv << "\n";
  for (Index i = 0; i < nv; ++i)
    v22 << 1000 - i << " " << box.vertices(i, 0) << " " << box.vertices(i, 1) << " " << box.vertices(i, 2) << "\n";
  v22 << "$EndNodes\n$Elements\n" << nt << "\n";
  for (Index t = 0; t < nt; ++t) {
    v22 << t + 1 << " 4 0";
    for (int a = 0; a < 4; ++a) v22 << " " << 1000 - box.elements(t, a);
    v22 << "\n";
  }
  v22 << "$EndElements\n";
  const std::vector<std::pair<std::string, std::string>> files = {{"box41.msh", v41.str()}, {"box22.msh", v22.str()}};
  for (const auto& [name, text] : files) {
    const ReadResult read = read_mesh(write_temp(name, text));
    EXPECT_TRUE(read.notes.empty()) << name;
    EXPECT_EQ(read.mesh.elements, box.elements) << name;
    EXPECT_LT((read.mesh.vertices - box.vertices).cwiseAbs().maxCoeff(), 1e-15) << name;
  }
}

TEST(GmshReader, TrianglesWithoutTetsMakeASurfaceThatToPlanarFlattens) {
  const std::string path = write_temp(
      "square.msh",
      "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n4\n1 0 0 0\n2 2 0 0\n3 2 1 0\n4 0 1 0\n$EndNodes\n"
      "$Elements\n4\n1 1 2 1 1 1 2\n2 1 2 1 1 2 3\n3 2 2 2 1 1 2 3\n4 2 2 2 1 1 3 4\n$EndElements\n");
  const ReadResult read = read_mesh(path);
  ASSERT_EQ(read.notes.size(), 1u);
  EXPECT_EQ(read.notes[0], "ignored 2 lines: the mesh is the 2 triangles");
  EXPECT_EQ(read.mesh.dimension(), 3);  // as from OBJ: gmsh always stores z
  Eigen::MatrixXi triangles(2, 3);
  triangles << 0, 1, 2, 0, 2, 3;
  EXPECT_EQ(read.mesh.elements, triangles);
  const Mesh planar = to_planar(read.mesh);
  EXPECT_EQ(planar.dimension(), 2);
  EXPECT_DOUBLE_EQ(element_measures(planar).sum(), 2.0);
  EXPECT_GT(signed_area(planar.vertices.row(0), planar.vertices.row(1), planar.vertices.row(2)), 0.0);
}

TEST(GmshReader, InvertedTetIsReadAsWrittenAndRefusedByValidation) {
  std::string text = kMsh22;
  text.replace(text.find("5 4 3 2 1 0 2 3 4 5"), 19, "5 4 3 2 1 0 3 2 4 5");
  const std::string path = write_temp("inverted.msh", text);
  const Mesh mesh = read_mesh(path).mesh;
  EXPECT_EQ(mesh.elements.row(1), Eigen::RowVector4i(2, 1, 3, 4));
  try {
    validate_mesh(mesh, path);
    ADD_FAILURE() << "inverted tet accepted";
  } catch (const MeshError& e) {
    EXPECT_EQ(std::string(e.what()), path + ": tetrahedron 1 is inverted (signed volume -0.333333 < 0)");
  }
}

const std::string kHeader22 = "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n";
const std::string kNodes22 = "$Nodes\n4\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n$EndNodes\n";  // lines 4-10

TEST(GmshReader, HostileFilesAreRefusedWithFileAndLine) {
  const struct {
    std::string text;
    std::string expected;
  } cases[] = {
      {"", ": empty file"},
      {"$NOD\n1\n", ":1: not a Gmsh file: it starts with '$NOD', not $MeshFormat (MSH format 1, $NOD, is not read)"},
      {"$MeshFormat\n2.2 1 8\n\x01",
       ":2: binary .msh 2.2 is not read: save it as binary 4.1 or as ASCII (gmsh: Mesh.Binary = 0)"},
      {"$MeshFormat\n4.1 1 8\n\x01", ": byte 20: truncated: the endianness int after the binary $MeshFormat line is missing"},
      {"$MeshFormat\n4 0 8\n$EndMeshFormat\n",
       ":2: MSH version '4' is not read (sqe reads ASCII 2.2 and 4.1; save as one of them)"},
      {"$MeshFormat\n2.2 0.0 8\n$EndMeshFormat\n", ":2: file type '0.0' is not an integer"},
      {"$MeshFormat\n2.2 0 8\n$Nodes\n", ":3: expected $EndMeshFormat, found '$Nodes'"},
      {kHeader22 + "$Nodes\n1e3\n", ":5: node count '1e3' is not an integer"},
      {kHeader22 + "$Nodes\n4000000000\n", ":5: node count '4000000000' is out of range [0, 2147483647]"},
      {kHeader22 + "$Nodes\n3\n1 0 0 0\n2 nan 0 0\n", ":7: vertex 1 has a non-finite coordinate (NaN or Inf)"},
      {kHeader22 + "$Nodes\n3\n1 0 0 0\n2 1e999 0 0\n", ":7: vertex 1 has a non-finite coordinate (NaN or Inf)"},
      {kHeader22 + "$Nodes\n3\n1 0 0 0\n2 1 0\n", ":7: node line has 3 values; 'TAG X Y Z' expected"},
      {kHeader22 + "$Nodes\n3\n1 0 0 0\n2.0 1 0 0\n", ":7: node tag '2.0' is not an integer"},
      {kHeader22 + "$Nodes\n3\n1 0 0 0\n0 1 0 0\n", ":7: node tag '0' is out of range [1, 9223372036854775807]"},
      {kHeader22 + "$Nodes\n3\n1 0 0 0\n1 1 0 0\n", ":7: node tag 1 is defined twice (first at line 6)"},
      {kHeader22 + "$Nodes\n1000000\n1 0 0 0\n", ":6: truncated: 1 of 1000000 nodes"},
      {kHeader22 + "$Nodes\n1\n1 0 0 0\n$Elements\n", ":7: expected $EndNodes, found '$Elements'"},
      {kHeader22 + "$Elements\n0\n$EndElements\n", ":4: $Elements before $Nodes"},
      {kHeader22 + "$PhysicalNames\n1\n3 1 \"v\"\n", ":6: truncated: no $EndPhysicalNames for the $PhysicalNames at line 4"},
      {kHeader22 + kNodes22 + "$Elements\n1\n1 4 0 1 2 3 9\n$EndElements\n",
       ":13: element 1 refers to node tag 9, which $Nodes does not define"},
      {kHeader22 + kNodes22 + "$Elements\n1\n1 4 0 1 2 3\n$EndElements\n",
       ":13: element 1 (tetrahedron) has 3 node tags; 4 expected"},
      {kHeader22 + kNodes22 + "$Elements\n1\n1 4 9 1 2 3 4\n$EndElements\n",
       ":13: number of tags (at most the values left on the line) '9' is out of range [0, 4]"},
      {kHeader22 + kNodes22 + "$Elements\n1\n1 4 0 1 2 3 4.0\n$EndElements\n", ":13: node tag '4.0' is not an integer"},
      {kHeader22 + kNodes22 + "$Elements\n1\n1 4 0 1 2 3 nan\n$EndElements\n", ":13: node tag 'nan' is not an integer"},
      {kHeader22 + kNodes22 + "$Elements\n1\n1 4 0 1 2 3 3\n$EndElements\n", ":13: element 0 repeats vertex 2"},
      {kHeader22 + kNodes22 + "$Elements\n3\n1 4 0 1 2 3 4\n", ":13: truncated: 1 of 3 elements"},
      {kHeader22 + kNodes22 + "$Elements\n2\n1 1 0 1 2\n2 11 0 1 2 3 4 1 2 3 4 1 2\n$EndElements\n",
       ": no linear tetrahedra (type 4) or triangles (type 2); the file has 1 line, 1 second-order tetrahedron"},
      {kHeader22 + kNodes22, ": no faces or elements: the file has 4 vertices only"},
      {"$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\n1 4 1 4\n3 1 0 9\n",
       ":6: node count of the block (at most the nodes left) '9' is out of range [0, 4]"},
      {"$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\n1 4 1 4\n3 1 0 1\n1\n0 0 0 0.5\n",
       ":8: node coordinate line has 4 values; 3 expected"},
      {"$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\n1 4 1 4\n3 1 0 1\n1\n0 0 0\n$EndNodes\n",
       ":8: the $Nodes header announces 4 nodes, its blocks hold 1"},
      {"$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\n1 1 1 1\n3 1 0 1\n1 2\n", ":7: node tag line has 2 values; one tag expected"},
      {"$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\n9223372036854775807 0 1 1\n$EndNodes\n",
       ":5: node block count '9223372036854775807' is out of range [0, 2147483647]"},
      {"$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\n1000000 0 0 0\n3 1 0 0\n",
       ":6: truncated: 1 of 1000000 node blocks"},
      {"$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\n1 1 1 1\n3 1 0 1\n1\n0 0 0\n$EndNodes\n"
       "$Elements\n1 2 1 2\n3 1 4 3\n",
       ":12: element count of the block (at most the elements left) '3' is out of range [0, 2]"},
  };
  for (const auto& c : cases) {
    const std::string path = write_temp("hostile.msh", c.text);
    EXPECT_EQ(read_error(path), path + c.expected) << c.text;
  }
}

}  // namespace
}  // namespace sqe
