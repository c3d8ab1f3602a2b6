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

std::vector<std::string> ordering_names() {
  std::vector<std::string> names;
  for (const auto& o : mumps_orderings()) names.push_back(o.name);
  return names;
}

}  // namespace

const std::vector<MumpsOrdering>& mumps_orderings() {
  static const std::vector<MumpsOrdering> orderings = {
      {"amf", 2, 0},  {"amd", 0, 0},    {"qamd", 6, 0},     {"pord", 4, 0},     {"scotch", 3, 0},
      {"metis", 5, 0}, {"auto", 7, 0}, {"ptscotch", 7, 1}, {"parmetis", 7, 2}};
  return orderings;
}

const MumpsOrdering& mumps_ordering(const std::string& name) {
  for (const auto& o : mumps_orderings())
    if (o.name == name) return o;
  throw InvalidArgument("petsc: unknown ordering '" + name + "'");
}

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
  if (given("block")) {
    const std::string& text = keys.at("block");
    if (text == "auto") choice.block = 0;
    else if (text == "1" || text == "2" || text == "3") choice.block = text[0] - '0';
    else throw InvalidArgument("petsc: block must be auto, 1, 2 or 3, got '" + text + "'");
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
  if (given("ordering") && choice.direct != "mumps")
    throw InvalidArgument("petsc: ordering is MUMPS's: it goes with direct=mumps only");
  if (choice.direct == "mumps")
    choice.ordering = given("ordering") ? one_of("ordering", keys.at("ordering"), ordering_names()) : "amf";
  return choice;
}

}  // namespace sqe
