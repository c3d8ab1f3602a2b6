#include "sqe/energy_minimizer.h"

#include <chrono>

#include "sqe/errors.h"
#include "sqe/sparse_products.h"

namespace sqe {
double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

namespace {

bool coupled(const Energy& energy) { return energy.form() == EnergyForm::coupled; }

/// The sites whose rows of E and targets a partitioned norm needs on this process, or null
/// (every site).
const std::vector<char>* assembled_sites(const Norm& norm) {
  const MeshPart* part = norm.distributed_part();
  return part ? &part->assembled : nullptr;
}

/// Throws InvalidArgument naming `what` when `norm` is a share of a partitioned mesh.
void refuse_distributed(const Norm& norm, const char* what) {
  if (const MeshPart* part = norm.distributed_part())
    throw InvalidArgument(std::string(what) + " is not supported on a mesh partitioned over " +
                          std::to_string(part->size) + " processes: run it on one process");
}

/// Throws InvalidArgument unless `positions` is |V| x d for the energy's mesh.
void check_positions(const Energy& energy, const Eigen::MatrixXd& positions) {
  if (positions.rows() != energy.mesh().vertex_count() || positions.cols() != energy.coordinates())
    throw InvalidArgument("positions must be |V| x d");
}

/// E_P, E_R, ||r||^2_{W_n} and the per-element energy of result.residual.
void fill_norm_energies(const Norm& norm, MinimizerResult& result) {
  NormEnergies energies = norm.energies(result.residual, true);
  result.integral_energy = energies.integral;
  result.variation_energy = energies.variation;
  result.energy = energies.squared_norm;
  result.element_energy = std::move(energies.site_energies);
}

const char* name_of(Discretization d) {
  return d == Discretization::piecewise_constant ? "piecewise-constant" : "piecewise-linear";
}

/// Throws InvalidArgument unless `norm` integrates `energy`'s residuals: same discretisation,
/// same number of sites, built on the same mesh.
void check_norm_matches(const Energy& energy, const Norm& norm) {
  if (norm.discretization() != energy.discretization())
    throw InvalidArgument(std::string("the energy is ") + name_of(energy.discretization()) + " but the norm is " +
                          name_of(norm.discretization()) +
                          " (use SmoothingNorm for per-element energies, PiecewiseLinearSmoothingNorm for per-vertex ones)");
  if (norm.sites() != energy.site_count())
    throw InvalidArgument("the norm has " + std::to_string(norm.sites()) + " sites, the energy " +
                          std::to_string(energy.site_count()));
  if (norm.mesh_fingerprint() != mesh_fingerprint(energy.mesh()))
    throw InvalidArgument("the norm was built on another mesh than the energy's (same size, other vertices or elements)");
}

/// Unknown indices of whole-vertex constraints: d per vertex (coupled) or one (per-coordinate).
/// The vertices are in range: check_components_constrained has checked them.
std::vector<Index> unknowns_of(const Energy& energy, const std::vector<Index>& vertices) {
  std::vector<Index> unknowns;
  const int d = energy.coordinates();
  for (Index v : vertices) {
    if (coupled(energy))
      for (int c = 0; c < d; ++c) unknowns.push_back(d * v + c);
    else
      unknowns.push_back(v);
  }
  return unknowns;
}

}  // namespace

EnergyMinimizer::EnergyMinimizer(const Energy& energy, const Norm& norm, const VertexConstraints& constraints,
                                 const SolverOptions& solver, const ExtraRows* extra)
    : energy_(&energy), norm_(&norm), vertex_constraints_(constraints), solver_options_(solver) {
  check_norm_matches(energy, norm);
  if (constraints.soft_vertices.size() != constraints.soft_weights.size())
    throw InvalidArgument("soft constraints need one weight per vertex");
  std::vector<Index> constrained = constraints.hard_vertices;
  constrained.insert(constrained.end(), constraints.soft_vertices.begin(), constraints.soft_vertices.end());
  check_constraints_fix_kernel(energy.mesh(), constrained, energy.constrained_vertices_needed());

  Constraints unknown_constraints;
  unknown_constraints.hard = unknowns_of(energy, constraints.hard_vertices);
  unknown_constraints.soft = unknowns_of(energy, constraints.soft_vertices);
  const int per_vertex = coupled(energy) ? energy.coordinates() : 1;
  for (double w : constraints.soft_weights)
    for (int c = 0; c < per_vertex; ++c) unknown_constraints.soft_weights.push_back(w);

  auto start = std::chrono::steady_clock::now();
  E_ = assemble_operator(energy, assembled_sites(norm));
  setup_.assembly = seconds_since(start);
  start = std::chrono::steady_clock::now();
  if (extra) refuse_distributed(norm, "extra rows (a Tikhonov regulariser)");
  if (extra) {
    if (extra->rows.cols() != E_.cols() || extra->weights.size() != extra->rows.rows() ||
        extra->target.rows() != extra->rows.rows() || extra->target.cols() != target_columns(energy))
      throw InvalidArgument("extra rows: shapes do not match the energy (rows, weights, target)");
    extra_ = std::make_unique<ExtraRows>(*extra);
    system_ = stack_rows(E_, extra_->rows);
    system_norm_ = std::make_unique<StackedNorm>(norm, E_.rows(), extra_->scale * extra_->weights);
    problem_ = std::make_unique<QuadraticProblem>(system_, *system_norm_, unknown_constraints,
                                                  make_linear_solver(solver), energy.cancelling_couplings());
  } else {
    problem_ = std::make_unique<QuadraticProblem>(E_, norm, unknown_constraints, make_linear_solver(solver),
                                                  energy.cancelling_couplings());
  }
  setup_.factorization = seconds_since(start);
  if (const MeshPart* part = norm.distributed_part()) {
    part->figures->assembly_seconds = setup_.assembly;
    part->figures->setup_seconds = setup_.factorization;
    part->figures->partial_nonzeros = problem_->factorized_nonzeros();
  }
}

const SolverStatus& EnergyMinimizer::refactorize(const Energy& energy) {
  if (energy.components() != energy_->components() || energy.coordinates() != energy_->coordinates() ||
      energy.form() != energy_->form() || energy.discretization() != energy_->discretization())
    throw InvalidArgument("refactorize: the new energy's local operators differ in shape from the minimizer's");
  check_norm_matches(energy, *norm_);
  auto start = std::chrono::steady_clock::now();
  RowMatrix E = assemble_operator(energy, assembled_sites(*norm_));
  setup_.assembly = seconds_since(start);
  start = std::chrono::steady_clock::now();
  energy_ = &energy;
  E_ = std::move(E);  // the problem references E_ (or system_): same objects, new values
  if (extra_) system_ = stack_rows(E_, extra_->rows);
  if (edits_) {
    edits_->refactorize();
  } else {
    problem_->set_cancelling_couplings(energy.cancelling_couplings());
    problem_->refactorize();
  }
  setup_.factorization = seconds_since(start);
  return factorization_status();
}

const SolverStatus& EnergyMinimizer::refactorize(const Norm& norm) {
  check_norm_matches(*energy_, norm);
  refuse_distributed(norm, "a new norm (another beta)");
  refuse_distributed(*norm_, "a new norm (another beta)");
  const auto start = std::chrono::steady_clock::now();
  if (extra_) {
    // The new stacked norm takes over from the old one only once the problem refers to it.
    auto stacked = std::make_unique<StackedNorm>(norm, E_.rows(), extra_->scale * extra_->weights);
    if (edits_)
      edits_->refactorize(*stacked);
    else
      problem_->refactorize(*stacked);
    system_norm_ = std::move(stacked);
  } else if (edits_) {
    edits_->refactorize(norm);
  } else {
    problem_->refactorize(norm);
  }
  norm_ = &norm;
  setup_.assembly = 0;  // E is kept
  setup_.factorization = seconds_since(start);
  return factorization_status();
}

EditableQuadraticProblem& EnergyMinimizer::edits(const EditOptions& edit) {
  if (!edits_) {
    refuse_distributed(*norm_, "adding or removing hard handles");
    const RowMatrix& system = extra_ ? system_ : E_;
    const Norm& norm = extra_ ? static_cast<const Norm&>(*system_norm_) : *norm_;
    edits_ = std::make_unique<EditableQuadraticProblem>(std::move(problem_), system, norm, solver_options_, edit);
  }
  return *edits_;
}

namespace {

/// Throws InvalidArgument naming `what` unless every vertex is in range and listed once;
/// `mark` (|V|, zero) gets 1 at each.
void check_vertex_list(const std::vector<Index>& vertices, Index vertex_count, std::vector<char>& mark, const char* what) {
  for (Index v : vertices) {
    if (v < 0 || v >= vertex_count)
      throw InvalidArgument(std::string(what) + ": vertex " + std::to_string(v) + " out of range [0, " +
                            std::to_string(vertex_count) + ")");
    if (mark[v]) throw InvalidArgument(std::string(what) + ": vertex " + std::to_string(v) + " is listed twice");
    mark[v] = 1;
  }
}

}  // namespace

void EnergyMinimizer::add_hard_vertices(const std::vector<Index>& vertices, const EditOptions& edit) {
  const Index n = energy_->mesh().vertex_count();
  std::vector<char> listed(n, 0), taken(n, 0);
  check_vertex_list(vertices, n, listed, "add hard vertices");
  for (Index v : vertex_constraints_.hard_vertices) taken[v] = 1;
  for (Index v : vertex_constraints_.soft_vertices) taken[v] = 2;
  for (Index v : vertices)
    if (taken[v])
      throw InvalidArgument("add hard vertices: vertex " + std::to_string(v) +
                            (taken[v] == 1 ? " is hard already" : " has a soft constraint"));
  if (vertices.empty()) return;
  edits(edit).add_hard(unknowns_of(*energy_, vertices));
  vertex_constraints_.hard_vertices.insert(vertex_constraints_.hard_vertices.end(), vertices.begin(), vertices.end());
}

void EnergyMinimizer::remove_hard_vertices(const std::vector<Index>& vertices, const EditOptions& edit) {
  const Index n = energy_->mesh().vertex_count();
  std::vector<char> listed(n, 0), hard(n, 0);
  check_vertex_list(vertices, n, listed, "remove hard vertices");
  for (Index v : vertex_constraints_.hard_vertices) hard[v] = 1;
  for (Index v : vertices)
    if (!hard[v]) throw InvalidArgument("remove hard vertices: vertex " + std::to_string(v) + " is not hard");
  if (vertices.empty()) return;
  std::vector<Index> kept;
  for (Index v : vertex_constraints_.hard_vertices)
    if (!listed[v]) kept.push_back(v);
  std::vector<Index> constrained = kept;
  constrained.insert(constrained.end(), vertex_constraints_.soft_vertices.begin(), vertex_constraints_.soft_vertices.end());
  try {
    check_constraints_fix_kernel(energy_->mesh(), constrained, energy_->constrained_vertices_needed());
  } catch (const InvalidArgument& e) {
    throw InvalidArgument(std::string("remove hard vertices: ") + e.what());
  }
  edits(edit).remove_hard(unknowns_of(*energy_, vertices));
  vertex_constraints_.hard_vertices = std::move(kept);
}

Eigen::MatrixXd unknowns_from_positions(const Energy& energy, const Eigen::MatrixXd& positions) {
  if (!coupled(energy)) return positions;
  Eigen::MatrixXd u(positions.size(), 1);
  for (Index v = 0; v < positions.rows(); ++v)
    for (Index c = 0; c < positions.cols(); ++c) u(positions.cols() * v + c, 0) = positions(v, c);
  return u;
}

Eigen::MatrixXd EnergyMinimizer::unknowns_from_positions(const Eigen::MatrixXd& positions) const {
  return sqe::unknowns_from_positions(*energy_, positions);
}

MinimizerResult evaluate_energy(const Energy& energy, const Norm& norm, const Eigen::MatrixXd& positions,
                                const Eigen::MatrixXd& state) {
  check_norm_matches(energy, norm);
  check_positions(energy, positions);
  MinimizerResult result;
  result.positions = positions;
  result.residual = product_minus(assemble_operator(energy), unknowns_from_positions(energy, positions),
                                  assemble_target(energy, state));  // r = E u - c as the minimizer forms it
  fill_norm_energies(norm, result);
  return result;
}

Eigen::MatrixXd EnergyMinimizer::positions_from_unknowns(const Eigen::MatrixXd& unknowns) const {
  if (!coupled(*energy_)) return unknowns;
  const int d = energy_->coordinates();
  Eigen::MatrixXd positions(energy_->mesh().vertex_count(), d);
  for (Index v = 0; v < positions.rows(); ++v)
    for (int c = 0; c < d; ++c) positions(v, c) = unknowns(d * v + c, 0);
  return positions;
}

Eigen::MatrixXd EnergyMinimizer::constraint_values(const std::vector<Index>& vertices, const Eigen::MatrixXd& positions,
                                                   const char* what) const {
  const int d = energy_->coordinates();
  if (positions.rows() != static_cast<Index>(vertices.size()) || (positions.size() && positions.cols() != d))
    throw InvalidArgument(std::string(what) + " positions are " + std::to_string(positions.rows()) + " x " +
                          std::to_string(positions.cols()) + ", expected " + std::to_string(vertices.size()) + " x " +
                          std::to_string(d));
  if (coupled(*energy_)) {
    Eigen::MatrixXd values(positions.size(), 1);
    for (Index h = 0; h < positions.rows(); ++h)
      for (int c = 0; c < d; ++c) values(d * h + c, 0) = positions(h, c);
    return values;
  }
  return positions.size() ? positions : Eigen::MatrixXd(0, d);
}

Eigen::MatrixXd EnergyMinimizer::residual(const Eigen::MatrixXd& positions, const Eigen::MatrixXd& state) const {
  return product_minus(E_, unknowns_from_positions(positions), assemble_target(*energy_, state, assembled_sites(*norm_)));
}

Eigen::MatrixXd EnergyMinimizer::targets(const Eigen::MatrixXd& state) const {
  return assemble_target(*energy_, state, assembled_sites(*norm_));
}

MinimizerResult EnergyMinimizer::solve(const Eigen::MatrixXd& hard_positions, const Eigen::MatrixXd& soft_positions,
                                       const Eigen::MatrixXd& state) const {
  // Shapes first: a bad call must not cost a local step.
  constraint_values(vertex_constraints_.hard_vertices, hard_positions, "hard");
  const auto start = std::chrono::steady_clock::now();
  const Eigen::MatrixXd c = targets(state);
  const double assembly = seconds_since(start);
  MinimizerResult result = solve_with_targets(c, hard_positions, soft_positions, true, state);
  result.times.assembly = assembly;
  return result;
}

MinimizerResult EnergyMinimizer::solve_with_targets(const Eigen::MatrixXd& c, const Eigen::MatrixXd& hard_positions,
                                                    const Eigen::MatrixXd& soft_positions, bool with_energies,
                                                    const Eigen::MatrixXd& initial_positions) const {
  MinimizerResult result;
  if (c.rows() != E_.rows() || c.cols() != target_columns(*energy_))
    throw InvalidArgument("targets are " + std::to_string(c.rows()) + " x " + std::to_string(c.cols()) + ", expected " +
                          std::to_string(E_.rows()) + " x " + std::to_string(target_columns(*energy_)));
  const Eigen::MatrixXd hard = constraint_values(vertex_constraints_.hard_vertices, hard_positions, "hard");
  const Eigen::MatrixXd soft = vertex_constraints_.soft_vertices.empty()
                                   ? Eigen::MatrixXd()
                                   : constraint_values(vertex_constraints_.soft_vertices, soft_positions, "soft");
  const auto start = std::chrono::steady_clock::now();
  // The previous iterate (local/global) is where an iterative solver starts.
  const bool guess_is_positions =
      initial_positions.rows() == energy_->mesh().vertex_count() && initial_positions.cols() == energy_->coordinates();
  const Eigen::MatrixXd guess = guess_is_positions ? unknowns_from_positions(initial_positions) : Eigen::MatrixXd();
  SolveResult solved;
  if (extra_) {
    Eigen::MatrixXd stacked(c.rows() + extra_->target.rows(), c.cols());
    stacked << c, extra_->target;
    solved = edits_ ? edits_->solve(stacked, hard, soft, guess) : problem_->solve(stacked, hard, soft, guess);
  } else {
    solved = edits_ ? edits_->solve(c, hard, soft, guess) : problem_->solve(c, hard, soft, guess);
  }
  result.times.solve = seconds_since(start);
  result.status = solved.status;
  if (!solved.status.success) return result;
  result.positions = positions_from_unknowns(solved.solution);
  if (!with_energies) return result;
  result.residual = product_minus(E_, solved.solution, c);
  fill_energies(result);
  if (extra_) add_extra_energy(result, solved.solution);
  return result;
}

void EnergyMinimizer::fill_energies(MinimizerResult& result) const { fill_norm_energies(*norm_, result); }

double EnergyMinimizer::extra_rows_energy(const Eigen::MatrixXd& unknowns) const {
  const Eigen::MatrixXd r = extra_->rows * unknowns - extra_->target;
  return (extra_->weights.asDiagonal() * r).cwiseProduct(r).sum();
}

void EnergyMinimizer::add_extra_energy(MinimizerResult& result, const Eigen::MatrixXd& unknowns) const {
  result.extra_energy = extra_rows_energy(unknowns);
  result.energy += extra_->scale * result.extra_energy;
}

double EnergyMinimizer::soft_penalty(const Eigen::MatrixXd& positions, const Eigen::MatrixXd& soft_positions) const {
  double penalty = 0.0;
  for (size_t s = 0; s < vertex_constraints_.soft_vertices.size(); ++s)
    penalty += vertex_constraints_.soft_weights[s] *
               (positions.row(vertex_constraints_.soft_vertices[s]) - soft_positions.row(static_cast<Index>(s))).squaredNorm();
  return penalty;
}

MinimizerResult EnergyMinimizer::evaluate(const Eigen::MatrixXd& positions, const Eigen::MatrixXd& state) const {
  check_positions(*energy_, positions);
  return evaluate_with_targets(positions, targets(state));
}

void EnergyMinimizer::check_evaluation(const Eigen::MatrixXd& positions, const Eigen::MatrixXd& c) const {
  check_positions(*energy_, positions);
  if (c.rows() != E_.rows() || c.cols() != target_columns(*energy_)) throw InvalidArgument("targets have the wrong shape");
}

double EnergyMinimizer::energy_with_targets(const Eigen::MatrixXd& positions, const Eigen::MatrixXd& c) const {
  check_evaluation(positions, c);
  const Eigen::MatrixXd unknowns = unknowns_from_positions(positions);
  double energy = norm_->residual_squared_norm(E_, unknowns, c);  // = energies().squared_norm
  if (extra_) energy += extra_->scale * extra_rows_energy(unknowns);  // as add_extra_energy
  return energy;
}

Eigen::MatrixXd EnergyMinimizer::targets_and_energy(const Eigen::MatrixXd& state, double& energy) const {
  const Eigen::VectorXd* weights = norm_->site_weights();
  if (!weights) {
    Eigen::MatrixXd c = targets(state);
    energy = energy_with_targets(state, c);
    return c;
  }
  check_positions(*energy_, state);
  const Eigen::MatrixXd unknowns = unknowns_from_positions(state);
  Eigen::VectorXd site_norms;
  Eigen::MatrixXd c = assemble_target_and_residual_norms(*energy_, state, E_, unknowns, *weights, site_norms);
  energy = ordered_sum(site_norms);  // as the norm's residual_squared_norm
  if (extra_) energy += extra_->scale * extra_rows_energy(unknowns);  // as energy_with_targets
  return c;
}

MinimizerResult EnergyMinimizer::evaluate_with_targets(const Eigen::MatrixXd& positions, const Eigen::MatrixXd& c) const {
  check_evaluation(positions, c);
  MinimizerResult result;
  result.positions = positions;
  result.residual = product_minus(E_, unknowns_from_positions(positions), c);
  fill_energies(result);
  if (extra_) add_extra_energy(result, unknowns_from_positions(positions));
  return result;
}

}  // namespace sqe
