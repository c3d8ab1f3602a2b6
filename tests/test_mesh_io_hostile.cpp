// Hostile files: huge counts, numbers that are not integers where indices or
// counts belong, overflowing arithmetic. Each is refused quickly, with the file and the line (or
// the byte offset in binary PLY), and never with a raw library message.
#include <cstring>
#include <fstream>

#include "sqe/errors.h"
#include "sqe/io/mesh_io.h"
#include "test_io_support.h"
#include "test_support.h"

namespace sqe {
namespace {

using test::read_error;
using test::write_temp;

const std::string kTriangle = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
const std::string kPlyAsciiHeader =
    "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
    "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n";
const std::string kMeditHeader = "MeshVersionFormatted 1\nDimension 3\nVertices\n3\n0 0 0 0\n1 0 0 0\n0 1 0 0\n";

TEST(MeshIoHostile, PlyElementWithoutPropertiesIsSkippedNotLoopedOver) {
  const std::string hang = write_temp(
      "hang.ply", "ply\nformat binary_little_endian 1.0\nelement foo 9000000000000000000\nend_header\n");
  EXPECT_EQ(read_error(hang), hang + ": no faces or elements: the file has 0 vertices only");
  std::string text = kPlyAsciiHeader + "3 0 1 2\n";
  text.insert(text.find("end_header"), "element foo 9000000000000000000\n");
  const std::string valid = write_temp("empty_element.ply", text);
  EXPECT_EQ(read_mesh(valid).mesh.element_count(), 1);
}

TEST(MeshIoHostile, PlyCountsAreCheckedBeforeAllocating) {
  const std::string over = write_temp(
      "vertex4e9.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nend_header\n");
  EXPECT_EQ(read_error(over), over + ":3: count of element 'vertex' '4000000000' is out of range [0, 2147483647]");
  const std::string binary = write_temp(
      "vertex4e8.ply",
      "ply\nformat binary_little_endian 1.0\nelement vertex 400000000\nproperty float x\nproperty float y\n"
      "property float z\nend_header\n");
  EXPECT_EQ(read_error(binary), binary + ": byte 123: truncated binary data: 400000000 'vertex' elements announced "
                                         "(at least 12 bytes each), but only 0 bytes are left");
  const std::string ascii = write_temp(
      "vertex2e9.ply", "ply\nformat ascii 1.0\nelement vertex 2000000000\nproperty float x\nproperty float y\n"
                       "end_header\n0 0\n");
  // Text is read a line at a time into growing arrays, so a count beyond the data costs nothing.
  EXPECT_EQ(read_error(ascii), ascii + ":7: truncated: 1 of 2000000000 vertex elements");
}

TEST(MeshIoHostile, PlyIndicesAndListLengthsMustBeIntegers) {
  const struct {
    const char* face;
    const char* expected;
  } cases[] = {
      {"nan 0 1 2", ":13: value 'nan' of face 0 is not an integer (type uchar)"},
      {"3 0 1 1e300", ":13: value '1e300' of face 0 is not an integer (type int)"},
      {"3 0 1 nan", ":13: value 'nan' of face 0 is not an integer (type int)"},
      {"3 0 1 inf", ":13: value 'inf' of face 0 is not an integer (type int)"},
      {"3 0.9 1.5 2.7", ":13: value '0.9' of face 0 is not an integer (type int)"},
      {"200 0 1 2", ":13: list length 200 of face 0 is not an integer in [0, 3]"},
      {"3 0 1 3", ":13: vertex index 3 of face 0 is not an integer in [0, 2]"},
  };
  for (const auto& c : cases) {
    const std::string path = write_temp("index.ply", kPlyAsciiHeader + c.face + "\n");
    EXPECT_EQ(read_error(path), path + c.expected) << c.face;
  }
}

void put_float(std::string& s, float f) {
  char b[4];
  std::memcpy(b, &f, 4);
  s.append(b, 4);
}

TEST(MeshIoHostile, BinaryPlyIndicesAreIntegersInRangeAndNamedByByte) {
  const std::string header =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "element face 1\nproperty list uchar float vertex_indices\nend_header\n";
  std::string body;
  for (float c : {0.f, 0.f, 1.f, 0.f, 0.f, 1.f}) put_float(body, c);
  const std::string face_at = std::to_string(header.size() + body.size());
  for (const float bad : {0.5f, 7.0f, -1.0f, std::numeric_limits<float>::quiet_NaN()}) {
    std::string s = header + body;
    s.push_back(3);
    for (float v : {0.f, 1.f, bad}) put_float(s, v);
    const std::string path = write_temp("float_index.ply", s);
    const std::string message = read_error(path);
    EXPECT_EQ(message.rfind(path + ": byte " + face_at + ": vertex index ", 0), 0u) << message;
    EXPECT_NE(message.find("of face 0 is not an integer in [0, 2]"), std::string::npos) << message;
  }
}

TEST(MeshIoHostile, BinaryPlyMeshChecksNameTheElementsByte) {
  const std::string header =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
  std::string s = header;
  for (float c : {0.f, 0.f, 1.f, std::numeric_limits<float>::infinity(), 0.f, 1.f}) put_float(s, c);
  s.push_back(3);
  for (int v : {0, 1, 1}) s.append(reinterpret_cast<const char*>(&v), 4);
  const std::string path = write_temp("checks.ply", s);
  EXPECT_EQ(read_error(path), path + ": byte " + std::to_string(header.size() + 8) +
                                  ": vertex 1 has a non-finite coordinate (NaN or Inf)");
  s.replace(header.size() + 12, 4, std::string(4, '\0'));  // a finite y for vertex 1
  write_temp("checks.ply", s);
  EXPECT_EQ(read_error(path), path + ": byte " + std::to_string(header.size() + 24) + ": element 0 repeats vertex 1");
}

TEST(MeshIoHostile, MeditIndicesCountsAndDimension) {
  const struct {
    std::string text;
    const char* expected;
  } cases[] = {
      {kMeditHeader + "Triangles\n1\n1 2 nan 0\nEnd\n", ":10: vertex index 'nan' is not an integer"},
      {kMeditHeader + "Triangles\n1\n1 2 inf 0\nEnd\n", ":10: vertex index 'inf' is not an integer"},
      {kMeditHeader + "Triangles\n1\n1 2 1e308 0\nEnd\n", ":10: vertex index '1e308' is not an integer"},
      {kMeditHeader + "Triangles\n1\n1 2 -1 0\nEnd\n", ":10: element 0 has vertex index -2 out of range [0, 3)"},
      {kMeditHeader + "Triangles\n1\n1 2 -9223372036854775808 0\nEnd\n",
       ":10: vertex index '-9223372036854775808' is out of range [-2147483647, 2147483647]"},
      {kMeditHeader + "Edges 3074457345618258603\nTriangles\n1\n1 2 3 0\nEnd\n",
       ":9: malformed number 'Triangles' in Edges"},
      {kMeditHeader + "Triangles\n4000000000\n1 2 3 0\nEnd\n",
       ":9: count of Triangles '4000000000' is out of range [0, 2147483647]"},
      {"MeshVersionFormatted 1\nDimension 4294967298\nVertices\n3\n0 0 0\n1 0 0\n0 1 0\nTriangles\n1\n1 2 3 0\nEnd\n",
       ":2: Dimension '4294967298' is out of range [2, 3]"},
  };
  for (const auto& c : cases) {
    const std::string path = write_temp("hostile.mesh", c.text);
    EXPECT_EQ(read_error(path), path + c.expected) << c.text;
  }
}

TEST(MeshIoHostile, TetGenIndicesNearTheLimitsOfLong) {
  write_temp("wrap.node", "4 3 0 0\n9223372036854775806 0 0 0\n9223372036854775807 1 0 0\n"
                          "-9223372036854775808 0 1 0\n-9223372036854775807 0 0 1\n");
  const std::string ele = write_temp("wrap.ele", "1 4 0\n1 1 2 3 4\n");
  EXPECT_EQ(read_error(ele), test::temp_path("wrap.node") + ":2: node index '9223372036854775806' is out of range [0, 1]");
  write_temp("low.node", "4 3 0 0\n0 0 0 0\n1 1 0 0\n2 0 1 0\n3 0 0 1\n");
  const std::string low = write_temp("low.ele", "1 4 0\n0 0 1 2 -9223372036854775808\n");
  EXPECT_EQ(read_error(low), low + ":2: vertex index '-9223372036854775808' is out of range [-2147483647, 2147483647]");
  write_temp("low.ele", "1 4 0\n0 0 1 2 3.0\n");
  EXPECT_EQ(read_error(low), low + ":2: vertex index '3.0' is not an integer");
}

TEST(MeshIoHostile, ObjIndicesAndTextureCoordinates) {
  const struct {
    std::string text;
    const char* expected;
  } cases[] = {
      {kTriangle + "f 1 2 3.0\n", ":4: malformed vertex index '3.0'"},
      {kTriangle + "f 1 2 1e300\n", ":4: malformed vertex index '1e300'"},
      {kTriangle + "f 1 2 99999999999999999999\n",
       ":4: vertex index 99999999999999999999 out of range: the file defines 3 vertices before this line"},
      {kTriangle + "vt 0 0\nvt nan 0\nvt 0 1\nf 1/1 2/2 3/3\n", ":5: non-finite texture coordinate 'nan'"},
      {"v 0 0 0\nv 1 inf 0\n", ":2: vertex 1 has a non-finite coordinate (NaN or Inf)"},
  };
  for (const auto& c : cases) {
    const std::string path = write_temp("hostile.obj", c.text);
    EXPECT_EQ(read_error(path), path + c.expected) << c.text;
  }
}

TEST(MeshIoHostile, OffIndicesAndCountsAgainstFileSize) {
  const std::string body = "0 0 0\n1 0 0\n0 1 0\n";
  const struct {
    std::string text;
    const char* expected;
  } cases[] = {
      {"OFF\n3 1 0\n" + body + "3 0.9 1.5 2.7\n", ":6: vertex index '0.9' is not an integer"},
      {"OFF\n3 1 0\n" + body + "3 0 1 1e300\n", ":6: vertex index '1e300' is not an integer"},
      {"OFF\n3 1 0\n" + body + "3.0 0 1 2\n", ":6: face vertex count '3.0' is not an integer"},
      {"OFF\n4000000000 1 0\n" + body, ":2: vertex count '4000000000' is out of range [0, 2147483647]"},
      {"OFF\n3 9000000000000000000 0\n" + body, ":2: face count '9000000000000000000' is out of range [0, 2147483647]"},
      {"OFF\n3 1000000 0\n" + body + "3 0 1 2\n",
       ":6: truncated: 1 of 1000000 faces"},
  };
  for (const auto& c : cases) {
    const std::string path = write_temp("hostile.off", c.text);
    EXPECT_EQ(read_error(path), path + c.expected) << c.text;
  }
}

}  // namespace
}  // namespace sqe
