#pragma once
// Quality measures of planar deformations.
#include <vector>

#include "sqe/mesh.h"

namespace sqe {

/// Triangles whose deformed signed area is non-positive relative to the orientation of the rest
/// triangle (sign(rest area) * deformed area <= 0). `positions`: |V| x 2.
std::vector<Index> flipped_triangles(const Mesh& rest, const Eigen::MatrixXd& positions);

/// Surface triangles whose deformed normal turns against the rest normal (dot <= 0).
/// positions: |V| x 3.
std::vector<Index> surface_flipped_triangles(const Mesh& rest, const Eigen::MatrixXd& positions);

/// min, area-weighted mean and max of a per-element quantity.
struct Summary {
  double min = 0, mean = 0, max = 0;
};

/// Distortion of a planar map from the singular values sigma1 >= sigma2 of each deformation
/// gradient: conformal sigma1 / sigma2 (1 for a similarity), isometric max(sigma1, 1 / sigma2)
/// (1 for a rigid motion). Degenerate images give +inf.
struct PlanarDistortion {
  Summary conformal;
  Summary isometric;
  Eigen::VectorXd conformal_per_element;  // |T|
  Eigen::VectorXd isometric_per_element;  // |T|
};
PlanarDistortion planar_distortion(const Mesh& rest, const Eigen::MatrixXd& positions);

/// The same measures for a map of a surface in 3D (|V| x 3 positions): the singular values of
/// each triangle's deformation gradient from its rest plane to its deformed plane (3 x 2 in
/// orthonormal frames; a flipped triangle is not told apart here: see
/// surface_flipped_triangles). Degenerate images give +inf.
PlanarDistortion surface_distortion(const Mesh& rest, const Eigen::MatrixXd& positions);

/// Summary of `values` weighted by `weights` (both |T|).
Summary summarize(const Eigen::VectorXd& values, const Eigen::VectorXd& weights);

}  // namespace sqe
