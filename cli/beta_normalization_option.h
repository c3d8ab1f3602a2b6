#pragma once
// --beta-normalization NAME and its alias --scale-invariant (= --beta-normalization scale).
#include <string>

#include "sqe/apps/option_names.h"
#include "sqe/errors.h"

namespace sqe::cli {

inline constexpr const char* kBetaNormalizationHelp =
    "normalisation of the smoothing norm's B: paper (eq. 9 as is, the default), scale (times the mean edge length: "
    "beta free of the mesh's units), gradient (|e| / centroid distance times the shape's area, a discrete integral of "
    "|grad r|^2: beta free of the units and much less dependent on the resolution and grading; smaller betas)";

/// The normalisation `name` (empty: not given) and `scale_invariant` select: `name`, or scale when
/// only --scale-invariant is given, or paper. Throws InvalidArgument for an unknown name (listing
/// the known ones) or for --scale-invariant with a name other than scale.
inline BetaNormalization resolve_beta_normalization(const std::string& name, bool scale_invariant) {
  if (name.empty()) return scale_invariant ? BetaNormalization::scale : BetaNormalization::paper;
  const BetaNormalization normalization = parse_name<BetaNormalization>(name);
  if (scale_invariant && normalization != BetaNormalization::scale)
    throw InvalidArgument("--scale-invariant means --beta-normalization scale; it cannot be combined with "
                          "--beta-normalization " + name);
  return normalization;
}

}  // namespace sqe::cli
