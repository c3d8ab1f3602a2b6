#include "sqe/smoothing_norm.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>
#include <vector>
#include <sstream>

#include "sqe/errors.h"
#include "sqe/smoothed_normal_matrix.h"
#include "sqe/sparse_products.h"

namespace sqe {

void check_beta(double beta) {
  if (!(beta >= 0.0 && beta < 1.0)) {
    std::ostringstream msg;
    msg << "beta must be in [0, 1), got " << beta;
    throw InvalidArgument(msg.str());
  }
}

NormEnergies Norm::energies(const Eigen::MatrixXd& r, bool with_sites) const {
  NormEnergies out;
  out.integral = integral_part(r);
  out.variation = variation_part(r);
  out.squared_norm = squared_norm(r);
  if (with_sites) out.site_energies = site_energies(r);
  return out;
}

double Norm::residual_squared_norm(const RowMatrix& E, const Eigen::MatrixXd& U, const Eigen::MatrixXd& C) const {
  return squared_norm(product_minus(E, U, C));
}

void Norm::update_normal_matrix(const RowMatrix& E, SparseMatrix& normal, std::unique_ptr<NormalMatrixCache>&) const {
  normal = normal_matrix(E);
}

int Norm::components_of(Index rows) const {
  if (sites() == 0 || rows % sites() != 0)
    throw InvalidArgument("residual has " + std::to_string(rows) + " rows, not a multiple of the " +
                          std::to_string(sites()) + " sites of the norm");
  return static_cast<int>(rows / sites());
}

namespace {

/// |r_i|^2: the squares of row block i (n rows) over every column, column by column.
double block_squared_norm(const Eigen::MatrixXd& r, int n, Index i) {
  double sum = 0.0;
  for (Index c = 0; c < r.cols(); ++c)
    for (Index a = n * i; a < n * i + n; ++a) sum += r(a, c) * r(a, c);
  return sum;
}

/// |r_i - r_j|^2 over every column.
double block_squared_distance(const Eigen::MatrixXd& r, int n, Index i, Index j) {
  double sum = 0.0;
  for (Index c = 0; c < r.cols(); ++c)
    for (int a = 0; a < n; ++a) {
      const double d = r(n * i + a, c) - r(n * j + a, c);
      sum += d * d;
    }
  return sum;
}

/// w(i) |r_i|^2 for every block i, in parallel (each block by one task).
Eigen::VectorXd weighted_block_norms(const Eigen::VectorXd& w, const Eigen::MatrixXd& r, int n) {
  Eigen::VectorXd out(w.size());
  tbb::parallel_for(tbb::blocked_range<Index>(0, w.size(), 2048), [&](const tbb::blocked_range<Index>& range) {
    for (Index i = range.begin(); i != range.end(); ++i) out(i) = w(i) * block_squared_norm(r, n, i);
  });
  return out;
}

/// B_e |r_l(e) - r_r(e)|^2 for every interior facet, in parallel.
Eigen::VectorXd weighted_facet_jumps(const InteriorFacets& facets, const Eigen::VectorXd& w, const Eigen::MatrixXd& r, int n) {
  Eigen::VectorXd out(facets.count());
  tbb::parallel_for(tbb::blocked_range<Index>(0, facets.count(), 2048), [&](const tbb::blocked_range<Index>& range) {
    for (Index e = range.begin(); e != range.end(); ++e) out(e) = w(e) * block_squared_distance(r, n, facets.left(e), facets.right(e));
  });
  return out;
}

}  // namespace

void check_norm_options(const SmoothingNormOptions& options) {
  check_beta(options.beta);
  effective_normalization(options.scale_invariant, options.normalization);
  for (Eigen::Index e = 0; e < options.facet_weights.size(); ++e)
    if (!(std::isfinite(options.facet_weights(e)) && options.facet_weights(e) >= 0.0))
      throw InvalidArgument("facet weight " + std::to_string(e) + " must be finite and >= 0");
}

BetaNormalization effective_normalization(bool scale_invariant, BetaNormalization normalization) {
  if (!scale_invariant) return normalization;
  if (normalization == BetaNormalization::gradient)
    throw InvalidArgument("scale_invariant (the 'scale' beta normalisation) cannot be combined with the 'gradient' one");
  return BetaNormalization::scale;
}

namespace {

Eigen::VectorXd centroid(const Mesh& mesh, Index t) {
  Eigen::VectorXd c = Eigen::VectorXd::Zero(mesh.dimension());
  for (int k = 0; k < mesh.simplex_size(); ++k) c += mesh.vertices.row(mesh.elements(t, k)).transpose();
  return c / mesh.simplex_size();
}

}  // namespace

Eigen::VectorXd facet_gradient_weights(const Mesh& mesh, const InteriorFacets& facets) {
  Eigen::VectorXd weights = facet_measures(mesh, facets);
  for (Index e = 0; e < facets.count(); ++e) {
    const double distance = (centroid(mesh, facets.left(e)) - centroid(mesh, facets.right(e))).norm();
    if (!(distance > 0.0))
      throw MeshError("elements " + std::to_string(facets.left(e)) + " and " + std::to_string(facets.right(e)) +
                      " across interior facet " + std::to_string(e) + " have the same centroid");
    weights(e) /= distance;
  }
  return weights;
}

double squared_shape_length(const Mesh& mesh) {
  const double measure = element_measures(mesh).sum();
  return mesh.is_tetrahedral() ? std::pow(measure, 2.0 / 3.0) : measure;
}

SmoothingNorm::SmoothingNorm(const Mesh& mesh, const SmoothingNormOptions& options)
    : Norm(sqe::mesh_fingerprint(mesh)),
      beta_(options.beta),
      normalization_(effective_normalization(options.scale_invariant, options.normalization)),
      facets_(interior_facets(mesh)),
      areas_(element_measures(mesh)) {
  check_norm_options(options);
  facet_weights_ = normalization_ == BetaNormalization::gradient ? facet_gradient_weights(mesh, facets_)
                                                                 : facet_measures(mesh, facets_);
  if (options.facet_weights.size() != 0) {
    if (options.facet_weights.size() != facets_.count())
      throw InvalidArgument("facet_weights has " + std::to_string(options.facet_weights.size()) +
                            " entries, the mesh has " + std::to_string(facets_.count()) + " interior facets");
    facet_weights_ = facet_weights_.cwiseProduct(options.facet_weights);
  }
  if (normalization_ == BetaNormalization::scale) facet_weights_ *= mean_edge_length(mesh);
  if (normalization_ == BetaNormalization::gradient) facet_weights_ *= squared_shape_length(mesh);
  if (options.part) {
    // W_r: the A-terms of this process's elements and the D-terms of its facets.
    part_ = options.part;
    if (part_->owner.size() != static_cast<size_t>(mesh.element_count()))
      throw InvalidArgument("mesh part has " + std::to_string(part_->owner.size()) + " elements, the mesh " +
                            std::to_string(mesh.element_count()));
    for (Index t = 0; t < mesh.element_count(); ++t)
      if (!part_->owns_element(t)) areas_(t) = 0.0;
    for (Index e = 0; e < facets_.count(); ++e)
      if (!part_->owns_facet(facets_, e)) facet_weights_(e) = 0.0;
  }
  // D's columns (one per element: its facets, +1 where it is l(e), -1 where r(e)) written in
  // parallel from the facets around every element: no triplet sort, no serial transpose.
  const ElementFacets around = element_facets(facets_, mesh.element_count());
  {
    difference_.resize(facets_.count(), mesh.element_count());
    difference_.resizeNonZeros(static_cast<Index>(around.facet.size()));
    std::copy(around.outer.begin(), around.outer.end(), difference_.outerIndexPtr());
    std::copy(around.facet.begin(), around.facet.end(), difference_.innerIndexPtr());
    double* values = difference_.valuePtr();
    tbb::parallel_for(tbb::blocked_range<Index>(0, mesh.element_count(), 8192), [&](const tbb::blocked_range<Index>& range) {
      for (Index t = range.begin(); t != range.end(); ++t)
        for (int q = around.outer[t]; q < around.outer[t + 1]; ++q) values[q] = facets_.left(around.facet[q]) == t ? 1.0 : -1.0;
    });
  }
  // E^T W_n E = sum_r c_t e_r^T e_r - sum_e b_e (...): see smoothed_normal_matrix.h. At beta = 0 no
  // couplings, so the pattern is E^T A_n E's and c_t = A_t exactly (unless the couplings are
  // wanted as explicit zeros: b_e = 0 * B_e adds nothing to c_t).
  if (beta_ == 0.0 && !options.facet_pattern_at_zero)
    couplings_.outer.assign(static_cast<size_t>(mesh.element_count()) + 1, 0);
  else
    couplings_ = element_couplings(facets_, around, beta_ * facet_weights_);
  normal_diagonal_.resize(areas_.size());
  tbb::parallel_for(tbb::blocked_range<Index>(0, sites(), 8192), [&](const tbb::blocked_range<Index>& range) {
    for (Index t = range.begin(); t != range.end(); ++t) {
      double facets_around = 0.0;
      for (int q = couplings_.outer[t]; q < couplings_.outer[t + 1]; ++q) facets_around += couplings_.coupling[q];
      normal_diagonal_(t) = (1.0 - beta_) * areas_(t) + facets_around;
    }
  });
}

SparseMatrix SmoothingNorm::difference_operator(int n) const { return kron_identity(difference_, n); }

Eigen::MatrixXd SmoothingNorm::differences(const Eigen::MatrixXd& r) const {
  const int n = components_of(r.rows());
  Eigen::MatrixXd out(static_cast<Index>(n) * facets_.count(), r.cols());
  for (Index e = 0; e < facets_.count(); ++e)
    out.middleRows(static_cast<Index>(n) * e, n) =
        r.middleRows(static_cast<Index>(n) * facets_.left(e), n) - r.middleRows(static_cast<Index>(n) * facets_.right(e), n);
  return out;
}

Eigen::MatrixXd SmoothingNorm::apply(const Eigen::MatrixXd& r) const {
  const int n = components_of(r.rows());
  Eigen::MatrixXd result(r.rows(), r.cols());
  // (W_n r)_t = c_t r_t - sum over the facets of t of b_e r_(other side): one task per element,
  // its neighbours in facet order. At beta = 0 c_t = A_t and there is no neighbour.
  tbb::parallel_for(tbb::blocked_range<Index>(0, sites(), 1024), [&](const tbb::blocked_range<Index>& range) {
    for (Index t = range.begin(); t != range.end(); ++t)
      for (Index c = 0; c < r.cols(); ++c)
        for (int a = 0; a < n; ++a) {
          double value = normal_diagonal_(t) * r(n * t + a, c);
          for (int q = couplings_.outer[t]; q < couplings_.outer[t + 1]; ++q)
            value -= couplings_.coupling[q] * r(static_cast<Index>(n) * couplings_.neighbour[q] + a, c);
          result(n * t + a, c) = value;
        }
  });
  return result;
}

double SmoothingNorm::integral_part(const Eigen::MatrixXd& r) const {
  return summed(ordered_sum(weighted_block_norms(areas_, r, components_of(r.rows()))));
}

double SmoothingNorm::variation_part(const Eigen::MatrixXd& r) const {
  return summed(ordered_sum(weighted_facet_jumps(facets_, facet_weights_, r, components_of(r.rows()))));
}

double SmoothingNorm::squared_norm(const Eigen::MatrixXd& r) const {
  return combined(integral_part(r), beta_ == 0.0 ? 0.0 : variation_part(r));
}

double SmoothingNorm::residual_squared_norm(const RowMatrix& E, const Eigen::MatrixXd& U, const Eigen::MatrixXd& C) const {
  if (beta_ != 0.0) return squared_norm(product_minus(E, U, C));
  // As integral_part: the same terms, summed in the same order.
  return combined(summed(ordered_sum(weighted_residual_block_norms(E, U, C, areas_, components_of(E.rows())))), 0.0);
}

const Eigen::VectorXd* SmoothingNorm::site_weights() const {
  // A share's site terms sum to a share of the energy: the caller's ordered sum would miss the
  // other processes.
  return beta_ == 0.0 && !distributed_part() ? &areas_ : nullptr;
}

double SmoothingNorm::combined(double integral, double variation) const {
  return (1.0 - beta_) * integral + (beta_ == 0.0 ? 0.0 : beta_ * variation);
}

NormEnergies SmoothingNorm::energies(const Eigen::MatrixXd& r, bool with_sites) const {
  const int n = components_of(r.rows());
  NormEnergies out;
  Eigen::VectorXd sites = weighted_block_norms(areas_, r, n);
  out.integral = summed(ordered_sum(sites));
  out.variation = summed(ordered_sum(weighted_facet_jumps(facets_, facet_weights_, r, n)));
  out.squared_norm = combined(out.integral, out.variation);
  if (with_sites) {
    if (distributed_part()) part_->sum(sites.data(), static_cast<size_t>(sites.size()));
    out.site_energies = std::move(sites);
  }
  return out;
}

Eigen::VectorXd SmoothingNorm::element_energies(const Eigen::MatrixXd& r) const {
  Eigen::VectorXd sites = weighted_block_norms(areas_, r, components_of(r.rows()));
  if (distributed_part()) part_->sum(sites.data(), static_cast<size_t>(sites.size()));
  return sites;
}

namespace {

/// A SmoothingNorm's cache: the assembly plan of the E it last saw.
struct SmoothingNormCache final : NormalMatrixCache {
  SmoothingNormCache(const SmoothingNorm* owner, int n, const Eigen::VectorXd& diagonal, const ElementCouplings& couplings)
      : owner(owner), plan(n, diagonal, couplings) {}
  const SmoothingNorm* owner;
  SmoothedNormalMatrix plan;
};

}  // namespace

SparseMatrix SmoothingNorm::normal_matrix(const RowMatrix& E) const {
  const int n = components_of(E.rows());
  // (1-beta) E^T A_n E + beta (D_n E)^T B_n (D_n E), gathered from E per column.
  SmoothedNormalMatrix plan(n, normal_diagonal_, couplings_);
  return plan.build(E);
}

void SmoothingNorm::update_normal_matrix(const RowMatrix& E, SparseMatrix& normal,
                                         std::unique_ptr<NormalMatrixCache>& cache) const {
  const int n = components_of(E.rows());
  auto* mine = dynamic_cast<SmoothingNormCache*>(cache.get());
  if (mine && mine->owner == this && mine->plan.refill(E, normal)) return;
  auto fresh = std::make_unique<SmoothingNormCache>(this, n, normal_diagonal_, couplings_);
  normal = fresh->plan.build(E);
  cache = std::move(fresh);
}

SparseMatrix SmoothingNorm::matrix(int n) const {
  if (n < 1) throw InvalidArgument("SmoothingNorm::matrix: n must be >= 1, got " + std::to_string(n));
  // Column n t + a of W_n: c_t at row n t + a and -b_e at row n s + a for every facet e = (t, s),
  // rows sorted, the b_e of two facets to one neighbour summed in facet order (what
  // normal_matrix(I) gives). Every element's columns are written by one task: no serial pass.
  const Index T = sites();
  // The (row element, value) of t's columns, sorted: t itself with c_t and its neighbours with
  // -b_e, at most one per facet (3 or 4), so a fixed array holds them.
  std::vector<int> size(static_cast<size_t>(T) + 1, 0);
  auto sorted_entries = [&](Index t, std::array<std::pair<int, double>, 6>& entries) {
    int count = 0;
    entries[count++] = {static_cast<int>(t), normal_diagonal_(t)};
    for (int q = couplings_.outer[t]; q < couplings_.outer[t + 1]; ++q) {
      const std::pair<int, double> entry{couplings_.neighbour[q], -couplings_.coupling[q]};
      int k = count;  // insertion after equal neighbours: their values add in facet order
      while (k > 0 && entries[k - 1].first > entry.first) {
        entries[k] = entries[k - 1];
        --k;
      }
      if (k > 0 && entries[k - 1].first == entry.first) {
        for (int m = k; m < count; ++m) entries[m] = entries[m + 1];  // undo the shift
        entries[k - 1].second += entry.second;
      } else {
        entries[k] = entry;
        ++count;
      }
    }
    return count;
  };
  tbb::parallel_for(tbb::blocked_range<Index>(0, T, 4096), [&](const tbb::blocked_range<Index>& range) {
    std::array<std::pair<int, double>, 6> entries;
    for (Index t = range.begin(); t != range.end(); ++t) size[t + 1] = sorted_entries(t, entries);
  });
  for (Index t = 0; t < T; ++t) size[t + 1] += size[t];  // entries of the elements before t, per column
  const Index N = static_cast<Index>(n) * T;
  SparseMatrix W(N, N);
  W.resizeNonZeros(static_cast<Index>(n) * size[T]);
  int* outer = W.outerIndexPtr();
  int* inner = W.innerIndexPtr();
  double* values = W.valuePtr();
  outer[N] = n * size[T];
  tbb::parallel_for(tbb::blocked_range<Index>(0, T, 4096), [&](const tbb::blocked_range<Index>& range) {
    std::array<std::pair<int, double>, 6> entries;
    for (Index t = range.begin(); t != range.end(); ++t) {
      const int count = sorted_entries(t, entries);
      for (int a = 0; a < n; ++a) {
        const int start = n * size[t] + a * count;
        outer[n * t + a] = start;
        for (int k = 0; k < count; ++k) {
          inner[start + k] = n * entries[k].first + a;
          values[start + k] = entries[k].second;
        }
      }
    }
  });
  return W;
}

}  // namespace sqe
