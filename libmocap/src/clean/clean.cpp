#include "mocap/clean/clean.h"

#include <oneapi/tbb/blocked_range.h>
#include <oneapi/tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <limits>
#include <set>
#include <string>
#include <utility>

#include "internal/body_repair.h"
#include "internal/number_text.h"
#include "mocap/io/bvh.h"
#include "mocap/take/limits.h"
#include "mocap/take/resample_linear.h"

namespace mocap {

const char* CleanWarningKindName(CleanWarningKind kind) {
  switch (kind) {
    case CleanWarningKind::kLongGapLeft:
      return "long_gap_left";
    case CleanWarningKind::kMostlyMissing:
      return "mostly_missing";
    case CleanWarningKind::kMissing:
      return "missing";
    case CleanWarningKind::kFillAtSharpTurn:
      return "fill_at_sharp_turn";
    case CleanWarningKind::kOutliers:
      return "outliers";
    case CleanWarningKind::kFitFailed:
      return "fit_failed";
    case CleanWarningKind::kKeptAsCaptured:
      return "kept_as_captured";
    case CleanWarningKind::kAnalogDropped:
      return "analog_dropped";
    case CleanWarningKind::kFillRefused:
      return "fill_refused";
    case CleanWarningKind::kRotationSpikes:
      return "rotation_spikes";
    case CleanWarningKind::kRotationsLeft:
      return "rotations_left";
    case CleanWarningKind::kLowConfidenceFill:
      return "low_confidence_fill";
    case CleanWarningKind::kSwap:
      return "swap";
    case CleanWarningKind::kTrackJump:
      return "track_jump";
  }
  return "unknown";
}

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int64_t kTurnMinRows = 3;  // the shortest fill checked for a sharp turn
constexpr int kFillRounds = 3;       // rounds of fills for the gaps the first round refused

// Calls body(k) for every track k in [0, count), in parallel (in the caller's task arena: a
// batch's --jobs bounds it, and a single cleanup uses every core). Each call must write only
// what belongs to its track.
template <typename Body>
void ForEachTrack(size_t count, const Body& body) {
  oneapi::tbb::parallel_for(oneapi::tbb::blocked_range<size_t>(0, count, 1),
                            [&](const oneapi::tbb::blocked_range<size_t>& r) {
                              for (size_t k = r.begin(); k != r.end(); ++k) body(k);
                            });
}

// The maximal runs of rows where `flag` holds.
std::vector<FrameRange> Runs(const std::vector<char>& flag) {
  std::vector<FrameRange> runs;
  for (int64_t i = 0; i < static_cast<int64_t>(flag.size()); ++i) {
    if (!flag[static_cast<size_t>(i)]) continue;
    if (!runs.empty() && runs.back().last == i - 1) {
      runs.back().last = i;
    } else {
      runs.push_back({i, i});
    }
  }
  return runs;
}

std::string Seconds(double s) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.3f s", s);
  return text;
}

// The angle (degrees) between the path's directions just before and just after a run of
// filled rows (Q's unit tangents there, which do not depend on the speed); 0 where the
// object covers less than `min_distance_mm` along the path across the run, since there the
// direction is the noise's.
double TurnAcross(const TrackFit& fit, const FrameRange& run, double rate_hz, double first_time_s,
                  double min_distance_mm) {
  const double before = first_time_s + static_cast<double>(run.first - 1) / rate_hz;
  const double after = first_time_s + static_cast<double>(run.last + 1) / rate_hz;
  for (const FitPiece& p : fit.pieces) {
    if (p.rows.first > run.first - 1 || p.rows.last < run.last + 1) continue;
    const Motion& m = p.motion;
    if (!(m.graph().Distance(after) - m.graph().Distance(before) > min_distance_mm)) return 0.0;
    const Eigen::Vector3d a = m.path().UnitTangent(m.PathParameter(before)),
                          b = m.path().UnitTangent(m.PathParameter(after));
    if (!(a.norm() > 0.5) || !(b.norm() > 0.5)) return 0.0;
    const double c = std::clamp(a.dot(b), -1.0, 1.0);
    return std::acos(c) * 180.0 / kPi;
  }
  return 0.0;
}

// Whether a BVH take's file stores this track's positions (a root's position channels);
// every other joint's position follows from rotations the cleanup does not change.
bool ReachesBvhFile(const Take& take, const std::string& name) {
  if (!take.bvh) return true;
  for (const BvhJoint& j : take.bvh->joints) {
    if (j.name == name) return j.parent < 0;
  }
  return false;
}

// A spike its rigid partners explain is the body's motion: where the partners as captured
// (their own spikes in) place the marker within half the spike threshold of its captured
// sample (so nearer it than its neighbours' fit, which a spike misses by the threshold),
// the whole segment moved so in that frame (a jolt, a frame captured off time), and the
// sample is kept. Asked of the captured partners, so that a cleanup of the output, where the
// partners were kept too, gives the same answer. The markers are asked in parallel.
//
// An explanation that leans on a spike is none: where a partner's sample in that frame is a
// spike the cleanup removes, the marker's sample goes too (points a model computed from a
// spiking marker carry its spike, and explain one another). That is settled afterwards, in
// rounds, since a sample given up so can be another marker's partner. The rows kept are
// taken out of each marker's spikes and returned per marker.
std::vector<std::vector<int64_t>> KeepSegmentMoves(const Take& take,
                                                   const FillOptions& fill_options,
                                                   std::vector<SpikeSearch>* spikes) {
  const size_t track_count = take.tracks.size();
  std::vector<std::vector<int64_t>> moves(track_count);
  if (take.bvh) return moves;
  // Per marker, the spike rows its partners explain, each with those partners.
  std::vector<std::vector<std::pair<int64_t, std::vector<int>>>> explained(track_count);
  FillOptions rigid_only = fill_options;
  rigid_only.space_time = false;
  rigid_only.pca = false;
  ForEachTrack(track_count, [&](size_t k) {
    const SpikeSearch& s = (*spikes)[k];
    const std::vector<int64_t>& rows = s.outliers;
    if (rows.empty()) return;
    Track without = take.tracks[k];
    for (int64_t r : rows)
      without.positions_mm.row(r).setConstant(std::numeric_limits<double>::quiet_NaN());
    // The options were checked with the cleanup's (CleanOptions::Validate): value() holds.
    // (Held in a local: a range-for over value() of a temporary would dangle.)
    const std::vector<GapFill> fills =
        FillGaps(take, k, without, s.noise.sigma_mm, s.tolerance_mm, rigid_only).value();
    for (const GapFill& f : fills) {
      if (f.refused || f.method != FillMethod::kRigid) continue;
      for (int64_t i = f.rows.first; i <= f.rows.last; ++i) {
        if (!std::binary_search(rows.begin(), rows.end(), i)) continue;
        const double off =
            (f.positions_mm.row(i - f.rows.first) - take.tracks[k].positions_mm.row(i)).norm();
        // On a cleanup's output the marker and its partners each moved by up to moved_mm.
        if (off <= 0.5 * s.threshold_mm + 2.0 * s.moved_mm)
          explained[k].emplace_back(i, f.partners);
      }
    }
  });
  // A row stays explained while none of its partners has a removed spike there; and a
  // sample given up so takes the partners that moved with it: theirs are spikes too.
  std::set<std::pair<size_t, int64_t>> removed, kept;  // (track, row)
  for (size_t k = 0; k < track_count; ++k) {
    for (int64_t r : (*spikes)[k].outliers) removed.emplace(k, r);
    for (const auto& [row, partners] : explained[k]) {
      removed.erase({k, row});
      kept.emplace(k, row);
    }
  }
  for (bool changed = true; changed;) {
    changed = false;
    for (size_t k = 0; k < track_count; ++k) {
      for (const auto& [row, partners] : explained[k]) {
        auto spike_there = [&, r = row](int p) {
          return removed.count({static_cast<size_t>(p), r}) > 0;
        };
        if (kept.count({k, row}) && std::any_of(partners.begin(), partners.end(), spike_there)) {
          kept.erase({k, row});
          removed.emplace(k, row);
          changed = true;
        }
        if (kept.count({k, row})) continue;
        for (int p : partners) {
          if (kept.erase({static_cast<size_t>(p), row}) == 0) continue;
          removed.emplace(static_cast<size_t>(p), row);
          changed = true;
        }
      }
    }
  }
  for (size_t k = 0; k < track_count; ++k) {
    std::vector<int64_t>& rows = (*spikes)[k].outliers;
    std::vector<int64_t> spikes_left;
    for (int64_t r : rows) (kept.count({k, r}) ? moves[k] : spikes_left).push_back(r);
    rows = std::move(spikes_left);
  }
  return moves;
}

// Every marker's fills, from the spike-free take `clear`, written into it. Then, with rigid
// fills on, the gaps no fill took (mostly at the take's ends, where only partners can carry
// a marker) again, in rounds, with every fill so far in `clear`: a partner gapped during
// them no longer stops a rigid fill (a cleanup of the output sees those partners whole, and
// would fill such gaps then). A gap no fill takes stays NaN in `clear`.
std::vector<std::vector<GapFill>> FillAllGaps(const Take& take,
                                              const std::vector<SpikeSearch>& spikes,
                                              const FillOptions& fill_options, Take* clear) {
  const size_t track_count = take.tracks.size();
  std::vector<std::vector<GapFill>> fills(track_count);
  // Each marker's fills are held to its spike threshold (FillOptions::spike_threshold_mm).
  auto marker_options = [&](size_t k) {
    FillOptions o = fill_options;
    if (spikes[k].threshold_mm > 0) o.spike_threshold_mm = spikes[k].threshold_mm;
    return o;
  };
  ForEachTrack(track_count, [&](size_t k) {
    const Track& t = take.tracks[k];
    if (t.IsMarker() && ReachesBvhFile(take, t.name) && t.ValidCount() >= 2) {
      fills[k] = FillGaps(*clear, k, spikes[k].noise.sigma_mm, spikes[k].tolerance_mm,
                          marker_options(k))
                     .value();  // options checked with the cleanup's
    }
  });
  if (!fill_options.rigid) return fills;
  auto has_refused = [](const std::vector<GapFill>& f) {
    return std::any_of(f.begin(), f.end(), [](const GapFill& g) { return g.refused; });
  };
  for (size_t k = 0; k < track_count; ++k) {
    for (const GapFill& f : fills[k]) {
      if (!f.refused)
        clear->tracks[k].positions_mm.middleRows(f.rows.first, f.rows.size()) = f.positions_mm;
    }
  }
  // Rounds until no refused gap is taken (a fill taken in one round can make a partner
  // whole for another marker in the next), at most kFillRounds.
  for (int round = 0; round < kFillRounds && std::any_of(fills.begin(), fills.end(), has_refused);
       ++round) {
    std::vector<std::vector<GapFill>> taken(track_count);
    ForEachTrack(track_count, [&](size_t k) {
      if (!has_refused(fills[k])) return;
      // The only gaps of this marker left in `clear` are its refused ones.
      std::vector<GapFill> again_fills =
          FillGaps(*clear, k, spikes[k].noise.sigma_mm, spikes[k].tolerance_mm, marker_options(k))
              .value();
      for (GapFill& again : again_fills) {
        if (!again.refused) taken[k].push_back(std::move(again));
      }
    });
    bool any = false;
    for (size_t k = 0; k < track_count; ++k) {
      for (GapFill& again : taken[k]) {
        for (GapFill& f : fills[k]) {
          if (!f.refused || f.rows.first != again.rows.first || f.rows.last != again.rows.last)
            continue;
          f = std::move(again);
          clear->tracks[k].positions_mm.middleRows(f.rows.first, f.rows.size()) = f.positions_mm;
          any = true;
        }
      }
    }
    if (!any) break;
  }
  return fills;
}

// What the cleanup made of one track: its report, its warnings and its fit (no pieces where
// it was not fitted).
struct TrackOutcome {
  MarkerCleanReport report;
  std::vector<CleanWarning> warnings;
  TrackFit fit;
};

// What every track's cleanup reads: the take, the options, both frame grids, and what the
// take-wide passes found (spikes, the spike-free take, the segment moves).
struct CleanContext {
  const Take& take;
  const CleanOptions& options;
  bool new_rate;
  FrameTimes in_times, out_times;
  const std::vector<SpikeSearch>& spikes;
  const Take& clear;
  const std::vector<std::vector<int64_t>>& segment_moves;
};

// Cleans track k (Run): its fills written in, fitted as a whole, and the fit written to
// `output` (the output take's copy of the track) at the output's frames, keeping every
// measured sample the fit misses by more than the tolerance. Touches nothing shared, so
// that the tracks can be cleaned in parallel.
class TrackCleaner {
 public:
  TrackCleaner(const CleanContext& c, size_t k, Track* output)
      : c_(c),
        k_(k),
        track_(c.take.tracks[k]),
        cleaned_(*output),
        in_frames_(c.in_times.count),
        out_frames_(c.out_times.count),
        rate_(c.take.frame_rate_hz) {}

  TrackOutcome Run(std::vector<GapFill>* track_fills);

 private:
  std::string RowsText(const FrameRange& r) const {
    const int64_t base = c_.take.first_frame + c_.take.frame_number_base;
    return "frames " + std::to_string(base + r.first) + "-" + std::to_string(base + r.last);
  }
  void Warn(CleanWarningKind kind, std::string message, FrameRange rows) {
    outcome_.warnings.push_back({track_.name, kind, std::move(message), rows});
  }
  void ReportFromRotations();
  void WarnIfMissing();
  Track WriteFillsIn(std::vector<GapFill> fills);
  Result<TrackFit> FitFilled(const Track& work) const;
  void LeaveAsItWas(const Status& why);
  void RecordFit(const TrackFit& fit);
  void MarkRows(const TrackFit& fit);
  Eigen::MatrixX3d CompareAtInput(const TrackFit& fit, const Track& work);
  void WriteOutput(const TrackFit& fit, Eigen::MatrixX3d at_input);
  void WarnOfGapsFillsAndSpikes(const TrackFit& fit);
  void WarnOfLowConfidence();

  const CleanContext& c_;
  const size_t k_;
  const Track& track_;
  Track& cleaned_;
  const int64_t in_frames_, out_frames_;
  const double rate_;
  TrackOutcome outcome_;
  MarkerCleanReport& m_ = outcome_.report;
  // Per input row: filled by this cleanup, covered by the fit, a spike.
  std::vector<char> fill_row_, covered_, outlier_;
};

TrackOutcome TrackCleaner::Run(std::vector<GapFill>* track_fills) {
  m_.name = track_.name;
  m_.kind = track_.kind;
  if (!track_.IsMarker()) {
    // Carried through: at the input's rate untouched, at another linear in time.
    if (c_.new_rate) cleaned_ = ResampleLinear(track_, c_.take, c_.out_times);
    return std::move(outcome_);
  }
  m_.valid_frames = track_.ValidCount();
  m_.gaps_found = GapRanges(track_);
  if (!ReachesBvhFile(c_.take, track_.name)) {
    ReportFromRotations();
    return std::move(outcome_);
  }
  WarnIfMissing();
  const Track work = WriteFillsIn(std::move(*track_fills));
  Result<TrackFit> fit = FitFilled(work);
  if (!fit.ok()) {
    LeaveAsItWas(fit.status());
    return std::move(outcome_);
  }
  fit->outliers = c_.spikes[k_].outliers;
  RecordFit(*fit);
  MarkRows(*fit);
  Eigen::MatrixX3d at_input = CompareAtInput(*fit, work);
  WriteOutput(*fit, std::move(at_input));
  WarnOfGapsFillsAndSpikes(*fit);
  outcome_.fit = std::move(fit).value();
  return std::move(outcome_);
}

// A BVH joint other than a root: its track follows from the cleaned rotations
// (CleanBvhRotations, then forward kinematics in CleanTake).
void TrackCleaner::ReportFromRotations() {
  m_.from_rotations = true;
  m_.gaps_left = m_.gaps_found;
}

void TrackCleaner::WarnIfMissing() {
  if (m_.valid_frames == 0) {
    Warn(CleanWarningKind::kMissing, "no valid sample in the whole take", {0, in_frames_ - 1});
  } else if (static_cast<double>(in_frames_ - m_.valid_frames) >
             c_.options.mostly_missing_fraction * static_cast<double>(in_frames_)) {
    Warn(CleanWarningKind::kMostlyMissing,
         "missing for " + std::to_string(in_frames_ - m_.valid_frames) + " of " +
             std::to_string(in_frames_) + " frames",
         {0, in_frames_ - 1});
  }
}

// The fills, written into the marker's spike-free track, which is then fitted as a whole:
// every remaining gap (too long, or no fill passed its check) splits the fit.
Track TrackCleaner::WriteFillsIn(std::vector<GapFill> fills) {
  Track work = c_.clear.tracks[k_];
  fill_row_.assign(static_cast<size_t>(in_frames_), 0);
  for (const GapFill& f : fills) {
    if (f.refused) {
      // A gap at a take's end without donors is simply left: nothing to report; nor is a
      // gap longer than max_gap_s that no donor took (a long gap left, flagged as such).
      const bool at_end = f.rows.first == 0 || f.rows.last == in_frames_ - 1;
      const bool long_gap =
          static_cast<double>(f.rows.size()) > c_.options.fit.max_gap_s * rate_ + 1e-9;
      if (!at_end && !long_gap) m_.refused_fills.push_back(f);
      continue;
    }
    work.positions_mm.middleRows(f.rows.first, f.rows.size()) = f.positions_mm;
    if (work.residuals.size() == in_frames_)
      work.residuals.segment(f.rows.first, f.rows.size()).setZero();
    for (int64_t i = f.rows.first; i <= f.rows.last; ++i) fill_row_[static_cast<size_t>(i)] = 1;
    FillRecord record{f.rows, f.method, {}, f.reason, f.expected_error_mm};
    for (int p : f.partners) record.partners.push_back(c_.take.tracks[static_cast<size_t>(p)].name);
    m_.fills.push_back(std::move(record));
  }
  return work;
}

Result<TrackFit> TrackCleaner::FitFilled(const Track& work) const {
  const SpikeSearch& spikes = c_.spikes[k_];
  FitOptions fit_options = c_.options.fit;
  fit_options.remove_outliers = false;  // found above, on the captured samples
  fit_options.max_gap_s = 0.0;          // the gaps worth filling are filled
  if (spikes.noise.sigma_mm > 0) fit_options.noise_sigma_mm = spikes.noise.sigma_mm;
  if (spikes.tolerance_mm > 0) fit_options.tolerance_mm = spikes.tolerance_mm;
  // That tolerance is the automatic one (from the noise), which Q meets without following
  // the noise: no leaned second fit (FitOptions::lean_fraction) and no merged segments
  // (FitOptions::merge_path), as in a fit at the automatic tolerance.
  if (!c_.options.fit.tolerance_mm) {
    fit_options.lean_fraction = 0.0;
    fit_options.merge_path = false;
  }
  if (work.ValidCount() < 2)
    return Status(ErrorCode::kInvalidArgument, "fewer than two valid samples");
  return FitTrack(work, rate_, c_.take.first_frame, fit_options);
}

// Nothing to fit: the marker is written as it came (resampling would invent samples).
void TrackCleaner::LeaveAsItWas(const Status& why) {
  if (m_.valid_frames > 0)
    Warn(CleanWarningKind::kFitFailed, "left as it was: " + why.message(), {});
  m_.gaps_left = m_.gaps_found;
  m_.fills.clear();
  m_.refused_fills.clear();
  if (c_.new_rate) {
    cleaned_.positions_mm =
        Eigen::MatrixX3d::Constant(out_frames_, 3, std::numeric_limits<double>::quiet_NaN());
    cleaned_.residuals = Eigen::VectorXd::Constant(out_frames_, -1.0);
  }
}

void TrackCleaner::RecordFit(const TrackFit& fit) {
  m_.fitted = true;
  m_.noise_sigma_mm = fit.noise.sigma_mm;
  m_.tolerance_mm = fit.tolerance_mm;
  m_.outliers = fit.outliers;
  m_.segment_moves = c_.segment_moves[k_];
  // A cleanup of this output judges by it (no capture has a metre of noise: a larger
  // estimate, from a wild marker or a unit mistake, is recorded at the limit).
  cleaned_.capture_sigma_mm = std::min(fit.noise.sigma_mm, kMaxCaptureSigmaMm);
  m_.segments = fit.segments;
  m_.graph_keys = fit.graph_keys;
}

// Rows the fit covers, the input's spikes, and the gaps filled and left.
void TrackCleaner::MarkRows(const TrackFit& fit) {
  covered_.assign(static_cast<size_t>(in_frames_), 0);
  outlier_.assign(static_cast<size_t>(in_frames_), 0);
  for (const FitPiece& p : fit.pieces) {
    for (int64_t i = p.rows.first; i <= p.rows.last; ++i) covered_[static_cast<size_t>(i)] = 1;
  }
  for (int64_t i : fit.outliers) outlier_[static_cast<size_t>(i)] = 1;
  std::vector<char> filled(static_cast<size_t>(in_frames_), 0),
      left(static_cast<size_t>(in_frames_), 0);
  for (int64_t i = 0; i < in_frames_; ++i) {
    const size_t j = static_cast<size_t>(i);
    // A BVH take cannot hold gaps: a spike no fill bridges stays in.
    if (c_.take.bvh && outlier_[j] && !fill_row_[j]) outlier_[j] = 0;
    const bool missing = !track_.IsValid(i) || outlier_[j];
    filled[j] = missing && fill_row_[j];
    left[j] = missing && !fill_row_[j];
  }
  if (c_.take.bvh) {
    std::vector<int64_t> removed;
    for (int64_t i : m_.outliers) {
      if (outlier_[static_cast<size_t>(i)]) removed.push_back(i);
    }
    m_.outliers = std::move(removed);
  }
  m_.gaps_filled = Runs(filled);
  m_.gaps_left = Runs(left);
}

// The fit at the input's frames: the change it makes, and (at the input's rate) the
// output. Where the fit misses a measured sample by more than the tolerance, the output
// keeps the sample as captured, so that no valid sample moves by more than the
// tolerance; such frames are counted and flagged. A filled frame likewise keeps its fill.
Eigen::MatrixX3d TrackCleaner::CompareAtInput(const TrackFit& fit, const Track& work) {
  Eigen::MatrixX3d at_input = ResampleFit(fit, c_.in_times);
  // A BVH root's position channels follow its rotations' rule (bvh_rotations.h): jitter is
  // left as captured unless the rotations are smoothed, so that the file's rows keep their
  // text and cleaning the output again changes nothing. Spikes and fills still change.
  const bool keep_captured = c_.take.bvh && !c_.new_rate && !c_.options.rotations.smooth;
  double sum2 = 0.0;
  int64_t n = 0;
  std::vector<char> kept_raw(static_cast<size_t>(in_frames_), 0);
  for (int64_t i = 0; i < in_frames_; ++i) {
    const size_t j = static_cast<size_t>(i);
    if (fill_row_[j]) {
      if (!c_.new_rate &&
          !((at_input.row(i) - work.positions_mm.row(i)).norm() <= fit.tolerance_mm)) {
        at_input.row(i) = work.positions_mm.row(i);
      }
      continue;
    }
    if (!track_.IsValid(i) || outlier_[j] || !covered_[j]) continue;
    if (keep_captured) {
      at_input.row(i) = track_.positions_mm.row(i);
      ++n;
      continue;
    }
    double d = (at_input.row(i) - track_.positions_mm.row(i)).norm();
    if (!c_.new_rate && d > fit.tolerance_mm) {
      at_input.row(i) = track_.positions_mm.row(i);
      kept_raw[j] = 1;
      ++m_.frames_kept_as_captured;
      d = 0.0;
    }
    sum2 += d * d;
    m_.max_change_mm = std::max(m_.max_change_mm, d);
    ++n;
  }
  if (m_.frames_kept_as_captured > 0) {
    const std::vector<FrameRange> runs = Runs(kept_raw);
    Warn(CleanWarningKind::kKeptAsCaptured,
         std::to_string(m_.frames_kept_as_captured) +
             " frames kept as captured where the fit missed them by more than " +
             "the tolerance (first at " + RowsText(runs.front()) + "); check the marker there",
         runs.front());
  }
  m_.rms_change_mm = n > 0 ? std::sqrt(sum2 / static_cast<double>(n)) : 0.0;
  return at_input;
}

void TrackCleaner::WriteOutput(const TrackFit& fit, Eigen::MatrixX3d at_input) {
  if (c_.new_rate) {
    cleaned_.positions_mm = ResampleFit(fit, c_.out_times);
    cleaned_.residuals = Eigen::VectorXd::Zero(out_frames_);
    for (int64_t i = 0; i < out_frames_; ++i) {
      if (!cleaned_.positions_mm.row(i).allFinite()) cleaned_.residuals[i] = -1.0;
    }
    return;
  }
  const bool has_residuals = track_.residuals.size() == in_frames_;
  cleaned_.positions_mm = std::move(at_input);
  cleaned_.residuals = Eigen::VectorXd::Zero(in_frames_);
  for (int64_t i = 0; i < in_frames_; ++i) {
    const size_t j = static_cast<size_t>(i);
    if (!covered_[j]) {
      // Outside the fit: a valid sample stays as it was (a lone sample between long
      // gaps, a BVH spike at an end); a gap stays a gap.
      const bool keep = track_.IsValid(i) && !outlier_[j];
      cleaned_.positions_mm.row(i) =
          keep ? Eigen::RowVector3d(track_.positions_mm.row(i))
               : Eigen::RowVector3d::Constant(std::numeric_limits<double>::quiet_NaN());
      cleaned_.residuals[i] = keep ? (has_residuals ? track_.residuals[i] : 0.0) : -1.0;
    } else if (track_.IsValid(i) && !outlier_[j] && has_residuals && track_.residuals[i] >= 0.0) {
      cleaned_.residuals[i] = track_.residuals[i];  // a measured sample keeps its residual
    }
  }
}

// A fill whose method missed the marker's own samples by more than low_confidence_mm (RMS)
// is kept, and pointed at.
void TrackCleaner::WarnOfLowConfidence() {
  const double bound = c_.options.fill.low_confidence_mm;
  for (const FillRecord& g : m_.fills) {
    if (!(g.expected_error_mm > bound)) continue;
    char text[96];
    std::snprintf(text, sizeof(text), " by %s with an expected error of %.1f mm (above %g mm)",
                  FillMethodName(g.method), g.expected_error_mm, bound);
    Warn(CleanWarningKind::kLowConfidenceFill,
         "filled " + RowsText(g.rows) + text + "; check the fill", g.rows);
  }
}

// Warnings a person should look at.
void TrackCleaner::WarnOfGapsFillsAndSpikes(const TrackFit& fit) {
  const double max_gap_rows = c_.options.fit.max_gap_s * rate_;
  for (const FrameRange& g : m_.gaps_left) {
    if (static_cast<double>(g.size()) > max_gap_rows) {
      Warn(CleanWarningKind::kLongGapLeft,
           "gap of " + Seconds(static_cast<double>(g.size()) / rate_) + " (" + RowsText(g) +
               ") left unfilled",
           g);
    }
  }
  for (const GapFill& f : m_.refused_fills) {
    Warn(CleanWarningKind::kFillRefused, RowsText(f.rows) + " left as a gap: " + f.reason, f.rows);
  }
  // A fill of a frame or two cannot cut a corner by much, and where the object hardly
  // moves its direction is noise: only space-time fills of kTurnMinRows or more across
  // which the object covers more than three noise sigmas along its path are checked (a
  // rigid fill follows its partners round the corner).
  const double min_distance = 3.0 * fit.noise.sigma_mm;
  for (const FillRecord& g : m_.fills) {
    if (g.rows.size() < kTurnMinRows || g.method != FillMethod::kSpaceTime) continue;
    const double turn = TurnAcross(fit, g.rows, rate_, c_.take.StartTime(), min_distance);
    if (turn > c_.options.sharp_turn_deg) {
      char angle[32];
      std::snprintf(angle, sizeof(angle), "%.0f", turn);
      Warn(CleanWarningKind::kFillAtSharpTurn,
           "filled " + RowsText(g.rows) + " where the motion turns by " + angle +
               " degrees; check the fill",
           g.rows);
    }
  }
  WarnOfLowConfidence();
  if (m_.outliers.size() > 0 &&
      static_cast<double>(m_.outliers.size()) > 0.05 * static_cast<double>(m_.valid_frames)) {
    Warn(CleanWarningKind::kOutliers,
         std::to_string(m_.outliers.size()) + " of " + std::to_string(m_.valid_frames) +
             " samples removed as spikes; check the marker",
         {});
  }
}

}  // namespace

Status CleanOptions::Validate() const {
  if (rate_hz && (!(*rate_hz > 0.0) || !std::isfinite(*rate_hz))) {
    return Status(ErrorCode::kInvalidArgument,
                  "the output rate must be a positive number of Hz (or empty to keep the input's)");
  }
  if (!(mostly_missing_fraction >= 0.0) || !std::isfinite(mostly_missing_fraction))
    return Status(ErrorCode::kInvalidArgument, "mostly_missing_fraction must be finite, >= 0");
  if (!(sharp_turn_deg >= 0.0) || !std::isfinite(sharp_turn_deg))
    return Status(ErrorCode::kInvalidArgument, "sharp_turn_deg must be a finite angle, >= 0");
  if (Status s = fill.Validate(); !s.ok()) return s;
  if (Status s = rotations.Validate(); !s.ok()) return s;
  if (Status s = body.Validate(); !s.ok()) return s;
  if (Status s = swaps.Validate(); !s.ok()) return s;
  if (Status s = track_jumps.Validate(); !s.ok()) return s;
  return fit.Validate();
}

namespace {

// The output's frames: the input's, or another rate over the same time span.
struct OutputGrid {
  bool new_rate = false;
  FrameTimes in_times, out_times;
  int64_t first_frame = 0;
};

Result<OutputGrid> PlanOutputGrid(const Take& take, const CleanOptions& options) {
  OutputGrid g;
  g.new_rate = options.rate_hz &&
               std::abs(*options.rate_hz - take.frame_rate_hz) > 1e-9 * take.frame_rate_hz;
  if (g.new_rate && take.bvh) {
    return Status(
        ErrorCode::kInvalidArgument,
        "a BVH take keeps its frames (its rotations are not resampled); leave out the rate");
  }
  const int64_t in_frames = take.FrameCount();
  const double rate = take.frame_rate_hz;
  g.in_times = FrameTimes{take.StartTime(), rate, in_frames};
  const double out_rate = g.new_rate ? *options.rate_hz : rate;
  int64_t out_first = take.first_frame, out_frames = in_frames;
  if (g.new_rate) {
    if (!(out_rate >= kMinOutputRateHz && out_rate <= kMaxFrameRateHz)) {
      return Status(ErrorCode::kInvalidArgument,
                    "the output rate " + internal::NumberText(out_rate) + " Hz is outside [" +
                        internal::NumberText(kMinOutputRateHz) + ", " +
                        internal::NumberText(kMaxFrameRateHz) + "] Hz");
    }
    const double frames = (take.EndTime() - take.StartTime()) * out_rate + 1;
    if (Status s = CheckTakeSize(frames, static_cast<double>(take.tracks.size()),
                                 "at " + internal::NumberText(out_rate) + " Hz the output");
        !s.ok()) {
      return s;
    }
    out_first = static_cast<int64_t>(std::ceil(take.StartTime() * out_rate - 1e-9));
    const int64_t out_last = static_cast<int64_t>(std::floor(take.EndTime() * out_rate + 1e-9));
    out_frames = std::max<int64_t>(0, out_last - out_first + 1);
  }
  g.out_times = FrameTimes{static_cast<double>(out_first) / out_rate, out_rate, out_frames};
  g.first_frame = out_first;
  return g;
}

// Every marker's spikes, in parallel.
std::vector<SpikeSearch> FindAllSpikes(const Take& take, const FitOptions& options) {
  std::vector<SpikeSearch> spikes(take.tracks.size());
  ForEachTrack(take.tracks.size(), [&](size_t k) {
    const Track& track = take.tracks[k];
    if (track.IsMarker() && ReachesBvhFile(take, track.name) && track.ValidCount() >= 2)
      spikes[k] = FindSpikes(track, options);
  });
  return spikes;
}

// The take with every marker's spikes made gaps: what the fills read, so that a partner's
// spike does not carry into another marker's fill.
Take SpikeFreeTake(const Take& take, const std::vector<SpikeSearch>& spikes) {
  Take clear = take;
  for (size_t k = 0; k < take.tracks.size(); ++k) {
    for (int64_t r : spikes[k].outliers)
      clear.tracks[k].positions_mm.row(r).setConstant(std::numeric_limits<double>::quiet_NaN());
  }
  return clear;
}

// The file's other parts that follow the frames: C3D camera masks (a filled or removed
// sample was seen by no camera) and analog data (left out at another rate).
void CarryFrameData(const Take& take, const OutputGrid& grid, CleanReport* report, Take* out) {
  if (!out->c3d) return;
  C3dRecord& c3d = *out->c3d;
  const bool masks_fit = c3d.camera_masks.rows() == take.FrameCount() &&
                         c3d.camera_masks.cols() == static_cast<Eigen::Index>(take.tracks.size());
  if (grid.new_rate || !masks_fit) {
    c3d.camera_masks.setZero(grid.out_times.count, static_cast<Eigen::Index>(take.tracks.size()));
  } else {
    for (size_t k = 0; k < take.tracks.size(); ++k) {
      for (const FrameRange& g : report->markers[k].gaps_filled) {
        for (int64_t i = g.first; i <= g.last; ++i)
          c3d.camera_masks(i, static_cast<Eigen::Index>(k)) = 0;
      }
    }
  }
  if (grid.new_rate && c3d.analog.size() > 0) {
    report->warnings.push_back(
        {"",
         CleanWarningKind::kAnalogDropped,
         "the " + std::to_string(c3d.analog.cols()) +
             " analog channels follow the input's frames and are left out at the new rate",
         {}});
    c3d.analog.resize(0, 0);
    c3d.analog_samples_per_frame = 0;
  }
}

// The report's totals over the markers, and the warning for BVH findings.
void SummariseReport(CleanReport* report) {
  for (const MarkerCleanReport& m : report->markers) {
    if (m.kind != PointKind::kMarker) {
      ++report->non_marker_points;
      continue;
    }
    if (m.from_rotations) continue;
    for (const FillRecord& f : m.fills) {
      ++(f.method == FillMethod::kRigid ? report->rigid_fills
         : f.method == FillMethod::kPca ? report->pca_fills
                                        : report->space_time_fills);
    }
    report->fills_refused += static_cast<int64_t>(m.refused_fills.size());
    report->gaps_found += static_cast<int64_t>(m.gaps_found.size());
    report->gaps_filled += static_cast<int64_t>(m.gaps_filled.size());
    report->gaps_left += static_cast<int64_t>(m.gaps_left.size());
    for (const FrameRange& g : m.gaps_filled) report->frames_filled += g.size();
    report->outliers += static_cast<int64_t>(m.outliers.size());
    report->segment_moves += static_cast<int64_t>(m.segment_moves.size());
    report->max_change_mm = std::max(report->max_change_mm, m.max_change_mm);
  }
  for (const CleanWarning& w : report->warnings)
    report->low_confidence_fills += w.kind == CleanWarningKind::kLowConfidenceFill ? 1 : 0;
  for (const JointRotationReport& j : report->rotations) {
    const int64_t spikes = static_cast<int64_t>(j.spike_rows.size());
    report->rotation_spikes += spikes;
    report->euler_wraps += j.euler_wraps;
    report->gimbal_flips += j.gimbal_flips;
    report->rotation_rows_changed += j.rows_changed;
    report->max_rotation_change_deg = std::max(report->max_rotation_change_deg, j.max_change_deg);
    if (spikes > 0 &&
        static_cast<double>(spikes) > 0.05 * static_cast<double>(report->input_frames)) {
      report->warnings.push_back({j.name,
                                  CleanWarningKind::kRotationSpikes,
                                  std::to_string(spikes) + " of " +
                                      std::to_string(report->input_frames) +
                                      " rows replaced as rotation spikes; check the joint",
                                  {}});
    }
  }
}

// A BVH take's rotations cleaned (bvh_rotations.h) into the output's record, and every
// joint other than a root given the forward kinematics of the cleaned rows (the roots'
// position channels as the writer puts them from their cleaned tracks). Where the rotations
// cannot be cleaned they stay as read, with a warning, and the joints keep their tracks.
void CleanRotations(const Take& take, const BvhRotationCleanOptions& options, CleanResult* result) {
  Take& out = result->take;
  CleanReport& report = result->report;
  Result<BvhRotationClean> cleaned = CleanBvhRotations(std::move(*out.bvh), options);
  if (!cleaned.ok()) {
    out.bvh = take.bvh;  // moved from above: the input's, as read
    report.warnings.push_back({"",
                               CleanWarningKind::kRotationsLeft,
                               "the rotations are left as read: " + cleaned.status().message(),
                               {}});
    return;
  }
  out.bvh = std::move(cleaned->record);
  report.rotations = std::move(cleaned->joints);
  const BvhRecord& r = *out.bvh;
  std::vector<int> track_of(r.joints.size(), -1);
  for (size_t j = 0; j < r.joints.size(); ++j) {
    for (size_t k = 0; k < out.tracks.size(); ++k) {
      if (out.tracks[k].name == r.joints[j].name && out.tracks[k].IsMarker())
        track_of[j] = static_cast<int>(k);
    }
  }
  const int64_t frames = static_cast<int64_t>(r.motion_text.size());
  std::vector<double> sum2(out.tracks.size(), 0.0);
  for (int64_t f = 0; f < frames && out.FrameCount() == frames; ++f) {
    Eigen::VectorXd row = r.motion.row(f).transpose();
    for (size_t j = 0; j < r.joints.size(); ++j) {
      const BvhJoint& joint = r.joints[j];
      if (joint.parent >= 0 || track_of[j] < 0) continue;
      const Track& root = out.tracks[static_cast<size_t>(track_of[j])];
      if (!root.IsValid(f)) continue;
      for (size_t c = 0; c < joint.channels.size(); ++c) {
        const int axis = static_cast<int>(joint.channels[c]);
        if (axis > 2) continue;  // a rotation
        row[joint.first_channel + static_cast<int>(c)] =
            root.positions_mm(f, axis) / r.unit_mm - joint.offset[axis];
      }
    }
    const std::vector<Eigen::Vector3d> p = BvhJointPositions(r, row);
    for (size_t j = 0; j < r.joints.size(); ++j) {
      if (r.joints[j].parent < 0 || track_of[j] < 0) continue;
      const size_t k = static_cast<size_t>(track_of[j]);
      const double d = (p[j].transpose() - take.tracks[k].positions_mm.row(f)).norm();
      out.tracks[k].positions_mm.row(f) = p[j].transpose();
      MarkerCleanReport& m = report.markers[k];
      m.max_change_mm = std::max(m.max_change_mm, d);
      sum2[k] += d * d;
    }
  }
  for (size_t k = 0; k < out.tracks.size(); ++k) {
    MarkerCleanReport& m = report.markers[k];
    if (m.from_rotations && frames > 0)
      m.rms_change_mm = std::sqrt(sum2[k] / static_cast<double>(frames));
  }
}

}  // namespace

Result<CleanResult> CleanTake(const Take& input, const CleanOptions& options) {
  if (Status s = input.Validate(); !s.ok()) return s;
  if (Status s = options.Validate(); !s.ok()) return s;
  Result<OutputGrid> grid = PlanOutputGrid(input, options);
  if (!grid.ok()) return grid.status();

  CleanResult result;
  CleanReport& report = result.report;
  // The body first: swaps relabelled back and track jumps cut; the rest works on that take.
  Take repaired = input;
  if (Status s = internal::RepairBody(input, options, &repaired, &report); !s.ok()) return s;
  const Take& take = repaired;
  Take& out = result.take;
  out = take;  // the input's rate and frames until the fills below are found
  report.input_rate_hz = take.frame_rate_hz;
  report.output_rate_hz = grid->out_times.rate_hz;
  report.input_frames = take.FrameCount();
  report.output_frames = grid->out_times.count;

  // Spikes first; those the marker's rigid partners explain are kept; then every marker's
  // fills from the spike-free take.
  const size_t track_count = take.tracks.size();
  std::vector<SpikeSearch> spikes = FindAllSpikes(take, options.fit);
  FillOptions fill_options = options.fill;
  fill_options.max_gap_s = options.fit.max_gap_s;
  const std::vector<std::vector<int64_t>> segment_moves =
      fill_options.rigid ? KeepSegmentMoves(take, fill_options, &spikes)
                         : std::vector<std::vector<int64_t>>(track_count);
  Take clear = SpikeFreeTake(take, spikes);
  std::vector<std::vector<GapFill>> all_fills = FillAllGaps(take, spikes, fill_options, &clear);

  out.frame_rate_hz = grid->out_times.rate_hz;
  out.first_frame = grid->first_frame;
  // Every track's fit, the bulk of the work, in parallel, then the reports in the tracks'
  // order (the same whatever the number of threads).
  const CleanContext context{take,   options, grid->new_rate, grid->in_times, grid->out_times,
                             spikes, clear,   segment_moves};
  std::vector<TrackOutcome> outcomes(track_count);
  ForEachTrack(track_count, [&](size_t k) {
    outcomes[k] = TrackCleaner(context, k, &out.tracks[k]).Run(&all_fills[k]);
  });
  for (size_t k = 0; k < track_count; ++k) {
    // The gaps found and the samples seen are the input's (the body's cuts are filled gaps).
    if (input.tracks[k].IsMarker()) {
      outcomes[k].report.gaps_found = GapRanges(input.tracks[k]);
      outcomes[k].report.valid_frames = input.tracks[k].ValidCount();
    }
  }
  for (TrackOutcome& o : outcomes) {
    report.markers.push_back(std::move(o.report));
    report.warnings.insert(report.warnings.end(), std::make_move_iterator(o.warnings.begin()),
                           std::make_move_iterator(o.warnings.end()));
    result.fits.push_back(std::move(o.fit));
  }
  CarryFrameData(take, *grid, &report, &out);
  if (take.bvh) CleanRotations(take, options.rotations, &result);
  SummariseReport(&report);
  return result;
}

}  // namespace mocap
