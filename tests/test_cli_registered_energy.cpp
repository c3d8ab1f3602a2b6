// A program that links the library, registers its own energy and calls sqe::cli::run
// (examples/custom_energy_cli.cpp) gets every command for it: deform, compare, --beta auto,
// --reference ceres and `energies`, with its options checked against their ranges.
#include <fstream>

#include "sqe/io/mesh_io.h"
#include "sqe/mesh_generators.h"
#include "test_cli_support.h"
#include "test_support.h"

namespace sqe {
namespace {

/// Runs the example program with `arguments`; stdout and stderr together.
CliRun run_example(const std::string& arguments) { return run_program(SQE_CUSTOM_ENERGY_CLI_PATH, arguments); }

class RegisteredEnergyCli : public ::testing::Test {
 protected:
  void SetUp() override {
    mesh_ = test::temp_path("registered_bar.obj");
    handles_ = test::temp_path("registered_bar_handles.txt");
    write_obj(mesh_, planar_grid(16, 4, 4.0, 1.0));
    // The left end held, the right end's corners pulled right and up.
    std::ofstream handles(handles_);
    handles << "0 0 0\n" << 4 * 17 << " 0 1\n" << 16 << " 4.5 0.5\n" << 4 * 17 + 16 << " 4.5 1.5\n";
  }
  /// `deform` with `options` into a report; the report (null and a failure when the run fails).
  Json deform(const std::string& options, const std::string& name) {
    const std::string report = test::temp_path(name + ".json");
    const CliRun run = run_example("deform " + mesh_ + " --handles " + handles_ + " " + options + " --out " +
                                   test::temp_path(name + ".obj") + " --report " + report);
    EXPECT_EQ(run.exit_code, 0) << run.output;
    return run.exit_code == 0 ? read_json(report) : Json();
  }
  std::string mesh_, handles_;
};

TEST_F(RegisteredEnergyCli, EnergiesListsItWithItsOptionAndReference) {
  const CliRun run = run_example("energies");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("uniform-scale    planar   per-element  linear"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("option scale: the growth factor s, a number in [0.1, 10], default 1"), std::string::npos)
      << run.output;
  EXPECT_NE(run.output.find("arap-spokes      surface  per-element  local-global"), std::string::npos) << run.output;
  const CliRun help = run_example("deform --help");
  EXPECT_NE(help.output.find("planar asap|larap|arap|poisson|laplacian|uniform-scale"), std::string::npos) << help.output;
}

TEST_F(RegisteredEnergyCli, DeformTakesItByNameWithItsOptions) {
  const Json poisson = deform("--energy poisson --beta 0.2", "registered_poisson");
  const Json unit = deform("--energy uniform-scale --beta 0.2", "registered_unit");
  const Json grown = deform("--energy uniform-scale:scale=2 --beta 0.2", "registered_grown");
  ASSERT_FALSE(poisson.is_null() || unit.is_null() || grown.is_null());
  // s = 1 fits the rest pose's gradients: Poisson's problem, so the same optimum.
  EXPECT_NEAR(unit["E_P"].get<double>(), poisson["E_P"].get<double>(), 1e-10 * poisson["E_P"].get<double>());
  EXPECT_EQ(grown["energy"], "uniform-scale:scale=2");
  EXPECT_EQ(grown["config"]["energy"], "uniform-scale:scale=2");
  EXPECT_NE(grown["E_P"], unit["E_P"]);
  EXPECT_FALSE(grown.contains("init"));  // a linear energy: no start, no iteration

  const CliRun out_of_range = run_example("deform " + mesh_ + " --handles " + handles_ +
                                          " --energy uniform-scale:scale=20 --out " + test::temp_path("never.obj"));
  EXPECT_EQ(out_of_range.exit_code, 1);
  EXPECT_NE(out_of_range.output.find("energy 'uniform-scale': scale must be in [0.1, 10], got 20"), std::string::npos)
      << out_of_range.output;
  const CliRun unknown_key = run_example("deform " + mesh_ + " --handles " + handles_ +
                                         " --energy uniform-scale:size=2 --out " + test::temp_path("never.obj"));
  EXPECT_EQ(unknown_key.exit_code, 1);
  EXPECT_NE(unknown_key.output.find("energy 'uniform-scale' has no option 'size'; its options: scale"), std::string::npos)
      << unknown_key.output;
  const std::string sphere = test::temp_path("registered_sphere.obj");
  write_obj(sphere, uv_sphere(4, 8));
  const CliRun surface = run_example("deform " + sphere + " --handles " + handles_ + " --energy uniform-scale --out " +
                                     test::temp_path("never.obj"));
  EXPECT_EQ(surface.exit_code, 1);
  EXPECT_NE(surface.output.find("energy 'uniform-scale' is for planar meshes, not surface meshes; surface meshes take: "
                                "arap, arap-spokes, laplacian"),
            std::string::npos)
      << surface.output;
}

TEST_F(RegisteredEnergyCli, BetaAutoAndTheCeresReferenceComeWithIt) {
  const Json searched = deform("--energy uniform-scale:scale=1.5 --beta auto", "registered_auto");
  ASSERT_FALSE(searched.is_null());
  ASSERT_TRUE(searched.contains("beta_search"));
  EXPECT_GE(searched["beta_search"]["trials"].size(), 1u);
  EXPECT_EQ(searched["beta"], searched["beta_search"]["beta"]);
  // The residual is exact: Ceres minimises the same quadratic, so the linear solve's gap is ~0.
  const Json referenced = deform("--energy uniform-scale:scale=1.5 --beta 0.3 --reference ceres", "registered_ceres");
  ASSERT_FALSE(referenced.is_null());
  ASSERT_EQ(referenced["reference"]["gap"].size(), 1u);
  EXPECT_NEAR(referenced["reference"]["gap"][0].get<double>(), 0.0, 1e-8);
}

TEST_F(RegisteredEnergyCli, CompareRunsItBesideTheBuiltins) {
  const std::string report = test::temp_path("registered_compare.json");
  const CliRun run = run_example("compare " + mesh_ + " --handles " + handles_ +
                                 " --methods asap,uniform-scale,uniform-scale:scale=1.5:beta=0.2 --report " + report);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const Json table = read_json(report);
  ASSERT_EQ(table["methods"].size(), 3u);
  EXPECT_EQ(table["methods"][2]["method"], "uniform-scale:scale=1.5:beta=0.2");
  EXPECT_EQ(table["methods"][2]["beta"], 0.2);
  EXPECT_NE(table["methods"][1]["E_P"], table["methods"][2]["E_P"]);
  const CliRun bad = run_example("compare " + mesh_ + " --handles " + handles_ + " --methods uniform-scale:scale=0");
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.output.find("method 'uniform-scale:scale=0': energy 'uniform-scale': scale must be in [0.1, 10], got 0"),
            std::string::npos)
      << bad.output;
}

}  // namespace
}  // namespace sqe
