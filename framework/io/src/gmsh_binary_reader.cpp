// Gmsh .msh 4.1 binary (file type 1): the header lines are text, the sections' content binary in
// the writer's byte order (the int 1 after the header says which), with int (4 bytes), size_t
// (the header's data size, 8) and double fields as in the ASCII layout (gmsh_reader.cpp):
// $Nodes "blocks nodes min max", per block "dim entity parametric count", count tags, count
// coordinate rows; $Elements "blocks elements min max", per block "dim entity type count", count
// rows "tag node...". Other sections are skipped to their $End line. Messages give the byte.
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <map>
#include <unordered_map>

#include "file_bytes.h"
#include "raw_mesh.h"
#include "sqe/errors.h"

namespace sqe::io_detail {
namespace {

/// Nodes per element of the types gmsh writes (the binary layout has no per-element count).
int nodes_of_type(long long type) {
  static const std::map<long long, int> nodes = {{1, 2},  {2, 3},   {3, 4},   {4, 4},   {5, 8},   {6, 6},   {7, 5},
                                                 {8, 3},  {9, 6},   {10, 9},  {11, 10}, {12, 27}, {13, 18}, {14, 14},
                                                 {15, 1}, {16, 8},  {17, 20}, {18, 15}, {19, 13}, {20, 9},  {21, 10},
                                                 {22, 12}, {23, 15}, {24, 15}, {25, 21}, {26, 4}, {27, 5},  {28, 6},
                                                 {29, 20}, {30, 35}, {31, 56}};
  const auto it = nodes.find(type);
  return it == nodes.end() ? 0 : it->second;
}

class GmshBinaryReader {
 public:
  GmshBinaryReader(FileBytes& file, int size_bytes) : file_(file), size_bytes_(size_bytes) {}

  RawMesh read() {
    file_.locate_by_bytes();
    const char* one = file_.take(4);
    if (!one) file_.fail("truncated: the endianness int after the binary $MeshFormat line is missing");
    std::int32_t value = 0;
    std::memcpy(&value, one, 4);
    if (value != 1) {
      std::reverse(reinterpret_cast<char*>(&value), reinterpret_cast<char*>(&value) + 4);
      if (value != 1) file_.fail("the endianness int after $MeshFormat is not 1 in either byte order");
      swap_ = true;
    }
    expect_line("$EndMeshFormat");
    std::vector<std::string> tokens;
    bool nodes = false, elements = false;
    while (file_.next_line(tokens)) {
      const std::string& section = tokens[0];
      if (section.empty() || section[0] != '$') file_.fail("expected a section ($Nodes, $Elements, ...), found '" + section + "'");
      if (section == "$Nodes") {
        if (nodes) file_.fail("second $Nodes section");
        read_nodes();
        nodes = true;
        expect_line("$EndNodes");
      } else if (section == "$Elements") {
        if (elements) file_.fail("second $Elements section");
        if (!nodes) file_.fail("$Elements before $Nodes");
        read_elements();
        elements = true;
        expect_line("$EndElements");
      } else {
        skip(section);
      }
    }
    return finish();
  }

 private:
  /// The next value of `bytes` bytes (4: int, 8: size_t or double) as raw bits in host order.
  std::uint64_t raw(int bytes, const char* what) {
    const char* p = file_.take(static_cast<size_t>(bytes));
    if (!p) file_.fail(std::string("truncated binary data: ") + what + " is missing");
    unsigned char b[8] = {0};
    std::memcpy(b, p, static_cast<size_t>(bytes));
    if (swap_) std::reverse(b, b + bytes);
    std::uint64_t v = 0;
    if (bytes == 4) {
      std::uint32_t u = 0;
      std::memcpy(&u, b, 4);
      v = u;
    } else {
      std::memcpy(&v, b, 8);
    }
    return v;
  }
  long long integer(const char* what) { return static_cast<std::int32_t>(raw(4, what)); }
  unsigned long long size(const char* what) { return raw(size_bytes_, what); }
  double real(const char* what) {
    const std::uint64_t bits = raw(8, what);
    double d = 0.0;
    std::memcpy(&d, &bits, 8);
    return d;
  }
  /// A count that the bytes left can hold (`each` bytes per item).
  long long count(const char* what, unsigned long long max, size_t each) {
    const unsigned long long n = size(what);
    if (n > max || (each > 0 && n > file_.left() / each))
      file_.fail(std::string(what) + " " + std::to_string(n) + " is more than the " + std::to_string(file_.left()) +
                 " bytes left can hold");
    return static_cast<long long>(n);
  }

  void expect_line(const std::string& marker) {
    std::vector<std::string> tokens;
    if (!file_.next_line(tokens)) file_.fail("truncated: " + marker + " is missing");
    if (tokens[0] != marker) file_.fail("expected " + marker + ", found '" + tokens[0].substr(0, 40) + "'");
  }

  void skip(const std::string& section) {
    const std::string end = "\n$End" + section.substr(1);
    const size_t at = file_.bytes().find(end, file_.offset() - 1);
    if (at == std::string::npos) file_.fail("truncated: no $End" + section.substr(1) + " for the " + section);
    file_.restore({at + 1, file_.line()});
    std::vector<std::string> tokens;
    file_.next_line(tokens);
  }

  void read_nodes() {
    const long long blocks = count("node block count", static_cast<unsigned long long>(kMaxMeshCount), 0);
    const long long n = count("node count", static_cast<unsigned long long>(kMaxMeshCount), 0);
    size("smallest node tag");
    size("largest node tag");
    long long read = 0;
    for (long long b = 0; b < blocks; ++b) {
      const long long dim = integer("entity dimension");
      integer("entity tag");
      const long long parametric = integer("parametric flag");
      if (dim < 0 || dim > 3 || parametric < 0 || parametric > 1)
        file_.fail("malformed node block " + std::to_string(b) + ": dimension " + std::to_string(dim) + ", parametric " +
                   std::to_string(parametric));
      const size_t per_node = static_cast<size_t>(size_bytes_) + 8 * (3 + static_cast<size_t>(parametric ? dim : 0));
      const long long in_block = count("node count of the block", static_cast<unsigned long long>(n - read), per_node);
      std::vector<long long> tags(static_cast<size_t>(in_block));
      for (auto& tag : tags) {
        tag = static_cast<long long>(size("node tag"));
        if (tag < 1) file_.fail("node tag " + std::to_string(tag) + " is not positive");
      }
      for (long long i = 0; i < in_block; ++i) {
        const long where = static_cast<long>(file_.offset());
        std::array<double, 3> p{};
        for (auto& x : p) x = real("node coordinate");
        for (long long k = 0; k < (parametric ? dim : 0); ++k) real("parametric coordinate");
        const auto [it, inserted] = index_.emplace(tags[static_cast<size_t>(i)], static_cast<long>(raw_.positions.size()));
        if (!inserted) file_.fail("node tag " + std::to_string(tags[static_cast<size_t>(i)]) + " is defined twice");
        raw_.positions.push_back(p);
        raw_.position_lines.push_back(where);
      }
      read += in_block;
    }
    if (read != n) file_.fail("the $Nodes header announces " + std::to_string(n) + " nodes, its blocks hold " + std::to_string(read));
  }

  void read_elements() {
    const long long blocks = count("element block count", static_cast<unsigned long long>(kMaxMeshCount), 0);
    const long long n = count("element count", static_cast<unsigned long long>(kMaxMeshCount), 0);
    size("smallest element tag");
    size("largest element tag");
    long long read = 0;
    for (long long b = 0; b < blocks; ++b) {
      integer("entity dimension");
      integer("entity tag");
      const long long type = integer("element type");
      const int nodes = nodes_of_type(type);
      if (nodes == 0) file_.fail("element type " + std::to_string(type) + " has a node count sqe does not know");
      const long long in_block = count("element count of the block", static_cast<unsigned long long>(n - read),
                                       static_cast<size_t>(size_bytes_) * static_cast<size_t>(1 + nodes));
      for (long long i = 0; i < in_block; ++i) {
        const long where = static_cast<long>(file_.offset());
        size("element tag");
        std::vector<long> element(static_cast<size_t>(nodes));
        for (auto& v : element) {
          const unsigned long long tag = size("node tag");
          const auto it = index_.find(static_cast<long long>(tag));
          if (it == index_.end()) file_.fail("element refers to node tag " + std::to_string(tag) + ", which $Nodes does not define");
          v = it->second;
        }
        if (type != 2 && type != 4) {
          ++ignored_[type];
          continue;
        }
        auto& kept = type == 4 ? tets_ : triangles_;
        kept.first.push_back(std::move(element));
        kept.second.push_back(where);
      }
      read += in_block;
    }
    if (read != n)
      file_.fail("the $Elements header announces " + std::to_string(n) + " elements, its blocks hold " + std::to_string(read));
  }

  RawMesh finish() {
    const bool tetrahedral = !tets_.first.empty();
    auto& kept = tetrahedral ? tets_ : triangles_;
    if (tetrahedral && !triangles_.first.empty()) ignored_[2] += static_cast<long long>(triangles_.first.size());
    if (!ignored_.empty()) {
      std::string list;
      for (const auto& [type, n] : ignored_) list += (list.empty() ? "" : ", ") + std::to_string(n) + " " + gmsh_element_type_name(type, n);
      if (kept.first.empty())
        throw ParseError(file_.path() + ": no linear tetrahedra (type 4) or triangles (type 2); the file has " + list);
      raw_.notes.push_back("ignored " + list + ": the mesh is the " + std::to_string(kept.first.size()) + " " +
                           gmsh_element_type_name(tetrahedral ? 4 : 2, static_cast<long long>(kept.first.size())));
    }
    raw_.tetrahedral = tetrahedral;
    raw_.dimension = 3;
    raw_.locations_are_bytes = true;
    raw_.elements = std::move(kept.first);
    raw_.element_lines = std::move(kept.second);
    return std::move(raw_);
  }

  FileBytes& file_;
  int size_bytes_;
  bool swap_ = false;
  RawMesh raw_;
  std::unordered_map<long long, long> index_;
  std::pair<std::vector<std::vector<long>>, std::vector<long>> tets_, triangles_;
  std::map<long long, long long> ignored_;
};

}  // namespace

RawMesh read_gmsh_binary(const std::string& path) {
  FileBytes file(path);
  std::vector<std::string> tokens;
  if (!file.next_line(tokens) || tokens[0] != "$MeshFormat") file.fail("not a Gmsh file: no $MeshFormat");
  if (!file.next_line(tokens) || tokens.size() != 3) file.fail("malformed $MeshFormat: 'VERSION FILE-TYPE DATA-SIZE' expected");
  if (tokens[0] != "4.1") file.fail("binary MSH version '" + tokens[0] + "' is not read (sqe reads binary 4.1, ASCII 2.2 and 4.1)");
  if (tokens[2] != "8" && tokens[2] != "4") file.fail("data size '" + tokens[2] + "' is not 4 or 8");
  return GmshBinaryReader(file, tokens[2] == "8" ? 8 : 4).read();
}

}  // namespace sqe::io_detail
