#pragma once
// The Energy interface: a const, thread-safe description of a quadratic energy on a mesh by its
// local operator and target per simplex (sec. 4.1 of the paper, E(u) = ||E u - c||^2_{A_n}).
#include <Eigen/Core>
#include <array>
#include <memory>

#include "sqe/cancelling_couplings.h"
#include "sqe/mesh.h"

namespace sqe {

/// How the unknowns enter the local operator.
enum class EnergyForm {
  /// One unknown vector u of d|V| entries, u(d*i + c) = coordinate c of vertex i; the local
  /// operator is n x (k d) with columns (u_i, u_j, u_k, ...) in element order (eq. 13).
  coupled,
  /// d independent coordinate columns U (|V| x d) sharing one n x k operator; the target is
  /// n x d (eq. 15-16).
  per_coordinate,
};

/// Where the energy components live (the paper's two settings); the norm must match.
enum class Discretization {
  /// Constant per element (sec. 4.1): sites are the elements, integrated with A_n, regularised
  /// across interior facets by SmoothingNorm.
  piecewise_constant,
  /// Nodal values at the vertices, linear on each element (sec. 4.2): sites are the vertices,
  /// integrated with the FEM mass matrix M_n, regularised by PiecewiseLinearSmoothingNorm.
  piecewise_linear,
};

/// Largest local operator: n <= 16 rows, k d <= 16 columns (tets with d = 3 need 12).
inline constexpr int kMaxLocalRows = 16;
inline constexpr int kMaxLocalColumns = 16;
using LocalMatrix =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxLocalRows, kMaxLocalColumns>;

/// The vertices a local operator acts on, in the order of its columns (at most kMaxLocalColumns).
struct Stencil {
  std::array<Index, kMaxLocalColumns> vertices{};
  int size = 0;
  void push_back(Index v) { vertices[static_cast<size_t>(size++)] = v; }
};

/// Work on a state that the targets of many sites share (one rotation per vertex, say), done once
/// per local step by Energy::target_cache and read by Energy::cached_local_target.
struct TargetCache {
  virtual ~TargetCache() = default;
};

/// A quadratic energy on the sites of a mesh: its elements (piecewise constant, the common case)
/// or its vertices (piecewise linear). Implementations must be safe to call from several threads
/// at once: assembly calls local_operator and local_target in parallel.
class Energy {
 public:
  virtual ~Energy() = default;

  /// The rest mesh; its elements are the simplices of the energy.
  virtual const Mesh& mesh() const = 0;
  /// n: energy components per simplex.
  virtual int components() const = 0;
  /// d: coordinates of the unknown per vertex.
  virtual int coordinates() const = 0;
  virtual EnergyForm form() const = 0;
  /// Piecewise constant (the default) or piecewise linear.
  virtual Discretization discretization() const { return Discretization::piecewise_constant; }
  /// Residual sites: |T| (piecewise constant) or |V| (piecewise linear).
  Index site_count() const;

  /// Vertices whose unknowns the local operator of `site` acts on, in column order. Piecewise
  /// constant energies: the element's vertices (not called: assembly reads the mesh). Piecewise
  /// linear ones: the vertex alone by default; override for wider stencils (e.g. a 1-ring).
  virtual void stencil(Index site, Stencil& vertices) const;

  /// E_t of site t: n x (k d) (coupled) or n x k (per-coordinate), k the element's vertices (or
  /// the stencil's, piecewise linear). Depends on the rest mesh only, so E^T W_n E is factorised once.
  virtual void local_operator(Index t, LocalMatrix& op) const = 0;

  /// c_t of site t: n x 1 (coupled) or n x d (per-coordinate). `state` is the current
  /// solution (|V| x d, may be empty): targets of iterative methods (ARAP) depend on it.
  virtual void local_target(Index t, const Eigen::MatrixXd& state, LocalMatrix& target) const = 0;

  /// Work for a non-empty `state` (|V| x d) that the targets of many sites share, done once per
  /// local step (assemble_target) before cached_local_target is called for every site in
  /// parallel; it may itself run in parallel. nullptr (the default): nothing shared, and
  /// assemble_target calls local_target. An energy that overrides it must give the targets
  /// local_target gives (the tests compare them).
  virtual std::unique_ptr<const TargetCache> target_cache(const Eigen::MatrixXd& state) const;
  /// c_t of site t for `state` with `cache` = target_cache(state) (not null). The default
  /// ignores the cache and calls local_target.
  virtual void cached_local_target(Index t, const Eigen::MatrixXd& state, const TargetCache& cache,
                                   LocalMatrix& target) const;

  /// Whether the target of every site is the closest point to the site's operator value
  /// F_t = E_t u in a set C_t of its own, c_t = argmin_{c in C_t} |F_t - c|^2 (ARAP: the
  /// rotations; ASAP in 3D: the similarities), and project_target computes it for any value.
  /// The coupled local step (sqe/coupled_local_step.h) needs it. The default: false.
  virtual bool has_target_projection() const { return false; }
  /// The closest point of C_t to `value` (the layout of local_target's target: n x 1 coupled,
  /// n x d per-coordinate) in the Frobenius norm: local_target(t, state) is
  /// project_target(t, F_t(state), state) up to round-off. `state` (|V| x d): the current
  /// positions, for the choice among equally close points that the deformed element makes
  /// (surface ARAP: the orientation of the deformed triangle's normal). The default throws
  /// InvalidArgument (no projection).
  virtual void project_target(Index t, const LocalMatrix& value, const Eigen::MatrixXd& state,
                              LocalMatrix& target) const;

  /// Vertices each connected component needs constrained for a unique minimiser (the dimension
  /// of the energy's kernel in vertices: 1 for translations, 2 for similarities in 2D, ...).
  virtual int constrained_vertices_needed() const { return 1; }

  /// The entries of E^T A_n E that cancel between elements analytically (LSCM, planar ASAP: the
  /// u-v couplings across interior edges), which a solve at beta = 0 leaves out of the
  /// factorised matrix (EnergyMinimizer), and at every beta when they cancel in the facet jumps
  /// too (CancellingCouplings::cancel_in_facet_jumps: ASAP). May depend on the rest mesh
  /// (connectivity, and the orientation of its elements for ASAP); a caller that changes it
  /// asks again (EnergyMinimizer::refactorize(energy) does). nullptr (the default): none known.
  virtual std::shared_ptr<const CancellingCouplings> cancelling_couplings() const { return nullptr; }
};

/// Number of unknowns per right-hand side: d|V| (coupled) or |V| (per-coordinate).
Index unknown_count(const Energy& energy);
/// Number of right-hand-side columns of the target: 1 (coupled) or d (per-coordinate).
Index target_columns(const Energy& energy);

}  // namespace sqe
