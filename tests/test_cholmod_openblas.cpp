// The cholmod backend under OpenBLAS (backends/src/openblas_threads.h): its threaded builds
// run CHOLMOD's BLAS calls on the calling thread, its single-threaded build is never called
// from two threads at once. Checked: the split factorisation (both halves at once on two
// threads) solves as the whole one does, and OpenBLAS's thread count is as it was afterwards;
// then the same in a child process under each OpenBLAS build this machine has (Debian's
// /usr/lib/x86_64-linux-gnu/openblas-*, or the folders in SQE_TEST_OPENBLAS_DIRS), through
// LD_LIBRARY_PATH: the single-threaded one failed as "not positive definite" before.
#include <dlfcn.h>
#include <sys/wait.h>

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "sqe/assembly.h"
#include "sqe/backends/builtin_solvers.h"
#include "sqe/energies/lscm.h"
#include "sqe/linear_solver.h"
#include "sqe/mesh_generators.h"
#include "sqe/quadratic_problem.h"
#include "sqe/smoothing_norm.h"
#include "sqe/parallelism.h"
#include "test_support.h"

namespace sqe {
namespace {

bool has_cholmod() {
  const auto names = linear_solver_names();
  return std::find(names.begin(), names.end(), "cholmod") != names.end();
}

Eigen::MatrixXd solve_with(const std::string& config, const Eigen::SparseMatrix<double>& A, const Eigen::MatrixXd& b) {
  std::unique_ptr<LinearSolver> solver = make_linear_solver(parse_solver_config(config));
  const SolverStatus analysed = solver->analyze(A);
  EXPECT_TRUE(analysed.success) << config << ": " << analysed.message;
  const SolverStatus factorised = solver->factorize(A);
  EXPECT_TRUE(factorised.success) << config << ": " << factorised.message;
  Eigen::MatrixXd x;
  if (analysed.success && factorised.success) {
    EXPECT_TRUE(solver->solve(b, x).success) << config;
  }
  return x;
}

/// A solver that keeps the matrix it is given and solves nothing: the reduced system of a
/// QuadraticProblem.
class CapturingSolver final : public LinearSolver {
 public:
  explicit CapturingSolver(Eigen::SparseMatrix<double>* into) : into_(into) {}
  std::string name() const override { return "capture"; }

 private:
  SolverStatus do_analyze(const Eigen::SparseMatrix<double>& matrix) override {
    *into_ = matrix;
    return {};
  }
  SolverStatus do_factorize(const Eigen::SparseMatrix<double>&) override { return {}; }
  SolverStatus do_solve(const Eigen::MatrixXd& rhs, Eigen::MatrixXd& solution) const override {
    solution = rhs;
    return {};
  }
  Eigen::SparseMatrix<double>* into_;
};

/// LSCM's system (two pins held) on a curved patch of 2 n^2 triangles.
Eigen::SparseMatrix<double> lscm_system(int n) {
  const Mesh surface = curved_patch(n, 0.3);
  const LscmEnergy energy(surface);
  Constraints constraints;  // two opposite corners pinned
  for (Index pin : {Index(0), surface.vertex_count() - 1})
    for (int c = 0; c < 2; ++c) constraints.hard.push_back(2 * pin + c);
  Eigen::SparseMatrix<double> system;
  const RowMatrix E = assemble_operator(energy);
  const SmoothingNorm norm(surface);
  const QuadraticProblem problem(E, norm, constraints,
                                 std::make_unique<CapturingSolver>(&system), energy.cancelling_couplings());
  return system;
}

using ThreadCount = int (*)();

/// Exit code and output (stdout and stderr) of `command` run by /bin/sh.
std::pair<int, std::string> run_shell(const std::string& command) {
  std::string output;
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (!pipe) return {-1, output};
  std::array<char, 4096> buffer;
  size_t n;
  while ((n = fread(buffer.data(), 1, buffer.size(), pipe)) > 0) output.append(buffer.data(), n);
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status), output};
}

TEST(CholmodOpenBlas, SplitFactorisationsOnTwoThreadsSolveAsTheWholeOne) {
  if (!has_cholmod()) GTEST_SKIP() << "this build has no cholmod backend";
  const auto openblas_threads = reinterpret_cast<ThreadCount>(dlsym(RTLD_DEFAULT, "openblas_get_num_threads"));
  if (std::getenv("SQE_TEST_EXPECT_OPENBLAS")) {
    ASSERT_NE(openblas_threads, nullptr) << "the BLAS is not OpenBLAS";
  }
  const int threads_before = openblas_threads ? openblas_threads() : 0;
  const Eigen::SparseMatrix<double> A = lscm_system(160);
  Eigen::MatrixXd b(A.rows(), 2);
  for (Eigen::Index r = 0; r < A.rows(); ++r) {
    b(r, 0) = std::sin(0.37 * static_cast<double>(r));
    b(r, 1) = 1.0 + static_cast<double>(r % 11);
  }
  const ThreadLimit limit(2);
  // The split first: the process's first BLAS calls are its two halves' at once. Several
  // times: two calls that overlap in the single-threaded build's buffers fail at random.
  constexpr int kRounds = 8;
  std::vector<Eigen::MatrixXd> split;
  for (int round = 0; round < kRounds; ++round) split.push_back(solve_with("cholmod:split=always", A, b));
  const Eigen::MatrixXd whole = solve_with("cholmod:split=never", A, b);
  ASSERT_EQ(whole.rows(), A.rows());
  EXPECT_LT((A * whole - b).norm() / b.norm(), 1e-7);  // LSCM's system: condition number ~1e7
  for (int round = 0; round < kRounds; ++round) {
    ASSERT_EQ(split[round].rows(), A.rows()) << "round " << round;
    EXPECT_LT((split[round] - whole).norm() / whole.norm(), 1e-8) << "round " << round;
  }
  if (openblas_threads) {
    EXPECT_EQ(openblas_threads(), threads_before) << "OpenBLAS's thread count was not restored";
  }
}

/// Folders that hold an OpenBLAS build's libblas.so.3.
std::vector<std::string> openblas_folders() {
  std::vector<std::string> candidates;
  if (const char* listed = std::getenv("SQE_TEST_OPENBLAS_DIRS")) {
    std::stringstream folders(listed);
    for (std::string folder; std::getline(folders, folder, ':');) candidates.push_back(folder);
  } else {
    for (const char* build : {"pthread", "serial", "openmp"})
      candidates.push_back(std::string("/usr/lib/x86_64-linux-gnu/openblas-") + build);
  }
  std::vector<std::string> found;
  for (const auto& folder : candidates)
    if (std::filesystem::exists(folder + "/libblas.so.3")) found.push_back(folder);
  return found;
}

TEST(CholmodOpenBlas, UnderEveryOpenBlasBuildOfThisMachine) {
  if (!has_cholmod()) GTEST_SKIP() << "this build has no cholmod backend";
  const std::vector<std::string> folders = openblas_folders();
  if (folders.empty())
    GTEST_SKIP() << "no OpenBLAS build here (Debian's libopenblas0-pthread / -serial / -openmp, or SQE_TEST_OPENBLAS_DIRS)";
  const std::string self = std::filesystem::read_symlink("/proc/self/exe").string();
  for (const auto& folder : folders) {
    const auto [exit_code, output] = run_shell("LD_LIBRARY_PATH='" + folder + "'${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH} SQE_TEST_EXPECT_OPENBLAS=1 OPENBLAS_NUM_THREADS=2 '" +
                                 self + "' --gtest_filter=CholmodOpenBlas.SplitFactorisationsOnTwoThreadsSolveAsTheWholeOne");
    EXPECT_EQ(exit_code, 0) << folder << ":\n" << output;
    EXPECT_NE(output.find("[  PASSED  ] 1 test"), std::string::npos) << folder << ":\n" << output;
  }
}

}  // namespace
}  // namespace sqe
