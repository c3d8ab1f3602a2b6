// docs/tutorial.md runs as written: in an empty folder holding the three meshes it starts from
// (generated here, as a user's own would be given), every "<!-- file: NAME -->" block is written
// to NAME and every line of its ```sh blocks is run in order and must succeed. With
// SQE_TUTORIAL_IMAGES=DIR the figures the commands wrote (tutorial_*.png) are copied to DIR:
// scripts/make-tutorial-images.sh regenerates docs/images that way.
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "sqe/io/mesh_io.h"
#include "sqe/mesh_generators.h"
#include "test_cli_support.h"
#include "test_support.h"

namespace sqe {
namespace {

struct Tutorial {
  std::vector<std::pair<std::string, std::string>> files;  // name, content
  std::vector<std::string> commands;
};

/// The files and commands of a Markdown page, in order of appearance (files first is enough: every
/// file block of the tutorial comes before the commands that read it).
Tutorial read_tutorial(const std::string& path) {
  std::ifstream in(path);
  Tutorial t;
  std::string line, pending_file;
  enum { none, sh, file } inside = none;
  while (std::getline(in, line)) {
    if (inside == none) {
      if (line.rfind("<!-- file: ", 0) == 0) pending_file = line.substr(11, line.find(" -->") - 11);
      else if (line == "```sh") inside = sh;
      else if (line.rfind("```", 0) == 0 && !pending_file.empty()) {
        inside = file;
        t.files.emplace_back(pending_file, "");
        pending_file.clear();
      }
    } else if (line.rfind("```", 0) == 0) {
      inside = none;
    } else if (inside == sh) {
      if (!line.empty() && line[0] != '#') t.commands.push_back(line);
    } else {
      t.files.back().second += line + "\n";
    }
  }
  return t;
}

TEST(Tutorial, EveryCommandRunsOnTheMeshesItStartsFrom) {
  const std::string dir = test::temp_path("tutorial");
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  write_mesh(dir + "/shape.obj", planar_grid(40, 8, 5.0, 1.0));
  write_mesh(dir + "/patch.obj", curved_patch(20, 0.4));
  write_mesh(dir + "/block.mesh", tet_box(12, 3, 3, 4.0, 1.0, 1.0));
  const Tutorial t = read_tutorial(std::string(SQE_SOURCE_DIR) + "/docs/tutorial.md");
  ASSERT_GE(t.files.size(), 3u);
  ASSERT_GE(t.commands.size(), 9u);
  for (const auto& [name, content] : t.files) std::ofstream(dir + "/" + name) << content;
  for (const std::string& command : t.commands) {
    ASSERT_EQ(command.rfind("sqe ", 0), 0u) << "docs/tutorial.md: not an sqe command: " << command;
    const CliRun run = run_cli(command.substr(4), dir);
    EXPECT_EQ(run.exit_code, 0) << command << "\n" << run.output;
    std::cout << "$ " << command << "\n" << run.output;
  }
  // What the page says the first command prints.
  const CliRun check = run_cli("check shape.obj", dir);
  EXPECT_NE(check.output.find("shape.obj: bounding box (0 0 0) to (5 1 0), diagonal 5.09902"), std::string::npos)
      << check.output;
  int figures = 0;
  const char* images = std::getenv("SQE_TUTORIAL_IMAGES");
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("tutorial_", 0) != 0 || entry.path().extension() != ".png") continue;
    ++figures;
    if (images)
      std::filesystem::copy_file(entry.path(), std::string(images) + "/" + name,
                                 std::filesystem::copy_options::overwrite_existing);
  }
  EXPECT_GE(figures, 3);
}

}  // namespace
}  // namespace sqe
