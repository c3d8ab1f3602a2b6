#pragma once
// "a|b|c" for --help, from the library's name tables (enums) and solver registry.
#include <string>
#include <vector>

#include "sqe/apps/option_names.h"
#include "sqe/linear_solver.h"

namespace sqe::cli {

inline std::string alternatives(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : "|") + n;
  return out;
}

/// The names of `Enum` as --help shows them, e.g. "asap|larap|arap|poisson".
template <typename Enum>
std::string choices() {
  return alternatives(names<Enum>());
}

/// "NAME[:key=value,...]" help of --solver, naming the registered solvers.
inline std::string solver_help() {
  return "linear solver " + alternatives(linear_solver_names()) +
         ", options after a colon, e.g. cg:tolerance=1e-10,preconditioner=jacobi";
}

}  // namespace sqe::cli
