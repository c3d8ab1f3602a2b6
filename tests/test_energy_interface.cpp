// The Energy/Norm contract: piecewise-linear (per-vertex) energies end to end under
// PiecewiseLinearSmoothingNorm, norms of another mesh or discretisation refused, temporaries that
// would dangle refused at compile time, and constraint sets that leave the kernel free refused
// by every backend alike.
#include <Eigen/Dense>
#include <type_traits>

#include "sqe/energies/linear_planar_deformation.h"
#include "sqe/energy_minimizer.h"
#include "sqe/errors.h"
#include "sqe/gradient_operator.h"
#include "sqe/local_energy.h"
#include "sqe/piecewise_linear_norm.h"
#include "sqe/topology.h"
#include "test_residual_energies.h"
#include "test_support.h"

namespace sqe {
namespace {

// Binding a temporary energy or norm must not compile; lvalues must.
static_assert(!std::is_constructible_v<EnergyMinimizer, AsapEnergy, SmoothingNorm, VertexConstraints>);
static_assert(!std::is_constructible_v<EnergyMinimizer, const AsapEnergy&, SmoothingNorm, VertexConstraints>);
static_assert(!std::is_constructible_v<EnergyMinimizer, AsapEnergy, const SmoothingNorm&, VertexConstraints>);
static_assert(std::is_constructible_v<EnergyMinimizer, const AsapEnergy&, const SmoothingNorm&, VertexConstraints>);
static_assert(!std::is_constructible_v<QuadraticProblem, RowMatrix, const SmoothingNorm&, Constraints>);
static_assert(!std::is_constructible_v<QuadraticProblem, const RowMatrix&, SmoothingNorm, Constraints>);

/// Per-vertex displacement fit (sec. 4.2): e_i = u_i - g(x_i), n = 2 nodal components, coupled
/// with d = 2; g(x, y) = (x + 0.3 y^2, y - 0.2 x y).
class NodalFit final : public Energy {
 public:
  explicit NodalFit(Mesh mesh) : mesh_(std::move(mesh)) {}
  const Mesh& mesh() const override { return mesh_; }
  int components() const override { return 2; }
  int coordinates() const override { return 2; }
  EnergyForm form() const override { return EnergyForm::coupled; }
  Discretization discretization() const override { return Discretization::piecewise_linear; }
  void local_operator(Index, LocalMatrix& op) const override { op = Eigen::Matrix2d::Identity(); }
  void local_target(Index i, const Eigen::MatrixXd&, LocalMatrix& target) const override {
    target = goal(mesh_.vertices.row(i).transpose());
  }
  static Eigen::Vector2d goal(const Eigen::Vector2d& p) {
    return {p.x() + 0.3 * p.y() * p.y(), p.y() - 0.2 * p.x() * p.y()};
  }

 private:
  Mesh mesh_;
};

/// Per-vertex umbrella residual e_i = u_i - mean of the 1-ring (per-coordinate, d = 1): a stencil
/// of variable width.
class Umbrella final : public Energy {
 public:
  explicit Umbrella(Mesh mesh) : mesh_(std::move(mesh)), rings_(mesh_.vertex_count()) {
    for (Index t = 0; t < mesh_.element_count(); ++t)
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) {
          const Index i = mesh_.elements(t, a), j = mesh_.elements(t, b);
          if (i != j && std::find(rings_[i].begin(), rings_[i].end(), j) == rings_[i].end()) rings_[i].push_back(j);
        }
  }
  const Mesh& mesh() const override { return mesh_; }
  int components() const override { return 1; }
  int coordinates() const override { return 1; }
  EnergyForm form() const override { return EnergyForm::per_coordinate; }
  Discretization discretization() const override { return Discretization::piecewise_linear; }
  void stencil(Index i, Stencil& s) const override {
    s.size = 0;
    s.push_back(i);
    for (Index j : rings_[i]) s.push_back(j);
  }
  void local_operator(Index i, LocalMatrix& op) const override {
    const int k = static_cast<int>(rings_[i].size());
    op.setConstant(1, k + 1, -1.0 / k);
    op(0, 0) = 1.0;
  }
  void local_target(Index, const Eigen::MatrixXd&, LocalMatrix& target) const override { target.setZero(1, 1); }
  const std::vector<std::vector<Index>>& rings() const { return rings_; }

 private:
  Mesh mesh_;
  std::vector<std::vector<Index>> rings_;
};

std::vector<Index> boundary_vertices(const Mesh& mesh) {
  std::vector<Index> out;
  for (const auto& loop : boundary_loops(mesh)) out.insert(out.end(), loop.begin(), loop.end());
  return out;
}

/// Per-coordinate residual with a target: Poisson towards a constant gradient g per column.
class ResidualPoisson final : public ResidualEnergy<ResidualPoisson, 2, 3, 2, EnergyForm::per_coordinate> {
 public:
  explicit ResidualPoisson(Mesh mesh) : ResidualEnergy(std::move(mesh)), gradients_(mesh_) {}
  template <class T>
  void residual(Index t, const Eigen::Matrix<T, 3, 2>& U, const Eigen::MatrixXd&, Eigen::Matrix<T, 2, 2>& r) const {
    Eigen::Matrix2d goal;
    goal << 1.0, 0.5, -2.0, 3.0;
    r = gradients_.fixed<2, 3>(t).cast<T>() * U - goal.cast<T>();
  }

 private:
  ElementGradients gradients_;
};

TEST(EnergyInterface, AutomaticDifferentiationGivesTheHandWrittenOperator) {
  const Mesh mesh = test::jittered_grid(7, 5, 9);
  const RowMatrix expected = assemble_operator(AsapEnergy(mesh));
  const RowMatrix derived = assemble_operator(test::ResidualAsap(mesh));
  ASSERT_EQ(derived.rows(), expected.rows());
  ASSERT_EQ(derived.cols(), expected.cols());
  const double scale = Eigen::MatrixXd(expected).cwiseAbs().maxCoeff();
  EXPECT_LT((Eigen::MatrixXd(derived) - Eigen::MatrixXd(expected)).cwiseAbs().maxCoeff(), 1e-14 * scale);
  EXPECT_EQ(assemble_target(test::ResidualAsap(mesh)).norm(), 0.0);

  // Per-coordinate: the operator is G_t for each column, the target the goal gradient.
  const ResidualPoisson poisson(mesh);
  const RowMatrix G = assemble_operator(poisson);
  EXPECT_LT((Eigen::MatrixXd(G) - Eigen::MatrixXd(gradient_operator(mesh))).cwiseAbs().maxCoeff(), 1e-13 * scale);
  const Eigen::MatrixXd c = assemble_target(poisson);
  ASSERT_EQ(c.cols(), 2);
  EXPECT_EQ(c(0, 0), 1.0);
  EXPECT_EQ(c(1, 1), 3.0);
  EXPECT_EQ(c(2 * 5 + 1, 0), -2.0);
  // A linear function with that gradient has zero energy: it is reproduced exactly.
  const SmoothingNorm norm(mesh, {0.3});
  const EnergyMinimizer minimizer(poisson, norm, VertexConstraints::hard({0}), parse_solver_config("ldlt"));
  const Eigen::Vector2d p0 = mesh.vertices.row(0).transpose();
  Eigen::MatrixXd at0(1, 2);
  at0 << 0.0, 0.0;
  const MinimizerResult r = minimizer.solve(at0);
  ASSERT_TRUE(r.status.success);
  for (Index v = 0; v < mesh.vertex_count(); ++v) {
    const Eigen::Vector2d d = mesh.vertices.row(v).transpose() - p0;
    EXPECT_NEAR(r.positions(v, 0), d.x() * 1.0 + d.y() * -2.0, 1e-9);
    EXPECT_NEAR(r.positions(v, 1), d.x() * 0.5 + d.y() * 3.0, 1e-9);
  }
}

TEST(EnergyInterface, VariableStencilsAssembleTheirRows) {
  const Mesh mesh = test::jittered_grid(6, 5, 3);
  const Umbrella umbrella(mesh);
  const RowMatrix E = assemble_operator(umbrella);
  ASSERT_EQ(E.rows(), mesh.vertex_count());
  for (Index i = 0; i < mesh.vertex_count(); ++i) {
    const double k = static_cast<double>(umbrella.rings()[i].size());
    EXPECT_EQ(E.coeff(i, i), 1.0);
    for (Index j : umbrella.rings()[i]) EXPECT_EQ(E.coeff(i, j), -1.0 / k);
    EXPECT_EQ(E.row(i).nonZeros(), static_cast<Index>(k + 1));
  }
}

TEST(EnergyInterface, PiecewiseLinearEnergySolvesUnderItsNormWithEveryBackend) {
  const Mesh mesh = test::jittered_grid(8, 6, 5);
  const NodalFit fit(mesh);
  const PiecewiseLinearSmoothingNorm norm(mesh, 0.3);
  // Boundary held at the goal moved up by 0.5: the free vertices cannot fit g and the
  // regularised norm decides how the mismatch spreads.
  const std::vector<Index> boundary = boundary_vertices(mesh);
  Eigen::MatrixXd held(boundary.size(), 2);
  for (size_t h = 0; h < boundary.size(); ++h)
    held.row(static_cast<Index>(h)) = NodalFit::goal(mesh.vertices.row(boundary[h]).transpose()).transpose() +
                                      Eigen::RowVector2d(0.0, 0.5);

  // Independent dense solution: minimise (u - c)^T W (u - c) over the free unknowns.
  const Eigen::MatrixXd W = Eigen::MatrixXd(norm.matrix(2));
  Eigen::VectorXd c(2 * mesh.vertex_count());
  for (Index i = 0; i < mesh.vertex_count(); ++i) c.segment<2>(2 * i) = NodalFit::goal(mesh.vertices.row(i).transpose());
  std::vector<bool> fixed(c.size(), false);
  Eigen::VectorXd u = c;
  for (size_t h = 0; h < boundary.size(); ++h)
    for (int a = 0; a < 2; ++a) {
      fixed[2 * boundary[h] + a] = true;
      u(2 * boundary[h] + a) = held(static_cast<Index>(h), a);
    }
  std::vector<Index> free;
  for (Index k = 0; k < c.size(); ++k)
    if (!fixed[k]) free.push_back(k);
  Eigen::MatrixXd Wff(free.size(), free.size());
  Eigen::VectorXd rhs(free.size());
  const Eigen::VectorXd Wr = W * (u - c);  // with the free part of u - c zero
  for (size_t a = 0; a < free.size(); ++a) {
    rhs(a) = -Wr(free[a]);
    for (size_t b = 0; b < free.size(); ++b) Wff(a, b) = W(free[a], free[b]);
  }
  const Eigen::VectorXd delta = Wff.ldlt().solve(rhs);
  for (size_t a = 0; a < free.size(); ++a) u(free[a]) = c(free[a]) + delta(a);

  double E_P = -1;
  for (const char* solver : {"ldlt", "cholmod", "cg"}) {
    const EnergyMinimizer minimizer(fit, norm, VertexConstraints::hard(boundary), parse_solver_config(solver));
    const MinimizerResult r = minimizer.solve(held);
    ASSERT_TRUE(r.status.success) << solver << ": " << r.status.message;
    double error = 0;
    for (Index i = 0; i < mesh.vertex_count(); ++i)
      error = std::max(error, (r.positions.row(i).transpose() - u.segment<2>(2 * i)).norm());
    EXPECT_LT(error, 1e-8) << solver;
    EXPECT_NEAR(r.energy, (1 - 0.3) * r.integral_energy + 0.3 * r.variation_energy, 1e-12 * r.energy) << solver;
    EXPECT_NEAR(r.element_energy.sum(), r.integral_energy, 1e-12 * r.integral_energy) << solver;
    EXPECT_EQ(r.element_energy.size(), mesh.vertex_count());
    if (E_P < 0) E_P = r.integral_energy;
    EXPECT_NEAR(r.integral_energy, E_P, 1e-8 * E_P) << solver;
  }
}

TEST(EnergyInterface, ZeroEnergySolutionOfAPiecewiseLinearEnergyStaysZeroForAnyBeta) {
  const Mesh mesh = test::jittered_grid(6, 6, 7);
  const NodalFit fit(mesh);
  const std::vector<Index> boundary = boundary_vertices(mesh);
  Eigen::MatrixXd held(boundary.size(), 2);
  for (size_t h = 0; h < boundary.size(); ++h)
    held.row(static_cast<Index>(h)) = NodalFit::goal(mesh.vertices.row(boundary[h]).transpose()).transpose();
  for (double beta : {0.0, 0.5, 0.9}) {
    const PiecewiseLinearSmoothingNorm norm(mesh, beta);
    const EnergyMinimizer minimizer(fit, norm, VertexConstraints::hard(boundary), parse_solver_config("ldlt"));
    const MinimizerResult r = minimizer.solve(held);
    ASSERT_TRUE(r.status.success);
    EXPECT_LT(r.energy, 1e-24) << "beta " << beta;
  }
}

TEST(EnergyInterface, RefusesANormOfAnotherDiscretisationOrMesh) {
  const Mesh mesh = test::jittered_grid(5, 4, 1);
  const Mesh other = test::jittered_grid(5, 4, 2);  // same sizes, other vertices
  const AsapEnergy asap(mesh);
  const NodalFit fit(mesh);
  const std::vector<Index> handles{0, 29};
  try {
    const PiecewiseLinearSmoothingNorm linear(mesh, 0.2);
    const EnergyMinimizer minimizer(asap, linear, VertexConstraints::hard(handles));
    FAIL() << "a piecewise-linear norm for a per-element energy was accepted";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("the energy is piecewise-constant but the norm is piecewise-linear"),
              std::string::npos)
        << e.what();
  }
  try {
    const SmoothingNorm constant(mesh, {0.2});
    const EnergyMinimizer minimizer(fit, constant, VertexConstraints::hard(handles));
    FAIL() << "a piecewise-constant norm for a per-vertex energy was accepted";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("piecewise-linear but the norm is piecewise-constant"), std::string::npos);
  }
  try {
    const SmoothingNorm elsewhere(other, {0.2});
    const EnergyMinimizer minimizer(asap, elsewhere, VertexConstraints::hard(handles));
    FAIL() << "a norm of another mesh with the same element count was accepted";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("built on another mesh"), std::string::npos) << e.what();
  }
}

TEST(EnergyInterface, OneHandleLeavesLarapsRotationFreeForEveryBackend) {
  const Mesh mesh = test::jittered_grid(6, 4, 4);
  const LarapEnergy larap(mesh);
  const SmoothingNorm norm(mesh, {0.2});
  std::string first_message;
  for (const char* solver : {"ldlt", "cholmod", "cg"}) {
    try {
      const EnergyMinimizer minimizer(larap, norm, VertexConstraints::hard({3}), parse_solver_config(solver));
      FAIL() << solver << " accepted one handle for LARAP";
    } catch (const InvalidArgument& e) {
      if (first_message.empty()) first_message = e.what();
      EXPECT_EQ(first_message, e.what()) << solver;
      EXPECT_NE(std::string(e.what()).find("has 1 constrained vertices, the energy needs 2"), std::string::npos)
          << e.what();
    }
  }
  // Two distinct handles fix it, with every backend.
  for (const char* solver : {"ldlt", "cholmod", "cg"}) {
    const EnergyMinimizer minimizer(larap, norm, VertexConstraints::hard({3, 30}), parse_solver_config(solver));
    EXPECT_TRUE(minimizer.factorization_status().success) << solver;
  }
}

TEST(EnergyInterface, CoincidentOrCollinearConstrainedVerticesAreRefused) {
  // Two vertices at one rest position (an unwelded seam) do not fix a similarity.
  Mesh mesh = test::jittered_grid(4, 3, 6);
  const Index last = mesh.vertex_count() - 1;
  check_constraints_fix_kernel(mesh, {0, last}, 2);
  Mesh doubled = mesh;
  doubled.vertices.row(last) = doubled.vertices.row(0);
  EXPECT_THROW(check_constraints_fix_kernel(doubled, {0, last}, 2), InvalidArgument);
  // Three collinear vertices do not fix a rotation in space (kernel needing 3).
  const Mesh grid = planar_grid(4, 3, 4.0, 3.0);
  try {
    check_constraints_fix_kernel(grid, {0, 1, 2}, 3);
    FAIL() << "collinear constraints accepted";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("collinear"), std::string::npos) << e.what();
  }
  check_constraints_fix_kernel(grid, {0, 1, 5}, 3);
}

}  // namespace
}  // namespace sqe
