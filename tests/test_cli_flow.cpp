// `sqe flow`: the frames, the collection and the report of a planar and a tet run, the run
// repeated from its report, and a bad path file that writes nothing.
#include <filesystem>
#include <fstream>
#include <string>

#include "sqe/io/mesh_io.h"
#include "sqe/mesh_generators.h"
#include "test_cli_support.h"
#include "test_support.h"

namespace sqe {
namespace {

TEST(FlowCli, WritesFramesCollectionAndReport) {
  const std::string mesh = test::temp_path("grid.obj");
  write_obj(mesh, planar_grid(8, 4, 4.0, 2.0));
  const std::string paths = test::temp_path("paths.txt");
  std::ofstream(paths) << "rigid 0,36 angle 0\n1 44 5 3\n1 8 5 -1\n";  // left corners fixed, right ones pulled
  const std::string dir = test::temp_path("out");
  std::filesystem::remove_all(dir);
  const CliRun run = run_cli("flow " + mesh + " --paths " + paths + " --steps 4 --integrator rk4 --beta 0.3 --solver ldlt --out-dir " + dir);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("analyses=1 factorizations=16"), std::string::npos) << run.output;
  for (int f = 0; f <= 4; ++f)
    for (const char* ext : {".obj", ".vtu"}) {
      const std::string frame = dir + "/frame_000" + std::to_string(f) + ext;
      EXPECT_TRUE(std::filesystem::exists(frame)) << frame;
    }
  EXPECT_TRUE(std::filesystem::exists(dir + "/final.obj"));
  const std::string pvd = read_text(dir + "/flow.pvd");
  EXPECT_NE(pvd.find("<DataSet timestep=\"1\" part=\"0\" file=\"frame_0004.vtu\"/>"), std::string::npos) << pvd;
  const Json report = read_json(dir + "/report.json");
  ASSERT_EQ(report["per_step"].size(), 4u);
  EXPECT_EQ(report["per_step"][3]["factorizations"], 16);
  EXPECT_EQ(report["analyses"], 1);
  EXPECT_EQ(report["max_handle_error"], 0.0);
  // The final frame has the handles on their targets.
  const Mesh final_mesh = read_mesh(dir + "/final.obj").mesh;
  EXPECT_LT((final_mesh.vertices.row(44).head(2) - Eigen::RowVector2d(5, 3)).norm(), 1e-12);
  // The run repeats from its report's config.
  EXPECT_EQ(run_cli("flow --config " + dir + "/report.json").exit_code, 0);
}

TEST(FlowCli, TetMeshWritesVtkFramesWithCellFields) {
  const std::string mesh = test::temp_path("box.mesh");
  write_medit(mesh, tet_box(2, 2, 2));
  const std::string paths = test::temp_path("paths.txt");
  // Bottom face (vertices 0-8) fixed, top face (18-26) twisted 30 degrees about the vertical axis.
  std::ofstream(paths) << "rigid 0-8 angle 0\nrigid 18-26 angle 30 axis 0 0 1 about 0.5 0.5 1\n";
  const std::string dir = test::temp_path("out");
  std::filesystem::remove_all(dir);
  const CliRun run =
      run_cli("flow " + mesh + " --paths " + paths + " --steps 4 --frames 2 --integrator euler --beta 0.2 --png --out-dir " + dir);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_GT(std::filesystem::file_size(dir + "/flow.png"), 2000u);  // rest + 4 frames, the boundary shaded
  for (const char* name : {"frame_0000.vtk", "frame_0002.vtk", "frame_0004.vtk", "frame_0004.vtu", "final.vtk"})
    EXPECT_TRUE(std::filesystem::exists(dir + "/" + name)) << name;
  EXPECT_FALSE(std::filesystem::exists(dir + "/frame_0001.vtk"));
  const std::string vtk = read_text(dir + "/final.vtk");
  EXPECT_NE(vtk.find("CELL_DATA 48"), std::string::npos);
  EXPECT_NE(vtk.find("SCALARS isometric double 1"), std::string::npos);
  const Json report = read_json(dir + "/report.json");
  EXPECT_EQ(report["element_type"], "tetrahedra");
  EXPECT_EQ(report["factorizations"], 4);
  EXPECT_EQ(report["analyses"], 1);
  EXPECT_EQ(report["frames"].size(), 3u);
  EXPECT_GT(report["isometric"]["max"].get<double>(), 1.0);  // a twist is not an isometry
}

TEST(FlowCli, BadPathFileWritesNothing) {
  const std::string mesh = test::temp_path("grid.obj");
  write_obj(mesh, planar_grid(4, 2));
  const std::string paths = test::temp_path("paths.txt");
  std::ofstream(paths) << "1 0 0 0\n1 14 1 1.5 extra\n";
  const std::string dir = test::temp_path("out");
  std::filesystem::remove_all(dir);
  const CliRun run = run_cli("flow " + mesh + " --paths " + paths + " --steps 3 --out-dir " + dir);
  EXPECT_EQ(run.exit_code, 1) << run.output;
  EXPECT_NE(run.output.find(paths + ":2: expected 'time index x y'"), std::string::npos) << run.output;
  EXPECT_FALSE(std::filesystem::exists(dir)) << "the run created " << dir;
  // An existing folder is left as it was.
  std::filesystem::create_directories(dir);
  EXPECT_EQ(run_cli("flow " + mesh + " --paths " + paths + " --steps 3 --out-dir " + dir).exit_code, 1);
  EXPECT_TRUE(std::filesystem::is_empty(dir));
}

}  // namespace
}  // namespace sqe
