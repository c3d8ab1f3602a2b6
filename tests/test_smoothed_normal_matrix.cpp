// E^T W_n E gathered from E directly (SmoothedNormalMatrix, behind SmoothingNorm::normal_matrix)
// against the product it expands, (1-beta) E^T A_n E + beta (D_n E)^T B_n (D_n E) with D_n E
// formed explicitly; the in-place refill; the same bits for 1 and 2 threads; the problem's
// matrix formed again after it was freed.
#include <tbb/global_control.h>

#include <algorithm>
#include <atomic>
#include <random>
#include <thread>

#include "sqe/energies.h"
#include "sqe/errors.h"
#include "sqe/quadratic_problem.h"
#include "sqe/smoothed_normal_matrix.h"
#include "sqe/smoothing_norm.h"
#include "sqe/sparse_products.h"
#include "test_support.h"

namespace sqe {
namespace {

SmoothingNorm make_norm(const Mesh& mesh, double beta) {
  SmoothingNormOptions options;
  options.beta = beta;
  return SmoothingNorm(mesh, options);
}

/// The product with D_n E materialised (the assembly this file's code replaced).
SparseMatrix normal_through_differences(const SmoothingNorm& norm, const RowMatrix& E) {
  const int n = norm.components_of(E.rows());
  Eigen::VectorXd integral(E.rows());
  for (Index r = 0; r < E.rows(); ++r) integral(r) = (1.0 - norm.beta()) * norm.element_weights()(r / n);
  if (norm.beta() == 0.0) return weighted_gram({{E, integral}});
  const RowMatrix DE = facet_differences(norm.facets(), E, n);
  Eigen::VectorXd variation(DE.rows());
  for (Index r = 0; r < DE.rows(); ++r) variation(r) = norm.beta() * norm.facet_weights()(r / n);
  return weighted_gram({{E, integral}, {DE, variation}});
}

bool same_pattern(const SparseMatrix& a, const SparseMatrix& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() && a.nonZeros() == b.nonZeros() &&
         std::equal(a.outerIndexPtr(), a.outerIndexPtr() + a.cols() + 1, b.outerIndexPtr()) &&
         std::equal(a.innerIndexPtr(), a.innerIndexPtr() + a.nonZeros(), b.innerIndexPtr());
}

bool same_bits(const SparseMatrix& a, const SparseMatrix& b) {
  return same_pattern(a, b) && std::equal(a.valuePtr(), a.valuePtr() + a.nonZeros(), b.valuePtr());
}

/// max |a - b| / max |b| over one shared pattern.
double relative_difference(const SparseMatrix& a, const SparseMatrix& b) {
  double difference = 0.0, largest = 0.0;
  for (Index p = 0; p < b.nonZeros(); ++p) {
    difference = std::max(difference, std::abs(a.valuePtr()[p] - b.valuePtr()[p]));
    largest = std::max(largest, std::abs(b.valuePtr()[p]));
  }
  return difference / largest;
}

struct Case {
  const char* name;
  Mesh mesh;
  RowMatrix E;
};

/// Planar ASAP (n = 4, coupled), tet AKAP on a sheared shape (n = 9, coupled), ARAP
/// parametrisation of a cap (per coordinate).
std::vector<Case> cases() {
  std::vector<Case> result;
  const Mesh grid = test::jittered_grid(9, 7);
  result.push_back({"asap", grid, assemble_operator(AsapEnergy(grid))});
  const Mesh box = tet_box(3, 3, 2, 1.0, 0.8, 0.7);
  Eigen::MatrixXd sheared = box.vertices;
  sheared.col(0) += 0.3 * box.vertices.col(2);
  result.push_back({"tet akap", box, assemble_operator(TetAkapEnergy(box, sheared))});
  const Mesh cap = curved_patch(8, 0.4);
  result.push_back({"arap parametrization", cap, assemble_operator(ArapParametrizationEnergy(cap))});
  return result;
}

TEST(SmoothedNormalMatrix, EqualsTheProductThroughDifferences) {
  for (const Case& c : cases())
    for (double beta : {0.0, 0.4, 0.9}) {
      SCOPED_TRACE(std::string(c.name) + ", beta " + std::to_string(beta));
      const SmoothingNorm norm = make_norm(c.mesh, beta);
      const SparseMatrix direct = norm.normal_matrix(c.E);
      const SparseMatrix reference = normal_through_differences(norm, c.E);
      ASSERT_TRUE(same_pattern(direct, reference));
      EXPECT_LT(relative_difference(direct, reference), 1e-12);
      if (beta == 0.0) EXPECT_TRUE(same_bits(direct, reference));  // the very same sums
    }
}

TEST(SmoothedNormalMatrix, EqualsTheProductWithFacetWeights) {
  const Mesh grid = test::jittered_grid(7, 6);
  const RowMatrix E = assemble_operator(AsapEnergy(grid));
  SmoothingNormOptions options;
  options.beta = 0.3;
  options.scale_invariant = true;
  options.facet_weights = Eigen::VectorXd::LinSpaced(interior_facets(grid).count(), 0.0, 2.0);  // one zero
  const SmoothingNorm norm(grid, options);
  const SparseMatrix reference = normal_through_differences(norm, E);
  const SparseMatrix direct = norm.normal_matrix(E);
  ASSERT_TRUE(same_pattern(direct, reference));
  EXPECT_LT(relative_difference(direct, reference), 1e-12);
}

TEST(SmoothedNormalMatrix, SameBitsForOneAndTwoThreads) {
  const Mesh grid = test::jittered_grid(40, 30);
  const RowMatrix E = assemble_operator(AsapEnergy(grid));
  const SmoothingNorm norm = make_norm(grid, 0.4);
  SparseMatrix one, two, refilled_one, refilled_two;
  std::unique_ptr<NormalMatrixCache> cache_one, cache_two;
  {
    const tbb::global_control threads(tbb::global_control::max_allowed_parallelism, 1);
    one = norm.normal_matrix(E);
    norm.update_normal_matrix(E, refilled_one, cache_one);
    norm.update_normal_matrix(E, refilled_one, cache_one);  // the refill
  }
  {
    const tbb::global_control threads(tbb::global_control::max_allowed_parallelism, 2);
    two = norm.normal_matrix(E);
    norm.update_normal_matrix(E, refilled_two, cache_two);
    norm.update_normal_matrix(E, refilled_two, cache_two);
  }
  EXPECT_TRUE(same_bits(one, two));
  EXPECT_TRUE(same_bits(one, refilled_one));
  EXPECT_TRUE(same_bits(one, refilled_two));
}

TEST(SmoothedNormalMatrix, RefillAfterValuesChangeEqualsAFreshBuild) {
  for (const Case& c : cases()) {
    SCOPED_TRACE(c.name);
    const SmoothingNorm norm = make_norm(c.mesh, 0.4);
    RowMatrix E = c.E;
    SparseMatrix normal;
    std::unique_ptr<NormalMatrixCache> cache;
    norm.update_normal_matrix(E, normal, cache);
    ASSERT_TRUE(cache);
    const double* storage = normal.valuePtr();
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> factor(0.5, 2.0);
    for (Index p = 0; p < E.nonZeros(); ++p) E.valuePtr()[p] *= factor(rng);
    norm.update_normal_matrix(E, normal, cache);
    EXPECT_EQ(normal.valuePtr(), storage);  // in place
    EXPECT_TRUE(same_bits(normal, norm.normal_matrix(E)));
    // Another pattern (one more entry): built anew.
    RowMatrix wider = E;
    wider.coeffRef(0, E.cols() - 1) += 1.0;
    wider.makeCompressed();
    norm.update_normal_matrix(wider, normal, cache);
    EXPECT_TRUE(same_bits(normal, norm.normal_matrix(wider)));
    EXPECT_LT(relative_difference(normal, normal_through_differences(norm, wider)), 1e-12);
  }
}

TEST(SmoothedNormalMatrix, RefactorizeRefillsTheProblemsMatrix) {
  const Mesh grid = test::jittered_grid(8, 8);
  RowMatrix E = assemble_operator(AsapEnergy(grid));
  const SmoothingNorm norm = make_norm(grid, 0.4);
  Constraints constraints;
  for (Index u : {0, 1, 2 * grid.vertex_count() - 2, 2 * grid.vertex_count() - 1}) constraints.hard.push_back(u);
  SolverOptions solver;
  solver.name = "ldlt";
  QuadraticProblem problem(E, norm, constraints, solver);
  for (Index p = 0; p < E.nonZeros(); ++p) E.valuePtr()[p] *= 1.0 + 0.1 * std::sin(1.0 * p);
  ASSERT_TRUE(problem.refactorize().success);
  EXPECT_TRUE(same_bits(problem.normal_matrix(), norm.normal_matrix(E)));
  EXPECT_EQ(problem.analysis_count(), 1);
  EXPECT_EQ(problem.factorization_count(), 2);
}

/// A SmoothingNorm that counts the formations of E^T N E asked of it.
class CountingNorm final : public Norm {
 public:
  explicit CountingNorm(const SmoothingNorm& norm) : Norm(norm.mesh_fingerprint()), norm_(norm) {}
  Discretization discretization() const override { return norm_.discretization(); }
  Index sites() const override { return norm_.sites(); }
  Eigen::MatrixXd apply(const Eigen::MatrixXd& r) const override { return norm_.apply(r); }
  double squared_norm(const Eigen::MatrixXd& r) const override { return norm_.squared_norm(r); }
  double integral_part(const Eigen::MatrixXd& r) const override { return norm_.integral_part(r); }
  double variation_part(const Eigen::MatrixXd& r) const override { return norm_.variation_part(r); }
  Eigen::VectorXd site_energies(const Eigen::MatrixXd& r) const override { return norm_.site_energies(r); }
  SparseMatrix normal_matrix(const RowMatrix& E) const override { return norm_.normal_matrix(E); }
  void update_normal_matrix(const RowMatrix& E, SparseMatrix& normal,
                            std::unique_ptr<NormalMatrixCache>& cache) const override {
    ++formations;
    norm_.update_normal_matrix(E, normal, cache);
  }
  SparseMatrix matrix(int n) const override { return norm_.matrix(n); }
  mutable std::atomic<int> formations{0};

 private:
  const SmoothingNorm& norm_;
};

TEST(SmoothedNormalMatrix, TheProblemFormsItsFreedMatrixAgainWithTheSameBits) {
  // The first formation frees E^T N E before the factorisation and keeps its hard columns;
  // normal_matrix() forms it again once, whoever asks first (threads at once), and a
  // refactorize keeps its own (a refill plan is kept from then on).
  const Mesh grid = test::jittered_grid(8, 8);
  RowMatrix E = assemble_operator(AsapEnergy(grid));
  const SmoothingNorm smoothing = make_norm(grid, 0.4);
  const CountingNorm norm(smoothing);
  Constraints constraints;
  for (Index u : {0, 1, 2 * grid.vertex_count() - 2, 2 * grid.vertex_count() - 1}) constraints.hard.push_back(u);
  SolverOptions solver;
  solver.name = "ldlt";
  QuadraticProblem problem(E, norm, constraints, solver);
  EXPECT_EQ(norm.formations, 1);
  const SparseMatrix expected = smoothing.normal_matrix(E);
  for (size_t h = 0; h < constraints.hard.size(); ++h)
    for (Index r = 0; r < expected.rows(); ++r)
      EXPECT_EQ(problem.hard_columns().coeff(r, static_cast<Index>(h)), expected.coeff(r, constraints.hard[h]));
  std::vector<std::thread> threads;
  std::vector<char> same(4, 0);
  for (size_t k = 0; k < same.size(); ++k)
    threads.emplace_back([&, k] { same[k] = same_bits(problem.normal_matrix(), expected); });
  for (std::thread& t : threads) t.join();
  EXPECT_EQ(std::count(same.begin(), same.end(), 1), 4);
  EXPECT_EQ(norm.formations, 2);
  for (Index p = 0; p < E.nonZeros(); ++p) E.valuePtr()[p] *= 1.0 + 0.1 * std::cos(1.0 * p);
  ASSERT_TRUE(problem.refactorize().success);
  EXPECT_EQ(norm.formations, 3);
  EXPECT_TRUE(same_bits(problem.normal_matrix(), smoothing.normal_matrix(E)));
  EXPECT_EQ(norm.formations, 3);  // kept: the refactorize keeps a refill plan
  EXPECT_FALSE(same_bits(problem.normal_matrix(), expected));
}

TEST(SmoothedNormalMatrix, RejectsMismatchedShapes) {
  const Mesh grid = test::jittered_grid(3, 3);
  const SmoothingNorm norm = make_norm(grid, 0.4);
  const ElementCouplings couplings = element_couplings(norm.facets(), grid.element_count(), norm.facet_weights());
  EXPECT_THROW(SmoothedNormalMatrix(4, Eigen::VectorXd::Ones(grid.element_count() + 1), couplings), InvalidArgument);
  SmoothedNormalMatrix plan(4, Eigen::VectorXd::Ones(grid.element_count()), couplings);
  const RowMatrix too_few(4 * grid.element_count() - 1, 2 * grid.vertex_count());
  EXPECT_THROW(plan.build(too_few), InvalidArgument);
  SparseMatrix untouched;
  EXPECT_FALSE(plan.refill(too_few, untouched));  // nothing built yet
  EXPECT_THROW(element_couplings(norm.facets(), grid.element_count(), Eigen::VectorXd::Ones(2)), InvalidArgument);
}

}  // namespace
}  // namespace sqe
