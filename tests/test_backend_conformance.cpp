// Every registered solver (linear_solver_names()) on the same matrices: the same solution to
// 1e-9, the same failure on a singular matrix (a status, not a throw), counted factorisations,
// no NaN, concurrent const solves. The direct backends report one pivot ratio (min D / max D),
// and the default threshold accepts well-posed but ill-conditioned systems.
#include <Eigen/Dense>
#include <cctype>
#include <cmath>
#include <limits>
#include <random>
#include <thread>
#include <tuple>

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "sqe/assembly.h"
#include "sqe/energies/planar_arap.h"
#include "sqe/energies/tikhonov.h"
#include "sqe/errors.h"
#include "sqe/gradient_operator.h"
#include "sqe/parallelism.h"
#include "sqe/quadratic_problem.h"
#include "sqe/smoothing_norm.h"
#include "sqe/sparse_products.h"
#include "sqe/stacked_norm.h"
#include "test_support.h"

namespace sqe {
namespace {

using Sparse = Eigen::SparseMatrix<double>;

/// The 5-point Laplacian of an nx x ny grid of nodes (Neumann boundary: rows sum to 0, the
/// constants are its kernel). With `dirichlet`, every boundary node's row and column become
/// the identity's (symmetric elimination of u = 0 there): SPD.
Sparse grid_laplacian(int nx, int ny, bool dirichlet) {
  auto node = [nx](int i, int j) { return j * nx + i; };
  auto boundary = [&](int i, int j) { return i == 0 || j == 0 || i == nx - 1 || j == ny - 1; };
  std::vector<Eigen::Triplet<double>> entries;
  auto edge = [&](int a, int b, bool fixed_a, bool fixed_b) {
    if (dirichlet && (fixed_a || fixed_b)) {
      if (!fixed_a) entries.emplace_back(a, a, 1.0);
      if (!fixed_b) entries.emplace_back(b, b, 1.0);
      return;
    }
    entries.emplace_back(a, a, 1.0);
    entries.emplace_back(b, b, 1.0);
    entries.emplace_back(a, b, -1.0);
    entries.emplace_back(b, a, -1.0);
  };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      if (i + 1 < nx) edge(node(i, j), node(i + 1, j), boundary(i, j), boundary(i + 1, j));
      if (j + 1 < ny) edge(node(i, j), node(i, j + 1), boundary(i, j), boundary(i, j + 1));
      if (dirichlet && boundary(i, j)) entries.emplace_back(node(i, j), node(i, j), 1.0);
    }
  Sparse A(nx * ny, nx * ny);
  A.setFromTriplets(entries.begin(), entries.end());
  return A;
}

struct NamedMatrix {
  std::string name;
  Sparse matrix;
};

std::vector<NamedMatrix> spd_matrices() {
  return {{"random sparse SPD", test::random_spd(300, 8, 11)}, {"Dirichlet Laplacian", grid_laplacian(20, 15, true)}};
}

SolverOptions options_for(const std::string& name) {
  SolverOptions options = parse_solver_config(name);
  options.iterative.tolerance = 1e-14;
  return options;
}

class RegisteredSolver : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    // "cholmod" stays registered in a build without CHOLMOD, with a factory that says so.
    try {
      make_linear_solver(parse_solver_config(GetParam()));
    } catch (const InvalidArgument& e) {
      GTEST_SKIP() << e.what();
    }
  }
};

TEST_P(RegisteredSolver, SolvesLikeADenseFactorisation) {
  for (const NamedMatrix& m : spd_matrices()) {
    const Eigen::MatrixXd B = test::random_matrix(m.matrix.rows(), 3, 7);
    const Eigen::MatrixXd expected = Eigen::MatrixXd(m.matrix).llt().solve(B);
    auto solver = make_linear_solver(options_for(GetParam()));
    EXPECT_EQ(solver->size(), -1);
    ASSERT_TRUE(solver->analyze(m.matrix).success) << m.name;
    EXPECT_EQ(solver->size(), m.matrix.rows());
    EXPECT_EQ(solver->factorization_count(), 0) << "analyze is not a factorisation";
    const SolverStatus factored = solver->factorize(m.matrix);
    ASSERT_TRUE(factored.success) << m.name << ": " << factored.message;
    Eigen::MatrixXd X;
    const SolverStatus solved = solver->solve(B, X);
    ASSERT_TRUE(solved.success) << m.name << ": " << solved.message;
    ASSERT_TRUE(X.allFinite());
    EXPECT_LT((X - expected).cwiseAbs().maxCoeff(), 1e-9 * expected.cwiseAbs().maxCoeff()) << m.name;
    // New values on the same pattern: one more factorisation, the new solution.
    const Sparse doubled = 2.0 * m.matrix;
    ASSERT_TRUE(solver->factorize(doubled).success);
    EXPECT_EQ(solver->factorization_count(), 2);
    Eigen::MatrixXd X2;
    ASSERT_TRUE(solver->solve(B, X2).success);
    EXPECT_LT((X2 - 0.5 * expected).cwiseAbs().maxCoeff(), 1e-9 * expected.cwiseAbs().maxCoeff()) << m.name;
  }
}

TEST_P(RegisteredSolver, SingularMatrixIsAFailureStatus) {
  const Sparse singular = grid_laplacian(12, 10, false);
  SolverOptions options = options_for(GetParam());
  options.iterative.max_iterations = 2000;
  auto solver = make_linear_solver(options);
  ASSERT_TRUE(solver->analyze(singular).success);
  SolverStatus status = solver->factorize(singular);
  Eigen::MatrixXd X;
  // Ones is not in the range (orthogonal to the constants): no solution exists.
  if (status.success) status = solver->solve(Eigen::MatrixXd::Ones(singular.rows(), 1), X);
  EXPECT_FALSE(status.success) << GetParam();
  EXPECT_FALSE(status.message.empty());
  if (status.pivot_ratio) {
    EXPECT_LE(*status.pivot_ratio, options.direct.singular_pivot_ratio) << GetParam();
  }
  EXPECT_FALSE(solver->solve(Eigen::MatrixXd::Ones(singular.rows(), 1), X).success) << "still refused";
}

TEST_P(RegisteredSolver, NonFiniteInputIsAStatusAndWrongShapesThrow) {
  Sparse A = grid_laplacian(6, 5, true);
  auto solver = make_linear_solver(options_for(GetParam()));
  Eigen::MatrixXd X;
  EXPECT_FALSE(solver->factorize(A).success) << "factorize before analyze";
  EXPECT_FALSE(solver->solve(Eigen::MatrixXd::Ones(A.rows(), 1), X).success) << "solve before factorize";
  ASSERT_TRUE(solver->analyze(A).success);
  EXPECT_THROW(solver->factorize(Sparse(A.rows() + 1, A.rows() + 1)), InvalidArgument);
  EXPECT_THROW(solver->analyze(Sparse(3, 4)), InvalidArgument);
  ASSERT_TRUE(solver->analyze(A).success);
  Sparse nan = A;
  nan.coeffRef(3, 3) = std::nan("");
  const SolverStatus bad = solver->factorize(nan);
  EXPECT_FALSE(bad.success);
  EXPECT_NE(bad.message.find("NaN"), std::string::npos) << bad.message;
  ASSERT_TRUE(solver->factorize(A).success);
  EXPECT_THROW(solver->solve(Eigen::MatrixXd::Ones(A.rows() - 1, 1), X), InvalidArgument);
  Eigen::MatrixXd b = Eigen::MatrixXd::Ones(A.rows(), 1);
  b(2, 0) = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(solver->solve(b, X).success);
}

TEST_P(RegisteredSolver, ConcurrentConstSolvesAgreeWithSerialOnes) {
  const Sparse A = grid_laplacian(30, 30, true);
  auto solver = make_linear_solver(options_for(GetParam()));
  ASSERT_TRUE(solver->analyze(A).success && solver->factorize(A).success);
  const LinearSolver& shared = *solver;
  constexpr int threads = 4;
  std::vector<Eigen::MatrixXd> rhs, serial(threads), parallel(threads);
  for (int t = 0; t < threads; ++t) {
    rhs.push_back(test::random_matrix(A.rows(), 2, 100 + t));
    ASSERT_TRUE(shared.solve(rhs[t], serial[t]).success);
  }
  std::vector<std::thread> workers;
  std::vector<int> ok(threads, 0);
  for (int t = 0; t < threads; ++t)
    workers.emplace_back([&, t] {
      for (int repeat = 0; repeat < 5; ++repeat) ok[t] += shared.solve(rhs[t], parallel[t]).success;
    });
  for (auto& w : workers) w.join();
  for (int t = 0; t < threads; ++t) {
    EXPECT_EQ(ok[t], 5);
    EXPECT_LT((parallel[t] - serial[t]).cwiseAbs().maxCoeff(), 1e-9 * serial[t].cwiseAbs().maxCoeff()) << t;
  }
}

TEST_P(RegisteredSolver, PreparedForRepeatedSolvesSolvesTheSameAndStillRefactorizes) {
  // The grid is large enough for relaxed supernodes (cholmod: their zeros are dropped).
  std::vector<NamedMatrix> matrices = spd_matrices();
  matrices.push_back({"60 x 50 Dirichlet Laplacian", grid_laplacian(60, 50, true)});
  for (const NamedMatrix& m : matrices) {
    auto solver = make_linear_solver(options_for(GetParam()));
    solver->prepare_repeated_solves();  // nothing factorised yet: nothing to do
    ASSERT_TRUE(solver->analyze(m.matrix).success && solver->factorize(m.matrix).success) << m.name;
    const Eigen::MatrixXd B = test::random_matrix(m.matrix.rows(), 3, 5);
    Eigen::MatrixXd before, after, again;
    ASSERT_TRUE(solver->solve(B, before).success);
    // Prepared while other threads solve.
    const LinearSolver& shared = *solver;
    std::vector<Eigen::MatrixXd> concurrent(3);
    std::vector<std::thread> workers;
    for (int t = 0; t < 3; ++t) workers.emplace_back([&, t] { EXPECT_TRUE(shared.solve(B, concurrent[t]).success); });
    shared.prepare_repeated_solves();
    for (auto& w : workers) w.join();
    shared.prepare_repeated_solves();  // twice: the same as once
    ASSERT_TRUE(solver->solve(B, after).success);
    ASSERT_TRUE(solver->solve(B, again).success);
    const double scale = before.cwiseAbs().maxCoeff();
    EXPECT_LT((after - before).cwiseAbs().maxCoeff(), 1e-12 * scale) << m.name;
    EXPECT_TRUE(after == again) << m.name << ": repeated solves of the prepared factor agree bit for bit";
    for (const Eigen::MatrixXd& x : concurrent) EXPECT_LT((x - before).cwiseAbs().maxCoeff(), 1e-12 * scale) << m.name;
    // New values on the kept analysis: the same bits as a new solver's factorisation.
    const Sparse doubled = 2.0 * m.matrix;
    ASSERT_TRUE(solver->factorize(doubled).success) << m.name;
    EXPECT_EQ(solver->analysis_count(), 1);
    Eigen::MatrixXd refactorized, fresh;
    ASSERT_TRUE(solver->solve(B, refactorized).success);
    auto other = make_linear_solver(options_for(GetParam()));
    ASSERT_TRUE(other->analyze(doubled).success && other->factorize(doubled).success);
    ASSERT_TRUE(other->solve(B, fresh).success);
    EXPECT_TRUE(refactorized == fresh) << m.name;
    EXPECT_LT((refactorized - 0.5 * before).cwiseAbs().maxCoeff(), 1e-9 * scale) << m.name;
  }
}

TEST_P(RegisteredSolver, PreparedSolvesGiveTheSameBitsForAnyThreadCountAndColumnSplit) {
  // cholmod solves the columns of a prepared factor on two threads, half each: every column
  // must come out as it does alone and on one thread.
  const Sparse A = grid_laplacian(60, 50, true);
  auto solver = make_linear_solver(options_for(GetParam()));
  ASSERT_TRUE(solver->analyze(A).success && solver->factorize(A).success);
  solver->prepare_repeated_solves();
  const Eigen::MatrixXd B = test::random_matrix(A.rows(), 3, 11);
  Eigen::MatrixXd one_thread, two_threads;
  {
    const ThreadLimit limit(1);
    ASSERT_TRUE(solver->solve(B, one_thread).success);
  }
  {
    const ThreadLimit limit(2);
    ASSERT_TRUE(solver->solve(B, two_threads).success);
  }
  EXPECT_TRUE(one_thread == two_threads);
  for (Eigen::Index c = 0; c < B.cols(); ++c) {
    Eigen::MatrixXd alone;
    ASSERT_TRUE(solver->solve(B.col(c), alone).success);
    EXPECT_TRUE(alone.col(0) == two_threads.col(c)) << "column " << c;
  }
  EXPECT_LT((A * two_threads - B).cwiseAbs().maxCoeff(), 1e-8 * B.cwiseAbs().maxCoeff());
}

TEST_P(RegisteredSolver, PreparedSolvesFromParallelTasksOfTheCallerAgree) {
  // Solves of one prepared solver from many oneTBB tasks at once, more workers than cores:
  // cholmod splits each solve's columns over two threads with a second workspace (in an
  // isolated region, so a thread holding the solver's lock never picks up one of these tasks);
  // every result must be the serial one, bit for bit.
  const Sparse A = grid_laplacian(40, 30, true);
  auto solver = make_linear_solver(options_for(GetParam()));
  ASSERT_TRUE(solver->analyze(A).success && solver->factorize(A).success);
  solver->prepare_repeated_solves();
  const LinearSolver& shared = *solver;
  const Eigen::MatrixXd B = test::random_matrix(A.rows(), 2, 13);
  Eigen::MatrixXd expected;
  ASSERT_TRUE(shared.solve(B, expected).success);
  std::vector<Eigen::MatrixXd> results(64);
  std::vector<int> ok(results.size(), 0);
  tbb::task_arena wide(8);  // more workers than this test machine's cores: stealing happens
  wide.execute([&] {
    tbb::parallel_for(size_t{0}, results.size(), [&](size_t k) { ok[k] = shared.solve(B, results[k]).success; });
  });
  for (size_t k = 0; k < results.size(); ++k) {
    EXPECT_TRUE(ok[k]) << k;
    EXPECT_TRUE(results[k] == expected) << k;
  }
}

std::string test_name(const ::testing::TestParamInfo<std::string>& info) { return info.param; }

INSTANTIATE_TEST_SUITE_P(Registry, RegisteredSolver, ::testing::ValuesIn(linear_solver_names()), test_name);

// The petsc backend's other solver choices (the registry's "petsc" is its default, MUMPS); each
// is skipped, saying why, in a build without PETSc or without the package it needs.
std::string config_test_name(const ::testing::TestParamInfo<std::string>& info) {
  std::string name = info.param;
  for (char& c : name)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return name;
}
INSTANTIATE_TEST_SUITE_P(PetscChoices, RegisteredSolver,
                         ::testing::Values("petsc:direct=petsc", "petsc:ksp=cg,pc=gamg", "petsc:pc=hypre",
                                           "petsc:pc=jacobi"),
                         config_test_name);

// --- Pivot ratios: one measure for the direct backends ---

/// True when `name` is registered and this build has it (cholmod and petsc are registered in
/// every build, so that asking for one the build lacks says so).
bool solver_available(const std::string& name) {
  const auto names = linear_solver_names();
  if (std::find(names.begin(), names.end(), name) == names.end()) return false;
  try {
    make_linear_solver(parse_solver_config(name));
    return true;
  } catch (const InvalidArgument&) {  // registered, but not in this build
    return false;
  }
}

bool has_cholmod() { return solver_available("cholmod"); }

/// The factorisation status of `solver_name` on A with the singularity check off.
SolverStatus unchecked_factorization(const std::string& solver_name, const Sparse& A) {
  auto solver = make_linear_solver(parse_solver_config(solver_name + ":singular_pivot_ratio=0"));
  const SolverStatus analyzed = solver->analyze(A);
  return analyzed.success ? solver->factorize(A) : analyzed;
}

Mesh scaled(Mesh mesh, double factor) {
  mesh.vertices *= factor;
  return mesh;
}

/// A 1 x 0.75 mesh (40 x 30 squares) graded in x (x -> x^2): triangles from 6e-4 to 5e-2 wide.
Mesh graded_mesh() {
  Mesh mesh = scaled(test::jittered_grid(40, 30, 4), 1.0 / 40);
  mesh.vertices.col(0) = mesh.vertices.col(0).array().square().matrix();
  return mesh;
}

/// Two well-posed but ill-conditioned problems a too strict singularity check would refuse, built from
/// their matrices: a Poisson problem (G^T A_n G, the cotangent Laplacian) with one soft pin of
/// weight 1e6 and no hard constraint (pivot ratio 5e-7); ARAP's global step with a second-order
/// Tikhonov regulariser (tikhonov-u2, beta 0.3) and four corner handles on a graded mesh (1e-7).
/// A check that took the square root of these ratios, or refused below 1e-6, would reject both.
struct IllConditioned {
  Mesh mesh = graded_mesh();
  RowMatrix G = gradient_operator(mesh);
  SmoothingNorm area_norm{mesh, SmoothingNormOptions{0.0, {}, false}};
  PlanarArapEnergy arap{mesh};
  RowMatrix arap_operator = assemble_operator(arap);
  ExtraRows tikhonov = tikhonov_rows(arap, {TikhonovOperator::laplacian, false}, 0.3);
  RowMatrix arap_system = stack_rows(arap_operator, tikhonov.rows);
  StackedNorm arap_norm{area_norm, static_cast<Index>(arap_operator.rows()), tikhonov.scale* tikhonov.weights};
  std::vector<Index> corners = {0, 40, 30 * 41, 30 * 41 + 40};

  QuadraticProblem poisson(const std::string& solver) const {
    Constraints pin;
    pin.soft = {17};
    pin.soft_weights = {1e6};
    return QuadraticProblem(G, area_norm, pin, options_for(solver));
  }
  SolveResult solve_poisson(const QuadraticProblem& problem) const {
    // The gradients of a smooth function that is no linear map.
    const Eigen::MatrixXd u = mesh.vertices.col(0).array().sin() * (1.0 + mesh.vertices.col(1).array());
    return problem.solve(G * u, Eigen::MatrixXd(0, 1), u.row(17));
  }
  QuadraticProblem arap_tikhonov(const std::string& solver) const {
    return QuadraticProblem(arap_system, arap_norm, {corners, {}, {}}, options_for(solver));
  }
  SolveResult solve_arap_tikhonov(const QuadraticProblem& problem) const {
    Eigen::MatrixXd c(arap_system.rows(), 2);
    c << assemble_target(arap, Eigen::MatrixXd()), tikhonov.target;
    Eigen::MatrixXd handles(4, 2);
    handles << 0, 0, 1, 0.125, 0, 0.75, 1.125, 1.0;  // stretched and sheared
    return problem.solve(c, handles);
  }
};

TEST(PivotRatio, WellPosedIllConditionedProblemsSolveWithEveryBackend) {
  const IllConditioned f;
  const SolveResult poisson_reference = f.solve_poisson(f.poisson("ldlt"));
  const SolveResult arap_reference = f.solve_arap_tikhonov(f.arap_tikhonov("ldlt"));
  ASSERT_TRUE(poisson_reference.status.success) << poisson_reference.status.message;
  ASSERT_TRUE(arap_reference.status.success) << arap_reference.status.message;
  for (const std::string& name : linear_solver_names()) {
    if (!solver_available(name)) continue;
    const QuadraticProblem poisson = f.poisson(name), arap = f.arap_tikhonov(name);
    ASSERT_TRUE(poisson.factorization_status().success) << name << ": " << poisson.factorization_status().message;
    ASSERT_TRUE(arap.factorization_status().success) << name << ": " << arap.factorization_status().message;
    const SolveResult p = f.solve_poisson(poisson), a = f.solve_arap_tikhonov(arap);
    ASSERT_TRUE(p.status.success) << name << ": " << p.status.message;
    ASSERT_TRUE(a.status.success) << name << ": " << a.status.message;
    // Condition numbers near 1e8: the direct solvers agree to about 1e8 eps (measured 8e-9),
    // cg, stopped at a relative residual of 1e-14, to about 1e-7.
    const double tolerance = name == "cg" ? 1e-6 : 1e-7;
    EXPECT_LT((p.solution - poisson_reference.solution).cwiseAbs().maxCoeff(),
              tolerance * poisson_reference.solution.cwiseAbs().maxCoeff())
        << name;
    EXPECT_LT((a.solution - arap_reference.solution).cwiseAbs().maxCoeff(),
              tolerance * arap_reference.solution.cwiseAbs().maxCoeff())
        << name;
  }
  // The regime this guards: below 1e-6, above the round-off of singular ones.
  const auto poisson_ratio = f.poisson("ldlt").factorization_status().pivot_ratio;
  const auto arap_ratio = f.arap_tikhonov("ldlt").factorization_status().pivot_ratio;
  ASSERT_TRUE(poisson_ratio && arap_ratio);
  EXPECT_LT(*poisson_ratio, 1e-6);
  EXPECT_LT(*arap_ratio, 1e-6);
  EXPECT_GT(*arap_ratio, 1e-9);
}

TEST(PivotRatio, LdltAndCholmodReportTheSameMeasure) {
  if (!has_cholmod()) GTEST_SKIP() << "built without CHOLMOD";
  const IllConditioned f;
  std::vector<NamedMatrix> matrices = spd_matrices();
  for (const NamedMatrix& m : matrices) {
    const SolverStatus ldlt = unchecked_factorization("ldlt", m.matrix);
    const SolverStatus cholmod = unchecked_factorization("cholmod", m.matrix);
    ASSERT_TRUE(ldlt.pivot_ratio && cholmod.pivot_ratio) << m.name;
    // The pivots depend on the fill-reducing ordering (Eigen's AMD; CHOLMOD's own AMD or METIS,
    // postordered), so the two agree to a factor, not to round-off: within 2x (the bound
    // below), which a square root of the pivots would put far apart.
    EXPECT_LT(std::abs(std::log2(*ldlt.pivot_ratio / *cholmod.pivot_ratio)), 1.0)
        << m.name << ": ldlt " << *ldlt.pivot_ratio << ", cholmod " << *cholmod.pivot_ratio;
  }
  for (const auto& [name, ldlt, cholmod] :
       {std::tuple{"Poisson, soft pin 1e6", f.poisson("ldlt").factorization_status(),
                   f.poisson("cholmod").factorization_status()},
        std::tuple{"ARAP + tikhonov-u2", f.arap_tikhonov("ldlt").factorization_status(),
                   f.arap_tikhonov("cholmod").factorization_status()}}) {
    ASSERT_TRUE(ldlt.pivot_ratio && cholmod.pivot_ratio) << name;
    EXPECT_LT(std::abs(std::log2(*ldlt.pivot_ratio / *cholmod.pivot_ratio)), 1.0)
        << name << ": ldlt " << *ldlt.pivot_ratio << ", cholmod " << *cholmod.pivot_ratio;
  }
}

TEST(PivotRatio, SingularMatricesAreStillRefused) {
  // Laplacians with no constraint: the kernel is the constants, the last pivot round-off (or
  // negative: "not positive definite" before any ratio). 90k unknowns measure 4e-12 with ldlt,
  // above the fixed 1e-12: the n-dependent part of the threshold refuses them.
  for (int n : {12, 100, 300}) {
    const Sparse singular = grid_laplacian(n, n, false);
    for (const char* solver : {"ldlt", "cholmod"}) {
      if (std::string(solver) == "cholmod" && !has_cholmod()) continue;
      const SolverStatus unchecked = unchecked_factorization(solver, singular);
      if (unchecked.pivot_ratio) {
        EXPECT_LT(*unchecked.pivot_ratio, 1e-11) << solver << " n " << n;
        EXPECT_LE(*unchecked.pivot_ratio, singular_pivot_threshold(DirectOptions{}, singular.rows()));
      }
      auto checked = make_linear_solver(parse_solver_config(solver));
      ASSERT_TRUE(checked->analyze(singular).success);
      const SolverStatus status = checked->factorize(singular);
      EXPECT_FALSE(status.success) << solver << " n " << n << " pivot ratio " << status.pivot_ratio.value_or(-1);
      EXPECT_NE(status.message.find("not positive definite"), std::string::npos) << status.message;
    }
  }
  EXPECT_EQ(singular_pivot_threshold(DirectOptions{}, 100), 1e-12);
  EXPECT_DOUBLE_EQ(singular_pivot_threshold(DirectOptions{}, 1000000), 1e7 * std::numeric_limits<double>::epsilon());
  EXPECT_EQ(singular_pivot_threshold(DirectOptions{0.0}, 1000000), 0.0);
}

TEST(CholmodOrdering, EveryOrderingSolvesTheSameSystem) {
  if (!has_cholmod()) GTEST_SKIP() << "built without CHOLMOD";
  // A grid Laplacian with Dirichlet rows: SPD, the same solution whatever the ordering.
  const Sparse A = grid_laplacian(60, 50, true);
  const Eigen::MatrixXd b = Eigen::MatrixXd::Ones(A.rows(), 2);
  Eigen::MatrixXd reference;
  for (const char* ordering : {"auto", "default", "amd", "metis", "nesdis"}) {
    auto solver = make_linear_solver(parse_solver_config(std::string("cholmod:ordering=") + ordering));
    ASSERT_TRUE(solver->analyze(A).success) << ordering;
    ASSERT_TRUE(solver->factorize(A).success) << ordering;
    Eigen::MatrixXd x;
    ASSERT_TRUE(solver->solve(b, x).success) << ordering;
    EXPECT_LT((A * x - b).norm(), 1e-10 * b.norm()) << ordering;
    if (reference.size() == 0) reference = x;
    EXPECT_LT((x - reference).norm(), 1e-10 * reference.norm()) << ordering;
  }
  // "auto" is cholmod here and takes the same key; an unknown ordering names the known ones.
  EXPECT_NO_THROW(make_linear_solver(parse_solver_config("auto:ordering=amd")));
  try {
    make_linear_solver(parse_solver_config("cholmod:ordering=colamd"));
    ADD_FAILURE() << "accepted";
  } catch (const InvalidArgument& e) {
    EXPECT_STREQ(e.what(), "cholmod: unknown ordering 'colamd' (known: auto, default, amd, metis, nesdis)");
  }
  EXPECT_EQ(linear_solver_option_keys("cholmod"), (std::vector<std::string>{"ordering", "split"}));
}

}  // namespace
}  // namespace sqe
