#pragma once
// The sqe program as a library (sqe::cli): `sqe` itself is `return sqe::cli::run(argc, argv);`.
// A program that registers its own energies (sqe/energy_registry.h) or solvers
// (sqe/linear_solver.h) and then calls run() gets every command for them: deform, compare,
// --beta auto, render, `sqe energies`.
namespace sqe::cli {

/// Parses the command line and runs the chosen command. Returns the exit code: 0 success, 1 bad
/// input or a failed solve, 2 a usage error. Messages go to stderr, results to stdout.
int run(int argc, char** argv);

}  // namespace sqe::cli
