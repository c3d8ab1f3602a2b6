#pragma once
// Continuous deformation (sec. 5.4): handles follow paths over s in [0, 1]; at every stage of a
// time step the velocity field v minimising the AKAP energy on the *current* shape x(s), with
// the handles' path velocities as hard constraints, is solved for and the positions are
// integrated (explicit Euler or classic RK4). The operator changes every stage, its pattern never:
// one symbolic analysis for the whole run, one numeric factorisation per stage.
//
// W_n is built once on the rest mesh (areas, volumes and facet weights of the rest pose): beta
// keeps one meaning for the whole flow, W_n is not rebuilt every stage, and it is what the paper
// prescribes for every energy (sec. 4.1: W_n depends only on the rest mesh and beta); AKAP flows are near-isometric, so rest and current
// measures differ little.
#include <functional>
#include <vector>

#include "sqe/apps/deformation_metrics.h"
#include "sqe/apps/option_names.h"
#include "sqe/handle_paths.h"
#include "sqe/linear_solver.h"
#include "sqe/mesh.h"
#include "sqe/problem.h"
#include "sqe/smoothing_norm.h"

namespace sqe {

/// Time integrator of the flow: explicit Euler (1 solve per step, order 1) or classic RK4
/// (4 solves per step, order 4).
enum class FlowIntegrator { euler, rk4 };

/// The energy of the velocity field (only AKAP so far).
enum class FlowEnergy { akap };

template <>
struct NameTable<FlowIntegrator> {
  static constexpr const char* kind = "integrator";
  static constexpr const char* kinds = "integrators";
  static constexpr std::array<std::pair<FlowIntegrator, const char*>, 2> entries{{
      {FlowIntegrator::euler, "euler"}, {FlowIntegrator::rk4, "rk4"}}};
};

template <>
struct NameTable<FlowEnergy> {
  static constexpr const char* kind = "flow energy";
  static constexpr const char* kinds = "flow energies";
  static constexpr std::array<std::pair<FlowEnergy, const char*>, 1> entries{{{FlowEnergy::akap, "akap"}}};
};

/// Flips and isometric distortion of positions relative to the rest mesh (planar triangles or
/// tets). Isometric distortion per element: max(sigma_max, 1 / sigma_min) of the deformation
/// gradient (1 for a rigid motion, +inf for a degenerate image).
struct ShapeQuality {
  std::vector<Index> flipped;      // elements with non-positive signed area / volume
  Eigen::VectorXd isometric;       // |T|
  Summary isometric_summary;       // min, measure-weighted mean, max
};
/// positions: |V| x dim. Throws InvalidArgument for a surface mesh or positions of the wrong shape.
ShapeQuality shape_quality(const Mesh& rest, const Eigen::MatrixXd& positions);

/// One time step of a flow, as recorded.
struct FlowStep {
  int step = 0;              // 1-based
  double time = 0;           // s at the end of the step
  double energy = 0;         // ||r||^2_{W_n} of the step's first velocity field (at its start)
  double integral_energy = 0;   // E_P of that field
  double variation_energy = 0;  // E_R of that field
  Index flips = 0;              // at the end of the step, vs rest
  Summary isometric;            // at the end of the step, vs rest
  int analyses = 0;             // symbolic analyses so far (cumulative)
  int factorizations = 0;       // numeric factorisations so far (cumulative)
  double seconds = 0;           // wall time of the step
};

struct FlowOptions {
  FlowEnergy energy = FlowEnergy::akap;
  /// W_n: beta in [0, 1), its normalisation and per-facet weights (SmoothingNormOptions).
  SmoothingNormOptions norm;
  SolverOptions solver;
  int steps = 10;  // >= 1, step size 1 / steps
  FlowIntegrator integrator = FlowIntegrator::rk4;
  /// Called after every step with its record and the positions at its end (|V| x dim): frames.
  std::function<void(const FlowStep&, const Eigen::MatrixXd&)> on_step;
};

struct FlowResult {
  Eigen::MatrixXd positions;  // |V| x dim at s = 1
  std::vector<FlowStep> steps;
  ShapeQuality quality;       // of the final positions
  int analyses = 0, factorizations = 0;
  double max_handle_error = 0;  // max |x_h(1) - path_h(1)| over the handles (0: set exactly)
  double seconds = 0;
  /// A progress callback ended the flow early: positions, quality and max_handle_error are
  /// those at the end of the last step run (steps.size() < FlowOptions::steps).
  bool stopped = false;
};

namespace detail {
class VelocitySolver;
}

/// A flow kept between calls (the problem object of continuous deformation): the rest mesh, the
/// handle paths, W_n and the velocity system. Every solve runs the whole flow from the rest
/// pose; the velocity operator changes every stage, so what a later solve keeps is W_n and the
/// symbolic analysis of the velocity system.
class FlowProblem {
 public:
  /// `rest` and `paths` are copied. Throws as continuous_deformation (MeshError: a surface;
  /// InvalidArgument: options, paths of another dimension, no handles, handles that do not fix
  /// the kernel).
  FlowProblem(const Mesh& rest, const HandlePaths& paths, const FlowOptions& options);
  ~FlowProblem();
  FlowProblem(const FlowProblem&) = delete;
  FlowProblem& operator=(const FlowProblem&) = delete;

  /// Runs the flow. `progress` hears stage "flow" at step 0 and after every step but the last (objective:
  /// the step's velocity energy); returning false ends the flow after that step (stopped).
  /// Throws MeshError (an element degenerates) or SolverError naming the step.
  FlowResult solve(const ProgressCallback& progress = {});
  /// W_n with another beta in [0, 1) (or other norm options): the velocity system is
  /// refactorised with the analysis kept.
  void set_beta(double beta);
  void set_norm_options(const SmoothingNormOptions& norm);
  /// New paths of the same dimension; with the same handle vertices the velocity system is
  /// kept, otherwise built again at the next solve. Throws InvalidArgument as the constructor.
  void set_paths(const HandlePaths& paths);

  const Mesh& rest() const { return rest_; }
  const HandlePaths& paths() const { return paths_; }
  const FlowOptions& options() const { return options_; }
  /// Symbolic analyses and numeric factorisations of the velocity systems so far, over every
  /// solve.
  int analysis_count() const;
  int factorization_count() const;

 private:
  Mesh rest_;
  HandlePaths paths_;
  FlowOptions options_;
  std::unique_ptr<detail::VelocitySolver> solver_;
  int analyses_before_ = 0, factorizations_before_ = 0;  // of velocity systems replaced
  /// Throws InvalidArgument unless `paths` suit the rest mesh and fix its kernel.
  void check_paths(const HandlePaths& paths) const;
};

/// Runs the flow of `rest` (a planar triangle mesh or a tet mesh; |V| x dim rest positions)
/// along `paths` (paths.dimension == dim). With every vertex a handle no system is solved
/// (the velocities are the paths'). Throws InvalidArgument for bad options (steps < 1, beta out of
/// [0, 1)), paths of another dimension, handles that do not fix the kernel (2 distinct vertices per
/// component in the plane, 3 non-collinear ones in space), MeshError for a surface mesh or an
/// element that degenerates during the flow, SolverError when a factorisation or solve fails
/// (naming the step).
FlowResult continuous_deformation(const Mesh& rest, const HandlePaths& paths, const FlowOptions& options);

}  // namespace sqe
