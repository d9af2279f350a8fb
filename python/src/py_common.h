// What the bindings share: the take as Python holds it, and the rules at the boundary the
// command line keeps too: a Status becomes OSError for I/O, ValueError for the rest, with the
// message the command line prints after its "mocap <command>: " prefix; an argument is
// checked with the rule (and the words) of the matching flag; no output of a call may be one
// of its inputs (the file a take was read from included); a take's sizes and coordinates are
// held to take/limits.h before any work.
#pragma once

#include <pybind11/pybind11.h>

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "mocap/io/output_files.h"
#include "mocap/status.h"
#include "mocap/take/take.h"
#include "number_checks.h"
#include "output_plan.h"

namespace mocap::python {

namespace py = pybind11;

// A take and where it came from. Python holds it by shared_ptr, so that NumPy views of its
// tracks keep it alive.
struct PyTake {
  Take take;
  std::string path;                   // the file read ("" for a take built from arrays)
  std::vector<std::string> warnings;  // the reader's
  // The files the take was made from: the one read, or the input of the take a job (clean,
  // edit, resample) made it from. No output of a call on the take may resolve to one.
  std::vector<std::string> sources;
  // A BVH take's tracks as made (TrackHashes), so that writing it as BVH can tell a joint's
  // track changed since: a change the file cannot hold.
  std::vector<size_t> joint_hashes;
};
using TakePtr = std::shared_ptr<PyTake>;

// A take made by a job from `from`: no path of its own, `from`'s sources.
TakePtr Derived(Take take, const PyTake& from);
// For a take with a BVH record: a hash of each track's positions, bit for bit; else none.
std::vector<size_t> TrackHashes(const Take& take);

// Throws the Python exception for a failed status: OSError for kIoError, else ValueError.
[[noreturn]] void Raise(const Status& status, const std::string& text);
// Raises when `status` fails, with ToString() (the code's name first, as the tool prints a
// read error) or message() only.
inline void Check(const Status& status, bool with_code = false) {
  if (!status.ok()) Raise(status, with_code ? status.ToString() : status.message());
}
// Throws ValueError with `text`.
[[noreturn]] void RaiseValue(const std::string& text);

// Text for Python: bytes that are not UTF-8 (a path, a label read from a file) shown as
// \xNN escapes, so that a message can always be made and printed.
std::string Printable(const std::string& text);
// A file path or label as Python's str for it (os.fsdecode: undecodable bytes as lone
// surrogates, so that the str gives the same bytes back).
py::str FsStr(const std::string& bytes);
// A str (os.fsencode) or bytes as the bytes it stands for; TypeError naming `what` else.
std::string FsBytes(const py::handle& obj, const char* what);

// Issues a Python UserWarning for each line (the tool prints them as "warning: ...").
void Warn(const std::vector<std::string>& lines);

// ValueError "<name>: <the flag's message>" unless `value` passes the rule the command line
// checks the matching flag with (number_checks.h).
void CheckArg(const char* name, double value, tool::NumberRule rule);
// The same for a whole number.
void CheckIntArg(const char* name, int64_t value, tool::NumberRule rule);
// ValueError "<name>: Value N not in range LO to HI" (the command line's message for the
// same flag) unless lo <= value <= hi.
void CheckIntInRange(const char* name, int64_t value, int64_t lo, int64_t hi);
inline void CheckArg(const char* name, const std::optional<double>& value, tool::NumberRule rule) {
  if (value) CheckArg(name, *value, rule);
}

// A take fit to work on: Take::Validate, and every coordinate within kMaxCoordinateMm (as
// the readers hold files to it; a writable view may have changed it since). ValueError.
void CheckTake(const PyTake& t);

// Records a take file read, so that no call of this process writes over it (PlanOutputs).
void RememberRead(const std::string& path);

// The outputs of one call checked as the command line checks them (output_plan.h), the
// take's sources, every take file read in this process and `inputs` among the inputs: OSError with
// the tool's message when an output resolves to an input, is not a regular file, or cannot be
// written.
void PlanOutputs(OutputFiles* files, const PyTake& t, std::vector<tool::PathRole> inputs,
                 const std::vector<tool::PathRole>& outputs,
                 const std::vector<tool::PathRole>& folders = {});

void BindTake(py::module_& m);
void BindFit(py::module_& m);
void BindJobs(py::module_& m);

}  // namespace mocap::python
