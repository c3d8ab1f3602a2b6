// `sqe edit` through the program: what it refuses before it serves (exit codes and messages);
// the page itself is tested in a browser (tests/node/editor_browser_test.mjs).
#include <fstream>

#include "sqe/io/mesh_io.h"
#include "test_cli_support.h"
#include "test_support.h"

namespace sqe {
namespace {

TEST(CliEdit, RefusesBadInputBeforeItServes) {
  const std::string mesh = test::temp_path("edit_grid.obj"), handles = test::temp_path("edit_handles.txt");
  write_mesh(mesh, planar_grid(6, 3));
  const CliRun missing = run_cli("edit " + test::temp_path("no_such_mesh.obj"));
  EXPECT_EQ(missing.exit_code, 1) << missing.output;
  EXPECT_NE(missing.output.find("no_such_mesh.obj"), std::string::npos) << missing.output;
  const CliRun port = run_cli("edit " + mesh + " --port 70000");
  EXPECT_EQ(port.exit_code, 2) << port.output;
  const CliRun folder = run_cli("edit " + mesh + " --save-dir " + test::temp_path("no_such_folder"));
  EXPECT_EQ(folder.exit_code, 1) << folder.output;
  EXPECT_NE(folder.output.find("is not a folder"), std::string::npos) << folder.output;
  const CliRun energy = run_cli("edit " + mesh + " --energy no-such-energy");
  EXPECT_EQ(energy.exit_code, 1) << energy.output;
  EXPECT_NE(energy.output.find("asap"), std::string::npos) << energy.output;  // names the known ones
  const CliRun beta = run_cli("edit " + mesh + " --beta 1");
  EXPECT_EQ(beta.exit_code, 1) << beta.output;
  EXPECT_NE(beta.output.find("beta"), std::string::npos) << beta.output;
  std::ofstream(handles) << "fixed box 0 0\n";
  const CliRun regions = run_cli("edit " + mesh + " --handles " + handles);
  EXPECT_EQ(regions.exit_code, 1) << regions.output;
  EXPECT_NE(regions.output.find(handles + ":1"), std::string::npos) << regions.output;
  const CliRun host = run_cli("edit " + mesh + " --host 203.0.113.7");  // not an address of this machine
  EXPECT_EQ(host.exit_code, 1) << host.output;
  EXPECT_NE(host.output.find("cannot listen on 203.0.113.7"), std::string::npos) << host.output;
}

}  // namespace
}  // namespace sqe
