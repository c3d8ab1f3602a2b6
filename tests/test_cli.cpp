// The sqe program's contract: outputs and report on success; a clear message, exit code 1 and no
// output file on bad input or a failed solve; exit code 2 on usage errors.
#include <array>
#include <cstdio>
#include <fstream>

#include "sqe/io/handles_io.h"
#include "sqe/io/mesh_io.h"
#include "test_support.h"

namespace sqe {
namespace {

struct CliRun {
  int exit_code;
  std::string output;  // stdout and stderr
};

CliRun run_cli(const std::string& arguments) {
  const std::string command = std::string(SQE_CLI_PATH) + " " + arguments + " 2>&1";
  CliRun run{-1, ""};
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return run;
  std::array<char, 4096> buffer;
  size_t n;
  while ((n = fread(buffer.data(), 1, buffer.size(), pipe)) > 0) run.output.append(buffer.data(), n);
  const int status = pclose(pipe);
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return run;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    mesh_ = test::temp_path("cli_grid.obj");
    handles_ = test::temp_path("cli_handles.txt");
    out_ = test::temp_path("cli_out.obj");
    report_ = test::temp_path("cli_report.json");
    write_obj(mesh_, planar_grid(10, 4, 5.0, 2.0));
    std::ofstream(handles_) << "# corners\n0 0 0\n44 0 2\n10 4 1.5   # moved\n54 3 3\n";
    std::remove(out_.c_str());
    std::remove(report_.c_str());
  }
  std::string base() const { return "deform " + mesh_ + " --handles " + handles_ + " --out " + out_ + " "; }
  std::string mesh_, handles_, out_, report_;
};

TEST_F(Cli, DeformWritesMeshAndReport) {
  const CliRun run = run_cli(base() + "--energy asap --beta 0.2 --solver cholmod --threads 1 --report " + report_);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const Mesh out = read_mesh(out_).mesh;
  EXPECT_EQ(out.vertex_count(), 55);
  EXPECT_NEAR(out.vertices(10, 0), 4.0, 1e-12);  // the handle is interpolated
  EXPECT_NEAR(out.vertices(10, 1), 1.5, 1e-12);
  const std::string report = read_text(report_);
  for (const char* key : {"\"E_P\": ", "\"E_R\": ", "\"flips\": 0", "\"flipped\": []", "\"vertices\": 55",
                          "\"triangles\": 80", "\"solver\": \"cholmod\"", "\"threads\": 1", "\"assembly\": ",
                          "\"factorization\": ", "\"solve\": ", "\"beta\": 0.2"})
    EXPECT_NE(report.find(key), std::string::npos) << key << " missing in " << report;
}

TEST_F(Cli, ArapWithFigureAndTikhonovReport) {
  const std::string png = test::temp_path("cli_arap.png");
  std::remove(png.c_str());
  const CliRun run = run_cli(base() + "--energy arap --beta 0.3 --iterations 7 --init larap --png " + png +
                             " --report " + report_);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_TRUE(std::filesystem::exists(png));
  const std::string report = read_text(report_);
  for (const char* key : {"\"iterations\": 7", "\"energy_history\": [", "\"distortion\": {\"conformal\": {\"min\": ",
                          "\"isometric\": {", "\"init\": \"larap\"", "\"factorizations\": 1", "\"element_energy\": [",
                          "\"max_handle_residual\": "})
    EXPECT_NE(report.find(key), std::string::npos) << key << " missing in " << report;
  const CliRun tikhonov = run_cli(base() + "--beta 0.25 --regularizer tikhonov-d1 --report " + report_);
  ASSERT_EQ(tikhonov.exit_code, 0) << tikhonov.output;
  EXPECT_NE(read_text(report_).find("\"regularizer\": \"tikhonov-d1\""), std::string::npos);
  const CliRun bad = run_cli(base() + "--regularizer smooth");
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.output.find("unknown regularizer 'smooth'"), std::string::npos) << bad.output;
}

TEST_F(Cli, RenderDrawsSeveralResults) {
  ASSERT_EQ(run_cli(base() + "--beta 0").exit_code, 0);
  const std::string second = test::temp_path("cli_out2.obj"), png = test::temp_path("cli_render.png");
  ASSERT_EQ(run_cli("deform " + mesh_ + " --handles " + handles_ + " --out " + second + " --beta 0.4").exit_code, 0);
  const CliRun run = run_cli("render " + png + " --rest " + mesh_ + " --handles " + handles_ + " " + out_ + " " + second +
                             " --titles a,b");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("2 panels"), std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(png));
  EXPECT_EQ(run_cli("render " + png + " --rest " + mesh_ + " " + handles_).exit_code, 1);  // not a mesh
}

TEST_F(Cli, ParametrizeWritesUvsAndRefusesNonDisks) {
  const std::string patch = test::temp_path("cli_patch.obj"), sphere = test::temp_path("cli_sphere.obj"),
                    torus_path = test::temp_path("cli_torus.obj"), png = test::temp_path("cli_uv.png");
  write_obj(patch, curved_patch(8, 0.4));
  write_obj(sphere, uv_sphere(6, 10));
  write_obj(torus_path, torus(12, 8));
  const CliRun lscm = run_cli("parametrize " + patch + " --method arap --iterations 5 --beta 0.2 --out " + out_ +
                              " --report " + report_ + " --png " + png);
  ASSERT_EQ(lscm.exit_code, 0) << lscm.output;
  const Mesh back = read_mesh(out_).mesh;
  EXPECT_EQ(back.uv.rows(), 81);
  EXPECT_TRUE(std::filesystem::exists(png));
  const std::string report = read_text(report_);
  for (const char* key : {"\"method\": \"arap\"", "\"flips\": 0", "\"area\": {\"min\": ", "\"pins\": [",
                          "\"energy_history\": [", "\"iterations\": 5"})
    EXPECT_NE(report.find(key), std::string::npos) << key << " missing in " << report;
  std::remove(out_.c_str());
  const CliRun closed = run_cli("parametrize " + sphere + " --out " + out_);
  EXPECT_EQ(closed.exit_code, 1);
  EXPECT_NE(closed.output.find("the mesh is closed (no boundary), genus 0"), std::string::npos) << closed.output;
  const CliRun genus = run_cli("parametrize " + torus_path + " --out " + out_);
  EXPECT_EQ(genus.exit_code, 1);
  EXPECT_NE(genus.output.find("genus 1"), std::string::npos) << genus.output;
  const std::string pins = test::temp_path("cli_pins.txt");
  std::ofstream(pins) << "0 0 0\n";
  const CliRun one_pin = run_cli("parametrize " + patch + " --pins " + pins + " --out " + out_);
  EXPECT_EQ(one_pin.exit_code, 1);
  EXPECT_NE(one_pin.output.find("the energy needs 2"), std::string::npos) << one_pin.output;
  EXPECT_EQ(run_cli("parametrize " + patch + " --method conformal --out " + out_).exit_code, 1);
  EXPECT_FALSE(std::filesystem::exists(out_));
}

TEST_F(Cli, SurfaceDeformWithHardAndSoftHandles) {
  const std::string patch = test::temp_path("cli_patch.obj"), hard = test::temp_path("cli_hard.txt"),
                    soft = test::temp_path("cli_soft.txt");
  const Mesh surface = curved_patch(8, 0.4);
  write_obj(patch, surface);
  std::ofstream(hard) << "0 -1 -1 0.8\n8 1 -1 0.8\n";
  std::ofstream(soft) << "40 0 0 0.9\n";
  const CliRun run = run_cli("deform " + patch + " --energy arap --handles " + hard + " --soft-handles " + soft +
                             " --soft-weight 100 --beta 0.3 --iterations 10 --out " + out_ + " --report " + report_);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const Mesh back = read_mesh(out_).mesh;
  EXPECT_NEAR(back.vertices(0, 2), 0.8, 1e-9);   // hard: exact
  EXPECT_GT(back.vertices(40, 2), 0.5);          // soft: pulled up from 0
  const std::string report = read_text(report_);
  EXPECT_NE(report.find("\"surface\": true"), std::string::npos) << report;
  EXPECT_NE(report.find("\"soft_handles\": 1"), std::string::npos) << report;
  const CliRun planar_energy = run_cli("deform " + patch + " --energy asap --handles " + hard + " --out " + out_);
  EXPECT_EQ(planar_energy.exit_code, 1);
  EXPECT_NE(planar_energy.output.find("surfaces are deformed with --energy arap"), std::string::npos) << planar_energy.output;
}

TEST_F(Cli, BadInputsFailCleanlyWithoutOutput) {
  struct Case {
    std::string arguments, message;
    int code;
  };
  const std::string nan_mesh = test::temp_path("cli_nan.obj");
  std::ofstream(nan_mesh) << "v 0 0 0\nv 1 0 0\nv nan 1 0\nf 1 2 3\n";
  const std::string bad_handles = test::temp_path("cli_bad_handles.txt");
  std::ofstream(bad_handles) << "0 0 0\n99 1 1\n";
  const std::string twice = test::temp_path("cli_twice.txt");
  std::ofstream(twice) << "0 0 0\n3 1 1\n0 0.5 0\n";
  const std::vector<Case> cases = {
      {base() + "--solver magic", "unknown solver 'magic'; known solvers: auto, ldlt, cholmod, cg", 1},
      {base() + "--beta 1", "beta must be in [0, 1), got 1", 1},
      {base() + "--beta -0.5", "beta must be in [0, 1), got -0.5", 1},
      {base() + "--energy arapp", "unknown energy 'arapp'; known energies: asap, larap", 1},
      {"deform " + nan_mesh + " --handles " + handles_ + " --out " + out_, "cli_nan.obj:3: vertex 2 has a non-finite coordinate", 1},
      {"deform " + mesh_ + " --handles " + bad_handles + " --out " + out_, "cli_bad_handles.txt:2: vertex index 99 out of range [0, 55)", 1},
      {"deform " + mesh_ + " --handles " + twice + " --out " + out_,
       "cli_twice.txt:3: conflicting constraints: vertex 0 is already constrained on line 1", 1},
      {"deform " + mesh_ + " --handles " + test::temp_path("none.txt") + " --out " + out_, "none.txt: cannot open", 1},
      {base() + "--solver cg:max_iterations=2,preconditioner=jacobi", "cg: no convergence in 2 iterations", 1},
      {"deform " + mesh_ + " --handles " + handles_, "missing required option --out", 2},
      {base() + "--frobnicate", "unknown option --frobnicate", 2},
      {base() + "--threads lots", "option --threads needs an integer, got 'lots'", 2},
      {"transmogrify", "unknown command 'transmogrify'", 2},
  };
  for (const Case& c : cases) {
    const CliRun run = run_cli(c.arguments);
    EXPECT_EQ(run.exit_code, c.code) << c.arguments << "\n" << run.output;
    EXPECT_NE(run.output.find(c.message), std::string::npos) << c.arguments << "\n" << run.output;
    EXPECT_FALSE(std::filesystem::exists(out_)) << "output written by: " << c.arguments;
  }
}

TEST_F(Cli, FailedRunLeavesExistingOutputUntouched) {
  std::ofstream(out_) << "previous result";
  const CliRun run = run_cli(base() + "--beta 2");
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_EQ(read_text(out_), "previous result");
}

TEST_F(Cli, OneHandleLeavesTheMeshFloating) {
  std::ofstream(handles_) << "0 0 0\n";
  const CliRun run = run_cli(base());
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.output.find("left floating by the constraints"), std::string::npos) << run.output;
}

TEST_F(Cli, EveryBadSharedFileExitsWithOneAndAMessage) {
  SQE_REQUIRE_DATA_FILE(dir, "bad");
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const std::string path = entry.path().string();
    for (const std::string& command : {"deform " + path + " --handles " + handles_, "parametrize " + path}) {
      const CliRun run = run_cli(command + " --out " + out_);
      EXPECT_EQ(run.exit_code, 1) << command << "\n" << run.output;
      EXPECT_NE(run.output.find("sqe: error: "), std::string::npos) << command << "\n" << run.output;
      EXPECT_FALSE(std::filesystem::exists(out_)) << command;
    }
  }
}

TEST_F(Cli, SharedClosedAndDiskMeshes) {
  SQE_REQUIRE_DATA_FILE(torus_path, "public/closed_torus.obj");
  const CliRun torus_run = run_cli("parametrize " + torus_path + " --out " + out_);
  EXPECT_EQ(torus_run.exit_code, 1);
  EXPECT_NE(torus_run.output.find("the mesh is closed (no boundary), genus 1"), std::string::npos) << torus_run.output;
  const CliRun spot = run_cli("parametrize " + test::data_dir() + "/public/closed_spot_1k.obj --out " + out_);
  EXPECT_NE(spot.output.find("the mesh is closed (no boundary), genus 0"), std::string::npos) << spot.output;
  const CliRun mushroom = run_cli("parametrize " + test::data_dir() + "/public/disk_mushroom.off --out " + out_ +
                                  " --report " + report_);
  ASSERT_EQ(mushroom.exit_code, 0) << mushroom.output;
  EXPECT_NE(read_text(report_).find("\"flips\": 0"), std::string::npos);
}

TEST_F(Cli, DemoWritesThreeBetas) {
  const std::string dir = test::temp_path("demo");
  const CliRun run = run_cli("demo --out-dir " + dir);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  for (const char* beta : {"0.0", "0.2", "0.4"}) {
    EXPECT_TRUE(std::filesystem::exists(dir + "/bar_beta" + beta + ".obj")) << beta;
    EXPECT_NE(read_text(dir + "/bar_beta" + beta + ".json").find("\"E_R\""), std::string::npos);
  }
  EXPECT_NE(run.output.find("flips"), std::string::npos) << run.output;
  EXPECT_TRUE(std::filesystem::exists(dir + "/bar.png"));
}

}  // namespace
}  // namespace sqe
