// The boundary rules of py_common.h: errors, text, argument checks, takes and outputs.
#include "py_common.h"

#include <algorithm>
#include <filesystem>
#include <functional>
#include <string_view>

#include "mocap/io/take_bounds.h"
#include "mocap/io/take_file.h"

namespace mocap::python {

TakePtr Derived(Take take, const PyTake& from) {
  auto t = std::make_shared<PyTake>();
  t->take = std::move(take);
  t->sources = from.sources;
  t->joint_hashes = TrackHashes(t->take);
  return t;
}

std::vector<size_t> TrackHashes(const Take& take) {
  std::vector<size_t> h;
  if (!take.bvh) return h;
  for (const Track& track : take.tracks) {
    const auto* bytes = reinterpret_cast<const char*>(track.positions_mm.data());
    h.push_back(std::hash<std::string_view>{}(
        std::string_view(bytes, sizeof(double) * static_cast<size_t>(track.positions_mm.size()))));
  }
  return h;
}

std::string Printable(const std::string& text) {
  PyObject* s =
      PyUnicode_DecodeUTF8(text.data(), static_cast<Py_ssize_t>(text.size()), "backslashreplace");
  if (s == nullptr) {
    PyErr_Clear();
    return "(a message that cannot be shown)";
  }
  return py::reinterpret_steal<py::str>(s).cast<std::string>();
}

py::str FsStr(const std::string& bytes) {
  PyObject* s =
      PyUnicode_DecodeFSDefaultAndSize(bytes.data(), static_cast<Py_ssize_t>(bytes.size()));
  if (s == nullptr) throw py::error_already_set();
  return py::reinterpret_steal<py::str>(s);
}

std::string FsBytes(const py::handle& obj, const char* what) {
  if (!py::isinstance<py::str>(obj) && !py::isinstance<py::bytes>(obj) &&
      !py::hasattr(obj, "__fspath__")) {
    throw py::type_error(std::string(what) + ": expected a str, bytes or path, not " +
                         py::str(py::type::of(obj).attr("__name__")).cast<std::string>());
  }
  const py::object b = py::module_::import("os").attr("fsencode")(obj);
  return b.cast<std::string>();
}

void Raise(const Status& status, const std::string& text) {
  const py::str message(Printable(text));
  PyErr_SetObject(status.code() == ErrorCode::kIoError ? PyExc_OSError : PyExc_ValueError,
                  message.ptr());
  throw py::error_already_set();
}

void RaiseValue(const std::string& text) { Raise(Status(ErrorCode::kInvalidArgument, text), text); }

void Warn(const std::vector<std::string>& lines) {
  for (const std::string& line : lines) {
    if (PyErr_WarnEx(PyExc_UserWarning, Printable(line).c_str(), 2) != 0)
      throw py::error_already_set();
  }
}

void CheckArg(const char* name, double value, tool::NumberRule rule) {
  // The number as Python writes it ("nan", "inf", "-1.0", "1e+300"), which the flag's
  // check reads as the command line reads its text.
  const std::string text = py::repr(py::float_(value)).cast<std::string>();
  const std::string error = tool::CheckNumberText(rule, text);
  if (!error.empty()) RaiseValue(std::string(name) + ": " + error);
}

void CheckIntArg(const char* name, int64_t value, tool::NumberRule rule) {
  const std::string error = tool::CheckNumberText(rule, std::to_string(value));
  if (!error.empty()) RaiseValue(std::string(name) + ": " + error);
}

void CheckIntInRange(const char* name, int64_t value, int64_t lo, int64_t hi) {
  if (value >= lo && value <= hi) return;
  RaiseValue(std::string(name) + ": Value " + std::to_string(value) + " not in range " +
             std::to_string(lo) + " to " + std::to_string(hi));
}

void CheckTake(const PyTake& t) {
  Check(CheckTakeCoordinates(t.take, t.path.empty() ? "the take" : t.path));
  Check(t.take.Validate());
}

namespace {

// Every take file this process read (absolute paths, as the current folder may change). The
// GIL guards it: it is only touched with the GIL held.
std::vector<std::string>& FilesRead() {
  static std::vector<std::string> files;
  return files;
}

}  // namespace

void RememberRead(const std::string& path) {
  std::error_code ec;
  const std::string absolute = std::filesystem::absolute(path, ec).lexically_normal().string();
  std::vector<std::string>& files = FilesRead();
  if (!ec && std::find(files.begin(), files.end(), absolute) == files.end())
    files.push_back(absolute);
}

void PlanOutputs(OutputFiles* files, const PyTake& t, std::vector<tool::PathRole> inputs,
                 const std::vector<tool::PathRole>& outputs,
                 const std::vector<tool::PathRole>& folders) {
  // A source gone since it was read cannot be written over; one still there is an input,
  // and so is every other take file read in this session (a raw take is raw to every call).
  for (const std::string& s : t.sources) {
    if (CheckInputFile(s).ok()) inputs.push_back({s, "the input take"});
  }
  for (const std::string& s : FilesRead()) {
    if (CheckInputFile(s).ok()) inputs.push_back({s, "a take read in this session,"});
  }
  const Status s = tool::PlanOutputs(files, inputs, outputs, folders);
  if (!s.ok()) Raise(Status(ErrorCode::kIoError, s.message()), s.message());
}

}  // namespace mocap::python
