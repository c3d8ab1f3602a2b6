// CHOLMOD's OpenMP regions under the cholmod backend run as a plain call on the calling thread
// (backends/src/openmp_inline_regions.cpp). Checked: the process's GOMP_parallel is sqe's (the
// dynamic linker put it before libgomp's); a factorisation with supernodes large enough for
// CHOLMOD's parallel loops solves to a residual a correct factor has, with the same bits on one
// thread and on two, and inside an OpenMP team (where running a region inline would give each
// team member only its share of CHOLMOD's loops); regions outside the backend keep their team.
#include <dlfcn.h>
#ifdef SQE_TESTS_CHOLMOD_OPENMP
#include <omp.h>
#endif

#include <Eigen/Dense>
#include <algorithm>
#include <string>
#include <vector>

#include "sqe/backends/builtin_solvers.h"
#include "sqe/linear_solver.h"
#include "sqe/parallelism.h"
#include "test_support.h"

namespace sqe {
namespace {

bool has_cholmod() {
  const auto names = linear_solver_names();
  return std::find(names.begin(), names.end(), "cholmod") != names.end();
}

/// The 7-point Laplacian of an n^3 grid plus the identity: nested dissection's top separators
/// are supernodes of n^2 columns, past CHOLMOD's thresholds for a parallel region.
Eigen::SparseMatrix<double> grid_laplacian(int n) {
  auto index = [n](int i, int j, int k) { return (k * n + j) * n + i; };
  std::vector<Eigen::Triplet<double>> entries;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const int p = index(i, j, k);
        entries.emplace_back(p, p, 7.0);
        const int neighbours[3][3] = {{i + 1, j, k}, {i, j + 1, k}, {i, j, k + 1}};
        for (const auto& q : neighbours)
          if (q[0] < n && q[1] < n && q[2] < n) {
            entries.emplace_back(p, index(q[0], q[1], q[2]), -1.0);
            entries.emplace_back(index(q[0], q[1], q[2]), p, -1.0);
          }
      }
  Eigen::SparseMatrix<double> A(n * n * n, n * n * n);
  A.setFromTriplets(entries.begin(), entries.end());
  return A;
}

Eigen::MatrixXd solve_once(const Eigen::SparseMatrix<double>& A, const Eigen::MatrixXd& b) {
  std::unique_ptr<LinearSolver> solver = make_linear_solver(parse_solver_config("cholmod:split=never"));
  EXPECT_TRUE(solver->analyze(A).success);
  EXPECT_TRUE(solver->factorize(A).success);
  Eigen::MatrixXd x;
  EXPECT_TRUE(solver->solve(b, x).success);
  return x;
}

Eigen::MatrixXd solve_with_threads(const Eigen::SparseMatrix<double>& A, const Eigen::MatrixXd& b, int threads) {
  const ThreadLimit limit(threads);
  return solve_once(A, b);
}

Eigen::MatrixXd right_hand_sides(Eigen::Index rows) {
  Eigen::MatrixXd b(rows, 2);
  for (Eigen::Index r = 0; r < rows; ++r) {
    b(r, 0) = std::sin(0.37 * static_cast<double>(r));
    b(r, 1) = 1.0 + static_cast<double>(r % 11);
  }
  return b;
}

TEST(CholmodOpenMp, TheProcessEntersParallelRegionsThroughSqe) {
  if (!has_cholmod()) GTEST_SKIP() << "this build has no cholmod backend";
#ifndef SQE_TESTS_CHOLMOD_OPENMP
  GTEST_SKIP() << "the backend was built without OpenMP";
#else
  void* entry = dlsym(RTLD_DEFAULT, "GOMP_parallel");
  ASSERT_NE(entry, nullptr);
  Dl_info found{}, backends{};
  ASSERT_NE(dladdr(entry, &found), 0);
  ASSERT_NE(dladdr(reinterpret_cast<void*>(&register_builtin_solvers), &backends), 0);
  EXPECT_EQ(found.dli_fbase, backends.dli_fbase)
      << "GOMP_parallel resolves to " << (found.dli_fname ? found.dli_fname : "?") << ", not to "
      << (backends.dli_fname ? backends.dli_fname : "?");
#endif
}

TEST(CholmodOpenMp, OneThreadAndTwoGiveTheSameFactor) {
  if (!has_cholmod()) GTEST_SKIP() << "this build has no cholmod backend";
  const Eigen::SparseMatrix<double> A = grid_laplacian(22);
  const Eigen::MatrixXd b = right_hand_sides(A.rows());
  const Eigen::MatrixXd one = solve_with_threads(A, b, 1);
  const Eigen::MatrixXd two = solve_with_threads(A, b, 2);
  EXPECT_TRUE(one == two) << "max difference " << (one - two).cwiseAbs().maxCoeff();
  EXPECT_LT((A * one - b).norm() / b.norm(), 1e-13);
}

#ifdef SQE_TESTS_CHOLMOD_OPENMP
TEST(CholmodOpenMp, FactorisationsInsideAnOpenMpTeamAreTheSerialOne) {
  if (!has_cholmod()) GTEST_SKIP() << "this build has no cholmod backend";
  const Eigen::SparseMatrix<double> A = grid_laplacian(22);
  const Eigen::MatrixXd b = right_hand_sides(A.rows());
  const Eigen::MatrixXd serial = solve_once(A, b);
  Eigen::MatrixXd inside[2];
  int team = 0;
#pragma omp parallel num_threads(2)
  {
#pragma omp single
    team = omp_get_num_threads();
    inside[omp_get_thread_num()] = solve_once(A, b);
  }
  ASSERT_EQ(team, 2);
  for (const Eigen::MatrixXd& x : inside) {
    ASSERT_EQ(x.rows(), serial.rows());
    EXPECT_TRUE(x == serial) << "max difference " << (x - serial).cwiseAbs().maxCoeff();
  }
}

TEST(CholmodOpenMp, RegionsOutsideTheBackendKeepTheirTeam) {
  int team = 0;
#pragma omp parallel num_threads(2)
  {
#pragma omp single
    team = omp_get_num_threads();
  }
  EXPECT_EQ(team, 2);
}
#endif

}  // namespace
}  // namespace sqe
