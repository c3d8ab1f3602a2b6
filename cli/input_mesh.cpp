#include "input_mesh.h"

#include <spdlog/spdlog.h>

namespace sqe::cli {

ReadResult read_input_mesh(const std::string& path, bool triangulate_polygons) {
  ReadOptions options;
  options.triangulate_polygons = triangulate_polygons;
  ReadResult read = read_mesh(path, options);
  for (const auto& note : read.notes) spdlog::info("{}: note: {}", path, note);
  return read;
}

}  // namespace sqe::cli
