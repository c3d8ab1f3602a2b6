#include "report_dict.h"

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "arrays_out.h"
#include "sqe/parallelism.h"

namespace sqe::python {

py::dict summary_dict(const Summary& s) {
  py::dict d;
  d["min"] = s.min;
  d["mean"] = s.mean;
  d["max"] = s.max;
  return d;
}

py::dict beta_search_dict(const BetaSearchResult& search, const BetaSearchOptions& options) {
  py::list trials;
  for (const BetaTrial& t : search.trials) {
    py::dict trial;
    trial["beta"] = t.beta;
    trial["flips"] = t.flips;
    trial["max_distortion"] = t.max_distortion;
    trial["iterations"] = t.iterations;
    trial["converged"] = t.converged;
    trial["analyses"] = t.analyses;
    trial["factorizations"] = t.factorizations;
    trial["seconds"] = t.seconds;
    trials.append(trial);
  }
  py::dict d;
  d["outcome"] = to_string(search.outcome);
  d["beta"] = search.beta;
  d["distortion_metric"] = search.distortion_metric;
  d["analyses"] = search.analyses;
  d["factorizations"] = search.factorizations;
  d["seconds"] = search.seconds;
  d["beta_max"] = options.beta_max;
  d["tolerance"] = options.tolerance;
  d["trials"] = trials;
  return d;
}

py::dict solve_report(const SolveSummary& solved, const Mesh& mesh, const std::vector<Index>& flipped) {
  py::dict r;
  r["E_P"] = solved.result.integral_energy;
  r["E_R"] = solved.result.variation_energy;
  r["E"] = solved.result.energy;
  r["flips"] = flipped.size();
  r["flipped"] = index_vector_out(flipped);
  r["element_energy"] = solved.result.element_energy;
  r["vertices"] = mesh.vertex_count();
  r["triangles"] = mesh.element_count();
  r["iterations"] = solved.iterations;
  r["converged"] = solved.converged;
  r["energy_history"] = solved.energy_history;
  put_local_step_fields(r, solved);
  r["solver"] = solved.solver;
  r["factorizations"] = solved.factorizations;
  if (solved.pivot_ratio) r["pivot_ratio"] = *solved.pivot_ratio;
  if (solved.factor_entries) r["factor_entries"] = *solved.factor_entries;
  r["threads"] = active_thread_count();
  py::dict times;
  times["assembly"] = solved.times.assembly;
  times["factorization"] = solved.times.factorization;
  times["solve"] = solved.times.solve;
  r["timings"] = times;
  return r;
}

}  // namespace sqe::python
