#pragma once
// A problem that lives between calls: a mesh, a registered energy on it, its norm W_n, hard and
// soft handles and the kept factorisation. It is solved again for new handle targets (no new
// factorisation), a new beta (the symbolic analysis kept), handles added or removed (Schur
// complement of the kept factor, EnergyMinimizer::add_hard_vertices), and reports each solve's
// energy history, best iterate and progress. The kinds of problem (planar, surface, tet,
// parametrisation: sqe/apps/problems.h) add their start and their metrics.
//
//   PlanarProblem problem(mesh, handles, options);      // assembles E, W_n; factorises
//   PlanarDeformResult a = problem.solve();
//   problem.set_hard_targets(moved);                    // |hard| x d: back-substitution only
//   problem.set_beta(0.4);                              // refactorised, analysis kept
//   problem.add_hard_handles(more);                     // no refactorisation
//   PlanarDeformResult b = problem.solve([](const ProblemProgress& p) { return p.seconds < 5; });
#include <chrono>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "sqe/energy_registry.h"
#include "sqe/handles.h"
#include "sqe/local_global.h"
#include "sqe/mesh.h"
#include "sqe/smoothing_norm.h"
#include "sqe/stacked_norm.h"

namespace sqe {

/// What a progress callback hears: once when a stage begins (step 0) and after every step but
/// the last of a local/global stage (the last ends the stage anyway).
struct ProblemProgress {
  std::string stage;  ///< e.g. "factorisation", "start (asap)", "arap global step"
  int step = 0;       ///< steps done in this stage
  int steps = 0;      ///< most steps the stage runs (0: a stage of one solve)
  double objective = std::numeric_limits<double>::quiet_NaN();  ///< after the step, when known
  double seconds = 0;  ///< since solve() began
};

/// Returns false to stop: the solve ends after the current step (SolveSummary::stopped, the
/// best state so far; a stop before the first solve leaves positions empty and the status
/// unsuccessful with a message that says so). Runs on the calling thread.
using ProgressCallback = std::function<bool(const ProblemProgress&)>;

struct ProblemOptions {
  /// The energy's options (EnergyDescription::options); missing keys take their defaults.
  EnergyParameters energy_parameters;
  /// W_n: beta in [0, 1), normalisation, facet weights (per-vertex energies: no facet weights).
  SmoothingNormOptions norm;
  SolverOptions solver;
  /// Local/global energies: stopping rule, local step, callbacks.
  LocalGlobalOptions iteration;
  /// Weight of each soft handle (penalty w |u_i - target_i|^2), > 0.
  double soft_weight = 1e3;
  /// Handle edits: when to refactorise (EditableQuadraticProblem).
  EditOptions edit;
};

class Problem {
 public:
  /// `mesh` is copied (validated by the caller, of the energy's kind) and the energy of
  /// `description` (a registered one: find_energy, or a kind's own) made on the copy; hard and
  /// soft handles: vertices and positions (|handles| x d). Checks the options and handle shapes.
  /// Nothing is assembled until build() (the kinds' constructors call it). Throws
  /// InvalidArgument (bad options or handles) or what the energy's factory throws.
  Problem(const Mesh& mesh, EnergyDescription description, const HandleSet& hard, const HandleSet& soft,
          ProblemOptions options);
  virtual ~Problem();
  Problem(const Problem&) = delete;
  Problem& operator=(const Problem&) = delete;

  /// Solves for the current handles, norm and start: one linear solve, or the local/global
  /// iteration from start() (the kind's own start unless set_start gave one). Throws
  /// SolverError "stage: why" when a factorisation or a solve fails.
  SolveSummary solve_summary(const ProgressCallback& progress = {});

  /// New positions of the hard handles, in the order of hard() (|hard| x d): the next solve
  /// back-substitutes with the kept factorisation. Throws InvalidArgument for shapes or NaN.
  void set_hard_targets(const Eigen::MatrixXd& positions);
  /// New targets of the soft handles, in the order of soft() (|soft| x d).
  void set_soft_targets(const Eigen::MatrixXd& positions);
  /// `more` (vertices not constrained yet, positions |more| x d) become hard handles, appended
  /// to hard(). No refactorisation within EditOptions::max_extra_unknowns. Throws
  /// InvalidArgument (nothing changed) for a vertex out of range, constrained already or listed
  /// twice.
  void add_hard_handles(const HandleSet& more);
  /// The vertices stop being hard handles. Throws InvalidArgument (nothing changed) for a vertex
  /// that is not one, or when the handles left do not fix the energy's kernel.
  void remove_hard_handles(const std::vector<Index>& vertices);
  /// W_n with another beta in [0, 1): refactorised with the symbolic analysis kept (every beta
  /// > 0 shares one pattern; with norm.facet_pattern_at_zero beta = 0 too).
  void set_beta(double beta);
  /// Another norm (beta, normalisation, facet weights): as set_beta.
  void set_norm_options(const SmoothingNormOptions& norm);
  /// The start of the next local/global solve (|V| x d), e.g. the previous result (a warm
  /// start); empty: the kind's own start again. Throws InvalidArgument for a shape or NaN.
  void set_start(const Eigen::MatrixXd& start);
  /// The stopping rule and local step of the next local/global solves.
  void set_iteration(const LocalGlobalOptions& iteration);

  const Mesh& mesh() const { return mesh_; }
  MeshKind kind() const { return kind_; }
  const EnergyDescription& description() const { return description_; }
  const Energy& energy() const { return *energy_; }
  const ProblemOptions& options() const { return options_; }
  const HandleSet& hard() const { return hard_; }
  const HandleSet& soft() const { return soft_; }
  /// The norm of the energy (after build_norm()).
  const Norm& norm() const { return *norm_; }
  /// The energy's minimizer: after build(), or for a kind that builds it when first needed
  /// (a planar local/global energy with a linear start), after the first solve or edit.
  const EnergyMinimizer& minimizer() const { return *minimizer_; }
  bool iterates() const { return description_.solve == EnergySolve::local_global; }
  /// Symbolic analyses and numeric factorisations so far, over every system the problem built
  /// (the energy's, a start's).
  int analysis_count() const { return analyses_; }
  int factorization_count() const { return factorizations_; }
  /// Seconds spent building W_n the last time.
  double norm_seconds() const { return norm_seconds_; }

 protected:
  /// Assembles the energy's system: W_n (build_norm), then E and the factorisation
  /// (build_minimizer). Kinds call it at the end of their constructor (their hooks are in
  /// place then); a kind whose handles depend on W_n calls the two halves itself, and a kind
  /// whose start solves a system of its own may leave build_minimizer to the first solve, so
  /// that one factorisation is held at a time.
  void build();
  void build_norm();
  void build_minimizer();
  /// The start of a local/global solve when set_start gave none: the rest pose with the hard
  /// handles at their targets. `out` gets the times of whatever the start solves.
  virtual Eigen::MatrixXd default_start(SolveSummary& out, const ProgressCallback& progress);
  /// The norm options W_n is built with (a Tikhonov baseline integrates with A_n: beta 0).
  virtual SmoothingNormOptions norm_options_for_build() const { return options_.norm; }
  /// Rows appended to the energy's system (a Tikhonov baseline), or null.
  virtual std::unique_ptr<ExtraRows> extra_rows(const Energy& energy) const;
  /// What changed since the last solve.
  enum class Change { targets, handles, norm };
  /// Called after a change: kinds drop what depends on it (a start's system, say). On a norm
  /// change the old norm is still alive: whatever refers to it goes here.
  virtual void changed(Change) {}
  /// The stage name of messages and progress of the energy's solve ("asap", "arap surface").
  virtual std::string stage() const { return description_.name; }
  /// The stage name of the local/global iteration (default: stage()).
  virtual std::string iteration_stage() const { return stage(); }

  /// Builds a norm of `mesh_` for `discretisation` with `options`.
  std::unique_ptr<Norm> make_norm(Discretisation discretisation, const SmoothingNormOptions& options) const;
  /// Runs `make` (which builds or refactorises a system of `minimizer`) and adds the analyses
  /// and factorisations it ran to the problem's counts.
  void count(const EnergyMinimizer* before, const std::function<const EnergyMinimizer&()>& make);
  /// Adds analyses and factorisations run outside the problem's minimizers (a start's own).
  void add_counts(int analyses, int factorizations) {
    analyses_ += analyses;
    factorizations_ += factorizations;
  }
  /// Reports a stage beginning; false: the caller asked to stop.
  bool begin_stage(const ProgressCallback& progress, const std::string& stage, int steps) const;
  /// The rest pose with the hard handles at their targets.        |V| x d
  Eigen::MatrixXd rest_with_hard_targets() const;
  /// The largest distance of a hard or soft handle from its target in `positions` (|V| x d).
  double handle_residual(const Eigen::MatrixXd& positions) const;
  /// Hard then soft handles as one set (the scale of a similarity energy needs both).
  HandleSet all_handles() const;
  /// Seconds since the running solve began.
  double solve_seconds() const;

  Mesh mesh_;
  MeshKind kind_;
  ProblemOptions options_;
  EnergyDescription description_;
  std::unique_ptr<Energy> energy_;
  HandleSet hard_, soft_;

 private:
  std::unique_ptr<Norm> norm_;
  std::unique_ptr<Norm> previous_norm_;  // kept until the minimizer refers to the new one
  std::unique_ptr<ExtraRows> extra_;
  std::unique_ptr<EnergyMinimizer> minimizer_;
  Eigen::MatrixXd start_;
  bool minimizer_solved_ = false;  // a solve since the system was built or refactorised
  int analyses_ = 0, factorizations_ = 0;
  double norm_seconds_ = 0;
  std::chrono::steady_clock::time_point solve_began_;
  /// check_norm_options, and no facet weights for a per-vertex energy (its W_n has no facets).
  void check_norm_options_for_energy(const SmoothingNormOptions& norm) const;
  /// Rebuilds W_n (and the minimizer: refactorised, or built again when extra rows change).
  void rebuild_norm();
  /// The minimizer, built now if the kind deferred it.
  EnergyMinimizer& ensure_minimizer();
};

/// Throws InvalidArgument unless `handles` has one position of `d` finite coordinates per vertex.
void check_handle_positions(const HandleSet& handles, int d, const std::string& what);

}  // namespace sqe
