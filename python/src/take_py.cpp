// mocap.Take and mocap.read: a take's tracks as NumPy arrays, its file read and written as
// the tool reads and writes it, and `mocap info --json` as a dict.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <optional>
#include <string_view>

#include "json_text.h"
#include "mocap/io/bvh.h"
#include "mocap/io/output_files.h"
#include "mocap/io/take_bounds.h"
#include "mocap/io/take_file.h"
#include "mocap/take/labels.h"
#include "mocap/take/limits.h"
#include "py_common.h"
#include "take_info.h"

namespace mocap::python {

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

TakePtr Read(const py::object& path_obj, const std::optional<std::string>& units,
             const std::optional<double>& bvh_unit_mm, bool ignore_residuals) {
  const std::string path = FsBytes(path_obj, "path");
  ReadTakeOptions options = ReadOptions(units, bvh_unit_mm);
  options.ignore_residuals = ignore_residuals;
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
  t->sources = {path};
  RememberRead(path);
  t->joint_hashes = TrackHashes(t->take);
  Warn(t->warnings);
  return t;
}

int64_t TrackIndex(const PyTake& t, const py::object& key) {
  const int64_t n = static_cast<int64_t>(t.take.tracks.size());
  if (py::isinstance<py::str>(key) || py::isinstance<py::bytes>(key)) {
    const std::string name = FsBytes(key, "key");
    for (int64_t i = 0; i < n; ++i)
      if (t.take.tracks[static_cast<size_t>(i)].name == name) return i;
    throw py::key_error(Printable("no track named '" + name + "'"));
  }
  if (!PyIndex_Check(key.ptr()) || PyBool_Check(key.ptr()))
    throw py::type_error("key: expected a track name (str) or index (int), not " +
                         py::str(py::type::of(key).attr("__name__")).cast<std::string>());
  PyObject* as_int = PyNumber_Index(key.ptr());
  if (as_int == nullptr) throw py::error_already_set();  // TypeError (an array, ...)
  const py::int_ index = py::reinterpret_steal<py::int_>(as_int);
  int overflow = 0;
  long long i = PyLong_AsLongLongAndOverflow(index.ptr(), &overflow);
  if (overflow == 0 && i < 0) i += n;
  if (overflow != 0 || i < 0 || i >= n) {
    throw py::index_error("track index " +
                          py::str(static_cast<py::handle>(index)).cast<std::string>() +
                          " is out of range: the take has " + std::to_string(n) + " tracks");
  }
  return i;
}

// An array argument of the given shape, as float64: the shape is checked, and the take's
// size held to CheckTakeSize, before any copy is made (a broadcast array can stand for far
// more memory than it holds).
py::array_t<double> ArrayOfShape(const py::handle& obj, const char* what,
                                 const std::vector<int64_t>& shape, const char* expected) {
  const py::array a = py::array::ensure(obj);
  if (!a) throw py::type_error(std::string(what) + ": expected an array of numbers");
  bool ok = a.ndim() == static_cast<py::ssize_t>(shape.size());
  for (size_t d = 0; ok && d < shape.size(); ++d) ok = shape[d] < 0 || a.shape(d) == shape[d];
  if (!ok) {
    std::string got;
    for (py::ssize_t d = 0; d < a.ndim(); ++d) got += (d ? ", " : "") + std::to_string(a.shape(d));
    RaiseValue(std::string(what) + ": expected an array of shape " + expected + ", not (" + got +
               ")");
  }
  const double frames = a.ndim() > 0 ? static_cast<double>(a.shape(0)) : 0.0;
  const double tracks = a.ndim() > 1 ? static_cast<double>(a.shape(1)) : 1.0;
  Check(CheckTakeSize(frames, tracks, what));
  auto d = py::array_t<double, py::array::forcecast>::ensure(a);
  if (!d) throw py::type_error(std::string(what) + ": expected an array of numbers");
  return d;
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

void SetPositions(PyTake& t, const py::object& obj) {
  Take& take = t.take;
  const int64_t frames = take.FrameCount(), n = static_cast<int64_t>(take.tracks.size());
  const std::string shape =
      "(" + std::to_string(frames) + ", " + std::to_string(n) + ", 3), the take's";
  const py::array_t<double> a = ArrayOfShape(obj, "positions", {frames, n, 3}, shape.c_str());
  auto v = a.unchecked<3>();
  std::vector<Eigen::MatrixX3d> before;
  for (const Track& track : take.tracks) before.push_back(track.positions_mm);
  for (int64_t k = 0; k < n; ++k) {
    Eigen::MatrixX3d& p = take.tracks[static_cast<size_t>(k)].positions_mm;
    for (int64_t i = 0; i < frames; ++i)
      for (int c = 0; c < 3; ++c) p(i, c) = v(i, k, c);
  }
  // Held to the readers' bound; a refused array leaves the take as it was.
  if (Status s = CheckTakeCoordinates(take, "positions"); !s.ok()) {
    for (size_t k = 0; k < before.size(); ++k) take.tracks[k].positions_mm = std::move(before[k]);
    Check(s);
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

// A frame index held to kMaxFrameNumber (take/limits.h), as an edit's frames are: far past
// any take a machine could hold, and exact in the files' numbers.
int64_t FrameIndex(const py::handle& value, const char* what) {
  if (!PyIndex_Check(value.ptr()) || PyBool_Check(value.ptr()))
    throw py::type_error(std::string(what) + ": expected an int");
  PyObject* as_int = PyNumber_Index(value.ptr());
  if (as_int == nullptr) throw py::error_already_set();
  const py::int_ index = py::reinterpret_steal<py::int_>(as_int);
  int overflow = 0;
  const long long i = PyLong_AsLongLongAndOverflow(index.ptr(), &overflow);
  if (overflow != 0 || !(std::abs(static_cast<double>(i)) <= kMaxFrameNumber)) {
    RaiseValue(std::string(what) + ": " +
               py::str(static_cast<py::handle>(index)).cast<std::string>() +
               " is beyond +-1e12, the largest frame number a take may have");
  }
  return i;
}

std::vector<std::string> NameList(const py::object& names, const char* what) {
  if (py::isinstance<py::str>(names) || py::isinstance<py::bytes>(names) ||
      !py::isinstance<py::sequence>(names))
    throw py::type_error(std::string(what) + ": expected a list of names (str)");
  std::vector<std::string> out;
  for (const py::handle& name : py::reinterpret_borrow<py::sequence>(names)) {
    if (!py::isinstance<py::str>(name)) throw py::type_error(std::string(what) + ": expected str");
    out.push_back(FsBytes(name, what));
    if (out.back().empty())
      RaiseValue(std::string(what) + ": name " + std::to_string(out.size() - 1) + " is empty");
  }
  return out;
}

TakePtr FromArrays(const py::object& positions_obj, const py::object& names_obj, double rate_hz,
                   const py::object& first_frame_obj, const py::object& residuals_obj,
                   const std::optional<std::vector<std::string>>& kinds) {
  const py::array_t<double> positions =
      ArrayOfShape(positions_obj, "positions", {-1, -1, 3}, "(frames, markers, 3)");
  const int64_t frames = positions.shape(0), n = positions.shape(1);
  const std::vector<std::string> names = NameList(names_obj, "names");
  if (static_cast<int64_t>(names.size()) != n) {
    RaiseValue("names: " + std::to_string(names.size()) + " names for " + std::to_string(n) +
               " tracks");
  }
  std::optional<py::array_t<double>> residuals;
  if (!residuals_obj.is_none())
    residuals = ArrayOfShape(residuals_obj, "residuals", {frames, n}, "(frames, markers)");
  if (kinds && static_cast<int64_t>(kinds->size()) != n)
    RaiseValue("kinds: expected one kind per track");
  auto t = std::make_shared<PyTake>();
  Take& take = t->take;
  take.frame_rate_hz = rate_hz;
  take.first_frame = FrameIndex(first_frame_obj, "first_frame");
  Check(take.Validate());  // the rate, before the samples are copied
  auto p = positions.unchecked<3>();
  for (int64_t k = 0; k < n; ++k) {
    Track track;
    track.name = names[static_cast<size_t>(k)];
    if (kinds) {
      const std::optional<PointKind> kind = ParsePointKind((*kinds)[static_cast<size_t>(k)]);
      if (!kind)
        RaiseValue("kinds: '" + (*kinds)[static_cast<size_t>(k)] +
                   "' is not a point kind (marker, angle, force, moment, power, scalar, "
                   "reaction, other)");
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
  Check(CheckTakeCoordinates(take, "positions"));
  Check(take.Validate());
  // Names given twice follow a file's repeated labels (take/labels.h): each point its own
  // name, the given one kept as its label, and a warning.
  for (const RepeatedLabel& r : MakeNamesUnique(&take))
    t->warnings.push_back(RepeatedLabelWarning(r, ""));
  Warn(t->warnings);
  return t;
}

// A BVH file keeps the root's track (its translation) and the rotations; the other joints'
// tracks follow from them. A change to one of those would vanish in the file: refused.
void CheckBvhJointsKept(const PyTake& t, const std::string& path) {
  if (!t.take.bvh || FormatForPath(path) != TakeFormat::kBvh) return;
  const std::vector<size_t> now = TrackHashes(t.take);
  const std::vector<BvhJoint>& joints = t.take.bvh->joints;
  if (now.size() != t.joint_hashes.size() || joints.size() != now.size()) return;
  for (size_t j = 0; j < joints.size(); ++j) {
    if (joints[j].parent < 0 || now[j] == t.joint_hashes[j]) continue;
    RaiseValue(path + ": cannot write: the track of joint '" + joints[j].name +
               "' was changed, and a BVH file cannot hold that change: a BVH take's joint "
               "positions follow from its rotations (only a root's track, its translation, is "
               "written). Move a joint with `mocap edit IN.bvh --edits LIST -o OUT.bvh` "
               "(spatial_translate or reach, solved by IK; rotate), or write the take to a "
               "marker format (.c3d, .trc, .csv)");
  }
}

// As `mocap convert` writes: the output checked against the inputs first (the take's own
// file among them), then staged and renamed into place.
void Write(const PyTake& t, const py::object& path_obj) {
  const std::string path = FsBytes(path_obj, "path");
  OutputFiles files;
  PlanOutputs(&files, t, {}, {{path, "the output"}});
  CheckTake(t);
  CheckBvhJointsKept(t, path);
  std::vector<std::string> warnings;
  Status s;
  {
    py::gil_scoped_release release;
    Result<std::string> bytes = FormatTake(t.take, path, &warnings);
    s = bytes.ok() ? files.Stage(path, *bytes) : bytes.status();
    if (s.ok()) s = files.Commit();
  }
  for (std::string& w : warnings) w = path + ": " + w;
  Warn(warnings);
  Check(s, /*with_code=*/true);
}

std::string InfoText(const PyTake& t) {
  TakeRead read{t.take, t.warnings};
  return tool::DumpJson(tool::InfoJson(t.path, read, tool::DescribeTake(t.take)), 2);
}

// As os.fsdecode gives them: a label of bytes that are not UTF-8 comes back as the same
// bytes when it is passed to marker().
py::list Names(const PyTake& t) {
  py::list names;
  for (const Track& track : t.take.tracks) names.append(FsStr(track.name));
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
      [](PyTake& t, double r) {
        // Held to the rule a take's constructor holds it to (Take::Validate).
        const double before = t.take.frame_rate_hz;
        t.take.frame_rate_hz = r;
        if (Status s = t.take.Validate(); !s.ok()) {
          t.take.frame_rate_hz = before;
          Raise(s, "rate_hz: " + s.message());
        }
      },
      "Frame rate (Hz).");
  take.def_property(
      "first_frame", [](const PyTake& t) { return t.take.first_frame; },
      [](PyTake& t, const py::object& f) { t.take.first_frame = FrameIndex(f, "first_frame"); },
      "Index of row 0 on the take's clock (row i at (first_frame + i) / rate_hz s).");
  take.def_property_readonly(
      "frame_number_base", [](const PyTake& t) { return t.take.frame_number_base; },
      "The number the file gives the frame at time 0 (1 for C3D, TRC, BVH; 0 for CSV).");
  take.def_property_readonly(
      "format", [](const PyTake& t) { return t.take.source_format; },
      "The format read ('C3D', 'TRC', 'BVH', 'CSV', ...); '' for a take built from arrays.");
  take.def_property_readonly(
      "path", [](const PyTake& t) { return FsStr(t.path); }, "The file read ('' when built).");
  take.def_property_readonly(
      "warnings",
      [](const PyTake& t) {
        std::vector<std::string> w;
        for (const std::string& line : t.warnings) w.push_back(Printable(line));
        return w;
      },
      "The reader's warnings.");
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
    return "<mocap.Take " + (t.path.empty() ? std::string("(built)") : Printable(t.path)) + ": " +
           std::to_string(t.take.tracks.size()) + " tracks, " +
           std::to_string(t.take.FrameCount()) + " frames at " +
           py::repr(py::float_(t.take.frame_rate_hz)).cast<std::string>() + " Hz>";
  });

  m.def("_read", &Read, py::arg("path"), py::arg("units") = py::none(),
        py::arg("bvh_unit_mm") = py::none(), py::arg("ignore_residuals") = false);
}

}  // namespace mocap::python
