#include "sqe/apps/planar_edit_session.h"

#include <string>

#include "sqe/errors.h"

namespace sqe {
namespace {

/// The options of the session's problem; throws InvalidArgument for what a session refuses.
PlanarDeformOptions session_options(const Mesh& mesh, const HandleSet& handles, const PlanarDeformOptions& options) {
  if (!mesh.is_planar()) throw MeshError("planar edit session: needs a planar triangle mesh with 2 coordinates");
  if (!has_positions_of(handles, 2)) throw InvalidArgument("planar edit session: handles need one 2D position per vertex");
  if (options.regularizer != Regularizer::energy_smoothness)
    throw InvalidArgument("planar edit session: only the energy-smoothness regulariser (W_n), not '" +
                          to_string(options.regularizer) + "'");
  check_planar_names(options);
  const EnergyDescription description = find_energy(options.energy, MeshKind::planar);
  if (description.solve != EnergySolve::linear || description.discretisation != Discretisation::per_element)
    throw InvalidArgument("planar edit session: energy '" + options.energy + "' is not a linear per-element energy");
  return options;
}

std::string vertex_list(const std::vector<Index>& vertices) {
  std::string s;
  for (size_t i = 0; i < vertices.size() && i < 5; ++i) s += (i ? ", " : "") + std::to_string(vertices[i]);
  if (vertices.size() > 5) s += ", ... (" + std::to_string(vertices.size()) + " in all)";
  return s;
}

}  // namespace

PlanarEditSession::PlanarEditSession(const Mesh& planar_mesh, const HandleSet& handles,
                                     const PlanarDeformOptions& options, const EditOptions& edit) {
  PlanarDeformOptions checked = session_options(planar_mesh, handles, options);
  problem_ = std::make_unique<PlanarProblem>(planar_mesh, handles, checked, edit);
  if (!problem_->minimizer().factorization_status().success)
    throw SolverError("planar edit session: factorisation: " + problem_->minimizer().factorization_status().message);
}

PlanarEditSession::~PlanarEditSession() = default;

void PlanarEditSession::add_handles(const HandleSet& more) {
  if (!has_positions_of(more, 2)) throw InvalidArgument("add_handles: one 2D position per new handle vertex");
  const Index n = problem_->mesh().vertex_count();
  std::vector<char> mark(n, 0);
  for (Index v : handles().vertices) mark[v] = 1;
  for (Index v : more.vertices) {
    if (v < 0 || v >= n)
      throw InvalidArgument("add_handles: vertex " + std::to_string(v) + " out of range [0, " + std::to_string(n) + ")");
    if (mark[v] == 1) throw InvalidArgument("add_handles: vertex " + std::to_string(v) + " is a handle already");
    if (mark[v] == 2) throw InvalidArgument("add_handles: vertex " + std::to_string(v) + " is listed twice");
    mark[v] = 2;
  }
  problem_->add_hard_handles(more);
}

void PlanarEditSession::remove_handles(const std::vector<Index>& vertices) {
  const Index n = problem_->mesh().vertex_count();
  std::vector<char> mark(n, 0);
  for (Index v : handles().vertices) mark[v] = 1;
  for (Index v : vertices) {
    if (v < 0 || v >= n || mark[v] == 0)
      throw InvalidArgument("remove_handles: vertex " + std::to_string(v) + " is not a handle");
    if (mark[v] == 2) throw InvalidArgument("remove_handles: vertex " + std::to_string(v) + " is listed twice");
    mark[v] = 2;
  }
  try {
    problem_->remove_hard_handles(vertices);
  } catch (const InvalidArgument& e) {
    throw InvalidArgument("remove_handles: vertices " + vertex_list(vertices) + ": " + e.what());
  }
}

void PlanarEditSession::move_handles(const Eigen::MatrixXd& positions) {
  const size_t count = handles().vertices.size();
  if (positions.rows() != static_cast<Index>(count) || positions.cols() != 2)
    throw InvalidArgument("move_handles: positions are " + std::to_string(positions.rows()) + " x " +
                          std::to_string(positions.cols()) + ", expected " + std::to_string(count) +
                          " x 2 (one row per handle, in the order of handles())");
  if (!positions.allFinite()) throw InvalidArgument("move_handles: positions contain NaN or Inf");
  problem_->set_hard_targets(positions);
}

Eigen::MatrixXd PlanarEditSession::solve() {
  const PlanarDeformResult r = problem_->solve();
  if (!r.result.status.success) throw SolverError("planar edit session: solve: " + r.result.status.message);
  return r.result.positions;
}

}  // namespace sqe
