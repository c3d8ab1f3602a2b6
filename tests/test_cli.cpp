// The sqe program's contract: outputs and report on success; a clear message, exit code 1 and no
// output file on bad input or a failed solve; exit code 2 on usage errors.
#include <array>
#include <cstdio>
#include <fstream>

#include <nlohmann/json.hpp>

#include "sqe/apps/option_names.h"
#include "sqe/energies/builtin_energies.h"
#include "sqe/io/handles_io.h"
#include "sqe/io/mesh_io.h"
#include "sqe/linear_solver.h"
#include "test_cli_support.h"
#include "test_support.h"

namespace sqe {
namespace {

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
  const Json report = read_json(report_);
  EXPECT_TRUE(report["E_P"].is_number());
  EXPECT_TRUE(report["E_R"].is_number());
  EXPECT_EQ(report["flips"], 0);
  EXPECT_EQ(report["flipped"], Json::array());
  EXPECT_EQ(report["vertices"], 55);
  EXPECT_EQ(report["triangles"], 80);
  EXPECT_EQ(report["solver"], "cholmod");
  EXPECT_EQ(report["threads"], 1);
  for (const char* stage : {"assembly", "factorization", "solve"}) EXPECT_TRUE(report["timings"][stage].is_number()) << stage;
  EXPECT_EQ(report["beta"], 0.2);
  EXPECT_FALSE(report.contains("element_energy"));  // opt-in: --report-elements
}

TEST_F(Cli, ArapWithFigureAndTikhonovReport) {
  const std::string png = test::temp_path("cli_arap.png");
  std::remove(png.c_str());
  const CliRun run = run_cli(base() + "--energy arap --beta 0.3 --iterations 7 --init larap --png " + png +
                             " --report " + report_ + " --report-elements");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_TRUE(std::filesystem::exists(png));
  const Json report = read_json(report_);
  EXPECT_EQ(report["iterations"], 7);
  EXPECT_TRUE(report["energy_history"].is_array());
  EXPECT_TRUE(report["distortion"]["conformal"]["min"].is_number());
  EXPECT_TRUE(report["distortion"]["isometric"].is_object());
  EXPECT_EQ(report["init"], "larap");
  EXPECT_EQ(report["factorizations"], 1);
  EXPECT_EQ(report["element_energy"].size(), 80u);
  EXPECT_TRUE(report["max_handle_residual"].is_number());
  EXPECT_NE(run.output.find("iterations=7"), std::string::npos) << run.output;
  const CliRun tikhonov = run_cli(base() + "--beta 0.25 --regularizer tikhonov-d1 --report " + report_);
  ASSERT_EQ(tikhonov.exit_code, 0) << tikhonov.output;
  EXPECT_EQ(read_json(report_)["regularizer"], "tikhonov-d1");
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
  const Json report = read_json(report_);
  EXPECT_EQ(report["method"], "arap");
  EXPECT_EQ(report["flips"], 0);
  EXPECT_TRUE(report["distortion"]["area"]["min"].is_number());
  EXPECT_TRUE(report["pins"].is_array());
  EXPECT_TRUE(report["energy_history"].is_array());
  EXPECT_EQ(report["iterations"], 5);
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

TEST_F(Cli, ParametrizeSlimReportsAFlipFreeMapAndRefusesArapOptions) {
  const std::string patch = test::temp_path("cli_patch.obj");
  write_obj(patch, curved_patch(8, 1.2));
  const CliRun run = run_cli("parametrize " + patch + " --method slim --tutte cotan --tolerance 1e-6 --out " + out_ +
                             " --report " + report_);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("slim beta=0: flips=0"), std::string::npos) << run.output;
  const Json report = read_json(report_);
  EXPECT_EQ(report["method"], "slim");
  EXPECT_EQ(report["tutte"], "cotan");
  EXPECT_EQ(report["stop_reason"], "tolerance");
  EXPECT_EQ(report["flips"], 0);
  EXPECT_EQ(report["converged"], true);
  EXPECT_EQ(report["pins"].size(), 1u);
  const auto history = report["energy_history"].get<std::vector<double>>();
  ASSERT_EQ(history.size(), report["iterations"].get<size_t>() + 1);
  for (size_t k = 1; k < history.size(); ++k) EXPECT_LT(history[k], history[k - 1]);
  EXPECT_EQ(report["E"].get<double>(), history.back());
  EXPECT_EQ(report["factorizations"], report["iterations"]);
  for (const auto& [args, message] : std::vector<std::pair<std::string, std::string>>{
           {"--method slim --init harmonic", "--init does not apply to --method slim"},
           {"--method arap --tutte cotan", "--tutte does not apply to --method arap"},
           {"--method lscm --tutte cotan", "--tutte does not apply to --method lscm"},
           {"--method slim --tutte mean", "unknown Tutte weighting 'mean'"}}) {
    const CliRun refused = run_cli("parametrize " + patch + " " + args + " --out " + out_);
    EXPECT_NE(refused.exit_code, 0) << args;
    EXPECT_NE(refused.output.find(message), std::string::npos) << args << ": " << refused.output;
  }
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
  const Json report = read_json(report_);
  EXPECT_EQ(report["surface"], true);
  EXPECT_EQ(report["soft_handles"], 1);
  // Without --energy a surface is deformed with arap, as it is in Python and coloured in render.
  const std::string unnamed = test::temp_path("cli_unnamed.json");
  ASSERT_EQ(run_cli("deform " + patch + " --handles " + hard + " --iterations 2 --out " + out_ + " --report " + unnamed).exit_code, 0);
  EXPECT_EQ(read_json(unnamed)["energy"], "arap");
  EXPECT_EQ(read_json(unnamed)["config"]["energy"], "arap");
  const CliRun planar_energy = run_cli("deform " + patch + " --energy asap --handles " + hard + " --out " + out_);
  EXPECT_EQ(planar_energy.exit_code, 1);
  EXPECT_NE(planar_energy.output.find(": energy 'asap' is for planar and tet meshes, not surface meshes; surface meshes "
                                      "take: arap, arap-spokes, laplacian"),
            std::string::npos)
      << planar_energy.output;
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
      {base() + "--solver magic", "unknown solver 'magic'; known solvers: auto, ldlt, cholmod, cg, petsc", 1},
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
      {base() + "--threads lots", "option --threads needs an integer in [0, 1000000], got 'lots'", 2},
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
  EXPECT_EQ(read_json(report_)["flips"], 0);
}

TEST_F(Cli, DemoWritesThreeBetas) {
  const std::string dir = test::temp_path("demo");
  const CliRun run = run_cli("demo --out-dir " + dir);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  for (const char* beta : {"0.0", "0.2", "0.4"}) {
    EXPECT_TRUE(std::filesystem::exists(dir + "/bar_beta" + beta + ".obj")) << beta;
    EXPECT_TRUE(read_json(dir + "/bar_beta" + beta + ".json").contains("E_R"));
  }
  EXPECT_NE(run.output.find("flips"), std::string::npos) << run.output;
  EXPECT_TRUE(std::filesystem::exists(dir + "/bar.png"));
}

// --config of a report repeats its run: the same mesh file, byte for byte, and the same config.
TEST_F(Cli, RunReproducedFromItsReportIsByteIdentical) {
  const std::string run_file = test::temp_path("cli_run.json"), patch = test::temp_path("cli_patch.obj"),
                    hard = test::temp_path("cli_hard.txt"), soft = test::temp_path("cli_soft.txt");
  write_obj(patch, curved_patch(8, 0.4));
  std::ofstream(hard) << "0 -1 -1 0.8\n8 1 -1 0.8\n";
  std::ofstream(soft) << "40 0 0 0.9\n";
  for (const std::string& arguments :
       {base() + "--energy arap --beta 0.3 --tolerance 1e-6 --init larap --solver ldlt --threads 1 --report " + report_,
        "parametrize " + mesh_ + " --method arap --iterations 4 --beta 0.1 --out " + out_ + " --report " + report_,
        "deform " + patch + " --energy arap --handles " + hard + " --soft-handles " + soft + " --soft-weight 50 --iterations 6 --out " +
            test::temp_path("cli_out.ply") + " --report " + report_}) {
    const std::string command = arguments.substr(0, arguments.find(' '));
    ASSERT_EQ(run_cli(arguments).exit_code, 0) << arguments;
    const Json config = read_json(report_)["config"];
    const std::string out = config["out"];
    const std::string mesh = read_text(out);
    ASSERT_TRUE(config.is_object()) << read_text(report_);
    std::filesystem::copy_file(report_, run_file, std::filesystem::copy_options::overwrite_existing);
    std::remove(out.c_str());
    std::remove(report_.c_str());
    const CliRun again = run_cli(command + " --config " + run_file);
    ASSERT_EQ(again.exit_code, 0) << again.output;
    EXPECT_EQ(read_text(out), mesh) << arguments;
    EXPECT_EQ(read_json(report_)["config"].dump(), config.dump()) << arguments;
  }
}

TEST_F(Cli, RunFilesAreCheckedAndOverriddenByFlags) {
  const std::string run_file = test::temp_path("cli_run.json");
  std::ofstream(run_file) << Json{{"mesh", mesh_}, {"handles", handles_}, {"out", out_}, {"report", report_},
                                  {"beta", 0.4}, {"energy", "larap"}}.dump();
  const CliRun run = run_cli("deform --config " + run_file + " --beta 0.1");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const Json report = read_json(report_);
  EXPECT_EQ(report["beta"], 0.1);  // the flag wins
  EXPECT_EQ(report["energy"], "larap");
  EXPECT_EQ(report["config"]["beta"], 0.1);
  std::remove(out_.c_str());
  std::ofstream(run_file) << Json{{"mesh", mesh_}, {"handles", handles_}, {"out", out_}, {"smoothness", 0.4}}.dump();
  const CliRun unknown = run_cli("deform --config " + run_file);
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_NE(unknown.output.find("unknown key 'smoothness'"), std::string::npos) << unknown.output;
  std::ofstream(run_file) << Json{{"mesh", mesh_}, {"handles", handles_}, {"out", out_}, {"beta", "high"}}.dump();
  const CliRun wrong = run_cli("deform --config " + run_file);
  EXPECT_EQ(wrong.exit_code, 2);
  EXPECT_NE(wrong.output.find("key 'beta' needs a number"), std::string::npos) << wrong.output;
  std::ofstream(run_file) << "{\"mesh\": ";
  EXPECT_EQ(run_cli("deform --config " + run_file).exit_code, 1);
  EXPECT_FALSE(std::filesystem::exists(out_));
}

TEST_F(Cli, OptionsThatDoNotApplyAreRefused) {
  const std::string patch = test::temp_path("cli_patch.obj"), hard = test::temp_path("cli_hard.txt");
  write_obj(patch, curved_patch(8, 0.4));
  std::ofstream(hard) << "0 -1 -1 0.8\n8 1 -1 0.8\n";
  struct Case {
    std::string arguments, message;
    int code;
  };
  const std::vector<Case> cases = {
      {base() + "--soft-handles " + hard, "--soft-handles does not apply to a planar mesh", 1},
      {base() + "--energy asap --iterations 3", "--iterations does not apply to --energy asap", 1},
      {base() + "--energy arap --iterations 3 --tolerance 1e-6", "--iterations excludes --tolerance", 2},
      {"parametrize " + patch + " --init harmonic --out " + out_, "--init does not apply to --method lscm", 1},
      {"parametrize " + patch + " --out " + test::temp_path("uv.off"),
       "uv.off (--out): .off cannot store texture coordinates, the result of parametrize", 1},
      {base() + "--energy arap --init harmonic", "unknown ARAP start 'harmonic'; known ARAP starts: asap, larap, rest", 1},
  };
  for (const Case& c : cases) {
    const CliRun run = run_cli(c.arguments);
    EXPECT_EQ(run.exit_code, c.code) << c.arguments << "\n" << run.output;
    EXPECT_NE(run.output.find(c.message), std::string::npos) << c.arguments << "\n" << run.output;
    EXPECT_FALSE(std::filesystem::exists(out_)) << "output written by: " << c.arguments;
  }
}

// A surface result is drawn shaded: the figure is written with the mesh and is not a flat
// silhouette (the Lambert shade spreads the colours of the faces).
TEST_F(Cli, SurfaceDeformationDrawsAShadedFigure) {
  const std::string patch = test::temp_path("cli_patch.obj"), hard = test::temp_path("cli_hard.txt");
  const std::string png = test::temp_path("surface.png");
  write_obj(patch, curved_patch(8, 0.4));
  std::ofstream(hard) << "0 -1 -1 0.8\n8 1 -1 0.8\n80 1 1 1.2\n";
  const CliRun run = run_cli("deform " + patch + " --energy arap --iterations 3 --handles " + hard + " --out " + out_ +
                             " --png " + png);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_TRUE(std::filesystem::exists(out_));
  EXPECT_GT(std::filesystem::file_size(png), 2000u);
  const std::string figure = test::temp_path("surfaces.png");
  const CliRun render = run_cli("render " + figure + " --rest " + patch + " --handles " + hard + " " + out_ + " " + patch +
                                " --titles deformed,rest --energy arap --view 10,60");
  EXPECT_EQ(run_cli("render " + figure + " --rest " + patch + " " + out_ + " --energy arap --view auto").exit_code, 0);
  EXPECT_EQ(run_cli("render " + figure + " --rest " + patch + " " + out_).exit_code, 0);  // surfaces: arap by default
  ASSERT_EQ(render.exit_code, 0) << render.output;
  EXPECT_NE(render.output.find("2 panels"), std::string::npos) << render.output;
  const std::string glb = test::temp_path("surface.glb");
  const CliRun gltf = run_cli("render " + glb + " --rest " + patch + " " + out_ + " --energy arap");
  ASSERT_EQ(gltf.exit_code, 0) << gltf.output;
  EXPECT_EQ(read_text(glb).substr(0, 4), "glTF");
  EXPECT_EQ(run_cli("render " + glb + " --rest " + patch + " " + out_ + " " + patch + " --energy arap").exit_code, 1);
  const CliRun bad_view = run_cli("render " + figure + " --rest " + patch + " " + out_ + " --energy arap --view 10");
  EXPECT_EQ(bad_view.exit_code, 1);
  EXPECT_NE(bad_view.output.find("--view needs 'auto' or AZIMUTH,ELEVATION"), std::string::npos) << bad_view.output;
  const CliRun planar_energy = run_cli("render " + figure + " --rest " + patch + " " + out_ + " --energy asap");
  EXPECT_EQ(planar_energy.exit_code, 1);
  EXPECT_NE(planar_energy.output.find(patch + ": energy 'asap' is for planar and tet meshes, not surface meshes"),
            std::string::npos)
      << planar_energy.output;
}

TEST_F(Cli, IterationCapIsOnTheSummaryLine) {
  const CliRun run = run_cli(base() + "--energy arap --tolerance 1e-300 --max-iterations 2 --report " + report_);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("iterations=2 (stopped at the cap of 2 steps"), std::string::npos) << run.output;
  EXPECT_EQ(read_json(report_)["converged"], false);
  const CliRun verbose = run_cli(base() + "--energy arap --iterations 2 --verbose --report " + report_);
  EXPECT_NE(verbose.output.find("arap: step 2: objective"), std::string::npos) << verbose.output;
  // Two steps at beta 0: the start and the last evaluated, the step in between not.
  EXPECT_EQ(verbose.output.find("arap: step 1: objective"), std::string::npos) << verbose.output;
  EXPECT_EQ(read_json(report_)["energy_history_steps"], Json::array({0, 2}));
}

TEST_F(Cli, CoupledLocalStepDescendsAndIsReported) {
  const CliRun run = run_cli(base() + "--energy arap --beta 0.4 --iterations 15 --local-step coupled --sweeps 2 --report " + report_);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const Json report = read_json(report_);
  EXPECT_EQ(report["local_step"], "coupled");
  EXPECT_EQ(report["config"]["local-step"], "coupled");
  EXPECT_EQ(report["config"]["sweeps"], 2);
  EXPECT_EQ(report["increases"], 0);
  EXPECT_EQ(report["best_step"], 15);
  EXPECT_EQ(report["last_step"], 15);
  const auto history = report["energy_history"].get<std::vector<double>>();
  ASSERT_EQ(history.size(), 16u);
  for (size_t k = 1; k < history.size(); ++k) EXPECT_LE(history[k], history[k - 1] * (1 + 1e-12)) << k;
  // The objective with every rotation fitted to its own element is never below J with the
  // run's own rotations.
  EXPECT_GE(report["fitted_objective"].get<double>(), report["E"].get<double>() * (1 - 1e-12));
  // The paper's step is the default and is named as such.
  ASSERT_EQ(run_cli(base() + "--energy arap --beta 0.4 --iterations 3 --report " + report_).exit_code, 0);
  EXPECT_EQ(read_json(report_)["local_step"], "independent");
  EXPECT_FALSE(read_json(report_)["config"].contains("sweeps"));
  // Bad values and options that do not apply.
  std::remove(out_.c_str());
  const CliRun unknown = run_cli(base() + "--energy arap --local-step smooth");
  EXPECT_EQ(unknown.exit_code, 1);
  EXPECT_NE(unknown.output.find("unknown local step 'smooth' (choices: independent, coupled)"), std::string::npos) << unknown.output;
  const CliRun sweeps = run_cli(base() + "--energy arap --local-step coupled --sweeps 0");
  EXPECT_EQ(sweeps.exit_code, 2);
  EXPECT_NE(sweeps.output.find("option --sweeps needs an integer in [1, 100], got '0'"), std::string::npos) << sweeps.output;
  const CliRun independent_sweeps = run_cli(base() + "--energy arap --sweeps 3");
  EXPECT_EQ(independent_sweeps.exit_code, 1);
  EXPECT_NE(independent_sweeps.output.find("--sweeps does not apply with --local-step independent"), std::string::npos)
      << independent_sweeps.output;
  const CliRun linear = run_cli(base() + "--energy asap --local-step coupled");
  EXPECT_EQ(linear.exit_code, 1);
  EXPECT_NE(linear.output.find("--local-step does not apply"), std::string::npos) << linear.output;
  EXPECT_FALSE(std::filesystem::exists(out_));
}

TEST_F(Cli, HelpListsTheNamesTheParserAccepts) {
  const CliRun help = run_cli("deform --help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_EQ(run_cli("help").exit_code, 0);
  EXPECT_EQ(run_cli("").exit_code, 2);
  for (const std::string& name : names<Regularizer>()) EXPECT_NE(help.output.find(name), std::string::npos) << name;
  EXPECT_NE(help.output.find("asap|larap|arap|poisson"), std::string::npos) << help.output;
  for (const std::string& name : linear_solver_names()) EXPECT_NE(help.output.find(name), std::string::npos) << name;
}

TEST_F(Cli, CheckReportsTopologyAndSoups) {
  const std::string torus_path = test::temp_path("cli_torus.obj"), patch = test::temp_path("cli_patch.obj"),
                    soup = test::temp_path("cli_soup.obj"), tets = test::temp_path("cli_tets.mesh");
  write_obj(torus_path, torus(12, 8));
  write_obj(patch, curved_patch(8, 0.4));
  std::ofstream(soup) << "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3\nf 4 5 6\n";
  write_mesh(tets, tet_box(2, 2, 2));
  struct Case {
    std::string path;
    int components, loops, genus;
    bool soup;
  };
  for (const Case& c : {Case{torus_path, 1, 0, 1, false}, Case{patch, 1, 1, 0, false}, Case{soup, 2, 2, 0, true},
                        Case{tets, 1, 0, 0, false}}) {
    const CliRun run = run_cli("check " + c.path + " --report " + report_);
    ASSERT_EQ(run.exit_code, 0) << run.output;
    const Json report = read_json(report_);
    EXPECT_EQ(report["components"], c.components) << c.path;
    EXPECT_EQ(report["boundary_loops"], c.loops) << c.path;
    EXPECT_EQ(report["genus"], c.genus) << c.path;
    EXPECT_EQ(report["soup"], c.soup) << c.path;
    EXPECT_EQ(run.output.find("weld duplicate vertices") != std::string::npos, c.soup) << run.output;
  }
  EXPECT_EQ(read_json(report_)["element_type"], "tetrahedra");
}

/// The lines of ```sh blocks of a Markdown file.
std::vector<std::string> shell_lines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  std::string line;
  bool inside = false;
  while (std::getline(in, line)) {
    if (line.rfind("```", 0) == 0) inside = !inside && line == "```sh";
    else if (inside && !line.empty() && line[0] != '#') lines.push_back(line);
  }
  return lines;
}

/// A fresh folder in which the documented commands and example run files run: `examples` is the
/// source tree's, the meshes are those `sqe demo --out-dir demo` writes.
std::string documented_workspace(const std::string& name) {
  const std::string dir = test::temp_path(name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::filesystem::create_directory_symlink(std::string(SQE_SOURCE_DIR) + "/examples", dir + "/examples");
  return dir;
}

TEST(CliDocs, EveryDocumentedCommandRuns) {
  const std::vector<std::string> lines = shell_lines(std::string(SQE_SOURCE_DIR) + "/docs/cli.md");
  ASSERT_GE(lines.size(), 5u);
  EXPECT_EQ(lines.front().rfind("sqe demo", 0), 0u) << "the first command makes the inputs of the others";
  const std::string dir = documented_workspace("docs_cli");
  for (const std::string& line : lines) {
    ASSERT_EQ(line.rfind("sqe ", 0), 0u) << "docs/cli.md: not an sqe command: " << line;
    const CliRun run = run_cli(line.substr(4), dir);
    EXPECT_EQ(run.exit_code, 0) << line << "\n" << run.output;
  }
}

std::string cli_alternatives(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& name : names) out += (out.empty() ? "" : "|") + name;
  return out;
}

template <typename Enum>
std::string alternatives() {
  return cli_alternatives(names<Enum>());
}

TEST(CliDocs, SynopsisListsTheNameTables) {
  const std::string docs = read_text(std::string(SQE_SOURCE_DIR) + "/docs/cli.md");
  for (const std::string& option :
       {"--energy " + cli_alternatives(energy_names(MeshKind::planar)), "--regularizer " + alternatives<Regularizer>(),
        "--init " + alternatives<ArapStart>(), "--init " + alternatives<SurfaceStart>(),
        "--method " + alternatives<ParametrizeMethod>(), "--init " + alternatives<ParametrizeStart>()})
    EXPECT_NE(docs.find(option), std::string::npos) << "docs/cli.md does not list " << option;
  for (const std::string& solver : linear_solver_names())
    EXPECT_NE(docs.find("`" + solver + "`"), std::string::npos) << solver;
}

TEST(CliDocs, ExampleRunFilesRun) {
  const std::string dir = documented_workspace("example_runs");
  ASSERT_EQ(run_cli("demo --out-dir demo", dir).exit_code, 0);
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(std::string(SQE_SOURCE_DIR) + "/examples/runs")) {
    if (entry.path().extension() != ".json") continue;
    const std::string name = entry.path().filename().string();
    const std::string command = name.substr(0, name.find('-'));  // deform-*.json, parametrize-*.json, ...
    const CliRun run = run_cli(command + " --config examples/runs/" + name, dir);
    EXPECT_EQ(run.exit_code, 0) << name << "\n" << run.output;
    ++count;
  }
  EXPECT_GE(count, 3);
}

}  // namespace
}  // namespace sqe
