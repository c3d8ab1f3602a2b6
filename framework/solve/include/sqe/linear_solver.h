#pragma once
// Interchangeable sparse symmetric positive definite solvers behind one interface:
// analyze (pattern) / factorize (values) / solve (several right-hand sides), created by name.
#include <Eigen/Core>
#include <Eigen/Sparse>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace sqe {

/// Outcome of a numerical step. Failures (not positive definite, no convergence, NaN) are values,
/// not exceptions: callers decide.
struct SolverStatus {
  bool success = true;
  std::string message;  // empty on success
  int iterations = 0;   // iterative solvers: the largest over the right-hand sides
  double residual = 0;  // iterative solvers: the largest relative residual |A x - b| / |b|
  /// Direct solvers, after factorize: min(D) / max(D) over the pivots D of A = P^T L D L^T P
  /// (for an LL^T factor, (min diag L / max diag L)^2: the same number). It is the measure that
  /// DirectOptions::singular_pivot_ratio is compared with. Empty when not measured (cg, or a
  /// factorisation that failed before the pivots were known).
  std::optional<double> pivot_ratio;
  /// Direct solvers, after factorize: the values the factor stores (ldlt: the entries of L below
  /// the diagonal and D; cholmod: its supernodes' dense blocks, the relaxed supernodes' zeros
  /// included, and with split the separator's dense blocks): 8 bytes each of the factor's memory,
  /// its indices besides. Empty when not measured (cg, a factorisation that failed before it
  /// had a factor).
  std::optional<long long> factor_entries;
  static SolverStatus failure(std::string why) {
    SolverStatus s;
    s.success = false;
    s.message = std::move(why);
    return s;
  }
};

/// Options of the direct solvers (ldlt, cholmod).
struct DirectOptions {
  /// A factorisation whose pivot ratio min(D) / max(D) (see SolverStatus::pivot_ratio) is at most
  /// singular_pivot_threshold(*this, n) = max(singular_pivot_ratio, 10 n eps) is reported as
  /// numerically singular: its smallest pivot is round-off. In [0, 1); 0 disables the check.
  /// The n-dependent part is there because round-off pivots grow with n; well-posed but
  /// ill-conditioned systems (a stiff soft pin, a Tikhonov regulariser on a graded mesh, large
  /// LSCM problems) have pivot ratios orders of magnitude above both terms
  /// (tests/test_backend_conformance.cpp).
  double singular_pivot_ratio = 1e-12;
  bool operator==(const DirectOptions& other) const { return singular_pivot_ratio == other.singular_pivot_ratio; }
};

/// max(options.singular_pivot_ratio, 10 n eps) for an n x n matrix, or 0 (no check) when
/// singular_pivot_ratio is 0: the threshold every direct backend compares its pivot ratio with.
double singular_pivot_threshold(const DirectOptions& options, Eigen::Index n);

/// Options of the iterative solver (cg).
struct IterativeOptions {
  /// Relative residual tolerance |A x - b| / |b|, in (0, 1).
  double tolerance = 1e-10;
  /// Iteration cap per right-hand side, >= 1. The default keeps a badly conditioned system from
  /// running for hours: it fails with a status instead.
  int max_iterations = 10000;
  /// "ichol" (incomplete Cholesky) or "jacobi" (diagonal).
  std::string preconditioner = "ichol";
  /// When true, a `solution` passed to LinearSolver::solve with the shape of the right-hand side
  /// is the initial guess of each column (the caller keeps the previous solution, not the
  /// solver); when false, or for another shape, every column starts from zero.
  bool warm_start = true;
  bool operator==(const IterativeOptions& other) const {
    return tolerance == other.tolerance && max_iterations == other.max_iterations &&
           preconditioner == other.preconditioner && warm_start == other.warm_start;
  }
};

struct SolverOptions {
  /// A registered solver: "ldlt" (Eigen SimplicialLDLT, AMD ordering), "cholmod" (CHOLMOD
  /// supernodal Cholesky), "cg" (Eigen conjugate gradients), "auto" (cholmod, or ldlt in a build
  /// without CHOLMOD), or a user's (register_linear_solver).
  std::string name = "auto";
  DirectOptions direct;
  IterativeOptions iterative;
  /// key=value options of a user's backend: the keys it declared when it was registered.
  std::map<std::string, std::string> backend;

  /// Empty when every option is valid, otherwise which option is wrong and why (the first one),
  /// e.g. "iterative.tolerance must be in (0, 1), got 1e+300". Does not look the name up.
  std::string validate() const;
  /// validate() as a bool; the message goes to `error` when it is not null (Ceres' IsValid).
  bool is_valid(std::string* error = nullptr) const;
  bool operator==(const SolverOptions& other) const {
    return name == other.name && direct == other.direct && iterative == other.iterative && backend == other.backend;
  }
  bool operator!=(const SolverOptions& other) const { return !(*this == other); }
};

/// A sparse SPD solver. The public calls check their input and count factorisations, then call
/// the backend's private do_analyze / do_factorize / do_solve (non-virtual interface): a backend
/// implements the numerics only.
class LinearSolver {
 public:
  virtual ~LinearSolver() = default;
  virtual std::string name() const = 0;

  /// Symbolic step on the pattern of `matrix` (n x n, symmetric, both triangles stored). Kept
  /// until the next analyze; factorize() may be called any number of times with that pattern.
  /// Throws InvalidArgument for a non-square matrix.
  SolverStatus analyze(const Eigen::SparseMatrix<double>& matrix);
  /// Numeric factorisation (direct) or preconditioner set-up (cg) of `matrix` (n x n, the pattern
  /// given to analyze). Counted in factorization_count() whenever it reaches the backend. A
  /// failure status when analyze has not succeeded or the values are not finite. Throws
  /// InvalidArgument when the shape differs from the analysed one.
  SolverStatus factorize(const Eigen::SparseMatrix<double>& matrix);
  /// X = A^{-1} B for every column of `rhs` (n x m) into `solution` (n x m on success); no
  /// refactorisation. An iterative backend with warm_start uses a `solution` of shape n x m on
  /// entry as its initial guess. Const and safe to call from several threads at once. A failure
  /// status without a valid factorisation, for non-finite `rhs` or a non-finite result. Throws
  /// InvalidArgument when rhs does not have n rows.
  SolverStatus solve(const Eigen::MatrixXd& rhs, Eigen::MatrixXd& solution) const;
  /// A hint that many solves with this factorisation follow (a local/global iteration): a
  /// backend may turn its factor into a form that back-substitutes faster, once, at the cost of
  /// about one solve (cholmod: the supernodal factor becomes a simplicial one without the zeros
  /// of its relaxed supernodes, whose back-substitution with few right-hand sides is faster). Later solves
  /// equal earlier ones to rounding, not bit for bit. Safe to call with concurrent solves; does
  /// nothing without a valid factorisation. The next factorize starts from the analysis again.
  void prepare_repeated_solves() const;

  /// From now on the matrices and right-hand sides this process passes are its share of the
  /// system, which is their sum over the processes the solver runs on (SolverProcesses): the
  /// assembly of a mesh partitioned over them (sqe/mesh_part.h). Every process passes a matrix
  /// of the same size (its share's pattern may differ) and gets the whole solution. Call before
  /// analyze. Returns whether the backend can (a distributed one); nothing changes when not.
  bool sum_over_processes();
  /// Whether sum_over_processes() took effect.
  bool sums_over_processes() const { return sums_over_processes_; }

  /// How many numeric factorisations this solver has performed.
  int factorization_count() const { return factorizations_; }
  /// How many symbolic analyses (analyze calls) this solver has performed.
  int analysis_count() const { return analyses_; }
  /// n of the analysed matrix, -1 before analyze.
  Eigen::Index size() const { return size_; }

 private:
  /// Called with a square matrix.
  virtual SolverStatus do_analyze(const Eigen::SparseMatrix<double>& matrix) = 0;
  /// Called after a successful do_analyze, with a finite matrix of the analysed shape.
  virtual SolverStatus do_factorize(const Eigen::SparseMatrix<double>& matrix) = 0;
  /// Called after a successful do_factorize with finite rhs of n rows; `solution` as given to
  /// solve(). Must not mutate shared state without a lock: solve() may run concurrently.
  virtual SolverStatus do_solve(const Eigen::MatrixXd& rhs, Eigen::MatrixXd& solution) const = 0;
  /// Called after a successful do_factorize; the default does nothing. Must lock as do_solve.
  virtual void do_prepare_repeated_solves() const {}
  /// Called by sum_over_processes before any analyze; true when the backend adds the processes'
  /// shares from now on. The default: false (one process's whole system only).
  virtual bool do_sum_over_processes() { return false; }

  int factorizations_ = 0;
  int analyses_ = 0;
  Eigen::Index size_ = -1;
  bool analyzed_ = false, factored_ = false;
  bool sums_over_processes_ = false;
};

/// Makes a solver from its options (already validated, name already looked up).
using LinearSolverFactory = std::function<std::unique_ptr<LinearSolver>(const SolverOptions&)>;

/// Adds (or replaces) a solver in the process-wide registry that make_linear_solver,
/// parse_solver_config, the pipelines and the program's --solver option look names up in. The
/// built-in backends register themselves the same way (sqe/backends.h). `option_keys`: keys the
/// backend reads from SolverOptions::backend, which parse_solver_config then accepts after its
/// name ("mysolver:fill=10"). Thread-safe. Throws InvalidArgument for an empty name or a name with
/// ':', ',', '=' or spaces, no factory, or an option key that is empty, has one of those
/// characters or is a built-in key.
void register_linear_solver(const std::string& name, LinearSolverFactory factory,
                            std::vector<std::string> option_keys = {});

/// The processes a backend's solves run on together: this process's rank among `size` (all of
/// MPI_COMM_WORLD for a distributed backend, e.g. petsc under mpirun), {0, 1} for one process.
/// Every process of a distributed solve calls the same solver calls in the same order.
struct SolverProcesses {
  int rank = 0;              // this process's, in [0, size)
  int size = 1;              // how many processes solve together
  bool distributed = false;  // the solver declared its processes (it can run on several)
  /// Adds `count` doubles entry by entry over the processes, in place, the same bits on every
  /// process, in rank order (collective); empty for one process.
  std::function<void(double* values, std::size_t count)> sum;
};

/// Declares that the registered solver `name` solves on several processes: `processes` starts its
/// runtime (e.g. MPI) when it has not started and says which processes there are. Thread-safe.
/// Throws InvalidArgument for a name that is not registered or an empty function.
void set_linear_solver_processes(const std::string& name, std::function<SolverProcesses()> processes);

/// The processes of the registered solver `name` (starting its runtime the first time), {0, 1}
/// for a solver that did not declare any or an unknown name. A program writes its outputs on
/// rank 0 only.
SolverProcesses linear_solver_processes(const std::string& name);

/// Removes `name` from the registry (a plug-in unloading, a test cleaning up); returns whether
/// it was there. Solvers already made are unaffected. Thread-safe.
bool unregister_linear_solver(const std::string& name);

/// Names in the registry, in registration order.
std::vector<std::string> linear_solver_names();

/// The option keys `name` declared at registration (empty for an unknown name).
std::vector<std::string> linear_solver_option_keys(const std::string& name);

/// The keys every solver config accepts: tolerance, max_iterations, preconditioner, warm_start
/// (IterativeOptions) and singular_pivot_ratio (DirectOptions).
std::vector<std::string> builtin_solver_option_keys();

/// Checks `options` as make_linear_solver does, without making a solver: valid options
/// (validate()), a registered name (the message lists the names that exist), backend keys the
/// solver declared. For refusing a bad --solver before any work. Throws InvalidArgument.
void check_linear_solver(const SolverOptions& options);

/// Creates a solver by options.name from the registry. Throws InvalidArgument for invalid options
/// (the message of validate()), an unknown name (the message lists the names that exist), a
/// backend key the solver did not declare, or whatever the solver's factory throws.
std::unique_ptr<LinearSolver> make_linear_solver(const SolverOptions& options);

/// Parses a solver config "NAME[:key=value,...]" with the built-in keys (see
/// builtin_solver_option_keys) and the keys NAME declared at registration, e.g.
/// "cg:tolerance=1e-10,preconditioner=jacobi", and validates the result. Throws InvalidArgument for
/// a malformed item, a value that does not parse, an unknown key (the message lists the known
/// ones) or an invalid option. NAME itself is looked up by make_linear_solver.
SolverOptions parse_solver_config(const std::string& config);

/// parse_solver_config and check_linear_solver: the solver value a program takes from its
/// --solver option, with its name checked against the registry before any work.
SolverOptions parse_registered_solver_config(const std::string& config);

/// The config string of `options` in the form parse_solver_config reads, every built-in key
/// included; parse_solver_config of it gives back equal options (the program records it in run
/// reports).
std::string solver_config_string(const SolverOptions& options);

/// True when every entry is finite; solvers use it to report NaN results.
bool all_finite(const Eigen::MatrixXd& m);

}  // namespace sqe
