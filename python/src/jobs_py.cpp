// The tool's jobs on a take in memory: mocap.clean (clean_job.h's report), mocap.edit (as
// `mocap edit` applies a list), mocap.resample (resample_job.h), mocap.plot (plots.h),
// mocap.render_path (the path view as an image) and mocap.batch (batch_job.h). Each
// releases the GIL while it works and raises with the message the tool prints.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <optional>
#include <tuple>

#include "batch_job.h"
#include "bvh_edit.h"
#include "clean_job.h"
#include "clean_options.h"
#include "edit_job.h"
#include "edit_json.h"
#include "edit_list_job.h"
#include "fit_markers.h"
#include "json_text.h"
#include "mocap/document/remove_samples.h"
#include "mocap/io/take_file.h"
#include "mocap/plot/palette.h"
#include "mocap/plot/path_view.h"
#include "number_checks.h"
#include "output_plan.h"
#include "plots.h"
#include "point_kinds.h"
#include "py_common.h"
#include "resample_job.h"

namespace mocap::python {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

// ---- clean

// The cleanup options from keyword arguments with the keys of `mocap clean --config`, as
// the JSON of such a file: true and false, numbers (an int too large for a double is an
// infinity), anything else as its text (so that the file's rule refuses it by name). The
// keys that are flags of `mocap clean` are held to the flags' rules (NaN and infinities
// refused with their words); a number the JSON file could not hold (NaN, infinity) is
// refused for the others as a file's text would be.
Json OptionsJson(const py::dict& options) {
  Json j = Json::object();
  for (const auto& [k, v] : options) {
    const std::string key = py::str(k).cast<std::string>();
    if (v.is_none()) continue;
    if (PyBool_Check(v.ptr())) {
      j[key] = v.cast<bool>();
    } else if (PyFloat_Check(v.ptr()) || PyLong_Check(v.ptr())) {
      const double x = PyLong_Check(v.ptr()) ? PyLong_AsDouble(v.ptr()) : PyFloat_AsDouble(v.ptr());
      if (PyErr_Occurred()) {
        PyErr_Clear();
        j[key] = py::str(v).cast<std::string>();  // an int past a double: no number
        continue;
      }
      if (key == "tolerance_mm" || key == "max_gap_s")
        CheckArg(key.c_str(), x, tool::NumberRule::kFiniteNonNegative);
      if (std::isfinite(x)) {
        j[key] = x;
      } else {
        j[key] = py::repr(v).cast<std::string>();
      }
    } else {
      j[key] = py::repr(v).cast<std::string>();
    }
  }
  return j;
}

std::pair<TakePtr, std::string> Clean(const TakePtr& t, const py::dict& options,
                                      const py::object& output) {
  tool::CleanJob job;
  job.input = t->path;
  job.output = FsBytes(output, "output");
  Check(tool::ApplyCleanOptionsJson(OptionsJson(options), "options", &job.options));
  CheckTake(*t);
  const Take& take = t->take;
  tool::CleanJobResult result;
  result.file_warnings = t->warnings;
  std::optional<Result<CleanResult>> cleaned;
  {
    py::gil_scoped_release release;
    cleaned.emplace(tool::CleanTakeForJob(take, job, &result));
  }
  Check(cleaned->status());
  std::string report = tool::DumpJson(tool::CleanReportJson(job, result), 1);
  return {Derived(std::move(cleaned->value().take), *t), std::move(report)};
}

// ---- edit

struct EditOutcome {
  TakePtr take;
  std::string report;
  std::vector<std::string> warnings;
};

// `edits_text` holds the list (JSON, the schema of docs/edit-list.md), `source` names it in
// messages; `path` when the list is a file (read as `mocap edit --edits` reads it). The list
// is applied by the function `mocap edit` runs (edit_list_job.h), for an output of
// `output_format` ("bvh": from a BVH take's skeleton; otherwise a marker format, from the
// skeleton only when the list turns or moves joints by IK).
EditOutcome EditTake(const TakePtr& t, const std::string& edits_text, const std::string& source,
                     bool is_path, std::optional<double> tolerance_mm,
                     std::optional<double> max_gap_s, std::optional<int64_t> first_n,
                     const std::string& output_format, bool from_fit) {
  const int64_t first = first_n.value_or(-1);
  if (first_n)
    CheckIntArg("first", *first_n, tool::NumberRule::kFiniteNonNegative);  // --first: >= 0
  // The rules of `mocap edit`'s --tolerance-mm and --max-gap-s.
  CheckArg("tolerance_mm", tolerance_mm, tool::NumberRule::kFiniteNonNegative);
  CheckArg("max_gap_s", max_gap_s, tool::NumberRule::kFiniteNonNegative);
  const TakeFormat format = output_format == "bvh" ? TakeFormat::kBvh : TakeFormat::kTrc;
  CheckTake(*t);
  const Take& take = t->take;
  Result<std::vector<mocap::Edit>> edits =
      is_path ? tool::ReadEdits(source) : tool::ParseEditList(edits_text, source);
  Check(edits.status(), /*with_code=*/true);
  if (first >= 0) {
    if (static_cast<size_t>(first) > edits->size()) {
      Raise(Status(ErrorCode::kInvalidArgument, ""), "first=" + std::to_string(first) + ": " +
                                                         source + " holds only " +
                                                         std::to_string(edits->size()) + " edits");
    }
    edits->resize(static_cast<size_t>(first));
  }
  Check(tool::CheckEditsNameMarkers(*edits, take, source));
  FitOptions fit_options;
  if (tolerance_mm)
    fit_options.tolerance_mm = *tolerance_mm > 0 ? tolerance_mm : std::optional<double>();
  if (max_gap_s) fit_options.max_gap_s = *max_gap_s;
  const tool::EditListNames names{t->path, source, ""};
  std::optional<Result<tool::EditListOutcome>> outcome;
  {
    py::gil_scoped_release release;
    outcome.emplace(tool::RunEditList(take, *edits, fit_options, format, names,
                                      tool::EditListOptions{from_fit}));
  }
  Check(outcome->status());
  tool::EditListOutcome& done = outcome->value();
  EditOutcome r;
  r.warnings = tool::EditListWarnings(done);
  r.report =
      tool::DumpJson(tool::EditReportJson(take, *edits, done, names, t->warnings, format), 1);
  r.take = Derived(std::move(done.take), *t);
  return r;
}

// ---- resample

TakePtr ResampleTake(const TakePtr& t, std::optional<double> rate_hz,
                     const std::vector<std::string>& markers, bool exact) {
  CheckArg("rate_hz", rate_hz, tool::NumberRule::kFrameRate);  // `mocap resample --rate`'s rule
  CheckTake(*t);
  const Take& in = t->take;
  for (const std::string& name : markers) {
    if (const Track* other = tool::NonMarkerNamed(in, name)) {
      Raise(Status(ErrorCode::kInvalidArgument, ""),
            t->path + ": --marker: " +
                tool::NotAMarker(*other,
                                 "resample interpolates markers (the other points are "
                                 "always carried along)"));
    }
  }
  InterpolateTakeOptions options;
  options.rate_hz = rate_hz;
  options.markers = markers;
  options.resample.exact_inverse = exact;
  std::optional<Result<tool::Resampled>> r;
  {
    py::gil_scoped_release release;
    r.emplace(tool::ResampleTakeMarkers(in, options));
  }
  if (!r->ok()) Raise(r->status(), t->path + ": " + r->status().ToString());
  return Derived(std::move(r->value().take), *t);
}

// ---- pictures

struct PlotArgs {
  std::vector<std::string> markers;
  double time_s = -1.0;
  std::string view = "front";
  double azimuth_deg = 30.0, elevation_deg = 20.0, distance_mm = 0.0;
  int width_px = 960, tick_frames = 0;
  double ghost_interval_s = 0.25;
  std::vector<std::string> rotations;
  // --edits: the list as text (or its file, edits_is_path), named edits_source in messages;
  // empty source: none. first: only the first N (unset: all).
  std::string edits_text, edits_source;
  bool edits_is_path = false;
  std::optional<int64_t> first;
};

// The edit list of `mocap plot --edits`, read and cut to `first`, its markers checked.
std::vector<mocap::Edit> PlotEdits(const PlotArgs& a, const Take& take) {
  Result<std::vector<mocap::Edit>> edits = a.edits_is_path
                                               ? tool::ReadEdits(a.edits_source)
                                               : tool::ParseEditList(a.edits_text, a.edits_source);
  Check(edits.status(), /*with_code=*/true);
  if (a.first) {
    if (static_cast<size_t>(*a.first) > edits->size()) {
      Raise(Status(ErrorCode::kInvalidArgument, ""), "first=" + std::to_string(*a.first) + ": " +
                                                         a.edits_source + " holds only " +
                                                         std::to_string(edits->size()) + " edits");
    }
    edits->resize(static_cast<size_t>(*a.first));
  }
  Check(tool::CheckEditsNameMarkers(*edits, take, a.edits_source));
  return std::move(edits).value();
}

// What `mocap plot --edits` adds to the request: the fitted motions before the edits and the
// edited ones after, a BVH take's skeleton after them (or a note saying why not), the last
// edit marked. The vectors and the take must outlive the request.
Status EditPlotRequest(const PlotArgs& a, const std::vector<mocap::Edit>& edits, const TakePtr& t,
                       std::vector<MarkerMotions>* fitted, std::vector<MarkerMotions>* edited,
                       std::optional<Take>* edited_bvh, std::vector<std::string>* notes,
                       tool::PlotRequest* request) {
  const Take& take = t->take;
  Result<std::vector<MarkerMotions>> f = tool::FitMarkerMotions(take, FitOptions{}, t->path);
  if (!f.ok()) return Status(f.status().code(), f.status().ToString());
  *fitted = std::move(f).value();
  Result<tool::EditsForPlots> after =
      tool::ApplyEditsForPlots(take, edits, *fitted, a.edits_source);
  if (!after.ok()) return after.status();
  *edited = std::move(after->edited);
  if (after->skeleton) {
    *edited_bvh = std::move(after->skeleton);
    request->edited_bvh = &**edited_bvh;
  } else if (!after->note.empty()) {
    notes->push_back(after->note);
  }
  tool::MarkLastEdit(edits, take, request);
  request->fitted = fitted;
  request->edited = edited;
  return Status::Ok();
}

// The rules of `mocap plot`'s flags (--time, --azimuth, --elevation, --distance, --width,
// --tick-frames, --ghost-interval, --first); an unset one holds its default.
void CheckPlotArgs(const PlotArgs& a) {
  if (a.time_s != -1.0) CheckArg("time_s", a.time_s, tool::NumberRule::kFinite);
  CheckArg("azimuth_deg", a.azimuth_deg, tool::NumberRule::kFinite);
  CheckArg("elevation_deg", a.elevation_deg, tool::NumberRule::kFinite);
  CheckArg("distance_mm", a.distance_mm, tool::NumberRule::kFiniteNonNegative);
  CheckIntInRange("width_px", a.width_px, 320, 4000);
  if (a.tick_frames != 0) CheckIntInRange("tick_frames", a.tick_frames, 1, 1000000);
  CheckArg("ghost_interval_s", a.ghost_interval_s, tool::NumberRule::kFinitePositive);
  if (a.first) CheckIntArg("first", *a.first, tool::NumberRule::kFiniteNonNegative);
}

// The picture set of `mocap plot IN --out DIR [--edits E]`: the files written, the HTML
// page last.
py::list Plot(const TakePtr& t, const std::string& out_dir, const PlotArgs& a) {
  Result<plot::ViewKind> kind = plot::ParseViewKind(a.view);
  if (!kind.ok()) Raise(kind.status(), "view: " + kind.status().message());
  CheckPlotArgs(a);
  CheckTake(*t);
  const Take& take = t->take;
  for (const std::string& name : a.markers) {
    if (take.FindTrack(name) == nullptr)
      Raise(Status(ErrorCode::kInvalidArgument, ""), t->path + ": no marker named '" + name + "'");
    if (const Track* other = tool::NonMarkerNamed(take, name))
      Raise(Status(ErrorCode::kInvalidArgument, ""),
            t->path + ": --marker: " +
                tool::NotAMarker(*other,
                                 "the pictures draw markers (the other points are "
                                 "listed on the page)"));
  }
  OutputFiles files;
  PlanOutputs(&files, *t, {{a.edits_is_path ? a.edits_source : "", "the edit list"}}, {},
              {{out_dir, "out_dir"}});
  const std::vector<mocap::Edit> edits =
      a.edits_source.empty() ? std::vector<mocap::Edit>{} : PlotEdits(a, take);
  const std::string name = t->path.empty() ? "take" : t->path;
  Status failed;
  std::vector<std::string> written, notes;
  std::vector<MarkerMotions> fitted, edited;
  std::optional<Take> edited_bvh;
  {
    py::gil_scoped_release release;
    Result<CleanResult> clean = CleanTake(take);
    if (!clean.ok()) {
      failed = Status(clean.status().code(), t->path + ": " + clean.status().message());
    } else {
      tool::PlotRequest request;
      request.dir = out_dir;
      request.stem = fs::path(name).stem().string();
      request.title = fs::path(name).filename().string();
      request.input = &take;
      request.clean = &*clean;
      request.markers = a.markers;
      request.current_time_s = a.time_s;
      request.view.kind = *kind;
      request.view.azimuth_deg = a.azimuth_deg;
      request.view.elevation_deg = a.elevation_deg;
      if (a.distance_mm > 0.0) request.view.distance_mm = a.distance_mm;
      request.width_px = a.width_px;
      request.tick_frames = a.tick_frames;
      request.ghost_interval_s = a.ghost_interval_s;
      request.rotations = a.rotations;
      if (!a.edits_source.empty()) {
        failed = EditPlotRequest(a, edits, t, &fitted, &edited, &edited_bvh, &notes, &request);
      }
      request.outputs = &files;
      Result<tool::PlotSet> set =
          failed.ok() ? tool::WritePlots(request) : Result<tool::PlotSet>(failed);
      if (failed.ok()) {
        // As the tool prints a failure to draw or write: with the code's name.
        const Status s = set.ok() ? files.Commit() : set.status();
        if (!s.ok()) failed = Status(s.code(), s.ToString());
      }
      if (failed.ok()) {
        for (const tool::PlotFile& f : set->files) written.push_back(out_dir + "/" + f.file);
        written.push_back(out_dir + "/" + set->html);
      }
    }
  }
  Warn(notes);
  Check(failed);
  py::list files_written;  // as os.fsdecode gives them (out_dir may not be UTF-8)
  for (const std::string& f : written) files_written.append(FsStr(f));
  return files_written;
}

struct RenderArgs {
  std::vector<std::string> markers;  // empty: every marker
  std::string view = "front";
  int width_px = 960, height_px = 640;
  double azimuth_deg = 30.0, elevation_deg = 20.0;
  std::optional<double> distance_mm, time_s, tick_interval_s;
  std::optional<std::pair<double, double>> edit_range_s;
  std::optional<double> tolerance_mm;
  std::string title;
};

// The rules of the matching `mocap plot` flags (--width for both sizes, --azimuth,
// --elevation, --distance, --time, --tolerance-mm).
void CheckRenderArgs(const RenderArgs& a) {
  CheckIntInRange("width_px", a.width_px, 320, 4000);
  CheckIntInRange("height_px", a.height_px, 320, 4000);
  CheckArg("azimuth_deg", a.azimuth_deg, tool::NumberRule::kFinite);
  CheckArg("elevation_deg", a.elevation_deg, tool::NumberRule::kFinite);
  CheckArg("distance_mm", a.distance_mm, tool::NumberRule::kFinitePositive);
  CheckArg("time_s", a.time_s, tool::NumberRule::kFinite);
  CheckArg("tick_interval_s", a.tick_interval_s, tool::NumberRule::kFinitePositive);
  CheckArg("tolerance_mm", a.tolerance_mm, tool::NumberRule::kFiniteNonNegative);
  if (a.edit_range_s) {
    CheckArg("edit_range_s", a.edit_range_s->first, tool::NumberRule::kFinite);
    CheckArg("edit_range_s", a.edit_range_s->second, tool::NumberRule::kFinite);
  }
}

// The path view of the markers, fitted as `mocap fit` fits them: (height, width, 3) uint8 RGB.
py::array_t<uint8_t> RenderPath(const TakePtr& t, const RenderArgs& a) {
  Result<plot::ViewKind> kind = plot::ParseViewKind(a.view);
  if (!kind.ok()) Raise(kind.status(), "view: " + kind.status().message());
  CheckRenderArgs(a);
  CheckTake(*t);
  const Take& take = t->take;
  for (const std::string& name : a.markers) {
    const Track* track = take.FindTrack(name);
    if (track == nullptr || !track->IsMarker())
      Raise(Status(ErrorCode::kInvalidArgument, ""), t->path + ": no marker named '" + name + "'");
  }
  plot::PathViewOptions options;
  options.view.kind = *kind;
  options.view.width_px = a.width_px;
  options.view.height_px = a.height_px;
  options.view.azimuth_deg = a.azimuth_deg;
  options.view.elevation_deg = a.elevation_deg;
  options.view.distance_mm = a.distance_mm;
  options.tick_interval_s = a.tick_interval_s;
  if (a.time_s) options.current_time_s = *a.time_s;
  if (a.edit_range_s) options.edit_range = TimeRange{a.edit_range_s->first, a.edit_range_s->second};
  options.title = a.title;
  FitOptions fit_options;
  fit_options.tolerance_mm = a.tolerance_mm;
  Status failed;
  cv::Mat image;
  {
    py::gil_scoped_release release;
    std::vector<TrackFit> fits;
    std::vector<const Track*> tracks;
    Result<std::vector<tool::FittedMarker>> fitted =
        tool::FitEveryMarker(take, fit_options, t->path, a.markers);
    if (!fitted.ok()) failed = fitted.status();
    std::vector<tool::FittedMarker> none;
    for (tool::FittedMarker& m : fitted.ok() ? *fitted : none) {
      fits.push_back(std::move(m.fit));
      tracks.push_back(&take.tracks[m.track]);
    }
    std::vector<plot::PathLayer> layers;
    for (size_t i = 0; i < fits.size() && failed.ok(); ++i) {
      plot::PathLayer layer;
      layer.name = tracks[i]->name;
      for (const FitPiece& p : fits[i].pieces) layer.pieces.push_back(&p.motion);
      layer.samples = tracks[i];
      layer.rate_hz = take.frame_rate_hz;
      layer.first_time_s = take.StartTime();
      layer.outliers = fits[i].outliers;
      layer.colour = plot::SeriesColour(static_cast<int>(i));
      layers.push_back(std::move(layer));
    }
    if (failed.ok()) {
      Result<plot::PathView> view = plot::DrawPathView(layers, options);
      if (view.ok()) {
        image = view->image;
      } else {
        failed = view.status();
      }
    }
  }
  Check(failed);
  py::array_t<uint8_t> rgb({image.rows, image.cols, 3});
  auto v = rgb.mutable_unchecked<3>();
  for (int y = 0; y < image.rows; ++y) {
    const cv::Vec3b* row = image.ptr<cv::Vec3b>(y);
    for (int x = 0; x < image.cols; ++x)
      for (int c = 0; c < 3; ++c) v(y, x, c) = row[x][2 - c];  // BGR -> RGB
  }
  return rgb;
}

// ---- batch

std::tuple<int, std::string, std::string> Batch(const tool::BatchArgs& args) {
  tool::BatchResult r;
  {
    py::gil_scoped_release release;
    r = tool::RunBatch(args);
  }
  return {r.exit_code, r.error, r.summary.is_null() ? "" : tool::DumpJson(r.summary, 1)};
}

}  // namespace

void BindJobs(py::module_& m) {
  m.def("_clean", &Clean, py::arg("take"), py::arg("options"), py::arg("output"));
  py::class_<EditOutcome>(m, "_EditOutcome")
      .def_readonly("take", &EditOutcome::take)
      .def_readonly("report", &EditOutcome::report)
      .def_readonly("warnings", &EditOutcome::warnings);
  m.def("_edit", &EditTake, py::arg("take"), py::arg("edits_text"), py::arg("source"),
        py::arg("is_path"), py::arg("tolerance_mm"), py::arg("max_gap_s"), py::arg("first"),
        py::arg("output_format"), py::arg("from_fit"));
  m.def("_resample", &ResampleTake, py::arg("take"), py::arg("rate_hz"), py::arg("markers"),
        py::arg("exact"));
  py::class_<PlotArgs>(m, "_PlotArgs")
      .def(py::init<>())
      .def_readwrite("markers", &PlotArgs::markers)
      .def_readwrite("time_s", &PlotArgs::time_s)
      .def_readwrite("view", &PlotArgs::view)
      .def_readwrite("azimuth_deg", &PlotArgs::azimuth_deg)
      .def_readwrite("elevation_deg", &PlotArgs::elevation_deg)
      .def_readwrite("distance_mm", &PlotArgs::distance_mm)
      .def_readwrite("width_px", &PlotArgs::width_px)
      .def_readwrite("tick_frames", &PlotArgs::tick_frames)
      .def_readwrite("ghost_interval_s", &PlotArgs::ghost_interval_s)
      .def_readwrite("rotations", &PlotArgs::rotations)
      .def_readwrite("edits_text", &PlotArgs::edits_text)
      .def_readwrite("edits_source", &PlotArgs::edits_source)
      .def_readwrite("edits_is_path", &PlotArgs::edits_is_path)
      .def_readwrite("first", &PlotArgs::first);
  m.def("_plot", &Plot, py::arg("take"), py::arg("out_dir"), py::arg("args"));
  py::class_<RenderArgs>(m, "_RenderArgs")
      .def(py::init<>())
      .def_readwrite("markers", &RenderArgs::markers)
      .def_readwrite("view", &RenderArgs::view)
      .def_readwrite("width_px", &RenderArgs::width_px)
      .def_readwrite("height_px", &RenderArgs::height_px)
      .def_readwrite("azimuth_deg", &RenderArgs::azimuth_deg)
      .def_readwrite("elevation_deg", &RenderArgs::elevation_deg)
      .def_readwrite("distance_mm", &RenderArgs::distance_mm)
      .def_readwrite("time_s", &RenderArgs::time_s)
      .def_readwrite("tick_interval_s", &RenderArgs::tick_interval_s)
      .def_readwrite("edit_range_s", &RenderArgs::edit_range_s)
      .def_readwrite("tolerance_mm", &RenderArgs::tolerance_mm)
      .def_readwrite("title", &RenderArgs::title);
  m.def("_render_path", &RenderPath, py::arg("take"), py::arg("args"));
  py::class_<tool::BatchArgs>(m, "_BatchArgs")
      .def(py::init<>())
      .def_readwrite("input", &tool::BatchArgs::input)
      .def_readwrite("output_dir", &tool::BatchArgs::output_dir)
      .def_readwrite("shard", &tool::BatchArgs::shard)
      .def_readwrite("config", &tool::BatchArgs::config)
      .def_readwrite("plots", &tool::BatchArgs::plots)
      .def_readwrite("jobs", &tool::BatchArgs::jobs)
      .def_readwrite("force", &tool::BatchArgs::force)
      .def_readwrite("quiet", &tool::BatchArgs::quiet)
      .def_property(
          "units", [](const tool::BatchArgs& a) { return a.read_flags.units; },
          [](tool::BatchArgs& a, const std::string& u) { a.read_flags.units = u; })
      .def_property(
          "bvh_unit_mm", [](const tool::BatchArgs& a) { return a.read_flags.bvh_unit_mm; },
          [](tool::BatchArgs& a, double u) { a.read_flags.bvh_unit_mm = u; });
  m.def("_batch", &Batch, py::arg("args"));
}

}  // namespace mocap::python
