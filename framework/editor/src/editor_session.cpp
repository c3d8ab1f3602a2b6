#include "sqe/editor/editor_session.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <set>
#include <utility>

#include "sqe/apps/beta_search.h"
#include "sqe/apps/deformation_metrics.h"
#include "sqe/apps/problems.h"
#include "sqe/apps/volume_metrics.h"
#include "sqe/errors.h"
#include "sqe/linear_solver.h"

namespace sqe::editor {

FrameField parse_frame_field(const std::string& name) {
  if (name == "energy") return FrameField::energy_density;
  if (name == "isometric") return FrameField::isometric;
  if (name == "conformal") return FrameField::conformal;
  throw InvalidArgument("unknown field '" + name + "'; known fields: energy, isometric, conformal");
}

/// What a kind's solve gives the frame: the summary and the kind's own metrics.
struct SolvedState {
  SolveSummary summary;
  std::vector<Index> flipped;
  std::optional<PlanarDistortion> distortion;  // planar: computed by the solve
  std::optional<VolumeQuality> quality;        // tets: computed by the solve
};

/// The session's problem object of the mesh's kind and its solve.
struct KindSolver {
  virtual ~KindSolver() = default;
  virtual Problem& problem() = 0;
  virtual SolvedState solve(const ProgressCallback& progress) = 0;
};

namespace {

/// The pipelines' options as `sqe deform` sets them for `settings` (paper normalisation, default
/// start, the settings' stopping rule, the independent local step).
template <typename Options>
Options deform_options(const EditorSettings& settings, const std::string& energy, MeshKind kind) {
  Options options;
  const EnergyChoice choice = parse_energy_choice(energy);
  options.energy = choice.name;
  options.energy_parameters = resolve_energy_parameters(find_energy(choice.name, kind), choice.given);
  options.norm.beta = settings.beta;
  options.solver = parse_registered_solver_config(settings.solver);
  options.iteration.iterations = -1;
  options.iteration.tolerance = settings.tolerance;
  options.iteration.max_iterations = settings.max_iterations;
  return options;
}

struct PlanarSolver : KindSolver {
  PlanarProblem object;
  PlanarSolver(const Mesh& rest, const HandleSet& handles, const PlanarDeformOptions& options)
      : object(rest, handles, options) {}
  Problem& problem() override { return object; }
  SolvedState solve(const ProgressCallback& progress) override {
    PlanarDeformResult r = object.solve(progress);
    SolvedState s;
    s.flipped = std::move(r.flipped);
    s.distortion = std::move(r.distortion);
    s.summary = std::move(r);
    return s;
  }
};

struct SurfaceSolver : KindSolver {
  SurfaceProblem object;
  SurfaceSolver(const Mesh& rest, const HandleSet& handles, const SurfaceDeformOptions& options)
      : object(rest, handles, no_soft(), options) {}
  static HandleSet no_soft() {
    HandleSet none;
    none.positions.resize(0, 3);
    return none;
  }
  Problem& problem() override { return object; }
  SolvedState solve(const ProgressCallback& progress) override {
    SolvedState s;
    s.summary = object.solve(progress);
    if (s.summary.result.positions.rows() > 0)
      s.flipped = surface_flipped_triangles(object.mesh(), s.summary.result.positions);
    return s;
  }
};

struct VolumeSolver : KindSolver {
  VolumeProblem object;
  VolumeSolver(const Mesh& rest, const HandleSet& handles, const VolumeDeformOptions& options)
      : object(rest, handles, SurfaceSolver::no_soft(), options) {}
  Problem& problem() override { return object; }
  SolvedState solve(const ProgressCallback& progress) override {
    VolumeDeformResult r = object.solve(progress);
    SolvedState s;
    s.flipped = r.quality.inverted;
    s.quality = std::move(r.quality);
    s.summary = std::move(r);
    return s;
  }
};

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

EditorSession::EditorSession(Mesh rest, EditorSettings settings) : rest_(std::move(rest)), kind_(mesh_kind_of(rest_)) {
  set_settings(settings);
}

EditorSession::~EditorSession() = default;

void EditorSession::push_undo() {
  undo_.push_back(groups_);
  redo_.clear();
}

void EditorSession::changed() { settled_ = false; }

size_t EditorSession::add_group(HandleGroup group) {
  if (static_cast<Index>(group.base.rows()) != static_cast<Index>(group.vertices.size()) ||
      group.base.cols() != rest_.dimension())
    throw InvalidArgument("a handle group needs one base position of the mesh's dimension per vertex");
  commit_motion();
  push_undo();
  changed();
  return editor::add_group(groups_, std::move(group));
}

void EditorSession::remove_group(size_t index) {
  if (index >= groups_.size()) throw InvalidArgument("no handle group " + std::to_string(index));
  commit_motion();
  push_undo();
  changed();
  groups_.erase(groups_.begin() + static_cast<std::ptrdiff_t>(index));
}

void EditorSession::set_moved(size_t index, bool moved) {
  if (index >= groups_.size()) throw InvalidArgument("no handle group " + std::to_string(index));
  if (groups_[index].moved == moved) return;
  commit_motion();
  push_undo();
  changed();
  groups_[index].moved = moved;
}

void EditorSession::set_motion(size_t index, const RigidMotion& motion) {
  if (index >= groups_.size()) throw InvalidArgument("no handle group " + std::to_string(index));
  check_motion(motion, rest_.dimension());
  if (!motion_pending_) {
    before_motion_ = groups_;
    motion_pending_ = true;
  }
  changed();
  groups_[index].motion = motion;
}

void EditorSession::commit_motion() {
  if (!motion_pending_) return;
  motion_pending_ = false;
  undo_.push_back(std::move(before_motion_));
  redo_.clear();
}

bool EditorSession::undo() {
  commit_motion();
  if (undo_.empty()) return false;
  redo_.push_back(std::move(groups_));
  groups_ = std::move(undo_.back());
  undo_.pop_back();
  changed();
  return true;
}

bool EditorSession::redo() {
  commit_motion();
  if (redo_.empty()) return false;
  undo_.push_back(std::move(groups_));
  groups_ = std::move(redo_.back());
  redo_.pop_back();
  changed();
  return true;
}

void EditorSession::set_settings(const EditorSettings& settings) {
  if (!(settings.beta >= 0 && settings.beta < 1))
    throw InvalidArgument("beta must be in [0, 1), got " + std::to_string(settings.beta));
  if (settings.steps_per_frame < 1 || settings.steps_per_frame > 1000)
    throw InvalidArgument("steps per frame must be in [1, 1000], got " + std::to_string(settings.steps_per_frame));
  if (!(std::isfinite(settings.tolerance) && settings.tolerance > 0) || settings.max_iterations < 1)
    throw InvalidArgument("the stopping rule needs a tolerance > 0 and at least one iteration");
  const std::string energy = settings.energy.empty() ? default_energy(kind_) : settings.energy;
  const EnergyChoice choice = parse_energy_choice(energy);
  const EnergyDescription description = find_energy(choice.name, kind_);  // throws naming the known ones
  resolve_energy_parameters(description, choice.given);
  parse_registered_solver_config(settings.solver);  // throws naming the known backends
  const bool rebuild = !solver_ || energy != energy_ || settings.solver != settings_.solver;
  const bool new_beta = settings.beta != settings_.beta;
  settings_ = settings;
  energy_ = energy;
  iterates_ = description.solve == EnergySolve::local_global;
  if (rebuild) {
    if (solver_) factorizations_before_ += solver_->problem().factorization_count();
    solver_.reset();
  } else if (new_beta) {
    solver_->problem().set_beta(settings.beta);
    edited_since_build_ = true;  // refactorised: a fresh problem need not have the same bits
  }
  changed();
}

std::unique_ptr<KindSolver> EditorSession::build(const HandleSet& handles) const {
  switch (kind_) {
    case MeshKind::planar:
      return std::make_unique<PlanarSolver>(rest_, handles, deform_options<PlanarDeformOptions>(settings_, energy_, kind_));
    case MeshKind::surface:
      return std::make_unique<SurfaceSolver>(rest_, handles, deform_options<SurfaceDeformOptions>(settings_, energy_, kind_));
    case MeshKind::tet:
      return std::make_unique<VolumeSolver>(rest_, handles, deform_options<VolumeDeformOptions>(settings_, energy_, kind_));
  }
  throw InvalidArgument("unknown mesh kind");
}

void EditorSession::sync_handles(const HandleSet& handles) {
  Problem& problem = solver_->problem();
  const std::set<Index> wanted(handles.vertices.begin(), handles.vertices.end());
  std::set<Index> held(problem.hard().vertices.begin(), problem.hard().vertices.end());
  std::vector<Index> gone;
  for (Index v : held)
    if (!wanted.count(v)) gone.push_back(v);
  HandleSet more;
  more.positions.resize(0, rest_.dimension());
  std::vector<Index> rows;
  for (size_t i = 0; i < handles.vertices.size(); ++i)
    if (!held.count(handles.vertices[i])) rows.push_back(static_cast<Index>(i));
  more.positions.resize(static_cast<Index>(rows.size()), rest_.dimension());
  for (size_t i = 0; i < rows.size(); ++i) {
    more.vertices.push_back(handles.vertices[rows[i]]);
    more.positions.row(static_cast<Index>(i)) = handles.positions.row(rows[i]);
  }
  // Added first: a removal that would leave the kernel free may be fine once the new ones are in.
  if (!more.vertices.empty()) {
    problem.add_hard_handles(more);
    edited_since_build_ = true;
  }
  if (!gone.empty()) {
    problem.remove_hard_handles(gone);
    edited_since_build_ = true;
  }
  // The targets in the problem's own order.
  std::vector<Index> row_of(static_cast<size_t>(rest_.vertex_count()), -1);
  for (size_t i = 0; i < handles.vertices.size(); ++i) row_of[handles.vertices[i]] = static_cast<Index>(i);
  const std::vector<Index>& order = problem.hard().vertices;
  Eigen::MatrixXd targets(static_cast<Index>(order.size()), rest_.dimension());
  for (size_t i = 0; i < order.size(); ++i) targets.row(static_cast<Index>(i)) = handles.positions.row(row_of[order[i]]);
  problem.set_hard_targets(targets);
}

EditorFrame EditorSession::update(FrameField field) {
  const auto start = std::chrono::steady_clock::now();
  const HandleSet handles = this->handles();
  if (handles.vertices.empty()) throw InvalidArgument("no handles yet: pick a region to fix or move");
  try {
    if (!solver_) {
      solver_ = build(handles);
      edited_since_build_ = false;
    } else {
      sync_handles(handles);
    }
  } catch (const InvalidArgument&) {
    // The problem is as it was (its edits change nothing when they throw): so are the groups.
    groups_ = solved_groups_;
    motion_pending_ = false;
    throw;
  }
  solved_groups_ = groups_;
  Problem& problem = solver_->problem();
  if (iterates_) {
    LocalGlobalOptions steps = problem.options().iteration;
    steps.iterations = settings_.steps_per_frame;
    steps.on_iteration = nullptr;
    problem.set_iteration(steps);
    problem.set_start(positions_.rows() == rest_.vertex_count() ? positions_ : Eigen::MatrixXd());
  }
  const SolvedState state = solver_->solve({});
  positions_ = state.summary.result.positions;
  settled_ = !iterates_ && !edited_since_build_;
  return frame_of(state, field, seconds_since(start), settled_);
}

EditorFrame EditorSession::settle(const std::function<bool()>& keep_going, FrameField field) {
  const auto start = std::chrono::steady_clock::now();
  const HandleSet handles = this->handles();
  if (handles.vertices.empty()) throw InvalidArgument("no handles yet: pick a region to fix or move");
  std::unique_ptr<KindSolver> fresh = build(handles);
  const ProgressCallback progress = [&](const ProblemProgress&) { return keep_going(); };
  const SolvedState state = fresh->solve(progress);
  if (state.summary.stopped || state.summary.result.positions.rows() == 0) {
    EditorFrame stopped;
    stopped.stopped = true;
    stopped.seconds = seconds_since(start);
    return stopped;
  }
  if (solver_) factorizations_before_ += solver_->problem().factorization_count();
  solver_ = std::move(fresh);
  edited_since_build_ = false;
  solved_groups_ = groups_;
  positions_ = state.summary.result.positions;
  settled_ = true;
  return frame_of(state, field, seconds_since(start), true);
}

double EditorSession::search_beta() {
  const HandleSet handles = this->handles();
  if (handles.vertices.empty()) throw InvalidArgument("no handles yet: pick a region to fix or move");
  double beta = 0;
  if (kind_ == MeshKind::planar) {
    beta = deform_planar_auto_beta(rest_, handles, deform_options<PlanarDeformOptions>(settings_, energy_, kind_)).search.beta;
  } else if (kind_ == MeshKind::surface) {
    beta = deform_surface_auto_beta(rest_, handles, SurfaceSolver::no_soft(),
                                    deform_options<SurfaceDeformOptions>(settings_, energy_, kind_))
               .search.beta;
  } else {
    throw InvalidArgument("beta auto is for planar and surface meshes, not tets");
  }
  EditorSettings settings = settings_;
  settings.beta = beta;
  set_settings(settings);
  return beta;
}

EditorFrame EditorSession::frame_of(const SolvedState& state, FrameField field, double seconds, bool settled) {
  EditorFrame frame;
  const MinimizerResult& r = state.summary.result;
  frame.positions = r.positions;
  frame.flipped = state.flipped;
  frame.integral_energy = r.integral_energy;
  frame.variation_energy = r.variation_energy;
  frame.iterations = state.summary.iterations;
  frame.settled = settled;
  frame.stopped = state.summary.stopped;
  frame.seconds = seconds;
  frame.factorizations = factorizations_before_ + (solver_ ? solver_->problem().factorization_count() : 0);
  if (field == FrameField::energy_density) {
    frame.field = r.element_energy.cwiseQuotient(element_measures(rest_));
  } else {
    Eigen::VectorXd isometric, conformal;
    if (state.quality) {
      isometric = state.quality->isometric_per_element;
      conformal = state.quality->conformal_per_element;
    } else {
      const PlanarDistortion d = state.distortion ? *state.distortion
                                 : kind_ == MeshKind::planar ? planar_distortion(rest_, r.positions)
                                                             : surface_distortion(rest_, r.positions);
      isometric = d.isometric_per_element;
      conformal = d.conformal_per_element;
    }
    frame.field = field == FrameField::isometric ? isometric : conformal;
  }
  return frame;
}

}  // namespace sqe::editor
