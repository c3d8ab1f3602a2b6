#pragma once
// The integration norm ||r||^2_N = Tr(r^T N r) of energy residuals r = E u - c, the part of the
// energy that regularisation swaps (A_n -> W_n). One interface for the piecewise-constant
// (sec. 4.1) and piecewise-linear (sec. 4.2) variants.
#include <Eigen/Sparse>

#include <cstdint>
#include <memory>

#include "sqe/assembly.h"
#include "sqe/mesh_part.h"

namespace sqe {

/// What a norm keeps between assemblies of E^T N E for operators of one pattern (each norm its
/// own kind; see Norm::update_normal_matrix). Opaque to callers.
class NormalMatrixCache {
 public:
  virtual ~NormalMatrixCache() = default;
};

/// The numbers of one evaluation of a residual: what a solver reports per state.
struct NormEnergies {
  double integral = 0.0;        // E_P: integral_part(r)
  double variation = 0.0;       // E_R: variation_part(r)
  double squared_norm = 0.0;    // squared_norm(r)
  Eigen::VectorXd site_energies;  // site_energies(r); empty unless asked for     sites()
};

struct ElementCouplings;

/// A norm's sites as a weighted graph (Norm::site_graph); both pointers owned by the norm.
struct SiteGraph {
  const Eigen::VectorXd* diagonal = nullptr;     // w: the diagonal of N              sites()
  const ElementCouplings* couplings = nullptr;  // C: each site's neighbours and couplings
  explicit operator bool() const { return diagonal != nullptr && couplings != nullptr; }
};

class Norm {
 public:
  virtual ~Norm() = default;

  /// The energies this norm integrates: constant per element or linear (nodal at vertices).
  virtual Discretization discretization() const = 0;
  /// mesh_fingerprint() of the mesh the norm was built on (EnergyMinimizer compares it with the
  /// energy's mesh).
  std::uint64_t mesh_fingerprint() const { return mesh_fingerprint_; }

  /// Number of residual rows per energy component: |T| (piecewise constant) or |V| (piecewise linear).
  virtual Index sites() const = 0;

  /// N r for a residual of n*sites() rows and any number of columns.
  virtual Eigen::MatrixXd apply(const Eigen::MatrixXd& r) const = 0;

  /// Tr(r^T N r).
  virtual double squared_norm(const Eigen::MatrixXd& r) const = 0;
  /// squared_norm(E U - C) (the energy of a state), bit for bit; a norm may skip forming the
  /// residual (SmoothingNorm at beta 0). The default forms it.
  virtual double residual_squared_norm(const RowMatrix& E, const Eigen::MatrixXd& U, const Eigen::MatrixXd& C) const;
  /// w when residual_squared_norm(E, U, C) is, bit for bit, ordered_sum of the site terms
  /// w_s |(E U - C)_s|^2 (weighted_residual_block_norms): N = diag(w) x I_n, and the local step
  /// can evaluate the energy with its targets (EnergyMinimizer::targets_and_energy). Null (the
  /// default) otherwise.                                                             sites()
  virtual const Eigen::VectorXd* site_weights() const { return nullptr; }
  /// E_P: the unregularised integral of the squared residual (A_n, or the mass matrix M_n).
  virtual double integral_part(const Eigen::MatrixXd& r) const = 0;
  /// E_R: the integrated squared variation of the residual (||D_n r||^2_{B_n}, or ||G_n r||^2_{A_mn}).
  virtual double variation_part(const Eigen::MatrixXd& r) const = 0;
  /// The share of E_P of every site (element: A_t ||r_t||^2; vertex: r_i . (M_n r)_i); sums to E_P.   sites()
  virtual Eigen::VectorXd site_energies(const Eigen::MatrixXd& r) const = 0;
  /// All of the above at once (with the site energies when `with_sites`), each equal to its own
  /// call; a norm may share the passes over r (SmoothingNorm: one per sites and one per facets,
  /// in parallel). The default makes the separate calls.
  virtual NormEnergies energies(const Eigen::MatrixXd& r, bool with_sites) const;

  /// E^T N E for E of n*sites() rows: N x N symmetric, both triangles stored.
  virtual SparseMatrix normal_matrix(const RowMatrix& E) const = 0;

  /// E^T N E into `normal` for an E whose values may have changed since the last call with this
  /// `cache` (a flow's time steps): a norm that can (SmoothingNorm) keeps E's pattern and the
  /// product's pattern in `cache` and overwrites the values of `normal` in place when E's pattern
  /// is the cached one, and otherwise (first call, null or foreign cache, another pattern) forms
  /// both anew. `normal` and `cache` belong to one caller and go together; the cache must not
  /// outlive this norm. The default forms normal_matrix(E). Throws as normal_matrix.
  virtual void update_normal_matrix(const RowMatrix& E, SparseMatrix& normal,
                                    std::unique_ptr<NormalMatrixCache>& cache) const;

  /// Whether N is the plain integration A_n: every site weighted by its measure alone, nothing
  /// coupling two sites (SmoothingNorm at beta = 0). Entries an energy names as cancelling
  /// (Energy::cancelling_couplings) are zero in E^T N E only then. The default: false.
  virtual bool integrates_by_measure() const { return false; }
  /// Whether N = a A_n + D_n^T B_n D_n for some a >= 0 and facet weights B >= 0, D the jumps
  /// across interior facets (SmoothingNorm at every beta). Entries an energy names as cancelling
  /// with CancellingCouplings::cancel_in_facet_jumps() are zero in E^T N E then. The default:
  /// integrates_by_measure().
  virtual bool integrates_by_measure_and_facet_jumps() const { return integrates_by_measure(); }

  /// The matrix N_n = N ⊗ I_n itself: n sites() x n sites().
  virtual SparseMatrix matrix(int n) const = 0;

  /// N as a weighted graph on its sites, where it is one: N = diag(w) - C with w > 0 and C the
  /// symmetric couplings of neighbouring sites, >= 0 with a zero diagonal (SmoothingNorm:
  /// w_t = (1-beta) A_t + beta sum_e B_e, C_ts = beta B_e across facet e). The coupled local
  /// step minimises over one site's target with its neighbours' held, which needs exactly this.
  /// Empty (the default) otherwise.
  virtual SiteGraph site_graph() const { return {}; }

  /// This process's part when the norm is its share of a mesh partitioned over several
  /// processes (sqe/mesh_part.h): then normal_matrix, apply and matrix give this process's share
  /// (the shares sum to the whole), the energies (squared_norm, residual_squared_norm,
  /// integral_part, variation_part, site_energies, energies) are summed over the processes
  /// (collective calls), and E and the targets are needed only at the sites marked
  /// part()->assembled. Null (the default): the whole mesh on this process.
  virtual const MeshPart* part() const { return nullptr; }
  /// part() when it spans more than one process, else null.
  const MeshPart* distributed_part() const {
    const MeshPart* p = part();
    return p && p->size > 1 ? p : nullptr;
  }

  /// n from the row count of a residual; throws InvalidArgument when it is not a multiple of sites().
  int components_of(Index rows) const;

 protected:
  explicit Norm(std::uint64_t mesh_fingerprint) : mesh_fingerprint_(mesh_fingerprint) {}

 private:
  std::uint64_t mesh_fingerprint_;
};

}  // namespace sqe
