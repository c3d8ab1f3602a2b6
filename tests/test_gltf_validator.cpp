// The Khronos glTF validator (npm gltf-validator) on the .glb files sqe writes: a planar result, a
// surface, a tet mesh's boundary and a parametrisation (TEXCOORD_0), each with a field and a
// flipped element. Any error fails the test. The validator is installed into the build folder by
// scripts/install-gltf-validator.sh when it is not there; without node, npm or the registry the
// test is skipped, saying why.
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "sqe/render/gltf.h"
#include "test_support.h"

namespace sqe {
namespace {

std::string run(const std::string& command, int& status) {
  std::string out;
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (!pipe) {
    status = -1;
    return out;
  }
  char buffer[4096];
  while (fgets(buffer, sizeof buffer, pipe)) out += buffer;
  status = pclose(pipe);
  return out;
}

TEST(GltfValidator, WhatSqeWritesHasNoErrors) {
  if (std::system("node --version > /dev/null 2>&1") != 0) GTEST_SKIP() << "node is absent; skipping the glTF validator";
  const char* given = std::getenv("SQE_GLTF_VALIDATOR_DIR");
  const std::string prefix = given ? given : SQE_GLTF_VALIDATOR_DIR;
  if (!std::filesystem::exists(prefix + "/node_modules/gltf-validator/package.json")) {
    int status = 0;
    const std::string log = run(std::string(SQE_SOURCE_DIR) + "/scripts/install-gltf-validator.sh '" + prefix + "'", status);
    if (status != 0) GTEST_SKIP() << "gltf-validator (npm) could not be installed into " << prefix << "; skipping:\n" << log;
  }
  std::vector<std::string> files;
  auto add = [&](const std::string& name, const Mesh& mesh, const std::string& field) {
    const std::string path = test::temp_path(name);
    const Eigen::VectorXd values = Eigen::VectorXd::LinSpaced(mesh.element_count(), 0.5, 3.0);
    GltfOptions options;
    options.field_name = field;
    write_gltf(path, mesh, values, {1}, options);
    files.push_back(path);
  };
  add("planar.glb", test::jittered_grid(4, 3), "energy");
  add("surface.glb", uv_sphere(6, 10, 1.5), "energy");
  add("tets.glb", tet_box(3, 2, 2), "isometric");
  Mesh parametrised = uv_sphere(6, 10, 1.0);
  parametrised.uv = parametrised.vertices.leftCols(2);
  add("parametrisation.glb", parametrised, "conformal");
  std::string command = "node " + std::string(SQE_SOURCE_DIR) + "/tests/tools/validate_gltf.js '" + prefix + "'";
  for (const auto& f : files) command += " '" + f + "'";
  int status = 0;
  const std::string report = run(command, status);
  ASSERT_EQ(status, 0) << report;
  for (const char* name : {"planar.glb", "surface.glb", "tets.glb", "parametrisation.glb"})
    EXPECT_NE(report.find(std::string(name) + ": errors 0 "), std::string::npos) << report;
  std::printf("%s", report.c_str());
}

}  // namespace
}  // namespace sqe
