#pragma once
// Running the sqe program from the tests (test_cli.cpp, test_cli_reliability.cpp).
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace sqe {
namespace {

struct CliRun {
  int exit_code;
  std::string output;  // stdout and stderr
};

/// Runs `command` with /bin/sh; stdout and stderr together, and the exit code (128 + signal when
/// it was killed).
inline CliRun run_shell(const std::string& command) {
  CliRun run{-1, ""};
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (!pipe) return run;
  std::array<char, 4096> buffer;
  size_t n;
  while ((n = fread(buffer.data(), 1, buffer.size(), pipe)) > 0) run.output.append(buffer.data(), n);
  const int status = pclose(pipe);
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return run;
}

/// Runs `program` with `arguments` (in `dir` when given); stdout and stderr together.
inline CliRun run_program(const std::string& program, const std::string& arguments, const std::string& dir = "") {
  return run_shell((dir.empty() ? "" : "cd '" + dir + "' && ") + program + " " + arguments);
}

/// Runs the sqe program with `arguments` (in `dir` when given); stdout and stderr together.
inline CliRun run_cli(const std::string& arguments, const std::string& dir = "") {
  return run_program(SQE_CLI_PATH, arguments, dir);
}

inline std::string read_text(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

/// `text` without the run id of a mesh header (", run 0123456789abcdef"): for comparing the
/// results of runs that differ in their inputs' spelling, not in what they compute.
inline std::string without_run_id(std::string text) {
  const std::string mark = ", run ";
  const size_t at = text.find(mark);
  if (at != std::string::npos && at + mark.size() + 16 <= text.size()) text.erase(at, mark.size() + 16);
  return text;
}

using Json = nlohmann::ordered_json;

/// The report at `path`; a null value (and a test failure) when it is not JSON.
inline Json read_json(const std::string& path) {
  try {
    return Json::parse(read_text(path));
  } catch (const Json::exception& e) {
    ADD_FAILURE() << path << ": " << e.what();
    return Json();
  }
}

}  // namespace
}  // namespace sqe
