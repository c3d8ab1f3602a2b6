// Readers of OBJ, OFF, PLY, Medit and TetGen files. Each reader collects positions and elements
// with the line each element came from; finish_mesh() then checks what every format shares.
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>

#include "sqe/errors.h"
#include "sqe/io/mesh_io.h"

namespace sqe {
namespace {

std::string lowercase_extension(const std::string& path) {
  const auto dot = path.find_last_of('.');
  if (dot == std::string::npos) return "";
  std::string ext = path.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

std::ifstream open_or_throw(const std::string& path, std::ios::openmode mode = std::ios::in) {
  std::ifstream in(path, mode);
  if (!in) throw ParseError(path + ": cannot open: " + std::strerror(errno));
  return in;
}

/// Raw content of a file before the shared checks.
struct RawMesh {
  std::vector<std::array<double, 3>> positions;
  std::vector<long> position_lines;
  int dimension = 3;
  bool tetrahedral = false;
  std::vector<std::vector<long>> elements;  // 0-based indices, any count
  std::vector<long> element_lines;
  std::vector<std::array<double, 2>> uv;  // per vertex, when known
  std::vector<std::string> notes;
};

[[noreturn]] void fail(const std::string& path, long line, const std::string& what) {
  std::ostringstream msg;
  msg << path;
  if (line > 0) msg << ":" << line;
  msg << ": " << what;
  throw ParseError(msg.str());
}

bool parse_double(const std::string& token, double& value) {
  const char* begin = token.c_str();
  char* end = nullptr;
  value = std::strtod(begin, &end);
  return end != begin && *end == '\0';
}

bool parse_long(const std::string& token, long& value) {
  const char* begin = token.c_str();
  char* end = nullptr;
  errno = 0;
  value = std::strtol(begin, &end, 10);
  return end != begin && *end == '\0' && errno == 0;
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> tokens;
  std::istringstream in(line);
  std::string token;
  while (in >> token) tokens.push_back(token);
  return tokens;
}

/// Yields the non-empty lines of a text file with their numbers, without '#' comments.
class LineReader {
 public:
  LineReader(std::istream& in, bool strip_comments = true) : in_(in), strip_(strip_comments) {}
  bool next(std::vector<std::string>& tokens) {
    std::string line;
    while (std::getline(in_, line)) {
      ++number_;
      if (strip_) {
        const auto hash = line.find('#');
        if (hash != std::string::npos) line.resize(hash);
      }
      tokens = split(line);
      if (!tokens.empty()) return true;
    }
    return false;
  }
  long line() const { return number_; }

 private:
  std::istream& in_;
  bool strip_;
  long number_ = 0;
};

void read_position(const std::string& path, long line, const std::vector<std::string>& tokens,
                   size_t first, int count, RawMesh& raw) {
  if (tokens.size() < first + static_cast<size_t>(count))
    fail(path, line, "vertex line has fewer than " + std::to_string(count) + " coordinates");
  std::array<double, 3> p{0.0, 0.0, 0.0};
  for (int a = 0; a < count; ++a)
    if (!parse_double(tokens[first + a], p[a])) fail(path, line, "malformed coordinate '" + tokens[first + a] + "'");
  raw.positions.push_back(p);
  raw.position_lines.push_back(line);
}

// --- OBJ ------------------------------------------------------------------------------------

long resolve_obj_index(const std::string& path, long line, const std::string& token, long count,
                       const char* what) {
  long index = 0;
  if (!parse_long(token, index)) fail(path, line, std::string("malformed ") + what + " index '" + token + "'");
  if (index == 0) fail(path, line, std::string(what) + " index 0 (OBJ indices start at 1)");
  const long resolved = index > 0 ? index - 1 : count + index;
  if (resolved < 0 || resolved >= count) {
    std::ostringstream msg;
    const std::string plural = std::string(what) == "vertex" ? "vertices" : std::string(what) + "s";
    msg << what << " index " << index << " out of range: the file defines " << count << " " << plural
        << " before this line";
    fail(path, line, msg.str());
  }
  return resolved;
}

RawMesh read_obj(const std::string& path) {
  std::ifstream in = open_or_throw(path);
  RawMesh raw;
  LineReader reader(in);
  std::vector<std::string> tokens;
  std::vector<std::array<double, 2>> texcoords;
  std::vector<std::vector<long>> corner_texcoords;  // per element, -1 when absent
  long normal_count = 0;
  while (reader.next(tokens)) {
    const std::string& key = tokens[0];
    if (key == "v") {
      read_position(path, reader.line(), tokens, 1, 3, raw);
    } else if (key == "vt") {
      std::array<double, 2> t{0.0, 0.0};
      if (tokens.size() < 3 || !parse_double(tokens[1], t[0]) || !parse_double(tokens[2], t[1]))
        fail(path, reader.line(), "malformed texture coordinate line");
      texcoords.push_back(t);
    } else if (key == "vn") {
      ++normal_count;
    } else if (key == "f") {
      if (tokens.size() < 4) fail(path, reader.line(), "face with fewer than 3 vertices");
      std::vector<long> face, face_uv;
      for (size_t a = 1; a < tokens.size(); ++a) {
        const std::string& corner = tokens[a];
        const auto slash = corner.find('/');
        face.push_back(resolve_obj_index(path, reader.line(), corner.substr(0, slash),
                                         static_cast<long>(raw.positions.size()), "vertex"));
        long uv_index = -1;
        if (slash != std::string::npos) {
          const auto slash2 = corner.find('/', slash + 1);
          const std::string vt = corner.substr(slash + 1, slash2 == std::string::npos ? std::string::npos : slash2 - slash - 1);
          if (!vt.empty())
            uv_index = resolve_obj_index(path, reader.line(), vt, static_cast<long>(texcoords.size()), "texture coordinate");
          if (slash2 != std::string::npos && slash2 + 1 < corner.size())
            resolve_obj_index(path, reader.line(), corner.substr(slash2 + 1), normal_count, "normal");
        }
        face_uv.push_back(uv_index);
      }
      raw.elements.push_back(face);
      raw.element_lines.push_back(reader.line());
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
  LineReader reader(in);
  std::vector<std::string> tokens;
  if (!reader.next(tokens)) fail(path, 0, "empty file");
  std::string header = tokens[0];
  bool has_normal = false, has_texture = false;  // colours (C) follow the coordinates: ignored
  {
    std::string h = header;
    const auto pos = h.find("OFF");
    if (pos == std::string::npos) fail(path, reader.line(), "missing OFF header, found '" + header + "'");
    const std::string prefix = h.substr(0, pos);
    has_texture = prefix.find("ST") != std::string::npos;
    has_normal = prefix.find('N') != std::string::npos;
    if (prefix.find('4') != std::string::npos || prefix.find('n') != std::string::npos)
      fail(path, reader.line(), "unsupported OFF variant '" + header + "'");
  }
  tokens.erase(tokens.begin());
  if (tokens.empty() && !reader.next(tokens)) fail(path, reader.line(), "truncated: missing element counts");
  long nv = 0, nf = 0;
  if (tokens.size() < 2 || !parse_long(tokens[0], nv) || !parse_long(tokens[1], nf) || nv < 0 || nf < 0)
    fail(path, reader.line(), "malformed element counts");
  const int extra = (has_normal ? 3 : 0) + (has_texture ? 2 : 0);
  for (long i = 0; i < nv; ++i) {
    if (!reader.next(tokens))
      fail(path, reader.line(), "truncated: " + std::to_string(i) + " of " + std::to_string(nv) + " vertices");
    if (tokens.size() < 3)
      fail(path, reader.line(), "truncated: vertex line " + std::to_string(i + 1) + " of " + std::to_string(nv) + " has " +
                                    std::to_string(tokens.size()) + " of 3 coordinates");
    if (static_cast<int>(tokens.size()) < 3 + extra && (has_normal || has_texture))
      fail(path, reader.line(), "vertex " + std::to_string(i) + " lacks the normal / texture values its header announces");
    read_position(path, reader.line(), tokens, 0, 3, raw);
  }
  for (long f = 0; f < nf; ++f) {
    if (!reader.next(tokens))
      fail(path, reader.line(), "truncated: " + std::to_string(f) + " of " + std::to_string(nf) + " faces");
    long k = 0;
    if (!parse_long(tokens[0], k) || k < 1) fail(path, reader.line(), "bad face line: malformed vertex count");
    if (static_cast<long>(tokens.size()) < k + 1) {
      std::string line_text;
      for (const auto& t : tokens) line_text += (line_text.empty() ? "" : " ") + t;
      fail(path, reader.line(), "bad face line '" + line_text + "': " + std::to_string(k) +
                                    " indices announced, " + std::to_string(tokens.size() - 1) + " given");
    }
    if (k < 3) fail(path, reader.line(), "face with fewer than 3 vertices");
    std::vector<long> face(k);
    for (long a = 0; a < k; ++a)
      if (!parse_long(tokens[a + 1], face[a])) fail(path, reader.line(), "malformed index '" + tokens[a + 1] + "'");
    raw.elements.push_back(face);
    raw.element_lines.push_back(reader.line());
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
  long count = 0;
  std::vector<PlyProperty> properties;
};

int ply_type_size(const std::string& type) {
  if (type == "char" || type == "uchar" || type == "int8" || type == "uint8") return 1;
  if (type == "short" || type == "ushort" || type == "int16" || type == "uint16") return 2;
  if (type == "int" || type == "uint" || type == "float" || type == "int32" || type == "uint32" || type == "float32") return 4;
  if (type == "double" || type == "float64") return 8;
  return 0;
}

class PlyBinaryReader {
 public:
  PlyBinaryReader(std::istream& in, bool big_endian, const std::string& path) : in_(in), big_(big_endian), path_(path) {}
  double read(const std::string& type, const std::string& element, long index) {
    unsigned char bytes[8];
    const int size = ply_type_size(type);
    if (!in_.read(reinterpret_cast<char*>(bytes), size))
      fail(path_, 0, "truncated binary data in element '" + element + "' " + std::to_string(index));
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
  const std::string& path_;
};

RawMesh read_ply(const std::string& path) {
  std::ifstream in = open_or_throw(path, std::ios::in | std::ios::binary);
  RawMesh raw;
  std::string line;
  long line_number = 0;
  auto header_line = [&]() {
    if (!std::getline(in, line)) fail(path, line_number, "truncated header (no end_header)");
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    return split(line);
  };
  auto tokens = header_line();
  if (tokens.empty() || tokens[0] != "ply") fail(path, 1, "missing 'ply' magic");
  std::string format;
  std::vector<PlyElement> elements;
  for (;;) {
    tokens = header_line();
    if (tokens.empty() || tokens[0] == "comment" || tokens[0] == "obj_info") continue;
    if (tokens[0] == "end_header") break;
    if (tokens[0] == "format") {
      if (tokens.size() < 2) fail(path, line_number, "malformed format line");
      format = tokens[1];
    } else if (tokens[0] == "element") {
      PlyElement e;
      if (tokens.size() < 3 || !parse_long(tokens[2], e.count) || e.count < 0) fail(path, line_number, "malformed element line");
      e.name = tokens[1];
      elements.push_back(e);
    } else if (tokens[0] == "property") {
      if (elements.empty()) fail(path, line_number, "property before any element");
      PlyProperty p;
      if (tokens.size() >= 5 && tokens[1] == "list") {
        p.is_list = true;
        p.count_type = tokens[2];
        p.value_type = tokens[3];
        p.name = tokens[4];
        if (!ply_type_size(p.count_type) || !ply_type_size(p.value_type)) fail(path, line_number, "unknown property type");
      } else if (tokens.size() >= 3) {
        p.value_type = tokens[1];
        p.name = tokens[2];
        if (!ply_type_size(p.value_type)) fail(path, line_number, "unknown property type '" + tokens[1] + "'");
      } else {
        fail(path, line_number, "malformed property line");
      }
      elements.back().properties.push_back(p);
    } else {
      fail(path, line_number, "unknown header line '" + tokens[0] + "'");
    }
  }
  const bool ascii = format == "ascii";
  if (!ascii && format != "binary_little_endian" && format != "binary_big_endian")
    fail(path, line_number, "unknown PLY format '" + format + "'");
  PlyBinaryReader binary(in, format == "binary_big_endian", path);
  LineReader text(in, false);
  for (const PlyElement& e : elements) {
    const bool is_vertex = e.name == "vertex";
    const bool is_face = e.name == "face";
    for (long i = 0; i < e.count; ++i) {
      std::vector<std::string> values;
      size_t cursor = 0;
      if (ascii && !text.next(values))
        fail(path, 0, "truncated: " + std::to_string(i) + " of " + std::to_string(e.count) + " " + e.name + " elements");
      const long here = ascii ? line_number + text.line() : 0;
      auto next_value = [&](const std::string& type) -> double {
        if (!ascii) return binary.read(type, e.name, i);
        double v = 0.0;
        if (cursor >= values.size()) fail(path, here, "too few values in " + e.name + " " + std::to_string(i));
        if (!parse_double(values[cursor], v)) fail(path, here, "malformed value '" + values[cursor] + "'");
        ++cursor;
        return v;
      };
      std::array<double, 3> p{0.0, 0.0, 0.0};
      std::vector<long> face;
      for (const PlyProperty& prop : e.properties) {
        if (prop.is_list) {
          const double count = next_value(prop.count_type);
          if (count < 0 || count > 1e6) fail(path, here, "bad list length in " + e.name + " " + std::to_string(i));
          std::vector<long> list(static_cast<size_t>(count));
          for (auto& entry : list) entry = static_cast<long>(next_value(prop.value_type));
          if (is_face && (prop.name == "vertex_indices" || prop.name == "vertex_index")) face = list;
        } else {
          const double v = next_value(prop.value_type);
          if (is_vertex && prop.name == "x") p[0] = v;
          if (is_vertex && prop.name == "y") p[1] = v;
          if (is_vertex && prop.name == "z") p[2] = v;
        }
      }
      if (is_vertex) {
        raw.positions.push_back(p);
        raw.position_lines.push_back(here);
      } else if (is_face) {
        if (face.size() < 3) fail(path, here, "face " + std::to_string(i) + " with fewer than 3 vertices");
        raw.elements.push_back(face);
        raw.element_lines.push_back(here);
      }
    }
  }
  return raw;
}

// --- Medit .mesh ----------------------------------------------------------------------------

/// Token stream over a whole text file that remembers the line of the last token.
class TokenReader {
 public:
  explicit TokenReader(std::istream& in) : lines_(in) {}
  bool next(std::string& token) {
    while (cursor_ >= tokens_.size()) {
      if (!lines_.next(tokens_)) return false;
      cursor_ = 0;
    }
    token = tokens_[cursor_++];
    return true;
  }
  long line() const { return lines_.line(); }

 private:
  LineReader lines_;
  std::vector<std::string> tokens_;
  size_t cursor_ = 0;
};

RawMesh read_medit(const std::string& path) {
  std::ifstream in = open_or_throw(path);
  RawMesh raw;
  TokenReader reader(in);
  std::string token;
  int dimension = 3;
  std::vector<std::vector<long>> triangles, tets;
  std::vector<long> triangle_lines, tet_lines;
  auto number = [&](const std::string& section, long i, long n) {
    std::string t;
    double v = 0.0;
    if (!reader.next(t))
      fail(path, reader.line(), "truncated: " + std::to_string(i) + " of " + std::to_string(n) + " " + section);
    if (!parse_double(t, v)) fail(path, reader.line(), "malformed number '" + t + "' in " + section);
    return v;
  };
  auto count = [&](const std::string& section) {
    std::string t;
    long n = 0;
    if (!reader.next(t) || !parse_long(t, n) || n < 0) fail(path, reader.line(), "malformed count of " + section);
    return n;
  };
  static const std::map<std::string, int> skipped = {
      {"Edges", 3}, {"Corners", 1}, {"RequiredVertices", 1}, {"Ridges", 1}, {"RequiredEdges", 1},
      {"Quadrilaterals", 5}, {"Hexahedra", 9}, {"Normals", 3}, {"NormalAtVertices", 2}, {"Tangents", 3},
      {"TangentAtVertices", 2}, {"RequiredTriangles", 1}, {"RequiredQuadrilaterals", 1}};
  while (reader.next(token)) {
    if (token == "MeshVersionFormatted") {
      count("MeshVersionFormatted");
    } else if (token == "Dimension") {
      dimension = static_cast<int>(count("Dimension"));
      if (dimension != 2 && dimension != 3) fail(path, reader.line(), "Dimension must be 2 or 3");
    } else if (token == "Vertices") {
      const long n = count("Vertices");
      for (long i = 0; i < n; ++i) {
        std::array<double, 3> p{0.0, 0.0, 0.0};
        for (int a = 0; a < dimension; ++a) p[a] = number("Vertices", i, n);
        number("Vertices", i, n);  // reference
        raw.positions.push_back(p);
        raw.position_lines.push_back(reader.line());
      }
    } else if (token == "Triangles" || token == "Tetrahedra") {
      const bool tet = token == "Tetrahedra";
      const long n = count(token);
      for (long i = 0; i < n; ++i) {
        std::vector<long> e(tet ? 4 : 3);
        for (auto& v : e) {
          const double x = number(token, i, n);
          v = static_cast<long>(x) - 1;
          if (x != std::floor(x)) fail(path, reader.line(), "non-integer index in " + token);
        }
        number(token, i, n);  // reference
        (tet ? tets : triangles).push_back(e);
        (tet ? tet_lines : triangle_lines).push_back(reader.line());
      }
    } else if (token == "End") {
      break;
    } else if (skipped.count(token)) {
      const long n = count(token);
      for (long i = 0; i < n * skipped.at(token); ++i) number(token, i / skipped.at(token), n);
    } else {
      fail(path, reader.line(), "unknown Medit keyword '" + token + "'");
    }
  }
  raw.dimension = dimension;
  if (!tets.empty()) {
    raw.elements = tets;
    raw.element_lines = tet_lines;
    raw.tetrahedral = true;
    if (!triangles.empty())
      raw.notes.push_back("ignored " + std::to_string(triangles.size()) + " boundary triangles of the tetrahedral mesh");
  } else {
    raw.elements = triangles;
    raw.element_lines = triangle_lines;
  }
  return raw;
}

// --- TetGen .node / .ele --------------------------------------------------------------------

RawMesh read_tetgen(const std::string& path) {
  const std::string stem = path.substr(0, path.find_last_of('.'));
  const std::string node_path = stem + ".node", ele_path = stem + ".ele";
  RawMesh raw;
  raw.tetrahedral = true;
  long base = 0;
  {
    std::ifstream in = open_or_throw(node_path);
    LineReader reader(in);
    std::vector<std::string> tokens;
    long n = 0, dim = 0;
    if (!reader.next(tokens) || tokens.size() < 2 || !parse_long(tokens[0], n) || !parse_long(tokens[1], dim) || n < 0)
      fail(node_path, reader.line(), "malformed header");
    if (dim != 3 && dim != 2) fail(node_path, reader.line(), "dimension must be 2 or 3");
    raw.dimension = static_cast<int>(dim);
    for (long i = 0; i < n; ++i) {
      if (!reader.next(tokens))
        fail(node_path, reader.line(), "truncated: " + std::to_string(i) + " of " + std::to_string(n) + " nodes");
      long id = 0;
      if (!parse_long(tokens[0], id)) fail(node_path, reader.line(), "malformed node index");
      if (i == 0) base = id;
      if (id != base + i) fail(node_path, reader.line(), "node indices must be consecutive");
      read_position(node_path, reader.line(), tokens, 1, static_cast<int>(dim), raw);
    }
  }
  std::ifstream in = open_or_throw(ele_path);
  LineReader reader(in);
  std::vector<std::string> tokens;
  long n = 0, per = 0;
  if (!reader.next(tokens) || tokens.size() < 2 || !parse_long(tokens[0], n) || !parse_long(tokens[1], per) || n < 0)
    fail(ele_path, reader.line(), "malformed header");
  if (per != 4 && per != 10) fail(ele_path, reader.line(), "only linear tetrahedra (4 or 10 nodes) are supported");
  for (long i = 0; i < n; ++i) {
    if (!reader.next(tokens) || static_cast<long>(tokens.size()) < 1 + per)
      fail(ele_path, reader.line(), "truncated: " + std::to_string(i) + " of " + std::to_string(n) + " tetrahedra");
    std::vector<long> e(4);
    for (int a = 0; a < 4; ++a) {
      if (!parse_long(tokens[1 + a], e[a])) fail(ele_path, reader.line(), "malformed index '" + tokens[1 + a] + "'");
      e[a] -= base;
    }
    raw.elements.push_back(e);
    raw.element_lines.push_back(reader.line());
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
        fail(path, raw.position_lines[i], "vertex " + std::to_string(i) + " has a non-finite coordinate (NaN or Inf)");
  if (raw.elements.empty()) fail(path, 0, "no faces or elements: the file has " + std::to_string(nv) + " vertices only");
  if (raw.tetrahedral && raw.dimension != 3) fail(path, 0, "tetrahedra need 3D vertices");
  const size_t k = raw.tetrahedral ? 4 : 3;
  std::vector<std::array<long, 4>> elements;
  std::vector<long> lines;
  long polygons = 0;
  for (size_t f = 0; f < raw.elements.size(); ++f) {
    const auto& e = raw.elements[f];
    const long line = raw.element_lines[f];
    for (long v : e)
      if (v < 0 || v >= nv) {
        std::ostringstream msg;
        msg << "element " << f << " has vertex index " << v << " out of range [0, " << nv << ")";
        fail(path, line, msg.str());
      }
    for (size_t a = 0; a < e.size(); ++a)
      for (size_t b = a + 1; b < e.size(); ++b)
        if (e[a] == e[b]) fail(path, line, "element " + std::to_string(f) + " repeats vertex " + std::to_string(e[a]));
    if (k == 4) {
      elements.push_back({e[0], e[1], e[2], e[3]});
      lines.push_back(line);
      continue;
    }
    if (e.size() > 3) {
      if (!options.triangulate_polygons)
        fail(path, line, "face " + std::to_string(f) + " is a polygon with " + std::to_string(e.size()) +
                             " vertices; sqe needs triangles (enable polygon triangulation to fan-split convex polygons)");
      if (!fan_is_convex(raw, e))
        fail(path, line, "face " + std::to_string(f) + " is a non-convex polygon with " + std::to_string(e.size()) +
                             " vertices; triangulate it before loading");
      ++polygons;
      for (size_t a = 1; a + 1 < e.size(); ++a) {
        elements.push_back({e[0], e[a], e[a + 1], -1});
        lines.push_back(line);
      }
    } else {
      elements.push_back({e[0], e[1], e[2], -1});
      lines.push_back(line);
    }
  }
  if (polygons > 0) raw.notes.push_back("fan-triangulated " + std::to_string(polygons) + " convex polygons");
  ReadResult result;
  result.notes = raw.notes;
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
  return result;
}

}  // namespace

ReadResult read_mesh(const std::string& path, const ReadOptions& options) {
  const std::string ext = lowercase_extension(path);
  RawMesh raw;
  if (ext == "obj") raw = read_obj(path);
  else if (ext == "off") raw = read_off(path);
  else if (ext == "ply") raw = read_ply(path);
  else if (ext == "mesh") raw = read_medit(path);
  else if (ext == "node" || ext == "ele") raw = read_tetgen(path);
  else throw ParseError(path + ": unknown mesh format '." + ext + "' (known: .obj .off .ply .mesh .node/.ele)");
  return finish_mesh(path, std::move(raw), options);
}

}  // namespace sqe
