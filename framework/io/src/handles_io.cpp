#include "sqe/io/handles_io.h"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>

#include "sqe/io/atomic_file.h"
#include "sqe/io/handle_regions.h"
#include "sqe/errors.h"
#include "sqe/io/input_file.h"
#include "sqe/io/text_tokenizer.h"

namespace sqe {

HandleSet read_handles(const std::string& path, Index vertex_count, int dimension) {
  std::ifstream in = open_input_file(path, "handle");
  auto fail = [&](long line, const std::string& what) {
    throw ParseError(path + ":" + std::to_string(line) + ": " + shortened(what));
  };
  std::vector<std::vector<double>> rows;
  HandleSet handles;
  std::map<Index, long> line_of;
  TextTokenizer lines(in, path);
  std::vector<std::string> fields;
  while (lines.next_line(fields)) {
    const long line = lines.line();
    if (is_region_keyword(fields[0]))
      fail(line, "region line '" + fields[0] + " ...' needs the mesh: read this file with read_handles(path, rest_mesh)");
    if (static_cast<int>(fields.size()) != 1 + dimension)
      fail(line, "expected 'index" + std::string(dimension == 2 ? " x y" : " x y z") + "', got " +
                     std::to_string(fields.size()) + " fields");
    char* end = nullptr;
    errno = 0;
    const long index = std::strtol(fields[0].c_str(), &end, 10);
    if (*end || errno) fail(line, "malformed vertex index '" + fields[0] + "'");
    if (index < 0 || index >= vertex_count)
      fail(line, "vertex index " + fields[0] + " out of range [0, " + std::to_string(vertex_count) + ")");
    std::vector<double> p(dimension);
    for (int a = 0; a < dimension; ++a) {
      p[a] = std::strtod(fields[1 + a].c_str(), &end);
      if (*end) fail(line, "malformed coordinate '" + fields[1 + a] + "'");
      if (!std::isfinite(p[a])) fail(line, "coordinate '" + fields[1 + a] + "' is not finite");
    }
    const auto [it, inserted] = line_of.emplace(static_cast<Index>(index), line);
    if (!inserted)
      fail(line, "conflicting constraints: vertex " + fields[0] + " is already constrained on line " +
                     std::to_string(it->second));
    handles.vertices.push_back(static_cast<Index>(index));
    rows.push_back(p);
  }
  if (rows.empty()) throw ParseError(path + ": no handles in file");
  handles.positions.resize(static_cast<Index>(rows.size()), dimension);
  for (size_t h = 0; h < rows.size(); ++h)
    for (int a = 0; a < dimension; ++a) handles.positions(static_cast<Index>(h), a) = rows[h][a];
  return handles;
}

void write_handles(const std::string& path, const HandleSet& handles) {
  write_file_atomically(path, [&](std::ostream& out) {
    out << "# index x y" << (handles.positions.cols() == 3 ? " z" : "") << " (0-based)\n";
    for (size_t h = 0; h < handles.vertices.size(); ++h) {
      out << handles.vertices[h];
      for (Index a = 0; a < handles.positions.cols(); ++a) out << " " << handles.positions(static_cast<Index>(h), a);
      out << "\n";
    }
  });
}

}  // namespace sqe
