#pragma once
// One object for the common case: an Energy on a mesh, its smoothing norm W_n, constraints on
// whole vertices, a factorisation kept for any number of solves with new handle positions or
// targets, and the energies of each solution.
#include <chrono>
#include <memory>

#include "sqe/assembly.h"
#include "sqe/editable_quadratic_problem.h"
#include "sqe/handles.h"
#include "sqe/norm.h"
#include "sqe/quadratic_problem.h"
#include "sqe/smoothing_norm.h"
#include "sqe/stacked_norm.h"

namespace sqe {

/// Constraints on all d coordinates of some vertices: hard (positions met exactly, boundary or
/// interior) and soft (pulled towards their targets with weight w: w |u_i - target_i|^2). Build it
/// by name: VertexConstraints::hard(handles.vertices).add_soft(other.vertices, 1e3).
struct VertexConstraints {
  std::vector<Index> hard_vertices;
  std::vector<Index> soft_vertices;
  std::vector<double> soft_weights;  // one per soft vertex, > 0

  /// Only hard constraints on `vertices`.
  static VertexConstraints hard(std::vector<Index> vertices) {
    VertexConstraints c;
    c.hard_vertices = std::move(vertices);
    return c;
  }
  /// The vertices of handle sets as read from handle files (sqe/io/handles_io.h): `hard` exact,
  /// `soft` pulled with `soft_weight`. Their positions go to EnergyMinimizer::solve.
  static VertexConstraints of(const HandleSet& hard, const HandleSet& soft = {}, double soft_weight = 1.0) {
    VertexConstraints c = VertexConstraints::hard(hard.vertices);
    c.add_soft(soft.vertices, soft_weight);
    return c;
  }
  /// Adds soft constraints on `vertices`, all with `weight`.
  VertexConstraints& add_soft(const std::vector<Index>& vertices, double weight) {
    soft_vertices.insert(soft_vertices.end(), vertices.begin(), vertices.end());
    soft_weights.insert(soft_weights.end(), vertices.size(), weight);
    return *this;
  }
};

/// Seconds elapsed since `start` (steady clock), for stage timings.
double seconds_since(std::chrono::steady_clock::time_point start);

struct StageTimes {
  double assembly = 0;       // seconds: E, c (a local/global step's c with its state's energy)
  double factorization = 0;  // seconds: E^T W_n E, elimination, factorisation
  double solve = 0;          // seconds: right-hand side and back-substitution
  StageTimes& operator+=(const StageTimes& more) {
    assembly += more.assembly;
    factorization += more.factorization;
    solve += more.solve;
    return *this;
  }
};

struct MinimizerResult {
  SolverStatus status;
  Eigen::MatrixXd positions;       // |V| x d solution
  Eigen::MatrixXd residual;        // r = E u - c: n sites x columns
  double energy = 0;               // ||r||^2_{W_n} (+ scale * extra_energy with extra rows)
  double integral_energy = 0;      // E_P = ||r||^2_{A_n}
  double variation_energy = 0;     // E_R = ||D_n r||^2_{B_n}
  Eigen::VectorXd element_energy;  // each site's share of E_P (A_t ||r_t||^2 per element), sites
  double extra_energy = 0;         // sum w (X u - g)^2 of the extra rows (unscaled), 0 without
  StageTimes times;                // of this solve (assembly = target assembly)
};

class EnergyMinimizer {
 public:
  /// Keeps references to `energy` and `norm`: they must outlive the minimizer, and binding a
  /// temporary to either does not compile. The norm must be built on the energy's mesh (same
  /// fingerprint) for the energy's discretisation: SmoothingNorm for piecewise-constant energies,
  /// PiecewiseLinearSmoothingNorm for piecewise-linear ones. Assembles E, checks that every
  /// connected component has constrained vertices that fix the energy's kernel
  /// (check_components_constrained), and factorises.
  /// Throws InvalidArgument (norm of another mesh or discretisation, bad or conflicting or
  /// degenerate constraints, floating components, unknown solver).
  /// `extra`: optional rows appended to the energy's least-squares system (a Tikhonov
  /// regulariser, for example), copied; their target must have target_columns(energy) columns.
  EnergyMinimizer(const Energy& energy, const Norm& norm, const VertexConstraints& constraints,
                  const SolverOptions& solver = {}, const ExtraRows* extra = nullptr);
  // Temporaries would dangle: the minimizer keeps references.
  EnergyMinimizer(const Energy&& energy, const Norm& norm, const VertexConstraints& constraints,
                  const SolverOptions& solver = {}, const ExtraRows* extra = nullptr) = delete;
  EnergyMinimizer(const Energy& energy, const Norm&& norm, const VertexConstraints& constraints,
                  const SolverOptions& solver = {}, const ExtraRows* extra = nullptr) = delete;
  EnergyMinimizer(const Energy&& energy, const Norm&& norm, const VertexConstraints& constraints,
                  const SolverOptions& solver = {}, const ExtraRows* extra = nullptr) = delete;

  /// Solves with hard positions (|hard| x d), soft positions (|soft| x d) and the state the
  /// targets depend on (|V| x d or empty; also where an iterative solver with warm_start
  /// starts). Throws InvalidArgument for wrong shapes or NaN.
  MinimizerResult solve(const Eigen::MatrixXd& hard_positions, const Eigen::MatrixXd& soft_positions = Eigen::MatrixXd(),
                        const Eigen::MatrixXd& state = Eigen::MatrixXd()) const;

  /// The targets c of `state` (the local step, in parallel): n sites x target_columns(energy).
  Eigen::MatrixXd targets(const Eigen::MatrixXd& state = Eigen::MatrixXd()) const;
  /// solve() with targets computed already (targets()): the global step alone. With
  /// `with_energies` false only status, positions and times are filled (an iteration that
  /// evaluates its new state anyway needs no energies of the step). `initial_positions`
  /// (|V| x d, or empty): where an iterative solver with warm_start begins.
  MinimizerResult solve_with_targets(const Eigen::MatrixXd& targets, const Eigen::MatrixXd& hard_positions,
                                     const Eigen::MatrixXd& soft_positions = Eigen::MatrixXd(),
                                     bool with_energies = true,
                                     const Eigen::MatrixXd& initial_positions = Eigen::MatrixXd()) const;
  /// evaluate() with targets computed already.
  MinimizerResult evaluate_with_targets(const Eigen::MatrixXd& positions, const Eigen::MatrixXd& targets) const;
  /// evaluate_with_targets(positions, targets).energy alone, the same bits, without what only
  /// the whole result needs (E_R at beta = 0, the per-element energies, copies): the stopping
  /// rule of an iteration.
  double energy_with_targets(const Eigen::MatrixXd& positions, const Eigen::MatrixXd& targets) const;
  /// targets(state), and `energy` = energy_with_targets(state, targets(state)), the same bits:
  /// when the norm weights the sites alone (Norm::site_weights: SmoothingNorm at beta 0) both
  /// come from one pass over the sites (assemble_target_and_residual_norms), the residual of
  /// each site taken while its target is at hand; otherwise two passes. The local step of a
  /// local/global iteration whose stopping rule needs the energy of every state. `state`:
  /// positions, |V| x d (throws InvalidArgument otherwise).
  Eigen::MatrixXd targets_and_energy(const Eigen::MatrixXd& state, double& energy) const;

  /// Rebuilds the system for `energy`, another energy on the same mesh with local operators of
  /// the same shape (components, coordinates, form, discretisation), e.g. AKAP discretised on
  /// the current shape of a flow: assembles E again and refactorises with the symbolic analysis
  /// kept (QuadraticProblem::refactorize; count both with problem().analysis_count() and
  /// factorization_count()). Constraints, norm and extra rows stay. From now on the minimizer
  /// refers to `energy`, which must outlive it (or the next refactorize). Throws InvalidArgument
  /// when the energy does not match. Returns the new factorisation status.
  const SolverStatus& refactorize(const Energy& energy);
  const SolverStatus& refactorize(const Energy&& energy) = delete;  // would dangle
  /// Rebuilds the system for `norm`, another norm of the energy's mesh and discretisation (a
  /// SmoothingNorm of another beta, say): E stays, E^T N E is formed with the new norm and
  /// factorised with the symbolic analysis kept when the pattern is the same
  /// (QuadraticProblem::refactorize(norm): one analysis for every beta > 0; beta = 0 has a
  /// smaller pattern). Constraints and extra rows stay. From now on the minimizer refers to
  /// `norm`, which must outlive it (or the next refactorize). Throws InvalidArgument when the
  /// norm does not match the energy (check as in the constructor). Returns the new
  /// factorisation status.
  const SolverStatus& refactorize(const Norm& norm);
  const SolverStatus& refactorize(const Norm&& norm) = delete;  // would dangle

  /// Makes `vertices` hard as well (every coordinate), appended to constraints().hard_vertices
  /// in the given order; their positions follow in the hard positions of every later solve.
  /// No new factorisation: the first edit keeps the factorisation as an EditableQuadraticProblem
  /// (Schur complement of the kept factor; refactorised only beyond edit.max_extra_unknowns,
  /// `edit` read at the first edit). Throws InvalidArgument (nothing changed) for a vertex out
  /// of range, hard already, soft, or listed twice.
  void add_hard_vertices(const std::vector<Index>& vertices, const EditOptions& edit = {});
  /// The vertices stop being hard; the others keep their order. Throws InvalidArgument (nothing
  /// changed) for a vertex that is not hard or listed twice, or when the constraints left do
  /// not fix the energy's kernel on every component.
  void remove_hard_vertices(const std::vector<Index>& vertices, const EditOptions& edit = {});
  /// Whether hard vertices were added or removed since construction (solves then go through
  /// the edit session).
  bool edited() const { return edits_ != nullptr; }
  /// Numeric factorisations so far, over every refactorisation of an edit session.
  int factorization_count() const {
    return edits_ ? edits_->factorization_count() : problem_->factorization_count();
  }

  /// Many solves follow (an iteration): QuadraticProblem::prepare_repeated_solves.
  void prepare_repeated_solves() const { problem().prepare_repeated_solves(); }

  const RowMatrix& energy_operator() const { return E_; }
  /// The problem whose factorisation is kept (after edits: the edit session's base).
  const QuadraticProblem& problem() const { return edits_ ? edits_->base() : *problem_; }
  const SolverStatus& factorization_status() const { return problem().factorization_status(); }
  /// Times of the set-up: assembly of E, factorisation.
  const StageTimes& setup_times() const { return setup_; }

  /// Energies of given positions (|V| x d) with the targets of `state` (status: success).
  MinimizerResult evaluate(const Eigen::MatrixXd& positions, const Eigen::MatrixXd& state = Eigen::MatrixXd()) const;

  const Energy& energy() const { return *energy_; }
  const VertexConstraints& constraints() const { return vertex_constraints_; }
  /// sum_s w_s |U_s - t_s|^2 of the soft constraints for positions U (|V| x d).
  double soft_penalty(const Eigen::MatrixXd& positions, const Eigen::MatrixXd& soft_positions) const;
  const Norm& norm() const { return *norm_; }

  /// Residual r = E u - c for positions U (|V| x d) and targets c from `state`.
  Eigen::MatrixXd residual(const Eigen::MatrixXd& positions, const Eigen::MatrixXd& state = Eigen::MatrixXd()) const;

 private:
  void fill_energies(MinimizerResult& result) const;
  /// The edit session, adopting problem_ at the first edit.
  EditableQuadraticProblem& edits(const EditOptions& edit);
  /// Throws InvalidArgument unless positions are |V| x d and targets n sites x columns.
  void check_evaluation(const Eigen::MatrixXd& positions, const Eigen::MatrixXd& targets) const;
  void add_extra_energy(MinimizerResult& result, const Eigen::MatrixXd& unknowns) const;
  /// sum w (X u - g)^2 of the extra rows (unscaled).
  double extra_rows_energy(const Eigen::MatrixXd& unknowns) const;
  Eigen::MatrixXd unknowns_from_positions(const Eigen::MatrixXd& positions) const;
  Eigen::MatrixXd positions_from_unknowns(const Eigen::MatrixXd& unknowns) const;
  Eigen::MatrixXd constraint_values(const std::vector<Index>& vertices, const Eigen::MatrixXd& positions,
                                    const char* what) const;

  const Energy* energy_;  // rebound by refactorize(energy)
  const Norm* norm_;      // rebound by refactorize(norm)
  VertexConstraints vertex_constraints_;
  RowMatrix E_;
  std::unique_ptr<ExtraRows> extra_;
  RowMatrix system_;                    // [E; extra rows] when there are extra rows
  std::unique_ptr<StackedNorm> system_norm_;
  std::unique_ptr<QuadraticProblem> problem_;     // until the first edit
  std::unique_ptr<EditableQuadraticProblem> edits_;  // from the first edit on
  SolverOptions solver_options_;
  StageTimes setup_;
};

/// Energies of positions (|V| x d) without constraints or a factorisation: assembles E and the
/// targets of `state`, and evaluates E_P, E_R, ||r||^2_{W_n} and the per-element energy.
MinimizerResult evaluate_energy(const Energy& energy, const Norm& norm, const Eigen::MatrixXd& positions,
                                const Eigen::MatrixXd& state = Eigen::MatrixXd());

/// The unknown layout of an energy for positions |V| x d: d|V| x 1 interleaved (coupled) or the
/// positions themselves (per-coordinate).
Eigen::MatrixXd unknowns_from_positions(const Energy& energy, const Eigen::MatrixXd& positions);

}  // namespace sqe
