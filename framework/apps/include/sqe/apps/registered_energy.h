#pragma once
// What the pipelines share about a registered energy (sqe/energy_registry.h): the lookup for a
// mesh kind with the options resolved, and the solve the registry asks for (one linear solve or
// the local/global iteration).
#include <memory>
#include <string>

#include "sqe/energies/builtin_energies.h"
#include "sqe/energy_registry.h"
#include "sqe/local_global.h"

namespace sqe {

/// A registered energy made for one mesh: its description and the energy (E_t, c_t).
struct RegisteredEnergy {
  EnergyDescription description;
  std::unique_ptr<Energy> energy;
};

/// find_energy(name, kind) and make_energy on `mesh` with `parameters`. Throws InvalidArgument
/// (unknown name, not for this kind of mesh, bad options) or what the factory throws.
RegisteredEnergy make_registered_energy(const std::string& name, MeshKind kind, const Mesh& mesh,
                                        const EnergyParameters& parameters = {});

/// One linear solve of `minimizer` recorded in `out` (history: one entry; times add up).
/// hard_positions |hard| x d, soft_positions |soft| x d or empty. Throws SolverError "stage: why"
/// when the factorisation or the solve fails.
void solve_linear_into(SolveSummary& out, const EnergyMinimizer& minimizer, const Eigen::MatrixXd& hard_positions,
                       const Eigen::MatrixXd& soft_positions, const std::string& stage);

/// solve_linear_into or, for a local/global energy, iterate_into from `start` (|V| x d) with
/// `iteration`, as `solve` says.
void minimize_into(SolveSummary& out, EnergySolve solve, const EnergyMinimizer& minimizer, const Eigen::MatrixXd& start,
                   const Eigen::MatrixXd& hard_positions, const Eigen::MatrixXd& soft_positions,
                   const LocalGlobalOptions& iteration, const std::string& stage);

/// "name (a, b, c)" lists for messages: the names of `kind` whose discretisation is per element.
std::string per_element_energy_names(MeshKind kind);

}  // namespace sqe
