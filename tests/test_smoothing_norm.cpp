// Identities of the smoothing norm W_n (sec. 4.1, 4.2 and the appendix of the paper).
#include <Eigen/Dense>

#include "sqe/errors.h"
#include "sqe/gradient_operator.h"
#include "sqe/piecewise_linear_norm.h"
#include "sqe/smoothing_norm.h"
#include "sqe/sparse_products.h"
#include "test_support.h"

namespace sqe {
namespace {

using test::random_matrix;

SmoothingNorm make_norm(const Mesh& mesh, double beta) {
  SmoothingNormOptions options;
  options.beta = beta;
  return SmoothingNorm(mesh, options);
}

/// (1-beta) sum_t A_t |r_t|^2 + beta sum_e B_e |r_l(e) - r_r(e)|^2, written out from the paper's
/// definitions with the mesh's own areas and lengths, independent of SmoothingNorm's code.
double energy_by_definition(const Mesh& mesh, double beta, const Eigen::MatrixXd& r, int n) {
  const Eigen::VectorXd area = element_measures(mesh);
  const InteriorFacets facets = interior_facets(mesh);
  const Eigen::VectorXd length = facet_measures(mesh, facets);
  double integral = 0.0, variation = 0.0;
  for (Index t = 0; t < mesh.element_count(); ++t) integral += area(t) * r.middleRows(n * t, n).squaredNorm();
  for (Index e = 0; e < facets.count(); ++e)
    variation += length(e) * (r.middleRows(n * facets.left(e), n) - r.middleRows(n * facets.right(e), n)).squaredNorm();
  return (1.0 - beta) * integral + beta * variation;
}

class NormOnMeshes : public ::testing::TestWithParam<std::tuple<int, double>> {
 protected:
  Mesh mesh() const { return std::get<0>(GetParam()) == 0 ? test::jittered_grid(6, 5) : tet_box(3, 2, 2, 1.0, 0.7, 0.9); }
  double beta() const { return std::get<1>(GetParam()); }
};

TEST_P(NormOnMeshes, MatrixIsTheNormalMatrixOfTheIdentityBitForBit) {
  // W_n written per element equals E^T W_n E for E = I: pattern (explicit zeros of
  // facet_pattern_at_zero included) and values.
  const Mesh m = mesh();
  for (const bool pattern_at_zero : {false, true}) {
    SmoothingNormOptions options;
    options.beta = beta();
    options.facet_pattern_at_zero = pattern_at_zero;
    const SmoothingNorm norm(m, options);
    for (int n : {1, 3}) {
      RowMatrix identity(n * m.element_count(), n * m.element_count());
      identity.setIdentity();
      const SparseMatrix expected = norm.normal_matrix(identity), W = norm.matrix(n);
      ASSERT_EQ(W.nonZeros(), expected.nonZeros()) << n << " " << pattern_at_zero;
      ASSERT_TRUE(W.isCompressed());
      for (Index j = 0; j <= W.cols(); ++j) ASSERT_EQ(W.outerIndexPtr()[j], expected.outerIndexPtr()[j]) << j;
      for (Index k = 0; k < W.nonZeros(); ++k) {
        ASSERT_EQ(W.innerIndexPtr()[k], expected.innerIndexPtr()[k]) << k;
        ASSERT_EQ(W.valuePtr()[k], expected.valuePtr()[k]) << k;
      }
    }
  }
  EXPECT_THROW(make_norm(m, beta()).matrix(0), InvalidArgument);
}

TEST_P(NormOnMeshes, AppendixIdentityForRandomResiduals) {
  const Mesh m = mesh();
  const SmoothingNorm norm = make_norm(m, beta());
  for (int n : {1, 3, 4}) {
    for (Index columns : {1, 3}) {
      const Eigen::MatrixXd r = random_matrix(n * m.element_count(), columns, 7u + n);
      const Eigen::MatrixXd W = Eigen::MatrixXd(norm.matrix(n));
      const double via_matrix = (r.transpose() * W * r).trace();
      double expected = 0.0;
      for (Index c = 0; c < columns; ++c) expected += energy_by_definition(m, beta(), r.col(c), n);
      const double split = (1.0 - beta()) * norm.integral_part(r) + beta() * norm.variation_part(r);
      EXPECT_NEAR(via_matrix, expected, 1e-10 * expected);
      EXPECT_NEAR(split, expected, 1e-10 * expected);
      EXPECT_NEAR(norm.squared_norm(r), expected, 1e-10 * expected);
      EXPECT_LT((norm.apply(r) - W * r).norm(), 1e-12 * (W * r).norm());
    }
  }
}

TEST_P(NormOnMeshes, ResidualSquaredNormIsTheSquaredNormOfTheFormedResidualBitForBit) {
  // At beta 0 the residual E U - C is never formed (one pass over E's rows); the energy must
  // still be the one of the formed residual, to the bit, and the definition's to round-off.
  const Mesh m = mesh();
  const SmoothingNorm norm = make_norm(m, beta());
  for (int n : {1, 3, 20}) {  // 20 rows of 4 columns: more than one pass buffers (64 values)
    const Index rows = n * m.element_count();
    RowMatrix E(rows, m.vertex_count());
    std::vector<Eigen::Triplet<double>> entries;
    const Eigen::MatrixXd values = random_matrix(rows, 3, 31u + n);
    for (Index i = 0; i < rows; ++i)
      for (int k = 0; k < 3; ++k) entries.emplace_back(i, (i * 7 + k * 5) % m.vertex_count(), values(i, k));
    E.setFromTriplets(entries.begin(), entries.end());
    for (Index columns : {1, 2, 3, 4, 5}) {
      const Eigen::MatrixXd U = random_matrix(m.vertex_count(), columns, 3u);
      const Eigen::MatrixXd C = random_matrix(rows, columns, 4u);
      const Eigen::MatrixXd r = product_minus(E, U, C);
      EXPECT_EQ(norm.residual_squared_norm(E, U, C), norm.squared_norm(r)) << n << " " << columns;
      double expected = 0.0;
      for (Index c = 0; c < columns; ++c) expected += energy_by_definition(m, beta(), r.col(c), n);
      EXPECT_NEAR(norm.residual_squared_norm(E, U, C), expected, 1e-10 * expected);
      EXPECT_TRUE(weighted_residual_block_norms(E, U, C, norm.element_weights(), n) == norm.element_energies(r));
    }
    EXPECT_THROW(weighted_residual_block_norms(E, Eigen::MatrixXd(3, 1), Eigen::MatrixXd(rows, 1), norm.element_weights(), n),
                 InvalidArgument);
    EXPECT_THROW(norm.residual_squared_norm(E, Eigen::MatrixXd::Zero(m.vertex_count(), 1), Eigen::MatrixXd::Zero(3, 1)),
                 InvalidArgument);
  }
}

TEST(SparseProducts, AreEigensSerialProductsBitForBit) {
  // One pass per row for up to four columns (the sums in registers), one per column beyond:
  // every entry summed in storage order, Eigen's serial order.
  const Mesh m = test::jittered_grid(9, 7, 3);
  const Index rows = 5 * m.element_count();
  RowMatrix X(rows, m.vertex_count());
  std::vector<Eigen::Triplet<double>> entries;
  const Eigen::MatrixXd values = random_matrix(rows, 4, 17u);
  for (Index i = 0; i < rows; ++i)
    for (int k = 0; k < 1 + i % 4; ++k) entries.emplace_back(i, (i * 11 + k * 7) % m.vertex_count(), values(i, k));
  X.setFromTriplets(entries.begin(), entries.end());
  for (Index columns = 0; columns <= 6; ++columns) {
    const Eigen::MatrixXd U = random_matrix(m.vertex_count(), columns, 5u + static_cast<unsigned>(columns));
    const Eigen::MatrixXd C = random_matrix(rows, columns, 9u);
    const Eigen::MatrixXd product = X * U;
    EXPECT_TRUE(times(X, U) == product) << columns;
    const Eigen::MatrixXd difference = product - C;
    EXPECT_TRUE(product_minus(X, U, C) == difference) << columns;
  }
}

TEST_P(NormOnMeshes, IsSymmetricPositiveDefinite) {
  const Mesh m = mesh();
  const Eigen::MatrixXd W = Eigen::MatrixXd(make_norm(m, beta()).matrix(2));
  EXPECT_LT((W - W.transpose()).norm(), 1e-14 * W.norm());
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(W);
  EXPECT_GT(eigen.eigenvalues().minCoeff(), 0.0);
}

TEST_P(NormOnMeshes, NormalMatrixEqualsDenseProduct) {
  const Mesh m = mesh();
  const SmoothingNorm norm = make_norm(m, beta());
  const int n = 3;
  // A random sparse E: n|T| x 2|V| with a few entries per row.
  std::mt19937 rng(3);
  std::uniform_int_distribution<Index> column(0, 2 * m.vertex_count() - 1);
  std::normal_distribution<double> value;
  std::vector<Eigen::Triplet<double>> entries;
  for (Index row = 0; row < n * m.element_count(); ++row)
    for (int k = 0; k < 4; ++k) entries.emplace_back(row, column(rng), value(rng));
  RowMatrix E(n * m.element_count(), 2 * m.vertex_count());
  E.setFromTriplets(entries.begin(), entries.end());
  const Eigen::MatrixXd dense = Eigen::MatrixXd(E).transpose() * Eigen::MatrixXd(norm.matrix(n)) * Eigen::MatrixXd(E);
  const Eigen::MatrixXd normal = Eigen::MatrixXd(norm.normal_matrix(E));
  EXPECT_LT((normal - dense).norm(), 1e-12 * dense.norm());
}

INSTANTIATE_TEST_SUITE_P(TrianglesAndTets, NormOnMeshes,
                         ::testing::Combine(::testing::Values(0, 1), ::testing::Values(0.0, 0.2, 0.5, 0.95)));

TEST(SmoothingNorm, EqualsAreaMatrixAtBetaZero) {
  const Mesh mesh = test::jittered_grid(5, 4);
  const SmoothingNorm norm = make_norm(mesh, 0.0);
  const Eigen::VectorXd area = element_measures(mesh);
  const Eigen::MatrixXd W = Eigen::MatrixXd(norm.matrix(4));
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(W.rows(), W.cols());
  for (Index i = 0; i < A.rows(); ++i) A(i, i) = area(i / 4);
  EXPECT_EQ(W, A);  // exactly: beta = 0 must reproduce the unregularised energy
  EXPECT_DOUBLE_EQ(area.sum(), 20.0);
}

TEST(SmoothingNorm, KernelOfDifferenceOperatorIsTheConstants) {
  for (const Mesh& mesh : {test::jittered_grid(5, 4), tet_box(2, 2, 2)}) {
    const SmoothingNorm norm = make_norm(mesh, 0.5);
    const Eigen::MatrixXd D = Eigen::MatrixXd(norm.difference_operator());
    ASSERT_EQ(D.cols(), mesh.element_count());
    EXPECT_EQ((D * Eigen::VectorXd::Ones(D.cols())).norm(), 0.0);
    // Connected mesh: rank |T| - 1, so the kernel is one-dimensional (the constants).
    const Eigen::FullPivLU<Eigen::MatrixXd> lu(D);
    EXPECT_EQ(lu.rank(), D.cols() - 1);
    // Each row: +1 at l(e), -1 at r(e).
    for (Index e = 0; e < D.rows(); ++e) {
      EXPECT_EQ(D(e, norm.facets().left(e)), 1.0);
      EXPECT_EQ(D(e, norm.facets().right(e)), -1.0);
      EXPECT_EQ(D.row(e).cwiseAbs().sum(), 2.0);
    }
    // D_n = D ⊗ I_n.
    const Eigen::MatrixXd D3 = Eigen::MatrixXd(norm.difference_operator(3));
    for (Index e = 0; e < D.rows(); ++e)
      for (Index t = 0; t < D.cols(); ++t) EXPECT_EQ(D3.block(3 * e, 3 * t, 3, 3), D(e, t) * Eigen::Matrix3d::Identity());
  }
}

TEST(SmoothingNorm, RejectsBetaOutsideUnitInterval) {
  const Mesh mesh = planar_grid(2, 2);
  for (double beta : {-0.1, 1.0, 1.5, std::nan("")}) {
    try {
      make_norm(mesh, beta);
      FAIL() << "beta " << beta << " accepted";
    } catch (const InvalidArgument& e) {
      EXPECT_NE(std::string(e.what()).find("beta must be in [0, 1)"), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(PiecewiseLinearSmoothingNorm(mesh, 1.0), InvalidArgument);
}

TEST(SmoothingNorm, ScaleInvariantOptionMakesBetaUnitFree) {
  const Mesh mesh = test::jittered_grid(4, 4);
  Mesh scaled = mesh;
  const double s = 10.0;
  scaled.vertices *= s;
  SmoothingNormOptions options;
  options.beta = 0.4;
  options.scale_invariant = true;
  // Invariant: W(scaled) = s^2 W(mesh), the same norm up to a constant.
  const Eigen::MatrixXd W = Eigen::MatrixXd(SmoothingNorm(mesh, options).matrix(2));
  const Eigen::MatrixXd Ws = Eigen::MatrixXd(SmoothingNorm(scaled, options).matrix(2));
  EXPECT_LT((Ws / (s * s) - W).norm(), 1e-12 * W.norm());
  // The paper's formula in mesh units is not: areas scale by s^2, lengths by s.
  options.scale_invariant = false;
  const Eigen::MatrixXd P = Eigen::MatrixXd(SmoothingNorm(mesh, options).matrix(2));
  const Eigen::MatrixXd Ps = Eigen::MatrixXd(SmoothingNorm(scaled, options).matrix(2));
  EXPECT_GT((Ps / (s * s) - P).norm(), 1e-3 * P.norm());
}

TEST(SmoothingNorm, FacetWeightsScaleTheVariationTerm) {
  const Mesh mesh = test::jittered_grid(4, 3);
  SmoothingNormOptions options;
  options.beta = 0.3;
  const SmoothingNorm plain(mesh, options);
  options.facet_weights = Eigen::VectorXd::Constant(plain.facets().count(), 2.5);
  const SmoothingNorm weighted(mesh, options);
  const Eigen::MatrixXd r = random_matrix(2 * mesh.element_count(), 1, 5);
  EXPECT_NEAR(weighted.variation_part(r), 2.5 * plain.variation_part(r), 1e-12 * plain.variation_part(r));
  EXPECT_EQ(weighted.integral_part(r), plain.integral_part(r));
  options.facet_weights = Eigen::VectorXd::Zero(plain.facets().count());
  EXPECT_EQ(SmoothingNorm(mesh, options).variation_part(r), 0.0);
  options.facet_weights = Eigen::VectorXd::Ones(3);
  EXPECT_THROW(SmoothingNorm(mesh, options), InvalidArgument);
  options.facet_weights = -Eigen::VectorXd::Ones(plain.facets().count());
  EXPECT_THROW(SmoothingNorm(mesh, options), InvalidArgument);
}

TEST(SmoothingNorm, TetsUseVolumesAndFaceAreas) {
  const Mesh box = tet_box(2, 3, 1, 2.0, 3.0, 1.0);
  const SmoothingNorm norm = make_norm(box, 0.5);
  EXPECT_NEAR(norm.element_weights().sum(), 6.0, 1e-12);  // volume of the box
  // 4|T| = 2 |interior faces| + |boundary triangles|, boundary = 2 triangles per boundary square.
  const Index boundary = 2 * 2 * (2 * 3 + 3 * 1 + 2 * 1);
  EXPECT_EQ(norm.facets().count(), (4 * box.element_count() - boundary) / 2);
  for (Index e = 0; e < norm.facets().count(); ++e) EXPECT_GT(norm.facet_weights()(e), 0.0);
}

TEST(PiecewiseLinearNorm, MatchesDefinitionAndIsPositiveDefinite) {
  const Mesh mesh = test::jittered_grid(4, 4);
  const double beta = 0.6;
  const PiecewiseLinearSmoothingNorm norm(mesh, beta);
  // Mass matrix integrates constants to the area; the gradient of x is (1, 0) on every triangle.
  const Eigen::VectorXd ones = Eigen::VectorXd::Ones(mesh.vertex_count());
  EXPECT_NEAR(ones.dot(norm.mass() * ones), 16.0, 1e-12);
  const Eigen::VectorXd gx = norm.gradient() * Eigen::VectorXd(mesh.vertices.col(0));
  for (Index t = 0; t < mesh.element_count(); ++t) {
    EXPECT_NEAR(gx(2 * t), 1.0, 1e-12);
    EXPECT_NEAR(gx(2 * t + 1), 0.0, 1e-12);
  }
  const int n = 2;
  const Eigen::MatrixXd r = random_matrix(n * mesh.vertex_count(), 2, 11);
  const Eigen::MatrixXd W = Eigen::MatrixXd(norm.matrix(n));
  const double via_matrix = (r.transpose() * W * r).trace();
  EXPECT_NEAR(via_matrix, (1 - beta) * norm.integral_part(r) + beta * norm.variation_part(r), 1e-10 * via_matrix);
  EXPECT_LT((norm.apply(r) - W * r).norm(), 1e-12 * (W * r).norm());
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(W);
  EXPECT_GT(eigen.eigenvalues().minCoeff(), 0.0);
  // beta = 0: the mass matrix alone.
  EXPECT_LT((Eigen::MatrixXd(PiecewiseLinearSmoothingNorm(mesh, 0.0).matrix(1)) - Eigen::MatrixXd(norm.mass())).norm(), 1e-15);
}

}  // namespace
}  // namespace sqe
