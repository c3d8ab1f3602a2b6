// builtin_energy: a registered (built-in or user) per-element energy as an ArrayEnergy for
// Minimizer: its local operators, and its local targets at a given state, copied into arrays.
#include <pybind11/stl.h>

#include "array_checks.h"
#include "array_energy.h"
#include "array_like.h"
#include "bindings.h"
#include "call_options.h"
#include "mesh_arrays.h"
#include "sqe/energy_registry.h"
#include "sqe/errors.h"

namespace sqe::python {
namespace {

std::shared_ptr<ArrayEnergy> builtin_energy(const std::string& name, const ArrayLike& V, const ArrayLike& F,
                                            const OptionalArrayLike& state) {
  const Mesh mesh = deformable_mesh_from_arrays(V, F);
  const MeshKind kind = mesh_kind_of(mesh);
  EnergyParameters parameters;
  const EnergyDescription description = chosen_energy(name, kind, parameters);
  if (description.discretisation != Discretisation::per_element)
    throw InvalidArgument("energy '" + description.name + "' is per vertex; an ArrayEnergy holds per-element energies");
  const std::unique_ptr<Energy> energy = make_energy(description, mesh, parameters);
  const int d = energy->coordinates();
  Eigen::MatrixXd at = mesh.vertices;
  if (!state.is_none())
    at = real_matrix(state, "state", "(N, " + std::to_string(d) + ")", mesh.vertex_count(), {d});
  else if (at.cols() != d)
    at.conservativeResize(Eigen::NoChange, d);  // a 2D energy on z = 0, or pins in the plane
  const Index T = mesh.element_count();
  std::vector<double> operators, targets;
  LocalMatrix op, target;
  for (Index t = 0; t < T; ++t) {
    energy->local_operator(t, op);
    energy->local_target(t, at, target);
    for (Eigen::Index a = 0; a < op.rows(); ++a)
      for (Eigen::Index j = 0; j < op.cols(); ++j) operators.push_back(op(a, j));
    for (Eigen::Index a = 0; a < target.rows(); ++a)
      for (Eigen::Index j = 0; j < target.cols(); ++j) targets.push_back(target(a, j));
  }
  return std::make_shared<ArrayEnergy>(std::move(mesh), energy->form(), energy->components(), d, std::move(operators),
                                       std::move(targets), energy->constrained_vertices_needed());
}

}  // namespace

void bind_builtin_energy(py::module_& m) {
  m.def("builtin_energy", &builtin_energy, py::arg("name"), py::arg("V"), py::arg("F"), py::arg("state") = py::none(),
        "A registered per-element energy of the mesh's kind (NAME[:key=value,...], sqe.energies()) as an\n"
        "ArrayEnergy for Minimizer: its local operators E_t, and its targets c_t at `state` (N, d) (None: the\n"
        "rest pose). A linear energy (asap, larap, poisson, lscm, ...) is then itself; a local/global one\n"
        "(arap) has the targets of that state: pass new ones to Minimizer.solve(targets=...).");
}

}  // namespace sqe::python
