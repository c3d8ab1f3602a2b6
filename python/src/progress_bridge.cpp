#include "progress_bridge.h"

namespace sqe::python {

py::dict progress_dict(const ProblemProgress& p) {
  py::dict d;
  d["stage"] = p.stage;
  d["step"] = p.step;
  d["steps"] = p.steps;
  d["objective"] = p.objective;
  d["seconds"] = p.seconds;
  return d;
}

ProgressCallback ProgressBridge::callback() {
  return [this](const ProblemProgress& p) {
    py::gil_scoped_acquire locked;
    if (PyErr_CheckSignals() != 0) {
      raised_.emplace();
      return false;
    }
    if (progress_.is_none()) return true;
    try {
      const py::object answer = progress_(progress_dict(p));
      return answer.is_none() || answer.cast<bool>();
    } catch (py::error_already_set& e) {
      raised_.emplace(std::move(e));
      return false;
    } catch (const py::cast_error&) {
      PyErr_SetString(PyExc_TypeError, "progress must return None, True or False");
      raised_.emplace();
      return false;
    }
  };
}

void ProgressBridge::rethrow_if_raised() {
  if (raised_) {
    py::error_already_set e = std::move(*raised_);
    raised_.reset();
    throw e;
  }
}

}  // namespace sqe::python
