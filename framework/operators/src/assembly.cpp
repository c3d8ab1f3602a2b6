#include "sqe/assembly.h"

#include <algorithm>
#include <array>
#include <numeric>
#include <vector>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "sqe/errors.h"
#include "residual_blocks.h"

namespace sqe {

Index unknown_count(const Energy& energy) {
  const Index v = energy.mesh().vertex_count();
  return energy.form() == EnergyForm::coupled ? v * energy.coordinates() : v;
}

Index target_columns(const Energy& energy) {
  return energy.form() == EnergyForm::coupled ? 1 : energy.coordinates();
}

Index Energy::site_count() const {
  return discretization() == Discretization::piecewise_constant ? mesh().element_count() : mesh().vertex_count();
}

std::unique_ptr<const TargetCache> Energy::target_cache(const Eigen::MatrixXd&) const { return nullptr; }

void Energy::cached_local_target(Index t, const Eigen::MatrixXd& state, const TargetCache&, LocalMatrix& target) const {
  local_target(t, state, target);
}

void Energy::project_target(Index, const LocalMatrix&, const Eigen::MatrixXd&, LocalMatrix&) const {
  throw InvalidArgument("this energy's targets are not projections of its operator values (no coupled local step)");
}

void Energy::stencil(Index site, Stencil& vertices) const {
  vertices.size = 0;
  if (discretization() == Discretization::piecewise_constant) {
    for (int j = 0; j < mesh().simplex_size(); ++j) vertices.push_back(mesh().elements(site, j));
  } else {
    vertices.push_back(site);
  }
}

namespace {

int columns_per_vertex(const Energy& energy) { return energy.form() == EnergyForm::coupled ? energy.coordinates() : 1; }

/// The stencil of a site: the element's vertices read from the mesh (piecewise constant), or the
/// energy's own stencil (piecewise linear). Throws InvalidArgument for a stencil that is too wide
/// or names a vertex out of range.
void site_stencil(const Energy& energy, Index site, Stencil& stencil) {
  const Mesh& mesh = energy.mesh();
  if (energy.discretization() == Discretization::piecewise_constant) {
    stencil.size = 0;
    for (int j = 0; j < mesh.simplex_size(); ++j) stencil.push_back(mesh.elements(site, j));
    return;
  }
  energy.stencil(site, stencil);
  if (stencil.size < 1 || stencil.size * columns_per_vertex(energy) > kMaxLocalColumns)
    throw InvalidArgument("stencil of vertex " + std::to_string(site) + " has " + std::to_string(stencil.size) +
                          " vertices; 1 to " + std::to_string(kMaxLocalColumns / columns_per_vertex(energy)) +
                          " are supported");
  for (int j = 0; j < stencil.size; ++j)
    if (stencil.vertices[j] < 0 || stencil.vertices[j] >= mesh.vertex_count())
      throw InvalidArgument("stencil of vertex " + std::to_string(site) + " names vertex " +
                            std::to_string(stencil.vertices[j]) + ", out of range");
}

}  // namespace

RowMatrix assemble_operator(const Energy& energy, const std::vector<char>* assembled) {
  const int n = energy.components(), d = energy.coordinates();
  const int per_vertex = columns_per_vertex(energy);
  const bool coupled = energy.form() == EnergyForm::coupled;
  const bool constant = energy.discretization() == Discretization::piecewise_constant;
  const int element_width = per_vertex * energy.mesh().simplex_size();
  if (n < 1 || n > kMaxLocalRows || (constant && element_width > kMaxLocalColumns))
    throw InvalidArgument("energy has " + std::to_string(n) + " x " + std::to_string(element_width) +
                          " local operators; at most " + std::to_string(kMaxLocalRows) + " x " +
                          std::to_string(kMaxLocalColumns) + " are supported");
  const Index sites = energy.site_count();
  if (assembled && assembled->size() != static_cast<size_t>(sites))
    throw InvalidArgument("assemble_operator: " + std::to_string(assembled->size()) + " site marks for " +
                          std::to_string(sites) + " sites");
  auto skipped = [&](Index t) { return assembled && !(*assembled)[static_cast<size_t>(t)]; };

  // Row widths: the same for every element (piecewise constant), per stencil otherwise.
  std::vector<int> width(static_cast<size_t>(sites), element_width);
  if (assembled)
    for (Index t = 0; t < sites; ++t)
      if (skipped(t)) width[static_cast<size_t>(t)] = 0;
  if (!constant)
    tbb::parallel_for(tbb::blocked_range<Index>(0, sites), [&](const tbb::blocked_range<Index>& range) {
      Stencil stencil;
      for (Index t = range.begin(); t != range.end(); ++t) {
        if (skipped(t)) continue;
        site_stencil(energy, t, stencil);
        width[static_cast<size_t>(t)] = per_vertex * stencil.size;
      }
    });
  RowMatrix E(static_cast<Index>(n) * sites, unknown_count(energy));
  int* outer = E.outerIndexPtr();
  outer[0] = 0;
  for (Index t = 0; t < sites; ++t)
    for (int a = 0; a < n; ++a) outer[n * t + a + 1] = outer[n * t + a] + width[static_cast<size_t>(t)];
  E.resizeNonZeros(outer[E.rows()]);
  int* inner = E.innerIndexPtr();
  double* values = E.valuePtr();

  tbb::parallel_for(tbb::blocked_range<Index>(0, sites), [&](const tbb::blocked_range<Index>& range) {
    LocalMatrix op;
    Stencil stencil;
    std::array<int, kMaxLocalColumns> column{}, order{};
    for (Index t = range.begin(); t != range.end(); ++t) {
      if (skipped(t)) continue;
      site_stencil(energy, t, stencil);
      const int cols = per_vertex * stencil.size;
      energy.local_operator(t, op);
      if (op.rows() != n || op.cols() != cols)
        throw InvalidArgument("local operator of " + std::string(constant ? "element " : "vertex ") +
                              std::to_string(t) + " is " + std::to_string(op.rows()) + " x " +
                              std::to_string(op.cols()) + ", expected " + std::to_string(n) + " x " + std::to_string(cols));
      if (!op.allFinite())
        throw InvalidArgument("local operator of " + std::string(constant ? "element " : "vertex ") +
                              std::to_string(t) + " is not finite");
      for (int c = 0; c < cols; ++c)
        column[c] = coupled ? d * stencil.vertices[c / d] + c % d : stencil.vertices[c];
      std::iota(order.begin(), order.begin() + cols, 0);
      std::sort(order.begin(), order.begin() + cols, [&](int a, int b) { return column[a] < column[b]; });
      for (int c = 1; c < cols; ++c)
        if (column[order[c]] == column[order[c - 1]])
          throw InvalidArgument("stencil of site " + std::to_string(t) + " lists a vertex twice");
      for (int a = 0; a < n; ++a) {
        const Index row = static_cast<Index>(n) * t + a;
        for (int c = 0; c < cols; ++c) {
          inner[outer[row] + c] = column[order[c]];
          values[outer[row] + c] = op(a, order[c]);
        }
      }
    }
  });
  return E;
}

namespace {

/// c of assemble_target, and after each site's target `visit(t, target)` in the task that
/// computed it (the target still in cache).
template <class Visit>
Eigen::MatrixXd assemble_target_visiting(const Energy& energy, const Eigen::MatrixXd& state, const Visit& visit,
                                         const std::vector<char>* assembled = nullptr) {
  const int n = energy.components();
  const Index columns = target_columns(energy);
  const Index elements = energy.site_count();
  if (state.size() != 0 && (state.rows() != energy.mesh().vertex_count() || state.cols() != energy.coordinates()))
    throw InvalidArgument("state must be |V| x d = " + std::to_string(energy.mesh().vertex_count()) + " x " +
                          std::to_string(energy.coordinates()));
  const char* site_name = energy.discretization() == Discretization::piecewise_constant ? "element " : "vertex ";
  if (assembled && assembled->size() != static_cast<size_t>(elements))
    throw InvalidArgument("assemble_target: " + std::to_string(assembled->size()) + " site marks for " +
                          std::to_string(elements) + " sites");
  Eigen::MatrixXd c(static_cast<Index>(n) * elements, columns);
  if (assembled) c.setZero();
  // Work the sites share (per-vertex rotations, say) once per state, not once per site.
  const std::unique_ptr<const TargetCache> cache = state.size() != 0 ? energy.target_cache(state) : nullptr;
  tbb::parallel_for(tbb::blocked_range<Index>(0, elements), [&](const tbb::blocked_range<Index>& range) {
    LocalMatrix target;
    for (Index t = range.begin(); t != range.end(); ++t) {
      if (assembled && !(*assembled)[static_cast<size_t>(t)]) continue;
      if (cache) energy.cached_local_target(t, state, *cache, target);
      else energy.local_target(t, state, target);
      if (target.rows() != n || target.cols() != columns)
        throw InvalidArgument("target of " + std::string(site_name) + std::to_string(t) + " is " + std::to_string(target.rows()) +
                              " x " + std::to_string(target.cols()) + ", expected " + std::to_string(n) + " x " +
                              std::to_string(columns));
      if (!target.allFinite()) throw InvalidArgument("target of " + std::string(site_name) + std::to_string(t) + " is not finite");
      c.block(static_cast<Index>(n) * t, 0, n, columns) = target;
      visit(t, target);
    }
  });
  return c;
}

}  // namespace

Eigen::MatrixXd assemble_target(const Energy& energy, const Eigen::MatrixXd& state, const std::vector<char>* sites) {
  return assemble_target_visiting(energy, state, [](Index, const LocalMatrix&) {}, sites);
}

Eigen::MatrixXd assemble_target_and_residual_norms(const Energy& energy, const Eigen::MatrixXd& state,
                                                   const RowMatrix& E, const Eigen::MatrixXd& unknowns,
                                                   const Eigen::VectorXd& weights, Eigen::VectorXd& site_norms) {
  const int n = energy.components();
  const Index sites = energy.site_count();
  if (E.rows() != n * sites || weights.size() != sites || unknowns.rows() != E.cols() ||
      unknowns.cols() != target_columns(energy))
    throw InvalidArgument("assemble_target_and_residual_norms: E is " + std::to_string(E.rows()) + " x " +
                          std::to_string(E.cols()) + ", the unknowns " + std::to_string(unknowns.rows()) + " x " +
                          std::to_string(unknowns.cols()) + ", " + std::to_string(weights.size()) +
                          " weights; the energy has " + std::to_string(sites) + " sites of " + std::to_string(n) +
                          " rows and " + std::to_string(target_columns(energy)) + " target columns");
  site_norms.resize(sites);
  return assemble_target_visiting(energy, state, [&](Index t, const LocalMatrix& target) {
    site_norms(t) = detail::weighted_block_residual(E, unknowns, t, n, weights(t),
                                                    [&](int a, Index c) { return target(a, c); });
  });
}

}  // namespace sqe
