#pragma once
// The deformation energies sqe ships, registered by name in the core's energy registry
// (sqe/energy_registry.h), the same way a user's energy is:
//   planar   asap, larap (linear, sec. 5.1), arap (local/global, sec. 5.2), poisson (eq. 15-16),
//            laplacian (per vertex, sec. 4.2)
//   surface  arap (per-triangle rotations, sec. 5.3), arap-spokes (per-vertex rotations),
//            laplacian (per vertex)
//   tet      arap, asap (local/global, sec. 4.1 "Volumetric Domains")
#include "sqe/energy_registry.h"

namespace sqe {

/// Registers the built-in energies (idempotent, thread-safe); returns true.
bool register_builtin_energies();

namespace detail {
/// Any program that includes this header registers the built-ins before main(), and the reference
/// keeps the linker from dropping them from a static sqe::energies.
inline const bool builtin_energies_registered = register_builtin_energies();
}  // namespace detail

}  // namespace sqe
