// --beta auto (beta_search.h): the bracket and bisection on a mock evaluation, then the planar,
// surface and parametrisation pipelines on generated meshes.
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

#include "sqe/apps/beta_search.h"
#include "sqe/apps/deformation_metrics.h"
#include "sqe/errors.h"
#include "sqe/io/handles_io.h"
#include "sqe/io/mesh_io.h"
#include "test_cli_support.h"
#include "test_support.h"

namespace sqe {
namespace {

/// A mock trial: flips below `threshold`, distortion 1 + |beta - 0.25|.
BetaTrial mock_trial(double beta, double threshold) {
  BetaTrial t;
  t.flips = beta < threshold ? 3 : 0;
  t.max_distortion = 1.0 + std::abs(beta - 0.25);
  t.analyses = beta > 0 ? 0 : 1;
  t.factorizations = 1;
  return t;
}

TEST(BetaSearch, BisectionEndsWithinTheToleranceAboveTheThreshold) {
  const double threshold = 0.337;
  std::vector<double> asked;
  const BetaSearchResult r = search_beta([&](double beta) {
    asked.push_back(beta);
    return mock_trial(beta, threshold);
  });
  EXPECT_EQ(r.outcome, BetaOutcome::flip_free);
  EXPECT_GE(r.beta, threshold);
  EXPECT_LT(r.beta - 0.01, threshold);  // beta - tolerance flips
  EXPECT_EQ(r.trials[r.chosen_trial].beta, r.beta);
  // 0, the bracket up to 0.4 (first flip-free), then 0.2 -> 0.4 halved five times (0.00625 <= 0.01).
  ASSERT_EQ(r.trials.size(), 10u);
  const std::vector<double> expected{0.0, 0.05, 0.1, 0.2, 0.4, 0.3, 0.35, 0.325, 0.3375, 0.33125};
  for (size_t k = 0; k < expected.size(); ++k) {
    EXPECT_DOUBLE_EQ(r.trials[k].beta, expected[k]) << k;
    EXPECT_DOUBLE_EQ(asked[k], expected[k]) << k;
  }
  EXPECT_DOUBLE_EQ(r.beta, 0.3375);
  EXPECT_EQ(r.analyses, 1);
  EXPECT_EQ(r.factorizations, 10);
}

TEST(BetaSearch, FlipFreeAtZeroIsOneTrial) {
  const BetaSearchResult r = search_beta([](double beta) { return mock_trial(beta, -1.0); });
  EXPECT_EQ(r.outcome, BetaOutcome::flip_free);
  EXPECT_EQ(r.beta, 0.0);
  EXPECT_EQ(r.trials.size(), 1u);
}

TEST(BetaSearch, NoFlipFreeBetaTakesTheLeastDistortion) {
  BetaSearchOptions options;
  options.beta_max = 0.5;
  const BetaSearchResult r = search_beta([](double beta) { return mock_trial(beta, 2.0); }, options);
  EXPECT_EQ(r.outcome, BetaOutcome::min_distortion);
  // 0, 0.05, 0.1, 0.2, 0.4 and beta_max 0.5 (0.8 is above it): 0.2 is nearest to 0.25.
  ASSERT_EQ(r.trials.size(), 6u);
  EXPECT_DOUBLE_EQ(r.trials.back().beta, 0.5);
  EXPECT_DOUBLE_EQ(r.beta, 0.2);
}

TEST(BetaSearch, FirstBracketBetaFlipFreeBisectsFromZero) {
  const BetaSearchResult r = search_beta([](double beta) { return mock_trial(beta, 0.012); });
  EXPECT_EQ(r.outcome, BetaOutcome::flip_free);
  EXPECT_GE(r.beta, 0.012);
  EXPECT_LT(r.beta - 0.01, 0.012);
}

TEST(BetaSearch, BadOptionsAreRefused) {
  auto trial = [](double beta) { return mock_trial(beta, 0.5); };
  for (double beta_max : {0.0, 1.0, -0.1, std::nan("")}) {
    BetaSearchOptions o;
    o.beta_max = beta_max;
    EXPECT_THROW(search_beta(trial, o), InvalidArgument) << beta_max;
  }
  BetaSearchOptions o;
  o.tolerance = 0.0;
  EXPECT_THROW(search_beta(trial, o), InvalidArgument);
  o = {};
  o.bracket = {0.2, 0.1};
  EXPECT_THROW(search_beta(trial, o), InvalidArgument);
}


/// The demo bar (8 x 1, 48 x 6 cells) bent by its corners and pulled down at the middle of the
/// bottom edge (sqe demo): LARAP folds triangles at that handle for beta 0.
struct Bar {
  Mesh mesh = planar_grid(48, 6, 8.0, 1.0);
  HandleSet handles;
  Bar() {
    const int nx = 48, ny = 6;
    handles.vertices = {0, ny * (nx + 1), nx, ny * (nx + 1) + nx, ny * (nx + 1) + nx / 2};
    handles.positions.resize(5, 2);
    handles.positions << 0.0, 0.0, 0.0, 1.0, 6.0, 3.2, 5.0, 3.6, 4.0, -0.6;
  }
};

PlanarDeformOptions planar(const std::string& energy, double beta = 0.0) {
  PlanarDeformOptions o;
  o.energy = energy;
  o.norm.beta = beta;
  o.solver = parse_solver_config("ldlt");
  return o;
}

TEST(BetaSearchPlanar, LarapBarFindsTheSmallestFlipFreeBetaWithOneAnalysisForBetaAboveZero) {
  const Bar bar;
  const PlanarDeformOptions options = planar("larap");
  ASSERT_FALSE(deform_planar(bar.mesh, bar.handles, options).flipped.empty()) << "the case needs flips at beta 0";
  const PlanarBetaSearch found = deform_planar_auto_beta(bar.mesh, bar.handles, options);
  const BetaSearchResult& s = found.search;
  ASSERT_EQ(s.outcome, BetaOutcome::flip_free);
  EXPECT_GT(s.beta, 0.0);
  EXPECT_TRUE(found.result.flipped.empty());
  EXPECT_EQ(s.distortion_metric, "isometric max");
  // Independent fresh solves: the chosen beta is flip-free, beta - tolerance is not.
  const PlanarDeformResult at = deform_planar(bar.mesh, bar.handles, planar("larap", s.beta));
  EXPECT_TRUE(at.flipped.empty());
  EXPECT_LT((at.result.positions - found.result.result.positions).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_FALSE(deform_planar(bar.mesh, bar.handles, planar("larap", s.beta - 0.01)).flipped.empty());
  // One analysis for every beta (beta 0 has the facet pattern too); one factorisation per trial.
  int positive_analyses = 0;
  double flipping_below = -1;  // the largest flipping trial beta under the chosen one
  for (const BetaTrial& t : s.trials) {
    if (t.beta > 0) positive_analyses += t.analyses;
    EXPECT_EQ(t.factorizations, 1) << t.beta;
    if (t.flips > 0 && t.beta < s.beta) flipping_below = std::max(flipping_below, t.beta);
  }
  EXPECT_GE(flipping_below, s.beta - 0.01);
  EXPECT_EQ(s.trials.front().analyses, 1);
  EXPECT_EQ(positive_analyses, 0);
  EXPECT_EQ(s.analyses, 1);
  EXPECT_EQ(s.factorizations, static_cast<int>(s.trials.size()));
  EXPECT_DOUBLE_EQ(s.trials[s.chosen_trial].beta, s.beta);
}

TEST(BetaSearchPlanar, AsapFlipFreeAtZeroIsOneTrial) {
  const Mesh mesh = test::jittered_grid(8, 4);
  HandleSet handles;
  handles.vertices = {0, 8, 36, 44};
  handles.positions.resize(4, 2);
  for (Index h = 0; h < 4; ++h) handles.positions.row(h) = 1.1 * mesh.vertices.row(handles.vertices[h]);  // a scaling
  const PlanarBetaSearch found = deform_planar_auto_beta(mesh, handles, planar("asap"));
  EXPECT_EQ(found.search.outcome, BetaOutcome::flip_free);
  EXPECT_EQ(found.search.beta, 0.0);
  ASSERT_EQ(found.search.trials.size(), 1u);
  EXPECT_EQ(found.search.analyses, 1);
  EXPECT_TRUE(found.result.flipped.empty());
}

TEST(BetaSearchPlanar, ArapWarmStartsAndSharesTheAnalysis) {
  const Bar bar;
  PlanarDeformOptions options = planar("arap");
  options.iteration.iterations = 5;
  const PlanarBetaSearch found = deform_planar_auto_beta(bar.mesh, bar.handles, options);
  const BetaSearchResult& s = found.search;
  ASSERT_GE(s.trials.size(), 2u);
  // Trial 0: the ASAP start and the ARAP system (two analyses); the betas > 0 none.
  EXPECT_EQ(s.trials[0].analyses, 2);
  int positive_analyses = 0;
  for (size_t k = 1; k < s.trials.size(); ++k) {
    positive_analyses += s.trials[k].analyses;
    EXPECT_EQ(s.trials[k].factorizations, 1);
    EXPECT_EQ(s.trials[k].iterations, 5);
  }
  EXPECT_EQ(positive_analyses, 0);
  EXPECT_EQ(found.result.flipped.size(), static_cast<size_t>(s.trials[s.chosen_trial].flips));
}

TEST(BetaSearchPlanar, RefusesWhatItCannotSearch) {
  const Bar bar;
  PlanarDeformOptions options = planar("laplacian");
  EXPECT_THROW(deform_planar_auto_beta(bar.mesh, bar.handles, options), InvalidArgument);
  options = planar("asap");
  options.regularizer = Regularizer::tikhonov_u1;
  EXPECT_THROW(deform_planar_auto_beta(bar.mesh, bar.handles, options), InvalidArgument);
}

TEST(BetaSearchSurface, ArapPatchSharesOneAnalysisForBetaAboveZero) {
  const Mesh patch = curved_patch(8, 0.4);
  HandleSet hard, soft;
  hard.vertices = {0, 8};
  hard.positions.resize(2, 3);
  hard.positions << -1, -1, 0.8, 1, -1, 0.8;
  soft.vertices = {40};
  soft.positions.resize(1, 3);
  soft.positions << 0, 0, 3.0;  // pulled far out of the patch
  SurfaceDeformOptions options;
  options.iteration.iterations = 4;
  options.solver = parse_solver_config("ldlt");
  BetaSearchOptions search;
  search.beta_max = 0.3;
  search.tolerance = 0.05;
  const SurfaceBetaSearch found = deform_surface_auto_beta(patch, hard, soft, options, search);
  const BetaSearchResult& s = found.search;
  int positive_analyses = 0;
  for (const BetaTrial& t : s.trials) {
    if (t.beta > 0) positive_analyses += t.analyses;
    EXPECT_GE(t.max_distortion, 1.0);
  }
  EXPECT_EQ(positive_analyses, 0);
  EXPECT_EQ(s.trials.front().analyses, 1);
  const long flips = static_cast<long>(surface_flipped_triangles(patch, found.result.result.positions).size());
  EXPECT_EQ(flips, s.trials[s.chosen_trial].flips);
  EXPECT_EQ(s.outcome == BetaOutcome::flip_free, flips == 0);
}

TEST(BetaSearchParametrize, LscmEqualsAFreshRunAtTheChosenBeta) {
  const Mesh patch = curved_patch(8, 0.6);
  ParametrizeOptions options;
  options.solver = parse_solver_config("ldlt");
  const ParametrizeBetaSearch found = parametrize_auto_beta(patch, nullptr, options);
  options.norm.beta = found.search.beta;
  const ParametrizeResult fresh = parametrize(patch, nullptr, options);
  EXPECT_LT((fresh.uv - found.result.uv).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_EQ(found.search.distortion_metric, "conformal max");
  EXPECT_EQ(found.result.flipped.size(), fresh.flipped.size());
}

TEST(SurfaceDistortion, RigidMotionIsOneAndAStretchIsItsFactor) {
  const Mesh patch = curved_patch(5, 0.5);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::MatrixXd moved = (patch.vertices * R.transpose()).rowwise() + Eigen::RowVector3d(1, -2, 0.5);
  const PlanarDistortion rigid = surface_distortion(patch, moved);
  EXPECT_NEAR(rigid.isometric.max, 1.0, 1e-12);
  EXPECT_NEAR(rigid.conformal.min, 1.0, 1e-12);
  const PlanarDistortion scaled = surface_distortion(patch, 2.0 * moved);  // a similarity: conformal 1, isometric 2
  EXPECT_NEAR(scaled.isometric.min, 2.0, 1e-12);
  EXPECT_NEAR(scaled.conformal.max, 1.0, 1e-12);
  // On a planar mesh in z = 0 it agrees with planar_distortion.
  const Mesh grid = test::jittered_grid(4, 3);
  Mesh lifted = grid;
  lifted.vertices.conservativeResize(Eigen::NoChange, 3);
  lifted.vertices.col(2).setZero();
  Eigen::MatrixXd sheared = grid.vertices;
  sheared.col(0) += 0.4 * grid.vertices.col(1);
  Eigen::MatrixXd sheared3 = lifted.vertices;
  sheared3.leftCols(2) = sheared;
  const PlanarDistortion planar_d = planar_distortion(grid, sheared), surface_d = surface_distortion(lifted, sheared3);
  EXPECT_LT((planar_d.isometric_per_element - surface_d.isometric_per_element).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((planar_d.conformal_per_element - surface_d.conformal_per_element).cwiseAbs().maxCoeff(), 1e-12);
}

// --- the program ---

class CliBetaAuto : public ::testing::Test {
 protected:
  void SetUp() override {
    const Bar bar;
    mesh_ = test::temp_path("bar.obj");
    handles_ = test::temp_path("bar_handles.txt");
    out_ = test::temp_path("bar_out.obj");
    report_ = test::temp_path("bar_report.json");
    write_obj(mesh_, bar.mesh);
    write_handles(handles_, bar.handles);
  }
  std::string base() const { return "deform " + mesh_ + " --handles " + handles_ + " --out " + out_ + " "; }
  std::string mesh_, handles_, out_, report_;
};

TEST_F(CliBetaAuto, DeformReportsTheSearchAndItsRunFileRepeatsIt) {
  const CliRun run = run_cli(base() + "--energy larap --beta auto --solver ldlt --report " + report_);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("(beta auto: flip-free"), std::string::npos) << run.output;
  const Json report = read_json(report_);
  const Json& search = report["beta_search"];
  EXPECT_EQ(search["outcome"], "flip-free");
  EXPECT_EQ(report["beta"], search["beta"]);
  EXPECT_GT(report["beta"].get<double>(), 0.0);
  EXPECT_EQ(report["flips"], 0);
  EXPECT_EQ(search["analyses"], 1);
  EXPECT_EQ(search["factorizations"], search["trials"].size());
  EXPECT_EQ(search["trials"][0]["beta"], 0.0);
  EXPECT_GT(search["trials"][0]["flips"].get<int>(), 0);
  EXPECT_EQ(report["config"]["beta"], "auto");
  EXPECT_EQ(report["config"]["beta-max"], 0.9);
  const std::string mesh = read_text(out_);
  const std::string run_file = test::temp_path("run.json");
  std::filesystem::copy_file(report_, run_file, std::filesystem::copy_options::overwrite_existing);
  std::remove(out_.c_str());
  ASSERT_EQ(run_cli("deform --config " + run_file).exit_code, 0);
  EXPECT_EQ(read_text(out_), mesh);
}

TEST_F(CliBetaAuto, NumericBetaIsUnchangedAndTheSearchOptionsNeedAuto) {
  ASSERT_EQ(run_cli(base() + "--energy larap --beta 0.25 --report " + report_).exit_code, 0);
  const Json report = read_json(report_);
  EXPECT_EQ(report["beta"], 0.25);
  EXPECT_EQ(report["config"]["beta"], 0.25);
  EXPECT_FALSE(report.contains("beta_search"));
  EXPECT_FALSE(report["config"].contains("beta-max"));
  CliRun run = run_cli(base() + "--beta 0.2 --beta-max 0.5");
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.output.find("--beta-max does not apply without --beta auto"), std::string::npos) << run.output;
  run = run_cli(base() + "--beta often");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.output.find("needs a number or 'auto'"), std::string::npos) << run.output;
  run = run_cli(base() + "--beta auto --beta-max 1.5");
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.output.find("beta_max"), std::string::npos) << run.output;
  run = run_cli(base() + "--energy laplacian --beta auto");
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.output.find("not laplacian"), std::string::npos) << run.output;
}

TEST_F(CliBetaAuto, ParametrizeAndSurfaceDeformTakeAuto) {
  const std::string patch = test::temp_path("patch.obj"), hard = test::temp_path("hard.txt"), uv = test::temp_path("uv.obj");
  write_obj(patch, curved_patch(8, 0.4));
  CliRun run = run_cli("parametrize " + patch + " --method arap --iterations 3 --beta auto --out " + uv + " --report " + report_);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  Json report = read_json(report_);
  EXPECT_EQ(report["beta_search"]["distortion_metric"], "isometric max");
  EXPECT_EQ(report["config"]["beta"], "auto");
  std::ofstream(hard) << "0 -1 -1 0.8\n8 1 -1 0.8\n80 1 1 2.5\n";
  run = run_cli("deform " + patch + " --handles " + hard + " --energy arap --iterations 3 --beta auto --beta-max 0.4 --out " +
                test::temp_path("patch_out.obj") + " --report " + report_);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  report = read_json(report_);
  EXPECT_EQ(report["beta"], report["beta_search"]["beta"]);
  EXPECT_EQ(report["config"]["beta-max"], 0.4);
}

}  // namespace
}  // namespace sqe
