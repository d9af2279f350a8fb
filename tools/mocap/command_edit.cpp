// mocap edit IN --edits EDITS.json -o OUT [--report R.json] [--tolerance-mm X] [--max-gap-s S]
// Fits every marker, applies the edit list in order (schema in the README) and writes
// every marker's edited motion resampled at the input's frames (over the new duration after
// a change of duration). An empty list gives the fitted take.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "edit_json.h"
#include "mocap/edit/edit_list.h"
#include "mocap/fit/fit.h"
#include "mocap/io/atomic_file.h"
#include "mocap/io/take_file.h"
#include "plots.h"

namespace mocap::tool {
namespace {

using Json = nlohmann::json;

struct EditArgs {
  std::string input, edits, output, report, plots;
  double tolerance_mm = 0.0;
  double max_gap_s = 0.5;
  int first = -1;  // apply only the first N edits (-1: all)
};

// Reading an edit list: every error names the file, the edit's index and the field.
class EditParser {
 public:
  EditParser(std::string file, size_t index, const Json& j) : file_(std::move(file)), index_(index), j_(j) {}

  Status Error(const std::string& field, const std::string& what) const {
    return Status(ErrorCode::kParseError, fmt::format("{}: edit {}: field '{}': {}", file_, index_, field, what));
  }
  bool Has(const char* field) const { return j_.contains(field); }
  Result<double> Number(const char* field) const {
    if (!j_.contains(field)) return Error(field, "missing (expected a number)");
    if (!j_[field].is_number()) return Error(field, "expected a number, got " + j_[field].dump());
    return j_[field].get<double>();
  }
  Result<Eigen::Vector3d> Vector(const char* field) const {
    if (!j_.contains(field)) return Error(field, "missing (expected [x, y, z] in mm)");
    const Json& v = j_[field];
    if (!v.is_array() || v.size() != 3 || !v[0].is_number() || !v[1].is_number() || !v[2].is_number()) {
      return Error(field, "expected [x, y, z] (three numbers), got " + v.dump());
    }
    return Eigen::Vector3d(v[0].get<double>(), v[1].get<double>(), v[2].get<double>());
  }

  Result<Edit> Parse() const {
    if (!j_.is_object()) return Status(ErrorCode::kParseError, fmt::format("{}: edit {}: expected an object, got {}", file_, index_, j_.dump()));
    Edit e;
    if (!j_.contains("op") || !j_["op"].is_string()) return Error("op", "missing or not a string");
    const std::string op = j_["op"].get<std::string>();
    const std::vector<std::pair<std::string, EditOp>> ops = {
        {"temporal_translate", EditOp::kTemporalTranslate}, {"spatial_translate", EditOp::kSpatialTranslate},
        {"reach", EditOp::kReach}, {"time_scale", EditOp::kTimeScale}, {"arc_length_scale", EditOp::kArcLengthScale},
        {"time_arc_length_scale", EditOp::kTimeArcLengthScale}, {"velocity", EditOp::kVelocity}};
    auto found = std::find_if(ops.begin(), ops.end(), [&](const auto& p) { return p.first == op; });
    if (found == ops.end()) {
      return Error("op", "'" + op + "' is not one of temporal_translate, spatial_translate, reach, time_scale, "
                                    "arc_length_scale, time_arc_length_scale, velocity");
    }
    e.op = found->second;
    // Which fields this op takes; anything else is a mistake worth naming.
    std::vector<std::string> allowed = {"op", "markers", "range_s", "shape", "continuity", "clamp", "correction_k"};
    switch (e.op) {
      case EditOp::kTemporalTranslate: allowed.insert(allowed.end(), {"time_s", "delta_mm"}); break;
      case EditOp::kSpatialTranslate: allowed.insert(allowed.end(), {"time_s", "delta_mm", "keep"}); break;
      case EditOp::kReach: allowed.insert(allowed.end(), {"time_s", "target_mm", "keep"}); break;
      case EditOp::kTimeScale: allowed.insert(allowed.end(), {"factor", "duration_s"}); break;
      case EditOp::kArcLengthScale: case EditOp::kTimeArcLengthScale: allowed.push_back("factor"); break;
      case EditOp::kVelocity: allowed.insert(allowed.end(), {"time_s", "delta_mm_per_s"}); break;
    }
    for (const auto& [key, value] : j_.items()) {
      if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) return Error(key, "not a field of " + op);
    }
    // markers: "all" (the default) or a list of names.
    if (j_.contains("markers")) {
      const Json& m = j_["markers"];
      if (m.is_string() && m.get<std::string>() == "all") {
      } else if (m.is_array() && !m.empty() && std::all_of(m.begin(), m.end(), [](const Json& x) { return x.is_string(); })) {
        for (const Json& x : m) e.markers.push_back(x.get<std::string>());
      } else {
        return Error("markers", "expected \"all\" or a non-empty list of marker names, got " + m.dump());
      }
    }
    if (!j_.contains("range_s")) return Error("range_s", "missing (expected [start, end] in s)");
    const Json& r = j_["range_s"];
    if (!r.is_array() || r.size() != 2 || !r[0].is_number() || !r[1].is_number() || !(r[1].get<double>() > r[0].get<double>())) {
      return Error("range_s", "expected [start, end] with start < end (s), got " + r.dump());
    }
    e.range = TimeRange{r[0].get<double>(), r[1].get<double>()};
    if (Has("time_s") || (e.op != EditOp::kTimeScale && e.op != EditOp::kArcLengthScale && e.op != EditOp::kTimeArcLengthScale)) {
      Result<double> t = Number("time_s");
      if (!t.ok()) return t.status();
      e.time_s = *t;
      if (!(e.time_s > e.range.start_s && e.time_s < e.range.end_s)) return Error("time_s", fmt::format("{} is not inside range_s ({}, {})", e.time_s, e.range.start_s, e.range.end_s));
    }
    switch (e.op) {
      case EditOp::kTemporalTranslate: {
        Result<double> d = Number("delta_mm");
        if (!d.ok()) return d.status();
        e.delta_mm = *d;
        break;
      }
      case EditOp::kSpatialTranslate:
      case EditOp::kReach: {
        Result<Eigen::Vector3d> v = Vector(e.op == EditOp::kReach ? "target_mm" : "delta_mm");
        if (!v.ok()) return v.status();
        e.vector_mm = *v;
        if (j_.contains("keep")) {
          const Json& k = j_["keep"];
          if (k == "duration") e.keep = Keep::kDuration;
          else if (k == "velocity") e.keep = Keep::kVelocity;
          else return Error("keep", "expected \"duration\" or \"velocity\", got " + k.dump());
        }
        break;
      }
      case EditOp::kTimeScale: {
        if (Has("factor") == Has("duration_s")) return Error("factor", "give exactly one of factor and duration_s");
        Result<double> v = Number(Has("factor") ? "factor" : "duration_s");
        if (!v.ok()) return v.status();
        if (!(*v > 0)) return Error(Has("factor") ? "factor" : "duration_s", "must be positive");
        (Has("factor") ? e.factor : e.duration_s) = *v;
        break;
      }
      case EditOp::kArcLengthScale:
      case EditOp::kTimeArcLengthScale: {
        Result<double> v = Number("factor");
        if (!v.ok()) return v.status();
        if (!(*v > 0)) return Error("factor", "must be positive");
        e.factor = *v;
        break;
      }
      case EditOp::kVelocity: {
        Result<double> v = Number("delta_mm_per_s");
        if (!v.ok()) return v.status();
        e.delta_mm_per_s = *v;
        break;
      }
    }
    if (j_.contains("shape")) {
      const Json& s = j_["shape"];
      if (!s.is_object()) return Error("shape", "expected {\"k\", \"b1\", \"b2\"}");
      for (const auto& [key, value] : s.items()) {
        double* target = key == "k" ? &e.options.shape.k : key == "b1" ? &e.options.shape.b1 : key == "b2" ? &e.options.shape.b2 : nullptr;
        if (target == nullptr) return Error("shape." + key, "not a shape parameter (k, b1, b2)");
        if (!value.is_number() || value.get<double>() < 0 || value.get<double>() > 1) return Error("shape." + key, "expected a number in [0, 1], got " + value.dump());
        *target = value.get<double>();
      }
    }
    if (j_.contains("continuity")) {
      const Json& c = j_["continuity"];
      if (c == "C1") e.options.continuity = Continuity::kC1;
      else if (c == "C2") e.options.continuity = Continuity::kC2;
      else return Error("continuity", "expected \"C1\" or \"C2\", got " + c.dump());
    }
    if (j_.contains("clamp")) {
      if (!j_["clamp"].is_boolean()) return Error("clamp", "expected true or false");
      e.options.clamp = j_["clamp"].get<bool>();
    }
    if (j_.contains("correction_k")) {
      Result<double> k = Number("correction_k");
      if (!k.ok()) return k.status();
      if (!(*k > 0 && *k <= 0.5)) return Error("correction_k", "expected a number in (0, 0.5]");
      e.options.correction_k = *k;
    }
    return e;
  }

 private:
  std::string file_;
  size_t index_;
  const Json& j_;
};

}  // namespace

Result<std::vector<MarkerMotions>> FitMarkerMotions(const Take& take, const FitOptions& options, const std::string& file) {
  std::vector<MarkerMotions> markers;
  for (const Track& track : take.tracks) {
    Result<TrackFit> fit = FitTrack(track, take.frame_rate_hz, take.first_frame, options);
    if (!fit.ok()) return Status(fit.status().code(), file + ": marker '" + track.name + "': " + fit.status().message());
    MarkerMotions m{track.name, {}};
    for (FitPiece& p : fit->pieces) m.pieces.push_back(std::move(p.motion));
    markers.push_back(std::move(m));
  }
  return markers;
}

Result<std::vector<Edit>> ReadEdits(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status(ErrorCode::kIoError, path + ": cannot open the edit list");
  std::stringstream text;
  text << in.rdbuf();
  Json j;
  try {
    j = Json::parse(text.str());
  } catch (const Json::parse_error& e) {
    return Status(ErrorCode::kParseError, fmt::format("{}: not JSON (byte {}): {}", path, e.byte, e.what()));
  }
  if (!j.is_object() || !j.contains("edits") || !j["edits"].is_array()) {
    return Status(ErrorCode::kParseError, path + ": expected an object with an \"edits\" array");
  }
  std::vector<Edit> edits;
  for (size_t i = 0; i < j["edits"].size(); ++i) {
    Result<Edit> e = EditParser(path, i, j["edits"][i]).Parse();
    if (!e.ok()) return e.status();
    edits.push_back(std::move(e).value());
  }
  return edits;
}

namespace {

int RunEdit(const EditArgs& args) {
  Result<std::vector<Edit>> edits = ReadEdits(args.edits);
  if (!edits.ok()) {
    fmt::print(stderr, "mocap edit: {}\n", edits.status().ToString());
    return 1;
  }
  if (args.first >= 0) {
    if (static_cast<size_t>(args.first) > edits->size()) {
      fmt::print(stderr, "mocap edit: --first {}: {} holds only {} edits\n", args.first, args.edits, edits->size());
      return 2;
    }
    edits->resize(static_cast<size_t>(args.first));  // the later ones undone
  }
  Result<TakeRead> read = ReadTake(args.input);
  if (!read.ok()) {
    fmt::print(stderr, "mocap edit: {}\n", read.status().ToString());
    return 1;
  }
  for (const std::string& w : read->warnings) fmt::print(stderr, "mocap edit: warning: {}\n", w);
  const Take& take = read->take;
  FitOptions fit_options;
  fit_options.tolerance_mm = args.tolerance_mm;
  fit_options.max_gap_s = args.max_gap_s;
  Result<std::vector<MarkerMotions>> fitted = FitMarkerMotions(take, fit_options, args.input);
  if (!fitted.ok()) {
    fmt::print(stderr, "mocap edit: {}\n", fitted.status().ToString());
    return 1;
  }
  std::vector<MarkerMotions> markers = std::move(fitted).value();
  const std::vector<MarkerMotions> before = args.plots.empty() ? std::vector<MarkerMotions>{} : markers;
  Json report_edits = Json::array();
  double duration_change = 0.0;  // the take's end moves as the edits' ranges end later
  for (size_t i = 0; i < edits->size(); ++i) {
    const Edit& e = (*edits)[i];
    std::vector<std::string> warnings;
    double change = 0.0;
    if (Status s = ApplyEdit(e, take.frame_rate_hz, &markers, &warnings, &change); !s.ok()) {
      fmt::print(stderr, "mocap edit: {}: edit {} ({}): {}\n", args.edits, i, EditOpName(e.op), s.message());
      return 1;
    }
    duration_change += change;
    for (const std::string& w : warnings) fmt::print(stderr, "mocap edit: warning: edit {}: {}\n", i, w);
    report_edits.push_back({{"index", i}, {"op", EditOpName(e.op)}, {"markers", e.markers.empty() ? Json("all") : Json(e.markers)},
                            {"warnings", warnings}});
  }
  // The output frames: the input's grid, over the edited duration (the end moved by the
  // edits, or further if some marker's motion now ends later still).
  double end = take.EndTime() + duration_change;
  for (const MarkerMotions& m : markers) {
    for (const Motion& p : m.pieces) end = std::max(end, p.EndTime());
  }
  const int64_t count = static_cast<int64_t>(std::floor((end - take.StartTime()) * take.frame_rate_hz + 1e-6)) + 1;
  const FrameTimes frames{take.StartTime(), take.frame_rate_hz, count};
  Take out = take;
  for (size_t k = 0; k < markers.size(); ++k) {
    Track& track = out.tracks[k];
    std::vector<const Motion*> pieces;
    for (const Motion& p : markers[k].pieces) pieces.push_back(&p);
    track.positions_mm = ResamplePieces(pieces, frames);
    track.residuals = Eigen::VectorXd::Zero(count);
    for (int64_t i = 0; i < count; ++i) {
      if (!track.positions_mm.row(i).allFinite()) track.residuals[i] = -1.0;
    }
  }
  if (out.c3d) {
    out.c3d->camera_masks.setZero(count, static_cast<Eigen::Index>(out.tracks.size()));
    if (count != take.FrameCount() && out.c3d->analog.size() > 0) {
      fmt::print(stderr, "mocap edit: warning: the edits changed the duration ({} -> {} frames); the analog channels are left out\n",
                 take.FrameCount(), count);
      out.c3d->analog.resize(0, 0);
      out.c3d->analog_samples_per_frame = 0;
    }
  }
  std::vector<std::string> warnings;
  const Status written = WriteTake(out, args.output, &warnings);
  for (const std::string& w : warnings) fmt::print(stderr, "mocap edit: warning: {}: {}\n", args.output, w);
  if (!written.ok()) {
    fmt::print(stderr, "mocap edit: {}\n", written.ToString());
    return 1;
  }
  if (!args.report.empty()) {
    const Json report = {{"input", args.input}, {"edits_file", args.edits}, {"output", args.output},
                         {"frame_count", count}, {"duration_s", static_cast<double>(count - 1) / take.frame_rate_hz},
                         {"edits", report_edits}};
    if (Status s = WriteFileAtomically(args.report, report.dump(1) + "\n"); !s.ok()) {
      fmt::print(stderr, "mocap edit: {}\n", s.ToString());
      return 1;
    }
  }
  fmt::print(stderr, "mocap edit: {} + {} ({} edits) -> {}: {} markers, {} frames\n", args.input, args.edits, edits->size(),
             args.output, markers.size(), count);
  if (!args.plots.empty()) {
    // The pictures: the fitted motions before, the edited ones after, the last edit marked;
    // the gap map and residuals from the take's cleanup.
    Result<CleanResult> clean = CleanTake(take);
    if (!clean.ok()) {
      fmt::print(stderr, "mocap edit: {}: {}\n", args.input, clean.status().message());
      return 1;
    }
    PlotRequest request;
    request.dir = args.plots;
    request.stem = std::filesystem::path(args.output).stem().string();
    request.title = std::filesystem::path(args.input).filename().string() + " + " + std::filesystem::path(args.edits).filename().string();
    request.input = &take;
    request.clean = &*clean;
    request.fitted = &before;
    request.edited = &markers;
    MarkLastEdit(*edits, &request);
    Result<PlotSet> set = WritePlots(request);
    if (!set.ok()) {
      fmt::print(stderr, "mocap edit: {}\n", set.status().ToString());
      return 1;
    }
    fmt::print(stderr, "mocap edit: pictures in {}/{}\n", args.plots, set->html);
  }
  return 0;
}

}  // namespace

Command AddEdit(CLI::App& app) {
  auto args = std::make_shared<EditArgs>();
  CLI::App* sub = app.add_subcommand("edit", "Apply an edit list (JSON, see the README) to the fitted markers of a take");
  sub->add_option("input", args->input, "Input take")->required();
  sub->add_option("--edits", args->edits, "The edit list (JSON)")->required();
  sub->add_option("-o,--output", args->output, "The edited take (format from the extension)")->required();
  sub->add_option("--report", args->report, "What was done, as JSON");
  sub->add_option("--tolerance-mm", args->tolerance_mm, "Fit tolerance (default: from the noise)")->check(CLI::NonNegativeNumber);
  sub->add_option("--max-gap-s", args->max_gap_s, "Bridge gaps up to this long when fitting (default 0.5 s)")->check(CLI::NonNegativeNumber);
  sub->add_option("--plots", args->plots, "Draw the pictures (before and after the edits) and an HTML page into this folder");
  sub->add_option("--first", args->first, "Apply only the first N edits of the list (undo the later ones; the file is not changed)")
      ->check(CLI::NonNegativeNumber);
  return [args] { return RunEdit(*args); };
}

}  // namespace mocap::tool
