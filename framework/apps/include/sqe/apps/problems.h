#pragma once
// The kinds of problem object (sqe/problem.h): planar, surface and tet deformation and surface
// parametrisation. Each adds to Problem its checks, its start and its metrics; deform_planar,
// deform_surface, deform_volume, parametrize and the beta search are one solve of these.
#include <memory>
#include <optional>

#include "sqe/apps/parametrization.h"
#include "sqe/apps/planar_deformation.h"
#include "sqe/apps/surface_deformation.h"
#include "sqe/apps/volume_deformation.h"
#include "sqe/energies/tikhonov.h"
#include "sqe/problem.h"

namespace sqe {

/// The ProblemOptions of a pipeline's options (every kind's: planar, surface, tets,
/// parametrisation).
ProblemOptions deformation_problem_options(const EnergyParameters& parameters, const SmoothingNormOptions& norm,
                                           const SolverOptions& solver, const LocalGlobalOptions& iteration,
                                           double soft_weight = ProblemOptions().soft_weight,
                                           const EditOptions& edit = {});

/// Planar deformation (deform_planar) as an object: a registered planar energy, hard handles,
/// energy-smoothness, none or a Tikhonov baseline; local/global energies start from a linear
/// energy's solution of the same norm and handles (PlanarDeformOptions::init).
class PlanarProblem : public Problem {
 public:
  /// Throws as deform_planar: MeshError (not planar), InvalidArgument (names, options, handles,
  /// floating components), SolverError is left to solve().
  PlanarProblem(const Mesh& planar_mesh, const HandleSet& handles, const PlanarDeformOptions& options,
                const EditOptions& edit = {});
  ~PlanarProblem() override;
  /// solve_summary plus the planar metrics.
  PlanarDeformResult solve(const ProgressCallback& progress = {});

 protected:
  Eigen::MatrixXd default_start(SolveSummary& out, const ProgressCallback& progress) override;
  SmoothingNormOptions norm_options_for_build() const override;
  std::unique_ptr<ExtraRows> extra_rows(const Energy& energy) const override;
  std::string iteration_stage() const override { return stage() + " global step"; }

 private:
  PlanarDeformOptions planar_;
  std::optional<TikhonovRegularizer> tikhonov_;
  // The linear start of a local/global energy (its system is built for each solve that needs
  // it and freed before the energy's own: set_start avoids it).
  std::unique_ptr<Energy> start_energy_;
};

/// Surface deformation (deform_surface) as an object: hard and soft handles; local/global
/// energies start from SurfaceDeformOptions::init (rigid fit or rest).
class SurfaceProblem : public Problem {
 public:
  /// Throws as deform_surface.
  SurfaceProblem(const Mesh& surface, const HandleSet& hard, const HandleSet& soft, const SurfaceDeformOptions& options);
  SurfaceDeformResult solve(const ProgressCallback& progress = {});

 protected:
  Eigen::MatrixXd default_start(SolveSummary& out, const ProgressCallback& progress) override;
  std::string stage() const override;

 private:
  SurfaceStart init_;
};

/// Tet deformation (deform_volume) as an object: hard and soft handles, per-element energies,
/// started from VolumeDeformOptions::init.
class VolumeProblem : public Problem {
 public:
  /// Throws as deform_volume.
  VolumeProblem(const Mesh& tets, const HandleSet& hard, const HandleSet& soft, const VolumeDeformOptions& options);
  VolumeDeformResult solve(const ProgressCallback& progress = {});

 protected:
  Eigen::MatrixXd default_start(SolveSummary& out, const ProgressCallback& progress) override;
  std::string stage() const override { return description_.name + " volume"; }

 private:
  SurfaceStart init_;
};

/// Parametrisation by LSCM or ARAP (parametrize; slim is not a problem of W_n's form and stays
/// a function) as an object: the pins are its hard handles. ARAP starts from LSCM (same pins
/// and norm) or the harmonic disk map; with the default pins it keeps only the first, where
/// the construction's start puts it.
class ParametrizationProblem : public Problem {
 public:
  /// `pins`: null for the default pair. Throws as parametrize (MeshError: not a disk;
  /// InvalidArgument: pins, options; slim).
  ParametrizationProblem(const Mesh& surface, const HandleSet* pins, const ParametrizeOptions& options);
  ~ParametrizationProblem() override;
  ParametrizeResult solve(const ProgressCallback& progress = {});
  /// The pins as given (or the default pair): LSCM's hard handles, and ARAP's with user pins.
  const HandleSet& pins() const { return pins_; }

 protected:
  Eigen::MatrixXd default_start(SolveSummary& out, const ProgressCallback& progress) override;
  void changed(Change change) override;

 private:
  ParametrizeOptions parametrize_;
  HandleSet pins_;
  bool user_pins_;
  /// ARAP's start for the current norm and its cost (times, solver), once per norm.
  struct Start {
    Eigen::MatrixXd positions;
    SolveSummary cost;
  };
  std::optional<Start> arap_start_;
  /// Solves ARAP's start (LSCM or harmonic) on the current norm.
  Start solve_start();
};

}  // namespace sqe
