#pragma once
// The methods of `sqe compare`: "NAME[:key=value]...", e.g. "asap:beta=0.4", "arap:beta=0.2:iterations=50",
// "ceres-arap:beta=0.2", "ceres-injective", "uniform-scale:scale=1.5" (a registered energy's options).
#include <string>
#include <vector>

#include "sqe/energy_registry.h"

namespace sqe::cli {

struct MethodSpec {
  std::string text;      // as given, e.g. "arap:beta=0.2": the method's name in tables and files
  std::string name;      // a registered planar energy | ceres-arap | ceres-injective | lscm | slim
  double beta = 0.0;     // W_n's beta (not for ceres-injective)
  int iterations = -1;   // local/global energies, slim: exact steps; ceres-*: iteration cap; -1: default
  EnergyParameters parameters;  // a registered energy's options, as given
};

/// The method names compare knows, in the order --help lists them: the registered planar
/// energies, then ceres-arap, ceres-injective, lscm, slim.
std::vector<std::string> compare_method_names();

/// Whether `name` is a registered planar energy (a deformation method).
bool is_planar_energy_method(const std::string& name);

/// Parses a comma-separated list of specs. Throws InvalidArgument naming the spec and what is
/// wrong: an unknown name (listing the known ones), an unknown key (for an energy: not one of its
/// options), a value that is not a number or out of its range, beta outside [0, 1), iterations
/// < 1, a key that does not apply, a key given twice in one spec, the same method given twice
/// (however its numbers are spelled).
std::vector<MethodSpec> parse_method_specs(const std::string& list);

}  // namespace sqe::cli
