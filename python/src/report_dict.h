#pragma once
// The report of a pipeline run as a dict with the keys of the program's JSON report (cli/report.cpp).
#include <pybind11/pybind11.h>

#include <vector>

#include "sqe/apps/beta_search.h"
#include "sqe/apps/deformation_metrics.h"
#include "sqe/local_global.h"
#include "sqe/mesh.h"

namespace sqe::python {

namespace py = pybind11;

/// E_P, E_R, E, flips, flipped (all of them), element_energy (numpy |T|), vertices, triangles,
/// iterations, converged, energy_history, solver, factorizations, pivot_ratio, threads, timings.
py::dict solve_report(const SolveSummary& solved, const Mesh& mesh, const std::vector<Index>& flipped);

/// The report's "beta_search" of beta="auto", as the program writes it: outcome, beta,
/// distortion_metric, analyses, factorizations, seconds, beta_max, tolerance, trials (beta, flips,
/// max_distortion, iterations, converged, analyses, factorizations, seconds).
py::dict beta_search_dict(const BetaSearchResult& search, const BetaSearchOptions& options);

/// {"min", "mean", "max"}.
py::dict summary_dict(const Summary& s);

}  // namespace sqe::python
