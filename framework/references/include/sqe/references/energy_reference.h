#pragma once
// The Ceres reference of a registered energy (EnergyDescription::reference) from its residual
// form: any ResidualEnergy gets one with ceres_reference<Residual>(), the energy's own class when
// its residual is exact, or the nonlinear residual it approximates (PlanarArapResidual for arap).
#include <utility>

#include "sqe/energy_registry.h"
#include "sqe/references/ceres_minimizer.h"

namespace sqe {

/// ReferenceResult as the registry's ReferenceSolution.
ReferenceSolution reference_solution(ReferenceResult result);

/// The EnergyReference that minimises `make(mesh, parameters)`'s residual with
/// minimize_with_ceres. `make` builds the residual energy (a ResidualEnergy) of a mesh with the
/// registered energy's resolved parameters.
template <class Residual, class Make>
EnergyReference ceres_reference(Make make, CeresOptions options = {}) {
  return [make = std::move(make), options](const Mesh& mesh, const EnergyParameters& parameters, const SmoothingNorm& norm,
                                           const VertexConstraints& constraints, const Eigen::MatrixXd& hard_positions,
                                           const Eigen::MatrixXd& soft_positions, const Eigen::MatrixXd& start) {
    const Residual residual = make(mesh, parameters);
    return reference_solution(
        minimize_with_ceres(residual, norm, constraints, hard_positions, soft_positions, start, options));
  };
}

/// ceres_reference of a residual energy constructed from the mesh alone.
template <class Residual>
EnergyReference ceres_reference(CeresOptions options = {}) {
  return ceres_reference<Residual>([](const Mesh& mesh, const EnergyParameters&) { return Residual(mesh); },
                                   std::move(options));
}

/// Adds the Ceres references of the built-in energies that have a residual form (planar and
/// surface arap: PlanarArapResidual, SurfaceArapResidual) to their registry entries
/// (idempotent, thread-safe; registers the built-in energies first); returns true.
bool register_builtin_references();

namespace detail {
/// A program that includes this header has the built-in references before main().
inline const bool builtin_references_registered = register_builtin_references();
}  // namespace detail

}  // namespace sqe
