#pragma once
// Energies by name: a process-wide registry, like the solver registry (linear_solver.h), that
// the pipelines, `sqe deform --energy`, `sqe compare --methods`, `--beta auto`, `sqe render`,
// `sqe energies` and Python look names up in. The built-in energies register themselves the
// same way a user's does (sqe/energies/builtin_energies.h).
//
//   sqe::EnergyDescription d;
//   d.name = "uniform-scale";
//   d.mesh_kind = sqe::MeshKind::planar;
//   d.summary = "fit every triangle's deformation gradient to s I";
//   d.options = {{"scale", "the factor s", 1.0, 0.1, 10.0}};
//   d.make = [](const sqe::Mesh& mesh, const sqe::EnergyParameters& p) { return make_it(mesh, p.at("scale")); };
//   sqe::register_energy(d);
//
// One name may be registered once per mesh kind with a different energy behind it ("arap" is
// per-triangle ARAP on planar meshes and on surfaces, per-tet ARAP on tet meshes).
#include <Eigen/Core>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "sqe/energy.h"
#include "sqe/energy_minimizer.h"
#include "sqe/smoothing_norm.h"

namespace sqe {

/// The kinds of mesh the pipelines deform: triangles in the plane (2 coordinates), triangle
/// surfaces in 3D, tetrahedra.
enum class MeshKind { planar, surface, tet };

/// Where the energy's residual lives: per element with W_n of sec. 4.1 (SmoothingNorm), or per
/// vertex with the piecewise-linear W_n of sec. 4.2 (PiecewiseLinearSmoothingNorm).
enum class Discretisation { per_element, per_vertex };

/// How the pipelines minimise it: one linear solve (the targets do not depend on the state), or
/// local/global iteration (sec. 5.2: the targets are refitted to the state every step).
enum class EnergySolve { linear, local_global };

/// "planar", "surface", "tet"; "per-element", "per-vertex"; "linear", "local-global".
std::string to_string(MeshKind kind);
std::string to_string(Discretisation discretisation);
std::string to_string(EnergySolve solve);

/// The mesh kind of a validated mesh: tet (4 vertices per element), planar (2 coordinates),
/// surface otherwise.
MeshKind mesh_kind_of(const Mesh& mesh);

/// A numeric option an energy declares: given as key=value after the energy's name
/// ("uniform-scale:scale=1.2"), checked against [min, max] (and to be whole with `integer`).
struct EnergyOption {
  std::string key;
  std::string help;
  double default_value = 0;
  double min = 0;
  double max = 0;
  bool integer = false;
  /// "scale: the factor s, a number in [0.1, 10], default 1".
  std::string describe() const;
};

/// Option values by key: every declared key once resolved (resolve_energy_parameters).
using EnergyParameters = std::map<std::string, double>;

/// Makes the energy of a mesh of the description's kind with resolved parameters.
using EnergyFactory = std::function<std::unique_ptr<Energy>(const Mesh& mesh, const EnergyParameters& parameters)>;

/// What a reference minimiser (Ceres, sqe/references/energy_reference.h) found for the energy
/// written as its exact residual: the minimiser of ||r(u)||^2_{W_n} + soft penalty.
struct ReferenceSolution {
  bool converged = false;
  Eigen::MatrixXd positions;  // |V| x d
  double energy = 0;          // comparable with MinimizerResult::energy (+ soft penalty)
  int iterations = 0;
  double seconds = 0;
  std::string message;
};

/// The reference minimiser of an energy in its residual form, started from `start` (|V| x d):
/// `hard_positions` |hard| x d, `soft_positions` |soft| x d (0 x 0 without soft constraints).
using EnergyReference = std::function<ReferenceSolution(
    const Mesh& mesh, const EnergyParameters& parameters, const SmoothingNorm& norm, const VertexConstraints& constraints,
    const Eigen::MatrixXd& hard_positions, const Eigen::MatrixXd& soft_positions, const Eigen::MatrixXd& start)>;

/// One registered energy on one kind of mesh.
struct EnergyDescription {
  /// Usable in a config: no ':', ',', '=' or spaces.
  std::string name;
  MeshKind mesh_kind = MeshKind::planar;
  /// One line for `sqe energies` and --help.
  std::string summary;
  Discretisation discretisation = Discretisation::per_element;
  EnergySolve solve = EnergySolve::linear;
  std::vector<EnergyOption> options;
  EnergyFactory make;
  /// Empty when the energy has no residual form a reference can minimise.
  EnergyReference reference;
};

/// Adds (or replaces) the energy (name, mesh_kind). Thread-safe. Throws InvalidArgument for a
/// name not usable in a config, no factory, an option key that is empty, repeated, "beta",
/// "iterations" or has one of ':', ',', '=', or an option whose default is outside its range.
void register_energy(EnergyDescription description);

/// Removes (name, kind); returns whether it was there. Thread-safe.
bool unregister_energy(const std::string& name, MeshKind kind);

/// Every registered energy, in registration order.
std::vector<EnergyDescription> registered_energies();

/// The names registered for `kind`, in registration order.
std::vector<std::string> energy_names(MeshKind kind);

/// Every registered name once, in registration order.
std::vector<std::string> energy_names();

/// The energy `name` on meshes of `kind`. Throws InvalidArgument "unknown energy 'x'; known
/// energies: ..." for a name not registered at all, and "energy 'x' is for planar meshes, not
/// surface meshes; surface meshes take: arap, ..." for a name registered for other kinds only.
EnergyDescription find_energy(const std::string& name, MeshKind kind);

/// Whether `name` is registered for any kind.
bool is_energy_name(const std::string& name);

/// The energy pipelines use when none is given: asap (planar), arap (surfaces and tets).
std::string default_energy(MeshKind kind);

/// An energy as given, "NAME[:key=value,...]": its name and the option values given.
struct EnergyChoice {
  std::string name;
  EnergyParameters given;
};

/// Splits "NAME[:key=value,...]". Throws InvalidArgument for an empty name, a malformed item, a
/// value that is not a finite number or a key given twice. Keys are checked by
/// resolve_energy_parameters, against the energy found for the mesh's kind.
EnergyChoice parse_energy_choice(const std::string& text);

/// `given` checked against `description`'s options, the defaults filled in. Throws
/// InvalidArgument naming the energy and the key for an unknown key (listing the declared ones)
/// or a value out of range or not whole.
EnergyParameters resolve_energy_parameters(const EnergyDescription& description, const EnergyParameters& given);

/// The energy of `description` on `mesh` with `given` resolved: description.make(mesh, resolved).
std::unique_ptr<Energy> make_energy(const EnergyDescription& description, const Mesh& mesh,
                                    const EnergyParameters& given = {});

}  // namespace sqe
