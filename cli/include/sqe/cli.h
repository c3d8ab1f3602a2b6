#pragma once
// The sqe program as a library (sqe::cli): `sqe` itself is `return sqe::cli::run(argc, argv);`.
// A program that registers its own energies (sqe/energy_registry.h) or solvers
// (sqe/linear_solver.h) and then calls run() gets every command for them: deform, compare,
// --beta auto, render, `sqe energies`.
namespace sqe::cli {

/// Parses the command line and runs the chosen command. Returns the exit code: 0 success, 1 bad
/// input or a failed solve, 2 a usage error. Messages go to stderr, results to stdout.
int run(int argc, char** argv);

/// The allocator policy of a program that builds large arrays once (cli/allocator_policy.cpp):
/// unless GLIBC_TUNABLES already names glibc.malloc.hugetlb or SQE_ALLOCATOR is set (=default:
/// glibc's defaults; the second run has it =huge-pages), runs this program again (execv of
/// /proc/self/exe, same arguments) with glibc's malloc told to back its memory with transparent
/// huge pages and to keep what is freed. Call it first in main(); it
/// returns (doing nothing) when it did not re-run: for `--help` / `--version` (a first argument
/// starting with '-'), under a sanitizer, when started through the dynamic loader, or when the
/// exec fails. Results do not depend on it. Debuggers and valgrind see the exec: run them with
/// SQE_ALLOCATOR=default.
void rerun_with_huge_page_allocator(int argc, char** argv);

}  // namespace sqe::cli
