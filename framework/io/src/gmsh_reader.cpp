// Gmsh .msh reader, ASCII formats 2.2 and 4.1 (gmsh reference manual, "MSH file format").
// Linear tetrahedra (type 4) make the mesh; without them, linear triangles (type 2) do. Every
// other element (lines, points, quadrangles, second-order elements, ...) is counted and named in a
// note. Node tags are arbitrary positive integers and are mapped to 0-based indices in file order.
#include <limits>
#include <map>
#include <string>
#include <unordered_map>
#include <vector>

#include "raw_mesh.h"
#include "sqe/errors.h"
#include "sqe/io/mesh_io.h"

namespace sqe::io_detail {
namespace {

constexpr long long kTagMax = std::numeric_limits<long long>::max();
constexpr int kTriangle = 2, kTetrahedron = 4;

}  // namespace

std::string gmsh_element_type_name(long long type, long long count) {
  static const std::map<long long, std::pair<const char*, const char*>> names = {
      {1, {"line", "lines"}},
      {2, {"triangle", "triangles"}},
      {3, {"quadrangle", "quadrangles"}},
      {4, {"tetrahedron", "tetrahedra"}},
      {5, {"hexahedron", "hexahedra"}},
      {6, {"prism", "prisms"}},
      {7, {"pyramid", "pyramids"}},
      {8, {"second-order line", "second-order lines"}},
      {9, {"second-order triangle", "second-order triangles"}},
      {10, {"second-order quadrangle", "second-order quadrangles"}},
      {11, {"second-order tetrahedron", "second-order tetrahedra"}},
      {12, {"second-order hexahedron", "second-order hexahedra"}},
      {13, {"second-order prism", "second-order prisms"}},
      {14, {"second-order pyramid", "second-order pyramids"}},
      {15, {"point", "points"}},
  };
  const auto it = names.find(type);
  if (it == names.end()) return (count == 1 ? "element of type " : "elements of type ") + std::to_string(type);
  return count == 1 ? it->second.first : it->second.second;
}

namespace {

std::string element_type_name(long long type, long long count) { return gmsh_element_type_name(type, count); }

class GmshReader {
 public:
  explicit GmshReader(const std::string& path) : path_(path), in_(open_or_throw(path)), text_(in_, path, false) {}

  RawMesh read() {
    read_format();
    while (text_.next_line(tokens_)) {
      const std::string section = tokens_[0];
      if (section.empty() || section[0] != '$')
        text_.fail("expected a section ($Nodes, $Elements, ...), found '" + section + "'");
      if (section == "$Nodes") {
        if (nodes_line_ > 0) text_.fail("second $Nodes section (the first is at line " + std::to_string(nodes_line_) + ")");
        nodes_line_ = text_.line();
        version_ == 2 ? read_nodes_2() : read_nodes_4();
        expect("$EndNodes");
      } else if (section == "$Elements") {
        if (elements_line_ > 0)
          text_.fail("second $Elements section (the first is at line " + std::to_string(elements_line_) + ")");
        if (nodes_line_ == 0) text_.fail("$Elements before $Nodes");
        elements_line_ = text_.line();
        version_ == 2 ? read_elements_2() : read_elements_4();
        expect("$EndElements");
      } else {
        skip_section(section);  // $PhysicalNames, $Entities, $NodeData, $Comments, ...: nothing sqe uses
      }
    }
    return finish();
  }

 private:
  /// $MeshFormat: "VERSION FILE-TYPE DATA-SIZE"; ASCII (file type 0) 2.x or 4.1 only.
  void read_format() {
    if (!text_.next_line(tokens_)) throw ParseError(path_ + ": empty file");
    if (tokens_[0] != "$MeshFormat")
      text_.fail("not a Gmsh file: it starts with '" + tokens_[0] + "', not $MeshFormat (MSH format 1, $NOD, is not read)");
    if (!text_.next_line(tokens_) || tokens_.size() != 3)
      text_.fail("malformed $MeshFormat: 'VERSION FILE-TYPE DATA-SIZE' expected");
    const std::string& version = tokens_[0];
    if (version == "2" || version == "2.0" || version == "2.1" || version == "2.2") {
      version_ = 2;
    } else if (version == "4.1") {
      version_ = 4;
    } else {
      text_.fail("MSH version '" + version + "' is not read (sqe reads ASCII 2.2 and 4.1; save as one of them)");
    }
    if (text_.integer(tokens_[1], 0, 1, "file type") == 1)
      text_.fail("binary .msh " + version + " is not read: save it as binary 4.1 or as ASCII (gmsh: Mesh.Binary = 0)");
    text_.integer(tokens_[2], 1, 16, "data size");
    expect("$EndMeshFormat");
  }

  /// The next line must be `marker` alone.
  void expect(const std::string& marker) {
    if (!text_.next_line(tokens_)) text_.fail("truncated: " + marker + " is missing");
    if (tokens_[0] != marker || tokens_.size() != 1) text_.fail("expected " + marker + ", found '" + tokens_[0] + "'");
  }

  void skip_section(const std::string& section) {
    const long start = text_.line();
    const std::string end = "$End" + section.substr(1);
    while (text_.next_line(tokens_))
      if (tokens_[0] == end) return;
    text_.fail("truncated: no " + end + " for the " + section + " at line " + std::to_string(start));
  }

  /// The next line, which must exist; `what` says what was being read ("3 of 8 nodes").
  void next_line(const std::string& what) {
    if (!text_.next_line(tokens_)) text_.fail("truncated: " + what);
  }

  static std::string of(long long i, long long n, const std::string& things) {
    return std::to_string(i) + " of " + std::to_string(n) + " " + things;
  }

  /// A node from a tag and the coordinate tokens tokens_[first, first + 3).
  void add_node(const std::string& tag_token, size_t first) {
    const long long tag = text_.integer(tag_token, 1, kTagMax, "node tag");
    const auto [it, inserted] = node_index_.emplace(tag, static_cast<long>(raw_.positions.size()));
    if (!inserted)
      text_.fail("node tag " + tag_token + " is defined twice (first at line " +
                 std::to_string(raw_.position_lines[static_cast<size_t>(it->second)]) + ")");
    read_position(text_, tokens_, first, 3, raw_);
  }

  // MSH 2.2: "N", then N lines "TAG X Y Z".
  void read_nodes_2() {
    next_line("missing node count");
    const long long n = text_.integer(tokens_[0], 0, kMaxMeshCount, "node count");
    for (long long i = 0; i < n; ++i) {
      next_line(of(i, n, "nodes"));
      if (tokens_.size() != 4)
        text_.fail("node line has " + std::to_string(tokens_.size()) + " values; 'TAG X Y Z' expected");
      add_node(tokens_[0], 1);
    }
  }

  // MSH 4.1: "BLOCKS N MIN-TAG MAX-TAG", then per block "DIM ENTITY PARAMETRIC COUNT", COUNT lines
  // "TAG", COUNT lines "X Y Z" (followed by DIM parametric coordinates when PARAMETRIC is 1).
  void read_nodes_4() {
    next_line("missing $Nodes header");
    if (tokens_.size() != 4) text_.fail("malformed $Nodes header: 'BLOCKS NODES MIN-TAG MAX-TAG' expected");
    const long long blocks = text_.integer(tokens_[0], 0, kMaxMeshCount, "node block count");
    const long long n = text_.integer(tokens_[1], 0, kMaxMeshCount, "node count");
    text_.integer(tokens_[2], 0, kTagMax, "smallest node tag");
    text_.integer(tokens_[3], 0, kTagMax, "largest node tag");
    long long read = 0;
    std::vector<std::string> tags;
    for (long long b = 0; b < blocks; ++b) {
      next_line(of(b, blocks, "node blocks"));
      if (tokens_.size() != 4) text_.fail("malformed node block header: 'DIM ENTITY PARAMETRIC COUNT' expected");
      const long long dim = text_.integer(tokens_[0], 0, 3, "entity dimension");
      text_.integer(tokens_[1], std::numeric_limits<long long>::min(), kTagMax, "entity tag");
      const long long parametric = text_.integer(tokens_[2], 0, 1, "parametric flag");
      const long long count = text_.integer(tokens_[3], 0, n - read, "node count of the block (at most the nodes left)");
      tags.clear();
      for (long long i = 0; i < count; ++i) {
        next_line(of(i, count, "node tags of block " + std::to_string(b)));
        if (tokens_.size() != 1) text_.fail("node tag line has " + std::to_string(tokens_.size()) + " values; one tag expected");
        tags.push_back(tokens_[0]);
      }
      const size_t values = 3 + static_cast<size_t>(parametric ? dim : 0);
      for (long long i = 0; i < count; ++i) {
        next_line(of(i, count, "node coordinates of block " + std::to_string(b)));
        if (tokens_.size() != values)
          text_.fail("node coordinate line has " + std::to_string(tokens_.size()) + " values; " + std::to_string(values) +
                     " expected");
        add_node(tags[static_cast<size_t>(i)], 0);
      }
      read += count;
    }
    if (read != n)
      text_.fail("the $Nodes header announces " + std::to_string(n) + " nodes, its blocks hold " + std::to_string(read));
  }

  /// A linear triangle or tet from the node tags tokens_[first, first + k); anything else counted.
  void add_element(long long type, size_t first, const std::string& tag_token) {
    if (type != kTriangle && type != kTetrahedron) {
      ++ignored_[type];
      return;
    }
    const size_t k = type == kTetrahedron ? 4 : 3;
    text_.integer(tag_token, 1, kTagMax, "element tag");
    if (tokens_.size() - first != k)
      text_.fail("element " + tag_token + " (" + element_type_name(type, 1) + ") has " +
                 std::to_string(tokens_.size() - first) + " node tags; " + std::to_string(k) + " expected");
    std::vector<long> element(k);
    for (size_t a = 0; a < k; ++a) {
      const long long tag = text_.integer(tokens_[first + a], 1, kTagMax, "node tag");
      const auto it = node_index_.find(tag);
      if (it == node_index_.end())
        text_.fail("element " + tag_token + " refers to node tag " + tokens_[first + a] + ", which $Nodes does not define");
      element[a] = it->second;
    }
    auto& kept = type == kTetrahedron ? tets_ : triangles_;
    kept.elements.push_back(std::move(element));
    kept.lines.push_back(text_.line());
  }

  // MSH 2.2: "N", then N lines "TAG TYPE NUMBER-OF-TAGS TAG... NODE...".
  void read_elements_2() {
    next_line("missing element count");
    const long long n = text_.integer(tokens_[0], 0, kMaxMeshCount, "element count");
    for (long long i = 0; i < n; ++i) {
      next_line(of(i, n, "elements"));
      if (tokens_.size() < 3) text_.fail("malformed element line: 'TAG TYPE NUMBER-OF-TAGS TAGS... NODES...' expected");
      const long long type = text_.integer(tokens_[1], 1, kTagMax, "element type");
      const long long tags = text_.integer(tokens_[2], 0, static_cast<long long>(tokens_.size()) - 3,
                                           "number of tags (at most the values left on the line)");
      add_element(type, 3 + static_cast<size_t>(tags), tokens_[0]);
    }
  }

  // MSH 4.1: "BLOCKS N MIN-TAG MAX-TAG", then per block "DIM ENTITY TYPE COUNT" and COUNT lines
  // "TAG NODE...".
  void read_elements_4() {
    next_line("missing $Elements header");
    if (tokens_.size() != 4) text_.fail("malformed $Elements header: 'BLOCKS ELEMENTS MIN-TAG MAX-TAG' expected");
    const long long blocks = text_.integer(tokens_[0], 0, kMaxMeshCount, "element block count");
    const long long n = text_.integer(tokens_[1], 0, kMaxMeshCount, "element count");
    text_.integer(tokens_[2], 0, kTagMax, "smallest element tag");
    text_.integer(tokens_[3], 0, kTagMax, "largest element tag");
    long long read = 0;
    for (long long b = 0; b < blocks; ++b) {
      next_line(of(b, blocks, "element blocks"));
      if (tokens_.size() != 4) text_.fail("malformed element block header: 'DIM ENTITY TYPE COUNT' expected");
      text_.integer(tokens_[0], 0, 3, "entity dimension");
      text_.integer(tokens_[1], std::numeric_limits<long long>::min(), kTagMax, "entity tag");
      const long long type = text_.integer(tokens_[2], 1, kTagMax, "element type");
      const long long count = text_.integer(tokens_[3], 0, n - read, "element count of the block (at most the elements left)");
      for (long long i = 0; i < count; ++i) {
        next_line(of(i, count, "elements of block " + std::to_string(b)));
        add_element(type, 1, tokens_[0]);
      }
      read += count;
    }
    if (read != n)
      text_.fail("the $Elements header announces " + std::to_string(n) + " elements, its blocks hold " + std::to_string(read));
  }

  RawMesh finish() {
    const bool tetrahedral = !tets_.elements.empty();
    Kept& kept = tetrahedral ? tets_ : triangles_;
    if (tetrahedral && !triangles_.elements.empty()) ignored_[kTriangle] += static_cast<long long>(triangles_.elements.size());
    if (!ignored_.empty()) {
      std::string list;
      for (const auto& [type, count] : ignored_)
        list += (list.empty() ? "" : ", ") + std::to_string(count) + " " + element_type_name(type, count);
      if (kept.elements.empty())
        throw ParseError(path_ + ": no linear tetrahedra (type 4) or triangles (type 2); the file has " + list);
      raw_.notes.push_back("ignored " + list + ": the mesh is the " + std::to_string(kept.elements.size()) + " " +
                           element_type_name(tetrahedral ? kTetrahedron : kTriangle,
                                             static_cast<long long>(kept.elements.size())));
    }
    raw_.tetrahedral = tetrahedral;
    if (tetrahedral) raw_.side_triangles = std::move(triangles_.elements);
    raw_.dimension = 3;  // gmsh always writes x y z; planar pipelines drop z = 0 (to_planar), as for OBJ
    raw_.elements = std::move(kept.elements);
    raw_.element_lines = std::move(kept.lines);
    return std::move(raw_);
  }

  struct Kept {
    std::vector<std::vector<long>> elements;
    std::vector<long> lines;
  };

  std::string path_;
  std::ifstream in_;
  TextTokenizer text_;
  std::vector<std::string> tokens_;
  int version_ = 0;
  long nodes_line_ = 0, elements_line_ = 0;
  RawMesh raw_;
  std::unordered_map<long long, long> node_index_;
  Kept tets_, triangles_;
  std::map<long long, long long> ignored_;  // element type -> count
};

}  // namespace

RawMesh read_gmsh(const std::string& path) {
  {  // binary 4.1 (file type 1) has its own reader
    std::ifstream in = open_or_throw(path);
    TextTokenizer text(in, path, false);
    std::vector<std::string> tokens;
    if (text.next_line(tokens) && tokens[0] == "$MeshFormat" && text.next_line(tokens) && tokens.size() == 3 &&
        tokens[0] == "4.1" && tokens[1] == "1")
      return read_gmsh_binary(path);
  }
  return GmshReader(path).read();
}

}  // namespace sqe::io_detail
