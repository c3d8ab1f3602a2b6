// Per-vertex (piecewise-linear, sec. 4.2) energies: Laplacian editing under
// PiecewiseLinearSmoothingNorm (reproduction, the classic normal equations, the paper's W_n
// identity, scale invariance) and the spokes-and-rims surface ARAP against a dense
// Sorkine-Alexa implementation; the CLI's --energy laplacian and --energy arap-spokes.
#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <cmath>
#include <fstream>

#include "sqe/apps/per_vertex_deformation.h"
#include "sqe/apps/surface_deformation.h"
#include "sqe/assembly.h"
#include "sqe/energies/laplacian_editing.h"
#include "sqe/energies/spokes_rims_arap.h"
#include "sqe/energy_minimizer.h"
#include "sqe/errors.h"
#include "sqe/io/mesh_io.h"
#include "sqe/local_global.h"
#include "sqe/mesh_generators.h"
#include "sqe/parallelism.h"
#include "sqe/piecewise_linear_norm.h"
#include "test_cli_support.h"
#include "test_support.h"

namespace sqe {
namespace {

/// Dense, independently written operators of a triangle mesh: cotangent matrix (angles through
/// acos), lumped and consistent mass, gradients of the hat functions (n x opposite edge / 2A).
struct DenseOperators {
  Eigen::MatrixXd L, M, G;   // |V| x |V|, |V| x |V|, m|T| x |V|
  Eigen::VectorXd lumped;    // |V|
  Eigen::VectorXd area;      // |T|
  explicit DenseOperators(const Mesh& mesh) {
    const Index nv = mesh.vertex_count(), nt = mesh.element_count();
    const int m = mesh.dimension();
    L = Eigen::MatrixXd::Zero(nv, nv);
    M = Eigen::MatrixXd::Zero(nv, nv);
    G = Eigen::MatrixXd::Zero(m * nt, nv);
    lumped = Eigen::VectorXd::Zero(nv);
    area.resize(nt);
    for (Index t = 0; t < nt; ++t) {
      const Index v[3] = {mesh.elements(t, 0), mesh.elements(t, 1), mesh.elements(t, 2)};
      const Eigen::Vector3d p[3] = {point3(mesh, v[0]), point3(mesh, v[1]), point3(mesh, v[2])};
      const Eigen::Vector3d normal = (p[1] - p[0]).cross(p[2] - p[0]);
      const double A = 0.5 * normal.norm();
      area(t) = A;
      for (int a = 0; a < 3; ++a) {
        const int b = (a + 1) % 3, c = (a + 2) % 3;
        const Eigen::Vector3d e1 = p[b] - p[a], e2 = p[c] - p[a];
        const double angle = std::acos(e1.dot(e2) / (e1.norm() * e2.norm()));
        const double w = 0.5 / std::tan(angle);
        L(v[b], v[c]) += w;
        L(v[c], v[b]) += w;
        L(v[b], v[b]) -= w;
        L(v[c], v[c]) -= w;
        lumped(v[a]) += A / 3.0;
        for (int k = 0; k < 3; ++k) M(v[a], v[k]) += A / 12.0 * (a == k ? 2.0 : 1.0);
        const Eigen::Vector3d grad = normal.normalized().cross(p[c] - p[b]) / (2.0 * A);
        G.block(m * t, v[a], m, 1) += grad.head(m);
      }
    }
  }
};

/// Solves min (u - fixed)^T Q (u - fixed) - 2 u^T b over the free rows of every column, rows
/// `fixed` pinned to `values` (dense elimination).
Eigen::MatrixXd dense_constrained_solve(const Eigen::MatrixXd& Q, const Eigen::MatrixXd& b,
                                        const std::vector<Index>& fixed, const Eigen::MatrixXd& values) {
  const Index n = Q.rows();
  std::vector<Index> free;
  std::vector<int> slot(static_cast<size_t>(n), -1);
  for (size_t k = 0; k < fixed.size(); ++k) slot[static_cast<size_t>(fixed[k])] = static_cast<int>(k);
  for (Index i = 0; i < n; ++i)
    if (slot[static_cast<size_t>(i)] < 0) free.push_back(i);
  const Index nf = static_cast<Index>(free.size());
  Eigen::MatrixXd Qff(nf, nf), rhs(nf, b.cols());
  for (Index r = 0; r < nf; ++r) {
    rhs.row(r) = b.row(free[r]);
    for (Index c = 0; c < nf; ++c) Qff(r, c) = Q(free[r], free[c]);
    for (size_t k = 0; k < fixed.size(); ++k) rhs.row(r) -= Q(free[r], fixed[k]) * values.row(static_cast<Index>(k));
  }
  const Eigen::MatrixXd uf = Qff.ldlt().solve(rhs);
  Eigen::MatrixXd u(n, b.cols());
  for (Index r = 0; r < nf; ++r) u.row(free[r]) = uf.row(r);
  for (size_t k = 0; k < fixed.size(); ++k) u.row(fixed[k]) = values.row(static_cast<Index>(k));
  return u;
}

HandleSet handles_at(const Mesh& mesh, const std::vector<Index>& vertices, const Eigen::MatrixXd& positions) {
  HandleSet h;
  h.vertices = vertices;
  h.positions.resize(static_cast<Index>(vertices.size()), mesh.dimension());
  for (size_t k = 0; k < vertices.size(); ++k) h.positions.row(static_cast<Index>(k)) = positions.row(vertices[k]);
  return h;
}

/// Corners and the middle of the grid curved_patch / planar_grid (n x n cells).
std::vector<Index> patch_handles(int n) {
  const Index side = n + 1;
  return {0, n, side * n, side * n + n, side * (n / 2) + n / 2};
}

TEST(LaplacianEditing, HandlesAtRestReproduceTheRestMesh) {
  for (const Mesh& mesh : {curved_patch(8, 0.5), test::jittered_grid(7, 6, 3)}) {
    const LaplacianEditingEnergy energy(mesh);
    const HandleSet handles = handles_at(mesh, {0, 5, 20}, mesh.vertices);
    for (const double beta : {0.0, 0.5}) {
      const PiecewiseLinearSmoothingNorm norm(mesh, beta);
      const EnergyMinimizer minimizer(energy, norm, VertexConstraints::of(handles), parse_solver_config("ldlt"));
      const MinimizerResult r = minimizer.solve(handles.positions);
      ASSERT_TRUE(r.status.success) << r.status.message;
      EXPECT_LT((r.positions - mesh.vertices).cwiseAbs().maxCoeff(), 1e-10) << "beta " << beta;
      EXPECT_LT(r.energy, 1e-20);
      // A non-trivial rest Laplacian on the curved patch: delta is not zero everywhere.
      if (mesh.dimension() == 3) {
        EXPECT_GT(energy.differential_coordinates().cwiseAbs().maxCoeff(), 0.1);
      }
    }
  }
}

TEST(LaplacianEditing, TranslatedHandlesTranslateThePlanarMesh) {
  const Mesh mesh = test::jittered_grid(8, 6, 5);
  Eigen::MatrixXd moved = mesh.vertices;
  moved.rowwise() += Eigen::RowVector2d(0.7, -1.3);
  std::vector<Index> boundary;
  for (Index v = 0; v < mesh.vertex_count(); v += 4) boundary.push_back(v);
  const HandleSet handles = handles_at(mesh, boundary, moved);
  for (const double beta : {0.0, 0.5}) {
    LaplacianDeformOptions options;
    options.norm.beta = beta;
    const SolveSummary s = deform_laplacian(mesh, handles, {}, options);
    EXPECT_LT((s.result.positions - moved).cwiseAbs().maxCoeff(), 1e-10) << "beta " << beta;
    EXPECT_LT(s.result.energy, 1e-18);
  }
}

TEST(LaplacianEditing, EqualsTheDenseClassicNormalEquationsForBetaZero) {
  for (const Mesh& mesh : {curved_patch(6, 0.7), test::jittered_grid(6, 5, 8)}) {
    const int d = mesh.dimension();
    const DenseOperators dense(mesh);
    // Delta = M_l^-1 L; minimise (Delta u - Delta x)^T M (Delta u - Delta x) with handles pinned.
    const Eigen::MatrixXd Delta = dense.lumped.cwiseInverse().asDiagonal() * dense.L;
    const Eigen::MatrixXd Q = Delta.transpose() * dense.M * Delta;
    const Eigen::MatrixXd b = Delta.transpose() * dense.M * (Delta * mesh.vertices);
    // curved_patch(6): a 7 x 7 grid of vertices; jittered_grid(6, 5): 7 x 6.
    const std::vector<Index> hv = d == 3 ? patch_handles(6) : std::vector<Index>{0, 6, 35, 41, 17};
    Eigen::MatrixXd targets = mesh.vertices;
    targets.row(hv[1]) += Eigen::RowVectorXd::Constant(d, 0.4);
    targets.row(hv[3]).array() *= 1.3;
    targets.row(hv[4]) -= Eigen::RowVectorXd::Constant(d, 0.25);
    const HandleSet handles = handles_at(mesh, hv, targets);
    const Eigen::MatrixXd expected = dense_constrained_solve(Q, b, handles.vertices, handles.positions);

    const LaplacianEditingEnergy energy(mesh);
    EXPECT_LT((energy.lumped_mass() - dense.lumped).cwiseAbs().maxCoeff(), 1e-14);
    const PiecewiseLinearSmoothingNorm norm(mesh, 0.0);
    const EnergyMinimizer minimizer(energy, norm, VertexConstraints::of(handles), parse_solver_config("ldlt"));
    const MinimizerResult r = minimizer.solve(handles.positions);
    ASSERT_TRUE(r.status.success);
    EXPECT_LT((r.positions - expected).cwiseAbs().maxCoeff(), 1e-9);
    const Eigen::MatrixXd residual = Delta * expected - Delta * mesh.vertices;
    const double dense_energy = (residual.transpose() * dense.M * residual).trace();
    EXPECT_NEAR(r.energy, dense_energy, 1e-9 * dense_energy);
    EXPECT_GT(dense_energy, 1e-3);  // the handles really deform the mesh
  }
}

TEST(PiecewiseLinearSmoothingNorm, PaperIdentityForTheLaplacianOperator) {
  // E^T W_n E = (1-beta) E^T M_n E + beta (G_n E)^T A_mn (G_n E), with M, G, A built densely.
  for (const Mesh& mesh : {curved_patch(5, 0.4), test::jittered_grid(5, 4, 2)}) {
    const DenseOperators dense(mesh);
    const RowMatrix E = assemble_operator(LaplacianEditingEnergy(mesh));
    const Eigen::MatrixXd Ed = Eigen::MatrixXd(E);
    const int m = mesh.dimension();
    for (const bool invariant : {false, true}) {
      const double beta = 0.35;
      const PiecewiseLinearSmoothingNorm norm(mesh, PiecewiseLinearSmoothingNormOptions{beta, invariant});
      const double h = mean_edge_length(mesh);
      Eigen::VectorXd A(m * mesh.element_count());
      for (Index t = 0; t < mesh.element_count(); ++t) A.segment(m * t, m).setConstant(dense.area(t) * (invariant ? h * h : 1.0));
      const Eigen::MatrixXd expected = (1 - beta) * Ed.transpose() * dense.M * Ed +
                                       beta * (dense.G * Ed).transpose() * A.asDiagonal() * (dense.G * Ed);
      const Eigen::MatrixXd got = Eigen::MatrixXd(norm.normal_matrix(E));
      EXPECT_LT((got - expected).cwiseAbs().maxCoeff(), 1e-9 * expected.cwiseAbs().maxCoeff());
      const Eigen::MatrixXd r = test::random_matrix(mesh.vertex_count(), m, 4);
      const double direct = (1 - beta) * (r.transpose() * dense.M * r).trace() +
                            beta * ((dense.G * r).transpose() * A.asDiagonal() * (dense.G * r)).trace();
      EXPECT_NEAR(norm.squared_norm(r), direct, 1e-11 * direct);
    }
  }
}

TEST(PiecewiseLinearSmoothingNorm, ScaleInvariantSolutionScalesWithTheMesh) {
  const Mesh mesh = curved_patch(8, 0.6);
  Mesh big = mesh;
  big.vertices *= 10.0;
  Eigen::MatrixXd targets = mesh.vertices;
  const std::vector<Index> hv = patch_handles(8);
  targets.row(hv[1]) += Eigen::RowVector3d(0.3, 0.2, 0.5);
  targets.row(hv[4]) += Eigen::RowVector3d(0.0, 0.0, 0.6);
  const HandleSet handles = handles_at(mesh, hv, targets);
  HandleSet big_handles = handles;
  big_handles.positions *= 10.0;
  for (const bool invariant : {true, false}) {
    LaplacianDeformOptions options;
    options.norm.beta = 0.5;
    options.norm.scale_invariant = invariant;
    const Eigen::MatrixXd small_u = deform_laplacian(mesh, handles, {}, options).result.positions;
    const Eigen::MatrixXd big_u = deform_laplacian(big, big_handles, {}, options).result.positions;
    const double difference = (big_u / 10.0 - small_u).cwiseAbs().maxCoeff();
    if (invariant) {
      EXPECT_LT(difference, 1e-10);
    } else {
      EXPECT_GT(difference, 1e-3);  // the option is what makes the difference
    }
  }
}

TEST(LaplacianEditing, RefusesVerticesOfTooHighValence) {
  // A UV sphere's poles have `segments` neighbours.
  EXPECT_THROW(LaplacianEditingEnergy(uv_sphere(6, 20)), MeshError);
  EXPECT_NO_THROW(LaplacianEditingEnergy(uv_sphere(6, 12)));
}

TEST(LaplacianEditing, RefusesDegenerateTrianglesNamingThem) {
  Mesh mesh = planar_grid(1, 1);
  mesh.vertices.col(1).setZero();  // all four vertices on a line: every triangle has zero area
  try {
    LaplacianEditingEnergy energy(mesh);
    FAIL() << "a zero-area triangle was accepted";
  } catch (const MeshError& e) {
    EXPECT_NE(std::string(e.what()).find("triangle 0 has zero area"), std::string::npos) << e.what();
  }
  Mesh surface = curved_patch(1, 0.0);
  surface.vertices.col(1).setZero();
  EXPECT_THROW(SpokesAndRimsArapEnergy{surface}, MeshError);
}

// --- spokes-and-rims ARAP --------------------------------------------------------------------

/// The classic spokes-and-rims energy and its local/global iteration, dense (Sorkine and Alexa
/// 2007 with Chao et al.'s rims; libigl's ARAP_ENERGY_TYPE_SPOKES_AND_RIMS).
struct DenseSpokesAndRims {
  struct Term {
    Index owner, a, b;  // rotation of `owner`; edge u_a - u_b
    double c;
    Eigen::Vector3d rest;
  };
  const Mesh& mesh;
  std::vector<Term> terms;
  Eigen::MatrixXd K;  // sum of c (delta_a - delta_b)(delta_a - delta_b)^T over all terms
  explicit DenseSpokesAndRims(const Mesh& m) : mesh(m) {
    const Index nv = mesh.vertex_count();
    K = Eigen::MatrixXd::Zero(nv, nv);
    for (Index t = 0; t < mesh.element_count(); ++t)
      for (int o = 0; o < 3; ++o) {
        const Index vo = mesh.elements(t, o), va = mesh.elements(t, (o + 1) % 3), vb = mesh.elements(t, (o + 2) % 3);
        const Eigen::Vector3d e1 = point3(mesh, va) - point3(mesh, vo), e2 = point3(mesh, vb) - point3(mesh, vo);
        const double c = 0.5 / std::tan(std::acos(e1.dot(e2) / (e1.norm() * e2.norm())));
        for (int k = 0; k < 3; ++k) {
          terms.push_back({mesh.elements(t, k), va, vb, c, point3(mesh, va) - point3(mesh, vb)});
          K(va, va) += c;
          K(vb, vb) += c;
          K(va, vb) -= c;
          K(vb, va) -= c;
        }
      }
  }
  std::vector<Eigen::Matrix3d> rotations(const Eigen::MatrixXd& u) const {
    std::vector<Eigen::Matrix3d> S(static_cast<size_t>(mesh.vertex_count()), Eigen::Matrix3d::Zero());
    for (const Term& term : terms)
      S[static_cast<size_t>(term.owner)] += term.c * term.rest * (u.row(term.a) - u.row(term.b));
    std::vector<Eigen::Matrix3d> R;
    for (const Eigen::Matrix3d& s : S) {
      Eigen::JacobiSVD<Eigen::Matrix3d> svd(s, Eigen::ComputeFullU | Eigen::ComputeFullV);
      Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
      D(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0 ? -1.0 : 1.0;
      R.push_back(svd.matrixV() * D * svd.matrixU().transpose());
    }
    return R;
  }
  double energy(const Eigen::MatrixXd& u, const std::vector<Eigen::Matrix3d>& R) const {
    double sum = 0;
    for (const Term& term : terms)
      sum += term.c * ((u.row(term.a) - u.row(term.b)).transpose() - R[static_cast<size_t>(term.owner)] * term.rest).squaredNorm();
    return sum;
  }
  Eigen::MatrixXd global_step(const std::vector<Eigen::Matrix3d>& R, const HandleSet& handles) const {
    Eigen::MatrixXd b = Eigen::MatrixXd::Zero(mesh.vertex_count(), 3);
    for (const Term& term : terms) {
      const Eigen::RowVector3d target = (R[static_cast<size_t>(term.owner)] * term.rest).transpose();
      b.row(term.a) += term.c * target;
      b.row(term.b) -= term.c * target;
    }
    return dense_constrained_solve(K, b, handles.vertices, handles.positions);
  }
};

/// curved_patch(6): the x = -1 column fixed, the x = +1 column rotated about y and lifted.
HandleSet bent_patch_handles(const Mesh& mesh) {
  std::vector<Index> hv;
  Eigen::MatrixXd targets = mesh.vertices;
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitY()).toRotationMatrix();
  for (Index v = 0; v < mesh.vertex_count(); ++v) {
    if (mesh.vertices(v, 0) < -0.99) hv.push_back(v);
    if (mesh.vertices(v, 0) > 0.99) {
      hv.push_back(v);
      targets.row(v) = (R * mesh.vertices.row(v).transpose()).transpose() + Eigen::RowVector3d(-0.3, 0.0, 0.8);
    }
  }
  return handles_at(mesh, hv, targets);
}

TEST(SpokesAndRimsArap, RigidMotionsHaveZeroEnergyForEveryBeta) {
  const Mesh mesh = torus(12, 8);
  const SpokesAndRimsArapEnergy energy(mesh);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(1.1, Eigen::Vector3d(1, 2, -0.5).normalized()).toRotationMatrix();
  const Eigen::MatrixXd moved = (mesh.vertices * R.transpose()).rowwise() + Eigen::RowVector3d(3, -1, 2);
  for (const double beta : {0.0, 0.4}) {
    SmoothingNormOptions options;
    options.beta = beta;
    const SmoothingNorm norm(mesh, options);
    const MinimizerResult r = evaluate_energy(energy, norm, moved, moved);
    EXPECT_LT(r.energy, 1e-20) << beta;
  }
  for (const Eigen::Matrix3d& Ri : energy.vertex_rotations(moved)) EXPECT_LT((Ri - R).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(SpokesAndRimsArap, LocalStepFitsEachRotationOnceWithTheTargetsOfEveryTriangleBitForBit) {
  // assemble_target fits the vertex rotations once (target_cache) and reads them per triangle;
  // local_target alone fits them for each triangle. The same numbers, for any thread count.
  const Mesh mesh = torus(12, 8);
  const SpokesAndRimsArapEnergy energy(mesh);
  Eigen::MatrixXd state = mesh.vertices;
  for (Index v = 0; v < mesh.vertex_count(); ++v)
    state.row(v) += Eigen::RowVector3d(0.2 * std::sin(3.0 * mesh.vertices(v, 1)), 0.1 * std::cos(2.0 * mesh.vertices(v, 0)),
                                       0.3 * mesh.vertices(v, 0) * mesh.vertices(v, 1));
  ASSERT_NE(energy.target_cache(state), nullptr);
  Eigen::MatrixXd each(3 * mesh.element_count(), 3);
  LocalMatrix target;
  for (Index t = 0; t < mesh.element_count(); ++t) {
    energy.local_target(t, state, target);
    each.middleRows(3 * t, 3) = target;
  }
  const Eigen::MatrixXd all_threads = assemble_target(energy, state);
  EXPECT_EQ((all_threads - each).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_GT((all_threads - assemble_target(energy, mesh.vertices)).cwiseAbs().maxCoeff(), 0.01);  // the state matters
  const ThreadLimit one(1);
  EXPECT_EQ((assemble_target(energy, state) - all_threads).cwiseAbs().maxCoeff(), 0.0);
}

TEST(SpokesAndRimsArap, BetaZeroIsTheDenseSorkineAlexaIteration) {
  const Mesh mesh = curved_patch(6, 0.6);
  const HandleSet handles = bent_patch_handles(mesh);
  Eigen::MatrixXd start = mesh.vertices;
  for (size_t k = 0; k < handles.vertices.size(); ++k) start.row(handles.vertices[k]) = handles.positions.row(static_cast<Index>(k));

  const SpokesAndRimsArapEnergy energy(mesh);
  const SmoothingNorm norm(mesh, SmoothingNormOptions());
  const EnergyMinimizer minimizer(energy, norm, VertexConstraints::of(handles), parse_solver_config("ldlt"));
  const DenseSpokesAndRims dense(mesh);

  // The same energy value: E_SR = 3 E_P + rotation spread, at the start.
  auto framework_energy = [&](const Eigen::MatrixXd& u) {
    return 3.0 * minimizer.evaluate(u, u).integral_energy + energy.rotation_spread(energy.vertex_rotations(u));
  };
  const double e0 = dense.energy(start, dense.rotations(start));
  EXPECT_GT(e0, 0.1);
  EXPECT_NEAR(framework_energy(start), e0, 1e-10 * e0);

  // Step by step: 20 local/global steps from the same start.
  LocalGlobalOptions steps;
  steps.iterations = 20;
  const LocalGlobalResult ours = minimize_local_global(minimizer, start, handles.positions, {}, steps);
  Eigen::MatrixXd u = start;
  std::vector<double> dense_history = {e0};
  for (int k = 0; k < 20; ++k) {
    u = dense.global_step(dense.rotations(u), handles);
    dense_history.push_back(dense.energy(u, dense.rotations(u)));
  }
  EXPECT_LT((ours.result.positions - u).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_NEAR(framework_energy(ours.result.positions), dense_history.back(), 1e-10 * e0);
  for (size_t k = 1; k < dense_history.size(); ++k) EXPECT_LE(dense_history[k], dense_history[k - 1] * (1 + 1e-12));

  // To convergence: both iterations reach the same fixed point.
  LocalGlobalOptions converge;
  converge.tolerance = 1e-14;
  converge.max_iterations = 5000;
  const LocalGlobalResult converged = minimize_local_global(minimizer, start, handles.positions, {}, converge);
  EXPECT_TRUE(converged.converged);
  for (int k = 0; k < 5000; ++k) {
    const Eigen::MatrixXd next = dense.global_step(dense.rotations(u), handles);
    const double change = (next - u).cwiseAbs().maxCoeff();
    u = next;
    if (change < 1e-13) break;
  }
  EXPECT_LT((converged.result.positions - u).cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_NEAR(framework_energy(converged.result.positions), dense.energy(u, dense.rotations(u)), 1e-9 * e0);
}

TEST(SpokesAndRimsArap, RigidHandlesGiveTheRigidMotionWithSmoothing) {
  const Mesh mesh = curved_patch(6, 0.5);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.3, Eigen::Vector3d(0.2, 0.1, 1).normalized()).toRotationMatrix();
  const Eigen::MatrixXd moved = (mesh.vertices * R.transpose()).rowwise() + Eigen::RowVector3d(0.1, 0.2, 0.3);
  const HandleSet hard = handles_at(mesh, patch_handles(6), moved);
  SurfaceDeformOptions options;
  options.energy = "arap-spokes";
  options.norm.beta = 0.4;
  options.init = SurfaceStart::rest;
  options.iteration.tolerance = 1e-14;
  options.iteration.max_iterations = 3000;
  const SurfaceDeformResult r = deform_surface(mesh, hard, {}, options);
  // The energy decays towards 0 geometrically, so its relative change stays above any tolerance:
  // the cap ends the run; the positions are what counts.
  EXPECT_LT((r.result.positions - moved).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_LT(r.result.energy, 1e-12);
}

// --- CLI ---------------------------------------------------------------------------------------

TEST(PerVertexCli, LaplacianDeformsPlanarMeshesAndSurfaces) {
  const std::string grid = test::temp_path("pv_grid.obj"), hfile = test::temp_path("pv_handles.txt"),
                    out = test::temp_path("pv_out.obj"), report = test::temp_path("pv_report.json");
  const Mesh planar = planar_grid(10, 4, 5.0, 2.0);
  write_obj(grid, planar);
  std::ofstream(hfile) << "0 0 0\n44 0 2\n10 4 1.5\n54 3 3\n";
  CliRun run = run_cli("deform " + grid + " --energy laplacian --beta 0.3 --handles " + hfile + " --out " + out +
                       " --report " + report);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  Mesh back = read_mesh(out).mesh;
  EXPECT_NEAR(back.vertices(10, 0), 4.0, 1e-12);
  EXPECT_NEAR(back.vertices(10, 1), 1.5, 1e-12);
  Json json = read_json(report);
  EXPECT_EQ(json["energy"], "laplacian");
  EXPECT_GT(json["E_P"].get<double>(), 0.0);
  // The library's answer, bit for bit the same pipeline.
  HandleSet handles;
  handles.vertices = {0, 44, 10, 54};
  handles.positions.resize(4, 2);
  handles.positions << 0, 0, 0, 2, 4, 1.5, 3, 3;
  LaplacianDeformOptions options;
  options.norm.beta = 0.3;
  const SolveSummary library = deform_laplacian(planar, handles, {}, options);
  EXPECT_LT((back.vertices.leftCols(2) - library.result.positions).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_NEAR(json["E_P"].get<double>(), library.result.integral_energy, 1e-9 * library.result.integral_energy);
  run = run_cli("deform " + grid + " --energy laplacian --iterations 3 --handles " + hfile + " --out " + out);
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.output.find("--iterations does not apply"), std::string::npos) << run.output;

  // A surface with hard and soft handles.
  const std::string patch = test::temp_path("pv_patch.obj"), hard = test::temp_path("pv_hard.txt"),
                    soft = test::temp_path("pv_soft.txt");
  write_obj(patch, curved_patch(8, 0.4));
  std::ofstream(hard) << "0 -1 -1 0.8\n8 1 -1 0.8\n80 1 1 0.8\n";
  std::ofstream(soft) << "40 0 0 0.9\n";
  run = run_cli("deform " + patch + " --energy laplacian --handles " + hard + " --soft-handles " + soft +
                " --soft-weight 100 --beta 0.2 --scale-invariant --out " + out + " --report " + report);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  back = read_mesh(out).mesh;
  EXPECT_NEAR(back.vertices(0, 2), 0.8, 1e-9);
  EXPECT_GT(back.vertices(40, 2), 0.5);
  json = read_json(report);
  EXPECT_EQ(json["surface"], true);
  EXPECT_EQ(json["energy"], "laplacian");
}

TEST(PerVertexCli, ArapSpokesDeformsSurfaces) {
  const std::string patch = test::temp_path("pv_spokes.obj"), hard = test::temp_path("pv_spokes_h.txt"),
                    out = test::temp_path("pv_spokes_out.obj"), report = test::temp_path("pv_spokes.json");
  const Mesh mesh = curved_patch(6, 0.6);
  write_obj(patch, mesh);
  const HandleSet handles = bent_patch_handles(mesh);
  {
    std::ofstream h(hard);
    h.precision(17);
    for (size_t k = 0; k < handles.vertices.size(); ++k)
      h << handles.vertices[k] << " " << handles.positions.row(static_cast<Index>(k)) << "\n";
  }
  const CliRun run = run_cli("deform " + patch + " --energy arap-spokes --beta 0.2 --iterations 15 --handles " + hard +
                             " --out " + out + " --report " + report);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const Json json = read_json(report);
  EXPECT_EQ(json["energy"], "arap-spokes");
  EXPECT_EQ(json["iterations"], 15);
  SurfaceDeformOptions options;
  options.energy = "arap-spokes";
  options.norm.beta = 0.2;
  options.iteration.iterations = 15;
  const SurfaceDeformResult library = deform_surface(mesh, handles, {}, options);
  EXPECT_LT((read_mesh(out).mesh.vertices - library.result.positions).cwiseAbs().maxCoeff(), 1e-9);
  // Per-triangle and spokes-and-rims ARAP are different energies: different results.
  options.energy = "arap";
  EXPECT_GT((deform_surface(mesh, handles, {}, options).result.positions - library.result.positions).cwiseAbs().maxCoeff(), 1e-4);

  const std::string grid = test::temp_path("pv_grid2.obj"), gh = test::temp_path("pv_grid2_h.txt");
  write_obj(grid, planar_grid(4, 4));
  std::ofstream(gh) << "0 0 0\n24 1 1\n";
  const CliRun planar = run_cli("deform " + grid + " --energy arap-spokes --handles " + gh + " --out " + out);
  EXPECT_EQ(planar.exit_code, 1);
  EXPECT_NE(planar.output.find("arap-spokes"), std::string::npos) << planar.output;
}

TEST(PerVertexCli, HelpAndDocsListTheSurfaceEnergies) {
  std::string names;
  for (const std::string& name : ::sqe::energy_names(MeshKind::surface)) names += (names.empty() ? "" : "|") + name;
  EXPECT_EQ(names, "arap|arap-spokes|laplacian");
  const CliRun help = run_cli("deform --help");
  EXPECT_NE(help.output.find(names), std::string::npos) << help.output;
  const std::string docs = read_text(std::string(SQE_SOURCE_DIR) + "/docs/cli.md");
  EXPECT_NE(docs.find("--energy " + names), std::string::npos);
}

}  // namespace
}  // namespace sqe
