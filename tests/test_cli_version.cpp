// `sqe --version` and the "version" key that starts every report.
#include <fstream>
#include <regex>

#include "sqe/io/mesh_io.h"
#include "test_cli_support.h"
#include "test_support.h"

namespace sqe {
namespace {

TEST(CliVersion, PrintsTheProjectVersionAndMaybeTheGitRevision) {
  const CliRun run = run_cli("--version");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  std::smatch match;
  ASSERT_TRUE(std::regex_match(run.output, match, std::regex("sqe ([0-9]+\\.[0-9]+\\.[0-9]+)( \\(git [^ ()]+\\))?\n")))
      << run.output;
  EXPECT_EQ(match[1].str(), SQE_PROJECT_VERSION);
}

TEST(CliVersion, EveryReportStartsWithIt) {
  const std::string mesh = test::temp_path("version_grid.obj");
  const std::string handles = test::temp_path("version_handles.txt");
  const std::string out = test::temp_path("version_out.obj");
  write_obj(mesh, planar_grid(4, 2, 2.0, 1.0));
  std::ofstream(handles) << "0 0 0\n14 2 1.5\n";
  for (const std::string& command :
       {"deform " + mesh + " --handles " + handles + " --out " + out + " --report ", "check " + mesh + " --report "}) {
    const std::string report = test::temp_path("version_report.json");
    std::remove(report.c_str());
    const CliRun run = run_cli(command + report);
    ASSERT_EQ(run.exit_code, 0) << command << "\n" << run.output;
    const Json parsed = Json::parse(read_text(report));
    ASSERT_FALSE(parsed.empty());
    EXPECT_EQ(parsed.begin().key(), "version") << command;
    EXPECT_EQ(parsed["version"], SQE_PROJECT_VERSION) << command;
  }
}

}  // namespace
}  // namespace sqe
