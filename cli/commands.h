#pragma once
// The program's subcommands. Each registers its options on the CLI11 app when it is created and
// runs after parsing when it was the one chosen.
#include <memory>

#include <CLI/CLI.hpp>

namespace sqe::cli {

class Command {
 public:
  virtual ~Command() = default;
  /// The chosen subcommand's work; returns the exit code. Throws UsageError (exit 2) or
  /// sqe::Error (exit 1).
  virtual int run() = 0;
  /// The subcommand this object registered.
  virtual const CLI::App& app() const = 0;
};

std::unique_ptr<Command> add_deform_command(CLI::App& program);
std::unique_ptr<Command> add_parametrize_command(CLI::App& program);
std::unique_ptr<Command> add_render_command(CLI::App& program);
std::unique_ptr<Command> add_demo_command(CLI::App& program);
std::unique_ptr<Command> add_check_command(CLI::App& program);
std::unique_ptr<Command> add_flow_command(CLI::App& program);
std::unique_ptr<Command> add_select_command(CLI::App& program);
/// `sqe energies` / `sqe solvers`: the registered energies and solvers with their options.
std::unique_ptr<Command> add_energies_command(CLI::App& program);
std::unique_ptr<Command> add_solvers_command(CLI::App& program);
#ifdef SQE_WITH_EDITOR
std::unique_ptr<Command> add_edit_command(CLI::App& program);
#endif
#ifdef SQE_WITH_REFERENCES
std::unique_ptr<Command> add_compare_command(CLI::App& program);
#endif

}  // namespace sqe::cli
