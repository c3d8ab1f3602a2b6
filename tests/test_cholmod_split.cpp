// The cholmod backend's split factorisation (split=auto / always / never): two halves of the
// matrix graph and their separator's dense Schur complement, against the whole factorisation;
// and the prepared (simplicial, zeros left out) factor on a system with exact zeros in its
// symbolic pattern (LSCM's decoupled u and v), which CHOLMOD's block solves misread before.
#include <Eigen/Dense>
#include <algorithm>
#include <vector>

#include "sqe/apps/parametrization.h"
#include "sqe/apps/planar_deformation.h"
#include "sqe/assembly.h"
#include "sqe/energies/lscm.h"
#include "sqe/errors.h"
#include "sqe/mesh_generators.h"
#include "sqe/io/mesh_io.h"
#include "sqe/parallelism.h"
#include "sqe/quadratic_problem.h"
#include "sqe/smoothing_norm.h"
#include "test_support.h"

namespace sqe {
namespace {

using Sparse = Eigen::SparseMatrix<double>;

bool has_cholmod() {
  const auto names = linear_solver_names();
  return std::find(names.begin(), names.end(), "cholmod") != names.end();
}

/// Hands the matrix it is given to an ldlt and keeps a copy.
class KeepsTheMatrix final : public LinearSolver {
 public:
  Sparse matrix;
  std::string name() const override { return "keeps-the-matrix"; }

 private:
  SolverStatus do_analyze(const Sparse& a) override {
    matrix = a;
    return inner_->analyze(a);
  }
  SolverStatus do_factorize(const Sparse& a) override { return inner_->factorize(a); }
  SolverStatus do_solve(const Eigen::MatrixXd& b, Eigen::MatrixXd& x) const override { return inner_->solve(b, x); }
  std::unique_ptr<LinearSolver> inner_ = make_linear_solver(parse_solver_config("ldlt"));
};

/// The factorised block of LSCM at beta 0 on a generated disk with the default pins (the u-v
/// couplings that cancel left out): 2|V| - 4 unknowns.
Sparse lscm_matrix(const Mesh& disk) {
  const LscmEnergy energy(disk);
  const HandleSet pins = default_pins(disk);
  Constraints constraints;
  for (int p = 0; p < 2; ++p)
    for (int c = 0; c < 2; ++c) constraints.hard.push_back(2 * pins.vertices[p] + c);
  std::unique_ptr<KeepsTheMatrix> keeps = std::make_unique<KeepsTheMatrix>();
  KeepsTheMatrix& kept = *keeps;
  const SmoothingNorm norm(disk);
  const RowMatrix E = assemble_operator(energy);
  const QuadraticProblem problem(E, norm, constraints,
                                 std::unique_ptr<LinearSolver>(std::move(keeps)),
                                 energy.cancelling_couplings());
  return kept.matrix;
}

/// diag(A, B): two components, which a separator need not cut.
Sparse block_diagonal(const Sparse& A, const Sparse& B) {
  std::vector<Eigen::Triplet<double>> entries;
  for (const auto& [M, offset] : {std::pair<const Sparse&, Eigen::Index>{A, 0}, {B, A.rows()}})
    for (Eigen::Index j = 0; j < M.outerSize(); ++j)
      for (Sparse::InnerIterator it(M, j); it; ++it) entries.emplace_back(it.row() + offset, it.col() + offset, it.value());
  Sparse D(A.rows() + B.rows(), A.cols() + B.cols());
  D.setFromTriplets(entries.begin(), entries.end());
  return D;
}

double relative_residual(const Sparse& A, const Eigen::MatrixXd& x, const Eigen::MatrixXd& b) {
  return (A * x - b).norm() / b.norm();
}

/// The residuals of solves before and after prepare_repeated_solves, for each configuration.
void expect_prepared_solves_solve(const Sparse& A, const std::string& what) {
  const Eigen::MatrixXd B = test::random_matrix(A.rows(), 2, 3);
  for (const char* config : {"cholmod:split=never", "cholmod:split=always"}) {
    auto solver = make_linear_solver(parse_solver_config(config));
    ASSERT_TRUE(solver->analyze(A).success && solver->factorize(A).success) << config;
    Eigen::MatrixXd before, after, one;
    ASSERT_TRUE(solver->solve(B, before).success);
    solver->prepare_repeated_solves();
    ASSERT_TRUE(solver->solve(B, after).success);
    ASSERT_TRUE(solver->solve(B.col(0), one).success);
    EXPECT_LT(relative_residual(A, before, B), 1e-9) << what << ", " << config;
    EXPECT_LT(relative_residual(A, after, B), 1e-9) << what << ", " << config;
    EXPECT_LT(relative_residual(A, one, B.col(0)), 1e-9) << what << ", " << config;
  }
}

// Before the fix the prepared solves of these systems had residuals of 30-1000: leaving the
// zeros out made columns look like blocks of CHOLMOD's simplicial solve that were not (the
// generated disk: in the split's halves; the horse: in the whole factor).
TEST(CholmodPreparedSolves, SolveASystemWithExactZerosInItsPattern) {
  if (!has_cholmod()) GTEST_SKIP() << "built without CHOLMOD";
  expect_prepared_solves_solve(lscm_matrix(curved_patch(40, 0.3)), "generated disk");
}

TEST(CholmodPreparedSolves, SolveLscmOnARealDisk) {
  if (!has_cholmod()) GTEST_SKIP() << "built without CHOLMOD";
  SQE_REQUIRE_DATA_FILE(path, "public/disk_horse_cut.obj");
  expect_prepared_solves_solve(lscm_matrix(read_mesh(path).mesh), "horse disk");
}

TEST(CholmodSplit, AgreesWithTheWholeFactorisation) {
  if (!has_cholmod()) GTEST_SKIP() << "built without CHOLMOD";
  // LSCM disks; a random graph with no small separator, whose halves AMD orders with high fill
  // (the split orders them by nested dissection) and whose postorder would move the separator;
  // two components.
  const std::vector<Sparse> matrices = {
      lscm_matrix(curved_patch(60, 0.3)), lscm_matrix(curved_patch(25, 0.3)), test::random_spd(1200, 8, 5),
      block_diagonal(lscm_matrix(curved_patch(20, 0.3)), lscm_matrix(curved_patch(22, 0.2)))};
  for (const Sparse& A : matrices) {
    const Eigen::MatrixXd B = test::random_matrix(A.rows(), 3, 7);
    auto whole = make_linear_solver(parse_solver_config("cholmod:split=never"));
    auto split = make_linear_solver(parse_solver_config("cholmod:split=always"));
    ASSERT_TRUE(whole->analyze(A).success);
    const SolverStatus whole_status = whole->factorize(A);
    const SolverStatus analysed = split->analyze(A);
    ASSERT_TRUE(analysed.success) << analysed.message;  // always: a failure when the split cannot be made
    const SolverStatus split_status = split->factorize(A);
    ASSERT_TRUE(whole_status.success && split_status.success) << split_status.message;
    Eigen::MatrixXd x_whole, x_split;
    ASSERT_TRUE(whole->solve(B, x_whole).success && split->solve(B, x_split).success);
    EXPECT_LT(relative_residual(A, x_split, B), 1e-10);
    EXPECT_LT((x_split - x_whole).cwiseAbs().maxCoeff(), 1e-9 * x_whole.cwiseAbs().maxCoeff());
    EXPECT_FALSE(x_split == x_whole) << "the same bits: was the split made?";
    // An uncompressed matrix (Eigen's per-column free space) is split as its compressed self.
    Sparse uncompressed = A;
    uncompressed.uncompress();
    auto from_uncompressed = make_linear_solver(parse_solver_config("cholmod:split=always"));
    Eigen::MatrixXd x_uncompressed;
    ASSERT_TRUE(from_uncompressed->analyze(uncompressed).success && from_uncompressed->factorize(uncompressed).success);
    ASSERT_TRUE(from_uncompressed->solve(B, x_uncompressed).success);
    EXPECT_TRUE(x_uncompressed == x_split);
    // The pivot ratio is that of one Cholesky factor of A in another ordering: the same order of
    // magnitude (min / max diagonal of L squared), not the same number.
    ASSERT_TRUE(whole_status.pivot_ratio && split_status.pivot_ratio);
    EXPECT_GT(*split_status.pivot_ratio, 0.05 * *whole_status.pivot_ratio);
    EXPECT_LT(*split_status.pivot_ratio, 20.0 * *whole_status.pivot_ratio);
    // New values on the kept analysis, also after a prepare.
    split->prepare_repeated_solves();
    Eigen::MatrixXd prepared;
    ASSERT_TRUE(split->solve(B, prepared).success);
    EXPECT_LT((prepared - x_split).cwiseAbs().maxCoeff(), 1e-11 * x_split.cwiseAbs().maxCoeff());
    const Sparse doubled = 2.0 * A;
    ASSERT_TRUE(split->factorize(doubled).success);
    EXPECT_EQ(split->analysis_count(), 1);
    Eigen::MatrixXd refactorized;
    ASSERT_TRUE(split->solve(B, refactorized).success);
    EXPECT_LT((refactorized - 0.5 * x_split).cwiseAbs().maxCoeff(), 1e-11 * x_split.cwiseAbs().maxCoeff());
  }
}

TEST(CholmodSplit, GivesTheSameBitsForAnyThreadCount) {
  if (!has_cholmod()) GTEST_SKIP() << "built without CHOLMOD";
  const Sparse A = lscm_matrix(curved_patch(60, 0.3));
  const Eigen::MatrixXd B = test::random_matrix(A.rows(), 2, 9);
  Eigen::MatrixXd results[2][2];  // [threads - 1][prepared]
  for (int threads = 1; threads <= 2; ++threads) {
    const ThreadLimit limit(threads);
    auto solver = make_linear_solver(parse_solver_config("cholmod:split=always"));
    ASSERT_TRUE(solver->analyze(A).success && solver->factorize(A).success);
    ASSERT_TRUE(solver->solve(B, results[threads - 1][0]).success);
    solver->prepare_repeated_solves();
    ASSERT_TRUE(solver->solve(B, results[threads - 1][1]).success);
  }
  EXPECT_TRUE(results[0][0] == results[1][0]);
  EXPECT_TRUE(results[0][1] == results[1][1]);
}

TEST(CholmodSplit, ReportsWhatItCannotDo) {
  if (!has_cholmod()) GTEST_SKIP() << "built without CHOLMOD";
  // Not positive definite: the indefinite sign shows in a half or in the Schur complement.
  Sparse indefinite = lscm_matrix(curved_patch(25, 0.3));
  indefinite.coeffRef(indefinite.rows() / 2, indefinite.rows() / 2) = -1e6;
  auto solver = make_linear_solver(parse_solver_config("cholmod:split=always"));
  ASSERT_TRUE(solver->analyze(indefinite).success);
  const SolverStatus status = solver->factorize(indefinite);
  EXPECT_FALSE(status.success);
  EXPECT_NE(status.message.find("not positive definite"), std::string::npos) << status.message;
  Eigen::MatrixXd x;
  EXPECT_FALSE(solver->solve(Eigen::MatrixXd::Ones(indefinite.rows(), 1), x).success);
  // A 1 x 1 matrix has no two halves: always says so, auto factorises it whole.
  Sparse tiny(1, 1);
  tiny.insert(0, 0) = 2.0;
  const SolverStatus refused = make_linear_solver(parse_solver_config("cholmod:split=always"))->analyze(tiny);
  EXPECT_FALSE(refused.success);
  EXPECT_NE(refused.message.find("split=always"), std::string::npos) << refused.message;
  EXPECT_TRUE(make_linear_solver(parse_solver_config("cholmod"))->analyze(tiny).success);
  // Option values.
  EXPECT_THROW(make_linear_solver(parse_solver_config("cholmod:split=sometimes")), InvalidArgument);
  EXPECT_THROW(make_linear_solver(parse_solver_config("cholmod:split=always,ordering=metis")), InvalidArgument);
  EXPECT_NO_THROW(make_linear_solver(parse_solver_config("cholmod:split=never,ordering=metis")));
  EXPECT_EQ(linear_solver_option_keys("cholmod"), (std::vector<std::string>{"ordering", "split"}));
}

// split=auto splits from 50 000 unknowns on, whatever the factor's flops: an LSCM disk of
// 51 838 free unknowns gets split=always's bits, one of 45 598 split=never's.
TEST(CholmodSplit, AutoSplitsFromFiftyThousandUnknowns) {
  if (!has_cholmod()) GTEST_SKIP() << "no cholmod backend in this build";
  for (const auto& [cells, split] : {std::pair<int, bool>{160, true}, {150, false}}) {
    const Mesh disk = curved_patch(cells, 0.3);  // (cells + 1)^2 vertices, two of them pinned
    ParametrizeOptions options;
    options.solver = parse_solver_config("cholmod");
    const Eigen::MatrixXd automatic = parametrize(disk, nullptr, options).uv;
    options.solver = parse_solver_config(split ? "cholmod:split=always" : "cholmod:split=never");
    const Eigen::MatrixXd fixed = parametrize(disk, nullptr, options).uv;
    ASSERT_EQ(automatic.rows(), disk.vertex_count());
    EXPECT_EQ((automatic - fixed).cwiseAbs().maxCoeff(), 0.0) << cells;
    options.solver = parse_solver_config(split ? "cholmod:split=never" : "cholmod:split=always");
    const Eigen::MatrixXd other = parametrize(disk, nullptr, options).uv;
    EXPECT_LT((automatic - other).cwiseAbs().maxCoeff(), 1e-8) << cells << ": the two factorisations agree to round-off";
  }
}

// Each half's nested dissection calls METIS, whose random state is global: run at once, the
// halves' orderings (and so the factor's bits) varied from run to run on this 160k-triangle
// system (every run differed; the analyses now take turns).
TEST(CholmodSplit, TheSameBitsOnEveryRunAndForOneOrTwoThreads) {
  if (!has_cholmod()) GTEST_SKIP() << "no cholmod backend in this build";
  // 283 x 283 squares of the unit square, each split along the same diagonal.
  const int cells = 283;
  Mesh grid;
  grid.vertices.resize((cells + 1) * (cells + 1), 2);
  grid.elements.resize(2 * cells * cells, 3);
  for (int j = 0; j <= cells; ++j)
    for (int i = 0; i <= cells; ++i) grid.vertices.row(j * (cells + 1) + i) = Eigen::RowVector2d(i, j) / cells;
  for (int j = 0, t = 0; j < cells; ++j)
    for (int i = 0; i < cells; ++i, t += 2) {
      const int a = j * (cells + 1) + i, b = a + 1, c = a + cells + 1, d = c + 1;
      grid.elements.row(t) << a, b, d;
      grid.elements.row(t + 1) << a, d, c;
    }
  HandleSet handles;
  std::vector<Index> right;
  for (Index v = 0; v < grid.vertex_count(); ++v) {
    if (grid.vertices(v, 0) < 1e-9) handles.vertices.push_back(v);
    if (grid.vertices(v, 0) > 1 - 1e-9) right.push_back(v);
  }
  const size_t fixed = handles.vertices.size();
  handles.vertices.insert(handles.vertices.end(), right.begin(), right.end());
  handles.positions = grid.vertices(handles.vertices, Eigen::all);
  handles.positions.bottomRows(static_cast<Index>(right.size())).rowwise() += Eigen::RowVector2d(0.3, 0.4);
  ASSERT_GT(fixed, 0u);
  PlanarDeformOptions options;
  options.norm.beta = 0.3;
  options.solver = parse_solver_config("cholmod");  // split=auto: split at this size
  const Eigen::MatrixXd first = deform_planar(grid, handles, options).result.positions;
  EXPECT_EQ((deform_planar(grid, handles, options).result.positions - first).cwiseAbs().maxCoeff(), 0.0);
  const ThreadLimit one(1);
  EXPECT_EQ((deform_planar(grid, handles, options).result.positions - first).cwiseAbs().maxCoeff(), 0.0);
}

}  // namespace
}  // namespace sqe
