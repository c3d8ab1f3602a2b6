// The petsc backend's own options: the solver choices its config names, the errors for choices
// it does not have, the Krylov tolerance it is given. Skipped in a build without PETSc (whose
// "petsc" says so when made).
#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "sqe/backends.h"
#include "sqe/element_partitioner.h"
#include "sqe/errors.h"
#include "test_support.h"

namespace sqe {
namespace {

using Sparse = Eigen::SparseMatrix<double>;

/// The 5-point Laplacian of an n x n grid with u = 0 outside it: SPD.
Sparse dirichlet_laplacian(int n) {
  std::vector<Eigen::Triplet<double>> entries;
  auto node = [n](int i, int j) { return j * n + i; };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      entries.emplace_back(node(i, j), node(i, j), 4.0);
      if (i + 1 < n) entries.emplace_back(node(i, j), node(i + 1, j), -1.0), entries.emplace_back(node(i + 1, j), node(i, j), -1.0);
      if (j + 1 < n) entries.emplace_back(node(i, j), node(i, j + 1), -1.0), entries.emplace_back(node(i, j + 1), node(i, j), -1.0);
    }
  Sparse A(n * n, n * n);
  A.setFromTriplets(entries.begin(), entries.end());
  return A;
}

/// The message of making `config`'s solver, or "" when it was made.
std::string make_error(const std::string& config) {
  try {
    make_linear_solver(parse_solver_config(config));
  } catch (const InvalidArgument& e) {
    return e.what();
  }
  return "";
}

class PetscBackend : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string error = make_error("petsc");
#ifdef SQE_TESTS_WITH_PETSC
    ASSERT_EQ(error, "") << "sqe was built with PETSc: its module must load";
#else
    if (!error.empty()) {
      EXPECT_NE(error.find("solver 'petsc' is not available"), std::string::npos) << error;
      GTEST_SKIP() << error;
    }
#endif
  }
};

/// Whether a PETSc library is mapped into this process.
bool petsc_is_loaded() {
  std::ifstream maps("/proc/self/maps");
  std::string line;
  while (std::getline(maps, line))
    if (line.find("libpetsc") != std::string::npos) return true;
  return false;
}

TEST(PetscModule, LoadsPetscOnlyWhenAPetscSolverIsMade) {
  if (petsc_is_loaded()) GTEST_SKIP() << "PETSc is linked into this program or an earlier test in this process loaded it";
  EXPECT_FALSE(linear_solver_names().empty());
  make_linear_solver(parse_solver_config("ldlt"));
  EXPECT_FALSE(petsc_is_loaded()) << "another solver loaded PETSc";
  const std::string error = make_error("petsc");
#ifdef SQE_TESTS_WITH_PETSC
  ASSERT_EQ(error, "") << "sqe was built with PETSc";
#else
  if (!error.empty()) GTEST_SKIP() << error;
#endif
  EXPECT_TRUE(petsc_is_loaded());
  const std::string partitioner = element_partitioner("petsc").name;
  EXPECT_TRUE(partitioner == "ptscotch" || partitioner == "parmetis" || partitioner.empty())
      << partitioner << ": the module declares its own partitioner when it loads";
}

TEST_F(PetscBackend, RefusesChoicesItDoesNotHave) {
  EXPECT_NE(make_error("petsc:pc=ilu").find("petsc: unknown pc 'ilu' (known in this build: gamg"), std::string::npos);
  EXPECT_NE(make_error("petsc:ksp=bicg").find("petsc: unknown ksp 'bicg' (known in this build: cg)"), std::string::npos);
  EXPECT_NE(make_error("petsc:direct=pardiso").find("petsc: unknown direct 'pardiso'"), std::string::npos);
  EXPECT_NE(make_error("petsc:direct=petsc,ksp=cg").find("direct excludes ksp, pc and rtol"), std::string::npos);
  EXPECT_NE(make_error("petsc:rtol=2").find("rtol must be a number in (0, 1), got '2'"), std::string::npos);
  EXPECT_NE(make_error("petsc:rtol=1e-6x").find("got '1e-6x'"), std::string::npos);
  EXPECT_NE(make_error("petsc:ordering=nd").find("petsc: unknown ordering 'nd' (known in this build: amf, amd, qamd, pord"),
            std::string::npos);
  EXPECT_NE(make_error("petsc:ksp=cg,ordering=amd").find("ordering is MUMPS's: it goes with direct=mumps only"),
            std::string::npos);
  EXPECT_NE(make_error("petsc:direct=petsc,ordering=amd").find("direct=mumps only"), std::string::npos);
  EXPECT_NE(make_error("petsc:pc=gamg,block=4").find("block must be auto, 1, 2 or 3, got '4'"), std::string::npos);
  EXPECT_EQ(linear_solver_option_keys("petsc"), (std::vector<std::string>{"direct", "ordering", "ksp", "pc", "rtol", "block"}));
  EXPECT_EQ(linear_solver_processes("petsc").size, 1) << "this test runs without mpirun";
}

TEST_F(PetscBackend, AmgConjugateGradientsStopsAtTheToleranceAskedFor) {
  const Sparse A = dirichlet_laplacian(40);
  const Eigen::MatrixXd B = test::random_matrix(A.rows(), 2, 3);
  const Eigen::MatrixXd exact = Eigen::MatrixXd(A).llt().solve(B);
  for (const auto& [text, rtol] : {std::pair<const char*, double>{"1e-4", 1e-4}, {"1e-8", 1e-8}}) {
    auto solver = make_linear_solver(parse_solver_config(std::string("petsc:ksp=cg,pc=gamg,rtol=") + text));
    ASSERT_TRUE(solver->analyze(A).success && solver->factorize(A).success);
    Eigen::MatrixXd X;
    const SolverStatus status = solver->solve(B, X);
    ASSERT_TRUE(status.success) << status.message;
    EXPECT_GT(status.iterations, 0);
    EXPECT_LE(status.residual, rtol);
    for (Eigen::Index c = 0; c < B.cols(); ++c)
      EXPECT_LE((A * X.col(c) - B.col(c)).norm(), rtol * B.col(c).norm() * (1 + 1e-9)) << rtol;
    // The error is small in proportion (A's condition number here is below 1e3).
    EXPECT_LT((X - exact).norm(), 1e3 * rtol * exact.norm()) << rtol;
  }
}

/// The Laplacian of dirichlet_laplacian(n) coupling two unknowns per node (x0 y0 x1 y1 ...) by
/// [[2, 1], [1, 2]]: SPD, with a 2 x 2 block pattern.
Sparse coupled_laplacian(int n) {
  const Sparse L = dirichlet_laplacian(n);
  const double coupling[2][2] = {{2, 1}, {1, 2}};
  std::vector<Eigen::Triplet<double>> entries;
  for (int k = 0; k < L.outerSize(); ++k)
    for (Sparse::InnerIterator it(L, k); it; ++it)
      for (int a = 0; a < 2; ++a)
        for (int b = 0; b < 2; ++b) entries.emplace_back(2 * it.row() + a, 2 * it.col() + b, it.value() * coupling[a][b]);
  Sparse A(2 * L.rows(), 2 * L.cols());
  A.setFromTriplets(entries.begin(), entries.end());
  return A;
}

TEST_F(PetscBackend, EveryMumpsOrderingOfThisBuildSolvesToRounding) {
  const Sparse A = coupled_laplacian(20);
  const Eigen::MatrixXd B = test::random_matrix(A.rows(), 2, 4);
  const Eigen::MatrixXd exact = Eigen::MatrixXd(A).llt().solve(B);
  int solved = 0;
  for (const char* ordering : {"amf", "amd", "qamd", "pord", "scotch", "metis", "auto"}) {
    auto solver = make_linear_solver(parse_solver_config(std::string("petsc:direct=mumps,ordering=") + ordering));
    ASSERT_TRUE(solver->analyze(A).success) << ordering;
    const SolverStatus factored = solver->factorize(A);
    if (!factored.success) {
      // Only an ordering this MUMPS was built without may fail, and it says so.
      EXPECT_NE(factored.message.find(std::string("ordering=") + ordering + " is not in this MUMPS"), std::string::npos)
          << factored.message;
      continue;
    }
    Eigen::MatrixXd X;
    ASSERT_TRUE(solver->solve(B, X).success) << ordering;
    EXPECT_LT((X - exact).norm(), 1e-12 * exact.norm()) << ordering;
    // Refactorising new values on the kept analysis gives the new solution.
    const Sparse twice = 2 * A;
    ASSERT_TRUE(solver->factorize(twice).success) << ordering;
    ASSERT_TRUE(solver->solve(B, X).success) << ordering;
    EXPECT_LT((2 * X - exact).norm(), 1e-12 * exact.norm()) << ordering;
    ++solved;
  }
  EXPECT_GE(solved, 5) << "amf, amd, qamd, pord and auto are MUMPS's own";
}

TEST_F(PetscBackend, AmgOnCoupledUnknownsUsesTheirBlocks) {
  const Sparse A = coupled_laplacian(40);
  const Eigen::MatrixXd B = test::random_matrix(A.rows(), 1, 6);
  for (const char* pc : {"gamg", "hypre"}) {
    int iterations[2] = {0, 0};
    for (int blocked = 0; blocked < 2; ++blocked) {
      auto solver = make_linear_solver(parse_solver_config(std::string("petsc:pc=") + pc + ",rtol=1e-8,block=" +
                                                           (blocked ? "auto" : "1")));
      ASSERT_TRUE(solver->analyze(A).success && solver->factorize(A).success) << pc;
      Eigen::MatrixXd X;
      const SolverStatus status = solver->solve(B, X);
      ASSERT_TRUE(status.success) << pc << " " << status.message;
      EXPECT_LE((A * X - B).norm(), 1e-8 * B.norm() * (1 + 1e-9)) << pc;
      iterations[blocked] = status.iterations;
    }
    // Aggregating a node's two unknowns together converges at least as fast as treating them
    // apart (fewer iterations for both here).
    EXPECT_LE(iterations[1], iterations[0]) << pc;
  }
  // A block size that does not divide n is refused at analysis.
  auto solver = make_linear_solver(parse_solver_config("petsc:pc=gamg,block=3"));
  const SolverStatus analysed = solver->analyze(A);
  EXPECT_FALSE(analysed.success);
  EXPECT_NE(analysed.message.find("block=3 does not divide the 3200 unknowns"), std::string::npos) << analysed.message;
}

TEST_F(PetscBackend, WarmStartFromTheSolutionNeedsNoIterations) {
  const Sparse A = dirichlet_laplacian(30);
  const Eigen::MatrixXd B = test::random_matrix(A.rows(), 1, 5);
  auto solver = make_linear_solver(parse_solver_config("petsc:ksp=cg,rtol=1e-8"));
  ASSERT_TRUE(solver->analyze(A).success && solver->factorize(A).success);
  Eigen::MatrixXd X;
  ASSERT_TRUE(solver->solve(B, X).success);
  const SolverStatus again = solver->solve(B, X);  // X is the initial guess now
  ASSERT_TRUE(again.success);
  EXPECT_EQ(again.iterations, 0);
}

TEST_F(PetscBackend, DirectSolveAgreesWithEigenToRounding) {
  const Sparse A = dirichlet_laplacian(35);
  const Eigen::MatrixXd B = test::random_matrix(A.rows(), 3, 9);
  const Eigen::MatrixXd exact = Eigen::MatrixXd(A).llt().solve(B);
  for (const char* config : {"petsc", "petsc:direct=petsc"}) {
    auto solver = make_linear_solver(parse_solver_config(config));
    ASSERT_TRUE(solver->analyze(A).success && solver->factorize(A).success) << config;
    Eigen::MatrixXd X;
    ASSERT_TRUE(solver->solve(B, X).success) << config;
    EXPECT_LT((X - exact).norm(), 1e-12 * exact.norm()) << config;
  }
}

}  // namespace
}  // namespace sqe
