// Readers of OBJ, OFF, PLY, Medit and TetGen files (Gmsh .msh: gmsh_reader.cpp). Each reader
// collects positions and elements with the line each element came from; finish_mesh() then
// checks what every format shares.
#include <Eigen/Geometry>
#include <algorithm>
#include <filesystem>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <new>
#include <sstream>
#include <stdexcept>

#include "sqe/errors.h"
#include "sqe/io/mesh_io.h"
#include "sqe/io/file_names.h"
#include "sqe/io/input_file.h"
#include "sqe/io/text_tokenizer.h"
#include "raw_mesh.h"

namespace sqe {
namespace io_detail {

std::ifstream open_or_throw(const std::string& path, std::ios::openmode mode) {
  return open_input_file(path, "mesh", mode);
}

void read_position(const TextTokenizer& text, const std::vector<std::string>& tokens, size_t first, int count,
                   RawMesh& raw) {
  if (tokens.size() < first + static_cast<size_t>(count))
    text.fail("vertex line has fewer than " + std::to_string(count) + " coordinates");
  std::array<double, 3> p{0.0, 0.0, 0.0};
  for (int a = 0; a < count; ++a) {
    if (!parse_double(tokens[first + a], p[a])) text.fail("malformed coordinate '" + tokens[first + a] + "'");
    if (!std::isfinite(p[a]))
      text.fail("vertex " + std::to_string(raw.positions.size()) + " has a non-finite coordinate (NaN or Inf)");
  }
  raw.positions.push_back(p);
  raw.position_lines.push_back(text.line());
}

}  // namespace io_detail

namespace {

using io_detail::RawMesh;
using io_detail::open_or_throw;
using io_detail::read_position;

[[noreturn]] void fail(const std::string& path, long line, const std::string& what) {
  std::ostringstream msg;
  msg << path;
  if (line > 0) msg << ":" << line;
  msg << ": " << what;
  throw ParseError(msg.str());
}

/// fail() at a recorded location of `raw`: "FILE:LINE: " or, for binary PLY, "FILE: byte N: ".
[[noreturn]] void fail_at(const std::string& path, const RawMesh& raw, long where, const std::string& what) {
  if (raw.locations_are_bytes) throw ParseError(path + ": byte " + std::to_string(where) + ": " + what);
  fail(path, where, what);
}

/// Indices are parsed within the range of Index whatever the format's base, so that shifting
/// them by the base (1 for OBJ, Medit, TetGen) cannot overflow; finish_mesh checks the real range.
constexpr long long kIndexMin = -static_cast<long long>(kMaxMeshCount);
constexpr long long kIndexMax = kMaxMeshCount;

// --- OBJ ------------------------------------------------------------------------------------

long resolve_obj_index(const TextTokenizer& text, const std::string& token, long count, const char* what) {
  auto out_of_range = [&] {
    const std::string plural = std::string(what) == "vertex" ? "vertices" : std::string(what) + "s";
    text.fail(std::string(what) + " index " + token + " out of range: the file defines " + std::to_string(count) + " " +
              plural + " before this line");
  };
  long long index = 0;
  if (!parse_integer(token, kIndexMin, kIndexMax, index)) {
    const size_t sign = !token.empty() && (token[0] == '-' || token[0] == '+') ? 1 : 0;
    if (token.size() > sign && token.find_first_not_of("0123456789", sign) == std::string::npos) out_of_range();
    text.fail(std::string("malformed ") + what + " index '" + token + "'");
  }
  if (index == 0) text.fail(std::string(what) + " index 0 (OBJ indices start at 1)");
  const long long resolved = index > 0 ? index - 1 : count + index;
  if (resolved < 0 || resolved >= count) out_of_range();
  return static_cast<long>(resolved);
}

RawMesh read_obj(const std::string& path) {
  std::ifstream in = open_or_throw(path);
  RawMesh raw;
  TextTokenizer text(in, path);
  std::vector<std::string> tokens;
  std::vector<std::array<double, 2>> texcoords;
  std::vector<std::vector<long>> corner_texcoords;  // per element, -1 when absent
  long normal_count = 0;
  while (text.next_line(tokens)) {
    const std::string& key = tokens[0];
    if (key == "v") {
      read_position(text, tokens, 1, 3, raw);
    } else if (key == "vt") {
      if (tokens.size() < 3) text.fail("malformed texture coordinate line");
      texcoords.push_back({text.finite_double(tokens[1], "texture coordinate"),
                           text.finite_double(tokens[2], "texture coordinate")});
    } else if (key == "vn") {
      ++normal_count;
    } else if (key == "f") {
      if (tokens.size() < 4) text.fail("face with fewer than 3 vertices");
      std::vector<long> face, face_uv;
      for (size_t a = 1; a < tokens.size(); ++a) {
        const std::string& corner = tokens[a];
        const auto slash = corner.find('/');
        face.push_back(resolve_obj_index(text, corner.substr(0, slash), static_cast<long>(raw.positions.size()), "vertex"));
        long uv_index = -1;
        if (slash != std::string::npos) {
          const auto slash2 = corner.find('/', slash + 1);
          const std::string vt = corner.substr(slash + 1, slash2 == std::string::npos ? std::string::npos : slash2 - slash - 1);
          if (!vt.empty())
            uv_index = resolve_obj_index(text, vt, static_cast<long>(texcoords.size()), "texture coordinate");
          if (slash2 != std::string::npos && slash2 + 1 < corner.size())
            resolve_obj_index(text, corner.substr(slash2 + 1), normal_count, "normal");
        }
        face_uv.push_back(uv_index);
      }
      raw.elements.push_back(face);
      raw.element_lines.push_back(text.line());
      corner_texcoords.push_back(face_uv);
    }
    // o, g, s, usemtl, mtllib, l, p: not geometry sqe uses.
  }
  // Per-vertex UVs when every corner has one and no vertex carries two (no seams).
  if (!texcoords.empty() && !raw.elements.empty()) {
    std::vector<long> vertex_uv(raw.positions.size(), -1);
    bool usable = true;
    for (size_t f = 0; f < raw.elements.size() && usable; ++f)
      for (size_t a = 0; a < raw.elements[f].size(); ++a) {
        const long v = raw.elements[f][a], t = corner_texcoords[f][a];
        if (t < 0 || (vertex_uv[v] >= 0 && texcoords[vertex_uv[v]] != texcoords[t])) {
          usable = false;
          break;
        }
        vertex_uv[v] = t;
      }
    if (usable) {
      raw.uv.resize(raw.positions.size(), {0.0, 0.0});
      for (size_t v = 0; v < vertex_uv.size(); ++v)
        if (vertex_uv[v] >= 0) raw.uv[v] = texcoords[vertex_uv[v]];
    } else {
      raw.notes.push_back("texture coordinates ignored: not one per vertex (seams or missing corners)");
    }
  }
  return raw;
}

// --- OFF ------------------------------------------------------------------------------------

RawMesh read_off(const std::string& path) {
  std::ifstream in = open_or_throw(path);
  RawMesh raw;
  TextTokenizer text(in, path);
  std::vector<std::string> tokens;
  if (!text.next_line(tokens)) fail(path, 0, "empty file");
  const std::string header = tokens[0];
  bool has_normal = false, has_texture = false;  // colours (C) follow the coordinates: ignored
  {
    const auto pos = header.find("OFF");
    if (pos == std::string::npos) text.fail("missing OFF header, found '" + header + "'");
    const std::string prefix = header.substr(0, pos);
    has_texture = prefix.find("ST") != std::string::npos;
    has_normal = prefix.find('N') != std::string::npos;
    if (prefix.find('4') != std::string::npos || prefix.find('n') != std::string::npos)
      text.fail("unsupported OFF variant '" + header + "'");
  }
  tokens.erase(tokens.begin());
  if (tokens.empty() && !text.next_line(tokens)) text.fail("truncated: missing element counts");
  if (tokens.size() < 2) text.fail("malformed element counts");
  const long nv = static_cast<long>(text.integer(tokens[0], 0, kMaxMeshCount, "vertex count"));
  const long nf = static_cast<long>(text.integer(tokens[1], 0, kMaxMeshCount, "face count"));
  const int extra = (has_normal ? 3 : 0) + (has_texture ? 2 : 0);
  for (long i = 0; i < nv; ++i) {
    if (!text.next_line(tokens))
      text.fail("truncated: " + std::to_string(i) + " of " + std::to_string(nv) + " vertices");
    if (tokens.size() < 3)
      text.fail("truncated: vertex line " + std::to_string(i + 1) + " of " + std::to_string(nv) + " has " +
                std::to_string(tokens.size()) + " of 3 coordinates");
    if (static_cast<int>(tokens.size()) < 3 + extra && (has_normal || has_texture))
      text.fail("vertex " + std::to_string(i) + " lacks the normal / texture values its header announces");
    read_position(text, tokens, 0, 3, raw);
  }
  for (long f = 0; f < nf; ++f) {
    if (!text.next_line(tokens))
      text.fail("truncated: " + std::to_string(f) + " of " + std::to_string(nf) + " faces");
    const long long k = text.integer(tokens[0], 0, kMaxMeshCount, "face vertex count");
    if (static_cast<long long>(tokens.size()) < k + 1) {
      std::string line_text;
      for (const auto& t : tokens) line_text += (line_text.empty() ? "" : " ") + t;
      text.fail("bad face line '" + line_text + "': " + std::to_string(k) + " indices announced, " +
                std::to_string(tokens.size() - 1) + " given");
    }
    if (k < 3) text.fail("face with fewer than 3 vertices");
    std::vector<long> face(static_cast<size_t>(k));
    for (long a = 0; a < k; ++a) face[a] = static_cast<long>(text.integer(tokens[a + 1], kIndexMin, kIndexMax, "vertex index"));
    raw.elements.push_back(face);
    raw.element_lines.push_back(text.line());
  }
  return raw;
}

// --- PLY ------------------------------------------------------------------------------------

struct PlyProperty {
  std::string name;
  bool is_list = false;
  std::string count_type, value_type;
};
struct PlyElement {
  std::string name;
  long long count = 0;
  std::vector<PlyProperty> properties;
};

int ply_type_size(const std::string& type) {
  if (type == "char" || type == "uchar" || type == "int8" || type == "uint8") return 1;
  if (type == "short" || type == "ushort" || type == "int16" || type == "uint16") return 2;
  if (type == "int" || type == "uint" || type == "float" || type == "int32" || type == "uint32" || type == "float32") return 4;
  if (type == "double" || type == "float64") return 8;
  return 0;
}

bool ply_type_is_integer(const std::string& type) {
  return type != "float" && type != "float32" && type != "double" && type != "float64";
}

/// The first of `names` among the element's scalar properties, or -1.
int find_property(const PlyElement& e, std::initializer_list<const char*> names) {
  for (const char* name : names)
    for (size_t p = 0; p < e.properties.size(); ++p)
      if (!e.properties[p].is_list && e.properties[p].name == name) return static_cast<int>(p);
  return -1;
}

/// Where a PLY value came from, for messages: a line (ascii) or a byte offset (binary).
std::string ply_location(const std::string& path, bool ascii, long where) {
  return path + (ascii ? ":" + std::to_string(where) : ": byte " + std::to_string(where)) + ": ";
}

/// The binary payload after the header. Tracks its offset and the bytes left itself: tellg and
/// seekg cost a system call each, too many for one per value.
class PlyBinaryReader {
 public:
  PlyBinaryReader(std::istream& in, bool big_endian, const std::string& path) : in_(in), big_(big_endian), path_(path) {
    const auto start = in_.tellg();
    in_.seekg(0, std::ios::end);
    const auto end = in_.tellg();
    in_.seekg(start);
    offset_ = start == std::streampos(-1) ? 0 : static_cast<std::uint64_t>(start);
    size_ = end == std::streampos(-1) || end < start ? offset_ : static_cast<std::uint64_t>(end);
  }
  /// Offset of the next byte to read, for messages.
  std::uint64_t offset() const { return offset_; }
  std::uint64_t bytes_left() const { return size_ > offset_ ? size_ - offset_ : 0; }
  double read(const std::string& type, const std::string& element, long long index) {
    unsigned char bytes[8];
    const int size = ply_type_size(type);
    if (!in_.read(reinterpret_cast<char*>(bytes), size))
      throw ParseError(path_ + ": byte " + std::to_string(offset_) + ": truncated binary data in element '" + element + "' " +
                       std::to_string(index));
    offset_ += static_cast<std::uint64_t>(size);
    const bool host_little = [] { const std::uint16_t one = 1; return *reinterpret_cast<const unsigned char*>(&one) == 1; }();
    if (big_ == host_little) std::reverse(bytes, bytes + size);
    auto as = [&](auto value) { std::memcpy(&value, bytes, sizeof(value)); return static_cast<double>(value); };
    if (type == "char" || type == "int8") return as(std::int8_t{});
    if (type == "uchar" || type == "uint8") return as(std::uint8_t{});
    if (type == "short" || type == "int16") return as(std::int16_t{});
    if (type == "ushort" || type == "uint16") return as(std::uint16_t{});
    if (type == "int" || type == "int32") return as(std::int32_t{});
    if (type == "uint" || type == "uint32") return as(std::uint32_t{});
    if (type == "float" || type == "float32") return as(float{});
    return as(double{});
  }

 private:
  std::istream& in_;
  bool big_;
  std::string path_;  // a copy: a reference here could bind a temporary
  std::uint64_t offset_ = 0, size_ = 0;
};

RawMesh read_ply(const std::string& path) {
  std::ifstream in = open_or_throw(path, std::ios::in | std::ios::binary);
  RawMesh raw;
  TextTokenizer text(in, path, false);
  std::vector<std::string> tokens;
  auto header_line = [&]() {
    if (!text.next_line(tokens)) text.fail("truncated header (no end_header)");
  };
  if (!text.next_line(tokens) || tokens[0] != "ply" || text.line() != 1) fail(path, 1, "missing 'ply' magic");
  std::string format;
  std::vector<PlyElement> elements;
  for (;;) {
    header_line();
    if (tokens[0] == "comment" || tokens[0] == "obj_info") continue;
    if (tokens[0] == "end_header") break;
    if (tokens[0] == "format") {
      if (tokens.size() < 2) text.fail("malformed format line");
      format = tokens[1];
    } else if (tokens[0] == "element") {
      PlyElement e;
      if (tokens.size() < 3) text.fail("malformed element line");
      e.name = tokens[1];
      // Vertices and faces become Index-sized arrays; other elements are only skipped.
      const bool kept = e.name == "vertex" || e.name == "face";
      e.count = text.integer(tokens[2], 0, kept ? kMaxMeshCount : std::numeric_limits<long long>::max(),
                             "count of element '" + e.name + "'");
      elements.push_back(e);
    } else if (tokens[0] == "property") {
      if (elements.empty()) text.fail("property before any element");
      PlyProperty p;
      if (tokens.size() >= 5 && tokens[1] == "list") {
        p.is_list = true;
        p.count_type = tokens[2];
        p.value_type = tokens[3];
        p.name = tokens[4];
        if (!ply_type_size(p.count_type) || !ply_type_size(p.value_type)) text.fail("unknown property type");
        if (!ply_type_is_integer(p.count_type)) text.fail("list count type '" + p.count_type + "' is not an integer type");
      } else if (tokens.size() >= 3) {
        p.value_type = tokens[1];
        p.name = tokens[2];
        if (!ply_type_size(p.value_type)) text.fail("unknown property type '" + tokens[1] + "'");
      } else {
        text.fail("malformed property line");
      }
      elements.back().properties.push_back(p);
    } else {
      text.fail("unknown header line '" + tokens[0] + "'");
    }
  }
  const bool ascii = format == "ascii";
  if (!ascii && format != "binary_little_endian" && format != "binary_big_endian")
    text.fail("unknown PLY format '" + format + "'");
  long long vertex_count = 0;
  for (const PlyElement& e : elements)
    if (e.name == "vertex") {
      vertex_count = e.count;
      if (e.count > 0 && (find_property(e, {"x"}) < 0 || find_property(e, {"y"}) < 0))
        text.fail("element 'vertex' has no x and y properties");
    }
  PlyBinaryReader binary(in, format == "binary_big_endian", path);
  raw.locations_are_bytes = !ascii;
  std::vector<std::array<double, 2>> uv;
  bool has_uv = false;
  for (const PlyElement& e : elements) {
    // An element without properties holds no data; reading "each" of them would never advance.
    if (e.properties.empty()) continue;
    const bool is_vertex = e.name == "vertex";
    const bool is_face = e.name == "face";
    const int x = find_property(e, {"x"}), y = find_property(e, {"y"}), z = find_property(e, {"z"});
    const int u = find_property(e, {"u", "s", "texture_u", "texture_s"});
    const int v = find_property(e, {"v", "t", "texture_v", "texture_t"});
    if (is_vertex && u >= 0 && v >= 0) has_uv = true;
    // Text elements take a line each, so a count beyond the data ends at the last line; binary
    // ones are checked against the bytes left before the loop.
    if (!ascii) {
      long long least_bytes = 0;  // per element: scalars plus list counts
      for (const PlyProperty& p : e.properties) least_bytes += ply_type_size(p.is_list ? p.count_type : p.value_type);
      const std::uint64_t left = binary.bytes_left();
      if (static_cast<std::uint64_t>(e.count) > left / static_cast<std::uint64_t>(least_bytes))
        throw ParseError(path + ": byte " + std::to_string(binary.offset()) + ": truncated binary data: " + std::to_string(e.count) +
                         " '" + e.name + "' elements announced (at least " + std::to_string(least_bytes) +
                         " bytes each), but only " + std::to_string(left) + " bytes are left");
    }
    for (long long i = 0; i < e.count; ++i) {
      std::vector<std::string> values;
      size_t cursor = 0;
      if (ascii && !text.next_line(values))
        text.fail("truncated: " + std::to_string(i) + " of " + std::to_string(e.count) + " " + e.name + " elements");
      const long here = ascii ? text.line() : static_cast<long>(binary.offset());
      auto where = [&] { return ply_location(path, ascii, here); };
      auto next_value = [&](const std::string& type) -> double {
        if (!ascii) return binary.read(type, e.name, i);
        if (cursor >= values.size()) text.fail("too few values in " + e.name + " " + std::to_string(i));
        const std::string& token = values[cursor++];
        double value = 0.0;
        long long integer = 0;
        if (ply_type_is_integer(type)) {
          if (!parse_integer(token, std::numeric_limits<long long>::min(), std::numeric_limits<long long>::max(), integer))
            text.fail("value '" + token + "' of " + e.name + " " + std::to_string(i) + " is not an integer (type " + type + ")");
          return static_cast<double>(integer);
        }
        if (!parse_double(token, value)) text.fail("malformed value '" + token + "'");
        return value;
      };
      // Indices and counts arrive as doubles (binary floats too): integral and in range, or refused.
      auto as_integer = [&](double value, double min, double max, const char* what) -> long long {
        if (!(value >= min && value <= max) || value != std::floor(value)) {
          std::ostringstream msg;
          msg.precision(17);
          msg << where() << what << " " << value << " of " << e.name << " " << i << " is not an integer in [" << min
              << ", " << max << "]";
          throw ParseError(msg.str());
        }
        return static_cast<long long>(value);
      };
      std::array<double, 3> p{0.0, 0.0, 0.0};
      std::array<double, 2> t{0.0, 0.0};
      std::vector<long> face;
      for (size_t q = 0; q < e.properties.size(); ++q) {
        const PlyProperty& prop = e.properties[q];
        if (prop.is_list) {
          const double length = next_value(prop.count_type);
          long long count = 0;
          if (ascii) {
            count = as_integer(length, 0.0, static_cast<double>(values.size() - cursor), "list length");
          } else {  // checked against the bytes left before the list is allocated
            count = as_integer(length, 0.0, 4294967295.0, "list length");  // count types are integers of at most 32 bits
            const std::uint64_t left = binary.bytes_left(), size = ply_type_size(prop.value_type);
            if (static_cast<std::uint64_t>(count) > left / size)
              throw ParseError(path + ": byte " + std::to_string(binary.offset()) + ": truncated binary data in element '" +
                               e.name + "' " + std::to_string(i) + ": a list of " + std::to_string(count) + " values needs " +
                               std::to_string(count * size) + " bytes, " + std::to_string(left) + " are left");
          }
          const bool indices = is_face && (prop.name == "vertex_indices" || prop.name == "vertex_index");
          if (indices) face.resize(static_cast<size_t>(count));
          for (long long a = 0; a < count; ++a) {
            const double value = next_value(prop.value_type);
            if (indices)
              face[a] = static_cast<long>(as_integer(value, 0.0, static_cast<double>(vertex_count - 1), "vertex index"));
          }
        } else {
          const double value = next_value(prop.value_type);
          const int index = static_cast<int>(q);
          if (index == x) p[0] = value;
          if (index == y) p[1] = value;
          if (index == z) p[2] = value;
          if (index == u) t[0] = value;
          if (index == v) t[1] = value;
        }
      }
      if (is_vertex) {
        raw.positions.push_back(p);
        raw.position_lines.push_back(here);
        uv.push_back(t);
      } else if (is_face) {
        if (face.size() < 3)
          throw ParseError(where() + "face " + std::to_string(i) + " with fewer than 3 vertices");
        raw.elements.push_back(face);
        raw.element_lines.push_back(here);
      }
    }
  }
  if (has_uv) {
    for (size_t i = 0; i < uv.size(); ++i)
      if (!std::isfinite(uv[i][0]) || !std::isfinite(uv[i][1]))
        fail_at(path, raw, raw.position_lines[i], "vertex " + std::to_string(i) + " has a non-finite texture coordinate");
    raw.uv = uv;
  }
  return raw;
}

// --- Medit .mesh ----------------------------------------------------------------------------

RawMesh read_medit(const std::string& path) {
  std::ifstream in = open_or_throw(path);
  RawMesh raw;
  TextTokenizer text(in, path);
  std::string token;
  int dimension = 3;
  std::vector<std::vector<long>> triangles, tets;
  std::vector<long> triangle_lines, tet_lines;
  auto next = [&](const std::string& section, long long i, long long n) {
    std::string t;
    if (!text.next_token(t))
      text.fail("truncated: " + std::to_string(i) + " of " + std::to_string(n) + " " + section);
    return t;
  };
  auto skip_number = [&](const std::string& section, long long i, long long n) {  // references, skipped sections
    const std::string t = next(section, i, n);
    double ignored = 0.0;
    if (!parse_double(t, ignored)) text.fail("malformed number '" + t + "' in " + section);
  };
  auto count = [&](const std::string& section, long long max) {
    std::string t;
    if (!text.next_token(t)) text.fail("truncated: missing count of " + section);
    return text.integer(t, 0, max, "count of " + section);
  };
  static const std::map<std::string, int> skipped = {
      {"Edges", 3}, {"Corners", 1}, {"RequiredVertices", 1}, {"Ridges", 1}, {"RequiredEdges", 1},
      {"Quadrilaterals", 5}, {"Hexahedra", 9}, {"Normals", 3}, {"NormalAtVertices", 2}, {"Tangents", 3},
      {"TangentAtVertices", 2}, {"RequiredTriangles", 1}, {"RequiredQuadrilaterals", 1}};
  while (text.next_token(token)) {
    if (token == "MeshVersionFormatted") {
      count("MeshVersionFormatted", std::numeric_limits<long long>::max());
    } else if (token == "Dimension") {
      std::string t;
      if (!text.next_token(t)) text.fail("truncated: missing Dimension");
      dimension = static_cast<int>(text.integer(t, 2, 3, "Dimension"));
    } else if (token == "Vertices") {
      const long long n = count("Vertices", kMaxMeshCount);
      for (long long i = 0; i < n; ++i) {
        std::vector<std::string> coordinates;
        for (int a = 0; a < dimension; ++a) coordinates.push_back(next("Vertices", i, n));
        skip_number("Vertices", i, n);  // reference
        read_position(text, coordinates, 0, dimension, raw);
      }
    } else if (token == "Triangles" || token == "Tetrahedra") {
      const bool tet = token == "Tetrahedra";
      const long long n = count(token, kMaxMeshCount);
      for (long long i = 0; i < n; ++i) {
        std::vector<long> e(tet ? 4 : 3);
        for (auto& v : e) v = static_cast<long>(text.integer(next(token, i, n), kIndexMin, kIndexMax, "vertex index")) - 1;
        skip_number(token, i, n);  // reference
        (tet ? tets : triangles).push_back(e);
        (tet ? tet_lines : triangle_lines).push_back(text.line());
      }
    } else if (token == "End") {
      break;
    } else if (skipped.count(token)) {
      const long long n = count(token, std::numeric_limits<long long>::max());
      const int each = skipped.at(token);
      for (long long i = 0; i < n; ++i)  // not i < n * each: that product can overflow
        for (int a = 0; a < each; ++a) skip_number(token, i, n);
    } else {
      text.fail("unknown Medit keyword '" + token + "'");
    }
  }
  raw.dimension = dimension;
  if (!tets.empty()) {
    raw.elements = tets;
    raw.element_lines = tet_lines;
    raw.tetrahedral = true;
    if (!triangles.empty())
      raw.notes.push_back("ignored " + std::to_string(triangles.size()) + " boundary triangles of the tetrahedral mesh");
    raw.side_triangles = triangles;
  } else {
    raw.elements = triangles;
    raw.element_lines = triangle_lines;
  }
  return raw;
}

// --- TetGen .node / .ele --------------------------------------------------------------------

/// The .node and .ele files of the TetGen pair that `path` (either of them) names.
std::pair<std::string, std::string> tetgen_pair(const std::string& path) {
  const std::string stem = path.substr(0, path.find_last_of('.'));
  return {stem + ".node", stem + ".ele"};
}

RawMesh read_tetgen(const std::string& path) {
  const auto [node_path, ele_path] = tetgen_pair(path);
  RawMesh raw;
  raw.tetrahedral = true;
  long base = 0;
  {
    std::ifstream in = open_or_throw(node_path);
    TextTokenizer text(in, node_path);
    std::vector<std::string> tokens;
    if (!text.next_line(tokens) || tokens.size() < 2) text.fail("malformed header");
    const long long n = text.integer(tokens[0], 0, kMaxMeshCount, "node count");
    const int dim = static_cast<int>(text.integer(tokens[1], 2, 3, "dimension"));
    raw.dimension = dim;
    for (long long i = 0; i < n; ++i) {
      if (!text.next_line(tokens))
        text.fail("truncated: " + std::to_string(i) + " of " + std::to_string(n) + " nodes");
      // TetGen numbers from 0 or 1; ids stay within Index, so base + i cannot overflow.
      const long long id = text.integer(tokens[0], i == 0 ? 0 : base, i == 0 ? 1 : kMaxMeshCount, "node index");
      if (i == 0) base = static_cast<long>(id);
      if (id != base + i) text.fail("node indices must be consecutive");
      read_position(text, tokens, 1, dim, raw);
    }
  }
  std::ifstream in = open_or_throw(ele_path);
  TextTokenizer text(in, ele_path);
  std::vector<std::string> tokens;
  if (!text.next_line(tokens) || tokens.size() < 2) text.fail("malformed header");
  const long long n = text.integer(tokens[0], 0, kMaxMeshCount, "tetrahedron count");
  const long long per = text.integer(tokens[1], 0, std::numeric_limits<long long>::max(), "nodes per tetrahedron");
  if (per != 4 && per != 10) text.fail("only linear tetrahedra (4 or 10 nodes) are supported");
  for (long long i = 0; i < n; ++i) {
    if (!text.next_line(tokens) || static_cast<long long>(tokens.size()) < 1 + per)
      text.fail("truncated: " + std::to_string(i) + " of " + std::to_string(n) + " tetrahedra");
    std::vector<long> e(4);
    for (int a = 0; a < 4; ++a) e[a] = static_cast<long>(text.integer(tokens[1 + a], kIndexMin, kIndexMax, "vertex index")) - base;
    raw.elements.push_back(e);
    raw.element_lines.push_back(text.line());
  }
  return raw;
}

// --- shared checks --------------------------------------------------------------------------

bool fan_is_convex(const RawMesh& raw, const std::vector<long>& face) {
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();  // Newell's normal
  for (size_t a = 0; a < face.size(); ++a) {
    const auto& p = raw.positions[face[a]];
    const auto& q = raw.positions[face[(a + 1) % face.size()]];
    normal += Eigen::Vector3d((p[1] - q[1]) * (p[2] + q[2]), (p[2] - q[2]) * (p[0] + q[0]), (p[0] - q[0]) * (p[1] + q[1]));
  }
  for (size_t a = 0; a < face.size(); ++a) {
    const auto& p = raw.positions[face[a]];
    const auto& q = raw.positions[face[(a + 1) % face.size()]];
    const auto& r = raw.positions[face[(a + 2) % face.size()]];
    const Eigen::Vector3d e1(q[0] - p[0], q[1] - p[1], q[2] - p[2]), e2(r[0] - q[0], r[1] - q[1], r[2] - q[2]);
    if (e1.cross(e2).dot(normal) <= 0.0) return false;
  }
  return true;
}

ReadResult finish_mesh(const std::string& path, RawMesh raw, const ReadOptions& options) {
  const long nv = static_cast<long>(raw.positions.size());
  for (long i = 0; i < nv; ++i)
    for (int a = 0; a < 3; ++a)
      if (!std::isfinite(raw.positions[i][a]))
        fail_at(path, raw, raw.position_lines[i], "vertex " + std::to_string(i) + " has a non-finite coordinate (NaN or Inf)");
  if (raw.elements.empty()) fail(path, 0, "no faces or elements: the file has " + std::to_string(nv) + " vertices only");
  if (raw.tetrahedral && raw.dimension != 3) fail(path, 0, "tetrahedra need 3D vertices");
  const size_t k = raw.tetrahedral ? 4 : 3;
  std::vector<std::array<long, 4>> elements;
  std::vector<long> lines;
  std::vector<size_t> source;  // the raw element each element comes from
  long polygons = 0;
  for (size_t f = 0; f < raw.elements.size(); ++f) {
    const auto& e = raw.elements[f];
    const long line = raw.element_lines[f];
    for (long v : e)
      if (v < 0 || v >= nv) {
        std::ostringstream msg;
        msg << "element " << f << " has vertex index " << v << " out of range [0, " << nv << ")";
        fail_at(path, raw, line, msg.str());
      }
    for (size_t a = 0; a < e.size(); ++a)
      for (size_t b = a + 1; b < e.size(); ++b)
        if (e[a] == e[b]) fail_at(path, raw, line, "element " + std::to_string(f) + " repeats vertex " + std::to_string(e[a]));
    if (k == 4) {
      elements.push_back({e[0], e[1], e[2], e[3]});
      lines.push_back(line);
      source.push_back(f);
      continue;
    }
    if (e.size() > 3) {
      if (!options.triangulate_polygons)
        fail_at(path, raw, line, "face " + std::to_string(f) + " is a polygon with " + std::to_string(e.size()) +
                             " vertices; sqe needs triangles (enable polygon triangulation to fan-split convex polygons)");
      if (!fan_is_convex(raw, e))
        fail_at(path, raw, line, "face " + std::to_string(f) + " is a non-convex polygon with " + std::to_string(e.size()) +
                             " vertices; triangulate it before loading");
      ++polygons;
      for (size_t a = 1; a + 1 < e.size(); ++a) {
        elements.push_back({e[0], e[a], e[a + 1], -1});
        lines.push_back(line);
        source.push_back(f);
      }
    } else {
      elements.push_back({e[0], e[1], e[2], -1});
      lines.push_back(line);
      source.push_back(f);
    }
  }
  if (polygons > 0) raw.notes.push_back("fan-triangulated " + std::to_string(polygons) + " convex polygons");
  ReadResult result;
  result.notes = raw.notes;
  result.file_triangles.resize(static_cast<Index>(raw.side_triangles.size()), 3);
  for (size_t f = 0; f < raw.side_triangles.size(); ++f)
    for (Index a = 0; a < 3; ++a) result.file_triangles(static_cast<Index>(f), a) = static_cast<Index>(raw.side_triangles[f][a]);
  Mesh& mesh = result.mesh;
  mesh.vertices.resize(nv, raw.dimension);
  for (long i = 0; i < nv; ++i)
    for (int a = 0; a < raw.dimension; ++a) mesh.vertices(i, a) = raw.positions[i][a];
  mesh.elements.resize(static_cast<Index>(elements.size()), static_cast<Index>(k));
  for (size_t f = 0; f < elements.size(); ++f)
    for (size_t a = 0; a < k; ++a) mesh.elements(static_cast<Index>(f), static_cast<Index>(a)) = static_cast<Index>(elements[f][a]);
  if (!raw.uv.empty()) {
    mesh.uv.resize(nv, 2);
    for (long i = 0; i < nv; ++i) mesh.uv.row(i) << raw.uv[i][0], raw.uv[i][1];
  }
  for (const ElementField& field : raw.element_fields) {
    ElementField kept{field.name, Eigen::VectorXd(static_cast<Index>(source.size()))};
    for (size_t f = 0; f < source.size(); ++f) kept.values(static_cast<Index>(f)) = field.values(static_cast<Index>(source[f]));
    result.element_fields.push_back(std::move(kept));
  }
  result.point_fields = std::move(raw.point_fields);
  return result;
}

}  // namespace

ReadResult read_mesh(const std::string& path, const ReadOptions& options) {
  const std::string ext = lowercase_extension(path);
  RawMesh raw;
  // Counts are bounded before anything is allocated, so running out of memory means a file too
  // large for this machine; say which file rather than "std::bad_alloc".
  try {
    if (ext == "obj") raw = read_obj(path);
    else if (ext == "off") raw = read_off(path);
    else if (ext == "ply") raw = read_ply(path);
    else if (ext == "mesh") raw = read_medit(path);
    else if (ext == "node" || ext == "ele") raw = read_tetgen(path);
    else if (ext == "msh") raw = io_detail::read_gmsh(path);
    else if (ext == "vtk") raw = io_detail::read_legacy_vtk(path);
    else if (ext == "vtu") raw = io_detail::read_vtu(path);
    else if (ext == "stl") raw = io_detail::read_stl(path);
    else throw ParseError(path + ": unknown mesh format '." + ext + "' (known: .obj .off .ply .mesh .node/.ele .msh .stl .vtk .vtu)");
    return finish_mesh(path, std::move(raw), options);
  } catch (const std::bad_alloc&) {
    throw ParseError(path + ": out of memory while reading the mesh");
  } catch (const std::length_error&) {
    throw ParseError(path + ": out of memory while reading the mesh");
  }
}

std::vector<std::string> mesh_files_read(const std::string& path) {
  const std::string ext = lowercase_extension(path);
  if (ext != "node" && ext != "ele") return {path};
  const auto [node_path, ele_path] = tetgen_pair(path);
  return {node_path, ele_path};
}

}  // namespace sqe
