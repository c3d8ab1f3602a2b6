// Outputs all or nothing and never over an input; degenerate constraints and unchecked
// options refused up front; results that should not pass unremarked say so on the summary line.
#include <fcntl.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <thread>

#include "sqe/io/mesh_io.h"
#include "sqe/io/sha256.h"
#include "sqe/parallelism.h"
#include "test_cli_support.h"
#include "test_support.h"

namespace sqe {
namespace {

/// Temporaries (.NAME.sqe-XXXXXX) left in `dir`.
std::vector<std::string> temporaries_in(const std::string& dir) {
  std::vector<std::string> found;
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    if (entry.path().filename().string().find(".sqe-") != std::string::npos) found.push_back(entry.path().string());
  return found;
}

class CliOutputs : public ::testing::Test {
 protected:
  void SetUp() override {
    std::filesystem::remove_all(test::temp_path(""));  // this test's folder, fresh on every run
    dir_ = test::temp_path("");
    mesh_ = test::temp_path("grid.obj");
    handles_ = test::temp_path("handles.txt");
    patch_ = test::temp_path("patch.obj");
    hard_ = test::temp_path("hard.txt");
    out_ = test::temp_path("out.obj");
    report_ = test::temp_path("report.json");
    write_obj(mesh_, planar_grid(10, 4, 5.0, 2.0));
    std::ofstream(handles_) << "0 0 0\n44 0 2\n10 4 1.5\n54 3 3\n";
    write_obj(patch_, curved_patch(8, 0.4));
    std::ofstream(hard_) << "0 -1 -1 0.8\n8 1 -1 0.8\n";
  }
  /// deform planar, surface deform and parametrize, each writing out_, without the options
  /// under test.
  std::vector<std::string> commands() const {
    return {"deform " + mesh_ + " --handles " + handles_ + " --out " + out_,
            "deform " + patch_ + " --energy arap --iterations 3 --handles " + hard_ + " --out " + out_,
            "parametrize " + patch_ + " --out " + out_};
  }
  std::string dir_, mesh_, handles_, patch_, hard_, out_, report_;
};

TEST_F(CliOutputs, ABadOutputLeavesEveryExistingOutputUntouched) {
  const std::string folder_report = test::temp_path("a_folder.json");
  std::filesystem::create_directories(folder_report);
  struct Case {
    std::string options, message;
  };
  const std::vector<Case> cases = {
      {"--report /proc/x.json", "/proc/x.json (--report): cannot create a file in folder '/proc'"},
      {"--report " + test::temp_path("no/such/folder/r.json"), "(--report): folder '"},
      {"--report " + folder_report, "(--report): is a folder, not a file"},
      {"--report " + report_ + " --png " + test::temp_path("figure.bmp"), "unknown image format '.bmp'"},
      {"--report " + report_ + " --png /proc/x.png", "/proc/x.png (--png): cannot create a file"},
      {"--report " + report_ + " --png " + test::temp_path("none/x.png"), "(--png): folder '"},
  };
  for (const std::string& command : commands()) {
    for (const Case& c : cases) {
      std::ofstream(out_) << "OLD";
      std::ofstream(report_) << "OLD REPORT";
      const CliRun run = run_cli(command + " " + c.options);
      EXPECT_EQ(run.exit_code, 1) << command << " " << c.options << "\n" << run.output;
      EXPECT_NE(run.output.find(c.message), std::string::npos) << command << " " << c.options << "\n" << run.output;
      EXPECT_EQ(read_text(out_), "OLD") << command << " " << c.options;
      EXPECT_EQ(read_text(report_), "OLD REPORT") << command << " " << c.options;
      EXPECT_EQ(temporaries_in(dir_), std::vector<std::string>()) << command << " " << c.options;
    }
  }
  const CliRun bad_mesh_format = run_cli("deform " + mesh_ + " --handles " + handles_ + " --out " + test::temp_path("x.stl"));
  EXPECT_EQ(bad_mesh_format.exit_code, 1);
  EXPECT_NE(bad_mesh_format.output.find("unknown output format '.stl'"), std::string::npos) << bad_mesh_format.output;
  std::filesystem::create_directories(dir_ + "/folder.v2");
  const CliRun no_extension =
      run_cli("deform " + mesh_ + " --handles " + handles_ + " --out " + dir_ + "/folder.v2/result");
  EXPECT_EQ(no_extension.exit_code, 1);
  EXPECT_NE(no_extension.output.find("result: no extension (known: .obj"), std::string::npos) << no_extension.output;
}

TEST_F(CliOutputs, AllOutputsAreWrittenTogether) {
  const std::string png = test::temp_path("figure.png");
  const CliRun run = run_cli(commands()[0] + " --report " + report_ + " --png " + png);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_TRUE(std::filesystem::exists(out_));
  EXPECT_TRUE(std::filesystem::exists(png));
  EXPECT_EQ(read_json(report_)["output"], out_);
  EXPECT_EQ(temporaries_in(dir_), std::vector<std::string>());
}

TEST_F(CliOutputs, AnOutputThatIsAnInputOrAnotherOutputIsRefused) {
  const std::string handles_text = read_text(handles_), mesh_text = read_text(mesh_);
  const std::string link = test::temp_path("hard_link.txt");
  std::filesystem::create_hard_link(handles_, link);
  const std::string respelled = dir_ + "/./sub/../grid.obj";
  std::filesystem::create_directories(dir_ + "/sub");
  const std::string base = "deform " + mesh_ + " --handles " + handles_;
  struct Case {
    std::string arguments, message;
  };
  const std::vector<Case> cases = {
      {base + " --out " + out_ + " --report " + mesh_, "(--report): is the same file as the mesh"},
      {base + " --out " + out_ + " --report " + respelled, "(--report): is the same file as the mesh"},
      {base + " --out " + out_ + " --report " + handles_, "(--report): is the same file as the --handles"},
      {base + " --out " + out_ + " --report " + out_, "(--report): is the same file as the output"},
      {base + " --out " + test::temp_path("new.obj") + " --report " + test::temp_path("sub/../new.obj"),
       "(--report): is the same file as the output"},
      {base + " --out " + mesh_, "(--out): is the same file as the mesh"},
      {base + " --out " + link, "unknown output format '.txt'"},
      {"deform " + patch_ + " --energy arap --handles " + hard_ + " --out " + out_ + " --report " + hard_,
       "(--report): is the same file as the --handles"},
      {"parametrize " + patch_ + " --out " + patch_, "(--out): is the same file as the mesh"},
      {"check " + mesh_ + " --report " + mesh_, "(--report): is the same file as the mesh"},
  };
  for (const Case& c : cases) {
    const CliRun run = run_cli(c.arguments);
    EXPECT_EQ(run.exit_code, 1) << c.arguments << "\n" << run.output;
    EXPECT_NE(run.output.find(c.message), std::string::npos) << c.arguments << "\n" << run.output;
    EXPECT_EQ(read_text(handles_), handles_text) << c.arguments;
    EXPECT_EQ(read_text(mesh_), mesh_text) << c.arguments;
    EXPECT_FALSE(std::filesystem::exists(test::temp_path("new.obj"))) << c.arguments;
  }
  // The same file under another name (a hard link): device and inode, not the spelling.
  const std::string mesh_link = test::temp_path("mesh_link.obj");
  std::filesystem::create_hard_link(mesh_, mesh_link);
  const CliRun linked = run_cli(base + " --out " + mesh_link);
  EXPECT_EQ(linked.exit_code, 1) << linked.output;
  EXPECT_NE(linked.output.find("(--out): is the same file as the mesh"), std::string::npos) << linked.output;
  EXPECT_EQ(read_text(mesh_), mesh_text);
  // A run file is read whole first: a report repeating its own run may rewrite itself.
  const std::string run_file = test::temp_path("run.json");
  std::ofstream(run_file) << Json{{"mesh", mesh_}, {"handles", handles_}, {"out", out_}, {"report", run_file}}.dump();
  const CliRun config = run_cli("deform --config " + run_file);
  EXPECT_EQ(config.exit_code, 0) << config.output;
  EXPECT_EQ(read_json(run_file)["config"]["report"], run_file);
}

TEST_F(CliOutputs, ReplacedOutputsKeepTheirPermissionsAndSymlinkTargetsAreNotWritten) {
  std::ofstream(out_) << "OLD";
  ASSERT_EQ(::chmod(out_.c_str(), 0440), 0);
  ASSERT_EQ(run_cli(commands()[0]).exit_code, 0);
  struct stat st;
  ASSERT_EQ(::stat(out_.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 07777, 0440u);
  EXPECT_NE(read_text(out_), "OLD");
  // An output that is a symlink is replaced by the new file; the file it pointed to is kept.
  const std::string victim = test::temp_path("victim.txt"), link = test::temp_path("link.obj");
  std::ofstream(victim) << "precious";
  std::filesystem::create_symlink(victim, link);
  ASSERT_EQ(run_cli("deform " + mesh_ + " --handles " + handles_ + " --out " + link).exit_code, 0);
  EXPECT_EQ(read_text(victim), "precious");
  EXPECT_FALSE(std::filesystem::is_symlink(link));
  EXPECT_EQ(read_mesh(link).mesh.vertex_count(), 55);
}

/// Starts the program with `arguments` (output to /dev/null), sends `signal_number` after
/// `delay`, and returns how it ended: 128 + signal, the exit code, or -1 (killed after 60 s).
int interrupted_run(const std::vector<std::string>& arguments, int signal_number, std::chrono::milliseconds delay) {
  std::vector<char*> argv;
  const std::string program = SQE_CLI_PATH;
  argv.push_back(const_cast<char*>(program.c_str()));
  for (const auto& a : arguments) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
  // The child starts with the default action for the signal, whatever this process inherited:
  // a background job of a non-interactive shell ignores SIGINT, and the CLI keeps an ignored
  // signal ignored (as nohup asks), so the run would not end.
  posix_spawnattr_t attributes;
  posix_spawnattr_init(&attributes);
  sigset_t defaults;
  sigemptyset(&defaults);
  sigaddset(&defaults, signal_number);
  posix_spawnattr_setsigdefault(&attributes, &defaults);
  posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETSIGDEF);
  pid_t pid = -1;
  const int spawned = posix_spawn(&pid, program.c_str(), &actions, &attributes, argv.data(), environ);
  posix_spawnattr_destroy(&attributes);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) return -2;
  std::this_thread::sleep_for(delay);
  ::kill(pid, signal_number);
  int status = 0;
  for (int waited = 0; waited < 600; ++waited) {
    if (::waitpid(pid, &status, WNOHANG) == pid)
      return WIFSIGNALED(status) ? 128 + WTERMSIG(status) : WEXITSTATUS(status);
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  ::kill(pid, SIGKILL);
  ::waitpid(pid, &status, 0);
  return -1;
}

TEST_F(CliOutputs, SignalsRemoveTemporariesAndKeepOldOutputs) {
  const std::string big = test::temp_path("big.obj"), big_handles = test::temp_path("big_handles.txt");
  write_obj(big, planar_grid(150, 150, 15.0, 15.0));
  std::ofstream(big_handles) << "0 0 0\n150 15 0\n22650 0 15\n22800 16 16\n";
  for (const int signal_number : {SIGTERM, SIGINT}) {
    std::ofstream(out_) << "OLD";
    std::ofstream(report_) << "OLD REPORT";
    // A long ARAP run, interrupted while its temporaries exist.
    const int ended = interrupted_run({"deform", big, "--handles", big_handles, "--energy", "arap", "--iterations",
                                       "100000", "--out", out_, "--report", report_},
                                      signal_number, std::chrono::milliseconds(1500));
    EXPECT_EQ(ended, 128 + signal_number);
    EXPECT_EQ(read_text(out_), "OLD") << signal_number;
    EXPECT_EQ(read_text(report_), "OLD REPORT") << signal_number;
    EXPECT_EQ(temporaries_in(dir_), std::vector<std::string>()) << signal_number;
  }
}

TEST_F(CliOutputs, CoincidentTargetsAreRefused) {
  const std::string pins = test::temp_path("pins.txt"), same = test::temp_path("same.txt");
  std::ofstream(pins) << "0 0.5 0.5\n80 0.5 0.5\n";
  std::ofstream(same) << "0 1 1\n54 1 1\n";
  struct Case {
    std::string arguments, message;
  };
  const std::vector<Case> cases = {
      {"parametrize " + patch_ + " --pins " + pins + " --out " + out_,
       "the 2 pins all have the same target (0.5, 0.5): lscm needs 2 distinct targets"},
      {"deform " + mesh_ + " --handles " + same + " --out " + out_,
       "the 2 handles all have the same target (1, 1): asap needs 2 distinct targets"},
      {"deform " + mesh_ + " --handles " + same + " --energy arap --out " + out_,
       "the arap start (asap) needs 2 distinct targets"},
  };
  for (const Case& c : cases) {
    const CliRun run = run_cli(c.arguments);
    EXPECT_EQ(run.exit_code, 1) << c.arguments << "\n" << run.output;
    EXPECT_NE(run.output.find(c.message), std::string::npos) << c.arguments << "\n" << run.output;
    EXPECT_FALSE(std::filesystem::exists(out_)) << c.arguments;
  }
}

TEST_F(CliOutputs, UncheckedOptionsAreRefused) {
  const std::string surface = "deform " + patch_ + " --energy arap --handles " + hard_ + " --out " + out_ + " ";
  const std::string planar = "deform " + mesh_ + " --handles " + handles_ + " --out " + out_ + " ";
  struct Case {
    std::string arguments, message;
    int code;
  };
  const std::vector<Case> cases = {
      {surface + "--soft-handles /nonexistent", "/nonexistent: cannot open", 1},
      {surface + "--soft-handles " + dir_, "is a folder, not a handle file", 1},
      {surface + "--soft-handles " + hard_ + " --soft-weight -5", "--soft-weight must be a finite number > 0, got -5", 1},
      {surface + "--soft-handles " + hard_ + " --soft-weight inf", "--soft-weight must be a finite number > 0, got inf", 1},
      {planar + "--energy arap --tolerance -5", "--tolerance must be a finite number > 0, got -5", 1},
      {planar + "--energy arap --tolerance inf", "--tolerance must be a finite number > 0, got inf", 1},
      {planar + "--energy arap --max-iterations 0", "--max-iterations must be >= 1, got 0", 1},
      {surface + "--tolerance inf", "--tolerance must be a finite number > 0, got inf", 1},
      {"parametrize " + patch_ + " --method arap --tolerance nan --out " + out_, "--tolerance must be a finite number > 0", 1},
      {planar + "--tolerance -5", "--tolerance does not apply to --energy asap", 1},
      {planar + "--threads -1", "--threads must be >= 0", 2},
  };
  for (const Case& c : cases) {
    const CliRun run = run_cli(c.arguments);
    EXPECT_EQ(run.exit_code, c.code) << c.arguments << "\n" << run.output;
    EXPECT_NE(run.output.find(c.message), std::string::npos) << c.arguments << "\n" << run.output;
    EXPECT_FALSE(std::filesystem::exists(out_)) << c.arguments;
  }
}

TEST_F(CliOutputs, TooManyThreadsAreClampedAndTheReportSaysHowMany) {
  for (const std::string& command : {commands()[0], commands()[2]}) {
    const CliRun run = run_cli(command + " --threads 1000000 --report " + report_);
    ASSERT_EQ(run.exit_code, 0) << run.output;
    EXPECT_NE(run.output.find("note: --threads 1000000 is more than the"), std::string::npos) << run.output;
    const Json report = read_json(report_);
    EXPECT_EQ(report["threads"], hardware_thread_count()) << command;
    EXPECT_EQ(report["config"]["threads"], hardware_thread_count()) << command;
  }
}

TEST_F(CliOutputs, DoubtfulResultsSayWhyOnTheSummaryLine) {
  // Handles that mirror the grid: a similarity cannot, so triangles flip.
  const std::string mirror = test::temp_path("mirror.txt");
  std::ofstream(mirror) << "0 0 0\n10 -5 0\n44 0 2\n54 -5 2\n";
  const CliRun flipped = run_cli("deform " + mesh_ + " --handles " + mirror + " --out " + out_);
  ASSERT_EQ(flipped.exit_code, 0) << flipped.output;
  EXPECT_NE(flipped.output.find("WARNING: "), std::string::npos) << flipped.output;
  EXPECT_NE(flipped.output.find("of 80 elements flipped"), std::string::npos) << flipped.output;
  const CliRun capped = run_cli(commands()[0] + " --energy arap --tolerance 1e-300 --max-iterations 2");
  ASSERT_EQ(capped.exit_code, 0) << capped.output;
  EXPECT_NE(capped.output.find("WARNING: did not converge"), std::string::npos) << capped.output;
  const CliRun fine = run_cli(commands()[0]);
  ASSERT_EQ(fine.exit_code, 0) << fine.output;
  EXPECT_EQ(fine.output.find("WARNING"), std::string::npos) << fine.output;
}

TEST_F(CliOutputs, MisleadingMessagesSayWhatIsWrong) {
  const std::string folder = test::temp_path("d.obj"), huge = test::temp_path("huge.obj");
  std::filesystem::create_directories(folder);
  std::ofstream(huge) << "v 0 0 0\nv 1e200 0 0\nv 0 1e200 0\nf 1 2 3\n";
  struct Case {
    std::string arguments, message;
  };
  for (const Case& c : {Case{"check " + folder, "d.obj: is a folder, not a mesh file"},
                        Case{"deform " + folder + " --handles " + handles_ + " --out " + out_, "is a folder, not a mesh file"},
                        Case{"deform " + huge + " --handles " + handles_ + " --out " + out_, "coordinates too large"},
                        Case{"deform " + mesh_ + " --handles " + dir_ + " --out " + out_, "is a folder, not a handle file"}}) {
    const CliRun run = run_cli(c.arguments);
    EXPECT_EQ(run.exit_code, 1) << c.arguments << "\n" << run.output;
    EXPECT_NE(run.output.find(c.message), std::string::npos) << c.arguments << "\n" << run.output;
    EXPECT_EQ(run.output.find("zero area"), std::string::npos) << run.output;
    EXPECT_EQ(run.output.find("0 vertices"), std::string::npos) << run.output;
  }
}

TEST_F(CliOutputs, TheReportNamesItsOutputsByContentAndTheMeshNamesTheRun) {
  // A run killed between the renames of its outputs can leave a new mesh beside an old report:
  // the report's sha256 of the mesh, and the run id in both, show whether they belong together.
  const std::string png = test::temp_path("figure.png");
  for (const std::string& command : commands()) {
    const CliRun run = run_cli(command + " --png " + png + " --report " + report_ + " --threads 1");
    ASSERT_EQ(run.exit_code, 0) << command << "\n" << run.output;
    const Json report = read_json(report_);
    const std::string id = report.value("run", "");
    EXPECT_EQ(id.size(), 16u) << command;
    ASSERT_EQ(report["outputs"].size(), 2u) << report["outputs"].dump();
    EXPECT_EQ(report["outputs"][0]["path"], out_);
    EXPECT_EQ(report["outputs"][0]["role"], "--out");
    EXPECT_EQ(report["outputs"][0]["sha256"], sha256_of_file(out_));
    EXPECT_EQ(report["outputs"][0]["bytes"], std::filesystem::file_size(out_));
    EXPECT_EQ(report["outputs"][1]["sha256"], sha256_of_file(png));
    const std::string mesh_text = read_text(out_);
    EXPECT_EQ(mesh_text.substr(0, mesh_text.find('\n')), "# written by sqe, run " + id) << command;

    // The id names what was computed: other thread counts and output names give the same
    // bytes; another option gives another run.
    const std::string other_out = test::temp_path("other.obj");
    std::string same = command + " --threads 2";
    same.replace(same.find(out_), out_.size(), other_out);
    ASSERT_EQ(run_cli(same).exit_code, 0) << same;
    EXPECT_EQ(read_text(other_out), mesh_text) << same;
    ASSERT_EQ(run_cli(same + " --beta 0.3").exit_code, 0);
    EXPECT_EQ(read_text(other_out).find(id), std::string::npos) << same << " --beta 0.3";
  }
}

}  // namespace
}  // namespace sqe
