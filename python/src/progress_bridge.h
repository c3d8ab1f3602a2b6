#pragma once
// A Python `progress` callable as the library's ProgressCallback, for solves that run with the
// interpreter unlocked: every call takes the interpreter, checks for Ctrl-C, hands the step to
// `progress` as a dict and stops the solve on False, on KeyboardInterrupt or on an exception
// `progress` raises. The exception is kept and raised again once the solve has returned.
#include <pybind11/pybind11.h>

#include <optional>

#include "sqe/problem.h"

namespace sqe::python {

namespace py = pybind11;

class ProgressBridge {
 public:
  /// `progress`: None or a callable taking a dict (stage, step, steps, objective, seconds) and
  /// returning None/True to go on, False to stop.
  explicit ProgressBridge(py::object progress) : progress_(std::move(progress)) {}

  /// The callback to pass to a solve; it refers to this bridge, which must outlive the solve.
  ProgressCallback callback();
  /// Raises the Python exception a call met (KeyboardInterrupt, or progress's own), if any.
  void rethrow_if_raised();

 private:
  py::object progress_;
  std::optional<py::error_already_set> raised_;
};

/// {"stage", "step", "steps", "objective", "seconds"} of `p`.
py::dict progress_dict(const ProblemProgress& p);

}  // namespace sqe::python
