#include "sqe/apps/planar_edit_session.h"

#include <string>

#include "sqe/assembly.h"
#include "sqe/errors.h"

namespace sqe {
namespace {

std::string vertex_list(const std::vector<Index>& vertices) {
  std::string s;
  for (size_t i = 0; i < vertices.size() && i < 5; ++i) s += (i ? ", " : "") + std::to_string(vertices[i]);
  if (vertices.size() > 5) s += ", ... (" + std::to_string(vertices.size()) + " in all)";
  return s;
}

}  // namespace

PlanarEditSession::PlanarEditSession(const Mesh& planar_mesh, const HandleSet& handles,
                                     const PlanarDeformOptions& options, const EditOptions& edit)
    : mesh_(planar_mesh), handles_(handles) {
  if (!mesh_.is_planar()) throw MeshError("planar edit session: needs a planar triangle mesh with 2 coordinates");
  if (!has_positions_of(handles, 2)) throw InvalidArgument("planar edit session: handles need one 2D position per vertex");
  if (options.regularizer != Regularizer::energy_smoothness)
    throw InvalidArgument("planar edit session: only the energy-smoothness regulariser (W_n), not '" +
                          to_string(options.regularizer) + "'");
  check_planar_names(options);
  energy_ = make_linear_planar_energy(options.energy, mesh_, options.energy_parameters);  // throws for arap, laplacian
  coupled_ = energy_->form() == EnergyForm::coupled;
  check_constraints_fix_kernel(mesh_, handles.vertices, energy_->constrained_vertices_needed());
  norm_ = std::make_unique<SmoothingNorm>(mesh_, options.norm);
  E_ = assemble_operator(*energy_);
  targets_ = assemble_target(*energy_);
  problem_ = std::make_unique<EditableQuadraticProblem>(E_, *norm_, Constraints{unknowns_of(handles.vertices), {}, {}},
                                                        options.solver, edit);
  if (!problem_->factorization_status().success)
    throw SolverError("planar edit session: factorisation: " + problem_->factorization_status().message);
}

PlanarEditSession::~PlanarEditSession() = default;

std::vector<Index> PlanarEditSession::unknowns_of(const std::vector<Index>& vertices) const {
  if (!coupled_) return vertices;
  std::vector<Index> u;
  u.reserve(2 * vertices.size());
  for (Index v : vertices) u.insert(u.end(), {2 * v, 2 * v + 1});
  return u;
}

void PlanarEditSession::add_handles(const HandleSet& more) {
  if (!has_positions_of(more, 2)) throw InvalidArgument("add_handles: one 2D position per new handle vertex");
  std::vector<char> mark(mesh_.vertex_count(), 0);
  for (Index v : handles_.vertices) mark[v] = 1;
  for (Index v : more.vertices) {
    if (v < 0 || v >= mesh_.vertex_count())
      throw InvalidArgument("add_handles: vertex " + std::to_string(v) + " out of range [0, " +
                            std::to_string(mesh_.vertex_count()) + ")");
    if (mark[v] == 1) throw InvalidArgument("add_handles: vertex " + std::to_string(v) + " is a handle already");
    if (mark[v] == 2) throw InvalidArgument("add_handles: vertex " + std::to_string(v) + " is listed twice");
    mark[v] = 2;
  }
  problem_->add_hard(unknowns_of(more.vertices));
  const Index old = static_cast<Index>(handles_.vertices.size());
  handles_.vertices.insert(handles_.vertices.end(), more.vertices.begin(), more.vertices.end());
  handles_.positions.conservativeResize(old + more.positions.rows(), 2);
  handles_.positions.bottomRows(more.positions.rows()) = more.positions;
}

void PlanarEditSession::remove_handles(const std::vector<Index>& vertices) {
  std::vector<char> mark(mesh_.vertex_count(), 0);
  for (Index v : handles_.vertices) mark[v] = 1;
  for (Index v : vertices) {
    if (v < 0 || v >= mesh_.vertex_count() || mark[v] == 0)
      throw InvalidArgument("remove_handles: vertex " + std::to_string(v) + " is not a handle");
    if (mark[v] == 2) throw InvalidArgument("remove_handles: vertex " + std::to_string(v) + " is listed twice");
    mark[v] = 2;
  }
  try {
    problem_->remove_hard(unknowns_of(vertices));
  } catch (const InvalidArgument& e) {
    throw InvalidArgument("remove_handles: vertices " + vertex_list(vertices) + ": " + e.what());
  }
  HandleSet kept;
  kept.positions.resize(static_cast<Index>(handles_.vertices.size() - vertices.size()), 2);
  for (size_t h = 0; h < handles_.vertices.size(); ++h)
    if (mark[handles_.vertices[h]] == 1) {
      kept.positions.row(static_cast<Index>(kept.vertices.size())) = handles_.positions.row(static_cast<Index>(h));
      kept.vertices.push_back(handles_.vertices[h]);
    }
  handles_ = std::move(kept);
}

void PlanarEditSession::move_handles(const Eigen::MatrixXd& positions) {
  if (positions.rows() != static_cast<Index>(handles_.vertices.size()) || positions.cols() != 2)
    throw InvalidArgument("move_handles: positions are " + std::to_string(positions.rows()) + " x " +
                          std::to_string(positions.cols()) + ", expected " + std::to_string(handles_.vertices.size()) +
                          " x 2 (one row per handle, in the order of handles())");
  if (!positions.allFinite()) throw InvalidArgument("move_handles: positions contain NaN or Inf");
  handles_.positions = positions;
}

Eigen::MatrixXd PlanarEditSession::solve() const {
  const Index H = static_cast<Index>(handles_.vertices.size());
  Eigen::MatrixXd values;
  if (coupled_) {
    values.resize(2 * H, 1);
    for (Index h = 0; h < H; ++h)
      for (int c = 0; c < 2; ++c) values(2 * h + c, 0) = handles_.positions(h, c);
  } else {
    values = handles_.positions;
  }
  const SolveResult r = problem_->solve(targets_, values);
  if (!r.status.success) throw SolverError("planar edit session: solve: " + r.status.message);
  if (!coupled_) return r.solution;
  Eigen::MatrixXd positions(mesh_.vertex_count(), 2);
  for (Index v = 0; v < mesh_.vertex_count(); ++v)
    for (int c = 0; c < 2; ++c) positions(v, c) = r.solution(2 * v + c, 0);
  return positions;
}

}  // namespace sqe
