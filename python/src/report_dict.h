#pragma once
// The report of a pipeline run as a dict with the keys of the program's JSON report (cli/report.cpp).
#include <pybind11/pybind11.h>

#include <vector>

#include "sqe/apps/deformation_metrics.h"
#include "sqe/local_global.h"
#include "sqe/mesh.h"

namespace sqe::python {

namespace py = pybind11;

/// E_P, E_R, E, flips, flipped (all of them), element_energy (numpy |T|), vertices, triangles,
/// iterations, converged, energy_history, solver, factorizations, pivot_ratio, threads, timings.
py::dict solve_report(const SolveSummary& solved, const Mesh& mesh, const std::vector<Index>& flipped);

/// {"min", "mean", "max"}.
py::dict summary_dict(const Summary& s);

}  // namespace sqe::python
