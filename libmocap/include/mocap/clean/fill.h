// Filling a marker's gaps the way the body moves, before the track is fitted. Three methods:
// - rigid (relational): markers that move rigidly with the gapped one carry it. They are
//   chosen per gap: valid through the gap and around it, the smallest spread of their
//   distance to the gapped marker over the frames around the gap (and, tried too, over the
//   whole take), at least three, not collinear. Each frame's best rigid transform of the partners
//   (Umeyama, without scale) places the gapped marker's coordinates in the partners' frame; those
//   coordinates are interpolated across the gap from their values and rates at both ends, so the
//   fill meets the captured motion with continuous position and velocity.
// - space-time: a cubic Hermite in time from the positions and velocities at both ends
//   (local quadratics through the valid frames each side), its handles no longer than the
//   chord plus the noise, so it cannot loop or overshoot the way a free segment can.
//   The velocities may be blended toward the chord's uniform rate (weights 1, 0.5, 0; 0 is
//   the straight line).
// - pca: a PCA model of the marker and up to pca_max_donors markers visible across the gap
//   (pca_fill.h, after Gloersen & Federolf 2016 with the time weighting of Tits et al.
//   2018), learnt on the frames near the gap; its miss at both ends carried across by a
//   Hermite, so that the fill meets the marker in position and rate. Two models compete:
//   the leading components (pca_model.variance_kept) and all of them.
// Every candidate (rigid where partners pass, pca where at least three donors are visible,
// and the three space-time weights) is tried on stretches of the marker's own samples next
// to the gap, as long as the gap, where the truth is known; the one that misses them least
// fills the gap (rigid first when no stretch can be tried; a pca model no stretch could
// test is not used), and its RMS there is the fill's expected_error_mm. A fill is checked
// before it is used: a point further from the gap's chord than the motion at both ends
// (and, for a donor fill, the donors' own motion) explains, or partners that lose their
// shape during the gap, reject the method; a gap that no method fills is left and
// reported. Gaps up to max_gap_s are filled by any method, up to max_donor_gap_s by donors
// only (there also a rigid fill from the take's three most rigid donors, its placements
// blended linearly, competes); gaps at the take's ends only by donors (nothing is
// extrapolated; trials there are filled from one side too). Points computed from the
// marker (derived_spread_mm) and non-marker points are never donors.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "mocap/clean/pca_fill.h"
#include "mocap/take/take.h"

namespace mocap {

enum class FillMethod { kRigid, kSpaceTime, kPca };
// "rigid", "space_time", "pca".
const char* FillMethodName(FillMethod method);

// The longest fill checked against the spike threshold (FillOptions::spike_threshold_mm): as
// long as the longest run of rows the spike search takes for one spike by default.
constexpr int64_t kSpikeCheckRows = 3;

struct FillOptions {
  // Gaps of up to this long (s) are filled by any method; longer ones only from donors.
  double max_gap_s = 0.5;
  // Gaps of up to this long (s) are filled from donors (rigid or pca) where at least three
  // are visible across the gap; max_gap_s still caps the space-time fills.
  double max_donor_gap_s = 2.0;
  // PCA fills (pca_fill.h): on. The model is learnt from up to pca_max_donors visible
  // markers (the most rigid with the marker over the take, at least three), on the frames
  // within pca_window_s of the gap where all are seen, weighted by a Gaussian in time of
  // sigma max(pca_time_sigma_s, the gap's length).
  bool pca = true;
  int pca_max_donors = 8;
  double pca_window_s = 10.0;
  double pca_time_sigma_s = 1.0;
  PcaModelOptions pca_model;
  // A point whose distance to the marker varies by less than this (mm, max - min) over the
  // frames both are seen is computed from it (a joint centre, a virtual marker): never its
  // donor.
  double derived_spread_mm = 0.001;
  // A fill whose expected error (the chosen method's RMS on stretches of the marker's own
  // samples, GapFill::expected_error_mm) exceeds this (mm) is kept but flagged.
  double low_confidence_mm = 10.0;
  // Rigid fills: on, and at the take's ends (the only fills there).
  bool rigid = true;
  bool fill_ends = true;
  // Space-time fills: on. Off, a gap is filled rigidly or not at all (what the partners say
  // of the marker, as the cleanup asks to tell a segment's motion from a spike).
  bool space_time = true;
  int min_partners = 3;
  int max_partners = 4;
  // The frames each side of a gap (where the marker is valid) on which partners are judged
  // and the marker's coordinates in their frame are taken: as many as the gap is long,
  // within these bounds.
  int context_min_frames = 10;
  int context_max_frames = 60;
  // Partners are rigid enough with the marker when its coordinates in their frame stay
  // within this RMS (mm) of a straight line in time over the frames each side (plus three
  // noise sigmas), and their own shape during the gap within the same figure.
  double max_local_rms_mm = 5.0;
  // Partners are not collinear: the second principal extent (RMS, mm) of their positions
  // is at least this.
  double min_spread_mm = 15.0;
  // Space-time fills: valid frames each side for the end positions and velocities.
  int end_frames = 4;
  // Each method is tried on up to this many stretches of the marker's own samples on each
  // side of the gap (as long as it, end_frames apart), where the truth is known; the one
  // that misses them least fills the gap. Over the real files 3 a side, against 1, brought
  // the fills worse than linear by more than 1 mm from 55 to 49 and every RMS down.
  int trials_per_side = 3;
  // Each Hermite handle is at most this times the chord between the gap's ends, plus
  // three noise sigmas.
  double handle_chord_factor = 1.0;
  // A fill of a gap of at most kSpikeCheckRows rows stands out when one of its points lies
  // further than this (mm) from the quadratic through the marker's valid neighbours (up to
  // 4 a side, at least 2): the method that misses the marker's own samples least among the
  // others that do not stand out fills the gap instead (if none, the one that stands out
  // least). The cleanup gives each marker's spike threshold, so that a cleanup of its
  // output does not take its fills for spikes. Empty (the default): no such check.
  std::optional<double> spike_threshold_mm;

  // Ok, or kInvalidArgument naming the first option out of its range: max_gap_s finite and
  // >= 0; 3 <= min_partners <= max_partners <= 32 (a rigid transform needs three points);
  // max_donor_gap_s, pca_window_s, pca_time_sigma_s, derived_spread_mm and
  // low_confidence_mm finite and >= 0; 3 <= pca_max_donors <= 64; pca_model's;
  // 1 <= context_min_frames <= context_max_frames <= 100000; max_local_rms_mm and
  // handle_chord_factor finite and > 0; min_spread_mm finite and >= 0; end_frames in
  // [1, 1000]; trials_per_side in [1, 20]; spike_threshold_mm, when given, finite and > 0.
  // FillGaps and CleanTake check them first.
  Status Validate() const;
};

struct GapFill {
  FrameRange rows;  // the gap
  FillMethod method = FillMethod::kSpaceTime;
  std::vector<int> partners;  // rigid and pca fills: the tracks that carried it (donors)
  // Space-time fills: how much of the ends' velocities the Hermite keeps (1: all; 0: the
  // straight line at uniform speed), chosen by trial (see FillGaps).
  double velocity_weight = 1.0;
  // Rigid fills: the largest of the marker's RMS in the partners' frame (around the gap)
  // and the partners' shape RMS during it (mm).
  double rigid_rms_mm = 0.0;
  // The chosen method's RMS error (mm) on stretches of the marker's own samples as long as
  // the gap, where the truth is known; NaN when no stretch could be tried.
  double expected_error_mm = std::numeric_limits<double>::quiet_NaN();
  bool refused = false;           // no method passed its check: left as a gap
  std::string reason;             // why a method was not used (empty when the first one was)
  Eigen::MatrixX3d positions_mm;  // rows.size() by 3; empty when refused
};

// Fills the gaps (NaN rows) of marker track `k` of `take` that are at most max_gap_s long
// (max_donor_gap_s from donors).
// `take`'s other tracks are read as partners at their valid rows only (so a caller removes
// spikes from every track first). `noise_sigma_mm` and `tolerance_mm` are the marker's.
// Returns the attempted fills in row order (filled or refused, with the reason); a gap at a
// take's end is refused unless donors fill it. Non-marker tracks get no fills and are
// never partners (nothing for k out of range or a non-marker track). Errors: options out of
// range (FillOptions::Validate).
Result<std::vector<GapFill>> FillGaps(const Take& take, size_t k, double noise_sigma_mm,
                                      double tolerance_mm, const FillOptions& options = {});
// The same with `marker` (as long as the take) in place of track k, the partners still read
// from `take`: what they say of another version of the marker (its spikes taken out, say)
// without copying the take. Nothing when the lengths differ.
Result<std::vector<GapFill>> FillGaps(const Take& take, size_t k, const Track& marker,
                                      double noise_sigma_mm, double tolerance_mm,
                                      const FillOptions& options = {});

}  // namespace mocap
