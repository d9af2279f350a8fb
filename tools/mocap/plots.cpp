#include "plots.h"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <set>

#include "mocap/fit/fit_rotation.h"
#include "mocap/io/atomic_file.h"
#include "mocap/io/utf8.h"
#include "mocap/plot/chart.h"
#include "mocap/plot/gap_map.h"
#include "mocap/plot/graph_view.h"
#include "mocap/plot/palette.h"
#include "mocap/plot/path_view.h"
#include "mocap/plot/residual_view.h"
#include "mocap/plot/rotation_view.h"
#include "mocap/plot/skeleton_view.h"
#include "mocap/skeleton/pose.h"
#include "mocap/skeleton/skeleton.h"

namespace mocap::tool {
namespace {

namespace fs = std::filesystem;

// Text for the page (UTF-8, labels' other bytes read as Latin-1; see mocap/io/utf8.h).
std::string Html(const std::string& bytes) {
  const std::string s = ToUtf8(bytes);
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

// A file-name-safe version of a marker name.
std::string Safe(const std::string& s) {
  std::string out;
  for (char c : s)
    out += std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' ? c : '_';
  return out.empty() ? "marker" : out;
}

// Staged in the run's outputs when it has them, else written at once.
Status Put(OutputFiles* outputs, const std::string& path, std::string_view bytes) {
  return outputs != nullptr ? outputs->Stage(path, bytes) : WriteFileAtomically(path, bytes);
}

Status WritePng(OutputFiles* outputs, const std::string& path, const cv::Mat& image) {
  std::vector<uchar> bytes;
  if (!cv::imencode(".png", image, bytes))
    return Status(ErrorCode::kIoError, path + ": cannot encode the picture as PNG");
  return Put(outputs, path,
             std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

// One take's picture set and page, step by step: which report and motions belong to each
// marker, then the gap map, the all-marker views, the skeleton, the chosen markers'
// pictures, and the page listing them.
class PlotWriter {
 public:
  explicit PlotWriter(const PlotRequest& r)
      : r_(r),
        in_(*r.input),
        clean_(*r.clean),
        report_(clean_.report),
        n_(in_.tracks.size()),
        rate_(in_.frame_rate_hz),
        t0_(in_.StartTime()),
        w_(r.width_px),
        h_(r.width_px * 2 / 3) {
    // Only markers are drawn: the other points (angles, forces, moments, powers) have no
    // path, and are listed on the page instead.
    for (size_t k = 0; k < n_; ++k) {
      if (in_.tracks[k].IsMarker()) marker_tracks_.push_back(k);
    }
    MatchReports();
    ChooseMotions();
  }

  Result<PlotSet> Write() {
    if (r_.outputs == nullptr) {
      std::error_code ec;
      fs::create_directories(r_.dir, ec);
      if (ec)
        return Status(ErrorCode::kIoError, r_.dir + ": cannot create the folder: " + ec.message());
    }
    if (Status s = WriteGapMap(); !s.ok()) return s;
    if (Status s = WriteAllPaths(); !s.ok()) return s;
    if (Status s = WriteSkeleton(); !s.ok()) return s;
    std::set<std::string> rotations_drawn;  // a joint named twice is drawn once
    for (const std::string& joint : r_.rotations) {
      if (!rotations_drawn.insert(joint).second) continue;
      if (Status s = WriteRotation(joint); !s.ok()) return s;
    }
    std::set<std::string> used_names;
    for (size_t k : ChosenMarkers()) {
      if (after_[k].empty()) continue;
      const Track& track = in_.tracks[k];
      // Names that differ only in characters a file name cannot hold ("A/B", "A:B", "A_B")
      // get a number, so no marker's pictures replace another's.
      std::string safe = Safe(track.name);
      for (int n = 2; !used_names.insert(safe).second; ++n)
        safe = Safe(track.name) + "_" + std::to_string(n);
      if (Status s = WriteMarker(k, safe); !s.ok()) return s;
    }
    set_.html = r_.stem + ".html";
    if (Status s = Put(r_.outputs, (fs::path(r_.dir) / set_.html).string(), Page()); !s.ok())
      return s;
    return set_;
  }

 private:
  // Each marker's cleanup report and fit: the cleanup may give one per track or one per
  // marker; failing both, reports are matched by name.
  void MatchReports() {
    report_of_.assign(n_, nullptr);
    fit_of_.assign(n_, nullptr);
    for (size_t j = 0; j < marker_tracks_.size(); ++j) {
      const size_t k = marker_tracks_[j];
      const size_t at = report_.markers.size() == n_ ? k : j;
      if (at < report_.markers.size() && report_.markers[at].name == in_.tracks[k].name)
        report_of_[k] = &report_.markers[at];
      const size_t fit_at = clean_.fits.size() == n_ ? k : j;
      if (fit_at < clean_.fits.size() &&
          (clean_.fits.size() == n_ || clean_.fits.size() == marker_tracks_.size())) {
        fit_of_[k] = &clean_.fits[fit_at];
      }
    }
    std::vector<bool> report_used(report_.markers.size(), false);
    for (const MarkerCleanReport* m : report_of_) {
      if (m != nullptr) report_used[static_cast<size_t>(m - report_.markers.data())] = true;
    }
    for (size_t k : marker_tracks_) {
      for (size_t i = 0; report_of_[k] == nullptr && i < report_.markers.size(); ++i) {
        if (!report_used[i] && report_.markers[i].name == in_.tracks[k].name)
          report_of_[k] = &report_.markers[i], report_used[i] = true;
      }
    }
  }

  const MarkerCleanReport& ReportFor(size_t k) const {
    return report_of_[k] != nullptr ? *report_of_[k] : kNoReport;
  }

  // The motions drawn: the edited ones, else the cleanup's fits (the request's motions are
  // one per marker track, in order).
  void ChooseMotions() {
    after_.assign(n_, {});
    before_.assign(n_, {});
    for (size_t j = 0; j < marker_tracks_.size(); ++j) {
      const size_t k = marker_tracks_[j];
      if (r_.fitted != nullptr) {
        if (j < r_.fitted->size()) {
          for (const Motion& m : (*r_.fitted)[j].pieces) before_[k].push_back(&m);
        }
      } else if (fit_of_[k] != nullptr) {
        for (const FitPiece& p : fit_of_[k]->pieces) before_[k].push_back(&p.motion);
      }
      if (r_.edited != nullptr) {
        if (j < r_.edited->size()) {
          for (const Motion& m : (*r_.edited)[j].pieces) after_[k].push_back(&m);
        }
      } else {
        after_[k] = before_[k];
      }
    }
  }

  Status Emit(const std::string& name, const cv::Mat& image, const std::string& caption) {
    const std::string file = r_.stem + "_" + name + ".png";
    if (Status s = WritePng(r_.outputs, (fs::path(r_.dir) / file).string(), image); !s.ok())
      return s;
    set_.files.push_back({file, caption});
    return Status::Ok();
  }

  // A picture as a Draw function gives it: its error (bad options), or the picture emitted.
  template <typename Drawn>
  Status Emit(const std::string& name, const Result<Drawn>& drawn, const std::string& caption) {
    if (!drawn.ok()) return drawn.status();
    return Emit(name, drawn->image, caption);
  }

  Status WriteGapMap() {
    std::vector<plot::GapMapRow> rows;
    for (size_t k : marker_tracks_) {
      plot::GapMapRow row{in_.tracks[k].name,
                          std::vector<plot::CellState>(static_cast<size_t>(in_.FrameCount()),
                                                       plot::CellState::kValid)};
      const MarkerCleanReport& m = ReportFor(k);
      for (const FrameRange& g : m.gaps_found) {
        for (int64_t i = g.first; i <= g.last; ++i)
          row.cells[static_cast<size_t>(i)] = plot::CellState::kGap;
      }
      for (const FillRecord& g : m.fills) {
        const plot::CellState state = g.method == FillMethod::kRigid ? plot::CellState::kFilledRigid
                                                                     : plot::CellState::kFilled;
        for (int64_t i = g.rows.first; i <= g.rows.last; ++i)
          row.cells[static_cast<size_t>(i)] = state;
      }
      for (int64_t i : m.outliers) row.cells[static_cast<size_t>(i)] = plot::CellState::kOutlier;
      rows.push_back(std::move(row));
    }
    plot::GapMapOptions gap_options;
    gap_options.width_px = w_;
    if (rate_ > 0.0) gap_options.rate_hz = rate_;  // else frames are labelled
    gap_options.first_frame = in_.first_frame + in_.frame_number_base;
    gap_options.title = r_.title + ": gaps, fills and spikes";
    return Emit("gaps", plot::DrawGapMap(rows, gap_options),
                marker_tracks_.size() == n_ ? "Gap map: every marker, every frame"
                                            : "Gap map: every marker, every frame (the points "
                                              "that are not markers are listed below)");
  }

  // Every marker's path, in four views.
  Status WriteAllPaths() {
    std::vector<plot::PathLayer> all;
    for (size_t k = 0; k < n_; ++k) {
      if (after_[k].empty()) continue;
      plot::PathLayer layer;
      layer.name = in_.tracks[k].name;
      layer.pieces = after_[k];
      layer.rate_hz = rate_;
      layer.first_time_s = t0_;
      layer.colour = plot::SeriesColour(static_cast<int>(k));
      all.push_back(std::move(layer));
    }
    for (plot::ViewKind kind : {plot::ViewKind::kFront, plot::ViewKind::kSide, plot::ViewKind::kTop,
                                plot::ViewKind::kPerspective}) {
      plot::PathViewOptions o;
      o.view.kind = kind;
      o.view.width_px = w_;
      o.view.height_px = h_;
      o.max_ticks = 60;
      o.current_time_s = std::nan("");
      o.edit_range = r_.edit_range;
      o.title = r_.title + ": every marker";
      const std::string name = std::string("paths_") + plot::ViewKindName(kind);
      if (Status s = Emit(name, plot::DrawPathView(all, o),
                          std::string("Motion paths, ") + plot::ViewKindName(kind) +
                              " view (ticks at equal time steps)");
          !s.ok()) {
        return s;
      }
    }
    return Status::Ok();
  }

  // A BVH take: its skeleton at eight times along the root's path, older poses fainter.
  // After an edit, the edited skeleton over the input's in grey, at nine times across the
  // last edit's range (the whole take when it has none).
  Status WriteSkeleton() {
    const std::vector<int> parents = plot::BvhParents(in_);
    if (parents.empty() || in_.FrameCount() <= 1) return Status::Ok();
    if (r_.edited_bvh != nullptr) return WriteEditedSkeleton(parents);
    plot::SkeletonViewOptions so;
    // BVH files are y-up: the view with x to the right and y up shows the body upright.
    so.view.kind = plot::ViewKind::kTop;
    so.view_label = "x right, y up, as in BVH";
    so.view.width_px = w_;
    so.view.height_px = h_;
    so.current_time_s = in_.EndTime();
    so.ghost_span_s = in_.EndTime() - in_.StartTime();
    for (int i = 0; i < 8; ++i)
      so.ghost_times_s.push_back(in_.StartTime() + (in_.EndTime() - in_.StartTime()) * i / 8.0);
    so.title = r_.title + ": skeleton";
    return Emit("skeleton", plot::DrawSkeletonView(in_, parents, so),
                "Skeleton at nine times along the root's path, older poses fainter");
  }

  // After an edit of a BVH take: four panels at times across the last edit's range (the
  // whole take when it has none), each the edited pose in black over the input's pose at
  // that time in grey, on one scale.
  Status WriteEditedSkeleton(const std::vector<int>& parents) {
    const Take& after = *r_.edited_bvh;
    const double end = std::max(in_.EndTime(), after.EndTime());
    TimeRange span{in_.StartTime(), end};
    if (r_.edit_range) {
      span.start_s = std::clamp(r_.edit_range->start_s, span.start_s, end);
      span.end_s = std::clamp(r_.edit_range->end_s, span.start_s, end);
    }
    // Half-way into the range, the edited time, half-way out, and the range's end (where the
    // blend has brought the motion back); without an edit time, four times evenly spread.
    constexpr int kPanels = 4;
    std::vector<double> times;
    const double at = r_.edit_time_s;
    if (r_.edit_range && at > span.start_s && at < span.end_s) {
      times = {0.5 * (span.start_s + at), at, 0.5 * (at + span.end_s), span.end_s};
    } else {
      for (int i = 0; i < kPanels; ++i)
        times.push_back(span.start_s + (span.end_s - span.start_s) * (i + 1) / kPanels);
    }
    const int header = 40;
    cv::Mat image(h_ + header, w_, CV_8UC3, plot::kWhite);
    plot::DrawText(image, r_.title + ": skeleton after the edits (black), before them (grey)",
                   {0.5 * w_, 0.5 * header}, 0.55, plot::kBlack, 0);
    for (int i = 0; i < kPanels; ++i) {
      plot::SkeletonViewOptions so;
      so.view.kind = plot::ViewKind::kTop;  // x right, y up, as BVH is
      so.view.width_px = w_ / 2;
      so.view.height_px = h_ / 2;
      so.view.margin_px = std::max(28, h_ / 14);  // room for the title; no axes here
      so.before = &in_;
      so.fit_times_s = times;
      so.current_time_s = times[static_cast<size_t>(i)];
      so.title = fmt::format("t = {:.3f} s", times[static_cast<size_t>(i)]);
      so.view_label = "x right, y up";
      Result<plot::SkeletonView> panel = plot::DrawSkeletonView(after, parents, so);
      if (!panel.ok()) return panel.status();
      panel->image.copyTo(
          image(cv::Rect((i % 2) * (w_ / 2), header + (i / 2) * (h_ / 2), w_ / 2, h_ / 2)));
    }
    return Emit("skeleton", image,
                "Skeleton after the edits (black) over the input's (grey) at four times across "
                "the last edit's range, on one scale");
  }

  // One joint's rotation path on its sphere (plot/rotation_view.h): its local rotations
  // from the motion rows, fitted as a rotation motion, the direction to its first child
  // (its bone) traced, seen as the skeleton picture is (y up).
  Status WriteRotation(const std::string& name) {
    const auto error = [&](const std::string& what) {
      return Status(ErrorCode::kInvalidArgument, "--rotation " + name + ": " + what);
    };
    if (!in_.bvh) return error("rotation paths need a BVH take (joints with rotations)");
    Result<Skeleton> skeleton = SkeletonFromBvh(*in_.bvh);
    if (!skeleton.ok()) return error(skeleton.status().message());
    const int j = skeleton->Find(name);
    if (j < 0 || skeleton->joints[static_cast<size_t>(j)].rotation_axes.empty())
      return error("no joint of that name with rotation channels in the skeleton");
    const Eigen::MatrixXd& rows = in_.bvh->motion;
    std::vector<double> times;
    Eigen::MatrixX4d q(rows.rows(), 4);
    for (Eigen::Index i = 0; i < rows.rows(); ++i) {
      times.push_back(in_.Time(i));
      const Eigen::Quaterniond r =
          PoseFromChannels(*skeleton, rows.row(i).transpose()).rotations[static_cast<size_t>(j)];
      q.row(i) << r.w(), r.x(), r.y(), r.z();
    }
    Result<RotationFit> fit = FitRotation(times, q);
    if (!fit.ok()) return error(fit.status().message());
    plot::RotationViewOptions o;
    o.width_px = o.height_px = w_;  // square, as wide as the other pictures
    o.up = Eigen::Vector3d::UnitY();
    for (const SkeletonJoint& child : skeleton->joints) {
      if (child.parent == j && child.offset_mm.norm() > 0) {
        o.axis = child.offset_mm;
        break;
      }
    }
    o.title = r_.title + ": " + name + " rotation";
    const RotationFitReport& f = fit->report;
    return Emit("rotation_" + Safe(name), plot::DrawRotationView(fit->motion, o),
                fmt::format("The rotation of {} (relative to its parent) on its sphere: the "
                            "direction to its first child traced, ticks every 1/30 s, fitted "
                            "within {:.3g} deg ({} segments, {:.3g} deg at worst)",
                            name, f.tolerance_deg, f.segments, f.max_error_deg));
  }

  // The markers with pictures of their own: those named, or the three with the most work.
  std::vector<size_t> ChosenMarkers() const {
    std::vector<size_t> chosen;
    for (const std::string& name : r_.markers) {
      for (size_t k : marker_tracks_) {
        if (in_.tracks[k].name == name) chosen.push_back(k);
      }
    }
    if (r_.markers.empty()) {
      std::vector<std::pair<int64_t, size_t>> work;
      for (size_t k : marker_tracks_) {
        const MarkerCleanReport& m = ReportFor(k);
        int64_t w = static_cast<int64_t>(m.outliers.size());
        for (const FrameRange& g : m.gaps_filled) w += g.size();
        for (const FrameRange& g : m.gaps_left) w += g.size();
        if (!after_[k].empty()) work.emplace_back(w, k);
      }
      std::stable_sort(work.begin(), work.end(),
                       [](auto& a, auto& b) { return a.first > b.first; });
      for (size_t i = 0; i < std::min<size_t>(3, work.size()); ++i)
        chosen.push_back(work[i].second);
    }
    return chosen;
  }

  // One marker's path view, motion graph and residuals.
  Status WriteMarker(size_t k, const std::string& safe) {
    const Track& track = in_.tracks[k];
    const MarkerCleanReport& m = ReportFor(k);
    const bool edited = r_.edited != nullptr;
    const double current =
        r_.current_time_s >= 0.0 ? r_.current_time_s : 0.5 * (in_.StartTime() + in_.EndTime());
    plot::PathViewOptions o;
    o.view = r_.view;
    o.view.width_px = w_;
    o.view.height_px = h_;
    o.max_ticks = 150;
    if (r_.tick_frames > 0) o.tick_interval_s = r_.tick_frames / rate_, o.max_ticks = 1 << 30;
    o.ghost_interval_s = r_.ghost_interval_s;
    o.current_time_s = current;
    o.edit_range = r_.edit_range;
    o.title = track.name;
    std::vector<plot::PathLayer> layers;
    if (edited)
      layers.push_back({track.name, before_[k], nullptr, rate_, t0_, {}, {}, true, plot::kGrey});
    layers.push_back(
        {track.name, after_[k], &track, rate_, t0_, m.gaps_filled, m.outliers, false, plot::kBlue});
    if (Status s = Emit(safe + "_path", plot::DrawPathView(layers, o),
                        track.name + ": path Q with samples, ticks, ghosts fading back from " +
                            fmt::format("{:.2f} s", current) +
                            (r_.edit_range ? ", the edit's range (green start, red end)" : "") +
                            ", fills (orange), spikes (crosses)");
        !s.ok()) {
      return s;
    }
    plot::GraphViewOptions g;
    g.width_px = w_;
    g.height_px = h_;
    g.range = r_.edit_range;
    if (edited) g.edited_time_s = r_.edit_time_s;
    g.title = track.name + ": motion graph";
    std::vector<plot::GraphSeries> series;
    if (edited) series.push_back({"fitted", before_[k], true, plot::kGrey});
    series.push_back({edited ? "edited" : "fitted", after_[k], false, plot::kBlue});
    if (Status s =
            Emit(safe + "_graph", plot::DrawGraphView(series, g), track.name + ": S(t) and V(t)");
        !s.ok())
      return s;
    // Residuals: the cleaned take against the input, per frame.
    const Track* cleaned = clean_.take.FindTrack(track.name);
    if (cleaned == nullptr || cleaned->FrameCount() != track.FrameCount()) return Status::Ok();
    Eigen::VectorXd d = Eigen::VectorXd::Constant(track.FrameCount(), std::nan(""));
    for (int64_t i = 0; i < track.FrameCount(); ++i) {
      if (track.IsValid(i) && cleaned->IsValid(i))
        d[i] = (cleaned->positions_mm.row(i) - track.positions_mm.row(i)).norm();
    }
    plot::ResidualViewOptions ro;
    ro.width_px = w_;
    ro.height_px = std::max(240, w_ * 3 / 8);
    ro.title = track.name + ": cleaned against captured";
    return Emit(
        safe + "_residual", plot::DrawResidualView(d, rate_, t0_, m.tolerance_mm, m.outliers, ro),
        track.name + ": distance from the captured sample, tolerance dashed, spikes as crosses");
  }

  // The page: the report's numbers, the warnings, a row per marker, the points that are not
  // markers, and every picture with its caption.
  std::string Page() const {
    std::string page =
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>" +
        Html(r_.title) +
        "</title>\n<style>body{font-family:sans-serif;margin:1.5em;max-width:1400px}"
        "table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:2px "
        "8px;text-align:right}"
        "th{background:#eee}td:first-child{text-align:left}.warn{color:#a33}"
        "figure{margin:1em 0}img{max-width:100%;border:1px solid #ddd}</style></head><body>\n";
    page += "<h1>" + Html(r_.title) + "</h1>\n";
    page += fmt::format(
        "<p>{} markers, {} frames at {:g} Hz. Gaps: {} found, {} filled ({} frames), {} left. "
        "Spikes "
        "removed: {}. "
        "Largest change at a measured sample: {:.3f} mm.</p>\n",
        marker_tracks_.size(), in_.FrameCount(), rate_, report_.gaps_found, report_.gaps_filled,
        report_.frames_filled, report_.gaps_left, report_.outliers, report_.max_change_mm);
    if (!report_.warnings.empty()) {
      page += fmt::format("<h2 class=\"warn\">{} warning{} to look at</h2>\n<ul>\n",
                          report_.warnings.size(), report_.warnings.size() == 1 ? "" : "s");
      for (const CleanWarning& w : report_.warnings) {
        page += "<li class=\"warn\">[" + Html(CleanWarningKindName(w.kind)) + "] " +
                Html(w.marker.empty() ? "" : w.marker + ": ") + Html(w.message) + "</li>\n";
      }
      page += "</ul>\n";
    }
    page +=
        "<h2>Markers</h2>\n<table><tr><th>marker</th><th>valid frames</th><th>noise σ "
        "(mm)</th><th>tolerance (mm)</th>"
        "<th>frames filled</th><th>frames left</th><th>spikes</th><th>RMS change (mm)</th><th>max "
        "change (mm)</th></tr>\n";
    for (size_t k : marker_tracks_) {
      const MarkerCleanReport& m = ReportFor(k);
      int64_t filled = 0, left = 0;
      for (const FrameRange& g : m.gaps_filled) filled += g.size();
      for (const FrameRange& g : m.gaps_left) left += g.size();
      page += fmt::format(
          "<tr><td>{}</td><td>{}</td><td>{:.3f}</td><td>{:.3f}</td><td>{}</td><td>{}</td><td>{}</"
          "td><td>{:.3f}</td><td>{:.3f}</td></tr>\n",
          Html(in_.tracks[k].name), m.valid_frames, m.noise_sigma_mm, m.tolerance_mm, filled, left,
          m.outliers.size(), m.rms_change_mm, m.max_change_mm);
    }
    page += "</table>\n";
    if (marker_tracks_.size() < n_) {
      page += fmt::format(
          "<h2>Points that are not markers</h2>\n<p>{} points, kept as read: not cleaned, not "
          "drawn.</p>\n"
          "<table><tr><th>point</th><th>kind</th><th>valid frames</th><th>gaps</th></tr>\n",
          n_ - marker_tracks_.size());
      for (const Track& t : in_.tracks) {
        if (t.IsMarker()) continue;
        const GapSummary g = SummarizeGaps(t);
        page += fmt::format("<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n", Html(t.name),
                            PointKindName(t.kind), t.FrameCount() - g.missing_frames, g.gaps);
      }
      page += "</table>\n";
    }
    page += "<h2>Pictures</h2>\n";
    for (const PlotFile& f : set_.files) {
      page += "<figure><img src=\"" + Html(f.file) + "\" alt=\"" + Html(f.caption) +
              "\"><figcaption>" + Html(f.caption) + "</figcaption></figure>\n";
    }
    page += "</body></html>\n";
    return page;
  }

  static inline const MarkerCleanReport kNoReport{};
  const PlotRequest& r_;
  const Take& in_;
  const CleanResult& clean_;
  const CleanReport& report_;
  const size_t n_;
  const double rate_, t0_;
  const int w_, h_;
  std::vector<size_t> marker_tracks_;
  std::vector<const MarkerCleanReport*> report_of_;
  std::vector<const TrackFit*> fit_of_;
  std::vector<std::vector<const Motion*>> after_, before_;
  PlotSet set_;
};

}  // namespace

Result<PlotSet> WritePlots(const PlotRequest& r) { return PlotWriter(r).Write(); }

Status DrawingAvailable() { return Status::Ok(); }

Status WriteIndexPage(const std::string& path, const std::string& title, std::vector<IndexRow> rows,
                      OutputFiles* outputs) {
  // Failures first, then the takes with the most warnings.
  std::stable_sort(rows.begin(), rows.end(), [](const IndexRow& a, const IndexRow& b) {
    const bool fa = a.status == "failed", fb = b.status == "failed";
    if (fa != fb) return fa;
    return a.warnings > b.warnings;
  });
  std::string page =
      "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>" + Html(title) +
      "</title>\n<style>body{font-family:sans-serif;margin:1.5em}table{border-collapse:collapse}"
      "td,th{border:1px solid #ccc;padding:4px 8px;vertical-align:top}th{background:#eee}"
      ".failed{color:#a33;font-weight:bold}img{width:320px;border:1px solid "
      "#ddd}</style></head><body>\n";
  page += "<h1>" + Html(title) +
          "</h1>\n<table><tr><th>take</th><th>status</th><th>warnings</th><th>gap map</th></tr>\n";
  for (const IndexRow& r : rows) {
    const std::string name =
        r.page.empty() ? Html(r.take) : "<a href=\"" + Html(r.page) + "\">" + Html(r.take) + "</a>";
    std::string warnings = std::to_string(r.warnings);
    for (const std::string& w : r.first_warnings) warnings += "<br>" + Html(w);
    if (!r.error.empty()) warnings = "<span class=\"failed\">" + Html(r.error) + "</span>";
    const std::string thumb = r.thumbnail.empty() ? ""
                                                  : "<a href=\"" + Html(r.page) + "\"><img src=\"" +
                                                        Html(r.thumbnail) + "\" alt=\"gap map of " +
                                                        Html(r.take) + "\"></a>";
    page += "<tr><td>" + name + "</td><td class=\"" + Html(r.status) + "\">" + Html(r.status) +
            "</td><td>" + warnings + "</td><td>" + thumb + "</td></tr>\n";
  }
  page += "</table>\n</body></html>\n";
  return Put(outputs, path, page);
}

}  // namespace mocap::tool
