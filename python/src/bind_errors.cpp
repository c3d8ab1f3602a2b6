// sqe's exceptions as Python exceptions with the same messages. Each one also derives from the
// built-in a Python user expects: bad arguments and bad meshes or files are ValueErrors, a
// failed solve is a RuntimeError.
#include <exception>

#include "bindings.h"
#include "sqe/errors.h"

namespace sqe::python {

namespace {

PyObject* new_exception(py::module_& m, const char* name, PyObject* base, PyObject* builtin, const char* doc) {
  const std::string qualified = std::string("sqe.") + name;
  PyObject* bases = builtin ? PyTuple_Pack(2, base, builtin) : PyTuple_Pack(1, base);
  PyObject* type = PyErr_NewExceptionWithDoc(qualified.c_str(), doc, bases, nullptr);
  Py_DECREF(bases);
  if (!type) throw py::error_already_set();
  m.add_object(name, py::handle(type));  // the module keeps a reference: the type lives as long
  return type;
}

}  // namespace

void bind_errors(py::module_& m) {
  static PyObject* error = new_exception(m, "Error", PyExc_Exception, nullptr, "Base of every exception sqe raises.");
  static PyObject* invalid = new_exception(m, "InvalidArgument", error, PyExc_ValueError,
                                           "A bad argument: shape, dtype, range, conflicting constraints, unknown name.");
  static PyObject* parse = new_exception(m, "ParseError", error, PyExc_ValueError,
                                         "A file that cannot be read or parsed (the message names file and line).");
  static PyObject* mesh = new_exception(m, "MeshError", error, PyExc_ValueError,
                                        "A mesh sqe cannot work on: degenerate, non-manifold, not planar, ...");
  static PyObject* solver = new_exception(m, "SolverError", error, PyExc_RuntimeError,
                                          "A factorisation or solve that failed.");
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const sqe::InvalidArgument& e) {
      PyErr_SetString(invalid, e.what());
    } catch (const sqe::ParseError& e) {
      PyErr_SetString(parse, e.what());
    } catch (const sqe::MeshError& e) {
      PyErr_SetString(mesh, e.what());
    } catch (const sqe::SolverError& e) {
      PyErr_SetString(solver, e.what());
    } catch (const sqe::Error& e) {
      PyErr_SetString(error, e.what());
    }
  });
}

}  // namespace sqe::python
