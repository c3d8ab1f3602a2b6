#include "sqe/references/energy_reference.h"

#include <mutex>

#include "sqe/energies/builtin_energies.h"
#include "sqe/references/planar_arap_reference.h"
#include "sqe/references/surface_arap_reference.h"

namespace sqe {
namespace {

/// Registers `kind`'s `name` again with `reference`.
void attach(const std::string& name, MeshKind kind, EnergyReference reference) {
  EnergyDescription description = find_energy(name, kind);
  description.reference = std::move(reference);
  register_energy(std::move(description));
}

}  // namespace

ReferenceSolution reference_solution(ReferenceResult result) {
  ReferenceSolution out;
  out.converged = result.converged;
  out.positions = std::move(result.positions);
  out.energy = result.energy;
  out.iterations = result.iterations;
  out.seconds = result.seconds;
  out.message = std::move(result.message);
  return out;
}

bool register_builtin_references() {
  static std::once_flag once;
  std::call_once(once, [] {
    register_builtin_energies();
    attach("arap", MeshKind::planar, ceres_reference<PlanarArapResidual>());
    attach("arap", MeshKind::surface, ceres_reference<SurfaceArapResidual>());
  });
  return true;
}

}  // namespace sqe
