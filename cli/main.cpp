// The sqe program. Exit codes: 0 success, 1 bad input or failed solve, 2 usage error.
#include <exception>
#include <iostream>

#include "arguments.h"
#include "commands.h"
#include "sqe/linear_solver.h"
#include "sqe/apps/planar_deformation.h"
#include "sqe/errors.h"

namespace {

void print_usage(std::ostream& out) {
  out << "usage:\n"
         "  sqe deform MESH --handles FILE --out OUT.obj [--energy asap|larap|arap|poisson] [--beta B]\n"
         "                  [--solver NAME[:key=value,...]] [--threads N] [--report REPORT.json]\n"
         "                  [--iterations K | --tolerance T [--max-iterations N]] [--init asap|larap|rest]\n"
         "                  [--regularizer energy-smoothness|none|tikhonov-u1|u2|d1|d2|identity]\n"
         "                  [--scale-invariant] [--triangulate]\n"
         "                  [--png OUT.png|OUT.svg]\n"
         "                  surfaces (3D): --energy arap, handles 'index x y z', [--soft-handles FILE]\n"
         "                  [--soft-weight W] [--init rigid-fit|rest]\n"
         "  sqe parametrize MESH --out OUT.obj [--method lscm|arap] [--beta B] [--pins FILE]\n"
         "                  [--report R.json] [--iterations K] [--solver NAME] [--png OUT.png] [--init lscm|harmonic]\n"
         "                  [--scale-invariant]   (pins: 'index u v'; default: two far boundary vertices)\n"
         "  sqe render OUT.png|OUT.svg --rest REST_MESH RESULT_MESH... [--handles FILE] [--titles a,b,...]\n"
         "                  [--energy asap|larap|arap]\n"
         "  sqe demo [--out-dir DIR] [--energy NAME] [--solver NAME] [--threads N]\n"
         "  sqe check MESH [--triangulate] [--allow-unreferenced]\n"
         "solvers:";
  for (const auto& n : sqe::linear_solver_names()) out << " " << n;
  out << "\nenergies:";
  for (const auto& n : sqe::planar_deformation_energies()) out << " " << n;
  out << "\nhandle files: one line per vertex, 'index x y' (0-based), '#' comments\n";
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> all(argv + 1, argv + argc);
  if (all.empty() || all[0] == "--help" || all[0] == "-h" || all[0] == "help") {
    print_usage(all.empty() ? std::cerr : std::cout);
    return all.empty() ? 2 : 0;
  }
  const std::string command = all[0];
  const std::vector<std::string> args(all.begin() + 1, all.end());
  try {
    if (command == "deform") return sqe::cli::deform_command(args);
    if (command == "demo") return sqe::cli::demo_command(args);
    if (command == "check") return sqe::cli::check_command(args);
    if (command == "render") return sqe::cli::render_command(args);
    if (command == "parametrize") return sqe::cli::parametrize_command(args);
    throw sqe::cli::UsageError("unknown command '" + command + "' (known: deform, parametrize, demo, check, render)");
  } catch (const sqe::cli::UsageError& e) {
    std::cerr << "sqe: " << e.what() << "\n";
    print_usage(std::cerr);
    return 2;
  } catch (const sqe::Error& e) {
    std::cerr << "sqe: error: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "sqe: error: " << e.what() << "\n";
    return 1;
  }
}
