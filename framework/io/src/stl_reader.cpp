// STL reader, ASCII ("solid ... facet normal ... outer loop, vertex x y z (3 times), endloop,
// endfacet ... endsolid", several solids one after the other) or binary (80-byte header, a uint32
// triangle count, 50 bytes per triangle: float32 normal and corners, a uint16 attribute). STL
// repeats each corner per triangle: corners with equal coordinates become one vertex (exact
// comparison, no tolerance), numbered in order of first appearance; normals are not read.
#include <cstdint>
#include <cstring>
#include <map>

#include "file_bytes.h"
#include "raw_mesh.h"
#include "sqe/errors.h"

namespace sqe::io_detail {
namespace {

class StlReader {
 public:
  explicit StlReader(const std::string& path) : file_(path) {}

  RawMesh read() {
    const std::string& bytes = file_.bytes();
    const size_t start = bytes.find_first_not_of(" \t\r\n");
    const bool says_solid = start != std::string::npos && bytes.compare(start, 5, "solid") == 0;
    // Binary files may start with "solid" too: their size, or a NUL byte (never in text), decides.
    bool binary = !says_solid;
    if (says_solid && bytes.size() >= 84)
      binary = 84 + 50 * static_cast<unsigned long long>(binary_count()) == bytes.size() ||
               bytes.find('\0') != std::string::npos;
    binary ? read_binary() : read_ascii();
    if (corners_ > 0)
      raw_.notes.push_back("welded " + std::to_string(corners_) + " triangle corners into " +
                           std::to_string(raw_.positions.size()) + " vertices (equal coordinates)");
    return std::move(raw_);
  }

 private:
  std::uint32_t binary_count() const {
    std::uint32_t n = 0;
    std::memcpy(&n, file_.bytes().data() + 80, 4);  // little endian, as the hosts sqe builds on
    return n;
  }

  long vertex(const std::array<double, 3>& p, long location) {
    ++corners_;
    const auto [it, inserted] = index_.emplace(p, static_cast<long>(raw_.positions.size()));
    if (inserted) {
      raw_.positions.push_back(p);
      raw_.position_lines.push_back(location);
    }
    return it->second;
  }

  void read_binary() {
    raw_.locations_are_bytes = true;
    file_.locate_by_bytes();
    if (file_.bytes().size() < 84) file_.fail("not an STL file: binary STL has at least 84 bytes, ASCII starts with 'solid'");
    const unsigned long long n = binary_count();
    if (n > static_cast<unsigned long long>(kMaxMeshCount)) file_.fail("triangle count " + std::to_string(n) + " is too large");
    if (84 + 50 * n != file_.bytes().size())
      file_.fail("binary STL announces " + std::to_string(n) + " triangles (" + std::to_string(84 + 50 * n) +
                 " bytes), the file has " + std::to_string(file_.bytes().size()) + " bytes");
    file_.take(84);
    for (unsigned long long t = 0; t < n; ++t) {
      const long location = static_cast<long>(file_.offset());
      const char* record = file_.take(50);
      float values[12];
      std::memcpy(values, record, sizeof values);
      std::vector<long> face;
      for (int a = 0; a < 3; ++a) {
        const std::array<double, 3> p{values[3 + 3 * a], values[4 + 3 * a], values[5 + 3 * a]};
        for (double x : p)
          if (!std::isfinite(x)) throw ParseError(file_.path() + ": byte " + std::to_string(location) + ": triangle " +
                                                  std::to_string(t) + " has a non-finite coordinate (NaN or Inf)");
        face.push_back(vertex(p, location));
      }
      raw_.elements.push_back(face);
      raw_.element_lines.push_back(location);
    }
  }

  void expect(const std::vector<std::string>& words, const char* what) {
    std::vector<std::string> tokens;
    if (!file_.next_line(tokens)) file_.fail(std::string("truncated: '") + what + "' expected");
    if (tokens.size() < words.size()) file_.fail(std::string("expected '") + what + "', found '" + tokens[0] + "'");
    for (size_t i = 0; i < words.size(); ++i)
      if (tokens[i] != words[i]) file_.fail(std::string("expected '") + what + "', found '" + tokens[i] + "'");
  }

  void read_ascii() {
    std::vector<std::string> tokens;
    bool in_solid = false;
    while (file_.next_line(tokens)) {
      if (tokens[0] == "solid") {
        if (in_solid) file_.fail("'solid' inside a solid (no 'endsolid' before it)");
        in_solid = true;
      } else if (tokens[0] == "endsolid") {
        if (!in_solid) file_.fail("'endsolid' without 'solid'");
        in_solid = false;
      } else if (tokens[0] == "facet") {
        if (!in_solid) file_.fail("'facet' outside a solid");
        if (tokens.size() != 5 || tokens[1] != "normal") file_.fail("malformed facet line: 'facet normal NX NY NZ' expected");
        expect({"outer", "loop"}, "outer loop");
        std::vector<long> face;
        for (int a = 0; a < 3; ++a) {
          if (!file_.next_line(tokens)) file_.fail("truncated: vertex " + std::to_string(a + 1) + " of 3 of a facet");
          if (tokens[0] != "vertex") file_.fail("expected 'vertex X Y Z', found '" + tokens[0] + "' (sqe reads triangles only)");
          if (tokens.size() != 4) file_.fail("vertex line has " + std::to_string(tokens.size() - 1) + " coordinates, 3 expected");
          std::array<double, 3> p{};
          for (int k = 0; k < 3; ++k) {
            if (!parse_double(tokens[1 + k], p[k])) file_.fail("malformed coordinate '" + tokens[1 + k] + "'");
            if (!std::isfinite(p[k])) file_.fail("non-finite coordinate '" + tokens[1 + k] + "'");
          }
          face.push_back(vertex(p, file_.line()));
        }
        expect({"endloop"}, "endloop");
        expect({"endfacet"}, "endfacet");
        raw_.elements.push_back(face);
        raw_.element_lines.push_back(file_.line());
      } else {
        file_.fail("unknown STL keyword '" + tokens[0] + "'");
      }
    }
    if (in_solid) file_.fail("truncated: no 'endsolid'");
  }

  FileBytes file_;
  RawMesh raw_;
  std::map<std::array<double, 3>, long> index_;  // exact coordinates -> vertex
  long long corners_ = 0;
};

}  // namespace

RawMesh read_stl(const std::string& path) { return StlReader(path).read(); }

}  // namespace sqe::io_detail
