#pragma once
// What `sqe edit` edits, without the browser: a rest mesh (planar, surface or tets), handle groups
// with undo and redo, an energy, beta and solver, and the kept problem object (sqe/problem.h)
// that turns each drag into a solve: new targets back-substitute with the kept factorisation,
// handles added or removed update it (Schur complement), a new beta keeps the symbolic analysis,
// local/global energies run a few warm-started steps per frame. settle() then solves the state as
// `sqe deform` does (a fresh problem, the energy's own start and stopping rule), so that what the
// page shows at rest is what the saved run file reproduces.
#include <atomic>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "sqe/editor/handle_groups.h"
#include "sqe/energy_registry.h"
#include "sqe/mesh.h"

namespace sqe::editor {

struct SolvedState;  // a solve and its metrics (editor_session.cpp)
struct KindSolver;   // the problem object of the mesh's kind (editor_session.cpp)

struct EditorSettings {
  std::string energy;            ///< registered for the mesh's kind; empty: the kind's default
  double beta = 0;               ///< in [0, 1)
  std::string solver = "auto";   ///< a solver configuration (`cholmod:ordering=amd`, ...)
  int steps_per_frame = 1;       ///< local/global energies: warm-started steps per drag update, >= 1
  double tolerance = 1e-8;       ///< settle(): `sqe deform`'s stopping rule
  int max_iterations = 1000;
};

/// The per-element quantity the page colours by.
enum class FrameField { energy_density, isometric, conformal };
FrameField parse_frame_field(const std::string& name);  ///< throws InvalidArgument naming the known ones

/// One solved state as the page draws it.
struct EditorFrame {
  Eigen::MatrixXd positions;      ///< |V| x d
  Eigen::VectorXd field;          ///< |T| per element (tets: per tet)
  std::vector<Index> flipped;     ///< flipped triangles / inverted tets
  double integral_energy = 0;     ///< E_P
  double variation_energy = 0;    ///< E_R
  int iterations = 0;             ///< local/global steps of this solve
  bool settled = false;           ///< solved as `sqe deform` solves it (settle())
  bool stopped = false;           ///< a newer request ended it early (settle: nothing adopted)
  double seconds = 0;             ///< the solve's wall time
  int factorizations = 0;         ///< numeric factorisations the session's problems did so far
};

class EditorSession {
 public:
  /// `rest` validated (the caller's job: the program reads and checks the file).
  EditorSession(Mesh rest, EditorSettings settings);
  ~EditorSession();

  const Mesh& rest() const { return rest_; }
  MeshKind kind() const { return kind_; }
  const EditorSettings& settings() const { return settings_; }
  /// The energy actually used (settings().energy or the kind's default).
  const std::string& energy() const { return energy_; }
  /// The energy is minimised by local/global steps (its frames are previews until settled).
  bool iterates() const { return iterates_; }
  const std::vector<HandleGroup>& groups() const { return groups_; }
  /// The hard handles of the groups (handle_set).
  HandleSet handles() const { return handle_set(groups_, rest_.dimension()); }

  // Handle edits: each one an undo step. They take effect at the next update().
  size_t add_group(HandleGroup group);
  void remove_group(size_t index);
  void set_moved(size_t index, bool moved);
  /// The motion of a group while it is dragged: no undo step until commit_motion().
  void set_motion(size_t index, const RigidMotion& motion);
  /// The motions set since the last undo step become one.
  void commit_motion();
  bool undo();
  bool redo();
  bool can_undo() const { return !undo_.empty(); }
  bool can_redo() const { return !redo_.empty(); }

  /// New energy, beta, solver, steps per frame: beta alone keeps the factorisation's analysis,
  /// a new energy or solver builds the problem anew. Checked (InvalidArgument, nothing changed).
  void set_settings(const EditorSettings& settings);

  /// Solves for the current groups: the problem's handles brought in line (added / removed
  /// without refactorising), new targets, and for local/global energies steps_per_frame steps
  /// from the last positions. Throws InvalidArgument (the groups do not fix the energy's kernel,
  /// conflicting handles: the groups are rolled back to the last solved ones) or SolverError.
  EditorFrame update(FrameField field = FrameField::energy_density);
  /// Solves the current state as `sqe deform` would (a fresh problem of the handles in group
  /// order, the energy's own start, the settings' stopping rule), asking `keep_going` between
  /// steps; when it says false the frame is `stopped` and nothing changes. A completed settle
  /// becomes the session's problem (its factorisation serves the next drags).
  EditorFrame settle(const std::function<bool()>& keep_going, FrameField field = FrameField::energy_density);
  /// --beta auto in the editor: the smallest flip-free beta for the current handles (the beta
  /// search of `sqe deform --beta auto`, default bracket), which becomes the settings' beta.
  /// Planar and surface meshes (InvalidArgument for tets).
  double search_beta();
  /// True when the last frame was settled and nothing changed since.
  bool is_settled() const { return settled_; }
  /// The positions of the last frame (empty before the first).
  const Eigen::MatrixXd& positions() const { return positions_; }

 private:
  Mesh rest_;
  MeshKind kind_;
  EditorSettings settings_;
  std::string energy_;
  bool iterates_ = false;
  std::vector<HandleGroup> groups_;
  std::vector<HandleGroup> solved_groups_;  // what the problem holds
  std::vector<std::vector<HandleGroup>> undo_, redo_;
  bool motion_pending_ = false;
  std::vector<HandleGroup> before_motion_;
  std::unique_ptr<KindSolver> solver_;
  bool edited_since_build_ = false;  // the problem's handles changed by a Schur update
  bool settled_ = false;
  Eigen::MatrixXd positions_;
  int factorizations_before_ = 0;  // of the problems dropped

  void push_undo();
  void changed();
  EditorFrame frame_of(const SolvedState& state, FrameField field, double seconds, bool settled);
  std::unique_ptr<KindSolver> build(const HandleSet& handles) const;
  void sync_handles(const HandleSet& handles);
};

}  // namespace sqe::editor
