#include "sqe/render/gltf.h"

#include <Eigen/Geometry>
#include <array>
#include <cctype>
#include <cstdint>
#include <cstring>
#include <sstream>

#include "sqe/boundary_surface.h"
#include "sqe/errors.h"
#include "sqe/io/file_names.h"
#include "sqe/render/render.h"

namespace sqe {
namespace {

void append_u32(std::string& bytes, std::uint32_t value) {
  for (int i = 0; i < 4; ++i) bytes.push_back(static_cast<char>((value >> (8 * i)) & 0xffu));  // little endian
}

template <typename T>
void append_values(std::string& bytes, const std::vector<T>& values) {
  const size_t start = bytes.size();
  bytes.resize(start + sizeof(T) * values.size());
  if (!values.empty()) std::memcpy(&bytes[start], values.data(), sizeof(T) * values.size());  // x86-64 and ARM: little endian
}

/// The binary chunk and the JSON of its buffer views and accessors, built one array at a time.
class GlbBuffers {
 public:
  /// Adds float rows of `width` components (VEC2, VEC3, SCALAR) as a vertex attribute; returns
  /// its accessor. With `bounds`, the accessor has min and max (POSITION needs them).
  int add_floats(const std::vector<float>& values, int width, bool bounds = false) {
    const size_t count = values.size() / static_cast<size_t>(width);
    std::ostringstream accessor;
    accessor.precision(9);
    accessor << "{\"bufferView\":" << add_view(values, 34962) << ",\"componentType\":5126,\"count\":" << count
             << ",\"type\":\"" << (width == 1 ? "SCALAR" : width == 2 ? "VEC2" : "VEC3") << "\"";
    if (bounds && count > 0) {
      std::vector<float> lo(values.begin(), values.begin() + width), hi = lo;
      for (size_t i = 0; i < values.size(); ++i) {
        const size_t k = i % static_cast<size_t>(width);
        lo[k] = std::min(lo[k], values[i]);
        hi[k] = std::max(hi[k], values[i]);
      }
      accessor << ",\"min\":[";
      for (int k = 0; k < width; ++k) accessor << (k ? "," : "") << lo[static_cast<size_t>(k)];
      accessor << "],\"max\":[";
      for (int k = 0; k < width; ++k) accessor << (k ? "," : "") << hi[static_cast<size_t>(k)];
      accessor << "]";
    }
    accessor << "}";
    accessors_.push_back(accessor.str());
    return static_cast<int>(accessors_.size()) - 1;
  }
  /// Adds triangle indices; returns their accessor.
  int add_indices(const std::vector<std::uint32_t>& indices) {
    std::ostringstream accessor;
    accessor << "{\"bufferView\":" << add_view(indices, 34963) << ",\"componentType\":5125,\"count\":" << indices.size()
             << ",\"type\":\"SCALAR\"}";
    accessors_.push_back(accessor.str());
    return static_cast<int>(accessors_.size()) - 1;
  }
  std::string& binary() { return binary_; }
  std::string views_json() const { return join(views_); }
  std::string accessors_json() const { return join(accessors_); }

 private:
  template <typename T>
  int add_view(const std::vector<T>& values, int target) {
    std::ostringstream view;
    view << "{\"buffer\":0,\"byteOffset\":" << binary_.size() << ",\"byteLength\":" << sizeof(T) * values.size()
         << ",\"target\":" << target << "}";
    append_values(binary_, values);  // 4-byte values: every view stays 4-byte aligned
    views_.push_back(view.str());
    return static_cast<int>(views_.size()) - 1;
  }
  static std::string join(const std::vector<std::string>& items) {
    std::string out;
    for (const auto& item : items) out += (out.empty() ? "" : ",") + item;
    return out;
  }
  std::string binary_;
  std::vector<std::string> views_, accessors_;
};

std::string attribute_name(const std::string& field) {
  std::string name = "_";
  for (char c : field) name.push_back(std::isalnum(static_cast<unsigned char>(c)) ? static_cast<char>(std::toupper(c)) : '_');
  return name;
}

std::string glb(const Mesh& mesh, const Eigen::VectorXd& values, const std::vector<Index>& flipped,
                const GltfOptions& options) {
  const Index triangles = mesh.element_count(), vertices = mesh.vertex_count();
  const std::pair<double, double> scale =
      colour_range(std::vector<double>(values.data(), values.data() + values.size()), options.low, options.high);
  std::vector<char> is_flipped(static_cast<size_t>(triangles), 0);
  for (Index t : flipped)
    if (t >= 0 && t < triangles) is_flipped[static_cast<size_t>(t)] = 1;
  Eigen::MatrixXd normals = Eigen::MatrixXd::Zero(vertices, 3);
  for (Index t = 0; t < triangles; ++t) {
    const Eigen::Vector3d a = point3(mesh, mesh.elements(t, 0)), b = point3(mesh, mesh.elements(t, 1)),
                          c = point3(mesh, mesh.elements(t, 2));
    const Eigen::Vector3d n = (b - a).cross(c - a);  // |n| = twice the area: area weights
    for (int j = 0; j < 3; ++j) normals.row(mesh.elements(t, j)) += n.transpose();
  }
  const bool with_field = values.size() != 0;
  const Eigen::VectorXd means = with_field ? vertex_means(mesh, values) : Eigen::VectorXd();
  std::vector<float> positions, normal_values, colours, texcoords, field;
  for (Index v = 0; v < vertices; ++v) {
    const Eigen::Vector3d p = point3(mesh, v);
    Eigen::Vector3d n = normals.row(v).transpose();
    n = n.norm() > 0 ? Eigen::Vector3d(n.normalized()) : Eigen::Vector3d::UnitZ();
    std::array<double, 3> colour = {0.85, 0.85, 0.85};
    if (with_field) colour = viridis((means(v) - scale.first) / (scale.second - scale.first));
    for (int k = 0; k < 3; ++k) {
      positions.push_back(static_cast<float>(p(k)));
      normal_values.push_back(static_cast<float>(n(k)));
      colours.push_back(static_cast<float>(colour[static_cast<size_t>(k)]));
    }
    if (mesh.uv.rows() == vertices && mesh.uv.cols() == 2) {
      texcoords.push_back(static_cast<float>(mesh.uv(v, 0)));
      texcoords.push_back(static_cast<float>(1.0 - mesh.uv(v, 1)));
    }
    if (with_field) field.push_back(static_cast<float>(means(v)));
  }
  std::vector<std::uint32_t> kept, red;
  for (Index t = 0; t < triangles; ++t)
    for (int j = 0; j < 3; ++j) (is_flipped[static_cast<size_t>(t)] ? red : kept).push_back(static_cast<std::uint32_t>(mesh.elements(t, j)));

  GlbBuffers buffers;
  std::ostringstream shared;  // the attributes both primitives use
  shared << "\"POSITION\":" << buffers.add_floats(positions, 3, true) << ",\"NORMAL\":" << buffers.add_floats(normal_values, 3);
  if (!texcoords.empty()) shared << ",\"TEXCOORD_0\":" << buffers.add_floats(texcoords, 2);
  if (with_field) shared << ",\"" << attribute_name(options.field_name) << "\":" << buffers.add_floats(field, 1);
  const int colour_accessor = buffers.add_floats(colours, 3);
  std::ostringstream json;
  json << "{\"asset\":{\"version\":\"2.0\",\"generator\":\"sqe\"},\"scene\":0,\"scenes\":[{\"nodes\":[0]}],"
       << "\"nodes\":[{\"mesh\":0}],\"materials\":["
       << "{\"name\":\"field\",\"pbrMetallicRoughness\":{\"baseColorFactor\":[1,1,1,1],\"metallicFactor\":0,"
          "\"roughnessFactor\":0.8},\"doubleSided\":true},"
       << "{\"name\":\"flipped\",\"pbrMetallicRoughness\":{\"baseColorFactor\":[0.9,0.05,0.05,1],\"metallicFactor\":0,"
          "\"roughnessFactor\":0.8},\"doubleSided\":true}],"
       << "\"meshes\":[{\"primitives\":[";
  json << "{\"attributes\":{" << shared.str() << ",\"COLOR_0\":" << colour_accessor << "},\"indices\":"
       << buffers.add_indices(kept) << ",\"material\":0,\"mode\":4}";
  if (!red.empty())
    json << ",{\"attributes\":{" << shared.str() << "},\"indices\":" << buffers.add_indices(red) << ",\"material\":1,\"mode\":4}";
  std::string& binary = buffers.binary();
  json << "]}],\"buffers\":[{\"byteLength\":" << binary.size() << "}],\"bufferViews\":[" << buffers.views_json()
       << "],\"accessors\":[" << buffers.accessors_json() << "]}";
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

void write(OutputFiles* files, const std::string& path, const Mesh& input, const Eigen::VectorXd& input_values,
           const std::vector<Index>& input_flipped, const GltfOptions& options) {
  if (lowercase_extension(path) != "glb") throw InvalidArgument(path + ": glTF output needs the extension .glb");
  if (input.simplex_size() != 3 && !input.is_tetrahedral())
    throw InvalidArgument(path + ": glTF output takes a triangle or tet mesh");
  if (input_values.size() != 0 && input_values.size() != input.element_count())
    throw InvalidArgument(path + ": " + std::to_string(input_values.size()) + " values for " +
                          std::to_string(input.element_count()) + (input.is_tetrahedral() ? " tets" : " triangles"));
  const Mesh* mesh = &input;
  Eigen::VectorXd values = input_values;
  std::vector<Index> flipped = input_flipped;
  BoundarySurface boundary;
  if (input.is_tetrahedral()) {  // the boundary, each face as its tet
    boundary = boundary_surface(input);
    mesh = &boundary.surface;
    if (values.size() != 0) values = per_boundary_face(boundary, input_values);
    std::vector<char> tet_flipped(static_cast<size_t>(input.element_count()), 0);
    for (Index t : input_flipped)
      if (t >= 0 && t < input.element_count()) tet_flipped[static_cast<size_t>(t)] = 1;
    flipped.clear();
    for (Index f = 0; f < boundary.tet.size(); ++f)
      if (tet_flipped[static_cast<size_t>(boundary.tet(f))]) flipped.push_back(f);
  }
  // Positions, normals, colours (12 bytes each), uv and field (8 + 4) per vertex, 12 per triangle.
  if (40.0 * static_cast<double>(mesh->vertex_count()) + 12.0 * static_cast<double>(mesh->element_count()) > 4.0e9)
    throw InvalidArgument(path + ": too large for one glTF buffer (4 GB)");
  const std::string bytes = glb(*mesh, values, flipped, options);
  const auto emit = [&](std::ostream& out) { out.write(bytes.data(), static_cast<std::streamsize>(bytes.size())); };
  if (files) files->write(path, emit);
  else write_file_atomically(path, emit);
}

}  // namespace

Eigen::VectorXd vertex_means(const Mesh& mesh, const Eigen::VectorXd& values) {
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(mesh.vertex_count()), weight = sum;
  for (Index t = 0; t < mesh.element_count(); ++t) {
    const Eigen::Vector3d a = point3(mesh, mesh.elements(t, 0)), b = point3(mesh, mesh.elements(t, 1)),
                          c = point3(mesh, mesh.elements(t, 2));
    const double area = 0.5 * (b - a).cross(c - a).norm();
    for (int j = 0; j < 3; ++j) {
      sum(mesh.elements(t, j)) += area * values(t);
      weight(mesh.elements(t, j)) += area;
    }
  }
  for (Index v = 0; v < sum.size(); ++v) sum(v) = weight(v) > 0 ? sum(v) / weight(v) : 0.0;
  return sum;
}

void write_gltf(const std::string& path, const Mesh& mesh, const Eigen::VectorXd& values, const std::vector<Index>& flipped,
                const GltfOptions& options) {
  write(nullptr, path, mesh, values, flipped, options);
}

void write_gltf(OutputFiles& files, const std::string& path, const Mesh& mesh, const Eigen::VectorXd& values,
                const std::vector<Index>& flipped, const GltfOptions& options) {
  write(&files, path, mesh, values, flipped, options);
}

}  // namespace sqe
