// mocap.Take and mocap.read: a take's tracks as NumPy arrays, its file read and written as
// the tool reads and writes it, and `mocap info --json` as a dict.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cmath>
#include <limits>
#include <optional>

#include "json_text.h"
#include "mocap/io/output_files.h"
#include "mocap/io/take_file.h"
#include "py_common.h"
#include "take_info.h"

namespace mocap::python {

void Raise(const Status& status, const std::string& text) {
  if (status.code() == ErrorCode::kIoError) {
    PyErr_SetString(PyExc_OSError, text.c_str());
  } else {
    PyErr_SetString(PyExc_ValueError, text.c_str());
  }
  throw py::error_already_set();
}

void Warn(const std::vector<std::string>& lines) {
  for (const std::string& line : lines) {
    if (PyErr_WarnEx(PyExc_UserWarning, line.c_str(), 2) != 0) throw py::error_already_set();
  }
}

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

ReadTakeOptions ReadOptions(const std::optional<std::string>& units,
                            const std::optional<double>& bvh_unit_mm) {
  ReadTakeOptions options;
  if (units) {
    options.csv_units = ParseCsvUnits(*units);
    if (!options.csv_units) {
      Raise(Status(ErrorCode::kInvalidArgument,
                   "units: '" + *units + "' is not a unit: expected m, cm or mm"),
            "units: '" + *units + "' is not a unit: expected m, cm or mm");
    }
  }
  options.bvh_unit_mm = bvh_unit_mm;
  Check(options.Validate());
  return options;
}

TakePtr Read(const std::string& path, const std::optional<std::string>& units,
             const std::optional<double>& bvh_unit_mm) {
  const ReadTakeOptions options = ReadOptions(units, bvh_unit_mm);
  // As every command checks its input first: a missing file, a folder, a FIFO or a device
  // is refused with the same message.
  if (Result<FileIdentity> id = CheckInputFile(path); !id.ok()) Check(id.status());
  std::optional<Result<TakeRead>> read;
  {
    py::gil_scoped_release release;
    read.emplace(ReadTake(path, options));
  }
  Check(read->status(), /*with_code=*/true);
  auto t = std::make_shared<PyTake>();
  t->take = std::move(read->value().take);
  t->warnings = std::move(read->value().warnings);
  t->path = path;
  Warn(t->warnings);
  return t;
}

int64_t TrackIndex(const PyTake& t, const py::object& key) {
  const int64_t n = static_cast<int64_t>(t.take.tracks.size());
  if (py::isinstance<py::str>(key)) {
    const std::string name = key.cast<std::string>();
    for (int64_t i = 0; i < n; ++i)
      if (t.take.tracks[static_cast<size_t>(i)].name == name) return i;
    throw py::key_error("no track named '" + name + "'");
  }
  int64_t i = key.cast<int64_t>();
  if (i < 0) i += n;
  if (i < 0 || i >= n) throw py::index_error("track index out of range");
  return i;
}

// (frames, tracks, 3), a copy: each track is its own #frames by 3 Eigen matrix.
py::array_t<double> Positions(const PyTake& t) {
  const Take& take = t.take;
  const int64_t frames = take.FrameCount(), n = static_cast<int64_t>(take.tracks.size());
  py::array_t<double> a({frames, n, int64_t{3}});
  auto v = a.mutable_unchecked<3>();
  for (int64_t k = 0; k < n; ++k) {
    const Eigen::MatrixX3d& p = take.tracks[static_cast<size_t>(k)].positions_mm;
    for (int64_t i = 0; i < frames; ++i)
      for (int c = 0; c < 3; ++c) v(i, k, c) = p(i, c);
  }
  a.attr("flags").attr("writeable") = false;
  return a;
}

void SetPositions(PyTake& t, const py::array_t<double, py::array::forcecast>& a) {
  Take& take = t.take;
  const int64_t frames = take.FrameCount(), n = static_cast<int64_t>(take.tracks.size());
  if (a.ndim() != 3 || a.shape(0) != frames || a.shape(1) != n || a.shape(2) != 3) {
    throw py::value_error("positions: expected an array of shape (" + std::to_string(frames) +
                          ", " + std::to_string(n) + ", 3)");
  }
  auto v = a.unchecked<3>();
  for (int64_t k = 0; k < n; ++k) {
    Eigen::MatrixX3d& p = take.tracks[static_cast<size_t>(k)].positions_mm;
    for (int64_t i = 0; i < frames; ++i)
      for (int c = 0; c < 3; ++c) p(i, c) = v(i, k, c);
  }
}

py::array_t<double> Residuals(const PyTake& t) {
  const Take& take = t.take;
  const int64_t frames = take.FrameCount(), n = static_cast<int64_t>(take.tracks.size());
  py::array_t<double> a({frames, n});
  auto v = a.mutable_unchecked<2>();
  for (int64_t k = 0; k < n; ++k) {
    const Eigen::VectorXd& r = take.tracks[static_cast<size_t>(k)].residuals;
    for (int64_t i = 0; i < frames; ++i) v(i, k) = r.size() == frames ? r(i) : kNaN;
  }
  a.attr("flags").attr("writeable") = false;
  return a;
}

// A view of one track's positions: (frames, 3), strides (8, 8 * frames) over the Eigen
// matrix's column-major storage; it keeps the take alive.
py::array_t<double> MarkerView(const TakePtr& t, const py::object& key) {
  Track& track = t->take.tracks[static_cast<size_t>(TrackIndex(*t, key))];
  const int64_t rows = track.positions_mm.rows();
  const auto d = static_cast<py::ssize_t>(sizeof(double));
  return py::array_t<double>({rows, int64_t{3}}, {d, d * rows}, track.positions_mm.data(),
                             py::cast(t));
}

py::object ResidualView(const TakePtr& t, const py::object& key) {
  Track& track = t->take.tracks[static_cast<size_t>(TrackIndex(*t, key))];
  if (track.residuals.size() == 0) return py::none();
  const auto d = static_cast<py::ssize_t>(sizeof(double));
  return py::array_t<double>({static_cast<int64_t>(track.residuals.size())}, {d},
                             track.residuals.data(), py::cast(t));
}

TakePtr FromArrays(const py::array_t<double, py::array::forcecast>& positions,
                   const std::vector<std::string>& names, double rate_hz, int64_t first_frame,
                   const std::optional<py::array_t<double, py::array::forcecast>>& residuals,
                   const std::optional<std::vector<std::string>>& kinds) {
  if (positions.ndim() != 3 || positions.shape(2) != 3)
    throw py::value_error("positions: expected an array of shape (frames, markers, 3)");
  const int64_t frames = positions.shape(0), n = positions.shape(1);
  if (static_cast<int64_t>(names.size()) != n) {
    throw py::value_error("names: " + std::to_string(names.size()) + " names for " +
                          std::to_string(n) + " tracks");
  }
  if (residuals &&
      (residuals->ndim() != 2 || residuals->shape(0) != frames || residuals->shape(1) != n))
    throw py::value_error("residuals: expected an array of shape (frames, markers)");
  if (kinds && static_cast<int64_t>(kinds->size()) != n)
    throw py::value_error("kinds: expected one kind per track");
  auto t = std::make_shared<PyTake>();
  Take& take = t->take;
  take.frame_rate_hz = rate_hz;
  take.first_frame = first_frame;
  auto p = positions.unchecked<3>();
  for (int64_t k = 0; k < n; ++k) {
    Track track;
    track.name = names[static_cast<size_t>(k)];
    if (kinds) {
      const std::optional<PointKind> kind = ParsePointKind((*kinds)[static_cast<size_t>(k)]);
      if (!kind)
        throw py::value_error("kinds: '" + (*kinds)[static_cast<size_t>(k)] +
                              "' is not a point kind (marker, angle, force, moment, "
                              "power, scalar, reaction, other)");
      track.kind = *kind;
    }
    track.positions_mm.resize(frames, 3);
    for (int64_t i = 0; i < frames; ++i)
      for (int c = 0; c < 3; ++c) track.positions_mm(i, c) = p(i, k, c);
    if (residuals) {
      auto r = residuals->unchecked<2>();
      track.residuals.resize(frames);
      for (int64_t i = 0; i < frames; ++i) track.residuals(i) = r(i, k);
    }
    take.tracks.push_back(std::move(track));
  }
  Check(take.Validate());
  return t;
}

void Write(const PyTake& t, const std::string& path) {
  std::vector<std::string> warnings;
  Status s;
  {
    py::gil_scoped_release release;
    s = WriteTake(t.take, path, &warnings);
  }
  for (std::string& w : warnings) w = path + ": " + w;
  Warn(warnings);
  Check(s, /*with_code=*/true);
}

std::string InfoText(const PyTake& t) {
  TakeRead read{t.take, t.warnings};
  return tool::DumpJson(tool::InfoJson(t.path, read, tool::DescribeTake(t.take)), 2);
}

std::vector<std::string> Names(const PyTake& t) {
  std::vector<std::string> names;
  for (const Track& track : t.take.tracks) names.push_back(track.name);
  return names;
}

}  // namespace

void BindTake(py::module_& m) {
  py::class_<PyTake, TakePtr> take(m, "Take", R"doc(
A capture take: tracks sampled at one frame rate, positions in mm, gaps as NaN.

Row i is frame ``first_frame + i`` at time ``(first_frame + i) / rate_hz`` s. Build one from
arrays with ``Take(positions, names, rate_hz, first_frame=0, residuals=None, kinds=None)``,
or read one with :func:`mocap.read`.)doc");
  take.def(py::init(&FromArrays), py::arg("positions"), py::arg("names"), py::arg("rate_hz"),
           py::arg("first_frame") = 0, py::arg("residuals") = py::none(),
           py::arg("kinds") = py::none(),
           "A take from a (frames, markers, 3) array in mm (NaN rows are gaps), one name per "
           "track, the frame rate in Hz, the first frame's index; residuals (frames, markers) "
           "in mm, negative for invalid samples; kinds: 'marker' (default), 'angle', ...");
  take.def_property(
      "rate_hz", [](const PyTake& t) { return t.take.frame_rate_hz; },
      [](PyTake& t, double r) { t.take.frame_rate_hz = r; }, "Frame rate (Hz).");
  take.def_property(
      "first_frame", [](const PyTake& t) { return t.take.first_frame; },
      [](PyTake& t, int64_t f) { t.take.first_frame = f; },
      "Index of row 0 on the take's clock (row i at (first_frame + i) / rate_hz s).");
  take.def_property_readonly(
      "frame_number_base", [](const PyTake& t) { return t.take.frame_number_base; },
      "The number the file gives the frame at time 0 (1 for C3D, TRC, BVH; 0 for CSV).");
  take.def_property_readonly(
      "format", [](const PyTake& t) { return t.take.source_format; },
      "The format read ('C3D', 'TRC', 'BVH', 'CSV', ...); '' for a take built from arrays.");
  take.def_property_readonly(
      "path", [](const PyTake& t) { return t.path; }, "The file read ('' when built).");
  take.def_property_readonly(
      "warnings", [](const PyTake& t) { return t.warnings; }, "The reader's warnings.");
  take.def_property_readonly(
      "frame_count", [](const PyTake& t) { return t.take.FrameCount(); }, "Rows.");
  take.def_property_readonly("names", &Names, "Every track's name, in order.");
  take.def_property_readonly(
      "kinds",
      [](const PyTake& t) {
        std::vector<std::string> kinds;
        for (const Track& track : t.take.tracks) kinds.push_back(PointKindName(track.kind));
        return kinds;
      },
      "Every track's kind: 'marker', or 'angle', 'force', 'moment', 'power', ... for the points "
      "that are not markers (carried through untouched).");
  take.def_property_readonly(
      "times",
      [](const PyTake& t) {
        py::array_t<double> a(t.take.FrameCount());
        auto v = a.mutable_unchecked<1>();
        for (int64_t i = 0; i < t.take.FrameCount(); ++i) v(i) = t.take.Time(i);
        return a;
      },
      "The frame times (s), one per row.");
  take.def_property("positions", &Positions, &SetPositions, R"doc(
(frames, tracks, 3) float64 array in mm, NaN in gaps.

A read-only copy: the take stores each track as its own (frames, 3) block, so one array over
all tracks cannot be a view. Assign a whole array of the same shape to change the take, or
use ``take.marker(name)``, a writable view of one track.)doc");
  take.def_property_readonly("residuals", &Residuals,
                             "(frames, tracks) float64 copy of the per-sample residuals (mm; "
                             "negative: invalid); NaN for a track without residuals.");
  take.def("marker", &MarkerView, py::arg("key"), R"doc(
A view (no copy) of one track's positions, (frames, 3) float64 in mm, by name or index.

Writing to it changes the take. The view keeps the take alive.)doc");
  take.def("marker_residuals", &ResidualView, py::arg("key"),
           "A view of one track's residuals (frames,), or None when it has none.");
  take.def(
      "_info_json", [](const PyTake& t) { return InfoText(t); },
      "The `mocap info --json` text (mocap.Take.info() parses it).");
  take.def("write", &Write, py::arg("path"), R"doc(
Writes the take in the format of the path's extension (.c3d, .trc, .bvh, .csv), atomically,
byte for byte as the tool writes the same take. Raises OSError (cannot write) or ValueError.)doc");
  take.def(
      "copy", [](const PyTake& t) { return std::make_shared<PyTake>(t); }, "A deep copy.");
  take.def("__len__", [](const PyTake& t) { return t.take.FrameCount(); });
  take.def("__repr__", [](const PyTake& t) {
    return "<mocap.Take " + (t.path.empty() ? std::string("(built)") : t.path) + ": " +
           std::to_string(t.take.tracks.size()) + " tracks, " +
           std::to_string(t.take.FrameCount()) + " frames at " +
           py::repr(py::float_(t.take.frame_rate_hz)).cast<std::string>() + " Hz>";
  });

  m.def("_read", &Read, py::arg("path"), py::arg("units") = py::none(),
        py::arg("bvh_unit_mm") = py::none());
}

}  // namespace mocap::python
