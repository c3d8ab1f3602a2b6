#pragma once
// Tikhonov baselines of the paper's comparison (eq. 5, Fig. 5): E = (1-beta) E_P + beta E_R^T
// with E_R^T = ||Gamma v||^2 for v = u (the solution) or v = u - x (the displacement) and Gamma
// the identity, the gradient (first order) or the Laplacian (second order).
#include <string>
#include <vector>

#include "sqe/energy.h"
#include "sqe/stacked_norm.h"

namespace sqe {

enum class TikhonovOperator { identity, gradient, laplacian };

struct TikhonovRegularizer {
  TikhonovOperator op = TikhonovOperator::gradient;
  bool on_displacement = false;  // Gamma (u - x) instead of Gamma u
};

/// Names of the regularisers a deformation accepts: "energy-smoothness" (W_n, ours), "none",
/// "tikhonov-u1", "tikhonov-u2", "tikhonov-d1", "tikhonov-d2", "tikhonov-identity".
std::vector<std::string> regularizer_names();

/// Parses a "tikhonov-*" name; throws InvalidArgument for anything else (listing the names).
TikhonovRegularizer parse_tikhonov(const std::string& name);

/// The rows of E_R^T for `energy` (coupled or per-coordinate unknowns) on its rest mesh:
///   identity:  Gamma = I,                weights = lumped vertex areas (|V| rows per coordinate)
///   gradient:  Gamma = G (eq. 12),       weights = element areas (m|T| rows per coordinate)
///   laplacian: Gamma = M^-1 L (cotan),   weights = lumped vertex areas
/// target: 0 (on u) or Gamma x (on the displacement, x the rest positions); scale
/// beta / (1 - beta), so that minimising E_P + scale E_R^T minimises (1-beta) E_P + beta E_R^T.
/// Throws InvalidArgument for beta outside [0, 1).
ExtraRows tikhonov_rows(const Energy& energy, const TikhonovRegularizer& regularizer, double beta);

}  // namespace sqe
