// AKAP (sec. 5.4): the energy's convention and kernel, the refactorisation that reuses the
// symbolic analysis, handle path files, the continuous deformation, its integrators and its VTU
// frames (the command `sqe flow`: test_cli_flow.cpp).
#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "sqe/apps/continuous_deformation.h"
#include "sqe/energies/akap.h"
#include "sqe/energy_minimizer.h"
#include "sqe/errors.h"
#include "sqe/gradient_operator.h"
#include "sqe/io/handle_paths_io.h"
#include "sqe/io/mesh_io.h"
#include "sqe/smoothing_norm.h"
#include "test_support.h"

namespace sqe {
namespace {

constexpr double kPi = 3.14159265358979323846;

SmoothingNorm norm_of(const Mesh& mesh, double beta) {
  SmoothingNormOptions options;
  options.beta = beta;
  return SmoothingNorm(mesh, options);
}

/// A shape with every vertex moved a little (the kernel must not depend on the shape).
Eigen::MatrixXd perturbed(const Mesh& mesh, double amount, unsigned seed) {
  return mesh.vertices + amount * test::random_matrix(mesh.vertex_count(), mesh.dimension(), seed);
}

/// The velocities v(x) = omega x (x - c) + t at `x` (|V| x dim): an infinitesimal rigid motion.
/// In the plane omega is a scalar (v = omega (-y, x) + t), in space a vector.
Eigen::MatrixXd killing_field(const Eigen::MatrixXd& x, const Eigen::Vector3d& omega, const Eigen::Vector3d& t) {
  Eigen::MatrixXd v(x.rows(), x.cols());
  for (Index i = 0; i < x.rows(); ++i) {
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    p.head(x.cols()) = x.row(i).transpose();
    const Eigen::Vector3d w = x.cols() == 2 ? Eigen::Vector3d(0, 0, omega.z()) : omega;
    v.row(i) = (w.cross(p) + t).head(x.cols()).transpose();
  }
  return v;
}

// --- (a) the energy ---

TEST(Akap, OperatorIsThePapersMatrixTimesH) {
  // E_t = [2 0 0 0; 0 1 1 0; 0 1 1 0; 0 0 0 2] H_t with vec(F) = H_t u_t column-wise (sec. 5.4),
  // on a shape that is not the rest mesh.
  const Mesh rest = test::jittered_grid(4, 3);
  const Eigen::MatrixXd x = perturbed(rest, 0.05, 3);
  const PlanarAkapEnergy akap(rest, x);
  Mesh current = rest;
  current.vertices = x;
  Eigen::Matrix4d P;
  P << 2, 0, 0, 0, 0, 1, 1, 0, 0, 1, 1, 0, 0, 0, 0, 2;
  for (Index t = 0; t < rest.element_count(); ++t) {
    const Eigen::MatrixXd G = element_gradient(current, t);  // 2 x 3 on the current shape
    Eigen::Matrix<double, 4, 6> H = Eigen::Matrix<double, 4, 6>::Zero();
    for (int a = 0; a < 2; ++a)
      for (int b = 0; b < 2; ++b)
        for (int j = 0; j < 3; ++j) H(a + 2 * b, 2 * j + b) = G(a, j);  // F(a, b) = sum_j G(a, j) U(j, b)
    EXPECT_LT((akap.element_operator(t) - P * H).cwiseAbs().maxCoeff(), 1e-12) << "element " << t;
    EXPECT_EQ(akap.element_target(t, Eigen::MatrixXd()).norm(), 0.0);
  }
}

TEST(Akap, StretchAndShearHaveTheirAnalyticEnergies) {
  // v = (x, 0): J + J^T = diag(2, 0), |.|^2 = 4; v = (y, 0): J + J^T = [0 1; 1 0], |.|^2 = 2.
  // E_P = that times the area (volume), for the factor-1 convention of the paper.
  const Mesh grid = planar_grid(6, 4, 3.0, 2.0);
  const Mesh box = tet_box(3, 2, 2, 1.5, 1.0, 2.0);
  for (const Mesh* mesh : {&grid, &box}) {
    const auto akap = make_akap_energy(*mesh);
    const SmoothingNorm norm = norm_of(*mesh, 0.0);
    const double measure = element_measures(*mesh).sum();
    Eigen::MatrixXd stretch = Eigen::MatrixXd::Zero(mesh->vertex_count(), mesh->dimension());
    stretch.col(0) = mesh->vertices.col(0);
    Eigen::MatrixXd shear = Eigen::MatrixXd::Zero(mesh->vertex_count(), mesh->dimension());
    shear.col(0) = mesh->vertices.col(1);
    EXPECT_NEAR(evaluate_energy(*akap, norm, stretch).integral_energy, 4.0 * measure, 1e-10);
    EXPECT_NEAR(evaluate_energy(*akap, norm, shear).integral_energy, 2.0 * measure, 1e-10);
  }
}

TEST(Akap, KillingFieldsHaveZeroEnergyForEveryBeta) {
  const Mesh grid = test::jittered_grid(8, 5);
  const Mesh box = tet_box(4, 3, 3);
  for (const Mesh* mesh : {&grid, &box})
    for (const bool deformed : {false, true}) {
      const Eigen::MatrixXd x = deformed ? perturbed(*mesh, 0.03, 7) : mesh->vertices;
      const auto akap = make_akap_energy(*mesh, x);
      for (double beta : {0.0, 0.3, 0.7}) {
        const SmoothingNorm norm = norm_of(*mesh, beta);
        const Eigen::MatrixXd rotation = killing_field(x, {0.3, -0.5, 0.7}, Eigen::Vector3d::Zero());
        const Eigen::MatrixXd translation = killing_field(x, Eigen::Vector3d::Zero(), {0.4, -1.1, 0.6});
        const Eigen::MatrixXd both = killing_field(x, {0.3, -0.5, 0.7}, {0.4, -1.1, 0.6});
        for (const Eigen::MatrixXd* v : {&rotation, &translation, &both}) {
          const MinimizerResult r = evaluate_energy(*akap, norm, *v);
          EXPECT_LT(std::abs(r.energy), 1e-24) << mesh->dimension() << "D beta " << beta;
          EXPECT_LT(r.residual.cwiseAbs().maxCoeff(), 1e-12);
        }
        // A field that is not Killing has positive energy (the check can fail).
        Eigen::MatrixXd stretch = rotation;
        stretch.col(0) += 0.1 * x.col(0);
        EXPECT_GT(evaluate_energy(*akap, norm, stretch).energy, 1e-4);
      }
    }
}

TEST(Akap, KernelNeedsTwoHandlesInThePlaneAndThreeInSpace) {
  EXPECT_EQ(PlanarAkapEnergy(planar_grid(2, 2)).constrained_vertices_needed(), 2);
  EXPECT_EQ(TetAkapEnergy(tet_box(1, 1, 1)).constrained_vertices_needed(), 3);
  const Mesh box = tet_box(2, 2, 2);
  const TetAkapEnergy akap(box);
  const SmoothingNorm norm = norm_of(box, 0.0);
  // Two handles leave the rotation about their axis free: refused before any factorisation.
  EXPECT_THROW(EnergyMinimizer(akap, norm, VertexConstraints::hard({0, 26})), InvalidArgument);
  // Three collinear ones (0, 1, 2 lie on the x axis) too.
  EXPECT_THROW(EnergyMinimizer(akap, norm, VertexConstraints::hard({0, 1, 2})), InvalidArgument);
  EXPECT_NO_THROW(EnergyMinimizer(akap, norm, VertexConstraints::hard({0, 2, 26})));
}

TEST(Akap, RefusesMeshesAndShapesItCannotUse) {
  const Mesh grid = planar_grid(2, 2);
  EXPECT_THROW(TetAkapEnergy{grid}, MeshError);
  EXPECT_THROW(PlanarAkapEnergy(grid, Eigen::MatrixXd::Zero(3, 2)), MeshError);
  Eigen::MatrixXd collapsed = grid.vertices;
  collapsed.col(1).setZero();  // every triangle degenerate
  try {
    PlanarAkapEnergy akap(grid, collapsed);
    FAIL() << "a degenerate shape was accepted";
  } catch (const MeshError& e) {
    EXPECT_NE(std::string(e.what()).find("element 0 is degenerate"), std::string::npos) << e.what();
  }
}

// (c) Planar AKAP equals tet AKAP on the shape extruded by one layer of thickness h, for any
// planar velocity field copied to the top layer with zero z-velocity: on a prism the extruded
// field f(x, y, z) = g(x, y) is linear, so each of the prism's three tets interpolates it
// exactly; its Jacobian is the triangle's padded with a zero row and column, ||J + J^T||^2 is the
// triangle's, and the volumes of the three tets add up to h times the area. So E_P(tets) =
// h E_P(triangles), on the rest shape and on any deformed one (operators on the shape, norms on
// the rest meshes), for a field that is not Killing.
// (beta = 0 only: W_n's facets differ between the two meshes.)
Mesh extruded(const Mesh& triangles, const Eigen::MatrixXd& x, double h) {
  const Index n = triangles.vertex_count();
  Mesh tets;
  tets.vertices.resize(2 * n, 3);
  tets.vertices << x, Eigen::VectorXd::Zero(n), x, Eigen::VectorXd::Constant(n, h);
  tets.elements.resize(3 * triangles.element_count(), 4);
  for (Index t = 0; t < triangles.element_count(); ++t) {
    const int a = triangles.elements(t, 0), b = triangles.elements(t, 1), c = triangles.elements(t, 2);
    const int A = a + static_cast<int>(n), B = b + static_cast<int>(n), C = c + static_cast<int>(n);
    const int split[3][4] = {{a, b, c, A}, {b, c, A, B}, {c, A, B, C}};
    for (int k = 0; k < 3; ++k) {
      Eigen::RowVector4i tet(split[k][0], split[k][1], split[k][2], split[k][3]);
      const auto p = [&](int j) { return Eigen::Vector3d(tets.vertices.row(tet(j)).transpose()); };
      if (signed_volume(p(0), p(1), p(2), p(3)) < 0) std::swap(tet(0), tet(1));
      tets.elements.row(3 * t + k) = tet;
    }
  }
  return tets;
}

TEST(Akap, PlanarEqualsTetsOnTheExtrudedShape) {
  const Mesh rest = test::jittered_grid(5, 4);
  const double h = 0.37;
  for (const bool deformed : {false, true}) {
    const Eigen::MatrixXd x = deformed ? perturbed(rest, 0.04, 11) : rest.vertices;
    const Eigen::MatrixXd v = test::random_matrix(rest.vertex_count(), 2, 5);
    const PlanarAkapEnergy planar(rest, x);
    const double planar_energy = evaluate_energy(planar, norm_of(rest, 0.0), v).integral_energy;

    // Rest slab and rest triangles carry the norms (A_n: h times the rest areas); both operators
    // are discretised on the shape x (extruded for the tets).
    const Mesh slab = extruded(rest, rest.vertices, h);
    const TetAkapEnergy tets(slab, extruded(rest, x, h).vertices);
    Eigen::MatrixXd v3 = Eigen::MatrixXd::Zero(slab.vertex_count(), 3);
    v3.topLeftCorner(rest.vertex_count(), 2) = v;
    v3.bottomLeftCorner(rest.vertex_count(), 2) = v;
    const double tet_energy = evaluate_energy(tets, norm_of(slab, 0.0), v3).integral_energy;
    EXPECT_GT(planar_energy, 1.0);
    EXPECT_NEAR(tet_energy, h * planar_energy, 1e-11 * planar_energy);
  }
}

// --- (2) refactorisation with the symbolic analysis reused ---

TEST(Akap, TenStepsAnalyseOnceAndFactoriseTenTimes) {
  const Mesh rest = test::jittered_grid(12, 6);
  const std::vector<Index> handles{0, 12, 90};
  const Eigen::MatrixXd hard = test::random_matrix(3, 2, 2);
  const SmoothingNorm norm = norm_of(rest, 0.4);
  for (const std::string& name : linear_solver_names()) {
    if (name == "cg" || name == "auto") continue;  // direct backends: the counts are exact
    SolverOptions solver;
    solver.name = name;
    try {
      make_linear_solver(solver);
    } catch (const InvalidArgument&) {  // registered, but not in this build (cholmod, petsc)
      continue;
    }
    std::unique_ptr<PlanarAkapEnergy> energy = std::make_unique<PlanarAkapEnergy>(rest);
    EnergyMinimizer minimizer(*energy, norm, VertexConstraints::hard(handles), solver);
    for (int step = 0; step < 10; ++step) {
      if (step > 0) {
        // The shape of step k: the rest mesh sheared and jittered (new values, same pattern).
        Eigen::MatrixXd x = perturbed(rest, 0.02, 100 + step);
        x.col(0) += 0.05 * step * rest.vertices.col(1);
        auto next = std::make_unique<PlanarAkapEnergy>(rest, x);
        ASSERT_TRUE(minimizer.refactorize(*next).success);
        energy = std::move(next);
      }
      const MinimizerResult reused = minimizer.solve(hard);
      const EnergyMinimizer fresh(*energy, norm, VertexConstraints::hard(handles), solver);
      const MinimizerResult expected = fresh.solve(hard);
      ASSERT_TRUE(reused.status.success && expected.status.success);
      EXPECT_LT((reused.positions - expected.positions).cwiseAbs().maxCoeff(), 1e-12) << name << " step " << step;
      EXPECT_NEAR(reused.energy, expected.energy, 1e-12 * std::max(1.0, expected.energy));
    }
    EXPECT_EQ(minimizer.problem().analysis_count(), 1) << name;
    EXPECT_EQ(minimizer.problem().factorization_count(), 10) << name;
  }
}

TEST(Akap, RefactorizeRefusesAnotherKindOfEnergy) {
  const Mesh rest = planar_grid(3, 3);
  const PlanarAkapEnergy akap(rest);
  const SmoothingNorm norm = norm_of(rest, 0.0);
  EnergyMinimizer minimizer(akap, norm, VertexConstraints::hard({0, 15}));
  const PlanarAkapEnergy other_mesh(planar_grid(3, 3, 2.0, 1.0));
  EXPECT_THROW(minimizer.refactorize(other_mesh), InvalidArgument);
}

// --- (d) handle path files ---

class HandlePathFile : public ::testing::Test {
 protected:
  std::string write(const std::string& text) {
    const std::string path = test::temp_path("paths.txt");
    std::ofstream(path) << text;
    return path;
  }
  /// The ParseError message of reading `text` ("" when it parses).
  std::string error_of(const std::string& text, const Mesh& mesh) {
    try {
      read_handle_paths(write(text), mesh);
    } catch (const ParseError& e) {
      return e.what();
    }
    return "";
  }
  Mesh grid_ = planar_grid(4, 2, 4.0, 2.0);  // 15 vertices, vertex i + 5 j at (i, j)
  Mesh box_ = tet_box(1, 1, 1);
};

TEST_F(HandlePathFile, KeyframesAndRigidGroupsParseAndEvaluate) {
  const std::string path = write(
      "# keyframes: time index x y\n"
      "1 4 6 0\n"
      "0.5 4 5 1   # out of order is fine\n"
      "0 0 0 0\n"
      "rigid 10-11,14 angle 90 about 2 1 translate 1 0\n");
  const HandlePaths paths = read_handle_paths(path, grid_);
  EXPECT_EQ(paths.handle_vertices(), (std::vector<Index>{4, 0, 10, 11, 14}));
  ASSERT_EQ(paths.keyframed.size(), 2u);
  EXPECT_EQ(paths.keyframed[0].keys.size(), 3u);  // implicit rest keyframe at 0, 0.5, 1
  const Eigen::MatrixXd p = paths.positions(0.75);
  EXPECT_NEAR(p(0, 0), 5.5, 1e-15);  // halfway from (5, 1) to (6, 0)
  EXPECT_NEAR(p(0, 1), 0.5, 1e-15);
  EXPECT_EQ(p.row(1), Eigen::RowVector2d(0, 0));  // held at its only keyframe
  const Eigen::MatrixXd v = paths.velocities(0.25);
  EXPECT_NEAR(v(0, 0), 2.0, 1e-14);  // (5, 1) - (4, 0) over 0.5
  EXPECT_NEAR(v(0, 1), 2.0, 1e-14);
  // Rigid: vertex 10 at (0, 2) rotates 90 degrees about (2, 1) to (1, -1), then moves by (1, 0).
  const Eigen::MatrixXd end = paths.positions(1.0);
  EXPECT_NEAR(end(2, 0), 2.0, 1e-14);
  EXPECT_NEAR(end(2, 1), -1.0, 1e-14);
  // Its velocity is the derivative of its path (central difference).
  const double s = 0.3, e = 1e-6;
  const Eigen::MatrixXd numeric = (paths.positions(s + e) - paths.positions(s - e)) / (2 * e);
  EXPECT_LT((numeric.bottomRows(3) - paths.velocities(s).bottomRows(3)).cwiseAbs().maxCoeff(), 1e-8);
}

TEST_F(HandlePathFile, RigidMotionInSpaceAboutAnAxis) {
  const HandlePaths paths = read_handle_paths(write("rigid 0-2 angle 180 axis 0 0 2 about 0 0 0\n"), box_);
  ASSERT_EQ(paths.rigid.size(), 1u);
  const Eigen::MatrixXd end = paths.positions(1.0);
  for (Index v = 0; v < 3; ++v)
    EXPECT_LT((end.row(v) - Eigen::RowVector3d(-box_.vertices(v, 0), -box_.vertices(v, 1), box_.vertices(v, 2))).norm(),
              1e-14);
  const double s = 0.6, e = 1e-6;
  const Eigen::MatrixXd numeric = (paths.positions(s + e) - paths.positions(s - e)) / (2 * e);
  EXPECT_LT((numeric - paths.velocities(s)).cwiseAbs().maxCoeff(), 1e-8);
}

TEST_F(HandlePathFile, EveryBadLineIsNamedWithItsLine) {
  const std::vector<std::pair<std::string, std::string>> cases{
      {"1 4 6\n", ":1: expected 'time index x y' or 'rigid ...', got 3 fields"},
      {"# c\n1.5 4 6 0\n", ":2: time 1.5 is outside [0, 1]"},
      {"x 4 6 0\n", ":1: malformed time 'x'"},
      {"1 15 6 0\n", ":1: vertex index '15' is out of range [0, 14]"},
      {"1 2.0 6 0\n", ":1: vertex index '2.0' is not an integer"},
      {"1 4 nan 0\n", ":1: non-finite coordinate 'nan'"},
      {"0.5 4 6 0\n0.5 4 7 0\n", ":2: vertex 4 has two keyframes at time 0.5 (the other on line 1)"},
      {"0 4 6 0\n", ":1: the keyframe at time 0 of vertex 4 is"},
      {"1 4 6 0\nrigid 3-5\n", ":2: conflicting paths: vertex 4 already has a path on line 1"},
      {"rigid 3-5\n1 4 6 0\n", ":2: conflicting paths: vertex 4 already has a path on line 1"},
      {"rigid 3,3\n", ":1: vertex 3 is listed twice in the group"},
      {"rigid 5-3\n", ":1: reversed range '5-3' in the vertex list"},
      {"rigid 3,,4\n", ":1: empty item in the vertex list '3,,4'"},
      {"rigid 3-4 spin 90\n", ":1: unknown rigid keyword 'spin' (known: angle, axis, about, translate)"},
      {"rigid 3-4 angle 90 angle 10\n", ":1: 'angle' is given twice"},
      {"rigid 3-4 about 1\n", ":1: 'about' needs 2 numbers"},
      {"rigid 3-4 axis 0 0 1\n", ":1: 'axis' is for tet meshes"},
      {"rigid\n", ":1: 'rigid' needs a vertex list"},
      {"# only a comment\n", ": no handle paths in file"},
  };
  for (const auto& [text, message] : cases) {
    const std::string error = error_of(text, grid_);
    EXPECT_NE(error.find(message), std::string::npos) << "file:\n" << text << "error: " << error;
    EXPECT_EQ(error.rfind(test::temp_path("paths.txt"), 0), 0u) << error;
  }
  EXPECT_NE(error_of("rigid 0-2 axis 0 0 0\n", box_).find(":1: the rotation axis has zero length"), std::string::npos);
  EXPECT_NE(error_of("1 4 6 0\n", box_).find(":1: expected 'time index x y z'"), std::string::npos);
  EXPECT_THROW(read_handle_paths(test::temp_path("absent.txt"), grid_), ParseError);
}

// --- (b) flows along rigid paths ---

/// The exact rotation of the rest positions by `angle` about c (plane: +z; space: `axis`).
Eigen::MatrixXd rotated(const Mesh& mesh, double angle, const Eigen::Vector3d& axis, const Eigen::Vector3d& c) {
  const Eigen::Matrix3d R = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
  Eigen::MatrixXd x(mesh.vertex_count(), mesh.dimension());
  for (Index v = 0; v < mesh.vertex_count(); ++v) {
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    p.head(mesh.dimension()) = mesh.vertices.row(v).transpose();
    x.row(v) = (c + R * (p - c)).head(mesh.dimension()).transpose();
  }
  return x;
}

FlowResult flow(const Mesh& mesh, const std::string& paths_text, int steps, FlowIntegrator integrator, double beta) {
  const std::string path = test::temp_path("flow_paths.txt");
  std::ofstream(path) << paths_text;
  FlowOptions options;
  options.steps = steps;
  options.integrator = integrator;
  options.norm.beta = beta;
  return continuous_deformation(mesh, read_handle_paths(path, mesh), options);
}

double max_error(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) { return (a - b).rowwise().norm().maxCoeff(); }

TEST(Flow, EveryVertexOnARotationPathIsAnIsometry) {
  const Mesh grid = planar_grid(6, 3, 3.0, 1.5);
  const FlowResult r =
      flow(grid, "rigid 0-" + std::to_string(grid.vertex_count() - 1) + " angle 120 about 1 0.5\n", 3,
           FlowIntegrator::rk4, 0.3);
  const Eigen::MatrixXd exact = rotated(grid, 120 * kPi / 180, Eigen::Vector3d::UnitZ(), {1, 0.5, 0});
  EXPECT_LT(max_error(r.positions, exact), 1e-13);
  EXPECT_LT(r.quality.isometric_summary.max - 1.0, 1e-12);
  EXPECT_EQ(r.quality.flipped.size(), 0u);
  EXPECT_EQ(r.max_handle_error, 0.0);
  EXPECT_EQ(r.factorizations, 0);  // nothing to solve
}

/// Order of convergence from the errors at N and 2N steps.
double observed_order(double coarse, double fine) { return std::log2(coarse / fine); }

TEST(Flow, PlanarRotationConvergesWithTheIntegratorsOrder) {
  // Two handles (the kernel's minimum) on a rotation path: the velocity field on any shape is the
  // exact Killing field of the rotation, so the free vertices follow x' = omega J (x - c), and
  // only the integrator errs: RK4 O(h^4), Euler O(h).
  const Mesh grid = test::jittered_grid(8, 4);
  const std::string paths = "rigid 0,44 angle 90 about 4 2\n";  // two corners
  const Eigen::MatrixXd exact = rotated(grid, kPi / 2, Eigen::Vector3d::UnitZ(), {4, 2, 0});
  const FlowResult rk8 = flow(grid, paths, 8, FlowIntegrator::rk4, 0.3);
  const FlowResult rk16 = flow(grid, paths, 16, FlowIntegrator::rk4, 0.3);
  const double e8 = max_error(rk8.positions, exact), e16 = max_error(rk16.positions, exact);
  EXPECT_GT(observed_order(e8, e16), 3.5) << e8 << " " << e16;
  RecordProperty("rk4_order", std::to_string(observed_order(e8, e16)));
  EXPECT_LT(e16, 1e-4);
  const FlowResult eu16 = flow(grid, paths, 16, FlowIntegrator::euler, 0.3);
  const FlowResult eu32 = flow(grid, paths, 32, FlowIntegrator::euler, 0.3);
  const double o = observed_order(max_error(eu16.positions, exact), max_error(eu32.positions, exact));
  RecordProperty("euler_order", std::to_string(o));
  EXPECT_GT(o, 0.8);
  EXPECT_LT(o, 1.3);
  // The velocity fields are Killing: zero energy at every step; handles exactly on their paths.
  for (const FlowStep& s : rk16.steps) EXPECT_LT(s.energy, 1e-20) << "step " << s.step;
  EXPECT_EQ(rk16.max_handle_error, 0.0);
  // One analysis for the whole run, one factorisation per RK4 stage.
  EXPECT_EQ(rk16.analyses, 1);
  EXPECT_EQ(rk16.factorizations, 4 * 16);
  EXPECT_EQ(eu16.factorizations, 16);
  EXPECT_LT(rk16.quality.isometric_summary.max - 1.0, 1e-4);
}

TEST(Flow, TetRotationConvergesWithOrderFour) {
  const Mesh box = tet_box(3, 2, 2, 1.5, 1.0, 1.0);
  // Three non-collinear corners: (0,0,0), (1.5,0,0) and (0,1,1).
  const Index a = 0, b = 3, c = box.vertex_count() - 4;
  ASSERT_LT((box.vertices.row(c) - Eigen::RowVector3d(0, 1, 1)).norm(), 1e-12);
  const std::string paths = "rigid " + std::to_string(a) + "," + std::to_string(b) + "," + std::to_string(c) +
                            " angle 60 axis 1 1 1 about 0.5 0.5 0.5\n";
  const Eigen::MatrixXd exact = rotated(box, kPi / 3, {1, 1, 1}, {0.5, 0.5, 0.5});
  const FlowResult r4 = flow(box, paths, 4, FlowIntegrator::rk4, 0.5);
  const FlowResult r8 = flow(box, paths, 8, FlowIntegrator::rk4, 0.5);
  const double order = observed_order(max_error(r4.positions, exact), max_error(r8.positions, exact));
  RecordProperty("rk4_order", std::to_string(order));
  EXPECT_GT(order, 3.5);
  EXPECT_EQ(r8.analyses, 1);
  EXPECT_EQ(r8.factorizations, 32);
  EXPECT_EQ(r8.quality.flipped.size(), 0u);
}

/// Keyframed handles whose velocity jumps at 0.3 (a step boundary for 10, 20, 40 steps) and at
/// 0.62 (inside a step at every resolution): each step is split at the keyframes inside it and
/// every stage takes the velocity of the segment it lies in, so RK4 keeps its fourth order.
void expect_order_with_kinks(const Mesh& mesh, const std::string& paths, double beta) {
  const FlowResult reference = flow(mesh, paths, 320, FlowIntegrator::rk4, beta);
  std::vector<double> errors;
  for (const int steps : {10, 20, 40}) errors.push_back(max_error(flow(mesh, paths, steps, FlowIntegrator::rk4, beta).positions, reference.positions));
  for (size_t i = 0; i + 1 < errors.size(); ++i) {
    EXPECT_GT(observed_order(errors[i], errors[i + 1]), 3.5) << errors[i] << " " << errors[i + 1];
    ::testing::Test::RecordProperty("rk4_order_" + std::to_string(i), std::to_string(observed_order(errors[i], errors[i + 1])));
  }
  EXPECT_GT(errors.front(), 1e-9);  // the field is not trivial: the integrator has something to do
  const double euler = observed_order(max_error(flow(mesh, paths, 40, FlowIntegrator::euler, beta).positions, reference.positions),
                                      max_error(flow(mesh, paths, 80, FlowIntegrator::euler, beta).positions, reference.positions));
  EXPECT_GT(euler, 0.8);
  EXPECT_LT(euler, 1.3);
}

TEST(Flow, PlanarKeyframedPathsWithKinksConvergeWithOrderFour) {
  const Mesh grid = test::jittered_grid(8, 4);  // vertex i + 9 j near (i, j)
  expect_order_with_kinks(grid,
                          "0 0 0 0\n1 0 0 0\n"
                          "0 8 8 0\n1 8 8 0\n"
                          "0.3 44 8.8 5.0\n0.62 44 8.2 6.1\n1 44 7.0 6.0\n"
                          "0.3 36 -0.4 4.6\n1 36 0.5 4.8\n",
                          0.3);
}

TEST(Flow, TetKeyframedPathsWithKinksConvergeWithOrderFour) {
  const Mesh box = tet_box(3, 1, 1, 1.5, 0.5, 0.5);
  // Three corners of the x = 0 face held, the far corners pulled along kinked paths.
  std::string paths;
  std::vector<Index> held, pulled;
  for (Index v = 0; v < box.vertex_count(); ++v) {
    const Eigen::RowVector3d p = box.vertices.row(v);
    if (p.x() == 0.0 && !(p.y() > 0 && p.z() > 0)) held.push_back(v);
    if (p.x() == 1.5) pulled.push_back(v);
  }
  ASSERT_EQ(held.size(), 3u);
  ASSERT_EQ(pulled.size(), 4u);
  auto at = [&](Index v, double dx, double dy, double dz) {
    const Eigen::RowVector3d p = box.vertices.row(v);
    return std::to_string(v) + " " + std::to_string(p.x() + dx) + " " + std::to_string(p.y() + dy) + " " +
           std::to_string(p.z() + dz) + "\n";
  };
  for (const Index v : held) paths += "0 " + at(v, 0, 0, 0) + "1 " + at(v, 0, 0, 0);
  for (const Index v : pulled) {
    const double side = box.vertices(v, 1) > 0 ? 1.0 : -1.0;
    paths += "0.3 " + at(v, 0.3, 0.1 * side, 0.4) + "0.62 " + at(v, 0.1, 0.2 * side, 0.7) + "1 " + at(v, -0.2, 0.1, 0.9);
  }
  expect_order_with_kinks(box, paths, 0.3);
}

TEST(Flow, RefusesTooFewHandlesAndBadOptions) {
  const Mesh grid = planar_grid(4, 2);
  EXPECT_THROW(flow(grid, "1 4 1 0\n", 2, FlowIntegrator::euler, 0.0), InvalidArgument);  // one handle
  EXPECT_THROW(flow(grid, "1 4 1 0\n1 0 0 0\n", 0, FlowIntegrator::euler, 0.0), InvalidArgument);
  EXPECT_THROW(flow(grid, "1 4 1 0\n1 0 0 0\n", 2, FlowIntegrator::euler, 1.0), InvalidArgument);
}

TEST(FlowFrames, MeshioReadsTheVtuFramesWithTheirCellFields) {
  // An independent reader (Debian's python3-meshio); skipped without it.
  if (std::system("/usr/bin/python3 -c 'import meshio' > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "/usr/bin/python3 with meshio is absent; skipping";
  for (const Mesh& mesh : {tet_box(2, 1, 1), planar_grid(2, 1)}) {
    const std::string path = test::temp_path(mesh.is_tetrahedral() ? "tets.vtu" : "triangles.vtu");
    Eigen::VectorXd field(mesh.element_count());
    for (Index t = 0; t < field.size(); ++t) field(t) = 1.0 + t / 3.0;
    OutputFiles files;
    write_mesh(files, path, mesh, {{"isometric", field}});
    files.commit();
    std::string text;
    FILE* pipe = popen(("/usr/bin/python3 " + std::string(SQE_SOURCE_DIR) + "/tests/tools/meshio_summary.py '" + path + "' 2>&1").c_str(), "r");
    ASSERT_NE(pipe, nullptr);
    char buffer[4096];
    while (fgets(buffer, sizeof buffer, pipe)) text += buffer;
    pclose(pipe);
    const std::string cells = std::string("cells ") + (mesh.is_tetrahedral() ? "tetra " : "triangle ") +
                              std::to_string(mesh.element_count()) + "\n";
    EXPECT_NE(text.find(cells), std::string::npos) << text;
    const size_t at = text.find("cell_data isometric\n");
    ASSERT_NE(at, std::string::npos) << text;
    std::istringstream values(text.substr(at + 20));
    for (Index t = 0; t < field.size(); ++t) {
      double v = 0;
      values >> v;
      EXPECT_DOUBLE_EQ(v, field(t)) << "cell " << t;
    }
  }
}

}  // namespace
}  // namespace sqe
