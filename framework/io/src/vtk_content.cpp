#include "vtk_content.h"

#include <map>

#include "sqe/errors.h"

namespace sqe::io_detail {
namespace {

std::string cell_type_name(int type) {
  static const std::map<int, const char*> names = {
      {1, "vertex"},          {2, "poly-vertex"},   {3, "line"},       {4, "poly-line"},          {6, "triangle strip"},
      {8, "pixel"},           {11, "voxel"},        {12, "hexahedron"}, {13, "wedge"},           {14, "pyramid"},
      {21, "quadratic edge"}, {22, "quadratic triangle"}, {23, "quadratic quad"}, {24, "quadratic tetra"},
      {25, "quadratic hexahedron"}};
  const auto it = names.find(type);
  return it == names.end() ? "type " + std::to_string(type) : std::string(it->second) + " (type " + std::to_string(type) + ")";
}

}  // namespace

RawMesh vtk_to_raw(const std::string& path, VtkContent content) {
  RawMesh raw;
  raw.locations_are_bytes = content.locations_are_bytes;
  const size_t point_count = content.points.size(), cell_count = content.cells.size();
  bool tetrahedral = false;
  for (int type : content.cell_types) tetrahedral = tetrahedral || type == kVtkTetra;
  std::vector<size_t> kept;  // cells of the mesh, in file order
  std::map<std::string, long long> ignored;
  for (size_t c = 0; c < cell_count; ++c) {
    const int type = content.cell_types[c];
    const size_t corners = content.cells[c].size();
    const bool expected_size = type == kVtkTetra ? corners == 4 : type == kVtkTriangle ? corners == 3 : type == kVtkQuad ? corners == 4 : true;
    if (!expected_size) {
      const std::string where = content.locations_are_bytes ? ": byte " : ":";
      throw ParseError(path + where + std::to_string(content.cell_locations[c]) + ": cell " + std::to_string(c) + " of type " +
                       std::to_string(type) + " has " + std::to_string(corners) + " points");
    }
    const bool keep = tetrahedral ? type == kVtkTetra : type == kVtkTriangle || type == kVtkQuad || type == kVtkPolygon;
    if (keep) kept.push_back(c);
    else ++ignored[type == kVtkTriangle ? "triangle (type 5)" : type == kVtkQuad ? "quad (type 9)" : type == kVtkPolygon ? "polygon (type 7)" : cell_type_name(type)];
  }
  if (!ignored.empty()) {
    std::string list;
    for (const auto& [name, count] : ignored) list += (list.empty() ? "" : ", ") + std::to_string(count) + " " + name;
    raw.notes.push_back("ignored cells: " + list + (tetrahedral ? "; the mesh is the tetrahedra" : "; the mesh is the faces"));
  }
  raw.positions = std::move(content.points);
  raw.position_lines = std::move(content.point_locations);
  raw.tetrahedral = tetrahedral;
  for (size_t c : kept) {
    raw.elements.push_back(std::move(content.cells[c]));
    raw.element_lines.push_back(content.cell_locations[c]);
  }
  bool marked_uv = false;
  for (const VtkArray& a : content.point_arrays) marked_uv = marked_uv || (a.texture_coordinates && a.components == 2);
  for (VtkArray& a : content.point_arrays) {
    if (a.values.size() != point_count * static_cast<size_t>(a.components))
      throw ParseError(path + ": point array '" + a.name + "' has " + std::to_string(a.values.size()) + " values for " +
                       std::to_string(point_count) + " points of " + std::to_string(a.components) + " components");
    const bool is_uv = a.components == 2 && (marked_uv ? a.texture_coordinates : a.name == "uv");
    if (is_uv && raw.uv.empty()) {
      raw.uv.resize(point_count);
      for (size_t v = 0; v < point_count; ++v) raw.uv[v] = {a.values[2 * v], a.values[2 * v + 1]};
      continue;
    }
    PointField field{a.name, Eigen::MatrixXd(static_cast<Index>(point_count), a.components)};
    for (size_t v = 0; v < point_count; ++v)
      for (int k = 0; k < a.components; ++k)
        field.values(static_cast<Index>(v), k) = a.values[v * static_cast<size_t>(a.components) + static_cast<size_t>(k)];
    raw.point_fields.push_back(std::move(field));
  }
  std::vector<std::string> skipped;
  for (const VtkArray& a : content.cell_arrays) {
    if (a.values.size() != cell_count * static_cast<size_t>(a.components))
      throw ParseError(path + ": cell array '" + a.name + "' has " + std::to_string(a.values.size()) + " values for " +
                       std::to_string(cell_count) + " cells of " + std::to_string(a.components) + " components");
    if (a.components != 1) {
      skipped.push_back(a.name);
      continue;
    }
    ElementField field{a.name, Eigen::VectorXd(static_cast<Index>(kept.size()))};
    for (size_t e = 0; e < kept.size(); ++e) field.values(static_cast<Index>(e)) = a.values[kept[e]];
    raw.element_fields.push_back(std::move(field));
  }
  if (!skipped.empty()) {
    std::string list;
    for (const auto& name : skipped) list += (list.empty() ? "'" : ", '") + name + "'";
    raw.notes.push_back("ignored cell arrays of more than one component: " + list);
  }
  return raw;
}

}  // namespace sqe::io_detail
