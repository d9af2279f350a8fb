// Segment economy after the refinement: neighbouring segments of a fitted motion path Q
// are merged into one cubic (their joint, a knot, removed) wherever the merged cubic still
// keeps every guarantee the path keeps. The segmentation splits at the worst sample and
// the refinement then lowers the error everywhere, so many joints are no longer needed;
// this removes them, left to right, growing each merged segment while it can.
//
// A merged cubic keeps the ends of its run (the outer joints) and, where a neighbour
// continues smoothly, their unit tangent directions, so Q stays tangent continuous (G1,
// the continuity the segmentation and the refinement keep; the handle lengths, as in the
// refinement, are free). Its handles are least squares on the run's samples (Schneider's
// lengths along the fixed tangents; at a corner or an end of the path, where there is no
// tangent to meet, the whole handle), with Newton reparameterisation, starting from the
// parameters the samples had (the run's share of the merged parameter chosen so that the
// speed is continuous at the removed joint: exact for pieces cut from one cubic). It is
// accepted only when
//   - every sample of the run is within the tolerance of it (true distance: the closest
//     point, by Newton from the sample's parameter; with a little slack for S, see
//     `tolerance_share`),
//   - the samples keep their order along it (parameters non-decreasing),
//   - between every two consecutive samples it keeps the rule between samples
//     (SegmentPathOptions::max_arc_ratio, measured as internal::BetweenSampleRatios does;
//     across the run's outer joints at most what the path had there, if that was more),
//   - its handles are at most `max_handle_ratio` times its chord.
// Joints where the path has a corner (tangent directions that differ, or a sample the
// segmentation kept as a corner) are never removed. Afterwards every per-sample field of
// the segmentation (segment_of, t, distance_mm) and its max_error_mm and max_arc_ratio are
// recomputed on the merged path; a merged segment that then breaks a guarantee (a sample
// that was closer to a neighbour before, say) is split back into the segments it came from.
#pragma once

#include <Eigen/Core>

#include "mocap/fit/segment_path.h"
#include "mocap/status.h"

namespace mocap {

struct MergeSegmentsOptions {
  // The tolerance the path meets (mm, > 0): a merged segment leaves no sample further than
  // this from Q. FitTrack passes the fit's.
  double tolerance_mm = 1.0;
  // ... and within this share of it: the slack the motion graph S needs to bring P(t) of
  // each sample within the tolerance too (S reaches a sample's closest point on Q only as
  // exactly as Q's arc-length tables allow; at the full tolerance, refits of resampled
  // motions missed it by up to 3 %). In (0, 1].
  double tolerance_share = 0.95;
  // The rule between samples (SegmentPathOptions::max_arc_ratio); 0 turns the check off.
  // FitTrack passes the segmentation's.
  double max_arc_ratio = 1.5;
  // A merged segment's handles at most this many times its chord (as in the
  // segmentation, SegmentPathOptions::max_handle_ratio); 0: no cap.
  double max_handle_ratio = 1.0;
  // Newton reparameterisation passes per trial merge (each followed by a new least-squares
  // fit of the handles).
  int reparameterizations = 3;
  // A trial is given up after the first fit when its error at the assigned parameters is
  // above this many tolerances (Schneider's threshold for reparameterising).
  double give_up_ratio = 2.0;
  // A merged segment covers at most this many samples: the trials refit all of a growing
  // run's samples, so an unbounded run would cost its length squared.
  int max_samples = 4096;

  // Ok, or kInvalidArgument naming the first option out of its range: tolerance_mm finite
  // and > 0, tolerance_share in (0, 1], the ratios finite and >= 0, reparameterizations in [0,
  // 100], give_up_ratio finite and >= 1, max_samples >= 2.
  Status Validate() const;
};

struct MergeReport {
  int segments_before = 0;
  int segments_after = 0;
  int trials = 0;    // merges tried
  int reverted = 0;  // merged segments split back when the whole path was measured again
};

// Merges segments of `segmentation` (a fit of `samples_mm`, #samples by 3, with its
// per-sample fields: from SegmentPath or RefinePath) in place. Errors: options out of range
// (MergeSegmentsOptions::Validate), a segmentation of other samples.
Result<MergeReport> MergeSegments(const Eigen::MatrixX3d& samples_mm,
                                  const MergeSegmentsOptions& options,
                                  PathSegmentation* segmentation);

}  // namespace mocap
