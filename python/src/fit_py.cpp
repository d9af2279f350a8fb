// mocap.fit: every marker (or those named) fitted as `mocap fit` fits it, as MarkerFit
// objects (the figures of the fit, its pieces as Motion objects with vectorised P(t) and
// V(t)), and the `mocap fit` JSON.
#include <fmt/core.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "fit_json.h"
#include "fit_markers.h"
#include "json_text.h"
#include "mocap/fit/fit.h"
#include "mocap/motion/resample.h"
#include "number_checks.h"
#include "point_kinds.h"
#include "py_common.h"

namespace mocap::python {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// One piece of a marker's fit: the motion over the rows it covers.
struct PyMotion {
  Motion motion;
  int64_t first_frame = 0, last_frame = 0;  // as the file numbers them
};

struct PyMarkerFit {
  std::string name;
  TrackFit fit;
  int64_t base = 0;  // the file's number of row 0
  std::vector<PyMotion> pieces;
};

// What `mocap fit`'s JSON says of the take, without the markers: they are written into it
// only when the JSON is asked for (FitText), not on every fit.
struct FitHeader {
  nlohmann::ordered_json json;
  std::vector<std::string> warnings;  // the fit's, as `mocap fit` prints them
};

// `mocap fit`'s warning for a marker whose motion misses samples, and for a tolerance
// finer than the jitter allows (its text, without the "mocap fit: warning: " prefix).
void WarnOfMisses(const Track& track, const TrackFit& fit, const FitOptions& options,
                  std::vector<std::string>* warnings) {
  if (fit.low_tolerance) {
    warnings->push_back(fmt::format(
        "marker '{}': the tolerance {:.3g} mm is below {:.3g} noise sigmas ({:.3g} mm), finer "
        "than the jitter allows: Q and S keep their rules between samples instead of chasing "
        "the noise; {} of {} samples are further than the tolerance from P(t) (at most {:.3g} "
        "mm)",
        track.name, fit.tolerance_mm, options.low_tolerance_sigmas, fit.low_tolerance_mm,
        fit.space_time_misses, track.ValidCount() - static_cast<int64_t>(fit.outliers.size()),
        fit.max_space_time_error_mm));
  } else if (fit.space_time_misses > 0) {
    warnings->push_back(fmt::format(
        "marker '{}': {} samples are further than the tolerance {:.3g} mm from P(t) (at most "
        "{:.3g} mm)",
        track.name, fit.space_time_misses, fit.tolerance_mm, fit.max_space_time_error_mm));
  }
}

// Times as a flat array of float64 (any shape), and the shape P(t) and V(t) come back in.
struct Times {
  py::array_t<double, py::array::c_style | py::array::forcecast> t;
  std::vector<py::ssize_t> shape;  // of the output: the times' shape + (3,)
};
Times ToTimes(const py::object& obj) {
  Times r{py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(obj), {}};
  if (!r.t) throw py::type_error("times: expected a number or an array of numbers (s)");
  for (py::ssize_t i = 0; i < r.t.ndim(); ++i) r.shape.push_back(r.t.shape(i));
  r.shape.push_back(3);
  return r;
}

// Evaluates `f(motion, t, cursor)` at every time; a cursor runs along non-decreasing times
// and starts again where they go back.
template <typename F>
py::array_t<double> Evaluate(const std::vector<const Motion*>& pieces, const py::object& times,
                             bool nan_outside, F f) {
  Times in = ToTimes(times);
  py::array_t<double> out(in.shape);
  const py::ssize_t n = in.t.size();
  const double* t = in.t.data();
  double* p = out.mutable_data();
  {
    py::gil_scoped_release release;
    std::fill(p, p + 3 * n, kNaN);
    const double tol = ResampleOptions{}.time_tolerance_s;
    for (const Motion* m : pieces) {
      Motion::Cursor cursor;
      double last = -std::numeric_limits<double>::infinity();
      const double lo = m->StartTime() - tol, hi = m->EndTime() + tol;
      for (py::ssize_t i = 0; i < n; ++i) {
        if (nan_outside && !(t[i] >= lo && t[i] <= hi)) continue;
        if (t[i] < last) cursor = Motion::Cursor{};
        last = t[i];
        const Eigen::Vector3d v = f(*m, t[i], &cursor);
        p[3 * i] = v.x();
        p[3 * i + 1] = v.y();
        p[3 * i + 2] = v.z();
      }
    }
  }
  return out;
}

py::array_t<double> Position(const std::vector<const Motion*>& pieces, const py::object& t,
                             bool exact, bool nan_outside) {
  if (exact) {
    return Evaluate(pieces, t, nan_outside,
                    [](const Motion& m, double x, Motion::Cursor*) { return m.Position(x); });
  }
  return Evaluate(pieces, t, nan_outside,
                  [](const Motion& m, double x, Motion::Cursor* c) { return m.Position(x, c); });
}

py::array_t<double> Velocity(const std::vector<const Motion*>& pieces, const py::object& t,
                             bool nan_outside) {
  return Evaluate(pieces, t, nan_outside,
                  [](const Motion& m, double x, Motion::Cursor*) { return m.Velocity(x); });
}

py::dict PathArrays(const Motion& m) {
  const PiecewiseBezier3& q = m.path().curve();
  const auto n = static_cast<py::ssize_t>(q.segments().size());
  py::array_t<double> points({n, py::ssize_t{4}, py::ssize_t{3}});
  auto v = points.mutable_unchecked<3>();
  for (py::ssize_t s = 0; s < n; ++s)
    for (int j = 0; j < 4; ++j)
      for (int c = 0; c < 3; ++c) v(s, j, c) = q.segments()[static_cast<size_t>(s)].b[j](c);
  py::dict d;
  d["knots"] = py::array_t<double>(static_cast<py::ssize_t>(q.knots().size()), q.knots().data());
  d["control_points_mm"] = points;
  d["length_mm"] = m.path().Length();
  return d;
}

py::dict GraphArrays(const Motion& m) {
  const PiecewiseBezier1& s = m.graph().curve();
  const auto n = static_cast<py::ssize_t>(s.segments().size());
  py::array_t<double> points({n, py::ssize_t{4}});
  auto v = points.mutable_unchecked<2>();
  for (py::ssize_t i = 0; i < n; ++i)
    for (int j = 0; j < 4; ++j) v(i, j) = s.segments()[static_cast<size_t>(i)].b[j];
  py::dict d;
  d["knots_s"] = py::array_t<double>(static_cast<py::ssize_t>(s.knots().size()), s.knots().data());
  d["control_points_mm"] = points;
  return d;
}

struct FitArgs {
  std::optional<std::vector<std::string>> markers;
  std::optional<double> tolerance_mm, max_gap_s, graph_tolerance_mm;
  bool refine = true, forward_differenced_graph = false, time_parameters = false;
};

// FitOptions as `mocap fit`'s flags set them (0: automatic, as on the command line).
FitOptions Options(const FitArgs& a) {
  FitOptions o;
  if (a.tolerance_mm)
    o.tolerance_mm = *a.tolerance_mm > 0 ? std::optional<double>(*a.tolerance_mm) : std::nullopt;
  if (a.max_gap_s) o.max_gap_s = *a.max_gap_s;
  if (a.graph_tolerance_mm && *a.graph_tolerance_mm > 0)
    o.graph_tolerance_mm = a.graph_tolerance_mm;
  o.refine_path = a.refine;
  o.forward_differenced_graph = a.forward_differenced_graph;
  o.path.time_parameters = a.time_parameters;
  return o;
}

// The markers fitted in track order, and the header of the `mocap fit` JSON. The GIL is
// released while the markers are fitted.
std::pair<std::vector<PyMarkerFit>, FitHeader> FitTake(const TakePtr& t, const FitArgs& args) {
  // The rules of `mocap fit`'s --tolerance-mm, --max-gap-s and --graph-tolerance-mm.
  CheckArg("tolerance_mm", args.tolerance_mm, tool::NumberRule::kFiniteNonNegative);
  CheckArg("max_gap_s", args.max_gap_s, tool::NumberRule::kFiniteNonNegative);
  CheckArg("graph_tolerance_mm", args.graph_tolerance_mm, tool::NumberRule::kFiniteNonNegative);
  CheckTake(*t);
  const Take& take = t->take;
  const std::string input = t->path;
  if (args.markers) {
    for (const std::string& name : *args.markers) {
      if (take.FindTrack(name) == nullptr)
        Raise(Status(ErrorCode::kInvalidArgument, ""), input + ": no marker named '" + name + "'");
      if (const Track* other = tool::NonMarkerNamed(take, name))
        Raise(Status(ErrorCode::kInvalidArgument, ""),
              input + ": --marker: " + tool::NotAMarker(*other, "fit fits markers"));
    }
  }
  const FitOptions options = Options(args);
  std::vector<PyMarkerFit> fits;
  Status failed;
  FitHeader header;
  {
    py::gil_scoped_release release;
    const int64_t base = take.first_frame + take.frame_number_base;
    Result<std::vector<tool::FittedMarker>> fitted = tool::FitEveryMarker(
        take, options, input, args.markers ? *args.markers : std::vector<std::string>{});
    if (!fitted.ok()) failed = fitted.status();
    std::vector<tool::FittedMarker> none;
    for (tool::FittedMarker& m : fitted.ok() ? *fitted : none) {
      const Track& track = take.tracks[m.track];
      WarnOfMisses(track, m.fit, options, &header.warnings);
      PyMarkerFit f;
      f.name = track.name;
      f.base = base;
      f.fit = std::move(m.fit);
      for (const FitPiece& piece : f.fit.pieces)
        f.pieces.push_back({piece.motion, base + piece.rows.first, base + piece.rows.last});
      fits.push_back(std::move(f));
    }
    header.json = tool::FitJson(input, take, nlohmann::ordered_json::array());
  }
  Check(failed);
  Warn(header.warnings);
  return {std::move(fits), std::move(header)};
}

// The `mocap fit` JSON text of the markers, as the command writes it.
std::string FitText(const FitHeader& header, const std::vector<const PyMarkerFit*>& fits) {
  nlohmann::ordered_json j = header.json;
  nlohmann::ordered_json& markers = j["markers"];
  for (const PyMarkerFit* f : fits) {
    Track track;
    track.name = f->name;  // all the entry takes of the track
    markers.push_back(tool::MarkerFitJson(track, f->fit, f->base));
  }
  return tool::DumpJson(j, 1) + "\n";
}

std::vector<const Motion*> Pieces(const PyMarkerFit& f) {
  std::vector<const Motion*> p;
  for (const PyMotion& m : f.pieces) p.push_back(&m.motion);
  return p;
}

}  // namespace

void BindFit(py::module_& m) {
  py::class_<PyMotion>(m, "Motion", R"doc(
One fitted piece of a marker: the motion path Q(u) with the motion graph S(t), so that
P(t) = Q(A^-1(S(t))) (Snibbe, section 3). Lengths in mm, times in s.)doc")
      .def_readonly("first_frame", &PyMotion::first_frame,
                    "The first frame it covers, as the file numbers it.")
      .def_readonly("last_frame", &PyMotion::last_frame, "The last frame it covers.")
      .def_property_readonly(
          "start_s", [](const PyMotion& p) { return p.motion.StartTime(); }, "Start time (s).")
      .def_property_readonly(
          "end_s", [](const PyMotion& p) { return p.motion.EndTime(); }, "End time (s).")
      .def_property_readonly(
          "length_mm", [](const PyMotion& p) { return p.motion.path().Length(); },
          "Arc length of Q (mm).")
      .def_property_readonly(
          "segments", [](const PyMotion& p) { return p.motion.path().curve().segments().size(); },
          "Cubic Bezier segments of Q.")
      .def_property_readonly(
          "path", [](const PyMotion& p) { return PathArrays(p.motion); },
          "Q as arrays: {'knots': (n+1,), 'control_points_mm': (n, 4, 3), 'length_mm'}.")
      .def_property_readonly(
          "graph", [](const PyMotion& p) { return GraphArrays(p.motion); },
          "S as arrays: {'knots_s': (n+1,), 'control_points_mm': (n, 4)} (distance in mm).")
      .def(
          "position",
          [](const PyMotion& p, const py::object& t, bool exact) {
            return Position({&p.motion}, t, exact, /*nan_outside=*/false);
          },
          py::arg("t"), py::arg("exact") = false, R"doc(
P(t) in mm at a time or an array of times (s): shape t.shape + (3,). Times outside
[start_s, end_s] are clamped (the object rests). With exact=False (the default) A^-1 is the
certified table, as resampling uses it (fastest along non-decreasing times); exact=True
inverts the arc length by Newton at each time.)doc")
      .def(
          "velocity",
          [](const PyMotion& p, const py::object& t) {
            return Velocity({&p.motion}, t, /*nan_outside=*/false);
          },
          py::arg("t"), "P'(t) in mm/s at a time or an array of times: shape t.shape + (3,).")
      .def(
          "distance",
          [](const PyMotion& p, const py::array_t<double, py::array::forcecast>& t) {
            py::array_t<double> out(t.request().shape);
            const double* in = t.data();
            double* o = out.mutable_data();
            for (py::ssize_t i = 0; i < t.size(); ++i) o[i] = p.motion.graph().Distance(in[i]);
            return out;
          },
          py::arg("t"), "S(t): the distance along Q (mm) at the times.")
      .def("__repr__", [](const PyMotion& p) {
        return "<mocap.Motion frames " + std::to_string(p.first_frame) + "-" +
               std::to_string(p.last_frame) + ", " +
               std::to_string(p.motion.path().curve().segments().size()) + " segments>";
      });

  py::class_<PyMarkerFit>(m, "MarkerFit", R"doc(
One marker fitted as `mocap fit` fits it: its pieces (Motion objects; gaps longer than
max_gap_s split the track) and the figures of the fit, the fields of its `mocap fit` JSON
entry.)doc")
      .def_readonly("name", &PyMarkerFit::name)
      .def_property_readonly(
          "pieces", [](const PyMarkerFit& f) { return f.pieces; }, "The Motion of each piece.")
      .def_property_readonly("noise_sigma_mm",
                             [](const PyMarkerFit& f) { return f.fit.noise.sigma_mm; })
      .def_property_readonly("tolerance_mm",
                             [](const PyMarkerFit& f) { return f.fit.tolerance_mm; })
      .def_property_readonly("max_error_mm",
                             [](const PyMarkerFit& f) { return f.fit.max_error_mm; })
      .def_property_readonly("rms_error_mm",
                             [](const PyMarkerFit& f) { return f.fit.rms_error_mm; })
      .def_property_readonly(
          "segments", [](const PyMarkerFit& f) { return f.fit.segments; }, "Of Q, all pieces.")
      .def_property_readonly("graph_keys", [](const PyMarkerFit& f) { return f.fit.graph_keys; })
      .def_property_readonly(
          "outlier_frames",
          [](const PyMarkerFit& f) {
            std::vector<int64_t> rows;
            for (int64_t r : f.fit.outliers) rows.push_back(f.base + r);
            return rows;
          },
          "Frames left out as spikes, as the file numbers them.")
      .def_property_readonly(
          "residual_mm",
          [](const PyMarkerFit& f) {
            return py::array_t<double>(f.fit.residual_mm.size(), f.fit.residual_mm.data());
          },
          "Per row: the distance from the sample to Q (mm); NaN for gaps and spikes.")
      .def_property_readonly(
          "max_space_time_error_mm",
          [](const PyMarkerFit& f) { return f.fit.max_space_time_error_mm; },
          "The largest |P(t_i) - x_i| over the kept samples.")
      .def_property_readonly("space_time_misses",
                             [](const PyMarkerFit& f) { return f.fit.space_time_misses; })
      .def_property_readonly("low_tolerance",
                             [](const PyMarkerFit& f) { return f.fit.low_tolerance; })
      .def(
          "position",
          [](const PyMarkerFit& f, const py::object& t, bool exact) {
            return Position(Pieces(f), t, exact, /*nan_outside=*/true);
          },
          py::arg("t"), py::arg("exact") = false,
          "P(t) from the piece that covers each time (the later where two meet), NaN where "
          "none does; as the fitted take is resampled.")
      .def(
          "velocity",
          [](const PyMarkerFit& f, const py::object& t) {
            return Velocity(Pieces(f), t, /*nan_outside=*/true);
          },
          py::arg("t"), "P'(t) in mm/s, NaN where no piece covers t.")
      .def("__repr__", [](const PyMarkerFit& f) {
        return "<mocap.MarkerFit " + f.name + ": " + std::to_string(f.pieces.size()) + " pieces, " +
               std::to_string(f.fit.segments) + " segments>";
      });

  py::class_<FitArgs>(m, "_FitArgs")
      .def(py::init<>())
      .def_readwrite("markers", &FitArgs::markers)
      .def_readwrite("tolerance_mm", &FitArgs::tolerance_mm)
      .def_readwrite("max_gap_s", &FitArgs::max_gap_s)
      .def_readwrite("graph_tolerance_mm", &FitArgs::graph_tolerance_mm)
      .def_readwrite("refine", &FitArgs::refine)
      .def_readwrite("forward_differenced_graph", &FitArgs::forward_differenced_graph)
      .def_readwrite("time_parameters", &FitArgs::time_parameters);
  py::class_<FitHeader>(m, "_FitHeader");
  m.def("_fit", &FitTake, py::arg("take"), py::arg("args"));
  m.def("_fit_json", &FitText, py::arg("header"), py::arg("fits"));
}

}  // namespace mocap::python
