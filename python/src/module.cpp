// `import sqe` (sqe/__init__.py re-exports this extension, sqe._sqe): the library's pipelines,
// norms and solvers on numpy arrays.
#include "bindings.h"
#include "sqe/backends.h"  // registers the built-in solvers
#include "sqe/version.h"

PYBIND11_MODULE(_sqe, m) {
  m.doc() = "Smoothed quadratic energies on meshes: deformation, parametrisation, smoothing norms and "
            "quadratic problems on numpy arrays (scipy.sparse for sparse matrices).";
  m.attr("__version__") = SQE_VERSION_STRING;
  sqe::register_builtin_solvers();
  sqe::python::bind_errors(m);
  sqe::python::bind_mesh_io(m);
  sqe::python::bind_pipelines(m);
  sqe::python::bind_problems(m);
  sqe::python::bind_flow(m);
  sqe::python::bind_handles(m);
#ifdef SQE_PYTHON_WITH_RENDER
  sqe::python::bind_render(m);
#endif
  sqe::python::bind_norm(m);
  sqe::python::bind_minimizers(m);
  sqe::python::bind_builtin_energy(m);  // returns the ArrayEnergy bound just above
  sqe::python::bind_generators(m);
}
