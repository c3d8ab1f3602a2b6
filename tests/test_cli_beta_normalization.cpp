// --beta-normalization on the command line: reported by deform, parametrize and flow, refused
// with --scale-invariant and when unknown.
#include <filesystem>
#include <fstream>
#include <string>

#include "sqe/io/mesh_io.h"
#include "sqe/mesh_generators.h"
#include "test_cli_support.h"
#include "test_support.h"

namespace sqe {
namespace {

TEST(BetaNormalization, CliOptionIsReported) {
  const std::string mesh = test::temp_path("betanorm_grid.obj"), handles = test::temp_path("betanorm_handles.txt"),
                    out = test::temp_path("betanorm_out.obj"), report = test::temp_path("betanorm_report.json");
  write_obj(mesh, planar_grid(10, 4, 5.0, 2.0));
  std::ofstream(handles) << "0 0 0\n44 0 2\n10 4 1.5\n54 3 3\n";
  const std::string base = "deform " + mesh + " --handles " + handles + " --out " + out + " --beta 0.2 --report " + report;
  struct Case {
    std::string flags, normalization;
    bool scale_invariant;
  };
  for (const Case& c : {Case{"", "paper", false}, Case{" --scale-invariant", "scale", true},
                        Case{" --beta-normalization scale", "scale", true}, Case{" --beta-normalization gradient", "gradient", false},
                        Case{" --energy arap --iterations 2 --beta-normalization gradient", "gradient", false}}) {
    const CliRun run = run_cli(base + c.flags);
    ASSERT_EQ(run.exit_code, 0) << c.flags << ": " << run.output;
    const Json json = read_json(report);
    EXPECT_EQ(json["beta_normalization"], c.normalization) << c.flags;
    EXPECT_EQ(json["scale_invariant"], c.scale_invariant) << c.flags;
  }
  const CliRun both = run_cli(base + " --scale-invariant --beta-normalization gradient");
  EXPECT_EQ(both.exit_code, 1);
  EXPECT_NE(both.output.find("cannot be combined with --beta-normalization gradient"), std::string::npos) << both.output;
  const CliRun unknown = run_cli(base + " --beta-normalization unit");
  EXPECT_EQ(unknown.exit_code, 1);
  EXPECT_NE(unknown.output.find("unknown beta normalisation 'unit'; known beta normalisations: paper, scale, gradient"),
            std::string::npos)
      << unknown.output;

  const std::string patch = test::temp_path("betanorm_patch.obj"), uv = test::temp_path("betanorm_uv.obj");
  write_obj(patch, curved_patch(6, 0.3));
  const CliRun param = run_cli("parametrize " + patch + " --method lscm --beta 0.2 --beta-normalization gradient --out " + uv +
                               " --report " + report);
  ASSERT_EQ(param.exit_code, 0) << param.output;
  EXPECT_EQ(read_json(report)["beta_normalization"], "gradient");

  const std::string paths = test::temp_path("betanorm_paths.txt"), dir = test::temp_path("betanorm_flow");
  std::ofstream(paths) << "rigid 0,36 angle 0\n1 44 5 3\n1 8 5 -1\n";
  write_obj(mesh, planar_grid(8, 4, 4.0, 2.0));
  std::filesystem::remove_all(dir);
  const CliRun flow = run_cli("flow " + mesh + " --paths " + paths + " --steps 2 --beta 0.2 --beta-normalization gradient --out-dir " + dir);
  ASSERT_EQ(flow.exit_code, 0) << flow.output;
  EXPECT_EQ(read_json(dir + "/report.json")["beta_normalization"], "gradient");
  const CliRun flow_default = run_cli("flow " + mesh + " --paths " + paths + " --steps 2 --out-dir " + dir);
  ASSERT_EQ(flow_default.exit_code, 0) << flow_default.output;
  EXPECT_EQ(read_json(dir + "/report.json")["beta_normalization"], "paper");
}

}  // namespace
}  // namespace sqe
