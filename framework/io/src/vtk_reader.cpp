// Legacy VTK reader (.vtk, "# vtk DataFile Version 2.0" to 5.1, ASCII or BINARY, big-endian):
// DATASET UNSTRUCTURED_GRID (CELLS, or 5.1's OFFSETS / CONNECTIVITY, and CELL_TYPES) or POLYDATA
// (VERTICES, LINES, POLYGONS, TRIANGLE_STRIPS); POINT_DATA and CELL_DATA with SCALARS, VECTORS,
// NORMALS, TEXTURE_COORDINATES, TENSORS and FIELD arrays; LOOKUP_TABLE, COLOR_SCALARS and
// METADATA are skipped. vtk_to_raw (vtk_content.h) decides what becomes the mesh.
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <limits>

#include "file_bytes.h"
#include "raw_mesh.h"
#include "sqe/errors.h"
#include "vtk_content.h"

namespace sqe::io_detail {
namespace {

/// Bytes per value of a legacy VTK data type in binary files, 0 for a type sqe does not read.
int type_size(const std::string& type) {
  if (type == "char" || type == "unsigned_char") return 1;
  if (type == "short" || type == "unsigned_short") return 2;
  if (type == "int" || type == "unsigned_int" || type == "float") return 4;
  if (type == "long" || type == "unsigned_long" || type == "double" || type == "vtktypeint64" ||
      type == "vtktypeuint64" || type == "vtkIdType")
    return 8;
  return 0;
}

bool type_is_integer(const std::string& type) { return type != "float" && type != "double"; }

class LegacyVtkReader {
 public:
  explicit LegacyVtkReader(const std::string& path) : file_(path) {}

  RawMesh read() {
    read_header();
    while (keyword_line()) {
      const std::string& key = line_[0];
      if (key == "POINTS") read_points();
      else if (key == "CELLS") read_cells(-1);
      else if (key == "CELL_TYPES") read_cell_types();
      else if (key == "VERTICES") read_cells(kVtkVertex);
      else if (key == "LINES") read_cells(kVtkLine);
      else if (key == "POLYGONS") read_cells(kVtkPolygon);
      else if (key == "TRIANGLE_STRIPS") read_cells(kVtkTriangleStrip);
      else if (key == "POINT_DATA" || key == "CELL_DATA") start_data(key == "POINT_DATA");
      else if (key == "METADATA") skip_metadata();
      else if (key == "FIELD") read_field_block();
      else if (key == "SCALARS" || key == "VECTORS" || key == "NORMALS" || key == "TEXTURE_COORDINATES" ||
               key == "TENSORS" || key == "COLOR_SCALARS" || key == "LOOKUP_TABLE")
        read_attribute(key);
      else file_.fail("unknown legacy VTK keyword '" + key + "'");
    }
    if (!have_points_) file_.fail("no POINTS section");
    if (unstructured_ && !content_.cells.empty() && !have_types_) file_.fail("CELLS without CELL_TYPES");
    if (unstructured_ && content_.cells.empty() && have_types_) file_.fail("CELL_TYPES without CELLS");
    content_.locations_are_bytes = binary_;
    return vtk_to_raw(file_.path(), std::move(content_));
  }

 private:
  void read_header() {
    std::string text;
    if (!file_.raw_line(text)) file_.fail("empty file");
    if (text.rfind("# vtk DataFile Version", 0) != 0)
      file_.fail("not a legacy VTK file: the first line is not '# vtk DataFile Version N.M'");
    if (!file_.raw_line(text)) file_.fail("truncated: no title line");
    std::vector<std::string> tokens;
    if (!file_.next_line(tokens) || tokens.size() != 1 || (tokens[0] != "ASCII" && tokens[0] != "BINARY"))
      file_.fail("the third line must be ASCII or BINARY");
    binary_ = tokens[0] == "BINARY";
    if (!file_.next_line(tokens) || tokens.size() != 2 || tokens[0] != "DATASET") file_.fail("expected 'DATASET TYPE'");
    if (tokens[1] != "UNSTRUCTURED_GRID" && tokens[1] != "POLYDATA")
      file_.fail("DATASET " + tokens[1] + " is not read (sqe reads UNSTRUCTURED_GRID and POLYDATA)");
    unstructured_ = tokens[1] == "UNSTRUCTURED_GRID";
    if (binary_) file_.locate_by_bytes();
  }

  /// The next keyword line into line_; the data before it must have been read to its end.
  bool keyword_line() {
    if (!file_.at_line_end()) {
      std::string extra;
      file_.next_token(extra);
      file_.fail("more values than announced: '" + extra + "'");
    }
    return file_.next_line(line_);
  }

  void expect_arguments(size_t min, size_t max, const char* form) {
    if (line_.size() < min + 1 || line_.size() > max + 1) file_.fail(std::string("malformed ") + line_[0] + " line: '" + form + "' expected");
  }

  long long count(const std::string& token, const std::string& what, long long max = kMaxMeshCount) {
    long long value = 0;
    if (!parse_integer(token, 0, max, value))
      file_.fail(what + " '" + token + "' is not an integer in [0, " + std::to_string(max) + "]");
    return value;
  }

  /// `n` values of `type`: tokens (ASCII) or big-endian binary, checked against what is left.
  std::vector<double> values(long long n, const std::string& type, const std::string& what) {
    const int size = type_size(type);
    if (size == 0) file_.fail("unknown data type '" + type + "' of " + what);
    std::vector<double> out;
    if (binary_) {
      if (static_cast<unsigned long long>(n) > file_.left() / static_cast<size_t>(size))
        file_.fail("truncated binary data: " + what + " needs " + std::to_string(n) + " values of " + std::to_string(size) +
                   " bytes, " + std::to_string(file_.left()) + " bytes are left");
      const unsigned char* bytes = reinterpret_cast<const unsigned char*>(file_.take(static_cast<size_t>(n) * size));
      out.resize(static_cast<size_t>(n));
      for (long long i = 0; i < n; ++i) out[static_cast<size_t>(i)] = big_endian_value(bytes + i * size, type);
      return out;
    }
    std::string token;
    for (long long i = 0; i < n; ++i) {
      if (!file_.next_token(token))
        file_.fail("truncated: " + std::to_string(i) + " of " + std::to_string(n) + " values of " + what);
      double value = 0.0;
      if (type_is_integer(type)) {
        long long integer = 0;
        if (!parse_integer(token, std::numeric_limits<long long>::min(), std::numeric_limits<long long>::max(), integer))
          file_.fail("value '" + token + "' of " + what + " is not an integer (type " + type + ")");
        value = static_cast<double>(integer);
      } else if (!parse_double(token, value)) {
        file_.fail("malformed value '" + token + "' of " + what);
      }
      out.push_back(value);
    }
    return out;
  }

  static double big_endian_value(const unsigned char* p, const std::string& type) {
    unsigned char b[8];
    const int size = type_size(type);
    for (int i = 0; i < size; ++i) b[i] = p[size - 1 - i];  // to little endian (x86-64, ARM)
    auto as = [&](auto value) { std::memcpy(&value, b, sizeof(value)); return static_cast<double>(value); };
    if (type == "char") return as(std::int8_t{});
    if (type == "unsigned_char") return as(std::uint8_t{});
    if (type == "short") return as(std::int16_t{});
    if (type == "unsigned_short") return as(std::uint16_t{});
    if (type == "int") return as(std::int32_t{});
    if (type == "unsigned_int") return as(std::uint32_t{});
    if (type == "float") return as(float{});
    if (type == "double") return as(double{});
    if (type == "unsigned_long" || type == "vtktypeuint64") return as(std::uint64_t{});
    return as(std::int64_t{});
  }

  /// An index or count read as a double: an integer in [0, max], or a ParseError naming `what`.
  long integral(double value, double max, const std::string& what) {
    if (!(value >= 0.0 && value <= max) || value != static_cast<double>(static_cast<long long>(value)))
      file_.fail(what + " " + std::to_string(value) + " is not an integer in [0, " + std::to_string(static_cast<long long>(max)) + "]");
    return static_cast<long>(value);
  }

  void read_points() {
    expect_arguments(2, 2, "POINTS N TYPE");
    if (have_points_) file_.fail("second POINTS section");
    const long long n = count(line_[1], "point count");
    const long where = location();
    const std::vector<double> xyz = values(3 * n, line_[2], "POINTS");
    for (long long i = 0; i < n; ++i) {
      content_.points.push_back({xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]});
      content_.point_locations.push_back(where);
    }
    have_points_ = true;
  }

  long location() const { return binary_ ? static_cast<long>(file_.offset()) : file_.line(); }

  /// CELLS (type -1: CELL_TYPES give the types) or a POLYDATA section of cells of one type.
  /// Legacy: "KEY N SIZE" and SIZE integers, each cell "K I1 ... IK". 5.1: "KEY OFFSETS CONNECTIVITY"
  /// followed by "OFFSETS TYPE" and "CONNECTIVITY TYPE" arrays.
  void read_cells(int type) {
    expect_arguments(2, 2, "CELLS N SIZE");
    if (type < 0 && cells_read_) file_.fail("second CELLS section");
    if (!have_points_) file_.fail(line_[0] + " before POINTS");
    const std::string key = line_[0];
    const long long n = count(line_[1], "cell count"), size = count(line_[2], "size of " + key);
    const long where = location();
    std::vector<std::vector<long>> cells;
    const double point_max = std::max(0.0, static_cast<double>(content_.points.size()) - 1.0);
    const FileBytes::Mark before = file_.mark();  // 5.1 files have an OFFSETS line next
    std::vector<std::string> next;
    const bool modern = file_.next_line(next) && !next.empty() && next[0] == "OFFSETS";
    if (modern) {
      if (next.size() != 2) file_.fail("malformed OFFSETS line: 'OFFSETS TYPE' expected");
      if (n < 1) file_.fail(key + " with OFFSETS needs at least one offset");
      const std::vector<double> offsets = values(n, next[1], key + " offsets");
      keyword_line();
      if (line_.size() != 2 || line_[0] != "CONNECTIVITY") file_.fail("expected 'CONNECTIVITY TYPE' after the offsets");
      const std::vector<double> connectivity = values(size, line_[1], key + " connectivity");
      long previous = 0;
      for (long long c = 0; c + 1 < n; ++c) {
        const long begin = integral(offsets[c], static_cast<double>(size), key + " offset");
        const long end = integral(offsets[c + 1], static_cast<double>(size), key + " offset");
        if (c == 0 && begin != 0) file_.fail(key + ": the first offset is " + std::to_string(begin) + ", not 0");
        if (end < begin || begin != previous) file_.fail(key + ": offsets decrease at cell " + std::to_string(c));
        previous = end;
        std::vector<long> cell;
        for (long i = begin; i < end; ++i) cell.push_back(integral(connectivity[i], point_max, key + " point index"));
        cells.push_back(std::move(cell));
      }
      if (n >= 1 && previous != size) file_.fail(key + ": the last offset is " + std::to_string(previous) + ", not " + std::to_string(size));
    } else {
      file_.restore(before);
      const std::vector<double> list = values(size, "int", key);
      size_t at = 0;
      for (long long c = 0; c < n; ++c) {
        if (at >= list.size()) file_.fail(key + ": " + std::to_string(size) + " values end at cell " + std::to_string(c) + " of " + std::to_string(n));
        const long k = integral(list[at], static_cast<double>(list.size() - at - 1), key + " point count");
        ++at;
        std::vector<long> cell;
        for (long i = 0; i < k; ++i) cell.push_back(integral(list[at++], point_max, key + " point index"));
        cells.push_back(std::move(cell));
      }
      if (at != list.size()) file_.fail(key + ": " + std::to_string(n) + " cells use " + std::to_string(at) + " of the " + std::to_string(size) + " values announced");
    }
    for (auto& cell : cells) {
      int cell_type = type;
      if (type == kVtkPolygon && cell.size() == 3) cell_type = kVtkTriangle;
      content_.cells.push_back(std::move(cell));
      content_.cell_locations.push_back(where);
      if (type >= 0) content_.cell_types.push_back(cell_type);
    }
    if (type < 0) cells_read_ = true;
  }

  void read_cell_types() {
    expect_arguments(1, 1, "CELL_TYPES N");
    if (!unstructured_) file_.fail("CELL_TYPES in a POLYDATA file");
    const long long n = count(line_[1], "cell type count");
    if (!cells_read_ || n != static_cast<long long>(content_.cells.size()))
      file_.fail("CELL_TYPES announces " + std::to_string(n) + " cells, CELLS has " + std::to_string(content_.cells.size()));
    for (double t : values(n, "int", "CELL_TYPES")) content_.cell_types.push_back(static_cast<int>(integral(t, 100.0, "cell type")));
    have_types_ = true;
  }

  void start_data(bool points) {
    expect_arguments(1, 1, "POINT_DATA N");
    const long long n = count(line_[1], "tuple count");
    const long long expected = points ? static_cast<long long>(content_.points.size()) : static_cast<long long>(content_.cells.size());
    if (n != expected)
      file_.fail(line_[0] + " " + std::to_string(n) + " does not match the " + std::to_string(expected) +
                 (points ? " points" : " cells"));
    data_ = points ? &content_.point_arrays : &content_.cell_arrays;
    tuples_ = n;
  }

  void read_attribute(const std::string& key) {
    if (key == "LOOKUP_TABLE") {  // a table of its own: "LOOKUP_TABLE NAME SIZE", SIZE rgba
      expect_arguments(2, 2, "LOOKUP_TABLE NAME SIZE");
      values(4 * count(line_[2], "lookup table size"), binary_ ? "unsigned_char" : "float", "LOOKUP_TABLE");
      return;
    }
    if (!data_) file_.fail(key + " before POINT_DATA or CELL_DATA");
    VtkArray array;
    std::string type;
    if (key == "SCALARS") {
      expect_arguments(2, 3, "SCALARS NAME TYPE [COMPONENTS]");
      array.components = line_.size() == 4 ? static_cast<int>(count(line_[3], "component count", 4)) : 1;
      type = line_[2];
      skip_lookup_table_line();
    } else if (key == "COLOR_SCALARS") {
      expect_arguments(2, 2, "COLOR_SCALARS NAME COMPONENTS");
      array.components = static_cast<int>(count(line_[2], "component count", 4));
      type = binary_ ? "unsigned_char" : "float";
    } else if (key == "TEXTURE_COORDINATES") {
      expect_arguments(3, 3, "TEXTURE_COORDINATES NAME DIMENSION TYPE");
      array.components = static_cast<int>(count(line_[2], "texture dimension", 3));
      type = line_[3];
      array.texture_coordinates = data_ == &content_.point_arrays;
    } else {
      expect_arguments(2, 2, "VECTORS NAME TYPE");
      array.components = key == "TENSORS" ? 9 : 3;
      type = line_[2];
    }
    if (array.components < 1) file_.fail(key + " with 0 components");
    array.name = line_[1];
    array.values = values(tuples_ * array.components, type, key + " " + array.name);
    if (key != "COLOR_SCALARS") data_->push_back(std::move(array));
  }

  /// SCALARS are followed by "LOOKUP_TABLE NAME" (VTK's writers always write it; it may be absent).
  void skip_lookup_table_line() {
    const FileBytes::Mark before = file_.mark();
    std::vector<std::string> next;
    if (file_.next_line(next) && next.size() == 2 && next[0] == "LOOKUP_TABLE") return;
    file_.restore(before);
  }

  void read_field_block() {
    expect_arguments(2, 2, "FIELD NAME ARRAYS");
    const long long arrays = count(line_[2], "array count");
    for (long long i = 0; i < arrays; ++i) {
      if (!keyword_line()) file_.fail("truncated: " + std::to_string(i) + " of " + std::to_string(arrays) + " FIELD arrays");
      if (line_[0] == "METADATA") {
        skip_metadata();
        --i;
        continue;
      }
      if (line_.size() != 4) file_.fail("malformed FIELD array line: 'NAME COMPONENTS TUPLES TYPE' expected");
      VtkArray array;
      array.name = line_[0];
      array.components = static_cast<int>(count(line_[1], "component count", 1 << 20));
      const long long tuples = count(line_[2], "tuple count");
      if (array.components < 1) file_.fail("FIELD array '" + array.name + "' with 0 components");
      array.values = values(tuples * array.components, line_[3], "FIELD array " + array.name);
      // Outside POINT_DATA / CELL_DATA (field data of the whole set) or of another length: not a field of the mesh.
      if (data_ && tuples == tuples_) data_->push_back(std::move(array));
    }
  }

  /// METADATA (5.1) ends at the first empty line.
  void skip_metadata() {
    std::string text;
    while (file_.raw_line(text))
      if (text.find_first_not_of(" \t\r") == std::string::npos) return;
  }

  FileBytes file_;
  std::vector<std::string> line_;
  bool binary_ = false, unstructured_ = true, have_points_ = false, have_types_ = false, cells_read_ = false;
  VtkContent content_;
  std::vector<VtkArray>* data_ = nullptr;
  long long tuples_ = 0;
};

}  // namespace

RawMesh read_legacy_vtk(const std::string& path) { return LegacyVtkReader(path).read(); }

}  // namespace sqe::io_detail
