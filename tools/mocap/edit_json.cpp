#include "edit_json.h"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "fit_markers.h"
#include "json_text.h"
#include "mocap/edit/edit_bounds.h"
#include "mocap/io/atomic_file.h"
#include "mocap/take/limits.h"
#include "point_kinds.h"

namespace mocap::tool {
namespace {

using Json = nlohmann::json;

// A parser's message, cut: it may quote a token thousands of characters long.
std::string Shortened(const std::string& what) {
  return what.size() > 200 ? what.substr(0, 200) + "..." : what;
}

// Reading an edit list: every error names the file, the edit's index and the field.
class EditParser {
 public:
  EditParser(std::string file, size_t index, const Json& j)
      : file_(std::move(file)), index_(index), j_(j) {}

  Status Error(const std::string& field, const std::string& what) const {
    return Status(ErrorCode::kParseError,
                  fmt::format("{}: edit {}: field '{}': {}", file_, index_, field, what));
  }
  bool Has(const char* field) const { return j_.contains(field); }
  Result<double> Number(const char* field) const {
    if (!j_.contains(field)) return Error(field, "missing (expected a number)");
    if (!j_[field].is_number())
      return Error(field, "expected a number, got " + JsonSnippet(j_[field]));
    const double v = j_[field].get<double>();
    if (!(std::abs(v) <= kMaxCoordinateMm))
      return Error(field, fmt::format("{:g} is beyond +-{:g}", v, kMaxCoordinateMm));
    return v;
  }
  Result<Eigen::Vector3d> Vector(const char* field) const {
    if (!j_.contains(field)) return Error(field, "missing (expected [x, y, z] in mm)");
    const Json& v = j_[field];
    if (!v.is_array() || v.size() != 3 || !v[0].is_number() || !v[1].is_number() ||
        !v[2].is_number()) {
      return Error(field, "expected [x, y, z] (three numbers), got " + JsonSnippet(v));
    }
    const Eigen::Vector3d p(v[0].get<double>(), v[1].get<double>(), v[2].get<double>());
    // Moves and targets stay within the coordinates a take may hold (take/limits.h).
    if (!(p.cwiseAbs().maxCoeff() <= kMaxCoordinateMm)) {
      return Error(field, fmt::format("{} is beyond +-{:g} mm", JsonSnippet(v), kMaxCoordinateMm));
    }
    return p;
  }

  Result<Edit> Parse() const {
    if (!j_.is_object())
      return Status(ErrorCode::kParseError, fmt::format("{}: edit {}: expected an object, got {}",
                                                        file_, index_, JsonSnippet(j_)));
    Edit e;
    if (!j_.contains("op") || !j_["op"].is_string()) return Error("op", "missing or not a string");
    const std::string op = j_["op"].get<std::string>();
    const std::optional<EditOp> found = EditOpFromName(op);
    if (!found) return Error("op", "'" + op + "' is not one of " + EditOpNames());
    e.op = *found;
    const std::vector<std::string> allowed = AllowedFields(e.op);
    for (const auto& [key, value] : j_.items()) {
      if (std::find(allowed.begin(), allowed.end(), key) == allowed.end())
        return Error(key, "not a field of " + op);
    }
    if (Status s = ParseMarkers(&e); !s.ok()) return s;
    if (e.op == EditOp::kRemoveSamples) return ParseRemoveSamples(std::move(e));
    if (Status s = ParseRangeAndTime(&e); !s.ok()) return s;
    if (Status s = ParseOpFields(&e); !s.ok()) return s;
    if (Status s = ParseBlendOptions(&e); !s.ok()) return s;
    // The numbers together, against what the edit engine can represent (edit_bounds.h).
    if (Status s = CheckEditBounds(e); !s.ok()) {
      return Status(ErrorCode::kParseError,
                    fmt::format("{}: edit {} ({}): {}", file_, index_, op, s.message()));
    }
    return e;
  }

 private:
  // Which fields an op takes; anything else is a mistake worth naming.
  static std::vector<std::string> AllowedFields(EditOp op) {
    std::vector<std::string> allowed = {"op",         "markers", "range_s",     "shape",
                                        "continuity", "clamp",   "correction_k"};
    switch (op) {
      case EditOp::kTemporalTranslate:
        allowed.insert(allowed.end(), {"time_s", "delta_mm"});
        break;
      case EditOp::kSpatialTranslate:
        allowed.insert(allowed.end(), {"time_s", "delta_mm", "keep", "chain_root"});
        break;
      case EditOp::kReach:
        allowed.insert(allowed.end(), {"time_s", "target_mm", "keep", "chain_root"});
        break;
      case EditOp::kRotate:
        allowed.insert(allowed.end(), {"time_s", "axis", "angle_deg"});
        break;
      case EditOp::kTimeScale:
        allowed.insert(allowed.end(), {"factor", "duration_s"});
        break;
      case EditOp::kArcLengthScale:
      case EditOp::kTimeArcLengthScale:
        allowed.push_back("factor");
        break;
      case EditOp::kVelocity:
        allowed.insert(allowed.end(), {"time_s", "delta_mm_per_s"});
        break;
      case EditOp::kRemoveSamples:
        allowed = {"op", "markers", "frames"};
        break;
    }
    return allowed;
  }

  // markers: "all" (the default) or a list of names.
  Status ParseMarkers(Edit* edit) const {
    Edit& e = *edit;
    if (j_.contains("markers")) {
      const Json& m = j_["markers"];
      if (m.is_string() && m.get<std::string>() == "all") {
      } else if (m.is_array() && !m.empty() &&
                 std::all_of(m.begin(), m.end(), [](const Json& x) { return x.is_string(); })) {
        for (const Json& x : m) e.markers.push_back(x.get<std::string>());
      } else {
        return Error("markers",
                     "expected \"all\" or a non-empty list of marker names, got " + JsonSnippet(m));
      }
    }
    return Status::Ok();
  }

  // range_s, and time_s inside it (optional for the scales).
  Status ParseRangeAndTime(Edit* edit) const {
    Edit& e = *edit;
    if (!j_.contains("range_s")) return Error("range_s", "missing (expected [start, end] in s)");
    const Json& r = j_["range_s"];
    if (!r.is_array() || r.size() != 2 || !r[0].is_number() || !r[1].is_number() ||
        !(r[1].get<double>() > r[0].get<double>())) {
      return Error("range_s", "expected [start, end] with start < end (s), got " + JsonSnippet(r));
    }
    e.range = TimeRange{r[0].get<double>(), r[1].get<double>()};
    if (Has("time_s") || (e.op != EditOp::kTimeScale && e.op != EditOp::kArcLengthScale &&
                          e.op != EditOp::kTimeArcLengthScale)) {
      Result<double> t = Number("time_s");
      if (!t.ok()) return t.status();
      e.time_s = *t;
      if (!(e.time_s > e.range.start_s && e.time_s < e.range.end_s))
        return Error("time_s", fmt::format("{} is not inside range_s ({}, {})", e.time_s,
                                           e.range.start_s, e.range.end_s));
    }
    return Status::Ok();
  }

  // The op's own fields.
  Status ParseOpFields(Edit* edit) const {
    Edit& e = *edit;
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
        if (j_.contains("chain_root")) {
          const Json& c = j_["chain_root"];
          if (!c.is_string() || c.get<std::string>().empty())
            return Error("chain_root", "expected a joint's name, got " + JsonSnippet(c));
          e.chain_root = c.get<std::string>();
        }
        if (j_.contains("keep")) {
          const Json& k = j_["keep"];
          if (k == "duration")
            e.keep = Keep::kDuration;
          else if (k == "velocity")
            e.keep = Keep::kVelocity;
          else
            return Error("keep", "expected \"duration\" or \"velocity\", got " + JsonSnippet(k));
        }
        break;
      }
      case EditOp::kTimeScale: {
        if (Has("factor") == Has("duration_s"))
          return Error("factor", "give exactly one of factor and duration_s");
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
      case EditOp::kRotate:
        if (Status s = ParseRotate(&e); !s.ok()) return s;
        break;
      case EditOp::kRemoveSamples:
        break;
    }
    return Status::Ok();
  }

  // How the displacement is blended: shape, continuity, clamp, correction_k.
  Status ParseBlendOptions(Edit* edit) const {
    Edit& e = *edit;
    if (j_.contains("shape")) {
      const Json& s = j_["shape"];
      if (!s.is_object()) return Error("shape", "expected {\"k\", \"b1\", \"b2\"}");
      for (const auto& [key, value] : s.items()) {
        double* target = key == "k"    ? &e.options.shape.k
                         : key == "b1" ? &e.options.shape.b1
                         : key == "b2" ? &e.options.shape.b2
                                       : nullptr;
        if (target == nullptr) return Error("shape." + key, "not a shape parameter (k, b1, b2)");
        if (!value.is_number() || value.get<double>() < 0 || value.get<double>() > 1)
          return Error("shape." + key, "expected a number in [0, 1], got " + JsonSnippet(value));
        *target = value.get<double>();
      }
    }
    if (j_.contains("continuity")) {
      const Json& c = j_["continuity"];
      if (c == "C1")
        e.options.continuity = Continuity::kC1;
      else if (c == "C2")
        e.options.continuity = Continuity::kC2;
      else
        return Error("continuity", "expected \"C1\" or \"C2\", got " + JsonSnippet(c));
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
    return Status::Ok();
  }

 public:
 private:
  // rotate: one joint, the axis (any length but zero) and the angle.
  Status ParseRotate(Edit* e) const {
    if (e->markers.size() != 1)
      return Error("markers", "expected the one joint to turn, as [\"name\"]");
    if (!j_.contains("axis")) return Error("axis", "missing (expected a direction [x, y, z])");
    const Json& v = j_["axis"];
    if (!v.is_array() || v.size() != 3 || !v[0].is_number() || !v[1].is_number() ||
        !v[2].is_number()) {
      return Error("axis", "expected a direction [x, y, z] (three numbers), got " + JsonSnippet(v));
    }
    const Eigen::Vector3d axis(v[0].get<double>(), v[1].get<double>(), v[2].get<double>());
    if (!(axis.cwiseAbs().maxCoeff() <= kMaxCoordinateMm) || !(axis.norm() > 0.0)) {
      return Error("axis", JsonSnippet(v) +
                               " has no direction (expected a non-zero vector [x, y, z] of "
                               "finite numbers; its length does not matter)");
    }
    e->axis = axis;
    Result<double> angle = Number("angle_deg");
    if (!angle.ok()) return angle.status();
    if (!(std::abs(*angle) <= 360.0))
      return Error("angle_deg", fmt::format("{} is beyond +-360 degrees", *angle));
    e->angle_deg = *angle;
    return Status::Ok();
  }

  // remove_samples: the markers named (a list, or "all" said outright: removing every
  // marker's samples is not a default) and the frames [first, last], whole numbers.
  Result<Edit> ParseRemoveSamples(Edit e) const {
    if (!j_.contains("markers"))
      return Error("markers", "missing (expected a list of marker names, or \"all\")");
    if (!j_.contains("frames"))
      return Error("frames", "missing (expected [first, last] in the file's frame numbers)");
    const Json& f = j_["frames"];
    const auto whole = [](const Json& x) {
      return x.is_number_integer() || (x.is_number() && std::isfinite(x.get<double>()) &&
                                       x.get<double>() == std::floor(x.get<double>()));
    };
    if (!f.is_array() || f.size() != 2 || !whole(f[0]) || !whole(f[1]) ||
        !(std::abs(f[0].get<double>()) <= kMaxFrameNumber) ||
        !(std::abs(f[1].get<double>()) <= kMaxFrameNumber) ||
        f[1].get<double>() < f[0].get<double>()) {
      return Error("frames",
                   fmt::format("expected [first, last], whole frame numbers with first <= last "
                               "(within +-{:g}), got {}",
                               kMaxFrameNumber, JsonSnippet(f)));
    }
    e.frame_first = static_cast<int64_t>(f[0].get<double>());
    e.frame_last = static_cast<int64_t>(f[1].get<double>());
    return e;
  }

  std::string file_;
  size_t index_;
  const Json& j_;
};

// The fields of one edit that are not its defaults' (the options, the op's values).
void AddOptionFields(const Edit& e, Json* j) {
  const EditOptions defaults;
  if (e.options.shape.k != defaults.shape.k || e.options.shape.b1 != defaults.shape.b1 ||
      e.options.shape.b2 != defaults.shape.b2) {
    (*j)["shape"] = {
        {"k", e.options.shape.k}, {"b1", e.options.shape.b1}, {"b2", e.options.shape.b2}};
  }
  if (e.options.continuity != defaults.continuity)
    (*j)["continuity"] = e.options.continuity == Continuity::kC2 ? "C2" : "C1";
  if (e.options.clamp != defaults.clamp) (*j)["clamp"] = e.options.clamp;
  if (e.options.correction_k != defaults.correction_k)
    (*j)["correction_k"] = e.options.correction_k;
}

Json EditJson(const Edit& e) {
  Json j = {{"op", EditOpName(e.op)}};
  j["markers"] = e.markers.empty() ? Json("all") : Json(e.markers);
  if (e.op == EditOp::kRemoveSamples) {
    j["frames"] = {e.frame_first, e.frame_last};
    return j;
  }
  j["range_s"] = {e.range.start_s, e.range.end_s};
  if (std::isfinite(e.time_s)) j["time_s"] = e.time_s;
  const Json vector = {e.vector_mm.x(), e.vector_mm.y(), e.vector_mm.z()};
  switch (e.op) {
    case EditOp::kTemporalTranslate:
      j["delta_mm"] = e.delta_mm;
      break;
    case EditOp::kSpatialTranslate:
    case EditOp::kReach:
      j[e.op == EditOp::kReach ? "target_mm" : "delta_mm"] = vector;
      j["keep"] = e.keep == Keep::kVelocity ? "velocity" : "duration";
      if (!e.chain_root.empty()) j["chain_root"] = e.chain_root;
      break;
    case EditOp::kRotate:
      j["axis"] = {e.axis.x(), e.axis.y(), e.axis.z()};
      j["angle_deg"] = e.angle_deg;
      break;
    case EditOp::kTimeScale:
      if (std::isfinite(e.duration_s))
        j["duration_s"] = e.duration_s;
      else
        j["factor"] = e.factor;
      break;
    case EditOp::kArcLengthScale:
    case EditOp::kTimeArcLengthScale:
      j["factor"] = e.factor;
      break;
    case EditOp::kVelocity:
      j["delta_mm_per_s"] = e.delta_mm_per_s;
      break;
    case EditOp::kRemoveSamples:
      break;
  }
  AddOptionFields(e, &j);
  return j;
}

}  // namespace

std::string EditListText(const std::vector<Edit>& edits) {
  Json list = Json::array();
  for (const Edit& e : edits) list.push_back(EditJson(e));
  return DumpJson(Json{{"edits", list}}, 1) + "\n";
}

Result<std::vector<MarkerMotions>> FitMarkerMotions(const Take& take, const FitOptions& options,
                                                    const std::string& file) {
  Result<std::vector<FittedMarker>> fits = FitEveryMarker(take, options, file);
  if (!fits.ok()) return fits.status();
  std::vector<MarkerMotions> markers;
  for (FittedMarker& f : *fits) {
    MarkerMotions m{take.tracks[f.track].name, {}};
    for (FitPiece& p : f.fit.pieces) m.pieces.push_back(std::move(p.motion));
    markers.push_back(std::move(m));
  }
  return markers;
}

Status CheckEditsNameMarkers(const std::vector<Edit>& edits, const Take& take,
                             const std::string& edits_file) {
  for (size_t i = 0; i < edits.size(); ++i) {
    for (const std::string& name : edits[i].markers) {
      if (const Track* other = NonMarkerNamed(take, name)) {
        return Status(ErrorCode::kInvalidArgument,
                      fmt::format("{}: edit {} ({}): {}", edits_file, i, EditOpName(edits[i].op),
                                  NotAMarker(*other, "edits move markers")));
      }
    }
  }
  return Status::Ok();
}

Result<std::vector<Edit>> ParseEditList(const std::string& text, const std::string& source) {
  if (const long at = JsonDepthExceededAt(text); at >= 0) {
    return Status(ErrorCode::kParseError,
                  fmt::format("{}: byte {}: nested deeper than {} levels; an edit list is "
                              "{{\"edits\": [{{...}}, ...]}}",
                              source, at, kMaxJsonDepth));
  }
  Json j;
  try {
    j = Json::parse(text);
  } catch (const Json::parse_error& e) {
    return Status(ErrorCode::kParseError,
                  fmt::format("{}: not JSON (byte {}): {}", source, e.byte, Shortened(e.what())));
  } catch (const Json::exception& e) {  // e.g. a number too large for a double (1e400)
    return Status(ErrorCode::kParseError,
                  fmt::format("{}: not usable JSON: {}", source, Shortened(e.what())));
  }
  if (!j.is_object() || !j.contains("edits") || !j["edits"].is_array()) {
    return Status(ErrorCode::kParseError, source + ": expected an object with an \"edits\" array");
  }
  std::vector<Edit> edits;
  for (size_t i = 0; i < j["edits"].size(); ++i) {
    Result<Edit> e = EditParser(source, i, j["edits"][i]).Parse();
    if (!e.ok()) return e.status();
    edits.push_back(std::move(e).value());
  }
  return edits;
}

Result<std::vector<Edit>> ReadEdits(const std::string& path) {
  Result<std::string> text = ReadFileToString(path);
  if (!text.ok()) return Status(text.status().code(), text.status().message() + " (the edit list)");
  return ParseEditList(*text, path);
}

}  // namespace mocap::tool
