#include "sqe/apps/registered_energy.h"

#include "sqe/errors.h"

namespace sqe {

RegisteredEnergy make_registered_energy(const std::string& name, MeshKind kind, const Mesh& mesh,
                                        const EnergyParameters& parameters) {
  RegisteredEnergy out;
  out.description = find_energy(name, kind);
  out.energy = make_energy(out.description, mesh, parameters);
  return out;
}

void solve_linear_into(SolveSummary& out, const EnergyMinimizer& minimizer, const Eigen::MatrixXd& hard_positions,
                       const Eigen::MatrixXd& soft_positions, const std::string& stage) {
  if (!minimizer.factorization_status().success)
    throw SolverError(stage + ": " + minimizer.factorization_status().message);
  out.result = minimizer.solve(hard_positions, soft_positions);
  if (!out.result.status.success) throw SolverError(stage + ": " + out.result.status.message);
  out.times += minimizer.setup_times();
  out.times += out.result.times;
  out.energy_history = {out.result.energy};
  record_solver(out, minimizer);
}

void minimize_into(SolveSummary& out, EnergySolve solve, const EnergyMinimizer& minimizer, const Eigen::MatrixXd& start,
                   const Eigen::MatrixXd& hard_positions, const Eigen::MatrixXd& soft_positions,
                   const LocalGlobalOptions& iteration, const std::string& stage) {
  if (solve == EnergySolve::linear)
    solve_linear_into(out, minimizer, hard_positions, soft_positions, stage);
  else
    iterate_into(out, minimizer, start, hard_positions, soft_positions, iteration, stage);
}

std::string per_element_energy_names(MeshKind kind) {
  std::vector<std::string> names;
  for (const EnergyDescription& e : registered_energies())
    if (e.mesh_kind == kind && e.discretisation == Discretisation::per_element) names.push_back(e.name);
  return join_names(names);
}

}  // namespace sqe
