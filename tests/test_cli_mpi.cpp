// `mpirun -np 2 sqe deform|parametrize|flow --solver petsc...` against one process with cholmod
// on generated meshes: planar ASAP and ARAP, surface ARAP, a tet box, beta 0 and 0.4; LSCM and
// ARAP parametrisations; an AKAP flow. MUMPS agrees with CHOLMOD to 1e-10
// (relative to the mesh's size), CG with GAMG to what its tolerance allows; two runs of GAMG-CG
// on two processes give the same bytes (MUMPS's agree to rounding); rank 0 alone writes the files, and its report gives P. Skipped,
// saying why, without PETSc or without mpirun.
#include <unistd.h>

#include <fstream>

#include "sqe/io/mesh_io.h"
#include "sqe/mesh_generators.h"
#include "test_cli_support.h"
#include "test_support.h"

namespace sqe {
namespace {

/// The mpirun of this machine running `P` copies of sqe: --oversubscribe (more processes than
/// cores is fine for a test), --allow-run-as-root when root.
std::string mpirun(int P) {
  std::string command = std::string(SQE_MPIRUN_PATH) + " -np " + std::to_string(P) + " --oversubscribe";
  if (geteuid() == 0) command += " --allow-run-as-root";
  return command + " " + SQE_CLI_PATH;
}

/// Why the program has no petsc solver (its error message), or "" when it has one.
std::string petsc_absence() {
  const std::string mesh = test::temp_path("petsc_probe.obj"), handles = test::temp_path("petsc_probe.txt");
  write_obj(mesh, planar_grid(2, 2));
  std::ofstream(handles) << "0 0 0\n8 1 1\n";
  const CliRun run = run_cli("deform " + mesh + " --handles " + handles + " --solver petsc --out " +
                             test::temp_path("petsc_probe_out.obj"));
  return run.exit_code == 0 ? "" : run.output;
}

class MpiCli : public ::testing::Test {
 protected:
  void SetUp() override {
    if (std::string(SQE_MPIRUN_PATH).empty()) GTEST_SKIP() << "mpirun not found when sqe was configured";
    // Asked of the program, not of this process: a process that started MPI cannot run mpirun.
    static const std::string absent = petsc_absence();
    if (!absent.empty()) GTEST_SKIP() << absent;
    dir_ = test::temp_path("");
  }

  /// `sqe deform MESH --handles HANDLES ARGS --out OUT` with `solver` on P processes (P = 0:
  /// without mpirun); the deformed vertices.
  Eigen::MatrixXd deform(const std::string& mesh, const std::string& handles, const std::string& args,
                         const std::string& solver, int P, const std::string& out, const std::string& report = "") {
    const std::string command = "deform " + mesh + " --handles " + handles + " " + args + " --threads 1 --solver " +
                                solver + " --out " + out + (report.empty() ? "" : " --report " + report);
    const CliRun run = P == 0 ? run_cli(command) : run_shell(mpirun(P) + " " + command);
    EXPECT_EQ(run.exit_code, 0) << command << "\n" << run.output;
    if (run.exit_code != 0) return {};
    return read_mesh(out).mesh.vertices;
  }

  /// `sqe COMMAND` with `--threads 1 --solver SOLVER` on P processes (P = 0: without mpirun);
  /// true when it succeeded.
  bool run(const std::string& command, const std::string& solver, int P) {
    const std::string line = command + " --threads 1 --solver " + solver;
    const CliRun result = P == 0 ? run_cli(line) : run_shell(mpirun(P) + " " + line);
    EXPECT_EQ(result.exit_code, 0) << line << "\n" << result.output;
    return result.exit_code == 0;
  }

  /// max |a - b| / max |b| over the vertices.
  static double relative_difference(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
    if (a.rows() != b.rows() || a.cols() != b.cols() || b.size() == 0) return 1e300;
    return (a - b).cwiseAbs().maxCoeff() / b.cwiseAbs().maxCoeff();
  }

  std::string dir_;
};

/// A 30 x 12 grid of 6 x 2 whose right corners are turned and lifted, with a pulled middle.
void write_planar_case(const std::string& mesh, const std::string& handles) {
  write_obj(mesh, planar_grid(30, 12, 6.0, 2.0));
  std::ofstream(handles) << "0 0 0\n372 0 2\n30 5.5 1.2\n402 4.8 2.9\n15 3 -0.4\n";
}

TEST_F(MpiCli, PlanarAsapAndArapOnTwoProcessesAgreeWithCholmod) {
  const std::string mesh = dir_ + "/grid.obj", handles = dir_ + "/handles.txt";
  write_planar_case(mesh, handles);
  for (const char* energy : {"asap", "arap"})
    for (const char* beta : {"0", "0.4"}) {
      const std::string args = std::string("--energy ") + energy + " --beta " + beta +
                               (std::string(energy) == "arap" ? " --iterations 6" : "");
      const Eigen::MatrixXd reference = deform(mesh, handles, args, "cholmod", 0, dir_ + "/cholmod.obj");
      const Eigen::MatrixXd mumps = deform(mesh, handles, args, "petsc", 2, dir_ + "/mumps.obj");
      EXPECT_LT(relative_difference(mumps, reference), 1e-10) << energy << " beta " << beta;
      EXPECT_GT(relative_difference(reference, planar_grid(30, 12, 6.0, 2.0).vertices), 0.1) << "the mesh moved";
    }
}

TEST_F(MpiCli, AmgConjugateGradientsOnTwoProcessesMeetsItsTolerance) {
  const std::string mesh = dir_ + "/grid.obj", handles = dir_ + "/handles.txt";
  write_planar_case(mesh, handles);
  for (const char* beta : {"0", "0.4"}) {
    const std::string args = std::string("--energy asap --beta ") + beta;
    const Eigen::MatrixXd reference = deform(mesh, handles, args, "cholmod", 0, dir_ + "/cholmod.obj");
    for (const auto& [rtol, bound] : {std::pair<const char*, double>{"1e-6", 1e-4}, {"1e-10", 1e-8}}) {
      const Eigen::MatrixXd cg =
          deform(mesh, handles, args, std::string("petsc:ksp=cg,pc=gamg,rtol=") + rtol, 2, dir_ + "/cg.obj");
      // The error is at most cond(A) rtol; this system's is far below 1e2.
      EXPECT_LT(relative_difference(cg, reference), bound) << "beta " << beta << " rtol " << rtol;
    }
  }
}

TEST_F(MpiCli, SurfaceArapOnTwoProcessesAgreesWithCholmod) {
  // A paraboloid cap whose rim's four extreme vertices are held and whose apex is pushed down.
  const Mesh patch = curved_patch(12, 0.4);
  const std::string mesh = dir_ + "/cap.obj", handles = dir_ + "/cap_handles.txt";
  write_obj(mesh, patch);
  {
    std::ofstream file(handles);
    file.precision(17);
    for (Index v : {0, 12, 156, 168}) file << v << " " << patch.vertices.row(v) << "\n";
    file << 84 << " " << 0.1 << " " << 0.2 << " " << -0.5 << "\n";
  }
  for (const char* beta : {"0", "0.4"}) {
    const std::string args = std::string("--energy arap --iterations 5 --beta ") + beta;
    const Eigen::MatrixXd reference = deform(mesh, handles, args, "cholmod", 0, dir_ + "/cholmod.obj");
    const Eigen::MatrixXd mumps = deform(mesh, handles, args, "petsc", 2, dir_ + "/mumps.obj");
    EXPECT_LT(relative_difference(mumps, reference), 1e-10) << "beta " << beta;
    EXPECT_GT(relative_difference(reference, patch.vertices), 0.05) << "the surface moved";
  }
}

TEST_F(MpiCli, ParametrizeOnTwoProcessesAgreesWithCholmod) {
  const std::string mesh = dir_ + "/cap.obj";
  write_obj(mesh, curved_patch(12, 0.4));
  for (const char* method : {"lscm --beta 0.2", "arap --iterations 5 --beta 0.2"}) {
    const std::string command = "parametrize " + mesh + " --method " + method + " --out ";
    ASSERT_TRUE(run(command + dir_ + "/cholmod_uv.obj", "cholmod", 0));
    ASSERT_TRUE(run(command + dir_ + "/mumps_uv.obj", "petsc", 2));
    const Eigen::MatrixXd reference = read_mesh(dir_ + "/cholmod_uv.obj").mesh.uv;
    EXPECT_EQ(reference.rows(), 169);
    EXPECT_LT(relative_difference(read_mesh(dir_ + "/mumps_uv.obj").mesh.uv, reference), 1e-10) << method;
  }
}

TEST_F(MpiCli, FlowOnTwoProcessesAgreesWithCholmod) {
  // The left end of a 4 x 2 strip held, its right corners lifted and pulled over s in [0, 1].
  const std::string mesh = dir_ + "/strip.obj", paths = dir_ + "/paths.txt";
  write_obj(mesh, planar_grid(8, 4, 4.0, 2.0));
  std::ofstream(paths) << "rigid 0,36 angle 0\n1 44 5 3\n1 8 5 -1\n";
  const std::string command = "flow " + mesh + " --paths " + paths + " --steps 3 --beta 0.4 --out-dir ";
  ASSERT_TRUE(run(command + dir_ + "/flow_cholmod", "cholmod", 0));
  ASSERT_TRUE(run(command + dir_ + "/flow_mumps", "petsc", 2));
  const Eigen::MatrixXd reference = read_mesh(dir_ + "/flow_cholmod/final.obj").mesh.vertices;
  EXPECT_LT(relative_difference(read_mesh(dir_ + "/flow_mumps/final.obj").mesh.vertices, reference), 1e-10);
  EXPECT_GT(relative_difference(reference, planar_grid(8, 4, 4.0, 2.0).vertices), 0.1) << "the strip moved";
  EXPECT_EQ(read_json(dir_ + "/flow_mumps/report.json")["processes"], 2);
}

TEST_F(MpiCli, TetBoxArapOnTwoProcessesAgreesWithCholmod) {
  const Mesh box = tet_box(8, 3, 3, 4.0, 1.0, 1.0);
  const std::string mesh = dir_ + "/box.mesh", handles = dir_ + "/box_handles.txt";
  write_mesh(mesh, box);
  {
    // The x = 0 end fixed, the x = 4 end turned by 60 degrees about the bar's axis and pushed in.
    std::ofstream file(handles);
    file.precision(17);
    const double c = 0.5, s = std::sqrt(3.0) / 2;
    for (Index v = 0; v < box.vertex_count(); ++v) {
      const Eigen::RowVector3d p = box.vertices.row(v);
      if (p.x() < 1e-9) file << v << " " << p.x() << " " << p.y() << " " << p.z() << "\n";
      if (p.x() > 4.0 - 1e-9) {
        const double y = p.y() - 0.5, z = p.z() - 0.5;
        file << v << " " << 3.6 << " " << 0.5 + c * y - s * z << " " << 0.5 + s * y + c * z << "\n";
      }
    }
  }
  for (const char* beta : {"0", "0.4"}) {
    const std::string args = std::string("--energy arap --iterations 5 --beta ") + beta;
    const Eigen::MatrixXd reference = deform(mesh, handles, args, "cholmod", 0, dir_ + "/cholmod.mesh");
    const Eigen::MatrixXd mumps = deform(mesh, handles, args, "petsc", 2, dir_ + "/mumps.mesh");
    EXPECT_LT(relative_difference(mumps, reference), 1e-10) << "beta " << beta;
  }
}

TEST_F(MpiCli, RankZeroWritesOnceTheSameBytesEveryRunAndReportsP) {
  const std::string mesh = dir_ + "/grid.obj", handles = dir_ + "/handles.txt";
  write_planar_case(mesh, handles);
  const std::string args = "--energy arap --beta 0.4 --iterations 4";
  for (const char* solver : {"petsc", "petsc:ksp=cg,pc=gamg,rtol=1e-8"}) {
    std::filesystem::remove_all(dir_ + "/out");
    std::filesystem::create_directories(dir_ + "/out");
    const std::string first = dir_ + "/out/first.obj", second = dir_ + "/out/second.obj", report = dir_ + "/out/r.json";
    const Eigen::MatrixXd a = deform(mesh, handles, args, solver, 2, first, report);
    const Eigen::MatrixXd b = deform(mesh, handles, args, solver, 2, second);
    if (std::string(solver) == "petsc") {
      // MUMPS on two processes sums contribution blocks in the order messages arrive: rounding.
      EXPECT_LT(relative_difference(a, b), 1e-13) << solver;
    } else {
      EXPECT_TRUE(read_text(first) == read_text(second)) << solver << ": two runs on two processes, the same bytes";
    }
    const Json r = read_json(report);
    EXPECT_EQ(r["processes"], 2) << solver;
    int files = 0;  // no temporary of rank 1 left behind
    for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(dir_ + "/out")) ++files;
    EXPECT_EQ(files, 3) << solver;
  }
  // One process without mpirun: P = 1 in the report.
  const std::string report = dir_ + "/one.json";
  deform(mesh, handles, args, "petsc", 0, dir_ + "/one.obj", report);
  EXPECT_EQ(read_json(report)["processes"], 1);
}

}  // namespace
}  // namespace sqe
