#include "sqe/cli.h"

#include <exception>
#include <iostream>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <spdlog/sinks/stdout_sinks.h>
#include <spdlog/spdlog.h>

#include "commands.h"
#include "usage_error.h"
#include "version.h"
#include "sqe/errors.h"
#include "sqe/io/atomic_file.h"
#ifdef SQE_WITH_REFERENCES
#include "sqe/references/energy_reference.h"  // the built-in energies' Ceres references
#endif

namespace sqe::cli {
namespace {

constexpr const char* kFooter =
    "Every command also reads its options from a JSON run file (--config FILE, the same keys as the long\n"
    "options; options given on the command line override it). A report's \"config\" object is such a\n"
    "file: `sqe deform --config report.json` repeats a run. Handle files: one line per vertex,\n"
    "'index x y' (0-based; surfaces 'index x y z'), '#' comments, or regions ('fixed box ...',\n"
    "'moved sphere ... translate ...'; docs/handles.md; sqe select lists what a region selects).";

}  // namespace

int run(int argc, char** argv) {
  // Notes and progress go to stderr through spdlog, results to stdout.
  auto logger = spdlog::get("sqe");
  if (!logger) logger = spdlog::stderr_logger_st("sqe");
  logger->set_pattern("%v");
  spdlog::set_default_logger(logger);
  remove_temporaries_on_signals();  // an interrupted run leaves no .NAME.sqe-XXXXXX behind

  CLI::App program("sqe: smoothed quadratic energies on meshes", "sqe");
  program.footer(kFooter);
  program.allow_extras();  // an unknown command is refused below, in the program's words
  program.require_subcommand(0, 1);
  program.set_version_flag("--version", version_line(), "Print the program's version and exit");
  std::vector<std::unique_ptr<Command>> commands;
  commands.push_back(add_deform_command(program));
  commands.push_back(add_parametrize_command(program));
  commands.push_back(add_render_command(program));
  commands.push_back(add_demo_command(program));
  commands.push_back(add_check_command(program));
  commands.push_back(add_flow_command(program));
  commands.push_back(add_select_command(program));
#ifdef SQE_WITH_EDITOR
  commands.push_back(add_edit_command(program));
#endif
#ifdef SQE_WITH_REFERENCES
  commands.push_back(add_compare_command(program));
#endif
  commands.push_back(add_energies_command(program));
  commands.push_back(add_solvers_command(program));
  std::string known;
  for (const auto& c : commands) known += (known.empty() ? "" : ", ") + c->app().get_name();

  try {
    try {
      if (argc == 2 && std::string(argv[1]) == "help") {  // "sqe help", as before CLI11
        std::cout << program.help();
        return 0;
      }
      program.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
      return program.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
      return program.exit(e);
    } catch (const CLI::CallForVersion& e) {
      return program.exit(e);
    } catch (const CLI::ParseError& e) {
      throw UsageError(e.what());
    }
    for (const auto& c : commands)
      if (c->app().parsed()) return c->run();
    if (!program.remaining().empty())
      throw UsageError(fmt::format("unknown command '{}' (known: {})", program.remaining().front(), known));
    std::cerr << program.help();
    return 2;
  } catch (const UsageError& e) {
    fmt::print(stderr, "sqe: {}\nsqe: run 'sqe --help' or 'sqe COMMAND --help' for the options\n", e.what());
    return 2;
  } catch (const Error& e) {
    fmt::print(stderr, "sqe: error: {}\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    fmt::print(stderr, "sqe: error: {}\n", e.what());
    return 1;
  }
}

}  // namespace sqe::cli
