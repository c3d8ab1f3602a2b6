#include "sqe/io/vtk_collection.h"

#include <iomanip>
#include <ostream>

#include "sqe/errors.h"

namespace sqe {

void write_vtu(OutputFiles& files, const std::string& path, const Mesh& mesh, const std::vector<ElementField>& cell_fields) {
  for (const auto& f : cell_fields)
    if (f.values.size() != mesh.element_count())
      throw InvalidArgument(path + ": cell field '" + f.name + "' has " + std::to_string(f.values.size()) +
                            " values, the mesh " + std::to_string(mesh.element_count()) + " elements");
  files.write(path, [&](std::ostream& out) {
    out << std::setprecision(17);
    const int k = mesh.simplex_size();
    out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
        << "<UnstructuredGrid>\n<Piece NumberOfPoints=\"" << mesh.vertex_count() << "\" NumberOfCells=\""
        << mesh.element_count() << "\">\n<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
    for (Index v = 0; v < mesh.vertex_count(); ++v)
      out << mesh.vertices(v, 0) << " " << mesh.vertices(v, 1) << " " << (mesh.dimension() == 3 ? mesh.vertices(v, 2) : 0.0)
          << "\n";
    out << "</DataArray>\n</Points>\n<Cells>\n<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
    for (Index t = 0; t < mesh.element_count(); ++t) {
      for (int a = 0; a < k; ++a) out << (a ? " " : "") << mesh.elements(t, a);
      out << "\n";
    }
    out << "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
    for (Index t = 0; t < mesh.element_count(); ++t) out << static_cast<long long>(t + 1) * k << "\n";
    out << "</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
    for (Index t = 0; t < mesh.element_count(); ++t) out << (k == 4 ? 10 : 5) << "\n";  // VTK_TETRA, VTK_TRIANGLE
    out << "</DataArray>\n</Cells>\n";
    if (!cell_fields.empty()) {
      out << "<CellData>\n";
      for (const auto& f : cell_fields) {
        out << "<DataArray type=\"Float64\" Name=\"" << f.name << "\" format=\"ascii\">\n";
        for (Index t = 0; t < mesh.element_count(); ++t) out << f.values(t) << "\n";
        out << "</DataArray>\n";
      }
      out << "</CellData>\n";
    }
    out << "</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
  });
}

void write_pvd(OutputFiles& files, const std::string& path, const std::vector<std::pair<double, std::string>>& frames) {
  files.write(path, [&](std::ostream& out) {
    out << std::setprecision(17);
    out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n";
    for (const auto& [time, file] : frames)
      out << "<DataSet timestep=\"" << time << "\" part=\"0\" file=\"" << file << "\"/>\n";
    out << "</Collection>\n</VTKFile>\n";
  });
}

}  // namespace sqe
