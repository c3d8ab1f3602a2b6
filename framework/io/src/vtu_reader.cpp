// VTK XML reader (.vtu UnstructuredGrid; PolyData too): one Piece with Points, Cells (or PolyData's
// Verts, Lines, Polys, Strips), PointData and CellData; DataArrays in format "ascii", "binary"
// (base64 inline, with a UInt32 or UInt64 byte-count header) or "appended" (raw AppendedData).
// Compressed files and base64 AppendedData are refused with what to save instead.
// vtk_to_raw (vtk_content.h) decides what becomes the mesh.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <map>
#include <sstream>
#include <string_view>

#include "file_bytes.h"
#include "raw_mesh.h"
#include "sqe/errors.h"
#include "vtk_content.h"

namespace sqe::io_detail {
namespace {

int type_size(const std::string& type) {
  if (type == "Int8" || type == "UInt8") return 1;
  if (type == "Int16" || type == "UInt16") return 2;
  if (type == "Int32" || type == "UInt32" || type == "Float32") return 4;
  if (type == "Int64" || type == "UInt64" || type == "Float64") return 8;
  return 0;
}

/// One element of the file: its name, attributes and, for DataArray, where its text lies.
struct XmlTag {
  std::string name;
  std::map<std::string, std::string> attributes;
  size_t at = 0;                      // offset of '<'
  size_t content = 0, content_end = 0;  // DataArray: the text between its tags
  std::string section;                // DataArray: the element it is in (Points, Cells, PointData, ...)
};

/// For fail(): a message about the whole file, without a line.
constexpr size_t kNowhere = std::string::npos;

class VtuReader {
 public:
  explicit VtuReader(const std::string& path) : file_(path), text_(file_.bytes()) {}

  RawMesh read() {
    scan();
    VtkContent content;
    const XmlTag* points_array = nullptr;
    for (const XmlTag& a : arrays_)
      if (a.section == "Points" && !points_array) points_array = &a;
    if (!points_array) fail(kNowhere, "no Points DataArray");
    const long long points = piece_count("NumberOfPoints");
    const std::vector<double> xyz = decode(*points_array, points, 3);
    const long points_line = line_of(points_array->content);
    for (long long i = 0; i < points; ++i) {
      content.points.push_back({xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]});
      content.point_locations.push_back(points_line);
    }
    if (type_ == "UnstructuredGrid") {
      const long long cells = piece_count("NumberOfCells");
      const XmlTag& connectivity = array_named("Cells", "connectivity");
      const XmlTag& offsets = array_named("Cells", "offsets");
      const XmlTag& types = array_named("Cells", "types");
      const std::vector<double> type_values = decode(types, cells, 1);
      // VTK's cell types are integers in [0, 255] (a UInt8 array); anything else is not one.
      for (size_t c = 0; c < type_values.size(); ++c)
        if (!(type_values[c] >= 0.0 && type_values[c] <= 255.0) || type_values[c] != std::floor(type_values[c])) {
          std::ostringstream value;
          value << type_values[c];
          fail(types.content, "cell " + std::to_string(c) + " has type " + value.str() + ", not a VTK cell type");
        }
      add_cells(content, connectivity, offsets, cells, points, [&](long long c) { return type_values[c]; });
    } else {  // PolyData: cells in the order Verts, Lines, Polys, Strips
      const std::pair<const char*, int> kinds[] = {{"Verts", kVtkVertex}, {"Lines", kVtkLine}, {"Polys", kVtkPolygon},
                                                   {"Strips", kVtkTriangleStrip}};
      const char* counts[] = {"NumberOfVerts", "NumberOfLines", "NumberOfPolys", "NumberOfStrips"};
      for (int k = 0; k < 4; ++k) {
        const long long n = piece_count(counts[k], true);
        if (n == 0) continue;
        const int type = kinds[k].second;
        add_cells(content, array_named(kinds[k].first, "connectivity"), array_named(kinds[k].first, "offsets"), n, points,
                  [&](long long) { return static_cast<double>(type); });
      }
    }
    const long long cells = static_cast<long long>(content.cells.size());
    for (const XmlTag& a : arrays_) {
      if (a.section != "PointData" && a.section != "CellData") continue;
      VtkArray array;
      array.name = attribute(a, "Name", "");
      array.components = static_cast<int>(integer(a, "NumberOfComponents", 1, 1 << 20, 1));
      const bool point = a.section == "PointData";
      array.values = decode(a, point ? points : cells, array.components);
      array.texture_coordinates = point && !tcoords_.empty() && array.name == tcoords_;
      (point ? content.point_arrays : content.cell_arrays).push_back(std::move(array));
    }
    content.locations_are_bytes = false;
    return vtk_to_raw(file_.path(), std::move(content));
  }

 private:
  [[noreturn]] void fail(size_t at, const std::string& what) const {
    throw ParseError(file_.path() + (at != kNowhere ? ":" + std::to_string(line_of(at)) : std::string()) + ": " + shortened(what));
  }

  long line_of(size_t at) const {
    return 1 + static_cast<long>(std::count(text_.begin(), text_.begin() + static_cast<long>(std::min(at, text_.size())), '\n'));
  }

  /// Every tag up to AppendedData (whose raw bytes are not XML), checking that they nest.
  void scan() {
    std::vector<std::string> open;
    size_t at = 0;
    bool seen_root = false;
    while ((at = text_.find('<', at)) != std::string::npos) {
      if (text_.compare(at, 4, "<!--") == 0) {
        const size_t end = text_.find("-->", at);
        if (end == std::string::npos) fail(at, "unterminated comment");
        at = end + 3;
        continue;
      }
      if (text_.compare(at, 2, "<?") == 0) {
        const size_t end = text_.find("?>", at);
        if (end == std::string::npos) fail(at, "unterminated <? ... ?>");
        at = end + 2;
        continue;
      }
      const size_t end = text_.find('>', at);
      if (end == std::string::npos) fail(at, "unterminated tag");
      if (text_[at + 1] == '/') {
        const std::string name = trim(text_.substr(at + 2, end - at - 2));
        if (open.empty() || open.back() != name)
          fail(at, "</" + name + "> closes " + (open.empty() ? std::string("nothing") : "<" + open.back() + ">"));
        open.pop_back();
        if (name == "DataArray") arrays_.back().content_end = at;
        at = end + 1;
        continue;
      }
      XmlTag tag = parse_tag(at, end);
      const bool empty = text_[end - 1] == '/';
      if (!seen_root) {
        if (tag.name != "VTKFile") fail(at, "not a VTK XML file: the first element is <" + tag.name + ">, not <VTKFile>");
        seen_root = true;
        read_root(tag);
      } else if (tag.name == "Piece") {
        if (++pieces_ > 1) fail(at, "a second Piece: sqe reads files of one piece (merge the blocks first)");
        piece_ = tag;
      } else if (tag.name == "PointData") {
        tcoords_ = attribute(tag, "TCoords", "");
      } else if (tag.name == "DataArray") {
        if (open.empty()) fail(at, "<DataArray> outside any section");
        tag.section = open.back();
        tag.content = end + 1;
        tag.content_end = end + 1;
        arrays_.push_back(tag);
      } else if (tag.name == "AppendedData") {
        const std::string encoding = attribute(tag, "encoding", "raw");
        if (encoding != "raw")
          fail(at, "AppendedData encoding '" + encoding + "' is not read (sqe reads raw appended data, inline base64 and ascii)");
        const size_t underscore = text_.find('_', end + 1);
        if (underscore == std::string::npos) fail(at, "AppendedData without the '_' that starts its bytes");
        appended_ = underscore + 1;
        return;  // the rest is raw bytes
      }
      if (!empty) open.push_back(tag.name);
      at = end + 1;
    }
    if (!seen_root) fail(kNowhere, "not a VTK XML file: no <VTKFile>");
    if (!open.empty()) fail(text_.size(), "truncated: <" + open.back() + "> is not closed");
  }

  static std::string trim(const std::string& s) {
    const size_t a = s.find_first_not_of(" \t\r\n"), b = s.find_last_not_of(" \t\r\n");
    return a == std::string::npos ? "" : s.substr(a, b - a + 1);
  }

  XmlTag parse_tag(size_t at, size_t end) const {
    XmlTag tag;
    tag.at = at;
    size_t i = at + 1;
    while (i < end && !std::isspace(static_cast<unsigned char>(text_[i])) && text_[i] != '/') tag.name.push_back(text_[i++]);
    for (;;) {
      while (i < end && (std::isspace(static_cast<unsigned char>(text_[i])) || text_[i] == '/')) ++i;
      if (i >= end) break;
      const size_t eq = text_.find('=', i);
      if (eq == std::string::npos || eq >= end) fail(at, "malformed attribute in <" + tag.name + ">");
      const std::string name = trim(text_.substr(i, eq - i));
      size_t q = eq + 1;
      while (q < end && std::isspace(static_cast<unsigned char>(text_[q]))) ++q;
      if (q >= end || (text_[q] != '"' && text_[q] != '\'')) fail(at, "attribute '" + name + "' of <" + tag.name + "> is not quoted");
      const size_t close = text_.find(text_[q], q + 1);
      if (close == std::string::npos || close >= end) fail(at, "unterminated attribute '" + name + "' of <" + tag.name + ">");
      tag.attributes[name] = text_.substr(q + 1, close - q - 1);
      i = close + 1;
    }
    return tag;
  }

  void read_root(const XmlTag& root) {
    type_ = attribute(root, "type", "");
    if (type_ != "UnstructuredGrid" && type_ != "PolyData")
      fail(root.at, "VTK XML type '" + type_ + "' is not read (sqe reads UnstructuredGrid and PolyData)");
    const std::string order = attribute(root, "byte_order", "LittleEndian");
    if (order != "LittleEndian" && order != "BigEndian") fail(root.at, "unknown byte_order '" + order + "'");
    big_endian_ = order == "BigEndian";
    const std::string header = attribute(root, "header_type", "UInt32");
    if (header != "UInt32" && header != "UInt64") fail(root.at, "unknown header_type '" + header + "'");
    header_bytes_ = header == "UInt64" ? 8 : 4;
    const std::string compressor = attribute(root, "compressor", "");
    if (!compressor.empty())
      fail(root.at, "compressed VTK XML (" + compressor +
                        ") is not read: save it uncompressed (ParaView: Compressor Type None; meshio: compression=None)");
    root_ = root;
  }

  static std::string attribute(const XmlTag& tag, const std::string& name, const std::string& otherwise) {
    const auto it = tag.attributes.find(name);
    return it == tag.attributes.end() ? otherwise : it->second;
  }

  long long integer(const XmlTag& tag, const std::string& name, long long min, long long max, long long otherwise) const {
    const auto it = tag.attributes.find(name);
    if (it == tag.attributes.end()) return otherwise;
    long long value = 0;
    if (!parse_integer(it->second, min, max, value))
      fail(tag.at, name + " '" + it->second + "' of <" + tag.name + "> is not an integer in [" + std::to_string(min) + ", " +
                       std::to_string(max) + "]");
    return value;
  }

  long long piece_count(const std::string& name, bool optional = false) const {
    if (pieces_ == 0) fail(kNowhere, "no <Piece>");
    if (!optional && !piece_.attributes.count(name)) fail(piece_.at, "<Piece> has no " + name);
    return integer(piece_, name, 0, kMaxMeshCount, 0);
  }

  const XmlTag& array_named(const std::string& section, const std::string& name) const {
    for (const XmlTag& a : arrays_)
      if (a.section == section && attribute(a, "Name", "") == name) return a;
    fail(piece_.at, "<" + section + "> has no DataArray '" + name + "'");
  }

  /// The values of `array`, which must hold `tuples` x `components` of them.
  std::vector<double> decode(const XmlTag& array, long long tuples, int components) const {
    const std::string type = attribute(array, "type", "");
    const int size = type_size(type);
    if (size == 0) fail(array.at, "unknown DataArray type '" + type + "'");
    const long long declared = integer(array, "NumberOfComponents", 1, 1 << 20, 1);
    if (declared != components)
      fail(array.at, "DataArray '" + attribute(array, "Name", "") + "' has " + std::to_string(declared) + " components, " +
                         std::to_string(components) + " expected");
    const unsigned long long count = static_cast<unsigned long long>(tuples) * static_cast<unsigned long long>(components);
    const std::string format = attribute(array, "format", "");
    const std::string what = "DataArray '" + attribute(array, "Name", "") + "'";
    std::vector<double> values;
    if (format == "ascii") {
      std::istringstream words(text_.substr(array.content, array.content_end - array.content));
      for (std::string token; words >> token;) {
        if (values.size() == count) fail(array.content, what + " has more than the " + std::to_string(count) + " values expected");
        double value = 0.0;
        if (!parse_double(token, value)) fail(array.content, "malformed value '" + token + "' in " + what);
        if (type[0] != 'F' && value != std::floor(value))
          fail(array.content, "value '" + token + "' of " + what + " is not an integer (type " + type + ")");
        values.push_back(value);
      }
      if (values.size() != count)
        fail(array.content, what + " has " + std::to_string(values.size()) + " values, " + std::to_string(count) + " expected");
      return values;
    }
    std::string decoded;
    std::string_view bytes;
    if (format == "binary") {
      decoded = base64(array.content, array.content_end);
      bytes = decoded;
    } else if (format == "appended") {
      if (appended_ == 0) fail(array.at, what + " is appended, but the file has no AppendedData");
      const long long offset = integer(array, "offset", 0, std::numeric_limits<long long>::max(), -1);
      if (offset < 0) fail(array.at, what + " is appended without an offset");
      if (static_cast<unsigned long long>(offset) > text_.size() - appended_)
        fail(array.at, what + ": offset " + std::to_string(offset) + " lies past the end of the file");
      bytes = std::string_view(text_).substr(appended_ + static_cast<size_t>(offset));
    } else {
      fail(array.at, what + " has format '" + format + "' (ascii, binary or appended expected)");
    }
    if (bytes.size() < header_bytes_) fail(array.content, what + ": truncated byte-count header");
    unsigned long long length = 0;
    for (size_t i = 0; i < header_bytes_; ++i)
      length |= static_cast<unsigned long long>(static_cast<unsigned char>(bytes[big_endian_ ? header_bytes_ - 1 - i : i])) << (8 * i);
    if (length != count * static_cast<unsigned long long>(size))
      fail(array.content, what + " holds " + std::to_string(length) + " bytes, " + std::to_string(count) + " values of " + type +
                              " need " + std::to_string(count * size));
    if (bytes.size() - header_bytes_ < length)
      fail(array.content, what + ": truncated: " + std::to_string(length) + " bytes announced, " +
                              std::to_string(bytes.size() - header_bytes_) + " present");
    values.resize(static_cast<size_t>(count));
    for (unsigned long long i = 0; i < count; ++i)
      values[i] = value(reinterpret_cast<const unsigned char*>(bytes.data()) + header_bytes_ + i * size, type);
    return values;
  }

  double value(const unsigned char* p, const std::string& type) const {
    unsigned char b[8];
    const int size = type_size(type);
    for (int i = 0; i < size; ++i) b[i] = p[big_endian_ ? size - 1 - i : i];  // to little endian (x86-64, ARM)
    auto as = [&](auto v) { std::memcpy(&v, b, sizeof(v)); return static_cast<double>(v); };
    if (type == "Int8") return as(std::int8_t{});
    if (type == "UInt8") return as(std::uint8_t{});
    if (type == "Int16") return as(std::int16_t{});
    if (type == "UInt16") return as(std::uint16_t{});
    if (type == "Int32") return as(std::int32_t{});
    if (type == "UInt32") return as(std::uint32_t{});
    if (type == "Int64") return as(std::int64_t{});
    if (type == "UInt64") return as(std::uint64_t{});
    if (type == "Float32") return as(float{});
    return as(double{});
  }

  /// Base64 text [begin, end) decoded; '=' padding may end a block and another may follow (VTK
  /// encodes the byte-count header and the data as two blocks).
  std::string base64(size_t begin, size_t end) const {
    std::string out;
    unsigned int buffer = 0;
    int bits = 0;
    for (size_t i = begin; i < end; ++i) {
      const char c = text_[i];
      if (std::isspace(static_cast<unsigned char>(c))) continue;
      if (c == '=') {  // the block ends here: drop the bits that only fill it
        buffer = 0;
        bits = 0;
        continue;
      }
      int v = -1;
      if (c >= 'A' && c <= 'Z') v = c - 'A';
      else if (c >= 'a' && c <= 'z') v = c - 'a' + 26;
      else if (c >= '0' && c <= '9') v = c - '0' + 52;
      else if (c == '+') v = 62;
      else if (c == '/') v = 63;
      else fail(i, std::string("character '") + c + "' in base64 data");
      buffer = (buffer << 6) | static_cast<unsigned int>(v);
      bits += 6;
      if (bits >= 8) {
        bits -= 8;
        out.push_back(static_cast<char>((buffer >> bits) & 0xffu));
      }
    }
    return out;
  }

  /// Cells from connectivity and offsets arrays, `type_of(c)` giving each cell's VTK type.
  template <typename TypeOf>
  void add_cells(VtkContent& content, const XmlTag& connectivity, const XmlTag& offsets, long long cells, long long points,
                 TypeOf type_of) const {
    const std::vector<double> ends = decode(offsets, cells, 1);
    const double last = cells > 0 ? ends.back() : 0.0;
    if (!(last >= 0.0 && last <= 16.0 * static_cast<double>(kMaxMeshCount)) || last != static_cast<double>(static_cast<long long>(last)))
      fail(offsets.content, "the last offset " + std::to_string(last) + " is not a valid length");
    const std::vector<double> ids = decode(connectivity, static_cast<long long>(last), 1);
    long long begin = 0;
    const long line = line_of(connectivity.content);
    for (long long c = 0; c < cells; ++c) {
      const double end = ends[static_cast<size_t>(c)];
      if (!(end >= static_cast<double>(begin) && end <= last) || end != static_cast<double>(static_cast<long long>(end)))
        fail(offsets.content, "offset " + std::to_string(end) + " of cell " + std::to_string(c) + " is not in [" +
                                  std::to_string(begin) + ", " + std::to_string(static_cast<long long>(last)) + "]");
      std::vector<long> cell;
      for (long long i = begin; i < static_cast<long long>(end); ++i) {
        const double id = ids[static_cast<size_t>(i)];
        if (!(id >= 0.0 && id < static_cast<double>(points)))
          fail(connectivity.content, "cell " + std::to_string(c) + " has point index " + std::to_string(id) + " outside [0, " +
                                         std::to_string(points) + ")");
        cell.push_back(static_cast<long>(id));
      }
      begin = static_cast<long long>(end);
      int type = static_cast<int>(type_of(c));
      if (type == kVtkPolygon && cell.size() == 3) type = kVtkTriangle;
      content.cell_types.push_back(type);
      content.cells.push_back(std::move(cell));
      content.cell_locations.push_back(line);
    }
  }

  FileBytes file_;
  const std::string& text_;
  std::string type_, tcoords_;
  bool big_endian_ = false;
  size_t header_bytes_ = 4, appended_ = 0;
  int pieces_ = 0;
  XmlTag root_, piece_;
  std::vector<XmlTag> arrays_;
};

}  // namespace

RawMesh read_vtu(const std::string& path) { return VtuReader(path).read(); }

}  // namespace sqe::io_detail
