// `sqe energies` and `sqe solvers`: what is registered (the built-ins and a linking program's
// own), with the options each takes, as --energy, --methods and --solver accept them.
#include <fmt/format.h>

#include "commands.h"
#include "sqe/energy_registry.h"
#include "sqe/errors.h"
#include "sqe/linear_solver.h"

namespace sqe::cli {
namespace {

/// A command without options that prints a listing.
class ListingCommand : public Command {
 public:
  ListingCommand(CLI::App& program, const char* name, const char* description, void (*print)())
      : app_(program.add_subcommand(name, description)), print_(print) {}
  int run() override {
    print_();
    return 0;
  }
  const CLI::App& app() const override { return *app_; }

 private:
  CLI::App* app_;
  void (*print_)();
};

void print_energies() {
  fmt::print("{:<16} {:<8} {:<12} {:<13} {}\n", "energy", "mesh", "residual", "solve", "summary");
  for (const EnergyDescription& e : registered_energies()) {
    fmt::print("{:<16} {:<8} {:<12} {:<13} {}\n", e.name, to_string(e.mesh_kind), to_string(e.discretisation),
               to_string(e.solve), e.summary);
    for (const EnergyOption& option : e.options) fmt::print("{:<16} option {}\n", "", option.describe());
    if (e.reference) fmt::print("{:<16} reference: ceres (deform --reference ceres)\n", "");
  }
  fmt::print("Options follow the name: --energy NAME:key=value,... (compare: NAME:key=value:beta=B).\n");
}

void print_solvers() {
  fmt::print("{:<12} {}\n", "solver", "options of its own");
  for (const std::string& name : linear_solver_names()) {
    const std::vector<std::string> keys = linear_solver_option_keys(name);
    fmt::print("{:<12} {}\n", name, keys.empty() ? "-" : join_names(keys));
  }
  fmt::print("Every solver also takes {}: --solver NAME:key=value,...\n", join_names(builtin_solver_option_keys()));
}

}  // namespace

std::unique_ptr<Command> add_energies_command(CLI::App& program) {
  return std::make_unique<ListingCommand>(program, "energies", "list the registered energies and their options",
                                          print_energies);
}

std::unique_ptr<Command> add_solvers_command(CLI::App& program) {
  return std::make_unique<ListingCommand>(program, "solvers", "list the registered linear solvers and their options",
                                          print_solvers);
}

}  // namespace sqe::cli
