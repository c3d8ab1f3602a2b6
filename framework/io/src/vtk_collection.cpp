#include "sqe/io/vtk_collection.h"

#include <iomanip>
#include <ostream>

#include "sqe/errors.h"

namespace sqe {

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
