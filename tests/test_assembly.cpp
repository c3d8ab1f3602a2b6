// Parallel assembly: shapes, both energy forms, errors, and bit-identical results for 1 and N threads.
#include <cstring>

#include "sqe/assembly.h"
#include "sqe/energies/linear_planar_deformation.h"
#include "sqe/apps/parametrization.h"
#include "sqe/apps/planar_deformation.h"
#include "sqe/energy_minimizer.h"
#include "sqe/errors.h"
#include "sqe/gradient_operator.h"
#include "sqe/energies/arap_parametrization.h"
#include "sqe/energies/spokes_rims_arap.h"
#include "sqe/energies/surface_arap.h"
#include "sqe/energies/surface_geometry.h"
#include "sqe/smoothing_norm.h"
#include "sqe/sparse_products.h"
#include "sqe/mesh_generators.h"
#include "sqe/parallelism.h"
#include "test_support.h"

namespace sqe {
namespace {

/// Per-coordinate gradient energy (eq. 15-16 shape): n = 2, operator G_t, target = a fixed
/// per-triangle gradient for each of d = 3 columns.
class GradientFitEnergy final : public Energy {
 public:
  explicit GradientFitEnergy(Mesh mesh) : mesh_(std::move(mesh)) {}
  const Mesh& mesh() const override { return mesh_; }
  int components() const override { return 2; }
  int coordinates() const override { return 3; }
  EnergyForm form() const override { return EnergyForm::per_coordinate; }
  void local_operator(Index t, LocalMatrix& op) const override { op = element_gradient(mesh_, t); }
  void local_target(Index t, const Eigen::MatrixXd&, LocalMatrix& target) const override {
    target.resize(2, 3);
    target << 1.0 + t, 0.0, -1.0, 0.5, 2.0, 0.25 * t;
  }

 private:
  Mesh mesh_;
};

/// An energy whose operator has the wrong shape on element 3, or NaN on element 5.
class BrokenEnergy final : public Energy {
 public:
  explicit BrokenEnergy(bool nan) : mesh_(planar_grid(3, 3)), nan_(nan) {}
  const Mesh& mesh() const override { return mesh_; }
  int components() const override { return 1; }
  int coordinates() const override { return 1; }
  EnergyForm form() const override { return EnergyForm::per_coordinate; }
  void local_operator(Index t, LocalMatrix& op) const override {
    op = Eigen::RowVector3d(1, 2, 3);
    if (!nan_ && t == 3) op.resize(2, 3);
    if (nan_ && t == 5) op(0, 1) = std::nan("");
  }
  void local_target(Index, const Eigen::MatrixXd&, LocalMatrix& target) const override { target.setZero(1, 1); }

 private:
  Mesh mesh_;
  bool nan_;
};

bool same_bits(const RowMatrix& a, const RowMatrix& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() && a.nonZeros() == b.nonZeros() &&
         std::memcmp(a.valuePtr(), b.valuePtr(), sizeof(double) * a.nonZeros()) == 0 &&
         std::memcmp(a.innerIndexPtr(), b.innerIndexPtr(), sizeof(int) * a.nonZeros()) == 0 &&
         std::memcmp(a.outerIndexPtr(), b.outerIndexPtr(), sizeof(int) * (a.outerSize() + 1)) == 0;
}

bool same_bits(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() && std::memcmp(a.data(), b.data(), sizeof(double) * a.size()) == 0;
}

TEST(Assembly, ElementGradientIsExactOnLinearFunctionsForEveryElementShape) {
  // G_t U_t is the gradient of the linear function with values U_t: exact (to round-off) on
  // planar triangles, tets and surface triangles (there: the gradient's tangential part).
  const Eigen::Vector3d slope(0.7, -1.3, 2.1);
  auto check = [&](const Mesh& mesh) {
    const int m = mesh.dimension(), k = mesh.simplex_size();
    Eigen::Matrix<double, 3, 4> g;
    for (Index t = 0; t < mesh.element_count(); ++t) {
      element_gradient_into(mesh, t, g);
      EXPECT_TRUE(element_gradient(mesh, t) == g.topLeftCorner(m, k)) << t;
      Eigen::VectorXd values(k);
      for (int j = 0; j < k; ++j) values(j) = mesh.vertices.row(mesh.elements(t, j)).dot(slope.head(m).transpose());
      Eigen::VectorXd expected = slope.head(m);
      if (m == 3 && k == 3) {  // surface triangle: remove the normal component
        const Eigen::Vector3d n = triangle_normal(mesh, t);
        expected -= n * n.dot(slope);
      }
      EXPECT_LT((g.topLeftCorner(m, k) * values - expected).norm(), 1e-12 * slope.norm()) << t;
      EXPECT_LT(std::abs(g.topLeftCorner(m, k).rowwise().sum().norm()), 1e-12 * g.norm()) << t;  // constants: no gradient
    }
  };
  check(test::jittered_grid(5, 4));
  check(tet_box(2, 2, 1, 1.0, 0.8, 0.6));
  check(curved_patch(6, 0.4));
  Mesh segments;
  segments.vertices = Eigen::MatrixXd::Zero(2, 3);
  segments.elements = Eigen::MatrixXi::Zero(1, 2);
  EXPECT_THROW(element_gradient(segments, 0), InvalidArgument);
}

TEST(Assembly, CoupledOperatorShapeAndColumns) {
  const AsapEnergy asap(test::jittered_grid(3, 2));
  const RowMatrix E = assemble_operator(asap);
  EXPECT_EQ(E.rows(), 4 * 12);
  EXPECT_EQ(E.cols(), 2 * 12);
  EXPECT_EQ(E.nonZeros(), 4 * 12 * 6);
  // Row block t equals the local operator, columns d*i + c.
  LocalMatrix op;
  asap.local_operator(5, op);
  const Eigen::MatrixXd dense = Eigen::MatrixXd(E);
  for (int a = 0; a < 4; ++a)
    for (int j = 0; j < 3; ++j)
      for (int c = 0; c < 2; ++c) EXPECT_EQ(dense(4 * 5 + a, 2 * asap.mesh().elements(5, j) + c), op(a, 2 * j + c));
}

TEST(Assembly, PerCoordinateOperatorIsTheGradientOperator) {
  const GradientFitEnergy energy(test::jittered_grid(4, 3));
  const RowMatrix E = assemble_operator(energy);
  EXPECT_EQ((Eigen::MatrixXd(E) - Eigen::MatrixXd(gradient_operator(energy.mesh()))).norm(), 0.0);
  const Eigen::MatrixXd c = assemble_target(energy);
  ASSERT_EQ(c.rows(), 2 * energy.mesh().element_count());
  ASSERT_EQ(c.cols(), 3);
  EXPECT_EQ(c(2 * 7, 0), 8.0);
  EXPECT_EQ(c(2 * 7 + 1, 2), 0.25 * 7);
}

TEST(Assembly, BadLocalOperatorsNameTheElement) {
  try {
    assemble_operator(BrokenEnergy(false));
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_STREQ(e.what(), "local operator of element 3 is 2 x 3, expected 1 x 3");
  }
  try {
    assemble_operator(BrokenEnergy(true));
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_STREQ(e.what(), "local operator of element 5 is not finite");
  }
  const AsapEnergy asap(planar_grid(2, 2));
  EXPECT_THROW(assemble_target(asap, Eigen::MatrixXd::Zero(3, 2)), InvalidArgument);
}

TEST(Assembly, BitIdenticalForOneAndManyThreads) {
  const Mesh mesh = test::jittered_grid(120, 90, 4);  // 21600 triangles: many TBB chunks
  const AsapEnergy asap(mesh);
  const GradientFitEnergy fit(mesh);
  SmoothingNormOptions options;
  options.beta = 0.3;
  const SmoothingNorm norm(mesh, options);
  const std::vector<Index> handles = {0, 120, 90 * 121, 90 * 121 + 120};
  Eigen::MatrixXd positions(4, 2);
  positions << 0, 0, 130, 10, -5, 95, 125, 100;

  auto run = [&](int threads) {
    const ThreadLimit limit(threads);
    const RowMatrix E = assemble_operator(asap);
    const RowMatrix G = assemble_operator(fit);
    const Eigen::MatrixXd c = assemble_target(fit);
    const EnergyMinimizer minimizer(asap, norm, {handles, {}, {}}, SolverOptions{});
    const MinimizerResult result = minimizer.solve(positions);
    return std::make_tuple(E, G, c, result.positions);
  };
  const auto [E1, G1, c1, u1] = run(1);
  for (int threads : {2, 8}) {
    const auto [En, Gn, cn, un] = run(threads);
    EXPECT_TRUE(same_bits(E1, En)) << threads << " threads";
    EXPECT_TRUE(same_bits(G1, Gn)) << threads << " threads";
    EXPECT_TRUE(same_bits(c1, cn)) << threads << " threads";
    EXPECT_TRUE(same_bits(u1, un)) << threads << " threads";
  }
}

TEST(Assembly, TargetsWithResidualNormsAreTheSeparatePassesBitForBit) {
  // The local step's energy (one pass: each site's residual while its target is at hand) must
  // be the separate passes' to the bit: coupled (1 column), per-coordinate with 2 and 3
  // columns, and an energy with a per-vertex target cache (spokes and rims).
  const Mesh plane = test::jittered_grid(30, 20, 8);
  const Mesh patch = curved_patch(24, 0.6);
  const AsapEnergy asap(plane);
  const ArapParametrizationEnergy param(patch);
  const SurfaceArapEnergy surface(patch);
  const SpokesAndRimsArapEnergy spokes(patch);
  Eigen::MatrixXd uv = patch.vertices.leftCols(2);
  uv += 0.05 * test::random_matrix(patch.vertex_count(), 2, 21u);
  const Eigen::MatrixXd bent = patch.vertices + 0.05 * test::random_matrix(patch.vertex_count(), 3, 22u);
  const Eigen::MatrixXd moved = plane.vertices + 0.1 * test::random_matrix(plane.vertex_count(), 2, 23u);
  const std::vector<std::pair<const Energy*, Eigen::MatrixXd>> cases = {
      {&asap, moved}, {&param, uv}, {&surface, bent}, {&spokes, bent}};
  for (const auto& [energy, state] : cases) {
    const RowMatrix E = assemble_operator(*energy);
    const Eigen::MatrixXd unknowns = unknowns_from_positions(*energy, state);
    const Eigen::VectorXd weights = test::random_matrix(energy->site_count(), 1, 24u).cwiseAbs();
    Eigen::VectorXd site_norms;
    const Eigen::MatrixXd c = assemble_target_and_residual_norms(*energy, state, E, unknowns, weights, site_norms);
    const Eigen::MatrixXd expected_c = assemble_target(*energy, state);
    EXPECT_TRUE(c == expected_c) << energy->components();
    const Eigen::VectorXd expected = weighted_residual_block_norms(E, unknowns, expected_c, weights, energy->components());
    EXPECT_TRUE(site_norms == expected) << energy->components();
    EXPECT_GT(site_norms.sum(), 0.0);
    EXPECT_THROW(assemble_target_and_residual_norms(*energy, state, E, unknowns, weights.head(3), site_norms),
                 InvalidArgument);
    EXPECT_THROW(assemble_target_and_residual_norms(*energy, state, E, unknowns.topRows(3), weights, site_norms),
                 InvalidArgument);
  }
}

TEST(Assembly, ArapAndParametrisationAreBitIdenticalForOneAndManyThreads) {
  const Mesh mesh = test::jittered_grid(60, 40, 5);
  HandleSet handles;
  handles.vertices = {0, 60, 40 * 61, 40 * 61 + 60};
  handles.positions.resize(4, 2);
  handles.positions << 0, 0, 55, 20, -10, 40, 50, 55;
  const Mesh patch = curved_patch(40, 0.7);
  auto run = [&](int threads) {
    const ThreadLimit limit(threads);
    PlanarDeformOptions options;
    options.energy = "arap";
    options.norm.beta = 0.3;
    options.iteration.iterations = 10;
    ParametrizeOptions uv;
    uv.method = ParametrizeMethod::arap;
    uv.norm.beta = 0.2;
    uv.iteration.iterations = 5;
    return std::make_pair(deform_planar(mesh, handles, options).result.positions, parametrize(patch, nullptr, uv).uv);
  };
  const auto one = run(1);
  const auto many = run(2);
  EXPECT_TRUE(same_bits(one.first, many.first));
  EXPECT_TRUE(same_bits(one.second, many.second));
}

}  // namespace
}  // namespace sqe
