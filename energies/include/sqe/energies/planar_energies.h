#pragma once
// Planar deformation energies by name, for configs and the command line.
#include <memory>
#include <string>
#include <vector>

#include "sqe/energy.h"

namespace sqe {

/// Names accepted by make_planar_energy: "asap", "larap".
std::vector<std::string> planar_energy_names();

/// Creates a planar energy on `planar_mesh` (2 coordinates per vertex). Throws InvalidArgument for
/// an unknown name (the message lists the known ones).
std::unique_ptr<Energy> make_planar_energy(const std::string& name, const Mesh& planar_mesh);

}  // namespace sqe
