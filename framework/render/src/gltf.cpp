#include "sqe/render/gltf.h"

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <cstring>
#include <sstream>

#include "sqe/errors.h"
#include "sqe/io/file_names.h"
#include "sqe/render/render.h"

namespace sqe {
namespace {

void append_u32(std::string& bytes, std::uint32_t value) {
  for (int i = 0; i < 4; ++i) bytes.push_back(static_cast<char>((value >> (8 * i)) & 0xffu));  // little endian
}

void append_floats(std::string& bytes, const std::vector<float>& values) {
  const size_t start = bytes.size();
  bytes.resize(start + 4 * values.size());
  std::memcpy(&bytes[start], values.data(), 4 * values.size());  // x86-64 and ARM: little endian
}

/// The accessor JSON of a float VEC3 attribute over bufferView `view`.
std::string accessor(int view, size_t count, const float* lo, const float* hi) {
  std::ostringstream out;
  out.precision(9);
  out << "{\"bufferView\":" << view << ",\"componentType\":5126,\"count\":" << count << ",\"type\":\"VEC3\"";
  if (lo) out << ",\"min\":[" << lo[0] << "," << lo[1] << "," << lo[2] << "],\"max\":[" << hi[0] << "," << hi[1] << "," << hi[2] << "]";
  out << "}";
  return out.str();
}

std::string glb(const Mesh& mesh, const Eigen::VectorXd& values, const std::vector<Index>& flipped,
                const GltfOptions& options) {
  const Index triangles = mesh.element_count();
  const std::pair<double, double> scale =
      colour_range(std::vector<double>(values.data(), values.data() + values.size()), options.low, options.high);
  std::vector<char> is_flipped(static_cast<size_t>(triangles), 0);
  for (Index t : flipped)
    if (t >= 0 && t < triangles) is_flipped[static_cast<size_t>(t)] = 1;
  std::vector<float> positions, normals, colours;
  positions.reserve(static_cast<size_t>(9 * triangles));
  normals.reserve(positions.capacity());
  colours.reserve(positions.capacity());
  float lo[3] = {std::numeric_limits<float>::max(), std::numeric_limits<float>::max(), std::numeric_limits<float>::max()};
  float hi[3] = {-lo[0], -lo[1], -lo[2]};
  for (Index t = 0; t < triangles; ++t) {
    const Eigen::Vector3d a = point3(mesh, mesh.elements(t, 0)), b = point3(mesh, mesh.elements(t, 1)),
                          c = point3(mesh, mesh.elements(t, 2));
    Eigen::Vector3d n = (b - a).cross(c - a);
    n = n.norm() > 0 ? Eigen::Vector3d(n.normalized()) : Eigen::Vector3d::UnitZ();
    std::array<double, 3> colour = {0.85, 0.85, 0.85};
    if (is_flipped[static_cast<size_t>(t)]) colour = {0.9, 0.05, 0.05};
    else if (values.size() != 0) colour = viridis((values(t) - scale.first) / (scale.second - scale.first));
    for (const Eigen::Vector3d* p : {&a, &b, &c})
      for (int k = 0; k < 3; ++k) {
        const float x = static_cast<float>((*p)(k));
        positions.push_back(x);
        lo[k] = std::min(lo[k], x);
        hi[k] = std::max(hi[k], x);
        normals.push_back(static_cast<float>(n(k)));
        colours.push_back(static_cast<float>(colour[static_cast<size_t>(k)]));
      }
  }
  const size_t vertices = static_cast<size_t>(3 * triangles), view_bytes = 12 * vertices;
  std::string binary;
  append_floats(binary, positions);
  append_floats(binary, normals);
  append_floats(binary, colours);
  std::ostringstream json;
  json << "{\"asset\":{\"version\":\"2.0\",\"generator\":\"sqe\"},\"scene\":0,\"scenes\":[{\"nodes\":[0]}],"
       << "\"nodes\":[{\"mesh\":0}],\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0,\"NORMAL\":1,"
       << "\"COLOR_0\":2},\"mode\":4}]}],\"buffers\":[{\"byteLength\":" << binary.size() << "}],\"bufferViews\":[";
  for (int view = 0; view < 3; ++view)
    json << (view ? "," : "") << "{\"buffer\":0,\"byteOffset\":" << view * view_bytes << ",\"byteLength\":" << view_bytes
         << ",\"target\":34962}";
  json << "],\"accessors\":[" << accessor(0, vertices, lo, hi) << "," << accessor(1, vertices, nullptr, nullptr) << ","
       << accessor(2, vertices, nullptr, nullptr) << "]}";
  std::string text = json.str();
  while (text.size() % 4) text.push_back(' ');      // chunks are 4-byte aligned: JSON pads with spaces,
  while (binary.size() % 4) binary.push_back('\0');  // the binary chunk with zeros
  std::string out;
  append_u32(out, 0x46546C67u);  // "glTF"
  append_u32(out, 2u);
  append_u32(out, static_cast<std::uint32_t>(12 + 8 + text.size() + 8 + binary.size()));
  append_u32(out, static_cast<std::uint32_t>(text.size()));
  append_u32(out, 0x4E4F534Au);  // "JSON"
  out += text;
  append_u32(out, static_cast<std::uint32_t>(binary.size()));
  append_u32(out, 0x004E4942u);  // "BIN"
  out += binary;
  return out;
}

void write(OutputFiles* files, const std::string& path, const Mesh& mesh, const Eigen::VectorXd& values,
           const std::vector<Index>& flipped, const GltfOptions& options) {
  if (lowercase_extension(path) != "glb") throw InvalidArgument(path + ": glTF output needs the extension .glb");
  if (mesh.simplex_size() != 3) throw InvalidArgument(path + ": glTF output takes a triangle mesh (tets: their boundary)");
  if (values.size() != 0 && values.size() != mesh.element_count())
    throw InvalidArgument(path + ": " + std::to_string(values.size()) + " values for " +
                          std::to_string(mesh.element_count()) + " triangles");
  if (12.0 * 9.0 * static_cast<double>(mesh.element_count()) > 4.0e9)
    throw InvalidArgument(path + ": too many triangles for one glTF buffer (4 GB)");
  const std::string bytes = glb(mesh, values, flipped, options);
  const auto emit = [&](std::ostream& out) { out.write(bytes.data(), static_cast<std::streamsize>(bytes.size())); };
  if (files) files->write(path, emit);
  else write_file_atomically(path, emit);
}

}  // namespace

void write_gltf(const std::string& path, const Mesh& mesh, const Eigen::VectorXd& values, const std::vector<Index>& flipped,
                const GltfOptions& options) {
  write(nullptr, path, mesh, values, flipped, options);
}

void write_gltf(OutputFiles& files, const std::string& path, const Mesh& mesh, const Eigen::VectorXd& values,
                const std::vector<Index>& flipped, const GltfOptions& options) {
  write(&files, path, mesh, values, flipped, options);
}

}  // namespace sqe
