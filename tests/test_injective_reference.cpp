// sqe::references: the injective reference (symmetric Dirichlet by L-BFGS behind a barrier, the
// handles moved in flip-free stages) keeps every triangle positive where local/global ARAP folds,
// has a finite energy that no flip-free competitor beats, and puts the handles on their targets.
#include <Eigen/Geometry>

#include "sqe/apps/deformation_metrics.h"
#include "sqe/apps/parametrization.h"
#include "sqe/apps/planar_deformation.h"
#include "sqe/io/mesh_io.h"
#include "sqe/errors.h"
#include "sqe/references/injective_deformation.h"
#include "test_support.h"

namespace sqe {
namespace {

/// The unit square (16 x 16 cells), its left side held and its centre vertex dragged to (x, 0.5):
/// a point handle pulled far, where local/global ARAP folds the triangles around the handle
/// (measured: 8, 16, 22 flips for x = 1.5, 2.5, 4).
HandleSet dragged_centre(const Mesh& square, double x) {
  HandleSet handles;
  const int n = 16;
  for (int j = 0; j <= n; ++j) handles.vertices.push_back(j * (n + 1));
  handles.vertices.push_back((n / 2) * (n + 1) + n / 2);
  handles.positions = square.vertices(handles.vertices, Eigen::all);
  handles.positions.row(n + 1) << x, 0.5;
  return handles;
}

TEST(InjectiveReference, StaysFlipFreeWhereLocalGlobalArapFolds) {
  const Mesh square = planar_grid(16, 16);
  for (const double x : {1.5, 2.5}) {
    const HandleSet handles = dragged_centre(square, x);
    PlanarDeformOptions arap;
    arap.energy = "arap";
    const PlanarDeformResult folded = deform_planar(square, handles, arap);
    const InjectiveResult injective = injective_planar_deformation(square, handles);
    const std::vector<Index> flips = flipped_triangles(square, injective.positions);
    std::cout << "centre dragged to x = " << x << ": local/global ARAP " << folded.flipped.size()
              << " flips; injective " << flips.size() << " flips, E_SD " << injective.energy << ", min area ratio "
              << injective.min_area_ratio << ", " << injective.stages << " stages, " << injective.iterations
              << " iterations (" << injective.message << ")\n";
    EXPECT_GE(folded.flipped.size(), 8u) << "the case must fold under local/global ARAP to test anything";
    EXPECT_TRUE(flips.empty());
    EXPECT_GT(injective.min_area_ratio, 0.0);
    EXPECT_TRUE(std::isfinite(injective.energy));
    EXPECT_GT(injective.energy, 4.0);  // not rigid: the square is stretched
    EXPECT_TRUE(std::isinf(symmetric_dirichlet_energy(square, folded.result.positions)));
    for (size_t h = 0; h < handles.vertices.size(); ++h)
      EXPECT_EQ(injective.positions.row(handles.vertices[h]), handles.positions.row(static_cast<Index>(h)));
  }
}

// Handles that move rigidly: the rigid motion is flip-free and has E_SD = 4, the global minimum
// (||F||^2 + ||F^-1||^2 >= 4 with equality exactly for rotations), so the reference finds it.
TEST(InjectiveReference, RigidHandlesGiveTheRigidMotion) {
  const Mesh mesh = test::jittered_grid(8, 6, 3, 0.2);
  const Eigen::Rotation2Dd turn(0.7);
  const Eigen::Vector2d shift(2.0, -1.0);
  HandleSet handles;
  handles.vertices = {0, 8, 6 * 9 + 4};
  handles.positions.resize(3, 2);
  for (int h = 0; h < 3; ++h)
    handles.positions.row(h) = (turn * mesh.vertices.row(handles.vertices[static_cast<size_t>(h)]).transpose() + shift).transpose();
  const InjectiveResult result = injective_planar_deformation(mesh, handles);
  EXPECT_TRUE(result.converged) << result.message;
  EXPECT_NEAR(result.energy, 4.0, 1e-9);
  const Eigen::MatrixXd rigid = (mesh.vertices * turn.toRotationMatrix().transpose()).rowwise() + shift.transpose();
  EXPECT_LT((result.positions - rigid).cwiseAbs().maxCoeff(), 1e-4);  // E - 4 ~ distance^2
}

TEST(InjectiveReference, EnergyIsInfiniteWhenATriangleInverts) {
  const Mesh mesh = planar_grid(2, 2);
  EXPECT_DOUBLE_EQ(symmetric_dirichlet_energy(mesh, mesh.vertices), 4.0);
  const Eigen::MatrixXd scaled = 2.0 * mesh.vertices;  // F = 2 I: ||F||^2 = 8, ||F^-1||^2 = 1/2
  EXPECT_DOUBLE_EQ(symmetric_dirichlet_energy(mesh, scaled), 8.0 + 0.5);
  Eigen::MatrixXd mirrored = mesh.vertices;
  mirrored.col(0) *= -1;
  EXPECT_TRUE(std::isinf(symmetric_dirichlet_energy(mesh, mirrored)));
  InjectiveOptions options;
  options.max_stage_step = 0;
  EXPECT_EQ(options.validate(), "max_stage_step must be in (0, 1], got 0");
  HandleSet through;  // the centre dragged out of the fixed boundary: every path inverts
  through.vertices = {0, 1, 2, 3, 5, 6, 7, 8, 4};
  through.positions = mesh.vertices(through.vertices, Eigen::all);
  through.positions.row(8) << 3.0, 0.5;
  EXPECT_THROW(injective_planar_deformation(mesh, through), SolverError);
}

// A flat disk (curved_patch with curvature 0, as a surface): it flattens isometrically, so the
// reference must find E_SD = 4 (rigid) from Tutte's map, which is far from rigid.
TEST(InjectiveReference, FlatDiskParametrizesIsometrically) {
  const Mesh disk = curved_patch(10, 0.0);
  const Eigen::MatrixXd tutte = tutte_disk_map(disk);
  EXPECT_TRUE(uv_flipped_triangles(disk, tutte).empty() ||
              uv_flipped_triangles(disk, tutte).size() == static_cast<size_t>(disk.element_count()));  // up to a mirror
  const InjectiveResult result = injective_parametrization(disk);
  EXPECT_TRUE(uv_flipped_triangles(disk, result.positions).empty());
  EXPECT_NEAR(result.energy, 4.0, 1e-8) << result.message;
  EXPECT_GT(result.min_area_ratio, 0.99);
}

// A strongly curved cap cannot flatten isometrically: the reference stays flip-free with a finite
// E_SD above 4, below the E_SD of Tutte's map it starts from.
TEST(InjectiveReference, CurvedDiskParametrizationIsFlipFree) {
  const Mesh disk = curved_patch(16, 1.5);
  const InjectiveResult result = injective_parametrization(disk);
  EXPECT_TRUE(uv_flipped_triangles(disk, result.positions).empty());
  EXPECT_GT(result.energy, 4.0);
  EXPECT_TRUE(std::isfinite(result.energy));
  EXPECT_GT(result.min_area_ratio, 0.0);
  std::cout << "curved cap: E_SD " << result.energy << " in " << result.iterations << " iterations (" << result.message
            << ")\n";
}

// The camel head, where local/global ARAP parametrisation folds hundreds of triangles (the table
// of docs/surfaces.md): the injective reference has none.
TEST(InjectiveReference, CamelHeadParametrizationIsFlipFree) {
  SQE_REQUIRE_DATA_FILE(path, "public/disk_camelhead.off");
  const Mesh disk = read_mesh(path).mesh;
  InjectiveOptions options;
  options.final_iterations = 3000;
  const InjectiveResult result = injective_parametrization(disk, options);
  std::cout << "camel head: E_SD " << result.energy << ", min det " << result.min_area_ratio << ", " << result.iterations
            << " iterations, " << result.seconds << " s (" << result.message << ")\n";
  EXPECT_TRUE(uv_flipped_triangles(disk, result.positions).empty());
  EXPECT_TRUE(std::isfinite(result.energy));
}

}  // namespace
}  // namespace sqe
