// Volumetric ARAP / ASAP (sec. 4.1 "Volumetric Domains", local/global of sec. 5.2): the closest
// 3D rotation and similarity, exact rigid and scaled motions, monotone energy, a twisted bar
// without inverted tets, and `sqe deform` on tets with VTK cell fields read back by meshio.
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <Eigen/LU>
#include <Eigen/SVD>

#include <cmath>
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include "sqe/apps/surface_deformation.h"
#include "sqe/apps/volume_deformation.h"
#include "sqe/assembly.h"
#include "sqe/energies/volume_arap.h"
#include "sqe/boundary_surface.h"
#include "sqe/io/mesh_io.h"
#include "sqe/parallelism.h"
#include "sqe/smoothing_norm.h"
#include "test_cli_support.h"
#include "test_support.h"

namespace sqe {
namespace {

/// stdout of a shell command.
std::string run_command(const std::string& command) {
  std::string out;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return out;
  char buffer[4096];
  while (fgets(buffer, sizeof buffer, pipe)) out += buffer;
  pclose(pipe);
  return out;
}

/// Vertices on the boundary of the box [0, extent] (every vertex with a coordinate at 0 or at its extent).
std::vector<Index> box_boundary(const Mesh& box, const Eigen::Vector3d& extent) {
  std::vector<Index> out;
  for (Index v = 0; v < box.vertex_count(); ++v) {
    bool boundary = false;
    for (int a = 0; a < 3; ++a)
      boundary = boundary || std::abs(box.vertices(v, a)) < 1e-12 || std::abs(box.vertices(v, a) - extent(a)) < 1e-12;
    if (boundary) out.push_back(v);
  }
  return out;
}

/// Handles on `vertices` at the image of `map` (|V| x 3 positions of every vertex).
HandleSet handles_at(const std::vector<Index>& vertices, const Eigen::MatrixXd& map) {
  HandleSet h;
  h.vertices = vertices;
  h.positions.resize(static_cast<Index>(vertices.size()), 3);
  for (size_t i = 0; i < vertices.size(); ++i) h.positions.row(static_cast<Index>(i)) = map.row(vertices[i]);
  return h;
}

/// A box with its interior vertices jittered (no two tets alike; every tet keeps its orientation).
Mesh jittered_box(int n, unsigned seed) {
  Mesh box = tet_box(n, n, n);
  const std::vector<Index> boundary = box_boundary(box, Eigen::Vector3d::Ones());
  std::vector<bool> fixed(box.vertex_count(), false);
  for (Index v : boundary) fixed[v] = true;
  const Eigen::MatrixXd jitter = test::random_matrix(box.vertex_count(), 3, seed) * (0.08 / n);
  for (Index v = 0; v < box.vertex_count(); ++v)
    if (!fixed[v]) box.vertices.row(v) += jitter.row(v);
  return box;
}

Eigen::Matrix3d some_rotation() { return Eigen::AngleAxisd(2.1, Eigen::Vector3d(0.3, -1.0, 0.5).normalized()).toRotationMatrix(); }

// (b) The closest rotation against an independent computation: F^T F = T Lambda T^T by the
// symmetric eigensolver, S_i = F T_i / sigma_i, R = sum_i d_i S_i T_i^T with d = -1 for the
// smallest sigma when det F < 0.
TEST(ClosestRotation3d, EqualsThePolarFactorFromTheEigenSolverAndIsARotationForInvertedF) {
  int inverted = 0;
  for (unsigned seed = 1; seed <= 40; ++seed) {
    const Eigen::Matrix3d F = test::random_matrix(3, 3, seed);
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(F.transpose() * F);  // ascending eigenvalues
    Eigen::Matrix3d expected = Eigen::Matrix3d::Zero();
    for (int i = 0; i < 3; ++i) {
      const double sigma = std::sqrt(eig.eigenvalues()(i));
      const Eigen::Vector3d t = eig.eigenvectors().col(i), s = F * t / sigma;
      expected += (i == 0 && F.determinant() < 0 ? -1.0 : 1.0) * s * t.transpose();
    }
    const Eigen::Matrix3d R = closest_rotation_3d(F);
    inverted += F.determinant() < 0;
    EXPECT_LT((R - expected).norm(), 1e-10) << seed;
    EXPECT_NEAR(R.determinant(), 1.0, 1e-12) << seed;
    EXPECT_LT((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 1e-12) << seed;
    // No rotation is closer: random rotations near R and far from it.
    for (unsigned k = 0; k < 20; ++k) {
      const Eigen::Vector3d axis = test::random_matrix(3, 1, 1000 * seed + k).col(0);
      const Eigen::Matrix3d Q = Eigen::AngleAxisd(k < 10 ? 0.01 * k : 0.3 * k, axis.normalized()).toRotationMatrix() * R;
      EXPECT_LE((F - R).norm(), (F - Q).norm() + 1e-14) << seed << " " << k;
    }
  }
  EXPECT_GT(inverted, 5);  // the seeds cover det F < 0
}

TEST(ClosestSimilarity, IsExactForSimilaritiesAndTheLeastSquaresScaleOtherwise) {
  const Eigen::Matrix3d Q = some_rotation();
  const Similarity exact = closest_similarity(2.5 * Q);
  EXPECT_NEAR(exact.scale, 2.5, 1e-13);
  EXPECT_LT((exact.rotation - Q).norm(), 1e-13);
  for (unsigned seed = 1; seed <= 20; ++seed) {
    const Eigen::Matrix3d F = test::random_matrix(3, 3, 50 + seed);
    const Similarity s = closest_similarity(F);
    EXPECT_LT((s.rotation - closest_rotation_3d(F)).norm(), 1e-14);
    EXPECT_NEAR(s.scale, (s.rotation.transpose() * F).trace() / 3.0, 1e-13);  // d/ds |F - sR|^2 = 0
    EXPECT_GE(s.scale, 0.0);
    for (double ds : {-1e-3, 1e-3})
      EXPECT_LT((F - s.scale * s.rotation).squaredNorm(), (F - (s.scale + ds) * s.rotation).squaredNorm());
  }
}

// (a) A rigid motion of all handles gives the rigidly moved mesh and zero energy.
class VolumeRigid : public ::testing::TestWithParam<double> {};

TEST_P(VolumeRigid, RigidMotionOfTheHandlesMovesTheBoxRigidly) {
  const Mesh box = jittered_box(3, 7);
  const Eigen::Vector3d shift(0.4, -2.0, 1.5);
  const Eigen::MatrixXd expected = (box.vertices * some_rotation().transpose()).rowwise() + shift.transpose();
  const std::vector<Index> corners = {0, 3, 12, 63};  // (0,0,0), (1,0,0), (0,1,0), (1,1,1): not coplanar
  for (const auto& vertices : {box_boundary(box, Eigen::Vector3d::Ones()), corners})
    for (const std::string energy : {"arap", "asap"})
      for (SurfaceStart init : {SurfaceStart::rigid_fit, SurfaceStart::rest}) {
        if (init == SurfaceStart::rest && vertices.size() == corners.size()) continue;  // 4 handles from rest: a long way
        VolumeDeformOptions options;
        options.energy = energy;
        options.norm.beta = GetParam();
        options.init = init;
        options.iteration.iterations = init == SurfaceStart::rest ? 200 : 5;
        const VolumeDeformResult r = deform_volume(box, handles_at(vertices, expected), {}, options);
        const std::string what = energy + " " + to_string(init) + " handles " + std::to_string(vertices.size());
        EXPECT_LT((r.result.positions - expected).cwiseAbs().maxCoeff(), 1e-10) << what;
        EXPECT_LT(r.result.energy, 1e-20) << what;
        EXPECT_TRUE(r.quality.inverted.empty()) << what;
        EXPECT_NEAR(r.quality.isometric.max, 1.0, 1e-9) << what;
        EXPECT_NEAR(r.quality.volume.min, 1.0, 1e-9) << what;
        EXPECT_NEAR(r.quality.volume.max, 1.0, 1e-9) << what;
        EXPECT_EQ(r.factorizations, 1) << what;
      }
}

INSTANTIATE_TEST_SUITE_P(Betas, VolumeRigid, ::testing::Values(0.0, 0.3));

// Soft handles at a rigid motion: energy and penalty both vanish there, so the (unique)
// minimiser is the rigidly moved box, reached from the rest pose too.
TEST(VolumeSoft, SoftHandlesAtARigidMotionGiveTheRigidlyMovedBox) {
  const Mesh box = jittered_box(3, 5);
  const Eigen::MatrixXd expected =
      (box.vertices * some_rotation().transpose()).rowwise() + Eigen::RowVector3d(1.0, 0.5, -0.25);
  const std::vector<Index> boundary = box_boundary(box, Eigen::Vector3d::Ones());
  const HandleSet hard = handles_at({boundary.front()}, expected);
  const HandleSet soft = handles_at(std::vector<Index>(boundary.begin() + 1, boundary.end()), expected);
  VolumeDeformOptions options;
  options.init = SurfaceStart::rest;
  options.soft_weight = 10.0;
  options.iteration.iterations = 300;
  const VolumeDeformResult r = deform_volume(box, hard, soft, options);
  EXPECT_LT((r.result.positions - expected).cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_LT(r.max_handle_residual, 1e-8);
  EXPECT_LT(r.energy_history.back(), 1e-16);
  // A vertex both hard and soft is a conflict.
  EXPECT_THROW(deform_volume(box, hard, handles_at({boundary.front()}, expected), options), InvalidArgument);
}

/// A bar [0, 4] x [0, 1] x [0, 1]: handles on both end faces, the x = 4 end bent by `bend` about
/// the y axis through the end's centre and moved, the x = 0 end fixed.
HandleSet bent_bar_handles(const Mesh& bar, double bend) {
  std::vector<Index> ends;
  Eigen::MatrixXd map = bar.vertices;
  const Eigen::Matrix3d R = Eigen::AngleAxisd(bend, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Vector3d centre(4.0, 0.5, 0.5), moved(3.2, 0.5, 1.8);
  for (Index v = 0; v < bar.vertex_count(); ++v) {
    const double x = bar.vertices(v, 0);
    if (x < 1e-12) ends.push_back(v);
    if (x > 4.0 - 1e-12) {
      ends.push_back(v);
      map.row(v) = (R * (bar.vertices.row(v).transpose() - centre) + moved).transpose();
    }
  }
  return handles_at(ends, map);
}

// (c) Every local step minimises each tet's A_n energy over its rotation (similarity), every
// global step the W_n energy over the positions: for beta = 0 (W_n = A_n) the objective cannot
// increase. For beta > 0 only the global step is guaranteed: E(u_{k+1}; c(u_k)) <= E(u_k; c(u_k))
// (checked step by step); the objective itself creeps up by < 1e-4 relative near convergence
// here (the local step ignores E_R), recorded.
TEST(VolumeArap, EnergyNeverIncreasesOverLocalGlobalSteps) {
  const Mesh bar = tet_box(12, 3, 3, 4.0, 1.0, 1.0);
  const HandleSet handles = bent_bar_handles(bar, -0.9);
  for (double beta : {0.0, 0.3})
    for (const std::string energy : {"arap", "asap"}) {
      const std::string what = energy + " beta " + std::to_string(beta);
      VolumeDeformOptions options;
      options.energy = energy;
      options.norm.beta = beta;
      options.init = SurfaceStart::rest;
      options.iteration.iterations = 40;
      options.iteration.evaluate_every_iteration = true;  // the whole curve (by default the ends only at beta 0)
      const VolumeDeformResult r = deform_volume(bar, handles, {}, options);
      ASSERT_EQ(r.energy_history.size(), 41u);
      const double start = r.energy_history.front();
      const double slack = beta == 0.0 ? 1e-12 * start : 1e-4 * start;
      for (size_t k = 1; k < r.energy_history.size(); ++k)
        EXPECT_LE(r.energy_history[k], r.energy_history[k - 1] + slack) << what << " step " << k;
      EXPECT_LT(r.energy_history.back(), 0.5 * start) << what;
      EXPECT_EQ(r.factorizations, 1);

      // The global step alone, for any beta.
      std::unique_ptr<Energy> e;
      if (energy == "arap") e = std::make_unique<VolumeArapEnergy>(bar);
      else e = std::make_unique<VolumeAsapEnergy>(bar);
      const SmoothingNorm norm(bar, {beta, {}, false});
      const EnergyMinimizer minimizer(*e, norm, VertexConstraints::of(handles));
      Eigen::MatrixXd u = deformation_start(bar, handles, {}, SurfaceStart::rest);
      for (int k = 0; k < 10; ++k) {
        const Eigen::MatrixXd next = minimizer.solve(handles.positions, {}, u).positions;  // targets of u
        EXPECT_LE(minimizer.evaluate(next, u).energy, minimizer.evaluate(u, u).energy * (1 + 1e-12)) << what << " step " << k;
        u = next;
      }
    }
}

// (d) Handles scaling the box uniformly: ASAP reproduces the scaled box (zero energy), ARAP
// cannot (a tet's rotation target has the wrong size).
TEST(VolumeAsap, ReproducesAUniformScalingThatArapCannot) {
  const Mesh box = jittered_box(3, 11);
  const double s = 1.6;
  const Eigen::MatrixXd scaled = (s * box.vertices * some_rotation().transpose()).rowwise() + Eigen::RowVector3d(1, 2, 3);
  const HandleSet handles = handles_at(box_boundary(box, Eigen::Vector3d::Ones()), scaled);
  for (double beta : {0.0, 0.3}) {
    VolumeDeformOptions options;
    options.norm.beta = beta;
    options.init = SurfaceStart::rest;
    options.iteration.iterations = 200;
    options.energy = "asap";
    const VolumeDeformResult asap = deform_volume(box, handles, {}, options);
    EXPECT_LT((asap.result.positions - scaled).cwiseAbs().maxCoeff(), 1e-10) << beta;
    EXPECT_LT(asap.result.energy, 1e-20) << beta;
    EXPECT_NEAR(asap.quality.conformal.max, 1.0, 1e-9) << beta;
    EXPECT_NEAR(asap.quality.volume.min, s * s * s, 1e-8) << beta;
    options.energy = "arap";
    const VolumeDeformResult arap = deform_volume(box, handles, {}, options);
    // Every tet of the scaled box has F = 1.6 Q, rotation target Q: E_P = (1.6 - 1)^2 |Q|^2 V = 1.08
    // for the unit box. (The positions are the scaled box even so: with every boundary vertex
    // fixed, a constant target gradient and linear boundary values, the Poisson solution is linear.)
    EXPECT_NEAR(arap.result.integral_energy, 3 * (s - 1) * (s - 1), 1e-9) << beta;
    EXPECT_LT((arap.result.positions - scaled).cwiseAbs().maxCoeff(), 1e-10) << beta;
  }
}

TEST(VolumeAsap, RefusesCoincidentTargetsAndArapNeedsOnlyOneHandle) {
  const Mesh box = tet_box(2, 2, 2);
  HandleSet same;
  same.vertices = {0, 26};
  same.positions.resize(2, 3);
  same.positions << 1, 1, 1, 1, 1, 1;
  VolumeDeformOptions options;
  options.energy = "asap";
  EXPECT_THROW(deform_volume(box, same, {}, options), InvalidArgument);
  HandleSet one;
  one.vertices = {0};
  one.positions = Eigen::RowVector3d(0.5, 0, 0);
  EXPECT_THROW(deform_volume(box, one, {}, options), InvalidArgument);  // the scale is free
  options.energy = "arap";
  options.iteration.iterations = 3;
  const VolumeDeformResult r = deform_volume(box, one, {}, options);
  EXPECT_LT((r.result.positions.rowwise() - Eigen::RowVector3d(0.5, 0, 0) - box.vertices).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_THROW(VolumeArapEnergy(planar_grid(2, 2)), MeshError);
}

/// A bar with its low end along `axis` fixed and its high end rotated by `angle` about the bar's
/// long axis (through the centre of the cross-section) and pushed toward the fixed end by
/// `squash` bar lengths.
HandleSet twisted_bar_handles(const Mesh& bar, int axis, double angle, double squash = 0.0) {
  const Eigen::Vector3d lo = bar.vertices.colwise().minCoeff(), hi = bar.vertices.colwise().maxCoeff();
  const Eigen::Vector3d centre = 0.5 * (lo + hi);
  Eigen::Vector3d direction = Eigen::Vector3d::Zero();
  direction(axis) = 1.0;
  const Eigen::Matrix3d R = Eigen::AngleAxisd(angle, direction).toRotationMatrix();
  const double tolerance = 1e-4 * (hi - lo).norm();
  std::vector<Index> ends;
  Eigen::MatrixXd map = bar.vertices;
  for (Index v = 0; v < bar.vertex_count(); ++v) {
    if (bar.vertices(v, axis) < lo(axis) + tolerance) ends.push_back(v);
    if (bar.vertices(v, axis) > hi(axis) - tolerance) {
      ends.push_back(v);
      const Eigen::Vector3d p = bar.vertices.row(v).transpose();
      map.row(v) = (R * (p - centre) + centre - squash * (hi - lo)(axis) * direction).transpose();
    }
  }
  return handles_at(ends, map);
}

// (e) A bar twisted by 90 degrees converges without inverted tets; E and the iteration count
// recorded (generated mesh: the numbers are reproducible to round-off).
TEST(VolumeArap, TwistedBarConvergesWithoutInvertedTets) {
  const Mesh bar = tet_box(16, 4, 4, 4.0, 1.0, 1.0);  // 6144 tets
  const HandleSet handles = twisted_bar_handles(bar, 0, 0.5 * M_PI);
  struct Case {
    double beta, energy;
    int iterations;
  };
  // Recorded (tolerance 1e-6 on the relative energy change, rigid-fit start).
  for (const Case& c : {Case{0.0, 0.05914281908, 68}, Case{0.2, 0.1738781765, 23}}) {
    VolumeDeformOptions options;
    options.norm.beta = c.beta;
    options.iteration.tolerance = 1e-6;
    const VolumeDeformResult r = deform_volume(bar, handles, {}, options);
    EXPECT_TRUE(r.converged) << c.beta;
    EXPECT_TRUE(r.quality.inverted.empty()) << c.beta;
    EXPECT_LT(r.max_handle_residual, 1e-12);
    EXPECT_NEAR(r.result.energy, c.energy, 1e-5 * c.energy) << c.beta;
    EXPECT_NEAR(r.iterations, c.iterations, 2) << c.beta;
    EXPECT_LT(r.quality.isometric.max, 1.3) << c.beta;  // measured 1.177 (beta 0), 1.265 (beta 0.2)
  }
}

// The same bar twisted and pushed in by 0.3 of its length: for beta = 0 tets invert, the
// smoothed energy (beta = 0.2) has none (the Fig. 3 effect on a volume; recorded).
TEST(VolumeArap, SmoothingRemovesTheInvertedTetsOfASquashedTwist) {
  const Mesh bar = tet_box(16, 4, 4, 4.0, 1.0, 1.0);
  const HandleSet handles = twisted_bar_handles(bar, 0, 0.5 * M_PI, 0.3);
  VolumeDeformOptions options;
  options.iteration.tolerance = 1e-6;
  const VolumeDeformResult plain = deform_volume(bar, handles, {}, options);
  options.norm.beta = 0.2;
  const VolumeDeformResult smoothed = deform_volume(bar, handles, {}, options);
  // Measured: 6 inverted tets, max isometric 916, 185 steps; smoothed: none, 1.645, 59 steps.
  EXPECT_TRUE(plain.converged);
  EXPECT_NEAR(static_cast<double>(plain.quality.inverted.size()), 6.0, 2.0);
  EXPECT_GT(plain.quality.isometric.max, 100.0);
  EXPECT_NEAR(plain.iterations, 185, 10);
  EXPECT_TRUE(smoothed.converged);
  EXPECT_TRUE(smoothed.quality.inverted.empty()) << smoothed.quality.inverted.size() << " inverted";
  EXPECT_NEAR(smoothed.quality.isometric.max, 1.645, 0.01);
  EXPECT_NEAR(smoothed.iterations, 59, 3);
}

// The real bar (tet_bar.mesh, ~8k tets, long axis z) twisted by 90 degrees: no inverted tets for
// beta 0 and 0.2 with the documented settings (docs/volumes.md: rigid-fit start, tolerance 1e-6).
TEST(VolumeArap, RealBarTwistedBy90DegreesHasNoInvertedTets) {
  SQE_REQUIRE_DATA_FILE(path, "public/tet_bar.mesh");
  const Mesh bar = read_mesh(path).mesh;
  ASSERT_TRUE(bar.is_tetrahedral());
  const HandleSet handles = twisted_bar_handles(bar, 2, 0.5 * M_PI);
  for (double beta : {0.0, 0.2}) {
    VolumeDeformOptions options;
    options.norm.beta = beta;
    options.iteration.tolerance = 1e-6;
    const VolumeDeformResult r = deform_volume(bar, handles, {}, options);
    EXPECT_TRUE(r.converged) << beta;
    EXPECT_TRUE(r.quality.inverted.empty()) << beta << ": " << r.quality.inverted.size() << " inverted";
    EXPECT_GT(r.quality.volume.min, 0.0) << beta;
  }
  // Twisted and pushed in by half its length (docs/volumes.md): beta = 0.2 stays free of inverted
  // tets (beta = 0 measured: 37 inverted at the 1000-step cap).
  VolumeDeformOptions options;
  options.norm.beta = 0.2;
  options.iteration.tolerance = 1e-6;
  const VolumeDeformResult r = deform_volume(bar, twisted_bar_handles(bar, 2, 0.5 * M_PI, 0.5), {}, options);
  EXPECT_TRUE(r.converged);
  EXPECT_TRUE(r.quality.inverted.empty()) << r.quality.inverted.size() << " inverted";
  EXPECT_LT(r.quality.isometric.max, 3.0);  // measured 2.456
}

/// A python3 that can import meshio, or "" (as in test_mesh_io_meshio.cpp).
std::string python_with_meshio() {
  for (const char* python : {"/usr/bin/python3", "python3"})
    if (std::system((std::string(python) + " -c 'import meshio' > /dev/null 2>&1").c_str()) == 0) return python;
  return "";
}

/// The values of cell field `name` as meshio reads them from `path` (tests/tools/meshio_summary.py).
std::vector<double> meshio_cell_field(const std::string& python, const std::string& path, const std::string& name,
                                      std::string& raw) {
  raw = run_command(python + " " + SQE_SOURCE_DIR + "/tests/tools/meshio_summary.py '" + path + "' 2>&1");
  std::istringstream in(raw);
  std::vector<double> values;
  bool inside = false;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("cell_data ", 0) == 0 || line.rfind("cells ", 0) == 0 || line.rfind("point_data ", 0) == 0) {
      inside = line == "cell_data " + name;
      continue;
    }
    if (inside) values.push_back(std::stod(line));
  }
  return values;
}

// (f) `sqe deform` on a tet box: VTK cell fields (read back by meshio when present) and the
// volume metrics in the report; options that do not apply to tets are refused.
TEST(VolumeCli, DeformWritesVtkCellFieldsAndTheVolumeMetrics) {
  const Mesh box = tet_box(6, 2, 2, 3.0, 1.0, 1.0);
  const std::string mesh_path = test::temp_path("box.mesh"), handles_path = test::temp_path("box_handles.txt"),
                    out = test::temp_path("o.vtk"), report_path = test::temp_path("r.json");
  write_mesh(mesh_path, box);
  const HandleSet handles = twisted_bar_handles(box, 0, 0.5);
  {
    std::ofstream file(handles_path);
    file.precision(17);
    for (size_t i = 0; i < handles.vertices.size(); ++i)
      file << handles.vertices[i] << " " << handles.positions.row(static_cast<Index>(i)) << "\n";
  }
  const CliRun run = run_cli("deform " + mesh_path + " --handles " + handles_path + " --energy arap --out " + out +
                             " --report " + report_path);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const Json report = read_json(report_path);
  EXPECT_EQ(report["volume"], true);
  EXPECT_EQ(report["tetrahedra"], box.element_count());
  EXPECT_EQ(report["inverted"], 0);
  EXPECT_EQ(report["flips"], 0);
  EXPECT_GT(report["E_P"].get<double>(), 0.0);
  const double iso_max = report["distortion"]["isometric"]["max"], ratio_min = report["volume_ratio"]["min"],
               ratio_max = report["volume_ratio"]["max"];
  EXPECT_GT(iso_max, 1.0);
  EXPECT_GT(ratio_min, 0.0);
  EXPECT_LT(ratio_min, ratio_max);
  EXPECT_LT(report["max_handle_residual"].get<double>(), 1e-9);
  // A figure of the boundary surface, coloured by its tets' isometric distortion.
  const std::string png = test::temp_path("twist.png");
  ASSERT_EQ(run_cli("deform " + mesh_path + " --handles " + handles_path + " --energy arap --out " + out + " --png " + png)
                .exit_code,
            0);
  EXPECT_GT(std::filesystem::file_size(png), 2000u);
  // The same run to Medit (no fields), read back: the handles are where the file put them.
  const std::string medit = test::temp_path("o.mesh");
  ASSERT_EQ(run_cli("deform " + mesh_path + " --handles " + handles_path + " --energy arap --out " + medit).exit_code, 0);
  const Mesh deformed = read_mesh(medit).mesh;
  ASSERT_EQ(deformed.element_count(), box.element_count());
  for (size_t i = 0; i < handles.vertices.size(); ++i)
    EXPECT_LT((deformed.vertices.row(handles.vertices[i]) - handles.positions.row(static_cast<Index>(i))).norm(), 1e-4);

  // To OBJ: the outward boundary surface of the result (README, docs/file-formats.md).
  const std::string obj = test::temp_path("o.obj");
  ASSERT_EQ(run_cli("deform " + mesh_path + " --handles " + handles_path + " --energy arap --out " + obj).exit_code, 0);
  EXPECT_EQ(read_mesh(obj).mesh.element_count(), boundary_surface(box).face_count());

  for (const auto& [arguments, message] : std::vector<std::pair<std::string, std::string>>{
           {" --energy larap", "energy 'larap' is for planar meshes, not tet meshes; tet meshes take: arap, asap"},
           {" --energy arap --regularizer tikhonov-u1", "planar only"}}) {
    const CliRun refused = run_cli("deform " + mesh_path + " --handles " + handles_path + arguments +
                                   (arguments.find("--out") == std::string::npos ? " --out " + out : ""));
    EXPECT_NE(refused.exit_code, 0) << arguments;
    EXPECT_NE(refused.output.find(message), std::string::npos) << refused.output;
  }

  const std::string python = python_with_meshio();
  if (python.empty()) GTEST_SKIP() << "no python3 with meshio; the VTK cell fields were not read back independently";
  std::string raw;
  EXPECT_NE(run_command(python + " " + SQE_SOURCE_DIR + "/tests/tools/meshio_summary.py '" + out + "'")
                .find("cells tetra " + std::to_string(box.element_count())),
            std::string::npos);
  for (const char* name : {"energy_density", "isometric", "conformal", "volume_ratio", "inverted"}) {
    const std::vector<double> values = meshio_cell_field(python, out, name, raw);
    ASSERT_EQ(values.size(), static_cast<size_t>(box.element_count())) << name << "\n" << raw;
    const double lo = *std::min_element(values.begin(), values.end()), hi = *std::max_element(values.begin(), values.end());
    const std::string field = name;
    if (field == "isometric") {
      EXPECT_NEAR(hi, iso_max, 1e-9 * iso_max);
    } else if (field == "volume_ratio") {
      EXPECT_NEAR(lo, ratio_min, 1e-9);
      EXPECT_NEAR(hi, ratio_max, 1e-9);
    } else if (field == "inverted") {
      EXPECT_EQ(hi, 0.0);
    } else if (field == "conformal") {
      EXPECT_GE(lo, 1.0 - 1e-12);
    }
  }
}

TEST(VolumeArap, LocalStepFitsTheTetsInBatchesWithTheTargetsOfEachTetBitForBit) {
  // assemble_target fits the tets' rotations in batches (target_cache, in parallel);
  // local_target fits each tet alone. The same numbers for any thread count, and the rotations
  // the SVD's to round-off, an inverted tet and a flattened one among them.
  const Mesh box = tet_box(5, 3, 3);
  Eigen::MatrixXd state = box.vertices;
  for (Index v = 0; v < box.vertex_count(); ++v)
    state.row(v) += Eigen::RowVector3d(0.3 * std::sin(3.0 * box.vertices(v, 1)), 0.2 * std::cos(2.0 * box.vertices(v, 2)),
                                       0.4 * box.vertices(v, 0) * box.vertices(v, 1));
  const Eigen::Vector4i first = box.elements.row(0).transpose();
  const Eigen::RowVector3d corner = state.row(first(0));  // swapping two corners turns the first tet inside out
  state.row(first(0)) = state.row(first(1));
  state.row(first(1)) = corner;
  const Eigen::Vector4i last = box.elements.row(box.element_count() - 1).transpose();
  state.row(last(3)) = (state.row(last(0)) + state.row(last(1)) + state.row(last(2))) / 3.0 +
                       Eigen::RowVector3d(0, 0, 1e-6);  // flattens the last one to a sliver
  const VolumeArapEnergy arap(box);
  const VolumeAsapEnergy asap(box);
  for (const GradientFieldEnergy* energy : std::initializer_list<const GradientFieldEnergy*>{&arap, &asap}) {
    ASSERT_NE(energy->target_cache(state), nullptr);
    Eigen::MatrixXd each(3 * box.element_count(), 3);
    LocalMatrix target;
    for (Index t = 0; t < box.element_count(); ++t) {
      energy->local_target(t, state, target);
      each.middleRows(3 * t, 3) = target;
    }
    const Eigen::MatrixXd all_threads = assemble_target(*energy, state);
    EXPECT_EQ((all_threads - each).cwiseAbs().maxCoeff(), 0.0);
    {
      const ThreadLimit one(1);
      EXPECT_EQ((assemble_target(*energy, state) - all_threads).cwiseAbs().maxCoeff(), 0.0);
    }
    for (Index t = 0; t < box.element_count(); ++t) {
      const Eigen::Matrix3d F = tet_deformation_gradient(box, energy->gradients(), t, state);
      Eigen::JacobiSVD<Eigen::Matrix3d> svd(F, Eigen::ComputeFullU | Eigen::ComputeFullV);
      Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
      D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1.0 : 1.0;
      const Eigen::Matrix3d R = svd.matrixU() * D * svd.matrixV().transpose();
      const double scale = energy == &arap ? 1.0 : std::max(0.0, R.cwiseProduct(F).sum() / 3.0);
      EXPECT_LT((Eigen::Matrix3d(all_threads.middleRows(3 * t, 3)) - scale * R).cwiseAbs().maxCoeff(), 1e-9)
          << (energy == &arap ? "arap" : "asap") << " tet " << t;
    }
  }
}

}  // namespace
}  // namespace sqe
