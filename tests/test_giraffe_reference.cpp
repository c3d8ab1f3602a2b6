// ASAP, LARAP and ARAP on the paper authors' giraffe reproduce the solutions of their MATLAB code
// (../shared/data/reference/giraffe, computed with elimination and Cholesky, no scale
// normalisation) to 1e-8 relative to the mesh's size. Their ARAP counts 15 iterations, the first
// being the ASAP solution of the same beta: here, an ASAP start and 14 local/global steps.
#include <fstream>
#include <sstream>

#include "sqe/apps/planar_deformation.h"
#include "sqe/energy_minimizer.h"
#include "sqe/io/mesh_io.h"
#include "sqe/mesh_validation.h"
#include "test_support.h"

namespace sqe {
namespace {

struct Handles {
  std::vector<Index> vertices;
  Eigen::MatrixXd positions;
};

Handles read_reference_handles(const std::string& path) {
  std::ifstream in(path);
  Handles h;
  std::vector<std::array<double, 2>> p;
  Index v;
  double x, y;
  while (in >> v >> x >> y) {
    h.vertices.push_back(v);
    p.push_back({x, y});
  }
  h.positions.resize(static_cast<Index>(p.size()), 2);
  for (size_t i = 0; i < p.size(); ++i) h.positions.row(static_cast<Index>(i)) << p[i][0], p[i][1];
  return h;
}

Eigen::MatrixXd read_positions(const std::string& path, Index rows) {
  std::ifstream in(path);
  Eigen::MatrixXd p(rows, 2);
  for (Index i = 0; i < rows; ++i) in >> p(i, 0) >> p(i, 1);
  EXPECT_TRUE(static_cast<bool>(in)) << path;
  return p;
}

class GiraffeReference : public ::testing::TestWithParam<std::tuple<std::string, std::string>> {};

TEST_P(GiraffeReference, ReproducesAuthorsSolution) {
  const auto [energy_name, beta_text] = GetParam();
  SQE_REQUIRE_DATA_FILE(mesh_path, "public/planar_giraffe.off");
  const std::string ref = test::data_dir() + "/reference/giraffe/";
  const Mesh mesh = to_planar(read_mesh(mesh_path).mesh);
  validate_mesh(mesh, mesh_path);
  const Handles handles = read_reference_handles(ref + "handles.txt");
  PlanarDeformOptions options;
  options.energy = energy_name;
  options.norm.beta = std::stod(beta_text);
  options.init = ArapStart::asap;
  options.iteration.iterations = 14;
  const PlanarDeformResult deformed = deform_planar(mesh, {handles.vertices, handles.positions}, options);
  const MinimizerResult& result = deformed.result;
  EXPECT_TRUE(deformed.flipped.empty());
  EXPECT_EQ(deformed.factorizations, 1);
  const Eigen::MatrixXd expected = read_positions(ref + "beta" + beta_text + "-" + energy_name + ".txt", mesh.vertex_count());
  const double size = bounding_box_diagonal(mesh.vertices);
  const double error = (result.positions - expected).rowwise().norm().maxCoeff() / size;
  EXPECT_LT(error, 1e-8) << energy_name << " beta " << beta_text;
}

INSTANTIATE_TEST_SUITE_P(AsapLarapArap, GiraffeReference,
                         ::testing::Combine(::testing::Values("asap", "larap", "arap"),
                                            ::testing::Values("0", "0.2", "0.33", "0.4")));

}  // namespace
}  // namespace sqe
