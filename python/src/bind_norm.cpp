// sqe.SmoothingNorm: W_n = (1 - beta) A_n + beta D_n^T B_n D_n of sec. 4.1, its parts as
// scipy.sparse matrices.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "array_like.h"
#include "bindings.h"
#include "call_options.h"
#include "mesh_arrays.h"
#include "python_norm.h"
#include "sqe/errors.h"
#include "sqe/mesh_validation.h"

namespace sqe::python {

namespace {

SparseMatrix diagonal(const Eigen::VectorXd& d) {
  SparseMatrix m(d.size(), d.size());
  m.reserve(Eigen::VectorXi::Ones(d.size()));
  for (Eigen::Index i = 0; i < d.size(); ++i) m.insert(i, i) = d[i];
  m.makeCompressed();
  return m;
}

void check_rows(const PythonNorm& p, Eigen::Index rows, const char* what) {
  if (rows % p.norm.sites() != 0)
    throw InvalidArgument(std::string(what) + " must have n * T rows (T = " + std::to_string(p.norm.sites()) +
                          " elements), got " + std::to_string(rows));
}

}  // namespace

PythonNorm::PythonNorm(Mesh m, const SmoothingNormOptions& options) : mesh(std::move(m)), norm(mesh, options) {}

void bind_norm(py::module_& m) {
  py::class_<PythonNorm, std::shared_ptr<PythonNorm>>(m, "SmoothingNorm",
      "W_n of a triangle mesh (A: triangle areas, B: interior edge lengths) or tet mesh (A: volumes,\n"
      "B: interior face areas), sec. 4.1 of the paper: W_n = (1 - beta) A_n + beta D_n^T B_n D_n\n"
      "with A_n = A (x) I_n, B_n = B (x) I_n, D_n = D (x) I_n.")
      .def(py::init([](const ArrayLike& V, const ArrayLike& F, double beta, bool scale_invariant,
                       const OptionalArrayLike& facet_weights, const std::string& beta_normalization) {
             Mesh mesh = mesh_from_arrays(V, F, {3, 4});
             validate_mesh(mesh, "mesh");
             SmoothingNormOptions options = norm_of(beta, scale_invariant, beta_normalization);
             if (!facet_weights.is_none())
               options.facet_weights = real_matrix(py::module_::import("numpy").attr("reshape")(facet_weights, py::make_tuple(-1, 1)),
                                                   "facet_weights", "(Ei,)", -1, {1}).col(0);
             return std::make_shared<PythonNorm>(std::move(mesh), options);
           }),
           py::arg("V"), py::arg("F"), py::arg("beta") = 0.0, py::arg("scale_invariant") = false,
           py::arg("facet_weights") = py::none(), py::arg("beta_normalization") = "")
      .def_property_readonly("beta", [](const PythonNorm& p) { return p.norm.beta(); })
      .def_property_readonly("elements", [](const PythonNorm& p) { return p.norm.sites(); }, "T")
      .def_property_readonly("interior_facets", [](const PythonNorm& p) { return p.norm.difference_operator().rows(); },
                             "Ei: interior edges (triangles) or faces (tets)")
      .def_property_readonly("A", [](const PythonNorm& p) { return diagonal(p.norm.element_weights()); },
                             "diag(element areas or volumes): T x T, scipy.sparse")
      .def_property_readonly("B", [](const PythonNorm& p) { return diagonal(p.norm.facet_weights()); },
                             "diag(interior facet lengths or areas, times weights): Ei x Ei")
      .def_property_readonly("D", [](const PythonNorm& p) { return p.norm.difference_operator(); },
                             "jump operator: +1 at l(e), -1 at r(e), Ei x T")
      .def_property_readonly("element_weights", [](const PythonNorm& p) { return p.norm.element_weights(); })
      .def_property_readonly("facet_weights", [](const PythonNorm& p) { return p.norm.facet_weights(); })
      .def("difference_operator", [](const PythonNorm& p, int n) { return p.norm.difference_operator(n); },
           py::arg("n"), "D_n = D (x) I_n: rows n*e + a, columns n*t + a (n Ei x n T)")
      .def("matrix", [](const PythonNorm& p, int n) { return p.norm.matrix(n); }, py::arg("n"),
           "W_n: n T x n T, scipy.sparse (csc)")
      .def("normal_matrix", [](const PythonNorm& p, const RowMatrix& E) {
             check_rows(p, E.rows(), "E");
             return p.norm.normal_matrix(E);
           }, py::arg("E"),
           "E^T W_n E = (1-beta) E^T A_n E + beta (D_n E)^T B_n (D_n E) for E (n T x N, any scipy.sparse)")
      .def("squared_norm", [](const PythonNorm& p, const Eigen::MatrixXd& r) {
             check_rows(p, r.rows(), "r");
             return p.norm.squared_norm(r);
           }, py::arg("r"), "||r||^2_{W_n} for r: n T x m")
      .def("integral_part", [](const PythonNorm& p, const Eigen::MatrixXd& r) {
             check_rows(p, r.rows(), "r");
             return p.norm.integral_part(r);
           }, py::arg("r"), "E_P = ||r||^2_{A_n}")
      .def("variation_part", [](const PythonNorm& p, const Eigen::MatrixXd& r) {
             check_rows(p, r.rows(), "r");
             return p.norm.variation_part(r);
           }, py::arg("r"), "E_R = ||D_n r||^2_{B_n}");
}

}  // namespace sqe::python
