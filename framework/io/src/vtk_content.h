#pragma once
// Internal to sqe::io: what the VTK readers (legacy .vtk and XML .vtu) find, and the one rule that
// makes a RawMesh of it for both.
#include <array>
#include <string>
#include <vector>

#include "raw_mesh.h"

namespace sqe::io_detail {

/// VTK cell types sqe meets (vtkCellType.h).
enum VtkCellType : int {
  kVtkVertex = 1, kVtkLine = 3, kVtkTriangleStrip = 6, kVtkTriangle = 5, kVtkPolygon = 7, kVtkQuad = 9, kVtkTetra = 10
};

struct VtkArray {
  std::string name;
  int components = 1;
  std::vector<double> values;  // tuples one after the other: |tuples| * components
  bool texture_coordinates = false;  // legacy TEXTURE_COORDINATES, or the XML PointData's TCoords
};

struct VtkContent {
  std::vector<std::array<double, 3>> points;
  std::vector<long> point_locations;  // line or byte of each point, for messages
  std::vector<int> cell_types;
  std::vector<std::vector<long>> cells;  // point indices of each cell
  std::vector<long> cell_locations;
  std::vector<VtkArray> point_arrays, cell_arrays;
  bool locations_are_bytes = false;
};

/// The mesh of a VTK file: its tetrahedra when it has any, otherwise its triangles, quads and
/// polygons (finish_mesh splits or refuses polygons); every other cell is named in a note.
/// Point arrays become point fields, except texture coordinates of 2 components (or a 2-component
/// array "uv" when none is marked as such: sqe's own .vtk before TEXTURE_COORDINATES), which
/// become the UVs; cell arrays of 1 component become element fields (values of the kept cells),
/// others are named in a note. Throws ParseError "FILE: ..." for arrays of the wrong length.
RawMesh vtk_to_raw(const std::string& path, VtkContent content);

}  // namespace sqe::io_detail
