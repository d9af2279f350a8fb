#include "clean_options.h"

#include <fmt/core.h>

#include <cmath>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "json_text.h"
#include "mocap/io/atomic_file.h"
#include "mocap/take/limits.h"

namespace mocap::tool {

using Json = nlohmann::ordered_json;

namespace {

Json DonorsJson(const std::map<std::string, std::vector<std::string>>& donors) {
  Json j = Json::object();
  for (const auto& [marker, names] : donors) j[marker] = names;
  return j;
}

// "donors": {"LCAL": ["LTOE", "LMT5", "LANK"], ...}: marker names to lists of marker names
// (whether the take has them is asked when it is read: BuildBodyModel).
Status ApplyDonors(const nlohmann::json& j, const std::string& where, CleanOptions* o) {
  const std::string bad = where +
                          ": 'donors' must be an object of marker names, each with a "
                          "list of donor marker names";
  if (!j.is_object()) return Status(ErrorCode::kInvalidArgument, bad);
  std::map<std::string, std::vector<std::string>> donors;
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (!it.value().is_array() || it.value().empty())
      return Status(ErrorCode::kInvalidArgument,
                    bad + " ('" + it.key() + "' has no list of names)");
    for (const nlohmann::json& name : it.value()) {
      if (!name.is_string())
        return Status(ErrorCode::kInvalidArgument,
                      bad + " ('" + it.key() + "' lists something that is not a name)");
      donors[it.key()].push_back(name.get<std::string>());
    }
  }
  o->body.donors = std::move(donors);
  o->body.donors_source = where;
  return Status::Ok();
}

}  // namespace

Json CleanOptionsJson(const CleanOptions& o) {
  const FitOptions& f = o.fit;
  // Automatic (empty) values are written as 0, as the config file says them.
  return {{"tolerance_mm", f.tolerance_mm.value_or(0.0)},
          {"max_gap_s", f.max_gap_s},
          {"rate_hz", o.rate_hz.value_or(0.0)},
          {"remove_outliers", f.remove_outliers},
          {"outlier_sigmas", f.outlier_sigmas},
          {"outlier_min_mm", f.outlier_min_mm},
          {"noise_floor_mm", f.noise_floor_mm},
          {"max_spike_rows", f.max_spike_rows},
          {"rigid_fill", o.fill.rigid},
          {"sharp_turn_deg", o.sharp_turn_deg},
          {"low_confidence_mm", o.fill.low_confidence_mm},
          {"mostly_missing_fraction", o.mostly_missing_fraction},
          {"fix_euler_wraps", o.rotations.fix_wraps},
          {"remove_rotation_spikes", o.rotations.remove_spikes},
          {"rotation_outlier_sigmas", o.rotations.spikes.outlier_sigmas},
          {"rotation_outlier_min_deg", o.rotations.spikes.outlier_min_deg},
          {"smooth_rotations", o.rotations.smooth},
          {"rotation_tolerance_deg", o.rotations.tolerance_deg.value_or(0.0)},
          {"repair_swaps", o.swaps.enabled},
          {"cut_track_jumps", o.track_jumps.enabled},
          {"donors", DonorsJson(o.body.donors)}};
}

Status ReadCleanOptionsFile(const std::string& path, CleanOptions* options) {
  Result<std::string> text = ReadFileToString(path);
  if (!text.ok()) return text.status();
  if (const long at = JsonDepthExceededAt(*text); at >= 0) {
    return Status(ErrorCode::kParseError, path + ": byte " + std::to_string(at) +
                                              ": nested deeper than " +
                                              std::to_string(kMaxJsonDepth) +
                                              " levels; expected an object of cleanup options");
  }
  const nlohmann::json j = nlohmann::json::parse(*text, nullptr, false);
  if (j.is_discarded())
    return Status(ErrorCode::kParseError, path + ": not valid JSON (or a number out of range)");
  return ApplyCleanOptionsJson(j, path, options);
}

Status ApplyCleanOptionsJson(const nlohmann::json& j, const std::string& where, CleanOptions* o) {
  if (!j.is_object())
    return Status(ErrorCode::kInvalidArgument, where + ": expected an object of cleanup options");
  static const std::set<std::string> kKeys = {"tolerance_mm",
                                              "max_gap_s",
                                              "rate_hz",
                                              "outlier_sigmas",
                                              "remove_outliers",
                                              "sharp_turn_deg",
                                              "low_confidence_mm",
                                              "mostly_missing_fraction",
                                              "outlier_min_mm",
                                              "noise_floor_mm",
                                              "rigid_fill",
                                              "max_spike_rows",
                                              "fix_euler_wraps",
                                              "remove_rotation_spikes",
                                              "rotation_outlier_sigmas",
                                              "rotation_outlier_min_deg",
                                              "smooth_rotations",
                                              "rotation_tolerance_deg",
                                              "repair_swaps",
                                              "cut_track_jumps",
                                              "donors"};
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string& key = it.key();
    if (kKeys.count(key) == 0) {
      return Status(ErrorCode::kInvalidArgument,
                    where + ": '" + key +
                        "' is not a cleanup option (known: tolerance_mm, max_gap_s, "
                        "rate_hz, outlier_sigmas, outlier_min_mm, noise_floor_mm, max_spike_rows, "
                        "remove_outliers, rigid_fill, "
                        "sharp_turn_deg, low_confidence_mm, mostly_missing_fraction, "
                        "fix_euler_wraps, "
                        "remove_rotation_spikes, rotation_outlier_sigmas, "
                        "rotation_outlier_min_deg, smooth_rotations, rotation_tolerance_deg, "
                        "repair_swaps, cut_track_jumps, donors)");
    }
    if (key == "donors") {
      if (Status s = ApplyDonors(it.value(), where, o); !s.ok()) return s;
      continue;
    }
    if (key == "remove_outliers" || key == "rigid_fill" || key == "fix_euler_wraps" ||
        key == "remove_rotation_spikes" || key == "smooth_rotations" || key == "repair_swaps" ||
        key == "cut_track_jumps") {
      if (!it.value().is_boolean())
        return Status(ErrorCode::kInvalidArgument, where + ": '" + key + "' must be true or false");
      const bool b = it.value().get<bool>();
      if (key == "remove_outliers") o->fit.remove_outliers = b;
      if (key == "rigid_fill") o->fill.rigid = b;
      if (key == "fix_euler_wraps") o->rotations.fix_wraps = b;
      if (key == "remove_rotation_spikes") o->rotations.remove_spikes = b;
      if (key == "smooth_rotations") o->rotations.smooth = b;
      if (key == "repair_swaps") o->swaps.enabled = b;
      if (key == "cut_track_jumps") o->track_jumps.enabled = b;
      continue;
    }
    if (!it.value().is_number() || !(it.value().get<double>() >= 0.0)) {
      return Status(ErrorCode::kInvalidArgument,
                    where + ": '" + key + "' must be a non-negative number");
    }
    const double v = it.value().get<double>();
    if (key == "noise_floor_mm" && v > kMaxCaptureSigmaMm) {
      return Status(
          ErrorCode::kInvalidArgument,
          fmt::format("{}: 'noise_floor_mm' is {:g}; expected a noise sigma from 0 to {:g} mm",
                      where, v, kMaxCaptureSigmaMm));
    }
    if (key == "max_spike_rows") {
      if (!(v == std::floor(v) && v <= 1000.0)) {
        return Status(ErrorCode::kInvalidArgument,
                      fmt::format("{}: 'max_spike_rows' is {:g}; expected a whole number of rows "
                                  "from 0 (any run) to 1000",
                                  where, v));
      }
      o->fit.max_spike_rows = static_cast<int>(v);
      continue;
    }
    if (key == "rate_hz" && v != 0.0 && !(v >= kMinOutputRateHz && v <= kMaxFrameRateHz)) {
      return Status(
          ErrorCode::kInvalidArgument,
          fmt::format("{}: 'rate_hz' is {:g}; expected 0 (keep the input's rate) or a rate "
                      "from {:g} to {:g} Hz",
                      where, v, kMinOutputRateHz, kMaxFrameRateHz));
    }
    // 0 asks for the automatic tolerance and the input's rate: the options' empty values.
    if (key == "tolerance_mm")
      o->fit.tolerance_mm = v > 0 ? std::optional<double>(v) : std::nullopt;
    if (key == "max_gap_s") o->fit.max_gap_s = v;
    if (key == "rate_hz") o->rate_hz = v > 0 ? std::optional<double>(v) : std::nullopt;
    if (key == "outlier_sigmas") o->fit.outlier_sigmas = v;
    if (key == "outlier_min_mm") o->fit.outlier_min_mm = v;
    if (key == "noise_floor_mm") o->fit.noise_floor_mm = v;
    if (key == "sharp_turn_deg") o->sharp_turn_deg = v;
    if (key == "low_confidence_mm") o->fill.low_confidence_mm = v;
    if (key == "mostly_missing_fraction") o->mostly_missing_fraction = v;
    if (key == "rotation_outlier_sigmas") o->rotations.spikes.outlier_sigmas = v;
    if (key == "rotation_outlier_min_deg") o->rotations.spikes.outlier_min_deg = v;
    if (key == "rotation_tolerance_deg")
      o->rotations.tolerance_deg = v > 0 ? std::optional<double>(v) : std::nullopt;
  }
  return Status::Ok();
}

}  // namespace mocap::tool
