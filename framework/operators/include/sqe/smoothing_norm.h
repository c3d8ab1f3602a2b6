#pragma once
// The smoothing norm W_n of sec. 4.1 (eq. 9): W_n = (1 - beta) A_n + beta D_n^T B_n D_n.
#include <Eigen/Sparse>

#include "sqe/beta_normalization.h"
#include "sqe/norm.h"
#include "sqe/smoothed_normal_matrix.h"
#include "sqe/topology.h"

namespace sqe {

struct SmoothingNormOptions {
  /// beta in [0, 1); 0 gives the unregularised integration A_n.
  double beta = 0.0;
  /// Optional per-interior-facet multipliers of B (spatially varying regularisation), |Ei|
  /// entries >= 0 in the order of interior_facets(); empty means all ones.
  Eigen::VectorXd facet_weights;
  /// The paper's W_n mixes areas (length^2) and lengths, so the effect of a given beta depends
  /// on the mesh's units. When true, B is multiplied by the mean edge length, which gives the W_n
  /// of the mesh scaled to unit mean edge length (up to a constant factor that changes no
  /// minimiser): beta then means the same on a mesh and on any scaled copy of it.
  /// Alias of normalization = scale: true selects `scale` (it is an error to combine it with
  /// normalization = gradient).
  bool scale_invariant = false;
  /// The normalisation of B (default: the paper's).
  BetaNormalization normalization = BetaNormalization::paper;
  /// At beta = 0, still give E^T W_n E the pattern of every beta > 0 (the facet couplings as
  /// explicit zeros; the values are E^T A_n E's exactly), so that one symbolic analysis serves
  /// beta = 0 and every beta > 0 (a search over beta). Costs the fill of beta > 0 at beta = 0.
  bool facet_pattern_at_zero = false;
  /// This process's part of a mesh partitioned over several processes (null: the whole mesh):
  /// the norm is then W_r, its elements' A-terms and its facets' D-terms (see MeshPart), and its
  /// energies are summed over the processes (Norm::part).
  std::shared_ptr<const MeshPart> part;
};

/// The normalisation `options` select: `scale` when scale_invariant is set, else
/// options.normalization. Throws InvalidArgument when scale_invariant is combined with gradient.
BetaNormalization effective_normalization(bool scale_invariant, BetaNormalization normalization);

/// The gradient normalisation's B before the L^2 factor: |facet| / |c_l - c_r| for every interior
/// facet, c the rest-pose element centroids.                                               |Ei|
/// Throws MeshError when two adjacent elements have the same centroid (degenerate elements).
Eigen::VectorXd facet_gradient_weights(const Mesh& mesh, const InteriorFacets& facets);

/// L^2 of the gradient normalisation: (sum of element measures)^(2/d), d = 2 for triangles and
/// 3 for tets.
double squared_shape_length(const Mesh& mesh);

/// W_n of a triangle mesh (A: triangle areas, B: interior edge lengths) or tet mesh (A: tet
/// volumes, B: interior face areas), all in the rest pose. Built once per mesh and beta, reused by
/// every energy on that mesh (any n).
class SmoothingNorm final : public Norm {
 public:
  /// Throws InvalidArgument when beta is not in [0, 1), facet_weights has the wrong size or a
  /// negative / non-finite entry, or scale_invariant is combined with normalization = gradient;
  /// MeshError when the mesh is non-manifold (or, for gradient, two adjacent centroids coincide).
  SmoothingNorm(const Mesh& mesh, const SmoothingNormOptions& options = {});

  double beta() const { return beta_; }
  BetaNormalization normalization() const { return normalization_; }
  const InteriorFacets& facets() const { return facets_; }
  /// A: element areas or volumes.                     |T|
  const Eigen::VectorXd& element_weights() const { return areas_; }
  /// B: interior facet lengths or areas times weights, normalised as normalization() says. |Ei|
  const Eigen::VectorXd& facet_weights() const { return facet_weights_; }
  /// D (paper, sec. 4.1): +1 at l(e), -1 at r(e).    |Ei| x |T|
  const SparseMatrix& difference_operator() const { return difference_; }
  /// D_n = D ⊗ I_n: rows n*e + a, columns n*t + a.     n|Ei| x n|T|
  SparseMatrix difference_operator(int n) const;

  Discretization discretization() const override { return Discretization::piecewise_constant; }
  Index sites() const override { return static_cast<Index>(areas_.size()); }
  /// W_n r: c_t r_t - sum of b_e r_s over the facets e = (t, s), in parallel over elements.
  Eigen::MatrixXd apply(const Eigen::MatrixXd& r) const override;
  double squared_norm(const Eigen::MatrixXd& r) const override;
  /// At beta 0 in one parallel pass over E's rows without forming E U - C (the same bits as
  /// squared_norm of it); otherwise squared_norm(E U - C).
  double residual_squared_norm(const RowMatrix& E, const Eigen::MatrixXd& U, const Eigen::MatrixXd& C) const override;
  /// The element areas at beta 0, where residual_squared_norm above is the ordered sum of the
  /// weighted block norms (combined(x, 0) is x, bit for bit); null otherwise.
  const Eigen::VectorXd* site_weights() const override;
  const MeshPart* part() const override { return part_.get(); }
  /// (1-beta) E^T A_n E + beta (D_n E)^T B_n (D_n E), assembled from E per column without
  /// forming D_n E (SmoothedNormalMatrix); the same bits for any thread count.
  SparseMatrix normal_matrix(const RowMatrix& E) const override;
  /// normal_matrix(E), or only its values refilled in place when E has the cached pattern.
  void update_normal_matrix(const RowMatrix& E, SparseMatrix& normal,
                            std::unique_ptr<NormalMatrixCache>& cache) const override;
  /// True at beta = 0 (W_n = A_n) unless the facet couplings are kept as explicit zeros
  /// (facet_pattern_at_zero: the pattern of beta > 0 is wanted, so only entries that cancel in
  /// the facet jumps too are left out).
  bool integrates_by_measure() const override { return beta_ == 0.0 && couplings_.neighbour.empty(); }
  /// True at every beta: W_n = (1 - beta) A_n + beta D_n^T B_n D_n.
  bool integrates_by_measure_and_facet_jumps() const override { return true; }
  /// W_n.                                                n|T| x n|T|
  SparseMatrix matrix(int n) const override;
  /// w_t = (1-beta) A_t + sum of b_e around t, and b_e = beta B_e to each facet neighbour.
  SiteGraph site_graph() const override { return {&normal_diagonal_, &couplings_}; }

  /// E_P = ||r||^2_{A_n}.
  double integral_part(const Eigen::MatrixXd& r) const override;
  /// E_R = ||D_n r||^2_{B_n}.
  double variation_part(const Eigen::MatrixXd& r) const override;
  /// A_t ||r_t||^2 for every element (summed over components and columns).   |T|
  Eigen::VectorXd element_energies(const Eigen::MatrixXd& r) const;
  Eigen::VectorXd site_energies(const Eigen::MatrixXd& r) const override { return element_energies(r); }
  /// E_P with the element energies (one parallel pass) and E_R (one parallel pass over facets).
  NormEnergies energies(const Eigen::MatrixXd& r, bool with_sites) const override;
  /// D_n r.                                                 n|Ei| x columns
  Eigen::MatrixXd differences(const Eigen::MatrixXd& r) const;

 private:
  /// ||r||^2_{W_n} = (1 - beta) E_P + beta E_R (E_R unused at beta = 0).
  double combined(double integral, double variation) const;
  /// `value` summed over the processes of part_ (itself without a part).
  double summed(double value) const { return part_ ? part_->summed(value) : value; }

  double beta_;
  BetaNormalization normalization_;
  InteriorFacets facets_;
  Eigen::VectorXd areas_;
  Eigen::VectorXd facet_weights_;
  SparseMatrix difference_;
  ElementCouplings couplings_;        // b_e = beta B_e per element (none at beta = 0)
  Eigen::VectorXd normal_diagonal_;   // c_t = (1 - beta) A_t + sum of b_e around t    |T|
  std::shared_ptr<const MeshPart> part_;  // null: the whole mesh
};

/// Checks beta in [0, 1) and throws InvalidArgument saying what it got otherwise.
void check_beta(double beta);

/// The checks of `options` that need no mesh, the ones SmoothingNorm makes: beta in [0, 1)
/// (check_beta), scale_invariant not combined with the gradient normalisation, facet weights
/// finite and >= 0. Throws InvalidArgument saying which is wrong.
void check_norm_options(const SmoothingNormOptions& options);

}  // namespace sqe
