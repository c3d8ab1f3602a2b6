#pragma once
// Time series for ParaView: the .pvd collection that lists VTK XML unstructured grids (.vtu,
// write_mesh) with their times (ParaView's PVD reader opens XML VTK files only, not legacy .vtk).
#include <string>
#include <utility>
#include <vector>

#include "sqe/io/atomic_file.h"
#include "sqe/io/mesh_io.h"

namespace sqe {

/// A ParaView collection (.pvd): one DataSet per (time, file) in the order given; the file names
/// are written as given (relative to the .pvd's folder). An output of `files`.
void write_pvd(OutputFiles& files, const std::string& path, const std::vector<std::pair<double, std::string>>& frames);

}  // namespace sqe
