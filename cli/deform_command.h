#pragma once
// `sqe deform`: one planar deformation from files, with its report.
#include <string>

#include <Eigen/Core>

#include "json_writer.h"
#include "sqe/apps/deformation_metrics.h"
#include "sqe/local_global.h"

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
  std::string soft_handles_path;  // surfaces: soft handles "index x y z"
  double soft_weight = 1e3;
  int iterations = -1;         // arap: exact steps (>= 0) or until tolerance
  double tolerance = 1e-8;     // arap: relative energy change
  int max_iterations = 1000;   // arap: cap when iterating to tolerance
};

struct DeformOutcome {
  JsonObject report;
  double integral_energy = 0;
  double variation_energy = 0;
  long flips = 0;
  double isometric_max = 0;
  double total_seconds = 0;
};

/// Reads, validates, solves and writes (atomically). Throws sqe::Error for bad input or a failed
/// solve (SolverError); nothing is written then.
DeformOutcome run_deform(const DeformRequest& request);

/// Shortest decimal form of a number, for titles and file names.
std::string format_number(double value);

/// {"min", "mean", "max"} of a summary, and an Eigen vector as a std::vector, for reports.
JsonObject summary_json(const Summary& s);
std::vector<double> to_vector(const Eigen::VectorXd& v);

/// The keys every report shares: E_P, E_R, E, flips, flipped, element_energy, vertices,
/// triangles, iterations, converged, energy_history, solver, factorizations, threads, appended to
/// `report`.
void add_solve_keys(JsonObject& report, const SolveSummary& solved, const Mesh& mesh, const std::vector<Index>& flipped);

/// The "timings" object of every report (seconds).
JsonObject timings_json(double read, double validate, const StageTimes& stages, double write, double total);

/// The `deform` subcommand; returns the exit code.
int deform_command(const std::vector<std::string>& args);

}  // namespace sqe::cli
