// The .glb writer, read back by an independent reader (tinygltf, Debian's libtinygltf-dev): the
// file parses, has one triangle primitive with 3|T| split vertices, positions equal the mesh's
// corners (as floats), normals are the faces' unit normals, colours are viridis of the field on
// the figures' scale, flipped faces red.
#include <tiny_gltf.h>

#include <Eigen/Geometry>

#include <cstring>

#include "sqe/errors.h"
#include "sqe/render/gltf.h"
#include "sqe/render/render.h"
#include "test_support.h"

namespace sqe {
namespace {

/// Attribute `name` of the first primitive as 3-float rows.
std::vector<Eigen::Vector3f> attribute(const tinygltf::Model& model, const std::string& name) {
  const tinygltf::Primitive& primitive = model.meshes.at(0).primitives.at(0);
  const tinygltf::Accessor& accessor = model.accessors.at(static_cast<size_t>(primitive.attributes.at(name)));
  const tinygltf::BufferView& view = model.bufferViews.at(static_cast<size_t>(accessor.bufferView));
  const std::vector<unsigned char>& data = model.buffers.at(static_cast<size_t>(view.buffer)).data;
  EXPECT_EQ(accessor.componentType, TINYGLTF_COMPONENT_TYPE_FLOAT);
  EXPECT_EQ(accessor.type, TINYGLTF_TYPE_VEC3);
  std::vector<Eigen::Vector3f> rows(accessor.count);
  std::memcpy(rows.data(), data.data() + view.byteOffset + accessor.byteOffset, 12 * accessor.count);
  return rows;
}

TEST(Gltf, AnIndependentReaderReadsPositionsNormalsAndColours) {
  const Mesh sphere = uv_sphere(6, 10, 2.0);
  const Index triangles = sphere.element_count();
  const Eigen::VectorXd values = Eigen::VectorXd::LinSpaced(triangles, 0.0, 1.0);
  const std::string path = test::temp_path("sphere.glb");
  GltfOptions options;
  options.low = 0;
  options.high = 1;
  write_gltf(path, sphere, values, {5}, options);

  tinygltf::TinyGLTF loader;
  tinygltf::Model model;
  std::string error, warning;
  ASSERT_TRUE(loader.LoadBinaryFromFile(&model, &error, &warning, path)) << error;
  EXPECT_TRUE(error.empty()) << error;
  ASSERT_EQ(model.meshes.size(), 1u);
  EXPECT_EQ(model.meshes[0].primitives[0].mode, TINYGLTF_MODE_TRIANGLES);
  const auto positions = attribute(model, "POSITION"), normals = attribute(model, "NORMAL"),
             colours = attribute(model, "COLOR_0");
  ASSERT_EQ(positions.size(), static_cast<size_t>(3 * triangles));
  ASSERT_EQ(normals.size(), positions.size());
  ASSERT_EQ(colours.size(), positions.size());
  for (Index t = 0; t < triangles; ++t) {
    const Eigen::Vector3d a = sphere.vertices.row(sphere.elements(t, 0)), b = sphere.vertices.row(sphere.elements(t, 1)),
                          c = sphere.vertices.row(sphere.elements(t, 2));
    const Eigen::Vector3d n = (b - a).cross(c - a).normalized();
    const auto expected = t == 5 ? std::array<double, 3>{0.9, 0.05, 0.05} : viridis(values(t));
    for (int j = 0; j < 3; ++j) {
      const size_t row = static_cast<size_t>(3 * t + j);
      const Eigen::Vector3f p = sphere.vertices.row(sphere.elements(t, j)).cast<float>();
      EXPECT_EQ(positions[row], p) << t;
      EXPECT_LT((normals[row].cast<double>() - n).norm(), 1e-6) << t;
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(colours[row](k), expected[static_cast<size_t>(k)], 1e-6) << t;
    }
  }
  // POSITION's min and max (required by the format) bound the sphere of radius 2.
  const tinygltf::Accessor& bounds = model.accessors.at(0);
  ASSERT_EQ(bounds.minValues.size(), 3u);
  EXPECT_NEAR(bounds.maxValues[2], 2.0, 1e-6);
  EXPECT_NEAR(bounds.minValues[2], -2.0, 1e-6);
}

TEST(Gltf, RefusesWhatItCannotWrite) {
  const Mesh grid = planar_grid(2, 2);
  EXPECT_THROW(write_gltf(test::temp_path("grid.gltf"), grid), InvalidArgument);  // only binary glTF
  EXPECT_THROW(write_gltf(test::temp_path("grid.glb"), grid, Eigen::VectorXd::Ones(3)), InvalidArgument);
  EXPECT_THROW(write_gltf(test::temp_path("box.glb"), tet_box(1, 1, 1)), InvalidArgument);
  write_gltf(test::temp_path("grid.glb"), grid);  // planar: z = 0
}

}  // namespace
}  // namespace sqe
