#include "sqe/assembly.h"

#include <algorithm>
#include <array>
#include <numeric>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "sqe/errors.h"

namespace sqe {

Index unknown_count(const Energy& energy) {
  const Index v = energy.mesh().vertex_count();
  return energy.form() == EnergyForm::coupled ? v * energy.coordinates() : v;
}

Index target_columns(const Energy& energy) {
  return energy.form() == EnergyForm::coupled ? 1 : energy.coordinates();
}

namespace {
int local_columns(const Energy& energy) {
  const int k = energy.mesh().simplex_size();
  return energy.form() == EnergyForm::coupled ? k * energy.coordinates() : k;
}
}  // namespace

RowMatrix assemble_operator(const Energy& energy) {
  const Mesh& mesh = energy.mesh();
  const int n = energy.components(), d = energy.coordinates();
  const int width = local_columns(energy);
  const bool coupled = energy.form() == EnergyForm::coupled;
  if (n < 1 || n > kMaxLocalRows || width > kMaxLocalColumns)
    throw InvalidArgument("energy has " + std::to_string(n) + " x " + std::to_string(width) +
                          " local operators; at most " + std::to_string(kMaxLocalRows) + " x " +
                          std::to_string(kMaxLocalColumns) + " are supported");
  const Index elements = mesh.element_count();
  RowMatrix E(static_cast<Index>(n) * elements, unknown_count(energy));
  E.resizeNonZeros(static_cast<Index>(n) * elements * width);
  int* outer = E.outerIndexPtr();
  for (Index r = 0; r <= E.rows(); ++r) outer[r] = r * width;
  int* inner = E.innerIndexPtr();
  double* values = E.valuePtr();

  tbb::parallel_for(tbb::blocked_range<Index>(0, elements), [&](const tbb::blocked_range<Index>& range) {
    LocalMatrix op;
    std::array<int, kMaxLocalColumns> column{}, order{};
    for (Index t = range.begin(); t != range.end(); ++t) {
      energy.local_operator(t, op);
      if (op.rows() != n || op.cols() != width)
        throw InvalidArgument("local operator of element " + std::to_string(t) + " is " + std::to_string(op.rows()) +
                              " x " + std::to_string(op.cols()) + ", expected " + std::to_string(n) + " x " +
                              std::to_string(width));
      if (!op.allFinite()) throw InvalidArgument("local operator of element " + std::to_string(t) + " is not finite");
      for (int c = 0; c < width; ++c)
        column[c] = coupled ? d * mesh.elements(t, c / d) + c % d : mesh.elements(t, c);
      std::iota(order.begin(), order.begin() + width, 0);
      std::sort(order.begin(), order.begin() + width, [&](int a, int b) { return column[a] < column[b]; });
      for (int a = 0; a < n; ++a) {
        const Index row = static_cast<Index>(n) * t + a;
        for (int c = 0; c < width; ++c) {
          inner[outer[row] + c] = column[order[c]];
          values[outer[row] + c] = op(a, order[c]);
        }
      }
    }
  });
  return E;
}

Eigen::MatrixXd assemble_target(const Energy& energy, const Eigen::MatrixXd& state) {
  const int n = energy.components();
  const Index columns = target_columns(energy);
  const Index elements = energy.mesh().element_count();
  if (state.size() != 0 && (state.rows() != energy.mesh().vertex_count() || state.cols() != energy.coordinates()))
    throw InvalidArgument("state must be |V| x d = " + std::to_string(energy.mesh().vertex_count()) + " x " +
                          std::to_string(energy.coordinates()));
  Eigen::MatrixXd c(static_cast<Index>(n) * elements, columns);
  tbb::parallel_for(tbb::blocked_range<Index>(0, elements), [&](const tbb::blocked_range<Index>& range) {
    LocalMatrix target;
    for (Index t = range.begin(); t != range.end(); ++t) {
      energy.local_target(t, state, target);
      if (target.rows() != n || target.cols() != columns)
        throw InvalidArgument("target of element " + std::to_string(t) + " is " + std::to_string(target.rows()) +
                              " x " + std::to_string(target.cols()) + ", expected " + std::to_string(n) + " x " +
                              std::to_string(columns));
      if (!target.allFinite()) throw InvalidArgument("target of element " + std::to_string(t) + " is not finite");
      c.block(static_cast<Index>(n) * t, 0, n, columns) = target;
    }
  });
  return c;
}

}  // namespace sqe
