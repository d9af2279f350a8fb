// What a take's markers say of the body: which move together. For every pair of marker
// tracks, the median and spread (1.4826 x the MAD: robust to stretches where one of them is
// swapped or jumped) of their distance over the frames where both are seen. From those:
// - segments: groups of markers whose pairwise spreads all stay within segment_spread_mm;
// - each marker's donors: the markers whose distance to it spreads least;
// - derived points: points whose distance to another point never varies (a joint centre or a
//   virtual marker a model computed from the markers); they are never donors and are not
//   checked for swaps or jumps;
// - placement: triples of donors, rigid among themselves, with the marker's coordinates in
//   each triple's frame (the median over the take), so that at any frame the donors say
//   where the marker should be (BodyMisfit). Swaps (swaps.h) and track jumps (track_jumps.h)
//   are found with it.
// Only markers are part of it (never angles, forces, ...), and of a BVH take only the roots
// (its other joints follow from rotations).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "mocap/status.h"
#include "mocap/take/take.h"

namespace mocap {

struct BodyModelOptions {
  // Each pair is measured on at most this many frames, every k-th of the take (the same
  // frames every run), to bound the cost: 2000 frames give the median to well under the
  // spread.
  int max_pair_frames = 2000;
  // A pair is measured only over at least this many frames where both are seen.
  int min_common_frames = 20;
  // Markers whose pairwise distance spreads all stay within this (mm) form a segment.
  double segment_spread_mm = 4.0;
  // A point whose distance to another spreads less than this (mm, or half the coarser of
  // the two points' storage steps) is computed from it: derived.
  double derived_spread_mm = 0.001;
  // A marker's donors: up to max_donors other markers whose distance to it spreads at most
  // max_donor_spread_mm, the least spread first.
  int max_donors = 6;
  double max_donor_spread_mm = 10.0;
  // Triples of donors that place the marker: up to this many, each with sides of at least
  // min_triangle_mm and a height of at least half that (not collinear).
  int max_triples = 4;
  double min_triangle_mm = 30.0;
  // A marker is off its place when its donors put it further away than
  // max(off_min_mm, off_factor x its median misfit over the take).
  double off_min_mm = 20.0;
  double off_factor = 6.0;
  // A marker whose donors place it worse than this (mm, the median misfit over the take) is
  // not checked: its tolerance would be wider than the swaps and jumps it should catch.
  double max_misfit_mm = 6.0;
  // Donors the user gives (marker name -> donor names, from the clean config's "donors"):
  // these come first, before the measured ones. `donors_source` names where they were given
  // (the config file), for errors.
  std::map<std::string, std::vector<std::string>> donors;
  std::string donors_source;

  // Ok, or kInvalidArgument naming the first option out of range: max_pair_frames in
  // [10, 1000000]; min_common_frames in [3, max_pair_frames]; max_donors in [3, 32];
  // max_triples in [1, 20]; the mm figures finite, segment/donor spreads, off_min_mm and
  // max_misfit_mm > 0,
  // derived_spread_mm and min_triangle_mm >= 0, off_factor > 0.
  Status Validate() const;
};

// A donor of a marker and how their distance behaved over the take.
struct BodyDonor {
  int track = -1;
  double median_mm = 0.0;
  double spread_mm = 0.0;
};

// Three donors rigid among themselves and the marker's coordinates in their frame (origin
// at a, x toward b, z normal to the plane of a, b, c).
struct BodyTriple {
  int a = -1, b = -1, c = -1;
  double ab_mm = 0.0, ac_mm = 0.0, bc_mm = 0.0;  // median sides
  double side_tolerance_mm = 0.0;                // a frame whose sides differ by more is not used
  Eigen::Vector3d local = Eigen::Vector3d::Zero();
};

struct BodyMarker {
  int track = -1;
  bool derived = false;
  std::vector<int> derived_from;  // points its distance to never varies
  std::vector<BodyDonor> donors;  // the user's first, then the least spread
  std::vector<BodyTriple> triples;
  double misfit_mm = 0.0;     // median over the take of BodyMisfit
  double tolerance_mm = 0.0;  // max(off_min_mm, off_factor x misfit_mm); 0: never checked
  bool Checked() const { return !derived && !triples.empty() && tolerance_mm > 0.0; }
};

struct BodyModel {
  std::vector<BodyMarker> markers;         // the take's markers (a BVH's roots), in track order
  std::vector<int> marker_of_track;        // per track: its index in markers, or -1
  std::vector<std::vector<int>> segments;  // tracks; segments of two or more markers
  const BodyMarker* Of(size_t track) const {
    const int i = track < marker_of_track.size() ? marker_of_track[track] : -1;
    return i < 0 ? nullptr : &markers[static_cast<size_t>(i)];
  }
};

// The body model of `take` (see above). Errors: options out of range, or a user donor
// naming a marker the take does not have (the message names donors_source and the name).
Result<BodyModel> BuildBodyModel(const Take& take, const BodyModelOptions& options = {});

// One frame's positions, per track (NaN rows for gaps).
using BodyFrame = std::vector<Eigen::Vector3d>;
BodyFrame FrameOf(const Take& take, int64_t row);

// How far (mm) the marker's position in `frame` lies from where its donors put it: the
// least over its triples whose donors are seen and whose sides hold; NaN when the marker is
// not seen or no triple can say.
double BodyMisfit(const BodyMarker& marker, const BodyFrame& frame);
// The same from the triples none of whose donors is `excluded` (per track; true: not used).
double BodyMisfitWithout(const BodyMarker& marker, const BodyFrame& frame,
                         const std::vector<char>& excluded);
// Where triple t puts the marker in `frame` (NaN when it cannot say).
Eigen::Vector3d TriplePlace(const BodyTriple& t, const BodyFrame& frame);

}  // namespace mocap
