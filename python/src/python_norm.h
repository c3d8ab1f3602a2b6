#pragma once
// A SmoothingNorm with the mesh it was built on, shared by the Python objects that use it (the
// C++ problems and minimizers keep references: the shared pointer keeps them valid).
#include "sqe/smoothing_norm.h"

namespace sqe::python {

struct PythonNorm {
  PythonNorm(Mesh mesh, const SmoothingNormOptions& options);
  Mesh mesh;
  SmoothingNorm norm;
};

}  // namespace sqe::python
