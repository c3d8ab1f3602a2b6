// `mpirun -np 2 sqe deform --solver petsc...` against one process with cholmod on generated
// meshes: planar ASAP and ARAP, a tet box, surface ARAP with soft handles, beta 0 and 0.4, each
// rank assembling its part of the mesh (the report's per-rank figures checked); parametrize (LSCM,
// ARAP) and flow the same way. MUMPS agrees with CHOLMOD to 1e-10
// (relative to the mesh's size), CG with GAMG to what its tolerance allows; two runs of GAMG-CG
// on two processes give the same bytes (MUMPS's agree to rounding); rank 0 alone writes the files, and its report gives P. Skipped,
// saying why, without PETSc or without mpirun.
#include <unistd.h>

#include <fstream>

#include "sqe/energies/planar_arap.h"
#include "sqe/io/mesh_io.h"
#include "sqe/mesh_generators.h"
#include "sqe/smoothing_norm.h"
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

/// A paraboloid cap (16 x 16 cells): the x = -1 edge fixed, the opposite corner lifted and
/// pushed, the middle pulled up softly.
void write_surface_case(const std::string& mesh, const std::string& hard, const std::string& soft) {
  const Mesh cap = curved_patch(16, 0.3);
  write_obj(mesh, cap);
  std::ofstream hard_file(hard), soft_file(soft);
  hard_file.precision(17);
  soft_file.precision(17);
  Index far = 0, middle = 0;
  for (Index v = 0; v < cap.vertex_count(); ++v) {
    const Eigen::RowVector3d p = cap.vertices.row(v);
    if (p.x() < -1 + 1e-9) hard_file << v << " " << p.x() << " " << p.y() << " " << p.z() << "\n";
    if (p.x() + p.y() > cap.vertices(far, 0) + cap.vertices(far, 1)) far = v;
    if (p.head<2>().norm() < cap.vertices.row(middle).head<2>().norm()) middle = v;
  }
  const Eigen::RowVector3d f = cap.vertices.row(far), m = cap.vertices.row(middle);
  hard_file << far << " " << f.x() - 0.3 << " " << f.y() << " " << f.z() + 0.6 << "\n";
  soft_file << middle << " " << m.x() << " " << m.y() << " " << m.z() + 0.3 << "\n";
}

TEST_F(MpiCli, SurfaceArapWithSoftHandlesOnTwoProcessesAgreesWithCholmod) {
  const std::string mesh = dir_ + "/cap.obj", hard = dir_ + "/cap_hard.txt", soft = dir_ + "/cap_soft.txt";
  write_surface_case(mesh, hard, soft);
  for (const char* beta : {"0", "0.4"}) {
    const std::string args =
        std::string("--energy arap --iterations 5 --soft-handles ") + soft + " --soft-weight 10 --beta " + beta;
    const Eigen::MatrixXd reference = deform(mesh, hard, args, "cholmod", 0, dir_ + "/cap_cholmod.obj");
    const Eigen::MatrixXd mumps = deform(mesh, hard, args, "petsc", 2, dir_ + "/cap_mumps.obj");
    EXPECT_LT(relative_difference(mumps, reference), 1e-10) << "beta " << beta;
    EXPECT_GT((reference - read_mesh(mesh).mesh.vertices).cwiseAbs().maxCoeff(), 0.1) << "the cap moved";
  }
}

TEST_F(MpiCli, EachRankAssemblesItsHalfOfTheMesh) {
  const std::string mesh = dir_ + "/grid.obj", handles = dir_ + "/handles.txt", report = dir_ + "/part.json";
  write_planar_case(mesh, handles);
  deform(mesh, handles, "--energy arap --beta 0.4 --iterations 3", "petsc", 2, dir_ + "/part.obj", report);
  const Json r = read_json(report);
  ASSERT_TRUE(r.contains("partition")) << r.dump();
  const Json& ranks = r["partition"]["ranks"];
  ASSERT_EQ(ranks.size(), 2u);
  // The whole E^T W_n E of this case, formed here: each rank's share is about half of it.
  const Mesh grid = planar_grid(30, 12, 6.0, 2.0);
  SmoothingNormOptions options;
  options.beta = 0.4;
  const PlanarArapEnergy arap(grid);
  const double whole = static_cast<double>(SmoothingNorm(grid, options).normal_matrix(assemble_operator(arap)).nonZeros());
  long long owned = 0, shares = 0;
  // PETSc's partitioner cuts the grid in two halves; the ghosts are the triangles across the cut
  // (a straight cut across the grid has 30 or 12 x 2 facets: far fewer than the 720 triangles).
  EXPECT_EQ(r["partition"]["method"], "ptscotch") << r["partition"].dump();
  const long long ghosts = ranks[0]["ghost_elements"].get<long long>() + ranks[1]["ghost_elements"].get<long long>();
  EXPECT_GE(ghosts, 12) << r["partition"].dump();
  EXPECT_LE(ghosts, 45) << r["partition"].dump();
  for (const Json& rank : ranks) {
    owned += rank["elements_owned"].get<long long>();
    EXPECT_NEAR(rank["elements_owned"].get<double>(), grid.element_count() / 2.0, 0.03 * grid.element_count())
        << rank.dump();
    EXPECT_LT(rank["partial_nonzeros"].get<double>(), 0.65 * whole) << rank.dump();
    EXPECT_GT(rank["peak_rss_mb"].get<double>(), 0.0) << rank.dump();
    shares += rank["partial_nonzeros"].get<long long>();
  }
  EXPECT_EQ(owned, grid.element_count());
  EXPECT_GT(static_cast<double>(shares), 0.9 * whole) << "the shares cover the matrix";
}

TEST_F(MpiCli, TheElementsArePartitionedByTheirGraphNotTheirFileOrder) {
  // A 40 x 20 grid with its triangles in shuffled order: contiguous blocks of the file would give
  // each rank triangles all over the grid (most facets cut); the dual graph's partition does not.
  Mesh grid = planar_grid(40, 20, 4.0, 2.0);
  std::vector<Index> order(static_cast<size_t>(grid.element_count()));
  for (size_t t = 0; t < order.size(); ++t) order[t] = static_cast<Index>((t * 677) % order.size());  // 677 coprime to 1600
  Eigen::MatrixXi shuffled(grid.elements.rows(), 3);
  for (size_t t = 0; t < order.size(); ++t) shuffled.row(static_cast<Index>(t)) = grid.elements.row(order[t]);
  grid.elements = shuffled;
  const std::string mesh = dir_ + "/shuffled.obj", handles = dir_ + "/shuffled_handles.txt";
  write_obj(mesh, grid);
  std::ofstream(handles) << "0 0 0\n40 4 0\n860 4.6 2.5\n820 -0.3 2.3\n";
  const std::string args = "--energy arap --beta 0.4 --iterations 4";
  const Eigen::MatrixXd reference = deform(mesh, handles, args, "cholmod", 0, dir_ + "/shuffled_cholmod.obj");
  const std::string report = dir_ + "/shuffled.json";
  const Eigen::MatrixXd mumps = deform(mesh, handles, args, "petsc", 2, dir_ + "/shuffled_mumps.obj", report);
  EXPECT_LT(relative_difference(mumps, reference), 1e-10);
  const Json partition = read_json(report)["partition"];
  long long ghosts = 0;
  for (const Json& rank : partition["ranks"]) ghosts += rank["ghost_elements"].get<long long>();
  // A cut across the grid has 2 x 20 or 2 x 40 facets; the shuffled file's halves would cut ~1200.
  EXPECT_LE(ghosts, 100) << partition.dump();
  // The same partition, so the same bytes, run to run (GAMG-CG is bit-reproducible at P = 2).
  const std::string cg = "petsc:ksp=cg,pc=gamg,rtol=1e-10";
  deform(mesh, handles, args, cg, 2, dir_ + "/shuffled_cg1.obj");
  deform(mesh, handles, args, cg, 2, dir_ + "/shuffled_cg2.obj");
  EXPECT_TRUE(read_text(dir_ + "/shuffled_cg1.obj") == read_text(dir_ + "/shuffled_cg2.obj")) << "two runs, the same bytes";
}

/// The texture coordinates of an OBJ.
Eigen::MatrixXd read_uv(const std::string& path) { return read_mesh(path).mesh.uv; }

TEST_F(MpiCli, ParametrizationOnTwoProcessesAgreesWithCholmod) {
  const std::string mesh = dir_ + "/cap.obj", hard = dir_ + "/cap_hard.txt", soft = dir_ + "/cap_soft.txt";
  write_surface_case(mesh, hard, soft);
  // ARAP with the independent local step: the coupled one (the default at beta > 0) is refused.
  for (const char* method : {"lscm", "arap --local-step independent"})
    for (const char* beta : {"0", "0.4"}) {
      auto run = [&](const std::string& solver, int P, const std::string& out) {
        const std::string command = "parametrize " + mesh + " --method " + method + " --beta " + beta +
                                    " --threads 1 --solver " + solver + " --out " + out;
        const CliRun r = P == 0 ? run_cli(command) : run_shell(mpirun(P) + " " + command);
        EXPECT_EQ(r.exit_code, 0) << command << "\n" << r.output;
        return r.exit_code == 0 ? read_uv(out) : Eigen::MatrixXd();
      };
      const Eigen::MatrixXd reference = run("cholmod", 0, dir_ + "/uv_cholmod.obj");
      const Eigen::MatrixXd mumps = run("petsc", 2, dir_ + "/uv_mumps.obj");
      EXPECT_LT(relative_difference(mumps, reference), 1e-10) << method << " beta " << beta;
    }
}

TEST_F(MpiCli, FlowOnTwoProcessesAgreesWithCholmod) {
  const std::string mesh = dir_ + "/flow_grid.obj", paths = dir_ + "/paths.txt";
  write_obj(mesh, planar_grid(8, 4, 4.0, 2.0));
  std::ofstream(paths) << "rigid 0,36 angle 0\n1 44 5 3\n1 8 5 -1\n";  // left corners fixed, right ones pulled
  for (const char* beta : {"0", "0.3"}) {
    auto run = [&](const std::string& solver, int P, const std::string& out) {
      std::filesystem::remove_all(out);
      const std::string command = "flow " + mesh + " --paths " + paths + " --steps 4 --integrator rk4 --beta " + beta +
                                  " --threads 1 --solver " + solver + " --out-dir " + out;
      const CliRun r = P == 0 ? run_cli(command) : run_shell(mpirun(P) + " " + command);
      EXPECT_EQ(r.exit_code, 0) << command << "\n" << r.output;
      return r.exit_code == 0 ? read_mesh(out + "/final.obj").mesh.vertices : Eigen::MatrixXd();
    };
    const Eigen::MatrixXd reference = run("cholmod", 0, dir_ + "/flow_cholmod");
    const Eigen::MatrixXd mumps = run("petsc", 2, dir_ + "/flow_mumps");
    EXPECT_LT(relative_difference(mumps, reference), 1e-10) << "beta " << beta;
    EXPECT_EQ(read_json(dir_ + "/flow_mumps/report.json")["partition"]["ranks"].size(), 2u);
  }
}

TEST_F(MpiCli, WhatAPartitionedRunCannotDoIsRefused) {
  const std::string mesh = dir_ + "/grid.obj", handles = dir_ + "/handles.txt";
  write_planar_case(mesh, handles);
  const CliRun run = run_shell(mpirun(2) + " deform " + mesh + " --handles " + handles +
                               " --beta auto --solver petsc --out " + dir_ + "/auto.obj");
  EXPECT_NE(run.exit_code, 0);
  EXPECT_NE(run.output.find("--beta auto is not supported on several processes"), std::string::npos) << run.output;
  EXPECT_FALSE(std::filesystem::exists(dir_ + "/auto.obj"));
  const std::string cap = dir_ + "/cap.obj";
  write_surface_case(cap, dir_ + "/cap_hard.txt", dir_ + "/cap_soft.txt");
  const CliRun coupled = run_shell(mpirun(2) + " parametrize " + cap + " --method arap --beta 0.4 --solver petsc --out " +
                                   dir_ + "/coupled.obj");
  EXPECT_NE(coupled.exit_code, 0);
  EXPECT_NE(coupled.output.find("the coupled local step (beta > 0) is not supported"), std::string::npos) << coupled.output;
  EXPECT_FALSE(std::filesystem::exists(dir_ + "/coupled.obj"));
}

}  // namespace
}  // namespace sqe
