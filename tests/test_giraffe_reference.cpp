// ASAP and LARAP on the paper authors' giraffe reproduce the solutions of their MATLAB code
// (../shared/data/reference/giraffe, computed with elimination and Cholesky, no scale
// normalisation) to 1e-8 relative to the mesh's size.
#include <fstream>
#include <sstream>

#include "sqe/energies/linear_planar_deformation.h"
#include "sqe/energy_minimizer.h"
#include "sqe/mesh_io.h"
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
  const double beta = std::stod(beta_text);
  SmoothingNormOptions norm_options;
  norm_options.beta = beta;
  const SmoothingNorm norm(mesh, norm_options);
  std::unique_ptr<Energy> energy;
  if (energy_name == "asap") energy = std::make_unique<AsapEnergy>(mesh);
  else energy = std::make_unique<LarapEnergy>(mesh);
  const EnergyMinimizer minimizer(*energy, norm, {handles.vertices, {}, {}}, SolverOptions{});
  const MinimizerResult result = minimizer.solve(handles.positions);
  ASSERT_TRUE(result.status.success) << result.status.message;
  const Eigen::MatrixXd expected = read_positions(ref + "beta" + beta_text + "-" + energy_name + ".txt", mesh.vertex_count());
  const double size = bounding_box_diagonal(mesh.vertices);
  const double error = (result.positions - expected).rowwise().norm().maxCoeff() / size;
  EXPECT_LT(error, 1e-8) << energy_name << " beta " << beta_text;
}

INSTANTIATE_TEST_SUITE_P(AsapAndLarap, GiraffeReference,
                         ::testing::Combine(::testing::Values("asap", "larap"),
                                            ::testing::Values("0", "0.2", "0.33", "0.4")));

}  // namespace
}  // namespace sqe
