#pragma once
// The element-quality rule every command that reads a mesh to deform or check it applies alike
// (`sqe check`, `sqe deform`): elements below --min-quality are refused as near-degenerate, and
// tetrahedra below kSliverQuality (slivers) are refused unless --allow-slivers, then warned about.
#include <string>

#include "run_options.h"
#include "sqe/mesh_validation.h"

namespace sqe::cli {

struct MeshQualityChoice {
  double min_quality = ValidationOptions{}.minimum_quality;  // near-degenerate below this
  bool allow_slivers = false;                                 // tets below kSliverQuality accepted
};

/// Declares --min-quality and --allow-slivers bound to `choice`.
void bind_mesh_quality_options(RunOptions& options, MeshQualityChoice& choice);

/// The validation `choice` asks for (minimum_quality; slivers are sliver_rule's).
/// Throws InvalidArgument unless 0 <= min_quality < 1.
ValidationOptions validation_options(const MeshQualityChoice& choice);

/// The qualities of a validated `mesh` read from `path`, with the slivers (tets of quality below
/// kSliverQuality; none for triangles) in `below`. Throws MeshError listing them ("PATH: 1
/// tetrahedron is a sliver ...; --allow-slivers accepts them") unless allowed; warns with the
/// same list when allowed.
QualitySummary sliver_rule(const Mesh& mesh, const std::string& path, const MeshQualityChoice& choice);

}  // namespace sqe::cli
