// The constrained quadratic problem against an independent dense KKT (Lagrange multiplier)
// solution; constraint errors; floating components.
#include <Eigen/Dense>
#include <thread>

#include "sqe/energies/linear_planar_deformation.h"
#include "sqe/energies/tikhonov.h"
#include "sqe/energy_minimizer.h"
#include "sqe/errors.h"
#include "sqe/gradient_operator.h"
#include "sqe/quadratic_problem.h"
#include "test_support.h"

namespace sqe {
namespace {

/// argmin ||E u - c||^2_W + sum_s w_s (u_s - t_s)^2 s.t. u_h = v_h, from the dense KKT system.
Eigen::MatrixXd dense_kkt(const Eigen::MatrixXd& E, const Eigen::MatrixXd& W, const Eigen::MatrixXd& c,
                          const Constraints& k, const Eigen::MatrixXd& values, const Eigen::MatrixXd& soft_targets) {
  const Index N = E.cols(), H = static_cast<Index>(k.hard.size());
  Eigen::MatrixXd Q = E.transpose() * W * E;
  Eigen::MatrixXd b = E.transpose() * W * c;
  for (size_t s = 0; s < k.soft.size(); ++s) {
    Q(k.soft[s], k.soft[s]) += k.soft_weights[s];
    b.row(k.soft[s]) += k.soft_weights[s] * soft_targets.row(static_cast<Index>(s));
  }
  Eigen::MatrixXd kkt = Eigen::MatrixXd::Zero(N + H, N + H);
  kkt.topLeftCorner(N, N) = Q;
  for (Index h = 0; h < H; ++h) kkt(N + h, k.hard[h]) = kkt(k.hard[h], N + h) = 1.0;
  Eigen::MatrixXd rhs(N + H, c.cols());
  rhs << b, values;
  return kkt.fullPivLu().solve(rhs).topRows(N);
}

using test::random_matrix;

TEST(QuadraticProblem, CoupledWithInteriorHardAndSoftConstraintsMatchesKkt) {
  const Mesh mesh = test::jittered_grid(5, 4, 2);
  const AsapEnergy asap(mesh);
  const SmoothingNorm norm(mesh, {0.4, {}, false});
  const RowMatrix E = assemble_operator(asap);
  Constraints k;
  k.hard = {0, 1, 2 * 14, 2 * 14 + 1, 2 * 29};  // vertex 0, interior vertex 14, one coordinate of vertex 29
  k.soft = {2 * 5, 2 * 5 + 1, 2 * 24 + 1};
  k.soft_weights = {10.0, 10.0, 0.5};
  const QuadraticProblem problem(E, norm, k, parse_solver_config("ldlt"));
  const Eigen::MatrixXd c = random_matrix(E.rows(), 2, 1);
  const Eigen::MatrixXd values = random_matrix(5, 2, 2), soft = random_matrix(3, 2, 3);
  const SolveResult result = problem.solve(c, values, soft);
  ASSERT_TRUE(result.status.success) << result.status.message;
  const Eigen::MatrixXd expected = dense_kkt(Eigen::MatrixXd(E), Eigen::MatrixXd(norm.matrix(4)), c, k, values, soft);
  EXPECT_LT((result.solution - expected).cwiseAbs().maxCoeff(), 1e-9 * expected.cwiseAbs().maxCoeff());
  for (size_t h = 0; h < k.hard.size(); ++h) EXPECT_EQ(result.solution.row(k.hard[h]), values.row(static_cast<Index>(h)));
}

/// A solver by name; cg to 1e-14 so that it agrees with the direct ones.
SolverOptions options_for_test(const std::string& name) {
  SolverOptions options = parse_solver_config(name);
  options.iterative.tolerance = 1e-14;
  return options;
}

TEST(QuadraticProblem, PreparedForRepeatedSolvesMatchesTheKktSolutionAndSurvivesRefactorize) {
  // Prepared at beta 0: the right-hand side from the kept (E^T A_n)_free, the simplicial solve.
  const Mesh mesh = test::jittered_grid(6, 5, 3);
  const AsapEnergy asap(mesh);
  const RowMatrix E = assemble_operator(asap);
  Constraints k;
  k.hard = {0, 1, 2 * 14, 2 * 14 + 1, 2 * 29};
  k.soft = {2 * 5, 2 * 5 + 1, 2 * 24 + 1};
  k.soft_weights = {10.0, 10.0, 0.5};
  const Eigen::MatrixXd c = random_matrix(E.rows(), 2, 1);
  const Eigen::MatrixXd values = random_matrix(5, 2, 2), soft = random_matrix(3, 2, 3);
  const SmoothingNorm plain(mesh), smoothed(mesh, {0.3, {}, false});
  for (const char* solver : {"cholmod", "ldlt", "cg"}) {
    QuadraticProblem problem(E, plain, k, options_for_test(solver));
    const Eigen::MatrixXd before = problem.solve(c, values, soft).solution;
    problem.prepare_repeated_solves();
    problem.prepare_repeated_solves();
    const Eigen::MatrixXd after = problem.solve(c, values, soft).solution;
    const Eigen::MatrixXd expected = dense_kkt(Eigen::MatrixXd(E), Eigen::MatrixXd(plain.matrix(4)), c, k, values, soft);
    const double scale = expected.cwiseAbs().maxCoeff();
    EXPECT_LT((before - expected).cwiseAbs().maxCoeff(), 1e-9 * scale) << solver;
    EXPECT_LT((after - expected).cwiseAbs().maxCoeff(), 1e-9 * scale) << solver;
    EXPECT_LT((after - before).cwiseAbs().maxCoeff(), 1e-11 * scale) << solver;
    // Another norm: the kept operator belongs to the old one and goes; prepared again, still right.
    ASSERT_TRUE(problem.refactorize(smoothed).success);
    problem.prepare_repeated_solves();
    const Eigen::MatrixXd regularised = problem.solve(c, values, soft).solution;
    const Eigen::MatrixXd expected_smoothed =
        dense_kkt(Eigen::MatrixXd(E), Eigen::MatrixXd(smoothed.matrix(4)), c, k, values, soft);
    EXPECT_LT((regularised - expected_smoothed).cwiseAbs().maxCoeff(), 1e-9 * scale) << solver;
    ASSERT_TRUE(problem.refactorize(plain).success);
    problem.prepare_repeated_solves();
    EXPECT_LT((problem.solve(c, values, soft).solution - expected).cwiseAbs().maxCoeff(), 1e-9 * scale) << solver;
  }
}

TEST(QuadraticProblem, PerCoordinateColumnsShareOneFactorisation) {
  const Mesh mesh = test::jittered_grid(6, 5, 3);
  const SmoothingNorm norm(mesh, {0.25, {}, false});
  const RowMatrix G = gradient_operator(mesh);  // n = 2 per triangle, unknowns = vertices
  Constraints k;
  k.hard = {0, 17, 41};
  const QuadraticProblem problem(G, norm, k, parse_solver_config("cholmod"));
  const Eigen::MatrixXd c = random_matrix(G.rows(), 3, 4), values = random_matrix(3, 3, 5);
  const SolveResult result = problem.solve(c, values);
  ASSERT_TRUE(result.status.success);
  const Eigen::MatrixXd expected = dense_kkt(Eigen::MatrixXd(G), Eigen::MatrixXd(norm.matrix(2)), c, k, values, {});
  EXPECT_LT((result.solution - expected).cwiseAbs().maxCoeff(), 1e-9 * expected.cwiseAbs().maxCoeff());
  EXPECT_EQ(problem.factorization_count(), 1);
}

TEST(QuadraticProblem, EnergiesOfTheSolutionAddUp) {
  const Mesh mesh = test::jittered_grid(8, 6, 5);
  const AsapEnergy asap(mesh);
  const double beta = 0.3;
  const SmoothingNorm norm(mesh, {beta, {}, false});
  const EnergyMinimizer minimizer(asap, norm, {{0, 8, 62}, {}, {}});
  Eigen::MatrixXd handles(3, 2);
  handles << 0, 0, 8, 1, 1, 7;
  const MinimizerResult r = minimizer.solve(handles);
  ASSERT_TRUE(r.status.success);
  EXPECT_GT(r.integral_energy, 0.0);
  EXPECT_NEAR(r.element_energy.sum(), r.integral_energy, 1e-12 * r.integral_energy);
  EXPECT_NEAR(r.energy, (1 - beta) * r.integral_energy + beta * r.variation_energy, 1e-12 * r.energy);
  // The minimiser: perturbing a free vertex increases the energy.
  Eigen::MatrixXd moved = r.positions;
  moved(30, 0) += 1e-3;
  EXPECT_GT(norm.squared_norm(minimizer.residual(moved)), r.energy);
}

TEST(QuadraticProblem, ConstraintErrors) {
  const Mesh mesh = planar_grid(3, 3);
  const AsapEnergy asap(mesh);
  const SmoothingNorm norm(mesh);
  const RowMatrix E = assemble_operator(asap);
  auto message = [&](const Constraints& k, const std::string& solver = "auto") {
    try {
      QuadraticProblem(E, norm, k, parse_solver_config(solver));
    } catch (const InvalidArgument& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  EXPECT_EQ(message({{3, 3}, {}, {}}), "unknown 3 has two hard constraints (entries 0 and 1)");
  EXPECT_EQ(message({{3}, {3}, {1.0}}), "conflicting constraints: unknown 3 is both hard and soft");
  EXPECT_EQ(message({{32}, {}, {}}), "hard constraint on unknown 32, out of range [0, 32)");
  EXPECT_EQ(message({{-1}, {}, {}}), "hard constraint on unknown -1, out of range [0, 32)");
  EXPECT_EQ(message({{}, {4}, {0.0}}), "soft constraint 0 needs a finite weight > 0");
  EXPECT_EQ(message({{}, {4}, {}}), "soft constraints: 1 unknowns but 0 weights");
  EXPECT_EQ(message({{0, 1}, {}, {}}, "magic"), "unknown solver 'magic'; known solvers: auto, ldlt, cholmod, cg, petsc");
  Constraints all;
  for (Index u = 0; u < 32; ++u) all.hard.push_back(u);
  EXPECT_EQ(message(all), "every unknown is fixed by a hard constraint: nothing to solve");

  const QuadraticProblem ok(E, norm, {{0, 1, 2, 3}, {}, {}});
  EXPECT_THROW(ok.solve(Eigen::MatrixXd::Zero(E.rows(), 1), Eigen::MatrixXd::Zero(3, 1)), InvalidArgument);
  Eigen::MatrixXd nan_values = Eigen::MatrixXd::Zero(4, 1);
  nan_values(2, 0) = std::nan("");
  EXPECT_THROW(ok.solve(Eigen::MatrixXd::Zero(E.rows(), 1), nan_values), InvalidArgument);
}

TEST(QuadraticProblem, UnderconstrainedSystemIsAStatusNotACrash) {
  // One handle cannot fix a similarity: the reduced system is singular.
  const Mesh mesh = planar_grid(3, 3);
  const AsapEnergy asap(mesh);
  const SmoothingNorm norm(mesh);
  const RowMatrix E = assemble_operator(asap);
  for (const char* solver : {"ldlt", "cholmod"}) {
    const QuadraticProblem problem(E, norm, {{0, 1}, {}, {}}, parse_solver_config(solver));
    EXPECT_FALSE(problem.factorization_status().success) << solver;
    const SolveResult r = problem.solve(Eigen::MatrixXd::Zero(E.rows(), 1), Eigen::MatrixXd::Zero(2, 1));
    EXPECT_FALSE(r.status.success);
    EXPECT_NE(r.status.message.find("not positive definite"), std::string::npos) << r.status.message;
  }
  // The minimizer refuses it up front, naming the component.
  try {
    EnergyMinimizer(asap, norm, {{0}, {}, {}});
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_STREQ(e.what(),
                 "1 of 1 connected components is left floating by the constraints: component 0 (16 vertices, e.g. "
                 "vertex 0) has 1 constrained vertices, the energy needs 2");
  }
}

TEST(QuadraticProblem, ConstSolveIsThreadSafeAndTheWarmStartExplicit) {
  const Mesh mesh = test::jittered_grid(20, 15, 6);
  const SmoothingNorm norm(mesh, {0.3, {}, false});
  const RowMatrix G = gradient_operator(mesh);
  Constraints k;
  k.hard = {0, 20, 15 * 21};
  SolverOptions cg = parse_solver_config("cg:tolerance=1e-12");
  for (const SolverOptions& options : {parse_solver_config("ldlt"), cg}) {
    const QuadraticProblem problem(G, norm, k, options);
    constexpr int threads = 4;
    std::vector<Eigen::MatrixXd> c, serial(threads), parallel(threads);
    const Eigen::MatrixXd values = random_matrix(3, 2, 8);
    for (int t = 0; t < threads; ++t) {
      c.push_back(random_matrix(G.rows(), 2, 20 + t));
      serial[t] = problem.solve(c[t], values).solution;
    }
    std::vector<std::thread> workers;
    for (int t = 0; t < threads; ++t)
      workers.emplace_back([&, t] {
        for (int repeat = 0; repeat < 5; ++repeat) parallel[t] = problem.solve(c[t], values).solution;
      });
    for (auto& w : workers) w.join();
    for (int t = 0; t < threads; ++t)
      EXPECT_LT((parallel[t] - serial[t]).cwiseAbs().maxCoeff(), 1e-9 * serial[t].cwiseAbs().maxCoeff())
          << options.name << " thread " << t;
    // The same solve twice does the same work: nothing is remembered between calls...
    const SolveResult first = problem.solve(c[0], values), again = problem.solve(c[0], values);
    EXPECT_EQ(first.status.iterations, again.status.iterations);
    // ...unless the caller passes the previous solution as the initial guess.
    const SolveResult warm = problem.solve(c[0], values, Eigen::MatrixXd(), first.solution);
    ASSERT_TRUE(warm.status.success);
    if (options.name == "cg") {
      EXPECT_GT(first.status.iterations, 5);
      EXPECT_LE(warm.status.iterations, 1);
    }
    EXPECT_LT((warm.solution - first.solution).cwiseAbs().maxCoeff(), 1e-9 * first.solution.cwiseAbs().maxCoeff());
  }
}

/// The split as the problem did it before split_free_fixed: triplets of the free-free and
/// free-fixed entries (the soft weights appended), then setFromTriplets.
FreeFixedBlocks reference_split(const SparseMatrix& Q, const Constraints& k,
                                const CancellingCouplings* cancelling = nullptr) {
  std::vector<Index> position(Q.cols(), 0);
  for (size_t h = 0; h < k.hard.size(); ++h) position[k.hard[h]] = -1 - static_cast<Index>(h);
  Index free = 0;
  for (Index& p : position)
    if (p >= 0) p = free++;
  std::vector<Eigen::Triplet<double>> ff, fc;
  for (Index col = 0; col < Q.outerSize(); ++col)
    for (SparseMatrix::InnerIterator it(Q, col); it; ++it) {
      const Index r = position[it.row()], c = position[col];
      if (r < 0 || (cancelling && cancelling->cancels(it.row(), col))) continue;
      if (c >= 0) ff.emplace_back(r, c, it.value());
      else fc.emplace_back(r, -1 - c, it.value());
    }
  for (size_t s = 0; s < k.soft.size(); ++s) ff.emplace_back(position[k.soft[s]], position[k.soft[s]], k.soft_weights[s]);
  FreeFixedBlocks blocks;
  blocks.free_free.resize(free, free);
  blocks.free_free.setFromTriplets(ff.begin(), ff.end());
  blocks.free_fixed.resize(free, static_cast<Index>(k.hard.size()));
  blocks.free_fixed.setFromTriplets(fc.begin(), fc.end());
  return blocks;
}

/// Same shape, same stored pattern (explicit zeros included) and bit-identical values.
void expect_identical(const SparseMatrix& a, const SparseMatrix& b, const char* what) {
  ASSERT_EQ(a.rows(), b.rows()) << what;
  ASSERT_EQ(a.cols(), b.cols()) << what;
  ASSERT_EQ(a.nonZeros(), b.nonZeros()) << what;
  for (Index j = 0; j <= a.cols(); ++j) ASSERT_EQ(a.outerIndexPtr()[j], b.outerIndexPtr()[j]) << what << " column " << j;
  for (Index k = 0; k < a.nonZeros(); ++k) {
    ASSERT_EQ(a.innerIndexPtr()[k], b.innerIndexPtr()[k]) << what << " entry " << k;
    ASSERT_EQ(a.valuePtr()[k], b.valuePtr()[k]) << what << " entry " << k;
  }
}

TEST(QuadraticProblem, SplitFreeFixedEqualsTheTripletSplit) {
  const Mesh mesh = test::jittered_grid(7, 5, 9);
  const AsapEnergy asap(mesh);
  const RowMatrix E = assemble_operator(asap);
  for (double beta : {0.0, 0.4}) {
    const SmoothingNorm norm(mesh, {beta, {}, false});
    const SparseMatrix Q = norm.normal_matrix(E);
    Constraints k;
    k.hard = {2 * 30 + 1, 0, 1, 2 * 17, 2 * 17 + 1, 2 * 47};  // unsorted, interior, one coordinate
    k.soft = {2 * 5, 2 * 5 + 1, 2 * 24 + 1, 2 * 30};
    k.soft_weights = {10.0, 10.0, 0.5, 3.0};
    const FreeFixedBlocks blocks = split_free_fixed(Q, k), reference = reference_split(Q, k);
    expect_identical(blocks.free_free, reference.free_free, "Q_ff");
    expect_identical(blocks.free_fixed, reference.free_fixed, "Q_fc");
  }
  // A soft unknown without a stored diagonal (column 1 is empty, column 3 holds only row 0, and an
  // explicit zero at (2, 2)) gets the weight alone, in row order; hard columns keep their zeros.
  std::vector<Eigen::Triplet<double>> entries = {{0, 0, 2.0}, {2, 0, -1.0}, {0, 2, -1.0}, {2, 2, 0.0},
                                                 {0, 3, 0.5}, {3, 0, 0.5},  {4, 4, 1.0}, {2, 4, 0.0},
                                                 {4, 2, 0.0}, {3, 4, 7.0},  {4, 3, 7.0}};
  SparseMatrix Q(5, 5);
  Q.setFromTriplets(entries.begin(), entries.end());
  Constraints k;
  k.hard = {4};
  k.soft = {3, 1, 2};
  k.soft_weights = {1.5, 2.5, 4.0};
  const FreeFixedBlocks blocks = split_free_fixed(Q, k), reference = reference_split(Q, k);
  expect_identical(blocks.free_free, reference.free_free, "small Q_ff");
  expect_identical(blocks.free_fixed, reference.free_fixed, "small Q_fc");
  EXPECT_EQ(blocks.free_free.coeff(1, 1), 2.5);
  EXPECT_EQ(blocks.free_fixed.nonZeros(), 2);  // rows 2 (explicit zero) and 3 of column 4

  EXPECT_THROW(split_free_fixed(SparseMatrix(3, 4), {}), InvalidArgument);
  EXPECT_THROW(split_free_fixed(SparseMatrix(3, 4), {}, nullptr), InvalidArgument);
  EXPECT_THROW(split_free_fixed(Q, {{5}, {}, {}}), InvalidArgument);
  EXPECT_THROW(split_free_fixed(Q, {{1, 1}, {}, {}}), InvalidArgument);
  EXPECT_THROW(split_free_fixed(Q, {{1}, {1}, {1.0}}), InvalidArgument);
}


/// Leaves out the couplings between the two coordinates of different vertices (a test mask, not
/// an identity of ASAP).
class CrossCoordinateCouplings final : public CancellingCouplings {
 public:
  bool cancels(Index row, Index col) const override { return (row ^ col) & 1 && row / 2 != col / 2; }
};

TEST(QuadraticProblem, SplitFreeFixedLeavesOutTheCancellingEntriesOfBothBlocks) {
  const Mesh mesh = test::jittered_grid(7, 5, 9);
  const AsapEnergy asap(mesh);
  const RowMatrix E = assemble_operator(asap);
  const SparseMatrix Q = SmoothingNorm(mesh).normal_matrix(E);
  Constraints k;
  k.hard = {2 * 30 + 1, 0, 1, 2 * 17};
  k.soft = {2 * 5, 2 * 24 + 1};
  k.soft_weights = {10.0, 0.5};
  const CrossCoordinateCouplings cross;
  const FreeFixedBlocks blocks = split_free_fixed(Q, k, &cross), reference = reference_split(Q, k, &cross);
  expect_identical(blocks.free_free, reference.free_free, "Q_ff");
  expect_identical(blocks.free_fixed, reference.free_fixed, "Q_fc");
  const FreeFixedBlocks whole = split_free_fixed(Q, k);
  EXPECT_LT(blocks.free_free.nonZeros(), whole.free_free.nonZeros());
  EXPECT_LT(blocks.free_fixed.nonZeros(), whole.free_fixed.nonZeros());
  // Only the named entries went: what is left equals the whole block there.
  for (Index col = 0; col < blocks.free_free.cols(); ++col)
    for (SparseMatrix::InnerIterator it(blocks.free_free, col); it; ++it)
      EXPECT_EQ(it.value(), whole.free_free.coeff(it.row(), col));
}

// --- a new norm (another beta) with the solver kept: refactorize(norm) ---

TEST(QuadraticProblem, RefactorizeWithANewNormKeepsTheAnalysisForEveryPositiveBeta) {
  const Mesh mesh = test::jittered_grid(7, 5, 4);
  const AsapEnergy asap(mesh);
  const RowMatrix E = assemble_operator(asap);
  Constraints k;
  k.hard = {0, 1, 2 * 20, 2 * 20 + 1, 2 * 47, 2 * 47 + 1};
  k.soft = {2 * 9};
  k.soft_weights = {5.0};
  const Eigen::MatrixXd c = random_matrix(E.rows(), 1, 6), values = random_matrix(6, 1, 7), soft = random_matrix(1, 1, 8);
  for (const std::string& solver : {"ldlt", "cholmod"}) {
    auto norm = std::make_unique<SmoothingNorm>(mesh, SmoothingNormOptions{0.1, {}, false});
    QuadraticProblem problem(E, *norm, k, parse_solver_config(solver));
    int factorizations = 1;
    for (const double beta : {0.3, 0.55, 0.9, 0.05}) {
      auto next = std::make_unique<SmoothingNorm>(mesh, SmoothingNormOptions{beta, {}, false});
      ASSERT_TRUE(problem.refactorize(*next).success) << solver << " beta " << beta;
      norm = std::move(next);  // the old norm goes only once the problem refers to the new one
      EXPECT_EQ(&problem.norm(), norm.get());
      const QuadraticProblem fresh(E, *norm, k, parse_solver_config(solver));
      const SolveResult reused = problem.solve(c, values, soft), expected = fresh.solve(c, values, soft);
      ASSERT_TRUE(reused.status.success && expected.status.success);
      EXPECT_LT((reused.solution - expected.solution).cwiseAbs().maxCoeff(), 1e-12) << solver << " beta " << beta;
      EXPECT_EQ(problem.analysis_count(), 1) << solver << " beta " << beta;
      EXPECT_EQ(problem.factorization_count(), ++factorizations) << solver;
    }
  }
}

TEST(QuadraticProblem, RefactorizeFromBetaZeroAnalysesOnceMore) {
  // A_n alone (beta = 0) has no D_n term: E^T A_n E has fewer entries than any beta > 0.
  const Mesh mesh = test::jittered_grid(5, 4, 5);
  const AsapEnergy asap(mesh);
  const RowMatrix E = assemble_operator(asap);
  const SmoothingNorm zero(mesh, {0.0, {}, false}), some(mesh, {0.2, {}, false}), more(mesh, {0.6, {}, false});
  EXPECT_LT(zero.normal_matrix(E).nonZeros(), some.normal_matrix(E).nonZeros());
  EXPECT_EQ(some.normal_matrix(E).nonZeros(), more.normal_matrix(E).nonZeros());
  Constraints k;
  k.hard = {0, 1, 2 * 29, 2 * 29 + 1};
  QuadraticProblem problem(E, zero, k, parse_solver_config("ldlt"));
  problem.refactorize(some);
  problem.refactorize(more);
  EXPECT_EQ(problem.analysis_count(), 2);
  EXPECT_EQ(problem.factorization_count(), 3);
  // Another number of sites is refused before anything changes.
  const SmoothingNorm other(test::jittered_grid(4, 4, 5), {0.2, {}, false});
  EXPECT_THROW(problem.refactorize(other), InvalidArgument);
  EXPECT_EQ(&problem.norm(), &more);
}

TEST(QuadraticProblem, BetaZeroWithTheFacetPatternSharesTheAnalysisOfEveryBeta) {
  const Mesh mesh = test::jittered_grid(5, 4, 5);
  const AsapEnergy asap(mesh);
  const RowMatrix E = assemble_operator(asap);
  SmoothingNormOptions patterned;
  patterned.facet_pattern_at_zero = true;
  const SmoothingNorm zero(mesh, patterned), plain_zero(mesh, {0.0, {}, false}), some(mesh, {0.2, {}, false});
  const SparseMatrix with_pattern = zero.normal_matrix(E), plain = plain_zero.normal_matrix(E);
  EXPECT_EQ(with_pattern.nonZeros(), some.normal_matrix(E).nonZeros());  // explicit zeros
  EXPECT_EQ((SparseMatrix(with_pattern - plain)).norm(), 0.0);          // the values of E^T A_n E exactly
  Constraints k;
  k.hard = {0, 1, 2 * 29, 2 * 29 + 1};
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(E.rows(), 1), values(4, 1);
  c.col(0) = E * Eigen::VectorXd::LinSpaced(E.cols(), 0.0, 1.0);
  values << 0.0, 0.0, 1.0, 0.5;
  QuadraticProblem problem(E, zero, k, parse_solver_config("ldlt"));
  const QuadraticProblem reference(E, plain_zero, k, parse_solver_config("ldlt"));
  const Eigen::MatrixXd x = problem.solve(c, values).solution, x_ref = reference.solve(c, values).solution;
  EXPECT_LT((x - x_ref).cwiseAbs().maxCoeff(), 1e-10 * x_ref.cwiseAbs().maxCoeff());
  problem.refactorize(some);
  EXPECT_EQ(problem.analysis_count(), 1);
  EXPECT_EQ(problem.factorization_count(), 2);
}

TEST(EnergyMinimizer, RefactorizeWithANewNormEqualsAFreshMinimizerAlsoWithExtraRows) {
  const Mesh mesh = test::jittered_grid(8, 4, 6);
  const AsapEnergy asap(mesh);
  const VertexConstraints handles = VertexConstraints::hard({0, 8, 44});
  const Eigen::MatrixXd positions = random_matrix(3, 2, 9);
  const ExtraRows extra = tikhonov_rows(asap, parse_tikhonov("tikhonov-u1"), 0.3);
  for (const ExtraRows* rows : {static_cast<const ExtraRows*>(nullptr), &extra}) {
    auto norm = std::make_unique<SmoothingNorm>(mesh, SmoothingNormOptions{0.0, {}, false});
    EnergyMinimizer minimizer(asap, *norm, handles, parse_solver_config("ldlt"), rows);
    for (const double beta : {0.2, 0.4, 0.7}) {
      auto next = std::make_unique<SmoothingNorm>(mesh, SmoothingNormOptions{beta, {}, false});
      ASSERT_TRUE(minimizer.refactorize(*next).success);
      norm = std::move(next);
      const EnergyMinimizer fresh(asap, *norm, handles, parse_solver_config("ldlt"), rows);
      const MinimizerResult reused = minimizer.solve(positions), expected = fresh.solve(positions);
      EXPECT_LT((reused.positions - expected.positions).cwiseAbs().maxCoeff(), 1e-12) << beta;
      EXPECT_NEAR(reused.energy, expected.energy, 1e-12 * std::max(1.0, expected.energy));
      EXPECT_NEAR(reused.variation_energy, expected.variation_energy, 1e-12 * std::max(1.0, expected.variation_energy));
    }
    EXPECT_EQ(minimizer.problem().analysis_count(), 2);  // beta 0, then one for every beta > 0
    EXPECT_EQ(minimizer.problem().factorization_count(), 4);
  }
  // A norm of another mesh is refused.
  const SmoothingNorm norm(mesh, {0.1, {}, false});
  EnergyMinimizer minimizer(asap, norm, handles);
  const SmoothingNorm elsewhere(test::jittered_grid(8, 4, 7), {0.1, {}, false});
  EXPECT_THROW(minimizer.refactorize(elsewhere), InvalidArgument);
}

TEST(EnergyMinimizer, EnergyWithTargetsIsTheEvaluationsEnergyBitForBit) {
  const Mesh mesh = test::jittered_grid(8, 4, 6);
  const AsapEnergy asap(mesh);
  const VertexConstraints handles = VertexConstraints::hard({0, 8, 44});
  const ExtraRows extra = tikhonov_rows(asap, parse_tikhonov("tikhonov-u1"), 0.3);
  const Eigen::MatrixXd positions = random_matrix(mesh.vertex_count(), 2, 4);
  for (const double beta : {0.0, 0.3})
    for (const ExtraRows* rows : {static_cast<const ExtraRows*>(nullptr), &extra}) {
      const SmoothingNorm norm(mesh, SmoothingNormOptions{beta, {}, false});
      const EnergyMinimizer minimizer(asap, norm, handles, parse_solver_config("ldlt"), rows);
      const Eigen::MatrixXd targets = minimizer.targets(positions);
      const MinimizerResult whole = minimizer.evaluate_with_targets(positions, targets);
      EXPECT_GT(whole.energy, 0.0);
      EXPECT_EQ(minimizer.energy_with_targets(positions, targets), whole.energy) << beta;
      // The local step's energy: one pass with the targets at beta 0, two passes otherwise.
      EXPECT_EQ(norm.site_weights() != nullptr, beta == 0.0);
      double energy = 0.0;
      EXPECT_TRUE(minimizer.targets_and_energy(positions, energy) == targets) << beta;
      EXPECT_EQ(energy, whole.energy) << beta;
      EXPECT_THROW(minimizer.targets_and_energy(positions.topRows(3), energy), InvalidArgument);
      EXPECT_THROW(minimizer.energy_with_targets(positions.topRows(3), targets), InvalidArgument);
      EXPECT_THROW(minimizer.energy_with_targets(positions, targets.topRows(3)), InvalidArgument);
    }
}

}  // namespace
}  // namespace sqe
