#pragma once
// The methods of `sqe compare`: "NAME[:key=value]...", e.g. "asap:beta=0.4", "arap:beta=0.2:iterations=50",
// "ceres-arap:beta=0.2", "ceres-injective".
#include <string>
#include <vector>

namespace sqe::cli {

struct MethodSpec {
  std::string text;      // as given, e.g. "arap:beta=0.2": the method's name in tables and files
  std::string name;      // asap | larap | arap | poisson | ceres-arap | ceres-injective | lscm
  double beta = 0.0;     // W_n's beta (not for ceres-injective)
  int iterations = -1;   // arap: exact local/global steps; ceres-*: iteration cap; -1: default
};

/// The method names compare knows, in the order --help lists them.
const std::vector<std::string>& compare_method_names();

/// Parses a comma-separated list of specs. Throws InvalidArgument naming the spec and what is
/// wrong: an unknown name (listing the known ones), an unknown key, a value that is not a number,
/// beta outside [0, 1), iterations < 1, a key that does not apply, a key given twice in one spec,
/// the same method given twice (however its numbers are spelled).
std::vector<MethodSpec> parse_method_specs(const std::string& list);

}  // namespace sqe::cli
