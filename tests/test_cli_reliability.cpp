// Outputs all or nothing and never over an input; degenerate constraints and unchecked
// options refused up front; results that should not pass unremarked say so on the summary line.
#include <fcntl.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <thread>

#include "sqe/io/handles_io.h"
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
  const CliRun bad_mesh_format = run_cli("deform " + mesh_ + " --handles " + handles_ + " --out " + test::temp_path("x.step"));
  EXPECT_EQ(bad_mesh_format.exit_code, 1);
  EXPECT_NE(bad_mesh_format.output.find("unknown output format '.step' (known: .obj .off .ply .mesh .stl .vtk .vtu)"), std::string::npos) << bad_mesh_format.output;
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
      {planar + "--energy arap --max-iterations 0", "option --max-iterations needs an integer in [1, 1000000], got '0'", 2},
      {surface + "--tolerance inf", "--tolerance must be a finite number > 0, got inf", 1},
      {"parametrize " + patch_ + " --method arap --tolerance nan --out " + out_, "--tolerance must be a finite number > 0", 1},
      {planar + "--tolerance -5", "--tolerance does not apply to --energy asap", 1},
      {planar + "--threads -1", "option --threads needs an integer in [0, 1000000], got '-1'", 2},
      {planar + "--energy arap --iterations -1", "option --iterations needs an integer in [0, 1000000], got '-1'", 2},
      {planar + "--energy arap --iterations 4294967299", "option --iterations needs an integer in [0, 1000000]", 2},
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

namespace sqe {
namespace {

/// A run file with `text`, in the test's folder.
std::string run_file_with(const std::string& name, const std::string& text) {
  const std::string path = test::temp_path(name);
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

TEST_F(CliOutputs, RunFilesAreCheckedAsTheCommandLineIs) {
  const std::string planar = "deform " + mesh_ + " --handles " + handles_ + " --out " + out_ + " --config ";
  const std::string deep = std::string("{\"mesh\": ") + std::string(100000, '[') + std::string(100000, ']') + "}";
  std::string many_keys = "{";
  for (int k = 0; k < 100000; ++k) many_keys += (k ? ",\"k" : "\"k") + std::to_string(k) + "\":0";
  many_keys += "}";
  const std::string huge = "{\"titles\": [" + std::string(17u << 20, ' ') + "]}";
  struct Case {
    std::string arguments, message;
    int code;
  };
  const std::vector<Case> cases = {
      {planar + run_file_with("deep.json", deep), "deep.json: nested deeper than the 32 levels a run file may be", 1},
      {planar + run_file_with("shallow.json", "{\"mesh\": [[[[[1]]]]]}"),
       "shallow.json: key 'mesh' needs a string, got an array of 1 items", 2},
      {planar + run_file_with("keys.json", many_keys), "keys.json: unknown key 'k0'", 2},
      {planar + run_file_with("huge.json", huge), "huge.json: larger than the 16 MB a run file may be", 1},
      {planar + run_file_with("twice.json", "{\"beta\": 0.2, \"beta\": 0.3}"), "twice.json: key 'beta' given twice", 1},
      {planar + run_file_with("nul.json", "{\"energy\": \"arap\\u0000x\"}"),
       "nul.json: key 'energy' needs a string without NUL characters", 2},
      {planar + run_file_with("wrap.json", "{\"energy\": \"arap\", \"iterations\": 4294967299}"),
       "wrap.json: key 'iterations' needs an integer in [0, 1000000], got 4294967299", 2},
      {planar + run_file_with("max.json", "{\"energy\": \"arap\", \"iterations\": 18446744073709551615}"),
       "max.json: key 'iterations' needs an integer in [0, 1000000], got 18446744073709551615", 2},
      {planar + run_file_with("cap.json", "{\"energy\": \"arap\", \"max-iterations\": 4294967297}"),
       "cap.json: key 'max-iterations' needs an integer in [1, 1000000]", 2},
      {planar + run_file_with("million.json", "{\"energy\": \"arap\", \"iterations\": 1000000000}"),
       "million.json: key 'iterations' needs an integer in [0, 1000000]", 2},
      {planar + run_file_with("minus.json", "{\"energy\": \"arap\", \"iterations\": -1}"),
       "minus.json: key 'iterations' needs an integer in [0, 1000000], got -1", 2},
      {planar + run_file_with("threads.json", "{\"threads\": 4294967296}"),
       "threads.json: key 'threads' needs an integer in [0, 1000000]", 2},
      {planar + run_file_with("fraction.json", "{\"threads\": 1.5}"), "key 'threads' needs an integer in [0, 1000000], got 1.5",
       2},
      {"flow " + mesh_ + " --out-dir " + test::temp_path("flow") + " --config " +
           run_file_with("steps.json", "{\"steps\": 4294967298}"),
       "steps.json: key 'steps' needs an integer in [1, 1000000]", 2},
      {planar + dir_, ": is a folder, not a run file", 1},
      {planar + run_file_with("broken.json", "{\"mesh\": \"" + std::string(100000, 'x') + "\""),
       "broken.json: not a JSON run file", 1},
  };
  for (const Case& c : cases) {
    const CliRun run = run_cli(c.arguments);
    EXPECT_EQ(run.exit_code, c.code) << c.arguments.substr(0, 300) << "\n" << run.output.substr(0, 2000);
    EXPECT_NE(run.output.find(c.message), std::string::npos) << c.arguments.substr(0, 300) << "\n" << run.output.substr(0, 2000);
    EXPECT_LT(run.output.size(), 1500u) << "a message quotes only an excerpt: " << run.output.substr(0, 300);
    EXPECT_FALSE(std::filesystem::exists(out_)) << c.arguments.substr(0, 300);
    EXPECT_FALSE(std::filesystem::exists(test::temp_path("flow")));
  }
  // Relative paths in a run file are resolved against the working directory, not the run file's
  // folder.
  std::filesystem::create_directories(dir_ + "/runs");
  std::ofstream(dir_ + "/runs/relative.json") << Json{{"mesh", "grid.obj"}, {"handles", "handles.txt"}, {"out", "rel.obj"}}.dump();
  const CliRun relative = run_cli("deform --config runs/relative.json", dir_);
  EXPECT_EQ(relative.exit_code, 0) << relative.output;
  EXPECT_TRUE(std::filesystem::exists(dir_ + "/rel.obj"));
  EXPECT_FALSE(std::filesystem::exists(dir_ + "/runs/rel.obj"));
}

TEST_F(CliOutputs, InputsThatNeverEndAndOverlongLinesAreRefused) {
  const std::string zero_mesh = test::temp_path("z.obj"), flow_dir = test::temp_path("flow");
  std::filesystem::create_symlink("/dev/zero", zero_mesh);
  const std::string long_handles = test::temp_path("long.txt"), long_mesh = test::temp_path("long.obj");
  std::ofstream(long_handles) << "0 0 0\n44 " << std::string(2u << 20, '1') << " 2\n";
  std::ofstream(long_mesh) << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf" << std::string(2u << 20, ' ') << "1 2 3\n";
  const std::string planar = "deform " + mesh_ + " --out " + out_ + " --handles ";
  struct Case {
    std::string arguments, message;
  };
  const std::vector<Case> cases = {
      {"check " + zero_mesh, "z.obj: is not a regular file"},
      {"check " + zero_mesh + " --report " + report_, "z.obj: is not a regular file"},
      {planar + "/dev/zero", "/dev/zero: is not a regular file"},
      {"select " + mesh_ + " --spec-file /dev/zero --out " + out_, "/dev/zero: is not a regular file"},
      {"flow " + mesh_ + " --paths /dev/zero --out-dir " + flow_dir, "/dev/zero: is not a regular file"},
      {planar + long_handles, "long.txt:2: line longer than the 1 MiB a line may be"},
      {"check " + long_mesh, "long.obj:4: line longer than the 1 MiB a line may be"},
  };
  for (const Case& c : cases) {
    const CliRun run = run_cli(c.arguments);
    EXPECT_EQ(run.exit_code, 1) << c.arguments << "\n" << run.output.substr(0, 2000);
    EXPECT_NE(run.output.find(c.message), std::string::npos) << c.arguments << "\n" << run.output.substr(0, 2000);
    EXPECT_LT(run.output.size(), 1500u) << c.arguments;
    EXPECT_FALSE(std::filesystem::exists(out_)) << c.arguments;
    EXPECT_FALSE(std::filesystem::exists(report_)) << c.arguments;
    EXPECT_FALSE(std::filesystem::exists(flow_dir)) << c.arguments;
    EXPECT_EQ(temporaries_in(dir_), std::vector<std::string>()) << c.arguments;
  }
  // A token as long as a line is quoted only in part.
  const std::string long_index = test::temp_path("index.txt");
  std::ofstream(long_index) << std::string(500000, '7') << " 0 0\n";
  const CliRun quoted = run_cli(planar + long_index);
  EXPECT_EQ(quoted.exit_code, 1) << quoted.output.substr(0, 2000);
  EXPECT_NE(quoted.output.find("index.txt:1: "), std::string::npos) << quoted.output.substr(0, 2000);
  EXPECT_LT(quoted.output.size(), 1500u);
}

TEST_F(CliOutputs, BothFilesOfATetGenPairAreInputs) {
  const std::string node = test::temp_path("t.node"), ele = test::temp_path("t.ele");
  std::ofstream(node) << "5 3 0 0\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n5 1 1 1\n";
  const std::string ele_text = "2 4 0\n1 1 2 3 4\n2 2 3 4 5\n";
  std::ofstream(ele) << ele_text;
  std::ofstream(hard_) << "0 0 0 0\n4 1 1 1.5\n";
  for (const std::string& arguments :
       {"check " + node + " --report " + ele, "check " + ele + " --report " + node,
        "deform " + node + " --handles " + hard_ + " --out " + out_ + " --report " + ele,
        "select " + node + " fixed box 0 0 0 0.5 0.5 0.5 --out " + ele}) {
    const CliRun run = run_cli(arguments);
    EXPECT_EQ(run.exit_code, 1) << arguments << "\n" << run.output;
    EXPECT_NE(run.output.find("is the same file as the mesh"), std::string::npos) << arguments << "\n" << run.output;
    EXPECT_EQ(read_text(ele), ele_text) << arguments;
    EXPECT_FALSE(std::filesystem::exists(out_)) << arguments;
  }
  // The run id hashes the .ele too: two tet meshes that share a .node get two ids.
  std::ofstream(test::temp_path("u.node")) << read_text(node);
  std::ofstream(test::temp_path("u.ele")) << "2 4 0\n1 2 3 4 5\n2 1 2 3 4\n";
  const std::string report_u = test::temp_path("u.json");
  ASSERT_EQ(run_cli("check " + node + " --report " + report_).exit_code, 0);
  ASSERT_EQ(run_cli("check " + test::temp_path("u.node") + " --report " + report_u).exit_code, 0);
  EXPECT_NE(read_json(report_)["run"], read_json(report_u)["run"]);
}

TEST_F(CliOutputs, MotionsThatLeaveTheRangeOfNumbersAreRefusedWithTheirLine) {
  const std::string regions = test::temp_path("regions.txt"), paths = test::temp_path("paths.txt");
  struct Case {
    std::string text, message;
  };
  const std::string patch_region = "fixed box -2 -2 -2 2 -0.5 2\nmoved box -2 0.5 -2 2 2 2 ";
  // Finite numbers whose composition is not: a quarter turn about a far centre.
  std::ofstream(regions) << "fixed box -1 -1 5 1\nmoved box -1 1.5 5 3 rotate 90 about 1e308 1e308\n";
  for (const std::string& command : {"deform " + mesh_ + " --handles ", "select " + mesh_ + " --spec-file "}) {
    const CliRun run = run_cli(command + regions + " --out " + out_);
    EXPECT_EQ(run.exit_code, 1) << command << run.output;
    EXPECT_NE(run.output.find("regions.txt:2: the target of vertex 33 is not finite"), std::string::npos)
        << command << run.output;
    EXPECT_FALSE(std::filesystem::exists(out_));
  }
  // A huge axis is a direction like any other: the same targets as the unit axis.
  const std::string unit = test::temp_path("unit.txt"), huge = test::temp_path("huge.txt");
  std::ofstream(unit) << patch_region << "rotate 30 axis 1 1 1 about 0 0 0\n";
  std::ofstream(huge) << patch_region << "rotate 30 axis 1e200 1e200 1e200 about 0 0 0\n";
  const std::string unit_out = test::temp_path("unit_h.txt"), huge_out = test::temp_path("huge_h.txt");
  ASSERT_EQ(run_cli("select " + patch_ + " --spec-file " + unit + " --out " + unit_out).exit_code, 0);
  const CliRun huge_run = run_cli("select " + patch_ + " --spec-file " + huge + " --out " + huge_out);
  ASSERT_EQ(huge_run.exit_code, 0) << huge_run.output;
  const HandleSet by_unit = read_handles(unit_out, 81, 3), by_huge = read_handles(huge_out, 81, 3);
  EXPECT_EQ(by_unit.vertices, by_huge.vertices);
  EXPECT_TRUE(by_unit.positions.isApprox(by_huge.positions, 1e-14)) << by_huge.positions;
  // A rotation by a huge angle is an angle (reduced modulo 360), not a scaling by NaN.
  std::ofstream(huge) << patch_region << "rotate 1e308 axis 0 0 1 about 0 0 0\n";
  const CliRun angle = run_cli("select " + patch_ + " --spec-file " + huge + " --out " + huge_out);
  EXPECT_EQ(angle.exit_code, 0) << angle.output;
  EXPECT_EQ(read_text(huge_out).find("nan"), std::string::npos);
  // Paths: a rigid motion or keyframes whose positions or velocities overflow.
  for (const Case& c : {Case{"rigid 0-10 angle 1e308\n", "paths.txt:1: angle 1e308 is more than the 1e9 degrees"},
                        Case{"rigid 0-10 translate 1e308 1e308 about 1e308 1e308\n",
                             "paths.txt:1: the rigid motion moves its vertices out of range"},
                        Case{"0.25 20 1 1\n0.5 20 1e308 0\n", "paths.txt:2: the path of vertex 20 moves too fast"}}) {
    std::ofstream(paths) << c.text;
    const std::string flow_dir = test::temp_path("flow");
    const CliRun run = run_cli("flow " + mesh_ + " --paths " + paths + " --out-dir " + flow_dir);
    EXPECT_EQ(run.exit_code, 1) << c.text << run.output;
    EXPECT_NE(run.output.find(c.message), std::string::npos) << c.text << run.output;
    EXPECT_FALSE(std::filesystem::exists(flow_dir));
  }
}

TEST_F(CliOutputs, SelectWritesASpecWithALineBreakAsOneCommentLine) {
  const CliRun run = run_cli("select " + mesh_ + " 'fixed box -1 -1 0.5 5\n10 4 1.5' --out " + out_);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const std::string text = read_text(out_);
  EXPECT_EQ(text.substr(0, text.find('\n') + 1),
            "# index x y (0-based), written by sqe select from 'fixed box -1 -1 0.5 5\\n10 4 1.5'\n");
  const HandleSet handles = read_handles(out_, 55, 2);
  EXPECT_EQ(handles.vertices.size(), 11u);
}

/// The frame files (frame_*) in `dir`, sorted.
std::vector<std::string> frames_in(const std::string& dir) {
  std::vector<std::string> found;
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    if (entry.path().filename().string().rfind("frame_", 0) == 0) found.push_back(entry.path().filename().string());
  std::sort(found.begin(), found.end());
  return found;
}

TEST_F(CliOutputs, AFlowReplacesTheFramesOfAnEarlierLongerOne) {
  const std::string paths = test::temp_path("paths.txt"), flow_dir = test::temp_path("flow");
  std::ofstream(paths) << "rigid 0-10 angle 0\nrigid 44-54 angle 30\n";
  const std::string flow = "flow " + mesh_ + " --paths " + paths + " --out-dir " + flow_dir;
  ASSERT_EQ(run_cli(flow + " --steps 8").exit_code, 0);
  EXPECT_EQ(frames_in(flow_dir).size(), 18u);
  const CliRun shorter = run_cli(flow + " --steps 4");
  ASSERT_EQ(shorter.exit_code, 0) << shorter.output;
  std::vector<std::string> expected;
  for (int step = 0; step <= 4; ++step)
    for (const char* ext : {".obj", ".vtu"}) {
      char name[32];
      std::snprintf(name, sizeof name, "frame_%04d%s", step, ext);
      expected.push_back(name);
    }
  EXPECT_EQ(frames_in(flow_dir), expected);
  EXPECT_EQ(read_json(flow_dir + "/report.json")["frames"].size(), 5u);
  EXPECT_EQ(temporaries_in(flow_dir), std::vector<std::string>());
  // A file of the user's that only looks like a frame, not listed by the old flow.pvd, stays.
  std::ofstream(flow_dir + "/frame_0099.obj") << "mine";
  ASSERT_EQ(run_cli(flow + " --steps 2").exit_code, 0);
  EXPECT_EQ(read_text(flow_dir + "/frame_0099.obj"), "mine");
  EXPECT_FALSE(std::filesystem::exists(flow_dir + "/frame_0003.obj"));
}

TEST_F(CliOutputs, ConcurrentFlowsIntoOneFolderLeaveTheSetOfOneRun) {
  const std::string paths = test::temp_path("paths.txt"), flow_dir = test::temp_path("flow");
  std::ofstream(paths) << "rigid 0-10 angle 0\nrigid 44-54 angle 30\n";
  const std::string flow = std::string(SQE_CLI_PATH) + " flow " + mesh_ + " --paths " + paths + " --out-dir " +
                           flow_dir + " --steps 40";
  const CliRun both = run_shell(flow + " --beta 0.1 & " + flow + " --beta 0.2 & wait");
  ASSERT_EQ(both.exit_code, 0) << both.output;
  const std::string run = read_json(flow_dir + "/report.json")["run"];
  for (const std::string& name : frames_in(flow_dir)) {
    if (name.size() < 4 || name.substr(name.size() - 4) != ".obj") continue;
    const std::string text = read_text(flow_dir + "/" + name);
    EXPECT_EQ(text.substr(0, text.find('\n')), "# written by sqe, run " + run) << name;
  }
  EXPECT_EQ(temporaries_in(flow_dir), std::vector<std::string>());
}

TEST_F(CliOutputs, AFlowOfManyStepsNeedsFewDescriptorsAndCleansUpOnSignals) {
  const std::string paths = test::temp_path("paths.txt"), flow_dir = test::temp_path("flow");
  std::ofstream(paths) << "rigid 0-10 angle 0\nrigid 44-54 angle 30\n";
  const std::string flow = std::string(SQE_CLI_PATH) + " flow " + mesh_ + " --paths " + paths + " --out-dir " + flow_dir;
  // 300 steps: 600 frames and 4 more outputs under a limit of 64 open files.
  const CliRun limited = run_shell("ulimit -n 64 && " + flow + " --steps 300");
  ASSERT_EQ(limited.exit_code, 0) << limited.output;
  EXPECT_EQ(frames_in(flow_dir).size(), 602u);
  std::filesystem::remove_all(flow_dir);
  // A reader that goes away (SIGPIPE) after the first line of the log, and SIGTERM, with
  // thousands of temporaries: none stays, nor the folder the run made.
  const CliRun piped = run_shell(flow + " --steps 600 --verbose 2>&1 | head -1");
  EXPECT_EQ(piped.exit_code, 0) << piped.output;
  EXPECT_FALSE(std::filesystem::exists(flow_dir)) << temporaries_in(flow_dir).size() << " temporaries left";
  const int ended = interrupted_run({"flow", mesh_, "--paths", paths, "--out-dir", flow_dir, "--steps", "5000"}, SIGTERM,
                                    std::chrono::milliseconds(700));
  EXPECT_EQ(ended, 128 + SIGTERM);
  EXPECT_FALSE(std::filesystem::exists(flow_dir)) << temporaries_in(flow_dir).size() << " temporaries left";
}

TEST_F(CliOutputs, CapsAndEarlyChecksStopRunsBeforeTheirWork) {
  const std::string big = test::temp_path("big.obj"), big_handles = test::temp_path("big_handles.txt");
  write_obj(big, planar_grid(60, 60, 15.0, 15.0));
  std::ofstream(big_handles) << "0 0 0\n60 15 0\n3660 0 15\n3720 16 16\n";
  const CliRun limited = run_cli("deform " + big + " --handles " + big_handles +
                                 " --energy arap --iterations 1000000 --time-limit 0.5 --out " + out_ + " --report " + report_);
  EXPECT_EQ(limited.exit_code, 1) << limited.output;
  EXPECT_NE(limited.output.find("time limit of 0.5 s reached (--time-limit) in arap step"), std::string::npos)
      << limited.output;
  EXPECT_FALSE(std::filesystem::exists(out_));
  EXPECT_FALSE(std::filesystem::exists(report_));
  EXPECT_EQ(temporaries_in(dir_), std::vector<std::string>());
  const CliRun negative = run_cli(commands()[0] + " --time-limit -1");
  EXPECT_EQ(negative.exit_code, 2) << negative.output;
  EXPECT_NE(negative.output.find("--time-limit needs a finite number of seconds >= 0, got -1"), std::string::npos)
      << negative.output;
  // A figure wider than a PNG may be is refused before anything is read.
  std::string results;
  for (int k = 0; k < 80; ++k) results += " " + test::temp_path("missing.obj");
  const CliRun wide = run_cli("render " + test::temp_path("wide.png") + " --rest " + mesh_ + results);
  EXPECT_EQ(wide.exit_code, 1) << wide.output.substr(0, 2000);
  EXPECT_NE(wide.output.find("wide.png: 80 panels make a figure"), std::string::npos) << wide.output.substr(0, 2000);
  // Folders: a demo folder that is a file is refused in words, and a failed run removes the
  // folders it made.
  const CliRun demo = run_cli("demo --out-dir " + mesh_);
  EXPECT_EQ(demo.exit_code, 1) << demo.output;
  EXPECT_NE(demo.output.find("grid.obj (--out-dir): '" + mesh_ + "' is not a folder"), std::string::npos) << demo.output;
  EXPECT_EQ(demo.output.find("filesystem error"), std::string::npos) << demo.output;
  const CliRun failed_flow = run_cli("flow " + mesh_ + " --paths " + test::temp_path("none.txt") + " --out-dir " +
                                     dir_ + "/made/deeper");
  EXPECT_EQ(failed_flow.exit_code, 1) << failed_flow.output;
  EXPECT_FALSE(std::filesystem::exists(dir_ + "/made"));
}

}  // namespace
}  // namespace sqe
