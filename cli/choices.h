#pragma once
// "a|b|c" for --help, from the library's name tables (enums), energy and solver registries.
#include <string>
#include <vector>

#include "sqe/apps/option_names.h"
#include "sqe/apps/registered_energy.h"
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

/// The registered energies of `kind` as --help shows them, e.g. "asap|larap|arap|poisson|laplacian".
inline std::string energy_choices(MeshKind kind) { return alternatives(energy_names(kind)); }

/// "NAME[:key=value,...]" help of --energy, naming the registered energies of every mesh kind.
inline std::string energy_help() {
  return "energy, options after a colon (sqe energies lists them); planar " + energy_choices(MeshKind::planar) +
         " (asap), surfaces " + energy_choices(MeshKind::surface) + " (arap), tets " + energy_choices(MeshKind::tet) +
         " (arap)";
}

/// "NAME[:key=value,...]" help of --solver, naming the registered solvers.
inline std::string solver_help() {
  return "linear solver " + alternatives(linear_solver_names()) +
         ", options after a colon, e.g. cg:tolerance=1e-10,preconditioner=jacobi";
}

}  // namespace sqe::cli
