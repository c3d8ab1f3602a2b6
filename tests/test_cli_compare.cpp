// `sqe compare`: every method on one input, a table whose numbers agree with what the methods are
// (Ceres' ARAP optimum is where local/global ARAP converges at beta 0; the injective reference has
// no flips where ARAP folds), outputs written together, bad method lists refused before any work.
#include <filesystem>
#include <set>
#include <fstream>

#include "sqe/io/mesh_io.h"
#include "sqe/mesh_generators.h"
#include "test_cli_support.h"
#include "test_support.h"

namespace sqe {
namespace {

class CliCompare : public ::testing::Test {
 protected:
  void SetUp() override {
    mesh_ = test::temp_path("square.obj");
    handles_ = test::temp_path("dragged.txt");
    write_obj(mesh_, planar_grid(16, 16));
    // Left side held, the centre vertex dragged to (1.5, 0.5): local/global ARAP folds 8 triangles.
    std::ofstream handles(handles_);
    for (int j = 0; j <= 16; ++j) handles << j * 17 << " 0 " << j / 16.0 << "\n";
    handles << 8 * 17 + 8 << " 1.5 0.5\n";
  }
  std::string mesh_, handles_;
};

const Json* row_of(const Json& report, const std::string& method) {
  for (const Json& row : report["methods"])
    if (row["method"] == method) return &row;
  ADD_FAILURE() << "no row " << method;
  return nullptr;
}

TEST_F(CliCompare, TableAgreesWithWhatTheMethodsAre) {
  const std::string dir = test::temp_path("compare");
  std::filesystem::remove_all(dir);  // a folder of an earlier run would hold its files
  const CliRun run = run_cli("compare " + mesh_ + " --handles " + handles_ +
                             " --methods asap,asap:beta=0.4,arap:iterations=400,ceres-arap,ceres-injective --out-dir " + dir);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("ceres-injective"), std::string::npos) << run.output;
  // File names without ':' and '=' (Windows refuses both, shells quote '='); no other files.
  const std::set<std::string> expected = {"asap.obj",        "asap_beta0.4.obj",    "arap_iterations400.obj", "ceres-arap.obj",
                                          "ceres-injective.obj", "compare.json", "compare.png"};
  std::set<std::string> found;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) found.insert(entry.path().filename().string());
  EXPECT_EQ(found, expected);
  const Json report = read_json(dir + "/compare.json");
  EXPECT_EQ((*row_of(report, "asap:beta=0.4"))["file"], "asap_beta0.4.obj");
  const Json* arap = row_of(report, "arap:iterations=400");
  const Json* ceres = row_of(report, "ceres-arap");
  const Json* injective = row_of(report, "ceres-injective");
  const Json* asap = row_of(report, "asap");
  ASSERT_TRUE(arap && ceres && injective && asap);
  EXPECT_EQ((*ceres)["distance_to_ceres"], 0.0);
  // Local/global ARAP at beta 0 converges to the Ceres optimum of the same energy.
  EXPECT_LT((*arap)["distance_to_ceres"].get<double>(), 1e-3);
  EXPECT_NEAR((*arap)["E_arap"].get<double>(), (*ceres)["E_arap"].get<double>(), 1e-6 * (*ceres)["E_arap"].get<double>());
  // ARAP's own E_P at beta 0 is the nonlinear ARAP energy.
  EXPECT_NEAR((*arap)["E_P"].get<double>(), (*arap)["E_arap"].get<double>(), 1e-9);
  EXPECT_GE((*arap)["flips"].get<int>(), 8);
  EXPECT_EQ((*injective)["flips"], 0);
  EXPECT_TRUE((*injective)["E_symmetric_dirichlet"].is_number());
  EXPECT_TRUE((*arap)["E_symmetric_dirichlet"].is_null());  // inverted triangles: the barrier is infinite
  // The Ceres ARAP optimum is the lowest ARAP energy of all methods (up to its tolerance).
  for (const Json& row : report["methods"])
    EXPECT_GE(row["E_arap"].get<double>(), (*ceres)["E_arap"].get<double>() * (1 - 1e-9)) << row["method"];
  EXPECT_EQ(report["config"]["methods"], "asap,asap:beta=0.4,arap:iterations=400,ceres-arap,ceres-injective");
}

TEST_F(CliCompare, ParametrizationsOfADisk) {
  const std::string disk = test::temp_path("cap.obj"), report = test::temp_path("compare_uv.json");
  write_obj(disk, curved_patch(12, 0.8));
  const CliRun run = run_cli("compare " + disk + " --parametrize --methods lscm,arap:iterations=500,ceres-arap,ceres-injective,slim --report " +
                             report);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const Json table = read_json(report);
  EXPECT_EQ(table["parametrize"], true);
  const Json* lscm = row_of(table, "lscm");
  const Json* arap = row_of(table, "arap:iterations=500");
  const Json* ceres = row_of(table, "ceres-arap");
  const Json* injective = row_of(table, "ceres-injective");
  ASSERT_TRUE(lscm && arap && ceres && injective);
  EXPECT_LT((*ceres)["distance_to_ceres"].get<double>(), 1e-12);  // itself, up to the rigid alignment
  EXPECT_LT((*arap)["distance_to_ceres"].get<double>(), 1e-4);    // local/global converges there at beta 0
  EXPECT_NEAR((*arap)["E_arap"].get<double>(), (*ceres)["E_arap"].get<double>(), 1e-7 * (*ceres)["E_arap"].get<double>());
  EXPECT_GT((*lscm)["E_arap"].get<double>(), (*ceres)["E_arap"].get<double>());
  EXPECT_EQ((*injective)["flips"], 0);
  EXPECT_TRUE((*injective)["E_symmetric_dirichlet"].is_number());
  // SLIM and the Ceres injective reference (L-BFGS from another Tutte map) minimise the same
  // symmetric Dirichlet energy independently: the same minimum, no flips.
  const Json* slim = row_of(table, "slim");
  ASSERT_TRUE(slim);
  EXPECT_EQ((*slim)["flips"], 0);
  EXPECT_NEAR((*slim)["E_symmetric_dirichlet"].get<double>(), (*injective)["E_symmetric_dirichlet"].get<double>(),
              1e-6 * (*injective)["E_symmetric_dirichlet"].get<double>());
  const CliRun deformation_method = run_cli("compare " + disk + " --parametrize --methods asap");
  EXPECT_EQ(deformation_method.exit_code, 1);
  EXPECT_NE(deformation_method.output.find("method 'asap' is a deformation"), std::string::npos) << deformation_method.output;
}

// `sqe deform --reference ceres`: the gap of every local/global step to the Ceres optimum of the
// same energy; at beta 0 local/global converges to it, so the gaps fall to round-off.
TEST_F(CliCompare, DeformReportsTheGapOfEveryStepToTheCeresOptimum) {
  const std::string report = test::temp_path("gap.json"), out = test::temp_path("gap.obj");
  const CliRun run = run_cli("deform " + mesh_ + " --handles " + handles_ + " --energy arap --tolerance 1e-12 --max-iterations 2000 "
                             "--reference ceres --out " + out + " --report " + report);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const Json r = read_json(report);
  const Json& gap = r["reference"]["gap"];
  ASSERT_EQ(gap.size(), r["energy_history"].size());
  EXPECT_GT(gap.front().get<double>(), 0.1);  // the ASAP start is far from the optimum
  EXPECT_LT(std::abs(gap.back().get<double>()), 1e-8);
  for (size_t k = 1; k < gap.size(); ++k) EXPECT_LE(gap[k].get<double>(), gap[k - 1].get<double>() + 1e-12) << k;
  EXPECT_EQ(r["config"]["reference"], "ceres");
  const CliRun smoothed = run_cli("deform " + mesh_ + " --handles " + handles_ + " --energy arap --beta 0.2 --reference ceres --out " +
                                  out + " --report " + report);
  ASSERT_EQ(smoothed.exit_code, 0) << smoothed.output;
  const Json paper = read_json(report)["reference"];
  EXPECT_EQ(paper["objective"], "residual form");
  // Started from the run's result, Ceres finds the optimum of that basin: never above the run's end.
  EXPECT_GT(paper["from_result"]["gap"].back().get<double>(), -1e-9);
  EXPECT_EQ(paper["from_result"]["gap"].size(), paper["gap"].size());
  // The coupled run's reference is J with the rotations as unknowns; the run ends at a stationary
  // point of J, where Ceres started from it finds nothing lower.
  const CliRun coupled = run_cli("deform " + mesh_ + " --handles " + handles_ + " --energy arap --beta 0.2 --local-step coupled "
                                 "--sweeps 4 --tolerance 1e-13 --max-iterations 5000 --reference ceres --out " + out + " --report " + report);
  ASSERT_EQ(coupled.exit_code, 0) << coupled.output;
  const Json joint = read_json(report)["reference"];
  EXPECT_EQ(joint["objective"], "joint");
  EXPECT_LT(std::abs(joint["from_result"]["gap"].back().get<double>()), 1e-7);
  EXPECT_GT(joint["from_result"]["gap"].front().get<double>(), 0.01);  // the start is far from it
  for (const auto& [arguments, message] : std::vector<std::pair<std::string, std::string>>{
           {"--energy asap --reference ceres", "--reference does not apply to --energy asap"},
           {"--energy arap --reference exact", "unknown reference 'exact'; known references: ceres"}}) {
    const CliRun refused = run_cli("deform " + mesh_ + " --handles " + handles_ + " " + arguments + " --out " + out);
    EXPECT_EQ(refused.exit_code, 1) << arguments << "\n" << refused.output;
    EXPECT_NE(refused.output.find(message), std::string::npos) << refused.output;
  }
}

TEST_F(CliCompare, BadMethodListsAreRefusedBeforeAnyWork) {
  const std::string dir = test::temp_path("compare_bad");
  std::filesystem::remove_all(dir);
  struct Case {
    std::string methods, message;
  };
  const std::vector<Case> cases = {
      {"asap,bogus",
       "method 'bogus': unknown method 'bogus'; known methods: asap, larap, arap, poisson, laplacian, ceres-arap, ceres-injective, "
       "lscm, slim"},
      {"asap:beta=1", "method 'asap:beta=1': beta must be in [0, 1), got 1"},
      {"asap:beta=x", "method 'asap:beta=x': beta needs a finite number, got 'x'"},
      {"asap:iterations=3", "iterations does not apply to asap (a linear solve)"},
      {"ceres-injective:beta=0.2", "beta does not apply to ceres-injective"},
      {"arap:smooth=2", "unknown key 'smooth' (known: beta, iterations)"},
      {"arap,arap", "method 'arap' is given twice"},
      {"asap,,arap", "--methods: empty method"},
      {"arap:beta=0.2:beta=0.3", "method 'arap:beta=0.2:beta=0.3': 'beta' is given twice"},
      {"arap:beta=0.2,arap:beta=0.20", "method 'arap:beta=0.20' is given twice"},
      {"'arap,asap '", "method 'asap ': unknown method 'asap '"},
  };
  for (const Case& c : cases) {
    const CliRun run = run_cli("compare " + mesh_ + " --handles " + handles_ + " --methods " + c.methods + " --out-dir " + dir);
    EXPECT_EQ(run.exit_code, 1) << c.methods << "\n" << run.output;
    EXPECT_NE(run.output.find(c.message), std::string::npos) << c.methods << "\n" << run.output;
    EXPECT_FALSE(std::filesystem::exists(dir)) << c.methods;  // not even the folder is made
  }
  // A figure wider than a PNG may be is refused before the methods run; the folders it made go.
  std::string many = "asap";
  for (int k = 1; k < 80; ++k) many += ",asap:beta=0." + std::to_string(100 + k).substr(1);
  const CliRun wide = run_cli("compare " + mesh_ + " --handles " + handles_ + " --methods " + many + " --out-dir " + dir + "/a/b");
  EXPECT_EQ(wide.exit_code, 1) << wide.output.substr(0, 2000);
  EXPECT_NE(wide.output.find("compare.png: 80 panels make a figure"), std::string::npos) << wide.output.substr(0, 2000);
  EXPECT_FALSE(std::filesystem::exists(dir));
  const CliRun unreadable = run_cli("compare " + test::temp_path("none.obj") + " --handles " + handles_ + " --out-dir " + dir + "/a/b");
  EXPECT_EQ(unreadable.exit_code, 1) << unreadable.output;
  EXPECT_FALSE(std::filesystem::exists(dir));
}

TEST_F(CliCompare, TheTimeLimitStopsALongMethodAndWritesNothing) {
  const std::string dir = test::temp_path("compare_limited");
  std::filesystem::remove_all(dir);
  const CliRun run = run_cli("compare " + mesh_ + " --handles " + handles_ +
                             " --methods asap,arap:iterations=1000000 --time-limit 0.3 --out-dir " + dir);
  EXPECT_EQ(run.exit_code, 1) << run.output;
  EXPECT_NE(run.output.find("time limit of 0.3 s reached (--time-limit) in arap:iterations=1000000 step"),
            std::string::npos)
      << run.output;
  EXPECT_FALSE(std::filesystem::exists(dir));
}

}  // namespace
}  // namespace sqe
