#pragma once
// `sqe deform`: one planar deformation from files, with its report.
#include <string>

#include "json_writer.h"

namespace sqe::cli {

struct DeformRequest {
  std::string mesh_path;
  std::string energy = "asap";
  double beta = 0.0;
  std::string handles_path;
  std::string out_path;
  std::string report_path;  // empty: no report file
  std::string solver = "auto";
  int threads = 0;  // 0: all cores
  bool scale_invariant = false;
  bool triangulate = false;
  std::string init = "asap";   // arap start
  std::string regularizer = "energy-smoothness";
  std::string png_path;        // empty: no figure (.png or .svg)
  int iterations = -1;         // arap: exact steps (>= 0) or until tolerance
  double tolerance = 1e-8;     // arap: relative energy change
  int max_iterations = 1000;   // arap: cap when iterating to tolerance
};

struct DeformOutcome {
  JsonObject report;
  double integral_energy = 0;
  double variation_energy = 0;
  long flips = 0;
  double conformal_max = 0;
  double total_seconds = 0;
};

/// Reads, validates, solves and writes (atomically). Throws sqe::Error for bad input or a failed
/// solve (SolverError); nothing is written then.
DeformOutcome run_deform(const DeformRequest& request);

/// Shortest decimal form of a number, for titles and file names.
std::string format_number(double value);

/// The `deform` subcommand; returns the exit code.
int deform_command(const std::vector<std::string>& args);

}  // namespace sqe::cli
