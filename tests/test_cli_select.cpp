// `sqe select` and region handle files through the program: the explicit list select
// writes drives `sqe deform` to the same result, bit for bit, as the region file itself.
#include <fstream>
#include <sstream>

#include "sqe/io/handles_io.h"
#include "sqe/io/mesh_io.h"
#include "test_cli_support.h"
#include "test_support.h"

namespace sqe {
namespace {

std::string file_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Deforms `mesh` once with the region file `lines` and once with the explicit list `sqe select`
/// writes for each of its lines (concatenated); the two outputs must be the same bytes.
void expect_same_deformation(const std::string& mesh, const std::vector<std::string>& lines, const std::string& out_ext,
                             const std::string& extra) {
  const std::string regions = test::temp_path("select_regions.txt"), listed = test::temp_path("select_listed.txt"),
                    part = test::temp_path("select_part.txt"), a = test::temp_path("select_a" + out_ext),
                    b = test::temp_path("select_b" + out_ext);
  std::string region_text, listed_text;
  for (const std::string& line : lines) {
    region_text += line + "\n";
    const CliRun run = run_cli("select " + mesh + " " + line + " --out " + part);
    ASSERT_EQ(run.exit_code, 0) << run.output;
    listed_text += file_text(part);
  }
  std::ofstream(regions) << region_text;
  std::ofstream(listed) << listed_text;
  const CliRun by_region = run_cli("deform " + mesh + " --handles " + regions + " --out " + a + " " + extra);
  ASSERT_EQ(by_region.exit_code, 0) << by_region.output;
  const CliRun by_list = run_cli("deform " + mesh + " --handles " + listed + " --out " + b + " " + extra);
  ASSERT_EQ(by_list.exit_code, 0) << by_list.output;
  const std::string result = file_text(a);
  EXPECT_GT(result.size(), 100u);
  EXPECT_EQ(without_run_id(result), without_run_id(file_text(b)));  // other handle files: other runs
  EXPECT_NE(result, file_text(mesh));  // something moved
}

TEST(CliSelect, CountsAndWritesTheExplicitList) {
  const std::string mesh = test::temp_path("select_grid.obj"), out = test::temp_path("select_out.txt");
  write_mesh(mesh, planar_grid(4, 4));
  const CliRun run = run_cli("select " + mesh + " moved box 0.9 0 1 1 rotate 90 about 0.5 0.5 --out " + out);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find(": 5 of 25 vertices selected, written to " + out), std::string::npos) << run.output;
  const HandleSet h = read_handles(out, 25, 2);
  EXPECT_EQ(h.vertices, (std::vector<Index>{4, 9, 14, 19, 24}));
  EXPECT_EQ(h.positions(1, 0), 0.75);
  EXPECT_EQ(h.positions(1, 1), 1.0);
  // Negative numbers are values, not options.
  const CliRun negative = run_cli("select " + mesh + " moved box -1 -1 0.1 2 translate -1 -0.5 --out " + out);
  ASSERT_EQ(negative.exit_code, 0) << negative.output;
  EXPECT_EQ(read_handles(out, 25, 2).positions.row(0), Eigen::RowVector2d(-1, -0.5));
}

TEST(CliSelect, SpecFileConvertsAWholeHandleFile) {
  const std::string mesh = test::temp_path("select_grid3.obj"), out = test::temp_path("select_out3.txt"),
                    spec = test::temp_path("select_spec3.txt"), report = test::temp_path("select_report3.json");
  write_mesh(mesh, planar_grid(4, 4));
  std::ofstream(spec) << "roi box 0.2 0 0.8 1   # columns 0 and 4 stay\nmoved box 0.5 0.5 0.5 0.5 translate 0 0.125\n";
  const CliRun run = run_cli("select " + mesh + " --spec-file " + spec + " --out " + out + " --report " + report);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find(": 11 of 25 vertices selected"), std::string::npos) << run.output;
  const Json r = read_json(report);
  EXPECT_EQ(r["selected"], 11);
  EXPECT_EQ(r["vertices"], 25);
  const HandleSet h = read_handles(out, 25, 2);
  ASSERT_EQ(h.vertices.size(), 11u);
  EXPECT_EQ(h.vertices.back(), 12);
  EXPECT_EQ(h.positions.row(10), Eigen::RowVector2d(0.5, 0.625));
  EXPECT_EQ(run_cli("select " + mesh + " fixed boundary --spec-file " + spec + " --out " + out).exit_code, 2);
}

TEST(CliSelect, ErrorsNameTheSpec) {
  const std::string mesh = test::temp_path("select_grid2.obj"), out = test::temp_path("select_out2.txt");
  write_mesh(mesh, planar_grid(4, 4));
  const CliRun empty = run_cli("select " + mesh + " fixed box 0.3 0.3 0.4 0.4 --out " + out);
  EXPECT_EQ(empty.exit_code, 1);
  EXPECT_NE(empty.output.find("SPEC 'fixed box 0.3 0.3 0.4 0.4':1: region 'box 0.3 0.3 0.4 0.4' selects no vertex"),
            std::string::npos)
      << empty.output;
  const CliRun none = run_cli("select " + mesh + " --out " + out);
  EXPECT_EQ(none.exit_code, 2) << none.output;
  const std::string bad = test::temp_path("select_bad_regions.txt");
  std::ofstream(bad) << "fixed boundary\nmoved box 0 0 1 0 translate 1 1\n";
  const CliRun deform = run_cli("deform " + mesh + " --handles " + bad + " --out " + test::temp_path("select_bad.obj"));
  EXPECT_EQ(deform.exit_code, 1);
  EXPECT_NE(deform.output.find(bad + ":2: conflicting constraints: vertex 0 is already constrained on line 1"),
            std::string::npos)
      << deform.output;
}

TEST(CliSelect, PlanarDeformationByRegionEqualsTheSelectedList) {
  const std::string mesh = test::temp_path("select_bar.obj");
  write_mesh(mesh, planar_grid(8, 4, 4.0, 2.0));
  expect_same_deformation(mesh, {"fixed box 0 0 0 2", "moved box 4 0 4 2 rotate 30 about 4 1"}, ".obj",
                          "--energy arap --iterations 5");
}

TEST(CliSelect, TetDeformationByRegionEqualsTheSelectedList) {
  const std::string mesh = test::temp_path("select_box.mesh");
  write_mesh(mesh, tet_box(3, 2, 2, 3.0, 1.0, 1.0));
  expect_same_deformation(mesh, {"fixed box 0 0 0 0 1 1", "moved box 3 0 0 3 1 1 rotate 20 axis 1 0 0 about 3 0.5 0.5"},
                          ".mesh", "--energy arap --iterations 3");
}

TEST(CliSelect, SurfaceDeformationWithTheBoundaryFixed) {
  const std::string mesh = test::temp_path("select_patch.obj");
  write_mesh(mesh, curved_patch(6, 0.3));
  expect_same_deformation(mesh, {"fixed boundary loop 0", "moved sphere 0 0 0 0.2 translate 0 0 0.3"}, ".obj",
                          "--energy arap --iterations 3");
}

}  // namespace
}  // namespace sqe
