#include "sqe/energies/builtin_energies.h"

#include <mutex>

#include "sqe/energies/gradient_field.h"
#include "sqe/energies/laplacian_editing.h"
#include "sqe/energies/linear_planar_deformation.h"
#include "sqe/energies/planar_arap.h"
#include "sqe/energies/spokes_rims_arap.h"
#include "sqe/energies/surface_arap.h"
#include "sqe/energies/volume_arap.h"

namespace sqe {
namespace {

/// The factory of an energy constructed from the mesh alone.
template <class E>
EnergyFactory from_mesh() {
  return [](const Mesh& mesh, const EnergyParameters&) -> std::unique_ptr<Energy> { return std::make_unique<E>(mesh); };
}

/// Poisson with the rest pose's gradients as targets: the identity on every triangle.
std::unique_ptr<Energy> make_rest_poisson(const Mesh& mesh, const EnergyParameters&) {
  Eigen::MatrixXd identity(2 * mesh.element_count(), 2);
  for (Index t = 0; t < mesh.element_count(); ++t) identity.middleRows(2 * t, 2).setIdentity();
  return std::make_unique<PoissonEnergy>(mesh, identity);
}

void add(const char* name, MeshKind kind, Discretisation discretisation, EnergySolve solve, const char* summary,
         EnergyFactory make) {
  EnergyDescription d;
  d.name = name;
  d.mesh_kind = kind;
  d.summary = summary;
  d.discretisation = discretisation;
  d.solve = solve;
  d.make = std::move(make);
  register_energy(std::move(d));
}

}  // namespace

bool register_builtin_energies() {
  static std::once_flag once;
  std::call_once(once, [] {
    constexpr auto element = Discretisation::per_element, vertex = Discretisation::per_vertex;
    constexpr auto linear = EnergySolve::linear, local_global = EnergySolve::local_global;
    constexpr auto planar = MeshKind::planar, surface = MeshKind::surface, tet = MeshKind::tet;
    add("asap", planar, element, linear, "as-similar-as-possible: the closest similarity per triangle (sec. 5.1)",
        from_mesh<AsapEnergy>());
    add("larap", planar, element, linear, "linearised as-rigid-as-possible (sec. 5.1)", from_mesh<LarapEnergy>());
    add("arap", planar, element, local_global, "as-rigid-as-possible: the closest rotation per triangle (sec. 5.2)",
        from_mesh<PlanarArapEnergy>());
    add("poisson", planar, element, linear, "fit every triangle's gradient to the rest pose's (eq. 15-16)",
        make_rest_poisson);
    add("laplacian", planar, vertex, linear, "Laplacian editing: keep every vertex's Laplacian (sec. 4.2)",
        from_mesh<LaplacianEditingEnergy>());
    add("arap", surface, element, local_global, "as-rigid-as-possible: the closest rotation per triangle (sec. 5.3)",
        from_mesh<SurfaceArapEnergy>());
    add("arap-spokes", surface, element, local_global,
        "spokes-and-rims ARAP: the closest rotation per vertex (Chao et al. 2010)", from_mesh<SpokesAndRimsArapEnergy>());
    add("laplacian", surface, vertex, linear, "Laplacian editing: keep every vertex's Laplacian (sec. 4.2)",
        from_mesh<LaplacianEditingEnergy>());
    add("arap", tet, element, local_global, "as-rigid-as-possible: the closest rotation per tet (sec. 4.1)",
        from_mesh<VolumeArapEnergy>());
    add("asap", tet, element, local_global, "as-similar-as-possible: the closest similarity per tet (sec. 4.1)",
        from_mesh<VolumeAsapEnergy>());
  });
  return true;
}

}  // namespace sqe
