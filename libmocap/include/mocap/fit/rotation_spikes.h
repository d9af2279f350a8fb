// Spikes on a joint's orientation track: samples whose rotation jumps away from its
// neighbours and comes back within a few frames (a glitch of the solve or of the capture),
// found and replaced the way FindSpikes does it for a marker (fit/fit.h), in the rotation
// space instead of R³.
//
// The test of a sample k is local, in the chart of rotation vectors around it,
// v_i = log(q_k* q_i) in degrees (so q_k is the origin and an angle from it is a length):
// the least-squares quadratic in time through its nearest `neighbours` valid samples a side
// (within `max_neighbour_rows`, at least two a side) predicts v(t_k); its length is the
// angle between the sample and what its neighbours say. The sample's deviation e_k is the
// largest such angle over the runs of up to max_spike_rows rows that hold it, each run left
// out of the quadratic (so that the rows of one glitch do not hide each other; the runs of
// two rows or more are tried only within max_spike_rows - 1 rows of a sample whose miss with
// itself alone left out passes a quarter of the track-wide threshold: a glitch's end rows
// stand out by more than that even where its middle rows hide each other). A
// sample is a candidate when e_k exceeds the threshold
//   max(outlier_min_deg, outlier_sigmas σ, local_factor · median over ±local_half_window rows
//       of the deviations with the sample alone left out),
// σ the track's jitter per axis (fit/rotation_noise.h), so the threshold follows the motion
// where the quadratic model is poor (a fast turn at a low rate). Then each cluster of
// consecutive candidates (a glitch and the neighbours it pulled along) is judged as runs: a
// run of up to `max_spike_rows` rows in it is a spike when the quadratic through the nearest
// rows outside it (spikes found so far left out) misses every row of the run by that row's
// threshold and by `rms_factor` times those neighbours' RMS distance from the quadratic
// (where the quadratic misses the neighbours too, the model is wrong there, not the
// sample). The run that passes best is taken, then the next among the cluster's rows left,
// until none passes: the run that is the glitch has clean neighbours, one that leaves a
// glitch row among them finds them scattered, one that takes in a good row finds it on the
// quadratic. A longer glitch is motion, kept.
//
// A run of spikes is replaced by the quadratic through the nearest non-spike neighbours on
// both sides (the chart centred at the last sample before the run), evaluated at its rows: a
// spherical quadratic across the glitch, q = q_c exp(v(t)). Samples at the track's ends,
// with fewer than two valid neighbours on one side, are never judged.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <vector>

#include "mocap/status.h"

namespace mocap {

struct RotationSpikeOptions {
  // The threshold is at least this many noise sigmas (per axis, measured or given; > 0).
  double outlier_sigmas = 10.0;
  // ... and at least this angle (degrees, >= 0): a glitch smaller than that is jitter.
  double outlier_min_deg = 2.0;
  // ... and at least this many times the median deviation of the samples within
  // local_half_window rows (>= 0; 0: off).
  double local_factor = 6.0;
  int local_half_window = 20;  // rows each side (in [1, 10000])
  // Neighbours a side in each quadratic (in [2, 50]), searched within max_neighbour_rows
  // rows of the sample or run (in [neighbours, 10000]).
  int neighbours = 4;
  int max_neighbour_rows = 12;
  // A candidate must also miss the quadratic by this many times the RMS distance of its
  // neighbours from it (>= 0).
  double rms_factor = 6.0;
  // Longest run of consecutive spike rows (in [1, 10]); a longer run is motion, kept.
  int max_spike_rows = 3;
  // The jitter sigma per axis in degrees; empty (the default): measured
  // (EstimateRotationNoise), never below noise_floor_deg (>= 0; a BVH printing 4 decimals
  // of a degree has a quantisation step of 1e-4 degrees).
  std::optional<double> noise_sigma_deg;
  double noise_floor_deg = 1e-4;

  // Ok, or kInvalidArgument naming the first field out of its range.
  Status Validate() const;
};

struct RotationSpikes {
  double noise_sigma_deg = 0.0;    // per axis, as used
  double threshold_deg = 0.0;      // the track-wide part: max(outlier_min_deg, sigmas σ)
  std::vector<Eigen::Index> rows;  // the spikes, increasing
  // Per row, the angle (degrees) between the sample and its neighbours' quadratic (the
  // candidate test's e_k; 0 where a sample could not be judged or is a gap).
  Eigen::VectorXd deviation_deg;
  // Per row, the threshold it was held to (the local part computed only where the deviation
  // passes the track-wide part).
  Eigen::VectorXd row_threshold_deg;
  // The input normalised and made sign-continuous, with the spike rows replaced (#rows by
  // 4, w x y z; gaps stay NaN).
  Eigen::MatrixX4d repaired_wxyz;
};

// `quaternions_wxyz`: #frames by 4 (w, x, y, z), evenly spaced in time, either sign, NaN rows
// gaps. Fails (kInvalidArgument) on invalid options or a row of zero norm.
Result<RotationSpikes> FindRotationSpikes(const Eigen::MatrixX4d& quaternions_wxyz,
                                          const RotationSpikeOptions& options = {});

}  // namespace mocap
