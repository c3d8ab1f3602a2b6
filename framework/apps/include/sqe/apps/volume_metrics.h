#pragma once
// Quality measures of tetrahedral deformations: inverted tets, isometric / conformal distortion
// and volume change per tet, from the singular values of F_t = G_t U_t.
#include <vector>

#include "sqe/apps/deformation_metrics.h"
#include "sqe/mesh.h"

namespace sqe {

/// Per tet t of a deformation with singular values sigma_1 >= sigma_2 >= sigma_3 of F_t:
///   isometric  max(sigma_1, 1 / sigma_3)   (1 for a rigid motion),
///   conformal  sigma_1 / sigma_3           (1 for a similarity),
///   volume ratio  deformed / rest signed volume = det F_t (<= 0: inverted).
/// A degenerate image (sigma_3 = 0) gives +inf distortions. Summaries are volume-weighted.
struct VolumeQuality {
  std::vector<Index> inverted;            // tets whose signed volume, relative to the rest one, is <= 0
  Eigen::VectorXd isometric_per_element;  // |T|
  Eigen::VectorXd conformal_per_element;  // |T|
  Eigen::VectorXd volume_ratio;           // |T|
  Summary isometric;
  Summary conformal;
  Summary volume;                         // of volume_ratio: min, volume-weighted mean, max
};

/// The quality of `positions` (|V| x 3) as a deformation of the tet mesh `rest`. Throws
/// InvalidArgument for a non-tetrahedral mesh or wrong shapes.
VolumeQuality volume_quality(const Mesh& rest, const Eigen::MatrixXd& positions);

/// Tets whose deformed signed volume is <= 0 relative to the rest orientation.
std::vector<Index> inverted_tets(const Mesh& rest, const Eigen::MatrixXd& positions);

}  // namespace sqe
