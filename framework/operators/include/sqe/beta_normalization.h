#pragma once
// The normalisations of the smoothing norm's B (SmoothingNormOptions, PiecewiseLinearSmoothingNormOptions).

namespace sqe {

/// How B is normalised (docs/smoothing-norm.md, "beta and the mesh"):
///   paper     B_e = |e|, the paper's eq. 9 in the mesh's own units;
///   scale     B_e = |e| h, h the mean edge length: beta means the same on a scaled copy of a mesh,
///             but E_R still shrinks like h under refinement;
///   gradient  B_e = |e| / |c_l - c_r| L^2, the jump penalty of a two-point gradient across the
///             facet (c the element centroids), so that beta E_R approximates beta L^2 times the
///             integral of |grad r|^2, with L^2 = (total measure of the mesh)^(2/d) (the mesh's area
///             for triangles, volume^(2/3) for tets): the same beta on a scaled copy, and nearly
///             the same on a finer or a differently graded mesh of the shape (exact on regular
///             grids; bench_beta_normalization measures the rest). beta / (1 - beta) = (l / L)^2,
///             l the length over which the residual is smoothed: typical betas are much smaller
///             than the paper's (0.003 to 0.01 does on a mesh of about 500 triangles what the
///             paper's 0.2 to 0.4 does).
/// The name table is NameTable<BetaNormalization> in sqe/apps/option_names.h.
enum class BetaNormalization { paper, scale, gradient };

}  // namespace sqe
