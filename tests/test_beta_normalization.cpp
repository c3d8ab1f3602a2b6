// The normalisations of B (BetaNormalization): the gradient weights |e| / |c_l - c_r| L^2 on a grid
// whose values are known in closed form, the discrete gradient energy of a linear field, invariance
// of a deformation under uniform scaling and the scale_invariant alias (the command-line option:
// test_cli_beta_normalization.cpp).
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include "sqe/apps/option_names.h"
#include "sqe/apps/planar_deformation.h"
#include "sqe/errors.h"
#include "sqe/io/mesh_io.h"
#include "sqe/mesh_generators.h"
#include "sqe/mesh_refinement.h"
#include "sqe/piecewise_linear_norm.h"
#include "sqe/smoothing_norm.h"
#include "test_support.h"

namespace sqe {
namespace {

SmoothingNorm gradient_norm(const Mesh& mesh, double beta) {
  SmoothingNormOptions options;
  options.beta = beta;
  options.normalization = BetaNormalization::gradient;
  return SmoothingNorm(mesh, options);
}

// planar_grid of h x h squares: in every square the two centroids across the diagonal are
// (2/3, 1/3) h and (1/3, 2/3) h apart by h sqrt(2) / 3, so |e| / d = 3; with the checkerboard of
// diagonals, the centroids across an axis edge are aligned, 2h/3 apart, so |e| / d = 3/2.
TEST(BetaNormalization, GradientWeightsOfAGridAreThreeAndThreeHalvesTimesItsArea) {
  const int nx = 5, ny = 3;
  const double h = 0.7;
  const Mesh mesh = planar_grid(nx, ny, nx * h, ny * h);
  const SmoothingNorm norm = gradient_norm(mesh, 0.3);
  const double area = nx * ny * h * h;
  EXPECT_NEAR(squared_shape_length(mesh), area, 1e-12 * area);
  ASSERT_EQ(norm.facets().count(), (nx - 1) * ny + nx * (ny - 1) + nx * ny);
  int diagonals = 0;
  for (Index e = 0; e < norm.facets().count(); ++e) {
    const Eigen::Vector2d a = mesh.vertices.row(norm.facets().vertices(e, 0)), b = mesh.vertices.row(norm.facets().vertices(e, 1));
    const bool diagonal = std::abs(a(0) - b(0)) > 1e-9 && std::abs(a(1) - b(1)) > 1e-9;
    diagonals += diagonal ? 1 : 0;
    EXPECT_NEAR(norm.facet_weights()(e), (diagonal ? 3.0 : 1.5) * area, 1e-12 * area) << "facet " << e;
  }
  EXPECT_EQ(diagonals, nx * ny);
}

// For r = x at the centroids, the jumps are 2h/3 across vertical edges, h/3 across diagonals and
// 0 across horizontal ones: E_R / L^2 = (nx-1) ny (3/2)(2h/3)^2 + nx ny 3 (h/3)^2 = h^2 ny (nx - 2/3),
// the integral of |grad r|^2 = nx ny h^2 short of the missing boundary edges. Independent of h:
// the same beta smooths the same on every refinement of the grid.
TEST(BetaNormalization, GradientEnergyOfALinearFieldIsItsIntegralUpToTheBoundary) {
  for (int refinement : {1, 2, 4}) {
    const int nx = 4 * refinement, ny = 2 * refinement;
    const double h = 1.0 / refinement;
    const Mesh mesh = planar_grid(nx, ny, nx * h, ny * h);
    const SmoothingNorm norm = gradient_norm(mesh, 0.5);
    Eigen::MatrixXd r(mesh.element_count(), 1);
    for (Index t = 0; t < mesh.element_count(); ++t)
      r(t) = (mesh.vertices(mesh.elements(t, 0), 0) + mesh.vertices(mesh.elements(t, 1), 0) + mesh.vertices(mesh.elements(t, 2), 0)) / 3.0;
    const double area = nx * ny * h * h;
    const double expected = h * h * ny * (nx - 2.0 / 3.0);
    EXPECT_NEAR(norm.variation_part(r) / area, expected, 1e-12 * expected) << "refinement " << refinement;
  }
}

TEST(BetaNormalization, GradientDeformationIsInvariantUnderUniformScaling) {
  const Mesh mesh = test::jittered_grid(8, 4);
  const double s = 10.0;
  Mesh scaled = mesh;
  scaled.vertices *= s;
  HandleSet handles;
  handles.vertices = {0, 8, 36, 44};
  handles.positions.resize(4, 2);
  handles.positions << 0, 0, 8, 1.5, 0, 4, 7, 5;
  HandleSet scaled_handles = handles;
  scaled_handles.positions *= s;
  for (const std::string energy : {"asap", "arap"}) {
    PlanarDeformOptions options;
    options.energy = energy;
    options.norm.beta = 0.3;
    options.norm.normalization = BetaNormalization::gradient;
    options.iteration.iterations = 5;
    const PlanarDeformResult a = deform_planar(mesh, handles, options), b = deform_planar(scaled, scaled_handles, options);
    const double tolerance = 1e-12 * bounding_box_diagonal(mesh.vertices);
    EXPECT_LT((b.result.positions / s - a.result.positions).cwiseAbs().maxCoeff(), tolerance) << energy;
    // E_P and E_R both scale as s^2 (E_R carries L^2 = s^2 area), so their ratio stays.
    EXPECT_NEAR(b.result.variation_energy / b.result.integral_energy, a.result.variation_energy / a.result.integral_energy,
                1e-9 * a.result.variation_energy / a.result.integral_energy);
    // The paper's weights are not scale free: the same beta gives another result.
    options.norm.normalization = BetaNormalization::paper;
    const PlanarDeformResult p = deform_planar(mesh, handles, options), q = deform_planar(scaled, scaled_handles, options);
    EXPECT_GT((q.result.positions / s - p.result.positions).cwiseAbs().maxCoeff(), 1e-6) << energy;
  }
}

// Tets: A is a volume (s^3), |face| / d an area over a length (s) and L^2 = volume^(2/3) (s^2).
TEST(BetaNormalization, GradientNormOfTetsScalesAsTheVolume) {
  const Mesh mesh = tet_box(2, 2, 1, 1.0, 1.5, 0.8);
  Mesh scaled = mesh;
  const double s = 3.0;
  scaled.vertices *= s;
  const Eigen::MatrixXd W = Eigen::MatrixXd(gradient_norm(mesh, 0.4).matrix(3));
  const Eigen::MatrixXd Ws = Eigen::MatrixXd(gradient_norm(scaled, 0.4).matrix(3));
  EXPECT_LT((Ws / (s * s * s) - W).norm(), 1e-12 * W.norm());
  EXPECT_NEAR(squared_shape_length(mesh), std::pow(1.0 * 1.5 * 0.8, 2.0 / 3.0), 1e-12);
}

TEST(BetaNormalization, ScaleInvariantIsAnAliasOfScale) {
  const Mesh mesh = test::jittered_grid(4, 3);
  SmoothingNormOptions alias, named;
  alias.beta = named.beta = 0.4;
  alias.scale_invariant = true;
  named.normalization = BetaNormalization::scale;
  const SmoothingNorm a(mesh, alias), b(mesh, named);
  EXPECT_EQ(a.normalization(), BetaNormalization::scale);
  EXPECT_EQ(a.facet_weights(), b.facet_weights());
  EXPECT_EQ(SmoothingNorm(mesh, SmoothingNormOptions{}).normalization(), BetaNormalization::paper);
  alias.normalization = BetaNormalization::scale;  // both say scale: fine
  EXPECT_EQ(SmoothingNorm(mesh, alias).facet_weights(), b.facet_weights());
  alias.normalization = BetaNormalization::gradient;
  try {
    SmoothingNorm(mesh, alias);
    FAIL() << "scale_invariant with gradient accepted";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("cannot be combined with the 'gradient'"), std::string::npos) << e.what();
  }
  EXPECT_EQ(names<BetaNormalization>(), (std::vector<std::string>{"paper", "scale", "gradient"}));
  EXPECT_EQ(parse_name<BetaNormalization>("gradient"), BetaNormalization::gradient);
  EXPECT_THROW(parse_name<BetaNormalization>("unit"), InvalidArgument);
}

TEST(BetaNormalization, PiecewiseLinearGradientMultipliesByTheArea) {
  const Mesh mesh = test::jittered_grid(4, 3);
  PiecewiseLinearSmoothingNormOptions plain, gradient;
  plain.beta = gradient.beta = 0.2;
  gradient.normalization = BetaNormalization::gradient;
  const double area = element_measures(mesh).sum();
  const Eigen::VectorXd a = PiecewiseLinearSmoothingNorm(mesh, plain).gradient_weights(),
                        b = PiecewiseLinearSmoothingNorm(mesh, gradient).gradient_weights();
  EXPECT_LT((b - area * a).cwiseAbs().maxCoeff(), 1e-12 * area * a.maxCoeff());
}

// Fig. 7's irregular and graded meshes as examples/fig7_tessellations.cpp built them before the
// generators moved to the library: the same vertices bit for bit.
TEST(MeshRefinement, Fig7GeneratorsReproduceTheExamplesMeshes) {
  Mesh irregular = planar_grid(36, 5, 8.0, 1.0);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> jitter(-0.3, 0.3);
  for (int j = 1; j < 5; ++j)
    for (int i = 1; i < 36; ++i) {
      irregular.vertices(j * 37 + i, 0) += jitter(rng) * 8.0 / 36;
      irregular.vertices(j * 37 + i, 1) += jitter(rng) * 1.0 / 5;
    }
  EXPECT_EQ(jittered_planar_grid(36, 5, 8.0, 1.0, 0.3, 7).vertices, irregular.vertices);
  const Mesh graded = graded_planar_grid(34, 6, 8.0, 1.0, 1.12);
  for (Index v = 0; v < graded.vertex_count(); ++v)
    EXPECT_EQ(graded.vertices(v, 0), 8.0 * (std::pow(1.12, v % 35) - 1.0) / (std::pow(1.12, 34) - 1.0)) << v;
  EXPECT_EQ(graded.elements, planar_grid(34, 6).elements);
  EXPECT_THROW(jittered_planar_grid(4, 4, 1.0, 1.0, 0.5, 1), InvalidArgument);
  EXPECT_THROW(graded_planar_grid(4, 4, 1.0, 1.0, 0.0), InvalidArgument);
}

TEST(MeshRefinement, SubdivisionAndRedGreenRefinementKeepTheShape) {
  const Mesh mesh = test::jittered_grid(4, 3);
  const double area = element_measures(mesh).sum();
  const Mesh fine = subdivide_triangles(mesh);
  EXPECT_EQ(fine.element_count(), 4 * mesh.element_count());
  EXPECT_EQ(fine.vertex_count(), mesh.vertex_count() + 4 * 4 + 3 * 5 + 12);  // + edges (h, v, diagonals)
  EXPECT_EQ(fine.vertices.topRows(mesh.vertex_count()), mesh.vertices);
  EXPECT_NEAR(element_measures(fine).sum(), area, 1e-12 * area);
  EXPECT_GT(element_measures(fine).minCoeff(), 0.0);
  std::vector<bool> marked(mesh.element_count(), false);
  marked[0] = true;
  const Mesh graded = refine_triangles(mesh, marked);
  // One red triangle (4) and its neighbours across its two interior edges bisected (2 each).
  EXPECT_EQ(graded.element_count(), mesh.element_count() - 3 + 4 + 2 + 2);
  EXPECT_NEAR(element_measures(graded).sum(), area, 1e-12 * area);
  EXPECT_NO_THROW(interior_facets(graded));  // conforming and consistently oriented
  const Mesh jittered = jitter_interior_vertices(fine, 0.3, 5);
  EXPECT_NEAR(element_measures(jittered).sum(), area, 1e-12 * area);
  EXPECT_GT(element_measures(jittered).minCoeff(), 0.0);
  EXPECT_THROW(jitter_interior_vertices(fine, 0.6, 5), InvalidArgument);
  EXPECT_THROW(refine_triangles(mesh, std::vector<bool>(3)), InvalidArgument);
}

}  // namespace
}  // namespace sqe
