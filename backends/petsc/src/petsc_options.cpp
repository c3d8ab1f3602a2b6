#include "petsc_options.h"

#include <petscconf.h>

#include <algorithm>
#include <vector>

#include "sqe/errors.h"

namespace sqe {
namespace {

std::string joined(const std::vector<std::string>& names) {
  std::string text;
  for (const auto& name : names) text += (text.empty() ? "" : ", ") + name;
  return text;
}

/// `value` of `key` when it is one of `known`, else InvalidArgument listing them.
std::string one_of(const std::string& key, const std::string& value, const std::vector<std::string>& known) {
  if (std::find(known.begin(), known.end(), value) == known.end())
    throw InvalidArgument("petsc: unknown " + key + " '" + value + "' (known in this build: " + joined(known) + ")");
  return value;
}

std::vector<std::string> direct_packages() {
#ifdef PETSC_HAVE_MUMPS
  return {"mumps", "petsc"};
#else
  return {"petsc"};
#endif
}

std::vector<std::string> preconditioners() {
#ifdef PETSC_HAVE_HYPRE
  return {"gamg", "hypre", "jacobi", "none"};
#else
  return {"gamg", "jacobi", "none"};
#endif
}

}  // namespace

PetscChoice petsc_choice(const SolverOptions& options) {
  PetscChoice choice;
  choice.rtol = options.iterative.tolerance;
  choice.max_iterations = options.iterative.max_iterations;
  choice.warm_start = options.iterative.warm_start;
  const auto& keys = options.backend;
  auto given = [&](const char* key) { return keys.count(key) > 0; };
  if (given("rtol")) {
    const std::string& text = keys.at("rtol");
    std::size_t used = 0;
    double value = 0;
    try {
      value = std::stod(text, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != text.size() || !(value > 0 && value < 1))
      throw InvalidArgument("petsc: rtol must be a number in (0, 1), got '" + text + "'");
    choice.rtol = value;
  }
  if (given("direct") && (given("ksp") || given("pc") || given("rtol")))
    throw InvalidArgument("petsc: direct excludes ksp, pc and rtol (a factorisation or a Krylov method)");
  if (given("ksp") || given("pc")) {
    choice.ksp = given("ksp") ? one_of("ksp", keys.at("ksp"), {"cg"}) : "cg";
    choice.pc = given("pc") ? one_of("pc", keys.at("pc"), preconditioners()) : "gamg";
  } else if (given("rtol")) {
    choice.ksp = "cg";
    choice.pc = "gamg";
  } else {
    choice.direct = given("direct") ? one_of("direct", keys.at("direct"), direct_packages()) : direct_packages().front();
  }
  return choice;
}

}  // namespace sqe
