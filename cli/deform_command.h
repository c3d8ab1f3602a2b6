#pragma once
// `sqe deform`: one planar or surface deformation from files, with its report.
#include <string>

#include "mesh_quality_options.h"
#include "report.h"
#include "run_options.h"

namespace sqe::cli {

/// What `sqe deform` is asked to do, as given (names as text: they are parsed, with messages
/// that list the known names, by run_deform).
struct DeformRequest {
  std::string mesh_path;
  std::string handles_path;
  std::string out_path;
  std::string report_path;  // empty: no report file
  bool report_elements = false;  // per-element arrays in the report, too
  std::string energy;  // NAME[:key=value,...]; empty: the mesh kind's default (asap planar, arap surfaces and tets)
  double beta = 0.0;
  bool beta_auto = false;        // --beta auto: search the smallest flip-free beta (beta_search.h)
  double beta_max = 0.9;         // --beta auto: largest beta tried
  double beta_tolerance = 0.01;  // --beta auto: bisection tolerance
  std::string regularizer = "energy-smoothness";
  std::string solver = "auto";
  int threads = 0;  // 0: all cores
  bool scale_invariant = false;       // alias of beta_normalization = "scale"
  std::string beta_normalization;     // empty: paper (scale with scale_invariant)
  bool triangulate = false;
  MeshQualityChoice quality;  // --min-quality, --allow-slivers (tets): the rule of sqe check
  std::string init;               // empty: asap (planar arap), rigid-fit (surface)
  std::string png_path;           // empty: no figure (.png or .svg), planar only
  std::string soft_handles_path;  // surfaces: soft handles "index x y z"
  double soft_weight = 1e3;
  int iterations = -1;        // arap: exact steps (>= 0) or -1: until tolerance
  double tolerance = 1e-8;    // arap: relative energy change
  int max_iterations = 1000;  // arap: cap when iterating to tolerance
  std::string reference;      // "ceres": the report gets the gap of every arap step to the optimum
  std::string local_step = "independent";  // arap: LocalStep name
  int sweeps = 1;                           // arap, coupled local step: passes per step
  // The subcommand and its line of --help (DeclaredCommand).
  static constexpr const char* command = "deform";
  static constexpr const char* summary = "deform a planar mesh, a surface or a tet mesh with handles";
};

/// Declares deform's options (flags, run-file keys, report config) bound to `request`: the one
/// list of them.
void bind_deform_options(RunOptions& options, DeformRequest& request);

struct DeformOutcome {
  Json report;
  std::string summary;  // the one-line summary the program prints
  double integral_energy = 0;
  double variation_energy = 0;
  long flips = 0;
  double isometric_max = 0;
  double total_seconds = 0;
};

/// Reads, validates, solves and writes (atomically). `options` is bound to `request` and
/// resolved; options that do not apply to the mesh are refused (InvalidArgument). Throws
/// sqe::Error for bad input or a failed solve (SolverError); nothing is written then.
DeformOutcome run_deform(DeformRequest& request, RunOptions& options);

}  // namespace sqe::cli
