#pragma once
// The parts of the module, one binding function per source file (module.cpp calls them in order).
#include <pybind11/pybind11.h>

namespace sqe::python {

namespace py = pybind11;

/// sqe.Error and its subclasses, and the translation of sqe's C++ exceptions to them.
void bind_errors(py::module_& m);
/// read_mesh, write_mesh.
void bind_mesh_io(py::module_& m);
/// deform, parametrize: the program's pipelines.
void bind_pipelines(py::module_& m);
/// SmoothingNorm.
void bind_norm(py::module_& m);
/// QuadraticProblem, ArrayEnergy, Minimizer.
void bind_minimizers(py::module_& m);
/// builtin_energy: a registered energy as an ArrayEnergy (after bind_minimizers).
void bind_builtin_energy(py::module_& m);
/// Problem: a deformation problem kept between calls.
void bind_problems(py::module_& m);
/// flow: continuous deformation along handle paths.
void bind_flow(py::module_& m);
/// read_handles, select: handle files and region specs.
void bind_handles(py::module_& m);
/// render, render_panels, write_gltf (built with sqe::render).
void bind_render(py::module_& m);
/// planar_grid, tet_box, torus, uv_sphere, curved_patch.
void bind_generators(py::module_& m);

}  // namespace sqe::python
