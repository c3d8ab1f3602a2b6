#pragma once
// The local step of a local/global iteration that knows the norm (docs/local-global.md). ARAP's
// energy is a minimum over targets, J(u, c) = ||E u - c||^2_N with c_t in a set C_t per site (the
// rotations). The paper's local step fits every c_t to its own F_t = E_t u, which minimises J
// over c only when N weights each site alone (beta = 0). Here, for fixed u, every site's target
// becomes the exact minimiser of J over c_t with its neighbours' targets held: with
// N = diag(w) - C (Norm::site_graph) that is the closest point of C_t to
//     X_t = F_t - (1 / w_t) sum_s C_ts (F_s - c_s),
// so J never increases. Sites of one colour (no two of them neighbours) update together.
#include <Eigen/Core>
#include <vector>

#include "sqe/energy.h"
#include "sqe/norm.h"

namespace sqe {

/// A colouring of a site graph: no two sites of one colour are neighbours.
struct SiteColouring {
  /// Colour k's sites, in increasing order: site[outer[k] .. outer[k+1]).
  std::vector<int> outer{0};
  std::vector<Index> site;
  int colours() const { return static_cast<int>(outer.size()) - 1; }
};

/// Greedy colouring in site order (each site takes the smallest colour none of its lower
/// neighbours has): at most max degree + 1 colours, the same for any thread count.
SiteColouring colour_sites(const ElementCouplings& couplings, Index sites);

class CoupledLocalStep {
 public:
  /// Keeps references to `energy` and `norm` (they must outlive this object). Throws
  /// InvalidArgument when the energy's targets are not projections
  /// (Energy::has_target_projection) or the norm is no site graph (Norm::site_graph).
  CoupledLocalStep(const Energy& energy, const Norm& norm);
  CoupledLocalStep(const Energy&& energy, const Norm& norm) = delete;
  CoupledLocalStep(const Energy& energy, const Norm&& norm) = delete;

  /// Whether the norm couples any two sites (beta > 0): otherwise a sweep is the paper's local
  /// step, every target fitted to its own value.
  bool couples_sites() const { return colouring_.colours() > 1; }

  /// `sweeps` (>= 1) passes over the colours, each site's target replaced by the closest point
  /// of C_t to X_t. `values`: F = E u, n sites x columns; `targets`: c, the same shape, updated
  /// in place (the start of the descent: J(u, c) never increases); `state`: the positions u
  /// (|V| x d) for Energy::project_target. Throws InvalidArgument for wrong shapes.
  void sweep(const Eigen::MatrixXd& values, const Eigen::MatrixXd& state, Eigen::MatrixXd& targets, int sweeps) const;

  const SiteColouring& colouring() const { return colouring_; }

 private:
  const Energy& energy_;
  const Norm& norm_;
  SiteGraph graph_;
  SiteColouring colouring_;
};

}  // namespace sqe
