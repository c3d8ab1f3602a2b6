#include "mesh_quality_options.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "sqe/errors.h"

namespace sqe::cli {

void bind_mesh_quality_options(RunOptions& o, MeshQualityChoice& choice) {
  o.add("min-quality", choice.min_quality,
        "elements of shape quality below this are refused as near-degenerate (1: equilateral)");
  o.add_flag("allow-slivers", choice.allow_slivers,
             fmt::format("accept tetrahedra of quality below {:g} (slivers; reported all the same)", kSliverQuality));
}

ValidationOptions validation_options(const MeshQualityChoice& choice) {
  if (!(choice.min_quality >= 0.0 && choice.min_quality < 1.0))
    throw InvalidArgument(fmt::format("--min-quality must be in [0, 1), got {}", choice.min_quality));
  ValidationOptions validation;
  validation.minimum_quality = choice.min_quality;
  return validation;
}

QualitySummary sliver_rule(const Mesh& mesh, const std::string& path, const MeshQualityChoice& choice) {
  const QualitySummary quality = summarize_quality(mesh, mesh.is_tetrahedral() ? kSliverQuality : 0.0);
  if (quality.below.empty()) return quality;
  if (!choice.allow_slivers) throw MeshError(path + ": " + quality.describe_below() + "; --allow-slivers accepts them");
  spdlog::warn("{}: {} (accepted: --allow-slivers)", path, quality.describe_below());
  return quality;
}

}  // namespace sqe::cli
