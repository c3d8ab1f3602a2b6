// Problem objects (sqe/problem.h, sqe/apps/problems.h): every change between solves (targets,
// beta, handles added or removed) gives what a problem built afresh for the changed state
// gives, with the factorisations and analyses the change promises; the progress callback sees
// the stages and steps and stops a solve cleanly.
#include "sqe/apps/problems.h"

#include "sqe/apps/continuous_deformation.h"

#include "sqe/errors.h"
#include "sqe/mesh_generators.h"
#include "test_support.h"

namespace sqe {
namespace {

double relative_difference(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).cwiseAbs().maxCoeff() / b.cwiseAbs().maxCoeff();
}

/// Handles at `vertices`: the rest position moved by (shift k, shift / 2, ...) for the k-th.
HandleSet handles_at(const Mesh& mesh, const std::vector<Index>& vertices, double shift) {
  const int d = mesh.dimension();
  HandleSet h{vertices, Eigen::MatrixXd(static_cast<Index>(vertices.size()), d)};
  for (size_t k = 0; k < vertices.size(); ++k) {
    Eigen::RowVectorXd offset = Eigen::RowVectorXd::Constant(d, 0.5 * shift);
    offset(0) = shift * static_cast<double>(k);
    h.positions.row(static_cast<Index>(k)) = mesh.vertices.row(vertices[k]) + offset;
  }
  return h;
}

TEST(PlanarProblem, NewTargetsAndBetasMatchFreshProblemsWithOneAnalysisForEveryPositiveBeta) {
  const Mesh mesh = test::jittered_grid(14, 10, 31);
  PlanarDeformOptions options;
  options.energy = "asap";
  options.norm.beta = 0.2;
  options.solver = parse_solver_config("cholmod");
  PlanarProblem problem(mesh, handles_at(mesh, {0, 14, 150}, 0.3), options);
  EXPECT_EQ(problem.analysis_count(), 1);
  EXPECT_EQ(problem.factorization_count(), 1);
  const PlanarDeformResult first = problem.solve();
  EXPECT_LT(relative_difference(first.result.positions, deform_planar(mesh, problem.hard(), options).result.positions), 1e-12);

  // New targets: back-substitution only.
  Eigen::MatrixXd moved = problem.hard().positions;
  moved(2, 0) += 0.7;
  problem.set_hard_targets(moved);
  const PlanarDeformResult second = problem.solve();
  EXPECT_EQ(problem.factorization_count(), 1);
  EXPECT_LT(relative_difference(second.result.positions, deform_planar(mesh, problem.hard(), options).result.positions), 1e-12);
  EXPECT_GT(relative_difference(second.result.positions, first.result.positions), 1e-3);

  // Another beta > 0: refactorised, the analysis kept.
  for (double beta : {0.4, 0.05}) {
    problem.set_beta(beta);
    PlanarDeformOptions fresh = options;
    fresh.norm.beta = beta;
    EXPECT_LT(relative_difference(problem.solve().result.positions, deform_planar(mesh, problem.hard(), fresh).result.positions),
              1e-10)
        << beta;
  }
  EXPECT_EQ(problem.analysis_count(), 1);
  EXPECT_EQ(problem.factorization_count(), 3);
  EXPECT_THROW(problem.set_beta(1.0), InvalidArgument);
  EXPECT_DOUBLE_EQ(problem.options().norm.beta, 0.05);  // a refused beta changes nothing
}

TEST(PlanarProblem, TikhonovBaselineRebuiltForANewBeta) {
  const Mesh mesh = test::jittered_grid(8, 7, 32);
  PlanarDeformOptions options;
  options.energy = "asap";
  options.regularizer = Regularizer::tikhonov_u1;
  options.norm.beta = 0.1;
  PlanarProblem problem(mesh, handles_at(mesh, {0, 8, 60}, 0.2), options);
  problem.set_beta(0.5);
  options.norm.beta = 0.5;
  EXPECT_LT(relative_difference(problem.solve().result.positions, deform_planar(mesh, problem.hard(), options).result.positions),
            1e-12);
}

TEST(PlanarProblem, ArapHandlesAddedAndRemovedWithoutRefactorising) {
  const Mesh mesh = test::jittered_grid(12, 9, 33);
  PlanarDeformOptions options;
  options.energy = "arap";
  options.norm.beta = 0.3;
  options.iteration.iterations = 6;
  options.solver = parse_solver_config("cholmod");
  PlanarProblem problem(mesh, handles_at(mesh, {0, 12, 117}, 0.4), options);
  problem.solve();  // builds the ASAP start's system too
  const int factorizations = problem.factorization_count();
  problem.add_hard_handles(handles_at(mesh, {60, 129}, -0.3));
  EXPECT_EQ(problem.hard().vertices, (std::vector<Index>{0, 12, 117, 60, 129}));
  problem.remove_hard_handles({12});
  EXPECT_EQ(problem.hard().vertices, (std::vector<Index>{0, 117, 60, 129}));
  problem.set_start(deform_planar(mesh, problem.hard(), [&] {
                      PlanarDeformOptions asap = options;
                      asap.energy = "asap";
                      return asap;
                    }()).result.positions);
  const PlanarDeformResult edited = problem.solve();
  EXPECT_EQ(problem.factorization_count(), factorizations);  // the edits refactorised nothing
  EXPECT_LT(relative_difference(edited.result.positions, deform_planar(mesh, problem.hard(), options).result.positions), 1e-9);
  EXPECT_EQ(edited.iterations, 6);
  EXPECT_EQ(edited.energy_history.size(), 7u);
}

TEST(SurfaceProblem, HandleEditsMatchAFreshProblemWithTheEditedHandles) {
  const Mesh surface = curved_patch(9, 0.6);
  SurfaceDeformOptions options;
  options.energy = "arap";
  options.norm.beta = 0.2;
  options.iteration.iterations = 5;
  options.solver = parse_solver_config("cholmod");
  const HandleSet soft = handles_at(surface, {40}, 0.1);
  SurfaceProblem problem(surface, handles_at(surface, {0, 9, 90}, 0.2), soft, options);
  problem.add_hard_handles(handles_at(surface, {99}, 0.3));
  problem.remove_hard_handles({9});
  const SurfaceDeformResult edited = problem.solve();
  EXPECT_EQ(problem.factorization_count(), 1);
  const SurfaceDeformResult fresh = deform_surface(surface, problem.hard(), soft, options);
  EXPECT_LT(relative_difference(edited.result.positions, fresh.result.positions), 1e-9);
  EXPECT_NEAR(edited.energy_history.back(), fresh.energy_history.back(), 1e-9 * fresh.energy_history.back());
  EXPECT_THROW(problem.add_hard_handles(handles_at(surface, {40}, 0.0)), InvalidArgument);  // soft already
  EXPECT_THROW(problem.remove_hard_handles({9}), InvalidArgument);                         // not hard now
}

TEST(VolumeProblem, HandleEditsAndBetaMatchAFreshProblem) {
  const Mesh tets = tet_box(4, 3, 3);
  VolumeDeformOptions options;
  options.energy = "arap";
  options.norm.beta = 0.1;
  options.iteration.iterations = 4;
  std::vector<Index> bottom, top;
  for (Index v = 0; v < tets.vertex_count(); ++v) {
    if (tets.vertices(v, 2) < 1e-9) bottom.push_back(v);
    if (tets.vertices(v, 2) > 1 - 1e-9) top.push_back(v);
  }
  VolumeProblem problem(tets, handles_at(tets, bottom, 0.0), HandleSet{}, options);
  problem.add_hard_handles(handles_at(tets, {top.front(), top.back()}, 0.2));
  problem.set_beta(0.3);
  options.norm.beta = 0.3;
  const VolumeDeformResult edited = problem.solve();
  const VolumeDeformResult fresh = deform_volume(tets, problem.hard(), HandleSet{}, options);
  EXPECT_LT(relative_difference(edited.result.positions, fresh.result.positions), 1e-9);
}

TEST(ParametrizationProblem, LscmAndArapAtANewBetaMatchParametrize) {
  const Mesh patch = curved_patch(10, 0.8);
  for (ParametrizeMethod method : {ParametrizeMethod::lscm, ParametrizeMethod::arap}) {
    ParametrizeOptions options;
    options.method = method;
    options.iteration.iterations = 5;
    options.init = ParametrizeStart::harmonic;  // a start of the norm alone, whatever the pins
    ParametrizationProblem problem(patch, nullptr, options);
    const ParametrizeResult at_zero = problem.solve();
    EXPECT_LT(relative_difference(at_zero.uv, parametrize(patch, nullptr, options).uv), 1e-12);
    problem.set_beta(0.3);
    options.norm.beta = 0.3;
    // ARAP with default pins keeps its pin where the first start put it: compare with user pins there.
    const HandleSet pins = problem.hard();
    const ParametrizeResult expected =
        parametrize(patch, method == ParametrizeMethod::arap ? &pins : nullptr, options);
    EXPECT_LT(relative_difference(problem.solve().uv, expected.uv), 1e-9) << to_string(method);
  }
}

TEST(Problem, ProgressSeesStagesAndStepsAndStopsCleanly) {
  const Mesh mesh = test::jittered_grid(10, 8, 34);
  PlanarDeformOptions options;
  options.energy = "arap";
  options.norm.beta = 0.3;
  options.iteration.iterations = 20;
  PlanarProblem problem(mesh, handles_at(mesh, {0, 10, 88}, 0.4), options);
  std::vector<ProblemProgress> heard;
  const PlanarDeformResult stopped = problem.solve([&](const ProblemProgress& p) {
    heard.push_back(p);
    return p.step < 3;
  });
  EXPECT_TRUE(stopped.stopped);
  EXPECT_FALSE(stopped.converged);
  EXPECT_TRUE(stopped.result.status.success);
  EXPECT_EQ(stopped.iterations, 3);
  ASSERT_EQ(heard.size(), 5u);
  EXPECT_EQ(heard[0].stage, "arap start (asap)");
  EXPECT_EQ(heard[1].stage, "arap global step");
  EXPECT_EQ(heard[1].steps, 20);
  for (int k = 1; k <= 3; ++k) {
    EXPECT_EQ(heard[k + 1].step, k);
    EXPECT_DOUBLE_EQ(heard[k + 1].objective, stopped.energy_history[k]);
  }
  // The same three steps as a run of exactly three.
  PlanarDeformOptions three = options;
  three.iteration.iterations = 3;
  EXPECT_LT(relative_difference(stopped.result.positions, deform_planar(mesh, problem.hard(), three).result.positions), 1e-12);

  // Stopped before any result: no positions, a status that says so.
  const PlanarDeformResult none = problem.solve([](const ProblemProgress&) { return false; });
  EXPECT_TRUE(none.stopped);
  EXPECT_FALSE(none.result.status.success);
  EXPECT_NE(none.result.status.message.find("stopped by the progress callback"), std::string::npos);
  EXPECT_EQ(none.result.positions.size(), 0);
}

/// A planar grid whose left column stays and whose right column turns 90 degrees about its middle.
struct TurningStrip {
  Mesh mesh = planar_grid(8, 3, 4.0, 1.5);  // vertex i + 9 j at (i / 2, j / 2)
  HandlePaths paths;
  TurningStrip() {
    RigidPath still, turn;
    for (int j = 0; j <= 3; ++j) {
      still.vertices.push_back(9 * j);
      turn.vertices.push_back(9 * j + 8);
    }
    for (RigidPath* r : {&still, &turn}) {
      r->rest.resize(static_cast<Index>(r->vertices.size()), 2);
      for (size_t k = 0; k < r->vertices.size(); ++k) r->rest.row(static_cast<Index>(k)) = mesh.vertices.row(r->vertices[k]);
      r->center = Eigen::Vector2d(4.0, 0.75);
      r->translation = Eigen::Vector2d::Zero();
    }
    turn.angle = std::acos(0.0);
    paths.rigid = {still, turn};
  }
};

TEST(FlowProblem, ANewBetaMatchesAFreshFlowWithTheAnalysisKept) {
  const TurningStrip strip;
  FlowOptions options;
  options.steps = 6;
  options.norm.beta = 0.2;
  FlowProblem flow(strip.mesh, strip.paths, options);
  const FlowResult first = flow.solve();
  EXPECT_LT(relative_difference(first.positions, continuous_deformation(strip.mesh, strip.paths, options).positions), 1e-13);
  const int analyses = flow.analysis_count();
  flow.set_beta(0.5);
  options.norm.beta = 0.5;
  const FlowResult second = flow.solve();
  EXPECT_LT(relative_difference(second.positions, continuous_deformation(strip.mesh, strip.paths, options).positions), 1e-10);
  EXPECT_GT(relative_difference(second.positions, first.positions), 1e-6);
  EXPECT_EQ(flow.analysis_count(), analyses);  // every beta > 0: one pattern
}

TEST(FlowProblem, ProgressStopsTheFlowAfterAStepWithThatStepsShape) {
  const TurningStrip strip;
  FlowOptions options;
  options.steps = 5;
  std::vector<Eigen::MatrixXd> frames;
  options.on_step = [&](const FlowStep&, const Eigen::MatrixXd& x) { frames.push_back(x); };
  FlowProblem flow(strip.mesh, strip.paths, options);
  std::vector<int> steps;
  const FlowResult stopped = flow.solve([&](const ProblemProgress& p) {
    steps.push_back(p.step);
    return p.step < 2;
  });
  EXPECT_TRUE(stopped.stopped);
  EXPECT_EQ(stopped.steps.size(), 2u);
  EXPECT_EQ(steps, (std::vector<int>{0, 1, 2}));
  frames.clear();
  const FlowResult whole = flow.solve();
  EXPECT_FALSE(whole.stopped);
  ASSERT_EQ(frames.size(), 5u);
  EXPECT_EQ((stopped.positions - frames[1]).cwiseAbs().maxCoeff(), 0.0);  // the same bits as the whole flow's step 2
}

}  // namespace
}  // namespace sqe
