#include "sqe/energies/planar_energies.h"

#include "sqe/energies/linear_planar_deformation.h"
#include "sqe/errors.h"

namespace sqe {

std::vector<std::string> planar_energy_names() { return {"asap", "larap"}; }

std::unique_ptr<Energy> make_planar_energy(const std::string& name, const Mesh& planar_mesh) {
  if (name == "asap") return std::make_unique<AsapEnergy>(planar_mesh);
  if (name == "larap") return std::make_unique<LarapEnergy>(planar_mesh);
  std::string names;
  for (const auto& n : planar_energy_names()) names += (names.empty() ? "" : ", ") + n;
  throw InvalidArgument("unknown energy '" + name + "'; known energies: " + names);
}

}  // namespace sqe
