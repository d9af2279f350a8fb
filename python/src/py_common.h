// What the bindings share: the take as Python holds it, and the one rule for errors (a
// Status becomes OSError for I/O, ValueError for the rest, with the message the command
// line prints after its "mocap <command>: " prefix).
#pragma once

#include <pybind11/pybind11.h>

#include <memory>
#include <string>
#include <vector>

#include "mocap/status.h"
#include "mocap/take/take.h"

namespace mocap::python {

namespace py = pybind11;

// A take and where it came from. Python holds it by shared_ptr, so that NumPy views of its
// tracks keep it alive.
struct PyTake {
  Take take;
  std::string path;                   // the file read ("" for a take built from arrays)
  std::vector<std::string> warnings;  // the reader's
};
using TakePtr = std::shared_ptr<PyTake>;

// Throws the Python exception for a failed status: OSError for kIoError, else ValueError.
[[noreturn]] void Raise(const Status& status, const std::string& text);
// Raises when `status` fails, with ToString() (the code's name first, as the tool prints a
// read error) or message() only.
inline void Check(const Status& status, bool with_code = false) {
  if (!status.ok()) Raise(status, with_code ? status.ToString() : status.message());
}

// Issues a Python UserWarning for each line (the tool prints them as "warning: ...").
void Warn(const std::vector<std::string>& lines);

void BindTake(py::module_& m);
void BindFit(py::module_& m);
void BindJobs(py::module_& m);

}  // namespace mocap::python
