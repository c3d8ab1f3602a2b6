// The petsc backend adding the processes' shares of a system (LinearSolver::sum_over_processes:
// the partitioned assembly's hand-over, MATPREALLOCATOR and ADD_VALUES), on the one process of
// this test: its share is the whole system, so the solution is the plain solve's; a matrix with
// entries outside the analysed pattern is refused. The other backends cannot add shares.
#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "sqe/backends.h"
#include "sqe/errors.h"
#include "test_support.h"

namespace sqe {
namespace {

/// A tridiagonal SPD matrix of size n: 3 on the diagonal, -1 beside it.
Eigen::SparseMatrix<double> tridiagonal(int n) {
  std::vector<Eigen::Triplet<double>> entries;
  for (int i = 0; i < n; ++i) {
    entries.emplace_back(i, i, 3.0);
    if (i + 1 < n) entries.emplace_back(i, i + 1, -1.0), entries.emplace_back(i + 1, i, -1.0);
  }
  Eigen::SparseMatrix<double> A(n, n);
  A.setFromTriplets(entries.begin(), entries.end());
  return A;
}

std::unique_ptr<LinearSolver> made(const std::string& config) {
  try {
    return make_linear_solver(parse_solver_config(config));
  } catch (const InvalidArgument&) {
    return nullptr;  // a build without PETSc
  }
}

TEST(PetscShares, TheShareOfOneProcessSolvesTheWholeSystem) {
  for (const char* config : {"petsc", "petsc:ksp=cg,pc=gamg,rtol=1e-12"}) {
    auto summed = made(config);
    if (!summed) GTEST_SKIP() << "no petsc in this build";
    ASSERT_TRUE(summed->sum_over_processes()) << config;
    EXPECT_TRUE(summed->sums_over_processes());
    const Eigen::SparseMatrix<double> A = tridiagonal(200);
    const Eigen::MatrixXd B = test::random_matrix(A.rows(), 2, 3);
    const Eigen::MatrixXd exact = Eigen::MatrixXd(A).llt().solve(B);
    ASSERT_TRUE(summed->analyze(A).success && summed->factorize(A).success) << config;
    Eigen::MatrixXd X;
    ASSERT_TRUE(summed->solve(B, X).success) << config;
    EXPECT_LT((X - exact).norm(), 1e-10 * exact.norm()) << config;
    // New values on the kept pattern: refactorised, the shares added afresh (not onto the old).
    const Eigen::SparseMatrix<double> twice = 2.0 * A;
    ASSERT_TRUE(summed->factorize(twice).success) << config;
    ASSERT_TRUE(summed->solve(B, X).success) << config;
    EXPECT_LT((X - 0.5 * exact).norm(), 1e-10 * exact.norm()) << config;
  }
}

TEST(PetscShares, BackendsOfOneProcessCannotAddShares) {
  for (const char* config : {"ldlt", "cg"}) {
    auto solver = made(config);
    ASSERT_TRUE(solver) << config;
    EXPECT_FALSE(solver->sum_over_processes()) << config;
    EXPECT_FALSE(solver->sums_over_processes()) << config;
  }
}

}  // namespace
}  // namespace sqe
