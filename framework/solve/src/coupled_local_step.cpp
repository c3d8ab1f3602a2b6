#include "sqe/coupled_local_step.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "sqe/errors.h"
#include "sqe/smoothed_normal_matrix.h"

namespace sqe {

SiteColouring colour_sites(const ElementCouplings& couplings, Index sites) {
  std::vector<int> colour(static_cast<size_t>(sites), -1);
  std::vector<Index> taken_by;  // taken_by[k] == t: colour k is a lower neighbour's of t
  int colours = 0;
  for (Index t = 0; t < sites; ++t) {
    const bool has_neighbours = !couplings.outer.empty();
    if (has_neighbours)
      for (int q = couplings.outer[t]; q < couplings.outer[t + 1]; ++q) {
        const int k = colour[static_cast<size_t>(couplings.neighbour[q])];
        if (k >= 0) taken_by[static_cast<size_t>(k)] = t;
      }
    int k = 0;
    while (k < colours && taken_by[static_cast<size_t>(k)] == t) ++k;
    if (k == colours) {
      ++colours;
      taken_by.push_back(-1);
    }
    colour[static_cast<size_t>(t)] = k;
  }
  SiteColouring out;
  out.outer.assign(static_cast<size_t>(colours) + 1, 0);
  for (const int k : colour) ++out.outer[static_cast<size_t>(k) + 1];
  for (int k = 0; k < colours; ++k) out.outer[static_cast<size_t>(k) + 1] += out.outer[static_cast<size_t>(k)];
  out.site.resize(static_cast<size_t>(sites));
  std::vector<int> next(out.outer.begin(), out.outer.end() - 1);
  for (Index t = 0; t < sites; ++t) out.site[static_cast<size_t>(next[static_cast<size_t>(colour[static_cast<size_t>(t)])]++)] = t;
  return out;
}

CoupledLocalStep::CoupledLocalStep(const Energy& energy, const Norm& norm)
    : energy_(energy), norm_(norm), graph_(norm.site_graph()) {
  if (!energy.has_target_projection())
    throw InvalidArgument("the coupled local step needs an energy whose targets are projections of its operator "
                          "values (Energy::has_target_projection); this one has none: use the independent local step");
  if (!graph_)
    throw InvalidArgument("the coupled local step needs a norm that is a weighted graph on its sites "
                          "(SmoothingNorm); this norm is not");
  if (norm.sites() != energy.site_count())
    throw InvalidArgument("the norm has " + std::to_string(norm.sites()) + " sites, the energy " +
                          std::to_string(energy.site_count()));
  colouring_ = colour_sites(*graph_.couplings, norm.sites());
}

void CoupledLocalStep::sweep(const Eigen::MatrixXd& values, const Eigen::MatrixXd& state, Eigen::MatrixXd& targets,
                             int sweeps) const {
  const Index sites = norm_.sites();
  const int n = energy_.components();
  const Index columns = target_columns(energy_);
  if (values.rows() != n * sites || values.cols() != columns || targets.rows() != values.rows() ||
      targets.cols() != columns)
    throw InvalidArgument("the coupled local step needs values and targets of n sites x columns");
  if (sweeps < 1) throw InvalidArgument("the coupled local step needs sweeps >= 1, got " + std::to_string(sweeps));
  const Eigen::VectorXd& w = *graph_.diagonal;
  const ElementCouplings& C = *graph_.couplings;
  const bool has_neighbours = !C.neighbour.empty();
  for (int s = 0; s < sweeps; ++s)
    for (int k = 0; k < colouring_.colours(); ++k) {
      const int begin = colouring_.outer[static_cast<size_t>(k)], end = colouring_.outer[static_cast<size_t>(k) + 1];
      // A colour's sites have no neighbour in the colour: each reads only targets this pass
      // leaves alone, so the order of the updates does not matter.
      tbb::parallel_for(tbb::blocked_range<int>(begin, end, 512), [&](const tbb::blocked_range<int>& range) {
        LocalMatrix value(n, columns), target;
        for (int i = range.begin(); i != range.end(); ++i) {
          const Index t = colouring_.site[static_cast<size_t>(i)];
          value = values.middleRows(n * t, n);
          if (has_neighbours) {
            const double inverse_weight = 1.0 / w(t);
            for (int q = C.outer[t]; q < C.outer[t + 1]; ++q) {
              const Index neighbour = C.neighbour[static_cast<size_t>(q)];
              value -= (C.coupling[static_cast<size_t>(q)] * inverse_weight) *
                       (values.middleRows(n * neighbour, n) - targets.middleRows(n * neighbour, n));
            }
          }
          energy_.project_target(t, value, state, target);
          targets.middleRows(n * t, n) = target;
        }
      });
    }
}

}  // namespace sqe
