#pragma once
// Time series for ParaView: VTK XML unstructured grids (.vtu) and the .pvd collection that lists
// them with their times (ParaView's PVD reader opens XML VTK files only, not legacy .vtk).
#include <string>
#include <utility>
#include <vector>

#include "sqe/io/atomic_file.h"
#include "sqe/io/mesh_io.h"

namespace sqe {

/// ASCII VTK XML UnstructuredGrid: points (z = 0 for planar meshes), triangles or tets, and one
/// Float64 CellData array per field. An output of `files` (in place at files.commit()).
/// Throws InvalidArgument for a field of the wrong size.
void write_vtu(OutputFiles& files, const std::string& path, const Mesh& mesh,
               const std::vector<ElementField>& cell_fields = {});

/// A ParaView collection (.pvd): one DataSet per (time, file) in the order given; the file names
/// are written as given (relative to the .pvd's folder). An output of `files`.
void write_pvd(OutputFiles& files, const std::string& path, const std::vector<std::pair<double, std::string>>& frames);

}  // namespace sqe
