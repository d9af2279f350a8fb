#include "clean_job.h"

#include <fmt/core.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <set>

#include "json_text.h"
#include "mocap/io/atomic_file.h"
#include "mocap/io/output_files.h"
#include "mocap/io/take_file.h"
#include "mocap/take/limits.h"
#include "plots.h"

namespace mocap::tool {
namespace {

using Json = nlohmann::ordered_json;

Json Ranges(const std::vector<FrameRange>& ranges, int64_t base) {
  Json a = Json::array();
  for (const FrameRange& r : ranges) a.push_back({base + r.first, base + r.last});
  return a;
}

// The body model: segments as lists of marker names, and per marker (not derived) its donors
// with their distance spreads; the derived points with the points they follow.
Json BodyJson(const CleanReport& r) {
  auto name = [&](int track) { return r.markers[static_cast<size_t>(track)].name; };
  Json segments = Json::array();
  for (const std::vector<int>& s : r.body.segments) {
    Json names = Json::array();
    for (int t : s) names.push_back(name(t));
    segments.push_back(names);
  }
  Json markers = Json::array(), derived = Json::array();
  for (const BodyMarker& m : r.body.markers) {
    if (m.derived) {
      Json from = Json::array();
      for (int t : m.derived_from) from.push_back(name(t));
      derived.push_back({{"name", name(m.track)}, {"follows", from}});
      continue;
    }
    Json donors = Json::array();
    for (const BodyDonor& d : m.donors)
      donors.push_back(
          {{"name", name(d.track)}, {"distance_mm", d.median_mm}, {"spread_mm", d.spread_mm}});
    markers.push_back({{"name", name(m.track)},
                       {"checked", m.Checked()},
                       {"tolerance_mm", m.tolerance_mm},
                       {"donors", donors}});
  }
  return {{"segments", segments}, {"markers", markers}, {"derived", derived}};
}

}  // namespace

CleanJobResult RunCleanJob(const CleanJob& job) {
  auto start = std::chrono::steady_clock::now();
  CleanJobResult result;
  auto finish = [&](Status s) {
    result.status = std::move(s);
    result.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return result;
  };
  OutputFiles files;
  std::vector<PathRole> inputs = {{job.input, "the input take"}};
  inputs.insert(inputs.end(), job.other_inputs.begin(), job.other_inputs.end());
  if (Status s = PlanOutputs(&files, inputs, {{job.output, "-o"}, {job.report, "--report"}},
                             {{job.plots_dir, "--plots"}}, job.make_folders);
      !s.ok()) {
    result.refused = RefusalExitCode(s) == 2;
    return finish(s);
  }
  // The drawing before the work, so that a missing plugin does not waste a cleanup.
  if (!job.plots_dir.empty()) {
    if (Status s = DrawingAvailable(); !s.ok()) return finish(s);
    start = std::chrono::steady_clock::now();  // the take's time, not the plugin's loading
  }
  // The input's record (size, time, hash) before it is read: the take cleaned is these
  // bytes, or a later version whose size or hash differs from the record. A file that
  // cannot be read fails with ReadTake's message.
  Result<InputRecord> record = RecordInput(job.input, job.read);
  Result<TakeRead> read = ReadTake(job.input, job.read);
  if (!read.ok()) return finish(read.status());
  if (!record.ok()) return finish(record.status());
  result.input_record = *record;
  const Take& take = read->take;
  result.file_warnings = read->warnings;
  Result<CleanResult> cleaned = CleanTakeForJob(take, job, &result);
  if (!cleaned.ok()) return finish(cleaned.status());
  const Take& out = cleaned->take;
  std::vector<std::string> write_warnings;
  Result<std::string> bytes = FormatTake(out, job.output, &write_warnings);
  if (!bytes.ok()) return finish(bytes.status());
  if (Status s = files.Stage(job.output, *bytes); !s.ok()) return finish(s);
  for (const std::string& w : write_warnings) result.file_warnings.push_back(job.output + ": " + w);
  if (!job.plots_dir.empty()) {
    PlotRequest request;
    request.dir = job.plots_dir;
    request.stem = std::filesystem::path(job.input).stem().string();
    request.title = std::filesystem::path(job.input).filename().string();
    request.input = &take;
    request.clean = &*cleaned;
    request.outputs = &files;
    Result<PlotSet> set = WritePlots(request);
    if (!set.ok()) return finish(set.status());
    result.plots_page = (std::filesystem::path(job.plots_dir) / set->html).string();
    if (!set->files.empty())
      result.gap_map = (std::filesystem::path(job.plots_dir) / set->files.front().file).string();
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!job.report.empty()) {
    if (Status s = files.Stage(job.report, DumpJson(CleanReportJson(job, result), 1) + "\n");
        !s.ok())
      return finish(s);
  }
  if (Status s = files.Commit(); !s.ok()) return finish(s);
  return finish(Status::Ok());
}

Result<CleanResult> CleanTakeForJob(const Take& take, const CleanJob& job, CleanJobResult* result) {
  result->format = take.source_format;
  result->markers = static_cast<int>(std::count_if(take.tracks.begin(), take.tracks.end(),
                                                   [](const Track& t) { return t.IsMarker(); }));
  result->frame_base = take.first_frame + take.frame_number_base;
  const auto start = std::chrono::steady_clock::now();
  Result<CleanResult> cleaned = CleanTake(take, job.options);
  result->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!cleaned.ok())
    return Status(cleaned.status().code(), job.input + ": " + cleaned.status().message());
  result->report = cleaned->report;
  const Take& out = cleaned->take;
  // Frames / rate, as `mocap info` and the edit report give a take's duration.
  result->duration_s =
      out.FrameCount() > 0 ? static_cast<double>(out.FrameCount()) / out.frame_rate_hz : 0.0;
  return cleaned;
}

Json CleanReportJson(const CleanJob& job, const CleanJobResult& result) {
  const CleanReport& r = result.report;
  const int64_t base = result.frame_base;
  Json markers = Json::array(), non_markers = Json::array();
  for (const MarkerCleanReport& m : r.markers) {
    if (m.kind != PointKind::kMarker) {
      non_markers.push_back({{"name", m.name}, {"kind", PointKindName(m.kind)}});
      continue;
    }
    Json fills = Json::array(), refused = Json::array();
    for (const FillRecord& f : m.fills) {
      Json entry = {{"frames", {base + f.rows.first, base + f.rows.last}},
                    {"method", FillMethodName(f.method)}};
      if (f.method == FillMethod::kRigid && !f.partners.empty()) entry["partners"] = f.partners;
      entry["donors"] = f.partners;
      entry["expected_error_mm"] =
          std::isfinite(f.expected_error_mm) ? Json(f.expected_error_mm) : Json(nullptr);
      if (!f.note.empty()) entry["note"] = f.note;
      fills.push_back(std::move(entry));
    }
    for (const GapFill& f : m.refused_fills)
      refused.push_back(
          {{"frames", {base + f.rows.first, base + f.rows.last}}, {"reason", f.reason}});
    Json outliers = Json::array();
    for (int64_t row : m.outliers) outliers.push_back(base + row);
    Json segment_moves = Json::array();
    for (int64_t row : m.segment_moves) segment_moves.push_back(base + row);
    int64_t filled_frames = 0;
    for (const FrameRange& g : m.gaps_filled) filled_frames += g.size();
    markers.push_back({{"name", m.name},
                       {"fitted", m.fitted},
                       {"from_rotations", m.from_rotations},
                       {"valid_frames", m.valid_frames},
                       {"noise_sigma_mm", m.noise_sigma_mm},
                       {"tolerance_mm", m.tolerance_mm},
                       {"gaps_found", Ranges(m.gaps_found, base)},
                       {"gaps_filled", Ranges(m.gaps_filled, base)},
                       {"gaps_left", Ranges(m.gaps_left, base)},
                       {"frames_filled", filled_frames},
                       {"fills", fills},
                       {"fills_refused", refused},
                       {"frames_kept_as_captured", m.frames_kept_as_captured},
                       {"outlier_frames", outliers},
                       {"segment_move_frames", segment_moves},
                       {"segments", m.segments},
                       {"graph_keys", m.graph_keys},
                       {"rms_change_mm", m.rms_change_mm},
                       {"max_change_mm", m.max_change_mm}});
  }
  Json rotations = Json::array();
  for (const JointRotationReport& j : r.rotations) {
    Json spikes = Json::array();
    for (int64_t row : j.spike_rows) spikes.push_back(base + row);
    rotations.push_back({{"name", j.name},
                         {"channels", j.order},
                         {"noise_sigma_deg", j.noise_sigma_deg},
                         {"spike_threshold_deg", j.spike_threshold_deg},
                         {"tolerance_deg", j.tolerance_deg},
                         {"rotation_spikes", j.spike_rows.size()},
                         {"spike_frames", spikes},
                         {"euler_wraps", j.euler_wraps},
                         {"gimbal_flips", j.gimbal_flips},
                         {"frames_rewritten", j.rows_rewritten},
                         {"frames_smoothed", j.rows_smoothed},
                         {"frames_changed", j.rows_changed},
                         {"max_change_deg", j.max_change_deg},
                         {"max_spike_change_deg", j.max_spike_change_deg}});
  }
  Json warnings = Json::array();
  for (const CleanWarning& w : r.warnings) {
    Json entry = {
        {"marker", w.marker}, {"kind", CleanWarningKindName(w.kind)}, {"message", w.message}};
    entry["frames"] =
        w.rows.size() > 0 ? Json{base + w.rows.first, base + w.rows.last} : Json(nullptr);
    warnings.push_back(entry);
  }
  return {{"input", job.input},
          {"input_file",
           result.input_record.path.empty() ? Json(nullptr) : InputRecordJson(result.input_record)},
          {"output", job.output},
          {"format", result.format},
          {"input_rate_hz", r.input_rate_hz},
          {"output_rate_hz", r.output_rate_hz},
          {"input_frames", r.input_frames},
          {"output_frames", r.output_frames},
          {"first_frame", base},
          {"options", CleanOptionsJson(job.options)},
          {"totals",
           {{"markers", markers.size()},
            {"gaps_found", r.gaps_found},
            {"gaps_filled", r.gaps_filled},
            {"gaps_left", r.gaps_left},
            {"frames_filled", r.frames_filled},
            {"outliers", r.outliers},
            {"rigid_fills", r.rigid_fills},
            {"space_time_fills", r.space_time_fills},
            {"pca_fills", r.pca_fills},
            {"low_confidence_fills", r.low_confidence_fills},
            {"fills_refused", r.fills_refused},
            {"segment_moves", r.segment_moves},
            {"swaps", r.swap_count},
            {"swapped_frames", r.swapped_rows},
            {"track_jumps", r.track_jump_count},
            {"jump_frames_cut", r.jump_rows_cut},
            {"non_marker_points", r.non_marker_points},
            {"max_change_mm", r.max_change_mm},
            {"rotation_joints", r.rotations.size()},
            {"rotation_spikes", r.rotation_spikes},
            {"euler_wraps", r.euler_wraps},
            {"gimbal_flips", r.gimbal_flips},
            {"rotation_frames_changed", r.rotation_rows_changed},
            {"max_rotation_change_deg", r.max_rotation_change_deg},
            {"warnings", r.warnings.size()}}},
          {"non_marker_points", non_markers},
          {"warnings", warnings},
          {"file_warnings", result.file_warnings},
          {"seconds", result.seconds},
          {"markers", markers},
          {"rotations", rotations},
          {"body", BodyJson(r)}};
}

std::string CleanSummaryText(const CleanJob& job, const CleanJobResult& result) {
  const CleanReport& r = result.report;
  const size_t marker_count = r.markers.size() - static_cast<size_t>(r.non_marker_points);
  std::string text = fmt::format(
      "mocap clean: {} -> {} ({}, {} markers, {} frames at {:g} Hz, {:.2f} s)\n", job.input,
      job.output, result.format, marker_count, r.output_frames, r.output_rate_hz, result.seconds);
  text += fmt::format(
      "  gaps: {} found, {} filled ({} frames; {} rigid, {} pca, {} space-time), {} left; spikes "
      "removed: {}; largest change {:.3f} mm\n",
      r.gaps_found, r.gaps_filled, r.frames_filled, r.rigid_fills, r.pca_fills, r.space_time_fills,
      r.gaps_left, r.outliers, r.max_change_mm);
  if (r.segment_moves > 0) {
    text += fmt::format(
        "  {} samples stood off like spikes but moved with their rigid partners: kept "
        "(segment_move_frames)\n",
        r.segment_moves);
  }
  if (r.swap_count > 0 || r.track_jump_count > 0) {
    text += fmt::format(
        "  body: {} swaps relabelled back ({} marker-frames), {} track jumps cut ({} frames, "
        "put where their donors place them)\n",
        r.swap_count, r.swapped_rows, r.track_jump_count, r.jump_rows_cut);
  }
  if (!r.rotations.empty()) {
    text += fmt::format(
        "  rotations of {} joints: {} spikes replaced, {} Euler wraps and {} gimbal flips "
        "rewritten ({} frames changed); largest change at the other frames {:.2g} deg\n",
        r.rotations.size(), r.rotation_spikes, r.euler_wraps, r.gimbal_flips,
        r.rotation_rows_changed, r.max_rotation_change_deg);
    // The joints with the most work, at most eight.
    std::vector<const JointRotationReport*> turned;
    for (const JointRotationReport& j : r.rotations) {
      if (j.rows_changed > 0) turned.push_back(&j);
    }
    std::stable_sort(turned.begin(), turned.end(),
                     [](auto* a, auto* b) { return a->rows_changed > b->rows_changed; });
    if (!turned.empty())
      text += fmt::format("  {:<24} {:>7} {:>7} {:>7} {:>8} {:>9} {:>9}\n", "joint", "spikes",
                          "wraps", "flips", "frames", "tol deg", "spike deg");
    for (size_t i = 0; i < std::min<size_t>(turned.size(), 8); ++i) {
      const JointRotationReport& j = *turned[i];
      text += fmt::format("  {:<24} {:>7} {:>7} {:>7} {:>8} {:>9.3f} {:>9.3f}\n",
                          j.name.substr(0, 24), j.spike_rows.size(), j.euler_wraps, j.gimbal_flips,
                          j.rows_changed, j.tolerance_deg, j.max_spike_change_deg);
    }
    if (turned.size() > 8)
      text +=
          fmt::format("  ... and {} more joints with work (see the report)\n", turned.size() - 8);
  }
  if (r.non_marker_points > 0) {
    text += fmt::format(
        "  {} non-marker points (angles, forces, moments, powers) carried through untouched\n",
        r.non_marker_points);
  }
  // The markers with the most work, at most eight.
  std::vector<const MarkerCleanReport*> busy;
  for (const MarkerCleanReport& m : r.markers) {
    if (m.kind != PointKind::kMarker || m.from_rotations) continue;
    if (!m.gaps_filled.empty() || !m.gaps_left.empty() || !m.outliers.empty()) busy.push_back(&m);
  }
  auto work = [](const MarkerCleanReport* m) {
    int64_t n = static_cast<int64_t>(m->outliers.size());
    for (const FrameRange& g : m->gaps_filled) n += g.size();
    for (const FrameRange& g : m->gaps_left) n += g.size();
    return n;
  };
  std::stable_sort(busy.begin(), busy.end(), [&](auto* a, auto* b) { return work(a) > work(b); });
  if (!busy.empty())
    text += fmt::format("  {:<24} {:>7} {:>7} {:>7} {:>9} {:>9}\n", "marker", "filled", "left",
                        "spikes", "tol mm", "max mm");
  for (size_t i = 0; i < std::min<size_t>(busy.size(), 8); ++i) {
    const MarkerCleanReport& m = *busy[i];
    int64_t filled = 0, left = 0;
    for (const FrameRange& g : m.gaps_filled) filled += g.size();
    for (const FrameRange& g : m.gaps_left) left += g.size();
    text += fmt::format("  {:<24} {:>7} {:>7} {:>7} {:>9.3f} {:>9.3f}\n", m.name.substr(0, 24),
                        filled, left, m.outliers.size(), m.tolerance_mm, m.max_change_mm);
  }
  if (busy.size() > 8)
    text += fmt::format("  ... and {} more markers with work (see the report)\n", busy.size() - 8);
  if (!r.warnings.empty()) {
    text += fmt::format("  {} warning{} to look at:\n", r.warnings.size(),
                        r.warnings.size() == 1 ? "" : "s");
    for (size_t i = 0; i < std::min<size_t>(r.warnings.size(), 8); ++i) {
      const CleanWarning& w = r.warnings[i];
      text += fmt::format("    [{}] {}{}\n", CleanWarningKindName(w.kind),
                          w.marker.empty() ? "" : w.marker + ": ", w.message);
    }
    if (r.warnings.size() > 8)
      text += fmt::format("    ... and {} more in the report\n", r.warnings.size() - 8);
  }
  return text;
}

}  // namespace mocap::tool
