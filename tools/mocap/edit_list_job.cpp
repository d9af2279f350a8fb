#include "edit_list_job.h"

#include <fmt/core.h>

#include <utility>

#include "capture_detail.h"
#include "point_kinds.h"

namespace mocap::tool {
namespace {

using Json = nlohmann::json;

// "NAME: message", or the message alone for no name.
std::string Prefixed(const std::string& name, const Status& s) {
  return name.empty() ? s.message() : name + ": " + s.message();
}

// Each edit applied to `out->edited` in order, recorded in the trail.
Status ApplyEdits(const Take& take, const std::vector<Edit>& edits, const EditListNames& names,
                  EditListOutcome* out, double* duration_change_s) {
  for (size_t i = 0; i < edits.size(); ++i) {
    const Edit& e = edits[i];
    EditDone done;
    double change = 0.0;
    if (Status s = ApplyEditForBvh(e, take, &out->edited, &done.warnings, &out->trail, &change,
                                   &done.removed);
        !s.ok()) {
      return Status(
          s.code(),
          Prefixed(names.edits, Status(s.code(), fmt::format("edit {} ({}): {}", i,
                                                             EditOpName(e.op), s.message()))));
    }
    *duration_change_s += change;
    out->edits.push_back(std::move(done));
  }
  return Status::Ok();
}

// The take built from the skeleton, each skeleton edit's report kept with its edit.
Status SkeletonOutput(const Take& take, const std::vector<Edit>& edits, const EditListNames& names,
                      EditListOutcome* out) {
  if (Status s = CheckEditsWritableAsBvh(edits, out->trail.applied, take); !s.ok())
    return Status(s.code(), Prefixed(names.edits, s) + " (nothing written)");
  std::vector<SkeletonEditDone> done;
  Result<Take> built = EditedBvhOutput(edits, out->trail, take, out->fitted, out->edited,
                                       out->frame_count, &out->output_warnings, &done);
  if (!built.ok()) return Status(built.status().code(), Prefixed(names.output, built.status()));
  for (SkeletonEditDone& d : done) out->edits[d.edit_index].skeleton = std::move(d.report);
  out->take = std::move(built).value();
  return Status::Ok();
}

}  // namespace

Result<EditListOutcome> ApplyEditListToFit(const Take& take, const std::vector<Edit>& edits,
                                           std::vector<MarkerMotions> fitted,
                                           TakeFormat output_format, const EditListNames& names,
                                           const EditListOptions& options) {
  EditListOutcome out;
  out.fitted = std::move(fitted);
  out.edited = out.fitted;
  double duration_change_s = 0.0;
  if (Status s = ApplyEdits(take, edits, names, &out, &duration_change_s); !s.ok()) return s;
  Result<int64_t> count = EditedFrameCount(take, out.edited, duration_change_s);
  if (!count.ok()) return Status(count.status().code(), Prefixed(names.edits, count.status()));
  out.frame_count = *count;
  // From the skeleton for a BVH output (it needs the fitted root to tell its moves), and for
  // any output of a BVH take with skeleton edits: its joints are the FK of the edited
  // rotations, bones rigid.
  out.from_skeleton =
      take.bvh.has_value() && (output_format == TakeFormat::kBvh || out.trail.HasSkeletonEdits());
  if (out.from_skeleton) {
    if (Status s = SkeletonOutput(take, edits, names, &out); !s.ok()) return s;
  } else {
    out.take = EditedTake(take, out.edited, out.frame_count, &out.output_warnings);
    if (!options.from_fit) CarryCaptureDetail(take, edits, out.trail, out.fitted, &out.take);
    // A marker format's take: the skeleton's record would write the unedited rotations.
    out.take.bvh.reset();
  }
  return out;
}

Result<EditsForPlots> ApplyEditsForPlots(const Take& take, const std::vector<Edit>& edits,
                                         const std::vector<MarkerMotions>& fitted,
                                         const std::string& edits_name) {
  EditListOutcome out;
  out.edited = fitted;
  double duration_change_s = 0.0;
  if (Status s = ApplyEdits(take, edits, {"", edits_name, ""}, &out, &duration_change_s); !s.ok())
    return s;
  EditsForPlots plots;
  if (take.bvh) {
    Result<int64_t> count = EditedFrameCount(take, out.edited, duration_change_s);
    std::vector<std::string> warnings;
    Result<Take> after =
        count.ok() ? EditedBvhOutput(edits, out.trail, take, fitted, out.edited, *count, &warnings)
                   : Result<Take>(count.status());
    if (after.ok()) {
      plots.skeleton = std::move(after).value();
    } else {
      plots.note = "the skeleton after the edits is not drawn: " + after.status().message();
    }
  }
  plots.edited = std::move(out.edited);
  return plots;
}

Result<EditListOutcome> RunEditList(const Take& take, const std::vector<Edit>& edits,
                                    const FitOptions& fit_options, TakeFormat output_format,
                                    const EditListNames& names, const EditListOptions& options) {
  std::vector<std::string> fit_warnings;
  Result<std::vector<MarkerMotions>> fitted =
      FitTakeForEdits(take, fit_options, names.input, &fit_warnings, !options.from_fit);
  if (!fitted.ok()) return Status(fitted.status().code(), fitted.status().ToString());
  Result<EditListOutcome> out =
      ApplyEditListToFit(take, edits, std::move(fitted).value(), output_format, names, options);
  if (out.ok()) out->fit_warnings = std::move(fit_warnings);
  return out;
}

namespace {

Json EditEntry(size_t i, const Edit& e, const EditDone& done) {
  Json entry = {{"index", i},
                {"op", EditOpName(e.op)},
                {"markers", e.markers.empty() ? Json("all") : Json(e.markers)},
                {"warnings", done.warnings}};
  if (e.op == EditOp::kRemoveSamples) {
    entry["frames"] = {e.frame_first, e.frame_last};
    entry["removed"] = Json::array();
    for (const RemovedSamples& r : done.removed) {
      entry["removed"].push_back(
          {{"marker", r.marker}, {"frames_removed", r.removed}, {"filled_by", r.filled_by}});
    }
  }
  if (done.skeleton) {  // what the IK (or the turn) did
    const SkeletonEditReport& r = *done.skeleton;
    Json s = {{"joint", r.joint},
              {"frames_solved", r.frames_solved},
              {"max_rotation_change_deg", r.max_rotation_change_deg}};
    if (!r.chain.empty()) {
      s["chain"] = r.chain;
      s["worst_goal_miss_mm"] = r.worst_goal_miss_mm;
      s["goal_miss_at_time_mm"] = r.goal_miss_at_time_mm;
    }
    entry[r.chain.empty() ? "rotate" : "ik"] = s;
    for (const std::string& w : r.warnings) entry["warnings"].push_back(w);
  }
  return entry;
}

}  // namespace

Json EditReportJson(const Take& take, const std::vector<Edit>& edits,
                    const EditListOutcome& outcome, const EditListNames& names,
                    const std::vector<std::string>& file_warnings, TakeFormat output_format) {
  Json entries = Json::array();
  for (size_t i = 0; i < edits.size() && i < outcome.edits.size(); ++i)
    entries.push_back(EditEntry(i, edits[i], outcome.edits[i]));
  // The report's warnings: the fit's, and a skeleton output's own (timing edits that name
  // joints retime the whole skeleton).
  std::vector<std::string> warnings = outcome.fit_warnings;
  if (outcome.from_skeleton) {
    warnings.insert(warnings.end(), outcome.output_warnings.begin(), outcome.output_warnings.end());
  }
  const int64_t count = outcome.frame_count;
  Json report = {{"input", names.input},
                 {"edits_file", names.edits},
                 {"output", names.output},
                 {"frame_count", count},
                 // Frames / rate, as `mocap info` and the cleanup report give a take's duration.
                 {"duration_s", static_cast<double>(count) / take.frame_rate_hz},
                 {"warnings", warnings},
                 {"file_warnings", file_warnings},
                 {"edits", entries},
                 {"non_marker_points", NonMarkerPointsJson(take)}};
  if (outcome.take.bvh && output_format == TakeFormat::kBvh) {
    // Which input frame each output frame shows (fractional between two): the edits' clock.
    const Eigen::VectorXd source = BvhSourceFrames(take, outcome.trail.clock, count);
    report["bvh_source_frames"] = std::vector<double>(source.data(), source.data() + source.size());
  }
  return report;
}

std::vector<std::string> EditListWarnings(const EditListOutcome& outcome) {
  std::vector<std::string> all = outcome.fit_warnings;
  for (size_t i = 0; i < outcome.edits.size(); ++i) {
    for (const std::string& w : outcome.edits[i].warnings)
      all.push_back(fmt::format("edit {}: {}", i, w));
  }
  all.insert(all.end(), outcome.output_warnings.begin(), outcome.output_warnings.end());
  for (size_t i = 0; i < outcome.edits.size(); ++i) {
    if (!outcome.edits[i].skeleton) continue;
    for (const std::string& w : outcome.edits[i].skeleton->warnings)
      all.push_back(fmt::format("edit {}: {}", i, w));
  }
  return all;
}

}  // namespace mocap::tool
