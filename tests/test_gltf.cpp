// The .glb writer, read back by an independent reader (tinygltf, Debian's libtinygltf-dev): the
// file parses, positions are the mesh's vertices (as floats) once each, indices its triangles
// (flipped ones in a second, red primitive), normals unit and outward, the field a vertex
// attribute (area-weighted means) and its viridis colours, uv TEXCOORD_0, tets their boundary.
#include <tiny_gltf.h>

#include <Eigen/Geometry>

#include <cstdint>
#include <cstring>

#include "sqe/boundary_surface.h"

#include "sqe/errors.h"
#include "sqe/render/gltf.h"
#include "sqe/render/render.h"
#include "test_support.h"

namespace sqe {
namespace {

/// Attribute `name` of primitive `p` as rows of `width` floats.
std::vector<std::vector<float>> attribute(const tinygltf::Model& model, const std::string& name, int width, size_t p = 0) {
  const tinygltf::Primitive& primitive = model.meshes.at(0).primitives.at(p);
  const tinygltf::Accessor& accessor = model.accessors.at(static_cast<size_t>(primitive.attributes.at(name)));
  const tinygltf::BufferView& view = model.bufferViews.at(static_cast<size_t>(accessor.bufferView));
  const std::vector<unsigned char>& data = model.buffers.at(static_cast<size_t>(view.buffer)).data;
  EXPECT_EQ(accessor.componentType, TINYGLTF_COMPONENT_TYPE_FLOAT);
  EXPECT_EQ(accessor.type, width == 1 ? TINYGLTF_TYPE_SCALAR : width == 2 ? TINYGLTF_TYPE_VEC2 : TINYGLTF_TYPE_VEC3);
  std::vector<std::vector<float>> rows(accessor.count, std::vector<float>(static_cast<size_t>(width)));
  for (size_t r = 0; r < accessor.count; ++r)
    std::memcpy(rows[r].data(), data.data() + view.byteOffset + accessor.byteOffset + 4 * width * r, 4 * width);
  return rows;
}

std::vector<std::uint32_t> indices(const tinygltf::Model& model, size_t p) {
  const tinygltf::Accessor& accessor = model.accessors.at(static_cast<size_t>(model.meshes.at(0).primitives.at(p).indices));
  const tinygltf::BufferView& view = model.bufferViews.at(static_cast<size_t>(accessor.bufferView));
  EXPECT_EQ(accessor.componentType, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT);
  std::vector<std::uint32_t> out(accessor.count);
  std::memcpy(out.data(), model.buffers.at(0).data.data() + view.byteOffset + accessor.byteOffset, 4 * accessor.count);
  return out;
}

tinygltf::Model load(const std::string& path) {
  tinygltf::TinyGLTF loader;
  tinygltf::Model model;
  std::string error, warning;
  EXPECT_TRUE(loader.LoadBinaryFromFile(&model, &error, &warning, path)) << error;
  EXPECT_TRUE(error.empty()) << error;
  return model;
}

TEST(Gltf, AnIndependentReaderReadsIndexedPositionsNormalsFieldAndColours) {
  const Mesh sphere = uv_sphere(6, 10, 2.0);
  const Index triangles = sphere.element_count();
  const Eigen::VectorXd values = Eigen::VectorXd::LinSpaced(triangles, 0.0, 1.0);
  const std::string path = test::temp_path("sphere.glb");
  GltfOptions options;
  options.low = 0;
  options.high = 1;
  write_gltf(path, sphere, values, {5}, options);
  const tinygltf::Model model = load(path);
  ASSERT_EQ(model.meshes.size(), 1u);
  ASSERT_EQ(model.meshes[0].primitives.size(), 2u);  // the flipped triangle in a red primitive of its own
  EXPECT_EQ(model.materials.at(1).pbrMetallicRoughness.baseColorFactor[0], 0.9);
  const auto positions = attribute(model, "POSITION", 3), normals = attribute(model, "NORMAL", 3),
             colours = attribute(model, "COLOR_0", 3), energy = attribute(model, "_ENERGY", 1);
  ASSERT_EQ(positions.size(), static_cast<size_t>(sphere.vertex_count()));  // each vertex once
  ASSERT_EQ(normals.size(), positions.size());
  const Eigen::VectorXd means = vertex_means(sphere, values);
  for (Index v = 0; v < sphere.vertex_count(); ++v) {
    for (int k = 0; k < 3; ++k) EXPECT_EQ(positions[v][k], static_cast<float>(sphere.vertices(v, k)));
    // On a sphere centred at the origin, area-weighted normals point nearly outward.
    const Eigen::Vector3d n(normals[v][0], normals[v][1], normals[v][2]);
    EXPECT_NEAR(n.norm(), 1.0, 1e-6);
    EXPECT_GT(n.dot(sphere.vertices.row(v).normalized()), 0.9) << v;
    EXPECT_FLOAT_EQ(energy[v][0], static_cast<float>(means(v)));
    const auto expected = viridis(means(v));
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(colours[v][k], expected[static_cast<size_t>(k)], 1e-6) << v;
  }
  // The two primitives' indices are the triangles, the flipped one (5) in the second.
  const auto kept = indices(model, 0), red = indices(model, 1);
  ASSERT_EQ(kept.size(), static_cast<size_t>(3 * (triangles - 1)));
  ASSERT_EQ(red.size(), 3u);
  for (int j = 0; j < 3; ++j) EXPECT_EQ(red[j], static_cast<std::uint32_t>(sphere.elements(5, j)));
  for (Index t = 0, row = 0; t < triangles; ++t) {
    if (t == 5) continue;
    for (int j = 0; j < 3; ++j) EXPECT_EQ(kept[static_cast<size_t>(3 * row + j)], static_cast<std::uint32_t>(sphere.elements(t, j)));
    ++row;
  }
  // POSITION's min and max (required by the format) bound the sphere of radius 2.
  const tinygltf::Accessor& bounds = model.accessors.at(0);
  ASSERT_EQ(bounds.minValues.size(), 3u);
  EXPECT_NEAR(bounds.maxValues[2], 2.0, 1e-6);
  EXPECT_NEAR(bounds.minValues[2], -2.0, 1e-6);
}

TEST(Gltf, ParametrisationsCarryTexcoordAndTetsTheirBoundary) {
  Mesh disk = planar_grid(3, 3);
  disk.uv = disk.vertices / 2.0;
  const std::string textured = test::temp_path("uv.glb");
  write_gltf(textured, disk);
  const auto uv = attribute(load(textured), "TEXCOORD_0", 2);
  ASSERT_EQ(uv.size(), static_cast<size_t>(disk.vertex_count()));
  for (Index v = 0; v < disk.vertex_count(); ++v) {
    EXPECT_EQ(uv[v][0], static_cast<float>(disk.uv(v, 0)));
    EXPECT_EQ(uv[v][1], static_cast<float>(1.0 - disk.uv(v, 1)));  // glTF's texture origin is the top left
  }
  const Mesh box = tet_box(2, 2, 2);
  const Eigen::VectorXd per_tet = Eigen::VectorXd::LinSpaced(box.element_count(), 1.0, 2.0);
  const std::string tets = test::temp_path("box.glb");
  GltfOptions options;
  options.field_name = "isometric";
  write_gltf(tets, box, per_tet, {0}, options);
  const tinygltf::Model model = load(tets);
  const BoundarySurface boundary = boundary_surface(box);
  EXPECT_EQ(attribute(model, "POSITION", 3).size(), static_cast<size_t>(boundary.surface.vertex_count()));
  EXPECT_EQ(attribute(model, "_ISOMETRIC", 1).size(), static_cast<size_t>(boundary.surface.vertex_count()));
  size_t faces_of_tet0 = 0;
  for (Index f = 0; f < boundary.tet.size(); ++f) faces_of_tet0 += boundary.tet(f) == 0;
  ASSERT_GT(faces_of_tet0, 0u);
  EXPECT_EQ(indices(model, 1).size(), 3 * faces_of_tet0);  // tet 0's boundary faces are red
}

TEST(Gltf, RefusesWhatItCannotWrite) {
  const Mesh grid = planar_grid(2, 2);
  EXPECT_THROW(write_gltf(test::temp_path("grid.gltf"), grid), InvalidArgument);  // only binary glTF
  EXPECT_THROW(write_gltf(test::temp_path("grid.glb"), grid, Eigen::VectorXd::Ones(3)), InvalidArgument);
  EXPECT_THROW(write_gltf(test::temp_path("box.glb"), tet_box(1, 1, 1), Eigen::VectorXd::Ones(2)), InvalidArgument);
  write_gltf(test::temp_path("grid.glb"), grid);  // planar: z = 0
}

}  // namespace
}  // namespace sqe
